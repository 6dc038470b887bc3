//! The hydraulic drives against independent references: the locked oil-spring model of today
//! (the BTH-600's `ModalAnalysis`), Merritt's hydraulic natural frequency, a published worked
//! example, the orifice equation and the bulk-modulus formula by hand, the steady velocity of a
//! cylinder fed at constant pressure, and the errors of bad input.

use super::common::{balance, closed_circuit, locked_lengths, with_locked_volumes};
use excavator_dynamics::elements::CylinderSpec;
use excavator_dynamics::faer::{c64, Mat};
use excavator_dynamics::hydraulics::*;
use excavator_dynamics::ode::{
    finite_difference_jacobian, integrate, AdaptiveOptions, IntegrateOptions, OdeSystem, Radau5,
};
use excavator_dynamics::prelude::*;

fn eigenvalues(j: &Mat<f64>) -> Vec<c64> {
    balance(j).eigenvalues().expect("eigenvalues converge")
}

/// **The locked limit is the paper's model, to 1e-9.** The BTH-600 without dampers
/// (`without_damping`: A and B are those of `bth600()`, the frequencies the same), its three
/// cylinders replaced by pressure-state actuators with closed valves and no leakage, started at
/// the locked model's equilibrium q*. The exact state-space matrix (`linearize_static`, itself
/// checked against differences below) has: 2 zero eigenvalues per cylinder (the conserved oil
/// masses of its two chambers), the spool poles −ζω ± iω√(1−ζ²) of the three valves (the spool
/// block does not depend on the rest: the matrix is block triangular), and ±iω_k with ω_k the
/// undamped frequencies of today's model (ModalAnalysis of A(q*), B(q*) with gravity).
///
/// "Same volumes": today's oil spring has k = E(A_p²/V_p + A_r²/V_r) at the *locked* length
/// l_ℓ, while the pressure model's chambers at q* hold V(l*): the two differ by A·(l* − l_ℓ)
/// (the settling under the weight). The actuators here get dead volumes shifted by that amount,
/// so that their chambers at q* hold exactly the volumes of the spring model; the preload then
/// enters both models as F*∇²l with the same F* = −k(l* − l_ℓ). The unshifted model is checked
/// too, against the first-order bound of the volume change.
#[test]
fn locked_limit_has_the_oil_spring_frequencies_on_the_bth600() {
    // The paper's direct bucket connection, and the bucket driven through its four-bar
    // linkage (the actuator's measure the linkage's l(γ), issue 22).
    for params in [ExcavatorParams::bth600(), ExcavatorParams::bth600_linkage()] {
        locked_limit_check(params);
    }
}

