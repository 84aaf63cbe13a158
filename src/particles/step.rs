//! One particle (or hybrid) step, for a line and a plane, and the
//! [`Stepper`] that runs it on the one time loop ([`crate::time_loop`]).
//!
//! The domain is seen as `rows x cols` cells, row by row: a plane is `ny` rows
//! of `nx` columns; a line is `n` rows of one column (so a line's cells are
//! the rows, and nothing moves across). [`Space`] is the small part that
//! differs ([`super::line`], [`super::plane`]): what a cell holds, what a
//! source cell emits, how a state is measured.
//!
//! 1. Sources: the interior cells, plus `R` layers of ghost source cells beyond
//!    every transmissive or inflow side (transmissive: the nearest interior
//!    cell; inflow: the inflow state; a corner takes the row side's rule
//!    applied to the column side's ghost, as the finite-volume ghost fill
//!    does). A ghost source has the kind (particle or finite-volume) of the
//!    nearest interior cell. Source rows are cut into bands of
//!    [`Space::BAND_ROWS`]; each band deposits into its own buffer, which
//!    spans the band's rows plus `R` each side and the whole unfolded width.
//!    Bands run in parallel, in groups, one scratch per group.
//! 2. Gather: every cell of the unfolded frame (`2R` beyond each side, across
//!    only in a plane) sums the band buffers that cover it, in a fixed band
//!    order; then the boundaries fold the frame onto the domain, axis by axis:
//!    transmissive and inflow drop what lands outside (it left), periodic
//!    wraps, reflective mirrors `t -> -1 - t` (or `2n - 1 - t`) with the
//!    normal momentum reversed. That is the specular reflection of every
//!    particle (point or cell-sized), and for a finite-volume cell at a wall
//!    exactly the mirrored ghost of the three-point scheme, by the mirror
//!    identity `F+(RU) = -R F-(U)` (KINETIC.md).
//! 3. The new state is what each cell received over its volume; it is
//!    measured (admissibility, time-step rate) in the same pass.
//!
//! Every band's buffer is the same sequence of operations whatever the thread
//! count, and the gather sums them in band order, so results are bitwise
//! independent of the thread count (tested). A step in which a particle flew
//! farther than the bins reach is redone with a larger reach (the same streams
//! give the same particles).

use std::marker::PhantomData;

use rayon::prelude::*;

use crate::boundary::Side;
use crate::error::{KfvsError, Result};
use crate::flux::Splitting;
use crate::gas::Gas;
use crate::particles::emit::EmitInfo;
use crate::particles::{CellKinds, ParticleStats};
use crate::scheme::Order;
use crate::simd::Variant;
use crate::time_loop::{self, Hooks, Mesh, NonPhysical, RunParams, RunResult, Stage, Stepper};

/// One side of an axis as the particles see it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Edge<C> {
    /// Wraps to the opposite side; no ghost sources.
    Periodic,
    /// Mirrors with the normal momentum reversed; no ghost sources.
    Reflective,
    /// Transmissive: what lands beyond leaves; ghost sources hold the nearest
    /// interior cell.
    Open,
    /// What lands beyond leaves; ghost sources hold this state.
    Inflow(C),
}

impl<C> Edge<C> {
    /// Side `name` as the particles see it; `conserved` turns an inflow state
    /// into the conserved state of its ghost sources. A split side (a moving
    /// switch point, for the double Mach reflection) is refused with the reason
    /// (only a plane gets here with one: a line's are refused before, by
    /// [`crate::boundary::Boundaries::validate`]).
    pub fn of<W>(name: &str, side: Side<W>, conserved: impl Fn(&W) -> C) -> Result<Self> {
        match side {
            Side::Transmissive => Ok(Edge::Open),
            Side::Reflective => Ok(Edge::Reflective),
            Side::Periodic => Ok(Edge::Periodic),
            Side::Inflow(w) => Ok(Edge::Inflow(conserved(&w))),
            Side::Split(_) => Err(KfvsError::invalid(
                format!("{name} boundary (2D particle mode)"),
                "split",
                "transmissive, reflective, periodic or inflow: split sides (a moving switch \
                 point, for the double Mach reflection) are finite-volume only",
            )),
        }
    }

