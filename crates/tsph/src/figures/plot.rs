//! Figures as SVG and PNG: line charts in one or more stacked panels, with
//! labelled axes and units. PNG text uses a font built into the binary, so no
//! system font is needed.

use anyhow::{anyhow, Context};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;
use taylor_sph_io::records::{cell, table_csv};

/// DejaVu Sans (Bitstream Vera license, assets/DejaVuSans-LICENSE.txt).
const FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");
static FONT_ONCE: Once = Once::new();

pub(crate) fn register_font() {
    FONT_ONCE.call_once(|| {
        // The font is a fixed asset of the binary; the unit test below checks that
        // it registers.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stroke {
    Solid,
    /// Dashed, for reference solutions.
    Dashed,
    /// Markers joined by a line, for sampled values (sweeps).
    Points,
}

/// One curve of a panel.
#[derive(Debug, Clone)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub stroke: Stroke,
    /// Index into the palette; `None` takes the series' own index.
    pub colour: Option<usize>,
}

/// One chart: axes, labels and curves.
#[derive(Debug, Clone)]
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    /// Logarithmic y axis (positive values only are drawn).
    pub log_y: bool,
    /// The y axis's range, where the data's would hide the curves that
    /// matter (a scheme that diverges): a curve is drawn up to where it
    /// leaves the range, and a dashed vertical line marks where it did. The
    /// data of the figure keeps every point.
    pub y_limits: Option<(f64, f64)>,
}

/// Panels stacked vertically, written as `stem.svg` and `stem.png` into a directory.
#[derive(Debug, Clone)]
pub struct Figure {
    pub panels: Vec<Panel>,
}

/// The width figures are drawn at (px).
pub(crate) const WIDTH: u32 = 900;
const PANEL_HEIGHT: u32 = 380;

/// A picture plotters draws on any backend: a figure of panels, a colour map.
pub(crate) trait Picture {
    /// Its size in pixels when drawn `width` wide.
    fn size(&self, width: u32) -> (u32, u32);

    /// Draws it on `root`.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static;
}

/// Writes `dir/stem.svg` and `dir/stem.png` of `picture`, each whole
/// (temporary file, then rename).
pub(crate) fn write_picture(picture: &impl Picture, dir: &Path, stem: &str) -> anyhow::Result<()> {
    let out = taylor_sph_io::output::OutputDir::existing(dir);
    out.write(&format!("{stem}.svg"), svg(picture)?.as_bytes())?;
    out.write(&format!("{stem}.png"), &png(picture, WIDTH)?)
}

/// `picture` as SVG text, [`WIDTH`] pixels wide.
fn svg(picture: &impl Picture) -> anyhow::Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, picture.size(WIDTH)).into_drawing_area();
        picture.draw(&root)?;
        root.present()
            .map_err(|e| anyhow!("cannot draw the SVG: {e}"))?;
    }
    Ok(svg)
}

/// `picture` as PNG bytes, `width` pixels wide.
fn png(picture: &impl Picture, width: u32) -> anyhow::Result<Vec<u8>> {
    let (width, height) = picture.size(width);
    let mut pixels = vec![0u8; (width * height * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, (width, height)).into_drawing_area();
        picture.draw(&root)?;
        root.present()
            .map_err(|e| anyhow!("cannot draw the PNG: {e}"))?;
    }
    image_png(&pixels, width, height)
}

impl Figure {
    /// Writes `dir/stem.svg` and `dir/stem.png`, each whole (temporary file, then rename).
    pub fn write(&self, dir: &Path, stem: &str) -> anyhow::Result<()> {
        write_picture(self, dir, stem)
    }

    /// The figure as PNG bytes, `width` pixels wide.
    pub fn png(&self, width: u32) -> anyhow::Result<Vec<u8>> {
        png(self, width)
    }

    /// The data of every curve, as CSV with the columns `panel,series,x,y`.
    pub fn data_csv(&self) -> anyhow::Result<Vec<u8>> {
        let header = ["panel", "series", "x", "y"].map(String::from);
        let rows: Vec<[String; 4]> = self
            .panels
            .iter()
            .flat_map(|p| p.series.iter().map(move |s| (p, s)))
            .flat_map(|(p, s)| {
                s.points.iter().map(move |&(x, y)| {
                    [
                        p.title.clone(),
                        s.label.clone(),
                        cell(Some(x)),
                        cell(Some(y)),
                    ]
                })
            })
            .collect();
        table_csv(&header, &rows)
    }
}

