//! The modal assurance criterion and mode pairing.

/// The modal assurance criterion
/// $\mathrm{MAC}(a, b) = (a^\mathsf{T}b)^2 / \big((a^\mathsf{T}a)(b^\mathsf{T}b)\big) \in \lbrack 0, 1\rbrack$:
/// 1 for parallel shapes (whatever their scale and sign), 0 for orthogonal ones; 0 if either
/// shape is zero or the lengths differ, or a shape is not finite. Evaluated on the shapes
/// divided by their norms (formed without overflow), so shapes of any magnitude give the same
/// MAC as at unit scale.
pub fn mac(a: &[f64], b: &[f64]) -> f64 {
    if a.len() != b.len() {
        return 0.0;
    }
    let (na, nb) = (crate::linalg::norm2(a), crate::linalg::norm2(b));
    if !(na > 0.0 && nb > 0.0 && na.is_finite() && nb.is_finite()) {
        return 0.0;
    }
    let ab: f64 = a.iter().zip(b).map(|(x, y)| (x / na) * (y / nb)).sum();
    (ab * ab).min(1.0)
}

/// The index of the shape in `shapes` with the largest MAC against `target`, and that MAC.
pub fn best_match<'a, I: IntoIterator<Item = &'a [f64]>>(
    target: &[f64],
    shapes: I,
) -> (usize, f64) {
    let mut best = (0, -1.0);
    for (i, s) in shapes.into_iter().enumerate() {
        let v = mac(target, s);
        if v > best.1 {
            best = (i, v);
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mac_is_one_for_parallel_and_zero_for_orthogonal_shapes() {
        // Closed forms: parallel (any sign/scale) → 1; orthogonal → 0; 45° → cos² = 1/2.
        assert!((mac(&[1.0, 2.0, -1.0], &[-3.0, -6.0, 3.0]) - 1.0).abs() < 1e-15);
        assert_eq!(mac(&[1.0, 0.0], &[0.0, 5.0]), 0.0);
        assert!((mac(&[1.0, 0.0], &[1.0, 1.0]) - 0.5).abs() < 1e-15);
        assert_eq!(mac(&[0.0, 0.0], &[1.0, 1.0]), 0.0);
        assert_eq!(mac(&[1.0], &[1.0, 1.0]), 0.0);
        let shapes: [&[f64]; 3] = [&[1.0, 0.0, 0.0], &[0.0, 1.0, 0.1], &[0.0, 0.1, -1.0]];
        assert_eq!(best_match(&[0.0, 0.2, -2.0], shapes).0, 2);
    }
}
