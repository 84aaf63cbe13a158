//! PNG images of one field of a 2D state: the cells as pixels on a viridis
//! colour scale, x and y axes with ticks, a title and a colour bar.
//!
//! The plot area keeps the domain's physical aspect ratio (its pixel size is
//! [`plot_size`]). Each pixel shows the cell that contains the pixel's centre
//! (nearest neighbour, no smoothing): on small grids a cell is a block of
//! pixels, on grids larger than the plot some rows or columns are skipped.
//! The pixels are filled into one buffer and blitted, so a 1000 x 1000 grid
//! costs a few milliseconds before the PNG encoding.
//!
//! Colours: matplotlib's viridis (van der Walt and Smith, 2015, a perceptually
//! uniform map), as the 8 samples of plotters' `ViridisRGB` interpolated
//! linearly (plotters 0.3.7, `style/colors/colormaps.rs`), tabulated at 256
//! levels. The scale spans the finite values; a constant field gets a range
//! around its value (so it is drawn in the middle colour, no division by
//! zero). Non-finite values (NaN, +-inf) are drawn in [`NON_FINITE`] magenta,
//! which viridis does not contain, with a "non-finite" swatch under the bar.
//!
//! Text, ticks, the title, the colour bar's pieces and errors come from
//! [`crate::plot`] (embedded font, same tick choice, [`PlotError`]), as the
//! heatmaps there draw them.

use std::path::{Path, PathBuf};

use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;

use super::field::Field;
use super::grid::{Grid2d, State2d};
use crate::gas::Gas;
use crate::plot::{
    band, blit, check_target, draw_colour_bar, draw_ticks, draw_title, font_for, frac,
    linear_ticks, min_max, paint, shortest, ticks_width, Align, Area, DrawResult, Label, Metrics,
    PlotError,
};

/// Colour of non-finite values.
pub const NON_FINITE: [u8; 3] = [255, 0, 255];

/// Levels of the colour table.
const LEVELS: usize = 256;

/// A linear map from values to viridis colours over `[lo, hi]`.
#[derive(Debug, Clone)]
pub struct ColourScale {
    pub lo: f64,
    pub hi: f64,
    table: Vec<[u8; 3]>,
}

impl ColourScale {
    /// The scale over `[lo, hi]`; `None` unless both are finite and `lo < hi`.
    pub fn new(lo: f64, hi: f64) -> Option<Self> {
        Self::with_colours(lo, hi, |f| {
            let c = ViridisRGB::get_color(f);
            [c.0, c.1, c.2]
        })
    }

    /// The scale over `[lo, hi]` from black to white (a schlieren image).
    pub fn grey(lo: f64, hi: f64) -> Option<Self> {
        Self::with_colours(lo, hi, |f| [(255.0 * f).round() as u8; 3])
    }

    /// The scale over `[lo, hi]` with `colour(f)` at level `f` in `[0, 1]`.
    fn with_colours(lo: f64, hi: f64, colour: impl Fn(f64) -> [u8; 3]) -> Option<Self> {
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return None;
        }
        let table = (0..LEVELS)
            .map(|k| colour(k as f64 / (LEVELS - 1) as f64))
            .collect();
        Some(Self { lo, hi, table })
    }

    /// The scale over the finite values of `values`; a constant field gets
    /// `value +- 10 %` (`+- 1` for zero), as [`crate::plot`] pads a constant
    /// axis. `None` when no value is finite.
    pub fn of_values(values: &[f64]) -> Option<Self> {
        let (lo, hi) = min_max(values.iter().copied().filter(|v| v.is_finite()))?;
        if lo < hi {
            return Self::new(lo, hi);
        }
        let pad = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        // At +-f64::MAX the padding overflows: keep the value as one end.
        let (a, b) = (lo - pad, hi + pad);
        Self::new(
            if a.is_finite() { a } else { lo },
            if b.is_finite() { b } else { hi },
        )
    }

    /// Position of `v` on the scale, 0 at `lo` and 1 at `hi`, clamped; halved
    /// so that a range of `+-f64::MAX` does not overflow.
    #[inline]
    pub fn frac(&self, v: f64) -> f64 {
        frac(v, self.lo, self.hi).clamp(0.0, 1.0)
    }

    /// Colour of `v`: the nearest of the 256 levels; [`NON_FINITE`] for NaN
    /// and infinities.
    #[inline]
    pub fn colour(&self, v: f64) -> [u8; 3] {
        if !v.is_finite() {
            return NON_FINITE;
        }
        self.table[(self.frac(v) * (LEVELS - 1) as f64).round() as usize]
    }
}

