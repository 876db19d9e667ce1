//! Away from C = 1 the scheme is second order: the observed order of the L2
//! error of the velocity on a smooth pulse, before and after its reflections.

use crate::support::errors;
use taylor_sph::problems::smooth_pulse_bar;

/// Least-squares slope of log(error) against log(dx).
fn fitted_order(dx: &[f64], err: &[f64]) -> f64 {
    let n = dx.len() as f64;
    let x: Vec<f64> = dx.iter().map(|d| d.ln()).collect();
    let y: Vec<f64> = err.iter().map(|e| e.ln()).collect();
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

#[test]
fn smooth_pulse_converges_at_second_order_for_courant_one_half() {
    let counts = [51, 101, 201, 401, 801];
    let dx: Vec<f64> = counts.iter().map(|&n| 1.0 / (n - 1) as f64).collect();
    let runs: Vec<Vec<(f64, f64, f64)>> = counts
        .iter()
        .map(|&n| errors(&smooth_pulse_bar(n, 1.0, 0.5)))
        .collect();
    for (k, when) in [
        "before the reflections (4.5 ms)",
        "after both reflections (14.5 ms)",
    ]
    .iter()
    .enumerate()
    {
        let l2: Vec<f64> = runs.iter().map(|r| r[k].1).collect();
        let order = fitted_order(&dx, &l2);
        // Measured: 1.96 before and 1.93 after (docs/theory.md).
        assert!(
            order >= 1.9,
            "{when}: fitted order {order:.3}, errors {l2:?}"
        );
        for pair in l2.windows(2) {
            let local = (pair[0] / pair[1]).log2();
            // Measured between successive refinements: 1.90 to 2.00.
            assert!(
                local >= 1.85,
                "{when}: order {local:.3} between refinements, {l2:?}"
            );
        }
    }
}

#[test]
fn linear_interpolation_keeps_second_order_on_fine_grids_where_shepard_degrades() {
    use taylor_sph::operators::Interpolation;
    let order = |interpolation| {
        let l2: Vec<f64> = [801, 1601, 3201]
            .iter()
            .map(|&n| {
                let mut s = smooth_pulse_bar(n, 1.0, 0.5);
                s.kernel.interpolation = interpolation;
                errors(&s)[0].1
            })
            .collect();
        [(l2[0] / l2[1]).log2(), (l2[1] / l2[2]).log2()]
    };
    // Shepard's weights are first order on the one-sided stencils near the loaded
    // end: measured 1.83 and 1.69, falling towards 1.
    let shepard = order(Interpolation::Shepard);
    assert!(
        shepard[1] < 1.8 && shepard[1] < shepard[0],
        "Shepard: {shepard:?}"
    );
    // Linearly corrected weights: measured 2.00 and 2.00.
    let linear = order(Interpolation::Linear);
    assert!(linear.iter().all(|&p| p >= 1.95), "linear: {linear:?}");
}
