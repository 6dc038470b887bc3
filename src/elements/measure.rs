//! The scalar measures $s(q)$ the elastic elements act on, with exact gradients and Hessians,
//! and the linear spring-damper law on such a measure.
//!
//! Every elastic element of the crate is a linear spring-damper on one scalar function of the
//! coordinates: the distance of two points (point spring, hydraulic cylinder), the length of a
//! cylinder driving a four-bar linkage (a function of one joint angle, `linkage.rs`), the
//! height of a point (support), one coordinate (joint spring). With $V = \tfrac12 k (s - s_0)^2$:
//!
//! $$ \nabla V = k (s - s_0) \nabla s,\qquad
//!    \nabla^2 V = k\, \nabla s \nabla s^{\mathsf T} + k (s - s_0) \nabla^2 s,\qquad
//!    C_e = c\, \nabla s \nabla s^{\mathsf T}, $$
//!
//! and the damping force $-c\,\dot s\,\nabla s = -C_e \dot q$ (since $\dot s = \nabla s \cdot \dot q$).
//! For the distance $l = \lvert d \rvert$, $d = p_b - p_a$, $u = d/l$, $J_d = J_b - J_a$,
//! $H_d = H_b - H_a$:
//!
//! $$ \frac{\partial l}{\partial q_i} = u \cdot J_{d,i},\qquad
//!    \frac{\partial^2 l}{\partial q_i \partial q_j} =
//!    \frac{J_{d,i}\cdot J_{d,j} - (u\cdot J_{d,i})(u \cdot J_{d,j})}{l} + u \cdot H_{d,ij}. $$
//!
//! **Which coordinates a measure depends on.** The height of a point of frame $f$ depends only
//! on the coordinates of the joints on the path from the world to $f$, and a coordinate spring
//! only on its own coordinate. The distance of a point of frame $a$ and a point of frame $b$
//! depends only on the relative placement of the two frames, that is on the coordinates of the
//! joints on the paths from either frame up to their lowest common ancestor (all of them for a
//! ground point): a joint upstream of both moves the two points rigidly together and leaves $l$
//! unchanged for every $q$. So $\nabla l$
//! and $\nabla^2 l$ vanish *identically* on the rows and columns of the common-ancestor
//! coordinates (to first order: $u \cdot (\omega_k \times d) = 0$ since $d = l u$), and for the
//! others only one of the points moves ($\partial l / \partial q_k = u \cdot J_{b,k}$ or
//! $-u \cdot J_{a,k}$; in a serial chain it is always the deeper one). The elements therefore
//! evaluate gradient, Hessian, force and damping only on the range of coordinates from the
//! first below the common ancestor to the deeper segment ([`relative_coordinates`]; coordinates
//! are numbered parents first), with the Jacobian column of a coordinate on another branch
//! zero: the force of a cylinder between adjacent bodies touches one coordinate instead of all
//! of them, and the exact zeros are not left to the rounding of $u \cdot J_b - u \cdot J_a$.

use super::{Attachment, ElementScratch, FourBarLinkage};
use crate::chain::MultibodyChain;
use crate::error::{check_non_negative, Error, Result};
use crate::spatial::{Scalar, Transform, Vec3};
use crate::workspace::Workspace;
use core::ops::Range;

/// What a measure evaluation computes beyond the value and the gradient (which it always
/// writes into `ElementScratch::grad` on `ElementScratch::coords`).
#[derive(Debug, Clone, Copy)]
pub(crate) enum Need<'a> {
    /// Value and gradient only.
    Gradient,
    /// Also the rate $\dot s = \nabla s \cdot \dot q$ for these velocities $\dot q$, in the
    /// same pass as the gradient.
    Rate(&'a [f64]),
    /// Also the Hessian into `ElementScratch::hess` (on `coords × coords`).
    Hessian,
}

/// A measure's value $s$ and, for [`Need::Rate`], its rate $\dot s$ (else 0).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Measured {
    pub(crate) value: f64,
    pub(crate) rate: f64,
}

