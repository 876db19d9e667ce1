//! `tsph bench`: the memory bandwidth of the machine (a STREAM-like triad), the
//! time of the paper's section 4.3 run, and real-particle steps per second of
//! the elastic and the damage bar over a range of sizes, smoothing lengths and
//! thread counts, with the resident memory per real particle.

use crate::args::at_least;
use crate::figures::plot::{Figure, Panel, Series, Stroke};
use clap::Args;
use rayon::prelude::*;
use serde::Serialize;
use std::path::PathBuf;
use std::time::{Duration, Instant};
use taylor_sph::dimension::{Dim, Dimension};
use taylor_sph::material::Material;
use taylor_sph::parallel::{with_workers_awake_if, Waiting};
use taylor_sph::problems::{
    damage_bar, flowing_plane_square, flowing_solid_cube, interval, plane_square,
    resting_plate_material, smooth_pulse_bar, solid_cube,
};
use taylor_sph::{Scenario, Simulation};
use taylor_sph_io::BadInput;

#[derive(Debug, Args)]
pub struct BenchArgs {
    /// The largest bar measured (real particles; at least 1000, the smallest bar).
    #[arg(long, default_value_t = 10_000_000, value_parser = at_least(1000))]
    pub max_particles: usize,
    /// Steps per timed repetition (default: about 3e7 particle-steps, at least 5).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    pub steps: Option<u64>,
    /// Timed repetitions per bar; the median is reported (section 4.3 and the
    /// triad take five times as many).
    #[arg(long, default_value_t = 3, value_parser = at_least(1))]
    pub repeat: usize,
    /// Elements per array of the triad (three arrays of doubles).
    #[arg(long, default_value_t = 1 << 25, value_parser = at_least(1))]
    pub triad_elements: usize,
    /// Also draw the time per particle-step against N into this directory
    /// (bench_scaling.svg and .png).
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    /// Print the measurements as JSON.
    #[arg(long)]
    pub json: bool,
    /// Keep the idle workers spinning through the steps, as `tsph run
    /// --spin` does (they sleep by default).
    #[arg(long)]
    pub spin: bool,
    /// Measure only these rows (repeatable; default all): the elastic, damage
    /// and flowing bars, and the elastic, damaging (at rest) and flowing
    /// plane-strain bodies and solids.
    #[arg(long = "case", value_parser = ["elastic", "damage", "flowing", "plane", "plane-damage", "plane-flowing", "solid", "solid-damage", "solid-flowing"])]
    pub cases: Vec<String>,
}

/// The least time of a bar's warm-up steps before its timed repetitions.
const WARM_UP: Duration = Duration::from_millis(500);

/// Everything `tsph bench` measures.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    pub triad: Vec<Triad>,
    pub section_4_3: Section43,
    pub bars: Vec<Measurement>,
}

/// The triad a = b + s c over arrays far larger than the caches.
#[derive(Debug, Clone, Serialize)]
pub struct Triad {
    pub threads: usize,
    /// Elements per array.
    pub elements: usize,
    /// Bytes per second, counting 24 bytes per element as STREAM does (the
    /// write-allocate of `a` not counted); the best of the passes.
    pub bytes_per_second: f64,
}

/// The paper's section 4.3 run (`problems::damage_bar`), on one thread.
#[derive(Debug, Clone, Serialize)]
pub struct Section43 {
    pub particles: usize,
    pub steps: u64,
    /// Median time of the steps alone (s).
    pub solver_seconds: f64,
    /// Median time of the whole run: building the bar, the steps, and the records
    /// (probes at every step, snapshots, peak damage, energy account) (s).
    pub run_seconds: f64,
}

