//! Test problems of the paper that carry exact solutions, shared by the tests,
//! the benchmarks, the examples and the shipped scenario files.

use crate::boundary::{FaceBoundary, FaceCondition, History};
use crate::dimension::{Dim, Dimension};
use crate::formula::{Formula, Value};
use crate::geometry::{Face, Shape, Side};
use crate::initial::{Faces, InitialRegion};
use crate::material::{
    Elastic, Material, Model, Perzyna, ViscoplasticDamage, ZoneSpec, ZoneValues,
    DEFAULT_CRITICAL_DAMAGE,
};
use crate::operators::Interpolation;
use crate::scenario::{BodySpec, KernelSpec, OutputSpec, Scenario, TimeSpec};
use crate::scheme::SchemeKind;

/// A box of `size` with `particles` along each axis and nothing removed.
fn body<const D: usize>(size: [f64; D], particles: [usize; D]) -> BodySpec<D> {
    BodySpec {
        size,
        particles,
        remove: Vec::new(),
    }
}

/// The cubic B-spline kernel of `h_over_dx` with Shepard's interpolation.
fn kernel(h_over_dx: f64) -> KernelSpec {
    KernelSpec {
        h_over_dx,
        interpolation: Interpolation::Shepard,
        hourglass: 0.0,
    }
}

/// The time step of Courant number `courant`, to `end` (s).
fn courant(courant: f64, end: f64) -> TimeSpec {
    TimeSpec {
        courant: Some(courant),
        dt: None,
        end,
        source: Default::default(),
    }
}

/// The material of the plane P waves: ρ = 2000 kg/m³, E = 8e7 Pa, ν = 0.3.
fn p_wave_material() -> Material {
    Material::Elastic(Elastic {
        density: 2000.0,
        young_modulus: 8.0e7,
        poisson_ratio: Some(0.3),
    })
}

/// The condition `condition` on the whole face `name`.
fn face<const D: usize>(name: &str, condition: FaceCondition<D>) -> FaceBoundary<D> {
    FaceBoundary::whole(Face::named(name, D).expect("a face of the body"), condition)
}

/// The velocity along x prescribed as `history` on the face `name`, the
/// other components free of traction.
fn pushed<const D: usize>(name: &str, history: History) -> FaceBoundary<D> {
    face(
        name,
        FaceCondition::Velocity(std::array::from_fn(|d| (d == 0).then(|| history.clone()))),
    )
}

/// A bar's interval: velocity and stress on [from, to], the mean of both
/// sides at its ends inside the bar (`NOTES.md`, point 6).
pub fn interval(from: f64, to: f64, velocity: f64, stress: f64) -> InitialRegion<1> {
    InitialRegion {
        region: Some([[from, to]]),
        faces: Faces::Mean,
        velocity: [Value::Number(velocity)],
        stress: vec![Value::Number(stress)],
    }
}

/// The bar of `length` with `particles` real particles, the kernel of
/// `h_over_dx`, `material`, `time`, the ends `left` and `right`, probes at
/// `probes` and snapshots at `snapshots`.
#[allow(clippy::too_many_arguments)]
fn bar(
    name: &str,
    (length, particles, h_over_dx): (f64, usize, f64),
    material: Material,
    time: TimeSpec,
    (left, right): (FaceCondition<1>, FaceCondition<1>),
    initial: Vec<InitialRegion<1>>,
    (probes, snapshots): (Vec<f64>, Vec<f64>),
) -> Scenario<1> {
    Scenario {
        name: Some(name.into()),
        scheme: SchemeKind::Taylor,
        body: body([length], [particles]),
        kernel: kernel(h_over_dx),
        material,
        zone: Vec::new(),
        time,
        initial,
        boundary: vec![face("left", left), face("right", right)],
        output: OutputSpec {
            probes: probes.into_iter().map(|x| [x]).collect(),
            snapshots,
        },
        spelling: Default::default(),
    }
}

/// A bar's end moved at the velocity `history`.
fn moved(history: History) -> FaceCondition<1> {
    FaceCondition::Velocity([Some(history)])
}