fn locked_limit_check(params: ExcavatorParams) {
    let damped = Excavator::new(params, Pose::paper()).unwrap();
    let exc = damped.without_damping().unwrap();
    let locked = exc.system();
    let q_star = exc.static_equilibrium().unwrap();
    let modal = exc.modal_analysis(&q_star, StiffnessChoice::Full).unwrap();
    let mut omega: Vec<f64> = modal
        .modes()
        .iter()
        .map(|m| m.frequency().rad_s())
        .collect();
    assert!(modal.modes().iter().all(|m| !m.frequency().is_divergent()));
    omega.sort_by(f64::total_cmp);
    // Today's damped model has the same undamped modes.
    let today = damped
        .modal_analysis(&q_star, StiffnessChoice::Full)
        .unwrap();
    for (a, b) in today.modes().iter().zip(modal.modes()) {
        assert_eq!(a.frequency(), b.frequency());
    }

    let fluid = Fluid::mineral_oil().with_bulk_modulus(exc.params().oil_bulk_modulus);
    let (frame, actuators) = replace_locked_cylinders(locked).unwrap();
    assert_eq!(actuators.len(), 3);
    assert_eq!(frame.elements().len(), locked.elements().len() - 3);
    let plain = HydraulicSystem::new(&frame, closed_circuit(fluid, actuators.clone())).unwrap();
    let eq = plain
        .equilibrium_from_locked(locked, &exc.locked_q(), 20e5)
        .unwrap();
    assert_eq!(eq.q, q_star);

    // Dead volumes shifted so that V(l*) = V(l_ℓ).
    let shifted = with_locked_volumes(&actuators, &eq.lengths, locked);
    let valve = ProportionalValve::new(2e-5).unwrap();
    let sys = HydraulicSystem::new(&frame, closed_circuit(fluid, shifted)).unwrap();
    let eq2 = sys
        .equilibrium_from_locked(locked, &exc.locked_q(), 20e5)
        .unwrap();
    // The state is static: the pressure forces hold the machine where the springs did.
    let mut sys_rhs = HydraulicSystem::new(&frame, sys.circuit().clone()).unwrap();
    let mut dx = vec![0.0; sys_rhs.dim()];
    sys_rhs.rhs(0.0, &eq2.state, &mut dx).unwrap();
    let acc = dx[6..12].iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    assert!(acc < 1e-9, "residual acceleration {acc:e}");
    assert!(dx[12..].iter().all(|v| *v == 0.0), "{dx:?}");

    let check = |sys: &HydraulicSystem<'_, SerialChain>, tol: &dyn Fn(usize) -> f64| -> f64 {
        let j = sys.linearize_static(&eq2.state).unwrap();
        assert_eq!(j.nrows(), 12 + 6 + 6);
        let mut lam = eigenvalues(&j);
        let scale = omega[5];
        // Two zeros per cylinder.
        lam.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
        for z in &lam[..6] {
            assert!(z.norm() < 1e-7 * scale, "zero eigenvalue {z}");
        }
        assert!(lam[6].norm() > 0.5 * omega[0]);
        // The spool poles.
        let (w, zeta) = (valve.natural_frequency, valve.damping_ratio);
        let spool = c64::new(-zeta * w, w * (1.0 - zeta * zeta).sqrt());
        let mut rest: Vec<c64> = Vec::new();
        let mut spools = 0;
        for l in &lam[6..] {
            let near = (*l - spool).norm().min((*l - spool.conj()).norm());
            if near < 1e-6 * w {
                spools += 1;
            } else {
                rest.push(*l);
            }
        }
        assert_eq!(spools, 6, "{lam:?}");
        assert_eq!(rest.len(), 12);
        let mut im: Vec<f64> = rest.iter().filter(|l| l.im > 0.0).map(|l| l.im).collect();
        assert_eq!(im.len(), 6);
        for l in &rest {
            assert!(l.re.abs() < 1e-9 * scale, "undamped: {l}");
        }
        im.sort_by(f64::total_cmp);
        let mut worst = 0.0_f64;
        for (k, (a, b)) in im.iter().zip(&omega).enumerate() {
            let rel = (a - b).abs() / b;
            assert!(rel < tol(k), "mode {k}: {a} vs {b} ({rel:e})");
            worst = worst.max(rel);
        }
        worst
    };
    let worst = check(&sys, &|_| 1e-9);
    println!("locked limit, same volumes: worst relative frequency error {worst:.2e}");

    // Unshifted: the chambers at q* are V(l*); the stiffness changes by at most
    // max A|l* − l_ℓ|/V per cylinder, a frequency by at most that fraction.
    let ll = locked_lengths(locked);
    let bound = actuators
        .iter()
        .zip(&eq.lengths)
        .map(|(a, &l_star)| {
            let l_lock = ll.iter().find(|(n, _)| n == a.name()).unwrap().1;
            let v = a.chamber_volumes(l_star);
            let [aa, ab] = a.areas();
            (aa * (l_star - l_lock) / v[0])
                .abs()
                .max((ab * (l_star - l_lock) / v[1]).abs())
        })
        .fold(0.0_f64, f64::max);
    let eq_plain = plain
        .equilibrium_from_locked(locked, &exc.locked_q(), 20e5)
        .unwrap();
    let j = plain.linearize_static(&eq_plain.state).unwrap();
    let mut im: Vec<f64> = eigenvalues(&j)
        .iter()
        .filter(|l| l.im > 1e-3 && l.re.abs() < 1e-6 * omega[5])
        .map(|l| l.im)
        .collect();
    im.sort_by(f64::total_cmp);
    assert_eq!(im.len(), 6);
    let dev = im
        .iter()
        .zip(&omega)
        .map(|(a, b)| (a - b).abs() / b)
        .fold(0.0_f64, f64::max);
    println!("unshifted volumes: deviation {dev:.2e}, first-order bound {bound:.2e}");
    assert!(dev <= 1.01 * bound, "{dev:e} > {bound:e}");
}

