//! Support levelling: the loads that carry a machine level on its tyres or outriggers, and the
//! supports' free heights that make them (the math is in the [module documentation](super)).

use crate::chain::MultibodyChain;
use crate::elements::{Element, SupportSpring};
use crate::error::{Error, Result};
use crate::kinematics::frame_transforms;
use crate::spatial::{Scalar, Transform, Vec3};
use num_traits::Float;

/// A tyre or an outrigger before levelling: a vertical spring-damper under the point `point` of
/// frame `frame` ([`SupportSpring`]); its free height is what levelling finds. Its numbers are
/// of the scalar `T` (`f64` by default), as the machine's.
#[derive(Debug, Clone, PartialEq)]
pub struct Support<T = f64> {
    /// The element's name.
    pub name: String,
    /// The frame carrying the supported point (the chassis).
    pub frame: usize,
    /// The supported point in that frame, m.
    pub point: Vec3<T>,
    /// Vertical stiffness, N/m (> 0).
    pub stiffness: T,
    /// Vertical damping, N·s/m (≥ 0).
    pub damping: T,
}

impl<T: Scalar> Support<T> {
    /// An undamped support of stiffness `stiffness` (N/m) under `point` of frame `frame`.
    pub fn new(name: impl Into<String>, frame: usize, point: Vec3<T>, stiffness: T) -> Self {
        Support {
            name: name.into(),
            frame,
            point,
            stiffness,
            damping: T::zero(),
        }
    }

    /// The same support with the damping `damping` (N·s/m).
    pub fn with_damping(mut self, damping: T) -> Self {
        self.damping = damping;
        self
    }

    /// The [`SupportSpring`] of this support, unloaded at height 0 until levelling sets its
    /// free height.
    ///
    /// # Errors
    /// Those of [`SupportSpring::new`] and [`SupportSpring::with_damping`]; a stiffness that is
    /// not positive ([`Error::InvalidParameter`] naming `<name>.stiffness`): a support without
    /// stiffness carries no load.
    pub(crate) fn spring(&self) -> Result<SupportSpring<T>> {
        let k = self.stiffness.value();
        if k.is_nan() || k <= 0.0 {
            return Err(Error::invalid(
                format!("{}.stiffness", self.name),
                k,
                "a support must be stiff (> 0) to carry a load",
            ));
        }
        SupportSpring::new(
            self.name.clone(),
            self.frame,
            self.point,
            self.stiffness,
            T::zero(),
        )?
        .with_damping(self.damping)
    }
}

/// The scratch of levelling: the frame placements (left at the levelled configuration after
/// [`Levelling::level`], for the caller's other elements), the configuration in the machine's
/// scalar, and the supports' load directions.
#[derive(Debug, Clone)]
pub(crate) struct Levelling<T: Scalar = f64> {
    placements: Vec<Transform<T>>,
    q: Vec<T>,
    grads: Vec<[T; 3]>,
}

impl<T: Scalar> Levelling<T> {
    /// The scratch for `supports` supports under `chain`.
    pub(crate) fn new<C: MultibodyChain<T> + ?Sized>(chain: &C, supports: usize) -> Self {
        Levelling {
            placements: vec![Transform::identity(); chain.n_frames()],
            q: vec![T::zero(); chain.dof()],
            grads: vec![[T::zero(); 3]; supports],
        }
    }

    /// The frame placements at the configuration of the last [`level`](Self::level) (those of
    /// [`frame_transforms`]).
    pub(crate) fn placements(&self) -> &[Transform<T>] {
        &self.placements
    }

