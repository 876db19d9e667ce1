//! Von Neumann analysis of the schemes on the interior of a uniform bar, for
//! the elastic balance laws of [`crate::balance`].
//!
//! Every interior stencil of a uniform bar is the same, so a Fourier mode
//! U_j = U exp(i j θ) is mapped onto itself by one step, multiplied by an
//! amplification matrix G(θ). The scheme is stable for a Courant number C when
//! the eigenvalues of G stay within the unit circle for every θ. Units:
//! dx = 1, ρ = E = 1 (so c = 1), dt = C.
//!
//! The matrices are built column by column from the balance laws themselves:
//! L(∇U), the rates of the unknowns U = (v, σ) for a gradient ∇U
//! ([`Balance::acceleration`], [`Dimension::stress_rate`]), is real-linear, so
//! a complex gradient symbol · Û gives L(Re) + i L(Im).
//!
//! - Taylor-SPH: the first step maps the real mode to the virtual one,
//!   Û^{1/2} = W Û + (C/2) L(G Û), and the second adds C L(G' Û^{1/2}), with
//!   W(θ) and G(θ) the Fourier symbols of the real-to-virtual interpolation and
//!   gradient (its self term taking the interpolated value) and G' that of the
//!   virtual-to-real gradient.
//! - The collocated schemes: the semi-discrete operator Û ↦ L(G Û) of the
//!   real-to-real gradient has the eigenvalues λ(θ) (±i s(θ)); RK4 and Heun
//!   then give their stability polynomials of z = C λ.

use crate::balance::Balance;
use crate::dimension::{Components, Dim, Dimension};
use crate::geometry::Lattice;
use crate::kernel::CubicBSpline;
use crate::operators::{Interpolation, Stencils};
use crate::particles::Body;
use nalgebra::{Complex, DMatrix};
use std::collections::BTreeSet;

type C64 = Complex<f64>;

/// The Fourier symbols (value, gradient) of the stencil of target `i` whose
/// neighbour j sits at offset `offset(j)` (in dx) from the target's own index.
fn symbols(st: &Stencils<1>, i: usize, offset: impl Fn(usize) -> f64, theta: f64) -> (C64, C64) {
    let mut w = C64::new(0.0, 0.0);
    let mut g = C64::new(0.0, 0.0);
    let probe_value = |j: usize| C64::from_polar(1.0, offset(j) * theta);
    let (stencil, self_weight) = st.stencil(i);
    for (j, wv, gv) in stencil {
        w += probe_value(j) * wv;
        g += probe_value(j) * gv[0];
    }
    // The self term of the gradient takes the interpolated value.
    g += w * self_weight[0];
    (w, g)
}

/// The number of unknowns at a point: D velocity and the stress components.
fn unknowns<const D: usize>() -> usize
where
    Dim<D>: Dimension<D>,
{
    D + Dim::<D>::STRESS.len()
}

/// The rates L(∇U) of the balance laws (ρ = E = 1) for the gradients
/// `grad[u][b]` = ∂U_u/∂x_b of the unknowns (velocity first, then stress).
fn rates<const D: usize>(balance: &Balance<D>, grad: &[[f64; D]]) -> Vec<f64>
where
    Dim<D>: Dimension<D>,
{
    let grad_v: [[f64; D]; D] = std::array::from_fn(|a| grad[a]);
    let grad_stress = <Dim<D> as Dimension<D>>::PerStress::<[f64; D]>::from_fn(|c| grad[D + c]);
    let acceleration = balance.acceleration(&Dim::<D>::divergence(&grad_stress));
    let stress = Dim::<D>::stress_rate(balance.stiffness(), &grad_v);
    acceleration
        .iter()
        .chain(stress.as_ref())
        .copied()
        .collect()
}

/// L(symbol ⊗ Û) for a complex Û, the gradient of each unknown being
/// `symbol[b]` Û_u along b.
fn rates_of_mode<const D: usize>(balance: &Balance<D>, symbol: &[C64; D], u: &[C64]) -> Vec<C64>
where
    Dim<D>: Dimension<D>,
{
    let part = |f: fn(C64) -> f64| -> Vec<[f64; D]> {
        u.iter()
            .map(|&u_k| std::array::from_fn(|b| f(symbol[b] * u_k)))
            .collect()
    };
    let (re, im) = (
        rates(balance, &part(|z| z.re)),
        rates(balance, &part(|z| z.im)),
    );
    re.iter().zip(&im).map(|(&r, &i)| C64::new(r, i)).collect()
}

