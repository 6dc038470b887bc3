//! One segment's transform ${}^{k-1}X_k(q_k)$ and motion subspace in its own frame: the three
//! operations the local-frame algorithms need, each in the short form the segment's shape allows.
//!
//! With $O_k = (R_0, p)$ the fixed offset and $M_k$ the joint motion, frame $k$ sits in frame
//! $k-1$ as $O_k M_k$. A wrench $(n, f)$ about frame $k$'s origin goes to the parent as
//! $f' = E f$, $n' = E n + r \times f'$ with $E$, $r$ that placement's rotation and origin; a
//! motion $(\omega, v)$ of the parent comes to frame $k$ as $\omega_k = E^\mathsf{T}\omega$,
//! $v_k = E^\mathsf{T}(v + \omega \times r)$; a spatial inertia goes to the parent rotated and
//! shifted ([`SpatialInertia::shifted`]). Each is applied as the joint motion and the offset in
//! turn, skipping an offset rotation or translation that is absent.
//!
//! In its own frame a segment's motion subspace is constant: $S_k = (a, 0)$ for a revolute joint
//! about $a$, $(0, a)$ for a prismatic one, so $S_k^\mathsf{T} W$ and $I S_k$ pick components
//! when $a$ is a coordinate axis (and negate them when it is the opposite of one).

use crate::chain::{JointShape, Segment};
use crate::spatial::{Axis, Motion, Scalar, SpatialInertia, Vec3, Wrench};

/// A segment with its joint coordinate: sine and cosine (revolute) or displacement (prismatic).
#[derive(Clone, Copy)]
pub(crate) struct Placed<'a, T = f64> {
    seg: &'a Segment<T>,
    s: T,
    c: T,
    q: T,
}

impl<'a, T: Scalar> Placed<'a, T> {
    /// Segment `seg` at coordinate `q` with `(s, c)` its sine and cosine (used if revolute).
    #[inline(always)]
    pub(crate) fn new(seg: &'a Segment<T>, (s, c): (T, T), q: T) -> Self {
        Placed { seg, s, c, q }
    }

    /// A wrench about frame `k`'s origin in its axes, about frame `k − 1`'s origin in its axes.
    #[inline(always)]
    pub(crate) fn wrench_to_parent(&self, w: Wrench<T>) -> Wrench<T> {
        let link = &self.seg.link;
        let (mut n, mut f) = (w.moment, w.force);
        match link.joint {
            JointShape::Revolute(a) => {
                n = a.rotate(n, self.s, self.c);
                f = a.rotate(f, self.s, self.c);
            }
            JointShape::Prismatic(a) => n += a.cross_scaled(f, -self.q), // (q a) × f
        }
        if let Some(r) = &link.rotation {
            n = r.rotate(n);
            f = r.rotate(f);
        }
        if let Some(p) = link.translation {
            n += p.cross(f);
        }
        Wrench::new(n, f)
    }

    /// A motion of frame `k − 1` (at its origin, its axes), at frame `k`'s origin in its axes.
    #[inline(always)]
    pub(crate) fn motion_from_parent(&self, m: Motion<T>) -> Motion<T> {
        let link = &self.seg.link;
        let (mut w, mut v) = (m.ang, m.lin);
        if let Some(p) = link.translation {
            v += w.cross(p);
        }
        if let Some(r) = &link.rotation {
            w = r.unrotate(w);
            v = r.unrotate(v);
        }
        match link.joint {
            JointShape::Revolute(a) => {
                w = a.unrotate(w, self.s, self.c);
                v = a.unrotate(v, self.s, self.c);
            }
            JointShape::Prismatic(a) => v += a.cross_scaled(w, self.q), // ω × (q a)
        }
        Motion::new(w, v)
    }

