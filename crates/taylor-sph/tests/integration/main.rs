//! Verification of the Taylor-SPH bar against exact solutions.

mod checkpoint;
mod convergence;
mod determinism;
mod energy;
mod exactness;
mod fused_step;
mod hourglass;
mod impact;
mod materials;
mod operators;
mod paper_bars;
mod plane;
mod plane_materials;
mod schemes;
mod shear_band;
mod solid;
mod solid_materials;
mod step_eigenvalues;
mod support;
mod validation;
mod viscoplastic_bar;
mod zones;
