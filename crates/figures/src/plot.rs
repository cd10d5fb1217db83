//! A small line-plot description rendered to SVG.

use crate::FigureError;
use plotters::prelude::*;
use std::path::Path;

/// How a series is stroked.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LineStyle {
    /// A continuous line.
    Solid,
    /// Dashes of 8 px, gaps of 5 px.
    Dashed,
    /// Dots of 2 px, gaps of 4 px.
    Dotted,
    /// Unconnected circles (extrema, averages).
    Circles,
    /// Unconnected crosses.
    Crosses,
}

/// One named curve.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Points in data coordinates.
    pub points: Vec<(f64, f64)>,
    /// Stroke.
    pub style: LineStyle,
    /// Stroke width in pixels (markers: their size).
    pub width: u32,
    /// Drawn half-transparent, behind the curves that carry the message (a dense oscillation).
    pub faint: bool,
    /// The palette's colour to draw it in (default: its place among the series).
    pub colour: Option<usize>,
}

impl Series {
    /// A solid curve.
    pub fn solid(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self { label: label.into(), points, style: LineStyle::Solid, width: 2, faint: false, colour: None }
    }
    /// The same curve with another stroke.
    pub fn with_style(mut self, style: LineStyle) -> Self {
        self.style = style;
        self
    }
    /// The same curve with another stroke width.
    pub fn with_width(mut self, width: u32) -> Self {
        self.width = width;
        self
    }
    /// The same curve, drawn faint.
    pub fn faint(mut self) -> Self {
        self.faint = true;
        self
    }
    /// The same curve in the palette's colour `k` (a faint companion in its curve's colour).
    pub fn with_colour(mut self, k: usize) -> Self {
        self.colour = Some(k);
        self
    }
}

/// A vehicle drawn at one instant: rear axle, **p**, steering joint, front axle, and headings.
#[derive(Clone, Copy, Debug)]
pub struct VehicleSnapshot {
    /// Rear axle, **p**, steering joint, front axle.
    pub points: [(f64, f64); 4],
    /// Body heading θ and steering-link heading θ + φ.
    pub headings: (f64, f64),
    /// Half-length of the drawn axles.
    pub axle_half_width: f64,
    /// Written beside it ("t = 2π"); empty: none.
    pub label: &'static str,
}

/// A 2-D line plot.
#[derive(Clone, Debug, Default)]
pub struct LinePlot {
    /// The caption above the plot.
    pub title: String,
    /// The x axis's label, with its unit.
    pub x_label: String,
    /// The y axis's label, with its unit.
    pub y_label: String,
    /// The curves, drawn in order (faint ones first).
    pub series: Vec<Series>,
    /// Same scale on both axes (for trajectories).
    pub equal_aspect: bool,
    /// Vehicles to draw over the curves.
    pub snapshots: Vec<VehicleSnapshot>,
    /// A logarithmic x axis (points with x ≤ 0 are not drawn).
    pub log_x: bool,
    /// A logarithmic y axis (points with y ≤ 0 are not drawn).
    pub log_y: bool,
}

/// Ten distinguishable colours (matplotlib's tab10 order), so series do not repeat colours.
const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// An axis from lo to hi, linear or logarithmic. Linear ticks are exact multiples k·step of a 1-2-5
/// step (plotters' own float axis accumulates the step and drops the last tick to rounding: Fig.
/// 7a's 4.0); logarithmic ones are the powers of ten in range, with 2 and 5 times them where
/// the range spans less than two and a half decades.
#[derive(Clone, Debug)]
struct AxisRange {
    lo: f64,
    hi: f64,
    log: bool,
}

impl AxisRange {
    /// Where `v` lies, as the axis measures it (log10 v on a log axis).
    fn coordinate(&self, v: f64) -> f64 {
        if self.log {
            v.log10()
        } else {
            v
        }
    }
}

impl Ranged for AxisRange {
    type FormatOption = plotters::coord::ranged1d::DefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let (a, b) = (self.coordinate(self.lo), self.coordinate(self.hi));
        let span = b - a;
        if span == 0.0 || !span.is_finite() {
            return (limit.0 + limit.1) / 2;
        }
        let f = ((self.coordinate(*v) - a) / span).clamp(-10.0, 11.0);
        let f = if f.is_nan() { -10.0 } else { f };
        limit.0 + (f64::from(limit.1 - limit.0) * f).round() as i32
    }

    fn key_points<Hint: plotters::coord::ranged1d::KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if self.log {
            log_ticks(self.lo, self.hi)
        } else {
            nice_ticks(self.lo, self.hi, hint.max_num_points())
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.lo..self.hi
    }
}

