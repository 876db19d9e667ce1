//! The gathers of a step: for each target of a range, the interpolated value
//! of a field (eq. 27) and, where asked, its corrected gradient (eq. 31), from
//! the sources of the target's stencil, into slices.
//!
//! The interior targets of a uniform bar are one run of a shared stencil over a
//! window of W consecutive sources; there W is made a compile-time constant, so
//! the sums are unrolled, free of bounds checks and of index loads, and the loop
//! over the targets is a plain one the compiler can vectorise. The runs of a
//! lattice (one per row) read their K sources through fixed shifts, K a
//! constant for the stencils of h/dx = 0.6 and 1.0 in 2D and 3D. Both paths add the terms in
//! the order of the stencil, so they give the same bits as the general one, by
//! which every other target (the ends of a bar, the edges of a lattice) reads
//! its own stencil. In 3D the runs of a stencil of a cell's 8 corners in its
//! symmetric form ([`crate::operators::Corners`]) take the sums of the
//! corners' values instead, in 18 additions and 4 products where the weights
//! took 64 operations: bits of their own, which differ from the stencil's
//! sums by round-off.

use crate::operators::{OneRun, Stencils};
use std::ops::Range;

/// Runs `$body` with `$w` a constant equal to `$len` for the widths of the
/// common smoothing lengths (h/dx up to 3), else `$fallback`; with `lattice`,
/// for the stencil sizes of a lattice at h/dx = 0.6 and 1.0: 4 and 12 in
/// plane strain, 8 and 32 in 3D.
macro_rules! with_width {
    ($len:expr, $w:ident => $body:expr, _ => $fallback:expr) => {
        with_width!(@ $len, $w, $body, $fallback, 1 2 3 4 5 6 7 8 9 10 11 12)
    };
    (lattice $len:expr, $w:ident => $body:expr, _ => $fallback:expr) => {
        with_width!(@ $len, $w, $body, $fallback, 4 8 12 32)
    };
    (@ $len:expr, $w:ident, $body:expr, $fallback:expr, $($n:literal)*) => {
        match $len {
            $($n => {
                const $w: usize = $n;
                $body
            })*
            _ => $fallback,
        }
    };
}

/// For the targets `targets`: `value[i - targets.start] = sum_j w_ij f_j` and,
/// for each axis b, `gradient[b][i - targets.start] = sum_j g_ij,b f_j + s_i,b
/// value_i`, with f_j = `field[j - base]`. Every neighbour of the targets must
/// lie in `field`.
///
/// In 1D out of line, and compiled also for x86-64 with AVX2 and FMA (chosen
/// at run time, as the step is): a step calls it at four places, which then
/// share one copy of its code in the instruction cache, where a bar's short
/// steps fetch it. Inlined at each, the bar of section 4.3 takes 1.1 times
/// the time (`docs/performance.md`); a lattice's gathers stay inlined.
#[inline(always)]
pub(super) fn value_and_gradient<const D: usize>(
    stencils: &Stencils<D>,
    targets: Range<usize>,
    base: usize,
    field: &[f64],
    value: &mut [f64],
    gradient: [&mut [f64]; D],
) {
    let out = (value, gradient);
    if D == 1 {
        shared_value_and_gradient(stencils, targets, base, field, out);
    } else {
        inlined_value_and_gradient(stencils, targets, base, field, out);
    }
}

/// [`value_and_gradient`] as one function of its own.
#[multiversion::multiversion(targets("x86_64+avx2+fma"))]
#[inline(never)]
fn shared_value_and_gradient<const D: usize>(
    stencils: &Stencils<D>,
    targets: Range<usize>,
    base: usize,
    field: &[f64],
    out: (&mut [f64], [&mut [f64]; D]),
) {
    inlined_value_and_gradient(stencils, targets, base, field, out);
}

