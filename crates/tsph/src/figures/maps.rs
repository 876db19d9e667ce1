//! The figures of a body's run directory: the probes' histories and colour
//! maps of chosen fields at the snapshots, drawn from `probes.csv` and
//! `snapshots.csv`; a solid's maps are slices, the lattice planes nearest
//! the chosen planes (by default the three mid-planes).

use super::colour_map::ColourMap;
use super::group_by;
use super::plot::{Figure, Panel, Series, Stroke};
use anyhow::Context;
use std::path::Path;
use taylor_sph::dimension::{Dim, Dimension};
use taylor_sph_io::BadInput;

/// The fields mapped when none is chosen.
pub const DEFAULT_FIELDS: [&str; 2] = ["speed", "mises"];

/// Fields computed from the columns: |v|, the von Mises stress
/// sqrt(3/2 s:s) with σzz, and the pressure -(σxx + σyy + σzz)/3.
const DERIVED: [&str; 3] = ["speed", "mises", "pressure"];

/// The names of the axes, as the columns name the coordinates.
const AXES: [&str; 3] = ["x", "y", "z"];

/// The internal variables drawn besides where a probe's column holds a value
/// other than 0 (an inelastic body that has flowed).
const INTERNAL: [&str; 2] = ["kappa", "damage"];

/// The rows of a sample file of a body, by column name.
struct Table {
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
    /// 2 for a plane-strain body, 3 for a solid (the file has a `z` column).
    dimension: usize,
}

impl Table {
    fn read(path: &Path) -> anyhow::Result<Self> {
        let mut reader = csv::Reader::from_path(path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        let header: Vec<String> = reader.headers()?.iter().map(String::from).collect();
        let rows = reader
            .deserialize()
            .collect::<Result<Vec<Vec<f64>>, _>>()
            .with_context(|| format!("{}: not a tsph results file", path.display()))?;
        let dimension = if header.iter().any(|h| h == "z") {
            3
        } else {
            2
        };
        let table = Table {
            header,
            rows,
            dimension,
        };
        let coordinates = ["t"].into_iter().chain(table.axes());
        for name in coordinates
            .chain(table.velocities())
            .chain(table.stresses())
        {
            if table.column(name).is_none() {
                anyhow::bail!("{}: has no column `{name}`", path.display());
            }
        }
        Ok(table)
    }

    fn column(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    /// The names of the coordinates: x, y (and z in a solid).
    fn axes(&self) -> impl Iterator<Item = &'static str> {
        AXES.into_iter().take(self.dimension)
    }

    /// The names of the velocity components.
    fn velocities(&self) -> impl Iterator<Item = &'static str> {
        ["vx", "vy", "vz"].into_iter().take(self.dimension)
    }

    /// The names of the stress components, in the order of the dimension's
    /// tensors.
    fn stresses(&self) -> impl Iterator<Item = &'static str> {
        let names = if self.dimension == 3 {
            Dim::<3>::STRESS
        } else {
            Dim::<2>::STRESS
        };
        names.iter().copied()
    }

    /// The components drawn against time at each probe: the velocities and
    /// the stresses.
    fn histories(&self) -> Vec<&'static str> {
        self.velocities().chain(self.stresses()).collect()
    }

    /// The names a map can show: the columns besides t and the coordinates,
    /// and the derived fields.
    fn fields(&self) -> Vec<&str> {
        let columns = self.header.iter().map(String::as_str);
        columns
            .filter(|c| *c != "t" && !AXES.contains(c))
            .chain(DERIVED)
            .collect()
    }

    /// The value of `field` in every row (a column or a derived field).
    fn values(&self, field: &str) -> Option<Vec<f64>> {
        if let Some(c) = self.column(field) {
            return Some(self.rows.iter().map(|r| r[c]).collect());
        }
        let at = |names: Vec<&str>| -> Vec<usize> {
            names
                .into_iter()
                .map(|name| self.column(name).expect("checked when read"))
                .collect()
        };
        let (velocity, stress) = (
            at(self.velocities().collect()),
            at(self.stresses().collect()),
        );
        let solid = self.dimension == 3;
        let value = |r: &[f64]| -> Option<f64> {
            let s = |k: usize| r[stress[k]];
            Some(match field {
                "speed" => velocity.iter().map(|&c| r[c] * r[c]).sum::<f64>().sqrt(),
                "mises" if solid => Dim::<3>::von_mises(&std::array::from_fn(s)),
                "mises" => Dim::<2>::von_mises(&std::array::from_fn(s)),
                "pressure" if solid => Dim::<3>::pressure(&std::array::from_fn(s)),
                "pressure" => Dim::<2>::pressure(&std::array::from_fn(s)),
                _ => return None,
            })
        };
        self.rows.iter().map(|r| value(r)).collect()
    }

    /// The indices of the rows, grouped by `key` in the order the keys first
    /// appear.
    fn groups<K: PartialEq>(&self, key: impl Fn(&[f64]) -> K) -> Vec<(K, Vec<usize>)> {
        group_by(0..self.rows.len(), |&i| key(&self.rows[i]))
    }
}

