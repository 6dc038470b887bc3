//! [`ExcavatorGeometry`]: every number of the excavator model in a generic scalar, and its
//! energies, from which $A(q)$ and $B(q)$ follow by differentiation (see the
//! [module documentation](super)).

use crate::chain::Joint;
use crate::elements::{chamber_volumes_at, cylinder_areas, oil_spring_stiffness};
use crate::error::{check_finite_slice, Result};
use crate::excavator::{
    even_loads, frame_joints, frame_offsets, frames, loads_from_multipliers, parallel_equivalent,
    tipping_error, CylinderId, Excavator, ExcavatorParams,
};
use crate::kinematics::chain_placements;
use crate::spatial::Dual;
use crate::spatial::{Mat3, Transform, Vec3};
use crate::system::StiffnessChoice;
use faer::Mat;
use num_traits::Float;

/// Scalars built from a value and a tangent: `f64` keeps the value, `Dual<f64>` both.
pub(crate) trait Seed: crate::spatial::Scalar {
    /// The scalar of value `v` and tangent `t`.
    fn seed(v: f64, t: f64) -> Self;
}

impl Seed for f64 {
    fn seed(v: f64, _t: f64) -> f64 {
        v
    }
}

impl Seed for Dual<f64> {
    fn seed(v: f64, t: f64) -> Dual<f64> {
        Dual::new(v, t)
    }
}

/// A rigid body on a frame: mass, mass centre and central inertia in the frame.
#[derive(Debug, Clone, Copy)]
struct Body<T> {
    frame: usize,
    mass: T,
    com: Vec3<T>,
    inertia: Mat3<T>,
}

/// A support: a point of the undercarriage frame on a vertical spring.
#[derive(Debug, Clone, Copy)]
struct Support<T> {
    point: Vec3<T>,
    stiffness: T,
    free_height: T,
}

/// A locked cylinder: an oil spring between two pins.
#[derive(Debug, Clone, Copy)]
struct Cylinder<T> {
    frame_a: usize,
    pin_a: Vec3<T>,
    frame_b: usize,
    pin_b: Vec3<T>,
    stiffness: T,
    free_length: T,
}

/// The excavator's geometry, inertia and springs in the scalar `T`: the frame offsets, the
/// bodies (bucket and payload as two bodies on the bucket frame), gravity, the supports with
/// the free heights of the levelling preloads, the cylinders with their locked stiffness and
/// length. Built by the same generic code as [`Excavator`] (frame offsets, levelling Newton
/// solve, cylinder formulas); its energies are generic in a second scalar so that nested
/// [`Dual`] numbers give exact derivatives with respect to $q$ and to the parameters.
///
/// ```
/// use excavator_dynamics::prelude::*;
/// use excavator_dynamics::sensitivity::ExcavatorGeometry;
/// let ex = Excavator::bth600();
/// let g = ExcavatorGeometry::of(&ex)?;
/// let q = ex.static_equilibrium()?;
/// let a = g.mass_matrix(&q)?;
/// assert!((a[(0, 0)] - 10_633.0).abs() < 1e-9);
/// # Ok::<(), excavator_dynamics::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct ExcavatorGeometry<T = f64> {
    offsets: [Transform<T>; 7],
    joints: [Joint; 7],
    bodies: Vec<Body<T>>,
    gravity: T,
    supports: Vec<Support<T>>,
    cylinders: Vec<Cylinder<T>>,
}

/// Selects one part's body parameters.
type PartOf = fn(&ExcavatorParams) -> &crate::excavator::BodyParams;

/// Reads the scalars of a parameter set and of its tangent set together.
struct Source<'a> {
    value: &'a ExcavatorParams,
    tangent: &'a ExcavatorParams,
}

