//! One 2D particle step and the time loop.
//!
//! 1. Sources: the interior cells, plus `R` layers of ghost source cells beyond
//!    every transmissive or inflow side (transmissive: the nearest interior
//!    cell of the row or column; inflow: the inflow state; a corner takes the
//!    y side's rule applied to the x side's ghost, as the finite-volume ghost
//!    fill does). Source rows are cut into bands of [`BAND_ROWS`]; each band
//!    deposits ([`super::emit`]) into its own buffer, which spans the band's
//!    rows plus `R` each side and the whole unfolded width
//!    `-2R .. nx + 2R`. Bands run in parallel, in groups, one scratch per group.
//! 2. Gather: every cell of the unfolded frame `[-2R, nx + 2R) x [-2R, ny + 2R)`
//!    sums the band buffers that cover it, in band order; then the boundaries
//!    fold the frame onto the domain, axis by axis: transmissive and inflow
//!    drop what lands outside (it left), periodic wraps, reflective mirrors
//!    `t -> -1 - t` (or `2n - 1 - t`) with the normal momentum reversed, which
//!    is the specular reflection of every particle (point or rectangle).
//! 3. The new state is what each cell received over `dx dy`, measured
//!    (admissibility, time-step rate) in the same pass as the 1D mode does.
//!
//! Every band's buffer is the same sequence of operations whatever the thread
//! count, and the gather sums them in band order, so results are bitwise
//! independent of the thread count.

use std::time::Instant;

use rayon::prelude::*;

use super::emit::{beam_count, emit_cell, Scratch2d, StepContext2d, Target};
use super::sampling::PointTables2d;
use super::{validate, ParticleParams2d, ParticleRun2d};
use crate::boundary::Side;
use crate::error::{KfvsError, Result};
use crate::flux::{particle_refusal, FluxVisitor, InterfaceFlux, Splitting};
use crate::gas::Gas;
use crate::particles::emit::EmitInfo;
use crate::particles::sampling::lattice_multiplier;
use crate::particles::ParticleStats;
use crate::simd::Variant;
use crate::time_loop::{Mesh, Observer, RunResult, Schedule};
use crate::two_d::grid::{Conserved2d, Grid2d, Primitive2d, State2d};
use crate::two_d::Boundaries2d;

/// Source rows per band (the parallel task, and the unit of the fixed
/// summation order).
pub const BAND_ROWS: usize = 8;

/// Run `params.flux` in 2D particle mode from `initial` until `t_end` (or
/// `max_steps`), on `params.threads` threads. Bad parameters are errors
/// ([`validate`]); a bad state during the run stops it with a [`crate::time_loop::NonPhysical`]
/// and the last good state.
pub fn run_particles2d(
    gas: Gas,
    grid: Grid2d,
    initial: State2d,
    params: &ParticleParams2d,
) -> Result<ParticleRun2d> {
    run_variant(gas, grid, initial, params, Variant::detect(), None, None)
}

/// [`run_particles2d`] with snapshots every `every` and progress events
/// handed to `observer` ([`crate::time_loop::Observer`]).
pub fn run_particles2d_observed(
    gas: Gas,
    grid: Grid2d,
    initial: State2d,
    params: &ParticleParams2d,
    every: Option<f64>,
    observer: Observer<'_, State2d>,
) -> Result<ParticleRun2d> {
    run_variant(
        gas,
        grid,
        initial,
        params,
        Variant::detect(),
        every,
        Some(observer),
    )
}

