//! [`FourBarLinkage`]: the length of a cylinder that drives a body through a four-bar linkage,
//! as an exact function of the body's joint angle (the equations are on the type).

use super::Attachment;
use crate::chain::{JointKind, MultibodyChain};
use crate::error::{check_finite, check_positive, Error, Result};
use crate::spatial::{Scalar, Vec3};
use num_traits::Float;

/// Which of the two assemblies of a four-bar loop (see [`FourBarLinkage`]):
/// the orientation of the triangle rocker pivot $R$, driven pin $K$, rocker–link joint $J$
/// about the driven joint's axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LinkageBranch {
    /// $R \to K \to J$ turns counter-clockwise about the joint axis ($\sigma = +1$).
    CounterClockwise,
    /// $R \to K \to J$ turns clockwise about the joint axis ($\sigma = -1$).
    Clockwise,
}

impl LinkageBranch {
    /// $\sigma = \pm 1$.
    pub fn sign(self) -> f64 {
        match self {
            LinkageBranch::CounterClockwise => 1.0,
            LinkageBranch::Clockwise => -1.0,
        }
    }
}

/// The pins and links of a four-bar linkage driven by a cylinder: what a user writes (frame
/// coordinates, m), resolved against a chain by [`FourBarLinkage::new`]. Generic over the
/// scalar of its numbers (`f64` by default), so that a pin or a link length can carry a
/// [`Dual`](crate::spatial::Dual) tangent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FourBarSpec<T = f64> {
    /// The driven frame $B$ (the bucket): its joint must be revolute. The linkage's ground is
    /// its parent frame $A$ (the arm; the world if it has none).
    pub driven_frame: usize,
    /// The cylinder's barrel pin $C$, in the parent frame.
    pub base_pin: [T; 3],
    /// The rocker's (guide link's) pivot $R$, in the parent frame.
    pub rocker_pivot: [T; 3],
    /// Rocker length $l_r = \lvert J - R\rvert$ (pivot to the rod-end pin $J$), m.
    pub rocker_length: T,
    /// Connecting-link length $l_c = \lvert J - K\rvert$, m.
    pub link_length: T,
    /// The connecting link's pin $K$ on the driven body, in the driven frame.
    pub driven_pin: [T; 3],
    /// The assembly of the loop.
    pub branch: LinkageBranch,
}