/// The matrix whose column k is `map(e_k)`.
fn matrix(n: usize, map: impl Fn(&[C64]) -> Vec<C64>) -> DMatrix<C64> {
    let mut m = DMatrix::zeros(n, n);
    for k in 0..n {
        let mut e = vec![C64::new(0.0, 0.0); n];
        e[k] = C64::new(1.0, 0.0);
        for (row, value) in map(&e).into_iter().enumerate() {
            m[(row, k)] = value;
        }
    }
    m
}

/// The amplification matrix of one Taylor-SPH step for a mode whose symbols
/// are `w` and `g` (real to virtual: interpolation, gradient) and `gp`
/// (virtual to real: gradient): Û^{1/2} = w Û + (C/2) L(g Û), then
/// Û + C L(g' Û^{1/2}).
fn taylor_step<const D: usize>(
    balance: &Balance<D>,
    (w, g, gp): (C64, [C64; D], [C64; D]),
    courant: f64,
) -> DMatrix<C64>
where
    Dim<D>: Dimension<D>,
{
    matrix(unknowns::<D>(), |u: &[C64]| {
        let half_rates = rates_of_mode(balance, &g, u);
        let half: Vec<C64> = u
            .iter()
            .zip(&half_rates)
            .map(|(&u, &r)| w * u + r * (0.5 * courant))
            .collect();
        let full_rates = rates_of_mode(balance, &gp, &half);
        u.iter()
            .zip(&full_rates)
            .map(|(&u, &r)| u + r * courant)
            .collect()
    })
}

/// The eigenvalues of a complex matrix: in closed form for 2 x 2, else from
/// its Schur form.
fn eigenvalues(m: &DMatrix<C64>) -> Vec<C64> {
    if m.nrows() == 2 {
        let (a, b, c, d) = (m[(0, 0)], m[(0, 1)], m[(1, 0)], m[(1, 1)]);
        let half_trace = (a + d) * 0.5;
        let root = (half_trace * half_trace - (a * d - b * c)).sqrt();
        return vec![half_trace + root, half_trace - root];
    }
    // Entries at round-off level (1e-19 beside 1) can stall Francis'
    // iteration; they move no eigenvalue by more than 1e-14.
    let largest = m.iter().fold(0.0f64, |a, z| a.max(z.norm()));
    let cleaned = m.map(|z| {
        if z.norm() < 1e-15 * largest {
            C64::new(0.0, 0.0)
        } else {
            z
        }
    });
    let schur = |m: DMatrix<C64>, eps: f64| {
        nalgebra::linalg::Schur::try_new(m, eps, SCHUR_ITERATIONS)
            .and_then(|s| s.eigenvalues())
            .map(|e| e.iter().copied().collect::<Vec<_>>())
    };
    // A 3D mode's step (decoupled shear components, exact zeros) can stall
    // it at the tightest tolerance; a tolerance of a few roundings converges.
    schur(cleaned.clone(), f64::EPSILON)
        .or_else(|| schur(cleaned, 4.0 * f64::EPSILON))
        .unwrap_or_else(|| panic!("the Schur form of {m} does not converge"))
}

/// The page that states the stability limits of a body of `d` dimensions.
pub fn stability_doc(d: usize) -> &'static str {
    if d == 3 {
        "docs/verification-3d.md"
    } else {
        "docs/plane-strain.md"
    }
}

/// The most QR sweeps of a Schur decomposition before it counts as stalled.
const SCHUR_ITERATIONS: usize = 1000;

/// The balance laws in the units of the analysis: ρ = E = 1 (ν = 0).
fn unit_balance<const D: usize>() -> Balance<D>
where
    Dim<D>: Dimension<D>,
{
    Balance::new(1.0, Dim::<D>::stiffness(1.0, 0.0))
}

const MODES: usize = 256;

/// The uniform bar whose interior stencils the analysis reads.
fn interior_bar() -> Body<1> {
    Body::bar(64.0, 65)
}