    /// Whether the side has ghost source cells (it lets gas in).
    fn emits(&self) -> bool {
        matches!(self, Edge::Open | Edge::Inflow(_))
    }
}

/// Map an unfolded index onto `0..n` along one axis: `(index, momentum
/// sign)`, or `None` beyond a transmissive or inflow side.
pub fn fold<C>(mut t: i64, n: i64, low: &Edge<C>, high: &Edge<C>) -> Option<(usize, f64)> {
    let mut sign = 1.0;
    loop {
        let side = if t < 0 {
            low
        } else if t >= n {
            high
        } else {
            return Some((t as usize, sign));
        };
        match side {
            Edge::Periodic if t < 0 => t += n,
            Edge::Periodic => t -= n,
            Edge::Reflective => {
                t = if t < 0 { -1 - t } else { 2 * n - 1 - t };
                sign = -sign;
            }
            _ => return None,
        }
    }
}

/// The reach of the bins to start with: how far the fastest sampled molecule
/// flies at this CFL (`XI_SAMPLE_MAX` against the time step's `XI_MAX`; in a
/// plane one direction's share of the rate is at most all of it), with 5% for
/// moment matching; a step that goes farther grows it.
pub fn initial_reach<S: Splitting>(cfl: f64) -> usize {
    ((cfl * S::XI_SAMPLE_MAX / S::XI_MAX * 1.05).ceil() as usize).max(1)
}

/// Where a source cell's deposits go: its band's buffer (`N` values per
/// frame cell, rows of `row_stride` values) and the index of the source cell
/// itself in it. Offset `(o_col, o_row)` is at `source + o_row row_stride +
/// N o_col`.
pub struct Target<'a> {
    pub buffer: &'a mut [f64],
    pub row_stride: usize,
    pub source: usize,
}

/// Largest time-step rate and admissibility of a state; counts empty cells.
pub struct Measured {
    /// What the time step divides the CFL number by ([`Space::dt`]).
    pub rate: f64,
    /// First bad cell, row by row.
    pub bad_cell: Option<usize>,
    pub empty: usize,
}

impl Measured {
    /// The speed measure of the time loop ([`Stepper::measure`]): the rate,
    /// `+inf` with a bad cell.
    fn speed(&self) -> f64 {
        match self.bad_cell {
            Some(_) => f64::INFINITY,
            None => self.rate,
        }
    }
}

/// The domain as the step sees it.
pub struct Frame<'a, C> {
    pub cols: usize,
    pub rows: usize,
    /// `[low, high]` sides of the columns (unused on a line) and of the rows.
    pub col_edges: [Edge<C>; 2],
    pub row_edges: [Edge<C>; 2],
    pub kinds: &'a CellKinds,
    /// Volume of a cell: what the moments received are divided by.
    pub volume: f64,
}

/// What differs between a line and a plane. Implementations are zero-cost:
/// everything is monomorphized, nothing is dispatched dynamically.
pub trait Space: Sync {
    /// Moments of a cell, `[mass, momentum components..., energy]`.
    type Moments: Copy + Default + Send + Sync + AsRef<[f64]> + AsMut<[f64]>;
    /// Conservative state of one cell (per unit volume).
    type Cell: Copy + Send + Sync;
    type State: Clone + Send + Sync;
    /// The grid the cells are on, for the time loop.
    type Mesh: Mesh<State = Self::State>;
    type Scratch: Send + Sync;
    /// Per-step constants handed to [`Space::emit`].
    type Context<'a>: Sync
    where
        Self: 'a;
    /// Values per cell, `D + 2`.
    const N: usize;
    /// Source rows per band: the parallel task, and the unit of the fixed
    /// summation order.
    const BAND_ROWS: usize;
    /// Gather bands from the last to the first (the line's order, kept so
    /// that its results are the bits they were).
    const DESCENDING: bool;
    /// Whether particles move across the columns (a plane) or not (a line).
    const ACROSS: bool;

