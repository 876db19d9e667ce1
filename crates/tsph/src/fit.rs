//! `tsph fit`: the value of one scenario key that makes a recorded quantity hit
//! a target, by bracketing and bisection.
//!
//! The bracket lo:hi is first sampled at 9 evenly spaced values (in parallel);
//! the first sign change of value - target is then bisected to a relative width
//! of 1e-6 of the bracket. Bisection needs no derivative and converges for any
//! monotone or merely continuous response; where the response jumps (a point
//! failing, say) it converges to the jump and says that the target lies in it.

use crate::args::ScenarioArgs;
use clap::Args;
use rayon::prelude::*;
use serde::Serialize;
use std::ops::ControlFlow;
use std::path::PathBuf;
use taylor_sph::dimension::{Dim, Dimension};
use taylor_sph::scenario::first_step_at_or_after;
use taylor_sph::{with_dimension, Checks, InputError, Sample, Scenario, Simulation};
use taylor_sph_io::output::OutputDir;
use taylor_sph_io::records::columns;
use taylor_sph_io::runner::{checks, run, End};
use taylor_sph_io::scenario_file::ScenarioFile;
use taylor_sph_io::{BadInput, RunFailed};

#[derive(Debug, Args)]
pub struct FitArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// FIELD@X:T=VALUE, e.g. damage@2.0:1.5e-3=0.94.
    #[arg(long)]
    pub target: String,
    /// KEY=LO:HI, the key to vary and its bracket, e.g. material.fluidity=0.3:1.5.
    #[arg(long)]
    pub free: String,
    /// Write the fitted scenario.toml and fit.json into this directory.
    #[arg(long, short)]
    pub out: Option<PathBuf>,
    /// Replace the results in a non-empty output directory.
    #[arg(long)]
    pub force: bool,
}

/// What to hit: a probe field at a position and time.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Target {
    /// A field of the bar's probes ([`BAR_FIELDS`]) or of the body's
    /// ([`BODY_FIELDS`]).
    pub field: String,
    /// Position (m), snapped to the nearest real particle.
    pub x: f64,
    /// y of a body's position (m).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub y: Option<f64>,
    /// Time (s): the first step at or after it.
    pub t: f64,
    /// The value to reach.
    pub value: f64,
}

/// The key to vary and its bracket.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Free {
    pub key: String,
    pub lo: f64,
    pub hi: f64,
}

/// The fields a target may name on a bar.
pub const BAR_FIELDS: [&str; 5] = ["sigma", "v", "eps", "kappa", "damage"];

/// The fields a target may name on a body (the columns of its `probes.csv`).
pub const BODY_FIELDS: [&str; 6] = ["vx", "vy", "sxx", "syy", "sxy", "szz"];

/// The value of `field`, a column of the sample files, in `s`.
fn field_value<const D: usize>(s: &Sample<D>, field: &str) -> Option<f64>
where
    Dim<D>: Dimension<D>,
{
    columns::<D>()
        .iter()
        .find(|(name, _)| name == field)
        .map(|(_, c)| c.of(s))
}

/// Parses `FIELD@X:T=VALUE` (a bar), e.g. `damage@2.0:1.5e-3=0.94`, or
/// `FIELD@X,Y:T=VALUE` (a body), e.g. `sxx@0.5,0.05:2e-3=-1e5`.
pub fn parse_target(text: &str) -> Result<Target, BadInput> {
    let bad = || {
        BadInput::new(format!(
            "--target {text}: write FIELD@X:T=VALUE on a bar, with FIELD one of {}, e.g. \
             damage@2.0:1.5e-3=0.94 (the damage at the particle nearest x = 2 m, at the first \
             step at or after 1.5 ms), or FIELD@X,Y:T=VALUE on a body, with FIELD one of {}",
            BAR_FIELDS.join(", "),
            BODY_FIELDS.join(", ")
        ))
    };
    let (field, rest) = text.split_once('@').ok_or_else(bad)?;
    let (place, value) = rest.split_once('=').ok_or_else(bad)?;
    let (x, t) = place.split_once(':').ok_or_else(bad)?;
    let num = |s: &str| {
        s.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(bad)
    };
    let field = field.trim().to_string();
    let (x, y) = match x.split_once(',') {
        Some((x, y)) if BODY_FIELDS.contains(&field.as_str()) => (num(x)?, Some(num(y)?)),
        None if BAR_FIELDS.contains(&field.as_str()) => (num(x)?, None),
        _ => return Err(bad()),
    };
    Ok(Target {
        field,
        x,
        y,
        t: num(t)?,
        value: num(value)?,
    })
}

