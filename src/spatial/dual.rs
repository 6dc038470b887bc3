//! [`Dual`]: forward-mode automatic differentiation, $x + \dot x\,\varepsilon$ with
//! $\varepsilon^2 = 0$.
//!
//! Every operation propagates the tangent by the chain rule,
//! $f(x + \dot x\varepsilon) = f(x) + f'(x)\,\dot x\,\varepsilon$, so a computation seeded with
//! $\dot p = 1$ on one input returns the exact derivative (to rounding) of every output with
//! respect to that input. The type is generic over its scalar and implements
//! [`num_traits::Float`], so it nests: in `Dual<Dual<f64>>` the two levels carry two independent
//! infinitesimals $\varepsilon_1, \varepsilon_2$ and the coefficient of
//! $\varepsilon_1\varepsilon_2$ is a mixed second derivative.
//!
//! Comparisons (`PartialOrd`, `max`, `min`, `signum`, `floor`, ...) look at the value only: a
//! branch taken on the value is differentiated as the branch (piecewise functions have the
//! one-sided derivative of the branch taken). The rounding functions (`floor`, `ceil`, `round`,
//! `trunc`) are locally constant: zero tangent.

use core::cmp::Ordering;
use core::num::FpCategory;
use core::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Rem, Sub, SubAssign};
use num_traits::{Float, Num, NumCast, One, ToPrimitive, Zero};

/// A dual number $x + \dot x\,\varepsilon$, $\varepsilon^2 = 0$: forward-mode automatic
/// differentiation, $f(x + \dot x\varepsilon) = f(x) + f'(x)\,\dot x\,\varepsilon$.
///
/// Generic over its scalar and a [`num_traits::Float`], so it nests: in `Dual<Dual<f64>>` the
/// coefficient of $\varepsilon_1\varepsilon_2$ is a mixed second derivative. Comparisons,
/// `max`, `min`, `signum` look at the value only (a branch is differentiated as the branch
/// taken); `floor`, `ceil`, `round`, `trunc` have zero tangent. `is_finite` and `is_nan` look
/// at both parts.
///
/// ```
/// use excavator_dynamics::spatial::Dual;
/// use num_traits::Float;
/// // d/dx (x sin x) at x = 2: sin 2 + 2 cos 2.
/// let x = Dual::variable(2.0);
/// let y = x * x.sin();
/// assert!((y.eps - (2.0_f64.sin() + 2.0 * 2.0_f64.cos())).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, Default)]
pub struct Dual<T = f64> {
    /// The value $x$.
    pub re: T,
    /// The tangent $\dot x$.
    pub eps: T,
}

impl<T: Float> Dual<T> {
    /// The dual number $x + \dot x\varepsilon$.
    #[inline]
    pub fn new(re: T, eps: T) -> Self {
        Dual { re, eps }
    }

    /// A constant $x + 0\varepsilon$.
    #[inline]
    pub fn constant(re: T) -> Self {
        Dual { re, eps: T::zero() }
    }

    /// The independent variable $x + 1\varepsilon$.
    #[inline]
    pub fn variable(re: T) -> Self {
        Dual { re, eps: T::one() }
    }

    /// The chain rule: $f(x) + f'(x)\,\dot x\,\varepsilon$ from $f(x)$ and $f'(x)$.
    #[inline]
    fn chain(self, f: T, df: T) -> Self {
        Dual {
            re: f,
            eps: df * self.eps,
        }
    }
}

impl<T: Float> PartialEq for Dual<T> {
    /// Equality of the values (consistent with `PartialOrd`).
    fn eq(&self, o: &Self) -> bool {
        self.re == o.re
    }
}

impl<T: Float> PartialOrd for Dual<T> {
    /// Order of the values.
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        self.re.partial_cmp(&o.re)
    }
}

impl<T: Float> Add for Dual<T> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Dual::new(self.re + o.re, self.eps + o.eps)
    }
}

impl<T: Float> Sub for Dual<T> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Dual::new(self.re - o.re, self.eps - o.eps)
    }
}

impl<T: Float> Mul for Dual<T> {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        Dual::new(self.re * o.re, self.re * o.eps + self.eps * o.re)
    }
}

impl<T: Float> Div for Dual<T> {
    type Output = Self;
    #[inline]
    fn div(self, o: Self) -> Self {
        let inv = T::one() / o.re;
        let q = self.re * inv;
        Dual::new(q, (self.eps - q * o.eps) * inv)
    }
}

