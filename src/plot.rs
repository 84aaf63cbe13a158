//! PNG plotting of 1-D solution profiles and convergence curves.
//!
//! [`draw_png`] renders a [`Figure`] (title, axis labels, any number of
//! [`Series`] drawn as lines, markers or both, optional logarithmic axes)
//! into a PNG file with `plotters`' bitmap backend. Axis ranges come from the
//! finite data only: non-finite points, and non-positive values on a
//! logarithmic axis, are skipped, and lines are broken there. The legend is
//! put in the corner of the plot that hides the least data (upper right when
//! there is a tie).
//!
//! No system fonts are used: the text font (DejaVu Sans) is embedded in the
//! binary and registered with `plotters` on first use. Its licence is in
//! `assets/fonts/DejaVu-LICENSE.txt`.
//!
//! Nothing is printed; every failure is returned as a [`PlotError`].

use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::ranged1d::{KeyPointHint, NoDefaultFormatting, Ranged, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Style {
    /// A 2 px line through the points.
    Line,
    /// Markers only, no line.
    Markers,
    /// A line with markers on the points.
    LineMarkers,
}

/// One data set of a figure; its points are `(x[i], y[i])` for `i` below
/// the shorter of the two lengths. An empty label leaves it out of the legend.
pub struct Series<'a> {
    pub label: String,
    pub x: &'a [f64],
    pub y: &'a [f64],
    pub style: Style,
}

/// A 2-D plot. The first series is drawn in black with a thicker line
/// (typically the exact solution), the others in tab10 colours; series with
/// markers get distinct shapes in turn (circle, triangle, cross, square).
pub struct Figure<'a> {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series<'a>>,
    pub log_x: bool,
    pub log_y: bool,
}

/// Failure to draw a figure.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    #[error("cannot draw {path}: {msg}")]
    Draw { path: PathBuf, msg: String },
    #[error("figure {title:?} has no finite data")]
    NoData { title: String },
}

static FONT_BYTES: &[u8] = include_bytes!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/assets/fonts/DejaVuSans.ttf"
));

/// Registers the embedded font once; `false` if it could not be parsed.
fn font_ready() -> bool {
    static DONE: OnceLock<bool> = OnceLock::new();
    *DONE.get_or_init(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT_BYTES).is_ok()
    })
}

const FONT: &str = "sans-serif";

/// Black for the reference series, then matplotlib's tab10 (less its grey).
const PALETTE: [RGBColor; 10] = [
    RGBColor(0, 0, 0),
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

#[derive(Clone, Copy, PartialEq)]
enum Shape {
    Circle,
    Triangle,
    Cross,
    Square,
}

const SHAPES: [Shape; 4] = [Shape::Circle, Shape::Triangle, Shape::Cross, Shape::Square];

/// Draw the figure as a PNG of width x height pixels (default use: 1000 x 700).
///
/// The image format follows the extension of `path`, which should be `.png`.
/// Sizes below 100 x 100 are refused.
pub fn draw_png(fig: &Figure, path: &Path, width: u32, height: u32) -> Result<(), PlotError> {
    let err = |msg: String| PlotError::Draw {
        path: path.to_path_buf(),
        msg,
    };
    if width < 100 || height < 100 {
        return Err(err(format!("image size {width}x{height} is too small")));
    }
    let (Some(xr), Some(yr)) = (
        axis_range(fig, fig.log_x, fig.log_y, true),
        axis_range(fig, fig.log_x, fig.log_y, false),
    ) else {
        return Err(PlotError::NoData {
            title: fig.title.clone(),
        });
    };
    if !font_ready() {
        return Err(err("the embedded font could not be loaded".into()));
    }
    let root = BitMapBackend::new(path, (width, height)).into_drawing_area();
    let scale = (f64::from(width) / 1000.0)
        .min(f64::from(height) / 700.0)
        .clamp(0.4, 4.0);
    render(fig, &root, xr, yr, scale)
        .and_then(|()| root.present())
        .map_err(|e| err(e.to_string()))
}

/// Whether a coordinate may be plotted on a (log or linear) axis.
fn usable(v: f64, log: bool) -> bool {
    v.is_finite() && (!log || v > 0.0)
}

/// The points of a series that can be drawn.
fn valid_points<'s>(
    s: &'s Series,
    log_x: bool,
    log_y: bool,
) -> impl Iterator<Item = (f64, f64)> + 's {
    s.x.iter()
        .zip(s.y)
        .map(|(&x, &y)| (x, y))
        .filter(move |&(x, y)| usable(x, log_x) && usable(y, log_y))
}

