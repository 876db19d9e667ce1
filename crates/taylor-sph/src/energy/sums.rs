//! The sums over the points of a block part, in lanes: the kinetic and
//! stored energies, the dissipation rate and the largest damage.

use crate::dimension::{Components, Dim, Dimension, Tensor};

/// A part of a block for [`energies`]: its fields, and the dissipation rates
/// of the block (indexed from `offset`) at its particles `flowing`.
pub(super) struct Part<'a, const D: usize>
where
    Dim<D>: Dimension<D>,
{
    pub(super) velocity: [&'a [f64]; D],
    pub(super) stress: <Dim<D> as Dimension<D>>::PerStress<&'a [f64]>,
    pub(super) damage: &'a [f64],
    pub(super) failed: &'a [bool],
    pub(super) dissipation: &'a [f64],
    pub(super) flowing: std::ops::Range<usize>,
    pub(super) offset: usize,
}

/// Independent partial sums: lane k adds the terms of the points k, k + LANES,
/// k + 2 LANES, ... of a chunk, so that the additions run side by side; the
/// lanes are then added in order. The order depends on the chunk only, so the
/// sums are the same on any number of threads.
pub(super) const LANES: usize = 4;

/// Over a part: the kinetic energy ρ / 2 sum w |v|² and the stored one
/// sum w E σ : C⁻¹ : σ / (1 - D) / (2 E) (none where failed), in [`LANES`]
/// lanes; the dissipation rate sum w d over the flowing points, in index
/// order; the largest damage. `INELASTIC = false` skips what the elastic
/// material does not have (the last two are then 0), `STORED = false` the
/// kinetic and stored energies (the first two).
///
/// Compiled also for AVX2, as the step is: the lanes then run in one register.
#[multiversion::multiversion(targets("x86_64+avx2"))]
pub(super) fn energies<
    const D: usize,
    const INELASTIC: bool,
    const WEIGHTED: bool,
    const STORED: bool,
>(
    (rho, e, nu): (f64, f64, f64),
    w: &[f64],
    part: &Part<'_, D>,
) -> [f64; 4]
where
    Dim<D>: Dimension<D>,
{
    let (damage, failed) = (part.damage, part.failed);
    let len = damage.len();
    // The weight of point i: 1 when not WEIGHTED (x * 1 is x, to the bit).
    let weight = |i: usize| if WEIGHTED { w[i] } else { 1.0 };
    // sum w |v|² and sum w σ : C⁻¹ : σ E / (1 - D): the constant factors come last.
    let (mut kinetic, mut elastic, mut top) = ([0.0; LANES], [0.0; LANES], [0.0f64; LANES]);
    // Whole chunks of LANES points, lane k taking the k-th of each, then the rest.
    let chunks = len / LANES;
    let v4: [&[[f64; LANES]]; D] = std::array::from_fn(|a| part.velocity[a][..len].as_chunks().0);
    let s4 = <Dim<D> as Dimension<D>>::PerStress::<&[[f64; LANES]]>::from_fn(|c| {
        part.stress[c][..len].as_chunks().0
    });
    let (d4, f4, w4) = (
        damage.as_chunks::<LANES>().0,
        failed.as_chunks::<LANES>().0,
        w.as_chunks::<LANES>().0,
    );
    for c in 0..chunks {
        let d = if INELASTIC { d4[c] } else { [0.0; LANES] };
        if INELASTIC {
            for k in 0..LANES {
                top[k] = larger(top[k], d[k]);
            }
        }
        if !STORED {
            continue;
        }
        let weights = if WEIGHTED { w4[c] } else { [1.0; LANES] };
        let v: [[f64; LANES]; D] = std::array::from_fn(|a| v4[a][c]);
        let stress = <Dim<D> as Dimension<D>>::PerStress::<[f64; LANES]>::from_fn(|i| s4[i][c]);
        let f = if INELASTIC { f4[c] } else { [false; LANES] };
        for k in 0..LANES {
            let sums = (&mut kinetic[k], &mut elastic[k]);
            let velocity = std::array::from_fn(|a| v[a][k]);
            let sigma = Tensor::<D>::from_fn(|i| stress[i][k]);
            add_point::<D, INELASTIC>(sums, weights[k], velocity, &sigma, nu, (d[k], f[k]));
        }
    }
    for (k, i) in (chunks * LANES..len).enumerate() {
        if INELASTIC {
            top[k] = larger(top[k], damage[i]);
        }
        if !STORED {
            continue;
        }
        let sums = (&mut kinetic[k], &mut elastic[k]);
        let velocity = std::array::from_fn(|a| part.velocity[a][i]);
        let sigma = Tensor::<D>::from_fn(|c| part.stress[c][i]);
        let point = if INELASTIC {
            (damage[i], failed[i])
        } else {
            (0.0, false)
        };
        add_point::<D, INELASTIC>(sums, weight(i), velocity, &sigma, nu, point);
    }
    let mut dissipation = 0.0;
    if INELASTIC {
        for i in part.flowing.clone() {
            dissipation += weight(i) * part.dissipation[part.offset + i];
        }
    }
    let sum = |lanes: [f64; LANES]| lanes.iter().sum::<f64>();
    [
        0.5 * rho * sum(kinetic),
        sum(elastic) / (2.0 * e),
        dissipation,
        top.into_iter().fold(0.0, f64::max),
    ]
}

/// Adds one point of weight `w` to the sums of [`energies`]: w |v|² to
/// `kinetic`, a component at a time, and w σ : C⁻¹ : σ E / (1 - D) to
/// `elastic` (0 where the point has failed; `damage` and `failed` are read
/// only when `INELASTIC`). The one formula of every pass, so that a point
/// measured alone ([`point_terms`]) gives the bits of a pass.
#[inline(always)]
pub(super) fn add_point<const D: usize, const INELASTIC: bool>(
    (kinetic, elastic): (&mut f64, &mut f64),
    w: f64,
    velocity: [f64; D],
    sigma: &Tensor<D>,
    nu: f64,
    (damage, failed): (f64, bool),
) where
    Dim<D>: Dimension<D>,
{
    for v in velocity {
        *kinetic += w * v * v;
    }
    let stored = Dim::<D>::weighted_complementary(w, sigma, nu);
    if INELASTIC {
        let stored = stored / (1.0 - damage);
        *elastic += if failed { 0.0 } else { stored };
    } else {
        *elastic += stored;
    }
}

/// The larger of `top` and `d`: `f64::max` of damages (never NaN, never -0),
/// as one compare and select, which a loop of lanes compiles to one vector
/// instruction (`max` also orders NaN, at three).
#[inline(always)]
pub(super) fn larger(top: f64, d: f64) -> f64 {
    if d > top {
        d
    } else {
        top
    }
}
