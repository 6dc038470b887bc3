//! The public surface of `shared/API.md`, called exactly as downstream code calls it, with the
//! properties each call promises checked against independent facts (symmetry, definiteness,
//! Hessian identities, the URDF joint order), not against stored outputs.

use excavator_dynamics::modal::{Frequency, ModalAnalysis};
use excavator_dynamics::prelude::*;
use excavator_dynamics::vibration::Weighting;
use faer::{Mat, MatRef};

const NAMES: [&str; 6] = ["z_c", "phi", "theta", "alpha", "beta", "gamma"];

fn max_asymmetry(m: MatRef<'_, f64>) -> f64 {
    let mut worst = 0.0_f64;
    for i in 0..m.nrows() {
        for j in 0..m.ncols() {
            worst = worst.max((m[(i, j)] - m[(j, i)]).abs());
        }
    }
    worst
}

#[test]
fn api_md_walkthrough() -> Result<()> {
    let params: ExcavatorParams = ExcavatorParams::bth600();
    let pose: Pose = Pose::paper();
    let deg = std::f64::consts::PI / 180.0;
    // The paper's pose: psi = 90°, alpha0 = -35°, beta0 = -80°, gamma0 = 160°.
    let ex: Excavator = Excavator::new(params, pose)?;
    let same: Excavator = Excavator::bth600();
    assert_eq!(ex.dof(), 6);
    assert_eq!(same.dof(), 6);
    let locked = ex.locked_q();
    for (got, want) in locked[3..]
        .iter()
        .zip([-35.0 * deg, -80.0 * deg, 160.0 * deg])
    {
        assert!((got - want).abs() < 1e-12);
    }

    let q: Vec<f64> = ex.static_equilibrium()?;
    assert_eq!(q, same.static_equilibrium()?);
    let qd = [0.01, -0.02, 0.015, 0.1, -0.05, 0.2];

    let a: Mat<f64> = ex.mass_matrix(&q)?;
    assert_eq!((a.nrows(), a.ncols()), (6, 6));
    assert!(max_asymmetry(a.as_ref()) <= 1e-12 * a[(0, 0)]);
    assert!(a.llt(faer::Side::Lower).is_ok(), "A(q*) must be SPD");

    // nonlinear_effects = Coriolis + centrifugal + gravity of the rigid bodies: at rest it is
    // the gravity force, which is the negative of the gravity load ∂V_g/∂q — independent check:
    // the work of gravity over a small displacement (central difference of V_g).
    let h: Vec<f64> = ex.nonlinear_effects(&q, &qd)?;
    assert_eq!(h.len(), 6);
    assert!(h.iter().all(|v| v.is_finite()));
    let g = ex.nonlinear_effects(&q, &[0.0; 6])?;
    let mut dws = Workspace::new(&ex);
    for k in 0..6 {
        // Central difference, step 1e-6: truncation O(h²·V''') ≈ 1e-12·|V|, far below 1e-6·|g|.
        let step = 1e-6;
        let (mut qp, mut qm) = (q.clone(), q.clone());
        qp[k] += step;
        qm[k] -= step;
        let fd = (excavator_dynamics::dynamics::gravity_potential(&ex, &mut dws, &qp)?
            - excavator_dynamics::dynamics::gravity_potential(&ex, &mut dws, &qm)?)
            / (2.0 * step);
        let tol = 1e-6 * g.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        assert!(
            (g[k] - fd).abs() <= tol,
            "g[{k}] = {} vs dV_g/dq = {fd}",
            g[k]
        );
    }

    let b: Mat<f64> = ex.rigidity_matrix(&q)?;
    let b_el: Mat<f64> = ex.elastic_rigidity_matrix(&q)?;
    assert!(max_asymmetry(b.as_ref()) <= 1e-9 * b[(0, 0)]);
    assert!(max_asymmetry(b_el.as_ref()) <= 1e-9 * b_el[(0, 0)]);
    // The paper's B (eq. 6): no elastic coupling between the base block and the manipulator.
    for i in 0..3 {
        for j in 3..6 {
            assert!(b_el[(i, j)].abs() <= 1e-9 * b_el[(0, 0)], "B_el[{i}][{j}]");
        }
    }

    let mut ws = ex.workspace();
    let mut qdd = [0.0; 6];
    ex.acceleration(&mut ws, 0.0, &q, &[0.0; 6], &mut qdd)?;
    // At the static equilibrium, at rest, with no external force: no acceleration.
    let scale = 9.81;
    assert!(qdd.iter().all(|v| v.abs() < 1e-6 * scale), "{qdd:?}");
    ex.acceleration(&mut ws, 0.0, &q, &qd, &mut qdd)?;
    assert!(qdd.iter().all(|v| v.is_finite()));

    let urdf: String = ex.to_urdf();
    let doc = roxmltree::Document::parse(&urdf).expect("valid XML");
    let moving: Vec<&str> = doc
        .descendants()
        .filter(|n| n.has_tag_name("joint") && n.attribute("type") != Some("fixed"))
        .map(|n| n.attribute("name").unwrap_or(""))
        .collect();
    assert_eq!(moving, NAMES, "one joint per coordinate, in q order");
    assert!(doc
        .descendants()
        .any(|n| n.has_tag_name("joint") && n.attribute("type") == Some("fixed")));

    let modal = ModalAnalysis::undamped(a.as_ref(), b.as_ref())?;
    let mut last = f64::NEG_INFINITY;
    for mode in modal.modes() {
        assert!(mode.omega_squared() >= last, "sorted ascending");
        last = mode.omega_squared();
        match mode.frequency() {
            Frequency::Oscillatory { rad_s } => {
                assert!((rad_s * rad_s - mode.omega_squared()).abs() <= 1e-9 * last.abs())
            }
            Frequency::Divergent { rad_s } => {
                assert!((rad_s * rad_s + mode.omega_squared()).abs() <= 1e-9 * last.abs())
            }
        }
        let v = mode.shape();
        let norm: f64 = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        assert!((norm - 1.0).abs() < 1e-12);
        let big = v
            .iter()
            .copied()
            .fold(0.0_f64, |m, x| if x.abs() > m.abs() { x } else { m });
        assert!(big > 0.0, "largest |component| positive");
    }

    let c = ex.damping_matrix(&q)?;
    let damped = ModalAnalysis::damped(a.as_ref(), c.as_ref(), b.as_ref())?;
    assert!(damped.is_stable());

    // ISO 2631-1 weightings: Wk peaks near 1 in 4–8 Hz, Wd falls above 2 Hz.
    assert!(Weighting::Wk.magnitude(6.3) > 0.9);
    assert!(Weighting::Wd.magnitude(10.0) < 0.3);

    // Stiff integration: any OdeSystem, its Jacobian by finite differences. The excavator's own
    // adapter over 0.05 s from the displaced equilibrium agrees with Dopri5 at a tight
    // tolerance (an independent method) to the looser tolerance of the Radau run.
    use excavator_dynamics::ode::{integrate, AdaptiveOptions, Dopri5, IntegrateOptions, Radau5};
    let mut sys = ex.ode();
    let dim = 12;
    let mut x0 = vec![0.0; dim];
    x0[..6].copy_from_slice(&q);
    x0[0] += 1e-3;
    let (t0, t_end) = (0.0, 0.05);
    let mut radau = Radau5::new(
        dim,
        AdaptiveOptions {
            rtol: 1e-8,
            atol: 1e-10,
            ..AdaptiveOptions::default()
        },
    )?;
    let sol = integrate(
        &mut sys,
        &mut radau,
        t0,
        &x0,
        t_end,
        &IntegrateOptions::default(),
    )?;
    let stats = sol.stats();
    assert!(stats.accepted > 0 && stats.jacobian_evaluations > 0 && stats.lu_decompositions > 0);
    let mut dp = Dopri5::new(dim, AdaptiveOptions::with_tolerances(1e-12, 1e-14))?;
    let reference = integrate(
        &mut sys,
        &mut dp,
        t0,
        &x0,
        t_end,
        &IntegrateOptions::default(),
    )?;
    for (a, b) in sol.final_state().iter().zip(reference.final_state()) {
        assert!(
            (a - b).abs() <= 10.0 * (1e-8 * b.abs() + 1e-10),
            "{a} vs {b}"
        );
    }
    Ok(())
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let ex = Excavator::bth600();
    assert!(ex.mass_matrix(&[0.0; 5]).is_err());
    assert!(ex
        .mass_matrix(&[f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0])
        .is_err());
    assert!(ex
        .nonlinear_effects(&[0.0; 6], &[f64::INFINITY; 6])
        .is_err());
    assert!(ex.rigidity_matrix(&[0.0; 7]).is_err());
    let mut ws = ex.workspace();
    let mut qdd = [0.0; 6];
    assert!(ex
        .acceleration(&mut ws, 0.0, &[0.0; 6], &[0.0; 5], &mut qdd)
        .is_err());
    let mut p = ExcavatorParams::bth600();
    let rejected = p.set("boom.mass", -1.0).is_err() || Excavator::new(p, Pose::paper()).is_err();
    assert!(rejected, "a negative boom mass must be refused");
    let m = Mat::<f64>::identity(2, 2);
    let k = Mat::<f64>::identity(3, 3);
    assert!(ModalAnalysis::undamped(m.as_ref(), k.as_ref()).is_err());
}