/// The unit of a field, by the naming of the columns.
fn unit(field: &str) -> &'static str {
    match field {
        "speed" => "m/s",
        "mises" | "pressure" => "Pa",
        f if f.starts_with('v') => "m/s",
        f if f.starts_with('s') => "Pa",
        // The strains, κ and D are dimensionless.
        _ => "-",
    }
}

/// A plane through a solid, `axis = at`: its map shows the lattice plane
/// nearest it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slice {
    /// 0, 1 or 2: the axis normal to the plane.
    pub axis: usize,
    /// Where the plane crosses it (m).
    pub at: f64,
}

impl std::str::FromStr for Slice {
    type Err = String;

    /// `x=0.05`, `y=0.1`, `z=0`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let expected = || {
            format!("`{s}`: expected AXIS=VALUE with AXIS x, y or z and VALUE in m, e.g. z=0.05")
        };
        let (axis, at) = s.split_once('=').ok_or_else(expected)?;
        let axis = AXES
            .iter()
            .position(|a| *a == axis.trim())
            .ok_or_else(expected)?;
        let at: f64 = at.trim().parse().map_err(|_| expected())?;
        if !at.is_finite() {
            return Err(expected());
        }
        Ok(Self { axis, at })
    }
}

/// The fields, snapshots and slices a body's colour maps show: none given is
/// [`DEFAULT_FIELDS`], every snapshot and, in a solid, its three mid-planes.
#[derive(Debug, Clone, Copy, Default)]
pub struct Maps<'a> {
    pub fields: &'a [String],
    pub snapshots: &'a [usize],
    pub slices: &'a [Slice],
}

/// A lattice plane of a solid: the particles of a snapshot on it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Plane {
    axis: usize,
    /// Its coordinate along `axis`, one of the particles' (m).
    at: f64,
}

impl Plane {
    /// The two axes in the plane, in increasing order.
    fn in_plane(self) -> [usize; 2] {
        match self.axis {
            0 => [1, 2],
            1 => [0, 2],
            _ => [0, 1],
        }
    }

    /// Its coordinate to the µm, without trailing zeros: `0.05`.
    fn coordinate(self) -> String {
        let at = format!("{:.6}", self.at);
        at.trim_end_matches('0').trim_end_matches('.').to_string()
    }

    /// `z0.05`: the axis and the coordinate, as a file name takes them.
    fn tag(self) -> String {
        format!("{}{}", AXES[self.axis], self.coordinate())
    }
}

