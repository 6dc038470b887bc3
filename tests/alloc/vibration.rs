//! The vibration inner loops allocate nothing: filtering caller slices, the running r.m.s.,
//! MTVV and the exposure metrics are counted with a global allocator.

use excavator_dynamics::vibration::*;
use std::hint::black_box;

use crate::counting_allocator::allocations_during;

#[test]
fn filtering_and_metrics_allocate_nothing() {
    let fs = 1600.0;
    let x: Vec<f64> = (0..16_000)
        .map(|i| (i as f64 * 0.05).sin() + 0.3 * (i as f64 * 0.71).cos())
        .collect();
    let mut y = vec![0.0; x.len()];
    let mut rr = vec![0.0; x.len()];
    let mut buf = x.clone();
    // Sole test in this binary: no other thread allocates while counting.
    let n = allocations_during(|| {
        let mut filter = WeightingFilter::new(Weighting::Wk, fs).unwrap();
        filter.process(&x, &mut y).unwrap();
        filter.reset();
        filter.process_in_place(&mut buf).unwrap();
        let s = Signal::with_rate(&y, fs).unwrap();
        running_rms(&s, RUNNING_RMS_TAU, &mut rr).unwrap();
        let _ = mtvv(&s, RUNNING_RMS_TAU).unwrap();
        let e = AxisExposure::from_weighted(&s).unwrap();
        let mut scratch = std::mem::take(&mut rr);
        let z = AxisExposure::from_unweighted(
            &Signal::with_rate(&x, fs).unwrap(),
            Weighting::Wk,
            &mut scratch,
        )
        .unwrap();
        rr = scratch;
        let t = TriaxialExposure { x: e, y: e, z };
        let _ = t.daily(&AxisFactors::HEALTH, 4.0 * 3600.0).unwrap();
    });
    assert_eq!(n, 0, "{n} allocations");
    // The counter itself works.
    assert!(allocations_during(|| drop(black_box(vec![1u8; 16]))) > 0);
    assert_eq!(y, buf);
    assert!(rr.iter().any(|v| *v > 0.0));
}
