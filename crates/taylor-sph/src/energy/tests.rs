use super::*;
use crate::problems::{damage_bar, smooth_pulse_bar};

/// A long bar (parallel chunks, and a last chunk that is not a whole
/// number of lanes) with points flowing, at rest, damaged and failed.
fn mixed_state(n: usize) -> State<1> {
    let mut s = State::<1>::zeros(n);
    let f = s.fields_mut();
    for i in 0..n {
        let x = i as f64;
        f.stress[0][i] = 1.5e7 * (0.37 * x).sin();
        f.velocity[0][i] = (0.11 * x).cos();
        if i % 3 == 0 {
            f.kappa[i] = 2e-4 * (0.05 * x).sin().abs();
        }
        if i % 5 == 0 {
            f.damage[i] = 0.03 * ((7 * i) % 10) as f64;
        }
        if i % 97 == 50 {
            (f.stress[0][i], f.damage[i], f.failed[i]) = (0.0, 1.0, true);
        }
    }
    s
}

/// The totals by their definitions, one point after the other, with the
/// model's rates called at every point that has not failed.
#[allow(clippy::needless_range_loop)]
fn plain(material: &Material, s: &State<1>, w: &[f64]) -> (Totals, usize) {
    let (rho, e) = (material.density(), material.young_modulus());
    let mut t = Totals::default();
    let mut at_rest = 0;
    for i in 0..w.len() {
        let (sigma, d) = (s.stress()[0][i], s.damage()[i]);
        let v = s.velocity()[0][i];
        t.kinetic += 0.5 * w[i] * rho * v * v;
        if s.failed()[i] {
            continue;
        }
        t.elastic += w[i] * sigma * sigma / (2.0 * e * (1.0 - d));
        let r = material.rates(&s.point(i));
        at_rest += usize::from(r == Default::default());
        let intact = 1.0 - d;
        t.dissipation +=
            w[i] * (sigma * r.plastic[0] + sigma * sigma * r.damage / (2.0 * e * intact * intact));
    }
    t.peak_damage = s
        .damage()
        .iter()
        .copied()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(&b.1).then(b.0.cmp(&a.0)))
        .filter(|p| p.1 > 0.0);
    (t, at_rest)
}

fn assert_close(what: &str, got: f64, want: f64) {
    // Every term is >= 0: reassociating n of them moves the sum by at most
    // about n eps relative (n = 40 003 here, so 4.4e-12).
    assert!(
        (got - want).abs() <= 5e-12 * want.abs(),
        "{what}: {got:e} against {want:e}"
    );
}

/// The weights as the meter reads them.
fn weigh(w: &[f64]) -> Weights<'_> {
    match Weights::trapezoid_of(w) {
        Some(dx) => Weights::Trapezoid { dx, n: w.len() },
        None => Weights::Each(w),
    }
}

/// The trapezoidal rule on n points of spacing dx, and weights that vary.
fn weight_sets(n: usize, dx: f64) -> [Vec<f64>; 2] {
    let mut trapezoid = vec![dx; n];
    (trapezoid[0], trapezoid[n - 1]) = (0.5 * dx, 0.5 * dx);
    let varying = (0..n).map(|i| dx * (1.0 + (i % 3) as f64)).collect();
    [trapezoid, varying]
}

#[test]
fn one_pass_gives_the_sums_of_the_definitions_and_the_first_peak() {
    let n = 40_003;
    let material = damage_bar().material;
    let mut state = mixed_state(n);
    // The ends flow: their halved weights count in the dissipation too.
    (state.stress[0][0], state.stress[0][n - 1]) = (-1.4e7, 1.3e7);
    for (w, trapezoid) in weight_sets(n, 1e-4).iter().zip([true, false]) {
        let w = &w[..];
        assert_eq!(matches!(weigh(w), Weights::Trapezoid { .. }), trapezoid);
        let (want, at_rest) = plain(&material, &state, w);
        assert!(at_rest > n / 4 && at_rest < n - n / 4, "{at_rest} at rest");
        assert!(want.dissipation > 0.0);
        let got = totals(&material, None, &state, weigh(w), 4096);
        assert_close("kinetic", got.kinetic, want.kinetic);
        assert_close("elastic", got.elastic, want.elastic);
        assert_close("dissipation", got.dissipation, want.dissipation);
        // The failed points (D = 1), the first at 50.
        assert_eq!(got.peak_damage, Some((50, 1.0)));
        assert_eq!(got.peak_damage, want.peak_damage);
    }
    let w = vec![1e-4; n];

    // Without failures the peak is the first point of the largest damage
    // (0.15 at i = 5, 15, 25, ..., in every chunk and lane).
    let mut intact = state.clone();
    for (d, f) in intact.damage.iter_mut().zip(&mut intact.failed) {
        if *f {
            (*d, *f) = (0.0, false);
        }
    }
    let got = totals(&material, None, &intact, weigh(&w), 4096);
    assert_eq!(got.peak_damage, plain(&material, &intact, &w).0.peak_damage);
    assert_eq!(got.peak_damage, Some((5, 0.15)));
}

#[test]
fn an_elastic_bar_holds_kinetic_and_stored_energy_and_dissipates_nothing() {
    let n = 40_003;
    let material = smooth_pulse_bar(101, 1.0, 1.0).material;
    let mut state = mixed_state(n);
    state.kappa.fill(0.0);
    state.damage.fill(0.0);
    state.failed.fill(false);
    state.velocity[0][n - 1] = 3.0;
    for w in weight_sets(n, 1e-4) {
        let (want, _) = plain(&material, &state, &w);
        let got = totals(&material, None, &state, weigh(&w), 4096);
        assert_close("kinetic", got.kinetic, want.kinetic);
        assert_close("elastic", got.elastic, want.elastic);
        assert_eq!((got.dissipation, got.peak_damage), (0.0, None));
    }
}
