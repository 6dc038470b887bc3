//! Rigid bodies: mass, mass centre and central inertia tensor.

use crate::error::{Error, Result};
use crate::spatial::{Mat3, Scalar, Transform, Vec3};

/// A rigid body as carried by a joint frame.
///
/// `com` is the mass centre in the carrying frame; `inertia` the inertia tensor about the mass
/// centre, in the carrying frame's axes, in kg·m². A body with zero mass and zero inertia is a
/// massless frame.
///
/// Generic over the scalar (`f64` by default): a body in [`Dual`](crate::spatial::Dual)
/// numbers carries the derivatives of its mass, mass centre and inertia with respect to a
/// parameter through the same formulas.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidBody<T = f64> {
    /// Mass in kg, `≥ 0`.
    pub mass: T,
    /// Mass centre in the carrying frame, m.
    pub com: Vec3<T>,
    /// Inertia tensor about the mass centre, carrying frame's axes, kg·m².
    pub inertia: Mat3<T>,
}

impl<T: Scalar> Default for RigidBody<T> {
    fn default() -> Self {
        Self::massless()
    }
}

impl<T: Scalar> RigidBody<T> {
    /// A body with the given mass, mass centre and central inertia tensor (not validated; see
    /// [`RigidBody::validate`]).
    pub fn new(mass: T, com: Vec3<T>, inertia: Mat3<T>) -> Self {
        RigidBody { mass, com, inertia }
    }

    /// A body whose principal axes are the frame's axes: central inertia `diag(ixx, iyy, izz)`.
    pub fn with_principal_inertia(mass: T, com: Vec3<T>, ixx: T, iyy: T, izz: T) -> Self {
        RigidBody::new(mass, com, Mat3::diagonal(ixx, iyy, izz))
    }

    /// A point mass at `com`.
    pub fn point_mass(mass: T, com: Vec3<T>) -> Self {
        RigidBody::new(mass, com, Mat3::zeros())
    }

    /// A massless frame.
    pub fn massless() -> Self {
        RigidBody::new(T::zero(), Vec3::zeros(), Mat3::zeros())
    }

    /// True for zero mass and zero inertia (a frame that only carries the chain on); a dual
    /// body is massless only if the tangents vanish too ([`Scalar::is_exact_zero`]).
    #[inline]
    pub fn is_massless(&self) -> bool {
        self.mass.is_exact_zero() && self.inertia.m.iter().flatten().all(|x| x.is_exact_zero())
    }

    /// The same body in another scalar, each number mapped by `f` (for example
    /// [`Scalar::value`] to drop the tangents, or [`Dual::constant`](crate::spatial::Dual::constant)).
    pub fn map<U: Scalar>(&self, f: impl Fn(T) -> U) -> RigidBody<U> {
        RigidBody::new(
            f(self.mass),
            Vec3::new(f(self.com.x), f(self.com.y), f(self.com.z)),
            Mat3::from_rows(self.inertia.m.map(|r| r.map(&f))),
        )
    }

    /// A uniform solid cuboid of side lengths `(a, b, c)` along the frame's x, y, z, centred at
    /// `com`: $I_{xx} = m(b^2+c^2)/12$ and cyclically.
    pub fn cuboid(mass: T, com: Vec3<T>, a: T, b: T, c: T) -> Self {
        let k = mass / T::from_f64(12.0);
        RigidBody::with_principal_inertia(
            mass,
            com,
            k * (b * b + c * c),
            k * (a * a + c * c),
            k * (a * a + b * b),
        )
    }

    /// The same body described in another frame: `self` is given in frame *b*, the result in
    /// frame *a*, with `a_t_b` the placement of *b* in *a* ($I_a = R I_b R^\mathsf{T}$).
    pub fn transformed(&self, a_t_b: &Transform<T>) -> Self {
        let r = a_t_b.rotation;
        RigidBody::new(
            self.mass,
            a_t_b.transform_point(self.com),
            r.mul_mat(&self.inertia).mul_mat(&r.transpose()),
        )
    }