/// The stencils from `sources` to `targets` of the bar, with h = `h_over_dx` dx.
fn stencils(
    targets: &crate::particles::ParticleSet<1>,
    sources: &crate::particles::ParticleSet<1>,
    h: f64,
) -> Stencils<1> {
    Stencils::build(targets, sources, CubicBSpline, h, Interpolation::Shepard)
        .expect("interior stencils")
}

/// The Fourier symbols (value, gradient along each axis) of the stencil of
/// target `i` of a lattice of unit spacing, for the mode exp(i θ·x): the
/// phase of each neighbour is taken at its offset from the target.
fn lattice_symbols<const D: usize>(
    st: &Stencils<D>,
    (targets, sources): (&[[f64; D]], &[[f64; D]]),
    i: usize,
    theta: [f64; D],
) -> (C64, [C64; D]) {
    let mut w = C64::new(0.0, 0.0);
    let mut g = [C64::new(0.0, 0.0); D];
    let x = targets[i];
    let (stencil, self_weight) = st.stencil(i);
    for (j, wv, gv) in stencil {
        let y = sources[j];
        let phase = C64::from_polar(1.0, (0..D).map(|a| theta[a] * (y[a] - x[a])).sum());
        w += phase * wv;
        for b in 0..D {
            g[b] += phase * gv[b];
        }
    }
    // The self term of the gradient takes the interpolated value.
    for b in 0..D {
        g[b] += w * self_weight[b];
    }
    (w, g)
}

/// The modes per half axis of the analysis in D dimensions: θ_x in [0, π]
/// and the others in [-π, π] on a grid of spacing π / this (G(-θ) is the
/// conjugate of G(θ), with the same moduli).
fn modes(d: usize) -> usize {
    match d {
        1 => MODES,
        2 => 24,
        _ => 8,
    }
}

/// The largest amplification factor max_θ |eig G(θ)| of Taylor-SPH on the
/// interior of a uniform lattice of D dimensions (unit spacings, ρ = 1 and a
/// P-wave modulus of 1, so c_p = 1 and dt = C) at Poisson's ratio `nu` (not
/// read in 1D), for `h_over_dx` and Courant number `courant`: the matrix of
/// the D velocity and the stress components with the D-dimensional symbols
/// of the stencils.
pub fn taylor_amplification<const D: usize>(h_over_dx: f64, courant: f64, nu: f64) -> f64
where
    Dim<D>: Dimension<D>,
{
    // Wide enough that the stencils of the middle reach no face up to
    // h/dx = 3 in 2D and 3D (support 2h = 6), h/dx = 10 in 1D.
    let side = if D == 1 { 64.0 } else { 16.0 };
    let body = Body::<D>::block([side; D], [side as usize + 1; D]);
    let h = h_over_dx * body.spacing;
    let build = |targets: &crate::particles::ParticleSet<D>, sources| {
        Stencils::build(targets, sources, CubicBSpline, h, Interpolation::Shepard)
            .expect("interior stencils")
    };
    let (real, virtual_) = (&body.real.positions, &body.virtual_.positions);
    let rv = build(&body.virtual_, &body.real);
    let vr = build(&body.real, &body.virtual_);
    let middle = 0.5 * side;
    let (k, i) = (
        body.virtual_.nearest([middle + 0.5; D]),
        body.real.nearest([middle; D]),
    );
    let unit = Dim::<D>::p_wave_modulus(&Dim::<D>::stiffness(1.0, nu));
    let balance = Balance::new(1.0, Dim::<D>::stiffness(1.0 / unit, nu));
    let n = modes(D) as isize;
    let pi = std::f64::consts::PI;
    let per_axis: Vec<isize> = (-n..=n).collect();
    let count = (n as usize + 1) * per_axis.len().pow(D as u32 - 1);
    let mut worst: f64 = 0.0;
    for m in 0..count {
        let mut rest = m;
        let theta: [f64; D] = std::array::from_fn(|a| {
            let index = if a == 0 {
                let first = (rest % (n as usize + 1)) as isize;
                rest /= n as usize + 1;
                first
            } else {
                let other = per_axis[rest % per_axis.len()];
                rest /= per_axis.len();
                other
            };
            pi * index as f64 / n as f64
        });
        let (w, g) = lattice_symbols(&rv, (virtual_, real), k, theta);
        let (_, gp) = lattice_symbols(&vr, (real, virtual_), i, theta);
        for e in eigenvalues(&taylor_step(&balance, (w, g, gp), courant)) {
            worst = worst.max(e.norm());
        }
    }
    worst
}

