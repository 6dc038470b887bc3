//! [`Scalar`]: the numbers the generic layers compute in, `f64` and the [`Dual`] numbers over it.
//!
//! The kinematics and energies are written once over a [`num_traits::Float`]; where the `f64`
//! inner loop takes a shortcut that depends on the representation (an entry that is zero bit for
//! bit, a constant), the shortcut goes through this trait, so the `f64` instance compiles to what
//! it was and a dual instance stays exact.

use super::Dual;
use core::fmt::Debug;
use num_traits::Float;

/// A real scalar of the generic layers: `f64`, or a [`Dual`] number over a scalar (nested for
/// higher derivatives). `value` is the real part (the `f64` of the value, all tangents dropped).
///
/// ```
/// use excavator_dynamics::spatial::{Dual, Scalar};
/// let x = Dual::new(2.0, 1.0);
/// assert_eq!(x.value(), 2.0);
/// assert_eq!(Dual::<f64>::from_f64(0.5), Dual::constant(0.5));
/// assert!(!x.is_zero_bits() && f64::is_zero_bits(0.0) && !f64::is_zero_bits(-0.0));
/// assert!(!Dual::new(0.0, 1.0).is_exact_zero() && f64::is_exact_zero(-0.0));
/// assert!(Dual::new(1.0, 0.0) == Dual::new(1.0, 2.0) && !Dual::new(1.0, 0.0).exact_eq(Dual::new(1.0, 2.0)));
/// ```
pub trait Scalar: Float + Debug + Default + Send + Sync + 'static {
    /// The constant `x` (no tangent).
    fn from_f64(x: f64) -> Self;

    /// The real part: the value with every tangent dropped.
    fn value(self) -> f64;

    /// Whether the value and every tangent are zero (`-0.0` included): an exact zero, such as
    /// the mass of a massless frame. (`Float::is_zero` of a [`Dual`] looks at the value only.)
    fn is_exact_zero(self) -> bool;

    /// Whether the value and every tangent equal those of `o` (`==` of `f64`; the `==` of a
    /// [`Dual`] compares the values only).
    fn exact_eq(self, o: Self) -> bool;

    /// Whether every part is `+0.0` bit for bit (a `-0.0` is not): the test by which the `f64`
    /// inner loop recognises an entry it may skip.
    fn is_zero_bits(self) -> bool;

    /// [`is_zero_bits`](Self::is_zero_bits) of every entry of `xs` (for `f64` one test of the
    /// entries' bits or-ed together, branch-free).
    #[inline(always)]
    fn all_zero_bits<const N: usize>(xs: [Self; N]) -> bool {
        xs.iter().all(|x| x.is_zero_bits())
    }
}

impl Scalar for f64 {
    #[inline(always)]
    fn from_f64(x: f64) -> f64 {
        x
    }

    #[inline(always)]
    fn value(self) -> f64 {
        self
    }

    #[inline(always)]
    fn is_exact_zero(self) -> bool {
        self == 0.0
    }

    #[inline(always)]
    fn exact_eq(self, o: f64) -> bool {
        self == o
    }

    #[inline(always)]
    fn is_zero_bits(self) -> bool {
        self.to_bits() == 0
    }

    #[inline(always)]
    fn all_zero_bits<const N: usize>(xs: [f64; N]) -> bool {
        xs.iter().fold(0, |bits, x| bits | x.to_bits()) == 0
    }
}

impl<S: Scalar> Scalar for Dual<S> {
    #[inline(always)]
    fn from_f64(x: f64) -> Self {
        Dual::constant(S::from_f64(x))
    }

    #[inline(always)]
    fn value(self) -> f64 {
        self.re.value()
    }

    #[inline(always)]
    fn is_exact_zero(self) -> bool {
        self.re.is_exact_zero() && self.eps.is_exact_zero()
    }

    #[inline(always)]
    fn exact_eq(self, o: Self) -> bool {
        self.re.exact_eq(o.re) && self.eps.exact_eq(o.eps)
    }

    #[inline(always)]
    fn is_zero_bits(self) -> bool {
        self.re.is_zero_bits() && self.eps.is_zero_bits()
    }
}
