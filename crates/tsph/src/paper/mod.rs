//! `tsph paper`: every numerical result of section 4 of the paper, regenerated
//! from the scenarios built into the library, and put next to what the paper
//! claims in `REPORT.md`: the report's model (`report.rs`), one file per
//! section of the paper, and the comparison of the schemes.

#[cfg(test)]
mod agree;
mod report;
mod schemes;
mod section_4_1;
mod section_4_2;
mod section_4_3;

use crate::progress::Progress;
use clap::Args;
use report::{markdown, Report, INTRO, OUTRO};
use std::path::PathBuf;
use std::time::Instant;
use taylor_sph_io::output::OutputDir;

#[derive(Debug, Args)]
pub struct PaperArgs {
    /// Output directory, created if missing; refused if not empty, unless --force.
    #[arg(long, short, default_value = "results/paper")]
    pub out: PathBuf,
    /// Replace the results of an earlier reproduction in a non-empty directory.
    #[arg(long)]
    pub force: bool,
    /// Also write DIR/paper-reproduction.md and DIR/img/paper/*.png (e.g. --docs docs).
    #[arg(long, value_name = "DIR")]
    pub docs: Option<PathBuf>,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Width of the figures in the documentation (pixels).
const DOCS_WIDTH: u32 = 640;

pub fn paper(args: PaperArgs) -> anyhow::Result<()> {
    let start = Instant::now();
    let out = OutputDir::prepare(&args.out, args.force)?;
    let mut progress = Progress::new(5, "parts", args.quiet);
    let report = reproduce(&mut progress)?;
    progress.finish();
    let data = out.path().join("data");
    std::fs::create_dir_all(&data)?;
    let data = OutputDir::existing(&data);
    for f in &report.figures {
        f.figure.write(out.path(), f.stem)?;
        data.write(&format!("{}.csv", f.stem), &f.figure.data_csv()?)?;
    }
    out.write("REPORT.md", markdown(&report, "").as_bytes())?;
    if let Some(docs) = &args.docs {
        let img = docs.join("img").join("paper");
        std::fs::create_dir_all(&img)?;
        let img_dir = OutputDir::existing(&img);
        for f in &report.figures {
            img_dir.write(&format!("{}.png", f.stem), &f.figure.png(DOCS_WIDTH)?)?;
        }
        OutputDir::existing(docs).write(
            "paper-reproduction.md",
            markdown(&report, "img/paper/").as_bytes(),
        )?;
    }
    say!(
        "reproduced section 4 of the paper in {:.2} s: {}",
        start.elapsed().as_secs_f64(),
        args.out.join("REPORT.md").display()
    );
    Ok(())
}

fn reproduce(progress: &mut Progress) -> anyhow::Result<Report> {
    let mut report = Report {
        claims: Vec::new(),
        figures: Vec::new(),
        body: INTRO.to_string(),
    };
    section_4_1::reproduce(&mut report)?;
    progress.set(1);
    section_4_2::reproduce(&mut report)?;
    progress.set(3);
    section_4_3::reproduce(&mut report)?;
    progress.set(4);
    schemes::reproduce(&mut report)?;
    progress.set(5);
    report.body.push_str(OUTRO);
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::agree::reports_agree;
    use super::*;

    /// The committed docs/paper-reproduction.md is what `tsph paper --docs docs`
    /// writes: the same text, and every number within 1e-3 relative (the report
    /// prints 4 significant digits, so only a rounding flip may differ).
    #[test]
    fn the_committed_reproduction_is_what_the_command_produces() {
        let committed = std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../docs/paper-reproduction.md"
        ))
        .expect("docs/paper-reproduction.md is committed");
        let report = reproduce(&mut Progress::new(5, "parts", true)).unwrap();
        let fresh = markdown(&report, "img/paper/");
        if let Err(e) = reports_agree(&fresh, &committed, 1e-3) {
            panic!("docs/paper-reproduction.md is out of date ({e}): regenerate it with `cargo run --release -p tsph -- paper --out results/paper --force --docs docs`");
        }
        for f in &report.figures {
            let png = format!(
                "{}/../../docs/img/paper/{}.png",
                env!("CARGO_MANIFEST_DIR"),
                f.stem
            );
            assert!(
                std::path::Path::new(&png).is_file(),
                "{png} is not committed"
            );
        }
    }
}
