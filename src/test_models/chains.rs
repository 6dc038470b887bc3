//! The reference chains: a pendulum, a double pendulum, a 6-DOF chain shaped like the
//! excavator, a massless chain mixing every joint kind, a planar four-bar linkage.

use crate::chain::{Joint, RigidBody, SerialChain};
use crate::error::Result;
use crate::spatial::{rot_x, rot_z, Transform, Vec3};

/// A compound pendulum: one revolute joint about y at the world origin, a body hanging along the
/// local +z axis (downwards at `q = 0`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pendulum {
    /// Mass, kg.
    pub mass: f64,
    /// Distance from the joint to the mass centre, m.
    pub com_distance: f64,
    /// Central moment of inertia about the joint axis (y), kg·m² (a thin rod: also about x).
    pub inertia: f64,
}

impl Default for Pendulum {
    /// 2 kg, mass centre 0.8 m below the joint, 0.1 kg·m².
    fn default() -> Self {
        Pendulum {
            mass: 2.0,
            com_distance: 0.8,
            inertia: 0.1,
        }
    }
}

impl Pendulum {
    /// The chain (1 coordinate: the swing angle, rad).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) for a negative or non-finite
    /// mass or inertia, or a non-finite distance.
    pub fn chain(&self) -> Result<SerialChain> {
        SerialChain::builder()
            .frame(
                "swing",
                Transform::identity(),
                Joint::revolute(Vec3::unit_y()),
                self.body(),
            )
            .build()
    }

    fn body(&self) -> RigidBody {
        rod(self.mass, self.com_distance, self.inertia)
    }
}

/// A thin rod along local z: central inertia `diag(i, i, 0)`, mass centre at `(0, 0, lc)`.
fn rod(mass: f64, lc: f64, i: f64) -> RigidBody {
    RigidBody::with_principal_inertia(mass, Vec3::new(0.0, 0.0, lc), i, i, 0.0)
}

/// A double pendulum: a [`Pendulum`]-like first link with a second revolute joint about y at
/// distance `l1` along it; the second angle is relative to the first link.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DoublePendulum {
    /// Mass of link 1, kg.
    pub m1: f64,
    /// Length of link 1 (joint to joint), m.
    pub l1: f64,
    /// Joint 1 to mass centre of link 1, m.
    pub lc1: f64,
    /// Central inertia of link 1 about y, kg·m².
    pub i1: f64,
    /// Mass of link 2, kg.
    pub m2: f64,
    /// Joint 2 to mass centre of link 2, m.
    pub lc2: f64,
    /// Central inertia of link 2 about y, kg·m².
    pub i2: f64,
}

impl Default for DoublePendulum {
    /// Two unequal links: 1.5 kg, 1 m (mass centre 0.45 m, 0.12 kg·m²) and 0.8 kg (mass
    /// centre 0.35 m, 0.04 kg·m²).
    fn default() -> Self {
        DoublePendulum {
            m1: 1.5,
            l1: 1.0,
            lc1: 0.45,
            i1: 0.12,
            m2: 0.8,
            lc2: 0.35,
            i2: 0.04,
        }
    }
}

impl DoublePendulum {
    /// The chain (2 coordinates: the absolute angle of link 1 and the relative angle of link 2).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) for an unphysical link.
    pub fn chain(&self) -> Result<SerialChain> {
        SerialChain::builder()
            .frame(
                "shoulder",
                Transform::identity(),
                Joint::revolute(Vec3::unit_y()),
                rod(self.m1, self.lc1, self.i1),
            )
            .frame(
                "elbow",
                Transform::from_translation(Vec3::new(0.0, 0.0, self.l1)),
                Joint::revolute(Vec3::unit_y()),
                rod(self.m2, self.lc2, self.i2),
            )
            .build()
    }
}

/// A 6-DOF chain shaped like the excavator, `q = [z_c, φ, θ, α, β, γ]`: heave (prismatic z),
/// roll (revolute x), pitch (revolute y) carrying a 12 t undercarriage; a platform fixed on it
/// by the slew rotation $R_z(90°)$ (8 t); then boom (1.5 t, 4.6 m), arm (0.7 t, 2.2 m) and
/// bucket (0.5 t) on revolute y joints. Bodies are uniform cuboids with plausible sizes; no
/// springs (a free-floating, falling machine), so it is conservative under gravity.
pub fn excavator_like() -> SerialChain {
    excavator_like_with_gravity(Vec3::new(0.0, 0.0, crate::chain::STANDARD_GRAVITY))
        .expect("excavator_like: constant data is valid (checked by a unit test)")
}