/// Section 4.2: a 1 m bar (rho = 2000 kg/m^3, E = 8e7 Pa, c = 200 m/s) loaded at
/// x = 0 by a 1 m/s velocity pulse of 2.5 ms and fixed at x = L; 51 real
/// particles, dt = 1e-4 s (C = 1), h/dx = 1.5.
pub fn stability_bar() -> Scenario<1> {
    bar(
        "stability-bar",
        (1.0, 51, 1.5),
        Material::Elastic(Elastic {
            density: 2000.0,
            young_modulus: 8.0e7,
            poisson_ratio: None,
        }),
        courant(1.0, 7.5e-3),
        (
            moved(History::Pulse {
                amplitude: 1.0,
                duration: 2.5e-3,
            }),
            FaceCondition::Fixed,
        ),
        vec![],
        (vec![0.5, 1.0], vec![2.0e-3, 4.0e-3, 6.0e-3, 7.5e-3]),
    )
}

/// Section 4.1, Dyka's bar, with `NOTES.md` point 5: a steel bar of 0.1333 m
/// (rho = 7833 kg/m^3, E = 2e11 Pa, c = 5053 m/s) carrying a right-running
/// tension pulse, v = -5 m/s and sigma = |v| sqrt(rho E) = 1.979e8 Pa on
/// x <= 0.033325 m, free at x = 0 and fixed at x = L; 41 real particles, C = 1,
/// h/dx = 0.6 (nearest-neighbour stencils).
pub fn dyka_bar() -> Scenario<1> {
    let (density, young_modulus) = (7833.0, 2.0e11);
    let amplitude = 5.0 * f64::sqrt(density * young_modulus);
    bar(
        "dyka-bar",
        (0.1333, 41, 0.6),
        Material::Elastic(Elastic {
            density,
            young_modulus,
            poisson_ratio: None,
        }),
        courant(1.0, 1.0e-4),
        (FaceCondition::Free, FaceCondition::Fixed),
        vec![interval(0.0, 0.033325, -5.0, amplitude)],
        (vec![1.6662e-2], vec![1.0e-5, 3.0e-5, 6.0e-5, 1.0e-4]),
    )
}

/// A smooth velocity pulse, `sin^4(pi t / 4 ms)` m/s, entering the section 4.2
/// bar at x = 0: 0.8 m long, it lies on [0.1, 0.9] m at 4.5 ms, before any
/// reflection; it reflects at the fixed end x = L (from 5 ms) and at x = 0, fixed
/// once the pulse is over (from 10 ms), and lies on [0.1, 0.9] m again at 14.5 ms,
/// moving right. For convergence studies: the solution is C3.
pub fn smooth_pulse_bar(particles: usize, h_over_dx: f64, c: f64) -> Scenario<1> {
    bar(
        "smooth-pulse-bar",
        (1.0, particles, h_over_dx),
        Material::Elastic(Elastic {
            density: 2000.0,
            young_modulus: 8.0e7,
            poisson_ratio: None,
        }),
        courant(c, 14.5e-3),
        (
            moved(History::SmoothPulse {
                amplitude: 1.0,
                duration: 4.0e-3,
            }),
            FaceCondition::Fixed,
        ),
        vec![],
        (vec![0.5], vec![4.5e-3, 14.5e-3]),
    )
}

/// The material of section 4.3: rho = 2400 kg/m^3, E = 36000 MPa, yield stress
/// 10 MPa, H = -E/10, gamma = 5 1/s, N = 1, alpha = 5000, kappa0 = 1e-4.
pub fn section_4_3_material() -> ViscoplasticDamage {
    ViscoplasticDamage {
        viscoplastic: Perzyna {
            elastic: Elastic {
                density: 2400.0,
                young_modulus: 3.6e10,
                poisson_ratio: None,
            },
            yield_stress: 1.0e7,
            hardening_modulus: -3.6e9,
            fluidity: 5.0,
            exponent: 1.0,
            residual_yield_stress: 0.0,
        },
        damage_alpha: 5000.0,
        damage_threshold: 1.0e-4,
        critical_damage: DEFAULT_CRITICAL_DAMAGE,
    }
}

