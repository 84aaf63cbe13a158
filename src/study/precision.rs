//! `kfvs study precision`: work against precision. Every method on a ladder of
//! grids; each point is the median wall time of the time loop over repeats
//! (setup and output excluded) and the L1 errors against the exact solution.

use super::{median, run_once, Method, Progress, Scenario};

#[derive(Debug, Clone, serde::Serialize)]
pub struct PrecisionRow {
    pub method: String,
    pub flux: String,
    pub order: u8,
    pub limiter: String,
    pub n: usize,
    /// Particles per cell (particle mode only; empty for finite volumes).
    pub ppc: Option<usize>,
    pub steps: usize,
    /// Median wall seconds of the time loop.
    pub seconds: f64,
    pub l1_rho: Option<f64>,
    pub l1_u: Option<f64>,
    pub l1_p: Option<f64>,
    #[serde(rename = "l1_T")]
    pub l1_t: Option<f64>,
    pub status: String,
}

/// How many timed runs a point gets: enough that a point of a few
/// milliseconds is not one noisy sample, few where one run takes long.
pub fn repeats_for(cell_steps: f64, max_repeats: usize) -> usize {
    if cell_steps < 1e6 {
        max_repeats
    } else if cell_steps < 1e7 {
        max_repeats.min(3)
    } else {
        1
    }
}

pub fn run(
    s: &Scenario,
    methods: &[Method],
    ladder: &[usize],
    cfl: f64,
    max_repeats: usize,
    progress: Progress<'_>,
) -> Vec<PrecisionRow> {
    let total = methods.len() * ladder.len();
    let mut rows = Vec::new();
    let mut done = 0;
    for m in methods {
        for &n in ladder {
            progress(done, total, &format!("{} n={n}", m.label()));
            let (first, errors) = run_once(s, m, n, cfl);
            let mut times = vec![first.wall_seconds];
            let repeats = repeats_for((n * first.steps) as f64, max_repeats);
            if first.failure.is_none() {
                for _ in 1..repeats {
                    times.push(run_once(s, m, n, cfl).0.wall_seconds);
                }
            }
            done += 1;
            rows.push(PrecisionRow {
                method: m.label(),
                flux: m.flux.to_string(),
                order: m.order.number(),
                limiter: if m.order == crate::scheme::Order::Second {
                    m.limiter.to_string()
                } else {
                    String::new()
                },
                n,
                ppc: None,
                steps: first.steps,
                seconds: median(times),
                l1_rho: errors.map(|e| e.rho),
                l1_u: errors.map(|e| e.u),
                l1_p: errors.map(|e| e.p),
                l1_t: errors.map(|e| e.t),
                status: match first.failure {
                    None => "ok".into(),
                    Some(f) => format!("failed: {f}"),
                },
            });
        }
    }
    progress(total, total, "done");
    rows
}

/// The particle mode of each first-order kinetic method, `optimal` sampling
/// with `--conserve` and point particles (the defaults but for the sampling),
/// at each `ppc`, on the grids of `ladder` up to `max_n` (particle runs cost
/// `ppc` times more per cell).
/// Particle runs of the precision study: `ppc` values and the largest grid.
#[derive(Debug, Clone)]
pub struct ParticleLadder {
    pub ppcs: Vec<usize>,
    pub max_n: usize,
}

pub fn run_particles(
    s: &Scenario,
    methods: &[Method],
    ladder: &[usize],
    particles: &ParticleLadder,
    cfl: f64,
    max_repeats: usize,
    progress: Progress<'_>,
) -> Vec<PrecisionRow> {
    let (ppcs, max_n) = (&particles.ppcs, particles.max_n);
    use crate::particles::{self, CellKinds, ParticleParams, Sampling, Shape};
    let kinetic: Vec<&Method> = methods
        .iter()
        .filter(|m| m.flux.is_kinetic() && m.order == crate::scheme::Order::First)
        .collect();
    let grids: Vec<usize> = ladder.iter().copied().filter(|&n| n <= max_n).collect();
    let total = kinetic.len() * ppcs.len() * grids.len();
    let mut rows = Vec::new();
    let mut done = 0;
    for m in kinetic {
        for &ppc in ppcs.iter() {
            let pp = ParticleParams {
                ppc,
                sampling: Sampling::Optimal,
                seed: particles::DEFAULT_SEED,
                conserve: true,
                shape: Shape::Point,
            };
            for &n in &grids {
                progress(
                    done,
                    total,
                    &format!("{}-particles ppc={ppc} n={n}", m.flux),
                );
                let grid = s.grid(n);
                let initial = s.initial_cells(&grid);
                let kinds = CellKinds::all(n, true);
                let params = m.params(s, cfl);
                let once =
                    || particles::run_particles(s.gas(), grid, &initial, &params, &pp, &kinds);
                let mut row = PrecisionRow {
                    method: format!("{}-particles", m.flux),
                    flux: m.flux.to_string(),
                    order: 1,
                    limiter: String::new(),
                    n,
                    ppc: Some(ppc),
                    steps: 0,
                    seconds: f64::NAN,
                    l1_rho: None,
                    l1_u: None,
                    l1_p: None,
                    l1_t: None,
                    status: "ok".into(),
                };
                match once() {
                    Ok(first) => {
                        row.steps = first.result.steps;
                        let mut times = vec![first.result.wall_seconds];
                        let repeats =
                            repeats_for((n * ppc * first.result.steps) as f64, max_repeats);
                        for _ in 1..repeats {
                            if let Ok(r) = once() {
                                times.push(r.result.wall_seconds);
                            }
                        }
                        row.seconds = median(times);
                        match (&first.result.failure, s.exact(&grid)) {
                            (None, Some(exact)) => {
                                let e = crate::analysis::l1_errors(
                                    grid.dx,
                                    &first.primitives(),
                                    &exact,
                                );
                                (row.l1_rho, row.l1_u, row.l1_p, row.l1_t) =
                                    (Some(e.rho), Some(e.u), Some(e.p), Some(e.t));
                            }
                            (Some(f), _) => row.status = format!("failed: {f}"),
                            _ => {}
                        }
                    }
                    Err(e) => row.status = format!("failed: {e}"),
                }
                done += 1;
                rows.push(row);
            }
        }
    }
    progress(total, total, "done");
    rows
}

/// The cheapest method reaching an L1(rho) of at most `target`: the
/// smallest time among rows at or below the target (for the README's claims,
/// checked against the CSV by a test).
pub fn cheapest_at(rows: &[PrecisionRow], target: f64) -> Option<&PrecisionRow> {
    rows.iter()
        .filter(|r| r.l1_rho.is_some_and(|e| e <= target))
        .min_by(|a, b| a.seconds.total_cmp(&b.seconds))
}
