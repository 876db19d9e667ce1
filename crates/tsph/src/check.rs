//! `tsph check`: what a run would be, without running it.

use crate::args::ScenarioArgs;
use clap::Args;
use taylor_sph::boundary::Field;
use taylor_sph::dimension::{Dim, Dimension};
use taylor_sph::geometry::AXES;
use taylor_sph::material::{Material, Model, SourceIntegration};
use taylor_sph::operators::Interpolation;
use taylor_sph::scenario::TimeSpec;
use taylor_sph::scheme::SchemeKind;
use taylor_sph::stability::{stability_limit, taylor_amplification};
use taylor_sph::{with_dimension, Scenario, Simulation};
use taylor_sph_io::runner::{checks, stability};
use taylor_sph_io::scenario_file::ScenarioFile;

#[derive(Debug, Args)]
pub struct CheckArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
}

/// The model's name as `tsph check` prints it.
fn model_name(m: &Material) -> &'static str {
    match m {
        Material::Elastic(_) => "elastic",
        Material::Viscoplastic(_) => "viscoplastic (Perzyna)",
        Material::ViscoplasticDamage(_) => "viscoplastic-damage",
    }
}

/// A time as a number of steps: one decimal, or three digits below 0.1.
fn dt_count(steps: f64) -> String {
    if steps < 0.1 {
        format!("{steps:.2e}")
    } else {
        format!("{steps:.1}")
    }
}

/// The lines on how the source is integrated and on its shortest relaxation
/// times, at yield and at the residual yield stress.
fn say_relaxation(
    plan: &taylor_sph::Plan,
    time: &TimeSpec,
    scheme: SchemeKind,
) -> anyhow::Result<()> {
    let rate = plan.relaxation_rate;
    if rate <= 0.0 {
        return Ok(());
    }
    let explicit = time.explicit_source(scheme)?;
    let relaxation = 1.0 / rate;
    let steps = dt_count(relaxation / plan.dt);
    match time.source {
        _ if explicit => say!(
            "source     explicit; shortest viscoplastic relaxation time {relaxation:.3e} s = {steps} dt (refused below 1 dt)"
        ),
        SourceIntegration::Implicit => say!(
            "source     implicit: backward Euler wherever the material flows; shortest relaxation time {relaxation:.3e} s = {steps} dt"
        ),
        _ => say!(
            "source     auto: backward Euler where a point's relaxation time is below dt, explicit elsewhere; shortest relaxation time {relaxation:.3e} s = {steps} dt{}",
            if relaxation < plan.dt { " (backward Euler from yield on)" } else { "" }
        ),
    }
    let softened = plan.residual_relaxation_rate;
    if softened > 0.0 {
        let ratio = 1.0 / (softened * plan.dt);
        let steps = dt_count(ratio);
        let there = match time.source {
            _ if explicit => "not checked: a band reaches it only once softened",
            SourceIntegration::Auto if ratio < 1.0 => "backward Euler there",
            SourceIntegration::Auto => "explicit there",
            _ => "backward Euler there",
        };
        say!(
            "source     at the residual yield stress {:.3e} s = {steps} dt ({there})",
            1.0 / softened
        );
    }
    Ok(())
}

pub fn check(args: CheckArgs) -> anyhow::Result<()> {
    let a = &args.scenario;
    let file = ScenarioFile::read(&a.scenario)?.with_overrides(&a.overrides)?;
    let checks = checks(stability(a.allow_unstable), 1);
    with_dimension!(&file.scenario, s => {
        let sim = Simulation::build(s, &checks).map_err(|e| file.place(&e))?;
        say_plan(&file.path, s, &sim)
    })
}