/// [`value_and_gradient`], inlined where it is called.
#[inline(always)]
fn inlined_value_and_gradient<const D: usize>(
    stencils: &Stencils<D>,
    targets: Range<usize>,
    base: usize,
    field: &[f64],
    (value, mut gradient): (&mut [f64], [&mut [f64]; D]),
) {
    let t0 = targets.start;
    let explicit = |i: usize, value: &mut [f64], gradient: &mut [&mut [f64]; D]| {
        let (mut a, mut b) = (0.0, [0.0; D]);
        let s = stencils.for_each_neighbour(i, |j, w, g| {
            a += w * field[j - base];
            for (b, g) in b.iter_mut().zip(g) {
                *b += g * field[j - base];
            }
        });
        value[i - t0] = a;
        for ((gradient, b), s) in gradient.iter_mut().zip(b).zip(s) {
            gradient[i - t0] = b + s * a;
        }
    };
    // A bar: the targets near its ends, and its interior, one run of the
    // uniform stencil reading windows of consecutive sources.
    if let Some(OneRun { run, window }) = stencils.one_run(&targets) {
        (t0..run.start).for_each(|i| explicit(i, value, &mut gradient));
        let (lo, hi) = (run.start - t0, run.end - t0);
        // No closure here: one the compiler left out of line would lose the
        // step's AVX2.
        match window {
            Some(w) => with_width!(w.value.len(), W => window_value_and_gradient::<W>(
                    w.value.try_into().expect("width"),
                    w.gradient.try_into().expect("width"),
                    w.self_gradient,
                    &field[w.start - base..],
                    &mut value[lo..hi],
                    &mut gradient[0][lo..hi],
                ),
                _ => run.clone().for_each(|i| explicit(i, value, &mut gradient))
            ),
            None => run.clone().for_each(|i| explicit(i, value, &mut gradient)),
        }
        (run.end..targets.end).for_each(|i| explicit(i, value, &mut gradient));
        return;
    }
    for (part, delta) in stencils.segments(targets) {
        let Some(delta) = delta else {
            part.for_each(|i| explicit(i, value, &mut gradient));
            continue;
        };
        let (lo, hi) = (part.start - t0, part.end - t0);
        let u = stencils.uniform_stencil().expect("a uniform stencil");
        let (shift, w, g, s) = (u.shift, u.value, u.gradient, u.self_gradient);
        let first = part.start as isize + delta;
        let n = hi - lo;
        let sources = |k: usize| &field[(first + shift[k]) as usize - base..][..n];
        let mut out: [&mut [f64]; D] = {
            let mut parts = gradient.iter_mut();
            std::array::from_fn(|_| &mut parts.next().expect("D axes")[lo..hi])
        };
        if let Some(corners) = u.corners.filter(|_| D == 3) {
            corner_value_and_gradient(
                (corners.weight, &corners.slope),
                std::array::from_fn(|c| sources(corners.by_corner[c])),
                &mut value[lo..hi],
                &mut out,
            );
            continue;
        }
        with_width!(lattice w.len(), K => {
            let sources: [&[f64]; K] = std::array::from_fn(sources);
            shifted_value_and_gradient::<D, K>(
                (w.try_into().expect("width"), g.try_into().expect("width"), s),
                sources,
                &mut value[lo..hi],
                &mut out,
            );
        },
            _ => part.for_each(|i| explicit(i, value, &mut gradient))
        );
    }
}

/// For the targets `targets` and each of F fields: `values[f][i - targets.start]
/// = sum_j w_ij f_j`, with f_j = `fields[f][j - base]`; one pass for all F. Every
/// neighbour of the targets must lie in each field.
#[inline(always)]
pub(super) fn values<const D: usize, const F: usize>(
    stencils: &Stencils<D>,
    targets: Range<usize>,
    base: usize,
    fields: [&[f64]; F],
    mut values: [&mut [f64]; F],
) {
    // No targets: nothing to find the runs of (a quiet block gathers the
    // rates of no point).
    if targets.is_empty() {
        return;
    }
    let t0 = targets.start;
    let explicit = |i: usize, values: &mut [&mut [f64]; F]| {
        let mut a = [0.0; F];
        stencils.for_each_neighbour(i, |j, w, _| {
            for (a, field) in a.iter_mut().zip(&fields) {
                *a += w * field[j - base];
            }
        });
        for (value, a) in values.iter_mut().zip(a) {
            value[i - t0] = a;
        }
    };
    // A bar: as in [`value_and_gradient`].
    if let Some(OneRun { run, window }) = stencils.one_run(&targets) {
        (t0..run.start).for_each(|i| explicit(i, &mut values));
        let (lo, hi) = (run.start - t0, run.end - t0);
        match window {
            Some(w) => with_width!(w.value.len(), W => {
                let weights: &[f64; W] = w.value.try_into().expect("width");
                for (value, field) in values.iter_mut().zip(&fields) {
                    window_value::<W>(weights, &field[w.start - base..], &mut value[lo..hi]);
                }
            },
                _ => run.clone().for_each(|i| explicit(i, &mut values))
            ),
            None => run.clone().for_each(|i| explicit(i, &mut values)),
        }
        (run.end..targets.end).for_each(|i| explicit(i, &mut values));
        return;
    }
    for (part, delta) in stencils.segments(targets) {
        let Some(delta) = delta else {
            part.for_each(|i| explicit(i, &mut values));
            continue;
        };
        let (lo, hi) = (part.start - t0, part.end - t0);
        let n = hi - lo;
        let u = stencils.uniform_stencil().expect("a uniform stencil");
        let (shift, w) = (u.shift, u.value);
        let first = part.start as isize + delta;
        with_width!(lattice w.len(), K => {
            let w: &[f64; K] = w.try_into().expect("width");
            for (value, field) in values.iter_mut().zip(&fields) {
                let sources: [&[f64]; K] =
                    std::array::from_fn(|k| &field[(first + shift[k]) as usize - base..][..n]);
                shifted_value::<K>(w, sources, &mut value[lo..hi]);
            }
        },
            _ => part.for_each(|i| explicit(i, &mut values))
        );
    }
}