/// The joint positions at which the benchmarks (`benches/dynamics.rs`,
/// `benches/dynamics_min.rs`) and `examples/perf_probe.rs` time [`excavator_like`], one set so
/// that their figures compare: near the paper's pose (boom −0.61, arm −1.40, bucket 2.79 rad)
/// with a small heave, roll and pitch.
pub const EXCAVATOR_LIKE_Q: [f64; 6] = [0.01, 0.02, -0.015, -0.61, -1.40, 2.79];
/// The joint velocities that go with [`EXCAVATOR_LIKE_Q`] (every coordinate moving).
pub const EXCAVATOR_LIKE_QD: [f64; 6] = [0.1, -0.2, 0.15, 0.5, -0.4, 0.8];
/// The generalized forces that go with [`EXCAVATOR_LIKE_Q`] (of the machine's magnitude: N for
/// the heave, N·m for the joints).
pub const EXCAVATOR_LIKE_TAU: [f64; 6] = [1.2e5, 3.0e3, -2.0e3, 4.0e4, 1.5e4, 2.0e3];

/// [`excavator_like`] under another gravity vector (world axes, m/s²). A tilted gravity makes the
/// roll and pitch joints do work against it (under vertical gravity the free heave joint lets the
/// whole machine fall, and gravity does no work on the other coordinates).
///
/// # Errors
/// [`Error::InvalidParameter`](crate::Error::InvalidParameter) for a non-finite component.
pub fn excavator_like_with_gravity(gravity: Vec3) -> Result<SerialChain> {
    let cuboid = |m: f64, c: [f64; 3], a: f64, b: f64, h: f64| {
        RigidBody::cuboid(m, Vec3::from_array(c), a, b, h)
    };
    SerialChain::builder()
        .frame(
            "z_c",
            Transform::identity(),
            Joint::prismatic(Vec3::unit_z()),
            RigidBody::massless(),
        )
        .frame(
            "phi",
            Transform::identity(),
            Joint::revolute(Vec3::unit_x()),
            RigidBody::massless(),
        )
        .frame(
            "theta",
            Transform::identity(),
            Joint::revolute(Vec3::unit_y()),
            cuboid(12000.0, [0.0, 0.0, 0.0], 4.0, 2.5, 1.0),
        )
        .frame(
            "platform",
            Transform::new(
                rot_z(core::f64::consts::FRAC_PI_2),
                Vec3::new(0.2, 0.0, -0.9),
            ),
            Joint::fixed(),
            cuboid(8000.0, [-0.8, 0.0, -0.6], 3.0, 2.4, 1.2),
        )
        .frame(
            "alpha",
            Transform::from_translation(Vec3::new(0.6, 0.1, -0.3)),
            Joint::revolute(Vec3::unit_y()),
            cuboid(1500.0, [2.2, 0.0, 0.0], 4.6, 0.4, 0.5),
        )
        .frame(
            "beta",
            Transform::from_translation(Vec3::new(4.6, 0.0, 0.0)),
            Joint::revolute(Vec3::unit_y()),
            cuboid(700.0, [1.0, 0.0, 0.0], 2.2, 0.3, 0.35),
        )
        .frame(
            "gamma",
            Transform::from_translation(Vec3::new(2.2, 0.0, 0.0)),
            Joint::revolute(Vec3::unit_y()),
            cuboid(500.0, [0.6, 0.0, 0.1], 1.0, 0.9, 0.8),
        )
        .gravity(gravity)
        .build()
}

/// A massless chain with every joint-kind combination, for kinematic identities: prismatic z,
/// revolute x (placed with a rotation), a fixed slew $R_z(0.7)$, revolute y, prismatic along a
/// skew axis, revolute about a skew axis. Six frames, five coordinates; frame 5 is the tip.
pub fn mixed_joints() -> SerialChain {
    let s = 1.0 / 3.0_f64.sqrt();
    let skew = Vec3::new(0.3, -0.5, 0.8).scale(1.0 / 0.98_f64.sqrt());
    SerialChain::builder()
        .frame(
            "z",
            Transform::identity(),
            Joint::prismatic(Vec3::unit_z()),
            RigidBody::massless(),
        )
        .frame(
            "rx",
            Transform::new(rot_z(0.3), Vec3::new(0.1, 0.0, -0.2)),
            Joint::revolute(Vec3::unit_x()),
            RigidBody::massless(),
        )
        .frame(
            "slew",
            Transform::new(rot_z(0.7), Vec3::new(0.3, -0.2, -1.0)),
            Joint::fixed(),
            RigidBody::massless(),
        )
        .frame(
            "ry",
            Transform::from_translation(Vec3::new(1.0, 0.5, 0.0)),
            Joint::revolute(Vec3::unit_y()),
            RigidBody::massless(),
        )
        .frame(
            "pskew",
            Transform::new(rot_x(0.4), Vec3::new(0.5, 0.0, 0.2)),
            Joint::prismatic(Vec3::new(s, s, s)),
            RigidBody::massless(),
        )
        .frame(
            "rskew",
            Transform::from_translation(Vec3::new(0.2, 0.3, 0.4)),
            Joint::revolute(skew),
            RigidBody::massless(),
        )
        .build()
        .expect("mixed_joints: constant data is valid")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::chain::MultibodyChain;

    #[test]
    fn models_build() {
        let ex = excavator_like();
        assert_eq!((ex.n_frames(), ex.dof()), (7, 6));
        assert_eq!(ex.coordinate_of_frame(3), None);
        assert_eq!(Pendulum::default().chain().unwrap().dof(), 1);
        assert_eq!(DoublePendulum::default().chain().unwrap().dof(), 2);
        let bad = Pendulum {
            mass: -1.0,
            ..Pendulum::default()
        };
        assert!(bad.chain().is_err());
    }
}

