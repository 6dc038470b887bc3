//! 3×3 matrices and the elementary rotations.

use super::Vec3;
use core::ops::{Add, Mul, Sub};
use num_traits::Float;

/// A 3×3 matrix stored by rows: `m[r][c]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mat3<T = f64> {
    /// The rows.
    pub m: [[T; 3]; 3],
}

impl<T: Float> Default for Mat3<T> {
    fn default() -> Self {
        Self::zeros()
    }
}

impl<T: Float> Mat3<T> {
    /// From rows.
    #[inline]
    pub const fn from_rows(m: [[T; 3]; 3]) -> Self {
        Mat3 { m }
    }

    /// The zero matrix.
    #[inline]
    pub fn zeros() -> Self {
        Mat3 {
            m: [[T::zero(); 3]; 3],
        }
    }

    /// The identity.
    #[inline]
    pub fn identity() -> Self {
        Self::diagonal(T::one(), T::one(), T::one())
    }

    /// A diagonal matrix.
    #[inline]
    pub fn diagonal(a: T, b: T, c: T) -> Self {
        let z = T::zero();
        Mat3 {
            m: [[a, z, z], [z, b, z], [z, z, c]],
        }
    }

    /// The skew-symmetric matrix `[v]×` with `[v]× w = v × w`.
    #[inline]
    pub fn skew(v: Vec3<T>) -> Self {
        let z = T::zero();
        Mat3 {
            m: [[z, -v.z, v.y], [v.z, z, -v.x], [-v.y, v.x, z]],
        }
    }

    /// The outer product `a bᵀ`.
    #[inline]
    pub fn outer(a: Vec3<T>, b: Vec3<T>) -> Self {
        Mat3 {
            m: [
                [a.x * b.x, a.x * b.y, a.x * b.z],
                [a.y * b.x, a.y * b.y, a.y * b.z],
                [a.z * b.x, a.z * b.y, a.z * b.z],
            ],
        }
    }

    /// Column `c` as a vector.
    #[inline]
    pub fn col(&self, c: usize) -> Vec3<T> {
        Vec3::new(self.m[0][c], self.m[1][c], self.m[2][c])
    }

    /// Row `r` as a vector.
    #[inline]
    pub fn row(&self, r: usize) -> Vec3<T> {
        Vec3::from_array(self.m[r])
    }

    /// The transpose.
    #[inline]
    pub fn transpose(&self) -> Self {
        let m = &self.m;
        Mat3 {
            m: [
                [m[0][0], m[1][0], m[2][0]],
                [m[0][1], m[1][1], m[2][1]],
                [m[0][2], m[1][2], m[2][2]],
            ],
        }
    }

    /// Matrix–vector product.
    #[inline]
    pub fn mul_vec(&self, v: Vec3<T>) -> Vec3<T> {
        let m = &self.m;
        Vec3::new(
            m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
            m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
            m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z,
        )
    }

    /// `selfᵀ v` without forming the transpose.
    #[inline]
    pub fn tr_mul_vec(&self, v: Vec3<T>) -> Vec3<T> {
        let m = &self.m;
        Vec3::new(
            m[0][0] * v.x + m[1][0] * v.y + m[2][0] * v.z,
            m[0][1] * v.x + m[1][1] * v.y + m[2][1] * v.z,
            m[0][2] * v.x + m[1][2] * v.y + m[2][2] * v.z,
        )
    }

    /// Matrix product.
    #[inline]
    pub fn mul_mat(&self, o: &Self) -> Self {
        let mut r = Self::zeros();
        for i in 0..3 {
            for j in 0..3 {
                r.m[i][j] =
                    self.m[i][0] * o.m[0][j] + self.m[i][1] * o.m[1][j] + self.m[i][2] * o.m[2][j];
            }
        }
        r
    }

    /// Multiplication by a scalar.
    #[inline]
    pub fn scale(&self, s: T) -> Self {
        let mut r = *self;
        for row in r.m.iter_mut() {
            for v in row.iter_mut() {
                *v = *v * s;
            }
        }
        r
    }

    /// The trace.
    #[inline]
    pub fn trace(&self) -> T {
        self.m[0][0] + self.m[1][1] + self.m[2][2]
    }

    /// The determinant.
    #[inline]
    pub fn determinant(&self) -> T {
        let m = &self.m;
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    }

    /// True if every entry is finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.m.iter().flatten().all(|v| v.is_finite())
    }

    /// The matrix with `f` applied to each entry.
    #[inline]
    pub fn map<U: Float>(&self, f: impl Fn(T) -> U) -> Mat3<U> {
        Mat3 {
            m: self.m.map(|r| r.map(&f)),
        }
    }

    /// Converts each entry to another float type.
    #[inline]
    pub fn cast<U: Float>(&self) -> Mat3<U> {
        let mut r = Mat3::<U>::zeros();
        for i in 0..3 {
            for j in 0..3 {
                r.m[i][j] = U::from(self.m[i][j]).unwrap_or_else(U::nan);
            }
        }
        r
    }
}

