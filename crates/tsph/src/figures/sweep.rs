//! The figures of a sweep: the relative errors at each snapshot against
//! each varied key.

use super::plot::{Figure, Panel, Stroke};
use super::{panel, series};
use anyhow::Context;
use serde::Deserialize;
use std::path::Path;

#[derive(Debug, Deserialize)]
struct SweepMeta {
    varied: Vec<String>,
    snapshots: Vec<f64>,
}

/// `sweep_<key>.svg`/`.png` of a sweep directory: the relative errors at each snapshot
/// against each varied key, one curve per value of the other keys.
pub fn plot_sweep(dir: &Path) -> anyhow::Result<()> {
    let meta_path = dir.join("sweep.json");
    let meta: SweepMeta = serde_json::from_str(
        &std::fs::read_to_string(&meta_path)
            .with_context(|| format!("cannot read {}", meta_path.display()))?,
    )
    .with_context(|| format!("{}: not a tsph sweep file", meta_path.display()))?;
    let mut reader = csv::Reader::from_path(dir.join("sweep.csv"))?;
    let header: Vec<String> = reader.headers()?.iter().map(String::from).collect();
    let records: Vec<csv::StringRecord> = reader.records().collect::<Result<_, _>>()?;
    let column = |name: &str| header.iter().position(|h| h == name);
    let number = |r: &csv::StringRecord, c: usize| r.get(c).and_then(|v| v.parse::<f64>().ok());
    for (k, key) in meta.varied.iter().enumerate() {
        let mut l2 = Vec::new();
        let mut energy = Vec::new();
        // Curves: one per value of the other varied keys and per snapshot time.
        let mut groups: Vec<(String, Vec<&csv::StringRecord>)> = Vec::new();
        for r in &records {
            let others: Vec<String> = meta
                .varied
                .iter()
                .enumerate()
                .filter(|(j, _)| *j != k)
                .map(|(j, name)| format!("{name} = {}", &r[j]))
                .collect();
            let label = others.join(", ");
            match groups.iter_mut().find(|g| g.0 == label) {
                Some(g) => g.1.push(r),
                None => groups.push((label, vec![r])),
            }
        }
        let mut colour = 0;
        for (label, rows) in &groups {
            for t in &meta.snapshots {
                let (Some(cl), Some(ce)) = (
                    column(&format!("l2_velocity_error@{t}")),
                    column(&format!("energy_error@{t}")),
                ) else {
                    continue;
                };
                let name = if label.is_empty() {
                    format!("t = {t:.4e} s")
                } else {
                    format!("{label}, t = {t:.4e} s")
                };
                let pick = |c: usize| -> Vec<(f64, f64)> {
                    rows.iter()
                        .filter_map(|r| Some((r.get(k)?.parse::<f64>().ok()?, number(r, c)?)))
                        .collect()
                };
                l2.push(series(name.clone(), pick(cl), Stroke::Points, colour));
                energy.push(series(name, pick(ce), Stroke::Points, colour));
                colour += 1;
            }
        }
        let stem = format!("sweep_{}", key.replace(['.', '[', ']'], "_"));
        let log = |mut p: Panel| {
            p.log_y = true;
            p
        };
        Figure {
            panels: vec![
                log(panel(
                    format!("relative L2 error of velocity (eq. 35) against {key}"),
                    key,
                    "relative L2 error",
                    l2,
                )),
                log(panel(
                    format!("relative energy-norm error of stress (eq. 36) against {key}"),
                    key,
                    "relative energy error",
                    energy,
                )),
            ],
        }
        .write(dir, &stem)?;
    }
    Ok(())
}
