//! A machine on supports: what every wheeled or outrigger-borne machine needs, for any
//! [`MechanicalSystem`] — the supports levelled under the machine, the motion of any body point
//! (the operator's seat), the frequency response from a point force to a point, the natural
//! frequencies against the 3–20 Hz resonance band, and the operator's exposure to a periodic
//! load. Nothing here knows an excavator: [`Excavator`](crate::excavator::Excavator) is one
//! model over this layer, `examples/backhoe_loader.rs` (a branched tree) another.
//!
//! # Levelling ([`SupportedMachine`])
//! The supports are vertical springs $k_i$ under points $p_i$ of the chassis
//! ([`SupportSpring`](crate::elements::SupportSpring); z is the world vertical). At the
//! levelled configuration $q_0$ (cylinders locked, the chassis level) support $i$ carries the
//! load $F_i > 0$; the machine as a whole — its internal forces (cylinders, joint springs)
//! cancel — balances its weight $W = \sum_b m_b\,|g_z|$ acting at its centre of mass $c$:
//!
//! $$ \sum_i F_i = W, \qquad \sum_i F_i\,(x_i - c_x) = 0, \qquad \sum_i F_i\,(y_i - c_y) = 0, $$
//!
//! in world coordinates at $q_0$, i.e. $\sum_i F_i\,g_i = Q$ with
//! $g_i = (1,\ x_i - c_x,\ y_i - c_y)$, $Q = (W, 0, 0)$. For a chassis on heave, roll and pitch
//! coordinates these are the base rows of $\partial V/\partial q = 0$ at $q_0$ (a test checks
//! it). Three supports fix the loads; each one more leaves one load pattern free (the “twist”
//! of a statically indeterminate stance), so the rule is the most even positive loads:
//!
//! $$ \max_F \sum_i \ln F_i \quad\text{subject to}\quad \sum_i F_i\,g_i = Q, $$
//!
//! whose optimum is $F_i = 1/(\lambda\cdot g_i)$, with $\lambda$ maximizing the concave dual
//! $D(\lambda) = \sum_i \ln(\lambda\cdot g_i) - \lambda\cdot Q$ (damped Newton, from equal loads
//! $W/n$). It has a solution exactly when $c$ lies strictly inside the support polygon;
//! otherwise the machine tips and levelling fails
//! ([`Error::InvalidParameter`](crate::Error::InvalidParameter) naming `supports`). The free
//! heights follow as $z_{i0} = z_i(q_0) - s\,F_i/k_i$ with $s = \operatorname{sign} g_z$ (the
//! spring force $-k_i(z_i - z_{i0})$ opposes gravity).
//!
//! # Body points, frequency responses, resonances ([`Machine`])
//! - A point $p$ fixed in a frame ([`BodyPoint`]) moves with $\dot p = J_p\dot q$,
//!   $\ddot p = J_p\ddot q + \dot J_p\dot q$, $\ddot q$ from the equations of motion
//!   ([`Machine::point_motion`]).
//! - Linearized about $(q, \dot q = 0)$, a force $u(t)\,e$ at $p_F$ (world direction $e$) enters
//!   as $b = J_{p_F}^\mathsf{T} e$ and the response at $p_S$ in axes $R$ is read through
//!   $L = R^\mathsf{T} J_{p_S}$: $G(\mathrm{i}\omega) = (\mathrm{i}\omega)^r L\,(K - \omega^2 M +
//!   \mathrm{i}\omega C)^{-1} b$ ([`point_frf`], [`FrfSolver`]). At
//!   $\omega = 0$ the receptance is the static compliance $L K^{-1} b$.
//! - The resonance report lists every oscillatory undamped natural frequency with its dominant
//!   coordinate (largest kinetic-energy share) against the 3–20 Hz band of organ resonance and
//!   an ISO 2631-1 weighting ([`resonance_report`]).
//! - The operator-exposure chain ([`seat_exposure`]): a periodic load
//!   $F(t) = e\sum_k F_k \sin(2\pi f_k t + \varphi_k)$ at a point, the nonlinear machine integrated
//!   (RK4 at the weighting filters' rate) from rest at its equilibrium, the seat's accelerations
//!   in its frame's axes weighted per axis (ISO 2631-1) after the start-up transient, and the
//!   linear prediction $a_w^2 = \tfrac12\sum_k (F_k |G(f_k)| |W(f_k)|)^2$ beside it.
//!
//! # Models over the layer
//! A type that owns a [`MechanicalSystem`] implements [`Machine`] with two methods
//! ([`system`](Machine::system), [`level_q`](Machine::level_q)) and gets every analysis; the
//! trait is in the prelude.
//!
//! ```
//! use excavator_dynamics::prelude::*;
//! use excavator_dynamics::machine::{BodyPoint, PointFrf, ResponseAxes};
//! use excavator_dynamics::modal::ResponseQuantity;
//!
//! let ex = Excavator::bth600();                  // a Machine
//! let q = ex.static_equilibrium()?;              // from the levelled, locked pose
//! let (edge, seat) = (ex.cutting_edge(), ex.seat_point());
//! let mut frf = ex.point_frf(&q, &PointFrf {
//!     force_at: BodyPoint::from(edge),
//!     direction: Vec3::unit_z(),
//!     response_at: BodyPoint::from(seat),
//!     axes: ResponseAxes::Frame,
//!     quantity: ResponseQuantity::Acceleration,
//! })?;
//! let mut g = [faer::c64::new(0.0, 0.0); 3];
//! frf.evaluate(2.0, &mut g)?;                    // seat acceleration per newton at 2 Hz
//! assert!(g[2].norm() > 0.0);
//! # Ok::<(), excavator_dynamics::Error>(())
//! ```