impl<T: Float> Rem for Dual<T> {
    type Output = Self;
    /// $x \bmod y = x - \operatorname{trunc}(x/y)\,y$, the quotient locally constant.
    fn rem(self, o: Self) -> Self {
        let n = (self.re / o.re).trunc();
        Dual::new(self.re % o.re, self.eps - n * o.eps)
    }
}

impl<T: Float> Neg for Dual<T> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Dual::new(-self.re, -self.eps)
    }
}

impl<T: Float> AddAssign for Dual<T> {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}

impl<T: Float> SubAssign for Dual<T> {
    #[inline]
    fn sub_assign(&mut self, o: Self) {
        *self = *self - o;
    }
}

impl<T: Float> MulAssign for Dual<T> {
    #[inline]
    fn mul_assign(&mut self, o: Self) {
        *self = *self * o;
    }
}

impl<T: Float> Zero for Dual<T> {
    fn zero() -> Self {
        Dual::constant(T::zero())
    }
    fn is_zero(&self) -> bool {
        self.re.is_zero()
    }
}

impl<T: Float> One for Dual<T> {
    fn one() -> Self {
        Dual::constant(T::one())
    }
}

impl<T: Float> Num for Dual<T> {
    type FromStrRadixErr = T::FromStrRadixErr;
    fn from_str_radix(s: &str, radix: u32) -> Result<Self, Self::FromStrRadixErr> {
        T::from_str_radix(s, radix).map(Dual::constant)
    }
}

impl<T: Float> ToPrimitive for Dual<T> {
    fn to_i64(&self) -> Option<i64> {
        self.re.to_i64()
    }
    fn to_u64(&self) -> Option<u64> {
        self.re.to_u64()
    }
    fn to_f64(&self) -> Option<f64> {
        self.re.to_f64()
    }
}

impl<T: Float> NumCast for Dual<T> {
    /// A constant of the value `n`.
    fn from<N: ToPrimitive>(n: N) -> Option<Self> {
        T::from(n).map(Dual::constant)
    }
}

