//! Colour maps of a field over a body, as SVG and PNG: each real particle is
//! a filled cell of the lattice's spacing, centred on it, coloured on the
//! scale drawn beside the body.
//!
//! Where the body has no particle (a hole) the map is grey. A field that
//! takes both signs is drawn on a diverging scale, blue through
//! white to red, symmetric about zero, so that white is zero; any other field
//! on viridis from its least to its largest value.

use super::plot::{register_font, tick, write_picture, Picture};
use anyhow::anyhow;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::colors::colormaps::{DerivedColorMap, ViridisRGB};
use std::path::Path;

/// A field over the real particles of a body.
#[derive(Debug, Clone)]
pub struct ColourMap {
    pub title: String,
    /// The field and its unit, e.g. `sxx (Pa)`.
    pub label: String,
    /// The labels of the horizontal and vertical axes, e.g. `x (m)`.
    pub axes: [String; 2],
    /// Each particle's position (m) and value.
    pub points: Vec<([f64; 2], f64)>,
    /// The lattice spacing (dx, dy) (m): the size of each particle's cell.
    pub cell: [f64; 2],
}

/// The scale of a map: a value's colour.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Scale {
    /// Blue at -bound, white at 0, red at +bound.
    Diverging { bound: f64 },
    /// Viridis from `lo` to `hi`.
    Sequential { lo: f64, hi: f64 },
    /// A field uniform to round-off: one colour, the middle of viridis, on
    /// the range `lo` to `hi` around it.
    Uniform { lo: f64, hi: f64 },
}

/// The spread, relative to the values, below which a one-signed field counts
/// as uniform: a thousand times the round-off of sums of a few hundred terms.
const UNIFORM: f64 = 1e-10;

const BLUE_END: RGBColor = RGBColor(59, 76, 192);
const RED_END: RGBColor = RGBColor(180, 4, 38);

impl Scale {
    /// The scale of `values`: diverging where they take both signs, else
    /// sequential over their range, widened where it is empty or round-off
    /// ([`UNIFORM`] of the values' size): a field uniform but for its last
    /// bits is drawn in one colour, not as noise.
    fn of(values: impl Iterator<Item = f64>) -> Self {
        let (lo, hi) = values
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        if !lo.is_finite() {
            return Scale::Sequential { lo: 0.0, hi: 1.0 };
        }
        if lo < 0.0 && hi > 0.0 {
            return Scale::Diverging {
                bound: lo.abs().max(hi),
            };
        }
        if hi - lo > UNIFORM * lo.abs().max(hi.abs()) {
            Scale::Sequential { lo, hi }
        } else {
            let pad = if lo == 0.0 { 1.0 } else { 0.05 * lo.abs() };
            Scale::Uniform {
                lo: lo - pad,
                hi: hi + pad,
            }
        }
    }

    fn range(self) -> (f64, f64) {
        match self {
            Scale::Diverging { bound } => (-bound, bound),
            Scale::Sequential { lo, hi } | Scale::Uniform { lo, hi } => (lo, hi),
        }
    }

    /// The colour of `v`, clamped to the scale's range.
    fn colour(self, v: f64) -> RGBColor {
        let (lo, hi) = self.range();
        let v = if v.is_finite() { v.clamp(lo, hi) } else { lo };
        match self {
            Scale::Diverging { .. } => {
                DerivedColorMap::new(&[BLUE_END, WHITE, RED_END]).get_color_normalized(v, lo, hi)
            }
            Scale::Sequential { .. } => ViridisRGB.get_color_normalized(v, lo, hi),
            Scale::Uniform { .. } => ViridisRGB.get_color(0.5),
        }
    }
}

/// The colour of what is not the body.
const VOID: RGBColor = RGBColor(190, 190, 190);
/// The colour bar's width, with its tick labels (px).
const BAR: u32 = 130;
/// What the caption and the axes take around the body (px).
const FRAME: (u32, u32) = (24 + 60, 24 + 40 + 45);

impl ColourMap {
    /// Writes `dir/stem.svg` and `dir/stem.png`, each whole.
    pub fn write(&self, dir: &Path, stem: &str) -> anyhow::Result<()> {
        write_picture(self, dir, stem)
    }

    /// The body's extent, cells included: (x0, x1), (y0, y1).
    fn extent(&self) -> ((f64, f64), (f64, f64)) {
        let [hx, hy] = self.cell.map(|c| c / 2.0);
        let fold = |k: usize| {
            self.points
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), (p, _)| {
                    (a.min(p[k]), b.max(p[k]))
                })
        };
        let ((x0, x1), (y0, y1)) = (fold(0), fold(1));
        ((x0 - hx, x1 + hx), (y0 - hy, y1 + hy))
    }

    fn draw_body<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        scale: Scale,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let ((x0, x1), (y0, y1)) = self.extent();
        let mut chart = ChartBuilder::on(area)
            .caption(&self.title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(&self.axes[0])
            .y_desc(&self.axes[1])
            .label_style(("sans-serif", 14))
            .draw()?;
        // Grey where the body has no particle: its holes and notches.
        chart.draw_series(std::iter::once(Rectangle::new(
            [(x0, y0), (x1, y1)],
            VOID.filled(),
        )))?;
        let [hx, hy] = self.cell.map(|c| c / 2.0);
        chart.draw_series(self.points.iter().map(|&([x, y], v)| {
            Rectangle::new(
                [(x - hx, y - hy), (x + hx, y + hy)],
                scale.colour(v).filled(),
            )
        }))?;
        Ok(())
    }

    fn draw_bar<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        scale: Scale,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let (lo, hi) = scale.range();
        let mut chart = ChartBuilder::on(area)
            .margin_top(52)
            .margin_bottom(57)
            .margin_right(12)
            .y_label_area_size(85)
            .build_cartesian_2d(0.0..1.0, lo..hi)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_desc(&self.label)
            .y_label_formatter(&|v| tick(*v, (lo, hi)))
            .label_style(("sans-serif", 13))
            .draw()?;
        const STEPS: usize = 128;
        let step = (hi - lo) / STEPS as f64;
        chart.draw_series((0..STEPS).map(|k| {
            let v = lo + step * k as f64;
            Rectangle::new(
                [(0.0, v), (1.0, v + step)],
                scale.colour(v + step / 2.0).filled(),
            )
        }))?;
        Ok(())
    }
}