/// The lattice planes nearest `slices` (the three mid-planes where none is
/// given) among the coordinates of `rows`; a slice outside the body is bad
/// input.
fn planes(table: &Table, rows: &[usize], slices: &[Slice]) -> anyhow::Result<Vec<Plane>> {
    let coordinates = |axis: usize| -> Vec<f64> {
        let c = table.column(AXES[axis]).expect("checked when read");
        let mut values: Vec<f64> = rows.iter().map(|&i| table.rows[i][c]).collect();
        values.sort_by(f64::total_cmp);
        values.dedup();
        values
    };
    let mid = |axis: usize| {
        let c = coordinates(axis);
        Slice {
            axis,
            at: 0.5 * (c[0] + c[c.len() - 1]),
        }
    };
    let chosen: Vec<Slice> = if slices.is_empty() {
        (0..3).map(mid).collect()
    } else {
        slices.to_vec()
    };
    chosen
        .iter()
        .map(|s| {
            let c = coordinates(s.axis);
            let (lo, hi) = (c[0], c[c.len() - 1]);
            let reach = 0.5 * spacing(c.iter().copied());
            if s.at < lo - reach || s.at > hi + reach {
                return Err(BadInput::new(format!(
                    "--slice {}={}: outside the body, whose particles span {} = {lo} to {hi} m",
                    AXES[s.axis], s.at, AXES[s.axis]
                ))
                .into());
            }
            let at = c
                .iter()
                .copied()
                .min_by(|a, b| (a - s.at).abs().total_cmp(&(b - s.at).abs()))
                .expect("a snapshot has particles");
            Ok(Plane { axis: s.axis, at })
        })
        .collect()
}

/// `probes.svg/png` and `map_<field>_<k>.svg/png` for each chosen field and
/// snapshot k of a body's run directory; in a solid
/// `map_<field>_<k>_<axis><at>.svg/png` for each slice.
pub fn plot_body(dir: &Path, name: &str, maps: &Maps) -> anyhow::Result<()> {
    let probes = Table::read(&dir.join("probes.csv"))?;
    let snapshots = Table::read(&dir.join("snapshots.csv"))?;
    let fields = snapshots.fields();
    let t = snapshots.column("t").expect("checked when read");
    let by_time = snapshots.groups(|r| r[t]);
    let chosen: Vec<usize> = if maps.snapshots.is_empty() {
        (0..by_time.len()).collect()
    } else {
        maps.snapshots.to_vec()
    };
    let chosen_fields: Vec<&str> = if maps.fields.is_empty() {
        DEFAULT_FIELDS.to_vec()
    } else {
        maps.fields.iter().map(String::as_str).collect()
    };
    for &k in &chosen {
        if k >= by_time.len() {
            return Err(BadInput::new(format!(
                "--snapshot {k}: {} holds {} snapshots, numbered from 0",
                dir.join("snapshots.csv").display(),
                by_time.len()
            ))
            .into());
        }
    }
    for &field in &chosen_fields {
        if !fields.contains(&field) {
            return Err(BadInput::new(format!(
                "--field {field}: not a field of this run; accepted: {}",
                fields.join(", ")
            ))
            .into());
        }
    }
    let solid = snapshots.dimension == 3;
    if !solid && !maps.slices.is_empty() {
        return Err(BadInput::new(format!(
            "--slice: {} is a plane body's run, mapped whole; slices are of a solid's",
            dir.display()
        ))
        .into());
    }
    let planes: Vec<Option<Plane>> = match by_time.first() {
        Some((_, rows)) if solid => planes(&snapshots, rows, maps.slices)?
            .into_iter()
            .map(Some)
            .collect(),
        _ => vec![None],
    };
    plot_probes(dir, name, &probes)?;
    let column = |axis: usize| snapshots.column(AXES[axis]).expect("checked when read");
    let width = by_time.len().saturating_sub(1).to_string().len();
    for &field in &chosen_fields {
        let values = snapshots.values(field).expect("a checked field");
        for &k in &chosen {
            let (time, rows) = &by_time[k];
            for plane in &planes {
                let [a, b] = plane.map_or([0, 1], Plane::in_plane);
                let (ca, cb) = (column(a), column(b));
                let on =
                    |i: &usize| plane.is_none_or(|p| snapshots.rows[*i][column(p.axis)] == p.at);
                let points: Vec<([f64; 2], f64)> = rows
                    .iter()
                    .filter(|i| on(i))
                    .map(|&i| ([snapshots.rows[i][ca], snapshots.rows[i][cb]], values[i]))
                    .collect();
                let cell = [0, 1].map(|c| spacing(points.iter().map(|p| p.0[c])));
                let (title, stem) = match plane {
                    None => (
                        format!("{name}: {field} at t = {time:.4e} s"),
                        format!("map_{field}_{k:0width$}"),
                    ),
                    Some(p) => (
                        format!(
                            "{name}: {field} at t = {time:.4e} s, {} = {} m",
                            AXES[p.axis],
                            p.coordinate()
                        ),
                        format!("map_{field}_{k:0width$}_{}", p.tag()),
                    ),
                };
                ColourMap {
                    title,
                    label: format!("{field} ({})", unit(field)),
                    axes: [a, b].map(|c| format!("{} (m)", AXES[c])),
                    points,
                    cell,
                }
                .write(dir, &stem)?;
            }
        }
    }
    Ok(())
}

