//! Refusing a run that cannot fit in memory, before it allocates anything: a
//! bar of 2e9 particles, say, would otherwise end in an allocation failure
//! that aborts the process.

use crate::cli::BadInput;
use crate::scenario_file::ScenarioFile;
use taylor_sph::{InputError, Scenario};

/// The memory the system can give a new process without swapping (bytes): the
/// `MemAvailable` line of `/proc/meminfo`; `None` where there is no such file.
pub fn available_bytes() -> Option<f64> {
    let meminfo = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = meminfo.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kilobytes: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(1024.0 * kilobytes)
}

/// Refuses `scenario` if `runs` runs of it at once need more than `available`
/// bytes (no check when `None`), naming the key of the largest part of the
/// need. The scenario's other errors are left to the caller.
pub fn check(
    scenario: &Scenario,
    allow_unstable: bool,
    runs: usize,
    available: Option<f64>,
) -> Result<(), InputError> {
    let (Some(available), Ok(plan)) = (available, scenario.plan(allow_unstable)) else {
        return Ok(());
    };
    let need = scenario.memory_needed(&plan);
    let total = runs as f64 * need.total();
    if total <= available {
        return Ok(());
    }
    let (key, value) = [
        (
            need.bar,
            "bar.particles",
            scenario.bar.particles.to_string(),
        ),
        (
            need.probes,
            "output.probes",
            format!("{} probes", scenario.output.probes.len()),
        ),
        (
            need.snapshots,
            "output.snapshots",
            format!("{} snapshots", scenario.output.snapshots.len()),
        ),
    ]
    .into_iter()
    .max_by(|a, b| a.0.total_cmp(&b.0))
    .map(|(_, key, value)| (key, value))
    .expect("three parts");
    let gb = |bytes: f64| format!("{:.1} GB", bytes / 1e9);
    let at_once = if runs > 1 {
        format!(", {runs} runs at once")
    } else {
        String::new()
    };
    Err(InputError::Invalid {
        key: key.to_string(),
        message: format!(
            "{value}: the run needs at least {} of memory (the bar {}, the probe histories {} over \
             {} steps, the snapshots {}{at_once}), more than the {} available; use fewer particles, \
             probes, steps or snapshots{}",
            gb(total),
            gb(need.bar),
            gb(need.probes),
            plan.steps,
            gb(need.snapshots),
            gb(available),
            if runs > 1 { ", or fewer --jobs" } else { "" }
        ),
    })
}

/// [`check`] for a scenario file, its error placed at the key's line.
pub fn check_file(file: &ScenarioFile, allow_unstable: bool, runs: usize) -> Result<(), BadInput> {
    check(&file.scenario, allow_unstable, runs, available_bytes()).map_err(|e| file.place(&e))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bar(particles: usize) -> Scenario {
        let mut s = taylor_sph::problems::damage_bar();
        s.bar.particles = particles;
        s.time.end = 1e-9;
        s.output = Default::default();
        s
    }

    #[test]
    fn a_bar_beyond_the_available_memory_is_refused_naming_its_particles() {
        // 2e9 particles of at least 90 bytes: 180 GB.
        let err = check(&bar(2_000_000_000), false, 1, Some(64e9)).unwrap_err();
        assert_eq!(err.key(), "bar.particles");
        let text = err.to_string();
        assert!(text.starts_with("`bar.particles`: 2000000000: "), "{text}");
        assert!(text.contains("at least 180.0 GB"), "{text}");
        assert!(text.contains("more than the 64.0 GB available"), "{text}");
        assert!(check(&bar(2_000_000_000), false, 1, Some(200e9)).is_ok());
        // Two runs at once need twice as much.
        assert!(check(&bar(1_000_000_000), false, 1, Some(100e9)).is_ok());
        let text = check(&bar(1_000_000_000), false, 2, Some(100e9))
            .unwrap_err()
            .to_string();
        assert!(
            text.contains("2 runs at once") && text.contains("--jobs"),
            "{text}"
        );
        // Without a figure for the machine, nothing is refused.
        assert!(check(&bar(2_000_000_000), false, 1, None).is_ok());
    }

    #[test]
    fn long_probe_histories_and_many_snapshots_are_blamed_on_their_keys() {
        let mut s = bar(1_000_001);
        s.output.snapshots = vec![1e-9; 1000];
        // 1000 snapshots of 1e6 samples of 56 bytes: 56 GB, against 0.09 GB of bar.
        assert_eq!(
            check(&s, false, 1, Some(20e9)).unwrap_err().key(),
            "output.snapshots"
        );
        let mut s = bar(1001);
        s.time.end = 1.0;
        s.output.probes = vec![0.0; 100];
        // 1.9e6 steps of 100 probes: 10.9 GB.
        assert_eq!(
            check(&s, false, 1, Some(1e9)).unwrap_err().key(),
            "output.probes"
        );
        assert!(check(&s, false, 1, Some(20e9)).is_ok());
    }

    #[test]
    fn the_machine_reports_its_available_memory_on_linux() {
        if cfg!(target_os = "linux") {
            assert!(available_bytes().is_some_and(|b| b > 0.0));
        }
    }
}