/// Runs of consecutive drawable points: a line is broken at unusable ones.
fn segments(s: &Series, log_x: bool, log_y: bool) -> Vec<Vec<(f64, f64)>> {
    let mut out = vec![Vec::new()];
    for (&x, &y) in s.x.iter().zip(s.y) {
        if usable(x, log_x) && usable(y, log_y) {
            if let Some(last) = out.last_mut() {
                last.push((x, y));
            }
        } else if out.last().is_some_and(|v| !v.is_empty()) {
            out.push(Vec::new());
        }
    }
    out.retain(|v| !v.is_empty());
    out
}

/// Range of the x (`want_x`) or y axis over all drawable points, padded by 5%
/// (in log space for a log axis) and never empty.
fn axis_range(fig: &Figure, log_x: bool, log_y: bool, want_x: bool) -> Option<Range<f64>> {
    let log = if want_x { log_x } else { log_y };
    let (lo, hi) = fig
        .series
        .iter()
        .flat_map(|s| valid_points(s, log_x, log_y))
        .map(|(x, y)| if want_x { x } else { y })
        .map(|v| if log { v.log10() } else { v })
        .fold(None, |acc: Option<(f64, f64)>, v| match acc {
            None => Some((v, v)),
            Some((a, b)) => Some((a.min(v), b.max(v))),
        })?;
    let span = hi - lo;
    let (lo, hi) = if span <= 1e-12 * lo.abs().max(hi.abs()) {
        // Constant data: give the axis a visible extent around the value.
        let pad = if log {
            0.3 // about a factor of 2 either way
        } else if lo != 0.0 {
            0.1 * lo.abs()
        } else {
            1.0
        };
        (lo - pad, hi + pad)
    } else {
        (lo - 0.05 * span, hi + 0.05 * span)
    };
    Some(if log {
        10f64.powf(lo)..10f64.powf(hi)
    } else {
        lo..hi
    })
}

/// A 1, 2 or 5 times a power of ten, giving about `target` steps over `span`.
fn nice_step(span: f64, target: usize) -> f64 {
    let raw = span / target.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let norm = raw / mag;
    let m = if norm <= 1.0 {
        1.0
    } else if norm <= 2.0 {
        2.0
    } else if norm <= 5.0 {
        5.0
    } else {
        10.0
    };
    m * mag
}

/// Multiples of a nice step inside `[lo, hi]`, with their labels.
fn linear_ticks(lo: f64, hi: f64, target: usize) -> Vec<(f64, String)> {
    let step = nice_step(hi - lo, target);
    if !(step.is_finite() && step > 0.0) {
        return Vec::new();
    }
    let k0 = (lo / step - 1e-9).ceil();
    let k1 = (hi / step + 1e-9).floor();
    if !(k0.is_finite() && k1.is_finite()) || k1 - k0 > 1000.0 {
        return Vec::new();
    }
    let ticks: Vec<f64> = (k0 as i64..=k1 as i64)
        .map(|k| if k == 0 { 0.0 } else { k as f64 * step })
        .collect();
    let max_abs = ticks.iter().fold(0f64, |m, t| m.max(t.abs()));
    let scientific = max_abs >= 1e5 || max_abs < 1e-3;
    let decimals = (-(step.log10() + 1e-9).floor()).max(0.0) as usize;
    ticks
        .into_iter()
        .map(|t| {
            let label = if scientific {
                sci(t)
            } else {
                format!("{t:.decimals$}")
            };
            (t, label)
        })
        .collect()
}

