//! $\sin x$ and $\cos x$ together, to within one ulp, at a fraction of the platform `sin_cos`.
//!
//! Every revolute joint needs $(\sin q_k, \cos q_k)$ on every evaluation of the kinematics; the C
//! library's `sincos` spent about 100 instructions per call there (a fifth of the whole inertia
//! matrix). This is the FreeBSD `msun` algorithm (`e_rem_pio2.c`, `k_sin.c`, `k_cos.c`, after Sun's
//! fdlibm), written once for both functions:
//!
//! 1. Reduction: $x = n\,\tfrac\pi2 + r$ with $\lvert r \rvert \le \tfrac\pi4$, $n$ the nearest
//!    integer to $x \cdot \tfrac2\pi$, and $r = y_0 + y_1$ as a head and tail computed with $\tfrac\pi2$
//!    split in 33-bit pieces (each product $n \cdot$ piece is exact), taking a second and third
//!    piece only when cancellation demands (Cody–Waite with fdlibm's tests; good to 85, 118 or
//!    151 bits). Valid for $\lvert x\rvert < 2^{20}\tfrac\pi2$; beyond that (and for NaN and ∞)
//!    the platform's `sin_cos` is used.
//! 2. Kernels on $[-\tfrac\pi4, \tfrac\pi4]$: minimax polynomials
//!    $\sin r \approx r + r^3 (S_1 + z R_s(z))$ and
//!    $\cos r \approx 1 - \tfrac z2 + z^2 R_c(z)$, $z = r^2$, with the tail $y_1$ entering to first
//!    order and the subtraction $1 - z/2$ done in two parts (k_cos.c) so that the result is
//!    within one ulp.
//! 3. The quadrant $n \bmod 4$ permutes and negates the pair.
//!
//! The test `trig_matches_std_within_one_ulp` checks it against the platform's `sin_cos` (an
//! independent implementation) to within one ulp over random, large and near-multiple-of-$\tfrac\pi2$
//! arguments.

// The constants are fdlibm's, given by their bit patterns (the decimal in the comment).

/// Largest $\lvert x \rvert$ of the Cody–Waite reduction: $2^{20} \cdot \tfrac\pi2$.
const MEDIUM: f64 = 1_647_099.0;
/// $2/\pi$.
const INV_PIO2: f64 = f64::from_bits(0x3fe4_5f30_6dc9_c883); // 6.36619772367581382433e-1
/// First 33 bits of $\pi/2$, and $\pi/2$ minus them.
const PIO2_1: f64 = f64::from_bits(0x3ff9_21fb_5440_0000); // 1.57079632673412561417e0
const PIO2_1T: f64 = f64::from_bits(0x3dd0_b461_1a62_6331); // 6.07710050650619224932e-11
/// Second 33 bits of $\pi/2$, and the rest.
const PIO2_2: f64 = f64::from_bits(0x3dd0_b461_1a60_0000); // 6.07710050630396597660e-11
const PIO2_2T: f64 = f64::from_bits(0x3ba3_198a_2e03_7073); // 2.02226624879595063154e-21
/// Third 33 bits of $\pi/2$, and the rest.
const PIO2_3: f64 = f64::from_bits(0x3ba3_198a_2e00_0000); // 2.02226624871116645580e-21
const PIO2_3T: f64 = f64::from_bits(0x397b_839a_2520_49c1); // 8.47842766036889956997e-32

const S1: f64 = f64::from_bits(0xbfc5_5555_5555_5549); // -1.66666666666666324348e-1
const S2: f64 = f64::from_bits(0x3f81_1111_1110_f8a6); // 8.33333333332248946124e-3
const S3: f64 = f64::from_bits(0xbf2a_01a0_19c1_61d5); // -1.98412698298579493134e-4
const S4: f64 = f64::from_bits(0x3ec7_1de3_57b1_fe7d); // 2.75573137070700676789e-6
const S5: f64 = f64::from_bits(0xbe5a_e5e6_8a2b_9ceb); // -2.50507602534068634195e-8
const S6: f64 = f64::from_bits(0x3de5_d93a_5acf_d57c); // 1.58969099521155010221e-10

