//! One step of particle or hybrid cells, and the time loop.
//!
//! 1. Every source cell writes its bins ([`super::emit`]); sources are the
//!    interior cells plus, on a transmissive side, `R` ghost cells holding the
//!    nearest interior state (inflow drawn from the boundary state). Sources are
//!    independent, so they run in parallel, each from its own stream.
//! 2. Gather: the unfolded cell `t` receives `sum_o bins[t - o][o]`, summed in
//!    a fixed order; then the boundaries fold the unfolded line onto the domain:
//!    transmissive drops what lands outside (outflow removed), periodic wraps,
//!    reflective mirrors `t -> -1 - t` (or `2n - 1 - t`) with the momentum
//!    reversed, which is specular reflection of every particle (and, for a
//!    finite-volume cell at a wall, exactly the mirrored ghost of the
//!    three-point scheme, by the mirror identity `F+(RU) = -R F-(U)`).
//! 3. The new state is what each cell received, over `dx`; it is measured
//!    (admissibility, largest signal speed) in the same pass.
//!
//! The result is bitwise independent of the thread count. A step in which a
//! particle flew farther than the bins reach is redone with a larger reach (the
//! same streams give the same particles).

use std::time::Instant;

use rayon::prelude::*;

use crate::boundary::{Boundaries, Side};
use crate::error::{KfvsError, Result};
use crate::flux::{particle_refusal, FluxVisitor, InterfaceFlux, SplitConstants, Splitting};
use crate::gas::{Gas, Primitive};
use crate::grid::{Grid, State};
use crate::particles::emit::{emit_fv, emit_particles, EmitInfo, Scratch, StepContext};
use crate::particles::sampling::PointTables;
use crate::particles::{CellKinds, ParticleParams, ParticleStats};
use crate::time_loop::{Mesh, RunParams, RunResult};

/// A finished particle or hybrid run.
#[derive(Debug, Clone)]
pub struct ParticleRun {
    pub result: RunResult<Grid>,
    pub stats: ParticleStats,
}

impl ParticleRun {
    /// Primitive states, with empty (vacuum) cells as `(0, 0, 0)` rather than NaN.
    pub fn primitives(&self) -> Vec<Primitive> {
        primitives_with_vacuum(&self.result.state, self.result.gas)
    }
}

/// Primitives of a state in which some cells may be exact vacuum.
pub fn primitives_with_vacuum(s: &State, gas: Gas) -> Vec<Primitive> {
    (0..s.n())
        .map(|i| {
            let c = s.get(i);
            if c.rho == 0.0 {
                Primitive::new(0.0, 0.0, 0.0)
            } else {
                gas.primitive(&c)
            }
        })
        .collect()
}

