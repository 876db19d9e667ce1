//! Test problems of the paper that carry exact solutions, shared by the tests,
//! the benchmarks, the examples and the shipped scenario files.

use crate::boundary::{Boundary, History};
use crate::initial::Interval;
use crate::material::{Elastic, Material};
use crate::operators::Interpolation;
use crate::scenario::{BarSpec, KernelSpec, OutputSpec, Scenario, TimeSpec};

/// Section 4.2: a 1 m bar (rho = 2000 kg/m^3, E = 8e7 Pa, c = 200 m/s) loaded at
/// x = 0 by a 1 m/s velocity pulse of 2.5 ms and fixed at x = L; 51 real
/// particles, dt = 1e-4 s (C = 1), h/dx = 1.5.
pub fn stability_bar() -> Scenario {
    Scenario {
        name: Some("stability-bar".into()),
        bar: BarSpec {
            length: 1.0,
            particles: 51,
        },
        kernel: KernelSpec {
            h_over_dx: 1.5,
            interpolation: Interpolation::Shepard,
        },
        material: Material::Elastic(Elastic {
            density: 2000.0,
            young_modulus: 8.0e7,
        }),
        time: TimeSpec {
            courant: Some(1.0),
            dt: None,
            end: 7.5e-3,
        },
        initial: vec![],
        left: Boundary::Velocity {
            history: History::Pulse {
                amplitude: 1.0,
                duration: 2.5e-3,
            },
        },
        right: Boundary::Fixed,
        output: OutputSpec {
            probes: vec![0.5, 1.0],
            snapshots: vec![2.0e-3, 4.0e-3, 6.0e-3, 7.5e-3],
        },
    }
}

/// Section 4.1, Dyka's bar, with `NOTES.md` point 5: a steel bar of 0.1333 m
/// (rho = 7833 kg/m^3, E = 2e11 Pa, c = 5053 m/s) carrying a right-running
/// tension pulse, v = -5 m/s and sigma = |v| sqrt(rho E) = 1.979e8 Pa on
/// x <= 0.033325 m, free at x = 0 and fixed at x = L; 41 real particles, C = 1,
/// h/dx = 0.6 (nearest-neighbour stencils).
pub fn dyka_bar() -> Scenario {
    let (density, young_modulus) = (7833.0, 2.0e11);
    let amplitude = 5.0 * f64::sqrt(density * young_modulus);
    Scenario {
        name: Some("dyka-bar".into()),
        bar: BarSpec {
            length: 0.1333,
            particles: 41,
        },
        kernel: KernelSpec {
            h_over_dx: 0.6,
            interpolation: Interpolation::Shepard,
        },
        material: Material::Elastic(Elastic {
            density,
            young_modulus,
        }),
        time: TimeSpec {
            courant: Some(1.0),
            dt: None,
            end: 1.0e-4,
        },
        initial: vec![Interval {
            from: 0.0,
            to: 0.033325,
            velocity: -5.0,
            stress: amplitude,
        }],
        left: Boundary::Free,
        right: Boundary::Fixed,
        output: OutputSpec {
            probes: vec![1.6662e-2],
            snapshots: vec![1.0e-5, 3.0e-5, 6.0e-5, 1.0e-4],
        },
    }
}

/// A smooth velocity pulse, `sin^4(pi t / 4 ms)` m/s, entering the section 4.2
/// bar at x = 0: 0.8 m long, it lies on [0.1, 0.9] m at 4.5 ms, before any
/// reflection; it reflects at the fixed end x = L (from 5 ms) and at x = 0, fixed
/// once the pulse is over (from 10 ms), and lies on [0.1, 0.9] m again at 14.5 ms,
/// moving right. For convergence studies: the solution is C3.
pub fn smooth_pulse_bar(particles: usize, h_over_dx: f64, courant: f64) -> Scenario {
    Scenario {
        name: Some("smooth-pulse-bar".into()),
        bar: BarSpec {
            length: 1.0,
            particles,
        },
        kernel: KernelSpec {
            h_over_dx,
            interpolation: Interpolation::Shepard,
        },
        material: Material::Elastic(Elastic {
            density: 2000.0,
            young_modulus: 8.0e7,
        }),
        time: TimeSpec {
            courant: Some(courant),
            dt: None,
            end: 14.5e-3,
        },
        initial: vec![],
        left: Boundary::Velocity {
            history: History::SmoothPulse {
                amplitude: 1.0,
                duration: 4.0e-3,
            },
        },
        right: Boundary::Fixed,
        output: OutputSpec {
            probes: vec![0.5],
            snapshots: vec![4.5e-3, 14.5e-3],
        },
    }
}