impl Picture for ColourMap {
    /// The body drawn to scale where its aspect allows, between 160 px and
    /// twice its width high (a specimen twice as tall as wide is to scale),
    /// beside the scale.
    fn size(&self, width: u32) -> (u32, u32) {
        let ((x0, x1), (y0, y1)) = self.extent();
        let body_width = width - BAR - FRAME.0;
        let aspect = if x1 > x0 { (y1 - y0) / (x1 - x0) } else { 1.0 };
        let body_height =
            (f64::from(body_width) * aspect).clamp(160.0, 2.0 * f64::from(body_width));
        (width, body_height.round() as u32 + FRAME.1)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        register_font();
        root.fill(&WHITE).map_err(|e| anyhow!("{e}"))?;
        let scale = Scale::of(self.points.iter().map(|p| p.1));
        let (body, bar) = root.split_horizontally(root.dim_in_pixel().0 - BAR);
        self.draw_body(&body, scale)
            .map_err(|e| anyhow!("cannot draw `{}`: {e}", self.title))?;
        self.draw_bar(&bar, scale)
            .map_err(|e| anyhow!("cannot draw the scale of `{}`: {e}", self.title))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_signed_field_is_white_at_zero_and_saturates_at_its_largest_magnitude() {
        let scale = Scale::of([-2.0, 0.5, 1.0].into_iter());
        assert_eq!(scale, Scale::Diverging { bound: 2.0 });
        assert_eq!(scale.colour(0.0), WHITE);
        assert_eq!(scale.colour(-2.0), BLUE_END);
        assert_eq!(scale.colour(2.0), RED_END);
        // Beyond the range (and NaN) the end colours are kept.
        assert_eq!(scale.colour(5.0), RED_END);
        assert_eq!(scale.colour(f64::NAN), BLUE_END);
    }

    #[test]
    fn a_one_signed_field_spans_viridis_over_its_range() {
        let scale = Scale::of([1.0, 3.0, 2.0].into_iter());
        assert_eq!(scale, Scale::Sequential { lo: 1.0, hi: 3.0 });
        // Uniform to round-off: one colour on a range widened by 5 %.
        let flat = Scale::of([2.0, 2.0 + 1e-14, 2.0 - 1e-14].into_iter());
        let Scale::Uniform { lo, hi } = flat else {
            panic!("{flat:?}")
        };
        assert!((lo - 1.9).abs() < 1e-12 && (hi - 2.1).abs() < 1e-12);
        assert_eq!(flat.colour(2.0 + 1e-14), flat.colour(2.0 - 1e-14));
        assert_eq!(flat.colour(2.0), ViridisRGB.get_color(0.5));
        assert_eq!(scale.colour(1.0), ViridisRGB.get_color(0.0));
        assert_eq!(scale.colour(3.0), ViridisRGB.get_color(1.0));
        // A constant field gets a range about its value.
        assert_eq!(
            Scale::of([0.0, 0.0].into_iter()),
            Scale::Uniform { lo: -1.0, hi: 1.0 }
        );
    }

    #[test]
    fn a_map_draws_one_cell_per_particle_to_scale() {
        let dir = tempfile::tempdir().unwrap();
        let points: Vec<([f64; 2], f64)> = (0..6)
            .flat_map(|i| (0..3).map(move |j| ([0.1 * i as f64, 0.1 * j as f64], i as f64 - 2.0)))
            .collect();
        let map = ColourMap {
            title: "sxx at t = 1 ms".into(),
            label: "sxx (Pa)".into(),
            axes: ["x (m)".into(), "y (m)".into()],
            points,
            cell: [0.1, 0.1],
        };
        // Body 0.6 m by 0.3 m: drawn half as high as wide.
        let (width, height) = map.size(crate::figures::plot::WIDTH);
        assert_eq!(height - FRAME.1, (width - BAR - FRAME.0) / 2);
        map.write(dir.path(), "map").unwrap();
        let svg = std::fs::read_to_string(dir.path().join("map.svg")).unwrap();
        assert!(svg.contains("sxx at t = 1 ms") && svg.contains("sxx (Pa)"));
        // The largest value (3, at x = 0.5) is red: the three cells of that
        // column, and no other (the bar's top step is a shade lighter).
        let red = "fill=\"#B40426\"";
        assert_eq!(svg.matches(red).count(), 3);
        let png = std::fs::read(dir.path().join("map.png")).unwrap();
        assert_eq!(&png[1..4], b"PNG");
    }
}
