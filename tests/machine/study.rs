//! The sweeps of `study`: bit-identical on 1, 2 and 3 threads and across chunk-aligned splits,
//! failures kept in their rows, and every row equal to the single-pose analysis through the
//! public API (an independent path: `Excavator::new`, `static_equilibrium`, `mass_matrix`,
//! `rigidity_matrix`, `ModalAnalysis::undamped`).

use excavator_dynamics::prelude::*;
use excavator_dynamics::study::{
    linspace, monte_carlo, pose_map, Analyses, ItemAnalysis, ParameterSamples, PoseGrid, Sampling,
    Spread, SweepOptions, SweepResults, SEAT_BAND_HZ,
};
use excavator_dynamics::vibration::Weighting;
use std::sync::Mutex;

fn d(x: f64) -> f64 {
    x.to_radians()
}

/// A 3 × 4 boom × arm map around the paper's pose, two payloads: 24 items.
fn grid() -> PoseGrid {
    PoseGrid::new(
        vec![d(90.0)],
        linspace(d(-45.0), d(-25.0), 3),
        linspace(d(-95.0), d(-65.0), 4),
        vec![d(160.0)],
        vec![0.0, 1300.0],
    )
    .unwrap()
}

/// `threads` workers, chunks of `chunk_len`, warm starts on (the case whose results could
/// depend on the chunking).
fn options(threads: usize, chunk_len: usize) -> SweepOptions {
    SweepOptions {
        threads: Some(threads),
        chunk_len,
        warm_start: true,
    }
}

/// The bits of everything an item computed.
fn bits(r: &Result<ItemAnalysis>) -> Result<Vec<u64>> {
    let r = r.as_ref().map_err(Clone::clone)?;
    let mut v: Vec<u64> = r.q_star.iter().map(|x| x.to_bits()).collect();
    for m in [&r.mass, &r.rigidity] {
        for j in 0..m.ncols() {
            for i in 0..m.nrows() {
                v.push(m[(i, j)].to_bits());
            }
        }
    }
    if let Some(u) = &r.undamped {
        for mode in u.modes() {
            v.push(mode.omega_squared().to_bits());
            v.extend(mode.shape().iter().map(|x| x.to_bits()));
        }
    }
    if let Some(dm) = &r.damped {
        for p in dm.poles() {
            v.push(p.re.to_bits());
            v.push(p.im.to_bits());
        }
    }
    if let Some(s) = &r.seat {
        for e in &s.entries {
            v.push(e.frequency_hz.to_bits());
            v.push(u64::from(e.in_band));
        }
    }
    Ok(v)
}

fn all_bits(rows: &SweepResults) -> Vec<Result<Vec<u64>>> {
    rows.iter().map(bits).collect()
}

#[test]
fn one_and_many_threads_agree_bit_for_bit() {
    let base = ExcavatorParams::bth600();
    let g = grid();
    let a = Analyses::all();
    // Chunks of 5: 24 items in 5 chunks, the last one short, so the threads share them unevenly.
    let one = pose_map(&base, &g, &a, &options(1, 5), None).unwrap();
    assert!(one.iter().all(Result::is_ok));
    for threads in [2, 3] {
        let many = pose_map(&base, &g, &a, &options(threads, 5), None).unwrap();
        assert_eq!(all_bits(&one), all_bits(&many), "{threads} threads");
    }
    // The global pool (the default) too.
    let default = pose_map(
        &base,
        &g,
        &a,
        &SweepOptions {
            threads: None,
            ..options(1, 5)
        },
        None,
    )
    .unwrap();
    assert_eq!(all_bits(&one), all_bits(&default));
}

