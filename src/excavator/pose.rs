//! The working pose of the excavator and the names of its coordinates.

use crate::error::{check_finite, Error, Result};
use core::fmt;
use core::str::FromStr;

/// The pose at which the excavator is analysed: slew angle of the platform and the locked
/// angles of boom, arm and bucket (the free lengths of the hydraulic cylinders are their pin
/// distances at this pose), all in rad.
///
/// `boom` is the angle of x3 about y3 from the platform's x2 axis, `arm` the angle of x4 about
/// y4 from x3, `bucket` the angle of x5 about y5 from x4; with z down a positive angle lifts
/// the part.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Slew angle ψ of the platform about z, rad.
    pub slew: f64,
    /// Boom angle α0, rad.
    pub boom: f64,
    /// Arm angle β0, rad.
    pub arm: f64,
    /// Bucket angle γ0, rad.
    pub bucket: f64,
}

impl Pose {
    /// The paper's pose (the beginning of moving the soil away after digging, the platform
    /// across the undercarriage): ψ = 90°, α0 = −35°, β0 = −80°, γ0 = 160°.
    pub fn paper() -> Self {
        Pose::from_degrees(90.0, -35.0, -80.0, 160.0)
    }

    /// A pose from angles in degrees.
    pub fn from_degrees(slew: f64, boom: f64, arm: f64, bucket: f64) -> Self {
        Pose {
            slew: slew.to_radians(),
            boom: boom.to_radians(),
            arm: arm.to_radians(),
            bucket: bucket.to_radians(),
        }
    }

    /// Checks that every angle is finite.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the angle (`pose.slew`, ...).
    pub fn validate(&self) -> Result<()> {
        check_finite("pose.slew", self.slew)?;
        check_finite("pose.boom", self.boom)?;
        check_finite("pose.arm", self.arm)?;
        check_finite("pose.bucket", self.bucket)
    }

    /// The locked configuration $q = \lbrack 0, 0, 0, \alpha_0, \beta_0, \gamma_0 \rbrack$.
    pub fn locked_q(&self) -> [f64; 6] {
        [0.0, 0.0, 0.0, self.boom, self.arm, self.bucket]
    }
}

/// The six generalized coordinates, in `q` order. `Coord::Alpha as usize` (or
/// [`Coord::index`]) indexes `q`, result vectors and matrix rows; [`Coord::name`] is the CSV
/// column name and the name `--perturb` accepts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Coord {
    /// Heave of the undercarriage mass centre $z_c$, m (down positive).
    Zc = 0,
    /// Roll φ about x, rad.
    Phi = 1,
    /// Pitch θ about y, rad.
    Theta = 2,
    /// Boom angle α, rad.
    Alpha = 3,
    /// Arm angle β, rad.
    Beta = 4,
    /// Bucket angle γ, rad.
    Gamma = 5,
}

impl Coord {
    /// All coordinates in `q` order.
    pub const ALL: [Coord; 6] = [
        Coord::Zc,
        Coord::Phi,
        Coord::Theta,
        Coord::Alpha,
        Coord::Beta,
        Coord::Gamma,
    ];

    /// Index into `q`.
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The coordinate of index `i`, `None` if `i ≥ 6`.
    pub fn from_index(i: usize) -> Option<Coord> {
        Coord::ALL.get(i).copied()
    }

    /// Name: `"z_c"`, `"phi"`, `"theta"`, `"alpha"`, `"beta"`, `"gamma"` (also the URDF joint
    /// names).
    pub const fn name(self) -> &'static str {
        match self {
            Coord::Zc => "z_c",
            Coord::Phi => "phi",
            Coord::Theta => "theta",
            Coord::Alpha => "alpha",
            Coord::Beta => "beta",
            Coord::Gamma => "gamma",
        }
    }

    /// Unit of the coordinate: `"m"` or `"rad"`.
    pub const fn unit(self) -> &'static str {
        match self {
            Coord::Zc => "m",
            _ => "rad",
        }
    }
}

impl fmt::Display for Coord {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Coord {
    type Err = Error;

    /// Parses a coordinate name (see [`Coord::name`]).
    fn from_str(s: &str) -> Result<Coord> {
        Coord::ALL
            .into_iter()
            .find(|c| c.name() == s)
            .ok_or_else(|| Error::unknown_name("coordinate", s, Coord::ALL.map(Coord::name)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_parse_back_and_index_q() {
        for (i, c) in Coord::ALL.into_iter().enumerate() {
            assert_eq!(c.index(), i);
            assert_eq!(c.name().parse::<Coord>().unwrap(), c);
            assert_eq!(Coord::from_index(i), Some(c));
        }
        assert!("zc".parse::<Coord>().is_err());
        assert_eq!(Coord::from_index(6), None);
    }

    #[test]
    fn paper_pose_in_radians() {
        let p = Pose::paper();
        assert!((p.slew - core::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert!((p.bucket - 160.0 * core::f64::consts::PI / 180.0).abs() < 1e-15);
        let mut bad = p;
        bad.arm = f64::NAN;
        assert!(bad.validate().unwrap_err().to_string().contains("pose.arm"));
    }
}
