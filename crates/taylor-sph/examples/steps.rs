//! Steps one of `tsph bench`'s bodies with no records, in a function of its
//! own, so that a profiler can count the steps alone:
//!
//! ```text
//! cargo build --release -p taylor-sph --example steps
//! valgrind --tool=callgrind --collect-atstart=no --toggle-collect='*steps::timed*' \
//!     target/release/examples/steps elastic 1000 0.6 3000
//! ```
//!
//! Arguments: the body (`elastic`, the smooth pulse bar at C = 1;
//! `bar-damage`, that bar of section 4.3's damage model with the bar's
//! elastic constants, its stress at most a twelfth of the yield stress, at
//! rest; `plane` or `plane-damage`, the plane-strain square of `tsph bench`,
//! at rest in the damage model; `solid` or `solid-damage`, the cube of
//! `tsph bench`), its particles (a bar's, or a square's or a cube's
//! side), h/dx (bars only) and the steps timed, after a tenth as many
//! untimed. Prints real particle-steps per second.

use taylor_sph::material::Material;
use taylor_sph::problems::{
    plane_square, resting_plate_material, section_4_3_material, smooth_pulse_bar, solid_cube,
};
use taylor_sph::Simulation;

#[inline(never)]
fn timed<const D: usize>(sim: &mut Simulation<D>, steps: usize)
where
    taylor_sph::dimension::Dim<D>: taylor_sph::dimension::Dimension<D>,
{
    for _ in 0..steps {
        sim.step().expect("a step");
    }
}

fn rate<const D: usize>(mut sim: Simulation<D>, steps: usize) -> f64
where
    taylor_sph::dimension::Dim<D>: taylor_sph::dimension::Dimension<D>,
{
    timed(&mut sim, steps / 10);
    let start = std::time::Instant::now();
    timed(&mut sim, steps);
    (sim.state().len() * steps) as f64 / start.elapsed().as_secs_f64()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [case, particles, h_over_dx, steps] = &args[..] else {
        return Err(
            "usage: steps elastic|bar-damage|plane|plane-damage|solid|solid-damage PARTICLES H_OVER_DX STEPS".into(),
        );
    };
    let (particles, steps): (usize, usize) = (particles.parse()?, steps.parse()?);
    let per_second = match case.as_str() {
        "elastic" | "bar-damage" => {
            let mut s = smooth_pulse_bar(particles, h_over_dx.parse()?, 1.0);
            s.output = Default::default();
            if case == "bar-damage" {
                let Material::Elastic(elastic) = s.material else {
                    return Err("the smooth pulse bar is elastic".into());
                };
                let mut m = section_4_3_material();
                m.viscoplastic.elastic = elastic;
                s.material = Material::ViscoplasticDamage(m);
            }
            rate(Simulation::try_from(&s)?, steps)
        }
        "plane" | "plane-damage" => {
            let mut s = plane_square(particles);
            if case == "plane-damage" {
                s.material = resting_plate_material();
            }
            rate(Simulation::try_from(&s)?, steps)
        }
        "solid" | "solid-damage" => {
            let mut s = solid_cube(particles);
            if case == "solid-damage" {
                s.material = resting_plate_material();
            }
            rate(Simulation::try_from(&s)?, steps)
        }
        _ => return Err(format!("unknown body {case}").into()),
    };
    println!("{per_second:.4e}");
    Ok(())
}