#[test]
fn monte_carlo_is_deterministic_and_splits_at_chunk_boundaries() {
    let base = ExcavatorParams::bth600();
    let spreads = Spread::standard_set(&base, 0.1);
    let samples = ParameterSamples::new(base, spreads, Sampling::LatinHypercube, 20, 2026).unwrap();
    let a = Analyses::default();
    let pose = Pose::paper();
    let whole = monte_carlo(&samples, pose, 0..20, &a, &options(1, 4), None).unwrap();
    let parallel = monte_carlo(&samples, pose, 0..20, &a, &options(2, 4), None).unwrap();
    assert_eq!(all_bits(&whole), all_bits(&parallel));
    // As a cluster runs it: ranges starting at multiples of the chunk length.
    let mut split = monte_carlo(&samples, pose, 0..8, &a, &options(2, 4), None).unwrap();
    split.extend(monte_carlo(&samples, pose, 8..20, &a, &options(1, 4), None).unwrap());
    assert_eq!(all_bits(&whole), all_bits(&split));
    // A misaligned range is refused rather than giving different warm starts.
    assert!(matches!(
        monte_carlo(&samples, pose, 3..20, &a, &options(1, 4), None),
        Err(Error::InvalidOption { .. })
    ));
    assert!(monte_carlo(&samples, pose, 0..21, &a, &options(1, 4), None).is_err());
    // Each sample equals its machine analysed through the public API: frequencies within 1e-9
    // relative (the two equilibria come from different starts, warm and locked, and agree to
    // Newton's tolerance, 1e-11 of the forces, which moves ω² by far less).
    for (i, row) in whole.iter().enumerate() {
        let ex = Excavator::new(samples.params(i).unwrap(), pose).unwrap();
        let q = ex.static_equilibrium().unwrap();
        let (m, k) = (ex.mass_matrix(&q).unwrap(), ex.rigidity_matrix(&q).unwrap());
        let reference = ModalAnalysis::undamped(m.as_ref(), k.as_ref()).unwrap();
        let got = row.as_ref().unwrap().frequencies_hz().unwrap();
        for (g, r) in got.iter().zip(reference.modes()) {
            let r = r.frequency().hz();
            assert!((g - r).abs() <= 1e-9 * r, "sample {i}: {g} vs {r}");
        }
    }
}

#[test]
fn failing_items_keep_their_errors_and_the_rest_finishes() {
    let base = ExcavatorParams::bth600();
    // Boom angles the boom cylinder cannot reach (±80° from the paper's -35°) and a payload
    // that tips the machine over the outstretched boom, among good items.
    let g = PoseGrid::new(
        vec![d(90.0)],
        vec![d(-35.0), d(45.0), d(-30.0)],
        vec![d(-80.0), d(-75.0)],
        vec![d(160.0)],
        vec![1300.0, 1.0e6],
    )
    .unwrap();
    let a = Analyses::default();
    let rows = pose_map(&base, &g, &a, &options(2, 3), None).unwrap();
    assert_eq!(rows.len(), 12);
    let mut unreachable = 0;
    let mut tipping = 0;
    for (i, row) in rows.iter().enumerate() {
        let item = g.item(i);
        // What the public constructor says about the same machine decides what the row must be.
        let direct = Excavator::new(item.params(&base), item.pose);
        match (row, &direct) {
            (Err(e), Err(f)) => {
                assert_eq!(e, f, "item {i}");
                match e {
                    Error::Unreachable { .. } => unreachable += 1,
                    Error::InvalidParameter { name, .. } if name == "supports" => tipping += 1,
                    other => panic!("item {i}: unexpected {other}"),
                }
            }
            (Ok(r), Ok(ex)) => {
                let q = ex.static_equilibrium().unwrap();
                for (a, b) in r.q_star.iter().zip(&q) {
                    assert!((a - b).abs() < 1e-9, "item {i}: {a} vs {b}");
                }
            }
            _ => panic!("item {i}: sweep {row:?} but direct {direct:?}"),
        }
        // An item after a failed one starts cold, as it would alone: equal bit for bit.
        if i > 0 && rows[i - 1].is_err() && i % 3 != 0 && row.is_ok() {
            let alone = pose_map(
                &base,
                &PoseGrid::single(item.pose, item.payload).unwrap(),
                &a,
                &options(1, 3),
                None,
            )
            .unwrap();
            assert_eq!(bits(row), bits(&alone[0]), "item {i}");
        }
    }
    // The machine is checked for tipping before the cylinders' reach (Excavator::new), so the
    // six 10^6 kg rows tip and the two +45° rows with the normal payload are unreachable.
    assert_eq!(unreachable, 2, "the +45° rows");
    assert_eq!(tipping, 6, "the 10^6 kg payloads tip the machine");
    assert_eq!(rows.iter().filter(|r| r.is_ok()).count(), 4);
}

