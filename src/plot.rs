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
//! [`draw_heatmap_png`] renders a [`Heatmap`]: a grid of cells coloured on
//! the viridis scale, with a text in each, row and column labels and a
//! colour bar.
//!
//! No system fonts are used: the text font (DejaVu Sans) is embedded in the
//! binary and registered with `plotters` on first use. Its licence is in
//! `assets/fonts/DejaVu-LICENSE.txt`. Text is laid out here from the font's
//! own metrics and drawn glyph by glyph, because plotters 0.3.7's ab_glyph
//! renderer drops each glyph's side bearing and spaces letters unevenly.
//!
//! Nothing is printed; every failure is returned as a [`PlotError`].

use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use ab_glyph::{Font as _, FontRef};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;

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

/// A 2-D plot. Each series' look (colour, line pattern, marker) comes from
/// its label, see [`looks`].
#[derive(Default)]
pub struct Figure<'a> {
    pub title: String,
    /// A smaller line under the title: what the run was (end time, n, CFL,
    /// gamma); empty for none.
    pub subtitle: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series<'a>>,
    pub log_x: bool,
    pub log_y: bool,
    /// Reference lines `y = c x^(-p)` for each order `p`, through the
    /// highest first point of the data, grey, in the legend as "slope -p".
    pub slopes: Vec<f64>,
    /// When not empty, the labelled x ticks are these values (a grid
    /// ladder's n) instead of round numbers.
    pub x_ticks: Vec<f64>,
}

/// The line pattern of a series: solid for first order, dashed for second,
/// long dashes for third, dotted for particles.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dash {
    Solid,
    Dashed,
    Long,
    Dotted,
}

impl Dash {
    /// Drawn and skipped lengths (in units of the line width); `None` for solid.
    fn pattern(self) -> Option<(f64, f64)> {
        match self {
            Dash::Solid => None,
            Dash::Dashed => Some((5.0, 3.0)),
            Dash::Long => Some((12.0, 4.0)),
            Dash::Dotted => Some((1.0, 2.0)),
        }
    }
}

/// How one series is drawn: colour (the flux), line pattern (the order, or
/// particles), and a marker shape (0 to 3: circle, triangle, cross, square)
/// where the style asks for markers or they are needed to tell two series
/// of one colour and pattern apart.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Look {
    pub colour: RGBColor,
    pub dash: Dash,
    pub marker: Option<usize>,
    /// The reference (exact) solution: a thicker line.
    pub thick: bool,
}

/// Grey of the reference slopes.
const SLOPE_GREY: RGBColor = RGBColor(120, 120, 120);

/// The flux (index in [`crate::flux::FluxName::EVERY`]) and line pattern a
/// method's label names: `kaniel`, `kaniel-o2`, `kaniel (2nd order, van-leer)`,
/// `kaniel-o3`, `kaniel (WENO5-Z + SSP-RK3)`, `kaniel-particles ppc=100`,
/// `kaniel (hybrid)`; `None` for another label.
fn method_of(label: &str) -> Option<(usize, Dash)> {
    let names = crate::flux::FluxName::EVERY.iter().map(ToString::to_string);
    let named = names
        .enumerate()
        .filter(|(_, n)| label.starts_with(n.as_str()));
    let (flux, name) = named.max_by_key(|(_, n)| n.len())?;
    let rest = &label[name.len()..];
    let dash = if rest.contains("particles") || rest.contains("hybrid") {
        Dash::Dotted
    } else if rest.starts_with("-o2") || rest.contains("2nd order") {
        Dash::Dashed
    } else if rest.starts_with("-o3") || rest.contains("WENO5") {
        Dash::Long
    } else {
        Dash::Solid
    };
    Some((flux, dash))
}

/// The look of every series: `exact` in thick black; a method's label
/// (see [`method_of`]) in its flux's colour with its order's pattern; any
/// other label in the palette colour of its place. A series gets a marker
/// when its style has markers or another shares its colour and pattern;
/// the shape is its rank among the series of its colour, so no two series
/// look alike (up to four of one colour).
pub fn looks(fig: &Figure) -> Vec<Look> {
    let base: Vec<(RGBColor, Dash, bool)> = (fig.series.iter().enumerate())
        .map(|(i, s)| match method_of(&s.label) {
            _ if s.label == "exact" => (PALETTE[0], Dash::Solid, true),
            Some((flux, dash)) => (PALETTE[1 + flux % (PALETTE.len() - 1)], dash, false),
            None => (PALETTE[i % PALETTE.len()], Dash::Solid, i == 0),
        })
        .collect();
    let count = |f: &dyn Fn(&(RGBColor, Dash, bool)) -> bool, upto: usize| {
        base[..upto].iter().filter(|b| f(b)).count()
    };
    (fig.series.iter().zip(&base).enumerate())
        .map(|(i, (s, &(colour, dash, thick)))| {
            let twin = |b: &(RGBColor, Dash, bool)| b.0 == colour && b.1 == dash;
            let shared = count(&twin, base.len()) > 1;
            let rank = count(&|b| b.0 == colour, i);
            let marker = (s.style != Style::Line || shared).then_some(rank % 4);
            Look {
                colour,
                dash,
                marker,
                thick,
            }
        })
        .collect()
}

/// The reference slopes' looks, in the order of [`Figure::slopes`].
fn slope_looks(fig: &Figure) -> Vec<Look> {
    let dashes = [Dash::Solid, Dash::Dashed, Dash::Long];
    (0..fig.slopes.len())
        .map(|k| Look {
            colour: SLOPE_GREY,
            dash: dashes[k % 3],
            marker: (k >= 3).then(|| k / 3 - 1),
            thick: false,
        })
        .collect()
}

/// The order a method's label (see [`method_of`]) names: 2 dashed, 3 long
/// dashes, else 1 (particles and hybrids too).
pub fn order_of(label: &str) -> u8 {
    match method_of(label) {
        Some((_, Dash::Dashed)) => 2,
        Some((_, Dash::Long)) => 3,
        _ => 1,
    }
}

/// Label of a reference slope of order `p`: `slope −2`.
fn slope_label(p: f64) -> String {
    minus(&format!("slope -{}", shortest(p)))
}

/// The two ends `(x, y)` of the reference line of order `p` in data
/// coordinates: from the smallest x of the data, through the highest
/// first point there, to the largest x or to the bottom of the y axis.
fn slope_line(fig: &Figure, p: f64, y_lo: f64) -> Option<[(f64, f64); 2]> {
    let points: Vec<(f64, f64)> = (fig.series.iter())
        .flat_map(|s| segments(s, fig.log_x, fig.log_y))
        .flatten()
        .collect();
    let (x0, x1) = min_max(points.iter().map(|p| p.0))?;
    let firsts = points.iter().filter(|q| q.0 == x0).map(|q| q.1);
    let y0 = firsts.fold(f64::NEG_INFINITY, f64::max);
    let end = |x: f64| y0 * (x / x0).powf(-p);
    let x_end = if end(x1) < y_lo {
        x0 * (y0 / y_lo).powf(1.0 / p)
    } else {
        x1
    };
    (x_end > x0 && p > 0.0).then_some([(x0, y0), (x_end, end(x_end))])
}

/// Failure to draw a figure.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    #[error("cannot draw {path}: {msg}")]
    Draw { path: PathBuf, msg: String },
    #[error("figure {title:?} has no finite data")]
    NoData { title: String },
    /// The inputs of a heatmap are inconsistent: a table whose shape does
    /// not match the labels, or an unusable colour range.
    #[error("heatmap {title:?}: {what}")]
    Shape { title: String, what: String },
}

static FONT_BYTES: &[u8] = include_bytes!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/assets/fonts/DejaVuSans.ttf"
));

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

/// Draw the figure as a PNG of width x height pixels (default use: 1000 x 700).
///
/// `path` must end in `.png`; sizes below 100 x 100 are refused. On error no
/// partial file is left behind.
pub fn draw_png(fig: &Figure, path: &Path, width: u32, height: u32) -> Result<(), PlotError> {
    check_target(path, width, height)?;
    let (Some(xr), Some(yr)) = (axis_range(fig, true), axis_range(fig, false)) else {
        return Err(PlotError::NoData {
            title: fig.title.clone(),
        });
    };
    paint(path, width, height, |root, m, scale| {
        let size = (width as i32, height as i32);
        match layout(fig, m, size, (xr, yr), scale) {
            Some(l) => render(fig, root, m, &l, scale),
            // Too little room for a plot: leave the image blank.
            None => root.fill(&WHITE),
        }
    })
}

pub(crate) fn draw_error(path: &Path, msg: String) -> PlotError {
    PlotError::Draw {
        path: path.to_path_buf(),
        msg,
    }
}

/// The checks every figure's target passes: a `.png` name, at least 100 x 100.
pub(crate) fn check_target(path: &Path, width: u32, height: u32) -> Result<(), PlotError> {
    let png = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png"));
    if width < 100 || height < 100 {
        let msg = format!("image size {width}x{height} is too small");
        return Err(draw_error(path, msg));
    }
    if !png {
        return Err(draw_error(path, "the file name must end in .png".into()));
    }
    Ok(())
}

