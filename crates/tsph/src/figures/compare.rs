//! The figures of `tsph compare`: every scheme's compared stress component at
//! the first probe, and along x at the last snapshot, with the exact solution
//! where there is one.

use crate::compare::{along_x, exact_stress, first_probe, Outcome};
use crate::figures::plot::{Figure, Panel, Series, Stroke};
use taylor_sph::dimension::{Dim, Dimension};
use taylor_sph::exact::Exact;
use taylor_sph::{Records, Sample, Scenario};

/// Overlaid figures: the compared stress component at the first probe, and
/// along x (through the first probe on a body) at the last snapshot.
pub fn figures<const D: usize>(
    base: &Scenario<D>,
    outcomes: &[Outcome<D>],
    exact: Option<&dyn Exact<D>>,
    component: usize,
) -> (Figure, Figure)
where
    Dim<D>: Dimension<D>,
{
    let probes = &base.output.probes;
    let mut at_probe = Vec::new();
    let mut along = Vec::new();
    for (k, o) in outcomes.iter().enumerate() {
        let value = |p: &Sample<D>, _: f64| p.stress.as_ref()[component];
        let (probe, snapshot) = series_of(&o.records, probes, value);
        let label = o.scheme.name();
        at_probe.push(probe.named(label.into(), Stroke::Solid, k));
        if let Some((t, s)) = snapshot {
            along.push(s.named(format!("{label}, t = {t:.4e} s"), Stroke::Solid, k));
        }
    }
    if let (Some(e), Some(o)) = (exact, outcomes.first()) {
        let value = |p: &Sample<D>, t: f64| exact_stress(e, &p.position, t, component);
        let (probe, snapshot) = series_of(&o.records, probes, value);
        at_probe.push(probe.named("exact".into(), Stroke::Dashed, outcomes.len()));
        if let Some((_, s)) = snapshot {
            along.push(s.named("exact".into(), Stroke::Dashed, outcomes.len()));
        }
    }
    let words = Words::of(base, component);
    let limits = Limits::of(outcomes, exact.is_some());
    let panel = |title: String, x_label: &str, series: Vec<Series>| Figure {
        panels: vec![Panel {
            title,
            x_label: x_label.into(),
            y_label: words.y_label.clone(),
            y_limits: limits.of_series(&series),
            series,
            log_y: false,
        }],
    };
    let (name, symbol) = (&words.name, &words.symbol);
    (
        panel(
            format!("{name}: {symbol} at {}, every scheme", words.place),
            "t (s)",
            at_probe,
        ),
        panel(
            format!("{name}: {symbol} {} at the last snapshot", words.along),
            "x (m)",
            along,
        ),
    )
}

/// The points of one curve, before it has a label and a colour.
struct Points(Vec<(f64, f64)>);

impl Points {
    fn named(self, label: String, stroke: Stroke, colour: usize) -> Series {
        Series {
            label,
            points: self.0,
            stroke,
            colour: Some(colour),
        }
    }
}

/// `value(sample, t)` at the first probe through time, and along x through
/// it at the last snapshot (with the snapshot's time), of `records`.
fn series_of<const D: usize>(
    records: &Records<D>,
    probes: &[[f64; D]],
    value: impl Fn(&Sample<D>, f64) -> f64,
) -> (Points, Option<(f64, Points)>)
where
    Dim<D>: Dimension<D>,
{
    let probe = first_probe(records, probes);
    let through = probe.first().map(|p| p.position);
    let in_time = Points(probe.iter().map(|p| (p.t, value(p, p.t))).collect());
    let along = records.snapshots.last().map(|s| {
        let samples = along_x(&s.samples, through);
        let points = samples.iter().map(|p| (p.position[0], value(p, s.time)));
        (s.time, Points(points.collect()))
    });
    (in_time, along)
}

/// The words of the figures: the scenario's name, where the probe is, the
/// line of the snapshot, the component's symbol and the axis label.
struct Words {
    name: String,
    place: String,
    along: String,
    symbol: String,
    y_label: String,
}

impl Words {
    fn of<const D: usize>(base: &Scenario<D>, component: usize) -> Self
    where
        Dim<D>: Dimension<D>,
    {
        let name = base.name.as_deref().unwrap_or("scenario").to_string();
        let probe = base.output.probes.first().copied();
        if D == 1 {
            let x = probe.map_or(0.0, |p| p[0]);
            return Self {
                name,
                place: format!("x = {x} m"),
                along: "along the bar".into(),
                symbol: "stress".into(),
                y_label: "stress (Pa)".into(),
            };
        }
        let symbol = Dim::<D>::STRESS[component].to_string();
        Self {
            name,
            place: probe.map_or("no probe".into(), |p| format!("({}, {}) m", p[0], p[1])),
            along: probe.map_or("along x".into(), |p| {
                format!("along x through y = {} m", p[1])
            }),
            y_label: format!("{symbol} (Pa)"),
            symbol,
        }
    }
}

/// The vertical range of a panel. A scheme that diverged, or that ran away
/// without diverging (values beyond a hundred times the exact solution's, or
/// Taylor-SPH's where there is none), would set the axis to its runaway
/// values: the axis then keeps to the range of the other series.
struct Limits {
    /// Whether each scheme, by its index (a series' colour), diverged.
    diverged: Vec<bool>,
    /// The colour of the reference series: the exact solution's, past the
    /// schemes, or Taylor-SPH's.
    reference: usize,
}

impl Limits {
    fn of<const D: usize>(outcomes: &[Outcome<D>], exact: bool) -> Self
    where
        Dim<D>: Dimension<D>,
    {
        Self {
            diverged: outcomes.iter().map(|o| o.status != "completed").collect(),
            reference: if exact { outcomes.len() } else { 0 },
        }
    }

    /// The range of the series that did not run away, padded by a tenth, if
    /// any ran away; otherwise none (the plot's own).
    fn of_series(&self, series: &[Series]) -> Option<(f64, f64)> {
        let largest = |s: &Series| s.points.iter().map(|p| p.1.abs()).fold(0.0, f64::max);
        let scale = series
            .iter()
            .find(|s| s.colour == Some(self.reference))
            .map_or(f64::INFINITY, largest);
        let runaway = |s: &Series| {
            let k = s.colour.unwrap_or(usize::MAX);
            let diverged = self.diverged.get(k).copied().unwrap_or(false);
            diverged || (scale > 0.0 && largest(s) > 100.0 * scale)
        };
        let kept = series.iter().filter(|s| !runaway(s));
        let (lo, hi) = kept
            .flat_map(|s| s.points.iter().map(|p| p.1))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
                (a.min(y), b.max(y))
            });
        let pad = 0.1 * (hi - lo).max(hi.abs().max(lo.abs()) * 1e-6);
        (series.iter().any(runaway) && lo.is_finite()).then_some((lo - pad, hi + pad))
    }
}
