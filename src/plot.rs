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
        render(fig, root, m, xr, yr, scale)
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
        let scale = (f64::from(width) / 1000.0)
            .min(f64::from(height) / 700.0)
            .clamp(0.4, 4.0);
        draw(&root, metrics, scale)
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

/// Top-left corner (in plot-area pixels) for a legend box of `size`: the
/// candidate place that covers the fewest data points and line samples,
/// upper right first among equals.
fn legend_corner(
    fig: &Figure,
    xa: &Axis,
    ya: &Axis,
    area: (i32, i32),
    size: (i32, i32),
    inset: i32,
) -> (i32, i32) {
    let (aw, ah) = area;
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
    let candidates = [inset, bottom, middle].map(|y| [(right, y), (inset, y)]);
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
    // The first of the least hidden.
    let candidates = candidates.into_iter().flatten();
    candidates.min_by_key(hidden).unwrap_or((right, inset))
}

// ---------------------------------------------------------------------------
// The figure.

fn render(
    fig: &Figure,
    root: &Area,
    m: &Metrics,
    xr: Range<f64>,
    yr: Range<f64>,
    scale: f64,
) -> DrawResult {
    let sz = move |v: f64| v * scale;
    let px = move |v: f64| (v * scale).round().max(1.0) as i32;
    let (title_size, tick_size, desc_size, legend_size) = (sz(26.0), sz(15.0), sz(19.0), sz(16.0));

    root.fill(&WHITE)?;
    let (w, h) = root.dim_in_pixel();
    let (w, h) = (w as i32, h as i32);
    let n_x = (f64::from(w) / sz(110.0)).clamp(3.0, 10.0) as usize;
    let n_y = (f64::from(h) / sz(80.0)).clamp(3.0, 10.0) as usize;
    let xa = Axis::new(xr, fig.log_x, n_x);
    let ya = Axis::new(yr, fig.log_y, n_y);

    // Layout, from the outside in.
    let margin = px(16.0);
    let (major_len, minor_len, tick_gap) = (px(6.0), px(3.0), px(4.0));
    let y_label_w = ticks_width(m, &ya.major, tick_size);
    let x_label_half = ticks_width(m, &xa.major, tick_size) / 2;
    // Without a title, a gap.
    let top = margin + band(&fig.title, title_size, px(14.0)).max(px(8.0));
    let x_desc_h = band(&fig.x_label, desc_size, px(8.0));
    let y_desc_w = band(&fig.y_label, desc_size, px(12.0));
    let bottom = h - margin - x_desc_h - tick_size.ceil() as i32 - major_len - tick_gap;
    let left = margin + y_desc_w + y_label_w + major_len + tick_gap;
    let right = w - margin.max(x_label_half + px(4.0));
    if right - left < 20 || bottom - top < 20 {
        // Too little room for a plot: leave the image blank.
        return Ok(());
    }
    // Pixels as plotters' chart on the plot area maps them: x from `left`
    // to `right - 1`, y from `bottom - 1` up to `top`.
    let to_px = |x: f64, y: f64| (xa.pixel(x, left, right - 1), ya.pixel(y, bottom - 1, top));
    let (x_lo, x_hi, y_lo, y_hi) = (xa.lo, xa.hi, ya.lo, ya.hi);
    let (frame_l, frame_b) = to_px(x_lo, y_lo);
    let (frame_r, frame_t) = to_px(x_hi, y_hi);

    // Grid: light minor lines, then major ones.
    let minor_style = RGBColor(236, 236, 236).stroke_width(1);
    let major_style = RGBColor(210, 210, 210).stroke_width(1);
    for (axis, vertical) in [(&xa, true), (&ya, false)] {
        for (major, style) in [(false, minor_style), (true, major_style)] {
            for (t, _) in axis.ticks().filter(|t| t.1.is_some() == major) {
                let ends = if vertical {
                    vec![to_px(t, y_lo), to_px(t, y_hi)]
                } else {
                    vec![to_px(x_lo, t), to_px(x_hi, t)]
                };
                root.draw(&PathElement::new(ends, style))?;
            }
        }
    }

    // Data; each legend entry: label, colour, line and marker shape.
    let mut legend = Vec::new();
    let mut n_marked = 0usize;
    let mark = (px(3.0), px(2.0) as u32);
    for (i, s) in fig.series.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        let line_w = if i == 0 { px(3.0) } else { px(2.0) } as u32;
        let line = (s.style != Style::Markers).then(|| color.stroke_width(line_w));
        let marker = (s.style != Style::Line).then(|| {
            n_marked += 1;
            n_marked - 1
        });
        let segments = segments(s, fig.log_x, fig.log_y);
        if let Some(style) = line {
            for seg in &segments {
                let points: Vec<_> = seg.iter().map(|&(x, y)| to_px(x, y)).collect();
                root.draw(&PathElement::new(points, style))?;
            }
        }
        if let Some(shape) = marker {
            for &(x, y) in segments.iter().flatten() {
                draw_marker(root, color, shape, mark, to_px(x, y))?;
            }
        }
        if !s.label.is_empty() {
            legend.push((s.label.as_str(), color, line, marker));
        }
    }

    // Frame, tick marks and tick labels.
    let axis_style = BLACK.stroke_width(1);
    let frame = [(frame_l, frame_t), (frame_r, frame_b)];
    root.draw(&Rectangle::new(frame, axis_style))?;
    let tick_style = (major_len, minor_len, tick_gap, tick_size);
    let x_ticks: Vec<_> = xa.ticks().map(|(t, l)| (to_px(t, y_lo).0, l)).collect();
    draw_ticks(root, m, (true, frame_b), &x_ticks, tick_style)?;
    let y_ticks: Vec<_> = ya.ticks().map(|(t, l)| (to_px(x_lo, t).1, l)).collect();
    draw_ticks(root, m, (false, frame_l), &y_ticks, tick_style)?;

    // Title and axis labels, centred on the plot.
    let mid_x = (frame_l + frame_r) / 2;
    let mid_y = (frame_t + frame_b) / 2;
    draw_title(root, m, &fig.title, title_size, 0.5, mid_x, margin)?;
    let l = Label::new(&fig.x_label, desc_size, Align::Middle, Align::End);
    l.draw(root, m, (mid_x, h - margin))?;
    let l = Label::new(&fig.y_label, desc_size, Align::Middle, Align::Start);
    l.upward().draw(root, m, (margin, mid_y))?;

    // Legend.
    if !legend.is_empty() {
        let pad = px(9.0);
        let sample_w = px(30.0);
        let gap = px(10.0);
        let row_h = (legend_size * 1.4).round() as i32;
        let text_w = m.widest(legend.iter().map(|l| l.0), legend_size).ceil() as i32;
        let size = (
            2 * pad + sample_w + gap + text_w,
            2 * pad + row_h * legend.len() as i32 - (row_h - legend_size.round() as i32) / 2,
        );
        let area = (frame_r - frame_l, frame_b - frame_t);
        let (cx, cy) = legend_corner(fig, &xa, &ya, area, size, px(10.0));
        let (bx, by) = (frame_l + cx, frame_t + cy);
        let box_corners = [(bx, by), (bx + size.0, by + size.1)];
        root.draw(&Rectangle::new(box_corners, WHITE.mix(0.85).filled()))?;
        let outline = RGBColor(160, 160, 160).stroke_width(1);
        root.draw(&Rectangle::new(box_corners, outline))?;
        for (k, &(text, color, line, marker)) in legend.iter().enumerate() {
            let y = by + pad + row_h * k as i32 + legend_size.round() as i32 / 2 + 1;
            let x = bx + pad;
            if let Some(style) = line {
                root.draw(&PathElement::new(vec![(x, y), (x + sample_w, y)], style))?;
            }
            if let Some(shape) = marker {
                draw_marker(root, color, shape, mark, (x + sample_w / 2, y))?;
            }
            let l = Label::new(text, legend_size, Align::Start, Align::Middle);
            l.draw(root, m, (x + sample_w + gap, y))?;
        }
    }
    Ok(())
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
