//! The per-item analysis of a sweep: static equilibrium, $A(q^*)$, $B(q^*)$, the undamped and
//! damped modes and the seat resonance report, on a per-worker workspace.

use crate::chain::MultibodyChain;
use crate::error::Result;
use crate::excavator::Excavator;
use crate::machine::{resonance_entries, Machine};
use crate::modal::{DampedEigen, DampedModalAnalysis, GeneralizedEigen, ModalAnalysis};
use crate::system::{EquilibriumOptions, EquilibriumWorkspace, StiffnessChoice};
use crate::vibration::{ResonanceReport, Weighting};
use faer::{Mat, MatRef};

/// The seat band, 4–8 Hz: the classical band of the seated body's greatest sensitivity to
/// vertical vibration, which ISO 2631-1's $W_k$ weighting counts in full (its factor is at
/// least 0.96 throughout; a test checks it on [`Weighting::Wk`]), in Hz.
pub const SEAT_BAND_HZ: (f64, f64) = (4.0, 8.0);

/// The seat resonance report of a sweep: the natural frequencies (full rigidity matrix) against
/// `band_hz`, with the factor of `weighting` at each ([`ResonanceReport`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeatBand {
    /// The weighting of the report's factors.
    pub weighting: Weighting,
    /// The band, Hz.
    pub band_hz: (f64, f64),
}

impl Default for SeatBand {
    /// $W_k$ (the seat's vertical axis) against [`SEAT_BAND_HZ`].
    fn default() -> Self {
        SeatBand {
            weighting: Weighting::Wk,
            band_hz: SEAT_BAND_HZ,
        }
    }
}

/// What each item of a sweep computes beyond the equilibrium, $A(q^*)$ and $B(q^*)$.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Analyses {
    /// The rigidity matrix of the item ([`ItemAnalysis::rigidity`]) and of its modes: `Full`
    /// (elastic + gravity, the default) or `Elastic` (the paper's $B$).
    pub stiffness: StiffnessChoice,
    /// The undamped modes of $(A, B)$ (default on).
    pub undamped: bool,
    /// The damped poles of $(A, C, B)$ with the full $B$ (default off).
    pub damped: bool,
    /// The seat resonance report (default off).
    pub seat: Option<SeatBand>,
    /// The Newton options of the static equilibrium.
    pub equilibrium: EquilibriumOptions,
}

impl Default for Analyses {
    fn default() -> Self {
        Analyses {
            stiffness: StiffnessChoice::Full,
            undamped: true,
            damped: false,
            seat: None,
            equilibrium: EquilibriumOptions::default(),
        }
    }
}

impl Analyses {
    /// Everything: undamped and damped modes and the seat report against [`SEAT_BAND_HZ`].
    pub fn all() -> Self {
        Analyses {
            damped: true,
            seat: Some(SeatBand::default()),
            ..Analyses::default()
        }
    }
}

/// The result of one item of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct ItemAnalysis {
    /// The static equilibrium $q^*$.
    pub q_star: Vec<f64>,
    /// Newton iterations the equilibrium took (from the warm start, if any).
    pub equilibrium_iterations: usize,
    /// $A(q^*)$.
    pub mass: Mat<f64>,
    /// $B(q^*)$ of the chosen [`Analyses::stiffness`].
    pub rigidity: Mat<f64>,
    /// The undamped modes of $(A, B)$, if asked for.
    pub undamped: Option<ModalAnalysis>,
    /// The damped poles, if asked for.
    pub damped: Option<DampedModalAnalysis>,
    /// The seat resonance report, if asked for.
    pub seat: Option<ResonanceReport>,
}

impl ItemAnalysis {
    /// The undamped natural frequencies in Hz, ascending (a divergent mode's imaginary
    /// frequency counts with its modulus, as [`Frequency::hz`](crate::modal::Frequency::hz)
    /// gives it); `None` without undamped modes.
    pub fn frequencies_hz(&self) -> Option<Vec<f64>> {
        self.undamped
            .as_ref()
            .map(|m| m.modes().iter().map(|m| m.frequency().hz()).collect())
    }

    /// The lowest oscillatory undamped natural frequency, Hz.
    pub fn lowest_frequency_hz(&self) -> Option<f64> {
        self.undamped.as_ref().and_then(|m| {
            m.modes()
                .iter()
                .find(|m| !m.frequency().is_divergent())
                .map(|m| m.frequency().hz())
        })
    }

    /// Whether any natural frequency of the seat report lies in its band (`None` without a
    /// report).
    pub fn seat_resonance(&self) -> Option<bool> {
        self.seat.as_ref().map(|r| r.in_band().next().is_some())
    }
}

/// One worker's reusable state: the equilibrium's and the eigen-solvers' buffers, the warm
/// start (the last item's equilibrium sag $q^* - q_0$, reset at the start of every chunk) and
/// the item under analysis, overwritten in place. Each item's row is a clone of that scratch,
/// so an item allocates exactly the buffers of its row (`tests/machine/study.rs` counts them).
pub(crate) struct Worker {
    equilibrium: EquilibriumWorkspace,
    undamped: GeneralizedEigen,
    damped: DampedEigen,
    start: Vec<f64>,
    sag: Vec<f64>,
    has_sag: bool,
    damping: Mat<f64>,
    seat_modes: Option<ModalAnalysis>,
    item: ItemAnalysis,
}