/// The exact state matrix of `linearize_static` against central differences of `rhs`: at the
/// BTH-600's equilibrium (every entry), and at a static state that is not an equilibrium, with a
/// pump, leakage, entrained air and open spools (every entry but the ∂q̈/∂q block, where the
/// unbalanced force adds −A⁻¹(∂A/∂q)q̈, left out by design). Entries are compared scaled by
/// the state's typical size, relative to the largest of their row: within 1e-6 (the differences'
/// truncation and rounding are ~1e-8 here).
#[test]
fn static_linearization_matches_finite_differences() {
    let exc = Excavator::bth600();
    let locked = exc.system();
    let (frame, actuators) = replace_locked_cylinders(locked).unwrap();
    let cases = [false, true];
    for general in cases {
        let fluid = if general {
            Fluid {
                air_fraction: 0.005,
                container_modulus: Some(8e9),
                ..Fluid::mineral_oil()
            }
        } else {
            Fluid::mineral_oil().with_bulk_modulus(exc.params().oil_bulk_modulus)
        };
        let supply = if general {
            Supply::Pump(PumpSupply {
                flow: 2e-3,
                relief_pressure: 250e5,
                relief_gain: 1e-9,
                relief_width: 2e5,
                line_volume: 2e-3,
            })
        } else {
            Supply::ConstantPressure(250e5)
        };
        let mut circuit = HydraulicCircuit::new(fluid, supply).unwrap();
        for a in &actuators {
            let a = if general {
                a.clone()
                    .with_leakage(1e-12)
                    .unwrap()
                    .with_friction(Friction {
                        viscous: 1e4,
                        coulomb: 500.0,
                        breakaway: 800.0,
                        ..Friction::default()
                    })
                    .unwrap()
            } else {
                a.clone()
            };
            circuit = circuit
                .with_drive(a, ProportionalValve::new(2e-5).unwrap(), Command::CLOSED)
                .unwrap();
        }
        let mut sys = HydraulicSystem::new(&frame, circuit).unwrap();
        let eq = sys
            .equilibrium_from_locked(locked, &exc.locked_q(), 20e5)
            .unwrap();
        let mut x = eq.state.clone();
        if general {
            for (i, xv) in [0.3, -0.2, 0.5].into_iter().enumerate() {
                let s = sys.spool_index(i);
                x[s] = xv;
                x[s + 1] = 0.1 * xv;
            }
        }
        let j = sys.linearize_static(&x).unwrap();
        let dim = sys.dim();
        // Coordinates, velocities and spool states are O(1); pressures their own size.
        let scale = |k: usize| -> f64 {
            if k < 12 || (18..24).contains(&k) {
                1.0
            } else {
                x[k].abs()
            }
        };
        let mut fd = Mat::<f64>::zeros(dim, dim);
        let (mut fp, mut fm) = (vec![0.0; dim], vec![0.0; dim]);
        for c in 0..dim {
            let h = 1e-6 * scale(c);
            let mut xp = x.clone();
            let mut xm = x.clone();
            xp[c] += h;
            // A closed spool is a kink of the opening |x_v|: the right derivative, forward.
            let one_sided = (18..24).contains(&c) && (c - 18) % 2 == 0 && x[c] == 0.0;
            if !one_sided {
                xm[c] -= h;
            }
            sys.rhs(0.0, &xp, &mut fp).unwrap();
            sys.rhs(0.0, &xm, &mut fm).unwrap();
            let d = xp[c] - xm[c];
            for r in 0..dim {
                fd[(r, c)] = (fp[r] - fm[r]) / d;
            }
        }
        let mut worst = 0.0_f64;
        for r in 0..dim {
            let row_max = (0..dim).fold(0.0_f64, |m, c| m.max((j[(r, c)] * scale(c)).abs()));
            if row_max == 0.0 {
                continue;
            }
            for c in 0..dim {
                if general && (6..12).contains(&r) && c < 6 {
                    continue;
                }
                let e = ((j[(r, c)] - fd[(r, c)]) * scale(c)).abs() / row_max;
                assert!(
                    e < 1e-6,
                    "general={general} J[{r},{c}] = {} vs {} ({e:e})",
                    j[(r, c)],
                    fd[(r, c)]
                );
                worst = worst.max(e);
            }
        }
        println!("general={general}: worst scaled difference {worst:.2e}");
        // The structured Jacobian of `HydraulicSystem` (what Radau5 uses) against the plain
        // forward differences of `finite_difference_jacobian` (the `OdeSystem` default), and
        // both against the exact matrix. The structured one repeats the same differences except
        // for the p_B columns' mechanical rows (scaled from p_A: exact, forces are linear in the
        // pressures) and the zero mechanical rows of spool and supply columns. (Against the exact
        // matrix both carry the rounding ε|f|/δ of forward differences with the radau5.f
        // increment δ = √(ε·max(1e-5, |x|)), up to ~1e-5 of a row here: the central differences
        // above are the accurate check.)
        let mut f0 = vec![0.0; dim];
        sys.rhs(0.0, &x, &mut f0).unwrap();
        let (mut jf, mut js, mut scratch) = (
            vec![0.0; dim * dim],
            vec![0.0; dim * dim],
            vec![0.0; 2 * dim],
        );
        let plain =
            finite_difference_jacobian(&mut sys, 0.0, &x, &f0, &mut jf, &mut scratch).unwrap();
        let structured = sys.jacobian(0.0, &x, &f0, &mut js, &mut scratch).unwrap();
        assert_eq!(plain, dim);
        assert_eq!(structured, 12);
        let mut worst_s = 0.0_f64;
        for r in 0..dim {
            let row_max = (0..dim).fold(0.0_f64, |m, c| m.max((j[(r, c)] * scale(c)).abs()));
            for c in 0..dim {
                let d = ((js[r + c * dim] - jf[r + c * dim]) * scale(c)).abs();
                if row_max == 0.0 {
                    assert!(d == 0.0, "row {r} col {c}");
                    continue;
                }
                // Forward differences: O(√ε) ≈ 1e-8 relative, 1e-5 allowed.
                assert!(
                    d / row_max < 1e-5,
                    "general={general} structured vs plain [{r},{c}]: {d:e}"
                );
                worst_s = worst_s.max(d / row_max);
            }
        }
        println!("general={general}: structured vs plain forward differences {worst_s:.2e}");
    }
}

/// A prismatic coordinate carrying a point mass `mass` along x, gravity off, driven by
/// `actuator` from the ground at the origin to the moving frame's origin (so l = q).
fn slider(mass: f64) -> MechanicalSystem<SerialChain> {
    let chain = SerialChain::builder()
        .gravity(Vec3::zeros())
        .frame(
            "slider",
            Transform::identity(),
            Joint::prismatic(Vec3::unit_x()),
            RigidBody::point_mass(mass, Vec3::zeros()),
        )
        .build()
        .unwrap();
    MechanicalSystem::new(chain)
}