/// [`run_particles2d`] with a given compiled variant (the tests compare them).
pub(super) fn run_variant(
    gas: Gas,
    grid: Grid2d,
    initial: State2d,
    params: &ParticleParams2d,
    variant: Variant,
    every: Option<f64>,
    mut observer: Option<Observer<'_, State2d>>,
) -> Result<ParticleRun2d> {
    validate(gas, &grid, &initial, params)?;
    let schedule = Schedule::new(every, params.t_end);
    struct Particles<'a, 'o> {
        gas: Gas,
        grid: Grid2d,
        initial: State2d,
        params: &'a ParticleParams2d,
        variant: Variant,
        schedule: Schedule,
        observer: &'a mut Option<Observer<'o, State2d>>,
    }
    impl FluxVisitor for Particles<'_, '_> {
        type Output = Result<ParticleRun2d>;
        fn splitting<S: Splitting>(self) -> Self::Output {
            let Particles {
                gas,
                grid,
                initial,
                params,
                variant,
                schedule,
                observer,
            } = self;
            time_loop::<S>(gas, grid, initial, params, variant, schedule, observer)
        }
        fn interface<F: InterfaceFlux>(self) -> Self::Output {
            Err(particle_refusal(F::NAME))
        }
    }
    let go = move || {
        params.flux.visit(Particles {
            gas,
            grid,
            initial,
            params,
            variant,
            schedule,
            observer: &mut observer,
        })
    };
    if params.threads > 1 {
        if let Ok(pool) = rayon::ThreadPoolBuilder::new()
            .num_threads(params.threads)
            .build()
        {
            return pool.install(go);
        }
    }
    go()
}

/// Whether a side has ghost source cells (it lets gas in).
fn emits(side: Side<Primitive2d>) -> bool {
    matches!(side, Side::Transmissive | Side::Inflow(_))
}

/// Map an unfolded index onto `0..n` along one axis: `(index, momentum
/// sign)`, or `None` beyond a transmissive or inflow side.
fn fold(
    mut t: i64,
    n: i64,
    low: Side<Primitive2d>,
    high: Side<Primitive2d>,
) -> Option<(usize, f64)> {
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
            Side::Periodic if t < 0 => t += n,
            Side::Periodic => t -= n,
            Side::Reflective => {
                t = if t < 0 { -1 - t } else { 2 * n - 1 - t };
                sign = -sign;
            }
            _ => return None,
        }
    }
}

/// One band of source rows `j0..j1` and its deposit buffer: rows
/// `j0 - R .. j1 + R`, columns `-2R .. nx + 2R`, four values per cell.
struct Band {
    j0: i64,
    j1: i64,
    data: Vec<f64>,
}

struct Buffers {
    reach: usize,
    bands: Vec<Band>,
    scratch: Vec<Scratch2d>,
    /// Unfolded frame width `nx + 4R`.
    frame_width: usize,
    /// First source row (`-R` below an emitting bottom side, else 0).
    first_row: i64,
    /// What each interior cell receives (reused every step).
    totals: Vec<[f64; 4]>,
}

impl Buffers {
    fn new(
        nx: usize,
        ny: usize,
        b: Boundaries2d,
        reach: usize,
        ppc: usize,
        workers: usize,
    ) -> Self {
        let r = reach as i64;
        let low = if emits(b.bottom) { -r } else { 0 };
        let high = ny as i64 + if emits(b.top) { r } else { 0 };
        let frame_width = nx + 4 * reach;
        let mut bands = Vec::new();
        let mut j0 = low;
        while j0 < high {
            let j1 = (j0 + BAND_ROWS as i64).min(high);
            let rows = (j1 - j0) as usize + 2 * reach;
            bands.push(Band {
                j0,
                j1,
                data: vec![0.0; 4 * rows * frame_width],
            });
            j0 = j1;
        }
        Self {
            reach,
            bands,
            scratch: (0..workers).map(|_| Scratch2d::new(ppc)).collect(),
            frame_width,
            first_row: low,
            totals: vec![[0.0; 4]; nx * ny],
        }
    }
}

/// A side as the sources see it: what its ghost source cells hold.
#[derive(Clone, Copy)]
enum Ghosts {
    /// No ghost sources (periodic, reflective).
    None,
    /// The nearest interior cell.
    Nearest,
    /// A fixed state.
    Fixed(Conserved2d),
}

impl Ghosts {
    fn of(gas: Gas, side: Side<Primitive2d>) -> Self {
        match side {
            Side::Transmissive => Ghosts::Nearest,
            Side::Inflow(w) => Ghosts::Fixed(Conserved2d::of(gas, &w)),
            _ => Ghosts::None,
        }
    }
}

/// The ghost rules of the four sides, resolved once per run.
#[derive(Clone, Copy)]
struct Sources {
    left: Ghosts,
    right: Ghosts,
    bottom: Ghosts,
    top: Ghosts,
}