/// Section 4.3 exactly as the paper states it, with `NOTES.md` points 1-4: a 2 m
/// bar hit at x = 0 by v = 1 m/s for t <= 0.5 ms, fixed at x = L; dx = 0.01 m
/// (201 real particles), C = 1, h/dx = 0.6 (the paper does not state h), to 2 ms.
pub fn damage_bar() -> Scenario<1> {
    bar(
        "damage-bar",
        (2.0, 201, 0.6),
        Material::ViscoplasticDamage(section_4_3_material()),
        courant(1.0, 2.0e-3),
        (
            moved(History::Pulse {
                amplitude: 1.0,
                duration: 5.0e-4,
            }),
            FaceCondition::Fixed,
        ),
        vec![],
        (
            vec![2.0, 1.9, 1.0],
            vec![
                5.0e-4, 5.5e-4, 6.0e-4, 7.0e-4, 8.0e-4, 1.016e-3, 1.5e-3, 2.0e-3,
            ],
        ),
    )
}

/// The section 4.3 bar without damage: case (b) of Fig. 8.
pub fn damage_bar_viscoplastic() -> Scenario<1> {
    let m = section_4_3_material().viscoplastic;
    Scenario {
        name: Some("damage-bar-viscoplastic".into()),
        material: Material::Viscoplastic(m),
        ..damage_bar()
    }
}

/// The section 4.3 bar, elastic: case (a) of Fig. 8.
pub fn damage_bar_elastic() -> Scenario<1> {
    let m = section_4_3_material().viscoplastic;
    Scenario {
        name: Some("damage-bar-elastic".into()),
        material: Material::Elastic(m.elastic),
        ..damage_bar()
    }
}

/// A viscoplastic bar (the section 4.3 material without softening or damage,
/// H = 0) loaded smoothly: v(0, t) ramps linearly from 0 to 1.5 m/s over 0.1 ms,
/// holds to 0.4 ms and ramps back to 0 at 0.5 ms; the reflection at the fixed
/// end drives the stress to 2 Z v = 27.9 MPa, well beyond the yield stress of
/// 10 MPa. For convergence and energy studies: h/dx = 1.0 and
/// dt = 2.5e-4 s / (N - 1) (C = 0.484 for every N), so that the snapshots at 0.6,
/// 0.9 and 1.2 ms fall on step times at every resolution; to 1.2 ms.
pub fn ramped_viscoplastic_bar(particles: usize) -> Scenario<1> {
    let mut m = section_4_3_material().viscoplastic;
    m.hardening_modulus = 0.0;
    bar(
        "ramped-viscoplastic-bar",
        (2.0, particles, 1.0),
        Material::Viscoplastic(m),
        TimeSpec {
            courant: None,
            dt: Some(2.5e-4 / (particles - 1) as f64),
            end: 1.2e-3,
            source: Default::default(),
        },
        (
            moved(History::Table {
                times: vec![0.0, 1.0e-4, 4.0e-4, 5.0e-4],
                values: vec![0.0, 1.5, 1.5, 0.0],
            }),
            FaceCondition::Fixed,
        ),
        vec![],
        (vec![2.0], vec![6.0e-4, 9.0e-4, 1.2e-3]),
    )
}

/// The plane P wave of `../shared/design/2d.md`, case 1: a 1 m by 0.1 m body
/// in plane strain (rho = 2000 kg/m^3, E = 8e7 Pa, nu = 0.3: c_p = 232 m/s)
/// with rollers on its long sides, pushed at x = 0 by a 1 m/s velocity pulse
/// of 1 ms and free at x = Lx; 101 by 11 real particles, C = 1, h/dx = 0.6.
/// Row by row it is the bar of [`plane_p_wave_bar`].
pub fn plane_p_wave() -> Scenario<2> {
    Scenario {
        name: Some("plane-p-wave".into()),
        scheme: SchemeKind::Taylor,
        body: body([1.0, 0.1], [101, 11]),
        kernel: kernel(0.6),
        material: p_wave_material(),
        zone: Vec::new(),
        time: courant(1.0, 6.0e-3),
        initial: vec![],
        boundary: vec![
            pushed(
                "left",
                History::Pulse {
                    amplitude: 1.0,
                    duration: 1.0e-3,
                },
            ),
            face("bottom", FaceCondition::Roller),
            face("top", FaceCondition::Roller),
        ],
        output: OutputSpec {
            probes: vec![[0.5, 0.05], [1.0, 0.0]],
            snapshots: vec![2.0e-3, 6.0e-3],
        },
        spelling: Default::default(),
    }
}

