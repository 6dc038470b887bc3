//! Rigid transforms (rotation + translation).

use super::{Mat3, Vec3};
use core::ops::Mul;
use num_traits::Float;

/// A rigid transform `a_t_b`: $p_a = R\,p_b + t$, where `rotation` is $R_{ab}$ (the axes of *b*
/// expressed in *a*, by columns) and `translation` is the origin of *b* in *a*.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transform<T = f64> {
    /// Rotation $R_{ab}$.
    pub rotation: Mat3<T>,
    /// Translation: the origin of *b* in *a*.
    pub translation: Vec3<T>,
}

impl<T: Float> Default for Transform<T> {
    fn default() -> Self {
        Self::identity()
    }
}

impl<T: Float> Transform<T> {
    /// From a rotation and a translation.
    #[inline]
    pub fn new(rotation: Mat3<T>, translation: Vec3<T>) -> Self {
        Transform {
            rotation,
            translation,
        }
    }

    /// The identity.
    #[inline]
    pub fn identity() -> Self {
        Transform::new(Mat3::identity(), Vec3::zeros())
    }

    /// A pure translation.
    #[inline]
    pub fn from_translation(t: Vec3<T>) -> Self {
        Transform::new(Mat3::identity(), t)
    }

    /// A pure rotation.
    #[inline]
    pub fn from_rotation(r: Mat3<T>) -> Self {
        Transform::new(r, Vec3::zeros())
    }

    /// Maps a point of frame *b* into frame *a*.
    #[inline]
    pub fn transform_point(&self, p: Vec3<T>) -> Vec3<T> {
        self.rotation.mul_vec(p) + self.translation
    }

    /// Maps a free vector (direction) of frame *b* into frame *a*.
    #[inline]
    pub fn transform_vector(&self, v: Vec3<T>) -> Vec3<T> {
        self.rotation.mul_vec(v)
    }

    /// The inverse `b_t_a`.
    #[inline]
    pub fn inverse(&self) -> Self {
        let rt = self.rotation.transpose();
        Transform::new(rt, -rt.mul_vec(self.translation))
    }

    /// Composition `a_t_c = self * b_t_c`.
    #[inline]
    pub fn compose(&self, b_t_c: &Self) -> Self {
        Transform::new(
            self.rotation.mul_mat(&b_t_c.rotation),
            self.transform_point(b_t_c.translation),
        )
    }

    /// True if every entry is finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.rotation.is_finite() && self.translation.is_finite()
    }

    /// The placement with `f` applied to each number.
    #[inline]
    pub fn map<U: Float>(&self, f: impl Fn(T) -> U) -> Transform<U> {
        Transform::new(self.rotation.map(&f), self.translation.map(&f))
    }

    /// Converts each entry to another float type.
    #[inline]
    pub fn cast<U: Float>(&self) -> Transform<U> {
        Transform::new(self.rotation.cast(), self.translation.cast())
    }
}

impl<T: Float> Mul for Transform<T> {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        self.compose(&o)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::{rot_x, rot_z};

    #[test]
    fn inverse_and_composition_round_trip() {
        let a = Transform::new(rot_z(0.7) * rot_x(-0.3), Vec3::new(1.0, 2.0, -0.5));
        let b = Transform::new(rot_x(1.1), Vec3::new(-0.2, 0.0, 3.0));
        let p = Vec3::new(0.3, -0.4, 0.9);
        let ab = a * b;
        let direct = a.transform_point(b.transform_point(p));
        assert!((ab.transform_point(p) - direct).norm() < 1e-14);
        let back = a.inverse().transform_point(a.transform_point(p));
        assert!((back - p).norm() < 1e-14);
        let v = Vec3::new(1.0, 0.0, 0.0);
        // Vectors ignore the translation.
        assert!((a.transform_vector(v) - (a.transform_point(v) - a.translation)).norm() < 1e-15);
    }
}