#[test]
fn the_paper_pose_equals_the_single_pose_analysis() {
    let base = ExcavatorParams::bth600();
    let g = PoseGrid::single(Pose::paper(), base.payload.mass).unwrap();
    let a = Analyses {
        seat: Some(Default::default()),
        damped: true,
        ..Analyses::default()
    };
    let row = pose_map(&base, &g, &a, &SweepOptions::default(), None).unwrap();
    let r = row[0].as_ref().unwrap();
    // The same computation through the public API, item by item: equal bit for bit (a grid of
    // one starts from the locked pose, as static_equilibrium does).
    let ex = Excavator::bth600();
    let q = ex.static_equilibrium().unwrap();
    assert_eq!(r.q_star, q);
    assert_eq!(r.mass, ex.mass_matrix(&q).unwrap());
    assert_eq!(r.rigidity, ex.rigidity_matrix(&q).unwrap());
    let modal = ex.modal_analysis(&q, StiffnessChoice::Full).unwrap();
    let got = r.undamped.as_ref().unwrap();
    for (m, n) in got.modes().iter().zip(modal.modes()) {
        assert_eq!(m.omega_squared(), n.omega_squared());
        assert_eq!(m.shape(), n.shape());
    }
    let damped = ex.damped_modal_analysis(&q).unwrap();
    assert_eq!(r.damped.as_ref().unwrap().poles(), damped.poles());
    // The seat report: the resonance report's entries against the 4–8 Hz band.
    let report = ex.resonance_report(&q, Weighting::Wk).unwrap();
    let seat = r.seat.as_ref().unwrap();
    assert_eq!(seat.band_hz, SEAT_BAND_HZ);
    assert_eq!(seat.entries.len(), report.entries.len());
    for (s, e) in seat.entries.iter().zip(&report.entries) {
        assert_eq!(
            (s.label.as_str(), s.frequency_hz),
            (e.label.as_str(), e.frequency_hz)
        );
        assert_eq!(s.in_band, (4.0..=8.0).contains(&s.frequency_hz));
    }
    // Inside a warm-started map the paper's pose agrees to Newton's tolerance (1e-9 relative
    // on the frequencies, see the Monte Carlo test).
    let map = pose_map(
        &base,
        &PoseGrid::new(
            vec![d(90.0)],
            linspace(d(-45.0), d(-35.0), 3),
            vec![d(-80.0)],
            vec![d(160.0)],
            vec![base.payload.mass],
        )
        .unwrap(),
        &a,
        &SweepOptions {
            warm_start: true,
            ..SweepOptions::default()
        },
        None,
    )
    .unwrap();
    let warm = map[2].as_ref().unwrap();
    assert!(warm.equilibrium_iterations <= r.equilibrium_iterations);
    for (m, n) in warm.frequencies_hz().unwrap().iter().zip(modal.modes()) {
        let n = n.frequency().hz();
        assert!((m - n).abs() <= 1e-9 * n, "{m} vs {n}");
    }
}

#[test]
fn progress_counts_every_item_once_in_order() {
    let calls = Mutex::new(Vec::new());
    let progress = |done: usize, total: usize| calls.lock().unwrap().push((done, total));
    let rows = pose_map(
        &ExcavatorParams::bth600(),
        &grid(),
        &Analyses::default(),
        &options(2, 7),
        Some(&progress),
    )
    .unwrap();
    let calls = calls.into_inner().unwrap();
    // 24 items in chunks of 7: four calls, increasing, ending at (24, 24).
    assert_eq!(calls.len(), 4);
    assert!(calls.windows(2).all(|w| w[0].0 < w[1].0));
    assert_eq!(calls.last(), Some(&(24, 24)));
    assert!(calls.iter().all(|c| c.1 == rows.len()));
}

#[test]
fn bad_options_are_errors() {
    let base = ExcavatorParams::bth600();
    let g = grid();
    let a = Analyses::default();
    for (threads, chunk) in [(0, 4), (1, 0)] {
        assert!(matches!(
            pose_map(&base, &g, &a, &options(threads, chunk), None),
            Err(Error::InvalidOption { .. })
        ));
    }
    let mut bad = base.clone();
    bad.boom.mass = -1.0;
    assert!(pose_map(&bad, &g, &a, &SweepOptions::default(), None)
        .unwrap_err()
        .to_string()
        .contains("boom.mass"));
}

#[test]
fn wk_weights_the_seat_band_fully() {
    // The claim in SEAT_BAND_HZ's documentation: W_k >= 0.96 throughout 4–8 Hz, while it
    // has fallen below 0.8 at 3 Hz (W_k itself is checked against ISO 8041's table in
    // tests/modal/vibration.rs).
    for f in linspace(SEAT_BAND_HZ.0, SEAT_BAND_HZ.1, 41) {
        assert!(Weighting::Wk.magnitude(f) >= 0.96, "{f} Hz");
    }
    assert!(Weighting::Wk.magnitude(3.0) < 0.8);
}

