//! Load histories: prescribed functions of time.

use crate::formula::Formula;
use serde::{Deserialize, Serialize};

/// Relative tolerance within which a time counts as the instant of a jump.
const JUMP_TOLERANCE: f64 = 1e-9;

/// A prescribed function of time.
///
/// At the instant of a jump a history takes the mean of both sides (`NOTES.md`,
/// point 6, applied in time); within a relative 1e-9 of the jump counts as on it,
/// so that step times carrying round-off land on the jump.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "kebab-case", deny_unknown_fields)]
pub enum History {
    /// `value` at all times.
    Constant {
        /// The value.
        value: f64,
    },
    /// `amplitude` for 0 < t < `duration`, then 0: the paper's H(t0 - t).
    Pulse {
        /// The value during the pulse.
        amplitude: f64,
        /// Its length (s).
        duration: f64,
    },
    /// `amplitude * sin^4(pi t / duration)` on [0, `duration`], then 0: a C3 pulse
    /// for convergence studies.
    SmoothPulse {
        /// The peak value.
        amplitude: f64,
        /// Its length (s).
        duration: f64,
    },
    /// Piecewise linear through (`times[k]`, `values[k]`), constant beyond the ends.
    Table {
        /// The times (s), increasing.
        times: Vec<f64>,
        /// The values at those times.
        values: Vec<f64>,
    },
    /// A formula of t (s), in the syntax of [`crate::formula`].
    Expression {
        /// The formula.
        value: Formula,
    },
}

/// Samples of an expression history over [0, end] for its largest magnitude.
const EXPRESSION_SAMPLES: usize = 1000;

impl History {
    /// Zero at all times.
    pub fn zero() -> Self {
        History::Constant { value: 0.0 }
    }

    /// The value at time t, the mean of both sides at a jump.
    pub fn value(&self, t: f64) -> f64 {
        0.5 * (self.limit(t, Side::Before) + self.limit(t, Side::After))
    }

    /// The limit from after t (the value just after a jump at t).
    pub fn value_after(&self, t: f64) -> f64 {
        self.limit(t, Side::After)
    }

    /// The largest magnitude the history takes up to `end` (s); that of an
    /// expression from samples, 1000 over [0, end].
    pub fn max_abs(&self, end: f64) -> f64 {
        match self {
            History::Expression { value } => (0..=EXPRESSION_SAMPLES)
                .map(|k| {
                    value
                        .eval(&[("t", end * k as f64 / EXPRESSION_SAMPLES as f64)])
                        .abs()
                })
                .fold(0.0, f64::max),
            History::Constant { value } => value.abs(),
            History::Pulse { amplitude, .. } | History::SmoothPulse { amplitude, .. } => {
                amplitude.abs()
            }
            History::Table { values, .. } => values.iter().fold(0.0, |m, v| v.abs().max(m)),
        }
    }

    fn limit(&self, t: f64, side: Side) -> f64 {
        match *self {
            History::Constant { value } => value,
            History::Pulse {
                amplitude,
                duration,
            } => {
                let tol = JUMP_TOLERANCE * duration;
                let on = |jump: f64| (t - jump).abs() <= tol;
                let inside = if on(0.0) {
                    side == Side::After
                } else if on(duration) {
                    side == Side::Before
                } else {
                    t > 0.0 && t < duration
                };
                if inside {
                    amplitude
                } else {
                    0.0
                }
            }
            History::SmoothPulse {
                amplitude,
                duration,
            } => {
                if t <= 0.0 || t >= duration {
                    0.0
                } else {
                    amplitude * (std::f64::consts::PI * t / duration).sin().powi(4)
                }
            }
            History::Table {
                ref times,
                ref values,
            } => table_value(times, values, t),
            History::Expression { ref value } => value.eval(&[("t", t)]),
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Side {
    Before,
    After,
}

/// Piecewise-linear interpolation through sorted `times`, constant beyond them.
fn table_value(times: &[f64], values: &[f64], t: f64) -> f64 {
    let k = times.partition_point(|&tk| tk <= t);
    if k == 0 {
        return values[0];
    }
    if k == times.len() {
        return values[k - 1];
    }
    let (t0, t1) = (times[k - 1], times[k]);
    let s = (t - t0) / (t1 - t0);
    values[k - 1] + s * (values[k] - values[k - 1])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pulse_takes_the_mean_at_its_jumps_within_round_off() {
        let p = History::Pulse {
            amplitude: 2.0,
            duration: 2.5e-3,
        };
        assert_eq!(p.value(-1e-3), 0.0);
        assert_eq!(p.value(0.0), 1.0);
        assert_eq!(p.value(1e-3), 2.0);
        assert_eq!(p.value(25.0 * 1e-4), 1.0);
        assert_eq!(p.value(2.5e-3 * (1.0 + 1e-15)), 1.0);
        assert_eq!(p.value(2.6e-3), 0.0);
        assert_eq!(p.value_after(0.0), 2.0);
        assert_eq!(p.value_after(2.5e-3), 0.0);
    }

    #[test]
    fn smooth_pulse_is_sin4_and_vanishes_outside() {
        let p = History::SmoothPulse {
            amplitude: 3.0,
            duration: 2.0,
        };
        assert_eq!(p.value(0.0), 0.0);
        assert!((p.value(1.0) - 3.0).abs() < 1e-15);
        assert!((p.value(0.5) - 3.0 * 0.25).abs() < 1e-15);
        assert_eq!(p.value(2.5), 0.0);
    }

    #[test]
    fn table_interpolates_linearly_and_holds_its_end_values() {
        let t = History::Table {
            times: vec![0.0, 1.0, 3.0],
            values: vec![0.0, 2.0, -2.0],
        };
        assert_eq!(t.value(-1.0), 0.0);
        assert_eq!(t.value(0.5), 1.0);
        assert_eq!(t.value(1.0), 2.0);
        assert_eq!(t.value(2.0), 0.0);
        assert_eq!(t.value(9.0), -2.0);
        assert_eq!(t.max_abs(9.0), 2.0);
    }
}