    /// Levels the machine `chain` at `q`: the loads $F_i$ of the support elements `supports`
    /// (every one an [`Element::Support`]) into `loads`, and each support's free height
    /// $z_{i0} = z_i(q) - s F_i/k_i$ set. The same code for every scalar: in dual numbers the
    /// loads and free heights carry their derivatives. Allocates nothing.
    ///
    /// # Errors
    /// Bad `q`; [`Error::InvalidParameter`] naming `gravity` if it has no component along z,
    /// or `supports` if the weight acts outside the support polygon (the machine tips);
    /// [`Error::DimensionMismatch`] if `supports` and `loads` differ in length from the
    /// scratch.
    pub(crate) fn level<C: MultibodyChain<T> + ?Sized>(
        &mut self,
        chain: &C,
        q: &[f64],
        supports: &mut [Element<T>],
        loads: &mut [T],
    ) -> Result<()> {
        let n = self.grads.len();
        if supports.len() != n || loads.len() != n {
            return Err(Error::DimensionMismatch {
                what: "supports to level",
                expected: n,
                found: supports.len().min(loads.len()),
            });
        }
        crate::error::check_finite_slice("q", q, self.q.len())?;
        for (a, &b) in self.q.iter_mut().zip(q) {
            *a = T::from_f64(b);
        }
        frame_transforms(chain, &self.q, &mut self.placements);
        let g = chain.gravity().z;
        if g.value().is_nan() || g.value() == 0.0 {
            return Err(Error::invalid(
                "gravity",
                g.value(),
                "supports carry the weight along z: gravity needs a z component",
            ));
        }
        // The weight along z and the centre of mass of the whole machine.
        let (mut mass, mut moment) = (T::zero(), Vec3::<T>::zeros());
        for f in 0..chain.n_frames() {
            let body = chain.body(f);
            if !body.mass.is_exact_zero() {
                mass = mass + body.mass;
                let c = self.placements[f].transform_point(body.com);
                moment += c.scale(body.mass);
            }
        }
        let c = moment.scale(mass.recip());
        for (e, gi) in supports.iter().zip(self.grads.iter_mut()) {
            let p = support(e)?.attachment().position_in(&self.placements);
            *gi = [T::one(), p.x - c.x, p.y - c.y];
        }
        let lambda = even_loads(&self.grads, [mass * g.abs(), T::zero(), T::zero()])
            .ok_or_else(|| tipping_error(n))?;
        let s = T::from_f64(g.value().signum());
        for ((e, gi), f) in supports.iter_mut().zip(&self.grads).zip(loads.iter_mut()) {
            *f = support_load(&lambda, gi);
            let Element::Support(spring) = e else {
                unreachable!("checked above")
            };
            let z = spring.attachment().position_in(&self.placements).z;
            spring.set_free_height(z - s * *f / spring.stiffness())?;
        }
        Ok(())
    }
}

/// The [`SupportSpring`] of a support element.
fn support<T: Scalar>(e: &Element<T>) -> Result<&SupportSpring<T>> {
    match e {
        Element::Support(s) => Ok(s),
        other => Err(Error::invalid(
            other.name(),
            0.0,
            "levelling expects a support spring here",
        )),
    }
}

/// The error of a stance that cannot carry the machine: `supports` supports, the weight
/// outside their polygon.
pub(crate) fn tipping_error(supports: usize) -> Error {
    Error::invalid(
        "supports",
        supports as f64,
        "the weight acts outside the support polygon at this pose: the machine tips",
    )
}

/// The load $F_i = 1/(\lambda\cdot g_i)$ of one support of gradient `gi`.
fn support_load<T: Float>(lambda: &[T; 3], gi: &[T; 3]) -> T {
    dot3(lambda, gi).recip()
}

