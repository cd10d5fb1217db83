//! A picture over a plane of two shapes, as sysplotter draws them: a height function as a
//! colour map with its colour bar, a vector field as arrows, and gait paths over them.

use crate::plot::{tick_label, Series};
use crate::FigureError;
use plotters::prelude::*;
use std::path::Path;

/// Values on the grid `axis` × `axis`: `values[i][k]` at (x, y) = (`axis[i]`, `axis[k]`).
#[derive(Clone, Debug, Default)]
pub struct OnGrid<T> {
    /// The sample positions along each axis.
    pub axis: Vec<f64>,
    /// The values.
    pub values: Vec<Vec<T>>,
}

/// A colour map, arrows and paths over the square `axis` × `axis` of two shapes.
#[derive(Clone, Debug, Default)]
pub struct FieldPlot {
    /// The caption above the plot.
    pub title: String,
    /// The horizontal axis's label (the first shape, with its unit).
    pub x_label: String,
    /// The vertical axis's label (the second shape).
    pub y_label: String,
    /// The colour map's values; NaN where undefined (drawn grey).
    pub height: Option<OnGrid<f64>>,
    /// The colour bar's label.
    pub height_label: String,
    /// The arrows' (u, v) components.
    pub arrows: Option<OnGrid<(f64, f64)>>,
    /// Curves over the field (a gait's path), with their legend texts.
    pub paths: Vec<Series>,
    /// Points marked with a label (the operating point).
    pub marks: Vec<((f64, f64), String)>,
    /// The square drawn: [lo, hi] on both axes.
    pub range: (f64, f64),
}

/// The label areas of the plot (pixels): below it, left of it.
const PLOT_LABEL_X: u32 = 44;
const PLOT_LABEL_Y: u32 = 60;

/// The value of `values` (finite ones) below which a fraction `q` lies.
fn quantile(values: impl Iterator<Item = f64>, q: f64) -> f64 {
    let mut v: Vec<f64> = values.filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * q).round() as usize]
}

/// Blue (−1) through white (0) to red (+1), saturated beyond.
fn diverging(f: f64) -> RGBColor {
    let f = f.clamp(-1.0, 1.0);
    let mix = |a: f64, b: f64, t: f64| (a + (b - a) * t).round() as u8;
    if f < 0.0 {
        let t = -f;
        RGBColor(mix(255.0, 33.0, t), mix(255.0, 102.0, t), mix(255.0, 172.0, t))
    } else {
        RGBColor(mix(255.0, 178.0, f), mix(255.0, 24.0, f), mix(255.0, 43.0, f))
    }
}

/// The colour map's scale: the 75th percentile of |value| (the blow-up near the singular set
/// saturates instead of washing the rest out), never 0.
fn scale(values: &[Vec<f64>]) -> f64 {
    let s = quantile(values.iter().flatten().map(|v| v.abs()), 0.75);
    if s > 0.0 && s.is_finite() {
        s
    } else {
        1.0
    }
}

