//! ns per call of the inertia matrix, the nonlinear effects and the forward dynamics on
//! kinematic trees: three robots imported from URDF (ur5, 6 DOF; panda, 9; the centaur-shaped
//! humanoid centauro, 39: four wheeled legs and a torso with two arms) and seeded random serial
//! chains of 6, 12, 24 and 48 DOF.
//!
//! Run: `cargo bench --bench trees -- --warm-up-time 1 --measurement-time 3`.
//! `scripts/bench_vs_pinocchio.sh` runs this bench and the Pinocchio anchor
//! (`scripts/pinocchio_bench.cpp`) on the same models and prints the ratios
//! (docs/performance.md, "Trees against Pinocchio"). With `TREES_BENCH_URDF_DIR=DIR` set, the
//! bench first writes each random chain as `DIR/serialN.urdf` (the crate's URDF export), so that
//! the anchor can load the very same chains.
//!
//! The URDFs are vendored with their licences: ur5 and panda under `tests/data/`, centauro
//! (geometry stripped) under `benches/data/`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use excavator_dynamics::prelude::*;
use excavator_dynamics::spatial::{rot_axis, Transform, Vec3};
use excavator_dynamics::{dynamics, urdf, Workspace};
use std::hint::black_box;

/// SplitMix64: a small seeded generator for the random chains and states.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let u = (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
        lo + (hi - lo) * u
    }

    fn unit_vector(&mut self) -> Vec3 {
        loop {
            let v = Vec3::new(
                self.uniform(-1.0, 1.0),
                self.uniform(-1.0, 1.0),
                self.uniform(-1.0, 1.0),
            );
            let n = v.norm();
            if n > 0.1 && n <= 1.0 {
                return v.scale(1.0 / n);
            }
        }
    }
}

/// A random serial chain of `n` revolute joints about coordinate axes (as most robots have them),
/// behind offsets with random rotations and translations, each carrying a random cuboid.
fn random_serial_chain(n: usize, seed: u64) -> SerialChain {
    let mut rng = Rng(seed);
    let mut b = SerialChain::builder();
    for i in 0..n {
        let axis = [Vec3::unit_x(), Vec3::unit_y(), Vec3::unit_z()][(rng.next_u64() % 3) as usize];
        let offset = Transform::new(
            rot_axis(
                rng.unit_vector(),
                rng.uniform(-std::f64::consts::PI, std::f64::consts::PI),
            ),
            Vec3::new(
                rng.uniform(-0.2, 0.2),
                rng.uniform(-0.2, 0.2),
                rng.uniform(0.05, 0.4),
            ),
        );
        let com = Vec3::new(
            rng.uniform(-0.1, 0.1),
            rng.uniform(-0.1, 0.1),
            rng.uniform(0.0, 0.2),
        );
        let body = RigidBody::cuboid(
            rng.uniform(0.5, 5.0),
            com,
            rng.uniform(0.05, 0.3),
            rng.uniform(0.05, 0.3),
            rng.uniform(0.05, 0.4),
        );
        b = b.frame(format!("joint{i}"), offset, Joint::revolute(axis), body);
    }
    b.build().expect("a valid random chain")
}

/// A random state: `q` in [-π, π], `q̇` in [-1, 1], `τ` in [-1, 1].
fn random_state(n: usize, seed: u64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut rng = Rng(seed);
    let pi = std::f64::consts::PI;
    let q = (0..n).map(|_| rng.uniform(-pi, pi)).collect();
    let qd = (0..n).map(|_| rng.uniform(-1.0, 1.0)).collect();
    let tau = (0..n).map(|_| rng.uniform(-1.0, 1.0)).collect();
    (q, qd, tau)
}

/// The models: (name, tree).
fn models() -> Vec<(String, KinematicTree)> {
    let root = env!("CARGO_MANIFEST_DIR");
    let mut models = Vec::new();
    for (name, file) in [
        ("ur5", "tests/data/ur5/ur5_robot.urdf"),
        ("panda", "tests/data/panda/panda.urdf"),
        ("centauro", "benches/data/centauro.urdf"),
    ] {
        let path = format!("{root}/{file}");
        let tree = urdf::from_file(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
        models.push((name.to_string(), tree));
    }
    let out_dir = std::env::var_os("TREES_BENCH_URDF_DIR");
    for n in [6, 12, 24, 48] {
        let name = format!("serial{n}");
        let chain = random_serial_chain(n, 1000 + n as u64);
        if let Some(dir) = &out_dir {
            let path = std::path::Path::new(dir).join(format!("{name}.urdf"));
            std::fs::write(&path, urdf::to_urdf(&chain, &name))
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        }
        models.push((name, chain.into_tree()));
    }
    models
}

fn bench(c: &mut Criterion) {
    let models = models();
    let states: Vec<_> = models
        .iter()
        .map(|(_, t)| random_state(t.dof(), 16))
        .collect();

    let mut g = c.benchmark_group("trees_mass_matrix");
    for ((name, tree), (q, _, _)) in models.iter().zip(&states) {
        let mut ws = Workspace::new(tree);
        g.bench_function(BenchmarkId::from_parameter(name), |b| {
            b.iter(|| dynamics::mass_matrix(tree, &mut ws, black_box(q)).unwrap())
        });
    }
    g.finish();

    let mut g = c.benchmark_group("trees_nonlinear_effects");
    for ((name, tree), (q, qd, _)) in models.iter().zip(&states) {
        let mut ws = Workspace::new(tree);
        g.bench_function(BenchmarkId::from_parameter(name), |b| {
            b.iter(|| {
                dynamics::nonlinear_effects(tree, &mut ws, black_box(q), black_box(qd)).unwrap()
            })
        });
    }
    g.finish();

    let mut g = c.benchmark_group("trees_forward_dynamics");
    for ((name, tree), (q, qd, tau)) in models.iter().zip(&states) {
        let mut ws = Workspace::new(tree);
        let mut qdd = vec![0.0; tree.dof()];
        g.bench_function(BenchmarkId::from_parameter(name), |b| {
            b.iter(|| {
                dynamics::forward_dynamics(
                    tree,
                    &mut ws,
                    black_box(q),
                    black_box(qd),
                    black_box(tau),
                    &mut qdd,
                )
                .unwrap();
                black_box(qdd[0])
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
