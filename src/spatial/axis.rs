//! Rotations about a joint axis applied to vectors and spatial inertias, with the short form for
//! an axis along a coordinate axis or against one (a rotation about $-n$ by an angle is the
//! rotation about $n$ by the opposite angle: the sine changes sign, exactly).
//!
//! A rotation by the angle with sine $s$ and cosine $c$ about the coordinate axis $n$ changes
//! only the two components $(i, j)$ that follow $n$ cyclically (x: (y, z), y: (z, x), z: (x, y)):
//! $v_i' = c v_i - s v_j$, $v_j' = s v_i + c v_j$. On a symmetric tensor $I' = R I R^\mathsf{T}$
//! it leaves $I_{nn}$, turns $(I_{ni}, I_{nj})$ like a vector and the $(i, j)$ block by the
//! double angle ($C = c^2 - s^2$, $S = 2cs$, $\mu, \delta = (I_{ii} \pm I_{jj})/2$):
//! $I_{ii}' = \mu + C\delta - S I_{ij}$, $I_{jj}' = \mu - C\delta + S I_{ij}$,
//! $I_{ij}' = S\delta + C I_{ij}$.

use super::{rot_axis_sin_cos, Mat3, Scalar, SpatialInertia, Vec3};

/// A joint axis: one of the frame's coordinate axes, the opposite of one, or any other unit
/// vector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Axis<T = f64> {
    /// The x axis.
    X,
    /// The y axis.
    Y,
    /// The z axis.
    Z,
    /// The x axis reversed, $-e_x$.
    NegX,
    /// The y axis reversed, $-e_y$.
    NegY,
    /// The z axis reversed, $-e_z$.
    NegZ,
    /// Any other unit vector.
    Other(Vec3<T>),
}

/// Index of the entry `(a, b)` of a symmetric tensor stored as `[xx, yy, zz, xy, xz, yz]`.
#[inline(always)]
const fn sym(a: usize, b: usize) -> usize {
    match (a, b) {
        (0, 0) => 0,
        (1, 1) => 1,
        (2, 2) => 2,
        (0, 1) | (1, 0) => 3,
        (0, 2) | (2, 0) => 4,
        _ => 5,
    }
}

/// `R I Rᵀ` of a symmetric tensor for the rotation about coordinate axis `n`.
#[inline(always)]
fn turn_tensor<T: Scalar>(t: [T; 6], n: usize, [i, j]: [usize; 2], s: T, c: T) -> [T; 6] {
    let (ii, jj, ij) = (t[sym(i, i)], t[sym(j, j)], t[sym(i, j)]);
    let (ni, nj) = (t[sym(n, i)], t[sym(n, j)]);
    let (two, half) = (T::from_f64(2.0), T::from_f64(0.5));
    let (c2, s2) = (c * c - s * s, two * c * s);
    let (mean, half) = (half * (ii + jj), half * (ii - jj));
    let (a, b) = (c2 * half - s2 * ij, s2 * half + c2 * ij);
    let mut out = t;
    out[sym(i, i)] = mean + a;
    out[sym(j, j)] = mean - a;
    out[sym(i, j)] = b;
    out[sym(n, i)] = c * ni - s * nj;
    out[sym(n, j)] = s * ni + c * nj;
    out
}

impl<T: Scalar> Axis<T> {
    /// Classifies a unit vector (exact comparison: an axis given as `unit_y()` takes the short
    /// form, a computed one that differs in the last bit the general form, equally exact).
    pub(crate) fn classify(a: Vec3<T>) -> Self {
        let is = |u: Vec3<T>| a.x.exact_eq(u.x) && a.y.exact_eq(u.y) && a.z.exact_eq(u.z);
        let neg = |u: Vec3<T>| is(Vec3::new(-u.x, -u.y, -u.z));
        if is(Vec3::unit_x()) {
            Axis::X
        } else if is(Vec3::unit_y()) {
            Axis::Y
        } else if is(Vec3::unit_z()) {
            Axis::Z
        } else if neg(Vec3::unit_x()) {
            Axis::NegX
        } else if neg(Vec3::unit_y()) {
            Axis::NegY
        } else if neg(Vec3::unit_z()) {
            Axis::NegZ
        } else {
            Axis::Other(a)
        }
    }