mod exposure;
pub mod levelling;
mod resonance;
mod response;
mod supported;

pub use exposure::{seat_exposure, ExposureRun, Harmonic, PeriodicLoad, SeatExposure};
pub use levelling::Support;
pub(crate) use resonance::resonance_entries;
pub use resonance::resonance_report;
pub use response::{point_frf, with_point_force, PointFrf, ResponseAxes};
pub use supported::SupportedMachine;

use crate::chain::MultibodyChain;
use crate::elements::ForceLaw;
use crate::error::{check_finite_slice, Result};
use crate::kinematics::PointMotion;
use crate::modal::{DampedModalAnalysis, FrfSolver, ModalAnalysis};
use crate::ode::{integrate, IntegrateOptions, Solution, Stepper};
use crate::spatial::Vec3;
use crate::system::{
    Equilibrium, LinearModel, MechanicalOde, MechanicalSystem, StiffnessChoice, SystemWorkspace,
};
use crate::vibration::{ResonanceReport, Weighting};
use faer::Mat;

/// A point fixed in a frame of the chain: the operator's seat, a bucket edge, a pad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyPoint {
    /// The frame carrying the point.
    pub frame: usize,
    /// The point in that frame, m.
    pub point: Vec3,
}

impl BodyPoint {
    /// The point `point` of frame `frame`.
    pub fn new(frame: usize, point: Vec3) -> Self {
        BodyPoint { frame, point }
    }
}

impl From<(usize, Vec3)> for BodyPoint {
    fn from((frame, point): (usize, Vec3)) -> Self {
        BodyPoint { frame, point }
    }
}

/// A model that owns a [`MechanicalSystem`]: the machine's analyses, written once for every
/// model ([`SupportedMachine`], [`Excavator`](crate::excavator::Excavator)). Implement
/// [`system`](Self::system) and [`level_q`](Self::level_q); the rest is provided.
pub trait Machine {
    /// The chain of the system.
    type Chain: MultibodyChain;

    /// The mechanical system: chain, supports and every other element.
    fn system(&self) -> &MechanicalSystem<Self::Chain>;

    /// The configuration at which the supports level the machine (cylinders locked): where
    /// [`static_equilibrium`](Self::static_equilibrium) starts.
    fn level_q(&self) -> &[f64];

    /// The static equilibrium $q^*$ with gravity and every element, by Newton's method from
    /// [`level_q`](Self::level_q).
    ///
    /// # Errors
    /// [`Error::NoConvergence`](crate::Error::NoConvergence),
    /// [`Error::UnstableEquilibrium`](crate::Error::UnstableEquilibrium) or element errors.
    fn static_equilibrium(&self) -> Result<Vec<f64>> {
        Ok(self.static_equilibrium_report()?.q)
    }

