//! The compression specimen of `scenarios/compression_band.toml`: a shear
//! band at 45 degrees from the weak zone, whose width and peak strain
//! converge as the particles are refined (Perzyna's viscosity gives it a
//! width of its own), with an energy account that closes as dx shrinks.

use taylor_sph::boundary::{FaceBoundary, FaceCondition};
use taylor_sph::dimension::{Dim, Dimension};
use taylor_sph::geometry::Face;
use taylor_sph::problems::{
    compression_band, compression_band_rate_independent, compression_band_solid, notched_band_solid,
};
use taylor_sph::Scenario;
use taylor_sph::{Records, Simulation};

/// A band of κ across some rows, at a state.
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

/// The lattice's κ layer by layer across z (one layer in plane strain), each
/// a grid of rows along y of sites along x.
fn kappa_layers<const D: usize>(sim: &Simulation<D>) -> Vec<Vec<Vec<f64>>>
where
    Dim<D>: Dimension<D>,
{
    let n = sim.lattice().counts;
    let layers = if D == 3 { n[D - 1] } else { 1 };
    let mut kappa = vec![vec![vec![0.0; n[0]]; n[1]]; layers];
    for (site, &k) in sim.lattice().sites.iter().zip(sim.state().kappa()) {
        let layer = if D == 3 { site[D - 1] } else { 0 };
        kappa[layer][site[1]][site[0]] = k;
    }
    kappa
}

