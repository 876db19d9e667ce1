//! The figures of a bar's run: the probe histories of stress and velocity,
//! the snapshots along the bar, and stress against strain at each probe,
//! with the exact solution dashed where it applies.

use super::plot::{Figure, Series, Stroke};
use super::{group_by, panel, series};
use crate::bar::exact_state;
use anyhow::Context;
use serde::Deserialize;
use std::path::Path;
use taylor_sph::exact::Exact;
use taylor_sph::{AnyScenario, Simulation};

/// One row of probes.csv or snapshots.csv.
#[derive(Debug, Clone, Copy, Deserialize)]
struct Row {
    t: f64,
    x: f64,
    sigma: f64,
    v: f64,
    eps: f64,
    #[allow(dead_code)]
    kappa: f64,
    damage: f64,
}

fn read_rows(path: &Path) -> anyhow::Result<Vec<Row>> {
    let mut reader =
        csv::Reader::from_path(path).with_context(|| format!("cannot read {}", path.display()))?;
    reader
        .deserialize()
        .collect::<Result<Vec<Row>, _>>()
        .with_context(|| format!("{}: not a tsph results file", path.display()))
}

/// probes.svg/png, snapshots.svg/png and stress_strain.svg/png of the run of
/// the bar `scenario` in `dir`.
pub fn plot_bar(dir: &Path, name: &str, scenario: &AnyScenario) -> anyhow::Result<()> {
    let probes = read_rows(&dir.join("probes.csv"))?;
    let snapshots = read_rows(&dir.join("snapshots.csv"))?;
    let checks = taylor_sph::Checks {
        stability: taylor_sph::scenario::Stability::AllowUnstable,
        memory: None,
    };
    let exact = match scenario {
        AnyScenario::One(s) => Simulation::build(s, &checks)
            .ok()
            .and_then(|sim| sim.exact()),
        _ => None,
    };
    let inelastic = probes
        .iter()
        .chain(&snapshots)
        .any(|r| r.damage > 0.0 || r.eps != 0.0 && r.sigma == 0.0);
    let exact = exact.as_deref();
    plot_probes(dir, name, &probes, exact)?;
    plot_snapshots(dir, name, &snapshots, exact, inelastic)
}

/// The stress and the velocity of `rows` against `along`, labelled `label` in
/// colour k, each followed by the exact solution's, dashed, where there is
/// one.
fn stress_and_velocity(
    (label, k): (&str, usize),
    rows: &[Row],
    along: impl Fn(&Row) -> f64,
    exact: Option<&dyn Exact<1>>,
    (stress, velocity): (&mut Vec<Series>, &mut Vec<Series>),
) {
    let curve = |value: &dyn Fn(&Row) -> f64| rows.iter().map(|r| (along(r), value(r))).collect();
    stress.push(series(label.into(), curve(&|r| r.sigma), Stroke::Solid, k));
    velocity.push(series(label.into(), curve(&|r| r.v), Stroke::Solid, k));
    if let Some(e) = exact {
        let states: Vec<(f64, (f64, f64))> = rows
            .iter()
            .map(|r| (along(r), exact_state(e, r.x, r.t)))
            .collect();
        let exact_label = format!("{label}, exact");
        let dashed = |part: fn(&(f64, f64)) -> f64| {
            let points = states.iter().map(|(a, s)| (*a, part(s))).collect();
            series(exact_label.clone(), points, Stroke::Dashed, k)
        };
        stress.push(dashed(|s| s.0));
        velocity.push(dashed(|s| s.1));
    }
}

/// `probes` (stress and velocity against time, the exact solution dashed) and
/// `stress_strain` (stress against total strain) at each probe.
fn plot_probes(
    dir: &Path,
    name: &str,
    probes: &[Row],
    exact: Option<&dyn Exact<1>>,
) -> anyhow::Result<()> {
    let by_probe = group_by(probes.iter().copied(), |r| r.x);
    if by_probe.is_empty() {
        return Ok(());
    }
    let (mut stress, mut velocity) = (Vec::new(), Vec::new());
    for (k, (x, rows)) in by_probe.iter().enumerate() {
        let label = format!("x = {x:.4} m");
        stress_and_velocity(
            (&label, k),
            rows,
            |r| r.t,
            exact,
            (&mut stress, &mut velocity),
        );
    }
    Figure {
        panels: vec![
            panel(
                format!("{name}: stress at the probes"),
                "t (s)",
                "stress (Pa)",
                stress,
            ),
            panel(
                format!("{name}: velocity at the probes"),
                "t (s)",
                "velocity (m/s)",
                velocity,
            ),
        ],
    }
    .write(dir, "probes")?;
    let curves = by_probe
        .iter()
        .enumerate()
        .map(|(k, (x, rows))| {
            series(
                format!("x = {x:.4} m"),
                rows.iter().map(|r| (r.eps, r.sigma)).collect(),
                Stroke::Solid,
                k,
            )
        })
        .collect();
    Figure {
        panels: vec![panel(
            format!("{name}: stress-strain at the probes"),
            "total strain (-)",
            "stress (Pa)",
            curves,
        )],
    }
    .write(dir, "stress_strain")
}

/// `snapshots`: stress and velocity along the bar at each snapshot (the exact
/// solution dashed), and the damage where the run was inelastic.
fn plot_snapshots(
    dir: &Path,
    name: &str,
    snapshots: &[Row],
    exact: Option<&dyn Exact<1>>,
    inelastic: bool,
) -> anyhow::Result<()> {
    let by_time = group_by(snapshots.iter().copied(), |r| r.t);
    if by_time.is_empty() {
        return Ok(());
    }
    let (mut stress, mut velocity, mut damage) = (Vec::new(), Vec::new(), Vec::new());
    for (k, (t, rows)) in by_time.iter().enumerate() {
        let label = format!("t = {t:.4e} s");
        stress_and_velocity(
            (&label, k),
            rows,
            |r| r.x,
            exact,
            (&mut stress, &mut velocity),
        );
        damage.push(series(
            label.clone(),
            rows.iter().map(|r| (r.x, r.damage)).collect(),
            Stroke::Solid,
            k,
        ));
    }
    let mut panels = vec![
        panel(
            format!("{name}: stress along the bar"),
            "x (m)",
            "stress (Pa)",
            stress,
        ),
        panel(
            format!("{name}: velocity along the bar"),
            "x (m)",
            "velocity (m/s)",
            velocity,
        ),
    ];
    if inelastic {
        panels.push(panel(
            format!("{name}: damage along the bar"),
            "x (m)",
            "damage D (-)",
            damage,
        ));
    }
    Figure { panels }.write(dir, "snapshots")
}