/// Runs `draw(root, metrics, scale)` on a fresh bitmap and saves it to
/// `path`; on error no partial file is left behind. `scale` is 1 for a
/// 1000 x 700 image.
pub(crate) fn paint(
    path: &Path,
    width: u32,
    height: u32,
    draw: impl FnOnce(&Area, &Metrics, f64) -> DrawResult,
) -> Result<(), PlotError> {
    let metrics = font_for(path)?;
    let io = |e: std::io::Error| draw_error(path, e.to_string());
    crate::output::atomically(path, io, |partial| {
        let root = BitMapBackend::new(partial, (width, height)).into_drawing_area();
        draw(&root, metrics, scale_of(width, height))
            .and_then(|()| root.present())
            .map_err(|e| draw_error(path, e.to_string()))
    })
}

/// The embedded font's metrics, or the error of drawing `path` without it.
pub(crate) fn font_for(path: &Path) -> Result<&'static Metrics, PlotError> {
    font().ok_or_else(|| draw_error(path, "the embedded font could not be loaded".into()))
}

/// Position of `v` between `lo` (0) and `hi` (1), not clamped; halved so
/// that even a range of +-f64::MAX does not overflow.
pub(crate) fn frac(v: f64, lo: f64, hi: f64) -> f64 {
    (v / 2.0 - lo / 2.0) / (hi / 2.0 - lo / 2.0)
}

/// The smallest and largest of `values`; `None` for none.
pub(crate) fn min_max(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    values.into_iter().fold(None, |acc, v| match acc {
        None => Some((v, v)),
        Some((a, b)) => Some((a.min(v), b.max(v))),
    })
}

/// Whether a coordinate may be plotted on a (log or linear) axis.
fn usable(v: f64, log: bool) -> bool {
    v.is_finite() && (!log || v > 0.0)
}

/// Runs of consecutive drawable points: a line is broken at unusable ones;
/// together they are every point of the series that can be drawn.
fn segments(s: &Series, log_x: bool, log_y: bool) -> Vec<Vec<(f64, f64)>> {
    let points: Vec<(f64, f64)> = s.x.iter().copied().zip(s.y.iter().copied()).collect();
    points
        .split(|&(x, y)| !(usable(x, log_x) && usable(y, log_y)))
        .filter(|run| !run.is_empty())
        .map(<[_]>::to_vec)
        .collect()
}

/// Range of the x (`want_x`) or y axis over all drawable points, padded by 5%
/// (in log space for a log axis) and never empty.
fn axis_range(fig: &Figure, want_x: bool) -> Option<Range<f64>> {
    let log = if want_x { fig.log_x } else { fig.log_y };
    let (lo, hi) = min_max(
        fig.series
            .iter()
            .flat_map(|s| segments(s, fig.log_x, fig.log_y))
            .flatten()
            .map(|(x, y)| if want_x { x } else { y })
            .map(|v| if log { v.log10() } else { v }),
    )?;
    // Half the span, which cannot overflow. Constant data gets a visible
    // extent around the value (on a log axis about a factor of 2 either way).
    let half = hi / 2.0 - lo / 2.0;
    let pad = if half > 0.5e-12 * lo.abs().max(hi.abs()) {
        0.1 * half
    } else if log {
        0.3
    } else if lo != 0.0 {
        0.1 * lo.abs()
    } else {
        1.0
    };
    // Where the padding overflows (or underflows to zero on a log axis),
    // keep the data's own bound.
    let unlog = |v: f64| if log { 10f64.powf(v) } else { v };
    let padded = |v: f64, bound: f64| {
        Some(unlog(v))
            .filter(|&v| usable(v, log))
            .unwrap_or(unlog(bound))
    };
    let (a, b) = (padded(lo - pad, lo), padded(hi + pad, hi));
    (usable(a, log) && usable(b, log) && a < b).then_some(a..b)
}

/// A 1, 2 or 5 times a power of ten, giving about `target` steps over `span`.
fn nice_step(span: f64, target: usize) -> f64 {
    let raw = span / target.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let norm = raw / mag;
    let m = [1.0, 2.0, 5.0].into_iter().find(|&m| norm <= m);
    m.unwrap_or(10.0) * mag
}

/// Multiples of a nice step inside `[lo, hi]`, with their labels.
pub(crate) fn linear_ticks(lo: f64, hi: f64, target: usize) -> Vec<(f64, String)> {
    let step = if (hi - lo).is_finite() {
        nice_step(hi - lo, target)
    } else {
        nice_step(hi / 2.0 - lo / 2.0, (target / 2).max(1))
    };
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
    // Large or small ticks get a common power of ten: 0.5×10⁶, 1.0×10⁶, 1.5×10⁶.
    let power = (max_abs >= 1e5 || (max_abs > 0.0 && max_abs < 1e-3))
        .then(|| (max_abs.log10() + 1e-9).floor() as i32);
    let f = power.map_or(1.0, |e| 10f64.powi(e));
    let decimals = (-((step / f).log10() + 1e-9).floor()).max(0.0) as usize;
    let label = |t: f64| match power {
        Some(_) if t == 0.0 => "0".into(),
        Some(e) => format!("{:.decimals$}×10{}", t / f, superscript(e)),
        None => format!("{t:.decimals$}"),
    };
    ticks.into_iter().map(|t| (t, minus(&label(t)))).collect()
}

/// `s` with typographic minus signs.
fn minus(s: &str) -> String {
    s.replace('-', "\u{2212}")
}

/// The digits of `e` as superscripts.
fn superscript(e: i32) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    e.to_string()
        .chars()
        .map(|c| c.to_digit(10).map_or('⁻', |d| DIGITS[d as usize]))
        .collect()
}

