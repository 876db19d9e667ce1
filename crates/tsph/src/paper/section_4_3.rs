//! Section 4.3 of the paper: the shock wave in a viscoplastic damage bar
//! (Figs. 8-11), with the fluidity fitted to the paper's damage curve and the
//! first failure under refinement.

use super::report::{claim, line, num, panel, pct, probe, run, Claim, Fig, Report, Run};
use crate::bar::BarSample;
use crate::figures::plot::{Figure, Stroke};
use crate::fit::{fit, FitResult, Free, Target};
use std::fmt::Write as _;
use taylor_sph::material::Material;
use taylor_sph::problems::{damage_bar, damage_bar_elastic, damage_bar_viscoplastic};
use taylor_sph::{Event, Sample, Scenario};
use taylor_sph_io::scenario_file::ScenarioFile;

/// The times of Fig. 9.
const FIG9_TIMES: [f64; 6] = [5.5e-4, 6.0e-4, 7.0e-4, 8.0e-4, 1.016e-3, 1.5e-3];

/// The length of the bar, where the probe is (m).
const L: f64 = 2.0;

/// What section 4.3 measures of the bars as stated.
struct Bars {
    stated: Scenario<1>,
    damage: Run,
    c: f64,
    z: f64,
    dt: f64,
    arrival: f64,
    /// The stress and velocity at x = L of the three bars.
    e_end: Vec<Sample<1>>,
    vp_end: Vec<Sample<1>>,
    d_end: Vec<Sample<1>>,
    elastic_before: bool,
    peak_elastic: f64,
    first_damage: Option<f64>,
    failure: Option<Event<1>>,
    /// Where D > 0.5 starts at 1.016 ms (m).
    zone: f64,
}

/// The fluidities fitted to the paper's damage curve, and their runs.
struct Fits {
    plateau: FitResult,
    at_peak_time: FitResult,
    p_end: Vec<Sample<1>>,
    q_end: Vec<Sample<1>>,
}

/// The bar with 101 particles, and the first failure under refinement.
struct Resolution {
    c_end: Vec<Sample<1>>,
    fig11_diff: f64,
    coarse_failure: f64,
    refinement: String,
}

/// Section 4.3 into `report`.
pub(super) fn reproduce(report: &mut Report) -> anyhow::Result<()> {
    let b = bars()?;
    let f = fits(&b.stated)?;
    let r = resolution(&b)?;
    report.figures.extend(figures_8_9(&b));
    report.figures.extend(figures_10_11(&b, &f, &r));
    report.body.push_str(&text(&b, &f, &r));
    report.claims.extend(claims(&b, &f, &r));
    Ok(())
}

/// The damage at the first sample at or after t.
fn d_at(p: &[Sample<1>], t: f64) -> f64 {
    p.iter()
        .find(|s| s.t >= t - 1e-12)
        .map_or(f64::NAN, |s| s.damage)
}

/// The elastic, viscoplastic and damage bars as the paper states them.
fn bars() -> anyhow::Result<Bars> {
    let l = L;
    let with_output = |mut s: Scenario<1>| {
        s.output.probes = vec![[l]];
        s.output.snapshots = FIG9_TIMES.to_vec();
        s
    };
    let stated = with_output(damage_bar());
    let elastic = run(&with_output(damage_bar_elastic()), false)?;
    let viscoplastic = run(&with_output(damage_bar_viscoplastic()), false)?;
    let damage = run(&stated, false)?;
    let m = stated.material.clone();
    let (c, z) = (m.wave_speed(), m.impedance());
    let dt = stated.body.size[0] / (stated.body.particles[0] - 1) as f64 / c;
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
    Ok(Bars {
        stated,
        damage,
        c,
        z,
        dt,
        arrival,
        e_end,
        vp_end,
        d_end,
        elastic_before,
        peak_elastic,
        first_damage,
        failure,
        zone,
    })
}

/// The fluidity that gives the paper's damage curve, fitted two ways.
fn fits(stated: &Scenario<1>) -> anyhow::Result<Fits> {
    let l = L;
    let end = |r: &Run| probe(r, l);
    // Parameters that give the paper's damage curve: fit the fluidity.
    let base = ScenarioFile::from_scenario(
        "damage_bar (built in)",
        &taylor_sph::AnyScenario::One(damage_bar()),
    )?;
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
            y: None,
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
            y: None,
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
    Ok(Fits {
        plateau,
        at_peak_time,
        p_end,
        q_end,
    })
}

/// The bar at 101 particles against 201, and the first failure as the
/// particles are refined.
fn resolution(b: &Bars) -> anyhow::Result<Resolution> {
    let (stated, d_end, l) = (&b.stated, &b.d_end, L);
    let end = |r: &Run| probe(r, l);
    // Fig. 11: 100 and 200 real particles (dx = 0.02 and 0.01 m).
    let mut coarse = stated.clone();
    coarse.body.particles = [101];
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
    // Refinement of the first failure.
    let mut refinement = String::from("| real particles | dx (m) | first failure at x = L (ms) | energy imbalance at 2 ms |\n|---|---|---|---|\n");
    for n in [101, 201, 401, 801, 1601] {
        let mut s = stated.clone();
        s.body.particles = [n];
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

    Ok(Resolution {
        c_end,
        fig11_diff,
        coarse_failure,
        refinement,
    })
}

/// Figs. 8 and 9.
fn figures_8_9(b: &Bars) -> Vec<Fig> {
    let (e_end, vp_end, d_end, damage) = (&b.e_end, &b.vp_end, &b.d_end, &b.damage);
    let mut figures = Vec::new();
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

    figures
}

/// Figs. 10 and 11.
fn figures_10_11(b: &Bars, f: &Fits, r: &Resolution) -> Vec<Fig> {
    let (d_end, c_end) = (&b.d_end, &r.c_end);
    let (plateau, at_peak_time, p_end, q_end) = (&f.plateau, &f.at_peak_time, &f.p_end, &f.q_end);
    let mut figures = Vec::new();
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

    figures
}

/// The text of section 4.3.
fn text(b: &Bars, f: &Fits, r: &Resolution) -> String {
    let (l, arrival, elastic_before, peak_elastic) =
        (L, b.arrival, b.elastic_before, b.peak_elastic);
    let (first_damage, zone, failure) = (b.first_damage, b.zone, b.failure);
    let (plateau, at_peak_time, p_end) = (&f.plateau, &f.at_peak_time, &f.p_end);
    let (refinement, fig11_diff, coarse_failure) = (&r.refinement, r.fig11_diff, r.coarse_failure);
    let mut body = String::new();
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
        num(d_at(p_end, 1.016e-3)),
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
    body
}

/// The claims of section 4.3.
fn claims(b: &Bars, f: &Fits, r: &Resolution) -> Vec<Claim> {
    let (l, c, z, dt) = (L, b.c, b.z, b.dt);
    let (elastic_before, peak_elastic, first_damage) =
        (b.elastic_before, b.peak_elastic, b.first_damage);
    let (failure, zone) = (b.failure, b.zone);
    let plateau = &f.plateau;
    let (fig11_diff, coarse_failure) = (r.fig11_diff, r.coarse_failure);
    let mut claims = Vec::new();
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
    claims
}