/// Major (labelled) and minor ticks of a log axis over `[lo, hi]`.
fn log_ticks(lo: f64, hi: f64, target: usize) -> (Vec<(f64, String)>, Vec<f64>) {
    let (a, b) = (lo.log10(), hi.log10());
    let span = b - a;
    let inside = |v: f64| v >= lo * (1.0 - 1e-9) && v <= hi * (1.0 + 1e-9);
    const ALL: [f64; 8] = [2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0];
    let (major_m, minor_m): (&[f64], &[f64]) = if span >= 2.5 {
        (&[1.0], &ALL)
    } else if span >= 1.0 {
        (&[1.0, 2.0, 5.0], &[3.0, 4.0, 6.0, 7.0, 8.0, 9.0])
    } else {
        (&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0], &[])
    };
    // Over many decades, label only every `every`-th one.
    let every = ((span / target.max(1) as f64).ceil() as i32).max(1);
    let (mut major, mut minor) = (Vec::new(), Vec::new());
    for d in (a.floor() as i32)..=(b.ceil() as i32) {
        let p = 10f64.powi(d);
        if every > 1 {
            if inside(p) {
                if d.rem_euclid(every) == 0 {
                    major.push(p);
                } else {
                    minor.push(p);
                }
            }
            continue;
        }
        major.extend(major_m.iter().map(|m| m * p).filter(|&v| inside(v)));
        minor.extend(minor_m.iter().map(|m| m * p).filter(|&v| inside(v)));
    }
    if major.len() < 2 {
        // Less than a decade with few round values: label it linearly.
        let lin: Vec<_> = linear_ticks(lo, hi, target.min(5))
            .into_iter()
            .filter(|(v, _)| *v > 0.0)
            .collect();
        return (lin, Vec::new());
    }
    let plain = major.iter().all(|&v| (1e-3..1e4).contains(&v));
    let labelled = major
        .into_iter()
        .map(|v| (v, if plain { shortest(v) } else { power_label(v) }))
        .collect();
    (labelled, minor)
}

/// `v` rounded to 7 significant digits, shortest form (`0.02`, `500`).
fn shortest(v: f64) -> String {
    let rounded: f64 = format!("{v:.6e}").parse().unwrap_or(v);
    format!("{rounded}")
}

/// Shortest scientific form with at most 7 significant digits: `2.5e-4`.
fn sci(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let rounded: f64 = format!("{v:.6e}").parse().unwrap_or(v);
    format!("{rounded:e}")
}

/// `10⁻⁴` or `5×10⁻⁴` for a positive `v`.
fn power_label(v: f64) -> String {
    let e = (v.log10() + 1e-9).floor() as i32;
    let m: f64 = format!("{:.6e}", v / 10f64.powi(e)).parse().unwrap_or(1.0);
    let sup: String = e
        .to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            '0' => '⁰',
            '1' => '¹',
            '2' => '²',
            '3' => '³',
            '4' => '⁴',
            '5' => '⁵',
            '6' => '⁶',
            '7' => '⁷',
            '8' => '⁸',
            _ => '⁹',
        })
        .collect();
    if m == 1.0 {
        format!("10{sup}")
    } else {
        format!("{m}×10{sup}")
    }
}

/// A linear or logarithmic axis with precomputed ticks; it replaces
/// plotters' own coordinates so that tick choice and labels are ours.
#[derive(Clone)]
struct Axis {
    log: bool,
    lo: f64,
    hi: f64,
    /// Labelled ticks.
    major: Vec<(f64, String)>,
    /// Unlabelled ticks (log axes only).
    minor: Vec<f64>,
    /// All ticks, sorted.
    ticks: Vec<f64>,
}

impl Axis {
    fn new(range: Range<f64>, log: bool, target: usize) -> Self {
        let (lo, hi) = (range.start, range.end);
        let (major, minor) = if log {
            log_ticks(lo, hi, target)
        } else {
            (linear_ticks(lo, hi, target), Vec::new())
        };
        let mut ticks: Vec<f64> = major
            .iter()
            .map(|t| t.0)
            .chain(minor.iter().copied())
            .collect();
        ticks.sort_by(f64::total_cmp);
        Self {
            log,
            lo,
            hi,
            major,
            minor,
            ticks,
        }
    }

