//! The hydraulic drives against independent references, in one test binary:
//! - `drives`: the locked oil-spring model of today (the BTH-600's `ModalAnalysis`), Merritt's
//!   hydraulic natural frequency, a published worked example, the orifice equation and the
//!   bulk-modulus formula by hand, the steady velocity at constant supply pressure, bad input;
//! - `energy`: the energy balance of a cylinder and a mass, and of the dig cycle (four drives,
//!   pump and relief valve, digging);
//! - `slewing`: the slew as a coordinate and the swing motor;
//! - `digging`: the digging resistance at the cutting edge;
//! - `common`: what they share (the balancing of state matrices, the locked limit's set-up);
//! - `dig`: the dig cycle's machine and circuit of `examples/dig/model.rs` (`energy`, `slewing`).

mod common;
#[path = "../../examples/dig/model.rs"]
#[allow(dead_code)]
mod dig;
mod digging;
mod drives;
mod energy;
mod slewing;
