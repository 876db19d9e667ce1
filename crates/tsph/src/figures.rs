//! The figures of a run or sweep directory, drawn from its files.

use crate::bar::exact_state;
use crate::cli::{BadInput, PlotArgs};
use crate::plot::{Figure, Panel, Series, Stroke};
use anyhow::Context;
use serde::Deserialize;
use std::path::Path;
use taylor_sph::exact::Exact;
use taylor_sph::{Scenario, Simulation};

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

/// Items grouped by a key, in the order the keys first appear.
pub fn group_by<T, K: PartialEq>(
    items: impl IntoIterator<Item = T>,
    key: impl Fn(&T) -> K,
) -> Vec<(K, Vec<T>)> {
    let mut groups: Vec<(K, Vec<T>)> = Vec::new();
    for item in items {
        let k = key(&item);
        match groups.iter_mut().find(|g| g.0 == k) {
            Some(g) => g.1.push(item),
            None => groups.push((k, vec![item])),
        }
    }
    groups
}

/// Draws the figures of whatever `args.dir` holds: the run of a bar or of a
/// body, or a sweep.
pub fn plot_dir(args: &PlotArgs) -> anyhow::Result<()> {
    let dir = args.dir.as_path();
    let body = dir.join("probes.csv").is_file() && crate::plane_figures::is_body(dir);
    let maps_chosen = !args.fields.is_empty() || !args.snapshots.is_empty();
    if maps_chosen && !body {
        return Err(BadInput::new(format!(
            "{}: --field and --snapshot choose the colour maps of a body's run; this is not one",
            dir.display()
        ))
        .into());
    }
    if dir.join("sweep.csv").is_file() {
        plot_sweep(dir)
    } else if body {
        let maps = crate::plane_figures::Maps {
            fields: &args.fields,
            snapshots: &args.snapshots,
        };
        crate::plane_figures::plot_body(dir, &run_name(dir), &maps)
    } else if dir.join("probes.csv").is_file() {
        plot_run(dir)
    } else {
        Err(BadInput::new(format!(
            "{}: holds neither probes.csv (from tsph run) nor sweep.csv (from tsph sweep)",
            dir.display()
        ))
        .into())
    }
}

fn series(label: String, points: Vec<(f64, f64)>, stroke: Stroke, colour: usize) -> Series {
    Series {
        label,
        points,
        stroke,
        colour: Some(colour),
    }
}

/// The `name` of the scenario kept in a run directory, or "run".
pub fn run_name(dir: &Path) -> String {
    std::fs::read_to_string(dir.join("scenario.toml"))
        .ok()
        .and_then(|text| text.parse::<toml::Table>().ok())
        .and_then(|t| t.get("name")?.as_str().map(String::from))
        .unwrap_or_else(|| "run".into())
}

/// probes.svg/png, snapshots.svg/png and stress_strain.svg/png of a run directory.
pub fn plot_run(dir: &Path) -> anyhow::Result<()> {
    let probes = read_rows(&dir.join("probes.csv"))?;
    let snapshots = read_rows(&dir.join("snapshots.csv"))?;
    let scenario_path = dir.join("scenario.toml");
    let scenario: Option<Scenario> = std::fs::read_to_string(&scenario_path)
        .ok()
        .and_then(|text| toml::from_str(&text).ok());
    let exact = scenario
        .as_ref()
        .and_then(|s| {
            let checks = taylor_sph::Checks {
                stability: taylor_sph::scenario::Stability::AllowUnstable,
                memory: None,
            };
            Simulation::build(s, &checks).ok()
        })
        .and_then(|sim| sim.exact());
    let name = scenario
        .as_ref()
        .and_then(|s| s.name.clone())
        .unwrap_or_else(|| "run".into());
    let inelastic = probes
        .iter()
        .chain(&snapshots)
        .any(|r| r.damage > 0.0 || r.eps != 0.0 && r.sigma == 0.0);
    let exact = exact.as_deref();
    plot_probes(dir, &name, &probes, exact)?;
    plot_snapshots(dir, &name, &snapshots, exact, inelastic)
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

fn panel(title: String, x: &str, y: &str, series: Vec<Series>) -> Panel {
    Panel {
        title,
        x_label: x.into(),
        y_label: y.into(),
        series,
        log_y: false,
        y_limits: None,
    }
}

#[derive(Debug, Deserialize)]
struct SweepMeta {
    varied: Vec<String>,
    snapshots: Vec<f64>,
}

/// `sweep_<key>.svg`/`.png` of a sweep directory: the relative errors at each snapshot
/// against each varied key, one curve per value of the other keys.
pub fn plot_sweep(dir: &Path) -> anyhow::Result<()> {
    let meta_path = dir.join("sweep.json");
    let meta: SweepMeta = serde_json::from_str(
        &std::fs::read_to_string(&meta_path)
            .with_context(|| format!("cannot read {}", meta_path.display()))?,
    )
    .with_context(|| format!("{}: not a tsph sweep file", meta_path.display()))?;
    let mut reader = csv::Reader::from_path(dir.join("sweep.csv"))?;
    let header: Vec<String> = reader.headers()?.iter().map(String::from).collect();
    let records: Vec<csv::StringRecord> = reader.records().collect::<Result<_, _>>()?;
    let column = |name: &str| header.iter().position(|h| h == name);
    let number = |r: &csv::StringRecord, c: usize| r.get(c).and_then(|v| v.parse::<f64>().ok());
    for (k, key) in meta.varied.iter().enumerate() {
        let mut l2 = Vec::new();
        let mut energy = Vec::new();
        // Curves: one per value of the other varied keys and per snapshot time.
        let mut groups: Vec<(String, Vec<&csv::StringRecord>)> = Vec::new();
        for r in &records {
            let others: Vec<String> = meta
                .varied
                .iter()
                .enumerate()
                .filter(|(j, _)| *j != k)
                .map(|(j, name)| format!("{name} = {}", &r[j]))
                .collect();
            let label = others.join(", ");
            match groups.iter_mut().find(|g| g.0 == label) {
                Some(g) => g.1.push(r),
                None => groups.push((label, vec![r])),
            }
        }
        let mut colour = 0;
        for (label, rows) in &groups {
            for t in &meta.snapshots {
                let (Some(cl), Some(ce)) = (
                    column(&format!("l2_velocity_error@{t}")),
                    column(&format!("energy_error@{t}")),
                ) else {
                    continue;
                };
                let name = if label.is_empty() {
                    format!("t = {t:.4e} s")
                } else {
                    format!("{label}, t = {t:.4e} s")
                };
                let pick = |c: usize| -> Vec<(f64, f64)> {
                    rows.iter()
                        .filter_map(|r| Some((r.get(k)?.parse::<f64>().ok()?, number(r, c)?)))
                        .collect()
                };
                l2.push(series(name.clone(), pick(cl), Stroke::Points, colour));
                energy.push(series(name, pick(ce), Stroke::Points, colour));
                colour += 1;
            }
        }
        let stem = format!("sweep_{}", key.replace(['.', '[', ']'], "_"));
        let log = |mut p: Panel| {
            p.log_y = true;
            p
        };
        Figure {
            panels: vec![
                log(panel(
                    format!("relative L2 error of velocity (eq. 35) against {key}"),
                    key,
                    "relative L2 error",
                    l2,
                )),
                log(panel(
                    format!("relative energy-norm error of stress (eq. 36) against {key}"),
                    key,
                    "relative energy error",
                    energy,
                )),
            ],
        }
        .write(dir, &stem)?;
    }
    Ok(())
}