/// The prelude's `Result` does not take a downstream crate's two-argument `Result` away: a
/// program's own `Result<bool, String>` compiles next to `use excavator_dynamics::prelude::*`.
#[test]
fn the_preludes_result_leaves_two_argument_results_alone() {
    fn parse(flag: &str) -> Result<bool, String> {
        match flag {
            "on" => Ok(true),
            "off" => Ok(false),
            other => Err(format!("not a flag: {other}")),
        }
    }
    fn crate_call() -> Result<usize> {
        Ok(Excavator::bth600().dof())
    }
    assert_eq!(parse("on"), Ok(true));
    assert!(parse("x").is_err());
    assert_eq!(crate_call().unwrap(), 6);
}

/// The prelude exports what the excavator's and the system's own methods return, so a program
/// can name the types of its results (the workspace of `ex.workspace()` among them).
#[test]
fn the_prelude_names_the_types_its_methods_return() -> Result<()> {
    let ex = Excavator::bth600();
    let q = ex.static_equilibrium()?;
    let _ws: SystemWorkspace = ex.workspace();
    let _eq: EquilibriumWorkspace = ex.system().equilibrium_workspace();
    let _lin: LinearModel = ex.linearize(&q, StiffnessChoice::Full)?;
    let _damped: DampedModalAnalysis = ex.damped_modal_analysis(&q)?;
    let _report: ResonanceReport = ex.resonance_report(&q, Weighting::Wk)?;
    Ok(())
}