impl Source<'_> {
    fn get<T: Seed>(&self, f: impl Fn(&ExcavatorParams) -> f64) -> T {
        T::seed(f(self.value), f(self.tangent))
    }

    fn point<T: Seed>(&self, f: impl Fn(&ExcavatorParams) -> [f64; 3]) -> [T; 3] {
        let (v, t) = (f(self.value), f(self.tangent));
        [
            T::seed(v[0], t[0]),
            T::seed(v[1], t[1]),
            T::seed(v[2], t[2]),
        ]
    }
}

/// The lift of a vector into a wider scalar.
fn lift_vec<T: Float, V: Float>(v: Vec3<T>, f: &impl Fn(T) -> V) -> Vec3<V> {
    Vec3::new(f(v.x), f(v.y), f(v.z))
}

/// The lift of a matrix into a wider scalar.
fn lift_mat<T: Float, V: Float>(m: &Mat3<T>, f: &impl Fn(T) -> V) -> Mat3<V> {
    Mat3::from_rows(m.m.map(|r| r.map(f)))
}

/// Value and tangent parts of a dual matrix.
fn split_mat<V: Float>(m: &Mat3<Dual<V>>) -> (Mat3<V>, Mat3<V>) {
    (
        Mat3::from_rows(m.m.map(|r| r.map(|x| x.re))),
        Mat3::from_rows(m.m.map(|r| r.map(|x| x.eps))),
    )
}

/// The coordinates seeded along coordinate `k` (tangent $e_k$).
fn seeded_q<V: Float>(q: &[V; 6], k: usize) -> [Dual<V>; 6] {
    core::array::from_fn(|i| Dual::new(q[i], if i == k { V::one() } else { V::zero() }))
}

impl ExcavatorGeometry<f64> {
    /// The geometry of a validated excavator (plain numbers).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming `bucket_drive` for a
    /// bucket driven through its linkage ([`BucketDrive::Linkage`](crate::excavator::BucketDrive)):
    /// the exact parameter sensitivities cover the paper's direct connection only.
    pub fn of(ex: &Excavator) -> Result<Self> {
        let p = ex.params();
        seeded(p, p, ex.pose())
    }
}

