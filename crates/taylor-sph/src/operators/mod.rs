//! Corrected SPH operators from one particle set to another, stored as compact stencils.
//!
//! With a Lagrangian kernel (paper, section 3.2.1) the neighbours never change,
//! so every weight of the corrected interpolation (eq. 27-28) and of the
//! first-order corrected gradient (eq. 31-32) is computed once:
//! - `neighbours.rs`: which sources lie in a target's support;
//! - `correction.rs`: the corrected weights of one target (eq. 27-32);
//! - `uniform.rs`: one stored copy of the interior stencil of a uniform lattice;
//! - `stencils.rs`: their storage and the queries the schemes make.

mod correction;
mod neighbours;
mod stencils;
mod uniform;

pub use stencils::{Neighbour, OneRun, Segments, Stencils, UniformStencil, Window};
pub use uniform::Corners;

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Which correction the interpolation carries.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Interpolation {
    /// Shepard's zeroth-order correction, eq. 27-28: exact for constant fields.
    /// On a stencil that is not symmetric (near the ends of a bar) it is first
    /// order only, which limits the global accuracy to O(dx) on fine grids.
    #[default]
    Shepard,
    /// First-order correction: weights Omega_J W_IJ (alpha + beta . (x_J - x_I))
    /// with alpha, beta chosen so that linear fields are exact. Identical to
    /// Shepard on a symmetric stencil; where the neighbours cannot fix a linear
    /// field (a single neighbour, or all on one line in 2D), it falls back to
    /// Shepard.
    Linear,
}