    /// [`static_equilibrium`](Self::static_equilibrium) with the iteration count and residual.
    ///
    /// # Errors
    /// As [`static_equilibrium`](Self::static_equilibrium).
    fn static_equilibrium_report(&self) -> Result<Equilibrium> {
        self.system().static_equilibrium(self.level_q())
    }

    /// The rigidity matrix $B(q) = \partial^2 V/\partial q^2$, elastic plus gravity (the
    /// physically consistent small-motion stiffness).
    ///
    /// # Errors
    /// Bad `q`; element errors (a cylinder out of stroke).
    fn rigidity_matrix(&self, q: &[f64]) -> Result<Mat<f64>> {
        self.system().rigidity_matrix(q)
    }

    /// The elastic rigidity matrix $B_{el}(q)$ alone (supports, cylinders, springs with their
    /// preload terms).
    ///
    /// # Errors
    /// As [`rigidity_matrix`](Self::rigidity_matrix).
    fn elastic_rigidity_matrix(&self, q: &[f64]) -> Result<Mat<f64>> {
        self.system().elastic_rigidity_matrix(q)
    }

    /// The damping matrix $C(q)$.
    ///
    /// # Errors
    /// As [`rigidity_matrix`](Self::rigidity_matrix).
    fn damping_matrix(&self, q: &[f64]) -> Result<Mat<f64>> {
        self.system().damping_matrix(q)
    }

    /// Total potential energy $V(q)$ (gravity plus elastic), J.
    ///
    /// # Errors
    /// As [`rigidity_matrix`](Self::rigidity_matrix).
    fn potential(&self, q: &[f64]) -> Result<f64> {
        self.system().potential(q)
    }

    /// Total mechanical energy $T(q, \dot q) + V(q)$, J (conserved by the undamped machine
    /// without loads).
    ///
    /// # Errors
    /// Bad `q`, `qd`; element errors; [`Error::NonFinite`](crate::Error::NonFinite) naming
    /// `energy` if it overflows.
    fn energy(&self, q: &[f64], qd: &[f64]) -> Result<f64> {
        let system = self.system();
        let mut ws = crate::Workspace::new(system.chain());
        let e = crate::dynamics::kinetic_energy(system.chain(), &mut ws, q, qd)?
            + system.potential(q)?;
        check_finite_slice("energy", core::slice::from_ref(&e), 1)?;
        Ok(e)
    }

    /// A workspace for [`acceleration`](Self::acceleration) and
    /// [`point_motion`](Self::point_motion) (allocate once, reuse).
    fn workspace(&self) -> SystemWorkspace {
        self.system().workspace()
    }

    /// The accelerations $\ddot q$ of the whole machine at $(t, q, \dot q)$ into `qdd`.
    /// Allocates nothing.
    ///
    /// # Errors
    /// Bad lengths or non-finite inputs; element errors (a cylinder driven out of its stroke).
    #[inline]
    fn acceleration(
        &self,
        ws: &mut SystemWorkspace,
        t: f64,
        q: &[f64],
        qd: &[f64],
        qdd: &mut [f64],
    ) -> Result<()> {
        self.system().acceleration(ws, t, q, qd, qdd)
    }

    /// The linear model $M\ddot{\delta q} + C\dot{\delta q} + K\delta q = f$ about $(q, 0)$.
    ///
    /// # Errors
    /// As [`MechanicalSystem::linearize`].
    fn linearize(&self, q: &[f64], choice: StiffnessChoice) -> Result<LinearModel> {
        self.system().linearize(q, choice)
    }

    /// Undamped modes of $(A(q), B(q))$ with the full or the elastic rigidity matrix, the
    /// coordinates named by the chain.
    ///
    /// # Errors
    /// As [`linearize`](Self::linearize); those of [`ModalAnalysis::undamped`].
    fn modal_analysis(&self, q: &[f64], choice: StiffnessChoice) -> Result<ModalAnalysis> {
        let system = self.system();
        let m = system.linearize(q, choice)?;
        let names: Vec<&str> = (0..system.dof())
            .map(|k| system.coordinate_name(k))
            .collect();
        ModalAnalysis::undamped(m.mass.as_ref(), m.stiffness.as_ref())?
            .with_coordinate_names(&names)
    }

