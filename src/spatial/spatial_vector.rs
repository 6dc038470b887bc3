//! Spatial (6-D) motion and force vectors and rigid-body spatial inertias, all expressed in world
//! axes **at the world origin** (Featherstone, *Rigid Body Dynamics Algorithms*, 2008, ch. 2).
//!
//! A motion $V = (\omega, v)$ holds the angular velocity and the velocity of the body-fixed point
//! that currently coincides with the world origin; the velocity of any body point $p$ is then
//! $v + \omega \times p$. A wrench $W = (n, f)$ holds a moment about the world origin and a force.
//! With everything at one fixed point, the joint motion subspaces need no lever-arm transforms and
//! composite inertias are plain sums, which keeps the recursive algorithms short.

use super::{Scalar, Transform, Vec3};
use crate::chain::RigidBody;

/// A spatial motion vector (twist or spatial acceleration) at the world origin.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Motion<T = f64> {
    /// Angular part.
    pub(crate) ang: Vec3<T>,
    /// Linear part: velocity (or acceleration) of the body point at the world origin.
    pub(crate) lin: Vec3<T>,
}

/// A spatial force vector: moment about the world origin and force, world axes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Wrench<T = f64> {
    /// Moment about the world origin.
    pub(crate) moment: Vec3<T>,
    /// Force.
    pub(crate) force: Vec3<T>,
}

/// The spatial inertia of a rigid body at the world origin: mass $m$, first moment $h = m c$
/// ($c$ the world mass centre) and rotational inertia about the world origin
/// $I_O = R I_c R^\mathsf{T} + m(\lVert c\rVert^2 E - c c^\mathsf{T})$.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct SpatialInertia<T = f64> {
    /// True for a massless frame (zero mass and inertia): its wrenches vanish.
    pub(crate) massless: bool,
    pub(crate) mass: T,
    pub(crate) first_moment: Vec3<T>,
    /// $I_O$, symmetric: `[xx, yy, zz, xy, xz, yz]`.
    pub(crate) inertia_origin: [T; 6],
}

impl<T: Scalar> Motion<T> {
    #[inline]
    pub(crate) fn new(ang: Vec3<T>, lin: Vec3<T>) -> Self {
        Motion { ang, lin }
    }

    #[inline]
    pub(crate) fn zero() -> Self {
        Motion::new(Vec3::zeros(), Vec3::zeros())
    }

    #[inline]
    pub(crate) fn scale(self, s: T) -> Self {
        Motion::new(self.ang.scale(s), self.lin.scale(s))
    }

    #[inline]
    pub(crate) fn add(self, o: Self) -> Self {
        Motion::new(self.ang + o.ang, self.lin + o.lin)
    }

    /// The motion cross product $V \times M = (\omega \times m_\omega,\ \omega \times m_v + v \times m_\omega)$:
    /// the rate of change of a motion vector `m` fixed in a body moving with `self`.
    #[inline]
    pub(crate) fn cross(self, m: Self) -> Self {
        Motion::new(
            self.ang.cross(m.ang),
            self.ang.cross(m.lin) + self.lin.cross(m.ang),
        )
    }

    /// The force cross product $V \times^{*} W = (\omega \times n + v \times f,\ \omega \times f)$.
    #[inline]
    pub(crate) fn cross_force(self, w: Wrench<T>) -> Wrench<T> {
        Wrench::new(
            self.ang.cross(w.moment) + self.lin.cross(w.force),
            self.ang.cross(w.force),
        )
    }

    /// The power pairing $V \cdot W = \omega \cdot n + v \cdot f$.
    #[inline]
    pub(crate) fn dot(self, w: Wrench<T>) -> T {
        self.ang.dot(w.moment) + self.lin.dot(w.force)
    }

    /// The velocity (or the acceleration part linear in the spatial acceleration) of the point
    /// `p` (world coordinates): $v + \omega \times p$.
    #[inline]
    pub(crate) fn at_point(self, p: Vec3<T>) -> Vec3<T> {
        self.lin + self.ang.cross(p)
    }
}

impl<T: Scalar> Wrench<T> {
    #[inline]
    pub(crate) fn new(moment: Vec3<T>, force: Vec3<T>) -> Self {
        Wrench { moment, force }
    }

    #[inline]
    pub(crate) fn zero() -> Self {
        Wrench::new(Vec3::zeros(), Vec3::zeros())
    }