/// The prelude names the types that the methods of its items return: the modes of a modal
/// analysis, the poles of a damped one, the builders, the seat's motion and its FRF solver.
#[test]
fn the_prelude_names_the_results_of_its_items_methods() -> Result<()> {
    let ex = Excavator::bth600();
    let q = ex.static_equilibrium()?;
    let modal = ex.modal_analysis(&q, StiffnessChoice::Full)?;
    let _modes: &[Mode] = modal.modes();
    let damped = ex.damped_modal_analysis(&q)?;
    let _poles: Vec<Pole> = damped.poles();
    let _damped_modes: &[DampedMode] = damped.modes();
    let _builder: SerialChainBuilder = SerialChain::builder();
    let _tree_builder: KinematicTreeBuilder = KinematicTree::builder();
    let _method: ForwardMethod = Workspace::new(&ex).forward_method();
    Ok(())
}

/// The chain layer describes the machine and nothing else (issue 17, item 3): no file of
/// `src/chain` imports from `dynamics` or `urdf`; the conveniences on a chain are the
/// extension traits `ChainDynamics` and `ToUrdf`, which the prelude brings.
#[test]
fn the_chain_layer_depends_on_neither_dynamics_nor_urdf() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src/chain");
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        for (i, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            for layer in [
                "crate::dynamics",
                "crate::urdf",
                "crate::workspace",
                "crate::Workspace",
            ] {
                assert!(
                    !code.contains(layer),
                    "{}:{}: the chain layer uses {layer}: {line}",
                    path.display(),
                    i + 1
                );
            }
        }
    }
    // The conveniences still read as methods of any chain through the prelude.
    let chain = excavator_dynamics::test_models::excavator_like();
    let q = [0.0; 6];
    assert_eq!(chain.mass_matrix(&q).unwrap().nrows(), 6);
    assert_eq!(chain.nonlinear_effects(&q, &q).unwrap().len(), 6);
    assert!(chain.to_urdf().contains(r#"<robot name="chain">"#));
    assert!(Excavator::bth600()
        .to_urdf()
        .contains(r#"<robot name="bth600">"#));
}
