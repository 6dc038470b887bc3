//! Spatial (6-D) motion and force vectors and rigid-body spatial inertias, all expressed in world
//! axes **at the world origin** (Featherstone, *Rigid Body Dynamics Algorithms*, 2008, ch. 2).
//!
//! A motion $V = (\omega, v)$ holds the angular velocity and the velocity of the body-fixed point
//! that currently coincides with the world origin; the velocity of any body point $p$ is then
//! $v + \omega \times p$. A wrench $W = (n, f)$ holds a moment about the world origin and a force.
//! With everything at one fixed point, the joint motion subspaces need no lever-arm transforms and
//! composite inertias are plain sums, which keeps the recursive algorithms short.

use super::{Transform, Vec3};
use crate::chain::RigidBody;

/// A spatial motion vector (twist or spatial acceleration) at the world origin.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Motion {
    /// Angular part.
    pub(crate) ang: Vec3,
    /// Linear part: velocity (or acceleration) of the body point at the world origin.
    pub(crate) lin: Vec3,
}

/// A spatial force vector: moment about the world origin and force, world axes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Wrench {
    /// Moment about the world origin.
    pub(crate) moment: Vec3,
    /// Force.
    pub(crate) force: Vec3,
}

/// The spatial inertia of a rigid body at the world origin: mass $m$, first moment $h = m c$
/// ($c$ the world mass centre) and rotational inertia about the world origin
/// $I_O = R I_c R^\mathsf{T} + m(\lVert c\rVert^2 E - c c^\mathsf{T})$.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct SpatialInertia {
    /// True for a massless frame (zero mass and inertia): its wrenches vanish.
    pub(crate) massless: bool,
    pub(crate) mass: f64,
    pub(crate) first_moment: Vec3,
    /// $I_O$, symmetric: `[xx, yy, zz, xy, xz, yz]`.
    pub(crate) inertia_origin: [f64; 6],
}

impl Motion {
    #[inline]
    pub(crate) fn new(ang: Vec3, lin: Vec3) -> Self {
        Motion { ang, lin }
    }

    #[inline]
    pub(crate) fn zero() -> Self {
        Motion::default()
    }

    #[inline]
    pub(crate) fn scale(self, s: f64) -> Self {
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
    pub(crate) fn cross_force(self, w: Wrench) -> Wrench {
        Wrench::new(
            self.ang.cross(w.moment) + self.lin.cross(w.force),
            self.ang.cross(w.force),
        )
    }

    /// The power pairing $V \cdot W = \omega \cdot n + v \cdot f$.
    #[inline]
    pub(crate) fn dot(self, w: Wrench) -> f64 {
        self.ang.dot(w.moment) + self.lin.dot(w.force)
    }

    /// The velocity (or the acceleration part linear in the spatial acceleration) of the point
    /// `p` (world coordinates): $v + \omega \times p$.
    #[inline]
    pub(crate) fn at_point(self, p: Vec3) -> Vec3 {
        self.lin + self.ang.cross(p)
    }
}

impl Wrench {
    #[inline]
    pub(crate) fn new(moment: Vec3, force: Vec3) -> Self {
        Wrench { moment, force }
    }

    #[inline]
    pub(crate) fn zero() -> Self {
        Wrench::default()
    }

    #[inline]
    pub(crate) fn add(self, o: Self) -> Self {
        Wrench::new(self.moment + o.moment, self.force + o.force)
    }
}

impl SpatialInertia {
    /// The Newton–Euler equation of one body: the wrench $I a + v \times^* I v$ that gives it
    /// the spatial acceleration `a` at the spatial velocity `v` (zero for a massless body,
    /// without the products).
    #[inline(always)]
    pub(crate) fn newton_euler(&self, v: Motion, a: Motion) -> Wrench {
        if self.massless {
            Wrench::zero()
        } else {
            self.mul_motion(a).add(v.cross_force(self.mul_motion(v)))
        }
    }

    /// The spatial inertia of `body`, carried by a frame placed at `world_t_frame`.
    #[inline(always)]
    pub(crate) fn from_body(body: &RigidBody, world_t_frame: &Transform) -> Self {
        if body.is_massless() {
            return SpatialInertia::zero();
        }
        Self::from_massive_body(body, world_t_frame)
    }

    /// [`from_body`](Self::from_body) for a body known to have mass (the caller has tested
    /// [`RigidBody::is_massless`], for example once when the chain was built).
    #[inline(always)]
    pub(crate) fn from_massive_body(body: &RigidBody, world_t_frame: &Transform) -> Self {
        let m = body.mass;
        let r = &world_t_frame.rotation;
        let c = world_t_frame.transform_point(body.com);
        // R I_c Rᵀ, symmetric: only the upper triangle is formed. A diagonal central inertia
        // (principal axes along the frame, the common case) needs no R I_c product.
        let ic = &body.inertia.m;
        let off_diagonal = ic[0][1].to_bits()
            | ic[0][2].to_bits()
            | ic[1][0].to_bits()
            | ic[1][2].to_bits()
            | ic[2][0].to_bits()
            | ic[2][1].to_bits();
        let ri = if off_diagonal == 0 {
            let mut ri = *r;
            for row in ri.m.iter_mut() {
                for (x, d) in row.iter_mut().zip([ic[0][0], ic[1][1], ic[2][2]]) {
                    *x *= d;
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
            ..SpatialInertia::default()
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
    fn rotational(&self, w: Vec3) -> Vec3 {
        let [xx, yy, zz, xy, xz, yz] = self.inertia_origin;
        Vec3::new(
            xx * w.x + xy * w.y + xz * w.z,
            xy * w.x + yy * w.y + yz * w.z,
            xz * w.x + yz * w.y + zz * w.z,
        )
    }

    /// The momentum $I V = (I_O \omega + h \times v,\ m v + \omega \times h)$.
    #[inline]
    pub(crate) fn mul_motion(&self, v: Motion) -> Wrench {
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
}