/// Major (labelled) and minor ticks of a log axis over `[lo, hi]`.
fn log_ticks(lo: f64, hi: f64, target: usize) -> (Vec<(f64, String)>, Vec<f64>) {
    let (a, b) = (lo.log10(), hi.log10());
    let span = b - a;
    if !(span.is_finite() && span > 0.0) {
        return (Vec::new(), Vec::new());
    }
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
    let every = (nice_step(span, target).ceil() as i32).max(1);
    let (mut major, mut minor) = (Vec::new(), Vec::new());
    for d in (a.floor() as i32)..=(b.ceil() as i32) {
        let p = 10f64.powi(d);
        if every > 1 {
            if inside(p) {
                if d.rem_euclid(every) == 0 {
                    major.push(p);
                } else if span <= 40.0 {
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
pub(crate) fn shortest(v: f64) -> String {
    let rounded: f64 = format!("{v:.6e}").parse().unwrap_or(v);
    format!("{rounded}")
}

/// `10⁻⁴` or `5×10⁻⁴` for a positive `v`.
fn power_label(v: f64) -> String {
    let e = (v.log10() + 1e-9).floor() as i32;
    let m = shortest(v / 10f64.powi(e));
    if m == "1" {
        format!("10{}", superscript(e))
    } else {
        format!("{m}×10{}", superscript(e))
    }
}

/// A linear or logarithmic axis with precomputed ticks, ours rather than
/// plotters' coordinates so that tick choice and labels are ours.
#[derive(Clone)]
struct Axis {
    log: bool,
    lo: f64,
    hi: f64,
    /// Labelled ticks.
    major: Vec<(f64, String)>,
    /// Unlabelled ticks (log axes only).
    minor: Vec<f64>,
}

impl Axis {
    fn new(range: Range<f64>, log: bool, target: usize) -> Self {
        let (lo, hi) = (range.start, range.end);
        let (major, minor) = if log {
            log_ticks(lo, hi, target)
        } else {
            (linear_ticks(lo, hi, target), Vec::new())
        };
        Self {
            log,
            lo,
            hi,
            major,
            minor,
        }
    }

    /// Every tick, major ones first, each with its label (`None`: minor).
    fn ticks(&self) -> impl Iterator<Item = (f64, Option<&str>)> + '_ {
        let major = self.major.iter().map(|t| (t.0, Some(t.1.as_str())));
        major.chain(self.minor.iter().map(|&t| (t, None)))
    }

    /// Position of `v` along the axis, 0 at `lo` and 1 at `hi`.
    fn frac(&self, v: f64) -> f64 {
        if self.log {
            (v.log10() - self.lo.log10()) / (self.hi.log10() - self.lo.log10())
        } else {
            frac(v, self.lo, self.hi)
        }
    }

    /// The pixel of `v` when `lo` is at pixel `from` and `hi` at `to`, as
    /// plotters' `Ranged::map` rounds it (saturating; NaN gives 0).
    fn pixel(&self, v: f64, from: i32, to: i32) -> i32 {
        (f64::from(from) + self.frac(v) * f64::from(to - from)).round() as i32
    }
}

pub(crate) type Area<'b> = DrawingArea<BitMapBackend<'b>, Shift>;
pub(crate) type DrawResult =
    Result<(), DrawingAreaErrorKind<<BitMapBackend<'static> as DrawingBackend>::ErrorType>>;

// ---------------------------------------------------------------------------
// Text layout.
//
// plotters 0.3.7's ab_glyph renderer places every glyph's ink box at the pen
// position, dropping the glyph's left side bearing, which makes the letter
// spacing visibly uneven. So text is laid out here from the font's own
// metrics (advances, side bearings, kerning) and drawn one glyph at a time, each at
// the position its bearing asks for.

/// Horizontal metrics of the embedded font, read with `ab_glyph` (the
/// library plotters draws it with).
pub(crate) struct Metrics {
    font: FontRef<'static>,
    /// Ascender to descender in font units: ab_glyph's pixel size maps this
    /// height to `size` pixels.
    height: f64,
    ascender: f64,
}

impl Metrics {
    /// Ink start of each glyph along the line and the total advance, in
    /// pixels, for text of pixel size `size`.
    fn layout(&self, text: &str, size: f64) -> (Vec<(char, f64)>, f64) {
        let f = &self.font;
        let k = size / self.height;
        let mut pen = 0.0;
        let mut prev = None;
        let mut out = Vec::with_capacity(text.len());
        for c in text.chars() {
            let g = f.glyph_id(c);
            if let Some(p) = prev {
                pen += f64::from(f.kern_unscaled(p, g)) * k;
            }
            out.push((c, pen + f64::from(f.h_side_bearing_unscaled(g)) * k));
            pen += f64::from(f.h_advance_unscaled(g)) * k;
            prev = Some(g);
        }
        (out, pen)
    }

    /// Advance width of `text` at pixel size `size`.
    pub(crate) fn width(&self, text: &str, size: f64) -> f64 {
        self.layout(text, size).1
    }

    /// The largest [`width`](Self::width) of `texts` (0 for none).
    pub(crate) fn widest(
        &self,
        texts: impl IntoIterator<Item = impl AsRef<str>>,
        size: f64,
    ) -> f64 {
        texts
            .into_iter()
            .map(|t| self.width(t.as_ref(), size))
            .fold(0.0, f64::max)
    }
}

/// The width in whole pixels of the widest label of `ticks`.
pub(crate) fn ticks_width(m: &Metrics, ticks: &[(f64, String)], size: f64) -> i32 {
    m.widest(ticks.iter().map(|t| t.1.as_str()), size).ceil() as i32
}

/// The room a line of text of pixel size `size` takes across, with `pad`
/// beside it: none for an empty text.
pub(crate) fn band(text: &str, size: f64, pad: i32) -> i32 {
    if text.is_empty() {
        0
    } else {
        size.ceil() as i32 + pad
    }
}

/// The embedded font, registered with plotters, and its metrics; `None` if
/// it could not be loaded.
pub(crate) fn font() -> Option<&'static Metrics> {
    static FONT_STATE: OnceLock<Option<Metrics>> = OnceLock::new();
    FONT_STATE
        .get_or_init(|| {
            plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES).ok()?;
            let font = FontRef::try_from_slice(FONT_BYTES).ok()?;
            let height = f64::from(font.height_unscaled());
            let ascender = f64::from(font.ascent_unscaled());
            (height > 0.0).then_some(Metrics {
                font,
                height,
                ascender,
            })
        })
        .as_ref()
}

/// Alignment of a text line relative to its anchor.
#[derive(Clone, Copy)]
pub(crate) enum Align {
    Start,
    Middle,
    End,
}

impl Align {
    fn offset(self, extent: f64) -> f64 {
        match self {
            Align::Start => 0.0,
            Align::Middle => -extent / 2.0,
            Align::End => -extent,
        }
    }
}

/// A line of text to draw.
pub(crate) struct Label<'t> {
    text: &'t str,
    size: f64,
    color: RGBColor,
    /// Alignment along the reading direction.
    along: Align,
    /// Alignment across it: `Start` puts the top of the text box (of height
    /// `size`) at the anchor.
    across: Align,
    /// Read bottom to top (a y-axis label).
    upward: bool,
}

impl<'t> Label<'t> {
    /// A black label, read left to right.
    pub(crate) fn new(text: &'t str, size: f64, along: Align, across: Align) -> Self {
        Self {
            text,
            size,
            color: BLACK,
            along,
            across,
            upward: false,
        }
    }

    /// The label read bottom to top (a y-axis label).
    pub(crate) fn upward(self) -> Self {
        Self {
            upward: true,
            ..self
        }
    }

    /// The label in `color`.
    pub(crate) fn color(self, color: RGBColor) -> Self {
        Self { color, ..self }
    }

    /// Draws the label anchored at `at`, glyph by glyph.
    pub(crate) fn draw(&self, root: &Area, m: &Metrics, at: (i32, i32)) -> DrawResult {
        let (glyphs, width) = m.layout(self.text, self.size);
        let s0 = self.along.offset(width);
        // plotters puts the baseline size/2 below the text position.
        let baseline = self.across.offset(self.size) + m.ascender * self.size / m.height;
        let across = baseline - self.size / 2.0;
        let mut style = TextStyle::from((FONT, self.size).into_font()).color(&self.color);
        if self.upward {
            style = style.transform(FontTransform::Rotate270);
        }
        let mut buf = [0u8; 4];
        for (c, ink) in glyphs {
            if c.is_whitespace() {
                continue;
            }
            // The glyph's ink box starts at the whole pixel below its bearing.
            let along = (s0 + ink).floor();
            let (w, h) = root.dim_in_pixel();
            let inside = |p: (i32, i32)| p.0 >= 0 && p.1 >= 0 && p.0 < w as i32 && p.1 < h as i32;
            let pos = if self.upward {
                (at.0 + across.round() as i32, at.1 - along as i32)
            } else {
                (at.0 + along as i32, at.1 + across.round() as i32)
            };
            if !inside(pos) {
                continue; // plotters would pile clipped glyphs up at the edge
            }
            root.draw(&Text::new(&*c.encode_utf8(&mut buf), pos, style.clone()))?;
        }
        Ok(())
    }
}

/// Draws a black title with its top at `margin`, centred on `mid_x` but
/// kept inside the image if it can be; one too wide for the image is
/// shrunk, down to `least` times `size` (charts: half), and starts at the
/// left margin if it is still too wide (a 2D image passes 0: its title always fits, however
/// small, so that the end time it states is never cut off). An empty title
/// draws nothing.
pub(crate) fn draw_title(
    root: &Area,
    m: &Metrics,
    title: &str,
    size: f64,
    least: f64,
    mid_x: i32,
    margin: i32,
) -> DrawResult {
    if title.is_empty() {
        return Ok(());
    }
    let w = root.dim_in_pixel().0 as i32;
    let room = f64::from(w - 2 * margin);
    let fitted = fit_size(m, [title], size, room).max(least * size);
    let half = (m.width(title, fitted) / 2.0).ceil() as i32;
    let x = mid_x.clamp(margin + half, (w - margin - half).max(margin + half));
    Label::new(title, fitted, Align::Middle, Align::Start).draw(root, m, (x, margin))
}

/// Tick marks and their labels outside a plot's frame: for the x axis
/// (`x_axis`) down from the frame's bottom pixel row `edge`, for the y axis
/// left from its left pixel column `edge`. Each tick is its pixel along the
/// axis and its label; a labelled tick gets a mark `len` long and its label
/// (pixel size `size`) `gap` past the mark, an unlabelled one a mark
/// `minor_len` long. The marks are drawn first, then the labels.
pub(crate) fn draw_ticks(
    root: &Area,
    m: &Metrics,
    (x_axis, edge): (bool, i32),
    ticks: &[(i32, Option<&str>)],
    (len, minor_len, gap, size): (i32, i32, i32, f64),
) -> DrawResult {
    for &(p, label) in ticks {
        let l = if label.is_some() { len } else { minor_len };
        let ends = if x_axis {
            vec![(p, edge), (p, edge + l)]
        } else {
            vec![(edge - l, p), (edge, p)]
        };
        root.draw(&PathElement::new(ends, BLACK.stroke_width(1)))?;
    }
    for &(p, label) in ticks {
        let Some(text) = label else { continue };
        let (along, across, at) = if x_axis {
            (Align::Middle, Align::Start, (p, edge + len + gap))
        } else {
            (Align::End, Align::Middle, (edge - len - gap, p))
        };
        Label::new(text, size, along, across).draw(root, m, at)?;
    }
    Ok(())
}

// ---------------------------------------------------------------------------
// Legend.

/// Draws marker `shape` (circle, triangle, cross, square for 0 to 3, in
/// turn) of radius `r` in `color` centred at pixel `c`; a cross is stroked
/// `w` wide.
fn draw_marker(
    root: &Area,
    color: RGBColor,
    shape: usize,
    (r, w): (i32, u32),
    c: (i32, i32),
) -> DrawResult {
    let fill = color.filled();
    match shape % 4 {
        0 => root.draw(&Circle::new(c, r as u32, fill)),
        1 => root.draw(&TriangleMarker::new(c, r as u32 + 1, fill)),
        2 => root.draw(&Cross::new(c, r as u32 + 1, color.stroke_width(w))),
        _ => root.draw(&Rectangle::new(
            [(c.0 - r, c.1 - r), (c.0 + r, c.1 + r)],
            fill,
        )),
    }
}

/// Pixel points of everything drawn in the plot of `l` (markers, and
/// lines sampled every 4 pixels, reference slopes included), in image pixels.
pub fn drawn_samples(fig: &Figure, l: &ChartLayout) -> Vec<(f64, f64)> {
    let to_px = |(x, y): (f64, f64)| l.pixel(x, y);
    let mut lines: Vec<(Vec<(f64, f64)>, bool)> = Vec::new();
    for s in &fig.series {
        for seg in segments(s, fig.log_x, fig.log_y) {
            lines.push((
                seg.into_iter().map(to_px).collect(),
                s.style != Style::Markers,
            ));
        }
    }
    for &p in &fig.slopes {
        if let Some(ends) = slope_line(fig, p, l.ya.lo) {
            lines.push((ends.map(to_px).to_vec(), true));
        }
    }
    let mut samples = Vec::new();
    for (pts, joined) in lines {
        samples.extend(pts.iter().copied());
        if !joined {
            continue;
        }
        for w in pts.windows(2) {
            let (dx, dy) = (w[1].0 - w[0].0, w[1].1 - w[0].1);
            let n = ((dx * dx + dy * dy).sqrt() / 4.0).ceil().min(500.0) as usize;
            samples.extend((1..n).map(|k| {
                let t = k as f64 / n as f64;
                (w[0].0 + t * dx, w[0].1 + t * dy)
            }));
        }
    }
    samples
}

/// Where the parts of a chart go, in image pixels: what [`draw_png`] draws
/// and what a test can check (the legend box against the data).
pub struct ChartLayout {
    /// The plot's frame: left, top, right, bottom pixel.
    pub frame: (i32, i32, i32, i32),
    /// The legend box `(x0, y0, x1, y1)`, `None` without labels.
    pub legend: Option<(i32, i32, i32, i32)>,
    /// Whether the legend is outside the frame (no corner was free).
    pub outside: bool,
    /// The look of each series, then of each reference slope.
    pub looks: Vec<Look>,
    /// Legend entries: text and look.
    pub entries: Vec<(String, Look)>,
    xa: Axis,
    ya: Axis,
    /// Labelled sizes: title, subtitle, ticks, axis labels, legend.
    sizes: [f64; 5],
    margin: i32,
}

impl ChartLayout {
    /// The image pixel of the data point `(x, y)` (not rounded).
    pub fn pixel(&self, x: f64, y: f64) -> (f64, f64) {
        let (fl, ft, fr, fb) = self.frame;
        let fx = f64::from(fl) + self.xa.frac(x) * f64::from(fr - fl);
        (fx, f64::from(fb) - self.ya.frac(y) * f64::from(fb - ft))
    }

    /// The labelled x ticks.
    pub fn x_ticks(&self) -> Vec<f64> {
        self.xa.major.iter().map(|t| t.0).collect()
    }
}

/// The scale of an image against 1000 x 700.
fn scale_of(width: u32, height: u32) -> f64 {
    (f64::from(width) / 1000.0)
        .min(f64::from(height) / 700.0)
        .clamp(0.4, 4.0)
}

/// The layout [`draw_png`] uses for `fig` at `width x height`; `None` when
/// the figure has no finite data or the image is too small for a plot.
pub fn chart_layout(fig: &Figure, width: u32, height: u32) -> Option<ChartLayout> {
    let (xr, yr) = (axis_range(fig, true)?, axis_range(fig, false)?);
    layout(
        fig,
        font()?,
        (width as i32, height as i32),
        (xr, yr),
        scale_of(width, height),
    )
}

/// See [`chart_layout`]: the plot's frame, then the legend in the corner
/// that hides no data, or outside at the right when every corner does.
fn layout(
    fig: &Figure,
    m: &Metrics,
    (w, h): (i32, i32),
    (xr, yr): (Range<f64>, Range<f64>),
    scale: f64,
) -> Option<ChartLayout> {
    let sz = move |v: f64| v * scale;
    let px = move |v: f64| (v * scale).round().max(1.0) as i32;
    let sizes = [sz(26.0), sz(17.0), sz(15.0), sz(19.0), sz(16.0)];
    let [title_size, sub_size, tick_size, desc_size, legend_size] = sizes;
    let n_x = (f64::from(w) / sz(110.0)).clamp(3.0, 10.0) as usize;
    let n_y = (f64::from(h) / sz(80.0)).clamp(3.0, 10.0) as usize;
    let mut xa = Axis::new(xr, fig.log_x, n_x);
    if !fig.x_ticks.is_empty() {
        let inside = fig
            .x_ticks
            .iter()
            .filter(|&&v| xa.frac(v).abs() <= 1.0 && xa.frac(v) >= 0.0);
        xa.major = inside.map(|&v| (v, minus(&shortest(v)))).collect();
        xa.minor.clear();
    }
    let ya = Axis::new(yr, fig.log_y, n_y);
    let margin = px(16.0);
    let (major_len, tick_gap) = (px(6.0), px(4.0));
    let y_label_w = ticks_width(m, &ya.major, tick_size);
    let x_label_half = ticks_width(m, &xa.major, tick_size) / 2;
    let title_band = band(&fig.title, title_size, px(14.0)).max(px(8.0));
    let top = margin + title_band + band(&fig.subtitle, sub_size, px(10.0));
    let x_desc_h = band(&fig.x_label, desc_size, px(8.0));
    let y_desc_w = band(&fig.y_label, desc_size, px(12.0));
    let bottom = h - margin - x_desc_h - tick_size.ceil() as i32 - major_len - tick_gap;
    let left = margin + y_desc_w + y_label_w + major_len + tick_gap;
    let right = w - margin.max(x_label_half + px(4.0));
    let series_looks = looks(fig);
    let mut all_looks = series_looks.clone();
    all_looks.extend(slope_looks(fig));
    let labelled = (fig.series.iter().zip(&series_looks)).filter(|(s, _)| !s.label.is_empty());
    let mut entries: Vec<(String, Look)> = labelled.map(|(s, l)| (s.label.clone(), *l)).collect();
    entries.extend(
        fig.slopes
            .iter()
            .map(|&p| slope_label(p))
            .zip(slope_looks(fig)),
    );
    let (pad, sample_w, gap) = (px(9.0), px(30.0), px(10.0));
    let row_h = (legend_size * 1.4).round() as i32;
    let text_w = m
        .widest(entries.iter().map(|e| e.0.as_str()), legend_size)
        .ceil() as i32;
    let size = (
        2 * pad + sample_w + gap + text_w,
        2 * pad + row_h * entries.len() as i32 - (row_h - legend_size.round() as i32) / 2,
    );
    // Pixels as plotters' chart on the plot area maps them: x from `left`
    // to `right - 1`, y from `bottom - 1` up to `top`.
    let framed = |right: i32| {
        let frame = (
            xa.pixel(xa.lo, left, right - 1),
            ya.pixel(ya.hi, bottom - 1, top),
            xa.pixel(xa.hi, left, right - 1),
            ya.pixel(ya.lo, bottom - 1, top),
        );
        ChartLayout {
            frame,
            legend: None,
            outside: false,
            looks: all_looks.clone(),
            entries: entries.clone(),
            xa: xa.clone(),
            ya: ya.clone(),
            sizes,
            margin,
        }
    };
    if right - left < 20 || bottom - top < 20 {
        return None;
    }
    let mut l = framed(right);
    if entries.is_empty() {
        return Some(l);
    }
    let samples = drawn_samples(fig, &l);
    let (fl, ft, fr, fb) = l.frame;
    let inset = px(10.0);
    let (x_right, y_bottom) = (fr - size.0 - inset, fb - size.1 - inset);
    let ys = [ft + inset, y_bottom, (ft + fb - size.1) / 2];
    let corners = ys.into_iter().flat_map(|y| [(x_right, y), (fl + inset, y)]);
    let hidden = |&(x0, y0): &(i32, i32)| {
        let (x0, y0) = (f64::from(x0 - 4), f64::from(y0 - 4));
        let (x1, y1) = (x0 + f64::from(size.0 + 8), y0 + f64::from(size.1 + 8));
        let inside = |&&(x, y): &&(f64, f64)| (x0..=x1).contains(&x) && (y0..=y1).contains(&y);
        samples.iter().filter(inside).count()
    };
    // The first of the least hidden, upper right first among equals.
    let (best, hides) = corners.map(|c| (c, hidden(&c))).min_by_key(|c| c.1)?;
    let fits_inside = size.0 + 2 * inset <= fr - fl && size.1 + 2 * inset <= fb - ft;
    let room_right = right - size.0 - gap - left;
    if (hides == 0 && fits_inside) || room_right < (right - left) / 2 {
        l.legend = Some((best.0, best.1, best.0 + size.0, best.1 + size.1));
        return Some(l);
    }
    // Outside: the plot narrows, the legend sits at the right of its top.
    let mut l = framed(right - size.0 - gap);
    let x0 = w - margin - size.0;
    l.legend = Some((x0, l.frame.1, x0 + size.0, l.frame.1 + size.1));
    l.outside = true;
    Some(l)
}

/// Draws `points` (pixels) as a line in `look`'s colour and pattern, `width` wide.
fn draw_line(root: &Area, points: &[(f64, f64)], look: Look, width: u32) -> DrawResult {
    let style = look.colour.stroke_width(width);
    let to_i = |p: &(f64, f64)| (p.0.round() as i32, p.1.round() as i32);
    let Some((on, off)) = look.dash.pattern() else {
        return root.draw(&PathElement::new(
            points.iter().map(to_i).collect::<Vec<_>>(),
            style,
        ));
    };
    let (on, off) = (on * f64::from(width.max(1)), off * f64::from(width.max(1)));
    // Walk the polyline, drawing the `on` stretches of the pattern.
    let mut run: Vec<(i32, i32)> = Vec::new();
    let mut phase = 0.0; // distance into the current on + off period
    for w in points.windows(2) {
        let (dx, dy) = (w[1].0 - w[0].0, w[1].1 - w[0].1);
        let len = (dx * dx + dy * dy).sqrt();
        let mut done = 0.0;
        while done < len {
            let drawing = phase < on;
            let step = (if drawing {
                on - phase
            } else {
                on + off - phase
            })
            .min(len - done);
            let at = |t: f64| (w[0].0 + t / len * dx, w[0].1 + t / len * dy);
            if drawing {
                if run.is_empty() {
                    run.push(to_i(&at(done)));
                }
                run.push(to_i(&at(done + step)));
            } else if !run.is_empty() {
                root.draw(&PathElement::new(std::mem::take(&mut run), style))?;
            }
            done += step;
            phase = (phase + step) % (on + off);
        }
    }
    if run.len() > 1 {
        root.draw(&PathElement::new(run, style))?;
    }
    Ok(())
}

// ---------------------------------------------------------------------------
// The figure.

fn render(fig: &Figure, root: &Area, m: &Metrics, l: &ChartLayout, scale: f64) -> DrawResult {
    let px = move |v: f64| (v * scale).round().max(1.0) as i32;
    let [title_size, sub_size, tick_size, desc_size, legend_size] = l.sizes;
    root.fill(&WHITE)?;
    let h = root.dim_in_pixel().1 as i32;
    let (xa, ya) = (&l.xa, &l.ya);
    let (frame_l, frame_t, frame_r, frame_b) = l.frame;
    let to_px = |x: f64, y: f64| {
        let fx = f64::from(frame_l) + xa.frac(x) * f64::from(frame_r - frame_l);
        (
            fx,
            f64::from(frame_b) - ya.frac(y) * f64::from(frame_b - frame_t),
        )
    };
    let to_i = |(x, y): (f64, f64)| (x.round() as i32, y.round() as i32);
    let (x_lo, x_hi, y_lo, y_hi) = (xa.lo, xa.hi, ya.lo, ya.hi);
    let (major_len, minor_len, tick_gap) = (px(6.0), px(3.0), px(4.0));

    // Grid: light minor lines, then major ones.
    let minor_style = RGBColor(236, 236, 236).stroke_width(1);
    let major_style = RGBColor(210, 210, 210).stroke_width(1);
    for (axis, vertical) in [(xa, true), (ya, false)] {
        for (major, style) in [(false, minor_style), (true, major_style)] {
            for (t, _) in axis.ticks().filter(|t| t.1.is_some() == major) {
                let ends = if vertical {
                    [to_px(t, y_lo), to_px(t, y_hi)]
                } else {
                    [to_px(x_lo, t), to_px(x_hi, t)]
                };
                root.draw(&PathElement::new(ends.map(to_i).to_vec(), style))?;
            }
        }
    }

    // Reference slopes, then the data.
    let mark = (px(3.0), px(2.0) as u32);
    let width = |look: &Look| if look.thick { px(3.0) } else { px(2.0) } as u32;
    let slope_lines = fig.slopes.iter().map(|&p| slope_line(fig, p, y_lo));
    for (ends, look) in slope_lines.zip(&l.looks[fig.series.len()..]) {
        if let Some(ends) = ends {
            let points = ends.map(|(x, y)| to_px(x, y));
            draw_line(root, &points, *look, px(1.5) as u32)?;
        }
    }
    for (s, look) in fig.series.iter().zip(&l.looks) {
        let segments = segments(s, fig.log_x, fig.log_y);
        if s.style != Style::Markers {
            for seg in &segments {
                let points: Vec<_> = seg.iter().map(|&(x, y)| to_px(x, y)).collect();
                draw_line(root, &points, *look, width(look))?;
            }
        }
        if let Some(shape) = look.marker {
            for &(x, y) in segments.iter().flatten() {
                draw_marker(root, look.colour, shape, mark, to_i(to_px(x, y)))?;
            }
        }
    }

    // Frame, tick marks and tick labels.
    let axis_style = BLACK.stroke_width(1);
    let frame = [(frame_l, frame_t), (frame_r, frame_b)];
    root.draw(&Rectangle::new(frame, axis_style))?;
    let tick_style = (major_len, minor_len, tick_gap, tick_size);
    let x_ticks: Vec<_> = xa
        .ticks()
        .map(|(t, s)| (to_i(to_px(t, y_lo)).0, s))
        .collect();
    draw_ticks(root, m, (true, frame_b), &x_ticks, tick_style)?;
    let y_ticks: Vec<_> = ya
        .ticks()
        .map(|(t, s)| (to_i(to_px(x_lo, t)).1, s))
        .collect();
    draw_ticks(root, m, (false, frame_l), &y_ticks, tick_style)?;

    // Title, subtitle and axis labels, centred on the plot.
    let (mid_x, mid_y) = ((frame_l + frame_r) / 2, (frame_t + frame_b) / 2);
    draw_title(root, m, &fig.title, title_size, 0.5, mid_x, l.margin)?;
    if !fig.subtitle.is_empty() {
        let w = f64::from(root.dim_in_pixel().0 as i32 - 2 * l.margin);
        let size = fit_size(m, [&fig.subtitle], sub_size, w);
        let y = l.margin + band(&fig.title, title_size, px(14.0)).max(px(8.0));
        let x = mid_x.clamp(
            l.margin + (m.width(&fig.subtitle, size) / 2.0) as i32,
            i32::MAX,
        );
        let text = Label::new(&fig.subtitle, size, Align::Middle, Align::Start);
        text.color(RGBColor(70, 70, 70)).draw(root, m, (x, y))?;
    }
    let text = Label::new(&fig.x_label, desc_size, Align::Middle, Align::End);
    text.draw(root, m, (mid_x, h - l.margin))?;
    let text = Label::new(&fig.y_label, desc_size, Align::Middle, Align::Start);
    text.upward().draw(root, m, (l.margin, mid_y))?;

    // Legend.
    let Some((bx, by, bx1, by1)) = l.legend else {
        return Ok(());
    };
    let (pad, sample_w, gap) = (px(9.0), px(30.0), px(10.0));
    let row_h = (legend_size * 1.4).round() as i32;
    let box_corners = [(bx, by), (bx1, by1)];
    root.draw(&Rectangle::new(box_corners, WHITE.mix(0.85).filled()))?;
    let outline = RGBColor(160, 160, 160).stroke_width(1);
    root.draw(&Rectangle::new(box_corners, outline))?;
    for (k, (text, look)) in l.entries.iter().enumerate() {
        let y = by + pad + row_h * k as i32 + legend_size.round() as i32 / 2 + 1;
        let x = bx + pad;
        let ends = [
            (f64::from(x), f64::from(y)),
            (f64::from(x + sample_w), f64::from(y)),
        ];
        draw_line(root, &ends, *look, width(look))?;
        if let Some(shape) = look.marker {
            draw_marker(root, look.colour, shape, mark, (x + sample_w / 2, y))?;
        }
        let text = Label::new(text, legend_size, Align::Start, Align::Middle);
        text.draw(root, m, (x + sample_w + gap, y))?;
    }
    Ok(())
}

/// Draw `panels` side by side as one PNG of width x height pixels (each
/// panel a [`Figure`] with its own axes and legend), as [`draw_png`] draws one.
pub fn draw_panels_png(
    panels: &[Figure],
    path: &Path,
    width: u32,
    height: u32,
) -> Result<(), PlotError> {
    check_target(path, width, height)?;
    let k = panels.len().max(1) as u32;
    let ranges = (panels.iter())
        .map(|f| Some((axis_range(f, true)?, axis_range(f, false)?)))
        .collect::<Option<Vec<_>>>();
    let Some(ranges) = ranges.filter(|r| !r.is_empty()) else {
        return Err(PlotError::NoData {
            title: panels.first().map_or_else(String::new, |f| f.title.clone()),
        });
    };
    let scale = scale_of(width / k, height);
    paint(path, width, height, |root, m, _| {
        let areas = root.split_evenly((1, k as usize));
        for ((fig, range), area) in panels.iter().zip(ranges).zip(&areas) {
            let (w, h) = area.dim_in_pixel();
            if let Some(l) = layout(fig, m, (w as i32, h as i32), range, scale) {
                render(fig, area, m, &l, scale)?;
            }
        }
        Ok(())
    })
}

// ---------------------------------------------------------------------------
// Heatmap.

/// A grid of coloured cells, `rows x columns`, each with a value and a text
/// drawn inside it, with a colour bar at the right.
///
/// Rows are labelled on the left (top to bottom in order), columns under the
/// grid (left to right), turned to read upwards when they do not fit across.
/// A `None` value (or a non-finite one) means no data: the cell is grey and
/// shows its text, or "–" when the text is empty.
pub struct Heatmap {
    pub title: String,
    /// One per row, e.g. method names.
    pub row_labels: Vec<String>,
    /// One per column, e.g. case names.
    pub column_labels: Vec<String>,
    /// `values[row][column]`.
    pub values: Vec<Vec<Option<f64>>>,
    /// Text inside each cell, e.g. "0.8"; same shape as `values`.
    pub cell_text: Vec<Vec<String>>,
    /// Colour scale from `.0` (worst, dark) to `.1` (best, bright); values
    /// outside are clamped. `.0 > .1` is allowed (lower is better).
    pub value_range: (f64, f64),
    /// Label of the colour bar, e.g. "largest CFL that stays ok".
    pub colour_label: String,
    /// An optional line of small text under the figure.
    pub note: Option<String>,
}

/// Draw the heatmap as a PNG of width x height pixels (default use: 1000 x 700).
///
/// Same conventions as [`draw_png`]. Tables whose shape does not match the
/// labels, or a non-finite or empty `value_range`, give [`PlotError::Shape`];
/// a grid without rows or columns gives [`PlotError::NoData`].
pub fn draw_heatmap_png(
    h: &Heatmap,
    path: &Path,
    width: u32,
    height: u32,
) -> Result<(), PlotError> {
    check_target(path, width, height)?;
    let shape = |what: String| PlotError::Shape {
        title: h.title.clone(),
        what,
    };
    let (rows, cols) = (h.row_labels.len(), h.column_labels.len());
    for (name, lens) in [
        ("values", h.values.iter().map(Vec::len).collect::<Vec<_>>()),
        ("cell_text", h.cell_text.iter().map(Vec::len).collect()),
    ] {
        if lens.len() != rows {
            return Err(shape(format!(
                "{name} has {} rows for {rows} row labels",
                lens.len()
            )));
        }
        if let Some((r, n)) = lens.iter().enumerate().find(|(_, &n)| n != cols) {
            return Err(shape(format!(
                "{name} row {r} has {n} cells for {cols} column labels"
            )));
        }
    }
    if rows == 0 || cols == 0 {
        return Err(PlotError::NoData {
            title: h.title.clone(),
        });
    }
    let (v0, v1) = h.value_range;
    if !(v0.is_finite() && v1.is_finite() && (v1 / 2.0 - v0 / 2.0) != 0.0) {
        return Err(shape(format!(
            "value_range {v0}..{v1} is not a finite, non-empty range"
        )));
    }
    paint(path, width, height, |root, m, scale| {
        render_heatmap(h, root, m, scale)
    })
}

/// Colour of a value: viridis from `range.0` (0) to `range.1` (1), clamped.
fn heat_colour(v: f64, range: (f64, f64)) -> RGBColor {
    let t = frac(v, range.0, range.1);
    ViridisRGB::get_color(if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) })
}