    fn frame(&self) -> &Frame<'_, Self::Cell>;
    fn mesh(&self) -> Self::Mesh;
    fn gas(&self) -> Gas;
    fn scratch(&self) -> Self::Scratch;
    fn cell(state: &Self::State, i: usize, j: usize) -> Self::Cell;
    fn store(state: &mut Self::State, i: usize, j: usize, m: &Self::Moments, volume: f64);
    fn measure(&self, state: &Self::State) -> Measured;
    /// The time step `cfl` allows for the largest rate of a state.
    fn dt(&self, cfl: f64, rate: f64) -> f64;
    fn context(&self, reach: usize, dt: f64, step: u64) -> Self::Context<'_>;
    /// What source cell `(i, j)` with state `cell` emits (as particles or as
    /// a finite-volume cell) into `target`.
    fn emit<S: Splitting>(
        ctx: &Self::Context<'_>,
        scratch: &mut Self::Scratch,
        i: i64,
        j: i64,
        cell: Self::Cell,
        particle: bool,
        target: &mut Target<'_>,
    ) -> EmitInfo;
    /// The run's failure record for bad cell `cell` of `state`.
    fn failure(
        &self,
        state: &Self::State,
        cell: usize,
        step: usize,
        t: f64,
    ) -> NonPhysical<Self::Mesh>;
}

/// The deposit buffers of one reach: bands back to back, `band_len` values
/// each.
struct Buffers<Sp: Space> {
    reach: usize,
    data: Vec<f64>,
    band_len: usize,
    bands: usize,
    /// Source rows `first_row..end_row` (ghost rows beyond emitting sides).
    first_row: i64,
    end_row: i64,
    /// Source columns `first_col..end_col`.
    first_col: i64,
    end_col: i64,
    /// Unfolded frame width: `cols + 4R` across, `cols` otherwise.
    frame_width: usize,
    /// Reach across the columns: `R` in a plane, 0 on a line.
    col_reach: usize,
    scratch: Vec<Sp::Scratch>,
    /// What each interior cell receives (reused every step).
    totals: Vec<Sp::Moments>,
}

impl<Sp: Space> Buffers<Sp> {
    fn new(sp: &Sp, reach: usize, workers: usize) -> Self {
        let r = reach as i64;
        let col_reach = if Sp::ACROSS { reach } else { 0 };
        let [bottom, top] = &sp.frame().row_edges;
        let [left, right] = &sp.frame().col_edges;
        let first_row = if bottom.emits() { -r } else { 0 };
        let end_row = sp.frame().rows as i64 + if top.emits() { r } else { 0 };
        let across = col_reach as i64;
        let first_col = if Sp::ACROSS && left.emits() {
            -across
        } else {
            0
        };
        let end_col = sp.frame().cols as i64
            + if Sp::ACROSS && right.emits() {
                across
            } else {
                0
            };
        let frame_width = sp.frame().cols + 4 * col_reach;
        let band_len = Sp::N * (Sp::BAND_ROWS + 2 * reach) * frame_width;
        let bands = ((end_row - first_row) as usize).div_ceil(Sp::BAND_ROWS);
        Self {
            reach,
            data: vec![0.0; bands * band_len],
            band_len,
            bands,
            first_row,
            end_row,
            first_col,
            end_col,
            frame_width,
            col_reach,
            scratch: (0..workers).map(|_| sp.scratch()).collect(),
            totals: vec![Sp::Moments::default(); sp.frame().rows * sp.frame().cols],
        }
    }
}

/// Source rows of band `b` of the source rows `first..end`.
#[inline]
fn band_rows<Sp: Space>((first, end): (i64, i64), b: usize) -> (i64, i64) {
    let j0 = first + (b * Sp::BAND_ROWS) as i64;
    (j0, (j0 + Sp::BAND_ROWS as i64).min(end))
}