/// The bar that [`plane_p_wave`] is row by row: its length, particles,
/// kernel, time and loads, with E replaced by the P-wave modulus
/// λ + 2μ = E (1 - ν) / ((1 + ν)(1 - 2ν)).
pub fn plane_p_wave_bar() -> Scenario<1> {
    let plane = plane_p_wave();
    let elastic = *plane.material.elastic();
    let nu = elastic.poisson();
    let modulus = elastic.young_modulus * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu));
    bar(
        "plane-p-wave-bar",
        (
            plane.body.size[0],
            plane.body.particles[0],
            plane.kernel.h_over_dx,
        ),
        Material::Elastic(Elastic {
            density: elastic.density,
            young_modulus: modulus,
            poisson_ratio: None,
        }),
        plane.time,
        (
            moved(History::Pulse {
                amplitude: 1.0,
                duration: 1.0e-3,
            }),
            FaceCondition::Free,
        ),
        vec![],
        (vec![0.5, 1.0], plane.output.snapshots),
    )
}

/// The cantilever plate of `scenarios/cantilever.toml` (design case 5; Gray,
/// Monaghan & Swift 2001): L = 0.2 m, H = 0.02 m, ρ = 1000 kg/m^3, E = 2 MPa,
/// ν = 0.3975, clamped at x = 0 and free elsewhere, 101 by 11 particles,
/// started in the first bending mode of a clamped-free beam (kL = 1.8751)
/// with a tip velocity of 0.01 m/s. Thin-plate theory gives the period
/// [`cantilever_thin_plate_period`].
pub fn cantilever() -> Scenario<2> {
    let mode = "0.005 * (cosh(9.37552 * x) - cos(9.37552 * x) \
                - 0.734096 * (sinh(9.37552 * x) - sin(9.37552 * x)))";
    let mut swing = InitialRegion::zero(4);
    swing.velocity[1] = Value::Formula(Formula::parse(mode).expect("the mode shape parses"));
    Scenario {
        name: Some("cantilever".into()),
        scheme: SchemeKind::Taylor,
        body: body([0.2, 0.02], [101, 11]),
        kernel: kernel(0.6),
        material: Material::Elastic(Elastic {
            density: 1000.0,
            young_modulus: 2.0e6,
            poisson_ratio: Some(0.3975),
        }),
        zone: Vec::new(),
        time: courant(0.9, 0.3),
        initial: vec![swing],
        boundary: vec![face("left", FaceCondition::Fixed)],
        output: OutputSpec {
            probes: vec![[0.2, 0.01], [0.1, 0.01]],
            snapshots: vec![0.0635, 0.127],
        },
        spelling: Default::default(),
    }
}

/// The thin-plate period of the first mode of [`cantilever`]:
/// T = 2π / sqrt(E H² k⁴ / (12 ρ (1 - ν²))), k = 1.8751/L (s).
pub fn cantilever_thin_plate_period() -> f64 {
    let (l, h, rho, e, nu) = (0.2, 0.02, 1000.0, 2.0e6, 0.3975f64);
    let k: f64 = 1.875_104_068_7 / l;
    2.0 * std::f64::consts::PI / (e * h * h * k.powi(4) / (12.0 * rho * (1.0 - nu * nu))).sqrt()
}