/// One bar measurement.
#[derive(Debug, Clone, Serialize)]
pub struct Measurement {
    pub case: &'static str,
    pub particles: usize,
    pub h_over_dx: f64,
    pub threads: usize,
    /// Steps per timed repetition.
    pub steps: u64,
    pub build_seconds: f64,
    /// Median time of a repetition (s).
    pub step_seconds: f64,
    /// Real-particle steps per second of the median repetition.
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

fn median(mut xs: Vec<f64>) -> f64 {
    xs.sort_by(f64::total_cmp);
    xs[xs.len() / 2]
}

fn pool(threads: usize) -> anyhow::Result<rayon::ThreadPool> {
    Ok(rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()?)
}

/// The triad on `threads` threads over arrays of `elements` doubles.
fn triad(elements: usize, threads: usize, passes: usize) -> anyhow::Result<Triad> {
    let best = pool(threads)?.install(|| {
        let b = vec![1.0f64; elements];
        let c = vec![2.0f64; elements];
        let mut a = vec![0.0f64; elements];
        let chunk = 1 << 14;
        let mut best = f64::INFINITY;
        for pass in 0..passes {
            let s = 3.0 + pass as f64;
            let start = Instant::now();
            a.par_chunks_mut(chunk)
                .zip(b.par_chunks(chunk))
                .zip(c.par_chunks(chunk))
                .for_each(|((a, b), c)| {
                    for ((a, b), c) in a.iter_mut().zip(b).zip(c) {
                        *a = b + s * c;
                    }
                });
            best = best.min(start.elapsed().as_secs_f64());
        }
        std::hint::black_box(&a);
        best
    });
    Ok(Triad {
        threads,
        elements,
        bytes_per_second: 24.0 * elements as f64 / best,
    })
}

/// Section 4.3 on one thread, `repeat` times.
fn section_4_3(repeat: usize) -> anyhow::Result<Section43> {
    let s = damage_bar();
    pool(1)?.install(|| {
        let (mut solver, mut run) = (Vec::new(), Vec::new());
        let mut steps = 0;
        for _ in 0..repeat {
            let mut sim = Simulation::try_from(&s)?;
            steps = sim.plan().steps;
            let start = Instant::now();
            for _ in 0..steps {
                sim.step()?;
            }
            solver.push(start.elapsed().as_secs_f64());
            let start = Instant::now();
            let mut sim = Simulation::try_from(&s)?;
            std::hint::black_box(sim.run(|_, _| {}).map_err(|f| f.error)?);
            run.push(start.elapsed().as_secs_f64());
        }
        Ok(Section43 {
            particles: s.body.particles[0],
            steps,
            solver_seconds: median(solver),
            run_seconds: median(run),
        })
    })
}

/// The bars measured: the elastic smooth pulse bar, the damage bar of section 4.3
/// (at rest but where the wave has come, as a run of it mostly is), and that
/// bar flowing and damaging at every particle (κ0 = 0 and a stress of -15 MPa
/// everywhere, past the yield stress of 10 MPa: the model at every point).
const CASES: [&str; 3] = ["elastic", "damage", "flowing"];

fn scenario(case: &str, particles: usize, h_over_dx: f64) -> Scenario<1> {
    let mut s = if case == "elastic" {
        smooth_pulse_bar(particles, h_over_dx, 1.0)
    } else {
        damage_bar()
    };
    if case == "flowing" {
        if let Material::ViscoplasticDamage(m) = &mut s.material {
            m.damage_threshold = 0.0;
        }
        s.initial = vec![interval(0.0, s.body.size[0], 0.0, -1.5e7)];
    }
    s.body.particles = [particles];
    s.kernel.h_over_dx = h_over_dx;
    s.output = Default::default();
    s
}

/// The bodies of the plane rows, each a square of about `particles` real
/// particles (side² for the side nearest sqrt(particles)) in plane strain at
/// C = 0.9 and h/dx = 0.6: `plane`, the elastic body pushed on its left edge,
/// rollers below and above, free on the right (`problems::plane_square`);
/// `plane-damage`, the same body of the damaging plate's material with its
/// yield stress raised so that no point yields
/// (`problems::resting_plate_material`), at rest; `plane-flowing`, that body
/// with the plate's material, κ0 = 0, σxx = -15 MPa everywhere, past the
/// yield stress, and a roller for its right edge, so that the model runs at
/// every point (`problems::flowing_plane_square`).
const PLANE_CASES: [&str; 3] = ["plane", "plane-damage", "plane-flowing"];

fn plane_scenario(case: &str, particles: usize) -> Scenario<2> {
    let side = ((particles as f64).sqrt().round() as usize).max(2);
    match case {
        "plane" => plane_square(side),
        "plane-damage" => {
            let mut s = plane_square(side);
            s.material = resting_plate_material();
            s
        }
        _ => flowing_plane_square(side),
    }
}

/// The solids of the solid rows, cubes of `side` particles along each axis
/// in 3D at C = 0.9 and h/dx = 0.6, the plane rows' bodies one dimension up:
/// `solid`, the elastic cube pushed on its left face, rollers on the four
/// faces along x, free on the right (`problems::solid_cube`); `solid-damage`,
/// that cube of the damaging plate's material at rest (its yield stress
/// raised as in `plane-damage`); `solid-flowing`, the cube flowing and
/// damaging at every point (`problems::flowing_solid_cube`).
const SOLID_CASES: [&str; 3] = ["solid", "solid-damage", "solid-flowing"];

/// The side of the solid row of about `particles` real particles: the cube
/// of `particles - 1` cells' worth, one more particle than its cube root,
/// so that the row of 1e6 is the 101 x 101 x 101 body of
/// `docs/performance.md`.
fn solid_side(particles: usize) -> usize {
    ((particles.saturating_sub(1) as f64).cbrt().round() as usize + 1).max(2)
}

fn solid_scenario(case: &str, side: usize) -> Scenario<3> {
    match case {
        "solid" => solid_cube(side),
        "solid-damage" => {
            let mut s = solid_cube(side);
            s.material = resting_plate_material();
            s
        }
        _ => flowing_solid_cube(side),
    }
}

/// One body: built, warmed up, then `repeat` timed repetitions of `steps`
/// steps.
fn measure<const D: usize>(
    (case, particles, h_over_dx, threads): (&'static str, usize, f64, usize),
    (steps, repeat, waiting): (u64, usize, Waiting),
    build: impl FnOnce() -> Result<Simulation<D>, taylor_sph::scenario::InputError> + Send,
) -> anyhow::Result<Measurement>
where
    Dim<D>: Dimension<D>,
{
    pool(threads)?.install(|| {
        let before = resident_bytes();
        let start = Instant::now();
        let mut sim = build().map_err(|e| anyhow::anyhow!("{case}, {particles} particles: {e}"))?;
        sim.set_waiting(waiting);
        let particles = sim.state().len();
        let build_seconds = start.elapsed().as_secs_f64();
        // As a run does it (`Simulation::run_until`): where they spin, the
        // other workers stay awake through the steps of a long body.
        let awake = sim.steps_in_parallel() && waiting == Waiting::Spin;
        // The warm-up: a tenth of the steps, and at least WARM_UP, which the
        // first steps on two threads need to reach their pace on this machine
        // (`docs/performance.md`).
        with_workers_awake_if(awake, || -> anyhow::Result<()> {
            let start = Instant::now();
            let mut taken = 0;
            while taken < (steps / 10).max(2) || start.elapsed() < WARM_UP {
                sim.step()?;
                taken += 1;
            }
            Ok(())
        })?;
        let after = resident_bytes();
        let mut times = Vec::new();
        for _ in 0..repeat {
            times.push(with_workers_awake_if(awake, || -> anyhow::Result<f64> {
                let start = Instant::now();
                for _ in 0..steps {
                    sim.step()?;
                }
                Ok(start.elapsed().as_secs_f64())
            })?);
        }
        let step_seconds = median(times);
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

/// Nanoseconds per real-particle step against log10 N, one panel per bar and
/// per plane-strain body.
fn scaling_figure(bars: &[Measurement]) -> Figure {
    let panels = CASES
        .iter()
        .chain(&PLANE_CASES)
        .chain(&SOLID_CASES)
        .map(|&case| {
            let mut series = Vec::new();
            for h_over_dx in [0.6, 1.0] {
                for threads in [1, 2] {
                    let mut points: Vec<(f64, f64)> = bars
                        .iter()
                        .filter(|m| {
                            m.case == case && m.h_over_dx == h_over_dx && m.threads == threads
                        })
                        .map(|m| {
                            (
                                (m.particles as f64).log10(),
                                1e9 / m.particle_steps_per_second,
                            )
                        })
                        .collect();
                    points.sort_by(|a, b| a.0.total_cmp(&b.0));
                    if points.is_empty() {
                        continue;
                    }
                    series.push(Series {
                        label: format!("h/dx = {h_over_dx}, {threads} thread(s)"),
                        points,
                        stroke: Stroke::Points,
                        colour: None,
                    });
                }
            }
            Panel {
                title: if case == "plane" {
                    "plane-strain body: time per real-particle step".into()
                } else if let Some(kind) = case.strip_prefix("plane-") {
                    format!("{kind} plane-strain body: time per real-particle step")
                } else {
                    format!("{case} bar: time per real-particle step")
                },
                x_label: "log10 N (real particles)".into(),
                y_label: "ns per particle-step".into(),
                series,
                log_y: false,
                y_limits: None,
            }
        })
        .collect();
    Figure { panels }
}

/// One line of the report, unless it goes out as JSON.
fn report(m: &Measurement, json: bool) -> anyhow::Result<()> {
    if json {
        return Ok(());
    }
    say!(
        "{:8} N = {:>9}  h/dx = {:.1}  {} thread{}  {:>10.3e} particle-steps/s  build {:.3} s{}",
        m.case,
        m.particles,
        m.h_over_dx,
        m.threads,
        if m.threads == 1 { " " } else { "s" },
        m.particle_steps_per_second,
        m.build_seconds,
        m.bytes_per_particle
            .map(|b| format!("  {b:.0} B/particle"))
            .unwrap_or_default()
    );
    Ok(())
}

pub fn bench(args: BenchArgs) -> anyhow::Result<()> {
    let mut sizes = Vec::new();
    let mut n = 1_000usize;
    while n <= args.max_particles {
        sizes.push(n + 1);
        n *= 10;
    }
    // The largest bar must fit in memory, before anything is measured.
    if let Some(&largest) = sizes.last() {
        taylor_sph_io::runner::checks(Default::default(), 1)
            .plan(&scenario("damage", largest, 1.0))
            .map_err(|e| BadInput::new(format!("--max-particles {}: {e}", args.max_particles)))?;
    }
    let triads = triads(&args)?;
    let section = section_4_3(5 * args.repeat)?;
    if !args.json {
        say!(
            "section 4.3  {} particles, {} steps, 1 thread:  solver {:.3} ms, whole run with records {:.3} ms",
            section.particles,
            section.steps,
            1e3 * section.solver_seconds,
            1e3 * section.run_seconds
        );
    }
    let mut bars = bar_rows(&args, &sizes)?;
    bars.extend(body_rows(&args, &sizes, PLANE_CASES, |case, n| {
        plane_scenario(case, n - 1)
    })?);
    bars.extend(body_rows(&args, &sizes, SOLID_CASES, |case, n| {
        solid_scenario(case, solid_side(n))
    })?);
    if let Some(dir) = &args.plot {
        std::fs::create_dir_all(dir)
            .map_err(|e| anyhow::anyhow!("cannot create {}: {e}", dir.display()))?;
        scaling_figure(&bars).write(dir, "bench_scaling")?;
        if !args.json {
            say!("wrote {}", dir.join("bench_scaling.png").display());
        }
    }
    if args.json {
        let report = Report {
            triad: triads,
            section_4_3: section,
            bars,
        };
        say!("{}", serde_json::to_string_pretty(&report)?);
    }
    Ok(())
}

/// The memory bandwidth of the triad on one thread and on two.
fn triads(args: &BenchArgs) -> anyhow::Result<Vec<Triad>> {
    let mut triads = Vec::new();
    for threads in [1, 2] {
        let t = triad(args.triad_elements, threads, 5 * args.repeat)?;
        if !args.json {
            say!(
                "triad    {:>9} elements  {} thread{}  {:>8.2} GB/s",
                t.elements,
                threads,
                if threads == 1 { " " } else { "s" },
                t.bytes_per_second / 1e9
            );
        }
        triads.push(t);
    }
    Ok(triads)
}

/// Whether the case `case` is asked for (`--case`; every case if none).
fn wanted(args: &BenchArgs, case: &str) -> bool {
    args.cases.is_empty() || args.cases.iter().any(|c| c == case)
}

/// The steps of a row of `particles`: about 3e7 particle-steps per
/// repetition, from 5 to 20000, unless `--steps`.
fn steps_of(args: &BenchArgs, particles: usize) -> u64 {
    args.steps
        .unwrap_or(((3e7 / particles as f64) as u64).clamp(5, 20_000))
}

/// The bars' rows: every case of `sizes`, both kernel widths, one thread and
/// two; largest first, so that the memory of a bar is measured on a fresh
/// heap.
fn bar_rows(args: &BenchArgs, sizes: &[usize]) -> anyhow::Result<Vec<Measurement>> {
    let waiting = crate::args::waiting(args.spin);
    let mut rows = Vec::new();
    for &particles in sizes.iter().rev() {
        for case in CASES.into_iter().filter(|&c| wanted(args, c)) {
            for h_over_dx in [0.6, 1.0] {
                for threads in [1, 2] {
                    let m = measure(
                        (case, particles, h_over_dx, threads),
                        (steps_of(args, particles), args.repeat, waiting),
                        || Simulation::try_from(&scenario(case, particles, h_over_dx)),
                    )?;
                    report(&m, args.json)?;
                    rows.push(m);
                }
            }
        }
    }
    Ok(rows)
}

/// The rows of the bodies of `cases` (the plane-strain squares or the
/// solids), from 1e4 real particles up: `body(case, N)` the body of the row
/// of about N real particles.
fn body_rows<const D: usize>(
    args: &BenchArgs,
    sizes: &[usize],
    cases: [&'static str; 3],
    body: impl Fn(&str, usize) -> Scenario<D>,
) -> anyhow::Result<Vec<Measurement>>
where
    Dim<D>: Dimension<D>,
{
    let waiting = crate::args::waiting(args.spin);
    let mut rows = Vec::new();
    for &particles in sizes.iter().rev().filter(|&&n| n > 10_000) {
        for case in cases.into_iter().filter(|&c| wanted(args, c)) {
            for threads in [1, 2] {
                let body = body(case, particles);
                let n = body.body.particles.iter().product();
                let steps = (steps_of(args, n), args.repeat, waiting);
                let m = measure((case, n, 0.6, threads), steps, || {
                    Simulation::try_from(&body)
                })?;
                report(&m, args.json)?;
                rows.push(m);
            }
        }
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The flowing bar is what its name says: after one step every particle
    /// has flowed (κ > 0) and damaged (D > 0), and none has failed, so that
    /// the model runs at every point of every step measured.
    #[test]
    fn the_flowing_bar_flows_and_damages_at_every_particle() {
        let mut sim = Simulation::try_from(&scenario("flowing", 1001, 1.0)).unwrap();
        sim.step().unwrap();
        let state = sim.state();
        assert!(state.kappa().iter().all(|&k| k > 0.0));
        assert!(state.damage().iter().all(|&d| d > 0.0));
        assert!(state.failed().iter().all(|&f| !f));
    }

    /// The damaging body stays at rest through as many steps as its row takes
    /// at N = 1e4, the row of the most steps: a warm-up and three repetitions
    /// of 3000 steps, 12000 in all with a warm-up as long as a repetition
    /// (0.5 s takes fewer here). κ never decreases, so κ = 0 at the end says
    /// that no point ever flowed. With the plate's yield stress it fails: the
    /// body yields within the first 3000 steps.
    #[test]
    fn the_resting_body_stays_at_rest_for_as_long_as_a_row_runs() {
        let mut resting = Simulation::try_from(&plane_scenario("plane-damage", 10_000)).unwrap();
        for _ in 0..4 * 3000 {
            resting.step().unwrap();
        }
        let state = resting.state();
        assert!(state.kappa().iter().all(|&k| k == 0.0));
        assert!(state.damage().iter().all(|&d| d == 0.0));
        assert!(state.velocity()[0].iter().any(|&v| v != 0.0));
    }

    /// The solid rows are the cubes of 47 and 101 particles along each axis
    /// for the sizes 1e5 + 1 and 1e6 + 1; the flowing cube flows and damages
    /// at every particle, faces, edges and corners included, and the resting
    /// one stays at rest for as many steps as its row of 1e5 takes (a
    /// warm-up and three repetitions of 300 steps).
    #[test]
    fn the_solid_rows_are_the_cubes_they_name_at_rest_or_flowing() {
        assert_eq!([100_001, 1_000_001].map(solid_side), [47, 101]);
        let mut sim = Simulation::try_from(&solid_scenario("solid-flowing", 11)).unwrap();
        sim.step().unwrap();
        let state = sim.state();
        assert_eq!(state.len(), 11 * 11 * 11);
        assert!(state.kappa().iter().all(|&k| k > 0.0));
        assert!(state.damage().iter().all(|&d| d > 0.0));
        assert!(state.failed().iter().all(|&f| !f));
        let mut resting = Simulation::try_from(&solid_scenario("solid-damage", 47)).unwrap();
        for _ in 0..4 * 300 {
            resting.step().unwrap();
        }
        let state = resting.state();
        assert!(state.kappa().iter().all(|&k| k == 0.0));
        assert!(state.velocity()[0].iter().any(|&v| v != 0.0));
    }

    /// The flowing body flows and damages at every real particle, edges
    /// included.
    #[test]
    fn the_flowing_body_flows_and_damages_at_every_particle() {
        let mut sim = Simulation::try_from(&plane_scenario("plane-flowing", 10_000)).unwrap();
        sim.step().unwrap();
        let state = sim.state();
        assert_eq!(state.len(), 10_000);
        assert!(state.kappa().iter().all(|&k| k > 0.0));
        assert!(state.damage().iter().all(|&d| d > 0.0));
        assert!(state.failed().iter().all(|&f| !f));
    }
}
