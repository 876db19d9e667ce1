//! Exact solutions: the linear elastic bar by characteristics (here), and a
//! body in uniaxial strain, row by row such a bar, of which the bar itself is
//! the case D = 1 (`uniaxial.rs`).
//!
//! With Z = rho c, the Riemann invariants z = sigma - Z v and w = sigma + Z v
//! travel to the right and to the left at speed c (eq. 7 with S = 0). Each is
//! traced back to the initial data or to an end of the bar, where the essential
//! condition turns the arriving invariant into the leaving one:
//!
//! * prescribed velocity g: z = w - 2 Z g at x = 0, w = z + 2 Z g at x = L;
//! * prescribed stress g:   z = 2 g - w at x = 0,   w = 2 g - z at x = L;
//!
//! as many times as there are reflections. Points on a jump take the mean of
//! both sides (`NOTES.md`, point 6): interval ends, the jumps of a history, and
//! the characteristics from the corners (x, t) = (0, 0) and (L, 0) where the
//! initial data and the end condition meet.

mod uniaxial;

pub use uniaxial::UniaxialStrainExact;

use crate::boundary::Condition;
use crate::dimension::{Dim, Dimension, Tensor};
use crate::scenario::Scenario;
use std::sync::Arc;

/// Relative tolerance (of the bar length) within which a characteristic counts as
/// leaving a corner of the space-time domain.
const CORNER_TOLERANCE: f64 = 1e-9;

/// An exact solution of the elastic balance laws in D dimensions.
pub trait Exact<const D: usize>: std::fmt::Debug + Send + Sync
where
    Dim<D>: Dimension<D>,
{
    /// The velocity (m/s) and the stress (Pa) at position x and time t >= 0.
    fn fields(&self, x: &[f64; D], t: f64) -> ([f64; D], Tensor<D>);
}

/// The exact solution of `s`, where it has one: a linear elastic body in
/// uniaxial strain along x ([`UniaxialStrainExact`]), the bar among them.
pub fn of<const D: usize>(s: &Scenario<D>) -> Option<Arc<dyn Exact<D>>>
where
    Dim<D>: Dimension<D>,
{
    UniaxialStrainExact::of(s).map(|e| Arc::new(e) as Arc<dyn Exact<D>>)
}

/// Relative tolerance (of the bar length) within which a point counts as on
/// the end of an interval.
const ON_END_TOLERANCE: f64 = 1e-9;

/// Stress and velocity on [`from`, `to`] of a bar; zero elsewhere.
#[derive(Debug, Clone, PartialEq)]
pub struct Interval {
    /// Start of the interval (m).
    pub from: f64,
    /// End of the interval (m).
    pub to: f64,
    /// Velocity on the interval (m/s).
    pub velocity: f64,
    /// Stress on the interval (Pa, tension positive).
    pub stress: f64,
}

/// The (stress, velocity) at x on a bar of `length`, from intervals that do
/// not overlap. A point on an interval end inside the bar takes the mean of
/// both sides (`NOTES.md`, point 6); the ends of the bar have a single side.
pub fn initial_state(intervals: &[Interval], length: f64, x: f64) -> (f64, f64) {
    let tol = ON_END_TOLERANCE * length;
    let on = |a: f64| (x - a).abs() <= tol;
    let mut state = (0.0, 0.0);
    for iv in intervals {
        let weight = if (on(iv.from) && iv.from > tol) || (on(iv.to) && iv.to < length - tol) {
            0.5
        } else if x >= iv.from - tol && x <= iv.to + tol {
            1.0
        } else {
            0.0
        };
        state.0 += weight * iv.stress;
        state.1 += weight * iv.velocity;
    }
    state
}

/// The exact solution of the linear elastic bar of section 4 of the paper.
#[derive(Debug, Clone, PartialEq)]
pub struct ElasticBarExact {
    length: f64,
    wave_speed: f64,
    impedance: f64,
    initial: Vec<Interval>,
    left: Condition,
    right: Condition,
}

/// Which invariant is being traced.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Invariant {
    /// z = sigma - Z v, right-running.
    Right,
    /// w = sigma + Z v, left-running.
    Left,
}

impl ElasticBarExact {
    /// The exact solution for a bar of `length` with wave speed c and impedance
    /// Z = rho c, initial intervals and end conditions (the velocity or the
    /// stress along the bar).
    pub fn new(
        length: f64,
        wave_speed: f64,
        impedance: f64,
        initial: Vec<Interval>,
        left: Condition,
        right: Condition,
    ) -> Self {
        Self {
            length,
            wave_speed,
            impedance,
            initial,
            left,
            right,
        }
    }

    /// Stress (Pa) and velocity (m/s) at position x and time t >= 0.
    pub fn state(&self, x: f64, t: f64) -> (f64, f64) {
        let z = self.trace(Invariant::Right, x, t);
        let w = self.trace(Invariant::Left, x, t);
        (0.5 * (z + w), 0.5 * (w - z) / self.impedance)
    }

