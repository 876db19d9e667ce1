//! `tsph check`: what a run would be, without running it.

use crate::cli::CheckArgs;
use crate::scenario_file::ScenarioFile;
use taylor_sph::boundary::Field;
use taylor_sph::dimension::{Dim, Dimension};
use taylor_sph::material::{Material, Model};
use taylor_sph::operators::Interpolation;
use taylor_sph::scenario::TimeSpec;
use taylor_sph::scheme::{SchemeKind, SourceIntegration};
use taylor_sph::stability::{plane_taylor_amplification, stability_limit};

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
    if crate::scenario_file::is_plane(&args.scenario.scenario) {
        return check_plane(args);
    }
    let (file, sim) = ScenarioFile::load(&args.scenario)?;
    let s = &file.scenario;
    let plan = sim.plan();
    let m = &s.material;
    let (model, z) = (model_name(m), m.impedance());
    let stencils = sim.scheme().stencils();
    let interpolation = match s.kernel.interpolation {
        Interpolation::Shepard => "Shepard (eq. 27)",
        Interpolation::Linear => "linear",
    };
    let h = s.kernel.h_over_dx;
    let probes = s.output.probes.len();
    let need = s.memory_needed(plan);
    let record_bytes = (need.probes + need.snapshots) as usize;
    let label = s
        .name
        .as_deref()
        .map(|n| format!(" ({n})"))
        .unwrap_or_default();
    say!("scenario   {}{label}", file.path);
    say!(
        "material   {model}: rho = {} kg/m^3, E = {:e} Pa, c = {:.4} m/s, Z = {:.4e} Pa s/m",
        m.density(),
        m.young_modulus(),
        plan.wave_speed,
        z
    );
    say!(
        "bar        L = {} m, {} real + {} virtual particles, dx = {:.6e} m",
        s.bar.length,
        s.bar.particles,
        s.bar.particles - 1,
        plan.dx
    );
    say!("kernel     cubic B-spline, h/dx = {h} (h = {:.6e} m, support 2h = {:.3} dx), {interpolation} interpolation",
        h * plan.dx, 2.0 * h);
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
    say!("scheme     {}", s.scheme.name());
    say!("stencils   {}", counts.join("; "));
    say!(
        "time       dt = {:.6e} s, C = {:.4}, {} steps to t = {:.6e} s",
        plan.dt,
        plan.courant,
        plan.steps,
        plan.t_end
    );
    say_relaxation(plan, &s.time, s.scheme)?;
    say!(
        "memory     about {} (solver {}, records {})",
        bytes(sim.solver_bytes() + record_bytes),
        bytes(sim.solver_bytes()),
        bytes(record_bytes)
    );
    say!(
        "output     {probes} probes at every step, {} snapshots",
        s.output.snapshots.len()
    );
    let nearest = s.scheme == taylor_sph::scheme::SchemeKind::Taylor
        && stencils.iter().all(|(_, st)| st.max_neighbours() <= 2);
    let verdict = if plan.courant > 1.0 + 1e-12 {
        "UNSTABLE: C > 1 diverges (paper, section 4.2); accepted only because of --allow-unstable"
            .to_string()
    } else if (plan.courant - 1.0).abs() < 1e-12 && nearest && matches!(m, Material::Elastic(_)) {
        "stable: C = 1 with nearest-neighbour stencils, exact for the elastic bar (docs/theory.md 9.1)".to_string()
    } else {
        format!(
            "stable: C = {:.4} <= 1 (Taylor-SPH diverges for C > 1, paper section 4.2)",
            plan.courant
        )
    };
    say!("stability  {verdict}");
    Ok(())
}

