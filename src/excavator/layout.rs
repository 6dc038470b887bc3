//! The support layout that reproduces a given base stiffness block: [`diagonal_stance`].

use super::params::SupportParams;
use crate::error::{check_finite, check_positive, Error, Result};

/// The 3×3 base block of a rigidity matrix, coordinates $(z_c, \varphi, \theta)$, SI units
/// (N/m, N, N·m/rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BaseStiffness {
    /// $B_{11}$, N/m.
    pub zz: f64,
    /// $B_{12}$, N/rad.
    pub z_phi: f64,
    /// $B_{13}$, N/rad.
    pub z_theta: f64,
    /// $B_{22}$, N·m/rad.
    pub phi_phi: f64,
    /// $B_{23}$, N·m/rad.
    pub phi_theta: f64,
    /// $B_{33}$, N·m/rad.
    pub theta_theta: f64,
}

impl BaseStiffness {
    /// As a symmetric 3×3 array.
    pub fn to_array(&self) -> [[f64; 3]; 3] {
        [
            [self.zz, self.z_phi, self.z_theta],
            [self.z_phi, self.phi_phi, self.phi_theta],
            [self.z_theta, self.phi_theta, self.theta_theta],
        ]
    }
}

/// Four supports at the corners of a rectangle whose linearized stiffness, with the preload
/// terms of the total load `weight` (N) carried at depth `height` (m, below O1), equals
/// `target`. The damping of each support is `damping_time · k_i` (N·s/m).
///
/// A support $i$ at $(x_i, y_i, h)$ of the undercarriage frame (z down) with vertical stiffness
/// $k_i$ moves vertically by $w_i = z_c + y_i\sin\varphi + \cos\varphi(h\cos\theta - x_i\sin\theta)$
/// under the rotation $R_x(\varphi)R_y(\theta)$; to first order $w_i \approx z_c + y_i\varphi - x_i\theta$.
/// Its potential $\tfrac12 k_i (w_i - w_{i0})^2$ has the Hessian
/// $k_i\nabla w_i\nabla w_i^\mathsf{T} + F_i\nabla^2 w_i$ with the preload $F_i = k_i(w_i - w_{i0})$, and at
/// the level pose $\nabla^2 w_i$ has $\partial^2 w_i/\partial\varphi^2 = \partial^2 w_i/\partial\theta^2 = -h$
/// as its only entries. Summed over the supports, with the total preload $W = \sum F_i$ (the
/// machine's weight),
///
/// $$ B_{11} = \sum k_i,\quad B_{12} = \sum k_i y_i,\quad B_{13} = -\sum k_i x_i,\quad
///    B_{22} = \sum k_i y_i^2 - W h,\quad B_{23} = -\sum k_i x_i y_i,\quad B_{33} = \sum k_i x_i^2 - W h. $$
///
/// This function inverts these six relations for four supports at the corners of a
/// rectangle, $x \in \{x_f, x_r\}$, $y = \pm b$, with one stiffness $k_a$ on the diagonal
/// front-right/rear-left and $k_b$ on the other: with $K = B_{11}$,
/// $\bar x = -B_{13}/K = (x_f + x_r)/2$, $s = x_f - x_r = 2\sqrt{(B_{33} + Wh)/K - \bar x^2}$,
/// $b = \sqrt{(B_{22} + W h)/K}$, $k_a + k_b = K/2$, $k_a - k_b = -B_{23}/(b s)$; and
/// $B_{12} = 0$ holds by symmetry. See `docs/model.md` for the numbers.
///
/// Order: front-right $(x_f, +b)$, front-left $(x_f, -b)$, rear-left $(x_r, -b)$,
/// rear-right $(x_r, +b)$.
///
/// # Errors
/// [`Error::InvalidParameter`] if an input is not finite or not positive where it must be, if
/// `target.z_phi ≠ 0` (this layout is left-right balanced), or if the target is not realizable
/// by this layout (a negative square root or a negative stiffness).
pub fn diagonal_stance(
    target: &BaseStiffness,
    weight: f64,
    height: f64,
    damping_time: f64,
) -> Result<Vec<SupportParams>> {
    check_positive("target.zz", target.zz)?;
    check_finite("weight", weight)?;
    check_finite("height", height)?;
    check_finite("damping_time", damping_time)?;
    for (name, v) in [
        ("target.z_theta", target.z_theta),
        ("target.phi_phi", target.phi_phi),
        ("target.phi_theta", target.phi_theta),
        ("target.theta_theta", target.theta_theta),
    ] {
        check_finite(name, v)?;
    }
    if target.z_phi != 0.0 {
        return Err(Error::invalid(
            "target.z_phi",
            target.z_phi,
            "the diagonal stance is left-right balanced: B12 must be 0",
        ));
    }
    let k = target.zz;
    let x_bar = -target.z_theta / k;
    let preload = weight * height;
    let spread_sq = (target.theta_theta + preload) / k - x_bar * x_bar;
    if spread_sq <= 0.0 {
        return Err(Error::invalid(
            "target.theta_theta",
            target.theta_theta,
            "pitch stiffness too small for the stiffness centroid offset",
        ));
    }
    let s = 2.0 * spread_sq.sqrt();
    let b_sq = (target.phi_phi + preload) / k;
    if b_sq <= 0.0 {
        return Err(Error::invalid(
            "target.phi_phi",
            target.phi_phi,
            "roll stiffness must be positive",
        ));
    }
    let b = b_sq.sqrt();
    let diff = -target.phi_theta / (b * s);
    let (ka, kb) = (0.25 * k + 0.5 * diff, 0.25 * k - 0.5 * diff);
    if ka <= 0.0 || kb <= 0.0 {
        return Err(Error::invalid(
            "target.phi_theta",
            target.phi_theta,
            "roll-pitch coupling too large for a rectangular stance",
        ));
    }
    let (xf, xr) = (x_bar + 0.5 * s, x_bar - 0.5 * s);
    let support = |x: f64, y: f64, ki: f64| SupportParams {
        position: [x, y, height],
        stiffness: ki,
        damping: damping_time * ki,
    };
    Ok(vec![
        support(xf, b, ka),
        support(xf, -b, kb),
        support(xr, -b, ka),
        support(xr, b, kb),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stance_reproduces_the_stiffness_moments() {
        // Independent check: sum the moments of the returned layout directly.
        let t = super::super::params::PAPER_BASE_STIFFNESS;
        let (w, h) = (1.0e5, 0.8);
        let s = diagonal_stance(&t, w, h, 1e-3).unwrap();
        let sum = |f: &dyn Fn(&SupportParams) -> f64| s.iter().map(f).sum::<f64>();
        let k = |p: &SupportParams| p.stiffness;
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * t.theta_theta;
        assert!(close(sum(&k), t.zz));
        assert!(close(sum(&|p| k(p) * p.position[1]), t.z_phi));
        assert!(close(-sum(&|p| k(p) * p.position[0]), t.z_theta));
        assert!(close(
            sum(&|p| k(p) * p.position[1].powi(2)) - w * h,
            t.phi_phi
        ));
        assert!(close(
            -sum(&|p| k(p) * p.position[0] * p.position[1]),
            t.phi_theta
        ));
        assert!(close(
            sum(&|p| k(p) * p.position[0].powi(2)) - w * h,
            t.theta_theta
        ));
        assert!(s.iter().all(|p| p.stiffness > 0.0 && p.position[2] == h));
    }

    #[test]
    fn unrealizable_targets_are_rejected() {
        let mut t = super::super::params::PAPER_BASE_STIFFNESS;
        t.phi_theta = -10.0e8;
        let e = diagonal_stance(&t, 0.0, 0.8, 0.0).unwrap_err();
        assert!(e.to_string().contains("target.phi_theta"), "{e}");
        let mut t = super::super::params::PAPER_BASE_STIFFNESS;
        t.z_phi = 1.0;
        assert!(diagonal_stance(&t, 0.0, 0.8, 0.0).is_err());
        let t = super::super::params::PAPER_BASE_STIFFNESS;
        assert!(diagonal_stance(&t, f64::NAN, 0.8, 0.0).is_err());
    }
}