    /// Position of `v` along the axis, 0 at `lo` and 1 at `hi`.
    fn frac(&self, v: f64) -> f64 {
        if self.log {
            (v.log10() - self.lo.log10()) / (self.hi.log10() - self.lo.log10())
        } else {
            (v - self.lo) / (self.hi - self.lo)
        }
    }
}

impl Ranged for Axis {
    type FormatOption = NoDefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let p = f64::from(limit.0) + self.frac(*value) * f64::from(limit.1 - limit.0);
        p.round() as i32 // saturating; NaN gives 0
    }

    fn key_points<Hint: KeyPointHint>(&self, _hint: Hint) -> Vec<f64> {
        self.ticks.clone()
    }

    fn range(&self) -> Range<f64> {
        self.lo..self.hi
    }
}

impl ValueFormatter<f64> for Axis {
    fn format(value: &f64) -> String {
        shortest(*value)
    }

    fn format_ext(&self, value: &f64) -> String {
        self.major
            .iter()
            .find(|(t, _)| t == value)
            .map(|(_, s)| s.clone())
            .unwrap_or_default()
    }
}

type Area<'b> = DrawingArea<BitMapBackend<'b>, Shift>;
type DrawResult =
    Result<(), DrawingAreaErrorKind<<BitMapBackend<'static> as DrawingBackend>::ErrorType>>;

/// What a legend entry shows for one series.
#[derive(Clone, Copy)]
struct Glyph {
    has_line: bool,
    has_markers: bool,
    line_style: ShapeStyle,
    color: RGBColor,
    shape: Shape,
    r: i32,
    half: i32,
    marker_w: u32,
}

/// Legend sample starting at `(x, y)`: a short line and/or a marker. All
/// parts are always present (so the element has one concrete type); unused
/// ones are transparent.
fn legend_glyph<'e, DB: DrawingBackend + 'e>(
    x: i32,
    y: i32,
    g: Glyph,
) -> impl IntoDynElement<'e, DB, (i32, i32)> {
    let off: ShapeStyle = TRANSPARENT.filled();
    let pick = |shape: Shape, on: ShapeStyle| {
        if g.has_markers && shape == g.shape {
            on
        } else {
            off
        }
    };
    let fill = g.color.filled();
    let c = (g.half, 0);
    let line = if g.has_line { g.line_style } else { off };
    EmptyElement::at((x, y))
        + PathElement::new(vec![(0, 0), (2 * g.half, 0)], line)
        + Circle::new(c, g.r as u32, pick(Shape::Circle, fill))
        + TriangleMarker::new(c, g.r as u32 + 1, pick(Shape::Triangle, fill))
        + Cross::new(
            c,
            g.r as u32,
            pick(Shape::Cross, g.color.stroke_width(g.marker_w)),
        )
        + Rectangle::new(
            [(c.0 - g.r, -g.r), (c.0 + g.r, g.r)],
            pick(Shape::Square, fill),
        )
}

