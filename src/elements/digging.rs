//! [`PointLoad`]: a force at a body point that depends on the point's motion, and
//! [`EarthMoving`], the digging resistance of the fundamental earth-moving equation.
//!
//! A [`PointForce`](super::PointForce) is a function of time alone. A digging resistance
//! depends on where the cutting edge is (its depth in the soil) and how it moves (it opposes
//! the cut): a [`PointLoadLaw`] maps $(t, p, v)$, the time and the point's world position and
//! velocity, to a world force $F$, and the load adds $J_p^{\mathsf T} F$ to the generalized
//! forces. Any closure `Fn(f64, Vec3, Vec3) -> Vec3` is a law: the user's own force law.
//!
//! **The fundamental earth-moving equation** (Reece, *The fundamental equation of
//! earth-moving mechanics*, Proc. Instn Mech. Engrs 179(3F), 1964; in excavator models e.g.
//! Luengo, Singh & Cannon, *Modeling and identification of soil-tool interaction in automated
//! excavation*, IROS 1998, and Holz et al.): the force to cut a soil layer of depth $d$ with a
//! tool of width $w$ is
//!
//! $$ F = w\,\bigl(\gamma d^2 N_\gamma + c\,d\,N_c + q\,d\,N_q\bigr),\qquad \gamma = \rho g, $$
//!
//! with the soil's unit weight $\gamma$, cohesion $c$ and surcharge $q$, and dimensionless
//! factors $N_\gamma, N_c, N_q$ of the tool's rake angle, the soil's friction angle φ and the
//! soil–tool friction angle δ (charted by Reece and McKyes, *Soil Cutting and Tillage*,
//! Elsevier 1985). For a smooth vertical blade they are Rankine's passive earth pressure
//! coefficients (Rankine 1857; e.g. Craig, *Soil Mechanics*, 7th ed., §11.2), with
//! $K_p = \tan^2(\pi/4 + \varphi/2)$: $N_\gamma = K_p/2$, $N_c = 2\sqrt{K_p}$, $N_q = K_p$,
//! the passive force on a wall of height $d$, $P_p = \tfrac12 K_p\gamma d^2 + 2c\sqrt{K_p}\,d + K_p q d$
//! per unit width ([`FeeFactors::rankine`]).
//!
//! The force acts against the edge's velocity, $\mathbf F = -F\,\mathbf v/\sqrt{|\mathbf v|^2 + v_\varepsilon^2}$
//! (smooth through $\mathbf v = 0$, a regularisation speed $v_\varepsilon$), with the depth
//! below the soil surface $z = z_s$ (world z down) $d = \max(0, z - z_s)$: zero out of the soil.
//! (The equation gives the magnitude; its direction, at the angle δ to the blade's normal, is
//! simplified here to the direction of the cut.) The load's power $\mathbf F\cdot\mathbf v \le 0$
//! is the digging work done on the machine.

use super::point_force::add_point_force;
use super::Attachment;
use crate::chain::MultibodyChain;
use crate::error::{check_non_negative, check_positive, Error, Result};
use crate::spatial::{Scalar, Vec3};
use crate::workspace::Workspace;
use std::sync::Arc;

/// A force law $F(t, p, v)$ (N, world axes) of a point at world position $p$ (m) moving at
/// $v$ (m/s) at time $t$ (s). Implemented by every `Fn(f64, Vec3, Vec3) -> Vec3 + Send + Sync`.
///
/// It is called inside the right-hand side: it must not allocate (for the zero-allocation
/// steps) and should be smooth in $p$ and $v$ (for the stiff steppers).
pub trait PointLoadLaw: Send + Sync {
    /// The force at time `t` for the point at `position` with `velocity`.
    fn force(&self, t: f64, position: Vec3, velocity: Vec3) -> Vec3;
}

impl<F: Fn(f64, Vec3, Vec3) -> Vec3 + Send + Sync> PointLoadLaw for F {
    fn force(&self, t: f64, position: Vec3, velocity: Vec3) -> Vec3 {
        self(t, position, velocity)
    }
}

/// The dimensionless factors $N_\gamma, N_c, N_q$ of the fundamental earth-moving equation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeeFactors {
    /// $N_\gamma$ (soil weight).
    pub n_gamma: f64,
    /// $N_c$ (cohesion).
    pub n_c: f64,
    /// $N_q$ (surcharge).
    pub n_q: f64,
}

