//! Exact matrix derivatives of a machine that is not the excavator (issue 17, item 1): a truck
//! crane on four outriggers, defined once as a [`SystemFamily`] through the public API, against
//! the fourth-order central differences of its assembled matrices.

use excavator_dynamics::elements::{Attachment, CylinderSpec, HydraulicCylinder};
use excavator_dynamics::machine::{Support, SupportedMachine};
use excavator_dynamics::prelude::*;
use excavator_dynamics::sensitivity::{
    eigen_sensitivities, matrix_derivatives, Configuration, ParametricModel, SystemFamily,
};
use excavator_dynamics::spatial::{rot_z, Scalar, Vec3};
use excavator_dynamics::system::{MechanicalSystem, StiffnessChoice};
use faer::Mat;

/// The crane's parameters, in this order.
const NAMES: [&str; 9] = [
    "chassis.mass",
    "boom.mass",
    "boom.length",
    "jib.length",
    "jib.com.x",
    "boom_cylinder.bore",
    "jib_cylinder.rod",
    "outrigger.stiffness",
    "bulk_modulus",
];
const VALUES: [f64; 9] = [8000.0, 1200.0, 6.0, 4.0, 2.0, 0.14, 0.07, 2e6, 1.5e9];
/// Boom raised 0.5 rad, jib folded down 0.8 rad (z is down).
const Q0: [f64; 5] = [0.0, 0.0, 0.0, 0.5, -0.8];

/// The crane of `examples/truck_crane.rs`, its numbers in any scalar: chassis heave, roll and
/// pitch on four levelled outriggers, a column slewed by 30°, a boom and a jib, each held by a
/// locked hydraulic cylinder.
struct Crane {
    names: Vec<String>,
    configuration: Configuration,
    stiffness: StiffnessChoice,
}

impl Crane {
    fn new(configuration: Configuration, stiffness: StiffnessChoice) -> Self {
        Crane {
            names: NAMES.iter().map(|s| s.to_string()).collect(),
            configuration,
            stiffness,
        }
    }
}

fn v3<T: Scalar>(x: f64, y: f64, z: f64) -> Vec3<T> {
    Vec3::new(T::from_f64(x), T::from_f64(y), T::from_f64(z))
}

/// A cylinder of bore `bore`, rod `rod`, stroke `stroke`, retracted pin distance `lmin`.
fn spec<T: Scalar>(bore: T, rod: T, stroke: f64, lmin: f64, bulk: T) -> CylinderSpec<T> {
    CylinderSpec {
        bore,
        rod_diameter: rod,
        stroke: T::from_f64(stroke),
        retracted_length: T::from_f64(lmin),
        dead_volume_piston: T::from_f64(1e-3),
        dead_volume_rod: T::from_f64(1e-3),
        bulk_modulus: bulk,
    }
}

impl SystemFamily for Crane {
    type Chain<T: Scalar> = SerialChain<T>;

    fn parameters(&self) -> &[String] {
        &self.names
    }

