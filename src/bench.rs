//! `kfvs bench`: fixed steps of the seed case, no output, cell updates per second.
//!
//! Each repeat runs `steps` steps of the seed problem (gamma = 3,
//! (2,0,4)|(1,0,1)) on `n` cells at CFL 0.8, timing the time loop only (setup
//! and allocation excluded). `cells_per_s = n * steps / seconds`, the median of
//! the repeats; min and max are printed too.
//!
//! `--dim 2`: the same on an `n x n` grid, Toro's cylindrical explosion
//! (gamma 1.4 on [-1,1]^2, transmissive), any flux and `--order`
//! (`--limiter` at order 2), `cells_per_s = n^2 steps / seconds`, and the memory of the two states
//! per cell (ghost layers included); `--mode particles` runs the 2D particle
//! mode and adds `particles_per_s`.

use crate::boundary::{Boundaries, Side};
use crate::cases;
use crate::config::MAX_CELLS;
use crate::error::{KfvsError, Result};
use crate::flux::FluxName;
use crate::gas::Gas;
use crate::grid::Grid;
use crate::scheme::{LimiterName, Order};
use crate::solver;
use crate::time_loop::{Mesh, RunParams, RunResult};

#[derive(Debug, Clone, Copy)]
pub struct BenchParams {
    pub flux: FluxName,
    pub order: Order,
    pub limiter: LimiterName,
    pub n: usize,
    pub steps: usize,
    pub threads: usize,
    pub repeats: usize,
    /// Particle mode (every cell), or the finite-volume scheme when `None`.
    pub particles: Option<crate::particles::ParticleParams>,
    /// 1 (a lane of `n` cells) or 2 (an `n x n` grid).
    pub dim: usize,
}

/// Largest 2D grid the benchmark accepts, in bytes of the two states (4 GB,
/// the memory a shared two-core machine can give it).
pub const MAX_BYTES_2D: f64 = 4e9;

/// Bytes the two states of an `n x n` run take per interior cell.
pub fn bytes_per_cell_2d(n: usize) -> f64 {
    let stored = ((n + 2 * crate::two_d::grid::GHOSTS) as f64).powi(2);
    2.0 * crate::two_d::grid::BYTES_PER_CELL_STATE as f64 * stored / (n as f64 * n as f64)
}

/// The 2D benchmark: cell-update rates (sorted), steps, and particle-update
/// rates (sorted; empty for the finite-volume scheme).
pub fn run_bench_2d(p: &BenchParams) -> Result<(Vec<f64>, usize, Vec<f64>)> {
    use crate::boundary::Side;
    use crate::two_d::{
        run2d, run_particles2d, Boundaries2d, Grid2d, ParticleParams2d, Primitive2d, State2d,
    };
    let bytes = bytes_per_cell_2d(p.n.max(1)) * (p.n as f64).powi(2);
    if p.n < 2 || bytes > MAX_BYTES_2D {
        return Err(KfvsError::invalid(
            "--n",
            p.n,
            format!(
                "2 ... {} in 2D (n x n cells; n = {} would need {:.2} GB, at most {:.1} GB)",
                (MAX_BYTES_2D / 64.0).sqrt().floor() as usize - 4,
                p.n,
                bytes / 1e9,
                MAX_BYTES_2D / 1e9
            ),
        ));
    }
    check_counts(p)?;
    let gas = Gas::new(1.4);
    let grid = Grid2d::new(p.n, p.n, [-1.0, 1.0], [-1.0, 1.0]);
    // Toro (2009) sec. 17.1.1: r < 0.4: (rho, p) = (1, 1), else (0.125, 0.1).
    let initial = State2d::from_fn(gas, &grid, |x, y| {
        if x * x + y * y < 0.16 {
            Primitive2d::new(1.0, 0.0, 0.0, 1.0)
        } else {
            Primitive2d::new(0.125, 0.0, 0.0, 0.1)
        }
    });
    let params = run_params(p, Boundaries2d::all(Side::Transmissive));
    repeat(p, p.n * p.n, || match &p.particles {
        None => Ok((run2d(gas, grid, initial.clone(), &params)?, None)),
        Some(pp) => {
            let pp2 = ParticleParams2d::from_parts(&params, pp);
            let run = run_particles2d(gas, grid, initial.clone(), &pp2)?;
            Ok((run.result, Some(run.stats.particles_moved)))
        }
    })
}

/// The run parameters of every bench: `p`'s flux, order, limiter, threads
/// and steps, CFL 0.8, no end time.
fn run_params<B>(p: &BenchParams, boundaries: B) -> RunParams<B> {
    RunParams {
        order: p.order,
        limiter: p.limiter,
        threads: p.threads,
        max_steps: Some(p.steps),
        ..RunParams::new(p.flux, 0.8, f64::INFINITY, boundaries)
    }
}