impl Worker {
    /// A worker for the models of `ex`'s shape (its chain's coordinates and tree).
    pub(crate) fn new(ex: &Excavator) -> Self {
        let n = ex.dof();
        Worker {
            equilibrium: ex.system().equilibrium_workspace(),
            undamped: GeneralizedEigen::new(n),
            damped: DampedEigen::new(n),
            start: vec![0.0; n],
            sag: vec![0.0; n],
            has_sag: false,
            damping: Mat::zeros(n, n),
            seat_modes: None,
            item: ItemAnalysis {
                q_star: vec![0.0; n],
                equilibrium_iterations: 0,
                mass: Mat::zeros(n, n),
                rigidity: Mat::zeros(n, n),
                undamped: None,
                damped: None,
                seat: None,
            },
        }
    }

    /// Forgets the warm start (a chunk boundary, or an item that failed).
    pub(crate) fn reset(&mut self) {
        self.has_sag = false;
    }

    /// The static equilibrium of `ex` into the workspace, from its locked pose plus the last
    /// item's sag (if `warm`), falling back to the locked pose if that start fails; returns
    /// the Newton iterations.
    fn equilibrium(
        &mut self,
        ex: &Excavator,
        opts: &EquilibriumOptions,
        warm: bool,
    ) -> Result<usize> {
        let locked = ex.locked_q();
        let system = ex.system();
        if warm && self.has_sag {
            for ((s, q), d) in self.start.iter_mut().zip(&locked).zip(&self.sag) {
                *s = q + d;
            }
            if let Ok(stats) =
                system.static_equilibrium_in(&mut self.equilibrium, &self.start, opts)
            {
                return Ok(stats.iterations);
            }
        }
        Ok(system
            .static_equilibrium_in(&mut self.equilibrium, &locked, opts)?
            .iterations)
    }

    /// Every analysis of `analyses` for `ex`, as its row; on success the equilibrium's sag
    /// becomes the next item's warm start (if `warm`), on failure the warm start is dropped.
    pub(crate) fn analyse(
        &mut self,
        ex: &Excavator,
        analyses: &Analyses,
        warm: bool,
    ) -> Result<ItemAnalysis> {
        match self.analyse_in_place(ex, analyses, warm) {
            Ok(()) => {
                if warm {
                    for ((d, q), q0) in self
                        .sag
                        .iter_mut()
                        .zip(&self.item.q_star)
                        .zip(ex.locked_q())
                    {
                        *d = q - q0;
                    }
                    self.has_sag = true;
                }
                Ok(self.item.clone())
            }
            Err(e) => {
                self.reset();
                Err(e)
            }
        }
    }

    /// The analyses of `ex` into `self.item`, allocation-free once every buffer has been
    /// filled (the first item of a worker allocates them).
    fn analyse_in_place(&mut self, ex: &Excavator, analyses: &Analyses, warm: bool) -> Result<()> {
        let iterations = self.equilibrium(ex, &analyses.equilibrium, warm)?;
        let system = ex.system();
        let Worker {
            equilibrium,
            undamped: gevd,
            damped: dampd,
            damping,
            seat_modes,
            item,
            ..
        } = self;
        item.q_star.copy_from_slice(equilibrium.q());
        item.equilibrium_iterations = iterations;
        let q = &item.q_star;
        match analyses.stiffness {
            StiffnessChoice::Full => item.rigidity.copy_from(equilibrium.rigidity_matrix()),
            StiffnessChoice::Elastic => system.elastic_rigidity_matrix_into(
                equilibrium.system_workspace(),
                q,
                item.rigidity.as_mut(),
            )?,
        }
        let ws = equilibrium.system_workspace();
        crate::dynamics::mass_matrix(system.chain(), &mut ws.dynamics, q)?;
        item.mass.copy_from(ws.dynamics.mass_matrix_ref());
        let (a, b) = (item.mass.as_ref(), item.rigidity.as_ref());
        if analyses.undamped {
            modal_into(&mut item.undamped, gevd, a, b)?;
        } else {
            item.undamped = None;
        }
        if analyses.damped {
            system.damping_matrix_into(equilibrium.system_workspace(), q, damping.as_mut())?;
        }
        // The full B at q*, for the damped poles and the seat report.
        let full = equilibrium.rigidity_matrix();
        if analyses.damped {
            let c = damping.as_ref();
            match item.damped.as_mut() {
                Some(d) => d.compute_into(dampd, a, c, full)?,
                None => item.damped = Some(DampedModalAnalysis::with_workspace(dampd, a, c, full)?),
            }
        } else {
            item.damped = None;
        }
        match analyses.seat {
            None => item.seat = None,
            Some(band) => {
                let modal = match (&item.undamped, analyses.stiffness) {
                    (Some(m), StiffnessChoice::Full) => m,
                    _ => modal_into(seat_modes, gevd, a, full)?,
                };
                let entries = resonance_entries(modal, |k| system.coordinate_name(k));
                match item.seat.as_mut() {
                    Some(r) => r.fill(entries, band.weighting, band.band_hz)?,
                    None => {
                        let mut r =
                            ResonanceReport::with_band::<&str>(&[], band.weighting, band.band_hz)?;
                        r.fill(entries, band.weighting, band.band_hz)?;
                        item.seat = Some(r);
                    }
                }
            }
        }
        Ok(())
    }
}

/// The undamped modes of $(A, B)$ into `slot`, reusing the analysis already there.
fn modal_into<'s>(
    slot: &'s mut Option<ModalAnalysis>,
    gevd: &mut GeneralizedEigen,
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
) -> Result<&'s ModalAnalysis> {
    match slot {
        Some(m) => {
            m.undamped_into(gevd, a, b)?;
            Ok(m)
        }
        None => Ok(slot.insert(ModalAnalysis::undamped_with(gevd, a, b)?)),
    }
}
