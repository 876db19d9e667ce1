//! `tsph compare`: one scenario under every scheme, Taylor-SPH and the classical
//! collocated SPH baselines, with the same particles, kernel and end conditions.

use crate::args::{OutputArgs, ScenarioArgs};
use crate::figures::compare::figures;
use clap::Args;
use std::fmt::Write as _;
use std::sync::Arc;
use taylor_sph::dimension::{Dim, Dimension};
use taylor_sph::exact::Exact;
use taylor_sph::scheme::SchemeKind;
use taylor_sph::{with_dimension, Records, Sample, Scenario, Simulation};
use taylor_sph_io::output::OutputDir;
use taylor_sph_io::records::{cell, table_csv};
use taylor_sph_io::runner::{checks, run, stability, End};
use taylor_sph_io::scenario_file::ScenarioFile;

#[derive(Debug, Args)]
pub struct CompareArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    pub output: OutputArgs,
}

/// What one scheme gave.
pub struct Outcome<const D: usize = 1>
where
    Dim<D>: Dimension<D>,
{
    pub scheme: SchemeKind,
    /// `completed`, `refused: ...` or `diverged at step N`.
    pub status: String,
    pub steps: u64,
    pub wall_seconds: f64,
    /// (actual time, L2, energy) at each snapshot reached, where the exact solution applies.
    pub errors: Vec<(f64, Option<f64>, Option<f64>)>,
    /// The rise of |σ_c| from 10 % to 90 % of its peak at the first probe,
    /// times c (m); σ_c the compared component ([`compared_component`]).
    pub front_width: Option<f64>,
    /// max |σ_c| at the first probe over the exact max, minus 1.
    pub overshoot: Option<f64>,
    /// The records, for the figures.
    pub records: Records<D>,
    /// The exact solution, where one applies.
    pub exact: Option<Arc<dyn Exact<D>>>,
}

/// The samples of the first probe's particle.
pub(crate) fn first_probe<const D: usize>(
    records: &Records<D>,
    probes: &[[f64; D]],
) -> Vec<Sample<D>>
where
    Dim<D>: Dimension<D>,
{
    let Some(p0) = probes.first() else {
        return Vec::new();
    };
    let distance = |s: &Sample<D>| -> f64 { (0..D).map(|a| (s.position[a] - p0[a]).powi(2)).sum() };
    let nearest = records
        .probes
        .iter()
        .min_by(|a, b| distance(a).total_cmp(&distance(b)))
        .map(|s| s.position);
    records
        .probes
        .iter()
        .copied()
        .filter(|s| Some(s.position) == nearest)
        .collect()
}

/// The stress component that the comparison measures at the first probe:
/// σ on a bar; on a body, the component of the largest peak |σ_c| there in
/// `records` (Taylor-SPH's).
pub fn compared_component<const D: usize>(records: &Records<D>, probes: &[[f64; D]]) -> usize
where
    Dim<D>: Dimension<D>,
{
    let probe = first_probe(records, probes);
    let peak = |c: usize| {
        probe
            .iter()
            .map(|s| s.stress.as_ref()[c].abs())
            .fold(0.0, f64::max)
    };
    (0..Dim::<D>::STRESS.len())
        .max_by(|&a, &b| peak(a).total_cmp(&peak(b)).then(b.cmp(&a)))
        .unwrap_or(0)
}

/// c (t90 - t10) of the first rise of |σ_c| at a probe.
fn front_width<const D: usize>(samples: &[Sample<D>], c: f64, component: usize) -> Option<f64>
where
    Dim<D>: Dimension<D>,
{
    let stress = |s: &Sample<D>| s.stress.as_ref()[component].abs();
    let peak = samples.iter().map(stress).fold(0.0, f64::max);
    if peak == 0.0 {
        return None;
    }
    let t10 = samples.iter().find(|s| stress(s) >= 0.1 * peak)?.t;
    let t90 = samples.iter().find(|s| stress(s) >= 0.9 * peak)?.t;
    Some(c * (t90 - t10))
}

/// The exact σ_c at `x` and `t`.
pub(crate) fn exact_stress<const D: usize>(
    exact: &dyn Exact<D>,
    x: &[f64; D],
    t: f64,
    c: usize,
) -> f64
where
    Dim<D>: Dimension<D>,
{
    exact.fields(x, t).1.as_ref()[c]
}

/// Runs `base` under `scheme`, measuring the stress component `component`.
pub fn run_scheme<const D: usize>(
    base: &Scenario<D>,
    scheme: SchemeKind,
    allow_unstable: bool,
    component: usize,
) -> Outcome<D>
where
    Dim<D>: Dimension<D>,
{
    let s = base.with_scheme(scheme);
    let mut outcome = Outcome {
        scheme,
        status: "completed".into(),
        steps: 0,
        wall_seconds: 0.0,
        errors: Vec::new(),
        front_width: None,
        overshoot: None,
        records: Records::default(),
        exact: None,
    };
    let checks = checks(stability(allow_unstable), 1);
    let sim = match Simulation::build(&s, &checks) {
        Ok(sim) => sim,
        Err(e) => {
            outcome.status = format!("refused: {e}");
            return outcome;
        }
    };
    let run = run(sim, |_, _| std::ops::ControlFlow::Continue(()));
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
    outcome.records = records;
    outcome.exact = sim.exact();
    measure(&mut outcome, &s, component);
    outcome
}

