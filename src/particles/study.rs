//! The particle-noise study: how far the particle result lies from the
//! finite-volume result of the same flux on the seed case, as a function of
//! `ppc`, sampling and `--conserve`, with fitted rates.
//!
//! Distance: `L1(rho) = sum_j dx |rho_j^particles - rho_j^fv|` at `t_end` on the
//! seed case (gamma 3, (2,0,4)|(1,0,1), n cells, CFL 0.8, transmissive), the mean
//! over `seeds` seeds. Rate: the least-squares slope of `ln L1` against `ln ppc`
//! (so `-0.5` is Monte Carlo's `ppc^-1/2`). Repeat with
//! `kfvs study particles`, or for every table of README.md
//! `cargo test --release -- --ignored particle_noise_table --nocapture`.

use crate::analysis::l1_errors;
use crate::error::Result;
use crate::flux::FluxName;
use crate::gas::{Gas, Primitive};
use crate::grid::Grid;
use crate::particles::{ParticleParams, Sampling, Shape};
use crate::scheme::{LimiterName, Order};
use crate::study::{fitted_rate, run_once, run_particles_once, scenario, Method, Scenario};

/// One point of the study.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct NoisePoint {
    pub flux: FluxName,
    pub sampling: Sampling,
    pub conserve: bool,
    pub ppc: usize,
    /// Mean over the seeds of `L1(rho)` between particle and finite-volume results.
    pub to_fv: f64,
    /// Mean over the seeds of the particle result's `L1(rho)` against the exact solution.
    pub to_exact: f64,
}

/// The finite-volume and exact references of the seed case on `n` cells.
pub struct SeedReference {
    pub grid: Grid,
    pub gas: Gas,
    /// The finite-volume result.
    pub fv: Vec<Primitive>,
    pub fv_to_exact: f64,
    exact: Vec<Primitive>,
    seed: Scenario,
    method: Method,
    cfl: f64,
}

impl SeedReference {
    pub fn new(flux: FluxName, n: usize, cfl: f64) -> Self {
        let seed = scenario::find("seed").expect("built-in");
        let method = Method {
            flux,
            order: Order::First,
            limiter: LimiterName::VanLeer,
        };
        let grid = seed.grid(n);
        let exact = seed.exact(&grid).expect("seed case is solvable");
        let fv = run_once(&seed, &method, n, cfl).0.primitives();
        Self {
            grid,
            gas: seed.gas(),
            fv_to_exact: l1_errors(grid.dx, &fv, &exact).rho,
            fv,
            exact,
            seed,
            method,
            cfl,
        }
    }

    /// `(L1(rho) to finite volume, L1(rho) to exact)` of one particle run.
    pub fn particle_distance(&self, particles: &ParticleParams) -> Result<(f64, f64)> {
        let (seed, n) = (&self.seed, self.grid.n);
        let cells = run_particles_once(seed, &self.method, n, self.cfl, particles)?.primitives();
        let l1 = |reference: &[Primitive]| l1_errors(self.grid.dx, &cells, reference).rho;
        Ok((l1(&self.fv), l1(&self.exact)))
    }
}

/// Every combination of `samplings x conserve x ppcs` for one flux, the mean over
/// `seeds` seeds (1, 2, ...).
pub fn noise_study(
    flux: FluxName,
    n: usize,
    ppcs: &[usize],
    samplings: &[Sampling],
    shape: Shape,
    seeds: u64,
) -> Result<(SeedReference, Vec<NoisePoint>)> {
    let reference = SeedReference::new(flux, n, 0.8);
    let mut points = Vec::new();
    for &sampling in samplings {
        for conserve in [true, false] {
            for &ppc in ppcs {
                let (mut to_fv, mut to_exact) = (0.0, 0.0);
                for seed in 1..=seeds {
                    let p = ParticleParams {
                        ppc,
                        sampling,
                        seed,
                        conserve,
                        shape,
                    };
                    let (a, b) = reference.particle_distance(&p)?;
                    to_fv += a;
                    to_exact += b;
                }
                points.push(NoisePoint {
                    flux,
                    sampling,
                    conserve,
                    ppc,
                    to_fv: to_fv / seeds as f64,
                    to_exact: to_exact / seeds as f64,
                });
            }
        }
    }
    Ok((reference, points))
}

/// The study as a markdown table: one row per (sampling, conserve), one
/// column per ppc, and the fitted rate.
pub fn markdown(reference: &SeedReference, points: &[NoisePoint]) -> String {
    let mut ppcs: Vec<usize> = points.iter().map(|p| p.ppc).collect();
    ppcs.sort();
    ppcs.dedup();
    let columns: String = ppcs.iter().map(|p| format!(" ppc = {p} |")).collect();
    let rule = "---|".repeat(ppcs.len());
    let mut s = format!("| sampling | conserve |{columns} rate |\n|---|---|{rule}---|\n");
    let mut rows: Vec<(Sampling, bool)> = points.iter().map(|p| (p.sampling, p.conserve)).collect();
    rows.dedup();
    for (sampling, conserve) in rows {
        let row: Vec<&NoisePoint> = points
            .iter()
            .filter(|p| p.sampling == sampling && p.conserve == conserve)
            .collect();
        s += &format!("| {sampling} | {conserve} |");
        for p in &row {
            s += &format!(" {:.2e} |", p.to_fv);
        }
        let x: Vec<f64> = row.iter().map(|p| p.ppc as f64).collect();
        let y: Vec<f64> = row.iter().map(|p| p.to_fv).collect();
        s += &format!(" {:.2} |\n", fitted_rate(&x, &y));
    }
    s += &format!(
        "\n(finite-volume {} L1(rho) against the exact solution: {:.4e})\n",
        reference.method.flux, reference.fv_to_exact
    );
    s
}

/// The particle runs' own `L1(rho)` against the exact solution, per row.
pub fn markdown_to_exact(points: &[NoisePoint]) -> String {
    let mut s =
        String::from("| sampling | conserve | ppc | L1(rho) to exact |\n|---|---|---|---|\n");
    for p in points {
        s += &format!(
            "| {} | {} | {} | {:.4e} |\n",
            p.sampling, p.conserve, p.ppc, p.to_exact
        );
    }
    s
}