/// The geometry of the (validated) set `value` whose scalars carry the tangents of the set
/// `tangent` (for `T = Dual<f64>`; ignored for `f64`).
pub(crate) fn seeded<T: Seed>(
    value: &ExcavatorParams,
    tangent: &ExcavatorParams,
    pose: &crate::excavator::Pose,
) -> Result<ExcavatorGeometry<T>> {
    if let crate::excavator::BucketDrive::Linkage(_) = value.bucket_drive {
        return Err(crate::Error::invalid(
            "bucket_drive",
            f64::NAN,
            "the exact parameter sensitivities cover the direct bucket connection only",
        ));
    }
    let s = Source { value, tangent };
    let offsets = frame_offsets(
        s.point(|p| p.slew_bearing),
        s.point(|p| p.boom_foot),
        s.get(|p| p.boom_length),
        s.get(|p| p.arm_length),
        pose.slew,
    );
    let parts: [(usize, PartOf); 6] = [
        (frames::UNDERCARRIAGE, |p| &p.undercarriage),
        (frames::PLATFORM, |p| &p.platform),
        (frames::BOOM, |p| &p.boom),
        (frames::ARM, |p| &p.arm),
        (frames::BUCKET, |p| &p.bucket),
        (frames::BUCKET, |p| &p.payload),
    ];
    let bodies = parts
        .iter()
        .map(|&(frame, part)| {
            let (v, t) = (part(value).rigid_body(), part(tangent).rigid_body());
            let mut inertia = Mat3::zeros();
            for r in 0..3 {
                for c in 0..3 {
                    inertia.m[r][c] = T::seed(v.inertia.m[r][c], t.inertia.m[r][c]);
                }
            }
            Body {
                frame,
                mass: T::seed(v.mass, t.mass),
                com: Vec3::new(
                    T::seed(v.com.x, t.com.x),
                    T::seed(v.com.y, t.com.y),
                    T::seed(v.com.z, t.com.z),
                ),
                inertia,
            }
        })
        .collect();
    let mut g = ExcavatorGeometry {
        offsets,
        joints: frame_joints(),
        bodies,
        gravity: s.get(|p| p.gravity),
        supports: Vec::with_capacity(value.supports.len()),
        cylinders: Vec::with_capacity(3),
    };
    let q0 = pose.locked_q().map(|x| T::from(x).expect("f64 fits"));
    let id = |x: T| x;
    let at_q0 = g.placements(&q0, &id);
    let points: Vec<Vec3<T>> = (0..value.supports.len())
        .map(|i| Vec3::from_array(s.point(|p| p.supports[i].position)))
        .collect();
    // Levelling (build.rs, `levelling_preloads`): the gravity generalized force on the base
    // coordinates and the supports' height gradients, by forward differentiation along
    // each base coordinate, then the same generic Newton solve.
    let mut qg = [T::zero(); 3];
    let mut grads = vec![[T::zero(); 3]; points.len()];
    let dual = |x: T| Dual::constant(x);
    for k in 0..3 {
        let x = g.placements(&seeded_q(&q0, k), &dual);
        for b in &g.bodies {
            let c = x[b.frame].transform_point(lift_vec(b.com, &dual));
            qg[k] = qg[k] + b.mass * g.gravity * c.z.eps;
        }
        for (gi, pt) in grads.iter_mut().zip(&points) {
            gi[k] = x[frames::UNDERCARRIAGE]
                .transform_point(lift_vec(*pt, &dual))
                .z
                .eps;
        }
    }
    let lambda = even_loads(&grads, qg).ok_or_else(|| tipping_error(value))?;
    let loads = loads_from_multipliers(&grads, &lambda);
    for (i, (pt, f)) in points.iter().zip(loads).enumerate() {
        let k: T = s.get(|p| p.supports[i].stiffness);
        let z = at_q0[frames::UNDERCARRIAGE].transform_point(*pt).z;
        g.supports.push(Support {
            point: *pt,
            stiffness: k,
            free_height: z - f / k,
        });
    }
    for id in CylinderId::ALL {
        let (frame_a, frame_b) = id.frames();
        let pin_a = Vec3::from_array(s.point(|p| id.params(p).base_pin));
        let pin_b = Vec3::from_array(s.point(|p| id.params(p).rod_pin));
        let l =
            (at_q0[frame_b].transform_point(pin_b) - at_q0[frame_a].transform_point(pin_a)).norm();
        let (bore, rod, dead) = parallel_equivalent(
            s.get(|p| id.params(p).bore),
            s.get(|p| id.params(p).rod),
            [
                s.get(|p| id.params(p).dead_volume_piston),
                s.get(|p| id.params(p).dead_volume_rod),
            ],
            s.get(|p| id.params(p).count),
        );
        let areas = cylinder_areas(bore, rod);
        let lmin: T = s.get(|p| id.params(p).retracted_length);
        let lmax = lmin + s.get(|p| id.params(p).stroke);
        let volumes = chamber_volumes_at(areas, [lmin, lmax], dead, l);
        g.cylinders.push(Cylinder {
            frame_a,
            pin_a,
            frame_b,
            pin_b,
            stiffness: oil_spring_stiffness(s.get(|p| p.oil_bulk_modulus), areas, volumes),
            free_length: l,
        });
    }
    Ok(g)
}

impl<T: Float> ExcavatorGeometry<T> {
    /// The world placements of the frames at `q` (scalar `V`, the geometry lifted by `lift`):
    /// ${}^W T_i = {}^W T_{i-1}\,{}^{i-1}T_i\,M_i(q)$ as in
    /// [`frame_transforms`](crate::kinematics::frame_transforms).
    fn placements<V: Float>(&self, q: &[V; 6], lift: &impl Fn(T) -> V) -> [Transform<V>; 7] {
        let mut out = [Transform::<V>::identity(); 7];
        chain_placements(
            |i| i.checked_sub(1),
            |i| &self.joints[i],
            |i| {
                let o = &self.offsets[i];
                Transform::new(lift_mat(&o.rotation, lift), lift_vec(o.translation, lift))
            },
            q,
            &mut out,
        );
        out
    }