/// A planar four-bar linkage of uniform thin rods turning about y in the x–z plane: the crank
/// (length `crank`) on the ground pivot at the world origin, the coupler on the crank's tip, the
/// rocker on the ground pivot at `(ground, 0, 0)`; the coupler's tip is pinned to the rocker's
/// tip by a revolute [`LoopJoint`](crate::constraints::LoopJoint). Coordinates
/// `q = [crank angle, coupler angle relative to the crank, rocker angle]`, each a rotation about
/// +y (so a link at angle θ points along $(\cos\theta, 0, -\sin\theta)$: in the plane with
/// $Y = -z$ up, θ is the usual counter-clockwise angle from the ground line).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FourBar {
    /// Crank length, m.
    pub crank: f64,
    /// Coupler length, m.
    pub coupler: f64,
    /// Rocker length, m.
    pub rocker: f64,
    /// Distance between the ground pivots, m.
    pub ground: f64,
    /// Masses of the crank, coupler and rocker, kg.
    pub masses: [f64; 3],
}

impl Default for FourBar {
    /// A Grashof crank-rocker: crank 0.1 m, coupler 0.35 m, rocker 0.3 m, ground 0.4 m; 1, 2 and
    /// 1.5 kg.
    fn default() -> Self {
        FourBar {
            crank: 0.1,
            coupler: 0.35,
            rocker: 0.3,
            ground: 0.4,
            masses: [1.0, 2.0, 1.5],
        }
    }
}

impl FourBar {
    /// A uniform thin rod of mass `m` and length `l` along its frame's x axis: mass centre at
    /// `l/2`, central inertia $m l^2/12$ about y and z.
    pub fn rod(m: f64, l: f64) -> RigidBody {
        let i = m * l * l / 12.0;
        RigidBody::with_principal_inertia(m, Vec3::new(l / 2.0, 0.0, 0.0), 0.0, i, i)
    }

    /// The open tree (crank, coupler, rocker; standard gravity along +z).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) for a bad mass.
    pub fn tree(&self) -> Result<crate::chain::KinematicTree> {
        let y = Joint::revolute(Vec3::unit_y());
        let at = |x: f64| Transform::from_translation(Vec3::new(x, 0.0, 0.0));
        let [m2, m3, m4] = self.masses;
        crate::chain::KinematicTree::builder()
            .frame_under(None, "crank", at(0.0), y, Self::rod(m2, self.crank))
            .frame_under(
                Some(0),
                "coupler",
                at(self.crank),
                y,
                Self::rod(m3, self.coupler),
            )
            .frame_under(
                None,
                "rocker",
                at(self.ground),
                y,
                Self::rod(m4, self.rocker),
            )
            .build()
    }

    /// The revolute joint `coupler-rocker` that closes the loop (coupler tip on rocker tip,
    /// both axes y).
    ///
    /// # Errors
    /// None for finite lengths.
    pub fn closing_joint(&self) -> Result<crate::constraints::LoopJoint> {
        crate::constraints::LoopJoint::revolute(
            "coupler-rocker",
            (1, Vec3::new(self.coupler, 0.0, 0.0), Vec3::unit_y()),
            (2, Vec3::new(self.rocker, 0.0, 0.0), Vec3::unit_y()),
        )
    }

    /// `system` (built on [`tree`](Self::tree)) closed by the [closing joint](Self::closing_joint),
    /// with the crank angle as the independent coordinate, assembled from `q0`.
    ///
    /// # Errors
    /// Those of [`ConstrainedSystem::new`](crate::constraints::ConstrainedSystem::new).
    pub fn closed(
        &self,
        system: crate::system::MechanicalSystem<crate::chain::KinematicTree>,
        q0: &[f64],
    ) -> Result<crate::constraints::ConstrainedSystem<crate::chain::KinematicTree>> {
        let options = crate::constraints::ConstraintOptions {
            independent: Some(vec![0]),
            ..Default::default()
        };
        crate::constraints::ConstrainedSystem::new(
            system,
            vec![self.closing_joint()?],
            q0,
            &options,
        )
    }
}