fn pins() -> (Attachment, Attachment) {
    (
        Attachment::ground(Vec3::zeros()),
        Attachment::on_frame(0, Vec3::zeros()),
    )
}

/// The undamped frequency of a mass on a cylinder at pin distance `l`, equal chamber pressures
/// `p`, closed valve, from the exact state matrix: the positive imaginary parts.
fn slider_frequencies(
    actuator: HydraulicActuator,
    mass: f64,
    l: f64,
    p: [f64; 2],
    beta: f64,
) -> Vec<f64> {
    let mech = slider(mass);
    let circuit = HydraulicCircuit::new(
        Fluid::mineral_oil().with_bulk_modulus(beta),
        Supply::ConstantPressure(200e5),
    )
    .unwrap()
    .with_drive(
        actuator,
        ProportionalValve::new(1e-5).unwrap(),
        Command::CLOSED,
    )
    .unwrap();
    let sys = HydraulicSystem::new(&mech, circuit).unwrap();
    let mut x = vec![0.0; sys.dim()];
    x[0] = l;
    x[2] = p[0];
    x[3] = p[1];
    let j = sys.linearize_static(&x).unwrap();
    let mut im: Vec<f64> = eigenvalues(&j)
        .iter()
        .filter(|l| l.im > 0.0 && l.re.abs() < 1e-9 * l.im)
        .map(|l| l.im)
        .collect();
    im.sort_by(f64::total_cmp);
    im
}

/// Merritt's hydraulic natural frequency ω_h = √(4β_e A²/(V_t M)) (Merritt, *Hydraulic
/// Control Systems*, Wiley 1967, the valve-controlled symmetric piston; the symmetric actuator at mid-stroke, V_A = V_B = V_t/2): a
/// double-rod cylinder, bore 80 mm, rods 40 mm, stroke 0.5 m, dead volumes 0.2 L each, driving
/// 800 kg, β = 1.4 GPa. Exact to rounding (1e-12), and a time-domain check: the period of a small
/// free oscillation integrated by Radau5 at rtol 1e-10, to 1e-6.
#[test]
fn merritt_hydraulic_natural_frequency() {
    let (bore, rod, stroke, l_min, dead, mass, beta) = (0.08, 0.04, 0.5, 1.0, 2e-4, 800.0, 1.4e9);
    let (a, b) = pins();
    let act =
        HydraulicActuator::double_rod("ram", bore, rod, stroke, l_min, [dead, dead], a, b).unwrap();
    let area = core::f64::consts::FRAC_PI_4 * (bore * bore - rod * rod);
    let v_t = 2.0 * (dead + area * stroke / 2.0);
    let omega_h = (4.0 * beta * area * area / (v_t * mass)).sqrt();
    let l_mid = l_min + stroke / 2.0;
    let im = slider_frequencies(act.clone(), mass, l_mid, [50e5, 50e5], beta);
    assert_eq!(im.len(), 1, "{im:?}");
    let rel = (im[0] - omega_h).abs() / omega_h;
    println!(
        "Merritt: omega_h = {omega_h} rad/s, state matrix {} ({rel:.1e})",
        im[0]
    );
    assert!(rel < 1e-12);

    // Time domain: a velocity kick of 1 mm/s, four periods; the upward zero crossings of q̇.
    let mech = slider(mass);
    let circuit = HydraulicCircuit::new(
        Fluid::mineral_oil().with_bulk_modulus(beta),
        Supply::ConstantPressure(200e5),
    )
    .unwrap()
    .with_drive(act, ProportionalValve::new(1e-5).unwrap(), Command::CLOSED)
    .unwrap();
    let mut sys = HydraulicSystem::new(&mech, circuit).unwrap();
    let mut x0 = vec![0.0; sys.dim()];
    x0[0] = l_mid;
    x0[1] = 1e-3;
    x0[2] = 50e5;
    x0[3] = 50e5;
    let period = core::f64::consts::TAU / omega_h;
    let mut opts = AdaptiveOptions::with_tolerances(1e-10, 1e-12);
    opts.h_max = Some(period / 40.0);
    let mut radau = Radau5::new(sys.dim(), opts).unwrap();
    let grid: Vec<f64> = (0..=4000)
        .map(|k| 4.2 * period * f64::from(k) / 4000.0)
        .collect();
    let io = IntegrateOptions {
        output: excavator_dynamics::ode::Output::Grid(grid.clone()),
        ..IntegrateOptions::default()
    };
    let sol = integrate(&mut sys, &mut radau, 0.0, &x0, 4.2 * period, &io).unwrap();
    let v = sol.column(1).unwrap();
    // Downward crossings of q̇ (q̇ starts at its maximum: the first is at a quarter period).
    let mut crossings = Vec::new();
    for k in 1..v.len() {
        if v[k - 1] > 0.0 && v[k] <= 0.0 {
            let t = grid[k - 1] + (grid[k] - grid[k - 1]) * v[k - 1] / (v[k - 1] - v[k]);
            crossings.push(t);
        }
    }
    assert!(crossings.len() >= 4, "{crossings:?}");
    // Linear interpolation of a sine between grid points of T/950: error ~ (ωΔt)²/… ≪ 1e-6 T.
    let measured = (crossings[3] - crossings[0]) / 3.0;
    let rel = (measured - period).abs() / period;
    println!("Merritt, time domain: period {measured} vs {period} ({rel:.1e})");
    assert!(rel < 1e-6);
}

