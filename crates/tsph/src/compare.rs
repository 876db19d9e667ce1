//! `tsph compare`: one scenario under every scheme, Taylor-SPH and the classical
//! collocated SPH baselines, with the same particles, kernel and end conditions.

use crate::bar::{exact_state, BarSample};
use crate::cli::CompareArgs;
use crate::export::{cell, table_csv};
use crate::output::OutputDir;
use crate::plot::{Figure, Panel, Series, Stroke};
use crate::runner::End;
use crate::scenario_file::ScenarioFile;
use std::fmt::Write as _;
use taylor_sph::exact::Exact;
use taylor_sph::scheme::SchemeKind;
use taylor_sph::{Records, Sample, Scenario};

/// What one scheme gave.
pub struct Outcome {
    pub scheme: SchemeKind,
    /// `completed`, `refused: ...` or `diverged at step N`.
    pub status: String,
    pub steps: u64,
    pub wall_seconds: f64,
    /// (actual time, L2, energy) at each snapshot reached, where the exact solution applies.
    pub errors: Vec<(f64, Option<f64>, Option<f64>)>,
    /// The rise of |sigma| from 10 % to 90 % of its peak at the first probe, times c (m).
    pub front_width: Option<f64>,
    /// max |sigma| at the first probe over the exact max, minus 1.
    pub overshoot: Option<f64>,
    /// The records, for the figures.
    pub records: Records<1>,
}

/// The first probe's samples.
fn first_probe(records: &Records<1>, scenario: &Scenario) -> Vec<Sample<1>> {
    let Some(&x0) = scenario.output.probes.first() else {
        return Vec::new();
    };
    let x = records
        .probes
        .iter()
        .map(|s| s.x())
        .min_by(|a, b| (a - x0).abs().total_cmp(&(b - x0).abs()));
    records
        .probes
        .iter()
        .copied()
        .filter(|s| Some(s.x()) == x)
        .collect()
}

/// c (t90 - t10) of the first rise of |sigma| at a probe.
fn front_width(samples: &[Sample<1>], c: f64) -> Option<f64> {
    let peak = samples.iter().map(|s| s.sigma().abs()).fold(0.0, f64::max);
    if peak == 0.0 {
        return None;
    }
    let t10 = samples.iter().find(|s| s.sigma().abs() >= 0.1 * peak)?.t;
    let t90 = samples.iter().find(|s| s.sigma().abs() >= 0.9 * peak)?.t;
    Some(c * (t90 - t10))
}

/// Runs `base` under `scheme`.
pub fn run_scheme(base: &Scenario, scheme: SchemeKind, allow_unstable: bool) -> Outcome {
    let mut s = base.clone();
    s.scheme = scheme;
    let mut outcome = Outcome {
        scheme,
        status: "completed".into(),
        steps: 0,
        wall_seconds: 0.0,
        errors: Vec::new(),
        front_width: None,
        overshoot: None,
        records: Records::default(),
    };
    let checks = crate::runner::checks(crate::runner::stability(allow_unstable), 1);
    let run = match crate::runner::run_scenario(&s, &checks) {
        Ok(run) => run,
        Err(e) => {
            outcome.status = format!("refused: {e}");
            return outcome;
        }
    };
    let (sim, records) = (run.sim, run.records);
    if run.end != End::Completed {
        outcome.status = format!("diverged at step {}", sim.state().step + 1);
    }
    outcome.wall_seconds = run.wall_seconds;
    outcome.steps = sim.state().step;
    outcome.errors = records
        .snapshots
        .iter()
        .map(|s| {
            (
                s.time,
                s.errors.and_then(|e| e.l2_velocity),
                s.errors.and_then(|e| e.energy),
            )
        })
        .collect();
    let probe = first_probe(&records, &s);
    let c = s.material.wave_speed();
    outcome.front_width = front_width(&probe, c);
    if let (Some(exact), false) = (sim.exact(), probe.is_empty()) {
        let peak = probe.iter().map(|p| p.sigma().abs()).fold(0.0, f64::max);
        let exact_peak = probe
            .iter()
            .map(|p| exact_state(exact.as_ref(), p.x(), p.t).0.abs())
            .fold(0.0, f64::max);
        if exact_peak > 0.0 {
            outcome.overshoot = Some(peak / exact_peak - 1.0);
        }
    }
    outcome.records = records;
    outcome
}

