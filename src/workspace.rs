//! The caller-owned [`Workspace`]: every buffer the kinematics and dynamics algorithms write.
//!
//! This is Pinocchio's Model/Data split: the chain is immutable data, the workspace is sized once
//! for it by [`Workspace::new`] and reused for every call, so the inner loop allocates nothing.

use crate::chain::{segments_of_frames, MultibodyChain, Segment};
use crate::dynamics::{ForwardMethod, Handle};
use crate::linalg::topology::Kernel;
use crate::spatial::{ArticulatedInertia, Motion, SpatialInertia, Transform, Vec3, Wrench};
use faer::MatRef;

/// Buffers for one chain: every buffer the kinematics and dynamics algorithms write.
///
/// This is Pinocchio's Model/Data split: the chain is immutable data, the workspace is sized
/// once for it by [`Workspace::new`] and reused for every call, so the inner loop allocates
/// nothing.
///
/// Results are read through the accessors after the algorithm that writes them has run:
/// [`world_t_frame`](Self::world_t_frame) after
/// [`forward_kinematics`](crate::kinematics::forward_kinematics),
/// [`mass_matrix_ref`](Self::mass_matrix_ref) after [`mass_matrix`](crate::dynamics::mass_matrix),
/// [`bias`](Self::bias) after [`nonlinear_effects`](crate::dynamics::nonlinear_effects).
/// Every dynamics function does its own kinematics: `mass_matrix`, `nonlinear_effects`, `rnea`
/// and `kinetic_energy` work in the segments' own frames and leave no world placements;
/// [`forward_dynamics`](crate::dynamics::forward_dynamics) runs the forward kinematics and
/// leaves the placements, and, by its composite-rigid-body method
/// ([`ForwardMethod`]), $A$ and $c + g$ as well, for reuse.
///
/// A workspace belongs to the chain it was built for: the algorithms reject one whose sizes
/// (frames, coordinates) differ, but cannot tell apart two chains of identical sizes.
#[derive(Debug, Clone)]
pub struct Workspace {
    pub(crate) dof: usize,
    pub(crate) n_frames: usize,
    /// Coordinate index of each frame's joint (`None` for fixed joints).
    pub(crate) coordinate: Vec<Option<usize>>,
    /// The segment each frame belongs to: the last coordinate at or upstream of the frame
    /// (`None` for the frames before the first moving joint, which never move).
    pub(crate) segment_of_frame: Vec<Option<usize>>,
    /// The parent segment of each coordinate's segment, $\lambda(k)$ (`None`: the world).
    pub(crate) parents: Vec<Option<usize>>,
    /// The tree kernels' instance for `parents` ([`Kernel`]), chosen once.
    pub(crate) kernel: Kernel,
    /// How forward dynamics solves for the accelerations.
    pub(crate) forward: ForwardMethod,
    /// A deep tree ([`Workspace::DEEP_MEAN_DEPTH`]): the inertia matrix in world axes.
    pub(crate) deep: bool,
    /// Ancestry bits: bit `j` of row `k` (`words` words a row) is set if coordinate `j` is `k`
    /// or one of its ancestors, i.e. if $q_j$ moves segment `k`.
    pub(crate) ancestry: Vec<u64>,
    /// Words per row of `ancestry`.
    pub(crate) words: usize,
    /// Spatial velocity of each segment (the tree passes).
    pub(crate) velocity: Vec<Motion>,
    /// Spatial acceleration of each segment (the tree passes).
    pub(crate) accel: Vec<Motion>,
    /// Composite inertia of each segment's subtree (the composite-rigid-body passes).
    pub(crate) composite: Vec<SpatialInertia>,
    /// Articulated-body inertia of each segment (the articulated-body algorithm).
    pub(crate) articulated: Vec<ArticulatedInertia>,
    /// What the articulated-body algorithm's inward pass leaves for its last pass.
    pub(crate) handles: Vec<Handle>,
    /// World placement of each frame, after its joint's motion.
    pub(crate) world_t_frame: Vec<Transform>,
    /// Joint axis of each frame in world axes (zero for fixed joints).
    pub(crate) axis_world: Vec<Vec3>,
    /// Sine and cosine of each coordinate (read for the revolute ones only).
    pub(crate) sin_cos: Vec<(f64, f64)>,
    /// Joint motion subspace of each coordinate at the world origin.
    pub(crate) subspace: Vec<Motion>,
    /// World spatial inertias of the segments (the world-frame passes).
    pub(crate) inertia: Vec<SpatialInertia>,
    /// Wrench (inertial minus gravity) of each segment, from the Newton–Euler pass.
    pub(crate) wrench: Vec<Wrench>,
    /// The segments of a chain that stores none, assembled on each call.
    pub(crate) segments: Vec<Segment>,
    /// Inertia matrix, column-major `dof × dof`. Only the composite-rigid-body kernels write
    /// it, and only the entries of related pairs (a coordinate and its ancestors): the others
    /// (different branches of a tree) keep the zeros it is made with.
    pub(crate) mass: Vec<f64>,
    /// Nonlinear effects `c(q, q̇) + g(q)`, length `dof`.
    pub(crate) bias: Vec<f64>,
    /// $L^\mathsf{T} D L$ factor storage, `dof × dof` by rows: $D$ on the diagonal, $l_{ki}$ at
    /// `k·dof + i` ([`linalg`](crate::linalg)).
    pub(crate) factor: Vec<f64>,
    /// Scratch vector of length `dof` (for the layers above the dynamics).
    #[allow(dead_code)]
    pub(crate) scratch: Vec<f64>,
}

