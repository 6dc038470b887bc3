//! The 6-DOF hydraulic excavator of Lazarević & Lazarević (2018): the BTH-600 on its supports
//! and hydraulic cylinders.
//!
//! The chain (paper, section "Coordinate systems", Figures 2–4) has the frames
//!
//! | frame | joint | carries |
//! | --- | --- | --- |
//! | `z_c` | prismatic z | — |
//! | `phi` | revolute x | — |
//! | `theta` | revolute y | undercarriage (body 1), origin O1 = O |
//! | `platform` | fixed: O2, $R_z(\psi)$ | platform with cab (body 2), seat point S |
//! | `alpha` | revolute y at O3 | boom (body 3) |
//! | `beta` | revolute y at O4 | arm (body 4) |
//! | `gamma` | revolute y at O5 | bucket and soil payload (body 5), cutting edge E on x5 |
//!
//! so that ${}^{W}T_1 = T(z_c)\,R_x(\varphi)\,R_y(\theta)$, ${}^{1}T_2 = T(O_2)\,R_z(\psi)$,
//! ${}^{2}T_3 = T(O_3)\,R_y(\alpha)$, ${}^{3}T_4 = T(l_3 e_x)\,R_y(\beta)$,
//! ${}^{4}T_5 = T(l_4 e_x)\,R_y(\gamma)$ (world z down, gravity along +z).
//!
//! Elements: every support $i$ is a vertical spring and damper at $(x_i, y_i, h)$ of the
//! undercarriage frame, preloaded so that the machine is level at the locked pose (levelled by
//! the [machine layer](crate::machine), [`Excavator::support_preloads`]); every hydraulic cylinder is an oil spring of stiffness
//! $k = nE(A_p^2/V_p + A_r^2/V_r)$ between its pins with free length equal to the pin distance
//! at the locked pose, plus a viscous damper. The potential energy (paper, eq. 2's $E_p$) is the
//! gravity potential of the bodies plus the elastic energy of the elements; its Hessian at the
//! equilibrium is the rigidity matrix $B$ of eq. 3, the elastic part alone the paper's $B$
//! (the text before Table 2).
//!
//! [`Excavator`] is a thin model over the [machine layer](crate::machine): it is a
//! [`Machine`](crate::machine::Machine), so the equilibrium, matrices, equations of motion,
//! modes, point motions, frequency responses, resonance report and exposure chain are the
//! layer's, for this system. The operator's side (issue 7) binds the excavator's points:
//! [`Excavator::seat_motion`] (the seat S's acceleration $J_S\ddot q + \dot J_S\dot q$ with
//! $\ddot q$ from the equations of motion), [`Excavator::with_digging_force`] (a digging
//! resistance $F(t)$ at the cutting edge E, generalized force $J_E^\mathsf{T}F$) and
//! [`Excavator::seat_frf`] (the frequency response from a unit force at E to the seat's motion in
//! the platform axes, input $b = J_E^\mathsf{T}e$, output $L = R_2^\mathsf{T} J_S$).
//!
//! ```
//! use excavator_dynamics::prelude::*;
//! let ex = Excavator::bth600();
//! assert_eq!(ex.dof(), 6);
//! assert!((ex.total_mass() - 10_633.0).abs() < 1e-9);
//! assert_eq!(Coord::Beta.index(), 4);
//! ```

mod analysis;
mod build;
mod layout;
mod model;
mod operator;
mod params;
mod pose;
mod slewing;

pub use analysis::{run_analysis, AnalysisOptions, AnalysisReport, StepperChoice};
pub(crate) use build::machine_of;
pub use build::{frames, CylinderId, BUCKET_LINKAGE};
pub use layout::{diagonal_stance, BaseStiffness};
pub use model::Excavator;
pub use params::{
    BodyParams, BucketDrive, BucketLinkageParams, CylinderParams, ExcavatorParams, SupportParams,
    PAPER_BASE_STIFFNESS, PAPER_TOTAL_MASS, SUPPORT_DAMPING_TIME,
};
pub use pose::{Coord, Pose};
pub use slewing::SLEW;