impl Sources {
    fn new(gas: Gas, b: Boundaries2d) -> Self {
        Self {
            left: Ghosts::of(gas, b.left),
            right: Ghosts::of(gas, b.right),
            bottom: Ghosts::of(gas, b.bottom),
            top: Ghosts::of(gas, b.top),
        }
    }

    /// Columns of source cells, `lo..hi` (ghosts beyond emitting sides).
    fn columns(&self, nx: usize, reach: usize) -> (i64, i64) {
        let r = reach as i64;
        let lo = if matches!(self.left, Ghosts::None) {
            0
        } else {
            -r
        };
        let hi = nx as i64
            + if matches!(self.right, Ghosts::None) {
                0
            } else {
                r
            };
        (lo, hi)
    }

    /// The state source cell `(i, j)` emits: the y side's rule first, then the
    /// x side's on what it gives (so corners are as in the ghost fill).
    #[inline]
    fn state(&self, old: &State2d, i: i64, j: i64) -> Option<Conserved2d> {
        let (nx, ny) = (old.nx as i64, old.ny as i64);
        let mut jj = j;
        if j < 0 || j >= ny {
            match if j < 0 { self.bottom } else { self.top } {
                Ghosts::Fixed(c) => return Some(c),
                Ghosts::Nearest => jj = j.clamp(0, ny - 1),
                Ghosts::None => return None,
            }
        }
        let mut ii = i;
        if i < 0 || i >= nx {
            match if i < 0 { self.left } else { self.right } {
                Ghosts::Fixed(c) => return Some(c),
                Ghosts::Nearest => ii = i.clamp(0, nx - 1),
                Ghosts::None => return None,
            }
        }
        Some(old.get(ii as usize, jj as usize))
    }
}

/// The band loop compiled for wider vector units (so that `floor` is one
/// instruction rather than a call), chosen at run time as in the
/// finite-volume kernels. No `mul_add` is used, so every variant gives bitwise
/// the results of the portable one (tested).
macro_rules! emit_band_variant {
    ($name:ident, $features:literal) => {
        /// # Safety
        /// The CPU must support the enabled target features.
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = $features)]
        unsafe fn $name<S: Splitting>(
            ctx: &StepContext2d<'_>,
            sources: &Sources,
            old: &State2d,
            band: &mut Band,
            frame_width: usize,
            scratch: &mut Scratch2d,
        ) -> EmitInfo {
            emit_band_body::<S>(ctx, sources, old, band, frame_width, scratch)
        }
    };
}

emit_band_variant!(emit_band_avx512, "avx512f,avx2,fma");
emit_band_variant!(emit_band_avx2, "avx2,fma");

/// Every source cell of one band deposits into the band's buffer.
fn emit_band<S: Splitting>(
    ctx: &StepContext2d<'_>,
    sources: &Sources,
    old: &State2d,
    band: &mut Band,
    frame_width: usize,
    scratch: &mut Scratch2d,
) -> EmitInfo {
    match ctx.variant {
        Variant::Portable => emit_band_body::<S>(ctx, sources, old, band, frame_width, scratch),
        // SAFETY: the variant was detected on this CPU (or forced by a test that checked it).
        #[cfg(target_arch = "x86_64")]
        Variant::Avx2 => unsafe {
            emit_band_avx2::<S>(ctx, sources, old, band, frame_width, scratch)
        },
        // SAFETY: as above.
        #[cfg(target_arch = "x86_64")]
        Variant::Avx512 => unsafe {
            emit_band_avx512::<S>(ctx, sources, old, band, frame_width, scratch)
        },
    }
}

#[inline(always)]
fn emit_band_body<S: Splitting>(
    ctx: &StepContext2d<'_>,
    sources: &Sources,
    old: &State2d,
    band: &mut Band,
    frame_width: usize,
    scratch: &mut Scratch2d,
) -> EmitInfo {
    band.data.fill(0.0);
    let r = ctx.reach as i64;
    let (lo, hi) = sources.columns(old.nx, ctx.reach);
    let mut info = EmitInfo::default();
    for j in band.j0..band.j1 {
        let row = (j - band.j0 + r) as usize * frame_width;
        for i in lo..hi {
            let Some(c) = sources.state(old, i, j) else {
                continue;
            };
            let mut target = Target {
                buffer: &mut band.data,
                row_stride: 4 * frame_width,
                source: 4 * (row + (i + 2 * r) as usize),
            };
            info = info.merge(emit_cell::<S>(ctx, scratch, i, j, c, &mut target));
        }
    }
    info
}