const C1: f64 = f64::from_bits(0x3fa5_5555_5555_554c); // 4.16666666666666019037e-2
const C2: f64 = f64::from_bits(0xbf56_c16c_16c1_5177); // -1.38888888888741095749e-3
const C3: f64 = f64::from_bits(0x3efa_01a0_19cb_1590); // 2.48015872894767294178e-5
const C4: f64 = f64::from_bits(0xbe92_7e4f_809c_52ad); // -2.75573143513906633035e-7
const C5: f64 = f64::from_bits(0x3e21_ee9e_bdb4_b1c4); // 2.08757232129817482790e-9
const C6: f64 = f64::from_bits(0xbda8_fae9_be88_38d4); // -1.13596475577881948265e-11

/// `(sin x, cos x)`, each within one ulp of the exact value (see the module documentation).
#[inline(always)]
fn sin_cos(x: f64) -> (f64, f64) {
    let t = x.abs();
    // NaN fails the comparison too and goes to the platform.
    if t.is_nan() || t > MEDIUM {
        return x.sin_cos();
    }
    let (n, y0, y1) = if t <= core::f64::consts::FRAC_PI_4 {
        (0, t, 0.0)
    } else {
        reduce(t)
    };
    let (s, c) = (kernel_sin(y0, y1), kernel_cos(y0, y1));
    let (s, c) = match n & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    };
    (if x.is_sign_negative() { -s } else { s }, c)
}

/// `1.5 · 2⁵²`: adding it rounds a double below 2⁵¹ in magnitude to the nearest integer and
/// leaves that integer (two's complement) in the low bits of the sum's mantissa.
const TO_INT: f64 = 6_755_399_441_055_744.0;

/// `out[k] = (sin x[k], cos x[k])` for the first `min(len)` entries, each within one ulp.
///
/// The same algorithm as [`sin_cos`] in a branch-free form (musl's `__rem_pio2`), so that the
/// compiler evaluates several arguments at once in vector lanes: the quadrant comes from
/// rounding with [`TO_INT`], the reduction always takes the second piece of π/2 (118 bits, at
/// least as accurate as fdlibm's choice) and the quadrant's swap and signs are bit selects. An
/// argument that would need the third piece, lies beyond [`MEDIUM`] or is not finite is
/// recomputed by [`sin_cos`] (a branch that is essentially never taken).
#[inline]
pub(crate) fn sin_cos_into(x: &[f64], out: &mut [(f64, f64)]) {
    let mut rare = false;
    for (o, &x) in out.iter_mut().zip(x) {
        let (s, c, exact) = sin_cos_lane(x);
        *o = (s, c);
        rare |= !exact;
    }
    if rare {
        for (o, &x) in out.iter_mut().zip(x) {
            *o = sin_cos(x);
        }
    }
}

/// One lane of [`sin_cos_into`]: `(sin x, cos x, valid)`, the pair meaningful when `valid`.
#[inline(always)]
fn sin_cos_lane(x: f64) -> (f64, f64, bool) {
    let rounded = x * INV_PIO2 + TO_INT;
    let f = rounded - TO_INT;
    let n = rounded.to_bits();
    // x − f·π/2 with π/2 in three pieces; f·PIO2_1 and f·PIO2_2 are exact for |f| < 2²⁰.
    let u = x - f * PIO2_1;
    let w = f * PIO2_2;
    let r = u - w;
    let w = f * PIO2_2T - ((u - r) - w);
    let y0 = r - w;
    let y1 = (r - y0) - w;
    // fdlibm takes a third piece when y0 lost more than 49 binary orders to cancellation
    // (exponents differ by > 49, so |y0| < 2⁻⁴⁹ |x|); flag a superset of those cases.
    let valid = x.abs() <= MEDIUM && y0.abs() >= x.abs() * f64::from_bits(0x3cf0_0000_0000_0000);
    let (s, c) = (kernel_sin(y0, y1).to_bits(), kernel_cos(y0, y1).to_bits());
    // Quadrant n mod 4: odd swaps the pair; sin negates in quadrants 2, 3, cos in 1, 2.
    let odd = 0u64.wrapping_sub(n & 1);
    let sin = (s & !odd) | (c & odd);
    let cos = (c & !odd) | (s & odd);
    (
        f64::from_bits(sin ^ ((n & 2) << 62)),
        f64::from_bits(cos ^ ((n.wrapping_add(1) & 2) << 62)),
        valid,
    )
}

