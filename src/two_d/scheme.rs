//! The unsplit first-order update of the 2D grid:
//!
//! ```text
//! U_ij^{n+1} = U_ij^n - ( dt/dx (F_{i+1/2,j} - F_{i-1/2,j}) + dt/dy (G_{i,j+1/2} - G_{i,j-1/2}) )
//! F_{i+1/2,j} = F+(W_ij) + F-(W_{i+1,j}),   G_{i,j+1/2} = G+(W_ij) + G-(W_{i,j+1})
//! ```
//!
//! with `F±` the split fluxes normal to x (`u` split, `v` carried) and `G±`
//! normal to y (`v` split, `u` carried), both from [`split_flux`] (KINETIC.md).
//! It is the 1D three-point scheme of each direction added in one step
//! (unsplit), valid while no molecule crosses more than one cell in a step in
//! the sense of the time step of [`crate::two_d::solver`].
//!
//! The lane idea of the 1D kernel (`scheme/mod.rs`), along rows: the grid is
//! cut into bands of [`BAND`] rows (the parallel tasks) and each band into
//! tiles of up to [`BLOCK`] columns (a whole row of grids up to that width, so
//! that the state is read and written in long row streams). A tile walks its
//! rows upwards, reading each cell once: its primitive state and `sqrt(T)`,
//! and from them both its x and y split fluxes. The y faces are formed as the
//! rows arrive, `G_{j-1/2} = G+(row j-1) + G-(row j)`, so the update of a row
//! lags one row behind the reading: reading row `j` completes the upper faces
//! of row `j - 1`, which is then updated from its x increments (computed when
//! it was read) and its two y faces. What a tile keeps between rows is one row
//! each of `G+`, of the faces below the row being updated and of its x
//! increments; the x split fluxes are kept for the current row only. The x
//! fluxes of the two cells left and right of a tile are computed once per
//! band, as a short column, so that the row loops have no scalar remainder.
//! The rows below and above the band are read for their `G+` and `G-` only
//! (no x fluxes): two half-rows per band are the price of cutting into bands.
//!
//! Bitwise properties (each tested): every new cell value is the same
//! sequence of operations on the same inputs, whatever the band, tile or thread
//! count, so results do not depend on the number of threads. The two
//! directions' increments are added before they are subtracted from `U`, so
//! for `dx = dy` swapping x and y gives the swapped result bit for bit
//! (addition commutes), and data that vary only in x give the 1D update bit
//! for bit (the y increment is exactly zero, and `a + 0 = a`).

use crate::simd::Variant;

use super::grid::{primitive, BandOut, State2d, GHOSTS};
use crate::equations::FaceFlux;
use crate::flux::{split_flux, SplitConstants, Splitting};

/// Columns per tile, a multiple of every SIMD width used (the row loops of a
/// full tile have no scalar remainder). Tiles as wide as a 1000-cell row read
/// and write the state in long streams that the hardware prefetcher follows
/// (measured: 128-column tiles, whose 1 kB row pieces restart the prefetcher
/// on every row, were about 25% slower on 1000 x 1000); the row buffers of a
/// tile (about 210 kB, on the stack of the band task) stay in L2.
pub const BLOCK: usize = 1024;
/// Rows per parallel task (the last band of a grid may have fewer).
pub const BAND: usize = 32;

/// Cells of a row buffer: a tile and one neighbour each side.
const ROW: usize = BLOCK + 2;

/// Four flux components of `N` cells or faces (structure of arrays, so that
/// the row loops load and store whole vectors), in the frame of one face
/// family.
#[derive(Clone)]
struct Flux4<const N: usize> {
    mass: [f64; N],
    mom_n: [f64; N],
    mom_t: [f64; N],
    energy: [f64; N],
}

impl<const N: usize> Flux4<N> {
    const ZERO: Self = Self {
        mass: [0.0; N],
        mom_n: [0.0; N],
        mom_t: [0.0; N],
        energy: [0.0; N],
    };

    #[inline(always)]
    fn set(&mut self, b: usize, f: FaceFlux<f64>) {
        self.mass[b] = f.mass;
        self.mom_n[b] = f.mom_n;
        self.mom_t[b] = f.mom_t;
        self.energy[b] = f.energy;
    }

    #[inline(always)]
    fn at(&self, b: usize) -> FaceFlux<f64> {
        FaceFlux {
            mass: self.mass[b],
            mom_n: self.mom_n[b],
            mom_t: self.mom_t[b],
            energy: self.energy[b],
        }
    }
}