    /// The axis as a vector.
    #[inline(always)]
    pub(crate) fn vector(self) -> Vec3<T> {
        let e = |n: usize| unit(n, T::one());
        match self {
            Axis::X => e(0),
            Axis::Y => e(1),
            Axis::Z => e(2),
            Axis::NegX => -e(0),
            Axis::NegY => -e(1),
            Axis::NegZ => -e(2),
            Axis::Other(a) => a,
        }
    }

    /// `v + x a`.
    #[inline(always)]
    pub(crate) fn add_scaled(self, v: Vec3<T>, x: T) -> Vec3<T> {
        match self {
            Axis::X => Vec3::new(v.x + x, v.y, v.z),
            Axis::Y => Vec3::new(v.x, v.y + x, v.z),
            Axis::Z => Vec3::new(v.x, v.y, v.z + x),
            Axis::NegX => Vec3::new(v.x - x, v.y, v.z),
            Axis::NegY => Vec3::new(v.x, v.y - x, v.z),
            Axis::NegZ => Vec3::new(v.x, v.y, v.z - x),
            Axis::Other(a) => v + a.scale(x),
        }
    }

    /// `v × (x a)`.
    #[inline(always)]
    pub(crate) fn cross_scaled(self, v: Vec3<T>, x: T) -> Vec3<T> {
        match self {
            Axis::X => cross_unit(0, v, x),
            Axis::Y => cross_unit(1, v, x),
            Axis::Z => cross_unit(2, v, x),
            Axis::NegX => cross_unit(0, v, -x),
            Axis::NegY => cross_unit(1, v, -x),
            Axis::NegZ => cross_unit(2, v, -x),
            Axis::Other(a) => v.cross(a.scale(x)),
        }
    }

    /// `R v`, `R` the rotation about the axis by the angle with sine `s` and cosine `c`.
    #[inline(always)]
    pub(crate) fn rotate(self, v: Vec3<T>, s: T, c: T) -> Vec3<T> {
        match self {
            Axis::X => rotate_unit(0, v, s, c),
            Axis::Y => rotate_unit(1, v, s, c),
            Axis::Z => rotate_unit(2, v, s, c),
            Axis::NegX => rotate_unit(0, v, -s, c),
            Axis::NegY => rotate_unit(1, v, -s, c),
            Axis::NegZ => rotate_unit(2, v, -s, c),
            Axis::Other(a) => rot_axis_sin_cos(a, s, c).mul_vec(v),
        }
    }

    /// `Rᵀ v` (the rotation by the opposite angle).
    #[inline(always)]
    pub(crate) fn unrotate(self, v: Vec3<T>, s: T, c: T) -> Vec3<T> {
        self.rotate(v, -s, c)
    }

    /// The spatial inertia `si` (about the frame origin, which lies on the axis) seen from the
    /// frame rotated by `R`: first moment `R h`, rotational inertia `R I Rᵀ`.
    #[inline(always)]
    pub(crate) fn rotate_inertia(self, si: &SpatialInertia<T>, s: T, c: T) -> SpatialInertia<T> {
        match self {
            Axis::X => rotate_inertia_unit(0, si, s, c),
            Axis::Y => rotate_inertia_unit(1, si, s, c),
            Axis::Z => rotate_inertia_unit(2, si, s, c),
            Axis::NegX => rotate_inertia_unit(0, si, -s, c),
            Axis::NegY => rotate_inertia_unit(1, si, -s, c),
            Axis::NegZ => rotate_inertia_unit(2, si, -s, c),
            Axis::Other(a) => si.rotated(&rot_axis_sin_cos(a, s, c)),
        }
    }
}

/// `x e_n`.
#[inline(always)]
fn unit<T: Scalar>(n: usize, x: T) -> Vec3<T> {
    let z = T::zero();
    match n {
        0 => Vec3::new(x, z, z),
        1 => Vec3::new(z, x, z),
        _ => Vec3::new(z, z, x),
    }
}