/// Pixel size `(width, height)` of the plot area for `grid`: aspect ratio of
/// the domain; at least one pixel per cell both ways up to 1600 x 1000 (a
/// grid larger than that is subsampled); small grids scaled up by a whole
/// factor until the plot is at least 600 wide and 300 high. Domains more
/// elongated than 32:1 are distorted to keep both sides at least 50 pixels.
pub fn plot_size(grid: &Grid2d) -> (u32, u32) {
    let aspect = (grid.x_max - grid.x_min) / (grid.y_max - grid.y_min);
    let aspect = if aspect.is_finite() && aspect > 0.0 {
        aspect
    } else {
        1.0
    };
    // The width at which every cell gets a pixel in both directions.
    let w_cells = (grid.nx as f64)
        .max((grid.ny as f64 * aspect).ceil())
        .max(1.0);
    let h_cells = w_cells / aspect;
    let k = (600.0 / w_cells).max(300.0 / h_cells).ceil().max(1.0);
    let w = (k * w_cells).min(1600.0).min(1000.0 * aspect);
    let h = w / aspect;
    (w.round().max(50.0) as u32, h.round().max(50.0) as u32)
}

/// The plot area's pixels, RGB, top row first: pixel `(px, py)` shows cell
/// `i = floor((px + 1/2) nx / width)`, `j = ny - 1 - floor((py + 1/2) ny / height)`
/// of `values` (row-major, `j = 0` at the bottom, as [`Field::values`]).
/// Without cells, or with fewer than `nx * ny` values, every pixel is
/// [`NON_FINITE`].
pub fn raster(
    values: &[f64],
    nx: usize,
    ny: usize,
    scale: &ColourScale,
    (width, height): (u32, u32),
) -> Vec<u8> {
    let (w, h) = (width as usize, height as usize);
    if nx == 0 || ny == 0 || values.len() < nx * ny {
        return NON_FINITE.repeat(w * h);
    }
    let columns: Vec<usize> = (0..w)
        .map(|px| ((2 * px + 1) * nx / (2 * w)).min(nx - 1))
        .collect();
    let mut out = Vec::with_capacity(3 * w * h);
    for py in 0..h {
        let j = ny - 1 - ((2 * py + 1) * ny / (2 * h)).min(ny - 1);
        let row = &values[j * nx..(j + 1) * nx];
        for &i in &columns {
            out.extend_from_slice(&scale.colour(row[i]));
        }
    }
    out
}

/// What the images of a 2D run show beyond the fields: contour lines at
/// this many evenly spaced levels over each image, and a schlieren image of
/// the density with this K (see [`schlieren`]).
#[derive(Debug, Clone, Copy, Default)]
pub struct ImageOptions {
    pub contours: Option<usize>,
    pub schlieren: Option<f64>,
}

/// Draw `field` of `state` as a PNG at `path` (ending in `.png`), titled
/// `title` (e.g. `"dmr: density rho, t = 0.2"`, see [`field_title`]); the
/// colour bar is labelled with [`Field::label`]. The image is the plot area of
/// [`plot_size`] plus room for the axes, title and colour bar. A state whose
/// size is not the grid's gives [`PlotError::Shape`], a field with no finite
/// value [`PlotError::NoData`]; on error no partial file is left behind.
pub fn draw_field_png(
    path: &Path,
    gas: Gas,
    grid: &Grid2d,
    state: &State2d,
    field: Field,
    title: &str,
) -> Result<(), PlotError> {
    let image = (field.values(gas, state), field.label(), None, None);
    draw_values_png(path, grid, state, image, title)
}

