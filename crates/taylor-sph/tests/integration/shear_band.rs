//! The compression specimen of `scenarios/compression_band.toml`: a shear
//! band at 45 degrees from the weak zone, whose width and peak strain
//! converge as the particles are refined (Perzyna's viscosity gives it a
//! width of its own), with an energy account that closes as dx shrinks.

use taylor_sph::problems::{compression_band, compression_band_rate_independent};
use taylor_sph::Scenario;
use taylor_sph::{Records, Simulation};

/// The lower band across the rows y in [30, 80] mm, at a state.
#[derive(Debug, Clone, Copy)]
struct Band {
    /// Against the horizontal (degrees), from a line fitted to the row maxima.
    angle: f64,
    /// Where the fitted line crosses y = 0.1 m, the weak zone's height (m).
    at_zone: f64,
    /// The width across the band where κ exceeds half the row's peak (m):
    /// the width along the row times sin(angle), the mean over the rows.
    width: f64,
    /// The mean over the rows of their largest κ.
    peak: f64,
}

/// The band of κ on the lattice of `nx` sites across with spacing `dx`.
fn lower_band(sim: &Simulation<2>, nx: usize, dx: f64) -> Band {
    let ny = 2 * nx - 1;
    let mut kappa = vec![vec![0.0; nx]; ny];
    for (p, &k) in sim.body().real.positions.iter().zip(sim.state().kappa()) {
        let (i, j) = ((p[0] / dx).round() as usize, (p[1] / dx).round() as usize);
        kappa[j][i] = k;
    }
    let (mut centres, mut widths, mut peaks) = (Vec::new(), Vec::new(), Vec::new());
    for (j, row) in kappa.iter().enumerate() {
        let y = j as f64 * dx;
        if !(0.03..=0.08).contains(&y) {
            continue;
        }
        let i = (0..nx).max_by(|&a, &b| row[a].total_cmp(&row[b])).unwrap();
        assert!(
            i > 0 && i < nx - 1,
            "the band lies inside the row at y = {y}"
        );
        // The vertex of the parabola through the peak and its neighbours.
        let (a, b, c) = (row[i - 1], row[i], row[i + 1]);
        centres.push(((i as f64 + 0.5 * (a - c) / (a - 2.0 * b + c)) * dx, y));
        let half = 0.5 * b;
        let (mut l, mut r) = (i, i);
        while l > 0 && row[l - 1] > half {
            l -= 1;
        }
        while r < nx - 1 && row[r + 1] > half {
            r += 1;
        }
        assert!(
            l > 0 && r < nx - 1,
            "the half-peak width lies inside the row"
        );
        let left = (l as f64 - (row[l] - half) / (row[l] - row[l - 1])) * dx;
        let right = (r as f64 + (row[r] - half) / (row[r] - row[r + 1])) * dx;
        widths.push(right - left);
        peaks.push(b);
    }
    let n = centres.len() as f64;
    let (mx, my) = (
        centres.iter().map(|c| c.0).sum::<f64>() / n,
        centres.iter().map(|c| c.1).sum::<f64>() / n,
    );
    let sxy: f64 = centres.iter().map(|c| (c.0 - mx) * (c.1 - my)).sum();
    let syy: f64 = centres.iter().map(|c| (c.1 - my) * (c.1 - my)).sum();
    let slope = sxy / syy;
    let angle = (1.0 / slope).abs().atan();
    Band {
        angle: angle.to_degrees(),
        at_zone: mx + slope * (0.1 - my),
        width: widths.iter().sum::<f64>() / n * angle.sin(),
        peak: peaks.iter().sum::<f64>() / n,
    }
}

/// The force on the top edge (N/m, compression positive) at the step nearest
/// `t`, and its largest over the run.
fn top_force(records: &Records<2>, t: f64) -> (f64, f64) {
    let top = records
        .edge_keys
        .iter()
        .position(|k| k == "boundary[1]")
        .expect("the top edge's entry");
    let at = records
        .edges
        .iter()
        .min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()))
        .expect("loads at every step");
    let peak = records
        .edges
        .iter()
        .map(|l| -l.force[top][1])
        .fold(0.0, f64::max);
    (-at.force[top][1], peak)
}

/// A row of the table: the band, the top force at 1 ms, its peak, at 3 ms,
/// and the energy imbalance.
type Row = (Band, f64, f64, f64, f64);

