//! Verification of the Taylor-SPH bar against exact solutions.

mod elastic_bar;