/// What unfolded frame cell `(ti, tj)` received, summed over the bands in order.
#[inline]
fn received(buffers: &Buffers, ti: i64, tj: i64) -> [f64; 4] {
    let r = buffers.reach as i64;
    let mut acc = [0.0f64; 4];
    let column = 4 * (ti + 2 * r) as usize;
    // Bands start every BAND_ROWS source rows from `first_row`: those whose
    // rows (plus R each side) can hold `tj`, checked again below.
    let rows = BAND_ROWS as i64;
    let first = (tj - r - buffers.first_row).div_euclid(rows).max(0) as usize;
    let last = (tj + r - buffers.first_row).div_euclid(rows) + 1;
    let last = (last.max(0) as usize).min(buffers.bands.len());
    for band in buffers.bands.get(first..last).unwrap_or(&[]) {
        if tj < band.j0 - r || tj >= band.j1 + r {
            continue;
        }
        let k = 4 * (tj - band.j0 + r) as usize * buffers.frame_width + column;
        for (a, &d) in acc.iter_mut().zip(&band.data[k..k + 4]) {
            *a += d;
        }
    }
    acc
}

/// One step from `old` into `new`; returns what the sources reported.
fn step<S: Splitting>(
    ctx: &StepContext2d<'_>,
    sources: &Sources,
    boundaries: Boundaries2d,
    old: &State2d,
    new: &mut State2d,
    buffers: &mut Buffers,
    threads: usize,
) -> EmitInfo {
    let (nx, ny) = (old.nx, old.ny);
    let frame_width = buffers.frame_width;
    let info = if threads <= 1 {
        let scratch = &mut buffers.scratch[0];
        buffers
            .bands
            .iter_mut()
            .fold(EmitInfo::default(), |acc, band| {
                acc.merge(emit_band::<S>(
                    ctx,
                    sources,
                    old,
                    band,
                    frame_width,
                    scratch,
                ))
            })
    } else {
        let chunk = buffers.bands.len().div_ceil(buffers.scratch.len()).max(1);
        buffers
            .bands
            .par_chunks_mut(chunk)
            .zip(buffers.scratch.par_iter_mut())
            .map(|(group, scratch)| {
                group.iter_mut().fold(EmitInfo::default(), |acc, band| {
                    acc.merge(emit_band::<S>(
                        ctx,
                        sources,
                        old,
                        band,
                        frame_width,
                        scratch,
                    ))
                })
            })
            .reduce(EmitInfo::default, EmitInfo::merge)
    };
    // Gather the interior, row by row (rows are independent).
    let mut totals = std::mem::take(&mut buffers.totals);
    let gather_row = |(j, row): (usize, &mut [[f64; 4]])| {
        for (i, total) in row.iter_mut().enumerate() {
            *total = received(buffers, i as i64, j as i64);
        }
    };
    if threads <= 1 {
        totals.chunks_mut(nx).enumerate().for_each(gather_row);
    } else {
        totals.par_chunks_mut(nx).enumerate().for_each(gather_row);
    }
    // Fold the rest of the frame onto the domain, in a fixed order.
    let r = 2 * buffers.reach as i64;
    let (nx_i, ny_i) = (nx as i64, ny as i64);
    for tj in -r..ny_i + r {
        let inside_row = (0..ny_i).contains(&tj);
        for ti in -r..nx_i + r {
            if inside_row && (0..nx_i).contains(&ti) {
                continue;
            }
            let Some((j, sign_y)) = fold(tj, ny_i, boundaries.bottom, boundaries.top) else {
                continue;
            };
            let Some((i, sign_x)) = fold(ti, nx_i, boundaries.left, boundaries.right) else {
                continue;
            };
            let g = received(buffers, ti, tj);
            let total = &mut totals[j * nx + i];
            total[0] += g[0];
            total[1] += sign_x * g[1];
            total[2] += sign_y * g[2];
            total[3] += g[3];
        }
    }
    let area = ctx.area;
    for j in 0..ny {
        for i in 0..nx {
            let g = totals[j * nx + i];
            new.set(
                i,
                j,
                Conserved2d {
                    rho: g[0] / area,
                    mom_x: g[1] / area,
                    mom_y: g[2] / area,
                    e_total: g[3] / area,
                },
            );
        }
    }
    buffers.totals = totals;
    info
}

