//! The machine's natural frequencies against the 3–20 Hz band of organ resonance.

use crate::chain::MultibodyChain;
use crate::error::Result;
use crate::modal::{Frequency, ModalAnalysis};
use crate::system::{MechanicalSystem, StiffnessChoice};
use crate::vibration::{ResonanceReport, Weighting, ORGAN_RESONANCE_BAND_HZ};

/// Every oscillatory undamped natural frequency of `system` linearized about $(q, 0)$ (full
/// rigidity matrix), labelled `"<mode number> <dominant coordinate>"` (the coordinate with the
/// largest kinetic-energy share, named by the chain), against the 3–20 Hz band
/// ([`ORGAN_RESONANCE_BAND_HZ`]), with the factor of `weighting` at each ([`Weighting::Wk`]
/// for a seat's vertical axis, [`Weighting::Wd`] for the horizontal ones). Divergent modes
/// ($\omega^2 < 0$) do not vibrate and are left out; the mode numbers count them.
///
/// # Errors
/// The errors of [`MechanicalSystem::linearize`] and of [`ModalAnalysis::undamped`].
pub fn resonance_report<C: MultibodyChain>(
    system: &MechanicalSystem<C>,
    q: &[f64],
    weighting: Weighting,
) -> Result<ResonanceReport> {
    let model = system.linearize(q, StiffnessChoice::Full)?;
    let modal = ModalAnalysis::undamped(model.mass.as_ref(), model.stiffness.as_ref())?;
    let mut report = ResonanceReport::with_band::<&str>(&[], weighting, ORGAN_RESONANCE_BAND_HZ)?;
    report.fill(
        resonance_entries(&modal, |k| system.coordinate_name(k)),
        weighting,
        ORGAN_RESONANCE_BAND_HZ,
    )?;
    Ok(report)
}

/// The oscillatory modes of `modal` as `("<mode number> <dominant coordinate>", f_hz)`, the
/// entries of a [`ResonanceReport`] (divergent modes left out), the coordinates named by
/// `name`. Allocates nothing.
pub(crate) fn resonance_entries<'a>(
    modal: &'a ModalAnalysis,
    name: impl Fn(usize) -> &'a str + 'a,
) -> impl Iterator<Item = (ModeLabel<'a>, f64)> + 'a {
    modal
        .modes()
        .iter()
        .enumerate()
        .filter_map(move |(i, m)| match m.frequency() {
            Frequency::Oscillatory { .. } => Some((
                ModeLabel {
                    number: i + 1,
                    coordinate: name(m.dominant_coordinate()),
                },
                m.frequency().hz(),
            )),
            Frequency::Divergent { .. } => None,
        })
}

/// A mode's label in a resonance report, `"<mode number> <dominant coordinate>"`.
pub(crate) struct ModeLabel<'a> {
    number: usize,
    coordinate: &'a str,
}

impl core::fmt::Display for ModeLabel<'_> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "{} {}", self.number, self.coordinate)
    }
}
