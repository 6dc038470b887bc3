//! The backhoe loader of `examples/backhoe_loader.rs` (a branched tree on four tyres, built
//! through the public API) against references independent of the machine layer: the whole
//! machine's statics for the levelling, the mirror symmetry of its modes, a static solve of the
//! nonlinear machine for the frequency response at 0 Hz, a simulation of the nonlinear machine
//! under a sinusoidal force for the frequency response, and the relief pressure for the
//! cylinders' sizing.

#[path = "../../examples/backhoe/model.rs"]
mod backhoe;

use backhoe::{backhoe_loader, coords, frames, level_q, BackhoeLoader, GRAVITY};
use excavator_dynamics::elements::{Element, ForceLaw};
use excavator_dynamics::kinematics::{forward_kinematics, point_position};
use excavator_dynamics::machine::{PointFrf, ResponseAxes};
use excavator_dynamics::modal::ResponseQuantity;
use excavator_dynamics::ode::{integrate, IntegrateOptions, Output, Rk4};
use excavator_dynamics::prelude::*;
use faer::c64;
use std::f64::consts::PI;
use std::sync::Arc;

/// World position of the point `p` of frame `f` at `q`.
fn world_point(chain: &KinematicTree, q: &[f64], f: usize, p: Vec3) -> Vec3 {
    let mut ws = Workspace::new(chain);
    forward_kinematics(chain, &mut ws, q).unwrap();
    point_position(&ws, f, p)
}

/// The levelled loads are positive, sum to the weight and put the centre of the loads under
/// the centre of mass (the whole machine's moment balance, from the bodies' masses and
/// placements); the base rows of ∂V/∂q (heave, roll, pitch) vanish at the level pose, a check
/// through the system's energy rather than the levelling's own balance. Slewed 30°, the backhoe
/// loads one side more.
#[test]
fn levelled_loads_carry_the_weight_level() {
    for slew in [0.0, 30f64.to_radians()] {
        let bl = backhoe_loader(slew).unwrap();
        let system = bl.machine.system();
        let chain = system.chain();
        let q0 = level_q();
        let loads = bl.machine.support_loads();
        assert!(loads.iter().all(|f| *f > 0.0), "{loads:?}");
        let mut ws = Workspace::new(chain);
        forward_kinematics(chain, &mut ws, &q0).unwrap();
        let (mut mass, mut first) = (0.0, Vec3::zeros());
        for f in 0..chain.n_frames() {
            let b = chain.body(f);
            mass += b.mass;
            first += point_position(&ws, f, b.com).scale(b.mass);
        }
        let c = first.scale(1.0 / mass);
        let weight = mass * GRAVITY;
        let (mut sum, mut mx, mut my) = (0.0, 0.0, 0.0);
        for ((_, x, y, _), f) in backhoe::TYRES.iter().zip(loads) {
            let p = point_position(&ws, frames::CHASSIS, Vec3::new(*x, *y, backhoe::GROUND));
            sum += f;
            mx += f * (p.x - c.x);
            my += f * (p.y - c.y);
        }
        assert!((sum - weight).abs() < 1e-10 * weight, "{sum} vs {weight}");
        assert!(
            mx.abs() < 1e-10 * weight && my.abs() < 1e-10 * weight,
            "{mx} {my}"
        );
        let grad = system.potential_gradient(&q0).unwrap();
        for k in [coords::HEAVE, coords::ROLL, coords::PITCH] {
            assert!(grad[k].abs() < 1e-9 * weight, "dV/dq[{k}] = {}", grad[k]);
        }
        let (left, right) = (loads[0] + loads[2], loads[1] + loads[3]);
        if slew == 0.0 {
            assert!((left - right).abs() < 1e-9 * weight);
        } else {
            assert!((left - right).abs() > 0.01 * weight, "{left} {right}");
        }
    }
}

/// The machine is mirror-symmetric about its x–z plane at slew 0: the roll coordinate is the
/// only antisymmetric one, so every mode is either pure roll or has no roll at all (checked on
/// the unit shapes to 1e-9), and exactly one mode is the roll mode. Slewed, the backhoe couples
/// roll into the other modes (the check can fail).
#[test]
fn a_mode_of_the_symmetric_machine_is_symmetric() {
    let roll_mix = |slew: f64| -> Vec<(f64, f64)> {
        let bl = backhoe_loader(slew).unwrap();
        let q = bl.machine.static_equilibrium().unwrap();
        assert!(q[coords::ROLL].abs() < 1e-12 || slew != 0.0, "{q:?}");
        let modal = bl
            .machine
            .modal_analysis(&q, StiffnessChoice::Full)
            .unwrap();
        modal
            .modes()
            .iter()
            .map(|m| {
                let s = m.shape();
                let roll = s[coords::ROLL].abs();
                let rest = s
                    .iter()
                    .enumerate()
                    .filter(|(k, _)| *k != coords::ROLL)
                    .map(|(_, v)| v.abs())
                    .fold(0.0, f64::max);
                (roll, rest)
            })
            .collect()
    };
    let sym = roll_mix(0.0);
    assert!(sym.iter().all(|&(r, o)| r < 1e-9 || o < 1e-9), "{sym:?}");
    assert_eq!(sym.iter().filter(|&&(_, o)| o < 1e-9).count(), 1);
    let slewed = roll_mix(30f64.to_radians());
    assert!(
        slewed.iter().any(|&(r, o)| r > 1e-3 && o > 1e-3),
        "{slewed:?}"
    );
}