/// Exponent field of `v`.
#[inline(always)]
fn exponent(v: f64) -> i64 {
    ((v.to_bits() >> 52) & 0x7ff) as i64
}

/// `t = n·π/2 + y0 + y1` for `π/4 < t ≤ MEDIUM` (fdlibm `__ieee754_rem_pio2`, medium case).
#[inline(always)]
fn reduce(t: f64) -> (i64, f64, f64) {
    // Truncation of t·2/π + ½ is the nearest integer (t > 0); n < 2²⁰ makes n·PIO2_k exact.
    let n = (t * INV_PIO2 + 0.5) as i64;
    let f = n as f64;
    let mut r = t - f * PIO2_1;
    let mut w = f * PIO2_1T;
    let mut y0 = r - w;
    let j = exponent(t);
    if j - exponent(y0) > 16 {
        // Cancellation: a second piece of π/2 (good to 118 bits).
        let u = r;
        w = f * PIO2_2;
        r = u - w;
        w = f * PIO2_2T - ((u - r) - w);
        y0 = r - w;
        if j - exponent(y0) > 49 {
            // And a third (151 bits, covering every double below MEDIUM).
            let u = r;
            w = f * PIO2_3;
            r = u - w;
            w = f * PIO2_3T - ((u - r) - w);
            y0 = r - w;
        }
    }
    let y1 = (r - y0) - w;
    (n, y0, y1)
}

/// $\sin(x + y)$ for $\lvert x \rvert \le \pi/4$, $y$ a tail below half an ulp of $x$ (k_sin.c).
#[inline(always)]
fn kernel_sin(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    x - ((z * (0.5 * y - v * r) - y) - v * S1)
}