/// What an image shows: the value of each cell, the colour bar's label,
/// the number of contour levels, and the colour scale (`None`: viridis over
/// the finite values).
pub type Shown<'a> = (Vec<f64>, &'a str, Option<usize>, Option<ColourScale>);

/// Draw an image of `state`'s cells (see [`Shown`]) as [`draw_field_png`]
/// draws a field, with the contour levels drawn over it.
pub fn draw_values_png(
    path: &Path,
    grid: &Grid2d,
    state: &State2d,
    (values, colour_label, contours, scale): Shown,
    title: &str,
) -> Result<(), PlotError> {
    if let Err(e) = super::field::check_shape(grid, state) {
        return Err(PlotError::Shape {
            title: title.into(),
            what: e.to_string(),
        });
    }
    let Some(scale) = scale.or_else(|| ColourScale::of_values(&values)) else {
        return Err(PlotError::NoData {
            title: title.into(),
        });
    };
    let image = FieldImage {
        grid,
        values: &values,
        scale,
        title,
        colour_label,
        contours,
    };
    let layout = image.layout(font_for(path)?);
    check_target(path, layout.width, layout.height)?;
    paint(path, layout.width, layout.height, |root, m, _| {
        image.render(root, m, &layout)
    })
}

/// Schlieren values of the density `rho` (row-major, `nx x ny`, spacings
/// `dx`, `dy`): `exp(-k |grad rho| / max |grad rho|)` per cell (Quirk's
/// numerical schlieren), the gradient by central differences (one-sided at
/// the edges); 1 everywhere for a constant field, NaN where rho is not finite.
pub fn schlieren(rho: &[f64], (nx, ny): (usize, usize), (dx, dy): (f64, f64), k: f64) -> Vec<f64> {
    let at = |i: usize, j: usize| rho[j * nx + i];
    // The centred (or one-sided) difference quotient along one direction.
    let diff = |lo: f64, hi: f64, span: usize, h: f64| (hi - lo) / (span.max(1) as f64 * h);
    let grad: Vec<f64> = (0..nx * ny)
        .map(|c| {
            let (i, j) = (c % nx, c / nx);
            let (il, ir) = (i.saturating_sub(1), (i + 1).min(nx - 1));
            let (jl, jr) = (j.saturating_sub(1), (j + 1).min(ny - 1));
            let gx = diff(at(il, j), at(ir, j), ir - il, dx);
            let gy = diff(at(i, jl), at(i, jr), jr - jl, dy);
            gx.hypot(gy)
        })
        .collect();
    let max = grad
        .iter()
        .copied()
        .filter(|g| g.is_finite())
        .fold(0.0, f64::max);
    let scale = if max > 0.0 { k / max } else { 0.0 };
    grad.iter().map(|g| (-scale * g).exp()).collect()
}

/// The segments, in pixels of a `(width, height)` plot, where `values`
/// (row-major `nx x ny`, `j = 0` at the bottom) cross each of `levels`
/// (marching squares over the cell centres; a saddle is split as the
/// corners pair up in order).
pub fn contour_segments(
    values: &[f64],
    (nx, ny): (usize, usize),
    levels: &[f64],
    (width, height): (f64, f64),
) -> Vec<[(f64, f64); 2]> {
    let centre = |i: f64, j: f64| {
        (
            (i + 0.5) * width / nx as f64,
            height - (j + 0.5) * height / ny as f64,
        )
    };
    let mut out = Vec::new();
    for j in 0..ny.saturating_sub(1) {
        for i in 0..nx.saturating_sub(1) {
            let corners = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
            let v = corners.map(|(a, b)| values[b * nx + a]);
            if v.iter().any(|v| !v.is_finite()) {
                continue;
            }
            for &level in levels {
                let mut cross = Vec::with_capacity(4);
                for e in 0..4 {
                    let (a, b) = (v[e], v[(e + 1) % 4]);
                    if (a < level) != (b < level) {
                        let t = (level - a) / (b - a);
                        let (p, q) = (corners[e], corners[(e + 1) % 4]);
                        let lerp = |p: usize, q: usize| p as f64 + t * (q as f64 - p as f64);
                        cross.push(centre(lerp(p.0, q.0), lerp(p.1, q.1)));
                    }
                }
                out.extend(cross.chunks_exact(2).map(|c| [c[0], c[1]]));
            }
        }
    }
    out
}

