//! Forward kinematics and point Jacobians.

use super::acceleration::joint_subspace;
use crate::chain::{Joint, JointKind, MultibodyChain};
use crate::error::{check_finite_slice, Error, Result};
use crate::spatial::{rot_axis_sin_cos, sin_cos_into, Mat3, Scalar, Transform, Vec3};
use crate::workspace::Workspace;
use num_traits::Float;

/// World placements of all frames for `q`, written into `out` (length `n_frames`), generic over
/// the scalar of the chain and of `q` (a chain over dual numbers, or dual coordinates on an
/// `f64` chain lifted with [`KinematicTree::map`](crate::chain::KinematicTree::map), give exact
/// derivatives).
///
/// No validation: `q.len() == chain.dof()` and `out.len() == chain.n_frames()` are the caller's.
///
/// # Panics
/// If the lengths are wrong.
pub fn frame_transforms<T: Scalar, C: MultibodyChain<T> + ?Sized>(
    chain: &C,
    q: &[T],
    out: &mut [Transform<T>],
) {
    let n = out.len().min(chain.n_frames());
    chain_placements(
        |i| chain.parent(i),
        |i| chain.joint(i),
        |i| *chain.parent_t_joint(i),
        q,
        &mut out[..n],
    );
}

/// The recursion of [`frame_transforms`] on any description of the frames: frame `i` has
/// parent `parent(i) < i` (`None`: the world) and joint `joint(i)` placed at `offset(i)` in it;
/// writes `out.len()` placements.
pub(crate) fn chain_placements<'a, T: Float>(
    parent: impl Fn(usize) -> Option<usize>,
    joint: impl Fn(usize) -> &'a Joint,
    offset: impl Fn(usize) -> Transform<T>,
    q: &[T],
    out: &mut [Transform<T>],
) {
    let mut k = 0;
    for i in 0..out.len() {
        let joint = joint(i);
        let world_t_parent = parent(i).map_or(Transform::<T>::identity(), |p| out[p]);
        let before = world_t_parent.compose(&offset(i));
        let world_t_i = if joint.is_moving() {
            let m = joint.motion(q[k]);
            k += 1;
            before.compose(&m)
        } else {
            before
        };
        out[i] = world_t_i;
    }
}

/// Forward kinematics into the workspace: frame placements and world joint axes.
///
/// # Errors
/// [`Error::DimensionMismatch`] if `q.len() != chain.dof()` or the workspace was sized for
/// another chain; [`Error::NonFinite`] for NaN/∞ in `q`.
pub fn forward_kinematics<C: MultibodyChain + ?Sized>(
    chain: &C,
    ws: &mut Workspace,
    q: &[f64],
) -> Result<()> {
    check_workspace_and_q(chain, ws, q)?;
    forward_kinematics_unchecked(chain, ws, q);
    Ok(())
}

/// [`forward_kinematics`] without the checks (the caller has validated `q` and `ws`). Also
/// writes the joints' motion subspaces (for [`add_projected_point_jacobian`]) and the joint
/// sines and cosines (for the dynamics).
pub(crate) fn forward_kinematics_unchecked<C: MultibodyChain + ?Sized>(
    chain: &C,
    ws: &mut Workspace,
    q: &[f64],
) {
    forward_kinematics_with(chain, ws, q, |_, _| {});
}

