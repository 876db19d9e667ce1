//! The figures of a body's run directory: the probes' histories and colour
//! maps of chosen fields at the snapshots, drawn from `probes.csv` and
//! `snapshots.csv`.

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

/// The components drawn against time at each probe.
const HISTORIES: [&str; 6] = ["vx", "vy", "sxx", "syy", "sxy", "szz"];

/// The internal variables drawn besides where a probe's column holds a value
/// other than 0 (an inelastic body that has flowed).
const INTERNAL: [&str; 2] = ["kappa", "damage"];

/// The rows of a sample file of a body, by column name.
struct Table {
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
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
        let table = Table { header, rows };
        for name in ["t", "x", "y", "vx", "vy", "sxx", "syy", "sxy", "szz"] {
            if table.column(name).is_none() {
                anyhow::bail!("{}: has no column `{name}`", path.display());
            }
        }
        Ok(table)
    }

    fn column(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    /// The names a map can show: the columns besides t, x and y, and the
    /// derived fields.
    fn fields(&self) -> Vec<&str> {
        let columns = self.header.iter().map(String::as_str);
        columns
            .filter(|c| !["t", "x", "y"].contains(c))
            .chain(DERIVED)
            .collect()
    }

    /// The value of `field` in every row (a column or a derived field).
    fn values(&self, field: &str) -> Option<Vec<f64>> {
        if let Some(c) = self.column(field) {
            return Some(self.rows.iter().map(|r| r[c]).collect());
        }
        let columns = HISTORIES.map(|name| self.column(name).expect("checked when read"));
        let f: fn(&[f64], [usize; 6]) -> f64 = match field {
            "speed" => |r, [vx, vy, ..]| r[vx].hypot(r[vy]),
            "mises" => |r, [_, _, sxx, syy, sxy, szz]| {
                Dim::<2>::von_mises(&[r[sxx], r[syy], r[sxy], r[szz]])
            },
            "pressure" => |r, [_, _, sxx, syy, sxy, szz]| {
                Dim::<2>::pressure(&[r[sxx], r[syy], r[sxy], r[szz]])
            },
            _ => return None,
        };
        Some(self.rows.iter().map(|r| f(r, columns)).collect())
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

/// The fields and snapshots a body's colour maps show: none given is
/// [`DEFAULT_FIELDS`] and every snapshot.
#[derive(Debug, Clone, Copy, Default)]
pub struct Maps<'a> {
    pub fields: &'a [String],
    pub snapshots: &'a [usize],
}

/// `probes.svg/png` and `map_<field>_<k>.svg/png` for each chosen field and
/// snapshot k of a body's run directory.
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
    plot_probes(dir, name, &probes)?;
    let (x, y) = (
        snapshots.column("x").expect("checked when read"),
        snapshots.column("y").expect("checked when read"),
    );
    let width = by_time.len().saturating_sub(1).to_string().len();
    for &field in &chosen_fields {
        let values = snapshots.values(field).expect("a checked field");
        for &k in &chosen {
            let (time, rows) = &by_time[k];
            let position = |i: usize| [snapshots.rows[i][x], snapshots.rows[i][y]];
            let points: Vec<([f64; 2], f64)> =
                rows.iter().map(|&i| (position(i), values[i])).collect();
            let cell = [0, 1].map(|c| spacing(points.iter().map(|p| p.0[c])));
            ColourMap {
                title: format!("{name}: {field} at t = {time:.4e} s"),
                label: format!("{field} ({})", unit(field)),
                points,
                cell,
            }
            .write(dir, &format!("map_{field}_{k:0width$}"))?;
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

/// One panel per component of [`HISTORIES`], and per variable of [`INTERNAL`]
/// that some probe has seen other than 0, a curve per probe.
fn plot_probes(dir: &Path, name: &str, probes: &Table) -> anyhow::Result<()> {
    let at = |c: &str| probes.column(c).expect("checked when read");
    let (t, x, y) = (at("t"), at("x"), at("y"));
    let by_probe = probes.groups(|r| (r[x], r[y]));
    if by_probe.is_empty() {
        return Ok(());
    }
    let internal = INTERNAL.into_iter().filter(|&name| {
        probes
            .column(name)
            .is_some_and(|c| probes.rows.iter().any(|r| r[c] != 0.0))
    });
    let panels = HISTORIES
        .into_iter()
        .chain(internal)
        .map(|component| {
            let c = at(component);
            let series = by_probe
                .iter()
                .enumerate()
                .map(|(k, ((px, py), rows))| Series {
                    label: format!("({px:.4}, {py:.4}) m"),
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