/// A run of a uniform stencil of the 8 corners of a cell in 3D in its
/// symmetric form ([`crate::operators::Corners`]: `weight` and `slope`),
/// target t reading `sources[c][t]` at corner c (bit a of c: above along
/// axis a): the sum of the corners' values, and along each axis that of the
/// upper corners less the lower ones, from the pairs along x, then along y,
/// then z.
#[inline(always)]
fn corner_value_and_gradient(
    (weight, slope): (f64, &[f64]),
    sources: [&[f64]; 8],
    value: &mut [f64],
    gradient: &mut [&mut [f64]],
) {
    let n = value.len();
    let [gx, gy, gz] = gradient else {
        unreachable!("a cell of 8 corners has three axes")
    };
    let (gx, gy, gz) = (&mut gx[..n], &mut gy[..n], &mut gz[..n]);
    let slope = &slope[..3];
    let f = sources.map(|f| &f[..n]);
    for t in 0..n {
        // Along x, at each (y, z): sums and upper less lower.
        let (s00, d00) = (f[1][t] + f[0][t], f[1][t] - f[0][t]);
        let (s10, d10) = (f[3][t] + f[2][t], f[3][t] - f[2][t]);
        let (s01, d01) = (f[5][t] + f[4][t], f[5][t] - f[4][t]);
        let (s11, d11) = (f[7][t] + f[6][t], f[7][t] - f[6][t]);
        // Along y, at each z.
        let (s0, e0) = (s10 + s00, s10 - s00);
        let (s1, e1) = (s11 + s01, s11 - s01);
        let x = (d00 + d10) + (d01 + d11);
        let y = e0 + e1;
        let (sum, z) = (s1 + s0, s1 - s0);
        let a = weight * sum;
        value[t] = a;
        gx[t] = slope[0] * x;
        gy[t] = slope[1] * y;
        gz[t] = slope[2] * z;
    }
}

/// A run of the uniform stencil in any dimension: target t reads
/// `sources[k][t]` for its neighbour k, summed in the order of the stencil.
#[inline(always)]
fn shifted_value_and_gradient<const D: usize, const K: usize>(
    (w, g, s): (&[f64; K], &[[f64; D]; K], [f64; D]),
    sources: [&[f64]; K],
    value: &mut [f64],
    gradient: &mut [&mut [f64]; D],
) {
    let n = value.len();
    let gradient: [&mut [f64]; D] = gradient.each_mut().map(|g| &mut g[..n]);
    let sources = sources.map(|f| &f[..n]);
    for t in 0..n {
        let (mut a, mut b) = (0.0, [0.0; D]);
        for k in 0..K {
            let f = sources[k][t];
            a += w[k] * f;
            for d in 0..D {
                b[d] += g[k][d] * f;
            }
        }
        value[t] = a;
        for d in 0..D {
            gradient[d][t] = b[d] + s[d] * a;
        }
    }
}

/// A run of the uniform stencil: target t reads `sources[k][t]`.
#[inline(always)]
fn shifted_value<const K: usize>(w: &[f64; K], sources: [&[f64]; K], value: &mut [f64]) {
    let n = value.len();
    let sources = sources.map(|f| &f[..n]);
    for (t, out) in value.iter_mut().enumerate() {
        let mut a = 0.0;
        for k in 0..K {
            a += w[k] * sources[k][t];
        }
        *out = a;
    }
}