/// [`forward_kinematics_unchecked`] that also hands each coordinate `k`'s frame placement to
/// `at_coordinate(k, world_t_frame)` as it is formed, so that per-segment work runs in the same
/// pass (on values still in registers: reading back what was just stored stalls store
/// forwarding).
#[inline(always)]
pub(crate) fn forward_kinematics_with<C: MultibodyChain + ?Sized>(
    chain: &C,
    ws: &mut Workspace,
    q: &[f64],
    mut at_coordinate: impl FnMut(usize, &Transform),
) {
    joint_sin_cos(ws, q);
    let Workspace {
        coordinate,
        world_t_frame,
        axis_world,
        sin_cos,
        subspace,
        ..
    } = ws;
    let mut placement = Placement::identity();
    let mut k = 0;
    for i in 0..world_t_frame.len() {
        // A serial step starts from the placement just formed, in registers; a branch starts
        // from its parent's stored placement (or the world).
        match chain.parent(i) {
            Some(p) if p + 1 == i => {}
            Some(p) => placement = Placement::from_transform(&world_t_frame[p]),
            None => placement = Placement::identity(),
        }
        let axis = frame_step(chain, i, &mut placement, q, sin_cos, &mut k);
        let world_t_i = placement.to_transform();
        if let Some(k) = coordinate[i] {
            subspace[k] = joint_subspace(chain.joint(i).kind, axis, world_t_i.translation);
            at_coordinate(k, &world_t_i);
        }
        axis_world[i] = axis;
        world_t_frame[i] = world_t_i;
    }
}

/// Sines and cosines of every coordinate into `ws.sin_cos` (a prismatic coordinate's pair is
/// never read), all in one branch-free loop before the placements: independent evaluations
/// that run two to a vector register, instead of one per step of the serial chain.
#[inline]
pub(crate) fn joint_sin_cos(ws: &mut Workspace, q: &[f64]) {
    sin_cos_into(&q[..ws.dof], &mut ws.sin_cos);
}

/// A world placement held as the three rotation columns and the origin: the form the `f64`
/// forward kinematics updates in registers.
#[derive(Clone, Copy)]
pub(crate) struct Placement {
    cols: [Vec3; 3],
    origin: Vec3,
}

impl Placement {
    #[inline(always)]
    pub(crate) fn identity() -> Self {
        Placement {
            cols: [Vec3::unit_x(), Vec3::unit_y(), Vec3::unit_z()],
            origin: Vec3::zeros(),
        }
    }

    /// The placement `t`.
    #[inline(always)]
    pub(crate) fn from_transform(t: &Transform) -> Self {
        let r = &t.rotation.m;
        Placement {
            cols: [0, 1, 2].map(|j| Vec3::new(r[0][j], r[1][j], r[2][j])),
            origin: t.translation,
        }
    }

    /// `R v` for a vector `v` of the local frame.
    #[inline(always)]
    fn rotate(&self, v: Vec3) -> Vec3 {
        let [c0, c1, c2] = self.cols;
        c0.scale(v.x) + c1.scale(v.y) + c2.scale(v.z)
    }

    /// `R ← R m`.
    #[inline(always)]
    fn post_multiply(&mut self, m: &Mat3) {
        let r = &m.m;
        let [c0, c1, c2] = self.cols;
        self.cols = [0, 1, 2].map(|j| c0.scale(r[0][j]) + c1.scale(r[1][j]) + c2.scale(r[2][j]));
    }

    #[inline(always)]
    pub(crate) fn to_transform(self) -> Transform {
        let [c0, c1, c2] = self.cols;
        Transform::new(
            Mat3::from_rows([[c0.x, c1.x, c2.x], [c0.y, c1.y, c2.y], [c0.z, c1.z, c2.z]]),
            self.origin,
        )
    }
}