/// A row of a tile and its two neighbours: index `b` is stored column
/// `col0 + GHOSTS - 1 + b`.
type Row4 = Flux4<ROW>;

/// Constants of the state measurement: `p = (gamma-1)(E - (m_x u + m_y v)/2)`
/// and the rate `(|u| + k sqrt(T))/dx + (|v| + k sqrt(T))/dy`.
#[derive(Debug, Clone, Copy)]
pub struct Measure2d {
    pub gamma_minus_1: f64,
    pub speed_coefficient: f64,
    pub inv_dx: f64,
    pub inv_dy: f64,
}

impl Measure2d {
    /// The rate of one state, whose inverse times CFL is the time step, or
    /// `+inf` if the state is not admissible (not finite, `rho <= 0`, `p <= 0`).
    #[inline(always)]
    pub fn rate(&self, rho: f64, mom_x: f64, mom_y: f64, e_total: f64) -> f64 {
        let [_, u, v, p, t] = primitive(self.gamma_minus_1, rho, mom_x, mom_y, e_total);
        let ka = self.speed_coefficient * t.sqrt();
        let rate = (u.abs() + ka) * self.inv_dx + (v.abs() + ka) * self.inv_dy;
        let ok = (rho > 0.0) & (p > 0.0) & (rate < f64::INFINITY);
        if ok {
            rate
        } else {
            f64::INFINITY
        }
    }

    /// Largest rate over the interior of `s` (`+inf` if any cell is bad).
    pub fn state(&self, s: &State2d) -> f64 {
        let mut max = 0.0f64;
        for j in 0..s.ny {
            for i in 0..s.nx {
                let k = s.index(i, j);
                max = max.max(self.rate(s.rho[k], s.mom_x[k], s.mom_y[k], s.e_total[k]));
            }
        }
        max
    }

    /// The first interior cell `(i, j)` (row by row) that is not admissible.
    pub fn first_bad(&self, s: &State2d) -> Option<(usize, usize)> {
        (0..s.ny)
            .flat_map(|j| (0..s.nx).map(move |i| (i, j)))
            .find(|&(i, j)| {
                let k = s.index(i, j);
                self.rate(s.rho[k], s.mom_x[k], s.mom_y[k], s.e_total[k]) == f64::INFINITY
            })
    }
}

/// The x split fluxes of the two neighbour columns of a tile, for every row
/// of the band: `F+` of the column left of the tile at `q = r` and `F-` of
/// the column right of it at `q = rows + r`, both at output row `r`.
///
/// These `2 rows` cells are read once per tile as a short column (a gather)
/// and their fluxes computed in one vector loop, instead of two scalar cells
/// at the end of every row loop.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn neighbour_columns<S: Splitting>(
    c: &SplitConstants,
    gamma_minus_1: f64,
    old: &State2d,
    js0: usize,
    rows: usize,
    left: usize,
    right: usize,
    gathered: &mut [[f64; 2 * BAND]; 4],
    plus: &mut Flux4<{ 2 * BAND }>,
    minus: &mut Flux4<{ 2 * BAND }>,
) {
    let stride = old.stride();
    for r in 0..rows {
        let k = (js0 + r) * stride;
        for (q, column) in [(r, left), (rows + r, right)] {
            gathered[0][q] = old.rho[k + column];
            gathered[1][q] = old.mom_x[k + column];
            gathered[2][q] = old.mom_y[k + column];
            gathered[3][q] = old.e_total[k + column];
        }
    }
    let n = 2 * rows;
    let [rho, mom_x, mom_y, e_total] = gathered;
    let (rho, mom_x, mom_y, e_total) = (&rho[..n], &mom_x[..n], &mom_y[..n], &e_total[..n]);
    for q in 0..n {
        let [rho, u, v, _, t] = primitive(gamma_minus_1, rho[q], mom_x[q], mom_y[q], e_total[q]);
        let x = split_flux::<S, f64>(c, rho, u, v, t);
        plus.set(q, x.plus);
        minus.set(q, x.minus);
    }
}