impl<T: super::Scalar> Mat3<T> {
    /// Exact test for the identity matrix: the diagonal exactly one, every other entry `+0.0`
    /// bit for bit ([`Scalar::is_zero_bits`](super::Scalar::is_zero_bits); a `-0.0` entry counts
    /// as "not identity", which only selects the general, equally exact path). For a dual
    /// matrix every tangent must be zero too.
    #[inline(always)]
    pub(crate) fn is_identity_bits(&self) -> bool {
        let m = &self.m;
        T::all_zero_bits([m[0][1], m[0][2], m[1][0], m[1][2], m[2][0], m[2][1]])
            && [m[0][0], m[1][1], m[2][2]]
                .iter()
                .all(|d| d.exact_eq(T::one()))
    }
}

impl<T: Float> Add for Mat3<T> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        let mut r = self;
        for i in 0..3 {
            for j in 0..3 {
                r.m[i][j] = r.m[i][j] + o.m[i][j];
            }
        }
        r
    }
}

impl<T: Float> Sub for Mat3<T> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        let mut r = self;
        for i in 0..3 {
            for j in 0..3 {
                r.m[i][j] = r.m[i][j] - o.m[i][j];
            }
        }
        r
    }
}

impl<T: Float> Mul for Mat3<T> {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        self.mul_mat(&o)
    }
}

impl<T: Float> Mul<Vec3<T>> for Mat3<T> {
    type Output = Vec3<T>;
    #[inline]
    fn mul(self, v: Vec3<T>) -> Vec3<T> {
        self.mul_vec(v)
    }
}

/// Elementary rotation about x by `a` (right-hand rule).
#[inline]
pub fn rot_x<T: Float>(a: T) -> Mat3<T> {
    let (s, c) = a.sin_cos();
    let (o, z) = (T::one(), T::zero());
    Mat3::from_rows([[o, z, z], [z, c, -s], [z, s, c]])
}

/// Elementary rotation about y by `a` (right-hand rule).
#[inline]
pub fn rot_y<T: Float>(a: T) -> Mat3<T> {
    let (s, c) = a.sin_cos();
    let (o, z) = (T::one(), T::zero());
    Mat3::from_rows([[c, z, s], [z, o, z], [-s, z, c]])
}

/// Elementary rotation about z by `a` (right-hand rule).
#[inline]
pub fn rot_z<T: Float>(a: T) -> Mat3<T> {
    let (s, c) = a.sin_cos();
    let (o, z) = (T::one(), T::zero());
    Mat3::from_rows([[c, -s, z], [s, c, z], [z, z, o]])
}

/// Rotation by `a` about the unit vector `axis` (Rodrigues' formula,
/// $R = I + \sin a\,\lbrack u\rbrack_\times + (1-\cos a)\,\lbrack u\rbrack_\times^2$).
#[inline]
pub fn rot_axis<T: Float>(axis: Vec3<T>, a: T) -> Mat3<T> {
    let (s, c) = a.sin_cos();
    rot_axis_sin_cos(axis, s, c)
}

/// [`rot_axis`] from the sine `s` and cosine `c` of the angle (when they are already known).
#[inline]
pub fn rot_axis_sin_cos<T: Float>(axis: Vec3<T>, s: T, c: T) -> Mat3<T> {
    let k = Mat3::skew(axis);
    let k2 = k.mul_mat(&k);
    Mat3::identity() + k.scale(s) + k2.scale(T::one() - c)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: &Mat3, b: &Mat3, tol: f64) -> bool {
        a.m.iter()
            .flatten()
            .zip(b.m.iter().flatten())
            .all(|(x, y)| (x - y).abs() <= tol)
    }

    #[test]
    fn elementary_rotations_match_rodrigues_and_are_orthonormal() {
        for &a in &[0.3, -1.2, 2.9] {
            assert!(close(&rot_x(a), &rot_axis(Vec3::unit_x(), a), 1e-15));
            assert!(close(&rot_y(a), &rot_axis(Vec3::unit_y(), a), 1e-15));
            assert!(close(&rot_z(a), &rot_axis(Vec3::unit_z(), a), 1e-15));
            for r in [rot_x(a), rot_y(a), rot_z(a)] {
                assert!(close(&r.mul_mat(&r.transpose()), &Mat3::identity(), 1e-15));
                assert!((r.determinant() - 1.0).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn rotation_about_z_by_quarter_turn_maps_x_to_y() {
        let r = rot_z(core::f64::consts::FRAC_PI_2);
        let v = r * Vec3::unit_x();
        assert!((v - Vec3::unit_y()).norm() < 1e-15);
        // Positive rotation about y tilts x towards −z (with z down: upwards).
        let w = rot_y(0.1_f64) * Vec3::unit_x();
        assert!(w.z < 0.0);
    }

    #[test]
    fn skew_is_cross_product() {
        let a = Vec3::new(0.2, -1.0, 3.0);
        let b = Vec3::new(1.5, 0.5, -0.7);
        assert!((Mat3::skew(a) * b - a.cross(b)).norm() < 1e-15);
    }
}
