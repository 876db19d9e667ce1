//! Verification of the Taylor-SPH bar against exact solutions.

mod convergence;
mod exactness;
mod operators;
mod paper_bars;
mod support;
mod validation;
