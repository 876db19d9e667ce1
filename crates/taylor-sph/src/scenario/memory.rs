//! A lower bound on the memory of a run, so that a run that cannot fit is
//! refused before it allocates anything.

use super::{InputError, Plan, Scenario};
use crate::dimension::{Dim, Dimension};
use crate::state::State;

/// What a run holds at least, in bytes ([`Scenario::memory_needed`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MemoryNeed {
    /// The particles: [`bytes_per_particle`] per site of the lattice.
    pub particles: f64,
    /// The probe histories: one sample per probe and step, from step 0.
    pub probes: f64,
    /// The snapshots: one sample per real particle each.
    pub snapshots: f64,
}

impl MemoryNeed {
    /// All parts together.
    pub fn total(&self) -> f64 {
        self.particles + self.probes + self.snapshots
    }
}

/// The bytes per real particle that any body of D dimensions holds at
/// least: two states (at t^n and the one being built for t^{n+1}) and the
/// position: 90 in a bar, 194 in plane strain. (The stencils, the virtual
/// particles and the scratch come on top: `tsph bench` measures them.)
pub fn bytes_per_particle<const D: usize>() -> f64
where
    Dim<D>: Dimension<D>,
{
    (2 * State::<D>::zeros(1).heap_bytes() + std::mem::size_of::<[f64; D]>()) as f64
}

/// What the run needs of a scenario whose particles are `particles` (the
/// key, its value and the noun of the message: "the bar"), `probes` and
/// `snapshots` long.
struct Parts<'a> {
    particles: (&'a str, String, &'a str),
    probes: usize,
    snapshots: usize,
}

/// Refuses a run whose `runs` at once need more than `available` bytes,
/// naming the key of the largest part of the need.
fn refuse_beyond(
    need: MemoryNeed,
    parts: Parts,
    plan: &Plan,
    available: f64,
    runs: usize,
) -> Result<(), InputError> {
    let total = runs as f64 * need.total();
    if total <= available {
        return Ok(());
    }
    let (key, value, noun) = parts.particles;
    let parts = [
        (need.particles, key, value),
        (
            need.probes,
            "output.probes",
            format!("{} probes", parts.probes),
        ),
        (
            need.snapshots,
            "output.snapshots",
            format!("{} snapshots", parts.snapshots),
        ),
    ];
    let (_, key, value) = parts
        .into_iter()
        .max_by(|a, b| a.0.total_cmp(&b.0))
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
            "{value}: the run needs at least {} of memory ({noun} {}, the probe histories {} over \
             {} steps, the snapshots {}{at_once}), more than the {} available; use fewer particles, \
             probes, steps or snapshots{}",
            gb(total),
            gb(need.particles),
            gb(need.probes),
            plan.steps,
            gb(need.snapshots),
            gb(available),
            if runs > 1 { ", or fewer --jobs" } else { "" }
        ),
    })
}