/// Run `params.flux` with the cells of `kinds` as particles (the others
/// finite-volume) until `t_end` or `max_steps`. A kinetic splitting only.
pub fn run_particles(
    gas: Gas,
    grid: Grid,
    initial: &[Primitive],
    params: &RunParams<Boundaries>,
    particles: &ParticleParams,
    kinds: &CellKinds,
) -> Result<ParticleRun> {
    if particles.ppc < 1 {
        return Err(KfvsError::invalid("ppc", particles.ppc, "at least 1"));
    }
    params.boundaries.validate()?;
    if let Some(side) = [params.boundaries.left, params.boundaries.right]
        .into_iter()
        .find(|side| side.name().is_none())
    {
        return Err(KfvsError::invalid(
            "boundary",
            side.spec().to_string(),
            format!(
                "{} for particle cells in 1D (inflow ends are finite-volume only)",
                Side::<Primitive>::NAMES
            ),
        ));
    }
    struct Particles<'a> {
        gas: Gas,
        grid: Grid,
        initial: &'a [Primitive],
        params: &'a RunParams<Boundaries>,
        particles: &'a ParticleParams,
        kinds: &'a CellKinds,
    }
    impl FluxVisitor for Particles<'_> {
        type Output = Result<ParticleRun>;
        fn splitting<S: Splitting>(self) -> Self::Output {
            let Particles {
                gas,
                grid,
                initial,
                params,
                particles,
                kinds,
            } = self;
            Ok(time_loop::<S>(gas, grid, initial, params, particles, kinds))
        }
        fn interface<F: InterfaceFlux>(self) -> Self::Output {
            Err(particle_refusal(F::NAME))
        }
    }
    let go = || {
        params.flux.visit(Particles {
            gas,
            grid,
            initial,
            params,
            particles,
            kinds,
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

/// Largest signal speed and admissibility of a new state; counts empty cells.
struct Measured {
    max_speed: f64,
    bad_cell: Option<usize>,
    empty: usize,
}

fn measure(s: &State, gas: Gas, kinds: &CellKinds, speed_coefficient: f64) -> Measured {
    let mut m = Measured {
        max_speed: 0.0,
        bad_cell: None,
        empty: 0,
    };
    for i in 0..s.n() {
        let c = s.get(i);
        let finite = c.rho.is_finite() && c.mom.is_finite() && c.e_total.is_finite();
        if kinds.particle[i] && finite && c.rho == 0.0 {
            m.empty += 1;
            continue;
        }
        let w = gas.primitive(&c);
        // A particle cell is a sum of particles: rho > 0 and p >= 0 up to the
        // round-off of E - m^2/(2 rho) (a cold beam has p = 0 exactly).
        let ok = if kinds.particle[i] {
            finite && c.rho > 0.0 && w.p >= -1e-12 * c.e_total.abs()
        } else {
            w.is_admissible()
        };
        if !ok {
            m.bad_cell.get_or_insert(i);
            continue;
        }
        let speed = w.u.abs() + speed_coefficient * w.temperature().max(0.0).sqrt();
        m.max_speed = m.max_speed.max(speed);
    }
    m
}

/// Map an unfolded cell onto the domain: `(cell, momentum sign)`, or `None`
/// for a cell outside a transmissive boundary.
fn fold(mut t: i64, n: i64, b: Boundaries) -> Option<(usize, f64)> {
    let mut sign = 1.0;
    loop {
        if t < 0 {
            match b.left {
                Side::Transmissive => return None,
                Side::Periodic => t += n,
                Side::Reflective => {
                    t = -1 - t;
                    sign = -sign;
                }
                Side::Inflow(_) | Side::Split(_) => unreachable!("refused by run_particles"),
            }
        } else if t >= n {
            match b.right {
                Side::Transmissive => return None,
                Side::Periodic => t -= n,
                Side::Reflective => {
                    t = 2 * n - 1 - t;
                    sign = -sign;
                }
                Side::Inflow(_) | Side::Split(_) => unreachable!("refused by run_particles"),
            }
        } else {
            return Some((t as usize, sign));
        }
    }
}

/// The reach of the bins to start with: how far the fastest sampled molecule
/// flies at this CFL (`XI_SAMPLE_MAX` against the time step's `XI_MAX`), with
/// 5% for moment matching; a step that goes farther grows it.
fn initial_reach<S: Splitting>(cfl: f64) -> usize {
    ((cfl * S::XI_SAMPLE_MAX / S::XI_MAX * 1.05).ceil() as usize).max(1)
}

struct Buffers {
    reach: usize,
    bins: Vec<f64>,
    scratch: Vec<Scratch>,
    /// Mass, momentum and energy each cell receives (reused every step).
    totals: Vec<[f64; 3]>,
}

impl Buffers {
    fn new(n: usize, reach: usize, ppc: usize, workers: usize) -> Self {
        Self {
            reach,
            bins: vec![0.0; (n + 2 * reach) * (2 * reach + 1) * 3],
            scratch: (0..workers).map(|_| Scratch::new(ppc)).collect(),
            totals: vec![[0.0; 3]; n],
        }
    }
}

/// One step from `old` into `new`; returns what the sources reported.
#[allow(clippy::too_many_arguments)]
fn step<S: Splitting>(
    ctx: &StepContext<'_>,
    kinds: &CellKinds,
    boundaries: Boundaries,
    old: &State,
    new: &mut State,
    buffers: &mut Buffers,
    threads: usize,
) -> EmitInfo {
    let n = old.n();
    let r = ctx.reach;
    let width = 2 * r + 1;
    let sources = n + 2 * r;
    let per_source = 3 * width;
    let emit_one = |s: usize, bins: &mut [f64], scratch: &mut Scratch| -> EmitInfo {
        bins.fill(0.0);
        let j = s as i64 - r as i64;
        let inside = if j < 0 {
            if boundaries.left != Side::Transmissive {
                return EmitInfo::default();
            }
            0
        } else if j >= n as i64 {
            if boundaries.right != Side::Transmissive {
                return EmitInfo::default();
            }
            n - 1
        } else {
            j as usize
        };
        let c = old.get(inside);
        if kinds.particle[inside] {
            emit_particles::<S>(ctx, scratch, j, c.rho, c.mom, c.e_total, bins)
        } else {
            emit_fv::<S>(ctx, c.rho, c.mom, c.e_total, bins);
            EmitInfo::default()
        }
    };
    let bins = &mut buffers.bins[..sources * per_source];
    let info = if threads <= 1 {
        let scratch = &mut buffers.scratch[0];
        bins.chunks_mut(per_source)
            .enumerate()
            .fold(EmitInfo::default(), |acc, (s, b)| {
                acc.merge(emit_one(s, b, scratch))
            })
    } else {
        let chunk = sources.div_ceil(buffers.scratch.len());
        bins.par_chunks_mut(chunk * per_source)
            .zip(buffers.scratch.par_iter_mut())
            .enumerate()
            .map(|(c, (block, scratch))| {
                block
                    .chunks_mut(per_source)
                    .enumerate()
                    .fold(EmitInfo::default(), |acc, (k, b)| {
                        acc.merge(emit_one(c * chunk + k, b, scratch))
                    })
            })
            .reduce(EmitInfo::default, EmitInfo::merge)
    };
    // Gather on the unfolded line t = -2R .. n + 2R, then fold.
    let (bins, totals) = (&buffers.bins[..sources * per_source], &mut buffers.totals);
    let received = |t: i64| -> [f64; 3] {
        let mut acc = [0.0f64; 3];
        for o in -(r as i64)..=(r as i64) {
            let s = t - o + r as i64;
            if s >= 0 && (s as usize) < sources {
                let k = s as usize * per_source + 3 * (o + r as i64) as usize;
                acc[0] += bins[k];
                acc[1] += bins[k + 1];
                acc[2] += bins[k + 2];
            }
        }
        acc
    };
    for (k, total) in totals.iter_mut().enumerate() {
        *total = received(k as i64);
    }
    let outside = (-2 * r as i64..0).chain(n as i64..(n + 2 * r) as i64);
    for t in outside {
        if let Some((k, sign)) = fold(t, n as i64, boundaries) {
            let g = received(t);
            totals[k][0] += g[0];
            totals[k][1] += sign * g[1];
            totals[k][2] += g[2];
        }
    }
    let dx = ctx.dx;
    for (k, g) in totals.iter().enumerate() {
        new.set(
            k,
            crate::gas::Conserved::new(g[0] / dx, g[1] / dx, g[2] / dx),
        );
    }
    info
}

fn time_loop<S: Splitting>(
    gas: Gas,
    grid: Grid,
    initial: &[Primitive],
    params: &RunParams<Boundaries>,
    particles: &ParticleParams,
    kinds: &CellKinds,
) -> ParticleRun {
    let clock = Instant::now();
    let n = grid.n;
    let workers = params.threads.max(1);
    let tables = PointTables::new(
        particles.sampling,
        particles.ppc,
        particles.conserve,
        S::inverse_cdf,
    );
    let speed_coefficient = S::XI_MAX;
    let mut buffers = Buffers::new(n, initial_reach::<S>(params.cfl), particles.ppc, workers);
    let mut old = State::from_primitive(gas, initial);
    let mut new = old.clone();
    let mut stats = ParticleStats {
        particle_cells: kinds.count(),
        ..ParticleStats::default()
    };
    let mut t = 0.0;
    let mut steps = 0;
    let max_steps = params.max_steps.unwrap_or(usize::MAX);
    let mut measured = measure(&old, gas, kinds, speed_coefficient);
    let mut failure = measured
        .bad_cell
        .map(|c| grid.non_physical(gas, &old, [c], 0, 0.0));
    while failure.is_none() && t < params.t_end && steps < max_steps {
        if measured.max_speed <= 0.0 {
            // Everything is vacuum or at rest and cold: nothing moves any more.
            break;
        }
        let mut dt = params.cfl * grid.dx / measured.max_speed;
        let last = t + dt >= params.t_end;
        if last {
            dt = params.t_end - t;
        }
        let info = loop {
            let ctx = StepContext {
                reach: buffers.reach,
                dx: grid.dx,
                dt,
                gamma_minus_1: gas.gamma - 1.0,
                constants: SplitConstants::new(gas),
                params: *particles,
                tables: &tables,
                step: steps as u64,
            };
            let info = step::<S>(
                &ctx,
                kinds,
                params.boundaries,
                &old,
                &mut new,
                &mut buffers,
                workers,
            );
            if info.max_offset <= buffers.reach {
                break info;
            }
            buffers = Buffers::new(n, info.max_offset, particles.ppc, workers);
        };
        stats.particles_moved += info.particles;
        stats.reach_cells = stats.reach_cells.max(info.max_offset);
        let t_new = if last { params.t_end } else { t + dt };
        measured = measure(&new, gas, kinds, speed_coefficient);
        if let Some(c) = measured.bad_cell {
            failure = Some(grid.non_physical(gas, &new, [c], steps + 1, t_new));
            break;
        }
        stats.empty_cell_events += measured.empty as u64;
        std::mem::swap(&mut old, &mut new);
        t = t_new;
        steps += 1;
    }
    stats.empty_cells_final = measure(&old, gas, kinds, speed_coefficient).empty;
    ParticleRun {
        result: RunResult {
            flux: params.flux,
            order: params.order,
            fallbacks: 0,
            grid,
            gas,
            state: old,
            t,
            steps,
            wall_seconds: clock.elapsed().as_secs_f64(),
            failure,
        },
        stats,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folding_of_each_boundary() {
        let b = |l, r| Boundaries { left: l, right: r };
        let p = b(Side::Periodic, Side::Periodic);
        assert_eq!(fold(-1, 10, p), Some((9, 1.0)));
        assert_eq!(fold(11, 10, p), Some((1, 1.0)));
        let w = b(Side::Reflective, Side::Reflective);
        assert_eq!(fold(-1, 10, w), Some((0, -1.0)));
        assert_eq!(fold(-3, 10, w), Some((2, -1.0)));
        assert_eq!(fold(12, 10, w), Some((7, -1.0)));
        let o = b(Side::Transmissive, Side::Reflective);
        assert_eq!(fold(-1, 10, o), None);
        assert_eq!(fold(5, 10, o), Some((5, 1.0)));
    }
}