/// `p.repeats` runs of `run` on `cells` cells (the result and, in particle
/// mode, the particles moved): cell-update rates (sorted), steps, and
/// particle-update rates (sorted; empty for the finite-volume scheme). A
/// failed run is an error.
fn repeat<M: Mesh>(
    p: &BenchParams,
    cells: usize,
    run: impl Fn() -> Result<(RunResult<M>, Option<u64>)>,
) -> Result<(Vec<f64>, usize, Vec<f64>)> {
    let mut rates = Vec::with_capacity(p.repeats);
    let mut particle_rates = Vec::new();
    let mut steps = 0;
    for _ in 0..p.repeats {
        let (r, moved) = run()?;
        if let Some(moved) = moved {
            particle_rates.push(moved as f64 / r.wall_seconds);
        }
        if let Some(f) = r.failure {
            return Err(KfvsError::RunFailed(format!("benchmark run failed: {f}")));
        }
        steps = r.steps;
        rates.push((cells * r.steps) as f64 / r.wall_seconds);
    }
    rates.sort_by(f64::total_cmp);
    particle_rates.sort_by(f64::total_cmp);
    Ok((rates, steps, particle_rates))
}

/// The particle part of a bench line (empty for the finite-volume scheme).
fn particle_line(p: &BenchParams, particle_rates: &[f64]) -> String {
    match &p.particles {
        None => String::new(),
        Some(pp) => format!(
            " mode=particles ppc={} sampling={} conserve={} shape={} particles_per_s={:.4e} ns_per_particle={:.2}",
            pp.ppc,
            pp.sampling,
            pp.conserve,
            pp.shape,
            median_of(particle_rates),
            1e9 / median_of(particle_rates)
        ),
    }
}

fn check_counts(p: &BenchParams) -> Result<()> {
    if p.steps < 1 {
        return Err(KfvsError::invalid("--steps", p.steps, "at least 1"));
    }
    if p.threads < 1 || p.threads > 1024 {
        return Err(KfvsError::invalid("--threads", p.threads, "1 ... 1024"));
    }
    if p.repeats < 1 || p.repeats > 1000 {
        return Err(KfvsError::invalid("--repeats", p.repeats, "1 ... 1000"));
    }
    Ok(())
}

/// Run the benchmark: cell-update rates (sorted), steps, and particle-update
/// rates (sorted; empty for the finite-volume scheme).
pub fn run_bench(p: &BenchParams) -> Result<(Vec<f64>, usize, Vec<f64>)> {
    if p.n < 2 || p.n > MAX_CELLS {
        return Err(KfvsError::invalid(
            "--n",
            p.n,
            format!("2 ... {MAX_CELLS} cells"),
        ));
    }
    check_counts(p)?;
    let problem = cases::find("seed").expect("built-in").problem;
    let gas = Gas::new(problem.gamma);
    let grid = Grid::new(p.n, problem.domain[0], problem.domain[1]);
    let initial = problem.initial_cells(&grid);
    let params = run_params(p, Boundaries::both(Side::Transmissive));
    repeat(p, p.n, || match &p.particles {
        None => Ok((solver::run(gas, grid, &initial, &params), None)),
        Some(pp) => {
            let kinds = crate::particles::CellKinds::all(p.n, true);
            let run = crate::particles::run_particles(gas, grid, &initial, &params, pp, &kinds)?;
            Ok((run.result, Some(run.stats.particles_moved)))
        }
    })
}

fn median_of(sorted: &[f64]) -> f64 {
    if sorted.len() % 2 == 1 {
        sorted[sorted.len() / 2]
    } else {
        0.5 * (sorted[sorted.len() / 2 - 1] + sorted[sorted.len() / 2])
    }
}

pub fn run(p: &BenchParams) -> Result<String> {
    match p.dim {
        1 => run_1d(p),
        2 => run_2d(p),
        d => Err(KfvsError::invalid("--dim", d, "1 or 2")),
    }
}

fn run_2d(p: &BenchParams) -> Result<String> {
    let (rates, steps, particle_rates) = run_bench_2d(p)?;
    let median = median_of(&rates);
    Ok(format!(
        "dim=2 flux={} order={} n={} cells={} steps={} threads={} repeats={} cells_per_s={:.4e} min={:.4e} max={:.4e} ns_per_cell={:.2} bytes_per_cell={:.1}",
        p.flux,
        p.order.number(),
        p.n,
        p.n * p.n,
        steps,
        p.threads,
        rates.len(),
        median,
        rates[0],
        rates[rates.len() - 1],
        1e9 / median,
        bytes_per_cell_2d(p.n)
    ) + &particle_line(p, &particle_rates))
}

fn run_1d(p: &BenchParams) -> Result<String> {
    let (rates, steps, particle_rates) = run_bench(p)?;
    let median = median_of(&rates);
    let particles = particle_line(p, &particle_rates);
    Ok(format!(
        "flux={} order={} n={} steps={} threads={} repeats={} cells_per_s={:.4e} min={:.4e} max={:.4e} ns_per_cell={:.2}",
        p.flux,
        p.order.number(),
        p.n,
        steps,
        p.threads,
        rates.len(),
        median,
        rates[0],
        rates[rates.len() - 1],
        1e9 / median
    ) + &particles)
}