/// The lattice spacing along one axis: the least gap between the distinct
/// coordinates (1 where there is one coordinate).
fn spacing(coordinates: impl Iterator<Item = f64>) -> f64 {
    let mut c: Vec<f64> = coordinates.collect();
    c.sort_by(f64::total_cmp);
    let span = c.last().copied().unwrap_or(0.0) - c.first().copied().unwrap_or(0.0);
    c.windows(2)
        .map(|w| w[1] - w[0])
        .filter(|gap| *gap > 1e-9 * span)
        .fold(None, |least: Option<f64>, gap| {
            Some(least.map_or(gap, |l| l.min(gap)))
        })
        .unwrap_or(1.0)
}

/// One panel per velocity and stress component, and per variable of [`INTERNAL`]
/// that some probe has seen other than 0, a curve per probe.
fn plot_probes(dir: &Path, name: &str, probes: &Table) -> anyhow::Result<()> {
    let at = |c: &str| probes.column(c).expect("checked when read");
    let t = at("t");
    let coordinates: Vec<usize> = probes.axes().map(at).collect();
    let by_probe = probes.groups(|r| coordinates.iter().map(|&c| r[c]).collect::<Vec<f64>>());
    if by_probe.is_empty() {
        return Ok(());
    }
    let internal = INTERNAL.into_iter().filter(|&name| {
        probes
            .column(name)
            .is_some_and(|c| probes.rows.iter().any(|r| r[c] != 0.0))
    });
    let panels = probes
        .histories()
        .into_iter()
        .chain(internal)
        .map(|component| {
            let c = at(component);
            let series = by_probe
                .iter()
                .enumerate()
                .map(|(k, (position, rows))| Series {
                    label: format!(
                        "({}) m",
                        position
                            .iter()
                            .map(|c| format!("{c:.4}"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                    points: rows
                        .iter()
                        .map(|&i| (probes.rows[i][t], probes.rows[i][c]))
                        .collect(),
                    stroke: Stroke::Solid,
                    colour: Some(k),
                })
                .collect();
            Panel {
                title: format!("{name}: {component} at the probes"),
                x_label: "t (s)".into(),
                y_label: format!("{component} ({})", unit(component)),
                series,
                log_y: false,
                y_limits: None,
            }
        })
        .collect();
    Figure { panels }.write(dir, "probes")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(rows: Vec<Vec<f64>>) -> Table {
        Table {
            header: ["t", "x", "y", "vx", "vy", "sxx", "syy", "sxy", "szz"]
                .map(String::from)
                .to_vec(),
            rows,
            dimension: 2,
        }
    }

    #[test]
    fn derived_fields_follow_their_definitions() {
        // Uniaxial stress 2 with a shear 1: q = sqrt(4 + 3) by sqrt(3/2 s:s).
        let t = table(vec![vec![0.0, 0.0, 0.0, 3.0, 4.0, 2.0, 0.0, 1.0, 0.0]]);
        assert_eq!(t.values("speed").unwrap(), [5.0]);
        assert!((t.values("mises").unwrap()[0] - 7f64.sqrt()).abs() < 1e-15);
        assert_eq!(t.values("pressure").unwrap(), [-2.0 / 3.0]);
        assert_eq!(t.values("sxy").unwrap(), [1.0]);
        assert!(t.values("x-velocity").is_none());
        assert_eq!(
            t.fields(),
            ["vx", "vy", "sxx", "syy", "sxy", "szz", "speed", "mises", "pressure"]
        );
    }

    #[test]
    fn a_solids_derived_fields_take_the_third_components() {
        let header = ["t", "x", "y", "z", "vx", "vy", "vz"]
            .into_iter()
            .chain(Dim::<3>::STRESS.iter().copied())
            .map(String::from)
            .collect();
        // Pure shear sxz = 1: q = sqrt(3); v = (1, 2, 2).
        let t = Table {
            header,
            rows: vec![vec![
                0.0, 0.0, 0.0, 0.0, 1.0, 2.0, 2.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0,
            ]],
            dimension: 3,
        };
        assert_eq!(t.values("speed").unwrap(), [3.0]);
        assert!((t.values("mises").unwrap()[0] - 3f64.sqrt()).abs() < 1e-15);
        assert_eq!(t.values("pressure").unwrap(), [0.0]);
        assert_eq!(
            t.histories(),
            ["vx", "vy", "vz", "sxx", "syy", "szz", "sxy", "sxz", "syz"]
        );
        assert!(!t.fields().contains(&"z"));
        // Rows on the lattice z = 0, 0.1, 0.2: the plane nearest 0.12 is 0.1,
        // the mid-plane 0.1; 0.26 lies beyond half a spacing of the body.
        let t = Table {
            rows: (0..3)
                .map(|k| {
                    let mut r = t.rows[0].clone();
                    r[3] = 0.1 * f64::from(k);
                    r
                })
                .collect(),
            ..t
        };
        let rows = [0, 1, 2];
        let at = |slices: &[Slice]| -> Vec<f64> {
            planes(&t, &rows, slices)
                .unwrap()
                .iter()
                .map(|p| p.at)
                .collect()
        };
        assert_eq!(at(&[Slice { axis: 2, at: 0.12 }]), [0.1]);
        assert_eq!(at(&[]), [0.0, 0.0, 0.1]);
        assert!(planes(&t, &rows, &[Slice { axis: 2, at: 0.26 }]).is_err());
    }

    #[test]
    fn slices_parse_as_an_axis_and_a_coordinate() {
        assert_eq!("z=0.05".parse(), Ok(Slice { axis: 2, at: 0.05 }));
        assert_eq!("x = -1e-2".parse(), Ok(Slice { axis: 0, at: -0.01 }));
        for bad in ["w=1", "z", "z=", "y=inf", "0.05"] {
            let error = bad.parse::<Slice>().unwrap_err();
            assert!(error.contains("expected AXIS=VALUE"), "{bad}: {error}");
        }
        let plane = Plane { axis: 2, at: 0.05 };
        assert_eq!((plane.tag(), plane.in_plane()), ("z0.05".into(), [0, 1]));
        assert_eq!(Plane { axis: 0, at: 0.0 }.tag(), "x0");
    }

    #[test]
    fn the_spacing_is_the_least_gap_between_distinct_coordinates() {
        assert_eq!(spacing([0.0, 0.5, 0.5, 0.25, 1.0].into_iter()), 0.25);
        assert_eq!(spacing([2.0, 2.0].into_iter()), 1.0);
    }

    #[test]
    fn units_follow_the_column_names() {
        assert_eq!(unit("vy"), "m/s");
        assert_eq!(unit("szz"), "Pa");
        assert_eq!(unit("mises"), "Pa");
        assert_eq!(unit("damage"), "-");
    }
}