/// Black or white, whichever contrasts more with `bg` (WCAG luminance).
fn text_colour_on(bg: RGBColor) -> RGBColor {
    let lin = |c: u8| {
        let c = f64::from(c) / 255.0;
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    };
    let l = 0.2126 * lin(bg.0) + 0.7152 * lin(bg.1) + 0.0722 * lin(bg.2);
    // Contrast with black (l + 0.05) / 0.05 against white 1.05 / (l + 0.05).
    if (l + 0.05) * (l + 0.05) > 0.0525 {
        BLACK
    } else {
        WHITE
    }
}

/// The largest size up to `size` at which every text is at most `room` wide.
pub(crate) fn fit_size(
    m: &Metrics,
    texts: impl IntoIterator<Item = impl AsRef<str>>,
    size: f64,
    room: f64,
) -> f64 {
    let widest = m.widest(texts, 1.0);
    if widest > 0.0 {
        size.min(room / widest)
    } else {
        size
    }
}

/// Draws RGB `pixels`, top row first, as a `size` block with its top-left
/// corner at `at`.
pub(crate) fn blit(root: &Area, at: (i32, i32), size: (u32, u32), pixels: Vec<u8>) -> DrawResult {
    match BitMapElement::with_owned_buffer(at, size, pixels) {
        Some(bitmap) => root.draw(&bitmap),
        None => Ok(()),
    }
}