    /// The composite of two bodies given in the same frame (parallel-axis theorem):
    /// $m = m_1 + m_2$, $c = (m_1 c_1 + m_2 c_2)/m$,
    /// $I = \sum_i I_i + m_i(\lVert d_i\rVert^2 E - d_i d_i^\mathsf{T})$, $d_i = c_i - c$.
    pub fn combined(&self, other: &RigidBody<T>) -> Self {
        let m = self.mass + other.mass;
        if m.is_exact_zero() {
            return RigidBody::new(T::zero(), Vec3::zeros(), self.inertia + other.inertia);
        }
        let c = (self.com.scale(self.mass) + other.com.scale(other.mass)).scale(T::one() / m);
        let shift = |b: &RigidBody<T>| {
            let d = b.com - c;
            (Mat3::identity().scale(d.norm_squared()) - Mat3::outer(d, d)).scale(b.mass)
        };
        RigidBody::new(
            m,
            c,
            self.inertia + other.inertia + shift(self) + shift(other),
        )
    }

    /// Inertia tensor about the carrying frame's origin (not the mass centre), frame axes:
    /// $I_O = I_c + m(\lVert c\rVert^2 E - c c^\mathsf{T})$.
    pub fn inertia_about_origin(&self) -> Mat3<T> {
        let c = self.com;
        self.inertia
            + (Mat3::identity().scale(c.norm_squared()) - Mat3::outer(c, c)).scale(self.mass)
    }

    /// Checks that the body is physical; `name` prefixes the field names in the error.
    ///
    /// Requires: every number finite; `mass ≥ 0`; the inertia tensor symmetric (to
    /// `1e-9·(1 + max|I_ij|)`), positive semi-definite, and its principal moments satisfying the
    /// triangle inequality $I_1 + I_2 \ge I_3$ (to the same relative tolerance). A dual body is
    /// validated on its values ([`Scalar::value`]).
    pub fn validate(&self, name: impl core::fmt::Display) -> Result<()> {
        self.map(T::value).validate_values(name)
    }
}

impl RigidBody {
    /// [`RigidBody::validate`] of the `f64` body.
    fn validate_values(&self, name: impl core::fmt::Display) -> Result<()> {
        if !self.mass.is_finite() {
            return Err(Error::invalid(
                format!("{name}.mass"),
                self.mass,
                "must be finite",
            ));
        }
        if self.mass < 0.0 {
            return Err(Error::invalid(
                format!("{name}.mass"),
                self.mass,
                "must be non-negative",
            ));
        }
        for (i, v) in self.com.to_array().iter().enumerate() {
            if !v.is_finite() {
                return Err(Error::invalid(
                    format!("{name}.com[{i}]"),
                    *v,
                    "must be finite",
                ));
            }
        }
        let m = &self.inertia.m;
        let mut scale = 0.0_f64;
        for (i, row) in m.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                if !v.is_finite() {
                    return Err(Error::invalid(
                        format!("{name}.inertia[{i}][{j}]"),
                        *v,
                        "must be finite",
                    ));
                }
                scale = scale.max(v.abs());
            }
        }
        let tol = 1e-9 * (1.0 + scale);
        for (i, j) in [(0, 1), (0, 2), (1, 2)] {
            if (m[i][j] - m[j][i]).abs() > tol {
                return Err(Error::invalid(
                    format!("{name}.inertia[{i}][{j}]"),
                    m[i][j],
                    "inertia tensor must be symmetric",
                ));
            }
        }
        let [i1, i2, i3] = symmetric_eigenvalues(&self.inertia);
        if i1 < -tol {
            return Err(Error::invalid(
                format!("{name}.inertia"),
                i1,
                "inertia tensor must be positive semi-definite (principal moment < 0)",
            ));
        }
        if i1 + i2 < i3 - tol {
            return Err(Error::invalid(
                format!("{name}.inertia"),
                i3,
                "principal moments violate the triangle inequality I1 + I2 >= I3",
            ));
        }
        Ok(())
    }
}