    fn system<T: Scalar>(&self, p: &[T]) -> Result<MechanicalSystem<SerialChain<T>, T>> {
        let c = T::from_f64;
        let [chassis, boom, boom_length, jib_length, jib_x, bore, rod, k, bulk] =
            [p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8]];
        let y = Vec3::unit_y();
        let chain = SerialChainBuilder::new()
            .supported_base(
                ["heave", "roll", "pitch"],
                RigidBody::cuboid(chassis, v3(0.0, 0.0, 0.0), c(6.0), c(2.4), c(1.2)),
            )
            .frame(
                "column",
                Transform::new(rot_z(c(30f64.to_radians())), v3(-1.0, 0.0, -0.6)),
                Joint::fixed(),
                RigidBody::cuboid(c(900.0), v3(0.0, 0.0, -0.7), c(1.0), c(1.0), c(1.5)),
            )
            .frame(
                "boom",
                Transform::from_translation(v3(0.0, 0.0, -1.5)),
                Joint::revolute(y),
                RigidBody::cuboid(
                    boom,
                    Vec3::new(boom_length * c(0.5), c(0.0), c(0.0)),
                    boom_length,
                    c(0.5),
                    c(0.5),
                ),
            )
            .frame(
                "jib",
                Transform::from_translation(Vec3::new(boom_length, c(0.0), c(0.0))),
                Joint::revolute(y),
                RigidBody::cuboid(
                    c(400.0),
                    Vec3::new(jib_x, c(0.0), c(0.0)),
                    jib_length,
                    c(0.3),
                    c(0.3),
                ),
            )
            .build()?;
        let chassis_frame = chain.frame_index("pitch")?;
        let pads = [(2.5, 1.8), (2.5, -1.8), (-2.5, 1.8), (-2.5, -1.8)];
        let supports = pads.iter().enumerate().map(|(i, &(px, py))| {
            Support::new(format!("outrigger_{i}"), chassis_frame, v3(px, py, 0.8), k)
        });
        let mut machine = SupportedMachine::new(chain, &Q0, supports)?;
        let cylinders = [
            (
                "boom_cylinder",
                spec(bore, c(0.09), 1.2, 1.6, bulk),
                Attachment::on_frame(3, v3(0.8, 0.0, -0.2)),
                Attachment::on_frame(4, v3(2.0, 0.0, 0.3)),
            ),
            (
                "jib_cylinder",
                spec(c(0.11), rod, 1.5, 3.0, bulk),
                Attachment::on_frame(4, v3(3.0, 0.0, -0.4)),
                Attachment::on_frame(5, Vec3::new(jib_length * c(0.2), c(0.0), c(-0.3))),
            ),
        ];
        for (name, spec, a, b) in cylinders {
            let x = machine.levelled_placements();
            let locked = (b.position_in(x) - a.position_in(x)).norm();
            machine.add_element(HydraulicCylinder::new(name, spec, a, b, locked)?)?;
        }
        Ok(machine.into_system())
    }

    fn reference_q(&self) -> &[f64] {
        &Q0
    }

    fn configuration(&self) -> &Configuration {
        &self.configuration
    }

    fn stiffness(&self) -> StiffnessChoice {
        self.stiffness
    }

    fn parameter_scale(&self, k: usize) -> f64 {
        VALUES[k].abs()
    }
}

fn max_abs(m: &Mat<f64>) -> f64 {
    (0..m.ncols())
        .flat_map(|c| (0..m.nrows()).map(move |r| (r, c)))
        .fold(0.0_f64, |a, (r, c)| a.max(m[(r, c)].abs()))
}

/// Exact against the fourth-order difference (η = 1e-3): truncation ~η⁴/30 of the
/// derivative's scale where the parameter varies on its own scale, more for the lengths that
/// move a locked cylinder (the oil stiffness varies on V₀/A ≈ 0.1 m, so (h/0.1 m)⁴/30 with
/// h = 6e-3 m is ~4e-7), rounding ~1e-13/η ≈ 1e-10: 1e-6 of the largest derivative entry, and a
/// floor of 1e-9 of the matrix per unit of the parameter's magnitude for derivatives that vanish.
fn compare(model: &Crane, label: &str) {
    let p = VALUES.to_vec();
    let exact = model.matrix_derivatives(&p, &Default::default()).unwrap();
    let fd = matrix_derivatives(model, &p, &Default::default()).unwrap();
    let (m, k) = model.matrices(&p).unwrap();
    for (i, name) in NAMES.iter().enumerate() {
        assert_eq!(exact[i].step, 0.0);
        for (what, e, f, x) in [
            ("dM", &exact[i].dm, &fd[i].dm, &m),
            ("dK", &exact[i].dk, &fd[i].dk, &k),
        ] {
            let mut worst = 0.0_f64;
            for c in 0..5 {
                for r in 0..5 {
                    worst = worst.max((e[(r, c)] - f[(r, c)]).abs());
                }
            }
            let tol = 1e-6 * max_abs(f) + 1e-9 * max_abs(x) / VALUES[i].abs();
            assert!(
                worst <= tol,
                "{label} {name} {what}: |exact - fd| = {worst:e} > {tol:e} (max |fd| {:e})",
                max_abs(f)
            );
        }
    }
}

#[test]
fn crane_exact_derivatives_match_differences() {
    compare(
        &Crane::new(Configuration::Locked, StiffnessChoice::Elastic),
        "locked, elastic",
    );
    compare(
        &Crane::new(Configuration::Equilibrium, StiffnessChoice::Full),
        "equilibrium, full",
    );
    compare(
        &Crane::new(
            Configuration::EquilibriumOffset(vec![0.001, 0.0, 0.002, -0.01, 0.01]),
            StiffnessChoice::Elastic,
        ),
        "equilibrium + offset, elastic",
    );
}