/// The largest |R(z)| of a collocated Runge-Kutta scheme over the semi-discrete
/// eigenvalues z = C λ(θ) of the real-to-real corrected gradient.
pub fn collocated_amplification(h_over_dx: f64, courant: f64, order: u32) -> f64 {
    let bar = interior_bar();
    let rr = stencils(&bar.real, &bar.real, h_over_dx * bar.spacing);
    let balance = unit_balance::<1>();
    let i = 32usize;
    let mut worst: f64 = 0.0;
    for m in 0..=MODES {
        let theta = std::f64::consts::PI * m as f64 / MODES as f64;
        let (_, g) = symbols(&rr, i, |j| j as f64 - i as f64, theta);
        let operator = matrix(unknowns::<1>(), |u| rates_of_mode(&balance, &[g], u));
        for lambda in eigenvalues(&operator) {
            let z = lambda * courant;
            let r = match order {
                2 => C64::new(1.0, 0.0) + z + z * z * 0.5,
                _ => C64::new(1.0, 0.0) + z + z * z * 0.5 + z * z * z / 6.0 + z * z * z * z / 24.0,
            };
            worst = worst.max(r.norm());
        }
    }
    worst
}

/// The Poisson ratios at which [`FREE_CORNER_LIMITS`] is measured.
pub const FREE_CORNER_NU: [f64; 9] = [0.0, 0.1, 0.2, 0.25, 0.3, 0.35, 0.3975, 0.45, 0.49];

/// The Courant numbers C = c_p dt / min(dx, dy) up to which a body in plane
/// strain with free corners is stable, with nearest-neighbour stencils
/// (h/dx = 0.6): a von Neumann analysis sees the interior only, whose limit is
/// 1 (`../shared/design/2d.md`), and a corner where no velocity is prescribed
/// lets a mode of the edges grow above a lower C (the checkerboard mode, whose
/// eigenvalue leaves the unit circle at -1).
///
/// One row per square of `side` by `side` particles with every edge free, at
/// the Poisson ratios of [`FREE_CORNER_NU`]: the largest C, bisected to 1/1024
/// on [0.5, 1], at which no eigenvalue of the matrix of one elastic step lies
/// outside the unit disc (test `print_free_corner_limits` in
/// `tests/integration/step_eigenvalues.rs`). The limit rises with the side, by
/// about 0.057 / sqrt(side) below 1, and a rectangle holds at least the limit
/// of the square of its shorter side (21 by 7 and 41 by 5 measured). h/dx =
/// 0.4 gives the same limits on 11 by 11 at ν = 0.3, 0.45 and 0.49, and 0.8
/// none below 1, so the rows serve every h/dx up to 0.8. Wider stencils carry
/// a slower growth at every C ([`SlowGrowth`]).
pub const FREE_CORNER_LIMITS: [(usize, [f64; 9]); 8] = [
    (
        2,
        [
            1.0, 0.9482, 0.8936, 0.8652, 0.8359, 0.8057, 0.7754, 0.7412, 0.7139,
        ],
    ),
    (
        3,
        [
            1.0, 0.9756, 0.9561, 0.9482, 0.9434, 0.9424, 0.9424, 0.9199, 0.8994,
        ],
    ),
    (
        4,
        [
            1.0, 0.9805, 0.9697, 0.9678, 0.9658, 0.9561, 0.9443, 0.9277, 0.9141,
        ],
    ),
    (
        5,
        [
            1.0, 0.9883, 0.9932, 0.9932, 0.9912, 0.9863, 0.9795, 0.9668, 0.9512,
        ],
    ),
    (
        7,
        [
            1.0, 0.9980, 0.9971, 0.9971, 0.9961, 0.9932, 0.9883, 0.9775, 0.9590,
        ],
    ),
    (
        11,
        [
            1.0, 0.9990, 0.9990, 0.9990, 0.9980, 0.9971, 0.9941, 0.9824, 0.9639,
        ],
    ),
    (
        15,
        [
            1.0, 0.9990, 0.9990, 0.9990, 0.9990, 0.9980, 0.9951, 0.9854, 0.9658,
        ],
    ),
    (
        21,
        [
            1.0, 1.0, 0.9990, 0.9990, 0.9990, 0.9990, 0.9971, 0.9873, 0.9678,
        ],
    ),
];