/// A [`FourBarSpec`] resolved against a chain: the linkage in the plane of the driven joint,
/// evaluated in closed form by [`at`](Self::at).
///
/// A backhoe's bucket cylinder does not act on the bucket directly: its rod end $J$ is the
/// common pin of a *rocker* (guide link) pivoting on the arm at $R$ and a *connecting link*
/// to the bucket's pin $K$. With the links massless (the common engineering model), the
/// linkage is a transmission: the bucket angle $q$ fixes $K$, the closure of the loop
/// $R \to J \to K$ fixes $J$, and the cylinder's length $l = \lvert J - C\rvert$ from its
/// barrel pin $C$ on the arm is a function $l(q)$ of that one joint angle.
///
/// **Geometry.** The driven frame $B$ turns about its revolute joint (axis $e$) relative to its
/// parent frame $A$, which carries $C$ and $R$; $K$ is fixed in $B$. Every point lies in one
/// plane perpendicular to $e$ (checked), in which the linkage is written in the orthonormal
/// basis $(e_1, e_2 = e \times e_1)$ about the joint's origin $O$, so that a turn by $q$ about
/// $e$ is the plane rotation by $q$:
///
/// $$ K(q) = \mathrm{Rot}(q)\,K_0,\qquad K' = K^{\perp},\qquad K'' = -K, $$
///
/// with $x^\perp = (-x_2, x_1)$ and $K_0$ the pin at $q = 0$. The rocker $\lvert J - R\rvert =
/// l_r$ and the link $\lvert J - K\rvert = l_c$ meet at the intersection of two circles: with
/// $d = K - R$, $D = \lvert d\rvert$,
///
/// $$ a = \frac{l_r^2 - l_c^2 + D^2}{2D},\qquad h = \sqrt{l_r^2 - a^2},\qquad
///    J = R + \frac{a}{D}\,d + \sigma\,\frac{h}{D}\,d^{\perp}, $$
///
/// and the branch $\sigma = \pm 1$ ([`LinkageBranch`]) is the orientation of the triangle
/// $R, K, J$ about $e$: $d \times (J - R) = \sigma h D$. The two branches are the two
/// assemblies of the loop (for a given input, the "open" and the "crossed" one); the branch
/// of a real machine is fixed by its construction and never changes in service, so it is a
/// parameter, not a choice made at run time.
///
/// **Derivatives, exact.** Differentiating the two closure equations
/// $\lvert J - R\rvert^2 = l_r^2$, $\lvert J - K\rvert^2 = l_c^2$ once and twice in $q$, with
/// $u = J - R$, $v = J - K$ and $\Delta = u \times v = u_1 v_2 - u_2 v_1$:
///
/// $$ u \cdot J' = 0,\quad v \cdot J' = v \cdot K'
///    \;\Rightarrow\; J' = \frac{v \cdot K'}{\Delta}\,u^{\perp}, $$
///
/// $$ u \cdot J'' = -\lvert J'\rvert^2 =: r_1,\quad
///    v \cdot J'' = -\lvert J' - K'\rvert^2 + v \cdot K'' =: r_2
///    \;\Rightarrow\; J'' = \frac{r_1\,(v_2, -v_1) + r_2\,u^{\perp}}{\Delta}, $$
///
/// and for the cylinder $w = J - C$, $l = \lvert w\rvert$:
///
/// $$ l' = \frac{w \cdot J'}{l},\qquad l'' = \frac{\lvert J'\rvert^2 + w \cdot J'' - l'^2}{l}. $$
///
/// As a measure $s(q) = l(q_k)$ of the coordinate $k$ of $B$'s joint alone, its gradient is
/// $l'\,e_k$ and its Hessian $l''\,e_k e_k^{\mathsf T}$, so a spring on it,
/// $V = \tfrac12 k (l - l_0)^2$, contributes $k\,l'^2 + k (l - l_0)\,l''$ to $B_{kk}$ alone:
/// a cylinder driving the bucket through its linkage keeps the manipulator block of $B$
/// diagonal, as the paper's is.
///
/// **Where it fails.** $\Delta = l_r l_c \sin\mu$ with the transmission angle $\mu$ between
/// rocker and link. The loop cannot close when $h^2 < 0$ ($D > l_r + l_c$ or
/// $D < \lvert l_r - l_c\rvert$), and it is at a dead centre when $\lvert\sin\mu\rvert \le
/// 10^{-8}$ (rocker and link aligned: $J'$ is unbounded, the cylinder cannot move the body).
/// Both are [`Error::Linkage`] naming the linkage and the angle; so is $K = R$.
///
/// ```
/// use excavator_dynamics::prelude::*;
/// use excavator_dynamics::elements::{FourBarLinkage, FourBarSpec, LinkageBranch};
///
/// // An arm along x with a bucket hinged at x = 2 (axis y).
/// let chain = SerialChain::builder()
///     .frame("arm", Transform::identity(), Joint::fixed(), RigidBody::point_mass(600.0, Vec3::zeros()))
///     .frame("bucket", Transform::from_translation(Vec3::new(2.2, 0.0, 0.0)),
///            Joint::revolute(Vec3::unit_y()), RigidBody::point_mass(500.0, Vec3::new(0.6, 0.0, 0.0)))
///     .build()?;
/// let spec = FourBarSpec {
///     driven_frame: 1,
///     base_pin: [0.23, 0.0, -0.23],
///     rocker_pivot: [1.57, 0.0, -0.12],
///     rocker_length: 0.60,
///     link_length: 0.33,
///     driven_pin: [-0.03, 0.0, 0.25],
///     branch: LinkageBranch::CounterClockwise,
/// };
/// let linkage = FourBarLinkage::new("bucket_linkage", &chain, spec)?;
/// let s = linkage.at(160f64.to_radians())?;
/// assert!((s.length - 1.855).abs() < 1e-3 && (s.lever_arm + 0.111).abs() < 1e-3);
/// // Links of 0.1 m cannot span the 0.4–0.9 m between the rocker pivot and the bucket pin.
/// let short = FourBarSpec { rocker_length: 0.1, link_length: 0.1, ..spec };
/// let e = FourBarLinkage::new("short", &chain, short)?.at(0.0).unwrap_err();
/// assert!(e.to_string().contains("short cannot be assembled"));
/// # Ok::<(), excavator_dynamics::Error>(())
/// ```
///
/// Generic over the scalar of its geometry (`f64` by default): [`length_at`](Self::length_at)
/// is the length in any [`Scalar`], [`at`](Self::at) (`f64`) adds the derivatives in closed
/// form by the same closure of the loop.
#[derive(Debug, Clone, PartialEq)]
pub struct FourBarLinkage<T = f64> {
    name: String,
    spec: FourBarSpec<T>,
    coordinate: usize,
    ground: Option<usize>,
    /// $C$, $R$ and $K_0$ in the plane, about the joint origin.
    base: [T; 2],
    pivot: [T; 2],
    pin0: [T; 2],
    sigma: T,
}