/// One step of the `f64` forward kinematics: moves `placement` from the parent's world placement
/// to frame `i`'s and returns the joint's world axis (zero for a fixed joint); `k` is the next
/// coordinate index and is advanced past a moving joint; `sin_cos` is from [`joint_sin_cos`].
/// Same result as [`frame_transforms`] to rounding, with fewer operations: offsets without
/// rotation are not multiplied out, and a rotation about a coordinate axis mixes two columns
/// instead of a full matrix product.
#[inline(always)]
pub(crate) fn frame_step<C: MultibodyChain + ?Sized>(
    chain: &C,
    i: usize,
    placement: &mut Placement,
    q: &[f64],
    sin_cos: &[(f64, f64)],
    k: &mut usize,
) -> Vec3 {
    let joint = chain.joint(i);
    let offset = chain.parent_t_joint(i);
    placement.origin += placement.rotate(offset.translation);
    if !chain.offset_is_translation(i) {
        placement.post_multiply(&offset.rotation);
    }
    match joint.kind {
        JointKind::Fixed => Vec3::zeros(),
        JointKind::Revolute => {
            let (s, c) = sin_cos[*k];
            *k += 1;
            // Columns (i, j) mix as [c_i, c_j] ← [c·c_i + s·c_j, c·c_j − s·c_i] for a rotation
            // about the third axis taken cyclically (x: (1, 2), y: (2, 0), z: (0, 1)). Each
            // axis has its own arm with constant column indices: with indices chosen at run
            // time the columns had to live in memory, not in registers.
            let axis = joint.axis;
            let mix = |a: Vec3, b: Vec3| (a.scale(c) + b.scale(s), b.scale(c) - a.scale(s));
            let [c0, c1, c2] = placement.cols;
            if same_bits(axis, Vec3::unit_x()) {
                let (m1, m2) = mix(c1, c2);
                placement.cols = [c0, m1, m2];
                c0
            } else if same_bits(axis, Vec3::unit_y()) {
                let (m2, m0) = mix(c2, c0);
                placement.cols = [m0, c1, m2];
                c1
            } else if same_bits(axis, Vec3::unit_z()) {
                let (m0, m1) = mix(c0, c1);
                placement.cols = [m0, m1, c2];
                c2
            } else {
                placement.post_multiply(&rot_axis_sin_cos(axis, s, c));
                placement.rotate(axis)
            }
        }
        JointKind::Prismatic => {
            let qk = q[*k];
            *k += 1;
            let a = placement.rotate(joint.axis);
            placement.origin += a.scale(qk);
            a
        }
    }
}

/// Bitwise equality of two vectors (one branch).
#[inline(always)]
fn same_bits(a: Vec3, b: Vec3) -> bool {
    ((a.x.to_bits() ^ b.x.to_bits())
        | (a.y.to_bits() ^ b.y.to_bits())
        | (a.z.to_bits() ^ b.z.to_bits()))
        == 0
}

/// Checks that `ws` was sized for `chain` and that `q` has its length and finite entries.
pub(crate) fn check_workspace_and_q<C: MultibodyChain + ?Sized>(
    chain: &C,
    ws: &Workspace,
    q: &[f64],
) -> Result<()> {
    check_workspace(chain, ws)?;
    check_finite_slice("q", q, ws.dof)
}

/// Checks that `ws` was sized for `chain`.
pub(crate) fn check_workspace<C: MultibodyChain + ?Sized>(chain: &C, ws: &Workspace) -> Result<()> {
    if ws.n_frames != chain.n_frames() || ws.dof != chain.dof() {
        return Err(Error::DimensionMismatch {
            what: "workspace (frames)",
            expected: chain.n_frames(),
            found: ws.n_frames,
        });
    }
    Ok(())
}

/// World position of the point `p_local` of frame `frame` (after [`forward_kinematics`]).
///
/// # Panics
/// If `frame >= n_frames`.
#[inline]
pub fn point_position(ws: &Workspace, frame: usize, p_local: Vec3) -> Vec3 {
    ws.world_t_frame[frame].transform_point(p_local)
}

/// The coordinate of frame `j`'s joint if that joint moves frame `frame` (it lies on the path
/// from the world to the frame), `None` otherwise (a fixed joint, or another branch).
#[inline(always)]
pub(crate) fn coordinate_moving(ws: &Workspace, j: usize, frame: usize) -> Option<usize> {
    let k = ws.coordinate[j]?;
    ws.moves_segment(k, ws.segment_of_frame[frame]).then_some(k)
}