/// Top-left corner (in plot-area pixels) for a legend box of `size`: the
/// corner that covers the fewest data points and line samples, upper right
/// first among equals.
fn legend_corner(
    fig: &Figure,
    xa: &Axis,
    ya: &Axis,
    area: (u32, u32),
    size: (i32, i32),
    inset: i32,
) -> (i32, i32) {
    let (aw, ah) = (area.0 as i32, area.1 as i32);
    let (bw, bh) = size;
    let to_px = |(x, y): (f64, f64)| {
        (
            xa.frac(x) * f64::from(aw),
            (1.0 - ya.frac(y)) * f64::from(ah),
        )
    };
    let mut samples = Vec::new();
    for s in &fig.series {
        for seg in segments(s, fig.log_x, fig.log_y) {
            let pts: Vec<(f64, f64)> = seg.into_iter().map(to_px).collect();
            samples.extend(pts.iter().copied());
            if s.style != Style::Markers {
                for w in pts.windows(2) {
                    let (dx, dy) = (w[1].0 - w[0].0, w[1].1 - w[0].1);
                    let n = ((dx * dx + dy * dy).sqrt() / 4.0).ceil().min(500.0) as usize;
                    samples.extend((1..n).map(|k| {
                        let t = k as f64 / n as f64;
                        (w[0].0 + t * dx, w[0].1 + t * dy)
                    }));
                }
            }
        }
    }
    let right = aw - bw - inset;
    let bottom = ah - bh - inset;
    let middle = (ah - bh) / 2;
    let candidates = [
        (right, inset),
        (inset, inset),
        (right, bottom),
        (inset, bottom),
        (right, middle),
        (inset, middle),
    ];
    let hidden = |&(x0, y0): &(i32, i32)| {
        let pad = 4.0;
        let (x0, y0) = (f64::from(x0) - pad, f64::from(y0) - pad);
        let (x1, y1) = (
            x0 + f64::from(bw) + 2.0 * pad,
            y0 + f64::from(bh) + 2.0 * pad,
        );
        samples
            .iter()
            .filter(|(x, y)| (x0..=x1).contains(x) && (y0..=y1).contains(y))
            .count()
    };
    let mut best = candidates[0];
    let mut best_n = hidden(&best);
    for c in &candidates[1..] {
        let n = hidden(c);
        if n < best_n {
            best = *c;
            best_n = n;
        }
    }
    best
}