    fn initial_invariants(&self, x: f64) -> (f64, f64) {
        let (sigma, v) = initial_state(&self.initial, self.length, x);
        (sigma - self.impedance * v, sigma + self.impedance * v)
    }

    /// The invariant leaving an end, from the one arriving there and the end's
    /// prescribed value g: leaving = sign * arriving + offset.
    fn reflect(&self, end: &Condition, at_left: bool, g: f64) -> (f64, f64) {
        let zg = 2.0 * self.impedance * g;
        match (matches!(end, Condition::Velocity(_)), at_left) {
            (true, true) => (1.0, -zg),
            (true, false) => (1.0, zg),
            (false, _) => (-1.0, 2.0 * g),
        }
    }

    /// The value of one invariant at (x, t): follows it back through any number of
    /// reflections, accumulating the linear maps of the ends, in a loop.
    fn trace(&self, invariant: Invariant, x: f64, t: f64) -> f64 {
        let (c, l) = (self.wave_speed, self.length);
        let tol = CORNER_TOLERANCE * l;
        let (mut kind, mut x, mut t) = (invariant, x, t);
        let (mut scale, mut offset) = (1.0, 0.0);
        loop {
            let (foot, end, at_left, wall) = match kind {
                Invariant::Right => (x - c * t, &self.left, true, 0.0),
                Invariant::Left => (x + c * t, &self.right, false, l),
            };
            let pick = |(z, w): (f64, f64)| if at_left { z } else { w };
            let distance = if at_left { foot } else { l - foot };
            if distance > tol {
                return offset + scale * pick(self.initial_invariants(foot));
            }
            if distance >= -tol {
                // From the corner: the mean of the initial data and of the end
                // condition applied just after t = 0 to the initial data there.
                let (z0, w0) = self.initial_invariants(wall);
                let (arriving, from_initial) = if at_left { (w0, z0) } else { (z0, w0) };
                let (s, o) = self.reflect(end, at_left, end.history().value_after(0.0));
                return offset + scale * 0.5 * (from_initial + s * arriving + o);
            }
            let tau = t - (x - wall).abs() / c;
            let (s, o) = self.reflect(end, at_left, end.history().value(tau));
            offset += scale * o;
            scale *= s;
            kind = match kind {
                Invariant::Right => Invariant::Left,
                Invariant::Left => Invariant::Right,
            };
            x = wall;
            t = tau;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::boundary::History;

    /// Section 4.2: c = 200 m/s, Z = 4e5 Pa s/m, a 1 m/s pulse of 2.5 ms into a
    /// bar of 1 m fixed at x = L.
    fn stability_bar() -> ElasticBarExact {
        ElasticBarExact::new(
            1.0,
            200.0,
            4e5,
            vec![],
            Condition::Velocity(History::Pulse {
                amplitude: 1.0,
                duration: 2.5e-3,
            }),
            Condition::Velocity(History::zero()),
        )
    }

    #[test]
    fn incoming_pulse_keeps_its_amplitude_before_the_reflection() {
        let e = stability_bar();
        // At t = 2 ms the front is at 0.4 m.
        assert_eq!(e.state(0.2, 2e-3), (-4e5, 1.0));
        assert_eq!(e.state(0.6, 2e-3), (0.0, 0.0));
        assert_eq!(e.state(0.4, 2e-3), (-2e5, 0.5));
    }

    #[test]
    fn stress_doubles_at_the_fixed_end_and_velocity_reverses_after_reflection() {
        let e = stability_bar();
        // The pulse occupies [0.5, 1] at 5 ms; it reflects at 1 m from 5 ms on.
        let (sigma, v) = e.state(1.0, 6e-3);
        assert!((sigma + 8e5).abs() < 1e-9 && v.abs() < 1e-15);
        // At 7.5 ms the reflected part occupies [0.5, 1] and moves left with v = -1.
        let (sigma, v) = e.state(0.8, 7.5e-3);
        assert!((sigma + 4e5).abs() < 1e-9 && (v + 1.0).abs() < 1e-15);
    }

    #[test]
    fn free_end_reflects_tension_as_compression_many_times() {
        // A bar free at both ends carrying a right-running tension pulse: after
        // each crossing it comes back with the opposite sign; after two, as it was.
        let z = 1.0;
        let e = ElasticBarExact::new(
            1.0,
            1.0,
            z,
            vec![Interval {
                from: 0.1,
                to: 0.3,
                velocity: -1.0,
                stress: 1.0,
            }],
            Condition::Stress(History::zero()),
            Condition::Stress(History::zero()),
        );
        for k in 0..50 {
            let t = 2.0 * k as f64;
            assert_eq!(e.state(0.2, t), (1.0, -1.0), "after {k} round trips");
        }
        // After one reflection at x = L (t = 1.6 the pulse is centred at 0.2 moving left).
        let (sigma, _) = e.state(0.2, 1.6);
        assert!((sigma + 1.0).abs() < 1e-12);
    }
}
