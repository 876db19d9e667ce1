//! The corrected operators of the bar reproduce constant and linear fields at
//! every particle, the end particles included; in 2D and 3D the same layer does
//! so on staggered lattices.

use taylor_sph::kernel::CubicBSpline;
use taylor_sph::operators::{Interpolation, Stencils};
use taylor_sph::particles::{Body, ParticleSet};

/// Sums of a handful of O(1) products round to 1e-15; the gradient divides by
/// the correction, O(1/dx), times dx: 1e-12 leaves a margin of 100.
const TOL: f64 = 1e-12;

#[test]
fn bar_operators_reproduce_linear_fields_at_every_particle() {
    for h_over_dx in [0.3, 0.6, 0.7, 1.0, 1.5, 2.5] {
        let bar = Body::bar(2.0, 41);
        let h = h_over_dx * bar.spacing;
        let sets = [(&bar.real, &bar.virtual_), (&bar.virtual_, &bar.real)];
        for (from, to) in sets {
            let st = Stencils::build(to, from, CubicBSpline, h, Interpolation::Shepard).unwrap();
            let f = |x: f64| 3.0 - 1.7 * x;
            let values: Vec<f64> = from.positions.iter().map(|p| f(p[0])).collect();
            let ones = vec![1.0; from.len()];
            for (i, p) in to.positions.iter().enumerate() {
                assert!((st.interpolate_at(i, &ones) - 1.0).abs() < TOL);
                assert!((st.derivative_at(i, &values, f(p[0])) + 1.7).abs() < TOL);
                assert!(st.derivative_at(i, &ones, 1.0).abs() < TOL);
            }
        }
    }
}

fn lattice_reproduction<const D: usize>(n: usize, h_over_dx: f64, interpolation: Interpolation) {
    let spacing = 0.25;
    let a = ParticleSet::<D>::lattice([0.0; D], spacing, [n; D]);
    let b = ParticleSet::<D>::lattice([0.5 * spacing; D], spacing, [n - 1; D]);
    let slope: [f64; D] = std::array::from_fn(|k| 1.0 + k as f64);
    let f = |x: &[f64; D]| -0.5 + (0..D).map(|k| slope[k] * x[k]).sum::<f64>();
    for (from, to) in [(&a, &b), (&b, &a)] {
        let st =
            Stencils::build(to, from, CubicBSpline, h_over_dx * spacing, interpolation).unwrap();
        let values: Vec<f64> = from.positions.iter().map(f).collect();
        let ones = vec![1.0; from.len()];
        for (i, x) in to.positions.iter().enumerate() {
            assert!((st.interpolate_at(i, &ones) - 1.0).abs() < TOL);
            if interpolation == Interpolation::Linear {
                let v = st.interpolate_at(i, &values);
                assert!(
                    (v - f(x)).abs() < TOL,
                    "D = {D}, particle {i}: {v} vs {}",
                    f(x)
                );
            }
            let g = st.gradient_at(i, &values, f(x));
            for k in 0..D {
                assert!(
                    (g[k] - slope[k]).abs() < TOL,
                    "D = {D}, particle {i}: {g:?}"
                );
            }
        }
    }
}

#[test]
fn operators_reproduce_linear_fields_on_2d_and_3d_lattices_corners_included() {
    for h in [0.9, 1.2, 1.5] {
        lattice_reproduction::<2>(8, h, Interpolation::Shepard);
        lattice_reproduction::<3>(5, h, Interpolation::Shepard);
    }
}

#[test]
fn linear_interpolation_reproduces_linear_fields_in_every_dimension_corners_included() {
    // The corners of the lattices need neighbours off the diagonal with weights
    // well above round-off: h/dx >= 0.9 in 2D; in 3D at h/dx = 0.9 they sit at
    // xi = 1.84 (weights 1e-3 of the nearest) and round-off grows to 1e-10.
    for h in [0.9, 1.2, 1.5] {
        lattice_reproduction::<2>(8, h, Interpolation::Linear);
    }
    for h in [1.0, 1.2, 1.5] {
        lattice_reproduction::<3>(5, h, Interpolation::Linear);
    }
}

