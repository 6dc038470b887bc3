//! The allocation tests: every inner loop of the crate allocates nothing per call.
//!
//! One binary with one counting `#[global_allocator]` (`counting_allocator`): the count is per
//! thread, so the tests of the modules below run side by side on the harness's threads without
//! seeing each other's allocations. Nothing else may live in this binary: a test that is not
//! about allocations would run under the counting allocator too.

mod counting_allocator;

mod constraints;
mod dynamics;
mod excavator;
mod frf;
mod hydraulics;
mod modal;
mod ode;
mod study;
mod system;
mod vibration;
