//! URDF, the Unified Robot Description Format: export of any [`MultibodyChain`] and import of
//! a URDF document as a [`KinematicTree`].
//!
//! - [`to_urdf`] writes a chain as a URDF document, to load the machine in
//!   Pinocchio, Drake, MuJoCo or rviz; [`ToUrdf`] makes it a method of every chain,
//!   `chain.to_urdf()` (in the prelude). Always available: it needs no XML library.
//! - [`from_str`] and [`from_file`] read a URDF document into a validated
//!   [`KinematicTree`] (fixed base, coordinates depth first in document order; Pinocchio
//!   also goes depth first but orders a link's children by joint name; gravity $(0, 0, -9.80665)$ m/s², URDF's z-up world). Behind the cargo
//!   feature `urdf` (on by default), which brings in the XML parser
//!   [roxmltree](https://docs.rs/roxmltree).
//!
//! A chain written by [`to_urdf`] and read back by [`from_str`] has the same frames, joints,
//! bodies and, for a chain numbered depth first, the same coordinate order; only the gravity
//! has to be set again (URDF does not carry it; [`KinematicTree::with_gravity`]).
//!
//! ## Export
//!
//! The document has one link per frame plus the root link `world`, and one joint per frame,
//! named as the frame (for the excavator: `z_c`, `phi`, `theta`, `platform`, `alpha`, `beta`,
//! `gamma`), written in frame order, so the moving joints appear in `q` order and the fixed
//! offsets (the slewed platform) as `fixed` joints:
//!
//! - joint `i`: `type` `prismatic`, `revolute` or `fixed`; `parent` the link of frame
//!   [`parent(i)`](crate::chain::MultibodyChain::parent) (`world` for `None`: a tree is written as a tree),
//!   `child` the link `<frame name>_link`; `<origin xyz rpy>` the
//!   fixed placement `parent_t_joint(i)` (URDF's roll-pitch-yaw: $R = R_z(y)R_y(p)R_x(r)$);
//!   `<axis xyz>` the joint axis in the joint frame; a `<limit>` wide enough never to bind
//!   (URDF requires one: ±2π rad, ±10 m, effort and velocity large);
//! - link `<frame name>_link`: an `<inertial>` with the mass, `<origin xyz>` at the mass centre
//!   (no rotation) and the central inertia tensor in the frame's axes, exactly the crate's
//!   [`RigidBody`](crate::chain::RigidBody); massless frames have no `<inertial>`. Bodies with
//!   mass get a `<visual>` box of the uniform cuboid with the same principal moments, only so
//!   that rviz shows something.
//!
//! Numbers are written with Rust's shortest round-trip formatting, so parsing them back gives
//! the same `f64`s. A URDF importer that numbers joints depth first in document order (this
//! crate's [`from_str`], Pinocchio) gives the chain's own coordinate order
//! back when the chain's frames are numbered depth first (every serial chain; a tree whose
//! subtrees are contiguous); other trees come back with their coordinates in depth-first order.
//!
//! **Gravity.** URDF does not carry gravity. The crate's world has **z down** with gravity
//! $+9.80665$ m/s² along $+z$; set the simulator's gravity to the chain's
//! [`gravity()`](crate::chain::MultibodyChain::gravity) (Pinocchio:
//! `model.gravity.linear = np.array([0, 0, 9.80665])`; Drake:
//! `plant.mutable_gravity_field().set_gravity_vector([0, 0, 9.80665])`; MuJoCo:
//! `<option gravity="0 0 9.80665"/>`). Then Pinocchio's `crba(model, data, q)` reproduces
//! [`mass_matrix`](crate::dynamics::ChainDynamics::mass_matrix) and `nle(model, data, q, v)`
//! reproduces [`nonlinear_effects`](crate::dynamics::ChainDynamics::nonlinear_effects) with the same
//! `q` (the crate's joint order is the URDF's). This crate's importer gives an imported tree
//! URDF's z-up gravity $(0, 0, -9.80665)$; to read the document back as the same machine, set
//! the chain's gravity again (`urdf::from_str(&doc)?.with_gravity(chain.gravity())`). The springs, supports and cylinders are force
//! elements, not part of URDF. MuJoCo rejects massless moving bodies: when importing, add
//! `<mujoco><compiler boundmass="1e-6" boundinertia="1e-9"/></mujoco>` inside `<robot>` (the two
//! massless frames `z_c_link` and `phi_link` only carry the base's translation and roll).
//!
//! ```
//! use excavator_dynamics::prelude::*;
//! let urdf = Excavator::bth600().to_urdf();
//! assert!(urdf.contains(r#"<joint name="alpha" type="revolute">"#));
//! ```
//!
//! ## Import (feature `urdf`)
//!
//! **What is read.**
//! - `<joint>` of type `revolute`, `continuous` (one angle, no position limits: where
//!   Pinocchio stores a continuous joint's configuration as (cos q, sin q), the tree's
//!   coordinate is q itself; velocities agree), `prismatic`
//!   and `fixed`; `floating` and `planar` joints are refused with an error that says so (the
//!   tree has a fixed base; a free base is six joints of the crate's own, three prismatic and
//!   three revolute, as the excavator's undercarriage). Unknown types are refused too.
//! - `<origin xyz rpy>` of a joint: the fixed placement of the joint frame in the parent link's
//!   frame, $R = R_z(y)\,R_y(p)\,R_x(r)$ (URDF's roll-pitch-yaw); both attributes default to
//!   zero, and so does a missing `<origin>`.
//! - `<axis xyz>`: the joint axis in the joint frame, default `1 0 0`, normalized; a zero axis
//!   is an error.
//! - `<limit lower upper effort velocity>`: required for revolute and prismatic joints (as
//!   urdfdom requires it), with `effort` and `velocity` required and `lower`, `upper` defaulting
//!   to 0; optional for continuous joints, whose position limits are ignored (±∞). Stored
//!   ([`KinematicTree::limits`](crate::chain::KinematicTree::limits)), not enforced.
//! - `<mimic joint multiplier offset>` (defaults 1 and 0): the joint stays an independent
//!   coordinate, as Pinocchio models it by default, and the relation is listed
//!   ([`KinematicTree::mimics`](crate::chain::KinematicTree::mimics)); the driving joint must exist and move.
//! - `<inertial>` of a link: `<mass value>`, `<inertia ixx ixy ixz iyy iyz izz>` (all required)
//!   and its own `<origin xyz rpy>`: the mass centre is `xyz` in the link frame and the tensor,
//!   given in the axes rotated by `rpy`, is rotated into the link's axes,
//!   $I_\text{link} = R\,I\,R^\mathsf{T}$. A link without `<inertial>` is massless.
//!
//! Everything else (`<visual>`, `<collision>`, `<dynamics>`, `<calibration>`,
//! `<safety_controller>`, `<transmission>`, `<gazebo>`, materials) is ignored.
//!
//! **The tree.** One frame per joint, named as the joint: frame $i$ is joint $i$'s frame and
//! carries the joint's child link (its body, in the child link's frame, which is the joint
//! frame after the joint's motion). Its parent frame is the joint whose child is the parent
//! link, or the world if the parent link is the root. The root link is the fixed base: it
//! never moves, so its `<inertial>` (validated like any other) does not enter the dynamics.
//! Fixed joints become fixed frames, which the tree merges into their parent's segment.
//! Frames are numbered depth first from the root link, the children of a link in the order
//! their joints appear in the document: the coordinates are Pinocchio's, in the same order, and
//! [`coordinate_name(k)`](crate::chain::MultibodyChain::coordinate_name) is the URDF name of
//! joint $k$. Gravity is $(0, 0, -9.80665)$ m/s²: a URDF world is z up (REP 103); set another
//! with [`KinematicTree::with_gravity`].
//!
//! **Bad documents** give [`Error::Urdf`](crate::Error::Urdf) naming the element (`joint "elbow" <axis>`) and its
//! line, never a panic: text that is not XML, a root element that is not `<robot>`, a missing
//! required element or attribute, a number that does not parse or is not finite, a joint whose
//! parent or child link does not exist, a link that is the child of two joints, two links or
//! joints of one name, joints that form a cycle or leave two roots, a negative mass, an inertia
//! tensor that is not positive semi-definite or violates the triangle inequality
//! ([`RigidBody::validate`](crate::chain::RigidBody::validate)), inconsistent limits, a mimic of a joint that does not exist, and a
//! robot with no joint (a tree needs a frame).
//!
//! [`MultibodyChain`]: crate::chain::MultibodyChain
//! [`KinematicTree`]: crate::chain::KinematicTree
//! [`KinematicTree::with_gravity`]: crate::chain::KinematicTree::with_gravity

mod export;
#[cfg(feature = "urdf")]
mod import;

pub use export::{rpy, to_urdf, ToUrdf};
#[cfg(feature = "urdf")]
pub use import::{from_file, from_str};