    /// The potential $V(q)$ in the scalar `V`: support and cylinder springs, plus the gravity
    /// potential $-\sum_b m_b\, g\, z_{c,b}$ for [`StiffnessChoice::Full`].
    fn potential_in<V: Float>(
        &self,
        q: &[V; 6],
        choice: StiffnessChoice,
        lift: &impl Fn(T) -> V,
    ) -> V {
        let x = self.placements(q, lift);
        let half = V::from(0.5).expect("f64 fits");
        let mut v = V::zero();
        for s in &self.supports {
            let z = x[frames::UNDERCARRIAGE]
                .transform_point(lift_vec(s.point, lift))
                .z;
            let d = z - lift(s.free_height);
            v = v + half * lift(s.stiffness) * d * d;
        }
        for c in &self.cylinders {
            let a = x[c.frame_a].transform_point(lift_vec(c.pin_a, lift));
            let b = x[c.frame_b].transform_point(lift_vec(c.pin_b, lift));
            let d = (b - a).norm() - lift(c.free_length);
            v = v + half * lift(c.stiffness) * d * d;
        }
        if choice == StiffnessChoice::Full {
            for b in &self.bodies {
                let c = x[b.frame].transform_point(lift_vec(b.com, lift));
                v = v - lift(b.mass) * lift(self.gravity) * c.z;
            }
        }
        v
    }

    /// $\partial V/\partial q$ at `q` (forward differentiation along each coordinate).
    pub(crate) fn gradient_t(&self, q: &[T; 6], choice: StiffnessChoice) -> [T; 6] {
        let lift = |x: T| Dual::constant(x);
        core::array::from_fn(|k| self.potential_in(&seeded_q(q, k), choice, &lift).eps)
    }

    /// $B = \partial^2 V/\partial q^2$ at `q`: the $\varepsilon_1\varepsilon_2$ coefficient of
    /// $V$ at $q + \varepsilon_1 e_i + \varepsilon_2 e_j$ (nested duals), $i \le j$.
    #[allow(clippy::needless_range_loop)] // symmetric fill by index
    pub(crate) fn hessian_t(&self, q: &[T; 6], choice: StiffnessChoice) -> [[T; 6]; 6] {
        let lift = |x: T| Dual::constant(Dual::constant(x));
        let mut b = [[T::zero(); 6]; 6];
        for i in 0..6 {
            for j in i..6 {
                let qq: [Dual<Dual<T>>; 6] = core::array::from_fn(|k| {
                    let one = |c: bool| if c { T::one() } else { T::zero() };
                    Dual::new(
                        Dual::new(q[k], one(k == j)),
                        Dual::new(one(k == i), T::zero()),
                    )
                });
                let h = self.potential_in(&qq, choice, &lift).eps.eps;
                b[i][j] = h;
                b[j][i] = h;
            }
        }
        b
    }

