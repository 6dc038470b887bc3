//! [`LoopJoint`]: one joint that closes a kinematic loop, as holonomic equations $\Phi(q) = 0$.

use crate::chain::MultibodyChain;
use crate::error::{Error, Result};
use crate::kinematics::{
    frame_angular_motion, frame_jacobian, point_acceleration_bias, point_hessian, point_position,
};
use crate::spatial::Vec3;
use crate::workspace::Workspace;

/// The kind of a [`LoopJoint`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum LoopKind {
    /// Point on point: three equations (a ball joint, MuJoCo's `<connect>`).
    Spherical,
    /// Point on point and axis along axis: five equations (a hinge).
    Revolute,
}

/// A joint that closes a loop between frames `frame_a` and `frame_b` of a tree (its equations below).
///
/// Both ends are points of frames of the tree: $p_A$ fixed in frame $A$ at `point_a`, $p_B$ fixed
/// in frame $B$ at `point_b`.
///
/// - **Spherical** (a ball joint; MuJoCo's `<equality><connect>`): the points coincide,
///   $\Phi = p_A - p_B \in \mathbb{R}^3$, with Jacobian $\Phi_q = J_{v,A} - J_{v,B}$, bias
///   $\dot\Phi_q \dot q = \dot J_{v,A}\dot q - \dot J_{v,B}\dot q$ (the points' accelerations at
///   $\ddot q = 0$) and Hessians $\partial^2 p_A/\partial q_i \partial q_j - \partial^2 p_B/\partial q_i \partial q_j$
///   from [`point_hessian`].
/// - **Revolute**: the spherical equations plus the alignment of the axes. With the world axis
///   $d = R_A u_A$ of frame $A$ and two unit normals $e_1, e_2 = R_B n_{1,2}$ of frame $B$'s axis
///   ($n_k \perp u_B$, fixed in $B$), $\Phi_{3+k} = d \cdot e_k$ (five equations). A direction
///   fixed in a frame turns with the frame's revolute joints, $\partial d/\partial q_i = \omega_i \times d$
///   ($\omega_i$ the rotational Jacobian's column), so
///
///   $$ \frac{\partial (d\cdot e)}{\partial q_i} = (\omega_{A,i} - \omega_{B,i}) \cdot (d \times e), \qquad
///   \ddot{(d\cdot e)}\big|_{\ddot q = 0} = \ddot d \cdot e + 2\,\dot d \cdot \dot e + d \cdot \ddot e, $$
///
///   with $\dot d = \omega_A \times d$ and $\ddot d = \dot\omega_A \times d + \omega_A \times \dot d$
///   ($\dot\omega_A$ the bias angular acceleration). Second derivatives: for coordinates
///   $i \le j$ on the path to the frame (parents first), by the Jacobi identity as in
///   [`point_hessian`],
///   $\partial^2 d/\partial q_i \partial q_j = \omega_i \times (\omega_j \times d)$, and
///   $\partial^2 (d\cdot e) = d_{ij}\cdot e + d_i \cdot e_j + d_j \cdot e_i + d \cdot e_{ij}$.
///
/// A planar loop written with these 3-D equations is redundant: the out-of-plane rows vanish
/// identically and $\Phi_q$ loses rank. The [`ConstrainedSystem`](super::ConstrainedSystem)
/// keeps a subset of independent rows chosen by a rank-revealing elimination.
#[derive(Debug, Clone, PartialEq)]
pub struct LoopJoint {
    name: String,
    kind: LoopKind,
    frame_a: usize,
    point_a: Vec3,
    frame_b: usize,
    point_b: Vec3,
    /// Unit axis in frame A (revolute).
    axis_a: Vec3,
    /// Two unit normals of the axis in frame B (revolute).
    normals_b: [Vec3; 2],
}

/// Buffers of one loop evaluation (sized for the chain's `dof`).
#[derive(Debug, Clone)]
pub(crate) struct LoopScratch {
    jv_a: Vec<Vec3>,
    jv_b: Vec<Vec3>,
    jw_a: Vec<Vec3>,
    jw_b: Vec<Vec3>,
    h_a: Vec<Vec3>,
    h_b: Vec<Vec3>,
}

