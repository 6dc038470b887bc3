//! The paper's analysis of the excavator in one call: [`run_analysis`].

use super::model::Excavator;
use super::pose::Coord;
use crate::chain::MultibodyChain;
use crate::dynamics::ChainDynamics;
use crate::error::{check_finite, Error, Result};
use crate::machine::Machine;
use crate::modal::{frozen_state_analysis, DampedModalAnalysis, FrozenStateTable, ModalAnalysis};
use crate::ode::{Dopri5, Dopri5Options, IntegrateOptions, Output, Rk4, Solution};
use crate::system::StiffnessChoice;

/// Which integrator runs the free oscillation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepperChoice {
    /// Classic fixed-step RK4 (the paper's method).
    Rk4,
    /// Adaptive Dormand–Prince 5(4).
    Dopri5,
}

/// Options of [`run_analysis`], with the paper's run as the default.
#[derive(Debug, Clone, PartialEq)]
pub struct AnalysisOptions {
    /// Simulated time, s (default 0.1).
    pub t_end: f64,
    /// Step (RK4) or first step (Dopri5), s (default 5e-6).
    pub dt: f64,
    /// Integrator (default RK4).
    pub stepper: StepperChoice,
    /// Relative tolerance of Dopri5 (default 1e-8).
    pub rtol: f64,
    /// Absolute tolerance of Dopri5 (default 1e-10).
    pub atol: f64,
    /// Initial offsets from the equilibrium (default `z_c = 1 mm`); a coordinate given twice
    /// takes the sum.
    pub perturb: Vec<(Coord, f64)>,
    /// Number of output intervals of the response (default 2000; fewer if the run has fewer
    /// steps).
    pub output_intervals: usize,
    /// Times of the frozen-state analyses, s (default 0.025 and 0.1; those beyond `t_end` are
    /// skipped).
    pub frozen_times: Vec<f64>,
}

impl Default for AnalysisOptions {
    fn default() -> Self {
        AnalysisOptions {
            t_end: 0.1,
            dt: 5e-6,
            stepper: StepperChoice::Rk4,
            rtol: 1e-8,
            atol: 1e-10,
            perturb: vec![(Coord::Zc, 1e-3)],
            output_intervals: 2000,
            frozen_times: vec![crate::reference::TABLE3_TIME, crate::reference::TABLE2_TIME],
        }
    }
}

impl AnalysisOptions {
    /// Checks the options.
    ///
    /// # Errors
    /// [`Error::InvalidOption`] naming the bad option.
    pub fn validate(&self) -> Result<()> {
        let positive = |name: &'static str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(Error::InvalidOption {
                    name,
                    value: v,
                    reason: "must be finite and positive",
                })
            }
        };
        positive("t_end", self.t_end)?;
        positive("dt", self.dt)?;
        if self.dt > self.t_end {
            return Err(Error::InvalidOption {
                name: "dt",
                value: self.dt,
                reason: "must not exceed t_end",
            });
        }
        positive("rtol", self.rtol)?;
        positive("atol", self.atol)?;
        for (c, v) in &self.perturb {
            check_finite(c.name(), *v)?;
        }
        if self.output_intervals == 0 {
            return Err(Error::InvalidOption {
                name: "output_intervals",
                value: 0.0,
                reason: "must be at least 1",
            });
        }
        for t in &self.frozen_times {
            positive("frozen_times", *t)?;
        }
        Ok(())
    }
}

/// Everything [`run_analysis`] computes.
#[derive(Debug, Clone)]
pub struct AnalysisReport {
    /// The static equilibrium $q^*$.
    pub q_star: Vec<f64>,
    /// Undamped modes at $q^*$ with the full $B$.
    pub modes: ModalAnalysis,
    /// Undamped modes at $q^*$ with the elastic $B_{el}$ alone (the paper's $B$).
    pub elastic_modes: ModalAnalysis,
    /// Damped poles at $q^*$ ($M$, $C$, full $B$).
    pub damped: DampedModalAnalysis,
    /// The free response; states $\lbrack q, \dot q\rbrack$ (absolute, not deviations).
    pub response: Solution,
    /// Frozen-state modes at the requested times (full $B(q(t))$, $A(q(t))$).
    pub frozen: FrozenStateTable,
}

impl AnalysisReport {
    /// The largest deviation $\max_t |q_k(t) - q_k^*|$ of each coordinate over the response.
    pub fn max_deviation(&self) -> [f64; 6] {
        let mut out = [0.0_f64; 6];
        for s in 0..self.response.len() {
            if let Some(x) = self.response.state(s) {
                for (k, o) in out.iter_mut().enumerate() {
                    *o = o.max((x[k] - self.q_star[k]).abs());
                }
            }
        }
        out
    }
}