impl Picture for Figure {
    fn size(&self, width: u32) -> (u32, u32) {
        (
            width,
            PANEL_HEIGHT * width / WIDTH * self.panels.len().max(1) as u32,
        )
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        register_font();
        root.fill(&WHITE).map_err(|e| anyhow!("{e}"))?;
        let areas = root.split_evenly((self.panels.len().max(1), 1));
        for (panel, area) in self.panels.iter().zip(&areas) {
            panel
                .draw(area)
                .map_err(|e| anyhow!("cannot draw `{}`: {e}", panel.title))?;
        }
        Ok(())
    }
}

/// PNG bytes of an RGB buffer.
fn image_png(pixels: &[u8], width: u32, height: u32) -> anyhow::Result<Vec<u8>> {
    let mut bytes = Vec::new();
    let encoder = image::codecs::png::PngEncoder::new(&mut bytes);
    image::ImageEncoder::write_image(
        encoder,
        pixels,
        width,
        height,
        image::ExtendedColorType::Rgb8,
    )
    .context("cannot encode the PNG")?;
    Ok(bytes)
}

const COLOURS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// The range of the data, widened by 5 % (and made non-empty).
fn padded(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    if span <= 0.0 {
        let pad = if lo == 0.0 { 1.0 } else { 0.05 * lo.abs() };
        return (lo - pad, hi + pad);
    }
    (lo - 0.05 * span, hi + 0.05 * span)
}

/// A tick label: plain decimals for moderate magnitudes, scientific otherwise,
/// and 0 for values that are round-off next to the axis range.
pub(crate) fn tick(v: f64, (lo, hi): (f64, f64)) -> String {
    let span = (hi - lo).abs();
    if v.abs() <= 1e-9 * span {
        return "0".into();
    }
    let magnitude = lo.abs().max(hi.abs());
    if (1e-3..1e5).contains(&magnitude) {
        let decimals = (2.0 - span.log10().floor()).clamp(0.0, 6.0) as usize;
        format!("{v:.decimals$}")
    } else {
        format!("{v:.2e}")
    }
}

impl Panel {
    /// Where series `s` first leaves the y limits: its index and x.
    fn exit(&self, s: &Series) -> Option<(usize, f64)> {
        let (lo, hi) = self.y_limits?;
        s.points
            .iter()
            .position(|p| !(lo..=hi).contains(&p.1))
            .map(|i| (i, s.points[i].0))
    }

