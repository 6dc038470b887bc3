//! Modal analysis, frequency response, vibration exposure, sensitivities and model updating.
//!
//! One test binary per layer (issue 17): each module below was a binary of its own.

#[path = "../common/mod.rs"]
mod common;
mod fit;
mod frf;
mod modal_damped;
mod modal_paper;
mod modal_undamped;
mod sensitivity;
mod sensitivity_baseline;
mod sensitivity_exact;
mod sensitivity_family;
mod vibration;
