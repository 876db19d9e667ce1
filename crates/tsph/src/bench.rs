//! `tsph bench`: real-particle steps per second of the elastic and the damage
//! bar over a range of sizes, smoothing lengths and thread counts, and the
//! resident memory per real particle.

use crate::cli::BenchArgs;
use serde::Serialize;
use std::time::Instant;
use taylor_sph::problems::{damage_bar, smooth_pulse_bar};
use taylor_sph::{Scenario, Simulation};

/// One measurement.
#[derive(Debug, Clone, Serialize)]
pub struct Measurement {
    pub case: &'static str,
    pub particles: usize,
    pub h_over_dx: f64,
    pub threads: usize,
    pub steps: u64,
    pub build_seconds: f64,
    pub step_seconds: f64,
    pub particle_steps_per_second: f64,
    /// Resident memory added by the simulation, per real particle (Linux only).
    pub bytes_per_particle: Option<f64>,
}

/// Resident memory of this process in bytes (Linux: /proc/self/statm).
fn resident_bytes() -> Option<f64> {
    let statm = std::fs::read_to_string("/proc/self/statm").ok()?;
    let pages: f64 = statm.split_whitespace().nth(1)?.parse().ok()?;
    Some(pages * 4096.0)
}

fn scenario(case: &str, particles: usize, h_over_dx: f64) -> Scenario {
    let mut s = if case == "elastic" {
        smooth_pulse_bar(particles, h_over_dx, 1.0)
    } else {
        damage_bar()
    };
    s.bar.particles = particles;
    s.kernel.h_over_dx = h_over_dx;
    s.output = Default::default();
    s
}

fn measure(
    case: &'static str,
    particles: usize,
    h_over_dx: f64,
    threads: usize,
    steps: u64,
) -> anyhow::Result<Measurement> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()?;
    pool.install(|| {
        let before = resident_bytes();
        let start = Instant::now();
        let mut sim = Simulation::new(&scenario(case, particles, h_over_dx), false)
            .map_err(|e| anyhow::anyhow!("{case}, {particles} particles: {e}"))?;
        let build_seconds = start.elapsed().as_secs_f64();
        sim.step()?;
        let after = resident_bytes();
        let start = Instant::now();
        for _ in 0..steps {
            sim.step()?;
        }
        let step_seconds = start.elapsed().as_secs_f64();
        Ok(Measurement {
            case,
            particles,
            h_over_dx,
            threads,
            steps,
            build_seconds,
            step_seconds,
            particle_steps_per_second: (particles as f64 * steps as f64) / step_seconds,
            bytes_per_particle: before
                .zip(after)
                .map(|(b, a)| (a - b).max(0.0) / particles as f64),
        })
    })
}

pub fn bench(args: BenchArgs) -> anyhow::Result<()> {
    let mut sizes = Vec::new();
    let mut n = 1_000usize;
    while n <= args.max_particles {
        sizes.push(n + 1);
        n *= 10;
    }
    let mut results = Vec::new();
    // Largest first, so that the memory of a bar is measured on a fresh heap.
    for &particles in sizes.iter().rev() {
        for case in ["elastic", "damage"] {
            for h_over_dx in [0.6, 1.0] {
                for threads in [1, 2] {
                    // About 3e7 particle-steps per measurement, at least 5 steps.
                    let steps = args
                        .steps
                        .unwrap_or(((3e7 / particles as f64) as u64).clamp(5, 20_000));
                    let m = measure(case, particles, h_over_dx, threads, steps)?;
                    if !args.json {
                        say!(
                            "{:8} N = {:>9}  h/dx = {:.1}  {} thread{}  {:>10.3e} particle-steps/s  build {:.3} s{}",
                            case,
                            particles,
                            h_over_dx,
                            threads,
                            if threads == 1 { " " } else { "s" },
                            m.particle_steps_per_second,
                            m.build_seconds,
                            m.bytes_per_particle.map(|b| format!("  {b:.0} B/particle")).unwrap_or_default()
                        );
                    }
                    results.push(m);
                }
            }
        }
    }
    if args.json {
        say!("{}", serde_json::to_string_pretty(&results)?);
    }
    Ok(())
}