/// The ticks of a log axis over [lo, hi] (0 < lo < hi): 10^k, and 2·10^k, 5·10^k where the
/// range spans less than two and a half decades.
fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    if !(lo > 0.0 && hi > lo && hi.is_finite()) {
        return vec![];
    }
    let (first, last) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    let multiples: &[f64] = if (hi / lo).log10() < 2.5 { &[1.0, 2.0, 5.0] } else { &[1.0] };
    (first..=last)
        .flat_map(|k| multiples.iter().map(move |m| m * 10f64.powi(k)))
        // Printed from the decimal text of m·10^k, so 0.1 is 0.1, not 0.30000000000000004/3.
        .map(|v| format!("{v:e}").parse::<f64>().unwrap_or(v))
        .filter(|v| *v >= lo * (1.0 - 1e-12) && *v <= hi * (1.0 + 1e-12))
        .collect()
}

/// Multiples of the smallest 1-2-5 step that gives at most `max` ticks in [lo, hi].
fn nice_ticks(lo: f64, hi: f64, max: usize) -> Vec<f64> {
    let span = hi - lo;
    if !(span.is_finite() && span > 0.0) || max == 0 {
        return vec![];
    }
    let mut step = 10f64.powf((span / max as f64).log10().floor());
    for m in [1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0] {
        let s = step * m;
        if ((hi / s).floor() - (lo / s).ceil() + 1.0) <= max as f64 {
            step = s;
            break;
        }
    }
    let (first, last) = ((lo / step).ceil() as i64, (hi / step).floor() as i64);
    (first..=last).map(|k| k as f64 * step).collect()
}

/// A tick label: rounded to the precision ticks have (so 3.8000000000000003 reads 3.8), no
/// trailing ".0", and never "-0".
pub fn tick_label(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return "0".into();
    }
    let magnitude = v.abs().log10().floor() as i32;
    let trim = |t: String| -> String {
        if t.contains('.') {
            t.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            t
        }
    };
    if (-4..7).contains(&magnitude) {
        let decimals = (9 - magnitude).clamp(0, 15) as usize;
        trim(format!("{v:.decimals$}"))
    } else {
        let text = format!("{v:.9e}");
        match text.split_once('e') {
            Some((mantissa, exponent)) => format!("{}e{exponent}", trim(mantissa.to_string())),
            None => text,
        }
    }
}

/// Where the legend goes: the corner (or edge middle) its box covers the fewest data points in,
/// from the points' positions as fractions of the plot area.
fn legend_position(fractions: &[(f64, f64)], box_w: f64, box_h: f64) -> (SeriesLabelPosition, usize) {
    let candidates = [
        (SeriesLabelPosition::UpperRight, 1.0 - box_w, 1.0 - box_h),
        (SeriesLabelPosition::UpperLeft, 0.0, 1.0 - box_h),
        (SeriesLabelPosition::LowerRight, 1.0 - box_w, 0.0),
        (SeriesLabelPosition::LowerLeft, 0.0, 0.0),
        (SeriesLabelPosition::UpperMiddle, 0.5 - box_w / 2.0, 1.0 - box_h),
        (SeriesLabelPosition::LowerMiddle, 0.5 - box_w / 2.0, 0.0),
        (SeriesLabelPosition::MiddleRight, 1.0 - box_w, 0.5 - box_h / 2.0),
        (SeriesLabelPosition::MiddleLeft, 0.0, 0.5 - box_h / 2.0),
    ];
    candidates
        .into_iter()
        .map(|(pos, x0, y0)| {
            let covered =
                fractions.iter().filter(|(x, y)| *x >= x0 && *x <= x0 + box_w && *y >= y0 && *y <= y0 + box_h).count();
            (pos, covered)
        })
        .min_by_key(|(_, covered)| *covered)
        .unwrap_or((SeriesLabelPosition::UpperRight, 0))
}

impl LinePlot {
    /// Whether a point can be drawn: finite, and positive along a log axis.
    fn drawable(&self, x: f64, y: f64) -> bool {
        x.is_finite() && y.is_finite() && (!self.log_x || x > 0.0) && (!self.log_y || y > 0.0)
    }