/// The guard's Courant limit of a body with free corners at Poisson's ratio
/// `nu` whose shorter side has `side` particles: from [`FREE_CORNER_LIMITS`],
/// the row of the largest measured side not above `side` (the limit rises
/// with the side), and in it the lowest limit measured at a ratio up to the
/// first measured one at or above `nu` (the limit is not monotone in ν on
/// the smallest squares, so the guard does not interpolate). Ratios above the
/// last measured one, 0.49, take its limit less the drop between the last two
/// ratios, scaled to the distance.
pub fn free_corner_limit(nu: f64, side: usize) -> f64 {
    let row = FREE_CORNER_LIMITS
        .iter()
        .rev()
        .find(|(s, _)| *s <= side)
        .unwrap_or(&FREE_CORNER_LIMITS[0])
        .1;
    lowest_up_to(&FREE_CORNER_NU, &row, nu)
}

/// The Poisson ratios at which [`FREE_CORNER_LIMITS_3D`] is measured.
pub const FREE_CORNER_NU_3D: [f64; 6] = [0.0, 0.2, 0.3, 0.3975, 0.45, 0.49];

/// The Courant numbers up to which a solid with free corners is stable with
/// nearest-neighbour stencils: the largest C, bisected to 1/1024 on
/// [0.5, 1], at which no eigenvalue of one elastic step of the free cube of
/// 2 by 2 by 2 particles lies outside the unit disc, at the ratios of
/// [`FREE_CORNER_NU_3D`] (test `print_free_corner_limits_3d`). A corner of
/// three free faces lowers the limit more than one of two: 0.7334 at ν = 0.3
/// against the square's 0.8359. It is the only side measured so far, and the
/// guard takes it for every solid: in plane strain the smallest square has
/// the lowest limits, which rise with the side.
pub const FREE_CORNER_LIMITS_3D: [f64; 6] = [1.0, 0.8164, 0.7334, 0.6562, 0.6152, 0.5850];

/// The guard's Courant limit of a body of D dimensions with free corners at
/// Poisson's ratio `nu` whose shorter side has `side` particles: in plane
/// strain [`free_corner_limit`], in 3D from [`FREE_CORNER_LIMITS_3D`] alike.
pub fn free_corner_limit_of(d: usize, nu: f64, side: usize) -> f64 {
    if d == 3 {
        lowest_up_to(&FREE_CORNER_NU_3D, &FREE_CORNER_LIMITS_3D, nu)
    } else {
        free_corner_limit(nu, side)
    }
}

/// The lowest of `row` (limits at the ratios `nus`) up to the first ratio at
/// or above `nu`; above the last, its limit less the drop between the last
/// two ratios, scaled to the distance.
fn lowest_up_to(nus: &[f64], row: &[f64], nu: f64) -> f64 {
    let last = nus.len() - 1;
    if nu > nus[last] {
        let slope = (row[last - 1] - row[last]) / (nus[last] - nus[last - 1]);
        return row[last] - slope * (nu - nus[last]);
    }
    let upto = nus.iter().position(|&n| nu <= n).unwrap_or(last);
    row[..=upto].iter().copied().fold(f64::INFINITY, f64::min)
}

/// A boundary whose step carries a mode that grows slowly at every Courant
/// number, found from the eigenvalues of the step on small bodies
/// (`print_boundary_growth` in `tests/integration/step_eigenvalues.rs`;
/// `docs/plane-strain.md`, Stability). No time step removes it, so the guard
/// does not refuse it; `tsph check` says so.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SlowGrowth {
    /// A boundary particle with no velocity component prescribed (a free or
    /// traction edge) read by stencils wider than the nearest neighbours
    /// (h/dx above 0.8).
    FreeEdgeWithWideStencils,
}