    /// $A(q)$ from the kinetic energy
    /// $T = \tfrac12\sum_b \big(m_b \lvert\dot c_b\rvert^2 + \omega_b^\mathsf{T} I_b\,\omega_b\big)$:
    /// $A_{ij} = \sum_b m_b\, v_{bi}\cdot v_{bj} + \omega_{bi}^\mathsf{T} I_b\, \omega_{bj}$ with the
    /// velocity $v_{bk}$ of the mass centre and the body-axes angular velocity
    /// $\omega_{bk} = \operatorname{vee}(R^\mathsf{T}\dot R)$ for $\dot q = e_k$ (forward
    /// differentiation of the placements along $e_k$).
    #[allow(clippy::needless_range_loop)] // symmetric fill by index
    pub(crate) fn mass_matrix_t(&self, q: &[T; 6]) -> [[T; 6]; 6] {
        let lift = |x: T| Dual::constant(x);
        let nb = self.bodies.len();
        let mut v = vec![[Vec3::<T>::zeros(); 6]; nb];
        let mut w = vec![[Vec3::<T>::zeros(); 6]; nb];
        for k in 0..6 {
            let x = self.placements(&seeded_q(q, k), &lift);
            for (bi, b) in self.bodies.iter().enumerate() {
                let t = &x[b.frame];
                let c = t.transform_point(lift_vec(b.com, &lift));
                v[bi][k] = Vec3::new(c.x.eps, c.y.eps, c.z.eps);
                let (r, rd) = split_mat(&t.rotation);
                let s = r.transpose().mul_mat(&rd);
                w[bi][k] = Vec3::new(s.m[2][1], s.m[0][2], s.m[1][0]);
            }
        }
        let mut a = [[T::zero(); 6]; 6];
        for (bi, b) in self.bodies.iter().enumerate() {
            for i in 0..6 {
                let iw = b.inertia.mul_vec(w[bi][i]);
                for j in i..6 {
                    let e = b.mass * v[bi][i].dot(v[bi][j]) + iw.dot(w[bi][j]);
                    a[i][j] = a[i][j] + e;
                }
            }
        }
        for i in 0..6 {
            for j in 0..i {
                a[i][j] = a[j][i];
            }
        }
        a
    }
}

impl ExcavatorGeometry<f64> {
    /// The mass matrix $A(q)$ from the kinetic energy (an algorithm independent of the
    /// crate's composite-rigid-body $A(q)$: velocities of the mass centres and angular
    /// velocities by forward differentiation of the frame placements).
    ///
    /// # Errors
    /// A `q` of the wrong length or not finite.
    pub fn mass_matrix(&self, q: &[f64]) -> Result<Mat<f64>> {
        let q = check_q(q)?;
        Ok(to_mat(&self.mass_matrix_t(&q)))
    }

    /// The rigidity matrix $\partial^2 V/\partial q^2$ (elastic, or with gravity for
    /// [`StiffnessChoice::Full`]) by nested dual numbers.
    ///
    /// # Errors
    /// A `q` of the wrong length or not finite.
    pub fn rigidity_matrix(&self, q: &[f64], choice: StiffnessChoice) -> Result<Mat<f64>> {
        let q = check_q(q)?;
        Ok(to_mat(&self.hessian_t(&q, choice)))
    }

    /// The potential $V(q)$ (elastic, or with gravity for [`StiffnessChoice::Full`]), J, up to
    /// the constant of the crate's gravity potential (none: both are $-\sum m g z_c$).
    ///
    /// # Errors
    /// A `q` of the wrong length or not finite.
    pub fn potential(&self, q: &[f64], choice: StiffnessChoice) -> Result<f64> {
        let q = check_q(q)?;
        Ok(self.potential_in(&q, choice, &|x| x))
    }

    /// The gradient $\partial V/\partial q$.
    ///
    /// # Errors
    /// A `q` of the wrong length or not finite.
    pub fn gradient(&self, q: &[f64], choice: StiffnessChoice) -> Result<[f64; 6]> {
        let q = check_q(q)?;
        Ok(self.gradient_t(&q, choice))
    }
}

fn check_q(q: &[f64]) -> Result<[f64; 6]> {
    check_finite_slice("q", q, 6)?;
    Ok(core::array::from_fn(|i| q[i]))
}

/// A 6×6 array as a faer matrix.
pub(crate) fn to_mat(a: &[[f64; 6]; 6]) -> Mat<f64> {
    Mat::from_fn(6, 6, |r, c| a[r][c])
}