/// Geometry of the frame, copied out of the buffers for the band tasks.
#[derive(Clone, Copy)]
struct Layout {
    /// Cells of both kinds (else every cell is a particle cell, and the band
    /// loop is compiled without the finite-volume branch).
    mixed: bool,
    reach: usize,
    col_reach: usize,
    frame_width: usize,
    first_col: i64,
    end_col: i64,
}

/// The state source cell `(i, j)` emits and the index of the interior cell
/// whose kind it has: the row side's rule first, then the column side's on
/// what it gives (so corners are as in the ghost fill).
#[inline]
fn source<Sp: Space>(sp: &Sp, old: &Sp::State, i: i64, j: i64) -> Option<(Sp::Cell, usize)> {
    let (nx, ny) = (sp.frame().cols as i64, sp.frame().rows as i64);
    let (ii, jj) = (i.clamp(0, nx - 1), j.clamp(0, ny - 1));
    let kind = (jj * nx + ii) as usize;
    if j < 0 || j >= ny {
        match sp.frame().row_edges[usize::from(j >= 0)] {
            Edge::Inflow(c) => return Some((c, kind)),
            Edge::Open => {}
            _ => return None,
        }
    }
    if i < 0 || i >= nx {
        match sp.frame().col_edges[usize::from(i >= 0)] {
            Edge::Inflow(c) => return Some((c, kind)),
            Edge::Open => {}
            _ => return None,
        }
    }
    Some((Sp::cell(old, ii as usize, jj as usize), kind))
}

crate::simd::variants! {
    /// Every source cell of one band deposits into the band's buffer, with
    /// the band loop compiled for the vector units of `variant` (so that
    /// `floor` is one instruction rather than a call), chosen at run time as
    /// in the finite-volume kernels. No `mul_add` is used, so every variant
    /// gives bitwise the results of the portable one (tested).
    fn emit_band[S: Splitting, Sp: Space][S, Sp](
        sp: &Sp,
        ctx: &Sp::Context<'_>,
        old: &Sp::State,
        rows: (i64, i64),
        layout: Layout,
        data: &mut [f64],
        scratch: &mut Sp::Scratch,
    ) -> EmitInfo = emit_band_body
}

#[inline(always)]
fn emit_band_body<S: Splitting, Sp: Space>(
    sp: &Sp,
    ctx: &Sp::Context<'_>,
    old: &Sp::State,
    rows: (i64, i64),
    layout: Layout,
    data: &mut [f64],
    scratch: &mut Sp::Scratch,
) -> EmitInfo {
    let used = Sp::N * ((rows.1 - rows.0) as usize + 2 * layout.reach) * layout.frame_width;
    let data = &mut data[..used];
    data.fill(0.0);
    if layout.mixed {
        emit_sources::<S, Sp, true>(sp, ctx, old, rows, layout, data, scratch)
    } else {
        emit_sources::<S, Sp, false>(sp, ctx, old, rows, layout, data, scratch)
    }
}

/// The sources of rows `j0..j1`, in order; with `MIXED` false every source is
/// a particle cell.
#[inline(always)]
fn emit_sources<S: Splitting, Sp: Space, const MIXED: bool>(
    sp: &Sp,
    ctx: &Sp::Context<'_>,
    old: &Sp::State,
    (j0, j1): (i64, i64),
    layout: Layout,
    data: &mut [f64],
    scratch: &mut Sp::Scratch,
) -> EmitInfo {
    let r = layout.reach as i64;
    let fw = layout.frame_width;
    let kinds = &sp.frame().kinds.particle;
    let mut info = EmitInfo::default();
    for j in j0..j1 {
        let row = (j - j0 + r) as usize * fw;
        for i in layout.first_col..layout.end_col {
            let Some((c, kind)) = source(sp, old, i, j) else {
                continue;
            };
            let mut target = Target {
                buffer: data,
                row_stride: Sp::N * fw,
                source: Sp::N * (row + (i + 2 * layout.col_reach as i64) as usize),
            };
            info = info.merge(Sp::emit::<S>(
                ctx,
                scratch,
                i,
                j,
                c,
                !MIXED || kinds[kind],
                &mut target,
            ));
        }
    }
    info
}