/// Parses `KEY=LO:HI`.
pub fn parse_free(text: &str) -> Result<Free, BadInput> {
    let bad = || {
        BadInput::new(format!(
            "--free {text}: write KEY=LO:HI with LO < HI, e.g. material.fluidity=0.3:1.5"
        ))
    };
    let (key, range) = text.split_once('=').ok_or_else(bad)?;
    let (lo, hi) = range.split_once(':').ok_or_else(bad)?;
    let (lo, hi): (f64, f64) = (
        lo.trim().parse().map_err(|_| bad())?,
        hi.trim().parse().map_err(|_| bad())?,
    );
    if !(lo < hi && lo.is_finite() && hi.is_finite()) || key.trim().is_empty() {
        return Err(bad());
    }
    Ok(Free {
        key: key.trim().to_string(),
        lo,
        hi,
    })
}

/// The outcome of a fit.
#[derive(Debug, Clone, Serialize)]
pub struct FitResult {
    pub target: Target,
    pub free: Free,
    /// The fitted value of the free key.
    pub value: f64,
    /// The quantity reached with it.
    pub reached: f64,
    /// Whether the target was bracketed (a sign change was found).
    pub bracketed: bool,
    /// Whether the response jumps across the target at the fitted value.
    pub jump: bool,
    /// Runs made.
    pub runs: usize,
    /// The coarse samples: (free value, quantity).
    pub samples: Vec<(f64, f64)>,
}

impl Target {
    /// Its position in `D` dimensions.
    fn at<const D: usize>(&self) -> [f64; D] {
        std::array::from_fn(|a| {
            if a == 0 {
                self.x
            } else {
                self.y.unwrap_or(0.0)
            }
        })
    }
}

/// The quantity of `target` for the scenario with `key = value`.
pub fn evaluate(
    base: &ScenarioFile,
    free: &Free,
    value: f64,
    target: &Target,
) -> anyhow::Result<f64> {
    let file = base.clone_with_overrides(&[format!("{}={value:?}", free.key)])?;
    with_dimension!(&file.scenario, s => {
        let sim = Simulation::build(&s.probing(target.at(), target.t), &Checks::default())
            .map_err(|e| file.place(&e))?;
        let step = first_step_at_or_after(target.t, sim.plan().dt) as usize;
        let outcome = run(sim, |_, _| ControlFlow::Continue(()));
        if let End::Diverged(e) = outcome.end {
            return Err(RunFailed(format!("{} = {value}: {e}", free.key)).into());
        }
        let sample = &outcome.records.probes[step];
        field_value(sample, &target.field).ok_or_else(|| {
            BadInput::new(format!("--target: no field `{}` here", target.field)).into()
        })
    })
}

/// The coarse samples of the bracket, run in parallel before the bisection.
const SAMPLES: usize = 9;

/// Fits `free` so that `target` is reached.
pub fn fit(base: &ScenarioFile, target: &Target, free: &Free) -> anyhow::Result<FitResult> {
    let n = SAMPLES;
    let grid: Vec<f64> = (0..n)
        .map(|k| free.lo + (free.hi - free.lo) * k as f64 / (n - 1) as f64)
        .collect();
    let samples: Vec<(f64, f64)> = grid
        .par_iter()
        .map(|&p| evaluate(base, free, p, target).map(|q| (p, q)))
        .collect::<anyhow::Result<_>>()?;
    let mut runs = n;
    let residual = |q: f64| q - target.value;
    let Some(k) = samples.windows(2).position(|w| {
        residual(w[0].1).signum() != residual(w[1].1).signum() || residual(w[0].1) == 0.0
    }) else {
        let best = samples
            .iter()
            .copied()
            .min_by(|a, b| residual(a.1).abs().total_cmp(&residual(b.1).abs()))
            .unwrap_or((free.lo, f64::NAN));
        return Ok(FitResult {
            target: target.clone(),
            free: free.clone(),
            value: best.0,
            reached: best.1,
            bracketed: false,
            jump: false,
            runs,
            samples,
        });
    };
    let (mut a, mut b) = (samples[k], samples[k + 1]);
    let tolerance = 1e-6 * (free.hi - free.lo);
    while (b.0 - a.0).abs() > tolerance && residual(a.1) != 0.0 {
        let mid = 0.5 * (a.0 + b.0);
        let q = evaluate(base, free, mid, target)?;
        runs += 1;
        if residual(q).signum() == residual(a.1).signum() {
            a = (mid, q);
        } else {
            b = (mid, q);
        }
    }
    let best = if residual(a.1).abs() <= residual(b.1).abs() {
        a
    } else {
        b
    };
    // A jump: the two ends still differ by much more than the target's scale.
    let scale = target.value.abs().max(1e-12);
    let jump = (a.1 - b.1).abs() > 1e-3 * scale;
    Ok(FitResult {
        target: target.clone(),
        free: free.clone(),
        value: best.0,
        reached: best.1,
        bracketed: true,
        jump,
        runs,
        samples,
    })
}

