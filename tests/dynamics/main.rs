//! Kinematics and rigid-body dynamics: closed forms, identities, random chains and trees, dual-number derivatives, building chains by name.
//!
//! One test binary per layer (issue 17): each module below was a binary of its own.

#[path = "../common/mod.rs"]
mod common;
mod dual_dynamics;
mod dynamics_closed_form;
mod dynamics_identities;
mod dynamics_proptest;
mod model_building;
mod names;