    #[inline]
    pub(crate) fn add(self, o: Self) -> Self {
        Wrench::new(self.moment + o.moment, self.force + o.force)
    }
}

impl<T: Scalar> SpatialInertia<T> {
    /// The Newton–Euler equation of one body: the wrench $I a + v \times^* I v$ that gives it
    /// the spatial acceleration `a` at the spatial velocity `v` (zero for a massless body,
    /// without the products).
    #[inline(always)]
    pub(crate) fn newton_euler(&self, v: Motion<T>, a: Motion<T>) -> Wrench<T> {
        if self.massless {
            Wrench::zero()
        } else {
            self.mul_motion(a).add(v.cross_force(self.mul_motion(v)))
        }
    }

    /// The spatial inertia of `body`, carried by a frame placed at `world_t_frame`.
    #[inline(always)]
    pub(crate) fn from_body(body: &RigidBody<T>, world_t_frame: &Transform<T>) -> Self {
        if body.is_massless() {
            return SpatialInertia::zero();
        }
        Self::from_massive_body(body, world_t_frame)
    }

    /// [`from_body`](Self::from_body) for a body known to have mass (the caller has tested
    /// [`RigidBody::is_massless`], for example once when the chain was built).
    #[inline(always)]
    pub(crate) fn from_massive_body(body: &RigidBody<T>, world_t_frame: &Transform<T>) -> Self {
        let m = body.mass;
        let r = &world_t_frame.rotation;
        let c = world_t_frame.transform_point(body.com);
        // R I_c Rᵀ, symmetric: only the upper triangle is formed. A diagonal central inertia
        // (principal axes along the frame, the common case) needs no R I_c product.
        let ic = &body.inertia.m;
        let diagonal =
            T::all_zero_bits([ic[0][1], ic[0][2], ic[1][0], ic[1][2], ic[2][0], ic[2][1]]);
        let ri = if diagonal {
            let mut ri = *r;
            for row in ri.m.iter_mut() {
                for (x, d) in row.iter_mut().zip([ic[0][0], ic[1][1], ic[2][2]]) {
                    *x = *x * d;
                }
            }
            ri
        } else {
            r.mul_mat(&body.inertia)
        };
        // Upper triangle of (R I_c) Rᵀ, then the parallel-axis shift to the world origin.
        let e = |a: usize, b: usize| {
            ri.m[a][0] * r.m[b][0] + ri.m[a][1] * r.m[b][1] + ri.m[a][2] * r.m[b][2]
        };
        let h = c.scale(m);
        let (hx, hy, hz) = (h.x, h.y, h.z);
        let (cx, cy, cz) = (c.x, c.y, c.z);
        SpatialInertia {
            massless: false,
            mass: m,
            first_moment: h,
            inertia_origin: [
                e(0, 0) + (hy * cy + hz * cz),
                e(1, 1) + (hx * cx + hz * cz),
                e(2, 2) + (hx * cx + hy * cy),
                e(0, 1) - hx * cy,
                e(0, 2) - hx * cz,
                e(1, 2) - hy * cz,
            ],
        }
    }

    /// The inertia of nothing (massless: its wrenches vanish).
    #[inline]
    pub(crate) fn zero() -> Self {
        SpatialInertia {
            massless: true,
            mass: T::zero(),
            first_moment: Vec3::zeros(),
            inertia_origin: [T::zero(); 6],
        }
    }

    /// The sum of two inertias (a composite body).
    #[inline]
    pub(crate) fn add(&self, o: &Self) -> Self {
        let (a, b) = (&self.inertia_origin, &o.inertia_origin);
        SpatialInertia {
            massless: self.massless && o.massless,
            mass: self.mass + o.mass,
            first_moment: self.first_moment + o.first_moment,
            inertia_origin: [
                a[0] + b[0],
                a[1] + b[1],
                a[2] + b[2],
                a[3] + b[3],
                a[4] + b[4],
                a[5] + b[5],
            ],
        }
    }

    /// $I_O \omega$.
    #[inline]
    fn rotational(&self, w: Vec3<T>) -> Vec3<T> {
        let [xx, yy, zz, xy, xz, yz] = self.inertia_origin;
        Vec3::new(
            xx * w.x + xy * w.y + xz * w.z,
            xy * w.x + yy * w.y + yz * w.z,
            xz * w.x + yz * w.y + zz * w.z,
        )
    }