/// Column `k` of the translational Jacobian at the world point `p` of frame `frame` for the
/// joint of frame `j`: `Some((k, ∂p/∂q_k))`, or `None` for a joint that does not move the
/// point. Uses the placements of the last [`forward_kinematics`]; the one formula behind
/// [`point_jacobian`] and [`point_velocity`].
#[inline(always)]
fn jacobian_column<C: MultibodyChain + ?Sized>(
    chain: &C,
    ws: &Workspace,
    j: usize,
    frame: usize,
    p: Vec3,
) -> Option<(usize, Vec3)> {
    let k = coordinate_moving(ws, j, frame)?;
    let a = ws.axis_world[j];
    match chain.joint(j).kind {
        JointKind::Revolute => Some((k, a.cross(p - ws.world_t_frame[j].translation))),
        JointKind::Prismatic => Some((k, a)),
        JointKind::Fixed => None,
    }
}

/// Translational Jacobian of the point `p_local` of frame `frame`: `jv[k]` is
/// $\partial p / \partial q_k$ in world axes. Returns the point's world position.
/// Uses the placements of the last [`forward_kinematics`].
///
/// # Panics
/// If `frame >= n_frames` or `jv.len() != dof`.
pub fn point_jacobian<C: MultibodyChain + ?Sized>(
    chain: &C,
    ws: &Workspace,
    frame: usize,
    p_local: Vec3,
    jv: &mut [Vec3],
) -> Vec3 {
    assert_eq!(jv.len(), ws.dof, "point_jacobian: jv has the wrong length");
    let p = point_position(ws, frame, p_local);
    jv.fill(Vec3::zeros());
    for j in 0..=frame {
        if let Some((k, col)) = jacobian_column(chain, ws, j, frame, p) {
            jv[k] = col;
        }
    }
    p
}

/// `add(k, project(∂p/∂q_k))` for the coordinates `k` in `coords` that move segment `segment`
/// (see [`Workspace`]'s ancestry), in increasing order, for a world point `p` of that segment:
/// a projection of the point's translational Jacobian (for example its vertical row `|c| c.z`, a
/// line's direction `|c| c.dot(u)`, or a force's generalized force $J_v^\mathsf{T} F$ with
/// `|c| c.dot(f)`) without storing the 3×n Jacobian. `p` is the point's world position from the
/// last [`forward_kinematics`] (or the dynamics' pass), whose motion subspaces
/// $S_k = (\omega_k, v_k)$ it reads: the Jacobian column is the subspace taken at the point,
/// $\omega_k \times p + v_k$ (`Motion::at_point`; for a revolute joint $a \times (p - o)$, as in
/// [`point_jacobian`]), with no branch on the joint kind; inlined, the components a projection
/// does not read are never computed. Coordinates on other branches of the tree are skipped.
///
/// # Panics
/// If `coords` goes beyond `dof`.
#[inline(always)]
pub(crate) fn add_projected_point_jacobian(
    ws: &Workspace,
    coords: core::ops::Range<usize>,
    segment: Option<usize>,
    p: Vec3,
    project: impl Fn(Vec3) -> f64,
    mut add: impl FnMut(usize, f64),
) {
    for (k, s) in coords.clone().zip(&ws.subspace[coords]) {
        if ws.moves_segment(k, segment) {
            add(k, project(s.at_point(p)));
        }
    }
}

/// Translational (`jv`) and rotational (`jw`) Jacobians of the point `p_local` of frame `frame`.
/// Returns the point's world position.
///
/// # Panics
/// If `frame >= n_frames` or a slice length differs from `dof`.
pub fn frame_jacobian<C: MultibodyChain + ?Sized>(
    chain: &C,
    ws: &Workspace,
    frame: usize,
    p_local: Vec3,
    jv: &mut [Vec3],
    jw: &mut [Vec3],
) -> Vec3 {
    assert_eq!(jw.len(), ws.dof, "frame_jacobian: jw has the wrong length");
    let p = point_jacobian(chain, ws, frame, p_local, jv);
    jw.fill(Vec3::zeros());
    for j in 0..=frame {
        if let (Some(k), JointKind::Revolute) =
            (coordinate_moving(ws, j, frame), chain.joint(j).kind)
        {
            jw[k] = ws.axis_world[j];
        }
    }
    p
}