impl<const D: usize> Scenario<D>
where
    Dim<D>: Dimension<D>,
{
    /// A lower bound on the memory a run of this scenario with `plan` holds
    /// at once, by part, counting every site of the lattice (cut-outs are not
    /// subtracted: a bound that needs no lattice built), so that a caller can
    /// refuse a run that cannot fit before it allocates anything.
    pub fn memory_needed(&self, plan: &Plan) -> MemoryNeed {
        let sample = std::mem::size_of::<crate::records::Sample<D>>() as f64;
        let n = self
            .body
            .particles
            .iter()
            .map(|&n| n as f64)
            .product::<f64>();
        MemoryNeed {
            particles: n * bytes_per_particle::<D>(),
            probes: (plan.steps + 1) as f64 * self.output.probes.len() as f64 * sample,
            snapshots: self.output.snapshots.len() as f64 * n * sample,
        }
    }

    /// Refuses the run if `runs` runs of it at once need more than
    /// `available` bytes, naming the key of the largest part of the need.
    pub fn check_memory(&self, plan: &Plan, available: f64, runs: usize) -> Result<(), InputError> {
        self.refuse_beyond_memory(plan, available, runs)
            .map_err(|e| e.spelled(&self.spelling))
    }

    /// [`Scenario::check_memory`], its errors naming the canonical keys.
    pub(crate) fn refuse_beyond_memory(
        &self,
        plan: &Plan,
        available: f64,
        runs: usize,
    ) -> Result<(), InputError> {
        let counts = self.body.particles;
        let (value, noun) = match counts[..] {
            [n] => (n.to_string(), "the bar"),
            _ => (format!("{counts:?}"), "the body"),
        };
        let parts = Parts {
            particles: ("body.particles", value, noun),
            probes: self.output.probes.len(),
            snapshots: self.output.snapshots.len(),
        };
        refuse_beyond(self.memory_needed(plan), parts, plan, available, runs)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problems::damage_bar;

    fn bar(particles: usize) -> Scenario<1> {
        let mut s = damage_bar();
        s.body.particles = [particles];
        s.time.end = 1e-9;
        s.output = Default::default();
        s
    }

    /// The memory check of a bar's plan.
    fn check(s: &Scenario<1>, runs: usize, available: f64) -> Result<(), InputError> {
        let plan = s.plan(Default::default()).unwrap();
        s.check_memory(&plan, available, runs)
    }

    #[test]
    fn a_bar_beyond_the_available_memory_is_refused_naming_its_particles() {
        // 2e9 particles of at least 90 bytes: 180 GB.
        assert_eq!(bytes_per_particle::<1>(), 90.0);
        let err = check(&bar(2_000_000_000), 1, 64e9).unwrap_err();
        assert_eq!(err.key(), "body.particles");
        let text = err.to_string();
        assert!(text.starts_with("`body.particles`: 2000000000: "), "{text}");
        assert!(text.contains("at least 180.0 GB"), "{text}");
        assert!(text.contains("more than the 64.0 GB available"), "{text}");
        assert!(check(&bar(2_000_000_000), 1, 200e9).is_ok());
        // Two runs at once need twice as much.
        assert!(check(&bar(1_000_000_000), 1, 100e9).is_ok());
        let text = check(&bar(1_000_000_000), 2, 100e9)
            .unwrap_err()
            .to_string();
        assert!(
            text.contains("2 runs at once") && text.contains("--jobs"),
            "{text}"
        );
    }

    #[test]
    fn a_body_beyond_the_available_memory_is_refused_naming_its_particles() {
        let mut s = crate::problems::plane_p_wave();
        s.body.particles = [60_000, 60_000];
        s.time.end = 1e-9;
        s.output = Default::default();
        let plan = s.plan(Default::default()).unwrap();
        // Two states of 2 + 4 + 3 + 2 f64 and a flag (an elastic state holds
        // no material rates), and a position: 2 * 89 + 16 bytes, at 3.6e9 sites.
        assert_eq!(bytes_per_particle::<2>(), 194.0);
        let err = s.check_memory(&plan, 5e11, 1).unwrap_err();
        assert_eq!(err.key(), "body.particles");
        let text = err.to_string();
        assert!(
            text.contains("[60000, 60000]: the run needs at least 698.4 GB"),
            "{text}"
        );
        assert!(text.contains("(the body 698.4 GB,"), "{text}");
        assert!(s.check_memory(&plan, 8e11, 1).is_ok());
    }

    #[test]
    fn long_probe_histories_and_many_snapshots_are_blamed_on_their_keys() {
        let mut s = bar(1_000_001);
        s.output.snapshots = vec![1e-9; 1000];
        // 1000 snapshots of 1e6 samples of 56 bytes: 56 GB, against 0.09 GB of bar.
        assert_eq!(check(&s, 1, 20e9).unwrap_err().key(), "output.snapshots");
        let mut s = bar(1001);
        s.time.end = 1.0;
        s.output.probes = vec![[0.0]; 100];
        // 1.9e6 steps of 100 probes: 10.9 GB.
        assert_eq!(check(&s, 1, 1e9).unwrap_err().key(), "output.probes");
        assert!(check(&s, 1, 20e9).is_ok());
    }
}