/// Sets the front width and the overshoot of `outcome`, a run of `s`, for
/// the stress component `component` at the first probe.
pub fn measure<const D: usize>(outcome: &mut Outcome<D>, s: &Scenario<D>, component: usize)
where
    Dim<D>: Dimension<D>,
{
    let probe = first_probe(&outcome.records, &s.output.probes);
    outcome.front_width = front_width(&probe, s.p_wave_speed(), component);
    outcome.overshoot = None;
    if let (Some(exact), false) = (&outcome.exact, probe.is_empty()) {
        let stress = |p: &Sample<D>| p.stress.as_ref()[component].abs();
        let peak = probe.iter().map(stress).fold(0.0, f64::max);
        let exact_peak = probe
            .iter()
            .map(|p| exact_stress(exact.as_ref(), &p.position, p.t, component).abs())
            .fold(0.0, f64::max);
        if exact_peak > 0.0 {
            outcome.overshoot = Some(peak / exact_peak - 1.0);
        }
    }
}

/// The samples of `snapshot` on the line through the first probe's particle
/// along x (all of them on a bar, whose positions have no other coordinate),
/// in increasing x.
pub(crate) fn along_x<const D: usize>(
    samples: &[Sample<D>],
    through: Option<[f64; D]>,
) -> Vec<Sample<D>>
where
    Dim<D>: Dimension<D>,
{
    samples
        .iter()
        .copied()
        .filter(|s| through.is_none_or(|p| s.position[1..] == p[1..]))
        .collect()
}

/// The comparison as a Markdown table; `wall` adds the wall times (left out
/// where the table must be reproducible to the digit). On a body the front
/// width and the overshoot name the stress component they measure.
pub fn table<const D: usize>(outcomes: &[Outcome<D>], wall: bool, component: usize) -> String
where
    Dim<D>: Dimension<D>,
{
    let of = if D == 1 {
        String::new()
    } else {
        format!(" of {}", Dim::<D>::STRESS[component])
    };
    let wall_column = if wall { " wall (s) |" } else { "" };
    let mut t = format!(
        "| scheme | status | steps |{wall_column} front width{of} (m) | overshoot{of} | errors (t: L2, energy) |\n|---|---|---|{}---|---|---|\n",
        if wall { "---|" } else { "" }
    );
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
    with_dimension!(&file.scenario, s => compare_of(&args, &file, s))
}

/// [`compare`] of the scenario `s` of `file`.
fn compare_of<const D: usize>(
    args: &CompareArgs,
    file: &ScenarioFile,
    s: &Scenario<D>,
) -> anyhow::Result<()>
where
    Dim<D>: Dimension<D>,
{
    // The scenario must be valid for Taylor-SPH; a baseline may still refuse.
    let taylor = s.with_scheme(SchemeKind::Taylor);
    let checks = checks(stability(args.scenario.allow_unstable), 1);
    let sim = Simulation::build(&taylor, &checks).map_err(|e| file.place(&e))?;
    let exact = sim.exact();
    drop(sim);
    let out = OutputDir::prepare(&args.output.out, args.output.force)?;
    let mut outcomes: Vec<Outcome<D>> = SchemeKind::ALL
        .iter()
        .map(|&k| run_scheme(s, k, args.scenario.allow_unstable, 0))
        .collect();
    let component = compared_component(&outcomes[0].records, &s.output.probes);
    if component != 0 {
        for o in &mut outcomes {
            measure(o, s, component);
        }
    }
    out.write("compare.csv", &csv(&outcomes)?)?;
    let md = format!(
        "# {} under every scheme\n\n{}",
        file.path,
        table(&outcomes, true, component)
    );
    out.write("compare.md", md.as_bytes())?;
    out.write("scenario.toml", file.text.as_bytes())?;
    let (probe, snapshot) = figures(s, &outcomes, exact.as_deref(), component);
    probe.write(out.path(), "compare_probe")?;
    snapshot.write(out.path(), "compare_snapshot")?;
    say!("{}", table(&outcomes, true, component).trim_end());
    Ok(())
}

/// `compare.csv`: a row per scheme and snapshot where errors were measured,
/// one per scheme otherwise.
fn csv<const D: usize>(outcomes: &[Outcome<D>]) -> anyhow::Result<Vec<u8>>
where
    Dim<D>: Dimension<D>,
{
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
    for o in outcomes {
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
    table_csv(&header, &rows)
}