    /// A dashed vertical line, in the series' colour, where each series
    /// leaves the y limits.
    fn draw_exits<DB: DrawingBackend, X, Y>(
        &self,
        chart: &mut ChartContext<'_, DB, Cartesian2d<X, Y>>,
        (lo, hi): (f64, f64),
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
    where
        X: Ranged<ValueType = f64>,
        Y: Ranged<ValueType = f64>,
    {
        for (k, s) in self.series.iter().enumerate() {
            let Some((_, x)) = self.exit(s) else {
                continue;
            };
            let colour = COLOURS[s.colour.unwrap_or(k) % COLOURS.len()];
            chart
                .draw_series(DashedLineSeries::new(
                    vec![(x, lo), (x, hi)],
                    4,
                    4,
                    colour.stroke_width(1),
                ))?
                .label(format!("{}: off the axis from {x:.3e}", s.label))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(1))
                });
        }
        Ok(())
    }

    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let xs = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.0));
        let (x0, x1) = padded(xs);
        let mut builder = ChartBuilder::on(area);
        builder
            .caption(&self.title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(85);
        if self.log_y {
            let ys = self
                .series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.1))
                .filter(|y| *y > 0.0);
            let (lo, hi) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
            let (lo, hi) = if lo.is_finite() {
                (lo / 2.0, hi * 2.0)
            } else {
                (1e-16, 1.0)
            };
            let mut chart = builder.build_cartesian_2d(x0..x1, (lo..hi).log_scale())?;
            let xr = (x0, x1);
            chart
                .configure_mesh()
                .x_label_formatter(&|x| tick(*x, xr))
                .x_desc(&self.x_label)
                .y_desc(&self.y_label)
                .y_label_formatter(&|y| format!("{y:.0e}"))
                .label_style(("sans-serif", 14))
                .draw()?;
            self.draw_series(&mut chart, |p| p.1 > 0.0)?;
            chart
                .configure_series_labels()
                .border_style(BLACK)
                .background_style(WHITE.mix(0.8))
                .label_font(("sans-serif", 14))
                .draw()?;
        } else {
            let ys = self
                .series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.1));
            let (y0, y1) = self.y_limits.unwrap_or_else(|| padded(ys));
            let mut chart = builder.build_cartesian_2d(x0..x1, y0..y1)?;
            let (xr, yr) = ((x0, x1), (y0, y1));
            chart
                .configure_mesh()
                .x_desc(&self.x_label)
                .y_desc(&self.y_label)
                .x_label_formatter(&|x| tick(*x, xr))
                .y_label_formatter(&|y| tick(*y, yr))
                .label_style(("sans-serif", 14))
                .draw()?;
            self.draw_series(&mut chart, |_| true)?;
            if let Some(limits) = self.y_limits {
                self.draw_exits(&mut chart, limits)?;
            }
            chart
                .configure_series_labels()
                .border_style(BLACK)
                .background_style(WHITE.mix(0.8))
                .label_font(("sans-serif", 14))
                .draw()?;
        }
        Ok(())
    }

    fn draw_series<DB: DrawingBackend, X, Y>(
        &self,
        chart: &mut ChartContext<'_, DB, Cartesian2d<X, Y>>,
        keep: impl Fn(&(f64, f64)) -> bool,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
    where
        X: Ranged<ValueType = f64>,
        Y: Ranged<ValueType = f64>,
    {
        for (k, s) in self.series.iter().enumerate() {
            let colour = COLOURS[s.colour.unwrap_or(k) % COLOURS.len()];
            let inside = self.exit(s).map_or(s.points.len(), |(i, _)| i);
            let points: Vec<(f64, f64)> = s.points[..inside]
                .iter()
                .copied()
                .filter(|p| keep(p))
                .collect();
            let style = colour.stroke_width(2);
            let drawn = match s.stroke {
                Stroke::Solid => chart.draw_series(LineSeries::new(points, style))?,
                Stroke::Dashed => chart.draw_series(DashedLineSeries::new(
                    points,
                    8,
                    5,
                    colour.stroke_width(2),
                ))?,
                Stroke::Points => {
                    chart.draw_series(LineSeries::new(points.clone(), colour.stroke_width(1)))?;
                    chart.draw_series(
                        points
                            .into_iter()
                            .map(|p| Circle::new(p, 4, colour.filled())),
                    )?
                }
            };
            drawn.label(s.label.clone()).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_plain_for_moderate_ranges_and_drop_round_off() {
        assert_eq!(tick(0.25, (0.0, 1.0)), "0.25");
        assert_eq!(tick(-5.5e-17, (-0.4, 1.2)), "0");
        assert_eq!(tick(-4.0e5, (-1e6, 0.0)), "-4.00e5");
        assert_eq!(tick(2.0e-3, (0.0, 7.5e-3)), "0.00200");
    }

    #[test]
    fn the_built_in_font_registers() {
        assert!(plotters::style::register_font("test-sans", FontStyle::Normal, FONT).is_ok());
    }

    #[test]
    fn a_figure_is_written_as_svg_and_png_with_its_text() {
        let dir = tempfile::tempdir().unwrap();
        let figure = Figure {
            panels: vec![Panel {
                title: "Stress at x = 1 m".into(),
                x_label: "t (s)".into(),
                y_label: "sigma (Pa)".into(),
                series: vec![Series {
                    label: "Taylor-SPH".into(),
                    points: (0..50)
                        .map(|i| (i as f64, (i as f64 * 0.2).sin()))
                        .collect(),
                    stroke: Stroke::Solid,
                    colour: None,
                }],
                log_y: false,
                y_limits: None,
            }],
        };
        figure.write(dir.path(), "test").unwrap();
        let svg = std::fs::read_to_string(dir.path().join("test.svg")).unwrap();
        assert!(svg.contains("Stress at x = 1 m") && svg.contains("sigma (Pa)"));
        let png = std::fs::read(dir.path().join("test.png")).unwrap();
        assert_eq!(&png[1..4], b"PNG");
    }
}