/// The interior: target t reads `source[t..t + W]`.
#[inline(always)]
fn window_value_and_gradient<const W: usize>(
    w: &[f64; W],
    g: &[f64; W],
    s: f64,
    source: &[f64],
    value: &mut [f64],
    gradient: &mut [f64],
) {
    let n = value.len().min(gradient.len());
    let source = &source[..n + W - 1];
    for ((value, gradient), x) in value
        .iter_mut()
        .zip(gradient.iter_mut())
        .zip(source.windows(W))
    {
        let (mut a, mut b) = (0.0, 0.0);
        for m in 0..W {
            a += w[m] * x[m];
            b += g[m] * x[m];
        }
        *value = a;
        *gradient = b + s * a;
    }
}

/// The interior: target t reads `source[t..t + W]`.
#[inline(always)]
fn window_value<const W: usize>(w: &[f64; W], source: &[f64], value: &mut [f64]) {
    let source = &source[..value.len() + W - 1];
    for (out, x) in value.iter_mut().zip(source.windows(W)) {
        let mut a = 0.0;
        for m in 0..W {
            a += w[m] * x[m];
        }
        *out = a;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::CubicBSpline;
    use crate::operators::Interpolation;
    use crate::particles::Body;

    /// The windowed and the explicit paths give the same bits, over a range that
    /// crosses both, with any base.
    #[test]
    fn both_paths_give_the_same_bits() {
        for h_over_dx in [0.6, 1.0, 1.5, 3.5] {
            let bar = Body::bar(1.0, 41);
            let s = Stencils::build(
                &bar.virtual_,
                &bar.real,
                CubicBSpline,
                h_over_dx * bar.spacing,
                Interpolation::Shepard,
            )
            .unwrap();
            let field: Vec<f64> = (0..41).map(|j| (0.3 * j as f64).sin() + 2.0).collect();
            let nv = bar.virtual_.len();
            let (mut v, mut g, mut v2) = (vec![0.0; nv], vec![0.0; nv], vec![0.0; nv]);
            value_and_gradient(&s, 0..nv, 0, &field, &mut v, [&mut g]);
            values(&s, 0..nv, 0, [&field], [&mut v2]);
            for k in 0..nv {
                let mut a = 0.0;
                let mut b = 0.0;
                let sw = s.for_each_neighbour(k, |j, w, gj| {
                    a += w * field[j];
                    b += gj[0] * field[j];
                })[0];
                assert_eq!(v[k].to_bits(), a.to_bits(), "h/dx {h_over_dx}, target {k}");
                assert_eq!(v2[k].to_bits(), a.to_bits());
                assert_eq!(g[k].to_bits(), (b + sw * a).to_bits());
            }
            // Parts of the range: inside the run, reading a field that starts
            // at source 3; at either end only; across both ends.
            for (lo, hi, start) in [(10, 30, 3), (0, 3, 0), (nv - 4, nv, 0), (2, nv - 2, 0)] {
                let n = hi - lo;
                let (mut v3, mut g3, mut v4) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
                let part = &field[start..];
                value_and_gradient(&s, lo..hi, start, part, &mut v3, [&mut g3]);
                values(&s, lo..hi, start, [part], [&mut v4]);
                assert_eq!(v3, v[lo..hi], "h/dx {h_over_dx}, targets {lo}..{hi}");
                assert_eq!(g3, g[lo..hi]);
                assert_eq!(v4, v[lo..hi]);
            }
        }
    }

    /// In 3D the interior runs at h/dx = 0.6 take the sums of a cell's
    /// corners: within round-off of the stencil's own sums (its weights,
    /// from positions that carry round-off, differ from the symmetric form by
    /// round-off on this 47 x 9 x 9 lattice, whose spacing is not a binary
    /// fraction), a linear field's gradient within round-off of its slope
    /// wherever a target reads 8 neighbours, and the pattern alternating from
    /// site to site exactly 0. In 2D the stencil keeps its order.
    #[test]
    fn the_corner_sums_of_a_solid_are_its_stencils_to_round_off() {
        let body = Body::block([1.0, 0.17, 0.17], [47, 9, 9]);
        let build = |targets, sources| {
            Stencils::build(
                targets,
                sources,
                CubicBSpline,
                0.6 * body.spacing,
                Interpolation::Shepard,
            )
            .unwrap()
        };
        let (rv, vr) = (
            build(&body.virtual_, &body.real),
            build(&body.real, &body.virtual_),
        );
        let plane = Body::block([1.0, 0.17], [47, 9]);
        let plane_rv = Stencils::build(
            &plane.virtual_,
            &plane.real,
            CubicBSpline,
            0.6 * plane.spacing,
            Interpolation::Shepard,
        )
        .unwrap();
        assert!(
            plane_rv.uniform_stencil().unwrap().corners.is_none(),
            "2D keeps its bits"
        );
        for (stencils, sources, targets) in [
            (&rv, &body.real, &body.virtual_),
            (&vr, &body.virtual_, &body.real),
        ] {
            assert!(stencils.uniform_stencil().unwrap().corners.is_some());
            let smooth: Vec<f64> = sources
                .positions
                .iter()
                .map(|x| (3.0 * x[0]).sin() + (5.0 * x[1]).cos() * x[2] + 2.0)
                .collect();
            let linear: Vec<f64> = sources
                .positions
                .iter()
                .map(|x| 1.0 + 2.0 * x[0] - 3.0 * x[1] + 0.5 * x[2])
                .collect();
            let n = targets.len();
            let gather = |field: &[f64]| {
                let (mut v, mut g) = (vec![0.0; n], [vec![0.0; n], vec![0.0; n], vec![0.0; n]]);
                let [gx, gy, gz] = &mut g;
                value_and_gradient(stencils, 0..n, 0, field, &mut v, [gx, gy, gz]);
                (v, g)
            };
            let (v, g) = gather(&smooth);
            let mut interior = 0;
            for (i, x) in targets.positions.iter().enumerate() {
                // The sums, and the sums of the terms' magnitudes: the
                // symmetric weights lie within 1e-13 of the stencil's
                // relative to the largest (`Candidate::tolerance`), so the
                // two sums differ by less than 1e-12 of the magnitudes.
                let (mut a, mut b, mut size) = (0.0, [0.0; 3], [0.0; 4]);
                let s = stencils.for_each_neighbour(i, |j, w, gj| {
                    a += w * smooth[j];
                    size[3] += (w * smooth[j]).abs();
                    for d in 0..3 {
                        b[d] += gj[d] * smooth[j];
                        size[d] += (gj[d] * smooth[j]).abs();
                    }
                });
                assert!(
                    (v[i] - a).abs() <= 1e-12 * size[3],
                    "value at {x:?}: {} {a}",
                    v[i]
                );
                for d in 0..3 {
                    let exact = b[d] + s[d] * a;
                    let within = 1e-12 * (size[d] + (s[d] * a).abs());
                    assert!(
                        (g[d][i] - exact).abs() <= within,
                        "axis {d} at {x:?}: {} {exact}",
                        g[d][i]
                    );
                }
                interior += usize::from(v[i].to_bits() != a.to_bits());
            }
            assert!(interior > 0, "the corner sums ran");
            // Linear exactness where a target reads a whole cell's corners
            // (the faces' particles take their normal derivatives from the
            // boundary conditions instead).
            let (_, g) = gather(&linear);
            for (i, x) in targets.positions.iter().enumerate() {
                let mut count = 0;
                stencils.for_each_neighbour(i, |_, _, _| count += 1);
                if count < 8 {
                    continue;
                }
                for (d, slope) in [2.0, -3.0, 0.5].into_iter().enumerate() {
                    assert!(
                        (g[d][i] - slope).abs() < 1e-12,
                        "axis {d} at {x:?}: {}",
                        g[d][i]
                    );
                }
            }
        }
        // Alternating: the sums of each pair cancel exactly.
        let sites = |i: usize| [i % 47, i / 47 % 9, i / 423];
        let alternating: Vec<f64> = (0..body.real.len())
            .map(|i| {
                if sites(i).iter().sum::<usize>() % 2 == 0 {
                    1.0
                } else {
                    -1.0
                }
            })
            .collect();
        let n = body.virtual_.len();
        let (mut v, mut g) = (vec![1.0; n], [vec![1.0; n], vec![1.0; n], vec![1.0; n]]);
        let [gx, gy, gz] = &mut g;
        value_and_gradient(&rv, 0..n, 0, &alternating, &mut v, [gx, gy, gz]);
        assert!(v.iter().chain(g.iter().flatten()).all(|x| *x == 0.0));
    }
}
