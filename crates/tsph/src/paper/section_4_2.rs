//! Section 4.2 of the paper: the stability bar, against its exact solution,
//! as the smoothing length and the Courant number vary (Tables 1-2, Figs. 6-7).

use super::report::{
    claim, line, num, panel, pct, probe, run, snapshot_errors, Claim, Fig, Report, Run, TableRow,
};
use crate::bar::BarSample;
use crate::figures::plot::{Figure, Stroke};
use std::fmt::Write as _;
use taylor_sph::problems::stability_bar;

/// The times at which the section 4.2 errors are measured: before the reflection
/// at x = L (from 5 ms) and after it.
const TABLE_TIMES: [f64; 2] = [4.0e-3, 7.5e-3];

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

/// What section 4.2 measures.
struct Stability {
    amplitude: f64,
    doubled: f64,
    v_back: f64,
    /// Table 1: h0/dx and the errors of both readings.
    rows: Vec<TableRow>,
    t1: String,
    /// Table 2: C and the errors of both readings.
    t2rows: Vec<TableRow>,
    t2: String,
    /// Beyond C = 1: h/dx = 0.6 at C = 1.05, h/dx = 1.5 at C = 1.5 and 2.
    beyond: (String, String, String),
}

/// The ranges of the errors of Table 1 that the text and the claims cite.
struct Ranges {
    low_half: (f64, f64),
    high_half: (f64, f64),
    high_half_lo: (f64, f64),
    low_lit: (f64, f64),
    low_lit_hi: (f64, f64),
    high_energy_sq: (f64, f64),
}

/// Section 4.2 into `report`.
pub(super) fn reproduce(report: &mut Report) -> anyhow::Result<()> {
    let st = measure()?;
    let r = ranges(&st.rows);
    report.figures.extend(figures(&st));
    report.body.push_str(&text(&st, &r));
    report.claims.extend(claims(&st, &r));
    Ok(())
}

/// The runs of section 4.2.
fn measure() -> anyhow::Result<Stability> {
    let nearest = stability_run(0.6, 1.0, true)?;
    let mid = probe(&nearest, 0.5);
    let end = probe(&nearest, 1.0);
    let amplitude = mid.iter().map(|p| p.sigma().abs()).fold(0.0, f64::max);
    let doubled = end.iter().map(|p| p.sigma().abs()).fold(0.0, f64::max);
    // At 7.5 ms the reflected half of the pulse occupies [0.5, 1] m.
    let v_back = nearest.records.snapshots.last().map_or(f64::NAN, |s| {
        s.samples.iter().map(|p| p.v()).fold(f64::MAX, f64::min)
    });
    let (rows, t1) = table_1()?;
    let (t2rows, t2) = table_2()?;
    Ok(Stability {
        amplitude,
        doubled,
        v_back,
        rows,
        t1,
        t2rows,
        t2,
        beyond: beyond_one()?,
    })
}

/// Table 1: the errors at C = 1 against h0/dx in both readings.
fn table_1() -> anyhow::Result<(Vec<TableRow>, String)> {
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
    Ok((rows, t1))
}

/// Table 2: the errors at h0/dx = 1.5 in both readings against C.
fn table_2() -> anyhow::Result<(Vec<TableRow>, String)> {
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
    Ok((t2rows, t2))
}

/// Whether the bar diverges beyond C = 1.
fn beyond_one() -> anyhow::Result<(String, String, String)> {
    // Stability beyond C = 1.
    let unstable = |h: f64, c: f64| -> anyhow::Result<String> {
        let mut s = stability_bar();
        s.kernel.h_over_dx = h;
        s.time.courant = Some(c);
        s.time.end = 0.2;
        s.output = Default::default();
        let r = run(&s, true)?;
        Ok(match r.end {
            taylor_sph_io::runner::End::Completed => {
                format!("stable for {} steps", r.sim.state().step)
            }
            _ => format!("diverges at step {}", r.sim.state().step + 1),
        })
    };
    let (u06, u15, u15b) = (
        unstable(0.6, 1.05)?,
        unstable(1.5, 1.5)?,
        unstable(1.5, 2.0)?,
    );
    Ok((u06, u15, u15b))
}

/// The ranges of Table 1's errors that the text and the claims cite.
fn ranges(rows: &[TableRow]) -> Ranges {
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
    Ranges {
        low_half,
        high_half,
        high_half_lo,
        low_lit,
        low_lit_hi,
        high_energy_sq,
    }
}

/// Figs. 6 and 7.
fn figures(st: &Stability) -> Vec<Fig> {
    let fig06 = error_figure(
        ("fig06_table1_h", "Fig. 6 / Table 1: L2 error against h0/dx at C = 1, both readings of h0/dx, at 4 ms and 7.5 ms"),
        ("Fig. 6: relative L2 error of velocity against h0/dx (C = 1)", "h0/dx (paper)"),
        &st.rows,
        ["h/dx = h0/dx", "h/dx = h0/(2 dx)"],
    );
    let fig07 = error_figure(
        (
            "fig07_table2_courant",
            "Fig. 7 / Table 2: L2 error against the Courant number, h0/dx = 1.5 in both readings",
        ),
        (
            "Fig. 7: relative L2 error of velocity against C",
            "Courant number C",
        ),
        &st.t2rows,
        ["h/dx = 1.5", "h/dx = 0.75"],
    );
    vec![fig06, fig07]
}

/// A figure of one panel: the relative L2 error of velocity at 4 ms and
/// 7.5 ms against the rows' abscissa, for the two readings of h0/dx
/// (`readings`, the series' labels), on a log scale.
fn error_figure(
    (stem, caption): (&'static str, &str),
    (title, x_label): (&str, &str),
    rows: &[TableRow],
    readings: [&str; 2],
) -> Fig {
    let mut series = Vec::new();
    for (which, reading) in readings.iter().enumerate() {
        for (k, time) in ["4 ms", "7.5 ms"].iter().enumerate() {
            let pts = rows
                .iter()
                .map(|r| (r.0, if which == 0 { r.1[k].1 } else { r.2[k].1 }))
                .collect();
            series.push(line(
                &format!("{reading}, {time}"),
                pts,
                Stroke::Points,
                2 * which + k,
            ));
        }
    }
    Fig {
        stem,
        caption: caption.into(),
        figure: Figure {
            panels: vec![panel(title, x_label, "relative L2 error", series, true)],
        },
    }
}

/// The text of section 4.2, with Tables 1 and 2.
fn text(st: &Stability, r: &Ranges) -> String {
    let (rows, t1, t2) = (&st.rows, &st.t1, &st.t2);
    let (u06, u15, u15b) = &st.beyond;
    let Ranges {
        low_half,
        high_half,
        high_half_lo,
        low_lit,
        low_lit_hi,
        high_energy_sq,
    } = r;
    let mut body = String::new();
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
    body
}

/// The claims of section 4.2.
fn claims(st: &Stability, r: &Ranges) -> Vec<Claim> {
    let s = stability_bar();
    let (amplitude, doubled, v_back, t2rows) = (st.amplitude, st.doubled, st.v_back, &st.t2rows);
    let (u06, u15) = (&st.beyond.0, &st.beyond.1);
    let Ranges {
        low_half,
        high_half,
        high_half_lo,
        low_lit,
        low_lit_hi,
        high_energy_sq,
    } = r;
    let mut claims = Vec::new();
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
    claims
}