/// A published worked example: Delta Motion (P. Nachtwey), *Computing the natural frequency of
/// the cylinder and load*, forum.deltamotion.com/t/1042: a 4 in bore, 2.5 in rod, 12 in
/// cylinder at mid-stroke, dead volumes neglected, moving 1000 lbm with β = 180 000 psi:
/// f = √(β/M (A_a²/(A_a·6 in) + A_b²/(A_b·6 in)))/2π = **77.033 Hz** as printed. The post rounds
/// the areas to 12.566 and 7.658 in² and does not state its lbm→slug factor; the exact SI
/// evaluation is 77.0296 Hz, so the tolerance is 1e-4 relative. The dead volumes here are
/// 1e-12 m³ (a chamber must have one), 1e-9 of the chambers' 1.24 L.
#[test]
fn delta_motion_worked_example() {
    let inch = 0.0254;
    let psi = 6894.757293168361;
    let lbm = 0.45359237;
    let spec = CylinderSpec {
        bore: 4.0 * inch,
        rod_diameter: 2.5 * inch,
        stroke: 12.0 * inch,
        retracted_length: 1.0,
        dead_volume_piston: 1e-12,
        dead_volume_rod: 1e-12,
        bulk_modulus: 180_000.0 * psi,
    };
    let (a, b) = pins();
    let act = HydraulicActuator::new("delta", &spec, a, b).unwrap();
    let im = slider_frequencies(
        act,
        1000.0 * lbm,
        1.0 + 6.0 * inch,
        [50e5, 50e5],
        spec.bulk_modulus,
    );
    assert_eq!(im.len(), 1);
    let hz = im[0] / core::f64::consts::TAU;
    println!("Delta Motion example: {hz} Hz (published 77.033 Hz)");
    assert!((hz - 77.033).abs() / 77.033 < 1e-4);
}

/// The orifice equation against the hand formula Q = C_d A √(2Δp/ρ), and the laminar
/// smoothing: value and slope continuous at ±Δp_t (across a step of 2e-9 Δp_t both move by
/// O(1e-9), as a C¹ function must; the curvature jumps),
/// the analytic slope equal to central differences, odd symmetry, finite slope at 0.
#[test]
fn orifice_flow_by_hand_and_smooth_at_the_laminar_boundary() {
    let (cd_a, rho, dpt) = (0.62 * 3e-5, 870.0, 1e5);
    for dp in [2e5, 35e5, 210e5] {
        let hand = 0.62 * 3e-5 * (2.0 * dp / 870.0f64).sqrt();
        let (q, dq) = orifice_flow(cd_a, dp, rho, dpt);
        assert!((q - hand).abs() <= 1e-15 * hand);
        assert!((dq - hand / (2.0 * dp)).abs() <= 1e-14 * dq);
        let (qm, _) = orifice_flow(cd_a, -dp, rho, dpt);
        assert_eq!(qm, -q);
    }
    for side in [1.0, -1.0] {
        let (lo, dlo) = orifice_flow(cd_a, side * dpt * (1.0 - 1e-9), rho, dpt);
        let (hi, dhi) = orifice_flow(cd_a, side * dpt * (1.0 + 1e-9), rho, dpt);
        assert!((lo - hi).abs() <= 2e-9 * hi.abs(), "{lo} {hi}");
        // C¹, not C²: the curvature jumps from −3/(2Δp_t^{3/2}) (cubic) to −1/(4Δp_t^{3/2})
        // (root), so across 2e-9 Δp_t the slope moves by (3/2 + 1/4)/(1/2)·1e-9 = 3.5e-9.
        assert!((dlo - dhi).abs() <= 3.6e-9 * dhi, "{dlo} {dhi}");
    }
    for dp in [-3e5, -0.7e5, -1e3, 0.0, 2e4, 0.99e5, 1.5e5] {
        let h = 1.0;
        let (qp, _) = orifice_flow(cd_a, dp + h, rho, dpt);
        let (qm, _) = orifice_flow(cd_a, dp - h, rho, dpt);
        let (_, d) = orifice_flow(cd_a, dp, rho, dpt);
        assert!(((qp - qm) / (2.0 * h) - d).abs() <= 1e-6 * d, "{dp}");
    }
    let (_, d0) = orifice_flow(cd_a, 0.0, rho, dpt);
    assert!((d0 - cd_a * (2.0 / rho).sqrt() * 5.0 / (4.0 * dpt.sqrt())).abs() <= 1e-15 * d0);
}