/// `v × (x e_n)`.
#[inline(always)]
fn cross_unit<T: Scalar>(n: usize, v: Vec3<T>, x: T) -> Vec3<T> {
    match n {
        0 => Vec3::new(T::zero(), v.z * x, -(v.y * x)),
        1 => Vec3::new(-(v.z * x), T::zero(), v.x * x),
        _ => Vec3::new(v.y * x, -(v.x * x), T::zero()),
    }
}

/// `R v` for the rotation about `e_n` by the angle with sine `s` and cosine `c`.
#[inline(always)]
fn rotate_unit<T: Scalar>(n: usize, v: Vec3<T>, s: T, c: T) -> Vec3<T> {
    match n {
        0 => Vec3::new(v.x, c * v.y - s * v.z, s * v.y + c * v.z),
        1 => Vec3::new(s * v.z + c * v.x, v.y, c * v.z - s * v.x),
        _ => Vec3::new(c * v.x - s * v.y, s * v.x + c * v.y, v.z),
    }
}

/// [`Axis::rotate_inertia`] for the rotation about `e_n`.
#[inline(always)]
fn rotate_inertia_unit<T: Scalar>(
    n: usize,
    si: &SpatialInertia<T>,
    s: T,
    c: T,
) -> SpatialInertia<T> {
    let t = si.inertia_origin;
    let inertia_origin = match n {
        0 => turn_tensor(t, 0, [1, 2], s, c),
        1 => turn_tensor(t, 1, [2, 0], s, c),
        _ => turn_tensor(t, 2, [0, 1], s, c),
    };
    SpatialInertia {
        first_moment: rotate_unit(n, si.first_moment, s, c),
        inertia_origin,
        ..*si
    }
}

/// A fixed rotation (a segment's offset): about a coordinate axis, kept as that axis and the
/// angle's sine and cosine (two components mix), or any other rotation matrix.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum FixedRotation<T = f64> {
    /// About the coordinate axis (`X`, `Y` or `Z`) by the angle with this sine and cosine.
    About(Axis<T>, T, T),
    /// Any other rotation.
    Matrix(Mat3<T>),
}

impl<T: Scalar> FixedRotation<T> {
    /// `None` for the identity; the short form when `r` is exactly a rotation about a coordinate
    /// axis (the unit row and column, and the 2 × 2 block `[[c, −s], [s, c]]`), as `rot_x`,
    /// `rot_y`, `rot_z` build it.
    pub(crate) fn classify(r: &Mat3<T>) -> Option<Self> {
        let m = &r.m;
        let id = Mat3::<T>::identity();
        if (0..9).all(|k| m[k / 3][k % 3].exact_eq(id.m[k / 3][k % 3])) {
            return None;
        }
        let about = |n: usize, [i, j]: [usize; 2]| {
            let unit = (0..3).all(|k| {
                let e = if k == n { T::one() } else { T::zero() };
                m[n][k].exact_eq(e) && m[k][n].exact_eq(e)
            });
            let (c, s) = (m[i][i], m[j][i]);
            (unit && m[j][j].exact_eq(c) && m[i][j].exact_eq(-s)).then_some((s, c))
        };
        Some(if let Some((s, c)) = about(0, [1, 2]) {
            FixedRotation::About(Axis::X, s, c)
        } else if let Some((s, c)) = about(1, [2, 0]) {
            FixedRotation::About(Axis::Y, s, c)
        } else if let Some((s, c)) = about(2, [0, 1]) {
            FixedRotation::About(Axis::Z, s, c)
        } else {
            FixedRotation::Matrix(*r)
        })
    }

    /// `R v`.
    #[inline(always)]
    pub(crate) fn rotate(&self, v: Vec3<T>) -> Vec3<T> {
        match *self {
            FixedRotation::About(a, s, c) => a.rotate(v, s, c),
            FixedRotation::Matrix(ref r) => r.mul_vec(v),
        }
    }

    /// `Rᵀ v`.
    #[inline(always)]
    pub(crate) fn unrotate(&self, v: Vec3<T>) -> Vec3<T> {
        match *self {
            FixedRotation::About(a, s, c) => a.unrotate(v, s, c),
            FixedRotation::Matrix(ref r) => r.tr_mul_vec(v),
        }
    }