/// The specimen `scenario(nx)` at dx = 5, 2.5 and 1.25 mm, each row printed.
fn three_resolutions(scenario: fn(usize) -> Scenario<2>) -> Vec<Row> {
    let mut rows = Vec::new();
    for nx in [21, 41, 81] {
        let scenario = scenario(nx);
        let dx = scenario.spacing()[0];
        let mut sim = Simulation::try_from(&scenario).expect("a valid specimen");
        let records = sim.run(|_, _| {}).expect("the run completes");
        let state = sim.state();
        assert!(state.stress().iter().flatten().all(|s| s.is_finite()));
        assert_eq!(records.first_failure, None, "the residual strength holds");
        let band = lower_band(&sim, nx, dx);
        let (early, peak_force) = top_force(&records, 1.0e-3);
        let (late, _) = top_force(&records, 3.0e-3);
        let imbalance = records.energy.relative_imbalance;
        println!(
            "{}, dx = {:.2} mm: angle {:.1} deg, crossing y = 0.1 m at x = {:.1} mm, width {:.2} mm \
             ({:.1} dx), peak kappa {:.4}; top force {:.1} kN/m at 1 ms, peak {:.1}, {:.1} at \
             3 ms; energy imbalance {:.2e}",
            scenario.name.as_deref().unwrap_or_default(),
            dx * 1e3,
            band.angle,
            band.at_zone * 1e3,
            band.width * 1e3,
            band.width / dx,
            band.peak,
            early / 1e3,
            peak_force / 1e3,
            late / 1e3,
            imbalance
        );
        assert!((band.angle - 45.0).abs() < 1.5, "{band:?}");
        assert!(
            band.at_zone.abs() < 0.01,
            "the band leaves the weak zone: {band:?}"
        );
        rows.push((band, early, peak_force, late, imbalance));
    }
    rows
}

/// The change of `f` from row k to row k + 1, at the k-th halving of dx.
fn change(rows: &[Row], f: fn(&Row) -> f64, k: usize) -> f64 {
    (f(&rows[k + 1]) - f(&rows[k])).abs()
}

fn width(r: &Row) -> f64 {
    r.0.width
}

fn peak(r: &Row) -> f64 {
    r.0.peak
}

/// At dx = 5, 2.5 and 1.25 mm: two bands leave the weak zone at 45 degrees;
/// at 3 ms the lower band's width and peak κ change less at each halving of
/// dx, the force before localisation is the same, and the energy account's
/// imbalance shrinks.
#[test]
fn the_compression_specimen_forms_a_band_at_45_degrees_that_converges_with_dx() {
    let rows = three_resolutions(compression_band);
    println!(
        "changes at each halving: width {:.2} then {:.2} mm, peak kappa {:.4} then {:.4}",
        change(&rows, width, 0) * 1e3,
        change(&rows, width, 1) * 1e3,
        change(&rows, peak, 0),
        change(&rows, peak, 1)
    );
    // Measured: 4.1 then 1.3 mm; 0.016 then 0.008.
    assert!(change(&rows, width, 1) < 0.5 * change(&rows, width, 0));
    assert!(change(&rows, peak, 1) < 0.7 * change(&rows, peak, 0));
    for k in 0..2 {
        // Before the band forms the specimen is nearly homogeneous: the same
        // force at every resolution.
        assert!((rows[k + 1].1 / rows[k].1 - 1.0).abs() < 1e-3);
        assert!((rows[k + 1].2 / rows[k].2 - 1.0).abs() < 1e-3);
        // Measured: 7.7 %, 3.0 %, 1.1 %.
        assert!(rows[k + 1].4 < 0.5 * rows[k].4);
    }
    assert!(rows[2].4 < 0.015);
}

/// The same specimen in the rate-independent limit (γ = 5e4 1/s, backward
/// Euler at every flowing point): the band still leaves the weak zone at 45
/// degrees, but it is as narrow as the particles let it be, its peak κ grows
/// as dx shrinks, and the energy account does not close: the softening
/// problem without viscosity has no length scale, and no limit as dx -> 0.
#[test]
fn without_viscosity_the_band_follows_the_particles() {
    let rows = three_resolutions(compression_band_rate_independent);
    for (k, r) in rows.iter().enumerate() {
        // Measured: 1.48, 1.48, 1.43 dx.
        let dx = 5e-3 / f64::from(1 << k);
        assert!((1.2..1.8).contains(&(r.0.width / dx)), "{r:?}");
    }
    for k in 0..2 {
        // The width halves with dx (0.50, 0.48), the peak grows (0.0110,
        // 0.0130, 0.0206), and the force after localisation, at 1 ms, changes
        // by 9 % then 57 % (the viscous band's: 0.02 %).
        let ratio = rows[k + 1].0.width / rows[k].0.width;
        assert!((0.4..0.6).contains(&ratio), "{ratio}");
        assert!(rows[k + 1].0.peak > rows[k].0.peak);
        assert!((rows[k + 1].1 / rows[k].1 - 1.0).abs() > 0.05);
    }
}
