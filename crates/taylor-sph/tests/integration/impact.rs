//! An impact on part of a face: the shipped `patch_impact_solid.toml`, a
//! block pressed on a square patch of its top by a velocity history
//! (`docs/verification-3d.md`, An impact on a patch).

use taylor_sph::problems::patch_impact_solid;
use taylor_sph::{Records, Simulation};

/// The run of the impact on `nx` particles across, with the hourglass
/// control at `hourglass`: its records, and the largest alternating part of
/// vy along x on the free top, |v_i - (v_{i-1} + v_{i+1}) / 2|, at the end,
/// more than 2.5 dx beyond the patch along x or z (where the particle
/// beside the patch's edge is not in the difference).
fn impact(nx: usize, hourglass: f64) -> (Records<3>, f64) {
    let mut s = patch_impact_solid(nx);
    s.kernel.hourglass = hourglass;
    let mut sim = Simulation::try_from(&s).expect("the shipped impact");
    let records = sim.run(|_, _| {}).expect("the run completes");
    let (lattice, vy) = (sim.lattice(), &sim.state().velocity()[1]);
    let [n, top, _] = lattice.counts.map(|c| c - 1);
    let dx = 0.2 / n as f64;
    let at = |i: usize, k: usize| vy[lattice.particle_at([i, top, k]).expect("a full top")];
    let far = |i: usize| (i as f64 * dx - 0.1).abs() > 0.02 + 2.5 * dx;
    let mut alternating = 0.0f64;
    for k in 0..=n {
        for i in 1..n {
            if far(i) || far(k) {
                let part = at(i, k) - 0.5 * (at(i - 1, k) + at(i + 1, k));
                alternating = alternating.max(part.abs());
            }
        }
    }
    (records, alternating)
}

/// The particles on the patch's edges move with half its velocity and those
/// at its corners with a quarter, to the bit, at the pulse's peak.
#[test]
fn a_patch_moves_its_edges_with_half_its_velocity_and_its_corners_with_a_quarter() {
    let mut s = patch_impact_solid(41);
    s.time.end = 0.5e-3;
    s.output.snapshots.clear();
    let mut sim = Simulation::try_from(&s).expect("the shipped impact");
    sim.run(|_, _| {}).expect("the run completes");
    let (lattice, vy) = (sim.lattice(), &sim.state().velocity()[1]);
    let at = |i: usize, k: usize| vy[lattice.particle_at([i, 20, k]).expect("on the top")];
    let centre = at(20, 20);
    assert!(centre < -2.9, "the pulse near its peak: {centre} m/s");
    assert_eq!(at(16, 20), 0.5 * centre);
    assert_eq!(at(24, 20), 0.5 * centre);
    assert_eq!(at(20, 16), 0.5 * centre);
    assert_eq!(at(16, 16), 0.25 * centre);
    assert_eq!(at(24, 24), 0.25 * centre);
    assert_eq!(at(17, 23), centre);
}

/// The impact's energy account closes within 3 % at dx = 5 mm and 2.5 mm
/// with the hourglass control (measured: energy made, +1.2 % and +2.5 %, the
/// control taking 21 % and 14 % of the work), and the free top beyond the
/// patch alternates from particle to particle by less than 0.2 m/s (measured
/// 0.10 and 0.12 m/s; the peak load is 3 m/s). Without the control the
/// surface alternates by 4.3 m/s at 5 mm, and the account at 2.5 mm makes
/// 17.6 % of energy (`docs/verification-3d.md`, An impact on a patch).
#[test]
fn an_impact_on_a_patch_keeps_its_energy_account_at_two_resolutions() {
    for nx in [41, 81] {
        let (records, alternating) = impact(nx, 1.0);
        let e = records.energy;
        println!(
            "{nx} across: imbalance {:+.4}, the control took {:.3} of the work {:.4} J; \
             alternating part {alternating:.3} m/s",
            e.relative_imbalance,
            e.hourglass / e.boundary_work,
            e.boundary_work
        );
        assert!(e.relative_imbalance.abs() < 0.03, "{nx}");
        assert!(
            e.hourglass > 0.0 && e.hourglass < 0.3 * e.boundary_work,
            "{nx}"
        );
        assert!(alternating < 0.2, "{nx}: {alternating} m/s");
    }
    let (undamped, alternating) = impact(41, 0.0);
    println!(
        "41 across without the control: imbalance {:+.4}, alternating part {alternating:.3} m/s",
        undamped.energy.relative_imbalance
    );
    assert_eq!(undamped.energy.hourglass, 0.0);
    assert!(alternating > 1.0, "{alternating} m/s");
}
