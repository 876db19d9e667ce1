//! A scenario file's keys read into the typed scenario of its dimension.

use super::faces::boundary;
use super::fields::initial;
use super::shapes::{shape, zone};
use super::{axes, invalid, Probe, ScenarioDoc};
use crate::dimension::{Dim, Dimension};
use crate::scenario::spelling::Spelling;
use crate::scenario::{AnyScenario, BodySpec, InputError, OutputSpec, Scenario};

impl TryFrom<ScenarioDoc> for AnyScenario {
    type Error = InputError;

    /// The scenario of the dimension its body gives (the length of
    /// `body.size`; 1 for a `[bar]`), every spelling read into the one form.
    fn try_from(doc: ScenarioDoc) -> Result<Self, InputError> {
        let mut spelling = Spelling::default();
        let (size, particles) = match (&doc.bar, &doc.body) {
            (Some(_), Some(_)) => {
                return Err(invalid(
                    "bar",
                    "a scenario has a `[body]` or, for a bar, `[bar]`: not both",
                ))
            }
            (None, None) => {
                return Err(invalid(
                    "body",
                    "missing: give `[body]` with `size` and `particles` (one entry per axis), \
                     or, for a bar, `[bar]` with `length` and `particles`",
                ))
            }
            (Some(bar), None) => {
                spelling.note("body.size[0]", "bar.length");
                spelling.note("body.size", "bar.length");
                spelling.note("body.particles", "bar.particles");
                spelling.note("body.particles[0]", "bar.particles");
                (vec![bar.length], vec![bar.particles])
            }
            (None, Some(body)) => (body.size.clone(), body.particles.clone()),
        };
        if particles.len() != size.len() {
            return Err(invalid(
                "body.particles",
                format!(
                    "has {} entries and `body.size` {}: give one count of particles per axis of the body",
                    particles.len(),
                    size.len()
                ),
            ));
        }
        match size.len() {
            1 => typed::<1>(doc, [size[0]], [particles[0]], spelling).map(AnyScenario::One),
            2 => typed::<2>(
                doc,
                [size[0], size[1]],
                [particles[0], particles[1]],
                spelling,
            )
            .map(AnyScenario::Two),
            3 => typed::<3>(
                doc,
                [size[0], size[1], size[2]],
                [particles[0], particles[1], particles[2]],
                spelling,
            )
            .map(AnyScenario::Three),
            n => Err(invalid(
                "body.size",
                format!(
                    "has {n} entries: a body of 1 (a bar), 2 (plane strain) or 3 dimensions (a \
                     solid) has one size per axis"
                ),
            )),
        }
    }
}

/// The typed scenario of D dimensions of `doc`.
fn typed<const D: usize>(
    doc: ScenarioDoc,
    size: [f64; D],
    particles: [usize; D],
    mut spelling: Spelling,
) -> Result<Scenario<D>, InputError>
where
    Dim<D>: Dimension<D>,
{
    let remove = match &doc.body {
        Some(body) => body
            .remove
            .iter()
            .enumerate()
            .map(|(k, s)| shape::<D>(&format!("body.remove[{k}]"), s))
            .collect::<Result<_, _>>()?,
        None => Vec::new(),
    };
    let zone = doc
        .zone
        .iter()
        .enumerate()
        .map(|(k, z)| zone::<D>(k, z))
        .collect::<Result<_, _>>()?;
    let initial = initial::<D>(&doc.initial, size)?;
    let boundary = boundary::<D>(&doc, size, &mut spelling)?;
    let probes = doc
        .output
        .probes
        .iter()
        .enumerate()
        .map(|(k, p)| probe::<D>(k, p, &mut spelling))
        .collect::<Result<_, _>>()?;
    Ok(Scenario {
        name: doc.name,
        scheme: doc.scheme,
        body: BodySpec {
            size,
            particles,
            remove,
        },
        kernel: doc.kernel,
        material: doc.material,
        zone,
        time: doc.time,
        initial,
        boundary,
        output: OutputSpec {
            probes,
            snapshots: doc.output.snapshots,
        },
        spelling,
    })
}

/// Probe `k` as a point of D dimensions.
fn probe<const D: usize>(
    k: usize,
    given: &Probe,
    spelling: &mut Spelling,
) -> Result<[f64; D], InputError> {
    let key = format!("output.probes[{k}]");
    match given {
        Probe::X(x) if D == 1 => {
            spelling.note(format!("{key}[0]"), key);
            Ok([*x; D])
        }
        Probe::X(_) => Err(invalid(
            key,
            format!("give a point of {D} coordinates [{}] (m)", axes(D)),
        )),
        Probe::Point(p) => <[f64; D]>::try_from(&p[..]).map_err(|_| {
            invalid(
                key,
                format!("has {} coordinates: give {D} [{}] (m)", p.len(), axes(D)),
            )
        }),
    }
}