/// What unfolded frame cell `(ti, tj)` received, summed over the bands in
/// order.
#[inline]
fn received<Sp: Space>(buffers: &Buffers<Sp>, ti: i64, tj: i64) -> Sp::Moments {
    let r = buffers.reach as i64;
    let mut acc = Sp::Moments::default();
    let column = Sp::N * (ti + 2 * buffers.col_reach as i64) as usize;
    // Bands start every BAND_ROWS source rows from `first_row`: those whose
    // rows (plus R each side) can hold `tj`, checked again below.
    let rows = Sp::BAND_ROWS as i64;
    let first = (tj - r - buffers.first_row).div_euclid(rows).max(0) as usize;
    let last = (tj + r - buffers.first_row).div_euclid(rows) + 1;
    let last = (last.max(0) as usize).min(buffers.bands);
    let mut add = |b: usize| {
        let (j0, j1) = band_rows::<Sp>((buffers.first_row, buffers.end_row), b);
        if tj < j0 - r || tj >= j1 + r {
            return;
        }
        let k =
            b * buffers.band_len + Sp::N * (tj - j0 + r) as usize * buffers.frame_width + column;
        for (a, &d) in acc.as_mut().iter_mut().zip(&buffers.data[k..k + Sp::N]) {
            *a += d;
        }
    };
    if first < last {
        if Sp::DESCENDING {
            (first..last).rev().for_each(&mut add);
        } else {
            (first..last).for_each(&mut add);
        }
    }
    acc
}

/// One step from `old` into `new`; returns what the sources reported.
fn step<S: Splitting, Sp: Space>(
    sp: &Sp,
    ctx: &Sp::Context<'_>,
    old: &Sp::State,
    new: &mut Sp::State,
    buffers: &mut Buffers<Sp>,
    threads: usize,
    variant: Variant,
) -> EmitInfo {
    let (nx, ny) = (sp.frame().cols, sp.frame().rows);
    let kinds = &sp.frame().kinds;
    let layout = Layout {
        mixed: kinds.count() < kinds.particle.len(),
        reach: buffers.reach,
        col_reach: buffers.col_reach,
        frame_width: buffers.frame_width,
        first_col: buffers.first_col,
        end_col: buffers.end_col,
    };
    let (band_len, bands) = (buffers.band_len, buffers.bands);
    let rows = (buffers.first_row, buffers.end_row);
    let band_rows = |b: usize| band_rows::<Sp>(rows, b);
    let data = &mut buffers.data[..bands * band_len];
    let info = if threads <= 1 {
        let scratch = &mut buffers.scratch[0];
        data.chunks_mut(band_len)
            .enumerate()
            .fold(EmitInfo::default(), |acc, (b, d)| {
                acc.merge(emit_band::<S, Sp>(
                    variant,
                    sp,
                    ctx,
                    old,
                    band_rows(b),
                    layout,
                    d,
                    scratch,
                ))
            })
    } else {
        let chunk = bands.div_ceil(buffers.scratch.len()).max(1);
        data.par_chunks_mut(chunk * band_len)
            .zip(buffers.scratch.par_iter_mut())
            .enumerate()
            .map(|(c, (group, scratch))| {
                group
                    .chunks_mut(band_len)
                    .enumerate()
                    .fold(EmitInfo::default(), |acc, (k, d)| {
                        acc.merge(emit_band::<S, Sp>(
                            variant,
                            sp,
                            ctx,
                            old,
                            band_rows(c * chunk + k),
                            layout,
                            d,
                            scratch,
                        ))
                    })
            })
            .reduce(EmitInfo::default, EmitInfo::merge)
    };
    // Gather the interior, row by row (rows are independent).
    let mut totals = std::mem::take(&mut buffers.totals);
    let gather_row = |(j, row): (usize, &mut [Sp::Moments])| {
        for (i, total) in row.iter_mut().enumerate() {
            *total = received(buffers, i as i64, j as i64);
        }
    };
    if threads <= 1 {
        totals.chunks_mut(nx).enumerate().for_each(gather_row);
    } else {
        totals.par_chunks_mut(nx).enumerate().for_each(gather_row);
    }
    // Fold the rest of the frame onto the domain, in a fixed order. The
    // column fold reverses momentum component 1 (x), the row fold the row
    // axis's component (x on a line, y in a plane).
    let r = 2 * buffers.reach as i64;
    let rc = 2 * buffers.col_reach as i64;
    let (nx_i, ny_i) = (nx as i64, ny as i64);
    let (col_edges, row_edges) = (&sp.frame().col_edges, &sp.frame().row_edges);
    let row_momentum = Sp::N - 2;
    for tj in -r..ny_i + r {
        let inside_row = (0..ny_i).contains(&tj);
        for ti in -rc..nx_i + rc {
            if inside_row && (0..nx_i).contains(&ti) {
                continue;
            }
            let Some((j, sign_row)) = fold(tj, ny_i, &row_edges[0], &row_edges[1]) else {
                continue;
            };
            let Some((i, sign_col)) = fold(ti, nx_i, &col_edges[0], &col_edges[1]) else {
                continue;
            };
            let g = received(buffers, ti, tj);
            let total = totals[j * nx + i].as_mut();
            for (c, (t, &g)) in total.iter_mut().zip(g.as_ref()).enumerate() {
                let mut sign = 1.0;
                if c == 1 {
                    sign *= sign_col;
                }
                if c == row_momentum {
                    sign *= sign_row;
                }
                *t += sign * g;
            }
        }
    }
    let volume = sp.frame().volume;
    for j in 0..ny {
        for i in 0..nx {
            Sp::store(new, i, j, &totals[j * nx + i], volume);
        }
    }
    buffers.totals = totals;
    info
}

