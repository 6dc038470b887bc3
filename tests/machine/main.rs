//! Machines: the BTH-600, the machine-on-supports layer, the backhoe loader, studies at scale.
//!
//! One test binary per layer (issue 17): each module below was a binary of its own.

mod backhoe_loader;
mod excavator;
mod machine;
mod study;