/// Read the `m` cells of a tile row (`cells`, buffer index `b = i + 1`):
/// each cell's primitive state and `sqrt(T)` once, and from them (with `X`)
/// its x split fluxes into `x_plus`, `x_minus`, and its y split fluxes: the
/// face below, `y_face_hi = G+(row below) + G-(this cell)` with `G+` of the
/// row below taken from `y_plus`, which then receives this row's `G+`.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn read_row<S: Splitting, const X: bool>(
    c: &SplitConstants,
    gamma_minus_1: f64,
    cells: [&[f64]; 4],
    m: usize,
    x_plus: &mut Row4,
    x_minus: &mut Row4,
    y_plus: &mut Row4,
    y_face_hi: &mut Row4,
) {
    let [rho, mom_x, mom_y, e_total] = cells.map(|c| &c[..m]);
    for i in 0..m {
        let b = i + 1;
        let [rho, u, v, _, t] = primitive(gamma_minus_1, rho[i], mom_x[i], mom_y[i], e_total[i]);
        // One sqrt(T) for both: the same expression, so the compiler shares it.
        if X {
            let x = split_flux::<S, f64>(c, rho, u, v, t);
            x_plus.set(b, x.plus);
            x_minus.set(b, x.minus);
        }
        let y = split_flux::<S, f64>(c, rho, v, u, t);
        y_face_hi.set(b, y_plus.at(b) + y.minus);
        y_plus.set(b, y.plus);
    }
}

/// The new states of a tile row: `U - (x_increment + dt/dy (G_hi - G_lo))`
/// (`x_increment` in the x frame, `G` in the y frame), and their rates.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn update_row(
    measure: &Measure2d,
    cells: [&[f64]; 4],
    m: usize,
    dt_dy: f64,
    x_increment: &Row4,
    y_face_lo: &Row4,
    y_face_hi: &Row4,
    rho_out: &mut [f64],
    mom_x_out: &mut [f64],
    mom_y_out: &mut [f64],
    e_out: &mut [f64],
    rates: &mut [f64; BLOCK],
) -> f64 {
    let [rho_old, mom_x_old, mom_y_old, e_old] = cells.map(|c| &c[..m]);
    let (rho_out, mom_x_out, mom_y_out, e_out) = (
        &mut rho_out[..m],
        &mut mom_x_out[..m],
        &mut mom_y_out[..m],
        &mut e_out[..m],
    );
    for i in 0..m {
        let b = i + 1;
        let fx = x_increment.at(b);
        let (g_lo, g_hi) = (y_face_lo.at(b), y_face_hi.at(b));
        let rho = rho_old[i] - (fx.mass + dt_dy * (g_hi.mass - g_lo.mass));
        let mom_x = mom_x_old[i] - (fx.mom_n + dt_dy * (g_hi.mom_t - g_lo.mom_t));
        let mom_y = mom_y_old[i] - (fx.mom_t + dt_dy * (g_hi.mom_n - g_lo.mom_n));
        let e_total = e_old[i] - (fx.energy + dt_dy * (g_hi.energy - g_lo.energy));
        rho_out[i] = rho;
        mom_x_out[i] = mom_x;
        mom_y_out[i] = mom_y;
        e_out[i] = e_total;
        rates[i] = measure.rate(rho, mom_x, mom_y, e_total);
    }
    max_of(&rates[..m])
}

/// The x increments of a tile row, `dt/dx (F_{i+1/2} - F_{i-1/2})` with
/// `F_{i+1/2} = F+_i + F-_{i+1}` (buffer index `b = i + 1`).
#[inline(always)]
fn x_increments(m: usize, dt_dx: f64, x_plus: &Row4, x_minus: &Row4, x_increment: &mut Row4) {
    for i in 0..m {
        let b = i + 1;
        let f_lo = x_plus.at(b - 1) + x_minus.at(b);
        let f_hi = x_plus.at(b) + x_minus.at(b + 1);
        x_increment.set(
            b,
            FaceFlux {
                mass: dt_dx * (f_hi.mass - f_lo.mass),
                mom_n: dt_dx * (f_hi.mom_n - f_lo.mom_n),
                mom_t: dt_dx * (f_hi.mom_t - f_lo.mom_t),
                energy: dt_dx * (f_hi.energy - f_lo.energy),
            },
        );
    }
}

/// Lanes of the rate reduction (a multiple of every SIMD width used).
const LANES: usize = 8;

/// Largest of `values`, reduced in `LANES` independent lanes so that it
/// vectorizes (never NaN: [`Measure2d::rate`] maps bad states to `+inf`; max
/// is exact, so any order gives the same bits).
#[inline(always)]
pub(crate) fn max_of(values: &[f64]) -> f64 {
    let mut acc = [0.0f64; LANES];
    let chunks = values.chunks_exact(LANES);
    let rest = chunks.remainder();
    for c in chunks {
        for l in 0..LANES {
            acc[l] = if c[l] > acc[l] { c[l] } else { acc[l] };
        }
    }
    let mut m = rest.iter().fold(0.0f64, |m, &v| if v > m { v } else { m });
    for a in acc {
        m = if a > m { a } else { m };
    }
    m
}