/// A point as the gradients see it: the segment that carries it (`None`: the ground or a frame
/// no joint moves), its world position and the sign its Jacobian enters with.
#[derive(Clone, Copy)]
pub(crate) struct Side {
    segment: Option<usize>,
    p: Vec3,
    sign: f64,
}

/// `s.grad[k]` $= \sum$ `sign · project(∂p/∂q_k)` over the two sides, for the coordinates
/// `coords` (which become `s.coords`); returns $\sum_k$ `s.grad[k] qd[k]` for [`Need::Rate`]
/// (else 0). The Jacobian column of coordinate $k$ at the world point $p$ is its motion subspace
/// taken at the point, $\omega_k \times p + v_k$ (see
/// [`add_projected_point_jacobian`](crate::kinematics::add_projected_point_jacobian)), where
/// $q_k$ moves the point's segment, and zero where it does not (another branch of the tree).
#[inline(always)]
fn projected_row(
    ws: &Workspace,
    sides: [Side; 2],
    coords: Range<usize>,
    project: impl Fn(Vec3) -> f64,
    need: Need<'_>,
    s: &mut ElementScratch,
) -> f64 {
    s.coords = coords.clone();
    let subspace = &ws.subspace[coords.clone()];
    let grad = &mut s.grad[coords.clone()];
    let column = |k: usize, sk: &crate::spatial::Motion| {
        sides.iter().fold(0.0, |g, side| {
            if side.sign != 0.0 && ws.moves_segment(k, side.segment) {
                g + side.sign * project(sk.at_point(side.p))
            } else {
                g
            }
        })
    };
    match need {
        Need::Rate(qd) => {
            let mut rate = 0.0;
            for ((k, (g, sk)), x) in coords
                .clone()
                .zip(grad.iter_mut().zip(subspace))
                .zip(&qd[coords])
            {
                *g = column(k, sk);
                rate += *g * x;
            }
            rate
        }
        Need::Gradient | Need::Hessian => {
            for (k, (g, sk)) in coords.zip(grad.iter_mut().zip(subspace)) {
                *g = column(k, sk);
            }
            0.0
        }
    }
}

/// The coordinates that change the relative placement of segments `a` and `b` (`None`: the
/// world) lie in the returned range: those on the paths from either segment up to their lowest
/// common ancestor (exclusive). Coordinates above the common ancestor move both points rigidly
/// together; in the range, a coordinate moves at most one of the two segments (every
/// descendant of the ancestor is numbered after it).
#[inline(always)]
pub(crate) fn relative_coordinates(
    ws: &Workspace,
    a: Option<usize>,
    b: Option<usize>,
) -> Range<usize> {
    let end = a.max(b).map_or(0, |k| k + 1);
    // Walk the deeper-numbered side up until the two meet (`None`, the world, sorts first);
    // the last coordinate left on either path is the smallest of the range.
    let (mut x, mut y) = (a, b);
    let mut start = end;
    while x != y {
        if x > y {
            let k = x.expect("x > y, so x is a coordinate");
            start = start.min(k);
            x = ws.parents[k];
        } else {
            let k = y.expect("y > x, so y is a coordinate");
            start = start.min(k);
            y = ws.parents[k];
        }
    }
    start..end
}

/// Whether two points whose squared distance is `l2` coincide to rounding: $l \le 10^{-12}$
/// of their size, with `size2` $= 1 + \lvert p_a\rvert^2 + \lvert p_b\rvert^2$ (m², the
/// world positions, whose rounding the distance carries), compared in squares (no square
/// roots). NaN counts as coinciding.
#[inline(always)]
pub(crate) fn coincide(l2: f64, size2: f64) -> bool {
    l2.is_nan() || l2 <= 1e-24 * size2
}

/// The error of two coinciding attachment points (cold path: the name is formatted only here).
#[cold]
#[inline(never)]
fn coinciding(name: &str, l: f64) -> Error {
    Error::invalid(
        format!("{name}.length"),
        l,
        "the two attachment points coincide: the line of action is undefined",
    )
}