/// The title [`write_field_pngs`] gives: `"<scene>: <label>, t = <t>"`.
pub fn field_title(scene: &str, field: Field, t: f64) -> String {
    format!("{scene}: {}, t = {}", field.label(), shortest(t))
}

/// Draw `fields` of `state` at time `t` into `dir` (which must exist) as
/// `<prefix>-<name>.png`, titled by [`field_title`] with `scene`, with the
/// contours of `options`, and its schlieren image as `<prefix>-schlieren.png`;
/// returns the files written.
pub fn write_field_pngs(
    dir: &Path,
    (prefix, scene, t): (&str, &str, f64),
    (fields, options): (&[Field], ImageOptions),
    gas: Gas,
    grid: &Grid2d,
    state: &State2d,
) -> Result<Vec<PathBuf>, PlotError> {
    let mut written = Vec::new();
    for &field in fields {
        let path = dir.join(format!("{prefix}-{}.png", field.name()));
        let image = (
            field.values(gas, state),
            field.label(),
            options.contours,
            None,
        );
        draw_values_png(&path, grid, state, image, &field_title(scene, field, t))?;
        written.push(path);
    }
    if let Some(k) = options.schlieren {
        let rho = Field::Rho.values(gas, state);
        let values = schlieren(&rho, (grid.nx, grid.ny), (grid.dx, grid.dy), k);
        let label = format!("schlieren exp(-{k} |grad rho| / max |grad rho|)");
        let title = format!(
            "{scene}: schlieren of density rho, K = {k}, t = {}",
            shortest(t)
        );
        let path = dir.join(format!("{prefix}-schlieren.png"));
        let image = (values, label.as_str(), None, ColourScale::grey(0.0, 1.0));
        draw_values_png(&path, grid, state, image, &title)?;
        written.push(path);
    }
    Ok(written)
}

/// Everything one image shows.
struct FieldImage<'a> {
    grid: &'a Grid2d,
    values: &'a [f64],
    scale: ColourScale,
    title: &'a str,
    colour_label: &'a str,
    /// Contour levels over the image.
    contours: Option<usize>,
}

/// Pixel positions of the parts of an image.
struct Layout {
    width: u32,
    height: u32,
    /// Top-left pixel and size of the plot area.
    left: i32,
    top: i32,
    plot: (u32, u32),
    x_ticks: Vec<(f64, String)>,
    y_ticks: Vec<(f64, String)>,
    bar_ticks: Vec<(f64, String)>,
    bar_tick_w: i32,
}

const MARGIN: i32 = 16;
const GAP: i32 = 8;
const TITLE_SIZE: f64 = 22.0;
const TICK_SIZE: f64 = 15.0;
const DESC_SIZE: f64 = 18.0;
const TICK_LEN: i32 = 6;
const TICK_GAP: i32 = 4;
const BAR_GAP: i32 = 24;
const BAR_W: i32 = 22;