/// The row buffers of a band task (see [`advance_band_body`] for what each
/// holds). Every value the kernel reads from them was written earlier in the
/// same band, so stale contents from an earlier band never reach a result.
struct Scratch {
    x_plus: Row4,
    x_minus: Row4,
    y_plus: Row4,
    x_increment: Row4,
    faces: [Row4; 2],
    rates: [f64; BLOCK],
    gathered: [[f64; 2 * BAND]; 4],
    halo_plus: Flux4<{ 2 * BAND }>,
    halo_minus: Flux4<{ 2 * BAND }>,
}

impl Scratch {
    fn boxed() -> Box<Self> {
        Box::new(Self {
            x_plus: Row4::ZERO,
            x_minus: Row4::ZERO,
            y_plus: Row4::ZERO,
            x_increment: Row4::ZERO,
            faces: [Row4::ZERO, Row4::ZERO],
            rates: [0.0; BLOCK],
            gathered: [[0.0; 2 * BAND]; 4],
            halo_plus: Flux4::ZERO,
            halo_minus: Flux4::ZERO,
        })
    }
}

thread_local! {
    /// The scratch rows of the band tasks run on this thread (about 210 kB),
    /// allocated on the first band and reused, so that a band task neither
    /// allocates nor clears its buffers.
    static SCRATCH: std::cell::RefCell<Option<Box<Scratch>>> = const { std::cell::RefCell::new(None) };
}

crate::simd::variants! {
    /// The band kernel compiled for the vector units of `variant`, chosen at
    /// run time as in the 1D kernel. No `mul_add` is used, so every variant
    /// gives bitwise the results of the portable one (tested).
    fn advance_band[S: Splitting][S](
        c: &SplitConstants,
        measure: &Measure2d,
        old: &State2d,
        j0: usize,
        dt_dx: f64,
        dt_dy: f64,
        out: BandOut<'_>,
        scratch: &mut Scratch,
    ) -> f64 = advance_band_body
}

/// Advance the rows of the band starting at interior row `j0` (as many as
/// `out` holds, at most [`BAND`]), tile by tile.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn advance_band_body<S: Splitting>(
    c: &SplitConstants,
    measure: &Measure2d,
    old: &State2d,
    j0: usize,
    dt_dx: f64,
    dt_dy: f64,
    out: BandOut<'_>,
    scratch: &mut Scratch,
) -> f64 {
    let (nx, stride) = (old.nx, old.stride());
    let rows = out.rho.len() / stride;
    debug_assert!((1..=BAND).contains(&rows));
    let gamma_minus_1 = measure.gamma_minus_1;
    // Stored row of the band's output row r.
    let js0 = j0 + GHOSTS;
    let Scratch {
        x_plus,
        x_minus,
        y_plus,
        x_increment,
        faces: [face_a, face_b],
        rates,
        gathered,
        halo_plus,
        halo_minus,
    } = scratch;
    let mut max_rate = 0.0f64;
    let mut col0 = 0;
    while col0 < nx {
        let m = BLOCK.min(nx - col0);
        // Stored column of buffer index 1 (the tile's first cell).
        let first = col0 + GHOSTS;
        let row_cells = |r: usize| old.cells(r * stride + first, m);
        // The faces below the previous row and below the current one.
        let (mut prev, mut cur) = (&mut *face_a, &mut *face_b);
        neighbour_columns::<S>(
            c,
            gamma_minus_1,
            old,
            js0,
            rows,
            first - 1,
            first + m,
            &mut *gathered,
            &mut *halo_plus,
            &mut *halo_minus,
        );
        // The row below the band: its G+ only (its "faces" in `cur` are not used).
        read_row::<S, false>(
            c,
            gamma_minus_1,
            row_cells(js0 - 1),
            m,
            &mut *x_plus,
            &mut *x_minus,
            &mut *y_plus,
            cur,
        );
        // Row r = rows is the row above the band: only the faces below it.
        for r in 0..=rows {
            let js = js0 + r;
            let inside = r < rows;
            if inside {
                read_row::<S, true>(
                    c,
                    gamma_minus_1,
                    row_cells(js),
                    m,
                    &mut *x_plus,
                    &mut *x_minus,
                    &mut *y_plus,
                    cur,
                );
                x_plus.set(0, halo_plus.at(r));
                x_minus.set(m + 1, halo_minus.at(rows + r));
            } else {
                read_row::<S, false>(
                    c,
                    gamma_minus_1,
                    row_cells(js),
                    m,
                    &mut *x_plus,
                    &mut *x_minus,
                    &mut *y_plus,
                    cur,
                );
            }
            if r > 0 {
                let o0 = (r - 1) * stride + first;
                let rate = update_row(
                    measure,
                    row_cells(js - 1),
                    m,
                    dt_dy,
                    &*x_increment,
                    prev,
                    cur,
                    &mut out.rho[o0..o0 + m],
                    &mut out.mom_x[o0..o0 + m],
                    &mut out.mom_y[o0..o0 + m],
                    &mut out.e_total[o0..o0 + m],
                    &mut *rates,
                );
                max_rate = max_rate.max(rate);
            }
            if inside {
                x_increments(m, dt_dx, &*x_plus, &*x_minus, &mut *x_increment);
            }
            std::mem::swap(&mut prev, &mut cur);
        }
        col0 += m;
    }
    max_rate
}