/// The effective bulk modulus against a hand computation of Merritt's series-compliance
/// formula 1/β_e = 1/β_c + 1/β_l + x/(κp), written in that (reciprocal) form here, for 1 % air
/// at atmospheric pressure, hoses of 5 GPa, oil of 1.5 GPa: at 100 bar the air has shrunk to
/// x = 0.01·(1.01325/100)^{1/1.4} / (0.99 + …) = 3.7994e-4 and β_e = 1.1188 GPa. Air-free oil
/// in rigid lines gives the oil's modulus exactly (`assert_eq`).
#[test]
fn effective_bulk_modulus_by_hand() {
    let f = Fluid {
        air_fraction: 0.01,
        container_modulus: Some(5e9),
        ..Fluid::mineral_oil()
    };
    let p: f64 = 100e5;
    let a: f64 = 0.01 * (101_325.0 / p).powf(1.0 / 1.4);
    let x = a / (0.99 + a);
    assert!((x - 3.7994e-4).abs() < 1e-8);
    let hand = 1.0 / (1.0 / 5e9 + 1.0 / 1.5e9 + x / (1.4 * p));
    let beta = f.effective_bulk_modulus(p);
    assert!((beta - hand).abs() <= 1e-14 * hand, "{beta} vs {hand}");
    assert!((beta - 1.1188e9).abs() < 1e5);
    // More air at lower pressure: softer.
    assert!(f.effective_bulk_modulus(5e5) < 0.5 * beta);
    for p in [1e4, 1e5, 1e7, 4e7] {
        assert_eq!(Fluid::mineral_oil().effective_bulk_modulus(p), 1.5e9);
    }
}

/// A constant-pressure supply drives a cylinder at the analytic steady velocity: with the
/// valve fully open, Q_A = K√(2(p_S − p_A)/ρ) = A_A v, Q_B = K√(2(p_B − p_T)/ρ) = A_B v and the
/// force balance A_A p_A − A_B p_B = c v give
/// (ρ/(2K²))(A_A³ + A_B³) v² + c v − (A_A p_S − A_B p_T) = 0 (K = C_d A_max). Radau5 from rest
/// (spool already open) over 0.6 s; the velocity settles to the root within 1e-6 relative, and
/// the inflow equals A_A v (Q/A).
#[test]
fn constant_pressure_supply_gives_the_steady_velocity() {
    let spec = CylinderSpec::builder(0.063, 0.036, 1.5, 1.0)
        .build()
        .unwrap();
    let (a, b) = pins();
    let c_visc = 2e4;
    let act = HydraulicActuator::new("ram", &spec, a, b)
        .unwrap()
        .with_friction(Friction::viscous(c_visc))
        .unwrap();
    let valve = ProportionalValve::new(1.5e-5).unwrap();
    let (ps, pt) = (100e5, ATMOSPHERIC_PRESSURE);
    let mech = slider(300.0);
    let fluid = Fluid::mineral_oil();
    let circuit = HydraulicCircuit::new(fluid, Supply::ConstantPressure(ps))
        .unwrap()
        .with_drive(act.clone(), valve, Command::Constant(1.0))
        .unwrap();
    let mut sys = HydraulicSystem::new(&mech, circuit).unwrap();
    let mut x0 = vec![0.0; sys.dim()];
    x0[0] = 1.05;
    x0[2] = 10e5;
    x0[3] = 10e5;
    x0[sys.spool_index(0)] = 1.0;
    let mut radau = Radau5::new(sys.dim(), AdaptiveOptions::with_tolerances(1e-9, 1e-9)).unwrap();
    let sol = integrate(
        &mut sys,
        &mut radau,
        0.0,
        &x0,
        0.6,
        &IntegrateOptions::default(),
    )
    .unwrap();
    let xf = sol.final_state().to_vec();
    let [aa, ab] = act.areas();
    let k = valve.discharge_coefficient * valve.max_area;
    let (qa, qb, qc) = (
        fluid.density / (2.0 * k * k) * (aa.powi(3) + ab.powi(3)),
        c_visc,
        -(aa * ps - ab * pt),
    );
    let v = (-qb + (qb * qb - 4.0 * qa * qc).sqrt()) / (2.0 * qa);
    let rel = (xf[1] - v).abs() / v;
    println!(
        "steady velocity {} vs analytic {v} m/s ({rel:.1e}); {:?}",
        xf[1],
        sol.stats()
    );
    assert!(rel < 1e-6);
    let q_in = k * (2.0 * (ps - xf[2]) / fluid.density).sqrt();
    assert!((q_in - aa * xf[1]).abs() < 1e-6 * q_in);
    assert!(xf[0] < spec.max_length());
}