impl FeeFactors {
    /// Rankine's factors of a smooth vertical blade for the soil friction angle
    /// `friction_angle` φ (rad, in $[0, \pi/2)$): $K_p = \tan^2(\pi/4 + \varphi/2)$,
    /// $N_\gamma = K_p/2$, $N_c = 2\sqrt{K_p}$, $N_q = K_p$ (module docs).
    ///
    /// ```
    /// use excavator_dynamics::elements::FeeFactors;
    /// // φ = 30°: K_p = tan²60° = 3.
    /// let n = FeeFactors::rankine(30f64.to_radians())?;
    /// assert!((n.n_q - 3.0).abs() < 1e-14 && (n.n_gamma - 1.5).abs() < 1e-14);
    /// assert!(FeeFactors::rankine(-0.1).is_err());
    /// # Ok::<(), excavator_dynamics::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for an angle outside $[0, \pi/2)$ or not finite.
    pub fn rankine(friction_angle: f64) -> Result<Self> {
        if !(0.0..core::f64::consts::FRAC_PI_2).contains(&friction_angle) {
            return Err(Error::invalid(
                "soil.friction_angle",
                friction_angle,
                "must be in [0, π/2) rad",
            ));
        }
        let t = (core::f64::consts::FRAC_PI_4 + 0.5 * friction_angle).tan();
        let kp = t * t;
        Ok(FeeFactors {
            n_gamma: 0.5 * kp,
            n_c: 2.0 * t,
            n_q: kp,
        })
    }
}

/// The digging resistance of the fundamental earth-moving equation (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EarthMoving {
    /// Tool (bucket) width $w$, m.
    pub width: f64,
    /// Soil density ρ, kg/m³.
    pub density: f64,
    /// Gravity $g$, m/s².
    pub gravity: f64,
    /// Cohesion $c$, Pa.
    pub cohesion: f64,
    /// Surcharge $q$ on the soil surface, Pa.
    pub surcharge: f64,
    /// The factors $N_\gamma, N_c, N_q$.
    pub factors: FeeFactors,
    /// The soil surface's world height $z_s$ (z down), m.
    pub surface: f64,
    /// Regularisation speed $v_\varepsilon$ of the direction, m/s.
    pub smoothing_speed: f64,
}

impl EarthMoving {
    /// A bucket of width `width` in a soil of density `density`, cohesion `cohesion`, friction
    /// angle `friction_angle` (Rankine's factors, [`FeeFactors::rankine`]), surface at world
    /// height `surface`; no surcharge, standard gravity, $v_\varepsilon$ = 1 cm/s.
    ///
    /// Typical values: a dry medium sand has ρ ≈ 1600–1800 kg/m³, c ≈ 0, φ ≈ 30–35°; a stiff
    /// clay ρ ≈ 1900–2100 kg/m³, c ≈ 25–50 kPa, φ ≈ 0–20° (the ranges tabulated in Craig,
    /// *Soil Mechanics*, and Das, *Principles of Geotechnical Engineering*).
    ///
    /// ```
    /// use excavator_dynamics::elements::{EarthMoving, PointLoadLaw};
    /// use excavator_dynamics::spatial::Vec3;
    /// let soil = EarthMoving::new(0.8, 1800.0, 0.0, 30f64.to_radians(), 1.0)?;
    /// // 0.3 m deep, moving at 1 m/s along x: F = w γ d² N_γ against the motion.
    /// let f = soil.force(0.0, Vec3::new(0.0, 0.0, 1.3), Vec3::new(1.0, 0.0, 0.0));
    /// let want = 0.8 * 1800.0 * 9.80665 * 0.09 * 1.5 / (1.0f64 + 1e-4).sqrt();
    /// assert!((f.x + want).abs() < 1e-9 * want);
    /// // Out of the soil: nothing.
    /// assert_eq!(soil.force(0.0, Vec3::new(0.0, 0.0, 0.9), Vec3::new(1.0, 0.0, 0.0)), Vec3::zeros());
    /// assert!(EarthMoving::new(0.8, -1.0, 0.0, 0.5, 1.0).is_err());
    /// # Ok::<(), excavator_dynamics::Error>(())
    /// ```
    ///
    /// # Errors
    /// As [`validate`](Self::validate); those of [`FeeFactors::rankine`].
    pub fn new(
        width: f64,
        density: f64,
        cohesion: f64,
        friction_angle: f64,
        surface: f64,
    ) -> Result<Self> {
        let law = EarthMoving {
            width,
            density,
            gravity: 9.80665,
            cohesion,
            surcharge: 0.0,
            factors: FeeFactors::rankine(friction_angle)?,
            surface,
            smoothing_speed: 0.01,
        };
        law.validate()?;
        Ok(law)
    }