/// Section 4.3 taken to plane strain (`scenarios/damage_plate.toml`): a 2 m by
/// 0.2 m plate of [`section_4_3_material`] with ν = 0.2, rollers on its long
/// sides, hit at x = 0 by vx = 1 m/s for 0.5 ms and fixed at x = 2 m;
/// 201 by 21 particles (dx = dy = 0.01 m), C = 1, h/dx = 0.6, to 2 ms. The
/// rollers hold it in uniaxial strain, every row the same 1D problem; the
/// reflection at the fixed end doubles σxx and the end yields, damages and
/// fails.
pub fn damage_plate() -> Scenario<2> {
    let mut material = section_4_3_material();
    material.viscoplastic.elastic.poisson_ratio = Some(0.2);
    Scenario {
        name: Some("damage-plate".into()),
        scheme: SchemeKind::Taylor,
        body: body([2.0, 0.2], [201, 21]),
        kernel: kernel(0.6),
        material: Material::ViscoplasticDamage(material),
        zone: Vec::new(),
        time: courant(1.0, 2.0e-3),
        initial: vec![],
        boundary: vec![
            pushed(
                "left",
                History::Pulse {
                    amplitude: 1.0,
                    duration: 5.0e-4,
                },
            ),
            face("right", FaceCondition::Fixed),
            face("bottom", FaceCondition::Roller),
            face("top", FaceCondition::Roller),
        ],
        output: OutputSpec {
            probes: vec![[2.0, 0.1], [1.9, 0.1], [1.0, 0.1]],
            snapshots: vec![5.0e-4, 6.0e-4, 8.0e-4, 1.0e-3, 1.5e-3, 2.0e-3],
        },
        spelling: Default::default(),
    }
}

/// The plane-strain square of `tsph bench`'s plane rows: the load and edges of
/// [`plane_p_wave`] on a 1 m square of `side` by `side` particles, C = 0.9,
/// h/dx = 0.6, no outputs.
pub fn plane_square(side: usize) -> Scenario<2> {
    let mut s = plane_p_wave();
    s.body.size = [1.0, 1.0];
    s.body.particles = [side, side];
    s.time.courant = Some(0.9);
    s.output = Default::default();
    s
}

/// The yield stress at which [`plane_square`] stays at rest in the material
/// of [`damage_plate`] (Pa). The pulse of 1 m/s sends in σxx = ρ c_p v =
/// 9.80 MPa (von Mises stress 7.35 MPa), below the plate's 10 MPa, but the
/// body keeps its waves: where one meets its reflection from the left edge,
/// held still after the pulse, σxx doubles and the plate's material yields
/// (in the 664th step at 100 by 100 particles). At ten times the plate's,
/// every point stays at rest for as long as a row of `tsph bench` runs.
pub const RESTING_YIELD_STRESS: f64 = 1.0e8;

/// The material of [`damage_plate`] with its yield stress raised to
/// [`RESTING_YIELD_STRESS`]: a damage model whose points stay at rest in
/// [`plane_square`].
pub fn resting_plate_material() -> Material {
    let mut material = damage_plate().material;
    if let Material::ViscoplasticDamage(m) = &mut material {
        m.viscoplastic.yield_stress = RESTING_YIELD_STRESS;
    }
    material
}

/// [`plane_square`] of the material of [`damage_plate`] with κ0 = 0, at σxx =
/// -15 MPa everywhere from t = 0, past the yield stress, and its right edge
/// on rollers (free, its σxx = 0 would not flow): the model runs at every
/// point, which flows and damages from the first step.
pub fn flowing_plane_square(side: usize) -> Scenario<2> {
    flowing(plane_square(side))
}

/// `s` of the material of [`damage_plate`] with κ0 = 0, at σxx = -15 MPa
/// everywhere from t = 0 and its right face on rollers: the bodies of
/// [`flowing_plane_square`] and [`flowing_solid_cube`].
fn flowing<const D: usize>(mut s: Scenario<D>) -> Scenario<D>
where
    Dim<D>: Dimension<D>,
{
    s.material = damage_plate().material;
    if let Material::ViscoplasticDamage(m) = &mut s.material {
        m.damage_threshold = 0.0;
    }
    let mut stressed = InitialRegion::zero(Dim::<D>::STRESS.len());
    stressed.stress[0] = Value::Number(-1.5e7);
    s.initial = vec![stressed];
    s.boundary.push(face("right", FaceCondition::Roller));
    s
}