/// The lines of `tsph check` for the scenario `s` at `path` and its
/// simulation `sim`.
fn say_plan<const D: usize>(path: &str, s: &Scenario<D>, sim: &Simulation<D>) -> anyhow::Result<()>
where
    Dim<D>: Dimension<D>,
{
    let plan = sim.plan();
    let label = s
        .name
        .as_deref()
        .map(|n| format!(" ({n})"))
        .unwrap_or_default();
    say!("scenario   {path}{label}");
    say_material(s, plan)?;
    say_body(s, sim)?;
    let h = s.kernel.h_over_dx;
    let interpolation = match s.kernel.interpolation {
        Interpolation::Shepard => "Shepard (eq. 27)",
        Interpolation::Linear => "linear",
    };
    say!(
        "kernel     cubic B-spline, h/dx = {h} (h = {:.6e} m, support 2h = {:.3} dx), {interpolation} interpolation",
        h * plan.dx,
        2.0 * h
    );
    let eps = s.kernel.hourglass;
    if eps > 0.0 {
        say!(
            "hourglass  control at {eps}: {:.4} of each cell's hourglass velocity and stress \
             taken per step (docs/theory.md, section 4)",
            eps * plan.courant
        );
    }
    say!("scheme     {}", s.scheme.name());
    let stencils = sim.scheme().stencils();
    let counts: Vec<String> = stencils
        .iter()
        .map(|(name, st)| {
            format!(
                "{name}: {} to {} neighbours",
                st.min_neighbours(),
                st.max_neighbours()
            )
        })
        .collect();
    say!("stencils   {}", counts.join("; "));
    say_zones(s, sim)?;
    say_regions(sim)?;
    say!(
        "time       dt = {:.6e} s, C = {:.4}, {} steps to t = {:.6e} s",
        plan.dt,
        plan.courant,
        plan.steps,
        plan.t_end
    );
    say_relaxation(plan, &s.time, s.scheme)?;
    let need = s.memory_needed(plan);
    let record_bytes = (need.probes + need.snapshots) as usize;
    say!(
        "memory     about {} (solver {}, records {})",
        bytes(sim.solver_bytes() + record_bytes),
        bytes(sim.solver_bytes()),
        bytes(record_bytes)
    );
    say!(
        "output     {} probes at every step, {} snapshots",
        s.output.probes.len(),
        s.output.snapshots.len()
    );
    say!("stability  {}", verdict(s, sim));
    if let Some(growth) = plan.slow_growth {
        say!(
            "caution    {} (docs/plane-strain.md, Stability)",
            growth.describe()
        );
    }
    Ok(())
}

/// The material line: the model, ρ, E (and ν), the wave speeds and the
/// P-wave impedance.
fn say_material<const D: usize>(s: &Scenario<D>, plan: &taylor_sph::Plan) -> anyhow::Result<()>
where
    Dim<D>: Dimension<D>,
{
    let m = &s.material;
    let elastic = m.elastic();
    let z = m.density() * plan.wave_speed;
    if D == 1 {
        say!(
            "material   {}: rho = {} kg/m^3, E = {:e} Pa, c = {:.4} m/s, Z = {:.4e} Pa s/m",
            model_name(m),
            m.density(),
            m.young_modulus(),
            plan.wave_speed,
            z
        );
    } else {
        let mu = elastic.young_modulus / (2.0 * (1.0 + elastic.poisson()));
        say!(
            "material   {}, {}: rho = {} kg/m^3, E = {:e} Pa, nu = {}, c_p = {:.4} m/s, c_s = {:.4} m/s",
            model_name(m),
            if D == 2 { "plane strain" } else { "3D" },
            elastic.density,
            elastic.young_modulus,
            elastic.poisson(),
            plan.wave_speed,
            (mu / elastic.density).sqrt()
        );
    }
    Ok(())
}

/// The body line: its size, sites, cut-outs, particles and spacings.
fn say_body<const D: usize>(s: &Scenario<D>, sim: &Simulation<D>) -> anyhow::Result<()>
where
    Dim<D>: Dimension<D>,
{
    let (real, virtuals) = (sim.body().real.len(), sim.body().virtual_.len());
    let spacing = s.body.spacing();
    if D == 1 {
        say!(
            "bar        L = {} m, {real} real + {virtuals} virtual particles, dx = {:.6e} m",
            s.body.size[0],
            spacing[0]
        );
        return Ok(());
    }
    let removed = match s.body.remove.len() {
        0 => String::new(),
        1 => ", less 1 cut-out".to_string(),
        n => format!(", less {n} cut-outs"),
    };
    let join = |parts: Vec<String>, by: &str| parts.join(by);
    let size = join(
        s.body.size.iter().map(|l| format!("{l} m")).collect(),
        " x ",
    );
    let sites = join(
        s.body.particles.iter().map(|n| n.to_string()).collect(),
        " x ",
    );
    let spacings = join(
        (0..D)
            .map(|a| format!("d{} = {:.6e} m", AXES[a], spacing[a]))
            .collect(),
        ", ",
    );
    say!("body       {size}, {sites} sites{removed}: {real} real + {virtuals} virtual particles, {spacings}");
    Ok(())
}