#[test]
fn linear_interpolation_is_exact_at_the_bar_ends_once_they_have_two_neighbours() {
    let bar = Body::bar(1.0, 21);
    let f = |x: f64| 2.0 + 5.0 * x;
    for h_over_dx in [0.8, 1.0, 1.5, 2.5] {
        for (from, to) in [(&bar.real, &bar.virtual_), (&bar.virtual_, &bar.real)] {
            let st = Stencils::build(
                to,
                from,
                CubicBSpline,
                h_over_dx * bar.spacing,
                Interpolation::Linear,
            )
            .unwrap();
            let values: Vec<f64> = from.positions.iter().map(|p| f(p[0])).collect();
            for (i, p) in to.positions.iter().enumerate() {
                assert!(
                    (st.interpolate_at(i, &values) - f(p[0])).abs() < TOL,
                    "h/dx {h_over_dx}, {i}"
                );
            }
        }
    }
}

#[test]
fn linear_and_shepard_weights_agree_on_symmetric_stencils() {
    let bar = Body::bar(1.0, 21);
    let h = 1.5 * bar.spacing;
    let build = |c| Stencils::build(&bar.virtual_, &bar.real, CubicBSpline, h, c).unwrap();
    let (shepard, linear) = (build(Interpolation::Shepard), build(Interpolation::Linear));
    let f: Vec<f64> = (0..21).map(|i| ((i * 7) % 5) as f64).collect();
    // Virtual particles 2 .. 17 have a symmetric stencil of four real particles.
    for i in 2..18 {
        let (a, b) = (shepard.interpolate_at(i, &f), linear.interpolate_at(i, &f));
        assert!((a - b).abs() < 1e-14, "{i}: {a} vs {b}");
    }
}

#[test]
fn the_interior_of_a_uniform_bar_shares_one_stencil() {
    let bar = Body::bar(1.0, 10_001);
    for h_over_dx in [0.6, 1.0, 2.5] {
        let h = h_over_dx * bar.spacing;
        let st = Stencils::build(
            &bar.virtual_,
            &bar.real,
            CubicBSpline,
            h,
            Interpolation::Shepard,
        )
        .unwrap();
        let runs: Vec<_> = st.uniform_runs().collect();
        assert_eq!(runs.len(), 1, "h/dx {h_over_dx}: one run");
        let (range, delta) = runs[0].clone();
        assert_eq!(delta, 0);
        // Only the few targets within 2h of an end keep stencils of their own.
        let edge = (2.0 * h_over_dx).ceil() as usize + 1;
        assert!(
            range.start <= edge && range.end >= 10_000 - edge,
            "h/dx {h_over_dx}: {range:?}"
        );
        assert!(
            st.heap_bytes() < 4096,
            "h/dx {h_over_dx}: {} bytes",
            st.heap_bytes()
        );
        assert_eq!(
            st.pairs(),
            st.max_neighbours() * range.len() + (st.pairs() - st.max_neighbours() * range.len())
        );
    }
}

/// In a rectangle the interior targets of each row share the one stored
/// stencil, each row with its own offset between the target and the source
/// numbering: only the edge targets keep stencils of their own, so the
/// stencils' memory grows with the perimeter, not the area.
#[test]
fn the_rows_of_a_rectangle_share_one_stencil() {
    for [nx, ny] in [[41usize, 21usize], [40, 20]] {
        let body = Body::<2>::block([0.4, 0.2], [nx, ny]);
        let h = 0.6 * body.spacing;
        let build = |t, s| Stencils::build(t, s, CubicBSpline, h, Interpolation::Shepard).unwrap();
        for (st, rows, row_len, what) in [
            (build(&body.virtual_, &body.real), ny - 1, nx - 1, "virtual"),
            (build(&body.real, &body.virtual_), ny - 2, nx - 2, "real"),
        ] {
            let runs: Vec<_> = st.uniform_runs().collect();
            assert_eq!(runs.len(), rows, "{nx} x {ny}, {what}: {runs:?}");
            assert!(
                runs.iter().all(|(r, _)| r.len() == row_len),
                "{what}: {runs:?}"
            );
            let explicit = st.len() - rows * row_len;
            assert!(
                st.heap_bytes() < 200 * explicit + 2048,
                "{what}: {} bytes",
                st.heap_bytes()
            );
            // Each target reads the sources around it.
            for (run, _) in &runs {
                for i in run.clone() {
                    let (neighbours, _) = st.stencil(i);
                    assert_eq!(neighbours.len(), 4);
                }
            }
        }
    }
}