impl Workspace {
    /// Buffers sized for `chain`.
    pub fn new<C: MultibodyChain + ?Sized>(chain: &C) -> Self {
        let n = chain.dof();
        let nf = chain.n_frames();
        let segment_of_frame = segments_of_frames(chain);
        let parents: Vec<Option<usize>> = (0..n)
            .map(|k| {
                let f = chain.frame_of_coordinate(k)?;
                chain.parent(f).and_then(|p| segment_of_frame[p])
            })
            .collect();
        let words = n.div_ceil(64).max(1);
        let mut ancestry = vec![0u64; n * words];
        for k in 0..n {
            let mut up = Some(k);
            while let Some(j) = up {
                ancestry[k * words + j / 64] |= 1 << (j % 64);
                up = parents[j];
            }
        }
        let ancestor_pairs = ancestry
            .iter()
            .map(|w| w.count_ones() as usize)
            .sum::<usize>()
            - n;
        Workspace {
            dof: n,
            n_frames: nf,
            coordinate: (0..nf).map(|i| chain.coordinate_of_frame(i)).collect(),
            kernel: Kernel::of(&parents),
            forward: ForwardMethod::for_dof(n),
            deep: ancestor_pairs > Self::DEEP_MEAN_DEPTH * n,
            parents,
            ancestry,
            words,
            velocity: vec![Motion::zero(); n],
            accel: vec![Motion::zero(); n],
            composite: vec![SpatialInertia::default(); n],
            articulated: vec![ArticulatedInertia::default(); n],
            handles: vec![Handle::default(); n],
            segment_of_frame,
            world_t_frame: vec![Transform::identity(); nf],
            axis_world: vec![Vec3::zeros(); nf],
            sin_cos: vec![(0.0, 1.0); n],
            subspace: vec![Motion::zero(); n],
            inertia: vec![SpatialInertia::default(); n],
            wrench: vec![Wrench::zero(); n],
            // Placeholders: filled on each call for a chain that stores no segments.
            segments: vec![Segment::of_chain(chain, usize::MAX); n],
            mass: vec![0.0; n * n],
            bias: vec![0.0; n],
            factor: vec![0.0; n * n],
            scratch: vec![0.0; n],
        }
    }

    /// The mean number of ancestors per coordinate above which
    /// [`mass_matrix`](crate::dynamics::mass_matrix) works in world axes instead of the
    /// segments' own frames (the measured crossover of the two passes' operation counts:
    /// about 60 operations per ancestor pair and 200 per segment in the segments' frames, 12
    /// and 450 in world axes).
    pub const DEEP_MEAN_DEPTH: usize = 5;

    /// The method [`forward_dynamics`](crate::dynamics::forward_dynamics) uses
    /// ([`ForwardMethod::for_dof`] of the chain unless set).
    pub fn forward_method(&self) -> ForwardMethod {
        self.forward
    }

    /// Sets the method of [`forward_dynamics`](crate::dynamics::forward_dynamics) (for example
    /// the composite-rigid-body one, to reuse $A(q)$ afterwards).
    pub fn set_forward_method(&mut self, method: ForwardMethod) {
        self.forward = method;
    }

    /// Whether coordinate `j` moves segment `k` (`j` is `k` or one of its ancestors).
    #[inline(always)]
    pub(crate) fn moves(&self, j: usize, k: usize) -> bool {
        (self.ancestry[k * self.words + j / 64] >> (j % 64)) & 1 == 1
    }

    /// Whether coordinate `j` moves the points of segment `seg` (`None`: the ground or a
    /// frame no joint moves).
    #[inline(always)]
    pub(crate) fn moves_segment(&self, j: usize, seg: Option<usize>) -> bool {
        seg.is_some_and(|k| self.moves(j, k))
    }

    /// Number of coordinates the workspace is sized for.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// Number of frames the workspace is sized for.
    pub fn n_frames(&self) -> usize {
        self.n_frames
    }

    /// World placement of frame `i` from the last forward kinematics.
    pub fn world_t_frame(&self, i: usize) -> &Transform {
        &self.world_t_frame[i]
    }

    /// Joint axis of frame `i` in world axes from the last forward kinematics.
    pub fn joint_axis_world(&self, i: usize) -> Vec3 {
        self.axis_world[i]
    }

    /// The inertia matrix from the last [`mass_matrix`](crate::dynamics::mass_matrix) call.
    pub fn mass_matrix_ref(&self) -> MatRef<'_, f64> {
        MatRef::from_column_major_slice(&self.mass, self.dof, self.dof)
    }

    /// The nonlinear effects from the last
    /// [`nonlinear_effects`](crate::dynamics::nonlinear_effects) call.
    pub fn bias(&self) -> &[f64] {
        &self.bias
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::chain::{Joint, RigidBody, SerialChain};

    /// The segment of each frame is the last coordinate at or before it, against a chain that
    /// starts and continues with fixed frames (counted by hand).
    #[test]
    fn segment_of_frame_is_the_last_coordinate_upstream() {
        let frames = [
            ("base", Joint::fixed()),
            ("a", Joint::revolute(Vec3::unit_z())),
            ("a_tip", Joint::fixed()),
            ("b", Joint::prismatic(Vec3::unit_x())),
            ("b_tip", Joint::fixed()),
        ];
        let chain = frames
            .into_iter()
            .fold(SerialChain::builder(), |b, (name, joint)| {
                let body = RigidBody::point_mass(1.0, Vec3::zeros());
                b.frame(name, Transform::identity(), joint, body)
            })
            .build()
            .unwrap();
        let ws = Workspace::new(&chain);
        assert_eq!(
            ws.segment_of_frame,
            [None, Some(0), Some(0), Some(1), Some(1)]
        );
    }
}