    fn bounds(&self) -> (f64, f64, f64, f64) {
        let pts = self.series.iter().flat_map(|s| s.points.iter().copied());
        let snaps = self.snapshots.iter().flat_map(|v| v.points.iter().copied());
        let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
        for (x, y) in pts.chain(snaps).filter(|&(x, y)| self.drawable(x, y)) {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
        if !x0.is_finite() {
            return (0.0, 1.0, 0.0, 1.0);
        }
        // 5 % of the range on each side: of its logarithm on a log axis.
        let pad = |a: f64, b: f64, log: bool| {
            if log {
                let (la, lb) = (a.log10(), b.log10());
                let d = if lb > la { (lb - la) * 0.05 } else { 0.5 };
                (10f64.powf(la - d), 10f64.powf(lb + d))
            } else {
                let d = if b > a { (b - a) * 0.05 } else { 0.5 };
                (a - d, b + d)
            }
        };
        let (x0, x1) = pad(x0, x1, self.log_x);
        let (y0, y1) = pad(y0, y1, self.log_y);
        (x0, x1, y0, y1)
    }

    /// Renders to an SVG file of `width`×`height` pixels.
    /// An equal-aspect plot of data wider than the plot area shrinks to the data's height (at
    /// least 240 pixels) instead of leaving most of its height empty.
    pub fn write_svg(&self, path: &Path, width: u32, height: u32) -> Result<(), FigureError> {
        let draw = |e: &dyn std::fmt::Display| FigureError::Draw(e.to_string());
        let (mut x0, mut x1, mut y0, mut y1) = self.bounds();
        let mut height = height;
        if self.equal_aspect {
            let pw = (width - 90) as f64;
            let fitted = (pw * (y1 - y0) / (x1 - x0)).ceil() as u32 + 80;
            height = height.min(fitted.max(240));
        }
        if self.equal_aspect {
            // Plot area is roughly (width-90) × (height-80) pixels; widen the tighter axis.
            let (pw, ph) = ((width - 90) as f64, (height - 80) as f64);
            let (sx, sy) = ((x1 - x0) / pw, (y1 - y0) / ph);
            if sx > sy {
                let extra = (sx * ph - (y1 - y0)) / 2.0;
                y0 -= extra;
                y1 += extra;
            } else {
                let extra = (sy * pw - (x1 - x0)) / 2.0;
                x0 -= extra;
                x1 += extra;
            }
        }
        // The legend box, in fractions of the plot area (about 7 px a character, 20 px a row).
        let labelled: Vec<&Series> = self.series.iter().filter(|s| !s.label.is_empty()).collect();
        let (plot_w, plot_h) = (width.saturating_sub(96).max(1) as f64, height.saturating_sub(104).max(1) as f64);
        let box_w = ((labelled.iter().map(|s| s.label.chars().count()).max().unwrap_or(0) as f64 * 6.5 + 50.0)
            / plot_w)
            .min(1.0);
        let box_h = ((labelled.len() as f64 * 19.0 + 14.0) / plot_h).min(1.0);
        let (lx, ly) = (self.log_x, self.log_y);
        let at = |v: f64, log: bool| if log { v.log10() } else { v };
        let fractions = |x0: f64, x1: f64, y0: f64, y1: f64| -> Vec<(f64, f64)> {
            let (x0, x1, y0, y1) = (at(x0, lx), at(x1, lx), at(y0, ly), at(y1, ly));
            self.series
                .iter()
                .flat_map(|s| s.points.iter().copied())
                .filter(|&(x, y)| self.drawable(x, y))
                .map(|(x, y)| ((at(x, lx) - x0) / (x1 - x0), (at(y, ly) - y0) / (y1 - y0)))
                .collect()
        };
        let mut legend_at = SeriesLabelPosition::UpperRight;
        if !labelled.is_empty() {
            let (pos, covered) = legend_position(&fractions(x0, x1, y0, y1), box_w, box_h);
            legend_at = pos;
            if covered > 0 && !self.equal_aspect {
                // Every place covers data: make room above it, and put the legend there.
                let grow = (at(y1, ly) - at(y0, ly)) * (box_h + 0.04) / (1.0 - box_h - 0.04).max(0.2);
                y1 = if ly { 10f64.powf(y1.log10() + grow) } else { y1 + grow };
                legend_at = legend_position(&fractions(x0, x1, y0, y1), box_w, box_h).0;
            }
        }
        // Drawn into memory, then written as one file (twistcar_files: never over a device or an input).
        let mut text = String::new();
        {
            let root = SVGBackend::with_string(&mut text, (width, height)).into_drawing_area();
            root.fill(&WHITE).map_err(|e| draw(&e))?;
            let mut chart = ChartBuilder::on(&root)
                .caption(&self.title, ("sans-serif", 18))
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(60)
                .build_cartesian_2d(
                    AxisRange { lo: x0, hi: x1, log: self.log_x },
                    AxisRange { lo: y0, hi: y1, log: self.log_y },
                )
                .map_err(|e| draw(&e))?;
            let label = |v: &f64| tick_label(*v);
            chart
                .configure_mesh()
                .x_desc(self.x_label.as_str())
                .y_desc(self.y_label.as_str())
                .x_labels(10)
                .y_labels(10)
                .x_label_formatter(&label)
                .y_label_formatter(&label)
                .light_line_style(RGBColor(235, 235, 235))
                .draw()
                .map_err(|e| draw(&e))?;
            // Faint series first, so the curves that carry the message are drawn over them.
            let mut order: Vec<usize> = (0..self.series.len()).collect();
            order.sort_by_key(|&i| !self.series[i].faint);
            for i in order {
                let s = &self.series[i];
                let color = PALETTE[s.colour.unwrap_or(i) % PALETTE.len()];
                let paint = if s.faint { color.mix(0.35) } else { color.mix(1.0) };
                let style = paint.stroke_width(s.width);
                let marker = s.width + 1;
                let pts = s.points.iter().copied().filter(|&(x, y)| self.drawable(x, y));
                let anno = match s.style {
                    LineStyle::Solid => chart.draw_series(LineSeries::new(pts, style)),
                    LineStyle::Dashed => chart.draw_series(DashedLineSeries::new(pts, 8, 5, style)),
                    LineStyle::Dotted => chart.draw_series(DashedLineSeries::new(pts, 2, 4, style)),
                    LineStyle::Circles => chart.draw_series(pts.map(|p| Circle::new(p, marker, paint.stroke_width(1)))),
                    LineStyle::Crosses => chart.draw_series(pts.map(|p| Cross::new(p, marker, paint.stroke_width(1)))),
                }
                .map_err(|e| draw(&e))?;
                if !s.label.is_empty() {
                    let ([a, b, c, d], markers) = legend_glyph(s.style);
                    let point_style = ShapeStyle { stroke_width: 1, ..style };
                    let hidden = ShapeStyle { color: TRANSPARENT, filled: false, stroke_width: 0 };
                    let (circle, cross) = match markers {
                        Some(LineStyle::Circles) => (point_style, hidden),
                        Some(_) => (hidden, point_style),
                        None => (hidden, hidden),
                    };
                    let size = |st: &ShapeStyle| if st.stroke_width == 0 { 0 } else { marker };
                    let (rc, rx) = (size(&circle), size(&cross));
                    anno.label(s.label.clone()).legend(move |(x, y)| {
                        EmptyElement::at((x, y))
                            + PathElement::new(a.clone(), style)
                            + PathElement::new(b.clone(), style)
                            + PathElement::new(c.clone(), style)
                            + PathElement::new(d.clone(), style)
                            + Circle::new((12, 0), rc, circle)
                            + Cross::new((12, 0), rx, cross)
                    });
                }
            }
            let count = self.snapshots.len();
            for (k, v) in self.snapshots.iter().enumerate() {
                let [rear, p, joint, front] = v.points;
                // Earlier instants lighter, so that overlapping snapshots stay apart.
                let grey = (150.0 * (count - 1 - k) as f64 / count.max(1) as f64) as u8;
                let ink = RGBColor(grey, grey, grey);
                let link = RGBColor(grey.max(90), grey.max(90), grey.max(90));
                let axle = |c: (f64, f64), h: f64| {
                    let (s, co) = h.sin_cos();
                    let w = v.axle_half_width;
                    PathElement::new(
                        vec![(c.0 + w * s, c.1 - w * co), (c.0 - w * s, c.1 + w * co)],
                        ink.stroke_width(3),
                    )
                };
                chart.draw_series([PathElement::new(vec![rear, joint], ink.stroke_width(2))]).map_err(|e| draw(&e))?;
                chart
                    .draw_series([PathElement::new(vec![joint, front], link.stroke_width(2))])
                    .map_err(|e| draw(&e))?;
                chart.draw_series([axle(rear, v.headings.0), axle(front, v.headings.1)]).map_err(|e| draw(&e))?;
                chart.draw_series([Circle::new(p, 4, ink.filled())]).map_err(|e| draw(&e))?;
                if !v.label.is_empty() {
                    // Beside the rear axle's end on the body's left, aligned away from the body
                    // (and from the trajectory through p, which runs along it).
                    use plotters::style::text_anchor::{HPos, Pos, VPos};
                    let (s, co) = v.headings.0.sin_cos();
                    let (nx, ny) = (-s, co);
                    let w = v.axle_half_width;
                    let end = (rear.0 + w * nx, rear.1 + w * ny);
                    let h = if nx < -0.3 {
                        HPos::Right
                    } else if nx > 0.3 {
                        HPos::Left
                    } else {
                        HPos::Center
                    };
                    let vpos = if ny > 0.3 {
                        VPos::Bottom
                    } else if ny < -0.3 {
                        VPos::Top
                    } else {
                        VPos::Center
                    };
                    let style = ("sans-serif", 13).into_font().color(&ink).pos(Pos::new(h, vpos));
                    let offset = ((nx * 6.0).round() as i32, (-ny * 6.0).round() as i32);
                    chart
                        .draw_series([EmptyElement::at(end) + Text::new(v.label, offset, style)])
                        .map_err(|e| draw(&e))?;
                }
            }
            if self.series.iter().any(|s| !s.label.is_empty()) {
                chart
                    .configure_series_labels()
                    .position(legend_at)
                    .background_style(WHITE.mix(0.9))
                    .border_style(RGBColor(180, 180, 180))
                    .draw()
                    .map_err(|e| draw(&e))?;
            }
            root.present().map_err(|e| draw(&e))?;
        }
        twistcar_files::write(path, text.as_bytes()).map_err(FigureError::File)
    }
}

/// The legend's sample of a series, drawn as the series is: four line pieces (one for a solid
/// line, dashes, dots) and one marker, relative to the legend entry's anchor; unused parts are
/// empty or invisible, so every style has one element type.
type Glyph = ([Vec<(i32, i32)>; 4], Option<LineStyle>);

fn legend_glyph(kind: LineStyle) -> Glyph {
    let pieces = |on: i32, off: i32| -> [Vec<(i32, i32)>; 4] {
        let mut out: [Vec<(i32, i32)>; 4] = Default::default();
        for (k, slot) in out.iter_mut().enumerate() {
            let a = k as i32 * (on + off);
            if a < 24 {
                *slot = vec![(a, 0), ((a + on).min(24), 0)];
            }
        }
        out
    };
    match kind {
        LineStyle::Solid => ([vec![(0, 0), (24, 0)], vec![], vec![], vec![]], None),
        LineStyle::Dashed => (pieces(8, 5), None),
        LineStyle::Dotted => (pieces(2, 4), None),
        LineStyle::Circles | LineStyle::Crosses => (Default::default(), Some(kind)),
    }
}

/// Writes rows under a header as CSV (full precision).
pub fn write_csv(path: &Path, header: &[&str], rows: &[Vec<f64>]) -> Result<(), FigureError> {
    let mut out = header.join(",");
    out.push('\n');
    for r in rows {
        let cells: Vec<String> = r.iter().map(|v| twistcar_numeric::output::csv_number(*v)).collect();
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    twistcar_files::write(path, out.as_bytes()).map_err(FigureError::File)
}

#[cfg(test)]
mod tests {
    use super::{legend_position, log_ticks, nice_ticks, tick_label, LinePlot, LineStyle, Series};
    use plotters::prelude::SeriesLabelPosition;

    #[test]
    fn the_legend_goes_where_the_data_is_not() {
        // A rising line fills the lower left and the upper right.
        let rising: Vec<(f64, f64)> = (0..=100).map(|i| (i as f64 / 100.0, i as f64 / 100.0)).collect();
        let (pos, covered) = legend_position(&rising, 0.3, 0.2);
        assert_eq!(covered, 0);
        assert!(matches!(pos, SeriesLabelPosition::UpperLeft | SeriesLabelPosition::LowerRight), "{pos:?}");
    }

    #[test]
    fn legend_samples_are_drawn_as_their_curves() {
        let dir = std::env::temp_dir().join(format!("twistcar-legend-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let svg = |style: LineStyle| {
            let path = dir.join("p.svg");
            let line: Vec<(f64, f64)> = (0..50).map(|i| (i as f64, (i as f64 / 5.0).sin())).collect();
            LinePlot { series: vec![Series::solid("curve", line).with_style(style)], ..Default::default() }
                .write_svg(&path, 400, 300)
                .unwrap();
            std::fs::read_to_string(&path).unwrap()
        };
        // The legend entry follows its label text; count what is drawn there.
        let legend = |text: &str| text[text.rfind("curve").unwrap()..].to_string();
        // Unused pieces of the glyph are empty polylines, which draw nothing.
        let lines = |text: &str| text.matches("<polyline").count() - text.matches("points=\"\"").count();
        assert_eq!(lines(&legend(&svg(LineStyle::Solid))), 1);
        assert_eq!(lines(&legend(&svg(LineStyle::Dashed))), 2);
        assert_eq!(lines(&legend(&svg(LineStyle::Dotted))), 4);
        let circles = svg(LineStyle::Circles);
        assert_eq!(legend(&circles).matches("<circle").count(), 1, "one marker: {}", legend(&circles));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn ticks_reach_the_end_of_the_range() {
        assert_eq!(nice_ticks(2.95, 4.11, 10), vec![3.0, 3.2, 3.4000000000000004, 3.6, 3.8000000000000003, 4.0]);
        assert_eq!(nice_ticks(0.0, 400.0, 10), (0..=8).map(|k| k as f64 * 50.0).collect::<Vec<_>>());
        assert!(nice_ticks(1.0, 1.0, 10).is_empty());
    }

    #[test]
    fn log_ticks_are_decades_and_their_halves_and_fifths_on_short_ranges() {
        assert_eq!(log_ticks(0.8, 3500.0), vec![1.0, 10.0, 100.0, 1000.0]);
        assert_eq!(log_ticks(0.05, 0.9), vec![0.05, 0.1, 0.2, 0.5]);
        assert!(log_ticks(0.0, 1.0).is_empty() && log_ticks(2.0, 1.0).is_empty());
    }

    #[test]
    fn a_log_axis_spaces_decades_evenly_and_drops_what_it_cannot_show() {
        let dir = std::env::temp_dir().join(format!("twistcar-log-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("p.svg");
        let power: Vec<(f64, f64)> = (0..=30).map(|i| 10f64.powf(i as f64 / 10.0)).map(|t| (t, t.powf(-0.4))).collect();
        let mut with_zero = power.clone();
        with_zero.push((0.0, 1.0));
        let plot = LinePlot {
            series: vec![Series::solid("law", with_zero).with_style(LineStyle::Crosses)],
            log_x: true,
            log_y: true,
            ..Default::default()
        };
        plot.write_svg(&path, 600, 400).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        // The x position of each decade's tick label: evenly spaced on a log axis.
        let x_of = |label: &str| -> f64 {
            let end = text.find(&format!(">\n{label}\n</text>")).unwrap_or_else(|| panic!("no tick {label}"));
            let start = text[..end].rfind("<text x=\"").unwrap() + "<text x=\"".len();
            text[start..].split('"').next().unwrap().parse().unwrap()
        };
        // (1 is a tick of the y axis too: the x axis from 10 on.)
        let xs: Vec<f64> = ["10", "100", "1000"].iter().map(|l| x_of(l)).collect();
        let gaps: Vec<f64> = xs.windows(2).map(|w| w[1] - w[0]).collect();
        assert!(gaps.iter().all(|g| (g - gaps[0]).abs() <= 1.0 && *g > 50.0), "{xs:?}");
        assert!(!text.contains("NaN") && !text.contains("inf"), "the point at t = 0 is left out");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn tick_labels_are_clean() {
        assert_eq!(tick_label(3.8000000000000003), "3.8");
        assert_eq!(tick_label(-0.0), "0");
        assert_eq!(tick_label(-1e-17), "-1e-17");
        assert_eq!(tick_label(50.0), "50");
        assert_eq!(tick_label(-0.4), "-0.4");
        assert_eq!(tick_label(2.5e-7), "2.5e-7");
        assert_eq!(tick_label(1.5e8), "1.5e8");
        assert_eq!(tick_label(0.0004), "0.0004");
    }
}