/// The solid of `tsph bench`'s solid rows: the load and faces of
/// [`solid_p_wave`] along x on a 1 m cube of `side` particles along each
/// axis, C = 0.9, h/dx = 0.6, no outputs.
pub fn solid_cube(side: usize) -> Scenario<3> {
    let mut s = solid_p_wave(0);
    s.body.size = [1.0; 3];
    s.body.particles = [side; 3];
    s.time.courant = Some(0.9);
    s.output = Default::default();
    s
}

/// [`solid_cube`] of the material of [`damage_plate`] with κ0 = 0, at σxx =
/// -15 MPa everywhere from t = 0, past the yield stress, and its right face
/// on rollers, as [`flowing_plane_square`]: the model runs at every point,
/// which flows and damages from the first step.
pub fn flowing_solid_cube(side: usize) -> Scenario<3> {
    flowing(solid_cube(side))
}

/// The plane-strain compression specimen of `scenarios/compression_band.toml`:
/// 0.1 m by 0.2 m of a softening Perzyna material (ρ = 2400 kg/m³, E = 36 GPa,
/// ν = 0.2, f0 = 10 MPa, H = -E/100 down to a residual 2 MPa, γ = 50 1/s,
/// N = 1) on rollers, its top pushed down at 0.5 m/s after a 0.1 ms ramp,
/// free sides, a 10 mm by 10 mm weak zone with f0 = 9 MPa at mid-height of
/// the left side; `nx` by 2 nx - 1 particles (41 ships: dx = 2.5 mm),
/// h/dx = 0.6, C = 0.9, to 3 ms.
pub fn compression_band(nx: usize) -> Scenario<2> {
    Scenario {
        name: Some("compression-band".into()),
        scheme: SchemeKind::Taylor,
        body: body([0.1, 0.2], [nx, 2 * nx - 1]),
        kernel: kernel(0.6),
        material: Material::Viscoplastic(Perzyna {
            elastic: Elastic {
                density: 2400.0,
                young_modulus: 3.6e10,
                poisson_ratio: Some(0.2),
            },
            yield_stress: 1.0e7,
            hardening_modulus: -3.6e8,
            fluidity: 50.0,
            exponent: 1.0,
            residual_yield_stress: 2.0e6,
        }),
        zone: vec![ZoneSpec {
            shape: Shape::Box([[0.0, 0.01], [0.095, 0.105]]),
            values: ZoneValues {
                yield_stress: Some(9.0e6),
                ..Default::default()
            },
        }],
        time: courant(0.9, 3.0e-3),
        initial: vec![],
        boundary: vec![
            face("bottom", FaceCondition::Roller),
            face(
                "top",
                FaceCondition::Velocity([
                    None,
                    Some(History::Table {
                        times: vec![0.0, 1.0e-4, 1.0],
                        values: vec![0.0, -0.5, -0.5],
                    }),
                ]),
            ),
        ],
        output: OutputSpec {
            probes: vec![[0.05, 0.2], [0.005, 0.1], [0.05, 0.1]],
            snapshots: vec![1.0e-3, 2.0e-3, 3.0e-3],
        },
        spelling: Default::default(),
    }
}

/// [`compression_band`] in the rate-independent limit, as
/// `scenarios/compression_band_rate_independent.toml`: the fluidity 1000
/// times larger, γ = 5e4 1/s, so that a point's relaxation time f0/(3μγ) is
/// at most 1/100 of dt and `auto` integrates every flowing point by backward
/// Euler (the overstress (q - f0)/f0 of steady flow at the specimen's rates is
/// then below 1e-3).
pub fn compression_band_rate_independent(nx: usize) -> Scenario<2> {
    let mut scenario = compression_band(nx);
    scenario.name = Some("compression-band-rate-independent".into());
    if let Material::Viscoplastic(m) = &mut scenario.material {
        m.fluidity = 5.0e4;
    }
    scenario
}

