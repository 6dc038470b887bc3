//! Fixtures of the BTH-600 itself that several tests and benches share.

use crate::spatial::Vec3;

/// One parameter of each family of [`ExcavatorParams`](crate::excavator::ExcavatorParams):
/// mass, inertia, length, stiffness, bulk modulus, plus a mass-centre coordinate and a cylinder
/// bore (the sensitivity tests and `benches/updating.rs`).
pub const SENSITIVITY_FAMILIES: [&str; 7] = [
    "arm.mass",
    "boom.iyy",
    "arm_length",
    "supports[0].stiffness",
    "oil_bulk_modulus",
    "bucket.com.x",
    "bucket_cylinder.bore",
];

/// The direction of the digging resistance at the cutting edge in the bucket's frame: against
/// the bucket's forward motion and upward (z is down). The seat FRF tests, the FRF allocation
/// test and `benches/frf.rs` excite the machine along it.
pub fn digging_force_direction() -> Vec3 {
    Vec3::new(-0.8, 0.0, -0.6)
}
