//! [`ElementScratch`]: the buffers the force elements write while they evaluate.

use crate::spatial::Vec3;
use core::ops::Range;

/// Scratch buffers of the force elements, sized once for a chain's `dof` and reused by every
/// element call (nothing is allocated per call). Create one with [`ElementScratch::new`]; a
/// [`SystemWorkspace`](crate::system::SystemWorkspace) owns one.
#[derive(Debug, Clone)]
pub struct ElementScratch {
    pub(crate) dof: usize,
    /// Jacobian of the first attachment point (then of the difference of the two points).
    pub(crate) jac_a: Vec<Vec3>,
    /// Jacobian of the second attachment point.
    pub(crate) jac_b: Vec<Vec3>,
    /// Hessian of the first attachment point, `dof × dof`.
    pub(crate) hess_a: Vec<Vec3>,
    /// Hessian of the second attachment point, `dof × dof`.
    pub(crate) hess_b: Vec<Vec3>,
    /// The coordinates the element's scalar measure depends on (contiguous: coordinates are
    /// numbered in frame order). Its gradient and Hessian vanish identically outside them, so
    /// only `grad[coords]` and the `coords × coords` block of `hess` are written and read.
    pub(crate) coords: Range<usize>,
    /// Gradient of the element's scalar measure (length, height, coordinate), on `coords`.
    pub(crate) grad: Vec<f64>,
    /// Hessian of the element's scalar measure, `dof × dof`, on `coords × coords`.
    pub(crate) hess: Vec<f64>,
}

impl ElementScratch {
    /// Buffers for a chain of `dof` coordinates.
    pub fn new(dof: usize) -> Self {
        ElementScratch {
            dof,
            coords: 0..0,
            jac_a: vec![Vec3::zeros(); dof],
            jac_b: vec![Vec3::zeros(); dof],
            hess_a: vec![Vec3::zeros(); dof * dof],
            hess_b: vec![Vec3::zeros(); dof * dof],
            grad: vec![0.0; dof],
            hess: vec![0.0; dof * dof],
        }
    }

    /// Number of coordinates the buffers are sized for.
    pub fn dof(&self) -> usize {
        self.dof
    }
}
