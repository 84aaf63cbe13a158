//! `kfvs bench`: fixed steps of the seed case, no output, cell updates per second.
//!
//! Each repeat runs `steps` steps of the seed problem (gamma = 3,
//! (2,0,4)|(1,0,1)) on `n` cells at CFL 0.8, timing the time loop only (setup
//! and allocation excluded). `cells_per_s = n * steps / seconds`, the median of
//! the repeats; min and max are printed too.

use crate::boundary::{Boundaries, Boundary};
use crate::cases;
use crate::config::MAX_CELLS;
use crate::error::{KfvsError, Result};
use crate::flux::FluxName;
use crate::gas::Gas;
use crate::grid::Grid;
use crate::scheme::{LimiterName, Order};
use crate::solver::{self, RunParams};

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
    if p.steps < 1 {
        return Err(KfvsError::invalid("--steps", p.steps, "at least 1"));
    }
    if p.threads < 1 || p.threads > 1024 {
        return Err(KfvsError::invalid("--threads", p.threads, "1 ... 1024"));
    }
    if p.repeats < 1 || p.repeats > 1000 {
        return Err(KfvsError::invalid("--repeats", p.repeats, "1 ... 1000"));
    }
    let problem = cases::find("seed").expect("built-in").problem;
    let gas = Gas::new(problem.gamma);
    let grid = Grid::new(p.n, problem.domain[0], problem.domain[1]);
    let initial = problem.initial_cells(&grid);
    let params = RunParams {
        order: p.order,
        limiter: p.limiter,
        threads: p.threads,
        max_steps: Some(p.steps),
        ..RunParams::new(
            p.flux,
            0.8,
            f64::INFINITY,
            Boundaries::both(Boundary::Transmissive),
        )
    };
    let mut rates = Vec::with_capacity(p.repeats);
    let mut particle_rates = Vec::new();
    let mut steps = 0;
    for _ in 0..p.repeats {
        let r = match &p.particles {
            None => solver::run(gas, grid, &initial, &params),
            Some(pp) => {
                let kinds = crate::particles::CellKinds::all(p.n, true);
                let run =
                    crate::particles::run_particles(gas, grid, &initial, &params, pp, &kinds)?;
                particle_rates.push(run.stats.particles_moved as f64 / run.result.wall_seconds);
                run.result
            }
        };
        if let Some(f) = r.failure {
            return Err(KfvsError::RunFailed(format!("benchmark run failed: {f}")));
        }
        steps = r.steps;
        rates.push((p.n * r.steps) as f64 / r.wall_seconds);
    }
    rates.sort_by(f64::total_cmp);
    particle_rates.sort_by(f64::total_cmp);
    Ok((rates, steps, particle_rates))
}

fn median_of(sorted: &[f64]) -> f64 {
    if sorted.len() % 2 == 1 {
        sorted[sorted.len() / 2]
    } else {
        0.5 * (sorted[sorted.len() / 2 - 1] + sorted[sorted.len() / 2])
    }
}

pub fn run(p: &BenchParams) -> Result<String> {
    let (rates, steps, particle_rates) = run_bench(p)?;
    let median = median_of(&rates);
    let particles = match &p.particles {
        None => String::new(),
        Some(pp) => format!(
            " mode=particles ppc={} sampling={} conserve={} shape={} particles_per_s={:.4e} ns_per_particle={:.2}",
            pp.ppc,
            pp.sampling,
            pp.conserve,
            pp.shape,
            median_of(&particle_rates),
            1e9 / median_of(&particle_rates)
        ),
    };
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