impl LoopScratch {
    pub(crate) fn new(n: usize) -> Self {
        let v = vec![Vec3::zeros(); n];
        let h = vec![Vec3::zeros(); n * n];
        LoopScratch {
            jv_a: v.clone(),
            jv_b: v.clone(),
            jw_a: v.clone(),
            jw_b: v,
            h_a: h.clone(),
            h_b: h,
        }
    }
}

fn check_point(name: &str, what: &str, p: Vec3) -> Result<()> {
    for (c, x) in ["x", "y", "z"].iter().zip(p.to_array()) {
        if !x.is_finite() {
            return Err(Error::invalid(
                format!("loop `{name}`.{what}.{c}"),
                x,
                "must be finite",
            ));
        }
    }
    Ok(())
}

fn unit_axis(name: &str, what: &str, a: Vec3) -> Result<Vec3> {
    check_point(name, what, a)?;
    let n = a.norm();
    if n.is_nan() || n <= 1e-12 {
        return Err(Error::invalid(
            format!("loop `{name}`.{what}"),
            n,
            "the axis must have a nonzero length",
        ));
    }
    Ok(a.scale(1.0 / n))
}

/// Two unit vectors completing the unit `u` to a right-handed orthonormal basis.
fn normals_of(u: Vec3) -> [Vec3; 2] {
    let a = u.to_array().map(f64::abs);
    let e = if a[0] <= a[1] && a[0] <= a[2] {
        Vec3::unit_x()
    } else if a[1] <= a[2] {
        Vec3::unit_y()
    } else {
        Vec3::unit_z()
    };
    let n1 = u.cross(e);
    let n1 = n1.scale(1.0 / n1.norm());
    [n1, u.cross(n1)]
}

impl LoopJoint {
    /// A ball joint: the point `point_a` of frame `frame_a` on the point `point_b` of frame
    /// `frame_b` (three equations; MuJoCo's `<equality><connect>`).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the loop for a non-finite point.
    pub fn spherical(
        name: impl Into<String>,
        frame_a: usize,
        point_a: Vec3,
        frame_b: usize,
        point_b: Vec3,
    ) -> Result<Self> {
        let name = name.into();
        check_point(&name, "point_a", point_a)?;
        check_point(&name, "point_b", point_b)?;
        Ok(LoopJoint {
            name,
            kind: LoopKind::Spherical,
            frame_a,
            point_a,
            frame_b,
            point_b,
            axis_a: Vec3::unit_z(),
            normals_b: [Vec3::unit_x(), Vec3::unit_y()],
        })
    }

    /// A hinge: the point `point_a` of frame `frame_a` on the point `point_b` of frame
    /// `frame_b`, and the axis `axis_a` (frame A's axes) along `axis_b` (frame B's axes); five
    /// equations. The axes need not be unit vectors.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the loop for a non-finite point or axis, or an axis
    /// of zero length.
    pub fn revolute(
        name: impl Into<String>,
        (frame_a, point_a, axis_a): (usize, Vec3, Vec3),
        (frame_b, point_b, axis_b): (usize, Vec3, Vec3),
    ) -> Result<Self> {
        let mut joint = Self::spherical(name, frame_a, point_a, frame_b, point_b)?;
        joint.kind = LoopKind::Revolute;
        joint.axis_a = unit_axis(&joint.name, "axis_a", axis_a)?;
        joint.normals_b = normals_of(unit_axis(&joint.name, "axis_b", axis_b)?);
        Ok(joint)
    }

    /// The loop's name (errors name it).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Its kind.
    pub fn kind(&self) -> LoopKind {
        self.kind
    }

    /// The two frames it joins, `(frame_a, frame_b)`.
    pub fn frames(&self) -> (usize, usize) {
        (self.frame_a, self.frame_b)
    }

    /// The number of equations: 3 (spherical) or 5 (revolute).
    pub fn rows(&self) -> usize {
        match self.kind {
            LoopKind::Spherical => 3,
            LoopKind::Revolute => 5,
        }
    }