/// A line per zone of material: its particles and keys.
fn say_zones<const D: usize>(s: &Scenario<D>, sim: &Simulation<D>) -> anyhow::Result<()>
where
    Dim<D>: Dimension<D>,
{
    let Some(zones) = &sim.scheme().problem().zones else {
        return Ok(());
    };
    for (k, zone) in s.zone.iter().enumerate() {
        let of = |held: &[u8]| held.iter().filter(|&&z| usize::from(z) == k + 1).count();
        say!(
            "zone       zone[{k}]: {} real + {} virtual particles, {}",
            of(&zones.real),
            of(&zones.virtuals),
            zone.values
                .keys()
                .map(|(key, v)| format!("{key} = {v:e}"))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    Ok(())
}

/// A line per boundary region of a body with particles: what it prescribes.
fn say_regions<const D: usize>(sim: &Simulation<D>) -> anyhow::Result<()>
where
    Dim<D>: Dimension<D>,
{
    if D == 1 {
        return Ok(());
    }
    for region in sim.regions().iter().filter(|r| !r.particles.is_empty()) {
        let fields: Vec<String> = region
            .prescribed()
            .map(|p| match p.field {
                Field::Velocity(d) => format!("v{}", AXES[d]),
                Field::Stress(c) => Dim::<D>::STRESS[c].to_string(),
            })
            .collect();
        say!(
            "boundary   {}: {} particles, prescribes {}",
            region.key,
            region.particles.len(),
            fields.join(", ")
        );
    }
    Ok(())
}

/// The stability verdict: the limit that applies and where it comes from.
fn verdict<const D: usize>(s: &Scenario<D>, sim: &Simulation<D>) -> String
where
    Dim<D>: Dimension<D>,
{
    let plan = sim.plan();
    let limit = plan.courant_limit;
    let nearest = s.scheme == SchemeKind::Taylor
        && sim
            .scheme()
            .stencils()
            .iter()
            .all(|(_, st)| st.max_neighbours() <= 1 << D);
    let exact = nearest
        && (plan.courant - 1.0).abs() < 1e-12
        && matches!(s.material, Material::Elastic(_))
        && D == 1;
    let nu = s.material.elastic().poisson();
    let which = if exact {
        return "stable: C = 1 with nearest-neighbour stencils, exact for the elastic bar (docs/theory.md 9.1)".to_string();
    } else if limit < 1.0 {
        format!(
            "the limit of a body with free corners at nu = {nu} and {} particles across \
             ({})",
            s.body.shorter_side(),
            taylor_sph::stability::stability_doc(D)
        )
    } else {
        let h = s.kernel.h_over_dx;
        let interior = stability_limit(|c| taylor_amplification::<D>(h, c, nu), 4.0);
        if interior < 1.0 + 1e-6 {
            "the interior's von Neumann limit at this h/dx; no free corner lowers it".to_string()
        } else {
            format!(
                "the guard's limit, below the interior's von Neumann limit {interior:.4} at \
                 h/dx = {h} (C > 1 is refused, paper section 4.2); no free corner lowers it"
            )
        }
    };
    if plan.courant > limit + 1e-12 {
        format!(
            "UNSTABLE: C > {limit} diverges (C = {:.4}; {which}); accepted only because of \
             --allow-unstable",
            plan.courant
        )
    } else {
        format!("stable: C = {:.4} <= {limit:.4}, {which}", plan.courant)
    }
}

/// A byte count for people.
fn bytes(n: usize) -> String {
    let n = n as f64;
    if n >= 1e9 {
        format!("{:.2} GB", n / 1e9)
    } else if n >= 1e6 {
        format!("{:.1} MB", n / 1e6)
    } else {
        format!("{:.1} kB", n / 1e3)
    }
}
