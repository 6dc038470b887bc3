//! [`Attachment`]: where a force element is fixed.

use crate::chain::MultibodyChain;
use crate::error::{Error, Result};
use crate::kinematics::{
    add_projected_point_jacobian, point_hessian_block, point_jacobian, point_position,
};
use crate::spatial::{Scalar, Transform, Vec3};
use crate::workspace::Workspace;
use core::ops::Range;

/// A point fixed in a frame of the chain, or in the world (the ground). Generic over the
/// scalar of its coordinates (`f64` by default; a [`Dual`](crate::spatial::Dual) point carries
/// the derivative with respect to where it is mounted).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Attachment<T = f64> {
    /// The frame carrying the point; `None` for the ground (world frame).
    pub frame: Option<usize>,
    /// The point's coordinates in that frame (world coordinates for the ground), m.
    pub point: Vec3<T>,
}

impl<T: Scalar> Attachment<T> {
    /// The point `point` of frame `frame`.
    pub fn on_frame(frame: usize, point: Vec3<T>) -> Self {
        Attachment {
            frame: Some(frame),
            point,
        }
    }

    /// The world-fixed point `point`.
    pub fn ground(point: Vec3<T>) -> Self {
        Attachment { frame: None, point }
    }

    /// Checks the two ends `a` and `b` of the element `name` (as [`check`](Self::check), the
    /// fields named `name.a` and `name.b`).
    pub(crate) fn check_pair<S: Scalar, C: MultibodyChain<S> + ?Sized>(
        name: &str,
        a: &Attachment<T>,
        b: &Attachment<T>,
        chain: &C,
    ) -> Result<()> {
        a.check(&format!("{name}.a"), chain)?;
        b.check(&format!("{name}.b"), chain)
    }

    /// Checks the point is finite and the frame exists in `chain`; `name` prefixes the message.
    pub(crate) fn check<S: Scalar, C: MultibodyChain<S> + ?Sized>(
        &self,
        name: &str,
        chain: &C,
    ) -> Result<()> {
        for (i, v) in self.point.to_array().iter().enumerate() {
            if !v.value().is_finite() {
                return Err(Error::invalid(
                    format!("{name}.point[{i}]"),
                    v.value(),
                    "must be finite",
                ));
            }
        }
        if let Some(f) = self.frame {
            if f >= chain.n_frames() {
                return Err(Error::invalid(
                    format!("{name}.frame"),
                    f as f64,
                    "frame index out of range for the chain",
                ));
            }
        }
        Ok(())
    }

    /// World position at the frame placements `world_t_frame` (after each frame's joint, as
    /// [`frame_transforms`](crate::kinematics::frame_transforms) gives); the ground point is
    /// in world coordinates already.
    ///
    /// # Panics
    /// If the frame is out of range of `world_t_frame`.
    #[inline(always)]
    pub fn position_in(&self, world_t_frame: &[Transform<T>]) -> Vec3<T> {
        match self.frame {
            Some(f) => world_t_frame[f].transform_point(self.point),
            None => self.point,
        }
    }

    /// The attachment's values ([`Scalar::value`] of the point's coordinates).
    pub(crate) fn values(&self) -> Attachment {
        Attachment {
            frame: self.frame,
            point: self.point.map(T::value),
        }
    }
}

impl Attachment {
    /// The same attachment with its point's coordinates as constants of the scalar `U` (to
    /// seed a [`Dual`](crate::spatial::Dual) tangent on some of them).
    pub fn lift<U: Scalar>(&self) -> Attachment<U> {
        Attachment {
            frame: self.frame,
            point: Vec3::from_array(self.point.to_array().map(U::from_f64)),
        }
    }

    /// World position after forward kinematics.
    #[inline(always)]
    pub(crate) fn position(&self, ws: &Workspace) -> Vec3 {
        match self.frame {
            Some(f) => point_position(ws, f, self.point),
            None => self.point,
        }
    }

    /// The number $m$ such that the coordinates that move the point (those of the joints on the
    /// path from the world to its frame) lie in `0..m` (coordinates are numbered parents
    /// first); 0 for the ground.
    #[inline(always)]
    pub(crate) fn coordinates_through(&self, ws: &Workspace) -> usize {
        self.segment(ws).map_or(0, |k| k + 1)
    }

    /// The segment that carries the point (the last coordinate at or upstream of its frame);
    /// `None` for the ground and for a frame that no joint moves.
    #[inline(always)]
    pub(crate) fn segment(&self, ws: &Workspace) -> Option<usize> {
        self.frame.and_then(|f| ws.segment_of_frame[f])
    }

    /// `add(k, project(∂p/∂q_k))` for the point at world position `p` (from
    /// [`position`](Self::position)), for the coordinates `k` in `coords` (a part of
    /// `0..coordinates_through`, see [`add_projected_point_jacobian`]); nothing for the ground.
    #[inline(always)]
    pub(crate) fn add_projected_jacobian(
        &self,
        ws: &Workspace,
        coords: Range<usize>,
        p: Vec3,
        project: impl Fn(Vec3) -> f64,
        add: impl FnMut(usize, f64),
    ) {
        if self.frame.is_some() {
            add_projected_point_jacobian(ws, coords, self.segment(ws), p, project, add);
        }
    }

    /// World position and Jacobian (into `jac`) after forward kinematics.
    pub(crate) fn jacobian<C: MultibodyChain + ?Sized>(
        &self,
        chain: &C,
        ws: &Workspace,
        jac: &mut [Vec3],
    ) -> Vec3 {
        match self.frame {
            Some(f) => point_jacobian(chain, ws, f, self.point, jac),
            None => {
                jac.fill(Vec3::zeros());
                self.point
            }
        }
    }

    /// Second derivatives of the world position on `coords × coords` (into that block of
    /// `hess`, `dof × dof`; the rest is left as it is).
    pub(crate) fn hessian<C: MultibodyChain + ?Sized>(
        &self,
        chain: &C,
        ws: &Workspace,
        coords: Range<usize>,
        hess: &mut [Vec3],
    ) {
        match self.frame {
            Some(f) => {
                point_hessian_block(chain, ws, f, self.point, coords, hess);
            }
            None => {
                let n = ws.dof();
                for i in coords.clone() {
                    hess[i * n + coords.start..i * n + coords.end].fill(Vec3::zeros());
                }
            }
        }
    }
}
