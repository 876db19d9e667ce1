//! The report's model, claims, figures and text, and the helpers every
//! section uses to run its cases and print its numbers.

use crate::bar::{exact_state, BarSample};
use crate::figures::plot::{Figure, Panel, Series, Stroke};
use std::fmt::Write as _;
use taylor_sph::exact::Exact;
use taylor_sph::{Sample, Scenario, Simulation};

/// A run of a built-in scenario.
pub(super) type Run = taylor_sph_io::runner::Outcome<1>;

/// Runs a built-in scenario, refused above the stability limit unless `allow_unstable`.
pub(super) fn run(s: &Scenario<1>, allow_unstable: bool) -> anyhow::Result<Run> {
    let checks = taylor_sph::Checks {
        stability: taylor_sph_io::runner::stability(allow_unstable),
        memory: None,
    };
    let sim = Simulation::build(s, &checks)
        .map_err(|e| anyhow::anyhow!("built-in scenario {:?}: {e}", s.name))?;
    Ok(taylor_sph_io::runner::run(sim, |_, _| {
        std::ops::ControlFlow::Continue(())
    }))
}

/// The samples of the probe at x (the nearest particle).
pub(super) fn probe(r: &Run, x: f64) -> Vec<Sample<1>> {
    let nearest = r
        .records
        .probes
        .iter()
        .map(|s| s.x())
        .min_by(|a, b| (a - x).abs().total_cmp(&(b - x).abs()))
        .unwrap_or(x);
    r.records
        .probes
        .iter()
        .copied()
        .filter(|s| s.x() == nearest)
        .collect()
}

pub(super) fn line(label: &str, points: Vec<(f64, f64)>, stroke: Stroke, colour: usize) -> Series {
    Series {
        label: label.into(),
        points,
        stroke,
        colour: Some(colour),
    }
}

pub(super) fn panel(title: &str, x: &str, y: &str, series: Vec<Series>, log_y: bool) -> Panel {
    Panel {
        title: title.into(),
        x_label: x.into(),
        y_label: y.into(),
        series,
        log_y,
        y_limits: None,
    }
}

/// A probe history against the exact solution.
pub(super) fn history(
    samples: &[Sample<1>],
    exact: &dyn Exact<1>,
    field: fn(&Sample<1>) -> f64,
    exact_field: fn((f64, f64)) -> f64,
) -> Vec<Series> {
    let x = samples.first().map_or(0.0, |s| s.x());
    vec![
        line(
            "Taylor-SPH",
            samples.iter().map(|s| (s.t, field(s))).collect(),
            Stroke::Solid,
            0,
        ),
        line(
            "exact",
            samples
                .iter()
                .map(|s| (s.t, exact_field(exact_state(exact, x, s.t))))
                .collect(),
            Stroke::Dashed,
            1,
        ),
    ]
}

/// Relative errors of a run at each snapshot: (actual time, L2, energy).
pub(super) fn snapshot_errors(r: &Run) -> SnapshotErrors {
    r.records
        .snapshots
        .iter()
        .map(|s| {
            let e = s.errors.unwrap_or(taylor_sph::Errors {
                l2_velocity: None,
                energy: None,
            });
            (
                s.time,
                e.l2_velocity.unwrap_or(f64::NAN),
                e.energy.unwrap_or(f64::NAN),
            )
        })
        .collect()
}

/// Errors at the snapshot times: (time, L2, energy).
pub(super) type SnapshotErrors = Vec<(f64, f64, f64)>;

/// A row of Table 1: h0/dx, errors with h/dx = h0/dx, errors with h/dx = h0/(2 dx).
pub(super) type TableRow = (f64, SnapshotErrors, SnapshotErrors);

/// A number for the report: 4 significant digits.
pub(super) fn num(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if (1e-2..1e5).contains(&v.abs()) {
        let digits = (3 - v.abs().log10().floor() as i32).max(0) as usize;
        format!("{v:.digits$}")
    } else {
        format!("{v:.3e}")
    }
}

/// A relative error as a percentage.
pub(super) fn pct(v: f64) -> String {
    if v.is_nan() {
        "n/a".into()
    } else {
        format!("{} %", num(100.0 * v))
    }
}

/// One row of the claims table.
pub(super) struct Claim {
    claim: String,
    paper: String,
    ours: String,
    agree: &'static str,
    why: String,
}

/// A row of the claims table.
pub(super) fn claim(
    claim: &str,
    paper: &str,
    ours: String,
    agree: &'static str,
    why: &str,
) -> Claim {
    Claim {
        claim: claim.into(),
        paper: paper.into(),
        ours,
        agree,
        why: why.into(),
    }
}

/// A figure of the report: its file stem, caption and content.
pub(super) struct Fig {
    pub(super) stem: &'static str,
    pub(super) caption: String,
    pub(super) figure: Figure,
}

/// Everything the report shows.
pub(super) struct Report {
    pub(super) claims: Vec<Claim>,
    pub(super) figures: Vec<Fig>,
    /// Markdown sections, in order, with `{fig:STEM}` where a figure goes.
    pub(super) body: String,
}

/// The report as Markdown, with figure links under `image_prefix`.
pub(super) fn markdown(report: &Report, image_prefix: &str) -> String {
    let mut md = String::new();
    let mut body = report.body.clone();
    for f in &report.figures {
        let tag = format!("{{fig:{}}}", f.stem);
        let image = format!(
            "![{}]({image_prefix}{}.png)\n\n*{}*\n",
            f.caption, f.stem, f.caption
        );
        body = body.replace(&tag, &image);
    }
    let claims = {
        let mut t = String::from("| paper's claim | paper | ours | agree? | why not, or how we know |\n|---|---|---|---|---|\n");
        for c in &report.claims {
            let _ = writeln!(
                t,
                "| {} | {} | {} | {} | {} |",
                c.claim, c.paper, c.ours, c.agree, c.why
            );
        }
        t
    };
    md.push_str(&body.replace("{claims}", &claims));
    md
}

pub(super) const INTRO: &str = "# Reproduction of Idder & Mabssout (2015), section 4

Regenerated by `tsph paper` (`cargo run --release -p tsph -- paper`) from the
scenarios built into the library (`taylor_sph::problems`); every number below is
measured by this run. Conventions: errors are the relative L2 norm of the
velocity (eq. 35) and the relative energy norm of the stress (eq. 36) over the
real particles, at the stated times; a particle exactly on a jump of the exact
solution takes the mean of both sides. `h/dx` is the smoothing length over the
real-particle spacing; where the paper's \"h0/dx\" is ambiguous both readings are
shown (`NOTES.md`). Where the reading notes and the paper disagree, the notes
hold, and the rows below say why.

## The claims, side by side

{claims}
";

pub(super) const OUTRO: &str = "## How to reproduce

```sh
cargo run --release -p tsph -- paper --out results/paper
```

writes this report as `REPORT.md` with SVG and PNG figures and, in `data/`, the
data behind each figure (`panel,series,x,y`). The scenario files in `scenarios/`
are the same cases; `tsph run`, `tsph sweep` and `tsph fit` reproduce any single
number (docs/cli.md).
";