    /// The momentum $I V = (I_O \omega + h \times v,\ m v + \omega \times h)$.
    #[inline]
    pub(crate) fn mul_motion(&self, v: Motion<T>) -> Wrench<T> {
        Wrench::new(
            self.rotational(v.ang) + self.first_moment.cross(v.lin),
            v.lin.scale(self.mass) + v.ang.cross(self.first_moment),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::{rot_x, rot_z, Mat3};

    /// The kinetic energy ½ Vᵀ I V of a body equals ½ m |v_c|² + ½ ω·(R I_c Rᵀ) ω computed from
    /// the mass-centre velocity (König's theorem); both are O(1) quantities built from O(1)
    /// numbers, so 1e-13 absolute is a few ulps.
    #[test]
    fn spatial_energy_matches_koenig() {
        let body = RigidBody::new(
            3.0,
            Vec3::new(0.4, -0.2, 0.7),
            Mat3::from_rows([[0.5, 0.02, -0.03], [0.02, 0.4, 0.01], [-0.03, 0.01, 0.3]]),
        );
        let t = Transform::new(rot_z(0.7) * rot_x(-0.4), Vec3::new(1.0, -0.5, 0.3));
        let si = SpatialInertia::from_body(&body, &t);
        let v = Motion::new(Vec3::new(0.3, -1.1, 0.6), Vec3::new(-0.2, 0.5, 0.9));
        let e_spatial = 0.5 * v.dot(si.mul_motion(v));
        let c = t.transform_point(body.com);
        let vc = v.at_point(c);
        let ic = t
            .rotation
            .mul_mat(&body.inertia)
            .mul_mat(&t.rotation.transpose());
        let e_koenig = 0.5 * body.mass * vc.norm_squared() + 0.5 * v.ang.dot(ic.mul_vec(v.ang));
        assert!(
            (e_spatial - e_koenig).abs() < 1e-13,
            "{e_spatial} vs {e_koenig}"
        );
    }

    /// In dual numbers the spatial inertia carries its derivative: along a mass centre and a
    /// frame angle moving together, against the central difference of the `f64` inertia
    /// (h = 1e-5; the entries are smooth and O(1), truncation ~h² ≈ 1e-10).
    #[test]
    fn dual_inertia_carries_the_derivative() {
        use crate::spatial::{Dual, Scalar};
        let body = |s: f64| {
            RigidBody::new(
                3.0 + s,
                Vec3::new(0.4 + s, -0.2, 0.7),
                Mat3::from_rows([[0.5, 0.02, -0.03], [0.02, 0.4, 0.01], [-0.03, 0.01, 0.3]]),
            )
        };
        let place =
            |s: f64| Transform::new(rot_z(0.7 + s) * rot_x(-0.4), Vec3::new(1.0, -0.5, 0.3));
        let lift = |x: f64| Dual::new(x, 0.0);
        let mut db = body(0.0).map(lift);
        db.mass.eps = 1.0;
        db.com.x.eps = 1.0;
        let t0 = place(0.0);
        let dt = Transform::new(
            rot_z(Dual::new(0.7, 1.0)) * rot_x(Dual::constant(-0.4)),
            Vec3::new(lift(1.0), lift(-0.5), lift(0.3)),
        );
        let d = SpatialInertia::from_body(&db, &dt);
        let h = 1e-5;
        let (p, m) = (
            SpatialInertia::from_body(&body(h), &place(h)),
            SpatialInertia::from_body(&body(-h), &place(-h)),
        );
        let fd = |a: f64, b: f64| (a - b) / (2.0 * h);
        assert_eq!(
            d.mass.value(),
            SpatialInertia::from_body(&body(0.0), &t0).mass
        );
        assert!((d.mass.eps - 1.0).abs() < 1e-15);
        for k in 0..6 {
            let e = fd(p.inertia_origin[k], m.inertia_origin[k]);
            assert!((d.inertia_origin[k].eps - e).abs() < 1e-8, "I[{k}]");
        }
        let h1 = (p.first_moment - m.first_moment).scale(0.5 / h);
        let dh = Vec3::new(
            d.first_moment.x.eps,
            d.first_moment.y.eps,
            d.first_moment.z.eps,
        );
        assert!((dh - h1).norm() < 1e-8);
    }
}