/// World velocity of the point `p_local` of frame `frame`, $\dot p = J_v \dot q$, without
/// forming the Jacobian. Uses the placements of the last [`forward_kinematics`].
///
/// # Panics
/// If `frame >= n_frames` or `qd.len() != dof`.
pub fn point_velocity<C: MultibodyChain + ?Sized>(
    chain: &C,
    ws: &Workspace,
    frame: usize,
    p_local: Vec3,
    qd: &[f64],
) -> Vec3 {
    assert_eq!(qd.len(), ws.dof, "point_velocity: qd has the wrong length");
    let p = point_position(ws, frame, p_local);
    let mut v = Vec3::zeros();
    for j in 0..=frame {
        if let Some((k, col)) = jacobian_column(chain, ws, j, frame, p) {
            v += col.scale(qd[k]);
        }
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::Transform;

    /// The Jacobian against central differences of the point position (step 1e-6, error
    /// O(h²) ≈ 1e-12 times the second derivative, well under the 1e-8 tolerance).
    #[test]
    fn jacobian_matches_central_differences() {
        let c = crate::test_models::mixed_joints();
        let mut ws = Workspace::new(&c);
        let q = [0.1, -0.4, 0.8, 0.3, -1.1];
        let p_local = Vec3::new(2.0, 0.1, 0.3);
        let tip = 5;
        forward_kinematics(&c, &mut ws, &q).unwrap();
        let mut jv = [Vec3::zeros(); 5];
        let p0 = point_jacobian(&c, &ws, tip, p_local, &mut jv);
        let qd = [0.3, -1.2, 0.7, 0.5, 2.0];
        let v = point_velocity(&c, &ws, tip, p_local, &qd);
        let mut v_from_j = Vec3::zeros();
        for k in 0..5 {
            let h = 1e-6;
            let mut qp = q;
            qp[k] += h;
            let mut qm = q;
            qm[k] -= h;
            forward_kinematics(&c, &mut ws, &qp).unwrap();
            let pp = point_position(&ws, tip, p_local);
            forward_kinematics(&c, &mut ws, &qm).unwrap();
            let pm = point_position(&ws, tip, p_local);
            let fd = (pp - pm).scale(0.5 / h);
            assert!(
                (fd - jv[k]).norm() < 1e-8,
                "column {k}: {fd:?} vs {:?}",
                jv[k]
            );
            v_from_j += jv[k].scale(qd[k]);
        }
        assert!((v - v_from_j).norm() < 1e-14);
        assert!(p0.is_finite());
    }

    /// The `f64` fast path against the generic composition `frame_transforms` (the same
    /// products in another order: agreement to a few ulps of O(1) entries), on a chain with skew
    /// axes and rotated offsets.
    #[test]
    fn fast_path_matches_generic_transforms() {
        let c = crate::test_models::mixed_joints();
        let q = [0.7, -1.3, 2.1, 0.4, -0.9];
        let mut ws = Workspace::new(&c);
        forward_kinematics(&c, &mut ws, &q).unwrap();
        let mut generic = vec![Transform::identity(); c.n_frames()];
        frame_transforms(&c, &q, &mut generic);
        for (i, g) in generic.iter().enumerate() {
            let f = ws.world_t_frame(i);
            for r in 0..3 {
                for k in 0..3 {
                    assert!(
                        (f.rotation.m[r][k] - g.rotation.m[r][k]).abs() < 1e-14,
                        "frame {i}"
                    );
                }
            }
            assert!((f.translation - g.translation).norm() < 1e-14, "frame {i}");
            let axis_local = c.joint(i).axis;
            assert!((ws.joint_axis_world(i) - g.rotation.mul_vec(axis_local)).norm() < 1e-14);
        }
    }

    #[test]
    fn bad_q_is_an_error() {
        let c = crate::test_models::mixed_joints();
        let mut ws = Workspace::new(&c);
        assert!(forward_kinematics(&c, &mut ws, &[0.0, 0.0]).is_err());
        let e = forward_kinematics(&c, &mut ws, &[0.0, f64::NAN, 0.0, 0.0, 0.0]).unwrap_err();
        assert!(e.to_string().contains("q[1]"));
    }
}