fn edge_to_seat(bl: &BackhoeLoader, direction: Vec3, quantity: ResponseQuantity) -> PointFrf {
    PointFrf {
        force_at: bl.backhoe_edge,
        direction,
        response_at: bl.seat,
        axes: ResponseAxes::Frame,
        quantity,
    }
}

/// The seat's receptance at 0 Hz is the static compliance: a constant 20 N force at the
/// backhoe edge moves the nonlinear machine's static equilibrium, and the seat's displacement
/// (chassis axes at q*) per newton equals G(0) to 1e-4 of the largest axis. The static solve
/// (∂V/∂q = 0) sees the force as a very long, very soft spring: 0.01 N/m from the edge to an
/// anchor 10 km away along the force, stretched 2 km (its force changes by 1e-7 N over the
/// edge's motion, its stiffness adds 1e-8 of the machine's). The nonlinearity at 20 N is ~1e-5,
/// the equilibria are exact to ~1e-12. Slewed 30°, so all three axes respond.
#[test]
fn the_frf_at_zero_frequency_is_the_static_compliance() {
    let bl = backhoe_loader(30f64.to_radians()).unwrap();
    let q = bl.machine.static_equilibrium().unwrap();
    let dir = Vec3::new(0.6, -0.3, 0.74);
    let e = dir.scale(1.0 / dir.norm());
    let (f0, k_soft, reach) = (20.0, 0.01, 1e4);
    let mut frf = bl
        .machine
        .point_frf(&q, &edge_to_seat(&bl, dir, ResponseQuantity::Displacement))
        .unwrap();
    let mut g = [c64::new(0.0, 0.0); 3];
    frf.evaluate(0.0, &mut g).unwrap();
    let chain = bl.machine.system().chain();
    let (ef, ep) = (bl.backhoe_edge.frame, bl.backhoe_edge.point);
    let anchor = world_point(chain, &q, ef, ep) + e.scale(reach);
    let rope = PointSpring::new(
        "rope",
        Attachment::on_frame(ef, ep),
        Attachment::ground(anchor),
        k_soft,
        reach - f0 / k_soft,
    )
    .unwrap();
    let loaded = bl.machine.system().clone().with_element(rope).unwrap();
    let q_f = loaded.static_equilibrium(&q).unwrap().q;
    let mut ws = Workspace::new(chain);
    forward_kinematics(chain, &mut ws, &q).unwrap();
    let r = ws.world_t_frame(frames::CHASSIS).rotation;
    let (sf, sp) = (bl.seat.frame, bl.seat.point);
    let moved = world_point(chain, &q_f, sf, sp) - world_point(chain, &q, sf, sp);
    let per_newton = r.tr_mul_vec(moved).scale(1.0 / f0).to_array();
    let scale = per_newton.iter().map(|v| v.abs()).fold(0.0, f64::max);
    assert!(scale > 1e-8, "{per_newton:?}");
    for axis in 0..3 {
        assert!(g[axis].im.abs() < 1e-12 * scale);
        assert!(
            (g[axis].re - per_newton[axis]).abs() < 1e-4 * scale,
            "axis {axis}: G(0) = {} vs static {}",
            g[axis].re,
            per_newton[axis]
        );
    }
}

/// The complex amplitude of `y` at angular frequency `w` over whole periods (a least-squares
/// sine fit on a uniform grid of whole periods).
fn amplitude(ts: &[f64], ys: &[f64], w: f64) -> c64 {
    let n = ts.len() as f64;
    let (mut s, mut co) = (0.0, 0.0);
    for (t, y) in ts.iter().zip(ys) {
        s += y * (w * t).sin();
        co += y * (w * t).cos();
    }
    // y = a sin + b cos = Re(G F e^{iωt}) with G F = b − i a.
    c64::new(2.0 * co / n, -2.0 * s / n)
}