    /// Checks the fields.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `soil.<field>`: a non-positive width, gravity or
    /// smoothing speed; a negative density, cohesion, surcharge or factor; a non-finite value.
    pub fn validate(&self) -> Result<()> {
        check_positive("soil.width", self.width)?;
        check_non_negative("soil.density", self.density)?;
        check_positive("soil.gravity", self.gravity)?;
        check_non_negative("soil.cohesion", self.cohesion)?;
        check_non_negative("soil.surcharge", self.surcharge)?;
        check_non_negative("soil.n_gamma", self.factors.n_gamma)?;
        check_non_negative("soil.n_c", self.factors.n_c)?;
        check_non_negative("soil.n_q", self.factors.n_q)?;
        check_positive("soil.smoothing_speed", self.smoothing_speed)?;
        if !self.surface.is_finite() {
            return Err(Error::invalid(
                "soil.surface",
                self.surface,
                "must be finite",
            ));
        }
        Ok(())
    }

    /// The magnitude $F(d)$ of the resistance at depth `depth` (m, ≥ 0), N.
    pub fn magnitude(&self, depth: f64) -> f64 {
        let d = depth.max(0.0);
        let n = self.factors;
        self.width
            * (self.density * self.gravity * d * d * n.n_gamma
                + self.cohesion * d * n.n_c
                + self.surcharge * d * n.n_q)
    }
}

impl PointLoadLaw for EarthMoving {
    fn force(&self, _t: f64, position: Vec3, velocity: Vec3) -> Vec3 {
        let depth = position.z - self.surface;
        if depth <= 0.0 {
            return Vec3::zeros();
        }
        let e = self.smoothing_speed;
        let s = (velocity.norm_squared() + e * e).sqrt();
        velocity.scale(-self.magnitude(depth) / s)
    }
}

/// A force of a [`PointLoadLaw`] at a point of a frame.
#[derive(Clone)]
pub struct PointLoad {
    name: String,
    at: Attachment,
    law: Arc<dyn PointLoadLaw>,
}

impl core::fmt::Debug for PointLoad {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("PointLoad")
            .field("name", &self.name)
            .field("at", &self.at)
            .finish_non_exhaustive()
    }
}

/// The force, position and velocity of a [`PointLoad`] at one evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointLoadState {
    /// World force, N.
    pub force: Vec3,
    /// World position of the point, m.
    pub position: Vec3,
    /// World velocity of the point, m/s.
    pub velocity: Vec3,
}

impl PointLoadState {
    /// The power the load delivers to the machine, $\mathbf F\cdot\mathbf v$, W.
    pub fn power(&self) -> f64 {
        self.force.dot(self.velocity)
    }
}

impl Default for PointLoadState {
    fn default() -> Self {
        PointLoadState {
            force: Vec3::zeros(),
            position: Vec3::zeros(),
            velocity: Vec3::zeros(),
        }
    }
}

impl PointLoad {
    /// The load `law` at the point `point` of frame `frame`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a non-finite point.
    pub fn new(
        name: impl Into<String>,
        frame: usize,
        point: Vec3,
        law: Arc<dyn PointLoadLaw>,
    ) -> Result<Self> {
        let name = name.into();
        for (i, c) in point.to_array().iter().enumerate() {
            if !c.is_finite() {
                return Err(Error::invalid(
                    format!("{name}.point[{i}]"),
                    *c,
                    "must be finite",
                ));
            }
        }
        Ok(PointLoad {
            name,
            at: Attachment::on_frame(frame, point),
            law,
        })
    }

    /// The load's name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The loaded point.
    pub fn attachment(&self) -> Attachment {
        self.at
    }

    pub(crate) fn check<S: Scalar, C: MultibodyChain<S> + ?Sized>(&self, chain: &C) -> Result<()> {
        self.at.check(&self.name, chain)
    }

    /// `d += J_pᵀ F(t, p, v)` at the kinematics of `ws` and the velocities `qd`; returns the
    /// force, position and velocity. Allocation-free.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `<name>.force(t = …)` if
    /// the law returns a non-finite vector.
    pub(crate) fn add_generalized_force(
        &self,
        ws: &Workspace,
        t: f64,
        qd: &[f64],
        d: &mut [f64],
    ) -> Result<PointLoadState> {
        let p = self.at.position(ws);
        let coords = 0..self.at.coordinates_through(ws);
        let mut v = [0.0; 3];
        for (axis, vi) in v.iter_mut().enumerate() {
            self.at.add_projected_jacobian(
                ws,
                coords.clone(),
                p,
                |c| c.to_array()[axis],
                |k, a| *vi += a * qd[k],
            );
        }
        let v = Vec3::from_array(v);
        let f = self.law.force(t, p, v);
        add_point_force(&self.name, &self.at, ws, coords, p, t, f, d)?;
        Ok(PointLoadState {
            force: f,
            position: p,
            velocity: v,
        })
    }
}