    /// Damped poles of $(A(q), C(q), B(q))$ (full $B$) and the stability verdict.
    ///
    /// # Errors
    /// As [`modal_analysis`](Self::modal_analysis).
    fn damped_modal_analysis(&self, q: &[f64]) -> Result<DampedModalAnalysis> {
        let m = self.linearize(q, StiffnessChoice::Full)?;
        ModalAnalysis::damped(m.mass.as_ref(), m.damping.as_ref(), m.stiffness.as_ref())
    }

    /// The machine as a first-order [`OdeSystem`](crate::ode::OdeSystem), states
    /// $\lbrack q, \dot q\rbrack$ ([`MechanicalOde`]).
    fn ode(&self) -> MechanicalOde<'_, Self::Chain> {
        self.system().ode()
    }

    /// Integrates the machine from the state `x0 = [q, q̇]` at $t = 0$ to `t_end` with
    /// `stepper`; the solution's columns are the coordinate names, then the same with `_dot`,
    /// unless `options` names them.
    ///
    /// # Errors
    /// Those of [`integrate`]: bad options or `x0`, divergence, step-size underflow, element
    /// errors.
    fn simulate<St: Stepper + ?Sized>(
        &self,
        stepper: &mut St,
        x0: &[f64],
        t_end: f64,
        options: &IntegrateOptions,
    ) -> Result<Solution> {
        let system = self.system();
        let mut opts = options.clone();
        if opts.names.is_none() {
            let names = (0..system.dof()).map(|k| system.coordinate_name(k).to_string());
            let rates = (0..system.dof()).map(|k| format!("{}_dot", system.coordinate_name(k)));
            opts.names = Some(names.chain(rates).collect());
        }
        integrate(&mut self.ode(), stepper, 0.0, x0, t_end, &opts)
    }

    /// The motion of the body point `at` (world axes; [`PointMotion::in_frame_axes`] gives its
    /// frame's) at $(t, q, \dot q)$, with $\ddot q$ of the whole machine written into `qdd`.
    /// Allocates nothing.
    ///
    /// # Errors
    /// As [`MechanicalSystem::point_motion`].
    fn point_motion(
        &self,
        ws: &mut SystemWorkspace,
        t: f64,
        q: &[f64],
        qd: &[f64],
        at: BodyPoint,
        qdd: &mut [f64],
    ) -> Result<PointMotion> {
        self.system()
            .point_motion(ws, t, q, qd, at.frame, at.point, qdd)
    }

    /// The frequency response from a point force to a point's motion ([`point_frf`]).
    ///
    /// # Errors
    /// As [`point_frf`].
    fn point_frf(&self, q: &[f64], spec: &PointFrf) -> Result<FrfSolver> {
        point_frf(self.system(), q, spec)
    }

    /// The natural frequencies against the 3–20 Hz band ([`resonance_report`]).
    ///
    /// # Errors
    /// As [`resonance_report`].
    fn resonance_report(&self, q: &[f64], weighting: Weighting) -> Result<ResonanceReport> {
        resonance_report(self.system(), q, weighting)
    }

    /// The machine's system plus the force `law` at the body point `at`, as the element `name`
    /// ([`with_point_force`]).
    ///
    /// # Errors
    /// As [`with_point_force`].
    fn with_point_force(
        &self,
        name: &str,
        at: BodyPoint,
        law: ForceLaw,
    ) -> Result<MechanicalSystem<Self::Chain>>
    where
        Self::Chain: Clone,
    {
        with_point_force(self.system(), name, at, law)
    }

    /// The operator's exposure at `seat` to the periodic load `load` ([`seat_exposure`]).
    ///
    /// # Errors
    /// As [`seat_exposure`].
    fn seat_exposure(
        &self,
        q: &[f64],
        load: &PeriodicLoad,
        seat: BodyPoint,
        run: &ExposureRun,
    ) -> Result<SeatExposure>
    where
        Self::Chain: Clone,
    {
        seat_exposure(self.system(), q, load, seat, run)
    }
}