/// Runs the paper's analysis of `ex` in one call (what `examples/bth600.rs` prints and
/// plots): static equilibrium, undamped modes at the equilibrium (the analogue of Table 2),
/// damped poles and stability, the free oscillation from an initial offset (Figures 5–10, by
/// RK4 at 5 µs as in the paper, or Dopri5), and frozen-state modes along the response (the
/// analogues of Tables 3 and 2 at t = 0.025 s and 0.1 s).
///
/// The modes use the full rigidity matrix $B = B_{el} + B_g$ (the Hessian of the total
/// potential, the physically consistent small-motion stiffness); the elastic-only frequencies
/// (the paper's definition of $B$) are reported beside them.
///
/// # Errors
/// Bad options; errors of the equilibrium, the modal analyses or the integration.
pub fn run_analysis(ex: &Excavator, options: &AnalysisOptions) -> Result<AnalysisReport> {
    options.validate()?;
    let n = ex.dof();
    let q_star = ex.static_equilibrium()?;
    let modes = ex.modal_analysis(&q_star, StiffnessChoice::Full)?;
    let elastic_modes = ex.modal_analysis(&q_star, StiffnessChoice::Elastic)?;
    let damped = ex.damped_modal_analysis(&q_star)?;

    let mut x0 = vec![0.0; 2 * n];
    x0[..n].copy_from_slice(&q_star);
    for (coord, v) in &options.perturb {
        x0[coord.index()] += v;
    }
    let grid = output_grid(options);
    let integrate_options = IntegrateOptions {
        step: Some(options.dt),
        output: Output::Grid(grid),
        // 0.1 s at 5 µs is 20 000 steps; allow 100 per output interval more than needed.
        max_steps: ((options.t_end / options.dt).ceil() as usize + 100 * options.output_intervals)
            .max(100_000),
        ..IntegrateOptions::default()
    };
    let response = match options.stepper {
        StepperChoice::Rk4 => {
            ex.simulate(&mut Rk4::new(2 * n), &x0, options.t_end, &integrate_options)?
        }
        StepperChoice::Dopri5 => {
            let mut st = Dopri5::new(
                2 * n,
                Dopri5Options::with_tolerances(options.rtol, options.atol),
            )?;
            ex.simulate(&mut st, &x0, options.t_end, &integrate_options)?
        }
    };

    let times = response.times();
    let frozen_states: Vec<(f64, Vec<f64>)> = options
        .frozen_times
        .iter()
        .filter(|&&t| t <= options.t_end)
        .filter_map(|&t| {
            let s = nearest(times, t)?;
            Some((times[s], response.state(s)?.to_vec()))
        })
        .collect();
    let frozen = frozen_state_analysis(frozen_states, |x| {
        let q = &x[..n];
        Ok((ex.mass_matrix(q)?, ex.rigidity_matrix(q)?))
    })?;
    Ok(AnalysisReport {
        q_star,
        modes,
        elastic_modes,
        damped,
        response,
        frozen,
    })
}

/// The output times: `output_intervals` equal intervals (fewer if the run has fewer steps),
/// plus the frozen-state times.
fn output_grid(o: &AnalysisOptions) -> Vec<f64> {
    let steps = (o.t_end / o.dt).round().max(1.0) as usize;
    let intervals = o.output_intervals.min(steps);
    let mut grid: Vec<f64> = (0..=intervals)
        .map(|i| o.t_end * i as f64 / intervals as f64)
        .collect();
    grid.extend(o.frozen_times.iter().copied().filter(|&t| t <= o.t_end));
    grid.sort_by(f64::total_cmp);
    // Drop times closer than 1e-9 of the span to their predecessor (a frozen time on the grid).
    let eps = 1e-9 * o.t_end;
    grid.dedup_by(|b, a| (*b - *a).abs() <= eps);
    grid
}

/// Index of the time closest to `t`.
fn nearest(times: &[f64], t: f64) -> Option<usize> {
    (0..times.len()).min_by(|&i, &j| (times[i] - t).abs().total_cmp(&(times[j] - t).abs()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_contains_the_frozen_times_once() {
        let o = AnalysisOptions::default();
        let g = output_grid(&o);
        assert_eq!(g.len(), 2001);
        assert!(g.iter().any(|&t| (t - 0.025).abs() < 1e-15));
        assert!(g.windows(2).all(|w| w[1] > w[0]));
        let o = AnalysisOptions {
            t_end: 0.03,
            dt: 1e-2,
            ..AnalysisOptions::default()
        };
        let g = output_grid(&o);
        let expected = [0.0, 0.01, 0.02, 0.025, 0.03];
        assert_eq!(g.len(), expected.len());
        assert!(
            g.iter().zip(expected).all(|(a, b)| (a - b).abs() < 1e-15),
            "{g:?}"
        );
    }

    #[test]
    fn bad_options_are_named() {
        let o = AnalysisOptions {
            dt: -1.0,
            ..AnalysisOptions::default()
        };
        assert!(matches!(
            o.validate(),
            Err(Error::InvalidOption { name: "dt", .. })
        ));
        let o = AnalysisOptions {
            t_end: f64::NAN,
            ..AnalysisOptions::default()
        };
        assert!(matches!(
            o.validate(),
            Err(Error::InvalidOption { name: "t_end", .. })
        ));
    }
}