/// The family's matrices are those of the crane built in `f64` and analysed as a system, and
/// its eigenvalue sensitivities agree with central differences of its eigenvalues (h = 1e-5 of
/// each parameter: truncation ~1e-10 relative, rounding ~1e-13/1e-5 = 1e-8; 1e-5 relative as in
/// the excavator's tests).
#[test]
fn crane_eigenvalue_sensitivities_match_differences() {
    let model = Crane::new(Configuration::Equilibrium, StiffnessChoice::Full);
    let p = VALUES.to_vec();
    let system = model.system::<f64>(&p).unwrap();
    let q = system.static_equilibrium(&Q0).unwrap().q;
    let (m, k) = model.matrices(&p).unwrap();
    assert_eq!(
        max_abs(&(&m - system.chain().mass_matrix(&q).unwrap())),
        0.0
    );
    assert_eq!(max_abs(&(&k - system.rigidity_matrix(&q).unwrap())), 0.0);
    let s = eigen_sensitivities(&model, &p, &Default::default()).unwrap();
    let eig = |p: &[f64]| {
        let (m, k) = model.matrices(p).unwrap();
        let modal =
            excavator_dynamics::modal::ModalAnalysis::undamped(m.as_ref(), k.as_ref()).unwrap();
        modal
            .modes()
            .iter()
            .map(|m| m.omega_squared())
            .collect::<Vec<_>>()
    };
    for j in 0..p.len() {
        let h = 1e-5 * VALUES[j].abs();
        let mut pp = p.clone();
        pp[j] += h;
        let lp = eig(&pp);
        pp[j] -= 2.0 * h;
        let lm = eig(&pp);
        for i in 0..5 {
            let fd = (lp[i] - lm[i]) / (2.0 * h);
            let floor = 1e-6 * s.omega_squared(i).abs() / VALUES[j].abs();
            let err = (s.d_lambda(i, j) - fd).abs() / fd.abs().max(floor);
            assert!(
                err < 1e-5,
                "{}: mode {i}: {} vs {fd} ({err:e})",
                NAMES[j],
                s.d_lambda(i, j)
            );
        }
    }
}

/// Model updating runs on any family with its exact derivatives: eight of the crane's
/// parameters recovered from its own mass and stiffness matrices (noise-free targets, every entry of the
/// upper triangles) from a start 5 % off (further, the jib cylinder is out of its stroke at
/// the locked pose), within bounds of ½ and 2 times the truth. A
/// zero-residual problem: Levenberg–Marquardt converges quadratically, so 1e-8 relative (as the
/// excavator's fit, `tests/modal/fit.rs`) leaves room for the ~1e-13 accuracy of q* in the
/// targets.
#[test]
fn crane_parameters_are_recovered_by_model_updating() {
    use excavator_dynamics::updating::{update_model, Bounds, FitOptions, MatrixKind, Targets};
    let model = Crane::new(Configuration::Equilibrium, StiffnessChoice::Full);
    let truth = VALUES.to_vec();
    let (m, k) = model.matrices(&truth).unwrap();
    let mut targets = Targets::new();
    targets
        .matrix(MatrixKind::Mass, m.as_ref(), 5, 1.0, 0.01)
        .unwrap();
    targets
        .matrix(MatrixKind::Stiffness, k.as_ref(), 5, 1.0, 0.01)
        .unwrap();
    // The bulk modulus is held (its bounds within 1e-12 of the truth): M and K see the oil only
    // through E·A²/V per cylinder, so E and the two cylinders' sizes are not identifiable
    // together.
    let held = |i: usize| NAMES[i] == "bulk_modulus";
    let start: Vec<f64> = (0..truth.len())
        .map(|i| {
            let f = if held(i) {
                1.0
            } else if i % 2 == 0 {
                1.05
            } else {
                0.95
            };
            truth[i] * f
        })
        .collect();
    let bounds = Bounds::new(
        (0..truth.len())
            .map(|i| truth[i] * if held(i) { 1.0 - 1e-12 } else { 0.5 })
            .collect(),
        (0..truth.len())
            .map(|i| truth[i] * if held(i) { 1.0 + 1e-12 } else { 2.0 })
            .collect(),
    )
    .unwrap();
    let fit = update_model(&model, &targets, &start, &bounds, &FitOptions::default()).unwrap();
    for (i, (f, t)) in fit.values.iter().zip(&truth).enumerate() {
        assert!((f / t - 1.0).abs() < 1e-8, "{}: {f} vs {t}", NAMES[i]);
    }
}
