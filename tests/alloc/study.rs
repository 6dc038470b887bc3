//! Proves that a pose map's per-item work allocates nothing beyond the row it returns: the
//! allocation-free static equilibrium, moving a model to a pose, the in-place modal analyses
//! and resonance report, and (through the public sweep) exactly the row's own buffers per item.
//! A counting global allocator (the count is per thread, and a sweep on one thread runs on the
//! calling thread).

use excavator_dynamics::modal::{
    DampedEigen, DampedModalAnalysis, GeneralizedEigen, ModalAnalysis,
};
use excavator_dynamics::prelude::*;
use excavator_dynamics::study::{linspace, pose_map, Analyses, PoseGrid, SweepOptions};
use excavator_dynamics::vibration::{ResonanceReport, Weighting};

use crate::counting_allocator::allocations_during as count;

/// `n` boom angles × 2 arm angles around the paper's pose (where every equilibrium is
/// found), at its bucket angle and slew.
fn grid(n: usize) -> PoseGrid {
    PoseGrid::new(
        vec![90f64.to_radians()],
        linspace((-40f64).to_radians(), (-30f64).to_radians(), n),
        linspace((-85f64).to_radians(), (-75f64).to_radians(), 2),
        vec![160f64.to_radians()],
        vec![1300.0],
    )
    .unwrap()
}

#[test]
fn a_pose_maps_items_allocate_only_their_rows() {
    // The counter works: building a model allocates.
    assert!(count(|| drop(Excavator::bth600())) > 0);

    // The equilibrium on its workspace, moving the model between poses, and the analyses
    // into their earlier results.
    let mut ex = Excavator::bth600();
    let payload = ex.params().payload;
    let opts = EquilibriumOptions::default();
    let mut eq = ex.system().equilibrium_workspace();
    let mut gevd = GeneralizedEigen::new(6);
    let mut deig = DampedEigen::new(6);
    let q0 = ex.locked_q();
    ex.system()
        .static_equilibrium_in(&mut eq, &q0, &opts)
        .unwrap();
    let q = eq.q().to_vec();
    let (a, b, c) = (
        ex.mass_matrix(&q).unwrap(),
        ex.rigidity_matrix(&q).unwrap(),
        ex.damping_matrix(&q).unwrap(),
    );
    let mut modal = ModalAnalysis::undamped_with(&mut gevd, a.as_ref(), b.as_ref()).unwrap();
    let mut damped =
        DampedModalAnalysis::with_workspace(&mut deig, a.as_ref(), c.as_ref(), b.as_ref()).unwrap();
    let labels = ["1 phi", "2 z_c", "3 theta", "4 alpha", "5 beta", "6 gamma"];
    let entries: Vec<(&str, f64)> = labels
        .iter()
        .zip(modal.modes())
        .map(|(l, m)| (*l, m.frequency().hz()))
        .collect();
    let mut report = ResonanceReport::with_band(&entries, Weighting::Wk, (4.0, 8.0)).unwrap();
    let poses = [
        Pose::from_degrees(90.0, -30.0, -90.0, 160.0),
        Pose::from_degrees(45.0, -40.0, -75.0, 150.0),
        Pose::paper(),
    ];
    let n = count(|| {
        for _ in 0..20 {
            for pose in poses {
                ex.set_pose_and_payload(pose, payload).unwrap();
                let q0 = ex.locked_q();
                ex.system()
                    .static_equilibrium_in(&mut eq, &q0, &opts)
                    .unwrap();
                modal
                    .undamped_into(&mut gevd, a.as_ref(), eq.rigidity_matrix())
                    .unwrap();
                damped
                    .compute_into(&mut deig, a.as_ref(), c.as_ref(), b.as_ref())
                    .unwrap();
                report
                    .fill(entries.iter().copied(), Weighting::Wk, (4.0, 8.0))
                    .unwrap();
            }
        }
    });
    assert_eq!(n, 0, "{n} allocations in the per-pose work");

    // Through the sweep: twice the items cost exactly the extra rows' own buffers (what a
    // clone of each row allocates), whatever the analyses.
    let base = ExcavatorParams::bth600();
    let one_chunk = SweepOptions {
        threads: Some(1),
        chunk_len: 1000,
        ..SweepOptions::default()
    };
    for analyses in [Analyses::default(), Analyses::all()] {
        let run = |n: usize| {
            let g = grid(n);
            let mut rows = Vec::new();
            let allocations = count(|| {
                rows = pose_map(&base, &g, &analyses, &one_chunk, None).unwrap();
            });
            assert!(rows.iter().all(|r| r.is_ok()));
            (allocations, rows)
        };
        let (small, _) = run(8);
        let (large, rows) = run(24);
        let row = rows[0].as_ref().unwrap();
        let per_row = count(|| drop(row.clone()));
        assert!(per_row > 0);
        assert_eq!(
            large - small,
            (48 - 16) * per_row,
            "{analyses:?}: {} allocations per extra item, a row has {per_row}",
            (large - small) as f64 / 32.0
        );
        // In chunks of 4 the thread keeps its model and buffers from chunk to chunk: the 48
        // items cost their rows and a result vector per chunk more than in one chunk (and not a
        // model's and a worker's buffers, hundreds of allocations, per chunk).
        let small_chunks = SweepOptions {
            chunk_len: 4,
            ..one_chunk
        };
        let g = grid(24);
        let chunked = count(|| {
            let rows = pose_map(&base, &g, &analyses, &small_chunks, None).unwrap();
            assert!(rows.iter().all(|r| r.is_ok()));
        });
        let rebuild = count(|| drop(Excavator::bth600()));
        assert!(
            chunked <= large + 12,
            "{analyses:?}: {chunked} allocations in 12 chunks, {large} in one \
             (a model alone takes {rebuild})"
        );
    }
}