/// Overlaid figures: stress at the first probe, and along the bar at the last snapshot.
pub fn figures(
    base: &Scenario,
    outcomes: &[Outcome],
    exact: Option<&dyn Exact<1>>,
) -> (Figure, Figure) {
    let mut probe_series = Vec::new();
    let mut snap_series = Vec::new();
    for (k, o) in outcomes.iter().enumerate() {
        let probe = first_probe(&o.records, base);
        probe_series.push(Series {
            label: o.scheme.name().into(),
            points: probe.iter().map(|p| (p.t, p.sigma())).collect(),
            stroke: Stroke::Solid,
            colour: Some(k),
        });
        if let Some(s) = o.records.snapshots.last() {
            snap_series.push(Series {
                label: format!("{}, t = {:.4e} s", o.scheme.name(), s.time),
                points: s.samples.iter().map(|p| (p.x(), p.sigma())).collect(),
                stroke: Stroke::Solid,
                colour: Some(k),
            });
        }
    }
    if let Some(e) = exact {
        if let Some(o) = outcomes.first() {
            let probe = first_probe(&o.records, base);
            probe_series.push(Series {
                label: "exact".into(),
                points: probe
                    .iter()
                    .map(|p| (p.t, exact_state(e, p.x(), p.t).0))
                    .collect(),
                stroke: Stroke::Dashed,
                colour: Some(outcomes.len()),
            });
            if let Some(s) = o.records.snapshots.last() {
                snap_series.push(Series {
                    label: "exact".into(),
                    points: s
                        .samples
                        .iter()
                        .map(|p| (p.x(), exact_state(e, p.x(), s.time).0))
                        .collect(),
                    stroke: Stroke::Dashed,
                    colour: Some(outcomes.len()),
                });
            }
        }
    }
    let name = base.name.clone().unwrap_or_else(|| "scenario".into());
    let x = base.output.probes.first().copied().unwrap_or(0.0);
    // A scheme that diverged would set the axis to its runaway values: the
    // axis keeps to the range of the exact solution and of the schemes that
    // completed.
    let diverged: Vec<bool> = outcomes.iter().map(|o| o.status != "completed").collect();
    let limits = |series: &[Series]| {
        // A series' colour is its scheme's index; the exact solution's is past them.
        let finite = series
            .iter()
            .filter(|s| {
                !s.colour
                    .and_then(|k| diverged.get(k))
                    .copied()
                    .unwrap_or(false)
            })
            .flat_map(|s| s.points.iter().map(|p| p.1));
        let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
            (a.min(y), b.max(y))
        });
        let pad = 0.1 * (hi - lo).max(hi.abs().max(lo.abs()) * 1e-6);
        (diverged.contains(&true) && lo.is_finite()).then_some((lo - pad, hi + pad))
    };
    let panel = |title: String, x_label: &str, series: Vec<Series>| Panel {
        title,
        x_label: x_label.into(),
        y_label: "stress (Pa)".into(),
        y_limits: limits(&series),
        series,
        log_y: false,
    };
    (
        Figure {
            panels: vec![panel(
                format!("{name}: stress at x = {x} m, every scheme"),
                "t (s)",
                probe_series,
            )],
        },
        Figure {
            panels: vec![panel(
                format!("{name}: stress along the bar at the last snapshot"),
                "x (m)",
                snap_series,
            )],
        },
    )
}