/// $\cos(x + y)$ for $\lvert x \rvert \le \pi/4$, $y$ a tail below half an ulp of $x$ (k_cos.c).
#[inline(always)]
fn kernel_cos(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance in units in the last place between two finite doubles of the same sign (or
    /// both tiny).
    fn ulps(a: f64, b: f64) -> f64 {
        if a == b {
            return 0.0;
        }
        let scale = a.abs().max(b.abs());
        // One ulp of the larger magnitude; below 2⁻¹⁰²² use the subnormal spacing.
        let ulp = if scale < f64::MIN_POSITIVE {
            f64::from_bits(1)
        } else {
            f64::from_bits(scale.to_bits() & 0x7ff0_0000_0000_0000) * f64::EPSILON
        };
        (a - b).abs() / ulp
    }

    /// Both forms against the platform: both are faithful (within one ulp of the exact value,
    /// which lies between two adjacent doubles), so they agree to one ulp; more is an error of
    /// ours.
    fn check(x: f64) {
        let mut lane = [(0.0, 0.0)];
        sin_cos_into(&[x], &mut lane);
        let (s0, c0) = x.sin_cos();
        for (form, (s, c)) in [("scalar", sin_cos(x)), ("lanes", lane[0])] {
            assert!(ulps(s, s0) <= 1.0, "{form}: sin({x:e}) = {s:e}, std {s0:e}");
            assert!(ulps(c, c0) <= 1.0, "{form}: cos({x:e}) = {c:e}, std {c0:e}");
        }
    }

    /// A batch gives each entry its own pair, also when one entry takes the rare path (the
    /// whole batch is then recomputed): against the scalar form entry by entry.
    #[test]
    fn batch_matches_entry_by_entry() {
        let cases: [&[f64]; 4] = [
            &[0.1, -0.6, 2.8, 1.5, -3.9, 0.0, 7.0],
            &[0.3, 1285231.8377688916, -1.2],
            &[2e6, 0.4],
            &[-0.7, f64::NAN, 1.0],
        ];
        for xs in cases {
            let mut out = vec![(9.0, 9.0); xs.len() + 1];
            sin_cos_into(xs, &mut out);
            for (k, &x) in xs.iter().enumerate() {
                let (s, c) = sin_cos(x);
                let (s1, c1) = out[k];
                assert!(
                    (s.to_bits() == s1.to_bits()
                        || ulps(s, s1) <= 1.0
                        || s.is_nan() && s1.is_nan())
                        && (c.to_bits() == c1.to_bits()
                            || ulps(c, c1) <= 1.0
                            || c.is_nan() && c1.is_nan()),
                    "entry {k} of {xs:?}: ({s1:e}, {c1:e}) vs ({s:e}, {c:e})"
                );
            }
            assert_eq!(out[xs.len()], (9.0, 9.0), "wrote past the arguments");
        }
    }

    #[test]
    fn trig_matches_std_within_one_ulp() {
        // A fixed-seed generator (xorshift) for reproducible coverage.
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..200_000 {
            // Joint angles: uniform in ±4π.
            check((next() - 0.5) * 8.0 * core::f64::consts::PI);
        }
        for _ in 0..100_000 {
            // Every magnitude from 1e-10 up to past MEDIUM (the platform takes over there).
            let x = 10f64.powf(next() * 17.0 - 10.0);
            check(if next() < 0.5 { -x } else { x });
        }
        // Near multiples of π/2 (where the reduction cancels), a few ulps either side.
        for n in 1..20_000_i64 {
            let x = n as f64 * core::f64::consts::FRAC_PI_2;
            for d in -3..=3_i64 {
                check(f64::from_bits((x.to_bits() as i64 + d) as u64));
            }
        }
        // The doubles nearest n·π/2 that cancel most (72 and 71 bits, found by a 60-digit scan of
        // n < 2²⁰); they take all three pieces of π/2.
        for x in [
            1285231.8377688916,
            642615.9188844458,
            321307.9594422229,
            871790.3905748408,
            1240324.3415821523,
        ] {
            check(x);
            check(-x);
        }
        for x in [
            0.0,
            -0.0,
            1e-300,
            -1e-300,
            f64::MIN_POSITIVE,
            core::f64::consts::FRAC_PI_4,
            f64::from_bits(core::f64::consts::FRAC_PI_4.to_bits() + 1),
            1e6,
            2e6,
        ] {
            check(x);
        }
        assert_eq!(sin_cos(-0.0).0.to_bits(), (-0.0f64).to_bits());
        let mut lane = [(0.0, 0.0)];
        sin_cos_into(&[-0.0], &mut lane);
        assert_eq!(lane[0].0.to_bits(), (-0.0f64).to_bits());
    }

    #[test]
    fn trig_non_finite_follows_std() {
        assert!(sin_cos(f64::NAN).0.is_nan() && sin_cos(f64::NAN).1.is_nan());
        let mut out = [(0.0, 0.0); 3];
        sin_cos_into(&[f64::NAN, f64::INFINITY, f64::NEG_INFINITY], &mut out);
        assert!(out.iter().all(|(s, c)| s.is_nan() && c.is_nan()));
        assert!(sin_cos(f64::INFINITY).0.is_nan());
        assert!(sin_cos(f64::NEG_INFINITY).1.is_nan());
    }
}