    /// A spatial inertia about frame `k`'s origin in its axes, about frame `k − 1`'s origin in
    /// its axes.
    #[inline(always)]
    pub(crate) fn inertia_to_parent(&self, si: &SpatialInertia<T>) -> SpatialInertia<T> {
        let link = &self.seg.link;
        let mut si = match link.joint {
            JointShape::Revolute(a) => a.rotate_inertia(si, self.s, self.c),
            JointShape::Prismatic(a) => si.shifted(a.vector().scale(self.q)),
        };
        if let Some(r) = &link.rotation {
            si = r.rotate_inertia(&si);
        }
        if let Some(p) = link.translation {
            si = si.shifted(p);
        }
        si
    }
}

/// The component of `v` along the axis (a pick for a coordinate axis).
#[inline(always)]
fn along<T: Scalar>(a: Axis<T>, v: Vec3<T>) -> T {
    match a {
        Axis::X => v.x,
        Axis::Y => v.y,
        Axis::Z => v.z,
        Axis::NegX => -v.x,
        Axis::NegY => -v.y,
        Axis::NegZ => -v.z,
        Axis::Other(a) => a.dot(v),
    }
}

/// $S^\mathsf{T} W$ for segment `seg`'s motion subspace $S$ in its frame.
#[inline(always)]
pub(crate) fn project<T: Scalar>(seg: &Segment<T>, w: Wrench<T>) -> T {
    match seg.link.joint {
        JointShape::Revolute(a) => along(a, w.moment),
        JointShape::Prismatic(a) => along(a, w.force),
    }
}

/// $I S$: the momentum of the inertia `si` moving with segment `seg`'s motion subspace (both in
/// its frame): $(I_O a, a \times h)$ for a revolute joint, $(h \times a, m a)$ for a prismatic one
/// (a column of $I_O$ and two components of $h$ when $a$ is a coordinate axis).
#[inline(always)]
pub(crate) fn inertia_times_subspace<T: Scalar>(
    seg: &Segment<T>,
    si: &SpatialInertia<T>,
) -> Wrench<T> {
    let [xx, yy, zz, xy, xz, yz] = si.inertia_origin;
    let h = si.first_moment;
    match seg.link.joint {
        JointShape::Revolute(a) => {
            let moment = match a {
                Axis::X => Vec3::new(xx, xy, xz),
                Axis::Y => Vec3::new(xy, yy, yz),
                Axis::Z => Vec3::new(xz, yz, zz),
                Axis::NegX => -Vec3::new(xx, xy, xz),
                Axis::NegY => -Vec3::new(xy, yy, yz),
                Axis::NegZ => -Vec3::new(xz, yz, zz),
                Axis::Other(a) => return si.mul_motion(Motion::new(a, Vec3::zeros())),
            };
            Wrench::new(moment, a.cross_scaled(h, -T::one()))
        }
        JointShape::Prismatic(a) => Wrench::new(
            a.cross_scaled(h, T::one()),
            a.add_scaled(Vec3::zeros(), si.mass),
        ),
    }
}

/// `m + S x`: the motion `m` plus segment `seg`'s joint moving at rate `x` (both in its frame).
#[inline(always)]
pub(crate) fn add_joint_motion<T: Scalar>(seg: &Segment<T>, m: Motion<T>, x: T) -> Motion<T> {
    match seg.link.joint {
        JointShape::Revolute(a) => Motion::new(a.add_scaled(m.ang, x), m.lin),
        JointShape::Prismatic(a) => Motion::new(m.ang, a.add_scaled(m.lin, x)),
    }
}

/// `m × S x`, the spatial cross product of the motion `m` with segment `seg`'s joint motion at
/// rate `x`: $(\omega \times a x,\ v \times a x)$ (revolute), $(0,\ \omega \times a x)$ (prismatic).
#[inline(always)]
pub(crate) fn cross_joint_motion<T: Scalar>(seg: &Segment<T>, m: Motion<T>, x: T) -> Motion<T> {
    match seg.link.joint {
        JointShape::Revolute(a) => Motion::new(a.cross_scaled(m.ang, x), a.cross_scaled(m.lin, x)),
        JointShape::Prismatic(a) => Motion::new(Vec3::zeros(), a.cross_scaled(m.ang, x)),
    }
}