/// The comparison as a Markdown table; `wall` adds the wall times (left out
/// where the table must be reproducible to the digit).
pub fn table(outcomes: &[Outcome], wall: bool) -> String {
    let mut t = if wall {
        String::from("| scheme | status | steps | wall (s) | front width (m) | overshoot | errors (t: L2, energy) |\n|---|---|---|---|---|---|---|\n")
    } else {
        String::from("| scheme | status | steps | front width (m) | overshoot | errors (t: L2, energy) |\n|---|---|---|---|---|---|\n")
    };
    let opt = |v: Option<f64>, pct: bool| match v {
        Some(x) if pct && (100.0 * x).abs() < 1e-3 => format!("{:.3e} %", 100.0 * x),
        Some(x) if pct => format!("{:.3} %", 100.0 * x),
        Some(x) => format!("{x:.4e}"),
        None => "n/a".into(),
    };
    for o in outcomes {
        let errors: Vec<String> = o
            .errors
            .iter()
            .map(|(t, l2, en)| format!("{t:.3e} s: {}, {}", opt(*l2, true), opt(*en, true)))
            .collect();
        let wall = if wall {
            format!(" {:.4} |", o.wall_seconds)
        } else {
            String::new()
        };
        let _ = writeln!(
            t,
            "| {} | {} | {} |{wall} {} | {} | {} |",
            o.scheme.name(),
            o.status,
            o.steps,
            opt(o.front_width, false),
            opt(o.overshoot, true),
            if o.errors.iter().all(|e| e.1.is_none()) {
                "n/a (no exact solution)".into()
            } else {
                errors.join("; ")
            }
        );
    }
    t
}

pub fn compare(args: CompareArgs) -> anyhow::Result<()> {
    let file =
        ScenarioFile::read(&args.scenario.scenario)?.with_overrides(&args.scenario.overrides)?;
    // The scenario must be valid for Taylor-SPH; a baseline may still refuse.
    let stability = crate::runner::stability(args.scenario.allow_unstable);
    let taylor = crate::runner::build(&file, &crate::runner::checks(stability, 1))?;
    let exact = taylor.exact();
    drop(taylor);
    let out = OutputDir::prepare(&args.output.out, args.output.force)?;
    let outcomes: Vec<Outcome> = SchemeKind::ALL
        .iter()
        .map(|&k| run_scheme(&file.scenario, k, args.scenario.allow_unstable))
        .collect();
    let header = [
        "scheme",
        "status",
        "steps",
        "wall_seconds",
        "front_width",
        "overshoot",
        "snapshot_t",
        "l2_velocity_error",
        "energy_error",
    ]
    .map(String::from);
    let mut rows = Vec::new();
    for o in &outcomes {
        let errors: Vec<(Option<f64>, Option<f64>, Option<f64>)> = if o.errors.is_empty() {
            vec![(None, None, None)]
        } else {
            o.errors.iter().map(|&(t, a, b)| (Some(t), a, b)).collect()
        };
        for (t, l2, en) in errors {
            rows.push(vec![
                o.scheme.name().to_string(),
                o.status.clone(),
                o.steps.to_string(),
                format!("{:?}", o.wall_seconds),
                cell(o.front_width),
                cell(o.overshoot),
                cell(t),
                cell(l2),
                cell(en),
            ]);
        }
    }
    out.write("compare.csv", &table_csv(&header, &rows)?)?;
    let md = format!(
        "# {} under every scheme\n\n{}",
        file.path,
        table(&outcomes, true)
    );
    out.write("compare.md", md.as_bytes())?;
    out.write("scenario.toml", file.text.as_bytes())?;
    let (probe, snapshot) = figures(&file.scenario, &outcomes, exact.as_deref());
    probe.write(out.path(), "compare_probe")?;
    snapshot.write(out.path(), "compare_snapshot")?;
    say!("{}", table(&outcomes, true).trim_end());
    Ok(())
}