impl FieldImage<'_> {
    fn layout(&self, m: &Metrics) -> Layout {
        let g = self.grid;
        let (pw, ph) = plot_size(g);
        let n_x = (f64::from(pw) / 110.0).clamp(3.0, 10.0) as usize;
        let n_y = (f64::from(ph) / 80.0).clamp(2.0, 10.0) as usize;
        let n_bar = (f64::from(ph) / 50.0).clamp(2.0, 8.0) as usize;
        let x_ticks = linear_ticks(g.x_min, g.x_max, n_x);
        let y_ticks = linear_ticks(g.y_min, g.y_max, n_y);
        let bar_ticks = linear_ticks(self.scale.lo, self.scale.hi, n_bar);
        let bar_tick_w = ticks_width(m, &bar_ticks, TICK_SIZE);
        let tick_h = TICK_SIZE.ceil() as i32;
        let desc_h = DESC_SIZE.ceil() as i32;
        // Without a title, a gap.
        let top = MARGIN + band(self.title, TITLE_SIZE, 14).max(GAP);
        let left = MARGIN + desc_h + 12 + ticks_width(m, &y_ticks, TICK_SIZE) + TICK_GAP + TICK_LEN;
        let right = BAR_GAP + BAR_W + TICK_LEN + TICK_GAP + bar_tick_w + GAP + desc_h + MARGIN;
        // Under the plot: ticks, tick labels, the x label, and room for the
        // non-finite swatch beside it.
        let bottom = TICK_LEN + TICK_GAP + tick_h + GAP + desc_h + MARGIN;
        // A last x tick label may stick out past the plot's right edge.
        let right = right.max(ticks_width(m, &x_ticks, TICK_SIZE) / 2 + MARGIN);
        Layout {
            width: (left + pw as i32 + right) as u32,
            height: (top + ph as i32 + bottom) as u32,
            left,
            top,
            plot: (pw, ph),
            x_ticks,
            y_ticks,
            bar_ticks,
            bar_tick_w,
        }
    }

    fn render(&self, root: &Area, m: &Metrics, l: &Layout) -> DrawResult {
        root.fill(&WHITE)?;
        let (pw, ph) = (l.plot.0 as i32, l.plot.1 as i32);
        let (x0, y0) = (l.left, l.top);
        let (x1, y1) = (x0 + pw, y0 + ph); // one past the last data pixel

        // The cells.
        let pixels = raster(self.values, self.grid.nx, self.grid.ny, &self.scale, l.plot);
        blit(root, (x0, y0), l.plot, pixels)?;
        if let Some(n) = self.contours {
            let (lo, hi) = (self.scale.lo, self.scale.hi);
            let levels: Vec<f64> = (1..=n)
                .map(|k| lo + (hi - lo) * k as f64 / (n + 1) as f64)
                .collect();
            let cells = (self.grid.nx, self.grid.ny);
            let size = (f64::from(pw), f64::from(ph));
            let line = BLACK.mix(0.6).stroke_width(1);
            for [a, b] in contour_segments(self.values, cells, &levels, size) {
                let to_px = |p: (f64, f64)| (x0 + p.0.round() as i32, y0 + p.1.round() as i32);
                root.draw(&PathElement::new(vec![to_px(a), to_px(b)], line))?;
            }
        }
        let frame = BLACK.stroke_width(1);
        root.draw(&Rectangle::new([(x0 - 1, y0 - 1), (x1, y1)], frame))?;

        // Axes: x ticks below, y ticks to the left, outside the frame.
        let g = self.grid;
        let px_of = |v: f64, lo: f64, hi: f64, n: i32| {
            ((frac(v, lo, hi) * f64::from(n)).round() as i32).clamp(0, n - 1)
        };
        let tick_style = (TICK_LEN, TICK_LEN, TICK_GAP, TICK_SIZE);
        let x_ticks: Vec<_> = (l.x_ticks.iter())
            .map(|(v, s)| (x0 + px_of(*v, g.x_min, g.x_max, pw), Some(s.as_str())))
            .collect();
        draw_ticks(root, m, (true, y1), &x_ticks, tick_style)?;
        let y_ticks: Vec<_> = (l.y_ticks.iter())
            .map(|(v, s)| (y1 - 1 - px_of(*v, g.y_min, g.y_max, ph), Some(s.as_str())))
            .collect();
        draw_ticks(root, m, (false, x0 - 1), &y_ticks, tick_style)?;
        let below = y1 + TICK_LEN + TICK_GAP + TICK_SIZE.ceil() as i32 + GAP;
        let t = Label::new("x", DESC_SIZE, Align::Middle, Align::Start);
        t.draw(root, m, ((x0 + x1) / 2, below))?;
        let t = Label::new("y", DESC_SIZE, Align::Middle, Align::Start);
        t.upward().draw(root, m, (MARGIN, (y0 + y1) / 2))?;

        // Colour bar: lo at the bottom, hi at the top, as tall as the plot.
        let bx = x1 + BAR_GAP;
        let (scale, bar_h) = (&self.scale, ph.max(2));
        let colour = |f| scale.colour(scale.lo + f * (scale.hi - scale.lo));
        let ticks = (&l.bar_ticks[..], |v| scale.frac(v));
        let bar = ((bx, y0), (BAR_W, bar_h), true);
        let [r, g, b] = NON_FINITE;
        let any_non_finite = self.values.iter().any(|v| !v.is_finite());
        let swatch = any_non_finite.then_some(("non-finite", RGBColor(r, g, b), 14));
        let key = (self.colour_label, DESC_SIZE, l.bar_tick_w, GAP, swatch);
        let tick_style = (TICK_LEN, TICK_GAP, TICK_SIZE);
        draw_colour_bar(root, m, bar, colour, ticks, tick_style, key)?;

        // Title, centred on the plot where it fits.
        draw_title(root, m, self.title, TITLE_SIZE, 0.0, (x0 + x1) / 2, MARGIN)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::tests::png_size;
    use crate::two_d::Primitive2d;

    #[test]
    fn colour_scale_endpoints_constant_and_non_finite() {
        let s = ColourScale::new(-1.0, 3.0).unwrap();
        // Viridis ends (plotters' first and last sample).
        assert_eq!(s.colour(-1.0), [68, 1, 84]);
        assert_eq!(s.colour(3.0), [254, 232, 37]);
        assert_eq!(s.colour(-5.0), [68, 1, 84], "clamped below");
        assert_eq!(s.colour(1e300), [254, 232, 37], "clamped above");
        for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert_eq!(s.colour(v), NON_FINITE);
        }
        assert!(!s.table.contains(&NON_FINITE));
        // Monotone lightness proxy: the sum of channels of viridis rises.
        let sum = |c: [u8; 3]| c.iter().map(|&v| u32::from(v)).sum::<u32>();
        assert!(s.table.windows(2).all(|w| sum(w[0]) <= sum(w[1]) + 2));
        assert!(ColourScale::new(1.0, 1.0).is_none());
        assert!(ColourScale::new(0.0, f64::NAN).is_none());

        // Constant field: a range around the value, drawn mid-scale.
        for v in [0.0, 2.5, -4.0, f64::MAX] {
            let s = ColourScale::of_values(&[v, v, f64::NAN]).unwrap();
            assert!(
                s.lo < s.hi && s.lo <= v && v <= s.hi,
                "{v}: {} {}",
                s.lo,
                s.hi
            );
            if v != f64::MAX {
                // Mid-scale up to the round-off of (v - lo) / (hi - lo).
                assert!((s.frac(v) - 0.5).abs() < 1e-15, "{}", s.frac(v));
            }
        }
        // The range is over finite values only.
        let s = ColourScale::of_values(&[f64::NAN, 1.0, f64::INFINITY, 2.0]).unwrap();
        assert_eq!((s.lo, s.hi), (1.0, 2.0));
        assert!(ColourScale::of_values(&[f64::NAN, f64::INFINITY]).is_none());
        assert!(ColourScale::of_values(&[-f64::MAX, f64::MAX]).is_some_and(|s| s.frac(0.0) == 0.5));
    }

    #[test]
    fn plot_sizes_keep_the_aspect_ratio() {
        let g = |nx, ny, x: f64, y: f64| plot_size(&Grid2d::new(nx, ny, [0.0, x], [0.0, y]));
        assert_eq!(g(1000, 1000, 2.0, 2.0), (1000, 1000)); // one pixel per cell
        assert_eq!(g(400, 400, 2.0, 2.0), (800, 800)); // 2 x 2 pixels per cell
        assert_eq!(g(240, 60, 4.0, 1.0), (1200, 300)); // DMR, 5 x 5 per cell
        assert_eq!(g(1920, 480, 4.0, 1.0), (1600, 400)); // DMR, subsampled
        assert_eq!(g(3000, 3000, 1.0, 1.0), (1000, 1000));
        assert_eq!(g(7, 3, 1.0, 1.0), (602, 602)); // w_cells = 7, k = 86
        assert_eq!(g(10, 10, 1000.0, 1.0), (1600, 50)); // distorted, 50 px floor
    }

    #[test]
    fn raster_puts_each_cell_where_it_belongs() {
        // 3 x 2 cells, values = cell number; 6 x 4 pixels: 2 x 2 per cell.
        let values: Vec<f64> = (0..6).map(f64::from).collect();
        let s = ColourScale::new(0.0, 5.0).unwrap();
        let px = raster(&values, 3, 2, &s, (6, 4));
        assert_eq!(px.len(), 6 * 4 * 3);
        let at = |x: usize, y: usize| {
            [
                px[3 * (y * 6 + x)],
                px[3 * (y * 6 + x) + 1],
                px[3 * (y * 6 + x) + 2],
            ]
        };
        for y in 0..4 {
            for x in 0..6 {
                // Top pixel rows show j = 1 (the upper row of cells).
                let (i, j) = (x / 2, 1 - y / 2);
                assert_eq!(at(x, y), s.colour(values[j * 3 + i]), "pixel ({x}, {y})");
            }
        }
        // Subsampled: 4 cells onto 2 pixels; the pixel centres are at cell
        // coordinates 1 and 3, the left faces of cells 1 and 3, which are taken.
        let line = [0.0, 1.0, 2.0, 3.0];
        let s = ColourScale::new(0.0, 3.0).unwrap();
        let px = raster(&line, 4, 1, &s, (2, 1));
        assert_eq!(&px[..3], &s.colour(1.0));
        assert_eq!(&px[3..], &s.colour(3.0));
        // No cells, or too few values: all non-finite, no panic.
        assert_eq!(raster(&[], 0, 3, &s, (2, 2)), NON_FINITE.repeat(4));
        assert_eq!(raster(&line, 3, 2, &s, (1, 1)), NON_FINITE.to_vec());
    }

    fn gas() -> Gas {
        Gas::new(1.4)
    }

    /// rho = 1 + x + 2y on a 2 x 1 domain.
    fn state(grid: &Grid2d) -> State2d {
        State2d::from_fn(gas(), grid, |x, y| {
            Primitive2d::new(1.0 + x + 2.0 * y, 0.5, 0.0, 1.0)
        })
    }

    /// The density image of `values` on `grid`.
    fn rho_image<'a>(grid: &'a Grid2d, values: &'a [f64], title: &'a str) -> FieldImage<'a> {
        FieldImage {
            grid,
            values,
            scale: ColourScale::of_values(values).unwrap(),
            title,
            colour_label: Field::Rho.label(),
            contours: None,
        }
    }

    #[test]
    fn rendered_plot_area_shows_the_cells() {
        // Render into memory and compare the plot area with the raster.
        let grid = Grid2d::new(40, 20, [0.0, 2.0], [0.0, 1.0]);
        let s = state(&grid);
        let values = Field::Rho.values(gas(), &s);
        let image = rho_image(&grid, &values, "test: density rho, t = 0");
        let m = crate::plot::font().unwrap();
        let l = image.layout(m);
        assert_eq!(l.plot, (600, 300)); // 2:1, 15 x 15 pixels per cell
        let mut buf = vec![0u8; 3 * (l.width * l.height) as usize];
        {
            let root =
                BitMapBackend::with_buffer(&mut buf, (l.width, l.height)).into_drawing_area();
            image.render(&root, m, &l).unwrap();
            root.present().unwrap();
        }
        let raster = raster(&values, 40, 20, &image.scale, l.plot);
        let w = l.width as usize;
        let (pw, ph) = (600, 300);
        for py in 0..ph {
            let row = (l.top as usize + py) * w + l.left as usize;
            assert_eq!(
                &buf[3 * row..3 * (row + pw)],
                &raster[3 * pw * py..3 * pw * (py + 1)]
            );
        }
        // Bottom-left cell is the minimum (dark), top-right the maximum.
        let bottom_left = 3 * pw * (ph - 1);
        let (lo, hi) = (
            &raster[bottom_left..bottom_left + 3],
            &raster[3 * pw - 3..3 * pw],
        );
        assert_eq!(lo, image.scale.colour(image.scale.lo));
        assert_eq!(hi, image.scale.colour(image.scale.hi));
        assert_ne!(lo, hi);
    }

    #[test]
    fn writes_the_image_set() {
        let dir = tempfile::tempdir().unwrap();
        let grid = Grid2d::new(30, 15, [0.0, 2.0], [0.0, 1.0]);
        let mut s = state(&grid);
        // A bad cell: drawn magenta, the rest on the finite range.
        let k = s.index(3, 4);
        s.rho[k] = f64::NAN;
        let names = ("snap", "test", 0.25);
        let fields = Field::IMAGE_SET;
        let images = (&fields[..], ImageOptions::default());
        let files = write_field_pngs(dir.path(), names, images, gas(), &grid, &s).unwrap();
        let names: Vec<String> = files
            .iter()
            .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
            .collect();
        assert_eq!(
            names,
            ["snap-rho.png", "snap-p.png", "snap-T.png", "snap-mach.png"]
        );
        // The plot is 600 x 300 (20 x 20 pixels per cell), plus the frame.
        let values = Field::Rho.values(gas(), &s);
        let title = field_title("test", Field::Rho, 0.25);
        let image = rho_image(&grid, &values, &title);
        let l = image.layout(crate::plot::font().unwrap());
        assert_eq!(l.plot, (600, 300));
        assert_eq!(png_size(&files[0]), (l.width, l.height));
        for f in &files {
            assert!(std::fs::metadata(f).unwrap().len() > 1000, "{f:?}");
        }
        assert_eq!(
            field_title("dmr", Field::Temperature, 0.2),
            "dmr: temperature T = p/rho, t = 0.2"
        );
    }

    #[test]
    fn bad_inputs_are_errors() {
        let dir = tempfile::tempdir().unwrap();
        let grid = Grid2d::new(10, 10, [0.0, 1.0], [0.0, 1.0]);
        let s = state(&grid);
        let path = dir.path().join("a.png");
        let other = State2d::zeros(9, 10);
        assert!(matches!(
            draw_field_png(&path, gas(), &grid, &other, Field::Rho, "t"),
            Err(PlotError::Shape { .. })
        ));
        let mut nan = s.clone();
        nan.rho.iter_mut().for_each(|v| *v = f64::NAN);
        assert!(matches!(
            draw_field_png(&path, gas(), &grid, &nan, Field::Rho, "t"),
            Err(PlotError::NoData { .. })
        ));
        assert!(matches!(
            draw_field_png(&dir.path().join("a.jpg"), gas(), &grid, &s, Field::Rho, "t"),
            Err(PlotError::Draw { .. })
        ));
        let missing = dir.path().join("no/such/a.png");
        assert!(matches!(
            draw_field_png(&missing, gas(), &grid, &s, Field::Rho, "t"),
            Err(PlotError::Draw { .. })
        ));
        assert!(!missing.exists() && !path.exists());
        // A constant field draws.
        let flat = State2d::from_fn(gas(), &grid, |_, _| Primitive2d::new(1.0, 0.0, 0.0, 1.0));
        draw_field_png(&path, gas(), &grid, &flat, Field::Mach, "flat").unwrap();
        assert!(png_size(&path).0 > 600);
    }
}
