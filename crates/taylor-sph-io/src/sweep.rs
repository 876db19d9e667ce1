//! The table of a sweep: the varied keys and their values, their cartesian
//! product, and the row of one run (status, dx, dt, C, steps, wall time, the
//! errors at each snapshot, the peak damage, the first failure, the energy
//! imbalance), for `tsph sweep` and `taylor_sph.sweep` alike.

use crate::runner::{End, Outcome};
use crate::BadInput;
use std::ops::ControlFlow;
use taylor_sph::dimension::{Dim, Dimension};
use taylor_sph::Scenario;

/// One varied key and its values, as TOML text.
#[derive(Debug, Clone, PartialEq)]
pub struct Vary {
    pub key: String,
    pub values: Vec<String>,
}

/// Parses `key=v1,v2,...` or `key=start:stop:step` (stop included).
pub fn parse_vary(text: &str) -> Result<Vary, BadInput> {
    let usage = || {
        BadInput::new(format!(
            "--vary {text}: write key=v1,v2,... or key=start:stop:step, e.g. --vary time.courant=0.1,0.6,1 \
             or --vary kernel.h_over_dx=0.3:1.25:0.05"
        ))
    };
    let (key, values) = text.split_once('=').ok_or_else(usage)?;
    let key = key.trim();
    if key.is_empty() {
        return Err(usage());
    }
    let values = values.trim();
    let parts: Vec<&str> = values.split(':').collect();
    let values: Vec<String> = if parts.len() == 3 {
        let num = |s: &str| s.trim().parse::<f64>().map_err(|_| usage());
        let (start, stop, step) = (num(parts[0])?, num(parts[1])?, num(parts[2])?);
        if !(step > 0.0 && stop >= start && start.is_finite() && stop.is_finite()) {
            return Err(BadInput::new(format!(
                "--vary {text}: the range needs start <= stop and a step > 0"
            )));
        }
        let count = ((stop - start) / step * (1.0 + 1e-9) + 1e-9).floor() as usize + 1;
        if count > 100_000 {
            return Err(BadInput::new(format!(
                "--vary {text}: {count} values; at most 100000"
            )));
        }
        (0..count)
            .map(|k| {
                // 12 significant digits: 0.1 + 2 * 0.05 prints as 0.2.
                let v: f64 = format!("{:.11e}", start + k as f64 * step)
                    .parse()
                    .unwrap_or(f64::NAN);
                format!("{v:?}")
            })
            .collect()
    } else if parts.len() == 1 {
        values
            .split(',')
            .map(|v| v.trim().to_string())
            .filter(|v| !v.is_empty())
            .collect()
    } else {
        return Err(usage());
    };
    if values.is_empty() {
        return Err(usage());
    }
    Ok(Vary {
        key: key.to_string(),
        values,
    })
}

/// The result of one run of a sweep.
pub struct Row {
    /// The varied values, as given.
    pub values: Vec<String>,
    /// `completed`, `diverged: ...`, `refused: ...` or `interrupted`.
    pub status: String,
    /// The numbers of [`numeric_columns`], `None` where missing.
    pub numbers: Vec<Option<f64>>,
}

/// The position of `steps` among the numeric columns.
pub const STEPS_COLUMN: usize = 3;

/// The numeric columns after the varied keys and `status`, for scenarios of
/// `d` dimensions (a body's first failure has a `y` too).
pub fn numeric_columns(snapshots: &[f64], d: usize) -> Vec<String> {
    let mut columns: Vec<String> = ["dx", "dt", "courant", "steps", "wall_seconds"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    for t in snapshots {
        columns.push(format!("l2_velocity_error@{t}"));
        columns.push(format!("energy_error@{t}"));
    }
    columns.extend(["peak_damage", "first_failure_t"].map(String::from));
    columns.extend(["x", "y"][..d].iter().map(|c| format!("first_failure_{c}")));
    columns.push("energy_imbalance".into());
    columns
}

/// Runs `scenario`, one of a sweep with the varied `values`, and reports it
/// under the columns of the base scenario's `snapshots`.
pub fn run_one<const D: usize>(
    scenario: &Scenario<D>,
    values: Vec<String>,
    allow_unstable: bool,
    snapshots: &[f64],
) -> Row
where
    Dim<D>: Dimension<D>,
{
    let columns = numeric_columns(snapshots, D).len();
    // A run that cannot fit in memory alone is refused like one the physics refuses.
    let checks = crate::runner::checks(crate::runner::stability(allow_unstable), 1);
    let sim = match taylor_sph::Simulation::build(scenario, &checks) {
        Ok(sim) => sim,
        Err(e) => {
            return Row {
                values,
                status: format!("refused: {e}"),
                numbers: vec![None; columns],
            }
        }
    };
    let Outcome {
        sim,
        records,
        end,
        wall_seconds,
    } = crate::runner::run(sim, |_, _| ControlFlow::Continue(()));
    let plan = *sim.plan();
    let status = match end {
        End::Completed => "completed".to_string(),
        End::Diverged(e) => format!("diverged: {e}"),
        End::Interrupted => "interrupted".to_string(),
    };
    let mut numbers = vec![
        Some(plan.dx),
        Some(plan.dt),
        Some(plan.courant),
        Some(sim.state().step as f64),
        Some(wall_seconds),
    ];
    for &t in snapshots {
        let snap = records.snapshots.iter().find(|s| s.requested == t);
        let errors = snap.and_then(|s| s.errors);
        numbers.push(errors.and_then(|e| e.l2_velocity));
        numbers.push(errors.and_then(|e| e.energy));
    }
    numbers.push(records.peak_damage.map(|p| p.value));
    numbers.push(records.first_failure.map(|f| f.t));
    for c in 0..D {
        numbers.push(records.first_failure.map(|f| f.position[c]));
    }
    numbers.push(Some(records.energy.relative_imbalance));
    Row {
        values,
        status,
        numbers,
    }
}

/// Every combination of the varied values, the last key varying fastest.
pub fn cartesian(varies: &[Vary]) -> Vec<Vec<String>> {
    let mut combos = vec![Vec::new()];
    for v in varies {
        combos = combos
            .into_iter()
            .flat_map(|c| {
                v.values.iter().map(move |value| {
                    let mut next = c.clone();
                    next.push(value.clone());
                    next
                })
            })
            .collect();
    }
    combos
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_include_their_stop_and_print_round_numbers() {
        let v = parse_vary("kernel.h_over_dx=0.3:0.5:0.05").unwrap();
        assert_eq!(v.key, "kernel.h_over_dx");
        assert_eq!(v.values, ["0.3", "0.35", "0.4", "0.45", "0.5"]);
        let v = parse_vary("time.courant = 0.1, 0.6,1").unwrap();
        assert_eq!(v.values, ["0.1", "0.6", "1"]);
    }

    #[test]
    fn malformed_variations_are_bad_input() {
        for bad in ["courant", "=1,2", "a=1:2", "a=2:1:0.5", "a=0:1:0", "a="] {
            assert!(parse_vary(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn the_product_varies_the_last_key_fastest() {
        let a = Vary {
            key: "a".into(),
            values: vec!["1".into(), "2".into()],
        };
        let b = Vary {
            key: "b".into(),
            values: vec!["x".into(), "y".into(), "z".into()],
        };
        let c = cartesian(&[a, b]);
        assert_eq!(c.len(), 6);
        assert_eq!(c[1], ["1", "y"]);
        assert_eq!(c[3], ["2", "x"]);
    }
}
