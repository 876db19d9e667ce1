//! At C = 1 with stencils that reach only the nearest particles of the other set
//! (2h < 1.5 dx), the two-step scheme is an exact shift along the characteristics:
//! the real particles reproduce the exact solution to round-off, reflections
//! included (`NOTES.md`).

use crate::support::errors;
use taylor_sph::problems::{dyka_bar, smooth_pulse_bar, stability_bar};

/// Round-off: each step rounds O(1e-16) relatively; a few hundred steps and the
/// reflections accumulate to 1e-14 at most, far below this bound.
const ROUND_OFF: f64 = 1e-10;

#[test]
fn smooth_pulse_reflected_at_both_ends_is_exact_at_courant_one() {
    for h_over_dx in [0.3, 0.5, 0.7] {
        for particles in [51, 201] {
            let s = smooth_pulse_bar(particles, h_over_dx, 1.0);
            for (t, l2, energy) in errors(&s) {
                assert!(
                    l2 <= ROUND_OFF,
                    "h/dx {h_over_dx}, N {particles}, t {t}: L2 {l2:e}"
                );
                assert!(
                    energy <= ROUND_OFF,
                    "h/dx {h_over_dx}, t {t}: energy {energy:e}"
                );
            }
        }
    }
}

#[test]
fn dykas_bar_with_its_free_end_is_exact_at_courant_one() {
    let e = errors(&dyka_bar());
    assert_eq!(e.len(), 4);
    for (t, l2, energy) in e {
        assert!(
            l2 <= ROUND_OFF && energy <= ROUND_OFF,
            "t {t}: {l2:e} {energy:e}"
        );
    }
}

#[test]
fn square_pulse_of_section_4_2_is_exact_with_nearest_neighbour_stencils() {
    // The paper's Table 1 reads h0 over the real-to-virtual spacing dx/2: its
    // h0/dx' = 0.6 .. 1.5 is h/dx = 0.3 .. 0.75 here.
    for h_over_dx in [0.3, 0.45, 0.6, 0.7] {
        let mut s = stability_bar();
        s.kernel.h_over_dx = h_over_dx;
        for (t, l2, energy) in errors(&s) {
            assert!(
                l2 <= ROUND_OFF && energy <= ROUND_OFF,
                "h/dx {h_over_dx}, t {t}: {l2:e}"
            );
        }
    }
}