pub fn fit_command(args: FitArgs) -> anyhow::Result<()> {
    let target = parse_target(&args.target)?;
    let free = parse_free(&args.free)?;
    let base =
        ScenarioFile::read(&args.scenario.scenario)?.with_overrides(&args.scenario.overrides)?;
    let body = base.scenario.dimension() > 1;
    if body != target.y.is_some() {
        let (kind, form) = if body {
            ("a body", "FIELD@X,Y:T=VALUE")
        } else {
            ("a bar", "FIELD@X:T=VALUE")
        };
        return Err(BadInput::new(format!(
            "--target {}: {} describes {kind}: write {form} (fields {})",
            args.target,
            args.scenario.scenario.display(),
            if body {
                BODY_FIELDS.join(", ")
            } else {
                BAR_FIELDS.join(", ")
            }
        ))
        .into());
    }
    with_dimension!(&base.scenario, s => fit_of(&args, &base, s, &target, &free))
}

/// [`fit_command`] on the scenario `s` of `base`.
fn fit_of<const D: usize>(
    args: &FitArgs,
    base: &ScenarioFile,
    s: &Scenario<D>,
    target: &Target,
    free: &Free,
) -> anyhow::Result<()>
where
    Dim<D>: Dimension<D>,
{
    let at = target.at::<D>();
    let inside = (0..D).all(|a| (0.0..=s.body.size[a]).contains(&at[a]));
    let domain: Vec<String> = s.body.size.iter().map(|l| format!("[0, {l}]")).collect();
    let domain = format!("{} m", domain.join(" x "));
    // The base scenario must be valid before any run, and its coarse samples
    // (run in parallel on the global pool) must fit in memory together.
    let at_once = rayon::current_num_threads().min(SAMPLES);
    let checks = checks(Default::default(), at_once);
    Simulation::build(s, &checks).map_err(|e| base.place(&e))?;
    // Checked here, where it can be blamed on --target, not on the file's
    // probes: the place must be in the scenario's domain, the time >= 0.
    if !inside || target.t < 0.0 {
        let place = target.y.map_or(format!("{} m", target.x), |y| {
            format!("({}, {y}) m", target.x)
        });
        return Err(BadInput::new(format!(
            "--target {}: the place must lie {}, in {domain} (got {place}), \
             and the time must be >= 0 (got {} s)",
            args.target,
            if D == 1 { "on the bar" } else { "in the body" },
            target.t,
        ))
        .into());
    }
    // And on a body, not in a hole.
    if let Err(InputError::Invalid { key, message }) =
        Simulation::build(&s.probing(at, target.t), &checks)
    {
        if key == "output.probes[0]" {
            return Err(BadInput::new(format!("--target {}: {message}", args.target)).into());
        }
    }
    let out = args
        .out
        .as_ref()
        .map(|d| OutputDir::prepare(d, args.force))
        .transpose()?;
    let result = fit(base, target, free)?;
    let place = target
        .y
        .map_or(format!("{}", target.x), |y| format!("{},{y}", target.x));
    say!(
        "{} = {:.6e} gives {}@{place}:{} = {:.6e} (target {:.6e}) after {} runs",
        free.key,
        result.value,
        target.field,
        target.t,
        result.reached,
        target.value,
        result.runs
    );
    for (p, q) in &result.samples {
        say!("  {} = {p:.6e}: {} = {q:.6e}", free.key, target.field);
    }
    if result.jump {
        say!("note: the response jumps across the target at this value: it is reached only to within the jump");
    }
    if let Some(out) = out {
        let fitted = base.clone_with_overrides(&[format!("{}={:?}", free.key, result.value)])?;
        out.write("scenario.toml", fitted.text.as_bytes())?;
        let mut json = serde_json::to_vec_pretty(&result)?;
        json.push(b'\n');
        out.write("fit.json", &json)?;
    }
    if !result.bracketed {
        return Err(RunFailed(format!(
            "no value of {} in [{}, {}] reaches {} = {}: the samples above range from the closest, {:.6e}",
            free.key, free.lo, free.hi, target.field, target.value, result.reached
        ))
        .into());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn targets_and_brackets_parse_and_bad_ones_are_refused() {
        let t = parse_target("damage@2.0:1.5e-3=0.94").unwrap();
        assert_eq!(
            (t.field.as_str(), t.x, t.t, t.value),
            ("damage", 2.0, 1.5e-3, 0.94)
        );
        let f = parse_free("material.fluidity=0.3:1.5").unwrap();
        assert_eq!(
            (f.key.as_str(), f.lo, f.hi),
            ("material.fluidity", 0.3, 1.5)
        );
        for bad in ["damage", "dmg@1:2=3", "damage@1=3", "damage@1:2=x"] {
            assert!(parse_target(bad).is_err(), "{bad}");
        }
        for bad in ["a=1", "a=2:1", "=1:2", "a=x:2"] {
            assert!(parse_free(bad).is_err(), "{bad}");
        }
    }
}