/// Distance of two attachment points, its gradient into `s.grad` (and what `need` asks), on the
/// coordinates between their frames (see the [module documentation](self)).
///
/// # Errors
/// [`Error::InvalidParameter`] if the points coincide (the direction is undefined).
#[inline(always)]
pub(crate) fn distance<C: MultibodyChain + ?Sized>(
    name: &str,
    chain: &C,
    ws: &Workspace,
    a: &Attachment,
    b: &Attachment,
    s: &mut ElementScratch,
    need: Need<'_>,
) -> Result<Measured> {
    let pa = a.position(ws);
    let pb = b.position(ws);
    let d = pb - pa;
    let l2 = d.norm_squared();
    if coincide(l2, 1.0 + pa.norm_squared() + pb.norm_squared()) {
        return Err(coinciding(name, l2.sqrt()));
    }
    let l = l2.sqrt();
    // ∇l = uᵀ (J_b − J_a), nonzero only below the common ancestor, where each coordinate moves
    // one of the two points (in a serial chain: the deeper one).
    let u = d.scale(1.0 / l);
    let (sa, sb) = (a.segment(ws), b.segment(ws));
    let sides = [
        Side {
            segment: sa,
            p: pa,
            sign: -1.0,
        },
        Side {
            segment: sb,
            p: pb,
            sign: 1.0,
        },
    ];
    let coords = relative_coordinates(ws, sa, sb);
    let rate = projected_row(ws, sides, coords, |c| c.dot(u), need, s);
    if let Need::Hessian = need {
        distance_hessian(chain, ws, a, b, u, l, s);
    }
    Ok(Measured { value: l, rate })
}

/// `s.hess` on `s.coords × s.coords` for [`distance`] (after its gradient).
fn distance_hessian<C: MultibodyChain + ?Sized>(
    chain: &C,
    ws: &Workspace,
    a: &Attachment,
    b: &Attachment,
    u: Vec3,
    l: f64,
    s: &mut ElementScratch,
) {
    let n = s.dof;
    // J_d = J_b − J_a (into `jac_a`) for the first term of ∇²l.
    a.jacobian(chain, ws, &mut s.jac_a);
    b.jacobian(chain, ws, &mut s.jac_b);
    for k in s.coords.clone() {
        s.jac_a[k] = s.jac_b[k] - s.jac_a[k];
    }
    a.hessian(chain, ws, s.coords.clone(), &mut s.hess_a);
    b.hessian(chain, ws, s.coords.clone(), &mut s.hess_b);
    let inv_l = 1.0 / l;
    for i in s.coords.clone() {
        for j in s.coords.start..=i {
            let hd = s.hess_b[i * n + j] - s.hess_a[i * n + j];
            let v = (s.jac_a[i].dot(s.jac_a[j]) - s.grad[i] * s.grad[j]) * inv_l + u.dot(hd);
            s.hess[i * n + j] = v;
            s.hess[j * n + i] = v;
        }
    }
}

/// World height `z` (positive down) of a point of a frame, its gradient into `s.grad` (and what
/// `need` asks), on the coordinates of its frame and those upstream.
#[inline(always)]
pub(crate) fn height<C: MultibodyChain + ?Sized>(
    chain: &C,
    ws: &Workspace,
    a: &Attachment,
    s: &mut ElementScratch,
    need: Need<'_>,
) -> Measured {
    // ∇z = the vertical row of the point Jacobian, projected without forming the other rows.
    let p = a.position(ws);
    let seg = a.segment(ws);
    let side = Side {
        segment: seg,
        p,
        sign: 1.0,
    };
    let none = Side {
        segment: None,
        p,
        sign: 0.0,
    };
    let coords = relative_coordinates(ws, None, seg);
    let rate = projected_row(ws, [side, none], coords, |c| c.z, need, s);
    if let Need::Hessian = need {
        let n = s.dof;
        a.hessian(chain, ws, s.coords.clone(), &mut s.hess_a);
        for i in s.coords.clone() {
            for j in s.coords.clone() {
                s.hess[i * n + j] = s.hess_a[i * n + j].z;
            }
        }
    }
    Measured { value: p.z, rate }
}