    /// The spatial inertia `si` in the rotated axes (about the same point).
    #[inline(always)]
    pub(crate) fn rotate_inertia(&self, si: &SpatialInertia<T>) -> SpatialInertia<T> {
        match *self {
            FixedRotation::About(a, s, c) => a.rotate_inertia(si, s, c),
            FixedRotation::Matrix(ref r) => si.rotated(r),
        }
    }
}

impl<T: Scalar> SpatialInertia<T> {
    /// The same inertia in axes rotated by `r` (first moment `R h`, rotational inertia
    /// `R I Rᵀ`, about the same point).
    #[inline]
    pub(crate) fn rotated(&self, r: &Mat3<T>) -> SpatialInertia<T> {
        let [xx, yy, zz, xy, xz, yz] = self.inertia_origin;
        let i = Mat3::from_rows([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]]);
        let ri = r.mul_mat(&i);
        let e = |a: usize, b: usize| {
            ri.m[a][0] * r.m[b][0] + ri.m[a][1] * r.m[b][1] + ri.m[a][2] * r.m[b][2]
        };
        SpatialInertia {
            first_moment: r.mul_vec(self.first_moment),
            inertia_origin: [e(0, 0), e(1, 1), e(2, 2), e(0, 1), e(0, 2), e(1, 2)],
            ..*self
        }
    }

    /// The same inertia about a point from which the current reference point lies at `r`
    /// (same axes): $h' = h + m r$ and, with $u = h + \tfrac m2 r$,
    /// $I' = I + 2 (r\cdot u) E - (r u^\mathsf{T} + u r^\mathsf{T})$ (the parallel-axis theorem
    /// for a reference point that is not the mass centre).
    #[inline]
    pub(crate) fn shifted(&self, r: Vec3<T>) -> SpatialInertia<T> {
        let h = self.first_moment;
        let two = T::from_f64(2.0);
        let u = h + r.scale(T::from_f64(0.5) * self.mass);
        let [xx, yy, zz, xy, xz, yz] = self.inertia_origin;
        let (ux, uy, uz) = (r.x * u.x, r.y * u.y, r.z * u.z);
        SpatialInertia {
            first_moment: h + r.scale(self.mass),
            inertia_origin: [
                xx + two * (uy + uz),
                yy + two * (ux + uz),
                zz + two * (ux + uy),
                xy - (r.x * u.y + u.x * r.y),
                xz - (r.x * u.z + u.x * r.z),
                yz - (r.y * u.z + u.y * r.z),
            ],
            ..*self
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::chain::RigidBody;
    use crate::spatial::{rot_axis, Transform};

    fn body() -> RigidBody {
        RigidBody::new(
            3.0,
            Vec3::new(0.4, -0.2, 0.7),
            Mat3::from_rows([[0.5, 0.02, -0.03], [0.02, 0.4, 0.01], [-0.03, 0.01, 0.3]]),
        )
    }

    fn close(a: &SpatialInertia, b: &SpatialInertia) {
        let d = (a.first_moment - b.first_moment).norm().max(
            a.inertia_origin
                .iter()
                .zip(&b.inertia_origin)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max),
        );
        assert!(d < 1e-14, "{a:?} vs {b:?}");
        assert_eq!(a.mass, b.mass);
    }

    /// The short forms against the spatial inertia of the body placed by the full rotation
    /// matrix (an independent construction: `RigidBody::transformed` and `from_body`).
    #[test]
    fn axis_rotations_match_the_rotation_matrix() {
        let si = SpatialInertia::from_body(&body(), &Transform::identity());
        let other = Vec3::new(0.3, -0.5, 0.8).scale(1.0 / 0.98_f64.sqrt());
        for axis in [Vec3::unit_x(), Vec3::unit_y(), Vec3::unit_z(), other] {
            for angle in [0.7, -2.3, 3.1] {
                let (s, c) = f64::sin_cos(angle);
                let r = rot_axis(axis, angle);
                let a = Axis::classify(axis);
                let v = Vec3::new(0.3, -1.1, 0.6);
                assert!((a.rotate(v, s, c) - r.mul_vec(v)).norm() < 1e-15);
                assert!((a.unrotate(v, s, c) - r.tr_mul_vec(v)).norm() < 1e-15);
                let reference = SpatialInertia::from_body(&body(), &Transform::from_rotation(r));
                close(&a.rotate_inertia(&si, s, c), &reference);
                close(&si.rotated(&r), &reference);
            }
        }
    }

    /// A reversed coordinate axis is classified as such and every operation equals the
    /// general form about the same vector (`Axis::Other(−e)`), to 1e-15.
    #[test]
    fn reversed_axes_equal_the_general_form() {
        let si = SpatialInertia::from_body(&body(), &Transform::identity());
        let v = Vec3::new(0.3, -1.1, 0.6);
        for (e, reversed) in [
            (Vec3::unit_x(), Axis::NegX),
            (Vec3::unit_y(), Axis::NegY),
            (Vec3::unit_z(), Axis::NegZ),
        ] {
            let a = Axis::classify(-e);
            assert_eq!(a, reversed);
            let general = Axis::Other(-e);
            assert_eq!(a.vector(), general.vector());
            assert!((a.add_scaled(v, 0.7) - general.add_scaled(v, 0.7)).norm() < 1e-15);
            assert!((a.cross_scaled(v, -1.3) - general.cross_scaled(v, -1.3)).norm() < 1e-15);
            for angle in [0.7, -2.3, 3.1] {
                let (s, c) = f64::sin_cos(angle);
                assert!((a.rotate(v, s, c) - general.rotate(v, s, c)).norm() < 1e-15);
                assert!((a.unrotate(v, s, c) - general.unrotate(v, s, c)).norm() < 1e-15);
                let (x, y) = (
                    a.rotate_inertia(&si, s, c),
                    general.rotate_inertia(&si, s, c),
                );
                assert!((x.first_moment - y.first_moment).norm() < 1e-15);
                for (p, r) in x.inertia_origin.iter().zip(&y.inertia_origin) {
                    assert!((p - r).abs() < 1e-15, "{x:?} vs {y:?}");
                }
                assert_eq!(x.mass, y.mass);
            }
        }
    }

    /// The classification finds the elementary rotations and applies them as the matrix does;
    /// anything else stays a matrix.
    #[test]
    fn fixed_rotations_are_classified_and_applied_as_the_matrix() {
        use crate::spatial::{rot_x, rot_y, rot_z};
        assert_eq!(FixedRotation::classify(&Mat3::<f64>::identity()), None);
        let si = SpatialInertia::from_body(&body(), &Transform::identity());
        let v = Vec3::new(0.3, -1.1, 0.6);
        for (r, axis) in [
            (rot_x(0.4), Axis::X),
            (rot_y(-2.2), Axis::Y),
            (rot_z(1.3), Axis::Z),
        ] {
            let f = FixedRotation::classify(&r).unwrap();
            assert!(
                matches!(f, FixedRotation::About(a, _, _) if a == axis),
                "{f:?}"
            );
            assert!((f.rotate(v) - r.mul_vec(v)).norm() < 1e-15);
            assert!((f.unrotate(v) - r.tr_mul_vec(v)).norm() < 1e-15);
            let reference = SpatialInertia::from_body(&body(), &Transform::from_rotation(r));
            close(&f.rotate_inertia(&si), &reference);
        }
        let general = rot_x(0.4) * rot_z(1.3);
        assert_eq!(
            FixedRotation::classify(&general),
            Some(FixedRotation::Matrix(general))
        );
    }

    /// The shift against the body moved by a translation (parallel-axis theorem in
    /// `from_body`).
    #[test]
    fn shift_matches_the_translated_body() {
        let si = SpatialInertia::from_body(&body(), &Transform::identity());
        let r = Vec3::new(-0.8, 1.7, 0.25);
        let reference = SpatialInertia::from_body(&body(), &Transform::from_translation(r));
        close(&si.shifted(r), &reference);
    }
}
