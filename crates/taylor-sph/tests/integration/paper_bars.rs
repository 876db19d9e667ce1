//! The elastic bars of the paper against their exact solutions: figures measured
//! once and documented in docs/theory.md, asserted so that a regression shows.

use crate::support::errors;
use taylor_sph::problems::{dyka_bar, stability_bar};

/// The figures are deterministic; reordering floating-point sums (threads,
/// fused loops) changes them by round-off amplified by at most a few hundred
/// steps: 1e-9 relative.
fn assert_measured(measured: &[(f64, f64, f64)], expected: &[(f64, f64, f64)]) {
    assert_eq!(measured.len(), expected.len());
    for (&(t, l2, en), &(te, l2e, ene)) in measured.iter().zip(expected) {
        assert!((t - te).abs() < 1e-12, "time {t} vs {te}");
        assert!((l2 / l2e - 1.0).abs() < 1e-9, "t {t}: L2 {l2} vs {l2e}");
        assert!((en / ene - 1.0).abs() < 1e-9, "t {t}: energy {en} vs {ene}");
    }
}

#[test]
fn section_4_2_bar_as_shipped_has_the_documented_errors() {
    // h/dx = 1.5, C = 1: support 3 dx, second neighbours inside, so not exact.
    assert_measured(
        &errors(&stability_bar()),
        &[
            (2.0e-3, 0.22087442739369798, 0.22091334945157157),
            (4.0e-3, 0.28020937382734085, 0.2813264790946189),
            (6.0e-3, 0.6946719391987013, 0.2914011119583526),
            (7.5e-3, 0.44856831284046694, 0.3050726849744265),
        ],
    );
}

#[test]
fn dykas_bar_at_the_courant_number_of_fig_3_has_the_documented_errors() {
    let mut s = dyka_bar();
    s.time.courant = None;
    s.time.dt = Some(0.4e-6);
    // h/dx = 0.6, C = 0.606: a square pulse of 10 dx, dispersed (Fig. 3).
    assert_measured(
        &errors(&s),
        &[
            (1.0e-5, 0.3246775467758845, 0.3246776123596292),
            (3.0e-5, 0.32925631194483646, 0.37880044397619705),
            (6.0e-5, 0.3481277116427912, 0.35065459769289264),
            (1.0e-4, 0.432144343749549, 0.45623692352948314),
        ],
    );
}