/// [`compression_band`] as a slab 0.02 m thick, as
/// `scenarios/compression_band_solid.toml`: `nx` by 2 nx - 1 by (nx - 1)/5 + 1
/// particles (41 ships: dx = 2.5 mm), the weak zone through the thickness,
/// the faces across z free. Thin against its width, the slab is near plane
/// stress, whose bands leave the zone at arctan(1/√2) = 35.26 degrees from the
/// horizontal (plane strain's: 45).
pub fn compression_band_solid(nx: usize) -> Scenario<3> {
    let plane = compression_band(nx);
    let thick = 0.02;
    let layers = (nx - 1) / 5 + 1;
    let [[x0, x1], [y0, y1]] = match &plane.zone[0].shape {
        Shape::Box(b) => *b,
        _ => unreachable!("the plane specimen's zone is a box"),
    };
    let [px, py] = plane.body.size;
    Scenario {
        name: Some("compression-band-solid".into()),
        scheme: plane.scheme,
        body: body([px, py, thick], [nx, 2 * nx - 1, layers]),
        kernel: plane.kernel,
        material: plane.material,
        zone: vec![ZoneSpec {
            shape: Shape::Box([[x0, x1], [y0, y1], [0.0, thick]]),
            values: plane.zone[0].values.clone(),
        }],
        time: plane.time,
        initial: vec![],
        boundary: plane
            .boundary
            .iter()
            .map(|b| {
                let condition = match &b.condition {
                    FaceCondition::Roller => FaceCondition::Roller,
                    FaceCondition::Velocity([vx, vy]) => {
                        FaceCondition::Velocity([vx.clone(), vy.clone(), None])
                    }
                    _ => unreachable!("the plane specimen has rollers and a velocity"),
                };
                FaceBoundary::whole(b.face, condition)
            })
            .collect(),
        output: OutputSpec {
            probes: plane
                .output
                .probes
                .iter()
                .map(|&[x, y]| [x, y, 0.5 * thick])
                .collect(),
            snapshots: plane.output.snapshots,
        },
        spelling: Default::default(),
    }
}

/// `scenarios/notched_band_solid.toml`: [`compression_band_solid`] with a
/// notch through the thickness, a cylinder of radius 5 mm along z about the
/// middle of the left side, cut out of the weak zone, so that the band leaves
/// the notch's root. Its staircase meets the free faces across z at corners
/// of three free faces, whose mode lowers the limit to C = 0.8164 at
/// ν = 0.2 (`tsph check`): C = 0.8.
pub fn notched_band_solid(nx: usize) -> Scenario<3> {
    let mut s = compression_band_solid(nx);
    s.name = Some("notched-band-solid".into());
    s.body.remove = vec![Shape::Cylinder {
        axis: 2,
        centre: [0.0, 0.1, 0.0],
        radius: 0.005,
    }];
    s.time.courant = Some(0.8);
    // The probe of the weak zone at the notch's root, a spacing of the
    // shipped lattice beside it.
    s.output.probes[1] = [0.0075, 0.1, 0.01];
    s
}

/// The plane P wave of [`plane_p_wave`] in a solid (`../shared/design/3d.md`):
/// a box 1 m long along `axis` and 0.1 m across (101 by 11 by 11 particles),
/// pushed on its low face along `axis` by the 1 m/s pulse of 1 ms, free at
/// the far face, with rollers on the four faces along it. Nothing depends on
/// the two other coordinates: line by line it is [`plane_p_wave_bar`].
pub fn solid_p_wave(axis: usize) -> Scenario<3> {
    let along =
        |long: f64, across: f64| std::array::from_fn(|a| if a == axis { long } else { across });
    let pulse = History::Pulse {
        amplitude: 1.0,
        duration: 1.0e-3,
    };
    let pushed =
        FaceCondition::Velocity(std::array::from_fn(|d| (d == axis).then(|| pulse.clone())));
    let mut boundary = vec![FaceBoundary::whole(Face::new(axis, Side::Low), pushed)];
    for other in (0..3).filter(|&a| a != axis) {
        for side in [Side::Low, Side::High] {
            boundary.push(FaceBoundary::whole(
                Face::new(other, side),
                FaceCondition::Roller,
            ));
        }
    }
    let probe = |at: f64| along(at, 0.05);
    Scenario {
        name: Some("solid-p-wave".into()),
        scheme: SchemeKind::Taylor,
        body: body(along(1.0, 0.1), along(101.0, 11.0).map(|n| n as usize)),
        kernel: kernel(0.6),
        material: p_wave_material(),
        zone: Vec::new(),
        time: courant(1.0, 6.0e-3),
        initial: vec![],
        boundary,
        output: OutputSpec {
            probes: vec![probe(0.5), probe(1.0)],
            snapshots: vec![2.0e-3, 6.0e-3],
        },
        spelling: Default::default(),
    }
}