/// `tsph check` of a body in plane strain.
fn check_plane(args: CheckArgs) -> anyhow::Result<()> {
    let (file, sim) = ScenarioFile::load_plane(&args.scenario)?;
    let s = &file.scenario;
    let plan = sim.plan();
    let elastic = s.material.elastic();
    let stiffness = elastic.stiffness::<2>();
    let label = s
        .name
        .as_deref()
        .map(|n| format!(" ({n})"))
        .unwrap_or_default();
    let ([nx, ny], [dx, dy]) = (s.body.particles, s.spacing());
    say!("scenario   {}{label}", file.path);
    say!(
        "material   {}, plane strain: rho = {} kg/m^3, E = {:e} Pa, nu = {}, c_p = {:.4} m/s, c_s = {:.4} m/s",
        model_name(&s.material),
        elastic.density,
        elastic.young_modulus,
        elastic.poisson(),
        plan.wave_speed,
        (stiffness.mu / elastic.density).sqrt()
    );
    let removed = match s.body.remove.len() {
        0 => String::new(),
        1 => ", less 1 cut-out".to_string(),
        n => format!(", less {n} cut-outs"),
    };
    say!(
        "body       {} m x {} m, {nx} x {ny} sites{removed}: {} real + {} virtual particles, dx = {dx:.6e} m, dy = {dy:.6e} m",
        s.body.size[0],
        s.body.size[1],
        sim.body().real.len(),
        sim.body().virtual_.len()
    );
    let h = s.kernel.h_over_dx;
    say!(
        "kernel     cubic B-spline, h = {h} min(dx, dy) = {:.6e} m",
        h * plan.dx
    );
    let counts: Vec<String> = sim
        .scheme()
        .stencils()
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
    if let Some(zones) = &sim.scheme().problem().zones {
        for (k, zone) in s.zone.iter().enumerate() {
            let of = |held: &[u8]| held.iter().filter(|&&z| usize::from(z) == k + 1).count();
            say!(
                "zone       zone[{k}]: {} real + {} virtual particles, {}",
                of(&zones.real),
                of(&zones.virtuals),
                zone.keys()
                    .map(|(key, v)| format!("{key} = {v:e}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        }
    }
    for region in sim.regions().iter().filter(|r| !r.particles.is_empty()) {
        let fields: Vec<String> = region
            .prescribed()
            .map(|p| match p.field {
                Field::Velocity(d) => format!("v{}", ["x", "y"][d]),
                Field::Stress(c) => <Dim<2> as Dimension<2>>::STRESS[c].to_string(),
            })
            .collect();
        say!(
            "boundary   {}: {} particles, prescribes {}",
            region.key,
            region.particles.len(),
            fields.join(", ")
        );
    }
    say!(
        "time       dt = {:.6e} s, C = c_p dt / min(dx, dy) = {:.4}, {} steps to t = {:.6e} s",
        plan.dt,
        plan.courant,
        plan.steps,
        plan.t_end
    );
    say_relaxation(plan, &s.time, s.scheme)?;
    say!("memory     about {} (solver)", bytes(sim.solver_bytes()));
    let limit = plan.courant_limit;
    let which = if limit < 1.0 {
        format!(
            "the limit of a body with free corners at nu = {} and {} particles across \
             (docs/plane-strain.md)",
            elastic.poisson(),
            s.body.shorter_side()
        )
    } else {
        // The von Neumann limit of the interior (about a second).
        let h = s.kernel.h_over_dx;
        let nu = elastic.poisson();
        let interior = stability_limit(|c| plane_taylor_amplification(h, c, nu), 4.0);
        if interior < 1.0 + 1e-6 {
            "the interior's von Neumann limit at this h/dx; no free corner lowers it \
             (docs/plane-strain.md)"
                .to_string()
        } else {
            format!(
                "the guard's limit, below the interior's von Neumann limit {interior:.4} at \
                 h/dx = {h} (as in 1D, C > 1 is refused); no free corner lowers it \
                 (docs/plane-strain.md)"
            )
        }
    };
    let verdict = if plan.courant > limit + 1e-12 {
        format!(
            "UNSTABLE: C = {:.4} > {limit:.4}, {which}; accepted only because of --allow-unstable",
            plan.courant
        )
    } else {
        format!("C = {:.4} <= {limit:.4}, {which}", plan.courant)
    };
    say!("stability  {verdict}");
    if let Some(growth) = plan.slow_growth {
        say!(
            "caution    {} (docs/plane-strain.md, Stability)",
            growth.describe()
        );
    }
    Ok(())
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