/// A vertical colour bar and its key, as the heatmaps and the 2D images
/// draw it: a block `w` x `h` pixels with its top-left corner at `at`, each
/// row in `colour(f)`, `f` from 0 on the bottom row to 1 on the top one; a
/// black frame on the block's edge pixels, or just outside them
/// (`outside`); right of the frame a mark `len` long for each of `ticks`, at
/// `frac(value)` up the bar, and its label (pixel size `size`) `gap` after
/// the mark; `space` past the tick labels (`tick_w` wide), the bar's label
/// read upwards, centred on the bar and shrunk from `label_size` to at most
/// its height (an empty label draws nothing); and `space` under the bar, a
/// `swatch`'s `side` pixel square of its colour with its text (pixel size
/// `size`) `gap` to the right: the key for cells off the scale.
/// A colour bar's label and its size, the tick labels' width, the space
/// around them and the swatch: see [`draw_colour_bar`].
pub(crate) type ColourKey<'k> = (&'k str, f64, i32, i32, Option<(&'k str, RGBColor, i32)>);

pub(crate) fn draw_colour_bar(
    root: &Area,
    m: &Metrics,
    (at, (w, h), outside): ((i32, i32), (i32, i32), bool),
    colour: impl Fn(f64) -> [u8; 3],
    (ticks, frac): (&[(f64, String)], impl Fn(f64) -> f64),
    (len, gap, size): (i32, i32, f64),
    (label, label_size, tick_w, space, swatch): ColourKey,
) -> DrawResult {
    let mut pixels = Vec::with_capacity(3 * (w * h).max(0) as usize);
    for y in 0..h {
        let c = colour(f64::from(h - 1 - y) / f64::from((h - 1).max(1)));
        (0..w).for_each(|_| pixels.extend_from_slice(&c));
    }
    blit(root, at, (w as u32, h as u32), pixels)?;
    let (o, frame) = (i32::from(outside), BLACK.stroke_width(1));
    let corners = [(at.0 - o, at.1 - o), (at.0 + w - 1 + o, at.1 + h - 1 + o)];
    root.draw(&Rectangle::new(corners, frame))?;
    let x = corners[1].0;
    for (v, s) in ticks {
        let y = at.1 + h - 1 - (frac(*v) * f64::from(h - 1)).round() as i32;
        root.draw(&PathElement::new(vec![(x, y), (x + len, y)], frame))?;
        Label::new(s, size, Align::Start, Align::Middle).draw(root, m, (x + len + gap, y))?;
    }
    if !label.is_empty() {
        let label_size = fit_size(m, [label], label_size, f64::from(h));
        let l = Label::new(label, label_size, Align::Middle, Align::Start).upward();
        l.draw(root, m, (x + len + gap + tick_w + space, at.1 + h / 2))?;
    }
    let Some((text, colour, side)) = swatch else {
        return Ok(());
    };
    let (sx, sy) = (at.0, at.1 + h + space);
    let corners = [(sx, sy), (sx + side - 1, sy + side - 1)];
    root.draw(&Rectangle::new(corners, colour.filled()))?;
    let l = Label::new(text, size, Align::Start, Align::Middle);
    l.draw(root, m, (sx + side + gap, sy + side / 2))
}

fn render_heatmap(hm: &Heatmap, root: &Area, m: &Metrics, scale: f64) -> DrawResult {
    let sz = move |v: f64| v * scale;
    let px = move |v: f64| (v * scale).round().max(1.0) as i32;
    let (rows, cols) = (hm.row_labels.len(), hm.column_labels.len());
    root.fill(&WHITE)?;
    let (w, h) = root.dim_in_pixel();
    let (w, h) = (w as i32, h as i32);
    let (fw, fh) = (f64::from(w), f64::from(h));
    let margin = px(16.0);
    let gap = px(8.0);
    let title_size = sz(24.0);
    let (note_size, desc_size) = (sz(13.0), sz(16.0));

    // Vertical bands outside the grid: title, column labels, note.
    let top = margin + band(&hm.title, title_size, px(14.0));
    let note = hm.note.as_deref().filter(|s| !s.is_empty());
    let note_h = band(note.unwrap_or_default(), note_size, gap);

    // Row labels, shrunk to at most a third of the width.
    let (row_texts, col_texts) = (&hm.row_labels, &hm.column_labels);
    let row_size = fit_size(m, row_texts, sz(15.0), fw / 3.0);
    let row_w = m.widest(row_texts, row_size).ceil() as i32;

    // Colour bar and its tick labels on the right.
    let bar_w = px(22.0);
    let tick_size = sz(14.0);
    let (tick_len, tick_gap) = (px(5.0), px(4.0));
    let (v0, v1) = hm.value_range;
    let (lo, hi) = (v0.min(v1), v0.max(v1));
    let tick_w = ticks_width(m, &linear_ticks(lo, hi, 6), tick_size);
    let desc_w = band(&hm.colour_label, desc_size, gap);
    let bar_block = px(20.0) + bar_w + tick_len + tick_gap + tick_w + desc_w;

    // Cell size from the width; column labels turned if they do not fit.
    let grid_w_max = w - 2 * margin - row_w - gap - bar_block;
    let mut cw = f64::from(grid_w_max) / cols as f64;
    let col_size0 = sz(14.0);
    let col_widest = m.widest(col_texts, col_size0);
    let upright = col_widest + sz(6.0) > cw;
    let (col_size, col_h) = if upright {
        // Read upwards, ending just under the grid; at most 40% of the height.
        let size = fit_size(m, col_texts, col_size0, 0.4 * fh);
        let ext = m.widest(col_texts, size);
        (size, ext.ceil() as i32 + gap)
    } else {
        (col_size0, col_size0.ceil() as i32 + gap)
    };
    let grid_h_max = h - top - col_h - note_h - margin;
    let mut ch = f64::from(grid_h_max) / rows as f64;
    if cw < 4.0 || ch < 4.0 {
        // Too little room for a grid: leave the image blank.
        return Ok(());
    }
    // Keep the cells from getting absurdly tall or wide.
    ch = ch.min(cw.max(sz(30.0)) * 1.5);
    cw = cw.min(ch.max(sz(30.0)) * 4.0);
    let grid_w = (cw * cols as f64).round() as i32;
    // Centre the whole block horizontally.
    let block_w = row_w + gap + grid_w + bar_block;
    let x0 = margin + ((w - 2 * margin - block_w) / 2).max(0);
    let gx = x0 + row_w + gap;
    let gy = top;
    let xs: Vec<i32> = (0..=cols)
        .map(|j| gx + (j as f64 * cw).round() as i32)
        .collect();
    let ys: Vec<i32> = (0..=rows)
        .map(|i| gy + (i as f64 * ch).round() as i32)
        .collect();

    // Cells and their text, at one size for all.
    let sep = i32::from(cw >= 12.0 && ch >= 12.0);
    let none_bg = RGBColor(214, 214, 214);
    let cell_texts = hm.cell_text.iter().flatten().map(String::as_str);
    let cell_texts = cell_texts.chain(std::iter::once("–"));
    let text_size = fit_size(m, cell_texts, sz(15.0), cw - sz(6.0)).min(0.6 * ch);
    let mut any_none = false;
    for i in 0..rows {
        for j in 0..cols {
            let v = hm.values[i][j].filter(|v| v.is_finite());
            any_none |= v.is_none();
            let bg = v.map_or(none_bg, |v| heat_colour(v, hm.value_range));
            root.draw(&Rectangle::new(
                [(xs[j], ys[i]), (xs[j + 1] - 1 - sep, ys[i + 1] - 1 - sep)],
                bg.filled(),
            ))?;
            let text = match hm.cell_text[i][j].as_str() {
                "" if v.is_none() => "–",
                t => t,
            };
            if text_size >= 6.0 && !text.is_empty() {
                let fg = v.map_or(RGBColor(90, 90, 90), |_| text_colour_on(bg));
                let at = ((xs[j] + xs[j + 1] - sep) / 2, (ys[i] + ys[i + 1] - sep) / 2);
                let l = Label::new(text, text_size, Align::Middle, Align::Middle);
                l.color(fg).draw(root, m, at)?;
            }
        }
    }

    // Row and column labels.
    for (i, t) in row_texts.iter().enumerate() {
        let at = (gx - gap, (ys[i] + ys[i + 1] - sep) / 2);
        Label::new(t, row_size, Align::End, Align::Middle).draw(root, m, at)?;
    }
    let grid_b = ys[rows] - sep;
    for (j, t) in col_texts.iter().enumerate() {
        let x = (xs[j] + xs[j + 1] - sep) / 2;
        let l = if upright {
            Label::new(t, col_size, Align::End, Align::Middle).upward()
        } else {
            Label::new(t, col_size, Align::Middle, Align::Start)
        };
        l.draw(root, m, (x, grid_b + gap))?;
    }

    // Colour bar: value_range.0 at the bottom, .1 at the top.
    let bx = xs[cols] - sep + px(20.0);
    let bar_h = (grid_b - gy).max(1);
    let n_ticks = (f64::from(bar_h) / sz(50.0)).clamp(2.0, 8.0) as usize;
    let ticks = linear_ticks(lo, hi, n_ticks);
    let colour = |t| {
        let c = heat_colour(v0 + t * (v1 - v0), (v0, v1));
        [c.0, c.1, c.2]
    };
    let bar = ((bx, gy), (bar_w, bar_h), false);
    let ticks = (&ticks[..], |v| frac(v, v0, v1));
    // A "no data" swatch under the bar, where it fits above the note.
    let side = bar_w.min(px(16.0));
    let fits = any_none && grid_b + gap + side < h - margin - note_h;
    let swatch = fits.then_some(("no data", none_bg, side));
    let key = (hm.colour_label.as_str(), desc_size, tick_w, gap, swatch);
    let tick_style = (tick_len, tick_gap, tick_size);
    draw_colour_bar(root, m, bar, colour, ticks, tick_style, key)?;

    // Title and note.
    let mid_x = (gx + xs[cols]) / 2;
    draw_title(root, m, &hm.title, title_size, 0.5, mid_x, margin)?;
    if let Some(note) = note {
        let size = fit_size(m, [note], note_size, f64::from(w - 2 * margin));
        let l = Label::new(note, size, Align::Start, Align::End).color(RGBColor(70, 70, 70));
        // Aligned with the row labels when it fits there.
        let x = if m.width(note, size) <= f64::from(w - margin - x0) {
            x0
        } else {
            margin
        };
        l.draw(root, m, (x, h - margin))?;
    }
    Ok(())
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A fresh directory under the system temp dir, removed when dropped.
    fn scratch_dir() -> tempfile::TempDir {
        tempfile::tempdir().expect("create temp dir")
    }

    /// Width and height from the IHDR chunk, after checking the signature.
    pub(crate) fn png_size(path: &Path) -> (u32, u32) {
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
            ..Default::default()
        }
    }

    #[test]
    fn draws_three_series_png() {
        let d = data(100);
        let fig = shock_figure(&d);
        let dir = scratch_dir();
        let path = dir.path().join("shock.png");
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
            ..Default::default()
        }
    }

    #[test]
    fn draws_log_log() {
        let (h, e1, mut e2) = convergence_data();
        e2[2] = 0.0; // skipped on a log axis
        let fig = convergence_figure(&h, &e1, &e2);
        let dir = scratch_dir();
        let path = dir.path().join("conv.png");
        draw_png(&fig, &path, 800, 600).expect("draw");
        assert_eq!(png_size(&path), (800, 600));
    }

    #[test]
    fn constant_and_single_point_series_draw() {
        let x = [1.0, 2.0, 3.0];
        let y = [5.0, 5.0, 5.0];
        let zero = [0.0];
        let dir = scratch_dir();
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
                ..Default::default()
            };
            let path = dir.path().join(format!("c{log}{}.png", xs.len()));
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
            ..Default::default()
        };
        let xr = axis_range(&fig, true).unwrap();
        let yr = axis_range(&fig, false).unwrap();
        assert!((xr.start + 0.5).abs() < 1e-12 && (xr.end - 10.5).abs() < 1e-12);
        assert!((yr.start - 0.9).abs() < 1e-12 && (yr.end - 3.1).abs() < 1e-12);
        // On a log x axis the x = 0 point goes too.
        let fig = Figure { log_x: true, ..fig };
        let yr = axis_range(&fig, false).unwrap();
        assert!((yr.start - 2.7).abs() < 1e-12 && (yr.end - 3.3).abs() < 1e-12);
    }

    #[test]
    fn bad_path_is_an_error() {
        let d = data(20);
        let fig = shock_figure(&d);
        let dir = scratch_dir();
        let path = dir.path().join("no/such/dir/plot.png");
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
            ..Default::default()
        };
        let dir = scratch_dir();
        let path = dir.path().join("nan.png");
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

    #[test]
    fn extreme_inputs_do_not_panic() {
        let dir = scratch_dir();
        let huge = [-1e308, 0.0, 1e308];
        let tiny = [5e-324, 1e-300, 1e300];
        let mismatched = [1.0, 2.0];
        for (i, (x, y, log)) in [
            (&huge[..], &huge[..], false),
            (&tiny[..], &tiny[..], true),
            (&huge[..], &mismatched[..], false),
        ]
        .into_iter()
        .enumerate()
        {
            let fig = Figure {
                title: "a very long title ".repeat(20),
                x_label: "x".into(),
                y_label: "y".into(),
                series: vec![Series {
                    label: "l".repeat(300),
                    x,
                    y,
                    style: Style::LineMarkers,
                }],
                log_x: log,
                log_y: log,
                ..Default::default()
            };
            for (w, h) in [(100, 100), (1000, 700)] {
                let path = dir.path().join(format!("e{i}_{w}.png"));
                draw_png(&fig, &path, w, h).expect("draw");
                assert_eq!(png_size(&path), (w, h));
            }
        }
    }

    #[test]
    fn bad_size_or_extension_is_an_error() {
        let d = data(10);
        let fig = shock_figure(&d);
        let dir = scratch_dir();
        for (name, w, h) in [("a.jpg", 400, 300), ("noext", 400, 300), ("b.png", 0, 300)] {
            let path = dir.path().join(name);
            assert!(matches!(
                draw_png(&fig, &path, w, h),
                Err(PlotError::Draw { .. })
            ));
            assert!(!path.exists());
        }
        draw_png(&fig, &dir.path().join("c.PNG"), 400, 300).expect("upper-case extension");
    }

    #[test]
    fn tick_labels() {
        let t = linear_ticks(-1.05, 1.05, 8);
        let labels: Vec<&str> = t.iter().map(|(_, s)| s.as_str()).collect();
        assert_eq!(labels, ["\u{2212}1.0", "\u{2212}0.5", "0.0", "0.5", "1.0"]);
        let t = linear_ticks(0.0, 2.1e6, 8);
        assert_eq!(t[1].1, "0.5×10⁶");
        let (major, minor) = log_ticks(2e-5, 0.2, 8);
        let labels: Vec<&str> = major.iter().map(|(_, s)| s.as_str()).collect();
        assert_eq!(labels, ["10⁻⁴", "10⁻³", "10⁻²", "10⁻¹"]);
        assert_eq!(minor.len(), 8 * 4 + 1);
        let (major, _) = log_ticks(0.003, 0.11, 8);
        let labels: Vec<&str> = major.iter().map(|(_, s)| s.as_str()).collect();
        assert_eq!(labels, ["0.005", "0.01", "0.02", "0.05", "0.1"]);
    }

    #[test]
    fn text_layout_matches_plotters() {
        let m = font().expect("embedded font");
        for c in ['A', 'g', 'ρ', '×', '⁻', '⁴'] {
            assert_ne!(m.font.glyph_id(c).0, 0, "glyph for {c:?}");
        }
        for s in ["Grid convergence", "KFVS, 1st order", "AV Te 10⁻⁴ 5×10³"] {
            let ours = m.width(s, 100.0);
            let theirs = (FONT, 100.0).into_font().box_size(s).expect("layout").0;
            assert!(
                (ours - f64::from(theirs)).abs() <= 2.0,
                "{s}: {ours} vs {theirs}"
            );
        }
    }

    /// Renders example PNGs into `$TMPDIR/kfvs-plot-examples` for a visual
    /// check: `cargo test -- --ignored render_example`.
    #[test]
    #[ignore]
    fn render_example() {
        let root = std::env::temp_dir().join("kfvs-plot-examples");
        std::fs::create_dir_all(&root).expect("temp dir");
        let d = data(100);
        draw_png(&shock_figure(&d), &root.join("example.png"), 1000, 700).expect("draw");
        let (h, e1, e2) = convergence_data();
        let fig = convergence_figure(&h, &e1, &e2);
        draw_png(&fig, &root.join("example_loglog.png"), 1000, 700).expect("draw");
    }

    /// The rows and columns of the stability study's map: every method
    /// (every flux at both orders) and its twelve hard cases.
    fn stability_labels() -> (Vec<String>, Vec<String>) {
        use crate::scheme::{LimiterName, Order};
        let orders = [Order::First, Order::Second];
        let methods =
            crate::study::methods(crate::flux::FluxName::ALL, &orders, LimiterName::VanLeer);
        let cases = crate::study::scenario::STABILITY_CASES;
        (
            methods.iter().map(|m| m.label()).collect(),
            cases.iter().map(|c| c.to_string()).collect(),
        )
    }

    /// A largest-stable-CFL table over [`stability_labels`], values
    /// 0.1..1.5, a few without data.
    fn cfl_heatmap() -> Heatmap {
        let (methods, cases) = stability_labels();
        let values: Vec<Vec<Option<f64>>> = (0..methods.len())
            .map(|i| {
                (0..cases.len())
                    .map(|j| {
                        if (i * 7 + j * 5) % 17 == 3 {
                            None
                        } else {
                            let k = (i * 5 + j * 3 + i * j) % 15;
                            Some(0.1 * (k + 1) as f64)
                        }
                    })
                    .collect()
            })
            .collect();
        let cell_text = values
            .iter()
            .map(|r| {
                r.iter()
                    .map(|v| v.map_or(String::new(), |v| format!("{v:.1}")))
                    .collect()
            })
            .collect();
        Heatmap {
            title: "Largest stable CFL number per scheme and test case".into(),
            row_labels: methods,
            column_labels: cases,
            values,
            cell_text,
            value_range: (0.1, 1.5),
            colour_label: "largest CFL that stays ok".into(),
            note: Some("CFL scanned in steps of 0.1 from 0.1 to 1.5; – : run not available".into()),
        }
    }

    #[test]
    fn draws_heatmap_png() {
        let hm = cfl_heatmap();
        assert!(hm.values.iter().flatten().any(Option::is_none));
        let dir = scratch_dir();
        let path = dir.path().join("cfl.png");
        draw_heatmap_png(&hm, &path, 1000, 700).expect("draw");
        assert_eq!(png_size(&path), (1000, 700));
        // Small, and with labels that fit across without turning.
        draw_heatmap_png(&hm, &path, 300, 200).expect("draw small");
        assert_eq!(png_size(&path), (300, 200));
        let hm = Heatmap {
            column_labels: (0..crate::study::scenario::STABILITY_CASES.len())
                .map(|j| format!("{j}"))
                .collect(),
            value_range: (1.5, 0.1),
            note: None,
            ..cfl_heatmap()
        };
        draw_heatmap_png(&hm, &path, 1200, 500).expect("draw reversed");
        assert_eq!(png_size(&path), (1200, 500));
    }

    #[test]
    fn heatmap_bad_input_is_an_error() {
        let dir = scratch_dir();
        let path = dir.path().join("bad.png");
        let mut hm = cfl_heatmap();
        hm.values[3].pop();
        assert!(matches!(
            draw_heatmap_png(&hm, &path, 400, 300),
            Err(PlotError::Shape { .. })
        ));
        let mut hm = cfl_heatmap();
        hm.cell_text.pop();
        assert!(matches!(
            draw_heatmap_png(&hm, &path, 400, 300),
            Err(PlotError::Shape { .. })
        ));
        let mut hm = cfl_heatmap();
        hm.column_labels.push("extra".into());
        assert!(matches!(
            draw_heatmap_png(&hm, &path, 400, 300),
            Err(PlotError::Shape { .. })
        ));
        for range in [(1.0, 1.0), (f64::NAN, 1.0), (0.0, f64::INFINITY)] {
            let hm = Heatmap {
                value_range: range,
                ..cfl_heatmap()
            };
            assert!(matches!(
                draw_heatmap_png(&hm, &path, 400, 300),
                Err(PlotError::Shape { .. })
            ));
        }
        let empty = Heatmap {
            title: "empty".into(),
            row_labels: vec![],
            column_labels: vec![],
            values: vec![],
            cell_text: vec![],
            value_range: (0.0, 1.0),
            colour_label: String::new(),
            note: None,
        };
        match draw_heatmap_png(&empty, &path, 400, 300) {
            Err(PlotError::NoData { title }) => assert_eq!(title, "empty"),
            other => panic!("expected NoData, got {other:?}"),
        }
        let no_columns = Heatmap {
            row_labels: vec!["a".into()],
            values: vec![vec![]],
            cell_text: vec![vec![]],
            ..empty
        };
        assert!(matches!(
            draw_heatmap_png(&no_columns, &path, 400, 300),
            Err(PlotError::NoData { .. })
        ));
        assert!(matches!(
            draw_heatmap_png(&cfl_heatmap(), &dir.path().join("a.jpg"), 400, 300),
            Err(PlotError::Draw { .. })
        ));
        let missing = dir.path().join("no/such/dir/h.png");
        match draw_heatmap_png(&cfl_heatmap(), &missing, 400, 300) {
            Err(PlotError::Draw { path: p, .. }) => assert_eq!(p, missing),
            other => panic!("expected Draw error, got {other:?}"),
        }
        assert!(!path.exists() && !missing.exists());
    }

    #[test]
    fn heatmap_extreme_inputs_do_not_panic() {
        let dir = scratch_dir();
        let one = Heatmap {
            title: "t ".repeat(200),
            row_labels: vec!["r".repeat(300)],
            column_labels: vec!["c".repeat(300)],
            values: vec![vec![Some(f64::NAN)]],
            cell_text: vec![vec!["x".repeat(100)]],
            value_range: (-f64::MAX, f64::MAX),
            colour_label: "l".repeat(300),
            note: Some("n".repeat(500)),
        };
        let wide = Heatmap {
            row_labels: vec!["r".into()],
            column_labels: (0..300).map(|j| format!("c{j}")).collect(),
            values: vec![(0..300).map(|j| Some(f64::from(j))).collect()],
            cell_text: vec![vec![String::new(); 300]],
            value_range: (0.0, 1e-300),
            ..cfl_heatmap()
        };
        for (i, hm) in [one, wide].iter().enumerate() {
            for (w, h) in [(100, 100), (1000, 700)] {
                let path = dir.path().join(format!("h{i}_{w}.png"));
                draw_heatmap_png(hm, &path, w, h).expect("draw");
                assert_eq!(png_size(&path), (w, h));
            }
        }
    }

    /// Renders the example heatmap to `/tmp/kfvs-heatmap-example.png`:
    /// `cargo test -- --ignored render_heatmap_example`.
    #[test]
    #[ignore]
    fn render_heatmap_example() {
        let path = Path::new("/tmp/kfvs-heatmap-example.png");
        draw_heatmap_png(&cfl_heatmap(), path, 1000, 700).expect("draw");
        assert_eq!(png_size(path), (1000, 700));
    }
}
