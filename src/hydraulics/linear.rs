//! The exact linearization of a [`HydraulicSystem`] at a static equilibrium.

use super::{HydraulicSystem, Supply};
use crate::chain::MultibodyChain;
use crate::elements::measure::Need;
use crate::elements::ElementScratch;
use crate::error::{Error, Result};
use crate::kinematics::forward_kinematics;
use crate::ode::OdeSystem;
use crate::system::StiffnessChoice;
use crate::workspace::Workspace;
use faer::linalg::solvers::Solve;
use faer::{Mat, Side};

impl<C: MultibodyChain> HydraulicSystem<'_, C> {
    /// The state matrix $J = \partial f/\partial x$ (dense, `dim × dim`) at a static state
    /// $x$ ($\dot q = 0$), exact at a static equilibrium ($\ddot q = 0$).
    ///
    /// **Formulas.** With $A$ the inertia matrix, $K_m$, $C_m$ the rigidity (elastic plus
    /// gravity) and damping matrices of the mechanical part, and for each actuator the force
    /// $F$, its slopes $F_l$, $F_{\dot l}$ (end-stop, friction) and the pin distance's gradient
    /// $\nabla l$ and Hessian $\nabla^2 l$ (`elements/measure.rs`):
    ///
    /// $$ \frac{\partial \ddot q}{\partial q} = A^{-1}\Bigl(-K_m + \sum_i F_i \nabla^2 l_i +
    ///    F_{l,i} \nabla l_i \nabla l_i^{\mathsf T}\Bigr),\quad
    ///    \frac{\partial \ddot q}{\partial \dot q} = A^{-1}\Bigl(-C_m + \sum_i F_{\dot l, i}
    ///    \nabla l_i \nabla l_i^{\mathsf T}\Bigr),\quad
    ///    \frac{\partial \ddot q}{\partial p_{A,i}} = A^{-1} A_{A,i} \nabla l_i , $$
    ///
    /// and $-A^{-1}A_{B,i}\nabla l_i$ for $p_{B,i}$. (At $\dot q = 0$ the Coriolis forces have no
    /// linear part; the term $-A^{-1}(\partial A/\partial q_j)\ddot q$ vanishes at an
    /// equilibrium and is left out.) The chamber rows differentiate
    /// $\dot p = \beta_e(p)/V(l)\cdot r\cdot g$ exactly: e.g.
    /// $\partial \dot p_A/\partial \dot q = -\beta_e g A_A/V_A\,\nabla l^{\mathsf T}$,
    /// $\partial \dot p_A/\partial q = -\beta_e g\, r A_A/V_A^2\,\nabla l^{\mathsf T}$ (zero with the
    /// oil locked, $r = 0$), and the flows' derivatives of [`orifice_flow`](super::orifice_flow)
    /// (the right derivative in $x_v$ at a closed spool).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `state.qd` if $\dot q \ne 0$; bad state dimensions;
    /// the errors of the mechanical linearization; a singular inertia matrix.
    pub fn linearize_static(&self, x: &[f64]) -> Result<Mat<f64>> {
        let n = self.mech.dof();
        let dim = self.dim();
        crate::error::check_finite_slice("state", x, dim)?;
        if let Some(v) = x[n..2 * n].iter().find(|v| **v != 0.0) {
            return Err(Error::invalid(
                "state.qd",
                *v,
                "the static linearization needs the velocities to be zero",
            ));
        }
        let q = &x[..n];
        let lin = self.mech.linearize(q, StiffnessChoice::Full)?;
        let mut kq = Mat::from_fn(n, n, |i, j| -lin.stiffness[(i, j)]);
        let mut cq = Mat::from_fn(n, n, |i, j| -lin.damping[(i, j)]);
        let chain = self.mech.chain();
        let mut wsk = Workspace::new(chain);
        forward_kinematics(chain, &mut wsk, q)?;
        let mut sc = ElementScratch::new(n);
        let m = self.circuit.drives.len();
        let mut grads = Mat::<f64>::zeros(n, m);
        let mut lengths = vec![0.0; m];
        for (i, d) in self.circuit.drives.iter().enumerate() {
            let a = &d.actuator;
            let meas = a.measure(chain, &wsk, q, &mut sc, Need::Hessian)?;
            let k = self.pressure_index(i);
            let f = a.force([x[k], x[k + 1]], meas.value, 0.0);
            let (fl, fld) = a.force_slopes(meas.value, 0.0);
            lengths[i] = meas.value;
            for r in sc.coords.clone() {
                grads[(r, i)] = sc.grad[r];
                for c in sc.coords.clone() {
                    kq[(r, c)] += f * sc.hess[r + c * n] + fl * sc.grad[r] * sc.grad[c];
                    cq[(r, c)] += fld * sc.grad[r] * sc.grad[c];
                }
            }
        }
        let llt = lin
            .mass
            .llt(Side::Lower)
            .map_err(|_| Error::NotPositiveDefinite {
                what: "inertia matrix",
                index: 0,
                pivot: f64::NAN,
            })?;
        let mut rhs = Mat::<f64>::zeros(n, 2 * n + 2 * m);
        for i in 0..n {
            for j in 0..n {
                rhs[(i, j)] = kq[(i, j)];
                rhs[(i, n + j)] = cq[(i, j)];
            }
        }
        for (i, d) in self.circuit.drives.iter().enumerate() {
            let [aa, ab] = d.actuator.areas();
            for r in 0..n {
                rhs[(r, 2 * n + 2 * i)] = aa * grads[(r, i)];
                rhs[(r, 2 * n + 2 * i + 1)] = -ab * grads[(r, i)];
            }
        }
        llt.solve_in_place(rhs.as_mut());
        let mut jac = Mat::<f64>::zeros(dim, dim);
        for i in 0..n {
            jac[(i, n + i)] = 1.0;
            for j in 0..2 * n {
                jac[(n + i, j)] = rhs[(i, j)];
            }
            for j in 0..2 * m {
                jac[(n + i, 2 * n + j)] = rhs[(i, 2 * n + j)];
            }
        }
        let fluid = &self.circuit.fluid;
        let ps = self.supply_pressure(x);
        let pt = self.circuit.tank_pressure;
        let ks = self.supply_index();
        // Σ of the supply flows' derivatives, for the pump row.
        let mut dsupply_dps = 0.0;
        for (i, d) in self.circuit.drives.iter().enumerate() {
            let a = &d.actuator;
            let (k, s) = (self.pressure_index(i), self.spool_index(i));
            let (pa, pb, xv) = (x[k], x[k + 1], x[s]);
            let fl = d.valve.flows(xv, ps, pt, pa, pb, fluid.density);
            let [va, vb] = a.chamber_volumes(lengths[i]);
            let [aa, ab] = a.areas();
            // The internal flow A → B (leakage and cross-port relief) and its slope.
            let (leak, cl) = a.internal_flow_and_slope(pa, pb);
            // (row, pressure, volume, net inflow r, dV/dl, area sign of ṡ, own dQ/dp, dQ/dx, dQ/dps)
            let rows = [
                (
                    k,
                    pa,
                    va,
                    fl.q_a - leak,
                    aa,
                    -aa,
                    fl.dqa_dpa - cl,
                    cl,
                    fl.dqa_dx,
                    fl.dqa_dps,
                ),
                (
                    k + 1,
                    pb,
                    vb,
                    fl.q_b + leak,
                    -ab,
                    ab,
                    fl.dqb_dpb - cl,
                    cl,
                    fl.dqb_dx,
                    fl.dqb_dps,
                ),
            ];
            for (row, p, v, r, dv_dl, area_rate, dq_dp_own, dq_dp_other, dq_dx, dq_dps) in rows {
                let (beta, dbeta) = fluid.bulk_modulus_and_slope(p);
                let (g, dg) = if r < 0.0 {
                    fluid.cavitation_factor(p)
                } else {
                    (1.0, 0.0)
                };
                let c = beta * g / v;
                for j in 0..n {
                    jac[(row, j)] = -beta * g * r * dv_dl / (v * v) * grads[(j, i)];
                    jac[(row, n + j)] = c * area_rate * grads[(j, i)];
                }
                let other = if row == k { k + 1 } else { k };
                jac[(row, row)] = (dbeta * g + beta * dg) * r / v + c * dq_dp_own;
                jac[(row, other)] = c * dq_dp_other;
                jac[(row, s)] = c * dq_dx;
                if let Some(ks) = ks {
                    jac[(row, ks)] = c * dq_dps;
                }
            }
            let w = d.valve.natural_frequency;
            jac[(s, s + 1)] = 1.0;
            jac[(s + 1, s)] = -w * w;
            jac[(s + 1, s + 1)] = -2.0 * d.valve.damping_ratio * w;
            if let Some(ks) = ks {
                let (col, dqs_dp, dqs_dps) = if xv >= 0.0 {
                    (k, fl.dqa_dpa, fl.dqa_dps)
                } else {
                    (k + 1, fl.dqb_dpb, fl.dqb_dps)
                };
                dsupply_dps += dqs_dps;
                // filled after the loop with the pump row's factor
                jac[(ks, col)] = dqs_dp;
                jac[(ks, s)] = fl.dqs_dx;
            }
        }
        if let (Supply::Pump(sp), Some(ks)) = (&self.circuit.supply, ks) {
            let mut total = 0.0;
            for (i, d) in self.circuit.drives.iter().enumerate() {
                let k = self.pressure_index(i);
                let s = self.spool_index(i);
                total += d
                    .valve
                    .flows(x[s], ps, pt, x[k], x[k + 1], fluid.density)
                    .q_supply;
            }
            let (qr, dqr) = sp.relief_flow(ps);
            let r = sp.flow - qr - total;
            let (beta, dbeta) = fluid.bulk_modulus_and_slope(ps);
            let (g, dg) = if r < 0.0 {
                fluid.cavitation_factor(ps)
            } else {
                (1.0, 0.0)
            };
            let c = beta * g / sp.line_volume;
            for j in 2 * n..ks {
                jac[(ks, j)] *= -c;
            }
            jac[(ks, ks)] = (dbeta * g + beta * dg) * r / sp.line_volume + c * (-dqr - dsupply_dps);
        }
        crate::modal::check_finite_matrix("hydraulic state matrix", jac.as_ref())?;
        Ok(jac)
    }
}