/// The seat's inertance against the nonlinear machine under a sinusoidal force
/// F(t) = F₀ sin ωt at the backhoe edge (F₀ = 50 N: nonlinearity ~1e-5), simulated from rest at
/// q* by RK4 at 128 steps a period, the seat's acceleration (chassis axes) fitted over 10 whole
/// periods after 16 of the slowest decay times: its complex amplitude equals F₀·G(iω) to 1e-3
/// of the largest axis (RK4's error ~1e-7; the transient left e⁻¹⁶).
#[test]
fn the_seat_frf_matches_a_sinusoidal_simulation() {
    let bl = backhoe_loader(30f64.to_radians()).unwrap();
    let q = bl.machine.static_equilibrium().unwrap();
    let damped = bl.machine.damped_modal_analysis(&q).unwrap();
    // The slowest decay time, 1/|Re s| of the pole nearest the imaginary axis.
    let tau = -1.0 / damped.max_real_part();
    let dir = Vec3::new(0.6, -0.3, 0.74);
    let e = dir.scale(1.0 / dir.norm());
    let mut frf = bl
        .machine
        .point_frf(&q, &edge_to_seat(&bl, dir, ResponseQuantity::Acceleration))
        .unwrap();
    let n = q.len();
    for f in [2.3, 6.1] {
        let w = 2.0 * PI * f;
        let f0 = 50.0;
        let loaded = bl
            .machine
            .with_point_force(
                "test_force",
                bl.backhoe_edge,
                ForceLaw::Function(Arc::new(move |t| e.scale(f0 * (w * t).sin()))),
            )
            .unwrap();
        let period = 1.0 / f;
        let h = period / 128.0;
        let settle = (16.0 * tau / period).ceil() * period;
        let t_end = settle + 10.0 * period;
        let mut x0 = vec![0.0; 2 * n];
        x0[..n].copy_from_slice(&q);
        let opts = IntegrateOptions {
            step: Some(h),
            max_steps: 10_000_000,
            output: Output::EveryStep,
            ..IntegrateOptions::default()
        };
        let sol = integrate(
            &mut loaded.ode(),
            &mut Rk4::new(2 * n),
            0.0,
            &x0,
            t_end,
            &opts,
        )
        .unwrap();
        let keep: Vec<usize> = (0..sol.len())
            .filter(|&i| {
                let t = sol.times()[i];
                t >= settle - 1e-9 && t <= t_end - 0.5 * h
            })
            .collect();
        assert_eq!(keep.len(), 1280);
        let ts: Vec<f64> = keep.iter().map(|&i| sol.times()[i]).collect();
        let states: Vec<f64> = keep
            .iter()
            .flat_map(|&i| sol.state(i).unwrap().to_vec())
            .collect();
        let traj = loaded
            .point_trajectory(&ts, &states, bl.seat.frame, bl.seat.point)
            .unwrap();
        let mut g = [c64::new(0.0, 0.0); 3];
        frf.evaluate(f, &mut g).unwrap();
        let scale = g.iter().map(|z| z.norm()).fold(0.0, f64::max) * f0;
        for (axis, gain) in g.iter().enumerate() {
            let ys: Vec<f64> = traj
                .iter()
                .map(|p| p.in_frame_axes().acceleration.to_array()[axis])
                .collect();
            let sim = amplitude(&ts, &ys, w);
            // F₀ sin ωt = Re(−i F₀ e^{iωt}): the complex amplitude is G·(−i F₀).
            let lin = gain * c64::new(0.0, -f0);
            assert!(
                (sim - lin).norm() < 1e-3 * scale,
                "{f} Hz axis {axis}: simulated {sim} vs F0 G = {lin}"
            );
        }
    }
}

/// The cylinders are sized as the model's documentation says: at the static equilibrium each
/// holds its load below a quarter of the 3CX's 227 bar relief pressure (the pressure is the
/// oil spring's force over the piston or annulus area; the force from the pin distance at q*,
/// measured by the public kinematics).
#[test]
fn the_cylinders_hold_the_machine_below_a_quarter_of_the_relief_pressure() {
    let bl = backhoe_loader(0.0).unwrap();
    let q = bl.machine.static_equilibrium().unwrap();
    let chain = bl.machine.system().chain();
    let mut count = 0;
    for e in bl.machine.system().elements() {
        let Element::Cylinder(c) = e else { continue };
        let end = |a: Attachment| world_point(chain, &q, a.frame.unwrap(), a.point);
        let l = (end(c.b()) - end(c.a())).norm();
        // Compressed (l < l0): pushes, the piston side carries it; stretched: the annulus.
        let force = c.stiffness() * (c.locked_length() - l);
        let area = if force > 0.0 {
            c.spec().piston_area()
        } else {
            c.spec().annulus_area()
        };
        let p = force.abs() / area;
        assert!(p < 227e5 / 4.0, "{}: {:.1} bar", c.name(), p / 1e5);
        assert!(p > 1e4, "{} carries no load", c.name());
        count += 1;
    }
    assert_eq!(count, 6);
}