/// Coordinate `k` itself: gradient $e_k$, Hessian zero.
#[inline(always)]
pub(crate) fn coordinate(q: &[f64], k: usize, s: &mut ElementScratch, need: Need<'_>) -> Measured {
    s.grad[k] = 1.0;
    s.coords = k..k + 1;
    let rate = match need {
        Need::Rate(qd) => qd[k],
        Need::Gradient => 0.0,
        Need::Hessian => {
            s.hess[k * s.dof + k] = 0.0;
            0.0
        }
    };
    Measured { value: q[k], rate }
}

/// The length of a cylinder driving a [`FourBarLinkage`] at the angle of its driven joint
/// $q_k$: gradient $l'\,e_k$, Hessian $l''\,e_k e_k^{\mathsf T}$ (closed form, see
/// `elements/linkage.rs`).
///
/// # Errors
/// [`Error::Linkage`] where the loop cannot close or is at a dead centre.
#[inline(always)]
pub(crate) fn linkage_length(
    linkage: &FourBarLinkage,
    q: &[f64],
    s: &mut ElementScratch,
    need: Need<'_>,
) -> Result<Measured> {
    let k = linkage.coordinate();
    let st = linkage.at(q[k])?;
    s.grad[k] = st.lever_arm;
    s.coords = k..k + 1;
    let rate = match need {
        Need::Rate(qd) => st.lever_arm * qd[k],
        Need::Gradient => 0.0,
        Need::Hessian => {
            s.hess[k * s.dof + k] = st.curvature;
            0.0
        }
    };
    Ok(Measured {
        value: st.length,
        rate,
    })
}

/// Distance $l = \lvert p_b - p_a\rvert$ of two attachment points at the frame placements
/// `world_t_frame` (after each frame's joint, as
/// [`frame_transforms`](crate::kinematics::frame_transforms) gives), in any [`Scalar`]: the
/// value [`distance`] computes, by the same operations.
///
/// # Errors
/// [`Error::InvalidParameter`] if the points coincide (tested on the values, as [`distance`]).
#[inline(always)]
pub(crate) fn distance_at<T: Scalar>(
    name: &str,
    world_t_frame: &[Transform<T>],
    a: &Attachment<T>,
    b: &Attachment<T>,
) -> Result<T> {
    let pa = a.position_in(world_t_frame);
    let pb = b.position_in(world_t_frame);
    let l2 = (pb - pa).norm_squared();
    if coincide(
        l2.value(),
        1.0 + pa.norm_squared().value() + pb.norm_squared().value(),
    ) {
        return Err(coinciding(name, l2.value().sqrt()));
    }
    Ok(l2.sqrt())
}

/// World height $z$ (positive down) of an attachment point at the frame placements
/// `world_t_frame`, in any [`Scalar`] (the value of [`height`]).
#[inline(always)]
pub(crate) fn height_at<T: Scalar>(world_t_frame: &[Transform<T>], a: &Attachment<T>) -> T {
    a.position_in(world_t_frame).z
}

/// Coordinate `k` itself, in any [`Scalar`] (the value of [`coordinate`]).
#[inline(always)]
pub(crate) fn coordinate_at<T: Scalar>(q: &[T], k: usize) -> T {
    q[k]
}

/// The length $l(q_k)$ of a cylinder driving `linkage`, at the angle of its driven joint in
/// `q`, in any [`Scalar`] (the value of [`linkage_length`]).
///
/// # Errors
/// [`Error::Linkage`] where the loop cannot close or is at a dead centre.
#[inline(always)]
pub(crate) fn linkage_length_at<T: Scalar>(linkage: &FourBarLinkage<T>, q: &[T]) -> Result<T> {
    linkage.length_at(q[linkage.coordinate()])
}