fn dot3<T: Float>(a: &[T; 3], b: &[T; 3]) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The most even positive loads $F_i = 1/(\lambda\cdot g_i)$ with $\sum_i F_i g_i = Q$: the
/// multipliers $\lambda$ that maximize the concave dual
/// $D(\lambda) = \sum_i \ln(\lambda\cdot g_i) - \lambda\cdot Q$, by Newton's method with
/// backtracking, started at equal loads $Q_0/n$ (so $g_{i0} = 1$: the first row is the load
/// itself, the heave). `None` if the problem is infeasible (no positive loads: the machine
/// tips) or the iteration fails. Newton's method is affine invariant, so any basis of the three
/// balance equations (whole-machine moments here; the base coordinates' generalized forces in
/// [`sensitivity`](crate::sensitivity)) gives the same iterates. Generic over the scalar: run on
/// dual numbers the iteration carries the derivative of the optimum along, and the final full
/// Newton step makes it the implicit-function derivative to the accuracy of the optimum.
pub(crate) fn even_loads<T: Float>(grads: &[[T; 3]], q: [T; 3]) -> Option<[T; 3]> {
    let c = |x: f64| T::from(x).expect("f64 fits");
    let (zero, one) = (T::zero(), T::one());
    let n = c(grads.len() as f64);
    if q[0].is_nan() || q[0] <= zero {
        return None;
    }
    let dual = |l: &[T; 3]| -> Option<T> {
        let mut d = -dot3(l, &q);
        for g in grads {
            let s = dot3(l, g);
            if s.is_nan() || s <= zero {
                return None;
            }
            d = d + s.ln();
        }
        Some(d)
    };
    // Equal loads W/n as the start (g_i\lbrack 0\rbrack = 1 for the heave).
    let mut l = [n / q[0], zero, zero];
    let mut d = dual(&l)?;
    for _ in 0..100 {
        let mut grad = [-q[0], -q[1], -q[2]];
        let mut hess = [[zero; 3]; 3];
        for g in grads {
            let s = dot3(&l, g);
            for r in 0..3 {
                grad[r] = grad[r] + g[r] / s;
                for cc in 0..3 {
                    hess[r][cc] = hess[r][cc] + g[r] * g[cc] / (s * s);
                }
            }
        }
        // Newton step: H p = grad (D is concave, -H its Hessian).
        let step = solve3(hess, grad)?;
        let decrement = dot3(&step, &grad);
        // The Newton decrement is the squared error of `l` in the Hessian norm. Below 1e-12 the
        // full step is safe and brings it to ~1e-24: take it and stop. (A tighter test cannot be
        // met in f64: the sufficient-increase condition below then asks for less than one ulp of
        // `d`, and the line search failed at the optimum, reporting a false tip-over.)
        if decrement < c(1e-12) * (one + d.abs()) {
            let last = [l[0] + step[0], l[1] + step[1], l[2] + step[2]];
            return Some(if dual(&last).is_some() { last } else { l });
        }
        let mut t = one;
        loop {
            let trial = [l[0] + t * step[0], l[1] + t * step[1], l[2] + t * step[2]];
            if let Some(dt) = dual(&trial) {
                if dt >= d + c(0.25) * t * decrement {
                    l = trial;
                    d = dt;
                    break;
                }
            }
            t = t * c(0.5);
            if t < c(1e-12) {
                // No increase is measurable any more: converged to rounding, or stuck.
                return (decrement < c(1e-8) * (one + d.abs())).then_some(l);
            }
        }
    }
    None
}

/// Solves the 3×3 system `a x = b` by Cramer's rule; `None` if `a` is singular (relative
/// determinant below 1e-12).
fn solve3<T: Float>(a: [[T; 3]; 3], b: [T; 3]) -> Option<[T; 3]> {
    let det = |m: &[[T; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(&a);
    let scale = a[0][0] * a[1][1] * a[2][2];
    if d.is_nan() || d.abs() <= T::from(1e-12).expect("f64 fits") * scale.abs() {
        return None;
    }
    let mut x = [T::zero(); 3];
    for (c, slot) in x.iter_mut().enumerate() {
        let mut m = a;
        for r in 0..3 {
            m[r][c] = b[r];
        }
        *slot = det(&m) / d;
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cramer_solves_a_known_system() {
        let a = [[4.0, 1.0, 0.0], [1.0, 3.0, 1.0], [0.0, 1.0, 2.0]];
        let x = [1.0, -2.0, 0.5];
        let b = [4.0 * 1.0 - 2.0, 1.0 - 6.0 + 0.5, -2.0 + 1.0];
        let s = solve3(a, b).unwrap();
        for (u, v) in s.iter().zip(x) {
            assert!((u - v).abs() < 1e-14);
        }
        assert!(solve3([[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [0.0, 0.0, 1.0]], b).is_none());
    }

    /// Four supports at the corners of a rectangle, the weight at its centre: equal loads (the
    /// most even pattern is the symmetric one); off centre, a tip-over beyond the edge.
    #[test]
    fn even_loads_of_a_rectangle() {
        let corners = [
            [1.0, 2.0, 1.0],
            [1.0, -2.0, 1.0],
            [1.0, 2.0, -1.0],
            [1.0, -2.0, -1.0],
        ];
        let l = even_loads(&corners, [100.0, 0.0, 0.0]).unwrap();
        for f in corners.iter().map(|g| support_load(&l, g)) {
            assert!((f - 25.0).abs() < 1e-12, "{f}");
        }
        assert!(even_loads(&corners, [100.0, 250.0, 0.0]).is_none());
    }
}