/// Space `Sp` with splitting `S` as a [`Stepper`] of the one time loop: a
/// stage is one forward-Euler particle step (the particle mode is first
/// order), redone with a larger reach when a particle flew farther than the
/// bins; `stats` counts what the steps did.
struct Particles<'a, S, Sp: Space> {
    space: &'a Sp,
    buffers: Buffers<Sp>,
    workers: usize,
    variant: Variant,
    /// Steps taken: the step key of the streams.
    steps: u64,
    stats: ParticleStats,
    splitting: PhantomData<S>,
}

impl<S: Splitting, Sp: Space> Stepper for Particles<'_, S, Sp> {
    type Mesh = Sp::Mesh;
    fn mesh(&self) -> Sp::Mesh {
        self.space.mesh()
    }
    fn gas(&self) -> Gas {
        self.space.gas()
    }
    /// Nothing: the step reads the interior only and builds the ghost sources
    /// from the sides.
    fn fill(&self, _t: f64, _s: &mut Sp::State) {}
    fn measure(&self, s: &Sp::State) -> f64 {
        self.space.measure(s).speed()
    }
    fn stage(
        &mut self,
        input: &Sp::State,
        base: Option<(&Sp::State, f64)>,
        out: &mut Sp::State,
        dt: f64,
    ) -> Stage {
        assert!(base.is_none(), "the particle step is first order");
        let (sp, workers) = (self.space, self.workers);
        let info = loop {
            let ctx = sp.context(self.buffers.reach, dt, self.steps);
            let info = step::<S, Sp>(
                sp,
                &ctx,
                input,
                out,
                &mut self.buffers,
                workers,
                self.variant,
            );
            if info.max_offset <= self.buffers.reach {
                break info;
            }
            self.buffers = Buffers::new(sp, info.max_offset, workers);
        };
        self.steps += 1;
        self.stats.particles_moved += info.particles;
        self.stats.reach_cells = self.stats.reach_cells.max(info.max_offset);
        let measured = sp.measure(out);
        if measured.bad_cell.is_none() {
            self.stats.empty_cell_events += measured.empty as u64;
        }
        Stage {
            speed: measured.speed(),
            fallbacks: 0,
            corrected_faces: 0,
            floored_cells: 0,
        }
    }
    fn time_step(&self, cfl: f64, rate: f64) -> f64 {
        self.space.dt(cfl, rate)
    }
    fn non_physical(&self, s: &Sp::State, step: usize, t: f64) -> NonPhysical<Sp::Mesh> {
        let cell = self
            .space
            .measure(s)
            .bad_cell
            .expect("an inadmissible cell");
        self.space.failure(s, cell, step, t)
    }
    /// The step key of the streams, the counters of `stats` and the reach
    /// of the bins.
    fn carried(&self) -> Vec<u64> {
        let s = &self.stats;
        let reach = [s.reach_cells, self.buffers.reach].map(|r| r as u64);
        [self.steps, s.particles_moved, s.empty_cell_events]
            .into_iter()
            .chain(reach)
            .collect()
    }
    fn restore(&mut self, carried: &[u64]) -> Result<()> {
        let &[steps, moved, empty, reach_cells, reach] = carried else {
            let valid = "the 5 of a particle run";
            return Err(KfvsError::invalid(
                "checkpoint's carried values",
                carried.len(),
                valid,
            ));
        };
        (self.steps, self.stats.particles_moved) = (steps, moved);
        (self.stats.empty_cell_events, self.stats.reach_cells) = (empty, reach_cells as usize);
        self.buffers = Buffers::new(self.space, reach as usize, self.workers);
        Ok(())
    }
}