    /// Checks that both frames exist in `chain` and differ.
    pub(crate) fn check<C: MultibodyChain + ?Sized>(&self, chain: &C) -> Result<()> {
        for (what, f) in [("frame_a", self.frame_a), ("frame_b", self.frame_b)] {
            if f >= chain.n_frames() {
                return Err(Error::invalid(
                    format!("loop `{}`.{what}", self.name),
                    f as f64,
                    "no such frame in the chain (index >= number of frames)",
                ));
            }
        }
        if self.frame_a == self.frame_b {
            return Err(Error::invalid(
                format!("loop `{}`.frame_b", self.name),
                self.frame_b as f64,
                "a loop joins two different frames",
            ));
        }
        Ok(())
    }

    /// World axis of frame A and the normals of frame B (after forward kinematics).
    fn directions(&self, ws: &Workspace) -> (Vec3, [Vec3; 2]) {
        let ra = &ws.world_t_frame(self.frame_a).rotation;
        let rb = &ws.world_t_frame(self.frame_b).rotation;
        (
            ra.mul_vec(self.axis_a),
            self.normals_b.map(|n| rb.mul_vec(n)),
        )
    }

    /// $\Phi$ into `phi` (`rows()` entries) and $\Phi_q$ into `jac` (row-major, `rows() × dof`),
    /// from the placements of the last forward kinematics. Allocates nothing.
    pub(crate) fn evaluate<C: MultibodyChain + ?Sized>(
        &self,
        chain: &C,
        ws: &Workspace,
        s: &mut LoopScratch,
        phi: &mut [f64],
        jac: &mut [f64],
    ) {
        let n = ws.dof();
        let pa = frame_jacobian(
            chain,
            ws,
            self.frame_a,
            self.point_a,
            &mut s.jv_a,
            &mut s.jw_a,
        );
        let pb = frame_jacobian(
            chain,
            ws,
            self.frame_b,
            self.point_b,
            &mut s.jv_b,
            &mut s.jw_b,
        );
        let gap = (pa - pb).to_array();
        for c in 0..3 {
            phi[c] = gap[c];
            for k in 0..n {
                jac[c * n + k] = (s.jv_a[k] - s.jv_b[k]).to_array()[c];
            }
        }
        if self.kind == LoopKind::Revolute {
            let (d, e) = self.directions(ws);
            for (r, ek) in e.iter().enumerate() {
                phi[3 + r] = d.dot(*ek);
                let w = d.cross(*ek);
                for k in 0..n {
                    jac[(3 + r) * n + k] = (s.jw_a[k] - s.jw_b[k]).dot(w);
                }
            }
        }
    }

    /// The bias $\dot\Phi_q \dot q$ ($\ddot\Phi$ at $\ddot q = 0$) into `out` (`rows()` entries).
    /// Allocates nothing.
    pub(crate) fn bias<C: MultibodyChain + ?Sized>(
        &self,
        chain: &C,
        ws: &Workspace,
        qd: &[f64],
        out: &mut [f64],
    ) -> Result<()> {
        let acc = point_acceleration_bias(chain, ws, self.frame_a, self.point_a, qd)?
            - point_acceleration_bias(chain, ws, self.frame_b, self.point_b, qd)?;
        out[..3].copy_from_slice(&acc.to_array());
        if self.kind == LoopKind::Revolute {
            let (wa, wda) = frame_angular_motion(chain, ws, self.frame_a, qd)?;
            let (wb, wdb) = frame_angular_motion(chain, ws, self.frame_b, qd)?;
            let (d, e) = self.directions(ws);
            let dd = wa.cross(d);
            let ddd = wda.cross(d) + wa.cross(dd);
            for (r, ek) in e.iter().enumerate() {
                let de = wb.cross(*ek);
                let dde = wdb.cross(*ek) + wb.cross(de);
                out[3 + r] = ddd.dot(*ek) + 2.0 * dd.dot(de) + d.dot(dde);
            }
        }
        Ok(())
    }

