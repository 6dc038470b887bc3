//! [`Supply`]: where the valves take their oil from.

use crate::error::{check_positive, Result};

/// The smooth positive part $\max(x, 0)$ rounded over $[0, w]$: $0$ for $x \le 0$, $x^2/(2w)$
/// on $[0, w]$, $x - w/2$ above (continuously differentiable), and its derivative.
#[inline]
pub(crate) fn smooth_positive_part(x: f64, w: f64) -> (f64, f64) {
    if x <= 0.0 {
        (0.0, 0.0)
    } else if x < w {
        (x * x / (2.0 * w), x / w)
    } else {
        (x - 0.5 * w, 1.0)
    }
}

/// A pressure relief valve's smooth characteristic: the flow through it at the pressure
/// (or pressure difference) $p$ across it,
///
/// $$ Q_r(p) = K_r\,\operatorname{ramp}_w(p - p_c), $$
///
/// closed below the cracking pressure $p_c$, linear above it with the gain $K_r$ (the usual
/// pressure-override characteristic of a direct-acting relief valve; Merritt, *Hydraulic
/// Control Systems*, Wiley 1967), rounded over the width $w$
/// ($\operatorname{ramp}_w(x) = x^2/(2w)$ on $[0, w]$, $x - w/2$ above) so that the flow is
/// continuously differentiable and the Jacobian stays finite. The pump's relief
/// ([`PumpSupply`]) and an actuator's cross-port relief valves
/// ([`HydraulicActuator::with_port_relief`](super::HydraulicActuator::with_port_relief)) use it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReliefValve {
    /// Cracking pressure $p_c$, Pa.
    pub cracking_pressure: f64,
    /// Gain $K_r$, m³/(s·Pa).
    pub gain: f64,
    /// Rounding width $w$, Pa.
    pub width: f64,
}

impl ReliefValve {
    /// The flow $Q_r(p)$ and its slope $dQ_r/dp$.
    #[inline]
    pub fn flow(&self, p: f64) -> (f64, f64) {
        let (r, dr) = smooth_positive_part(p - self.cracking_pressure, self.width);
        (self.gain * r, self.gain * dr)
    }

    /// Checks the parameters; `name` prefixes the messages.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming `<name>.<field>` for
    /// a non-positive or non-finite value.
    pub fn validate(&self, name: &str) -> Result<()> {
        check_positive(
            format_args!("{name}.cracking_pressure"),
            self.cracking_pressure,
        )?;
        check_positive(format_args!("{name}.gain"), self.gain)?;
        check_positive(format_args!("{name}.width"), self.width)
    }
}

/// A fixed-displacement pump with a relief valve, feeding a supply line of volume $V_s$ whose
/// pressure $p_S$ is a state:
///
/// $$ \dot p_S = \frac{\beta_e(p_S)}{V_s}\Bigl(Q_p - Q_r(p_S) - \sum_i Q_{S,i}\Bigr),\qquad
///    Q_r = K_r\,\operatorname{ramp}_w(p_S - p_r), $$
///
/// with the pump's flow $Q_p$ (displacement × speed, volumetric losses neglected), the relief
/// valve's linear pressure–flow characteristic above its cracking pressure $p_r$ (gain $K_r$),
/// rounded over the width $w$ ([`ReliefValve`], [`relief`](Self::relief)), and the valves'
/// supply flows $Q_{S,i}$.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PumpSupply {
    /// Pump flow $Q_p$, m³/s.
    pub flow: f64,
    /// Relief cracking pressure $p_r$, Pa (absolute).
    pub relief_pressure: f64,
    /// Relief gain $K_r$, m³/(s·Pa).
    pub relief_gain: f64,
    /// Rounding width $w$ of the relief characteristic, Pa.
    pub relief_width: f64,
    /// Volume of the supply line $V_s$, m³.
    pub line_volume: f64,
}

impl PumpSupply {
    /// The relief valve: [`ReliefValve`] of this pump's cracking pressure, gain and width.
    pub fn relief(&self) -> ReliefValve {
        ReliefValve {
            cracking_pressure: self.relief_pressure,
            gain: self.relief_gain,
            width: self.relief_width,
        }
    }

    /// The relief flow $Q_r(p)$ and its slope.
    pub(crate) fn relief_flow(&self, p: f64) -> (f64, f64) {
        self.relief().flow(p)
    }

    /// The supply pressure at which the relief valve passes the whole pump flow (closed valves).
    pub fn relief_equilibrium_pressure(&self) -> f64 {
        let y = self.flow / self.relief_gain;
        let w = self.relief_width;
        let x = if y >= 0.5 * w {
            y + 0.5 * w
        } else {
            (2.0 * w * y).sqrt()
        };
        self.relief_pressure + x
    }
}

/// The supply of a [`HydraulicCircuit`](super::HydraulicCircuit).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Supply {
    /// An ideal source at constant pressure $p_S$ (Pa, absolute): an accumulator or a
    /// pressure-compensated pump far from its flow limit. No state.
    ConstantPressure(f64),
    /// A fixed-displacement pump with a relief valve and a supply line: one pressure state.
    Pump(PumpSupply),
}

impl Supply {
    /// Checks the parameters.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming `supply.<field>` for
    /// a non-positive or non-finite value.
    pub fn validate(&self) -> Result<()> {
        match self {
            Supply::ConstantPressure(p) => check_positive("supply.pressure", *p),
            Supply::Pump(s) => {
                check_positive("supply.flow", s.flow)?;
                check_positive("supply.relief_pressure", s.relief_pressure)?;
                check_positive("supply.relief_gain", s.relief_gain)?;
                check_positive("supply.relief_width", s.relief_width)?;
                check_positive("supply.line_volume", s.line_volume)
            }
        }
    }

    /// Whether the supply has a pressure state.
    pub fn has_state(&self) -> bool {
        matches!(self, Supply::Pump(_))
    }

    /// The circuit's working pressure level, Pa: the constant supply pressure, or the pump's
    /// relief setting.
    pub fn nominal_pressure(&self) -> f64 {
        match self {
            Supply::ConstantPressure(p) => *p,
            Supply::Pump(s) => s.relief_pressure,
        }
    }
}