fn render(fig: &Figure, root: &Area, xr: Range<f64>, yr: Range<f64>, scale: f64) -> DrawResult {
    let px = move |v: f64| (v * scale).round().max(1.0) as u32;
    let pt = move |v: f64| v * scale;
    let label_style = TextStyle::from((FONT, pt(15.0)).into_font());
    let desc_style = TextStyle::from((FONT, pt(19.0)).into_font());
    let legend_style = TextStyle::from((FONT, pt(16.0)).into_font());

    root.fill(&WHITE)?;
    let (w, h) = root.dim_in_pixel();
    let n_x = (f64::from(w) / (110.0 * scale)).clamp(3.0, 10.0) as usize;
    let n_y = (f64::from(h) / (80.0 * scale)).clamp(3.0, 10.0) as usize;
    let xa = Axis::new(xr, fig.log_x, n_x);
    let ya = Axis::new(yr, fig.log_y, n_y);

    // Room on the left for the widest y tick label and the rotated y label.
    let mut label_w = 0;
    for (_, s) in &ya.major {
        label_w = label_w.max(root.estimate_text_size(s, &label_style)?.0);
    }
    let desc_h = if fig.y_label.is_empty() { 0 } else { px(26.0) };
    let y_area = label_w + px(14.0) + desc_h + px(6.0);
    let x_area = px(34.0) + if fig.x_label.is_empty() { 0 } else { px(28.0) };

    let mut builder = ChartBuilder::on(root);
    builder
        .margin(px(16.0))
        .margin_right(px(30.0))
        .x_label_area_size(x_area)
        .y_label_area_size(y_area);
    if !fig.title.is_empty() {
        builder.caption(&fig.title, (FONT, pt(26.0)));
    }
    let mut chart = builder.build_cartesian_2d(xa.clone(), ya.clone())?;

    // Grid: light minor lines, then major lines.
    let (x0, x1, y0, y1) = (xa.lo, xa.hi, ya.lo, ya.hi);
    let minor_style = RGBColor(236, 236, 236).stroke_width(1);
    let major_style = RGBColor(208, 208, 208).stroke_width(1);
    chart.draw_series(
        xa.minor
            .iter()
            .map(|&t| PathElement::new(vec![(t, y0), (t, y1)], minor_style)),
    )?;
    chart.draw_series(
        ya.minor
            .iter()
            .map(|&t| PathElement::new(vec![(x0, t), (x1, t)], minor_style)),
    )?;
    chart.draw_series(
        xa.major
            .iter()
            .map(|&(t, _)| PathElement::new(vec![(t, y0), (t, y1)], major_style)),
    )?;
    chart.draw_series(
        ya.major
            .iter()
            .map(|&(t, _)| PathElement::new(vec![(x0, t), (x1, t)], major_style)),
    )?;

    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(fig.x_label.as_str())
        .y_desc(fig.y_label.as_str())
        .axis_desc_style(desc_style)
        .label_style(label_style)
        .axis_style(BLACK.stroke_width(1))
        .set_all_tick_mark_size(px(5.0))
        .draw()?;

    let mut legend_labels = Vec::new();
    let mut n_marked = 0usize;
    let r = px(3.0);
    for (i, s) in fig.series.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        let line_style = color.stroke_width(if i == 0 { px(3.0) } else { px(2.0) });
        let has_line = matches!(s.style, Style::Line | Style::LineMarkers);
        let has_markers = matches!(s.style, Style::Markers | Style::LineMarkers);
        let shape = SHAPES[n_marked % SHAPES.len()];
        if has_markers {
            n_marked += 1;
        }
        let glyph = Glyph {
            has_line,
            has_markers,
            line_style,
            color,
            shape,
            r: r as i32,
            half: px(14.0) as i32,
            marker_w: px(2.0),
        };
        // Only the first drawn part of a series carries its legend entry.
        let mut pending = !s.label.is_empty();
        if has_line {
            for seg in segments(s, fig.log_x, fig.log_y) {
                let anno = chart.draw_series(LineSeries::new(seg, line_style))?;
                if pending {
                    anno.label(s.label.as_str())
                        .legend(move |(x, y)| legend_glyph(x, y, glyph));
                    legend_labels.push(s.label.as_str());
                    pending = false;
                }
            }
        }
        if has_markers {
            let pts = valid_points(s, fig.log_x, fig.log_y);
            let fill = color.filled();
            let thin = color.stroke_width(px(2.0));
            let anno = match shape {
                Shape::Circle => chart.draw_series(pts.map(|p| Circle::new(p, r, fill)))?,
                Shape::Triangle => {
                    chart.draw_series(pts.map(|p| TriangleMarker::new(p, r + 1, fill)))?
                }
                Shape::Cross => chart.draw_series(pts.map(|p| Cross::new(p, r + 1, thin)))?,
                Shape::Square => chart.draw_series(pts.map(|p| {
                    let h = r as i32;
                    EmptyElement::at(p) + Rectangle::new([(-h, -h), (h, h)], fill)
                }))?,
            };
            if pending {
                anno.label(s.label.as_str())
                    .legend(move |(x, y)| legend_glyph(x, y, glyph));
                legend_labels.push(s.label.as_str());
            }
        }
    }

    // Frame the plot on all four sides.
    chart.draw_series(std::iter::once(PathElement::new(
        vec![(x0, y1), (x1, y1), (x1, y0)],
        BLACK.stroke_width(1),
    )))?;

    if !legend_labels.is_empty() {
        let margin = px(10.0) as i32;
        let glyph_area = px(40.0) as i32;
        let mut text = MultiLineText::<_, &str>::new((0, 0), &legend_style);
        for l in &legend_labels {
            text.push_line(*l);
        }
        let (tw, th) = text.estimate_dimension().unwrap_or((
            px(150.0) as i32,
            (legend_labels.len() as u32 * px(20.0)) as i32,
        ));
        let size = (tw + glyph_area + 2 * margin, th + 2 * margin);
        let area = chart.plotting_area().dim_in_pixel();
        let (lx, ly) = legend_corner(fig, &xa, &ya, area, size, px(10.0) as i32);
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::Coordinate(lx, ly))
            .margin(margin)
            .legend_area_size(glyph_area)
            .label_font(legend_style.clone())
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(150, 150, 150))
            .draw()?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch_dir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("kfvs-plot-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&d).expect("create temp dir");
        d
    }

    /// Width and height from the IHDR chunk, after checking the signature.
    fn png_size(path: &Path) -> (u32, u32) {
        let b = std::fs::read(path).expect("read png");
        assert!(b.len() > 24, "file too short");
        assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
        assert_eq!(&b[12..16], b"IHDR");
        let be = |o: usize| u32::from_be_bytes([b[o], b[o + 1], b[o + 2], b[o + 3]]);
        (be(16), be(20))
    }

    struct Data {
        x: Vec<f64>,
        exact: Vec<f64>,
        a: Vec<f64>,
        b: Vec<f64>,
    }

    fn data(n: usize) -> Data {
        let x: Vec<f64> = (0..n).map(|i| (i as f64 + 0.5) / n as f64).collect();
        let exact: Vec<f64> = x
            .iter()
            .map(|&x| if x < 0.5 { 1.0 } else { 0.125 })
            .collect();
        let a: Vec<f64> = x
            .iter()
            .map(|&x| 0.5625 - 0.4375 * ((x - 0.5) * 25.0).tanh())
            .collect();
        let mut b: Vec<f64> = x
            .iter()
            .map(|&x| 0.5625 - 0.4375 * ((x - 0.5) * 12.0).tanh())
            .collect();
        b[n / 3] = f64::NAN;
        Data { x, exact, a, b }
    }

    fn shock_figure(d: &Data) -> Figure<'_> {
        Figure {
            title: "Sod shock tube, t = 0.2".into(),
            x_label: "x".into(),
            y_label: "density ρ".into(),
            series: vec![
                Series {
                    label: "exact".into(),
                    x: &d.x,
                    y: &d.exact,
                    style: Style::Line,
                },
                Series {
                    label: "KFVS, 1st order".into(),
                    x: &d.x,
                    y: &d.a,
                    style: Style::Markers,
                },
                Series {
                    label: "KFVS, MUSCL".into(),
                    x: &d.x,
                    y: &d.b,
                    style: Style::LineMarkers,
                },
            ],
            log_x: false,
            log_y: false,
        }
    }

    #[test]
    fn draws_three_series_png() {
        let d = data(100);
        let fig = shock_figure(&d);
        let path = scratch_dir("three").join("shock.png");
        draw_png(&fig, &path, 1000, 700).expect("draw");
        assert_eq!(png_size(&path), (1000, 700));
        draw_png(&fig, &path, 640, 480).expect("draw smaller");
        assert_eq!(png_size(&path), (640, 480));
    }

    fn convergence_data() -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let h: Vec<f64> = (0..6).map(|k| 0.1 / 2f64.powi(k)).collect();
        let e1: Vec<f64> = h.iter().map(|h| 0.8 * h).collect();
        let e2: Vec<f64> = h.iter().map(|h| 3.0 * h * h).collect();
        (h, e1, e2)
    }

    fn convergence_figure<'a>(h: &'a [f64], e1: &'a [f64], e2: &'a [f64]) -> Figure<'a> {
        Figure {
            title: "Grid convergence".into(),
            x_label: "h".into(),
            y_label: "L1 error".into(),
            series: vec![
                Series {
                    label: "first order".into(),
                    x: h,
                    y: e1,
                    style: Style::LineMarkers,
                },
                Series {
                    label: "second order".into(),
                    x: h,
                    y: e2,
                    style: Style::LineMarkers,
                },
            ],
            log_x: true,
            log_y: true,
        }
    }

    #[test]
    fn draws_log_log() {
        let (h, e1, mut e2) = convergence_data();
        e2[2] = 0.0; // skipped on a log axis
        let fig = convergence_figure(&h, &e1, &e2);
        let path = scratch_dir("loglog").join("conv.png");
        draw_png(&fig, &path, 800, 600).expect("draw");
        assert_eq!(png_size(&path), (800, 600));
    }

    #[test]
    fn constant_and_single_point_series_draw() {
        let x = [1.0, 2.0, 3.0];
        let y = [5.0, 5.0, 5.0];
        let zero = [0.0];
        let dir = scratch_dir("const");
        for (log, xs, ys) in [
            (false, &x[..], &y[..]),
            (true, &x[..], &y[..]),
            (false, &zero[..], &zero[..]),
        ] {
            let fig = Figure {
                title: "constant".into(),
                x_label: String::new(),
                y_label: String::new(),
                series: vec![Series {
                    label: String::new(),
                    x: xs,
                    y: ys,
                    style: Style::LineMarkers,
                }],
                log_x: log,
                log_y: log,
            };
            let path = dir.join(format!("c{log}{}.png", xs.len()));
            draw_png(&fig, &path, 300, 200).expect("draw");
            assert_eq!(png_size(&path), (300, 200));
        }
    }

    #[test]
    fn range_has_margin_and_skips_bad_points() {
        let x = [0.0, f64::NAN, 10.0, f64::INFINITY];
        let y = [1.0, 100.0, 3.0, 1000.0];
        let fig = Figure {
            title: String::new(),
            x_label: String::new(),
            y_label: String::new(),
            series: vec![Series {
                label: String::new(),
                x: &x,
                y: &y,
                style: Style::Line,
            }],
            log_x: false,
            log_y: false,
        };
        let xr = axis_range(&fig, false, false, true).unwrap();
        let yr = axis_range(&fig, false, false, false).unwrap();
        assert!((xr.start + 0.5).abs() < 1e-12 && (xr.end - 10.5).abs() < 1e-12);
        assert!((yr.start - 0.9).abs() < 1e-12 && (yr.end - 3.1).abs() < 1e-12);
        // On a log x axis the x = 0 point goes too.
        let yr = axis_range(&fig, true, false, false).unwrap();
        assert!((yr.start - 2.7).abs() < 1e-12 && (yr.end - 3.3).abs() < 1e-12);
    }

    #[test]
    fn bad_path_is_an_error() {
        let d = data(20);
        let fig = shock_figure(&d);
        let path = scratch_dir("bad").join("no/such/dir/plot.png");
        match draw_png(&fig, &path, 400, 300) {
            Err(PlotError::Draw { path: p, msg }) => {
                assert_eq!(p, path);
                assert!(!msg.is_empty());
            }
            other => panic!("expected Draw error, got {other:?}"),
        }
        assert!(!path.exists());
    }

    #[test]
    fn all_nan_is_no_data() {
        let x = [f64::NAN; 4];
        let y = [1.0, 2.0, 3.0, 4.0];
        let neg = [-1.0, -2.0, 0.0, 4.0];
        let fig = Figure {
            title: "empty".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            series: vec![Series {
                label: "nan".into(),
                x: &x,
                y: &y,
                style: Style::Line,
            }],
            log_x: false,
            log_y: false,
        };
        let path = scratch_dir("nan").join("nan.png");
        match draw_png(&fig, &path, 400, 300) {
            Err(PlotError::NoData { title }) => assert_eq!(title, "empty"),
            other => panic!("expected NoData, got {other:?}"),
        }
        assert!(!path.exists());
        // On a log axis only positive points count: one is enough to draw,
        // none is no data; so is a figure without series.
        let fig = Figure {
            series: vec![Series {
                label: String::new(),
                x: &neg,
                y: &y,
                style: Style::Markers,
            }],
            log_x: true,
            ..fig
        };
        assert!(draw_png(&fig, &path, 400, 300).is_ok());
        let fig = Figure {
            series: vec![Series {
                label: String::new(),
                x: &neg[..3],
                y: &y[..3],
                style: Style::Markers,
            }],
            ..fig
        };
        assert!(matches!(
            draw_png(&fig, &path, 400, 300),
            Err(PlotError::NoData { .. })
        ));
        let fig = Figure {
            series: vec![],
            ..fig
        };
        assert!(matches!(
            draw_png(&fig, &path, 400, 300),
            Err(PlotError::NoData { .. })
        ));
    }

    /// Renders example PNGs next to Cargo.toml for a visual check:
    /// `cargo test -- --ignored render_example`.
    #[test]
    #[ignore]
    fn render_example() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let d = data(100);
        draw_png(&shock_figure(&d), &root.join("example.png"), 1000, 700).expect("draw");
        let (h, e1, e2) = convergence_data();
        let fig = convergence_figure(&h, &e1, &e2);
        draw_png(&fig, &root.join("example_loglog.png"), 1000, 700).expect("draw");
    }
}