    /// Adds $\sum_r \lambda_r \nabla^2 \Phi_r$ (the loop's rows weighted by `lambda`, `rows()`
    /// entries) to the column-major `dof × dof` matrix `out`. Allocates nothing.
    pub(crate) fn add_weighted_hessian<C: MultibodyChain + ?Sized>(
        &self,
        chain: &C,
        ws: &Workspace,
        s: &mut LoopScratch,
        lambda: &[f64],
        out: &mut [f64],
    ) {
        let n = ws.dof();
        let l = Vec3::new(lambda[0], lambda[1], lambda[2]);
        point_hessian(chain, ws, self.frame_a, self.point_a, &mut s.h_a);
        point_hessian(chain, ws, self.frame_b, self.point_b, &mut s.h_b);
        for (o, (ha, hb)) in out.iter_mut().zip(s.h_a.iter().zip(&s.h_b)) {
            *o += l.dot(*ha - *hb);
        }
        if self.kind != LoopKind::Revolute {
            return;
        }
        let p = point_position(ws, self.frame_a, self.point_a);
        frame_jacobian(chain, ws, self.frame_a, p, &mut s.jv_a, &mut s.jw_a);
        let pb = point_position(ws, self.frame_b, self.point_b);
        frame_jacobian(chain, ws, self.frame_b, pb, &mut s.jv_b, &mut s.jw_b);
        let (d, e) = self.directions(ws);
        for (r, ek) in e.iter().enumerate() {
            let lr = lambda[3 + r];
            if lr == 0.0 {
                continue;
            }
            for i in 0..n {
                for j in 0..n {
                    let (lo, hi) = (i.min(j), i.max(j));
                    let d_ij = s.jw_a[lo].cross(s.jw_a[hi].cross(d));
                    let e_ij = s.jw_b[lo].cross(s.jw_b[hi].cross(*ek));
                    let (d_i, d_j) = (s.jw_a[i].cross(d), s.jw_a[j].cross(d));
                    let (e_i, e_j) = (s.jw_b[i].cross(*ek), s.jw_b[j].cross(*ek));
                    out[i + j * n] +=
                        lr * (d_ij.dot(*ek) + d_i.dot(e_j) + d_j.dot(e_i) + d.dot(e_ij));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::chain::{Joint, KinematicTree, RigidBody};
    use crate::kinematics::forward_kinematics;
    use crate::spatial::{rot_axis, Transform};

    /// A spatial tree with two branches (revolute joints about skew axes, a prismatic joint),
    /// and a hinge between their tips that is not closed: the derivatives hold anywhere.
    fn tree_and_joint() -> (KinematicTree, LoopJoint) {
        let body = RigidBody::point_mass(1.0, Vec3::new(0.1, 0.0, 0.0));
        let unit = |x: f64, y: f64, z: f64| {
            let v = Vec3::new(x, y, z);
            v.scale(1.0 / v.norm())
        };
        let place = |x: f64, y: f64, z: f64, a: f64| {
            Transform::new(
                rot_axis(Vec3::new(0.3, -0.4, 0.8).scale(1.0 / 0.89f64.sqrt()), a),
                Vec3::new(x, y, z),
            )
        };
        let tree = KinematicTree::builder()
            .frame_under(
                None,
                "r0",
                place(0.1, 0.2, 0.0, 0.3),
                Joint::revolute(unit(0.3, 0.8, 0.5)),
                body,
            )
            .frame_under(
                Some(0),
                "p1",
                place(0.4, 0.0, 0.1, -0.2),
                Joint::prismatic(unit(1.0, 0.0, 0.2)),
                body,
            )
            .frame_under(
                Some(1),
                "r2",
                place(0.3, 0.0, 0.1, 0.7),
                Joint::revolute(Vec3::unit_x()),
                body,
            )
            .frame_under(
                None,
                "r3",
                place(0.5, -0.2, 0.1, 0.1),
                Joint::revolute(Vec3::unit_z()),
                body,
            )
            .frame_under(
                Some(3),
                "r4",
                place(0.2, 0.3, -0.1, -0.5),
                Joint::revolute(unit(0.2, 1.0, 0.0)),
                body,
            )
            .build()
            .unwrap();
        let joint = LoopJoint::revolute(
            "hinge",
            (2, Vec3::new(0.2, -0.1, 0.3), Vec3::new(0.1, 0.9, -0.3)),
            (4, Vec3::new(-0.1, 0.25, 0.05), Vec3::new(0.7, 0.2, 0.4)),
        )
        .unwrap();
        (tree, joint)
    }

    /// Φ and Φ_q (row-major 5 × n) at q.
    fn eval(tree: &KinematicTree, joint: &LoopJoint, q: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let n = tree.dof();
        let mut ws = Workspace::new(tree);
        let mut s = LoopScratch::new(n);
        forward_kinematics(tree, &mut ws, q).unwrap();
        let (mut phi, mut jac) = (vec![0.0; 5], vec![0.0; 5 * n]);
        joint.evaluate(tree, &ws, &mut s, &mut phi, &mut jac);
        (phi, jac)
    }

    const Q: [f64; 5] = [0.4, 0.15, -0.8, 1.1, 0.6];
    const QD: [f64; 5] = [0.7, -0.3, 1.2, -0.9, 0.5];

    /// Φ_q against central differences of Φ (h = 1e-6: truncation and rounding ~1e-10).
    #[test]
    fn jacobian_is_the_derivative_of_the_residual() {
        let (tree, joint) = tree_and_joint();
        let n = tree.dof();
        let (_, jac) = eval(&tree, &joint, &Q);
        let h = 1e-6;
        for k in 0..n {
            let (mut qp, mut qm) = (Q, Q);
            qp[k] += h;
            qm[k] -= h;
            let (pp, pm) = (eval(&tree, &joint, &qp).0, eval(&tree, &joint, &qm).0);
            for r in 0..5 {
                let fd = (pp[r] - pm[r]) / (2.0 * h);
                assert!(
                    (fd - jac[r * n + k]).abs() < 1e-8,
                    "row {r} col {k}: {fd} vs {}",
                    jac[r * n + k]
                );
            }
        }
    }

    /// The bias Φ̇_q q̇ against the central difference of Φ_q q̇ along q̇.
    #[test]
    fn bias_is_the_time_derivative_of_the_velocity_equations() {
        let (tree, joint) = tree_and_joint();
        let n = tree.dof();
        let mut ws = Workspace::new(&tree);
        forward_kinematics(&tree, &mut ws, &Q).unwrap();
        let mut bias = [0.0; 5];
        joint.bias(&tree, &ws, &QD, &mut bias).unwrap();
        let h = 1e-6;
        let along = |s: f64| {
            let q: Vec<f64> = Q.iter().zip(&QD).map(|(q, v)| q + s * v).collect();
            let (_, jac) = eval(&tree, &joint, &q);
            (0..5)
                .map(|r| (0..n).map(|k| jac[r * n + k] * QD[k]).sum::<f64>())
                .collect::<Vec<_>>()
        };
        let (p, m) = (along(h), along(-h));
        for r in 0..5 {
            let fd = (p[r] - m[r]) / (2.0 * h);
            assert!((fd - bias[r]).abs() < 1e-8, "row {r}: {fd} vs {}", bias[r]);
        }
    }

    /// Σ λ_r ∇²Φ_r against central differences of Σ λ_r ∇Φ_r, and symmetric.
    #[test]
    fn weighted_hessian_is_the_derivative_of_the_weighted_jacobian() {
        let (tree, joint) = tree_and_joint();
        let n = tree.dof();
        let lambda = [0.3, -1.1, 0.8, 2.0, -0.6];
        let mut ws = Workspace::new(&tree);
        let mut s = LoopScratch::new(n);
        forward_kinematics(&tree, &mut ws, &Q).unwrap();
        let mut hess = vec![0.0; n * n];
        joint.add_weighted_hessian(&tree, &ws, &mut s, &lambda, &mut hess);
        let h = 1e-6;
        for j in 0..n {
            let (mut qp, mut qm) = (Q, Q);
            qp[j] += h;
            qm[j] -= h;
            let (jp, jm) = (eval(&tree, &joint, &qp).1, eval(&tree, &joint, &qm).1);
            for i in 0..n {
                let fd: f64 = (0..5)
                    .map(|r| lambda[r] * (jp[r * n + i] - jm[r * n + i]) / (2.0 * h))
                    .sum();
                assert!(
                    (fd - hess[i + j * n]).abs() < 1e-8,
                    "({i}, {j}): {fd} vs {}",
                    hess[i + j * n]
                );
                assert!((hess[i + j * n] - hess[j + i * n]).abs() < 1e-14);
            }
        }
    }
}
