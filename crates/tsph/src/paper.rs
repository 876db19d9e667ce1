//! `tsph paper`: every numerical result of section 4 of the paper, regenerated
//! from the scenarios built into the library, and put next to what the paper
//! claims in `REPORT.md`.

use crate::bar::{exact_state, BarSample};
use crate::cli::PaperArgs;
use crate::fit::{fit, Free, Target};
use crate::output::OutputDir;
use crate::plot::{Figure, Panel, Series, Stroke};
use crate::progress::Progress;
use crate::scenario_file::ScenarioFile;
use std::fmt::Write as _;
use std::time::Instant;
use taylor_sph::exact::Exact;
use taylor_sph::material::Material;
use taylor_sph::problems::{
    damage_bar, damage_bar_elastic, damage_bar_viscoplastic, dyka_bar, stability_bar,
};
use taylor_sph::{Sample, Scenario, Simulation};

/// The probe of Figs. 3-5 (real particle 5 of Dyka's bar).
const DYKA_PROBE: f64 = 1.6662e-2;
/// The times at which the section 4.2 errors are measured: before the reflection
/// at x = L (from 5 ms) and after it.
const TABLE_TIMES: [f64; 2] = [4.0e-3, 7.5e-3];
/// The times of Fig. 9.
const FIG9_TIMES: [f64; 6] = [5.5e-4, 6.0e-4, 7.0e-4, 8.0e-4, 1.016e-3, 1.5e-3];
/// Width of the figures in the documentation (pixels).
const DOCS_WIDTH: u32 = 640;

/// A run of a built-in scenario.
type Run = crate::runner::Outcome;

fn run(s: &Scenario, allow_unstable: bool) -> anyhow::Result<Run> {
    let checks = taylor_sph::Checks {
        stability: crate::runner::stability(allow_unstable),
        memory: None,
    };
    crate::runner::run_scenario(s, &checks)
        .map_err(|e| anyhow::anyhow!("built-in scenario {:?}: {e}", s.name))
}