/// Largest time-step rate and admissibility of a state; counts empty cells.
struct Measured {
    rate: f64,
    bad_cell: Option<(usize, usize)>,
    empty: usize,
}

/// The finite-volume 2D rate `(|u| + k sqrt(T))/dx + (|v| + k sqrt(T))/dy`
/// ([`crate::two_d::scheme::Measure2d::rate`], the same expression, so the
/// same bits on the same state) over the cells that are not vacuum. A cell is
/// a sum of particles: `rho > 0` and `p >= 0` up to the round-off of
/// `E - |m|^2/(2 rho)` (a cold beam has `p = 0`), or exact vacuum `rho = 0`.
fn measure(s: &State2d, gamma_minus_1: f64, k: f64, inv_dx: f64, inv_dy: f64) -> Measured {
    let mut m = Measured {
        rate: 0.0,
        bad_cell: None,
        empty: 0,
    };
    for j in 0..s.ny {
        for i in 0..s.nx {
            let c = s.get(i, j);
            let finite = c.rho.is_finite()
                && c.mom_x.is_finite()
                && c.mom_y.is_finite()
                && c.e_total.is_finite();
            if finite && c.rho == 0.0 && c.mom_x == 0.0 && c.mom_y == 0.0 && c.e_total == 0.0 {
                m.empty += 1;
                continue;
            }
            let inv_rho = 1.0 / c.rho;
            let u = c.mom_x * inv_rho;
            let v = c.mom_y * inv_rho;
            let p = gamma_minus_1 * (c.e_total - 0.5 * (c.mom_x * u + c.mom_y * v));
            if !(finite && c.rho > 0.0 && p >= -1e-12 * c.e_total.abs()) {
                m.bad_cell.get_or_insert((i, j));
                continue;
            }
            let ka = k * (p.max(0.0) * inv_rho).sqrt();
            let rate = (u.abs() + ka) * inv_dx + (v.abs() + ka) * inv_dy;
            if rate > m.rate {
                m.rate = rate;
            }
        }
    }
    m
}

/// The reach of the bins to start with, as in 1D: how far the fastest sampled
/// molecule flies at this CFL (`XI_SAMPLE_MAX` against the time step's
/// `XI_MAX`, one direction's share of the rate being at most all of it), with
/// 5% for moment matching; a step that goes farther grows it.
fn initial_reach<S: Splitting>(cfl: f64) -> usize {
    ((cfl * S::XI_SAMPLE_MAX / S::XI_MAX * 1.05).ceil() as usize).max(1)
}