/// Run `sp` with splitting `S` from `initial` on the one time loop
/// ([`time_loop::run`]) with the flux, CFL number, end time, threads and step
/// limit of `params`, at first order whatever its order, with the snapshots,
/// observer and resumed state of `hooks`: the result and what the particles
/// did. A state in which nothing
/// moves (rate 0: vacuum, or cold gas at rest) ends the run.
pub fn run<S: Splitting, Sp: Space, B: Copy>(
    sp: &Sp,
    initial: Sp::State,
    params: &RunParams<B>,
    hooks: Hooks<'_, Sp::State>,
    variant: Variant,
) -> Result<(RunResult<Sp::Mesh>, ParticleStats)> {
    let workers = params.threads.max(1);
    let mut particles = Particles::<S, Sp> {
        space: sp,
        buffers: Buffers::new(sp, initial_reach::<S>(params.cfl), workers),
        workers,
        variant,
        steps: 0,
        stats: ParticleStats {
            particle_cells: sp.frame().kinds.count(),
            ..ParticleStats::default()
        },
        splitting: PhantomData,
    };
    let first = RunParams {
        order: Order::First,
        ..*params
    };
    let result = time_loop::run(&mut particles, initial, &first, hooks)?;
    let stats = ParticleStats {
        empty_cells_final: sp.measure(&result.state).empty,
        ..particles.stats
    };
    Ok((result, stats))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folding_of_each_side() {
        let (p, w, o) = (
            Edge::<()>::Periodic,
            Edge::<()>::Reflective,
            Edge::<()>::Open,
        );
        assert_eq!(fold(-1, 10, &p, &p), Some((9, 1.0)));
        assert_eq!(fold(11, 10, &p, &p), Some((1, 1.0)));
        assert_eq!(fold(-1, 10, &w, &w), Some((0, -1.0)));
        assert_eq!(fold(-3, 10, &w, &w), Some((2, -1.0)));
        assert_eq!(fold(12, 10, &w, &w), Some((7, -1.0)));
        // Two walls one cell apart: back and forth.
        assert_eq!(fold(2, 1, &w, &w), Some((0, 1.0)));
        assert_eq!(fold(-1, 10, &o, &w), None);
        assert_eq!(fold(5, 10, &o, &w), Some((5, 1.0)));
        assert_eq!(fold(-1, 10, &Edge::Inflow(()), &w), None);
    }
}
