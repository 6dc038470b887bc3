//! A chain that implements only the required methods of `MultibodyChain`, so the dynamics run
//! on the provided `segments` (`None`: assembled into the workspace on every call) instead of
//! the segments `SerialChain` stores.

use excavator_dynamics::chain::{Joint, MultibodyChain, RigidBody, SerialChain};
use excavator_dynamics::spatial::{Transform, Vec3};

pub struct Uncached(pub SerialChain);

impl MultibodyChain for Uncached {
    fn n_frames(&self) -> usize {
        self.0.n_frames()
    }
    fn frame_name(&self, i: usize) -> &str {
        self.0.frame_name(i)
    }
    fn joint(&self, i: usize) -> &Joint {
        self.0.joint(i)
    }
    fn parent_t_joint(&self, i: usize) -> &Transform {
        self.0.parent_t_joint(i)
    }
    fn body(&self, i: usize) -> &RigidBody {
        self.0.body(i)
    }
    fn gravity(&self) -> Vec3 {
        self.0.gravity()
    }
}
