//! Mechanical systems and their elements: forces, stiffness, statics, dynamics, cylinders, closed loops and the bucket linkage.
//!
//! One test binary per layer (issue 17): each module below was a binary of its own.

mod bucket_linkage;
mod constraints_four_bar;
mod cylinder;
mod element_forces;
mod element_potentials;
mod force_plan;
#[path = "../system_common/mod.rs"]
mod system_common;
mod system_dynamics;
mod system_properties;
mod system_statics;