/// One forward-Euler step `new = E(old)` (ghosts of `old` filled; those of
/// `new` are left alone). Returns the largest rate of the new state (see
/// [`Measure2d::rate`]), `+inf` if a cell is not admissible. With `parallel`,
/// the bands run as rayon tasks in the current pool: bitwise the same result.
#[allow(clippy::too_many_arguments)]
pub fn advance<S: Splitting>(
    c: &SplitConstants,
    measure: &Measure2d,
    old: &State2d,
    new: &mut State2d,
    dt_dx: f64,
    dt_dy: f64,
    parallel: bool,
) -> f64 {
    advance_with::<S>(
        Variant::detect(),
        c,
        measure,
        old,
        new,
        dt_dx,
        dt_dy,
        parallel,
    )
}

#[allow(clippy::too_many_arguments)]
fn advance_with<S: Splitting>(
    variant: Variant,
    c: &SplitConstants,
    measure: &Measure2d,
    old: &State2d,
    new: &mut State2d,
    dt_dx: f64,
    dt_dy: f64,
    parallel: bool,
) -> f64 {
    // No scratch per band (the band tasks keep theirs per thread).
    let mut none = vec![(); old.ny.div_ceil(BAND)];
    new.map_bands(BAND, &mut none, parallel, (0.0, f64::max), |b, _, out| {
        SCRATCH.with(|cell| {
            // A band task makes no rayon calls, so nothing else on this
            // thread can hold the borrow.
            let mut guard = cell.borrow_mut();
            let scratch: &mut Scratch = guard.get_or_insert_with(Scratch::boxed);
            let j0 = b * BAND;
            advance_band::<S>(variant, c, measure, old, j0, dt_dx, dt_dy, out, scratch)
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::boundary::Side;
    use crate::flux::{Kaniel, Maxwell, SandersPrendergast};
    use crate::gas::Gas;
    use crate::two_d::{Boundaries2d, Grid2d, Primitive2d};

    /// Every compiled variant gives the same bits on a lopsided 2D state
    /// whose sizes cross the tile and band edges.
    fn same_bits<S: Splitting>() {
        let gas = Gas::new(1.4);
        let grid = Grid2d::new(BLOCK + 37, BAND + 5, [0.0, 1.0], [0.0, 0.3]);
        let mut old = State2d::from_fn(gas, &grid, |x, y| {
            if x < 0.4 + 0.2 * y {
                Primitive2d::new(2.0 + x, 0.3, -0.2 * y, 4.0)
            } else {
                Primitive2d::new(1.0, -0.7 * x, 0.5 * x, 0.5 + y)
            }
        });
        Boundaries2d::all(Side::Transmissive).fill(gas, &grid, 0.0, &mut old);
        let c = SplitConstants::new(gas);
        let measure = Measure2d {
            gamma_minus_1: 0.4,
            speed_coefficient: S::XI_MAX,
            inv_dx: 1.0 / grid.dx,
            inv_dy: 1.0 / grid.dy,
        };
        let run = |v: Variant| {
            let mut new = old.clone();
            let rate = advance_with::<S>(v, &c, &measure, &old, &mut new, 0.1, 0.2, false);
            (new, rate)
        };
        let portable = run(Variant::Portable);
        for v in Variant::available() {
            assert_eq!(run(v), portable, "{} {v:?}", S::NAME);
        }
    }

    #[test]
    fn every_simd_variant_gives_the_same_bits() {
        same_bits::<Kaniel>();
        same_bits::<Maxwell>();
        same_bits::<SandersPrendergast>();
    }
}
