//! The ODE steppers: explicit Runge-Kutta, Dopri5 and Radau5 against reference solutions.
//!
//! One test binary per layer (issue 17): each module below was a binary of its own.

mod ode;
mod ode_proptest;
mod radau5;
mod tolerances;