/// A linear spring-damper on a scalar measure: $V = \tfrac12 k (s - s_0)^2$, damping force
/// $-c\,\dot s$. Generic over the scalar so that a parameter (a stiffness, a free length) can
/// carry a tangent; the `f64` instance's methods read the measure's gradient (and Hessian) on
/// `sc.coords` only.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SpringLaw<T = f64> {
    pub(crate) stiffness: T,
    pub(crate) free: T,
    pub(crate) damping: T,
}

impl<T: Scalar> SpringLaw<T> {
    /// The law's values ([`Scalar::value`] of each number).
    pub(crate) fn values(&self) -> SpringLaw {
        SpringLaw {
            stiffness: self.stiffness.value(),
            free: self.free.value(),
            damping: self.damping.value(),
        }
    }

    /// An undamped spring of stiffness `stiffness` relaxed at `free`.
    pub(crate) fn undamped(stiffness: T, free: T) -> Self {
        SpringLaw {
            stiffness,
            free,
            damping: T::zero(),
        }
    }

    /// The same law with damping coefficient `damping` (≥ 0, finite, checked on its
    /// [`value`](Scalar::value); `name` prefixes the field in the error).
    pub(crate) fn with_damping(self, name: &str, damping: T) -> Result<Self> {
        check_non_negative(format_args!("{name}.damping"), damping.value())?;
        Ok(SpringLaw { damping, ..self })
    }

    /// The potential $V = \tfrac12 k (s - s_0)^2$ at the measure `s`: the one definition of
    /// every elastic element's energy (see [`Element::potential_at`](super::Element::potential_at)).
    #[inline(always)]
    pub(crate) fn potential(&self, s: T) -> T {
        T::from_f64(0.5) * self.stiffness * (s - self.free) * (s - self.free)
    }
}

impl SpringLaw {
    /// `grad += k (s − s0) ∇s`.
    pub(crate) fn add_gradient(&self, s: f64, sc: &ElementScratch, grad: &mut [f64]) {
        let f = self.stiffness * (s - self.free);
        let r = sc.coords.clone();
        for (g, ds) in grad[r.clone()].iter_mut().zip(&sc.grad[r]) {
            *g += f * ds;
        }
    }

    /// `b += k ∇s∇sᵀ + k (s − s0) ∇²s` (needs the Hessian in `sc`).
    pub(crate) fn add_stiffness(&self, s: f64, sc: &ElementScratch, b: &mut [f64]) {
        let n = sc.dof;
        let f = self.stiffness * (s - self.free);
        for j in sc.coords.clone() {
            for i in sc.coords.clone() {
                b[i + j * n] += self.stiffness * sc.grad[i] * sc.grad[j] + f * sc.hess[i + j * n];
            }
        }
    }

    /// `c += c ∇s∇sᵀ`.
    pub(crate) fn add_damping(&self, sc: &ElementScratch, c: &mut [f64]) {
        if self.damping == 0.0 {
            return;
        }
        let n = sc.dof;
        for j in sc.coords.clone() {
            for i in sc.coords.clone() {
                c[i + j * n] += self.damping * sc.grad[i] * sc.grad[j];
            }
        }
    }

    /// The force along the measure, $k (s - s_0) + c\,\dot s$ (its generalized force is minus
    /// this times $\nabla s$).
    #[inline(always)]
    pub(crate) fn magnitude(&self, m: Measured) -> f64 {
        self.stiffness * (m.value - self.free) + self.damping * m.rate
    }

    /// `f −= (k (s − s0) + c ṡ) ∇s`: the elastic and damping generalized force, for a measure
    /// evaluated with [`Need::Rate`].
    #[inline(always)]
    pub(crate) fn add_forces(&self, m: Measured, sc: &ElementScratch, f: &mut [f64]) {
        let mag = self.magnitude(m);
        let r = sc.coords.clone();
        for (fi, ds) in f[r.clone()].iter_mut().zip(&sc.grad[r]) {
            *fi -= mag * ds;
        }
    }
}
