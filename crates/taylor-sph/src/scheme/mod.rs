//! Time integration of U_t + A(U) U_x = S(U) on the particle sets.

mod taylor;

pub use taylor::{SchemeError, StepInfo, TaylorScheme};