/// Bad input is an `Err` naming the element, never a panic.
#[test]
fn bad_input_is_an_error() {
    let (a, b) = pins();
    // Negative and zero volumes, zero areas.
    let mut spec = CylinderSpec::builder(0.1, 0.05, 1.0, 1.0).build().unwrap();
    spec.dead_volume_rod = -1e-4;
    let e = HydraulicActuator::new("boom", &spec, a, b).unwrap_err();
    assert!(e.to_string().contains("boom.dead_volume_rod"), "{e}");
    spec.dead_volume_rod = 0.0;
    let e = HydraulicActuator::new("boom", &spec, a, b).unwrap_err();
    assert!(e.to_string().contains("boom.dead_volume_rod"), "{e}");
    spec.dead_volume_rod = 1e-4;
    spec.bore = 0.0;
    assert!(HydraulicActuator::new("boom", &spec, a, b)
        .unwrap_err()
        .to_string()
        .contains("boom.bore"));
    assert!(HydraulicActuator::double_rod("ram", 0.1, 0.1, 1.0, 1.0, [1e-4, 1e-4], a, b).is_err());
    let ok = CylinderSpec::builder(0.1, 0.05, 1.0, 1.0).build().unwrap();
    let act = HydraulicActuator::new("boom", &ok, a, b).unwrap();
    assert!(act.clone().with_dead_volumes([0.0, 1e-4]).is_err());
    assert!(act.clone().with_leakage(-1.0).is_err());
    assert!(ProportionalValve::new(-1e-5).is_err());
    assert!(Schedule::new(&[(0.0, 0.0), (0.0, 1.0)]).is_err());
    assert!(HydraulicCircuit::new(
        Fluid {
            density: 0.0,
            ..Fluid::mineral_oil()
        },
        Supply::ConstantPressure(1e7)
    )
    .is_err());

    // The drives' cylinders left in the mechanical system as locked springs: counted twice.
    let exc = Excavator::bth600();
    let (_, twins) = replace_locked_cylinders(exc.system()).unwrap();
    let doubled = HydraulicCircuit::new(Fluid::mineral_oil(), Supply::ConstantPressure(2e7))
        .unwrap()
        .with_drive(
            twins[0].clone(),
            ProportionalValve::new(1e-5).unwrap(),
            Command::CLOSED,
        )
        .unwrap();
    let e = HydraulicSystem::new(exc.system(), doubled).unwrap_err();
    assert!(
        matches!(&e, Error::DuplicateName { name, .. } if name == "boom_cylinder"),
        "{e}"
    );

    // A stroke outside the cylinder: the BTH-600 boom cylinder shortened by 0.5 m cannot reach
    // its pins at the equilibrium.
    let exc = Excavator::bth600();
    let (frame, actuators) = replace_locked_cylinders(exc.system()).unwrap();
    let boom = &actuators[0];
    let short = CylinderSpec::builder(0.1, 0.05, 0.3, 0.5).build().unwrap();
    let bad = HydraulicActuator::new(boom.name(), &short, boom.a(), boom.b()).unwrap();
    let circuit = HydraulicCircuit::new(Fluid::mineral_oil(), Supply::ConstantPressure(2e7))
        .unwrap()
        .with_drive(bad, ProportionalValve::new(1e-5).unwrap(), Command::CLOSED)
        .unwrap();
    let sys = HydraulicSystem::new(&frame, circuit).unwrap();
    let e = sys
        .equilibrium_from_locked(exc.system(), &exc.locked_q(), 20e5)
        .unwrap_err();
    assert!(
        matches!(&e, Error::Unreachable { element, .. } if element == boom.name()),
        "{e}"
    );

    // A NaN valve command: the error names the drive and the time, here inside an integration.
    let mech = slider(100.0);
    let circuit = HydraulicCircuit::new(Fluid::mineral_oil(), Supply::ConstantPressure(1e7))
        .unwrap()
        .with_drive(
            act.clone(),
            ProportionalValve::new(1e-5).unwrap(),
            Command::from_fn(|t| if t < 0.01 { 0.0 } else { f64::NAN }),
        )
        .unwrap();
    let mut sys = HydraulicSystem::new(&mech, circuit).unwrap();
    let mut x0 = vec![0.0; sys.dim()];
    x0[0] = 1.5;
    x0[2] = 20e5;
    x0[3] = 20e5;
    let mut radau = Radau5::new(sys.dim(), AdaptiveOptions::with_tolerances(1e-6, 1e-6)).unwrap();
    let e = integrate(
        &mut sys,
        &mut radau,
        0.0,
        &x0,
        0.1,
        &IntegrateOptions::default(),
    )
    .unwrap_err();
    match &e {
        Error::Hydraulic {
            element,
            t,
            quantity,
            value,
        } => {
            assert_eq!(element, "boom");
            assert_eq!(*quantity, "valve command");
            assert!(*t >= 0.01 && *t <= 0.1 && value.is_nan(), "{e}");
        }
        other => panic!("{other}"),
    }
    assert!(
        e.to_string().contains("boom: valve command = NaN at t ="),
        "{e}"
    );

    // Non-finite pressures: the error names the drive, the chamber and the time.
    let mut dx = vec![0.0; sys.dim()];
    let mut x = x0.clone();
    x[3] = f64::INFINITY;
    let e = sys.rhs(0.25, &x, &mut dx).unwrap_err();
    assert!(
        matches!(&e, Error::Hydraulic { element, t, quantity: "rod-side pressure", .. } if element == "boom" && *t == 0.25),
        "{e}"
    );
    // Driven far through the end-stop, a chamber volume vanishes: an error, with the time.
    x = x0.clone();
    x[0] = 0.8;
    let e = sys.rhs(0.5, &x, &mut dx).unwrap_err();
    assert!(
        matches!(&e, Error::Hydraulic { quantity: "piston-side chamber volume", t, .. } if *t == 0.5),
        "{e}"
    );
}