/// The linkage at one joint angle: the cylinder's length and its derivatives, and the
/// rocker–link joint (see [`FourBarLinkage`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FourBarState {
    /// Cylinder length $l = \lvert J - C\rvert$, m.
    pub length: f64,
    /// $l' = dl/dq$, m/rad: the cylinder's lever arm about the driven joint (the joint torque
    /// per unit cylinder force).
    pub lever_arm: f64,
    /// $l'' = d^2l/dq^2$, m/rad².
    pub curvature: f64,
    /// The rocker–link joint $J$ in the plane coordinates $(e_1, e_2)$ about the joint origin, m.
    pub joint: [f64; 2],
    /// The rocker's angular velocity per unit joint rate $d\varphi_r/dq$ (the velocity ratio).
    pub rocker_ratio: f64,
    /// $\sin\mu$ of the transmission angle $\mu$ between rocker and link.
    pub transmission_sine: f64,
}

#[inline(always)]
fn perp<T: Float>(x: [T; 2]) -> [T; 2] {
    [-x[1], x[0]]
}
#[inline(always)]
fn dot<T: Float>(a: [T; 2], b: [T; 2]) -> T {
    a[0] * b[0] + a[1] * b[1]
}
#[inline(always)]
fn cross<T: Float>(a: [T; 2], b: [T; 2]) -> T {
    a[0] * b[1] - a[1] * b[0]
}
#[inline(always)]
fn sub<T: Float>(a: [T; 2], b: [T; 2]) -> [T; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

/// The loop closed at one joint angle (what [`FourBarLinkage::at`] and
/// [`FourBarLinkage::length_at`] share): the driven pin $K$, the rocker–link joint $J$,
/// $u = J - R$, $v = J - K$, $\Delta = u \times v$ and $\sin\mu$.
struct Closure<T> {
    k: [T; 2],
    j: [T; 2],
    u: [T; 2],
    v: [T; 2],
    det: T,
    sin_mu: T,
}

/// Below this $\lvert\sin\mu\rvert$ the linkage is at a dead centre.
const DEAD_CENTRE: f64 = 1e-8;

impl<T: Scalar> FourBarLinkage<T> {
    /// The linkage `spec` on `chain`, named `name` (its errors carry the name).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the field (`name.driven_frame`, `name.rocker_pivot`,
    /// …): a driven frame out of range or whose joint is not revolute, a non-finite point, a
    /// non-positive length, a point off the plane of the linkage (its distance from the
    /// driven pin's plane above $10^{-9}$ of the linkage's size); each number checked on its
    /// [`value`](Scalar::value).
    pub fn new<C: MultibodyChain<T> + ?Sized>(
        name: impl Into<String>,
        chain: &C,
        spec: FourBarSpec<T>,
    ) -> Result<Self> {
        let name = name.into();
        let f = spec.driven_frame;
        if f >= chain.n_frames() {
            return Err(Error::invalid(
                format!("{name}.driven_frame"),
                f as f64,
                "frame index out of range for the chain",
            ));
        }
        let joint = chain.joint(f);
        if joint.kind != JointKind::Revolute {
            return Err(Error::invalid(
                format!("{name}.driven_frame"),
                f as f64,
                "the driven frame's joint must be revolute",
            ));
        }
        let coordinate = chain
            .coordinate_of_frame(f)
            .expect("a revolute joint has a coordinate");
        for (field, p) in [
            ("base_pin", spec.base_pin),
            ("rocker_pivot", spec.rocker_pivot),
            ("driven_pin", spec.driven_pin),
        ] {
            for v in p {
                check_finite(format_args!("{name}.{field}"), v.value())?;
            }
        }
        check_positive(
            format_args!("{name}.rocker_length"),
            spec.rocker_length.value(),
        )?;
        check_positive(format_args!("{name}.link_length"), spec.link_length.value())?;
        // The joint's placement in the parent (P, t) and its axis e = P a in the parent frame.
        let placement = *chain.parent_t_joint(f);
        let e = placement.transform_vector(joint.axis.cast::<T>());
        let e = e.scale(T::one() / e.norm());
        // A basis of the plane: e1 ⟂ e (from the coordinate axis least aligned with e),
        // e2 = e × e1, so that a turn by q about e rotates (e1, e2) coordinates by q.
        let trial = [Vec3::unit_x(), Vec3::unit_y(), Vec3::unit_z()]
            .into_iter()
            .min_by(|a, b| {
                let (a, b) = (a.dot(e).value().abs(), b.dot(e).value().abs());
                a.total_cmp(&b)
            })
            .expect("three axes");
        let e1 = trial - e.scale(trial.dot(e));
        let e1 = e1.scale(T::one() / e1.norm());
        let e2 = e.cross(e1);
        let origin = placement.translation;
        let c = Vec3::from_array(spec.base_pin) - origin;
        let r = Vec3::from_array(spec.rocker_pivot) - origin;
        // K at q = 0 in the parent frame, about the joint origin.
        let k = placement
            .rotation
            .mul_vec(Vec3::from_array(spec.driven_pin));
        let size =
            T::one() + c.norm() + r.norm() + k.norm() + spec.rocker_length + spec.link_length;
        let plane = k.dot(e);
        for (field, p) in [("base_pin", c), ("rocker_pivot", r)] {
            let off = (p.dot(e) - plane).value();
            if off.abs() > 1e-9 * size.value() {
                return Err(Error::invalid(
                    format!("{name}.{field}"),
                    off,
                    "must lie in the linkage's plane (the driven pin's, perpendicular to the joint axis)",
                ));
            }
        }
        let flat = |p: Vec3<T>| [p.dot(e1), p.dot(e2)];
        Ok(FourBarLinkage {
            name,
            spec,
            coordinate,
            ground: chain.parent(f),
            base: flat(c),
            pivot: flat(r),
            pin0: flat(k),
            sigma: T::from_f64(spec.branch.sign()),
        })
    }

    /// The linkage's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// What it was built from.
    pub fn spec(&self) -> &FourBarSpec<T> {
        &self.spec
    }

    /// The frame that carries the barrel pin and the rocker pivot (the driven frame's parent;
    /// `None`: the world).
    pub fn ground_frame(&self) -> Option<usize> {
        self.ground
    }

    /// The cylinder's barrel pin $C$ as an attachment on the [ground frame](Self::ground_frame).
    pub fn base_attachment(&self) -> Attachment<T> {
        Attachment {
            frame: self.ground,
            point: Vec3::from_array(self.spec.base_pin),
        }
    }

    /// The connecting link's pin $K$ as an attachment on the driven frame.
    pub fn driven_attachment(&self) -> Attachment<T> {
        Attachment::on_frame(
            self.spec.driven_frame,
            Vec3::from_array(self.spec.driven_pin),
        )
    }

    /// The coordinate of the driven joint, the only one the cylinder length depends on.
    pub fn coordinate(&self) -> usize {
        self.coordinate
    }

    /// Checks the linkage still fits `chain` (the driven frame exists, its coordinate is the
    /// one it was resolved with).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `name.driven_frame`.
    pub(crate) fn check<S: Scalar, C: MultibodyChain<S> + ?Sized>(&self, chain: &C) -> Result<()> {
        let f = self.spec.driven_frame;
        if f < chain.n_frames() && chain.coordinate_of_frame(f) == Some(self.coordinate) {
            Ok(())
        } else {
            Err(Error::invalid(
                format!("{}.driven_frame", self.name),
                f as f64,
                "the chain is not the one the linkage was resolved against",
            ))
        }
    }

    /// The cylinder length $l(q) = \lvert J - C\rvert$ at joint angle `angle` (rad), in any
    /// [`Scalar`]: the value of [`at`](Self::at) by the same closure of the loop, without the
    /// derivatives (with a [`Dual`](crate::spatial::Dual) angle or geometry, its tangent is
    /// the exact derivative).
    ///
    /// # Errors
    /// As [`at`](Self::at) (tested on the values).
    #[inline]
    pub fn length_at(&self, angle: T) -> Result<T> {
        let closure = self.close(angle)?;
        self.cylinder_length(angle, closure.j)
    }

    /// Closes the loop at `angle`: $K(q)$, the circle intersection $J$ and the transmission
    /// angle (checked on the values).
    #[inline(always)]
    fn close(&self, angle: T) -> Result<Closure<T>> {
        if !angle.value().is_finite() {
            return Err(self.fails(angle.value(), "the joint angle is not finite"));
        }
        let (lr, lc) = (self.spec.rocker_length, self.spec.link_length);
        let (s, c) = angle.sin_cos();
        let k = [
            c * self.pin0[0] - s * self.pin0[1],
            s * self.pin0[0] + c * self.pin0[1],
        ];
        let d = sub(k, self.pivot);
        let dd = dot(d, d);
        if dd.value().is_nan() || dd.value() <= 1e-24 * (lr * lr + lc * lc).value() {
            return Err(self.fails(angle.value(), "the driven pin meets the rocker pivot"));
        }
        let dn = dd.sqrt();
        let a = (lr * lr - lc * lc + dd) / (T::from_f64(2.0) * dn);
        let h2 = lr * lr - a * a;
        if h2.value().is_nan() || h2.value() < 0.0 {
            return Err(self.fails(
                angle.value(),
                "the loop cannot close (the pins are farther apart than the links reach)",
            ));
        }
        let h = h2.sqrt();
        let dp = perp(d);
        let j = [
            self.pivot[0] + (a * d[0] + self.sigma * h * dp[0]) / dn,
            self.pivot[1] + (a * d[1] + self.sigma * h * dp[1]) / dn,
        ];
        let u = sub(j, self.pivot);
        let v = sub(j, k);
        let det = cross(u, v);
        let sin_mu = det / (lr * lc);
        if sin_mu.value().is_nan() || sin_mu.value().abs() <= DEAD_CENTRE {
            return Err(self.fails(
                angle.value(),
                "dead centre (rocker and connecting link aligned): the cylinder cannot move the joint",
            ));
        }
        Ok(Closure {
            k,
            j,
            u,
            v,
            det,
            sin_mu,
        })
    }

    /// $l = \lvert J - C\rvert$ for the rocker–link joint `j` (checked positive on the value).
    #[inline(always)]
    fn cylinder_length(&self, angle: T, j: [T; 2]) -> Result<T> {
        let w = sub(j, self.base);
        let l = dot(w, w).sqrt();
        if l.value().is_nan() || l.value() <= 0.0 {
            return Err(self.fails(
                angle.value(),
                "the rod-end pin meets the cylinder's base pin",
            ));
        }
        Ok(l)
    }

    /// The error of a pose where the linkage fails (cold path).
    #[cold]
    #[inline(never)]
    fn fails(&self, angle: f64, reason: &'static str) -> Error {
        Error::Linkage {
            linkage: self.name.clone(),
            angle,
            reason,
        }
    }
}

impl FourBarLinkage {
    /// The cylinder length and its first and second derivatives at joint angle `angle` (rad),
    /// in closed form.
    ///
    /// # Errors
    /// [`Error::Linkage`] naming the linkage when the loop cannot close at `angle`, is at a
    /// dead centre, or `angle` is not finite.
    #[inline]
    pub fn at(&self, angle: f64) -> Result<FourBarState> {
        let Closure {
            k,
            j,
            u,
            v,
            det,
            sin_mu,
        } = self.close(angle)?;
        let lr = self.spec.rocker_length;
        let k1 = perp(k);
        let k2 = [-k[0], -k[1]];
        let up = perp(u);
        let g = dot(v, k1) / det;
        let j1 = [g * up[0], g * up[1]];
        let r1 = -dot(j1, j1);
        let jk = sub(j1, k1);
        let r2 = -dot(jk, jk) + dot(v, k2);
        let j2 = [
            (r1 * v[1] + r2 * up[0]) / det,
            (-r1 * v[0] + r2 * up[1]) / det,
        ];
        let l = self.cylinder_length(angle, j)?;
        let w = sub(j, self.base);
        let l1 = dot(w, j1) / l;
        let l2 = (dot(j1, j1) + dot(w, j2) - l1 * l1) / l;
        Ok(FourBarState {
            length: l,
            lever_arm: l1,
            curvature: l2,
            joint: j,
            rocker_ratio: cross(u, j1) / (lr * lr),
            transmission_sine: sin_mu,
        })
    }
}
