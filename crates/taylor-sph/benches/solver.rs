//! Criterion benchmarks, one group per subsystem: the operator build, one step
//! of the elastic and of the damage bar, and whole runs. Figures are
//! real-particle steps per second (criterion's element throughput).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use taylor_sph::kernel::CubicBSpline;
use taylor_sph::operators::{Interpolation, Stencils};
use taylor_sph::particles::Body;
use taylor_sph::problems::{damage_bar, smooth_pulse_bar};
use taylor_sph::{Scenario, Simulation};

/// A bar of `n` real particles with h/dx = 1 and no records.
fn bar(mut s: Scenario<1>, n: usize) -> Scenario<1> {
    s.body.particles = [n];
    s.kernel.h_over_dx = 1.0;
    s.output = Default::default();
    s
}

fn operators(c: &mut Criterion) {
    let mut group = c.benchmark_group("operator build");
    for n in [1_001, 100_001] {
        let bar = Body::bar(1.0, n);
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::from_parameter(n), &bar, |b, bar| {
            b.iter(|| {
                Stencils::build(
                    &bar.virtual_,
                    &bar.real,
                    CubicBSpline,
                    bar.spacing,
                    Interpolation::Shepard,
                )
                .unwrap()
            })
        });
    }
    group.finish();
}

fn steps(c: &mut Criterion) {
    for (name, base) in [
        ("step elastic", smooth_pulse_bar(101, 1.0, 1.0)),
        ("step damage", damage_bar()),
    ] {
        let mut group = c.benchmark_group(name);
        for n in [1_001, 100_001, 1_000_001] {
            let mut sim = Simulation::try_from(&bar(base.clone(), n)).unwrap();
            group.throughput(Throughput::Elements(n as u64));
            if n > 100_001 {
                group.sample_size(10);
            }
            group.bench_function(BenchmarkId::from_parameter(n), |b| {
                b.iter(|| sim.step().unwrap())
            });
        }
        group.finish();
    }
}

fn runs(c: &mut Criterion) {
    let mut group = c.benchmark_group("whole run");
    let s = damage_bar();
    group.throughput(Throughput::Elements(201 * 775));
    group.bench_function("section 4.3 (201 particles, 775 steps)", |b| {
        b.iter(|| Simulation::try_from(&s).unwrap().run(|_, _| {}).unwrap())
    });
    // A long bar: the records of every step (energy account, peak damage, a
    // probe) against the steps themselves ("step damage", 100 001).
    let mut long = bar(damage_bar(), 100_001);
    long.output.probes = vec![[0.5 * long.body.size[0]]];
    let dt = Simulation::try_from(&long).unwrap().plan().dt;
    long.time.end = 100.0 * dt;
    let sim = Simulation::try_from(&long).unwrap();
    group.throughput(Throughput::Elements(100_001 * sim.plan().steps));
    group.sample_size(20);
    group.bench_function("damage bar (100 001 particles, 100 steps)", |b| {
        b.iter(|| sim.clone().run(|_, _| {}).unwrap())
    });
    group.finish();
}

criterion_group!(benches, operators, steps, runs);
criterion_main!(benches);