/// The band of κ across the rows at y in `rows` of the grid `kappa` of
/// spacing `dx`, which leaves the weak zone at y = 0.1 m.
fn band(kappa: &[Vec<f64>], dx: f64, rows: [f64; 2]) -> Band {
    let nx = kappa[0].len();
    let (mut centres, mut widths, mut peaks) = (Vec::new(), Vec::new(), Vec::new());
    for (j, row) in kappa.iter().enumerate() {
        let y = j as f64 * dx;
        if y < rows[0] - 1e-9 * dx || y > rows[1] + 1e-9 * dx {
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

/// The lower band of the plane specimen, across the rows y in [30, 80] mm.
fn lower_band(sim: &Simulation<2>, dx: f64) -> Band {
    band(&kappa_layers(sim)[0], dx, [0.03, 0.08])
}

/// The force on the top edge (N/m, compression positive; N on a solid's top
/// face) at the step nearest `t`, and its largest over the run.
fn top_force<const D: usize>(records: &Records<D>, t: f64) -> (f64, f64)
where
    Dim<D>: Dimension<D>,
{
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
        let band = lower_band(&sim, dx);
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

/// The solid specimen with rollers on its faces across z, whose every layer
/// is then in plane strain.
fn between_rollers(nx: usize) -> Scenario<3> {
    let mut s = compression_band_solid(nx);
    for face in [Face::BACK, Face::FRONT] {
        s.boundary
            .push(FaceBoundary::whole(face, FaceCondition::Roller));
    }
    s
}

/// With rollers on its faces across z, the solid specimen at dx = 5 mm is
/// the plane one layer by layer to round-off through yield, softening and
/// the band: at the end the velocity, every stress and κ, and the top force
/// at every step. Nothing depends on z: vz and the shears across z stay
/// zero.
#[test]
fn between_rollers_the_solid_specimen_is_the_plane_strain_one_layer_by_layer() {
    let mut solid = Simulation::try_from(&between_rollers(21)).expect("a valid specimen");
    let mut plane = Simulation::try_from(&compression_band(21)).expect("a valid specimen");
    assert_eq!(solid.plan().dt, plane.plan().dt);
    let solid_records = solid.run(|_, _| {}).expect("the run completes");
    let plane_records = plane.run(|_, _| {}).expect("the run completes");
    let (s3, s2) = (solid.state(), plane.state());
    let in_plane = solid.lattice().sites.iter().map(|s| {
        plane.lattice().site_particle[s[0] + 21 * s[1]].expect("the same site in the plane")
    });
    // (component in 3D, in plane strain): sxx, syy, szz, sxy.
    let stresses = [(0, 0), (1, 1), (2, 3), (3, 2)];
    let (v_scale, s_scale) = (0.5, 1.0e7);
    let mut worst = [0.0f64; 5];
    for (k, i) in in_plane.enumerate() {
        for d in 0..2 {
            let dv = (s3.velocity()[d][k] - s2.velocity()[d][i]).abs();
            worst[0] = worst[0].max(dv / v_scale);
        }
        worst[1] = worst[1].max(s3.velocity()[2][k].abs() / v_scale);
        for (c3, c2) in stresses {
            let ds = (s3.stress()[c3][k] - s2.stress()[c2][i]).abs();
            worst[2] = worst[2].max(ds / s_scale);
        }
        for c3 in [4, 5] {
            worst[3] = worst[3].max(s3.stress()[c3][k].abs() / s_scale);
        }
        worst[4] = worst[4].max((s3.kappa()[k] - s2.kappa()[i]).abs() / 0.01);
    }
    let peak = s2.kappa().iter().fold(0.0f64, |m, &k| m.max(k));
    assert!(peak > 0.05, "the band has formed: peak kappa {peak}");
    // The top face carries the plane force per metre over its 0.02 m.
    let top = |keys: &[String]| keys.iter().position(|k| k == "boundary[1]").unwrap();
    let (t3, t2) = (top(&solid_records.edge_keys), top(&plane_records.edge_keys));
    let force = solid_records
        .edges
        .iter()
        .zip(&plane_records.edges)
        .map(|(a, b)| (a.force[t3][1] - 0.02 * b.force[t2][1]).abs() / (0.02 * 2.0e4))
        .fold(0.0f64, f64::max);
    println!(
        "worst relative differences: v {:.1e}, vz {:.1e}, stress {:.1e}, shear across z {:.1e}, \
         kappa {:.1e}, top force {force:.1e}",
        worst[0], worst[1], worst[2], worst[3], worst[4]
    );
    // Sums of a few terms per step in another order: round-off, grown by
    // the softening over 2700 steps (measured: 2e-12 to 5e-12 but 2e-13
    // for vz and the shears across z).
    for (w, what) in worst.iter().chain([&force]).zip([
        "v",
        "vz",
        "stress",
        "shear across z",
        "kappa",
        "top force",
    ]) {
        assert!(*w < 1e-10, "{what}: {w:e}");
    }
}

/// The bands of the thin solid specimen layer by layer (from the face z = 0
/// to the face z = 0.02 m), the top force at 1 ms and its peak, and the
/// energy imbalance.
type SolidRow = (Vec<Band>, f64, f64, f64);

/// Hill's zero-extension direction of J2 flow in plane stress under
/// compression along y, against the horizontal (degrees): ε̇xx = -ε̇yy / 2,
/// so a line at θ keeps its length where cos²θ / 2 = sin²θ.
fn plane_stress_angle() -> f64 {
    (0.5f64).sqrt().atan().to_degrees()
}

/// The thin solid specimen with free faces across z of `nx` particles across,
/// its upper band across the rows y in [115, 150] mm on each layer, printed.
fn thin_specimen(nx: usize) -> SolidRow {
    solid_specimen(compression_band_solid(nx), 2.5)
}

/// The run of a thin solid specimen, [`compression_band_solid`] or one cut
/// from it: its upper band across the rows y in [115, 150] mm on each layer,
/// printed, each at an angle `within` degrees of plane stress's.
fn solid_specimen(scenario: Scenario<3>, within: f64) -> SolidRow {
    let dx = scenario.spacing()[0];
    let mut sim = Simulation::try_from(&scenario).expect("a valid specimen");
    let records = sim.run(|_, _| {}).expect("the run completes");
    assert_eq!(records.first_failure, None, "the residual strength holds");
    let bands: Vec<Band> = kappa_layers(&sim)
        .iter()
        .map(|layer| band(layer, dx, [0.115, 0.15]))
        .collect();
    let (early, peak) = top_force(&records, 1.0e-3);
    let imbalance = records.energy.relative_imbalance;
    for (k, b) in bands.iter().enumerate() {
        println!(
            "dx = {:.3} mm, layer {k}: angle {:.2} deg, crossing y = 0.1 m at x = {:.2} mm, \
             width {:.2} mm ({:.2} dx), peak kappa {:.4}",
            dx * 1e3,
            b.angle,
            b.at_zone * 1e3,
            b.width * 1e3,
            b.width / dx,
            b.peak
        );
        assert!((b.angle - plane_stress_angle()).abs() < within, "{b:?}");
        assert!(b.at_zone.abs() < 0.01, "the band leaves the zone: {b:?}");
    }
    println!(
        "dx = {:.3} mm: top force {early:.1} N at 1 ms, peak {peak:.1} N; energy imbalance \
         {imbalance:.3e}",
        dx * 1e3
    );
    // The band is one sheet through the thickness: on every layer within a
    // third of its width of where it is at mid-thickness (measured: 0.45,
    // 1.1 and 2.2 mm at most at dx = 5, 2.5 and 1.25 mm, against widths of
    // 15, 10 and 9 mm).
    let middle = bands[bands.len() / 2];
    assert!(bands
        .iter()
        .all(|b| (b.at_zone - middle.at_zone).abs() < middle.width / 3.0));
    (bands, early, peak, imbalance)
}

/// From `coarse` to `fine` (half the spacing), on the faces and at
/// mid-thickness: the angle closer to plane stress's, the width a little
/// narrower but not half, the peak κ higher; the force before localisation
/// the same, its peak within `peak_within` (relative).
fn refines(coarse: &SolidRow, fine: &SolidRow, peak_within: f64) {
    let mid = |bands: &[Band]| bands[bands.len() / 2];
    for (c, f) in [(coarse.0[0], fine.0[0]), (mid(&coarse.0), mid(&fine.0))] {
        let off = |b: Band| (b.angle - plane_stress_angle()).abs();
        assert!(off(f) < off(c), "{c:?} {f:?}");
        let ratio = f.width / c.width;
        assert!((0.6..0.95).contains(&ratio), "{ratio}");
        assert!(f.peak > c.peak);
    }
    assert!((fine.1 / coarse.1 - 1.0).abs() < 1e-3);
    assert!((fine.2 / coarse.2 - 1.0).abs() < peak_within);
}

/// [`refines`], the peak force within 1e-3, and the energy imbalance
/// smaller by `ratio` at least.
fn refines_and_balances(coarse: &SolidRow, fine: &SolidRow, ratio: f64) {
    refines(coarse, fine, 1e-3);
    assert!(fine.3 < ratio * coarse.3, "{} {}", fine.3, coarse.3);
}

/// The thin solid specimen with free faces across z at dx = 5 and 2.5 mm: on
/// every layer from face to face the band leaves the weak zone toward the
/// top near the angle of plane stress, 35.26 degrees from the horizontal
/// (plane strain's is 45), and closer to it at the finer resolution
/// (measured: 37.1-37.2 then 35.9-36.2 degrees); its width does not follow
/// the particles (measured: a fifth to a quarter narrower at half the
/// spacing, where without viscosity it halves); the force before
/// localisation is the same at both, and the energy account's imbalance
/// shrinks.
#[test]
fn a_thin_solid_specimen_forms_the_plane_stress_band_through_its_thickness() {
    let coarse = thin_specimen(21);
    let fine = thin_specimen(41);
    refines_and_balances(&coarse, &fine, 0.6);
}

/// [`a_thin_solid_specimen_forms_the_plane_stress_band_through_its_thickness`]
/// carried to dx = 1.25 mm (221 000 particles, a quarter of an hour on two
/// threads): `cargo test --release -p taylor-sph --test integration
/// thin_solid_band_at_three -- --ignored --nocapture`.
#[test]
#[ignore = "dx = 1.25 mm: a quarter of an hour"]
fn the_thin_solid_band_at_three_resolutions_converges_on_plane_stress() {
    let rows: Vec<SolidRow> = [21, 41, 81].into_iter().map(thin_specimen).collect();
    refines_and_balances(&rows[0], &rows[1], 0.6);
    refines_and_balances(&rows[1], &rows[2], 0.6);
    let width = |r: &SolidRow| r.0[r.0.len() / 2].width;
    // The width changes less at the second halving.
    assert!((width(&rows[2]) - width(&rows[1])).abs() < (width(&rows[1]) - width(&rows[0])).abs());
}

/// The thin specimen notched through its thickness at the weak zone
/// ([`notched_band_solid`]) at dx = 5 and 2.5 mm (the notch's radius one and
/// two spacings): on every layer the band leaves the notch's root (x = 5
/// mm) toward the top near the angle of plane stress, as one sheet, and
/// refines as the specimen without the notch does (measured: 37.95-38.04
/// then 36.02-36.38 degrees, crossing y = 0.1 m at x = 7.6-7.8 then 3.1-4.3
/// mm). The peak force moves with the notch's staircase (0.4 %). Its energy
/// imbalance is not asserted (`docs/verification-3d.md`).
#[test]
fn a_notched_solid_specimen_forms_its_band_from_the_notch_through_the_thickness() {
    let coarse = solid_specimen(notched_band_solid(21), 3.0);
    let fine = solid_specimen(notched_band_solid(41), 1.5);
    for b in coarse.0.iter().chain(&fine.0) {
        assert!((b.at_zone - 0.005).abs() < 0.003, "from the root: {b:?}");
    }
    refines(&coarse, &fine, 0.01);
}
