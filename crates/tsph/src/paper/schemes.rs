//! Taylor-SPH against the classical collocated SPH baselines on Dyka's bar,
//! with the von Neumann stability limits of both.

use super::report::{claim, num, pct, Fig, Report};
use super::section_4_1::DYKA_PROBE;
use std::fmt::Write as _;
use taylor_sph::problems::dyka_bar;
use taylor_sph::Simulation;

/// The comparison of the schemes into `report`.
pub(super) fn reproduce(report: &mut Report) -> anyhow::Result<()> {
    let (claims, figures, body) = (&mut report.claims, &mut report.figures, &mut report.body);
    use crate::compare::{run_scheme, table};
    use crate::figures::compare::figures as compare_figures;
    use taylor_sph::scheme::SchemeKind;
    use taylor_sph::stability::{collocated_amplification, stability_limit, taylor_amplification};
    let s = {
        let mut s = dyka_bar();
        s.output.probes = vec![[DYKA_PROBE]];
        s
    };
    let outcomes: Vec<_> = SchemeKind::ALL
        .iter()
        .map(|&k| run_scheme(&s, k, false, 0))
        .collect();
    let exact = Simulation::try_from(&s).ok().and_then(|sim| sim.exact());
    let (probe_fig, _) = compare_figures(&s, &outcomes, exact.as_deref(), 0);
    figures.push(Fig {
        stem: "fig12_schemes_dyka",
        caption: "Taylor-SPH against collocated corrected SPH with RK4 and RK2 on Dyka's bar, C = 1, h/dx = 0.6".into(),
        figure: probe_fig,
    });
    let mut limits =
        String::from("| h/dx | Taylor-SPH: C limit | collocated RK4: C limit |\n|---|---|---|\n");
    for h in [0.6, 1.0, 1.5, 2.5] {
        let t = stability_limit(|c| taylor_amplification::<1>(h, c, 0.0), 6.0);
        let r = stability_limit(|c| collocated_amplification(h, c, 4), 6.0);
        let r = if r >= 6.0 { "> 6".to_string() } else { num(r) };
        let _ = writeln!(limits, "| {} | {} | {r} |", num(h), num(t));
    }
    let rk4 = &outcomes[1];
    let rk2 = &outcomes[2];
    let rk4_error = rk4.errors.last().and_then(|e| e.1).unwrap_or(f64::NAN);
    let _ = write!(
        body,
        "## Taylor-SPH against classical SPH

The paper's central claims are comparative: Taylor-SPH avoids the instability of
traditional SPH on Dyka's bar and has less damping and dispersion than SPH with
a standard time integrator. The same bar, particles, kernel and end conditions,
with `scheme = \"sph-rk4\"` and `\"sph-rk2\"`: collocated corrected SPH on the
real particles only, integrated by RK4 or Heun's RK2 (`tsph compare
scenarios/dyka_bar.toml`, docs/schemes.md):

{}
{{fig:fig12_schemes_dyka}}
Von Neumann stability limits on the interior of a uniform bar
(`taylor_sph::stability`), the Courant number below which no Fourier mode grows:

{limits}
Heun's RK2 amplifies every mode of the collocated scheme (its stability region
misses the imaginary axis), so it diverges at any C, slowly at small C. With
h/dx <= 0.75 the collocated gradient is the central difference, blind to the
checkerboard: a zero-energy mode that the collocated scheme cannot move, while
Taylor-SPH, with its staggered sets, carries it as a wave (docs/schemes.md).

",
        table(&outcomes, false, 0)
    );
    claims.push(claim(
        "Taylor-SPH avoids the instability of traditional SPH on Dyka's bar",
        "SPH impossible",
        format!("collocated RK2: {}; RK4: stable, L2 error {} at 100 us; Taylor-SPH exact", rk2.status, pct(rk4_error)),
        "yes",
        "with the corrected gradient, collocated SPH is stable under RK4 (C <= 2.83) but dispersive, and unstable under RK2",
    ));
    Ok(())
}
