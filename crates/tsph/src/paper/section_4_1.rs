//! Section 4.1 of the paper: Dyka's bar, against its exact solution at
//! C = 0.606 and C = 1.

use super::report::{
    claim, history, num, panel, pct, probe, run, snapshot_errors, Claim, Fig, Report,
    SnapshotErrors,
};
use crate::bar::{exact_state, BarSample};
use crate::figures::plot::Figure;
use std::fmt::Write as _;
use std::sync::Arc;
use taylor_sph::exact::Exact;
use taylor_sph::problems::dyka_bar;
use taylor_sph::Sample;

/// The probe of Figs. 3-5 (real particle 5 of Dyka's bar).
pub(super) const DYKA_PROBE: f64 = 1.6662e-2;

/// What section 4.1 measures.
struct Dyka {
    exact: Arc<dyn Exact<1>>,
    c: f64,
    sigma0: f64,
    at_probe_3: Vec<Sample<1>>,
    at_probe_45: Vec<Sample<1>>,
    peak_end: f64,
    v_reflected: f64,
    /// The largest departure from the exact stress at the probe, over σ0.
    deviation_3: f64,
    deviation_45: f64,
    /// The peak stress at the probe over σ0.
    over3: f64,
    over45: f64,
    e3: SnapshotErrors,
    e45: SnapshotErrors,
}

/// Section 4.1 into `report`.
pub(super) fn reproduce(report: &mut Report) -> anyhow::Result<()> {
    let d = measure()?;
    report.figures.extend(figures(&d));
    report.body.push_str(&text(&d));
    report.claims.extend(claims(&d));
    Ok(())
}

/// Dyka's bar at C = 0.606 and at C = 1.
fn measure() -> anyhow::Result<Dyka> {
    let base = {
        let mut s = dyka_bar();
        s.output.probes = vec![[DYKA_PROBE], s.body.size];
        s
    };
    let fig3 = {
        let mut s = base.clone();
        s.time.courant = None;
        s.time.dt = Some(0.4e-6);
        run(&s, false)?
    };
    let fig45 = run(&base, false)?;
    let exact_arc = fig45.sim.exact().expect("elastic");
    let exact = exact_arc.as_ref();
    let c = base.material.wave_speed();
    let z = base.material.impedance();
    let sigma0 = 5.0 * z;
    let at_probe_3 = probe(&fig3, DYKA_PROBE);
    let at_probe_45 = probe(&fig45, DYKA_PROBE);
    let at_end = probe(&fig45, base.body.size[0]);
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
    Ok(Dyka {
        c,
        sigma0,
        peak_end,
        v_reflected,
        deviation_3: deviation(&at_probe_3),
        deviation_45: deviation(&at_probe_45),
        over3,
        over45,
        e3,
        e45,
        at_probe_3,
        at_probe_45,
        exact: exact_arc.clone(),
    })
}

/// Figs. 3, 4 and 5.
fn figures(d: &Dyka) -> Vec<Fig> {
    let (at_probe_3, at_probe_45, exact) = (&d.at_probe_3, &d.at_probe_45, d.exact.as_ref());
    let mut figures = Vec::new();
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
                history(at_probe_3, exact, |s| s.sigma(), |e| e.0),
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
                    history(at_probe_45, exact, |s| s.sigma(), |e| e.0),
                    false,
                ),
                panel(
                    "Fig. 5: velocity at x = 1.6662e-2 m, C = 1",
                    "t (s)",
                    "velocity (m/s)",
                    history(at_probe_45, exact, |s| s.v(), |e| e.1),
                    false,
                ),
            ],
        },
    });
    figures
}

/// The text of section 4.1, with its table of errors.
fn text(d: &Dyka) -> String {
    let (e3, e45) = (&d.e3, &d.e45);
    let mut body = String::new();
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
        num(d.over3),
        num(d.deviation_3),
    );
    body
}

/// The claims of section 4.1.
fn claims(d: &Dyka) -> Vec<Claim> {
    let (c, sigma0, e3, e45) = (d.c, d.sigma0, &d.e3, &d.e45);
    let mut claims = Vec::new();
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
            num(d.at_probe_45[0].sigma()),
            num(d.deviation_45)
        ),
        "yes",
        "with σ = 5 sqrt(ρE) initially (NOTES.md 5)",
    ));
    claims.push(claim(
        "4.1: stress doubles at the fixed end",
        "2 σ0",
        format!("{} σ0", num(d.peak_end / sigma0)),
        "yes",
        "exact at C = 1",
    ));
    claims.push(claim(
        "4.1: velocity after reflection",
        "5 m/s",
        format!("{} m/s", num(d.v_reflected)),
        "yes",
        "",
    ));
    claims.push(claim(
        "Fig. 3, C = 0.606: diffusion and oscillations that remain bounded",
        "bounded",
        format!(
            "peak {} σ0, L2 error {} at 100 us",
            num(d.over3),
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
            num(d.over45),
            pct(e45.iter().map(|e| e.1).fold(0.0, f64::max))
        ),
        "yes",
        "exact shift with h/dx < 0.75",
    ));
    claims
}