impl<T: Float> Float for Dual<T> {
    fn nan() -> Self {
        Dual::constant(T::nan())
    }
    fn infinity() -> Self {
        Dual::constant(T::infinity())
    }
    fn neg_infinity() -> Self {
        Dual::constant(T::neg_infinity())
    }
    fn neg_zero() -> Self {
        Dual::constant(T::neg_zero())
    }
    fn min_value() -> Self {
        Dual::constant(T::min_value())
    }
    fn min_positive_value() -> Self {
        Dual::constant(T::min_positive_value())
    }
    fn epsilon() -> Self {
        Dual::constant(T::epsilon())
    }
    fn max_value() -> Self {
        Dual::constant(T::max_value())
    }
    /// NaN in the value or the tangent.
    fn is_nan(self) -> bool {
        self.re.is_nan() || self.eps.is_nan()
    }
    fn is_infinite(self) -> bool {
        self.re.is_infinite() || self.eps.is_infinite()
    }
    /// Value and tangent finite.
    fn is_finite(self) -> bool {
        self.re.is_finite() && self.eps.is_finite()
    }
    fn is_normal(self) -> bool {
        self.re.is_normal()
    }
    fn classify(self) -> FpCategory {
        self.re.classify()
    }
    fn floor(self) -> Self {
        Dual::constant(self.re.floor())
    }
    fn ceil(self) -> Self {
        Dual::constant(self.re.ceil())
    }
    fn round(self) -> Self {
        Dual::constant(self.re.round())
    }
    fn trunc(self) -> Self {
        Dual::constant(self.re.trunc())
    }
    fn fract(self) -> Self {
        Dual::new(self.re.fract(), self.eps)
    }
    fn abs(self) -> Self {
        if self.re.is_sign_negative() {
            -self
        } else {
            self
        }
    }
    fn signum(self) -> Self {
        Dual::constant(self.re.signum())
    }
    fn is_sign_positive(self) -> bool {
        self.re.is_sign_positive()
    }
    fn is_sign_negative(self) -> bool {
        self.re.is_sign_negative()
    }
    fn mul_add(self, a: Self, b: Self) -> Self {
        self * a + b
    }
    fn recip(self) -> Self {
        let r = self.re.recip();
        self.chain(r, -r * r)
    }
    fn powi(self, n: i32) -> Self {
        if n == 0 {
            return Dual::one();
        }
        let nm1 = self.re.powi(n - 1);
        self.chain(nm1 * self.re, T::from(n).expect("i32 fits") * nm1)
    }
    /// $x^y$, with $\partial/\partial y = x^y \ln x$ (only where the tangent of $y$ is non-zero,
    /// so that a negative base with a constant exponent stays finite).
    fn powf(self, n: Self) -> Self {
        let v = self.re.powf(n.re);
        let dx = if self.eps.is_zero() {
            T::zero()
        } else {
            n.re * self.re.powf(n.re - T::one()) * self.eps
        };
        let dy = if n.eps.is_zero() {
            T::zero()
        } else {
            v * self.re.ln() * n.eps
        };
        Dual::new(v, dx + dy)
    }
    fn sqrt(self) -> Self {
        let s = self.re.sqrt();
        self.chain(s, (s + s).recip())
    }
    fn exp(self) -> Self {
        let e = self.re.exp();
        self.chain(e, e)
    }
    fn exp2(self) -> Self {
        let e = self.re.exp2();
        self.chain(e, e * T::from(core::f64::consts::LN_2).expect("f64 fits"))
    }
    fn ln(self) -> Self {
        self.chain(self.re.ln(), self.re.recip())
    }
    fn log(self, base: Self) -> Self {
        self.ln() / base.ln()
    }
    fn log2(self) -> Self {
        let l = T::from(core::f64::consts::LN_2).expect("f64 fits");
        self.chain(self.re.log2(), (self.re * l).recip())
    }
    fn log10(self) -> Self {
        let l = T::from(core::f64::consts::LN_10).expect("f64 fits");
        self.chain(self.re.log10(), (self.re * l).recip())
    }
    fn max(self, o: Self) -> Self {
        if o.re > self.re || self.re.is_nan() {
            o
        } else {
            self
        }
    }
    fn min(self, o: Self) -> Self {
        if o.re < self.re || self.re.is_nan() {
            o
        } else {
            self
        }
    }
    fn abs_sub(self, o: Self) -> Self {
        if self.re > o.re {
            self - o
        } else {
            Dual::zero()
        }
    }
    fn cbrt(self) -> Self {
        let c = self.re.cbrt();
        let three = T::from(3.0).expect("f64 fits");
        self.chain(c, (three * c * c).recip())
    }
    fn hypot(self, o: Self) -> Self {
        (self * self + o * o).sqrt()
    }
    fn sin(self) -> Self {
        let (s, c) = self.re.sin_cos();
        self.chain(s, c)
    }
    fn cos(self) -> Self {
        let (s, c) = self.re.sin_cos();
        self.chain(c, -s)
    }
    fn tan(self) -> Self {
        let t = self.re.tan();
        self.chain(t, T::one() + t * t)
    }
    fn asin(self) -> Self {
        let d = (T::one() - self.re * self.re).sqrt().recip();
        self.chain(self.re.asin(), d)
    }
    fn acos(self) -> Self {
        let d = -(T::one() - self.re * self.re).sqrt().recip();
        self.chain(self.re.acos(), d)
    }
    fn atan(self) -> Self {
        let d = (T::one() + self.re * self.re).recip();
        self.chain(self.re.atan(), d)
    }
    /// $\operatorname{atan2}(y, x)$ with tangent $(x\dot y - y\dot x)/(x^2 + y^2)$.
    fn atan2(self, x: Self) -> Self {
        let r2 = self.re * self.re + x.re * x.re;
        Dual::new(
            self.re.atan2(x.re),
            (x.re * self.eps - self.re * x.eps) / r2,
        )
    }
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.re.sin_cos();
        (self.chain(s, c), self.chain(c, -s))
    }
    fn exp_m1(self) -> Self {
        self.chain(self.re.exp_m1(), self.re.exp())
    }
    fn ln_1p(self) -> Self {
        self.chain(self.re.ln_1p(), (T::one() + self.re).recip())
    }
    fn sinh(self) -> Self {
        self.chain(self.re.sinh(), self.re.cosh())
    }
    fn cosh(self) -> Self {
        self.chain(self.re.cosh(), self.re.sinh())
    }
    fn tanh(self) -> Self {
        let t = self.re.tanh();
        self.chain(t, T::one() - t * t)
    }
    fn asinh(self) -> Self {
        let d = (self.re * self.re + T::one()).sqrt().recip();
        self.chain(self.re.asinh(), d)
    }
    fn acosh(self) -> Self {
        let d = (self.re * self.re - T::one()).sqrt().recip();
        self.chain(self.re.acosh(), d)
    }
    fn atanh(self) -> Self {
        let d = (T::one() - self.re * self.re).recip();
        self.chain(self.re.atanh(), d)
    }
    fn integer_decode(self) -> (u64, i16, i8) {
        self.re.integer_decode()
    }
    fn to_degrees(self) -> Self {
        let f = T::from(180.0 / core::f64::consts::PI).expect("f64 fits");
        Dual::new(self.re.to_degrees(), self.eps * f)
    }
    fn to_radians(self) -> Self {
        let f = T::from(core::f64::consts::PI / 180.0).expect("f64 fits");
        Dual::new(self.re.to_radians(), self.eps * f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    type D = Dual<f64>;

    /// `f` at the dual variable `x` against the closed-form value `v` and derivative `dv`.
    /// Tolerance 4 ulp-ish relative (1e-14): each derivative is one or two roundings of a
    /// closed form evaluated by the same libm calls.
    fn check(name: &str, f: impl Fn(D) -> D, v: f64, dv: f64, x: f64) {
        let y = f(D::variable(x));
        let tol = |r: f64| 1e-14 * (1.0 + r.abs());
        assert!(
            (y.re - v).abs() <= tol(v),
            "{name}({x}) value {} vs {v}",
            y.re
        );
        assert!(
            (y.eps - dv).abs() <= tol(dv),
            "{name}'({x}) {} vs {dv}",
            y.eps
        );
    }

    #[test]
    fn elementary_functions_against_closed_forms() {
        for &x in &[0.3_f64, 0.7, -0.45] {
            let ax = x.abs() + 1.2; // a point > 1 for acosh, ln of a positive argument
            check("sin", |d| d.sin(), x.sin(), x.cos(), x);
            check("cos", |d| d.cos(), x.cos(), -x.sin(), x);
            check("sin_cos.0", |d| d.sin_cos().0, x.sin(), x.cos(), x);
            check("sin_cos.1", |d| d.sin_cos().1, x.cos(), -x.sin(), x);
            check("tan", |d| d.tan(), x.tan(), 1.0 / x.cos().powi(2), x);
            check(
                "asin",
                |d| d.asin(),
                x.asin(),
                1.0 / (1.0 - x * x).sqrt(),
                x,
            );
            check(
                "acos",
                |d| d.acos(),
                x.acos(),
                -1.0 / (1.0 - x * x).sqrt(),
                x,
            );
            check("atan", |d| d.atan(), x.atan(), 1.0 / (1.0 + x * x), x);
            check("exp", |d| d.exp(), x.exp(), x.exp(), x);
            check("exp2", |d| d.exp2(), x.exp2(), x.exp2() * 2f64.ln(), x);
            check("exp_m1", |d| d.exp_m1(), x.exp_m1(), x.exp(), x);
            check("ln", |d| d.ln(), ax.ln(), 1.0 / ax, ax);
            check("log2", |d| d.log2(), ax.log2(), 1.0 / (ax * 2f64.ln()), ax);
            check(
                "log10",
                |d| d.log10(),
                ax.log10(),
                1.0 / (ax * 10f64.ln()),
                ax,
            );
            let b = D::constant(3.0);
            check(
                "log3",
                |d| d.log(b),
                ax.ln() / 3f64.ln(),
                1.0 / (ax * 3f64.ln()),
                ax,
            );
            check("ln_1p", |d| d.ln_1p(), x.ln_1p(), 1.0 / (1.0 + x), x);
            check("sqrt", |d| d.sqrt(), ax.sqrt(), 0.5 / ax.sqrt(), ax);
            check("cbrt", |d| d.cbrt(), x.cbrt(), x.cbrt() / (3.0 * x), x);
            check("recip", |d| d.recip(), 1.0 / x, -1.0 / (x * x), x);
            check("powi3", |d| d.powi(3), x.powi(3), 3.0 * x * x, x);
            check("powi-2", |d| d.powi(-2), x.powi(-2), -2.0 * x.powi(-3), x);
            check("powi0", |d| d.powi(0), 1.0, 0.0, x);
            let e = D::constant(2.5);
            check("powf", |d| d.powf(e), ax.powf(2.5), 2.5 * ax.powf(1.5), ax);
            // d/dy 2^y = 2^y ln 2
            check(
                "powf_y",
                |d| D::constant(2.0).powf(d),
                2f64.powf(x),
                2f64.powf(x) * 2f64.ln(),
                x,
            );
            check("sinh", |d| d.sinh(), x.sinh(), x.cosh(), x);
            check("cosh", |d| d.cosh(), x.cosh(), x.sinh(), x);
            check("tanh", |d| d.tanh(), x.tanh(), 1.0 / x.cosh().powi(2), x);
            check(
                "asinh",
                |d| d.asinh(),
                x.asinh(),
                1.0 / (x * x + 1.0).sqrt(),
                x,
            );
            check(
                "acosh",
                |d| d.acosh(),
                ax.acosh(),
                1.0 / (ax * ax - 1.0).sqrt(),
                ax,
            );
            check("atanh", |d| d.atanh(), x.atanh(), 1.0 / (1.0 - x * x), x);
            check("abs", |d| d.abs(), x.abs(), x.signum(), x);
            // atan2(y, c) and atan2(c, x): d/dy = c/(c² + y²), d/dx = −c/(x² + c²).
            let c = D::constant(0.8);
            check(
                "atan2_y",
                |d| d.atan2(c),
                x.atan2(0.8),
                0.8 / (0.64 + x * x),
                x,
            );
            check(
                "atan2_x",
                |d| c.atan2(d),
                0.8f64.atan2(x),
                -0.8 / (0.64 + x * x),
                x,
            );
            check("hypot", |d| d.hypot(c), x.hypot(0.8), x / x.hypot(0.8), x);
            check(
                "to_degrees",
                |d| d.to_degrees(),
                x.to_degrees(),
                180.0 / core::f64::consts::PI,
                x,
            );
            check(
                "to_radians",
                |d| d.to_radians(),
                x.to_radians(),
                core::f64::consts::PI / 180.0,
                x,
            );
            check("floor", |d| d.floor(), x.floor(), 0.0, x);
            check("fract", |d| d.fract(), x.fract(), 1.0, x);
            check("rem", |d| d % D::constant(0.25), x % 0.25, 1.0, x);
            check("mul_add", |d| d.mul_add(d, c), x * x + 0.8, 2.0 * x, x);
            check("max", |d| d.max(c), x.max(0.8), 0.0, x);
            check("min", |d| d.min(c), x.min(0.8), 1.0, x);
        }
    }

    #[test]
    fn arithmetic_and_nesting_give_second_derivatives() {
        // f(x, y) = x² y / (1 + y) at (1.5, 0.5): f_x = 2xy/(1+y), f_y = x²/(1+y)²,
        // f_xy = 2x/(1+y)².
        let (x0, y0) = (1.5_f64, 0.5_f64);
        type DD = Dual<Dual<f64>>;
        let x = DD::new(Dual::variable(x0), Dual::constant(0.0));
        let y = DD::new(Dual::constant(y0), Dual::constant(1.0));
        let one = DD::one();
        let f = x * x * y / (one + y);
        let tol = 1e-15;
        assert!((f.re.re - x0 * x0 * y0 / (1.0 + y0)).abs() < tol);
        assert!((f.re.eps - 2.0 * x0 * y0 / (1.0 + y0)).abs() < tol);
        assert!((f.eps.re - x0 * x0 / (1.0 + y0).powi(2)).abs() < tol);
        assert!((f.eps.eps - 2.0 * x0 / (1.0 + y0).powi(2)).abs() < tol);
        // Second derivative of sin through nesting: d²/dx² sin x = −sin x.
        let s = DD::new(Dual::variable(0.7), Dual::constant(1.0)).sin();
        assert!((s.eps.eps + 0.7_f64.sin()).abs() < tol);
        // Order and casts look at the value.
        assert!(D::new(1.0, 5.0) < D::new(2.0, -5.0));
        assert_eq!(<D as NumCast>::from(3).unwrap().re, 3.0);
        assert_eq!(D::new(2.5, 1.0).to_f64(), Some(2.5));
        assert!(D::new(1.0, f64::NAN).is_nan());
        assert!(!D::new(1.0, f64::INFINITY).is_finite());
    }
}