/// The samples of the probe at x (the nearest particle).
fn probe(r: &Run, x: f64) -> Vec<Sample<1>> {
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

fn line(label: &str, points: Vec<(f64, f64)>, stroke: Stroke, colour: usize) -> Series {
    Series {
        label: label.into(),
        points,
        stroke,
        colour: Some(colour),
    }
}

fn panel(title: &str, x: &str, y: &str, series: Vec<Series>, log_y: bool) -> Panel {
    Panel {
        title: title.into(),
        x_label: x.into(),
        y_label: y.into(),
        series,
        log_y,
    }
}

/// A probe history against the exact solution.
fn history(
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
fn snapshot_errors(r: &Run) -> SnapshotErrors {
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
type SnapshotErrors = Vec<(f64, f64, f64)>;
/// A row of Table 1: h0/dx, errors with h/dx = h0/dx, errors with h/dx = h0/(2 dx).
type TableRow = (f64, SnapshotErrors, SnapshotErrors);

/// A number for the report: 4 significant digits.
fn num(v: f64) -> String {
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
fn pct(v: f64) -> String {
    if v.is_nan() {
        "n/a".into()
    } else {
        format!("{} %", num(100.0 * v))
    }
}

/// One row of the claims table.
struct Claim {
    claim: String,
    paper: String,
    ours: String,
    agree: &'static str,
    why: String,
}

fn claim(claim: &str, paper: &str, ours: String, agree: &'static str, why: &str) -> Claim {
    Claim {
        claim: claim.into(),
        paper: paper.into(),
        ours,
        agree,
        why: why.into(),
    }
}

/// A figure of the report: its file stem, caption and content.
struct Fig {
    stem: &'static str,
    caption: String,
    figure: Figure,
}

/// Everything the report shows.
struct Report {
    claims: Vec<Claim>,
    figures: Vec<Fig>,
    /// Markdown sections, in order, with `{fig:STEM}` where a figure goes.
    body: String,
}

pub fn paper(args: PaperArgs) -> anyhow::Result<()> {
    let start = Instant::now();
    let out = OutputDir::prepare(&args.out, args.force)?;
    let mut progress = Progress::new(5, "parts", args.quiet);
    let report = reproduce(&mut progress)?;
    progress.finish();
    let data = out.path().join("data");
    std::fs::create_dir_all(&data)?;
    let data = OutputDir::existing(&data);
    for f in &report.figures {
        f.figure.write(out.path(), f.stem)?;
        data.write(&format!("{}.csv", f.stem), &f.figure.data_csv()?)?;
    }
    out.write("REPORT.md", markdown(&report, "").as_bytes())?;
    if let Some(docs) = &args.docs {
        let img = docs.join("img").join("paper");
        std::fs::create_dir_all(&img)?;
        let img_dir = OutputDir::existing(&img);
        for f in &report.figures {
            img_dir.write(&format!("{}.png", f.stem), &f.figure.png(DOCS_WIDTH)?)?;
        }
        OutputDir::existing(docs).write(
            "paper-reproduction.md",
            markdown(&report, "img/paper/").as_bytes(),
        )?;
    }
    say!(
        "reproduced section 4 of the paper in {:.2} s: {}",
        start.elapsed().as_secs_f64(),
        args.out.join("REPORT.md").display()
    );
    Ok(())
}

/// The report as Markdown, with figure links under `image_prefix`.
fn markdown(report: &Report, image_prefix: &str) -> String {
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

fn reproduce(progress: &mut Progress) -> anyhow::Result<Report> {
    let mut claims = Vec::new();
    let mut figures = Vec::new();
    let mut body = String::new();
    body.push_str(INTRO);
    section_4_1(&mut claims, &mut figures, &mut body)?;
    progress.set(1);
    section_4_2(&mut claims, &mut figures, &mut body)?;
    progress.set(3);
    section_4_3(&mut claims, &mut figures, &mut body)?;
    progress.set(4);
    section_schemes(&mut claims, &mut figures, &mut body)?;
    progress.set(5);
    body.push_str(OUTRO);
    Ok(Report {
        claims,
        figures,
        body,
    })
}

const INTRO: &str = "# Reproduction of Idder & Mabssout (2015), section 4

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

const OUTRO: &str = "## How to reproduce

```sh
cargo run --release -p tsph -- paper --out results/paper
```

writes this report as `REPORT.md` with SVG and PNG figures and, in `data/`, the
data behind each figure (`panel,series,x,y`). The scenario files in `scenarios/`
are the same cases; `tsph run`, `tsph sweep` and `tsph fit` reproduce any single
number (docs/cli.md).
";

fn section_4_1(
    claims: &mut Vec<Claim>,
    figures: &mut Vec<Fig>,
    body: &mut String,
) -> anyhow::Result<()> {
    let base = {
        let mut s = dyka_bar();
        s.output.probes = vec![DYKA_PROBE, s.bar.length];
        s
    };
    let fig3 = {
        let mut s = base.clone();
        s.time.courant = None;
        s.time.dt = Some(0.4e-6);
        run(&s, false)?
    };
    let fig45 = run(&base, false)?;
    let exact = fig45.sim.exact().expect("elastic");
    let exact = exact.as_ref();
    let c = base.material.wave_speed();
    let z = base.material.impedance();
    let sigma0 = 5.0 * z;
    let at_probe_3 = probe(&fig3, DYKA_PROBE);
    let at_probe_45 = probe(&fig45, DYKA_PROBE);
    let at_end = probe(&fig45, base.bar.length);
    let peak_end = at_end.iter().map(|s| s.sigma()).fold(f64::MIN, f64::max);
    let v_reflected = at_probe_45.iter().map(|s| s.v()).fold(f64::MIN, f64::max);
    let deviation = |samples: &[Sample<1>]| {
        samples
            .iter()
            .map(|s| (s.sigma() - exact_state(exact, s.x(), s.t).0).abs())
            .fold(0.0, f64::max)
            / sigma0
    };
    let (over3, over45) = (
        at_probe_3
            .iter()
            .map(|s| s.sigma())
            .fold(f64::MIN, f64::max)
            / sigma0,
        at_probe_45
            .iter()
            .map(|s| s.sigma())
            .fold(f64::MIN, f64::max)
            / sigma0,
    );
    let e3 = snapshot_errors(&fig3);
    let e45 = snapshot_errors(&fig45);
    figures.push(Fig {
        stem: "fig03_dyka_c0606_stress",
        caption: format!(
            "Fig. 3: Dyka's bar, stress at x = {DYKA_PROBE} m, C = 0.606 (dt = 0.4 us), h/dx = 0.6"
        ),
        figure: Figure {
            panels: vec![panel(
                "Fig. 3: stress at x = 1.6662e-2 m, C = 0.606",
                "t (s)",
                "stress (Pa)",
                history(&at_probe_3, exact, |s| s.sigma(), |e| e.0),
                false,
            )],
        },
    });
    figures.push(Fig {
        stem: "fig04_05_dyka_c1",
        caption:
            "Figs. 4 and 5: Dyka's bar, stress and velocity at x = 1.6662e-2 m, C = 1, h/dx = 0.6"
                .into(),
        figure: Figure {
            panels: vec![
                panel(
                    "Fig. 4: stress at x = 1.6662e-2 m, C = 1",
                    "t (s)",
                    "stress (Pa)",
                    history(&at_probe_45, exact, |s| s.sigma(), |e| e.0),
                    false,
                ),
                panel(
                    "Fig. 5: velocity at x = 1.6662e-2 m, C = 1",
                    "t (s)",
                    "velocity (m/s)",
                    history(&at_probe_45, exact, |s| s.v(), |e| e.1),
                    false,
                ),
            ],
        },
    });
    let mut table = String::from("| C | t (s) | L2 error | energy error |\n|---|---|---|---|\n");
    for (label, errors) in [("0.606", &e3), ("1", &e45)] {
        for (t, l2, en) in errors.iter() {
            let _ = writeln!(
                table,
                "| {label} | {} | {} | {} |",
                num(*t),
                pct(*l2),
                pct(*en)
            );
        }
    }
    let _ = write!(
        body,
        "## 4.1 Dyka's bar

A 0.1333 m steel bar, 41 real particles, free at x = 0 and fixed at x = L,
carrying the right-running tension pulse v = -5 m/s, σ = 5 sqrt(ρE) on
x <= 0.033325 m (`NOTES.md` point 5: the paper's \"initially under tension\"
with the stated amplitude; with σ = 0 initially the amplitude would be half).
The paper does not give h; h/dx = 0.6 (nearest-neighbour stencils) here.

{{fig:fig03_dyka_c0606_stress}}
{{fig:fig04_05_dyka_c1}}
Errors against the exact solution:

{table}
At C = 1 the scheme is an exact shift along the characteristics: the
reflections at both ends included, the error is round-off. At C = 0.606 the
square pulse disperses: the stress at the probe overshoots to {} σ0 and departs
from the exact solution by up to {} σ0, bounded over the run.

",
        num(over3),
        num(deviation(&at_probe_3)),
    );
    claims.push(claim(
        "4.1: wave speed",
        "5053 m/s",
        format!("{} m/s", num(c)),
        "yes",
        "c = sqrt(E/ρ)",
    ));
    claims.push(claim(
        "4.1: amplitude abs(v0) sqrt(ρE), kept without distortion",
        "1.979e8 Pa",
        format!(
            "{} Pa at the probe; C = 1: deviation {} σ0",
            num(at_probe_45[0].sigma()),
            num(deviation(&at_probe_45))
        ),
        "yes",
        "with σ = 5 sqrt(ρE) initially (NOTES.md 5)",
    ));
    claims.push(claim(
        "4.1: stress doubles at the fixed end",
        "2 σ0",
        format!("{} σ0", num(peak_end / sigma0)),
        "yes",
        "exact at C = 1",
    ));
    claims.push(claim(
        "4.1: velocity after reflection",
        "5 m/s",
        format!("{} m/s", num(v_reflected)),
        "yes",
        "",
    ));
    claims.push(claim(
        "Fig. 3, C = 0.606: diffusion and oscillations that remain bounded",
        "bounded",
        format!(
            "peak {} σ0, L2 error {} at 100 us",
            num(over3),
            pct(e3.last().map_or(f64::NAN, |e| e.1))
        ),
        "yes",
        "second order and dispersive at a jump (Godunov)",
    ));
    claims.push(claim(
        "Figs. 4-5, C = 1: free of oscillations and diffusion, complete agreement",
        "no oscillation",
        format!(
            "peak {} σ0, error {}",
            num(over45),
            pct(e45.iter().map(|e| e.1).fold(0.0, f64::max))
        ),
        "yes",
        "exact shift with h/dx < 0.75",
    ));
    Ok(())
}

/// A section 4.2 run with the errors at `TABLE_TIMES`.
fn stability_run(h_over_dx: f64, courant: f64, probes: bool) -> anyhow::Result<Run> {
    let mut s = stability_bar();
    s.kernel.h_over_dx = h_over_dx;
    s.time.courant = Some(courant);
    s.output.snapshots = TABLE_TIMES.to_vec();
    if !probes {
        s.output.probes.clear();
    }
    run(&s, false)
}

fn section_4_2(
    claims: &mut Vec<Claim>,
    figures: &mut Vec<Fig>,
    body: &mut String,
) -> anyhow::Result<()> {
    let s = stability_bar();
    let nearest = stability_run(0.6, 1.0, true)?;
    let mid = probe(&nearest, 0.5);
    let end = probe(&nearest, 1.0);
    let amplitude = mid.iter().map(|p| p.sigma().abs()).fold(0.0, f64::max);
    let doubled = end.iter().map(|p| p.sigma().abs()).fold(0.0, f64::max);
    // At 7.5 ms the reflected half of the pulse occupies [0.5, 1] m.
    let v_back = nearest.records.snapshots.last().map_or(f64::NAN, |s| {
        s.samples.iter().map(|p| p.v()).fold(f64::MAX, f64::min)
    });

    // Table 1: h0/dx = 0.6 .. 2.5, read as h/dx and as h/dx' = 2 h/dx.
    let h0: Vec<f64> = (6..=25).map(|k| k as f64 / 10.0).collect();
    let mut rows = Vec::new();
    for &h in &h0 {
        let literal = snapshot_errors(&stability_run(h, 1.0, false)?);
        let half = snapshot_errors(&stability_run(h / 2.0, 1.0, false)?);
        rows.push((h, literal, half));
    }
    let mut t1 = String::from(
        "| h0/dx | real particles in 4h | as h/dx: L2 4 ms | L2 7.5 ms | energy 7.5 ms | as h/dx' (h/dx = h0/2): L2 4 ms | L2 7.5 ms | energy 7.5 ms |\n|---|---|---|---|---|---|---|---|\n",
    );
    for (h, a, b) in &rows {
        // Real particles with |x_I - x_J| <= 2h around a real particle, as the
        // paper counts them, for h = h0/dx dx.
        let inside = 2 * ((2.0 * h + 1e-9).floor() as usize) + 1;
        let _ = writeln!(
            t1,
            "| {} | {inside} | {} | {} | {} | {} | {} | {} |",
            num(*h),
            pct(a[0].1),
            pct(a[1].1),
            pct(a[1].2),
            pct(b[0].1),
            pct(b[1].1),
            pct(b[1].2)
        );
    }
    let range = |lo: f64, hi: f64, pick: fn(&TableRow) -> f64| {
        let v: Vec<f64> = rows
            .iter()
            .filter(|r| r.0 >= lo - 1e-9 && r.0 <= hi + 1e-9)
            .map(pick)
            .collect();
        (
            v.iter().copied().fold(f64::MAX, f64::min),
            v.iter().copied().fold(0.0, f64::max),
        )
    };
    let low_half = range(0.6, 1.5, |r| r.2[0].1.max(r.2[1].1));
    let high_half = range(1.6, 2.5, |r| r.2[0].1.max(r.2[1].1));
    let high_half_lo = range(1.6, 2.5, |r| r.2[0].1.min(r.2[1].1));
    let low_lit = range(1.0, 1.5, |r| r.1[0].1.min(r.1[1].1));
    let low_lit_hi = range(1.0, 1.5, |r| r.1[0].1.max(r.1[1].1));
    let high_energy_sq = range(1.6, 2.5, |r| r.2[1].2 * r.2[1].2);
    let series = |which: usize, k: usize, label: &str, colour: usize| {
        let pts = rows
            .iter()
            .map(|r| (r.0, if which == 0 { r.1[k].1 } else { r.2[k].1 }))
            .collect();
        line(label, pts, Stroke::Points, colour)
    };
    figures.push(Fig {
        stem: "fig06_table1_h",
        caption: "Fig. 6 / Table 1: L2 error against h0/dx at C = 1, both readings of h0/dx, at 4 ms and 7.5 ms".into(),
        figure: Figure {
            panels: vec![panel(
                "Fig. 6: relative L2 error of velocity against h0/dx (C = 1)",
                "h0/dx (paper)",
                "relative L2 error",
                vec![
                    series(0, 0, "h/dx = h0/dx, 4 ms", 0),
                    series(0, 1, "h/dx = h0/dx, 7.5 ms", 1),
                    series(1, 0, "h/dx = h0/(2 dx), 4 ms", 2),
                    series(1, 1, "h/dx = h0/(2 dx), 7.5 ms", 3),
                ],
                true,
            )],
        },
    });

    // Table 2: C = 0.1, 0.6, 0.8, 1 at h0/dx = 1.5.
    let courants = [1.0, 0.8, 0.6, 0.1];
    let paper_t2 = [
        ("1e-3", "1e-8"),
        ("18.6", "3.5"),
        ("23", "5.3"),
        ("26.5", "7"),
    ];
    let mut t2 = String::from(
        "| C | dt (s) | paper L2 % | paper energy % | h/dx = 1.5: L2 4 ms | L2 7.5 ms | energy 7.5 ms | (energy)² | h/dx = 0.75: L2 4 ms | L2 7.5 ms | energy 7.5 ms | (energy)² |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    let mut t2rows = Vec::new();
    for (k, &c) in courants.iter().enumerate() {
        let a = snapshot_errors(&stability_run(1.5, c, false)?);
        let b = snapshot_errors(&stability_run(0.75, c, false)?);
        let dt = c * 0.02 / 200.0;
        let _ = writeln!(
            t2,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            num(c),
            num(dt),
            paper_t2[k].0,
            paper_t2[k].1,
            pct(a[0].1),
            pct(a[1].1),
            pct(a[1].2),
            pct(a[1].2 * a[1].2),
            pct(b[0].1),
            pct(b[1].1),
            pct(b[1].2),
            pct(b[1].2 * b[1].2)
        );
        t2rows.push((c, a, b));
    }
    let t2series = |which: usize, k: usize, label: &str, colour: usize| {
        let pts = t2rows
            .iter()
            .map(|r| (r.0, if which == 0 { r.1[k].1 } else { r.2[k].1 }))
            .collect();
        line(label, pts, Stroke::Points, colour)
    };
    figures.push(Fig {
        stem: "fig07_table2_courant",
        caption:
            "Fig. 7 / Table 2: L2 error against the Courant number, h0/dx = 1.5 in both readings"
                .into(),
        figure: Figure {
            panels: vec![panel(
                "Fig. 7: relative L2 error of velocity against C",
                "Courant number C",
                "relative L2 error",
                vec![
                    t2series(0, 0, "h/dx = 1.5, 4 ms", 0),
                    t2series(0, 1, "h/dx = 1.5, 7.5 ms", 1),
                    t2series(1, 0, "h/dx = 0.75, 4 ms", 2),
                    t2series(1, 1, "h/dx = 0.75, 7.5 ms", 3),
                ],
                true,
            )],
        },
    });

    // Stability beyond C = 1.
    let unstable = |h: f64, c: f64| -> anyhow::Result<String> {
        let mut s = stability_bar();
        s.kernel.h_over_dx = h;
        s.time.courant = Some(c);
        s.time.end = 0.2;
        s.output = Default::default();
        let r = run(&s, true)?;
        Ok(match r.end {
            crate::runner::End::Completed => format!("stable for {} steps", r.sim.state().step),
            _ => format!("diverges at step {}", r.sim.state().step + 1),
        })
    };
    let (u06, u15, u15b) = (
        unstable(0.6, 1.05)?,
        unstable(1.5, 1.5)?,
        unstable(1.5, 2.0)?,
    );
    let t1_08 = &rows[2];
    let _ = write!(
        body,
        "## 4.2 Numerical stability

The 1 m bar (c = 200 m/s), 51 real particles, a 1 m/s velocity pulse of 2.5 ms
at x = 0, fixed at x = L. The paper does not say at which time Tables 1-2 are
measured: here 4 ms (before the reflection at x = L, which starts at 5 ms) and
7.5 ms (after it). The paper's h0/dx is read two ways (`NOTES.md`): as h over
the real spacing dx (literally), and as h over the real-to-virtual spacing
dx' = dx/2 (the paper notes that C doubles if measured with dx'), i.e.
h/dx = h0/(2 dx). The table's \"r = 2h0\" and \"real particles inside the
compact domain\" columns (3 to 7 for 0.6 to 1.5, counted in a support of radius
2h around a real particle) fit the literal reading; its errors fit the other.

### Table 1 and Fig. 6: the smoothing length (C = 1)

{t1}
{{fig:fig06_table1_h}}
Read as h over dx/2, h0/dx <= 1.5 gives 2h <= 1.5 dx: every stencil holds only
the nearest particles of the other set, and at C = 1 the square pulse comes out
exact, to {} at most (the paper: 1e-3 %); from 1.6 on the second neighbours
enter and the error jumps to {} - {} (paper: 13 - 27 %). Read literally, only
h0/dx <= 0.75 is exact; h0/dx = 0.8 gives {} at 4 ms, and 1.0 - 1.5 give
{} - {}.
The paper's energy-norm column (1e-8 %, 5 - 8 %) is close to the square of the
relative energy norm: (energy at 7.5 ms squared) ranges over {} - {} for h0/dx = 1.6 - 2.5.

### Table 2 and Fig. 7: the Courant number (h0/dx = 1.5)

{t2}
{{fig:fig07_table2_courant}}
### Beyond C = 1

The paper finds that C > 1 diverges. With nearest-neighbour stencils
(h/dx = 0.6) C = 1.05 {u06} of 2000; with the wider stencils of h/dx = 1.5,
C = 1.5 is {u15} and C = 2 {u15b}: the limit C <= 1 is sharp for
nearest-neighbour stencils only (docs/theory.md, section 10).

",
        pct(low_half.1),
        pct(high_half_lo.0),
        pct(high_half.1),
        pct(t1_08.1[0].1),
        pct(low_lit.0),
        pct(low_lit_hi.1),
        pct(high_energy_sq.0),
        pct(high_energy_sq.1),
    );
    claims.push(claim(
        "4.2: wave speed",
        "200 m/s",
        format!("{} m/s", num(s.material.wave_speed())),
        "yes",
        "",
    ));
    claims.push(claim(
        "4.2: incoming amplitude",
        "4e5 Pa, 1 m/s",
        format!("{} Pa (compression)", num(amplitude)),
        "yes",
        "σ = -Z v0, h/dx = 0.6",
    ));
    claims.push(claim(
        "4.2: doubled at the fixed end",
        "8e5 Pa",
        format!("{} Pa", num(doubled)),
        "yes",
        "",
    ));
    claims.push(claim(
        "4.2: velocity after reflection",
        "-1 m/s",
        format!("{} m/s", num(v_back)),
        "yes",
        "",
    ));
    claims.push(claim("Table 1: h0/dx = 0.6 - 1.5, C = 1", "L2 1e-3 %, energy 1e-8 %", format!("h/dx = h0/(2dx): L2 <= {}; literal, h0/dx = 1 - 1.5: {} - {}", pct(low_half.1), pct(low_lit.0), pct(low_lit_hi.1)), "yes, read as h/dx'", "the paper's h0/dx is h over dx' = dx/2; ours is exact (round-off), the paper's 1e-3 % not explained"));
    claims.push(claim("Table 1: h0/dx = 1.6 - 2.5", "L2 13 - 27 %, energy 5 - 8 %", format!("L2 {} - {}; (energy)² {} - {}", pct(high_half_lo.0), pct(high_half.1), pct(high_energy_sq.0), pct(high_energy_sq.1)), "partly", "the L2 range matches at some times; the energy column matches the square of eq. 36, not eq. 36"));
    let c_row = |k: usize| &t2rows[k];
    claims.push(claim(
        "Table 2: C = 0.8, 0.6, 0.1 at h0/dx = 1.5",
        "L2 18.6, 23, 26.5 %",
        format!(
            "h/dx = 0.75, 7.5 ms: {}, {}, {}",
            pct(c_row(1).2[1].1),
            pct(c_row(2).2[1].1),
            pct(c_row(3).2[1].1)
        ),
        "roughly",
        "read as h/dx'; the numbers depend on the time measured, which the paper does not give",
    ));
    claims.push(claim(
        "Table 2: C = 1 is the most accurate",
        "1e-3 %",
        format!(
            "h/dx = 0.75: {}; h/dx = 1.5: {}",
            pct(c_row(0).2[1].1),
            pct(c_row(0).1[1].1)
        ),
        "yes, read as h/dx'",
        "exact at C = 1 with nearest-neighbour stencils only",
    ));
    claims.push(claim(
        "4.2: C > 1 diverges",
        "diverges",
        format!("h/dx = 0.6, C = 1.05: {u06}; h/dx = 1.5, C = 1.5: {u15}"),
        "partly",
        "sharp for nearest-neighbour stencils; wider stencils tolerate C up to about 1.5-2",
    ));
    Ok(())
}

fn section_4_3(
    claims: &mut Vec<Claim>,
    figures: &mut Vec<Fig>,
    body: &mut String,
) -> anyhow::Result<()> {
    let l = 2.0;
    let with_output = |mut s: Scenario| {
        s.output.probes = vec![l];
        s.output.snapshots = FIG9_TIMES.to_vec();
        s
    };
    let stated = with_output(damage_bar());
    let elastic = run(&with_output(damage_bar_elastic()), false)?;
    let viscoplastic = run(&with_output(damage_bar_viscoplastic()), false)?;
    let damage = run(&stated, false)?;
    let m = stated.material.clone();
    let (c, z) = (m.wave_speed(), m.impedance());
    let dt = stated.bar.length / (stated.bar.particles - 1) as f64 / c;
    let end = |r: &Run| probe(r, l);
    let (e_end, vp_end, d_end) = (end(&elastic), end(&viscoplastic), end(&damage));
    let arrival = l / c;
    let before = |p: &[Sample<1>]| {
        p.iter()
            .filter(|s| s.t < arrival)
            .map(|s| (s.sigma(), s.v()))
            .collect::<Vec<_>>()
    };
    let elastic_before = before(&e_end) == before(&d_end) && before(&e_end) == before(&vp_end);
    let peak_elastic = e_end.iter().map(|s| s.sigma().abs()).fold(0.0, f64::max);
    let first_damage = d_end.iter().find(|s| s.damage > 0.0).map(|s| s.t);
    let d_at = |p: &[Sample<1>], t: f64| {
        p.iter()
            .find(|s| s.t >= t - 1e-12)
            .map_or(f64::NAN, |s| s.damage)
    };
    let failure = damage.records.first_failure;
    let zone = damage
        .records
        .snapshots
        .iter()
        .find(|s| (s.requested - 1.016e-3).abs() < 1e-12)
        .map(|s| {
            let damaged: Vec<f64> = s
                .samples
                .iter()
                .filter(|p| p.damage > 0.5)
                .map(|p| p.x())
                .collect();
            damaged.iter().copied().fold(f64::MAX, f64::min)
        })
        .unwrap_or(f64::NAN);

    figures.push(Fig {
        stem: "fig08_stress_at_l",
        caption: "Fig. 8: stress at x = L for the elastic, viscoplastic and viscoplastic-damage bars (section 4.3 as stated)".into(),
        figure: Figure {
            panels: vec![panel(
                "Fig. 8: stress at x = 2 m",
                "t (s)",
                "stress (Pa)",
                vec![
                    line("(a) elastic", e_end.iter().map(|s| (s.t, s.sigma())).collect(), Stroke::Solid, 0),
                    line("(b) viscoplastic", vp_end.iter().map(|s| (s.t, s.sigma())).collect(), Stroke::Solid, 1),
                    line("(c) viscoplastic damage", d_end.iter().map(|s| (s.t, s.sigma())).collect(), Stroke::Solid, 2),
                ],
                false,
            )],
        },
    });
    let fig9 = damage
        .records
        .snapshots
        .iter()
        .enumerate()
        .map(|(k, s)| {
            line(
                &format!("t = {} ms", num(s.time * 1e3)),
                s.samples
                    .iter()
                    .filter(|p| p.x() >= 1.5)
                    .map(|p| (p.x(), p.damage))
                    .collect(),
                Stroke::Solid,
                k,
            )
        })
        .collect();
    figures.push(Fig {
        stem: "fig09_damage_along_bar",
        caption:
            "Fig. 9: damage along the bar (x >= 1.5 m) at several times, section 4.3 as stated"
                .into(),
        figure: Figure {
            panels: vec![panel(
                "Fig. 9: damage along the bar",
                "x (m)",
                "damage D (-)",
                fig9,
                false,
            )],
        },
    });

    // Parameters that give the paper's damage curve: fit the fluidity.
    let base = ScenarioFile::from_scenario("damage_bar (built in)", &damage_bar())?;
    let free = Free {
        key: "material.fluidity".into(),
        lo: 0.3,
        hi: 1.5,
    };
    let plateau = fit(
        &base,
        &Target {
            field: "damage".into(),
            x: l,
            t: 1.5e-3,
            value: 0.94,
        },
        &free,
    )?;
    let at_peak_time = fit(
        &base,
        &Target {
            field: "damage".into(),
            x: l,
            t: 1.016e-3,
            value: 0.94,
        },
        &free,
    )?;
    let fitted = |gamma: f64| -> anyhow::Result<Run> {
        let mut s = stated.clone();
        if let Material::ViscoplasticDamage(m) = &mut s.material {
            m.viscoplastic.fluidity = gamma;
        }
        run(&s, false)
    };
    let (run_plateau, run_peak) = (fitted(plateau.value)?, fitted(at_peak_time.value)?);
    let (p_end, q_end) = (end(&run_plateau), end(&run_peak));
    figures.push(Fig {
        stem: "fig10_damage_at_l",
        caption: "Fig. 10: damage at x = L against time: the stated parameters, and the fluidity fitted to the paper's curve".into(),
        figure: Figure {
            panels: vec![panel(
                "Fig. 10: damage at x = 2 m",
                "t (s)",
                "damage D (-)",
                vec![
                    line("stated: gamma = 5 1/s", d_end.iter().map(|s| (s.t, s.damage)).collect(), Stroke::Solid, 0),
                    line(&format!("fitted: gamma = {} 1/s (D = 0.94 at 1.5 ms)", num(plateau.value)), p_end.iter().map(|s| (s.t, s.damage)).collect(), Stroke::Solid, 1),
                    line(&format!("fitted: gamma = {} 1/s (D = 0.94 at 1.016 ms)", num(at_peak_time.value)), q_end.iter().map(|s| (s.t, s.damage)).collect(), Stroke::Solid, 2),
                    line("paper: D_max = 0.94 at 1.016 ms", vec![(1.016e-3, 0.0), (1.016e-3, 0.94), (2.0e-3, 0.94)], Stroke::Dashed, 3),
                ],
                false,
            )],
        },
    });

    // Fig. 11: 100 and 200 real particles (dx = 0.02 and 0.01 m).
    let mut coarse = stated.clone();
    coarse.bar.particles = 101;
    let coarse = run(&coarse, false)?;
    let c_end = end(&coarse);
    // The coarse steps are every second fine step (C = 1 at both).
    let (mut num2, mut den2) = (0.0, 0.0);
    for (k, a) in c_end.iter().enumerate() {
        if let Some(b) = d_end.get(2 * k) {
            num2 += (a.sigma() - b.sigma()).powi(2);
            den2 += b.sigma().powi(2);
        }
    }
    let fig11_diff = (num2 / den2).sqrt();
    let coarse_failure = coarse.records.first_failure.map_or(f64::NAN, |f| f.t);
    figures.push(Fig {
        stem: "fig11_stress_strain",
        caption: "Fig. 11: stress-strain at x = L for 100 and 200 real particles (dx = 0.02 and 0.01 m), section 4.3 as stated".into(),
        figure: Figure {
            panels: vec![panel(
                "Fig. 11: stress-strain at x = 2 m",
                "total strain (-)",
                "stress (Pa)",
                vec![
                    line("dx = 0.02 m (101 particles)", c_end.iter().map(|s| (s.eps(), s.sigma())).collect(), Stroke::Solid, 0),
                    line("dx = 0.01 m (201 particles)", d_end.iter().map(|s| (s.eps(), s.sigma())).collect(), Stroke::Solid, 1),
                ],
                false,
            )],
        },
    });

    // Refinement of the first failure.
    let mut refinement = String::from("| real particles | dx (m) | first failure at x = L (ms) | energy imbalance at 2 ms |\n|---|---|---|---|\n");
    for n in [101, 201, 401, 801, 1601] {
        let mut s = stated.clone();
        s.bar.particles = n;
        s.output = Default::default();
        let r = run(&s, false)?;
        let t = r.records.first_failure.map_or(f64::NAN, |f| f.t);
        let _ = writeln!(
            refinement,
            "| {n} | {} | {} | {} |",
            num(2.0 / (n - 1) as f64),
            num(t * 1e3),
            pct(r.records.energy.relative_imbalance)
        );
    }

    let _ = write!(
        body,
        "## 4.3 Shock wave in a viscoplastic damage bar

The paper's parameters exactly (`scenarios/damage_bar.toml`): L = 2 m, ρ = 2400
kg/m³, E = 36000 MPa, γ = 5 1/s, N = 1, H = -E/10, yield stress 10 MPa,
α = 5000, κ0 = 1e-4; v(0, t) = 1 m/s for t <= 0.5 ms (`NOTES.md` 3), fixed at
x = L; dx = 0.01 m, i.e. 201 real particles (`NOTES.md` 4: \"200 real\" does not
fit L = 2 m); C = 1; h/dx = 0.6; the damage rate D'(κ) κ̇ (`NOTES.md` 1). A
particle with D >= 0.99 has failed (docs/theory.md 1.3).

{{fig:fig08_stress_at_l}}
Before the reflection (t < {} ms) the three bars agree bit for bit: {}. The
elastic stress at x = L doubles to {} Pa.

{{fig:fig09_damage_along_bar}}
Damage starts at x = L at t = {} ms, just after the reflection, and stays on
the last {} m of the bar at 1.016 ms (D > 0.5 for x >= {} m). With the stated
parameters, x = L fails (D = 1) at t = {} ms; the paper reports
D_max = 0.94 at 1.016 ms. The failure is not an artefact of the resolution: it
comes earlier as the particles are refined, and the energy account converges:

{refinement}
{{fig:fig10_damage_at_l}}
**Which parameters give the paper's curve.** Fitting the fluidity alone
(`tsph fit scenarios/damage_bar.toml --target damage@2.0:1.5e-3=0.94 --free
material.fluidity=0.3:1.5`): γ = {} 1/s brings D at x = L to {} at 1.5 ms, the
plateau of the paper's Fig. 10, but reaches only {} at 1.016 ms; γ = {} 1/s
gives D = {} at 1.016 ms{}, and D then keeps rising. No single fluidity gives
both the paper's value and its time: the paper's curve needs another parameter
too (or parameters it does not state).

{{fig:fig11_stress_strain}}
The stress histories at x = L with 100 and 200 real particles differ by {}
(relative L2 over the common times); the first failure comes at {} ms and {} ms.
The curves are alike, as the paper says, but not identical: the softening
branch depends on the resolution of the damaged zone.

",
        num(arrival * 1e3),
        if elastic_before {
            "probes identical"
        } else {
            "PROBES DIFFER"
        },
        num(peak_elastic),
        first_damage.map_or("n/a".into(), |t| num(t * 1e3)),
        num(l - zone),
        num(zone),
        failure.map_or("n/a".into(), |f| num(f.t * 1e3)),
        num(plateau.value),
        num(plateau.reached),
        num(d_at(&p_end, 1.016e-3)),
        num(at_peak_time.value),
        num(at_peak_time.reached),
        if at_peak_time.jump {
            " (the target lies in the jump to failure)"
        } else {
            ""
        },
        pct(fig11_diff),
        num(coarse_failure * 1e3),
        num(failure.map_or(f64::NAN, |f| f.t) * 1e3),
    );
    claims.push(claim(
        "4.3: wave speed, amplitude sqrt(ρE), dt at C = 1",
        "3873 m/s, 9.29 MPa, 2.58e-6 s",
        format!("{} m/s, {} Pa, {} s", num(c), num(z), num(dt)),
        "yes",
        "with v0 = 1 m/s (NOTES.md 3)",
    ));
    claims.push(claim(
        "4.3: elastic before the reflection",
        "elastic",
        (if elastic_before {
            "bit for bit the elastic bar"
        } else {
            "differs"
        })
        .to_string(),
        if elastic_before { "yes" } else { "no" },
        "9.29 MPa < 10 MPa",
    ));
    claims.push(claim(
        "4.3: stress doubles on reflection",
        "18.59 MPa",
        format!("{} Pa (elastic bar)", num(peak_elastic)),
        "yes",
        "",
    ));
    claims.push(claim(
        "4.3: damage starts at x = 2 m just after the reflection",
        "at x = L",
        format!(
            "t = {} ms at x = L",
            first_damage.map_or("n/a".into(), |t| num(t * 1e3))
        ),
        "yes",
        "",
    ));
    let why_failure = format!(
        "the stated parameters fail x = L (NOTES.md; refined, earlier: see the table); γ = {} 1/s gives the 0.94 plateau",
        num(plateau.value)
    );
    claims.push(claim(
        "4.3: D_max = 0.94 at t = 1.016 ms",
        "0.94",
        format!(
            "D = 1 (failure) at {} ms",
            failure.map_or("n/a".into(), |f| num(f.t * 1e3))
        ),
        "no",
        &why_failure,
    ));
    claims.push(claim(
        "4.3: damage localises on a reduced distance",
        "localised",
        format!("D > 0.5 on the last {} m at 1.016 ms", num(l - zone)),
        "yes",
        "",
    ));
    claims.push(claim(
        "Fig. 10: D converges to the limit 0.94",
        "0.94",
        format!(
            "stated: 1; fitted γ = {}: {} at 1.5 ms",
            num(plateau.value),
            num(plateau.reached)
        ),
        "no (stated), yes (fitted)",
        "only with a smaller fluidity than stated",
    ));
    claims.push(claim(
        "Fig. 11: results do not depend on the number of particles",
        "similar",
        format!(
            "σ(L, t) differs by {}; failure at {} vs {} ms",
            pct(fig11_diff),
            num(coarse_failure * 1e3),
            num(failure.map_or(f64::NAN, |f| f.t) * 1e3)
        ),
        "partly",
        "similar curves; the failure time moves with dx",
    ));
    Ok(())
}

fn section_schemes(
    claims: &mut Vec<Claim>,
    figures: &mut Vec<Fig>,
    body: &mut String,
) -> anyhow::Result<()> {
    use crate::compare::{figures as compare_figures, run_scheme, table};
    use taylor_sph::scheme::SchemeKind;
    use taylor_sph::stability::{collocated_amplification, stability_limit, taylor_amplification};
    let s = {
        let mut s = dyka_bar();
        s.output.probes = vec![DYKA_PROBE];
        s
    };
    let outcomes: Vec<_> = SchemeKind::ALL
        .iter()
        .map(|&k| run_scheme(&s, k, false))
        .collect();
    let exact = Simulation::try_from(&s).ok().and_then(|sim| sim.exact());
    let (probe_fig, _) = compare_figures(&s, &outcomes, exact.as_deref());
    figures.push(Fig {
        stem: "fig12_schemes_dyka",
        caption: "Taylor-SPH against collocated corrected SPH with RK4 and RK2 on Dyka's bar, C = 1, h/dx = 0.6".into(),
        figure: probe_fig,
    });
    let mut limits =
        String::from("| h/dx | Taylor-SPH: C limit | collocated RK4: C limit |\n|---|---|---|\n");
    for h in [0.6, 1.0, 1.5, 2.5] {
        let t = stability_limit(|c| taylor_amplification(h, c), 6.0);
        let r = stability_limit(|c| collocated_amplification(h, c, 4), 6.0);
        let r = if r >= 6.0 { "> 6".to_string() } else { num(r) };
        let _ = writeln!(limits, "| {} | {} | {r} |", num(h), num(t));
    }
    let rk4 = &outcomes[1];
    let rk2 = &outcomes[2];
    let rk4_error = rk4.errors.last().and_then(|e| e.1).unwrap_or(f64::NAN);
    let _ = write!(
        body,
        "## Taylor-SPH against classical SPH

The paper's central claims are comparative: Taylor-SPH avoids the instability of
traditional SPH on Dyka's bar and has less damping and dispersion than SPH with
a standard time integrator. The same bar, particles, kernel and end conditions,
with `scheme = \"sph-rk4\"` and `\"sph-rk2\"`: collocated corrected SPH on the
real particles only, integrated by RK4 or Heun's RK2 (`tsph compare
scenarios/dyka_bar.toml`, docs/schemes.md):

{}
{{fig:fig12_schemes_dyka}}
Von Neumann stability limits on the interior of a uniform bar
(`taylor_sph::stability`), the Courant number below which no Fourier mode grows:

{limits}
Heun's RK2 amplifies every mode of the collocated scheme (its stability region
misses the imaginary axis), so it diverges at any C, slowly at small C. With
h/dx <= 0.75 the collocated gradient is the central difference, blind to the
checkerboard: a zero-energy mode that the collocated scheme cannot move, while
Taylor-SPH, with its staggered sets, carries it as a wave (docs/schemes.md).

",
        table(&outcomes, false)
    );
    claims.push(claim(
        "Taylor-SPH avoids the instability of traditional SPH on Dyka's bar",
        "SPH impossible",
        format!("collocated RK2: {}; RK4: stable, L2 error {} at 100 us; Taylor-SPH exact", rk2.status, pct(rk4_error)),
        "yes",
        "with the corrected gradient, collocated SPH is stable under RK4 (C <= 2.83) but dispersive, and unstable under RK2",
    ));
    Ok(())
}

/// The numbers of a Markdown text, in order, and the text without them: to
/// compare two reports within a tolerance.
#[cfg(test)]
fn numbers_and_words(text: &str) -> (Vec<f64>, String) {
    let mut numbers = Vec::new();
    let mut words = String::new();
    let bytes = text.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        let starts_number = bytes[i].is_ascii_digit()
            || (bytes[i] == b'-'
                && i + 1 < bytes.len()
                && bytes[i + 1].is_ascii_digit()
                && (i == 0 || !bytes[i - 1].is_ascii_alphanumeric()));
        if starts_number
            && (i == 0
                || !(bytes[i - 1].is_ascii_alphanumeric()
                    || bytes[i - 1] == b'_'
                    || bytes[i - 1] == b'.'))
        {
            let mut j = i + 1;
            while j < bytes.len()
                && (bytes[j].is_ascii_digit()
                    || bytes[j] == b'.'
                    || ((bytes[j] == b'e' || bytes[j] == b'E')
                        && j + 1 < bytes.len()
                        && (bytes[j + 1].is_ascii_digit() || bytes[j + 1] == b'-'))
                    || (bytes[j] == b'-' && (bytes[j - 1] == b'e' || bytes[j - 1] == b'E')))
            {
                j += 1;
            }
            let token = text[i..j].trim_end_matches('.');
            if let Ok(v) = token.parse::<f64>() {
                numbers.push(v);
                words.push('#');
                i += token.len();
                continue;
            }
        }
        words.push(bytes[i] as char);
        i += 1;
    }
    (numbers, words)
}

/// Whether two reports agree: the same words, and numbers equal within a
/// relative `tolerance`; numbers below 1e-9 are round-off (exact results) and
/// only need to stay below it.
#[cfg(test)]
fn reports_agree(a: &str, b: &str, tolerance: f64) -> Result<(), String> {
    let (na, wa) = numbers_and_words(a);
    let (nb, wb) = numbers_and_words(b);
    if wa != wb {
        let line = wa
            .lines()
            .zip(wb.lines())
            .position(|(x, y)| x != y)
            .unwrap_or(0);
        return Err(format!("the texts differ at line {}", line + 1));
    }
    for (k, (x, y)) in na.iter().zip(&nb).enumerate() {
        let close =
            (x - y).abs() <= tolerance * x.abs().max(y.abs()) || (x.abs() < 1e-9 && y.abs() < 1e-9);
        if !close {
            return Err(format!("number {k} differs: {x} vs {y}"));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_read_out_of_the_text() {
        let (n, w) = numbers_and_words("C = 0.606, error 1.341e-12 % at t = 7.5 ms; fig03 x-1");
        assert_eq!(n, [0.606, 1.341e-12, 7.5, 1.0]);
        assert_eq!(w, "C = #, error # % at t = # ms; fig03 x-#");
        assert!(reports_agree("a 1.0000 b", "a 1.0004 b", 1e-3).is_ok());
        assert!(reports_agree("a 1.0 b", "a 1.1 b", 1e-3).is_err());
        assert!(reports_agree("a 1e-13 b", "a 3e-14 b", 1e-3).is_ok());
        assert!(reports_agree("a 1 b", "a 1 c", 1e-3).is_err());
    }

    /// The committed docs/paper-reproduction.md is what `tsph paper --docs docs`
    /// writes: the same text, and every number within 1e-3 relative (the report
    /// prints 4 significant digits, so only a rounding flip may differ).
    #[test]
    fn the_committed_reproduction_is_what_the_command_produces() {
        let committed = std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../docs/paper-reproduction.md"
        ))
        .expect("docs/paper-reproduction.md is committed");
        let report = reproduce(&mut Progress::new(5, "parts", true)).unwrap();
        let fresh = markdown(&report, "img/paper/");
        if let Err(e) = reports_agree(&fresh, &committed, 1e-3) {
            panic!("docs/paper-reproduction.md is out of date ({e}): regenerate it with `cargo run --release -p tsph -- paper --out results/paper --force --docs docs`");
        }
        for f in &report.figures {
            let png = format!(
                "{}/../../docs/img/paper/{}.png",
                env!("CARGO_MANIFEST_DIR"),
                f.stem
            );
            assert!(
                std::path::Path::new(&png).is_file(),
                "{png} is not committed"
            );
        }
    }
}