impl FieldPlot {
    /// Renders to an SVG file whose plot area is a square of `side` pixels (equal scales on the
    /// two shapes, so a circular gait is drawn round), a colour bar to its right when there is
    /// a colour map.
    pub fn write_svg(&self, path: &Path, side: u32) -> Result<(), FigureError> {
        let draw = |e: &dyn std::fmt::Display| FigureError::Draw(e.to_string());
        let (lo, hi) = self.range;
        let bar_width = if self.height.is_some() { 140 } else { 0 };
        // Margins 12 on each side, the caption's line, the label areas.
        let (width, height) = (side + 24 + PLOT_LABEL_Y + bar_width, side + 24 + 30 + PLOT_LABEL_X);
        let mut text = String::new();
        {
            let root = SVGBackend::with_string(&mut text, (width, height)).into_drawing_area();
            root.fill(&WHITE).map_err(|e| draw(&e))?;
            let (main, bar) = root.split_horizontally(width.saturating_sub(bar_width));
            let mut chart = ChartBuilder::on(&main)
                .caption(&self.title, ("sans-serif", 16))
                .margin(12)
                .x_label_area_size(PLOT_LABEL_X)
                .y_label_area_size(PLOT_LABEL_Y)
                .build_cartesian_2d(lo..hi, lo..hi)
                .map_err(|e| draw(&e))?;
            let label = |v: &f64| tick_label(*v);
            chart
                .configure_mesh()
                .disable_mesh()
                .x_desc(self.x_label.as_str())
                .y_desc(self.y_label.as_str())
                .x_labels(9)
                .y_labels(9)
                .x_label_formatter(&label)
                .y_label_formatter(&label)
                .label_style(("sans-serif", 14))
                .axis_desc_style(("sans-serif", 15))
                .draw()
                .map_err(|e| draw(&e))?;
            // The colour bar's range: ±L about 0, or [0, L] (or [−L, 0]) for a function of one sign.
            let mut bar_range = (-1.0, 1.0);
            if let Some(OnGrid { axis, values }) = &self.height {
                let limit = scale(values);
                let finite = || values.iter().flatten().copied().filter(|v| v.is_finite());
                bar_range = if finite().all(|v| v >= 0.0) {
                    (0.0, limit)
                } else if finite().all(|v| v <= 0.0) {
                    (-limit, 0.0)
                } else {
                    (-limit, limit)
                };
                let n = axis.len();
                let half = if n > 1 { (axis[1] - axis[0]) / 2.0 } else { (hi - lo) / 2.0 };
                let cells = (0..n).flat_map(|i| (0..n).map(move |k| (i, k))).map(|(i, k)| {
                    let v = values[i][k];
                    let colour = if v.is_finite() { diverging(v / limit) } else { RGBColor(170, 170, 170) };
                    let (x, y) = (axis[i], axis[k]);
                    Rectangle::new([(x - half, y - half), (x + half, y + half)], colour.filled())
                });
                chart.draw_series(cells).map_err(|e| draw(&e))?;
            }
            if let Some(OnGrid { axis, values: field }) = &self.arrows {
                // Arrows scaled so that the median spans half the spacing; those longer than 0.9
                // of it (near the singular set) are drawn at that length, in grey.
                let spacing = if axis.len() > 1 { axis[1] - axis[0] } else { hi - lo };
                let size = quantile(field.iter().flatten().map(|(u, v)| u.hypot(*v)), 0.5);
                let unit = if size > 0.0 { 0.5 * spacing / size } else { 0.0 };
                let ink = RGBColor(20, 20, 20);
                let mut lines = Vec::new();
                for (i, &x) in axis.iter().enumerate() {
                    for (k, &y) in axis.iter().enumerate() {
                        let (u, v) = field[i][k];
                        let length = u.hypot(v);
                        if !length.is_finite() || length == 0.0 {
                            continue;
                        }
                        let clipped = length * unit > 0.9 * spacing;
                        let l = (length * unit).min(0.9 * spacing);
                        let (dx, dy) = (u / length * l, v / length * l);
                        let (x0, y0, x1, y1) = (x - dx / 2.0, y - dy / 2.0, x + dx / 2.0, y + dy / 2.0);
                        let colour = if clipped { RGBColor(140, 140, 140) } else { ink };
                        // The head: two strokes of a third of the arrow, 25 degrees off it.
                        let (hx, hy) = (-dx / 3.0, -dy / 3.0);
                        let (c, s) = (25f64.to_radians().cos(), 25f64.to_radians().sin());
                        let left = (x1 + c * hx - s * hy, y1 + s * hx + c * hy);
                        let right = (x1 + c * hx + s * hy, y1 - s * hx + c * hy);
                        lines.push(PathElement::new(vec![(x0, y0), (x1, y1)], colour.stroke_width(1)));
                        lines.push(PathElement::new(vec![left, (x1, y1), right], colour.stroke_width(1)));
                    }
                }
                chart.draw_series(lines).map_err(|e| draw(&e))?;
            }
            for s in &self.paths {
                let colour = RGBColor(0, 0, 0);
                let anno = chart
                    .draw_series(LineSeries::new(s.points.iter().copied(), colour.stroke_width(s.width)))
                    .map_err(|e| draw(&e))?;
                if !s.label.is_empty() {
                    anno.label(s.label.clone())
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], colour.stroke_width(2)));
                }
                // Its direction: an arrowhead a quarter of the way along.
                if s.points.len() > 8 {
                    let k = s.points.len() / 4;
                    let (a, b) = (s.points[k - 1], s.points[k + 1]);
                    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
                    let l = dx.hypot(dy);
                    if l > 0.0 {
                        let h = (hi - lo) * 0.03;
                        let (ux, uy) = (dx / l * h, dy / l * h);
                        let tip = s.points[k];
                        let head = vec![
                            (tip.0 - ux - 0.6 * uy, tip.1 - uy + 0.6 * ux),
                            tip,
                            (tip.0 - ux + 0.6 * uy, tip.1 - uy - 0.6 * ux),
                        ];
                        chart.draw_series([PathElement::new(head, colour.stroke_width(2))]).map_err(|e| draw(&e))?;
                    }
                }
            }
            for ((x, y), text) in &self.marks {
                chart
                    .draw_series([Circle::new((*x, *y), 4, BLACK.filled())])
                    .map_err(|e| draw(&e))?
                    .label(text.clone())
                    .legend(|(x, y)| Circle::new((x + 11, y), 4, BLACK.filled()));
            }
            if !self.paths.is_empty() || !self.marks.is_empty() {
                chart
                    .configure_series_labels()
                    .position(SeriesLabelPosition::UpperRight)
                    .background_style(WHITE.mix(0.9))
                    .border_style(RGBColor(180, 180, 180))
                    .draw()
                    .map_err(|e| draw(&e))?;
            }
            if self.height.is_some() {
                let (b0, b1) = bar_range;
                let mut bar_chart = ChartBuilder::on(&bar)
                    .margin_top(42)
                    .margin_bottom(12 + PLOT_LABEL_X)
                    .margin_right(20)
                    .y_label_area_size(76)
                    .build_cartesian_2d(0.0..1.0, b0..b1)
                    .map_err(|e| draw(&e))?;
                bar_chart
                    .configure_mesh()
                    .disable_mesh()
                    .disable_x_axis()
                    .y_desc(self.height_label.as_str())
                    .y_labels(7)
                    .y_label_formatter(&label)
                    .label_style(("sans-serif", 13))
                    .axis_desc_style(("sans-serif", 14))
                    .draw()
                    .map_err(|e| draw(&e))?;
                let steps = 100;
                let strips = (0..steps).map(|j| {
                    let at = |f: f64| b0 + (b1 - b0) * f / steps as f64;
                    let (a, b) = (at(j as f64), at(j as f64 + 1.0));
                    Rectangle::new([(0.0, a), (1.0, b)], diverging((a + b) / 2.0 / b0.abs().max(b1.abs())).filled())
                });
                bar_chart.draw_series(strips).map_err(|e| draw(&e))?;
            }
            root.present().map_err(|e| draw(&e))?;
        }
        twistcar_files::write(path, text.as_bytes()).map_err(FigureError::File)
    }
}