impl SlowGrowth {
    /// What grows and how fast, for a user.
    pub fn describe(self) -> &'static str {
        match self {
            SlowGrowth::FreeEdgeWithWideStencils => {
                "free edges read by stencils wider than the nearest neighbours carry a mode that \
                 grows at every C: by 3.8e-4 per step at C = 0.9 on a free square of 11 by 11 at \
                 h/dx = 1 (e-folding in 2600 steps), 1.4e-4 on 21 by 21, 5.5e-3 at h/dx = 1.5; \
                 h/dx <= 0.8 has none"
            }
        }
    }
}

/// The largest h/dx whose stencils on a square lattice are the nearest
/// neighbours (a virtual particle reads its 2^D corners; docs/plane-strain.md).
const NEAREST_NEIGHBOURS: f64 = 0.8;

/// What the boundaries of a body say of its time step.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Cautions {
    /// A boundary mode that grows at every Courant number, if the body has one.
    pub slow_growth: Option<SlowGrowth>,
    /// The first free corner, if any: a real particle with one cell of the
    /// 2^D around it (a convex corner of the box or of a hole's staircase)
    /// where no velocity component is prescribed; it lowers the limit to
    /// [`free_corner_limit`].
    pub free_corner: Option<usize>,
}

/// The cautions of a body of D >= 2 dimensions on `lattice` with the velocity
/// prescribed at `moved`, read by stencils of `h_over_dx` (none for a bar,
/// whose ends are exact at C = 1 and carry no slow mode). Slow growth: a
/// boundary particle with no velocity prescribed (of the box's faces or a
/// cut-out's) read by stencils wider than the nearest neighbours.
pub fn boundary_cautions<const D: usize>(
    lattice: &Lattice<D>,
    moved: &BTreeSet<usize>,
    h_over_dx: f64,
) -> Cautions {
    if D < 2 {
        return Cautions::default();
    }
    let free = |i: &usize| !moved.contains(i);
    let free_edge = (0..lattice.around.len()).any(|i| lattice.on_boundary(i) && free(&i));
    let slow_growth = (free_edge && h_over_dx > NEAREST_NEIGHBOURS)
        .then_some(SlowGrowth::FreeEdgeWithWideStencils);
    Cautions {
        slow_growth,
        free_corner: lattice.corners().find(free),
    }
}

/// The largest Courant number for which `amplification(C) <= 1 + 1e-12`, by
/// bisection on [0, `upper`]; `upper` itself if stable there.
pub fn stability_limit(amplification: impl Fn(f64) -> f64, upper: f64) -> f64 {
    bisect_limit(|c| amplification(c) <= 1.0 + 1e-12, [0.0, upper], 50)
}