fn time_loop<S: Splitting>(
    gas: Gas,
    grid: Grid2d,
    initial: State2d,
    p: &ParticleParams2d,
    variant: Variant,
    mut schedule: Schedule,
    observer: &mut Option<Observer<'_, State2d>>,
) -> Result<ParticleRun2d> {
    let (nx, ny) = (grid.nx, grid.ny);
    let workers = p.threads.max(1);
    let beams = !S::BEAMS.is_empty();
    let tables = PointTables2d::new(p.sampling, p.ppc, p.conserve, beams, S::inverse_cdf);
    let beam_multipliers: Vec<usize> = S::BEAMS
        .iter()
        .flat_map(|&(_, w_a)| S::BEAMS.iter().map(move |&(_, w_b)| w_a * w_b))
        .map(|w| lattice_multiplier(beam_count(p.ppc, w)))
        .collect();
    let sources = Sources::new(gas, p.boundaries);
    let gamma_minus_1 = gas.gamma - 1.0;
    let (inv_dx, inv_dy) = (1.0 / grid.dx, 1.0 / grid.dy);
    let k = S::XI_MAX;
    let mut buffers = Buffers::new(
        nx,
        ny,
        p.boundaries,
        initial_reach::<S>(p.cfl),
        p.ppc,
        workers,
    );
    let mut old = initial;
    let mut measured = measure(&old, gamma_minus_1, k, inv_dx, inv_dy);
    if let Some((i, j)) = measured.bad_cell {
        return Err(KfvsError::invalid(
            "initial state",
            format!("{:?} at cell ({i}, {j})", old.get(i, j).primitive(gas)),
            "finite with rho > 0 and p >= 0 everywhere (or exact vacuum)",
        ));
    }
    let mut new = old.clone();
    let mut stats = ParticleStats {
        particle_cells: nx * ny,
        ..ParticleStats::default()
    };
    let (mut t, mut steps, mut failure) = (0.0f64, 0usize, None);
    let max_steps = p.max_steps.unwrap_or(usize::MAX);
    let start = Instant::now();
    while t < p.t_end && steps < max_steps {
        if measured.rate <= 0.0 {
            // Everything is vacuum or at rest and cold: nothing moves any more.
            break;
        }
        let (dt, t_new) = schedule.clamp(t, p.cfl / measured.rate);
        let info = loop {
            let ctx = StepContext2d {
                reach: buffers.reach,
                dt_dx: dt / grid.dx,
                dt_dy: dt / grid.dy,
                area: grid.dx * grid.dy,
                gamma_minus_1,
                internal_per_t: 1.0 / gamma_minus_1 - 1.0,
                ppc: p.ppc,
                sampling: p.sampling,
                seed: p.seed,
                conserve: p.conserve,
                shape: p.shape,
                tables: &tables,
                beam_multipliers: &beam_multipliers,
                step: steps as u64,
                variant,
            };
            let info = step::<S>(
                &ctx,
                &sources,
                p.boundaries,
                &old,
                &mut new,
                &mut buffers,
                workers,
            );
            if info.max_offset <= buffers.reach {
                break info;
            }
            buffers = Buffers::new(nx, ny, p.boundaries, info.max_offset, p.ppc, workers);
        };
        stats.particles_moved += info.particles;
        stats.reach_cells = stats.reach_cells.max(info.max_offset);
        measured = measure(&new, gamma_minus_1, k, inv_dx, inv_dy);
        if let Some((i, j)) = measured.bad_cell {
            failure = Some(grid.non_physical(gas, &new, [i, j], steps + 1, t_new));
            break;
        }
        stats.empty_cell_events += measured.empty as u64;
        std::mem::swap(&mut old, &mut new);
        t = t_new;
        steps += 1;
        schedule.after_step(steps, t, &old, observer)?;
    }
    let wall_seconds = start.elapsed().as_secs_f64();
    stats.empty_cells_final = measure(&old, gamma_minus_1, k, inv_dx, inv_dy).empty;
    p.boundaries.fill(gas, &grid, t, &mut old);
    Ok(ParticleRun2d {
        result: RunResult {
            flux: p.flux,
            order: crate::scheme::Order::First,
            grid,
            gas,
            state: old,
            t,
            steps,
            wall_seconds,
            // No reconstruction: the particle mode is first order.
            fallbacks: 0,
            failure,
        },
        stats,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folding_of_each_side() {
        let (p, w, o) = (Side::Periodic, Side::Reflective, Side::Transmissive);
        assert_eq!(fold(-1, 10, p, p), Some((9, 1.0)));
        assert_eq!(fold(11, 10, p, p), Some((1, 1.0)));
        assert_eq!(fold(-1, 10, w, w), Some((0, -1.0)));
        assert_eq!(fold(-3, 10, w, w), Some((2, -1.0)));
        assert_eq!(fold(12, 10, w, w), Some((7, -1.0)));
        // Two walls one cell apart: back and forth.
        assert_eq!(fold(2, 1, w, w), Some((0, 1.0)));
        assert_eq!(fold(-1, 10, o, w), None);
        assert_eq!(fold(5, 10, o, w), Some((5, 1.0)));
    }
}