/// The cavitation guard: a closed cylinder whose piston side is expanded by a pull stays at or
/// above the vapour pressure (an unguarded chamber would reach large negative pressures), and
/// the stroke end-stop holds a mass pushed into it at the penetration F/k.
#[test]
fn cavitation_guard_and_end_stop() {
    let spec = CylinderSpec::builder(0.1, 0.05, 1.0, 1.0).build().unwrap();
    let (a, b) = pins();
    let act = HydraulicActuator::new("ram", &spec, a, b).unwrap();
    let mech = slider(200.0);
    let fluid = Fluid::mineral_oil();
    let circuit = HydraulicCircuit::new(fluid, Supply::ConstantPressure(1e7))
        .unwrap()
        .with_drive(
            act.clone(),
            ProportionalValve::new(1e-5).unwrap(),
            Command::CLOSED,
        )
        .unwrap();
    let mut sys = HydraulicSystem::new(&mech, circuit).unwrap();
    // Extending at 0.5 m/s with the piston side at 2 bar: its oil would need −∞ pressure.
    let mut x0 = vec![0.0; sys.dim()];
    x0[0] = 1.5;
    x0[1] = 0.5;
    x0[2] = 2e5;
    x0[3] = 2e5;
    let mut radau = Radau5::new(sys.dim(), AdaptiveOptions::with_tolerances(1e-7, 1e-7)).unwrap();
    let io = IntegrateOptions {
        output: excavator_dynamics::ode::Output::EveryStep,
        ..IntegrateOptions::default()
    };
    let sol = integrate(&mut sys, &mut radau, 0.0, &x0, 0.05, &io).unwrap();
    let pa = sol.column(2).unwrap();
    let min = pa.iter().copied().fold(f64::INFINITY, f64::min);
    println!(
        "cavitation: lowest piston-side pressure {min} Pa (vapour {} Pa)",
        fluid.vapour_pressure
    );
    assert!(
        min >= fluid.vapour_pressure * (1.0 - 1e-3)
            && min < fluid.vapour_pressure + fluid.cavitation_width
    );

    // End-stop: retracted against the lower stop by a rod-side pressure, the piston side at
    // tank pressure; at rest the stop force balances the pressure force.
    let mut x = vec![0.0; sys.dim()];
    let (pa, pb) = (2e5, 50e5);
    let fp = act.pressure_force([pa, pb]);
    let k = act.end_stop().stiffness;
    x[0] = 1.0 + fp / k; // fp < 0: inside the stop
    x[2] = pa;
    x[3] = pb;
    let mut dx = vec![0.0; sys.dim()];
    sys.rhs(0.0, &x, &mut dx).unwrap();
    assert!(dx[1].abs() < 1e-9 * (fp / 200.0).abs(), "{}", dx[1]);
}

/// `HydraulicSystem::valve_flows` against the orifice equation by hand (Merritt 1967): spool
/// of drive 0 at +0.5 (P → A, B → T), $p_S$ = 200 bar, $p_A$ = 50 bar, $p_B$ = 20 bar, tank
/// at 1 bar; every drop is far above the 1 bar laminar region, so
/// $Q_A = C_d A_v x_v \sqrt{2(p_S - p_A)/\rho}$ and $Q_B = -C_d A_v x_v \sqrt{2(p_B - p_T)/\rho}$
/// to rounding ($10^{-14}$ relative). Reversed spool (−0.5): A drains to tank, B is fed. A
/// drive index out of range or a short state is an error.
#[test]
fn valve_flows_follow_the_orifice_equation() {
    let exc = Excavator::bth600();
    let (frame, actuators) = replace_locked_cylinders(exc.system()).unwrap();
    let fluid = Fluid::mineral_oil();
    let mut circuit = HydraulicCircuit::new(fluid, Supply::ConstantPressure(200e5)).unwrap();
    let valve = ProportionalValve::new(2e-5).unwrap();
    for a in actuators {
        circuit = circuit.with_drive(a, valve, Command::CLOSED).unwrap();
    }
    let circuit = circuit.with_tank_pressure(1e5).unwrap();
    let sys = HydraulicSystem::new(&frame, circuit).unwrap();
    let mut x = vec![0.0; sys.dim()];
    let k = sys.pressure_index(0);
    x[k] = 50e5;
    x[k + 1] = 20e5;
    let c = valve.discharge_coefficient * valve.max_area * 0.5;
    let q = |dp: f64| c * (2.0 * dp / fluid.density).sqrt();
    for (xv, expected) in [(0.5, [q(150e5), -q(19e5)]), (-0.5, [-q(49e5), q(180e5)])] {
        x[sys.spool_index(0)] = xv;
        let got = sys.valve_flows(0, &x).unwrap();
        for (g, e) in got.iter().zip(expected) {
            assert!((g - e).abs() <= 1e-14 * e.abs(), "{g} vs {e}");
        }
    }
    assert!(sys.valve_flows(3, &x).is_err());
    assert!(sys.valve_flows(0, &x[1..]).is_err());
}
