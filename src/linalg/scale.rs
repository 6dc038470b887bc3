//! Exact scaling by powers of two and an overflow-free Euclidean norm.
//!
//! Multiplying by $2^e$ changes only the exponent of a double, so it is exact unless the result
//! leaves the normal range: the eigen-solver balances its matrices this way and undoes it on
//! the results without adding a rounding error.

/// $\lfloor \log_2 |x| \rfloor$ for a finite non-zero `x` (subnormals included); 0 for 0 and
/// non-finite values.
pub(crate) fn exponent(x: f64) -> i32 {
    if x == 0.0 || !x.is_finite() {
        return 0;
    }
    let bits = x.abs().to_bits();
    let biased = (bits >> 52) as i32;
    if biased == 0 {
        // Subnormal: x = mantissa · 2⁻¹⁰⁷⁴, the mantissa's top bit is at 63 − leading_zeros.
        (63 - bits.leading_zeros() as i32) - 1074
    } else {
        biased - 1023
    }
}

/// $2^e$ for $-1022 \le e \le 1023$ (a normal double), exactly.
fn pow2(e: i32) -> f64 {
    debug_assert!((-1022..=1023).contains(&e));
    f64::from_bits(((e + 1023) as u64) << 52)
}

/// $x \cdot 2^e$ for any `e`: exact unless the result overflows (±∞) or is subnormal (rounded
/// once more). The steps of at most $2^{\pm 1000}$ all go the same way, so no step overflows
/// or underflows unless the result does.
pub(crate) fn scale_pow2(mut x: f64, mut e: i32) -> f64 {
    while e > 1000 {
        x *= pow2(1000);
        e -= 1000;
    }
    while e < -1000 {
        x *= pow2(-1000);
        e += 1000;
    }
    x * pow2(e)
}

/// A running $\sum x_i^2$ kept as $\text{scale}^2 \cdot \text{ssq}$ (LAPACK's `dlassq`), so that
/// neither the squares of huge entries overflow nor those of tiny ones underflow.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SumOfSquares {
    scale: f64,
    ssq: f64,
    nan: bool,
}

impl SumOfSquares {
    /// The empty sum.
    pub(crate) fn new() -> Self {
        SumOfSquares {
            scale: 0.0,
            ssq: 1.0,
            nan: false,
        }
    }

    /// Adds $x^2$.
    pub(crate) fn add(&mut self, x: f64) {
        let a = x.abs();
        if a.is_nan() {
            self.nan = true;
        } else if a > self.scale {
            if self.scale > 0.0 && a.is_finite() {
                let r = self.scale / a;
                self.ssq = 1.0 + self.ssq * r * r;
            } else {
                self.ssq = 1.0;
            }
            self.scale = a;
        } else if a > 0.0 && a.is_finite() {
            let r = a / self.scale;
            self.ssq += r * r;
        }
    }

    /// $\sqrt{\sum x_i^2}$: ∞ only if it exceeds `f64::MAX` (or an entry was ∞), NaN if an entry
    /// was NaN.
    pub(crate) fn norm(&self) -> f64 {
        if self.nan {
            f64::NAN
        } else {
            self.scale * self.ssq.sqrt()
        }
    }
}

/// $\lVert v \rVert_2$ without overflow or underflow of the squares ([`SumOfSquares`]).
pub(crate) fn norm2(v: &[f64]) -> f64 {
    let mut s = SumOfSquares::new();
    for &x in v {
        s.add(x);
    }
    s.norm()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exponent_and_scaling_are_exact() {
        for (x, e) in [
            (1.0, 0),
            (1.5, 0),
            (2.0, 1),
            (0.75, -1),
            (f64::MAX, 1023),
            (f64::MIN_POSITIVE, -1022),
            (5e-324, -1074),
            (1.5e-323, -1073),
            (-3.0, 1),
        ] {
            assert_eq!(exponent(x), e, "{x}");
        }
        assert_eq!(scale_pow2(1.0, 1023), 2f64.powi(1023));
        // 3·2⁻¹⁰⁷⁵ is 1.5 of the smallest subnormal: rounded once, to even (2 of it).
        assert_eq!(scale_pow2(3.0, -1075), 1e-323);
        assert!(scale_pow2(1e300, 2000).is_infinite());
        assert_eq!(scale_pow2(1e-300, -2000), 0.0);
        assert_eq!(scale_pow2(scale_pow2(1.7e298, -1900), 1900), 1.7e298);
        assert_eq!(scale_pow2(5e-324, 2000), 2f64.powi(926));
    }

    #[test]
    fn norm_neither_overflows_nor_underflows() {
        // A few roundings of O(1) ratios: 4 ε relative.
        let close = |a: f64, b: f64| assert!((a - b).abs() <= 4.0 * f64::EPSILON * b, "{a} {b}");
        close(norm2(&[3e200, 4e200]), 5e200);
        close(norm2(&[3e-200, 4e-200]), 5e-200);
        assert_eq!(norm2(&[]), 0.0);
        assert_eq!(norm2(&[0.0, -0.0]), 0.0);
        assert!(norm2(&[1.0, f64::NAN]).is_nan());
        assert_eq!(norm2(&[1.0, f64::INFINITY]), f64::INFINITY);
        assert_eq!(norm2(&[f64::MAX, f64::MAX]), f64::INFINITY);
        close(norm2(&[1e-300, 3e300, 4e300]), 5e300);
        assert_eq!(norm2(&[f64::INFINITY, 1.0]), f64::INFINITY);
    }
}