/// Why a set of corrected weights could not be built.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum OperatorError {
    /// The kernel support of a target particle holds no source particle with a
    /// positive weight, so the Shepard denominator of eq. 28 vanishes.
    #[error("particle {target} at {position:?} has no neighbour inside the kernel support (radius {radius:.6e} m)")]
    NoNeighbours {
        /// The target particle.
        target: usize,
        /// Its position (m).
        position: Vec<f64>,
        /// The support radius 2h (m).
        radius: f64,
    },
    /// The gradient correction matrix of eq. 32 is singular: the neighbours do
    /// not span the D directions (too few of them, or all on one line or plane).
    #[error("particle {target} at {position:?} has {neighbours} neighbours that do not span every direction: the gradient correction (eq. 32) is singular")]
    SingularCorrection {
        /// The target particle.
        target: usize,
        /// Its position (m).
        position: Vec<f64>,
        /// The sources in its support.
        neighbours: usize,
    },
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::CubicBSpline;
    use crate::particles::ParticleSet;

    /// A lattice and the same lattice shifted by half a spacing along every axis
    /// (the D-dimensional analogue of the real and virtual particles of the bar).
    fn staggered<const D: usize>(n: usize) -> (ParticleSet<D>, ParticleSet<D>) {
        let sources = ParticleSet::lattice([0.0; D], 0.1, [n; D]);
        let targets = ParticleSet::lattice([0.05; D], 0.1, [n - 1; D]);
        (sources, targets)
    }

    fn check_linear_reproduction<const D: usize>(n: usize, h_over_dx: f64) {
        let (sources, targets) = staggered::<D>(n);
        let b: [f64; D] = std::array::from_fn(|a| 0.7 - 1.3 * a as f64);
        let linear = |x: [f64; D]| 2.5 + (0..D).map(|a| b[a] * x[a]).sum::<f64>();
        // Both directions: sources -> targets and targets -> sources, the end
        // particles (lattice corners, whose stencils are one-sided) included.
        for (from, to) in [(&sources, &targets), (&targets, &sources)] {
            let st = Stencils::build(
                to,
                from,
                CubicBSpline,
                h_over_dx * 0.1,
                Interpolation::Shepard,
            )
            .unwrap();
            let f: Vec<f64> = from.positions.iter().map(|&x| linear(x)).collect();
            let ones = vec![1.0; from.len()];
            for (i, &x) in to.positions.iter().enumerate() {
                // Shepard interpolation reproduces constants everywhere (eq. 27).
                assert!((st.interpolate_at(i, &ones) - 1.0).abs() < 1e-12);
                // The corrected gradient of a linear field is exact everywhere (eq. 31).
                let g = st.gradient_at(i, &f, linear(x));
                for a in 0..D {
                    assert!((g[a] - b[a]).abs() < 1e-12, "D={D} i={i}: {g:?} vs {b:?}");
                }
                let g0 = st.gradient_at(i, &ones, 1.0);
                assert!(g0.iter().all(|c| c.abs() < 1e-12));
            }
        }
    }

    #[test]
    fn operators_reproduce_constant_and_linear_fields_in_1d() {
        for h in [0.3, 0.6, 1.0, 1.5, 2.5] {
            check_linear_reproduction::<1>(21, h);
        }
    }

    #[test]
    fn operators_reproduce_constant_and_linear_fields_in_2d() {
        for h in [0.9, 1.0, 1.5] {
            check_linear_reproduction::<2>(9, h);
        }
    }

    #[test]
    fn operators_reproduce_constant_and_linear_fields_in_3d() {
        for h in [0.9, 1.0, 1.3] {
            check_linear_reproduction::<3>(6, h);
        }
    }

    #[test]
    fn interpolation_reproduces_linear_fields_where_the_stencil_is_symmetric() {
        let (sources, targets) = staggered::<2>(9);
        // 2h = 0.12 reaches the four corners of each cell (0.0707 away) and no further (0.158).
        let st = Stencils::build(
            &targets,
            &sources,
            CubicBSpline,
            0.06,
            Interpolation::Shepard,
        )
        .unwrap();
        let f: Vec<f64> = sources
            .positions
            .iter()
            .map(|x| 1.0 + 3.0 * x[0] - x[1])
            .collect();
        // Every target of the staggered lattice sits at the centre of its 2 x 2 stencil.
        for (i, x) in targets.positions.iter().enumerate() {
            assert!((st.interpolate_at(i, &f) - (1.0 + 3.0 * x[0] - x[1])).abs() < 1e-12);
        }
    }

    #[test]
    fn a_support_that_reaches_no_source_is_an_error_not_a_nan() {
        let (sources, targets) = staggered::<1>(11);
        // 2h = 0.04 < 0.05, the distance to the nearest source.
        let err = Stencils::build(
            &targets,
            &sources,
            CubicBSpline,
            0.02,
            Interpolation::Shepard,
        )
        .unwrap_err();
        assert!(
            matches!(err, OperatorError::NoNeighbours { target: 0, .. }),
            "{err}"
        );
    }

    #[test]
    fn a_lattice_corner_with_a_single_neighbour_takes_one_sided_differences() {
        let (sources, targets) = staggered::<2>(9);
        // 2h = 0.12: the corner source (0, 0) sees only the target (0.05, 0.05),
        // whose correction matrix is singular: its diagonal is taken instead.
        let st = Stencils::build(
            &sources,
            &targets,
            CubicBSpline,
            0.06,
            Interpolation::Shepard,
        )
        .unwrap();
        assert_eq!((st.min_neighbours(), st.max_neighbours()), (1, 4));
        let mut f = vec![0.0; targets.len()];
        f[0] = 3.0;
        // The particle's own value 1: (3 - 1) / 0.05 along each axis.
        let g = st.gradient_at(0, &f, 1.0);
        for a in 0..2 {
            assert!((g[a] - 40.0).abs() < 1e-11, "{g:?}");
        }
        // Its interpolated value as its own: no gradient (a mirror image even
        // across both edges).
        let g = st.gradient_at(0, &f, st.interpolate_at(0, &f));
        assert!(g.iter().all(|c| c.abs() < 1e-12), "{g:?}");
    }

    /// A concave corner of a staircase: the particle (0.1, 0.1) of a 3 by 3
    /// lattice with the cell at (0.05, 0.15) removed reads three cells. Each
    /// takes 2 / (3 dx) along each axis, signed by its side, and the self
    /// weight the rest: with the boundary value 0 of a traction-free face the
    /// derivative along an axis is the summation by parts of the cells'
    /// (`docs/theory.md`, section 4), exact for a linear field that vanishes
    /// on the corner's faces across that axis, as a traction does.
    #[test]
    fn a_concave_corner_weighs_its_cells_evenly() {
        let corners = ParticleSet::<2>::lattice([0.1, 0.1], 0.1, [1, 1]);
        let mut cells = ParticleSet::<2>::lattice([0.05, 0.05], 0.1, [2, 2]);
        cells.positions.remove(2);
        cells.volumes.remove(2);
        let st =
            Stencils::build(&corners, &cells, CubicBSpline, 0.06, Interpolation::Shepard).unwrap();
        let corner = 0;
        let mut weights = Vec::new();
        let own = st.for_each_neighbour(corner, |j, _, w| weights.push((j, *w)));
        let k = 2.0 / (3.0 * 0.1);
        // Cells (0.05, 0.05), (0.15, 0.05), (0.15, 0.15).
        let expected = [[-k, -k], [k, -k], [k, k]];
        assert_eq!(weights.len(), 3);
        for (j, w) in weights {
            for a in 0..2 {
                assert!((w[a] - expected[j][a]).abs() < 1e-12 * k, "{j}: {w:?}");
            }
        }
        assert!((own[0] + k).abs() < 1e-12 * k && (own[1] - k).abs() < 1e-12 * k);
        // 3 (x - 0.1) vanishes on the face x = 0.1 (0.1 <= y <= 0.15), and
        // -2 (y - 0.1) on the face y = 0.1 (0.05 <= x <= 0.1).
        let along = |a: usize, slope: f64| -> Vec<f64> {
            cells
                .positions
                .iter()
                .map(|p| slope * (p[a] - 0.1))
                .collect()
        };
        let gx = st.gradient_at(corner, &along(0, 3.0), 0.0)[0];
        let gy = st.gradient_at(corner, &along(1, -2.0), 0.0)[1];
        assert!(
            (gx - 3.0).abs() < 1e-12 && (gy + 2.0).abs() < 1e-12,
            "{gx} {gy}"
        );
    }

    #[test]
    fn neighbours_on_one_line_cannot_correct_a_2d_gradient() {
        let sources = ParticleSet::<2>::lattice([0.0, 0.0], 0.1, [5, 1]);
        let targets = ParticleSet::<2>::lattice([0.2, 0.0], 0.1, [1, 1]);
        let err = Stencils::build(
            &targets,
            &sources,
            CubicBSpline,
            0.1,
            Interpolation::Shepard,
        )
        .unwrap_err();
        assert!(
            matches!(err, OperatorError::SingularCorrection { .. }),
            "{err}"
        );
    }

    #[test]
    fn nearest_neighbour_stencils_of_the_bar_are_centred_differences() {
        let bar = crate::particles::Body::bar(1.0, 11);
        let dx = bar.spacing;
        let st = Stencils::build(
            &bar.virtual_,
            &bar.real,
            CubicBSpline,
            0.7 * dx,
            Interpolation::Shepard,
        )
        .unwrap();
        assert_eq!(st.max_neighbours(), 2);
        let f: Vec<f64> = (0..11).map(|i| (i * i) as f64).collect();
        for i in 0..10 {
            let mid = st.interpolate_at(i, &f);
            assert!(
                (mid - 0.5 * (f[i] + f[i + 1])).abs() < 1e-13 * f[i + 1],
                "{i}: {mid}"
            );
            let d = st.derivative_at(i, &f, mid);
            let centred = (f[i + 1] - f[i]) / dx;
            assert!(
                (d - centred).abs() < 1e-13 * centred,
                "{i}: {d} vs {centred}"
            );
        }
    }

    /// The stencils built on a pool of two threads, chunk by chunk, are
    /// those built on one: a lattice with its shared interior stencil, a
    /// jittered set whose stencils are all its own, and a bar, each of more
    /// targets than a chunk holds.
    #[test]
    fn the_stencils_do_not_depend_on_the_threads_that_build_them() {
        fn on<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("a pool")
                .install(f)
        }
        let (sources, targets) = staggered::<2>(90);
        let mut jittered = targets.clone();
        for (i, p) in jittered.positions.iter_mut().enumerate() {
            p[0] += 0.01 * ((i * 7919 % 13) as f64 / 13.0 - 0.5);
        }
        let bar = ParticleSet::lattice([0.0], 1e-3, [20_001]);
        let bar_targets = ParticleSet::lattice([5e-4], 1e-3, [20_000]);
        let plane = |targets: &ParticleSet<2>| {
            Stencils::build(targets, &sources, CubicBSpline, 0.1, Interpolation::Shepard)
        };
        for targets in [&targets, &jittered] {
            let one = on(1, || plane(targets)).expect("stencils");
            assert_eq!(on(2, || plane(targets)).expect("stencils"), one);
        }
        assert!(on(1, || plane(&targets))
            .expect("stencils")
            .uniform
            .is_some());
        // Each target's stencil is the one it has built alone: its own
        // neighbours, its weights to round-off (the shared stencil's are the
        // middle target's), whatever chunk and run it fell in.
        let built = on(2, || plane(&jittered)).expect("stencils");
        assert!(built.uniform_runs().count() > 1, "runs of the jittered set");
        for i in (0..jittered.len()).step_by(7) {
            let alone = ParticleSet {
                positions: vec![jittered.positions[i]],
                volumes: vec![jittered.volumes[i]],
            };
            let (want, want_self) = plane(&alone).expect("a stencil").stencil(0);
            let (got, got_self) = built.stencil(i);
            let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * (1.0 + b.abs());
            assert_eq!(got.len(), want.len(), "target {i}");
            for ((j, w, g), (k, v, f)) in got.iter().zip(&want) {
                assert_eq!(j, k, "target {i}");
                assert!(
                    close(*w, *v) && close(g[0], f[0]) && close(g[1], f[1]),
                    "target {i}"
                );
            }
            assert!(close(got_self[0], want_self[0]) && close(got_self[1], want_self[1]));
        }
        let line = || {
            Stencils::build(
                &bar_targets,
                &bar,
                CubicBSpline,
                1e-3,
                Interpolation::Linear,
            )
        };
        assert_eq!(
            on(2, line).expect("stencils"),
            on(1, line).expect("stencils")
        );
    }
}