/// Eigenvalues of a symmetric 3×3 matrix, ascending (closed form, Smith 1961).
pub(crate) fn symmetric_eigenvalues(a: &Mat3) -> [f64; 3] {
    let m = &a.m;
    let p1 = m[0][1].powi(2) + m[0][2].powi(2) + m[1][2].powi(2);
    let q = a.trace() / 3.0;
    if p1 == 0.0 {
        let mut d = [m[0][0], m[1][1], m[2][2]];
        d.sort_by(f64::total_cmp);
        return d;
    }
    let p2 = (m[0][0] - q).powi(2) + (m[1][1] - q).powi(2) + (m[2][2] - q).powi(2) + 2.0 * p1;
    let p = (p2 / 6.0).sqrt();
    let b = (*a - Mat3::identity().scale(q)).scale(1.0 / p);
    let r = (b.determinant() / 2.0).clamp(-1.0, 1.0);
    let phi = r.acos() / 3.0;
    let e3 = q + 2.0 * p * phi.cos();
    let e1 = q + 2.0 * p * (phi + 2.0 * core::f64::consts::PI / 3.0).cos();
    let e2 = 3.0 * q - e1 - e3;
    let mut d = [e1, e2, e3];
    d.sort_by(f64::total_cmp);
    d
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::{rot_x, rot_z};

    #[test]
    fn eigenvalues_of_rotated_diagonal_tensor() {
        let r = rot_z(0.4) * rot_x(-1.1);
        let i = r
            .mul_mat(&Mat3::diagonal(1.0, 2.0, 2.5))
            .mul_mat(&r.transpose());
        let e = symmetric_eigenvalues(&i);
        for (a, b) in e.iter().zip([1.0, 2.0, 2.5]) {
            assert!((a - b).abs() < 1e-13, "{e:?}");
        }
    }

    #[test]
    fn validation_rejects_unphysical_bodies() {
        let ok = RigidBody::cuboid(10.0, Vec3::new(0.1, 0.0, 0.0), 1.0, 2.0, 3.0);
        assert!(ok.validate("b").is_ok());
        let mut neg = ok;
        neg.mass = -1.0;
        assert!(neg
            .validate("b")
            .unwrap_err()
            .to_string()
            .contains("b.mass"));
        let tri = RigidBody::with_principal_inertia(1.0, Vec3::zeros(), 1.0, 1.0, 2.5);
        assert!(tri
            .validate("b")
            .unwrap_err()
            .to_string()
            .contains("triangle"));
        let mut asym = ok;
        asym.inertia.m[0][1] = 0.5;
        assert!(asym
            .validate("b")
            .unwrap_err()
            .to_string()
            .contains("symmetric"));
        let mut nan = ok;
        nan.com.y = f64::NAN;
        assert!(nan
            .validate("b")
            .unwrap_err()
            .to_string()
            .contains("b.com[1]"));
        assert!(RigidBody::<f64>::massless().validate("b").is_ok());
    }

    #[test]
    fn combination_obeys_parallel_axis_theorem() {
        // Two point masses of 1 kg at x = ±1: composite inertia diag(0, 2, 2) about the origin.
        let a = RigidBody::point_mass(1.0, Vec3::new(1.0, 0.0, 0.0));
        let b = RigidBody::point_mass(1.0, Vec3::new(-1.0, 0.0, 0.0));
        let c = a.combined(&b);
        assert_eq!(c.mass, 2.0);
        assert!(c.com.norm() < 1e-15);
        assert!((c.inertia - Mat3::diagonal(0.0, 2.0, 2.0))
            .m
            .iter()
            .flatten()
            .all(|v| v.abs() < 1e-15));
    }
}