/// The largest Courant number in `[lower, upper]` at which `stable` holds,
/// by `halvings` bisections (to (upper - lower) / 2^halvings), assuming it
/// holds below the limit and not above; `upper` itself if stable there, and
/// `lower` if it is stable nowhere above it.
pub fn bisect_limit(stable: impl Fn(f64) -> bool, [lower, upper]: [f64; 2], halvings: u32) -> f64 {
    if stable(upper) {
        return upper;
    }
    let (mut lo, mut hi) = (lower, upper);
    for _ in 0..halvings {
        let mid = 0.5 * (lo + hi);
        if stable(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_free_corner_limit_takes_the_lowest_measured_value_of_the_side_below() {
        assert_eq!(free_corner_limit(-0.5, 11), 1.0);
        assert_eq!(free_corner_limit(0.0, 11), 1.0);
        assert_eq!(free_corner_limit(0.3975, 11), 0.9941);
        // Between two measured ratios, the lower of the two (and of those below).
        assert_eq!(free_corner_limit(0.46, 11), 0.9639);
        assert_eq!(free_corner_limit(0.15, 5), 0.9883);
        // A side between two measured ones takes the smaller one's row.
        assert_eq!(free_corner_limit(0.45, 13), 0.9824);
        assert_eq!(free_corner_limit(0.45, 1000), 0.9873);
        // Beyond 0.49, along the last two: 0.9639 - (0.0185 / 0.04) * 0.005.
        assert!((free_corner_limit(0.495, 11) - (0.9639 - 0.0185 / 0.04 * 0.005)).abs() < 1e-12);
    }

    #[test]
    fn nearest_neighbour_taylor_sph_is_lax_wendroff_stable_up_to_courant_one() {
        assert!((taylor_amplification::<1>(0.6, 1.0, 0.0) - 1.0).abs() < 1e-12);
        assert!(taylor_amplification::<1>(0.6, 0.5, 0.0) <= 1.0 + 1e-12);
        assert!(taylor_amplification::<1>(0.6, 1.05, 0.0) > 1.0);
        let limit = stability_limit(|c| taylor_amplification::<1>(0.6, c, 0.0), 4.0);
        assert!((limit - 1.0).abs() < 1e-6, "{limit}");
    }

    #[test]
    fn the_plane_interior_limit_is_one_with_nearest_neighbours_and_grows_with_wider_stencils() {
        let limit = |h: f64, nu: f64| stability_limit(|c| taylor_amplification::<2>(h, c, nu), 4.0);
        // Nearest neighbours: two-step Lax-Wendroff on the staggered lattice,
        // c_p dt <= dx (design page), whatever the Poisson ratio.
        for nu in [0.0, 0.45] {
            assert!((limit(0.6, nu) - 1.0).abs() < 1e-6, "{nu}");
            assert!(taylor_amplification::<2>(0.6, 1.02, nu) > 1.0 + 1e-6);
        }
        // Wider: above 1 and below the bar's limit at the same h/dx (1.727).
        let wide = limit(1.5, 0.3);
        assert!((wide - 1.6886).abs() < 1e-3, "{wide}");
        assert!(wide < stability_limit(|c| taylor_amplification::<1>(1.5, c, 0.0), 4.0));
    }

    #[test]
    fn central_differences_with_rk4_are_stable_to_two_root_two_and_heun_never() {
        let limit = stability_limit(|c| collocated_amplification(0.8, c, 4), 4.0);
        assert!((limit - 2.0 * 2f64.sqrt()).abs() < 1e-3, "{limit}");
        assert!(collocated_amplification(0.8, 0.1, 2) > 1.0);
    }

    #[test]
    fn the_schur_eigenvalues_agree_with_the_closed_form() {
        let m = DMatrix::from_row_slice(
            2,
            2,
            &[
                C64::new(0.3, 0.1),
                C64::new(-1.2, 0.4),
                C64::new(0.7, 0.0),
                C64::new(0.2, -0.5),
            ],
        );
        let mut closed: Vec<f64> = eigenvalues(&m).iter().map(|e| e.norm()).collect();
        let mut schur: Vec<f64> = nalgebra::linalg::Schur::new(m)
            .eigenvalues()
            .unwrap()
            .iter()
            .map(|e| e.norm())
            .collect();
        closed.sort_by(f64::total_cmp);
        schur.sort_by(f64::total_cmp);
        for (a, b) in closed.iter().zip(&schur) {
            assert!((a - b).abs() < 1e-12, "{a} against {b}");
        }
    }
}

#[cfg(test)]
mod limits {
    use super::*;

    #[test]
    #[ignore = "prints the plane table of docs/plane-strain.md"]
    fn print_plane_limits() {
        for h in [
            0.36, 0.4, 0.5, 0.55, 0.6, 0.75, 0.8, 1.0, 1.25, 1.5, 2.0, 2.5,
        ] {
            let limits: Vec<String> = [0.0, 0.3, 0.49]
                .iter()
                .map(|&nu| {
                    let t = std::time::Instant::now();
                    let l = stability_limit(|c| taylor_amplification::<2>(h, c, nu), 4.0);
                    format!("nu {nu}: {l:.4} ({:.2} s)", t.elapsed().as_secs_f64())
                })
                .collect();
            println!("h/dx {h}: {}", limits.join(", "));
        }
    }

    #[test]
    #[ignore = "prints the table of docs/schemes.md"]
    fn print_limits() {
        for h in [0.6, 0.75, 0.8, 1.0, 1.5, 2.0, 2.5] {
            println!(
                "h/dx {h}: taylor {:.4}, rk4 {:.4}",
                stability_limit(|c| taylor_amplification::<1>(h, c, 0.0), 6.0),
                stability_limit(|c| collocated_amplification(h, c, 4), 6.0)
            );
        }
    }
}