#[test]
fn every_item_of_a_pose_map_equals_its_single_pose_analysis_bit_for_bit() {
    // The pose_map example's plane (boom -60..-10 deg, arm -120..-50 deg) on a 12 x 12 grid,
    // soft poses (sag above 0.1 rad) included: with the default (cold) starts each row is the
    // model built at its pose and analysed through the public API, to the last bit.
    let base = ExcavatorParams::bth600();
    let d = f64::to_radians;
    let g = PoseGrid::new(
        vec![d(90.0)],
        linspace(d(-60.0), d(-10.0), 12),
        linspace(d(-120.0), d(-50.0), 12),
        vec![d(160.0)],
        vec![base.payload.mass],
    )
    .unwrap();
    let rows = pose_map(&base, &g, &Analyses::all(), &SweepOptions::default(), None).unwrap();
    let mut soft = 0;
    for (i, row) in rows.iter().enumerate() {
        let item = g.item(i);
        let Ok(ex) = Excavator::new(item.params(&base), item.pose) else {
            assert!(row.is_err(), "item {i}");
            continue;
        };
        let eq = ex.static_equilibrium_report();
        let (Ok(eq), Ok(r)) = (eq, row) else {
            assert!(row.is_err(), "item {i}");
            continue;
        };
        if eq.largest_displacement().unwrap().1.abs() > 0.1 {
            soft += 1;
        }
        assert_eq!(r.q_star, eq.q, "item {i}");
        assert_eq!(r.equilibrium_iterations, eq.iterations, "item {i}");
        assert_eq!(r.mass, ex.mass_matrix(&eq.q).unwrap(), "item {i}");
        assert_eq!(r.rigidity, ex.rigidity_matrix(&eq.q).unwrap(), "item {i}");
        let modal = ModalAnalysis::undamped(r.mass.as_ref(), r.rigidity.as_ref()).unwrap();
        assert_eq!(r.undamped.as_ref().unwrap(), &modal, "item {i}");
        assert_eq!(
            r.damped.as_ref().unwrap(),
            &ex.damped_modal_analysis(&eq.q).unwrap(),
            "item {i}"
        );
    }
    assert!(
        soft > 10,
        "only {soft} soft poses: the grid should include them"
    );
}

#[test]
fn the_elastic_choice_gives_the_papers_b_and_keeps_the_full_b_for_the_seat() {
    // Analyses with the paper's B (elastic only): each row's B and undamped modes are those of
    // `elastic_rigidity_matrix` at its equilibrium, while the damped poles and the seat report
    // stay on the full B (as with the default), bit for bit against the single-pose API.
    let base = ExcavatorParams::bth600();
    let d = f64::to_radians;
    let g = PoseGrid::new(
        vec![d(90.0)],
        linspace(d(-40.0), d(-30.0), 3),
        vec![d(-80.0)],
        vec![d(160.0)],
        vec![base.payload.mass],
    )
    .unwrap();
    let analyses = Analyses {
        stiffness: StiffnessChoice::Elastic,
        ..Analyses::all()
    };
    let rows = pose_map(&base, &g, &analyses, &SweepOptions::default(), None).unwrap();
    for (i, row) in rows.iter().enumerate() {
        let r = row.as_ref().unwrap();
        let item = g.item(i);
        let ex = Excavator::new(item.params(&base), item.pose).unwrap();
        let q = ex.static_equilibrium().unwrap();
        assert_eq!(r.q_star, q);
        let (a, be) = (
            ex.mass_matrix(&q).unwrap(),
            ex.elastic_rigidity_matrix(&q).unwrap(),
        );
        assert_eq!(r.rigidity, be);
        assert_eq!(
            r.undamped.as_ref().unwrap(),
            &ModalAnalysis::undamped(a.as_ref(), be.as_ref()).unwrap()
        );
        assert_eq!(
            r.damped.as_ref().unwrap(),
            &ex.damped_modal_analysis(&q).unwrap()
        );
        let full =
            ModalAnalysis::undamped(a.as_ref(), ex.rigidity_matrix(&q).unwrap().as_ref()).unwrap();
        let seat = r.seat.as_ref().unwrap();
        let want: Vec<f64> = full
            .modes()
            .iter()
            .filter(|m| !m.frequency().is_divergent())
            .map(|m| m.frequency().hz())
            .collect();
        let got: Vec<f64> = seat.entries.iter().map(|e| e.frequency_hz).collect();
        assert_eq!(got, want);
    }
}