/// The plane S wave of `../shared/design/3d.md` in a solid: the box of
/// [`solid_p_wave`] along `axis`, its low face along `axis` moved along
/// `motion` by the 1 m/s pulse of 1 ms (the other components free of
/// traction), the faces normal to `motion` sliding (no velocity along `axis`,
/// free of traction otherwise), rollers on the faces normal to the third axis
/// and the far face free. Only the velocity along `motion` and the shear
/// stress of `axis` and `motion` are not zero, and they depend on the
/// coordinate along `axis` alone: line by line it is the bar of E = μ at the
/// same time step.
pub fn solid_s_wave(axis: usize, motion: usize) -> Scenario<3> {
    assert!(
        axis < 3 && motion < 3 && axis != motion,
        "two different axes"
    );
    let mut s = solid_p_wave(axis);
    s.name = Some("solid-s-wave".into());
    let pulse = History::Pulse {
        amplitude: 1.0,
        duration: 1.0e-3,
    };
    let only = |d: usize, history: History| {
        FaceCondition::Velocity(std::array::from_fn(|c| (c == d).then(|| history.clone())))
    };
    let mut boundary = vec![FaceBoundary::whole(
        Face::new(axis, Side::Low),
        only(motion, pulse),
    )];
    for side in [Side::Low, Side::High] {
        boundary.push(FaceBoundary::whole(
            Face::new(motion, side),
            only(axis, History::zero()),
        ));
    }
    for side in [Side::Low, Side::High] {
        boundary.push(FaceBoundary::whole(
            Face::new(3 - axis - motion, side),
            FaceCondition::Roller,
        ));
    }
    s.boundary = boundary;
    s
}

/// An impact on part of a face (`docs/verification-3d.md`, An impact on a
/// patch): a block 0.2 m by 0.1 m by 0.2 m of the shipped P waves' material
/// (`nx` by (nx + 1) / 2 by `nx` particles), fixed on its bottom face, its
/// top pressed down on the square patch of 4 cm by 4 cm at its centre by a
/// velocity of sin⁴ history, 3 m/s at its peak, over 1 ms; vx and vz on the
/// patch free of traction, the rest of the top and the four sides free. The
/// hourglass control damps the mode the patch's edges fill
/// (`kernel.hourglass` = 1); C = 0.7, under the limit of the free corners.
pub fn patch_impact_solid(nx: usize) -> Scenario<3> {
    let impact = History::SmoothPulse {
        amplitude: -3.0,
        duration: 1.0e-3,
    };
    let patch = FaceBoundary {
        face: Face::new(1, Side::High),
        patch: Some([[0.08, 0.12], [0.0, 0.1], [0.08, 0.12]]),
        condition: FaceCondition::Velocity([None, Some(impact), None]),
    };
    Scenario {
        name: Some("patch-impact-solid".into()),
        scheme: SchemeKind::Taylor,
        body: body([0.2, 0.1, 0.2], [nx, nx.div_ceil(2), nx]),
        kernel: KernelSpec {
            hourglass: 1.0,
            ..kernel(0.6)
        },
        material: p_wave_material(),
        zone: Vec::new(),
        time: courant(0.7, 2.0e-3),
        initial: vec![],
        boundary: vec![patch, face("bottom", FaceCondition::Fixed)],
        output: OutputSpec {
            // Under the patch's centre, 1 cm and 5 cm deep, and on the free
            // top 2 cm beyond the patch's edge.
            probes: vec![[0.1, 0.09, 0.1], [0.1, 0.05, 0.1], [0.14, 0.1, 0.1]],
            snapshots: vec![1.0e-3, 2.0e-3],
        },
        spelling: Default::default(),
    }
}
