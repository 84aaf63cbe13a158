//! `kfvs study precision`: work against precision. Every method on a ladder of
//! grids; each point is the median wall time of the time loop over repeats
//! (setup and output excluded) and the L1 errors against the exact solution.

use std::path::Path;

use super::command::{check_repeats, exact_case, Common};
use super::report::{aligned, by_key, draw_charts, write_csv, Chart, SECONDS};
use super::{each, each_on_ladder, errors_if_ok, run_once, run_particles_once, status, timed};
use super::{Method, Progress, Scenario};
use crate::error::Result;
use crate::grid::Grid;
use crate::output::prepare_dir;
use crate::particles::{self, ParticleParams, Sampling, Shape};
use crate::scheme::Order;
use crate::time_loop::RunResult;

#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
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

/// One point: `m` on `n` cells, with finite volumes, or in particle mode
/// with `ppc` particles per cell (`optimal` sampling with `--conserve` and
/// point particles: the defaults but for the sampling).
fn point(
    s: &Scenario,
    (m, n, ppc): (&Method, usize, Option<usize>),
    cfl: f64,
    max_repeats: usize,
) -> PrecisionRow {
    let once = || match ppc {
        None => Ok(run_once(s, m, n, cfl)),
        Some(ppc) => {
            let pp = ParticleParams {
                ppc,
                sampling: Sampling::Optimal,
                seed: particles::DEFAULT_SEED,
                conserve: true,
                shape: Shape::Point,
            };
            run_particles_once(s, m, n, cfl, &pp).map(|r| {
                let ok = r.result.failure.is_none();
                let errors = errors_if_ok(s, &s.grid(n), ok, || r.primitives());
                (r.result, errors)
            })
        }
    };
    // Particle runs cost `ppc` times more per cell and step.
    let cell_steps = |r: &RunResult<Grid>| (n * ppc.unwrap_or(1) * r.steps) as f64;
    let repeats = |r: &RunResult<Grid>| repeats_for(cell_steps(r), max_repeats);
    let (first, seconds) = timed(once, |(r, _)| r, repeats);
    let (steps, errors, status) = match first {
        Ok((r, errors)) => (r.steps, errors, status(r.failure)),
        Err(e) => (0, None, status(Some(e))),
    };
    let method = ppc.map_or_else(|| m.label(), |_| format!("{}-particles", m.flux));
    let limiter = (m.order == Order::Second).then(|| m.limiter.to_string());
    PrecisionRow {
        method,
        flux: m.flux.to_string(),
        order: m.order.number(),
        limiter: limiter.unwrap_or_default(),
        n,
        ppc,
        steps,
        seconds,
        l1_rho: errors.map(|e| e.rho),
        l1_u: errors.map(|e| e.u),
        l1_p: errors.map(|e| e.p),
        l1_t: errors.map(|e| e.t),
        status,
    }
}

/// Every method on every grid of `ladder`, then the particle mode of each
/// first-order kinetic method at each of `ppcs` on the grids up to `max_n`
/// (particle runs cost `ppc` times more per cell).
pub fn run(
    s: &Scenario,
    methods: &[Method],
    ladder: &[usize],
    (ppcs, max_n): (&[usize], usize),
    cfl: f64,
    max_repeats: usize,
    progress: Progress<'_>,
) -> Vec<PrecisionRow> {
    let run = |m: &Method, n, ppc| point(s, (m, n, ppc), cfl, max_repeats);
    let mut rows = each_on_ladder(methods, ladder, progress, |m, n| run(m, n, None));
    let mut with_particles = Vec::new();
    let kinetic = |m: &&Method| m.flux.is_kinetic() && m.order == Order::First;
    for m in methods.iter().filter(kinetic) {
        for &ppc in ppcs {
            let grids = ladder.iter().filter(|&&n| n <= max_n);
            with_particles.extend(grids.map(|&n| (m, n, ppc)));
        }
    }
    let what =
        |(m, n, ppc): (&Method, usize, usize)| format!("{}-particles ppc={ppc} n={n}", m.flux);
    let particle_rows = each(&with_particles, progress, what, |(m, n, ppc)| {
        run(m, n, Some(ppc))
    });
    rows.extend(particle_rows);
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

/// `precision.png` (L1(rho) against seconds) and `precision-n.png` (against n),
/// one line per method and particle count, log-log, with reference slopes 1
/// and 2 and a tick at each n of the `ladder` against n; failed points are
/// left out.
pub fn figures(
    dir: &Path,
    s: &Scenario,
    (ladder, cfl): (&[usize], f64),
    rows: &[PrecisionRow],
) -> Result<()> {
    let case = &s.name;
    let lines = by_key(rows, |r| match r.ppc {
        Some(p) => format!("{} ppc={p}", r.method),
        None => r.method.clone(),
    });
    let title = |against| format!("work-precision, {case}: L1(rho) against {against}");
    let y = "L1 error of density";
    let (by_time, by_n) = (title("time"), title("n"));
    let (time, n) = ((SECONDS, y), ("cells n", y));
    let ticks: Vec<f64> = ladder.iter().map(|&n| n as f64).collect();
    let charts: [Chart<PrecisionRow>; 2] = [
        (
            "precision.png",
            by_time,
            time,
            |r| (r.seconds, r.l1_rho),
            (&[], &[]),
        ),
        (
            "precision-n.png",
            by_n,
            n,
            |r| (r.n as f64, r.l1_rho),
            (&[1.0, 2.0], &ticks),
        ),
    ];
    let (t, gamma) = (s.t_end, s.gamma);
    let subtitle = format!("t_end = {t}, n = {ladder:?}, CFL = {cfl}, gamma = {gamma}");
    draw_charts(dir, &subtitle, (true, true), &lines, &charts)
}

/// `kfvs study precision`: validate, run (with the particle lines of `ppcs`
/// up to `max_n` cells, [`run`]), write `precision.csv` and the figures,
/// return the table and the cheapest method to three errors.
pub fn precision_study(
    common: &Common,
    case: &str,
    ladder: &[usize],
    cfl: f64,
    repeats: usize,
    (ppcs, max_n): (&[usize], usize),
    progress: Progress<'_>,
) -> Result<String> {
    let s = exact_case(case, ladder, cfl, "precision", || check_repeats(repeats))?;
    for &ppc in ppcs {
        particles::check_ppc("--ppc", ppc, max_n, 1)?;
    }
    prepare_dir(&common.out)?;
    let methods = common.methods();
    let particles = (ppcs, max_n);
    let rows = run(&s, &methods, ladder, particles, cfl, repeats, progress);
    write_csv(&common.out.join("precision.csv"), &rows)?;
    figures(&common.out, &s, (ladder, cfl), &rows)?;
    let widths = [-30, 6, 6, 12, 12, 0];
    let header = ["method", "n", "ppc", "seconds", "L1_rho", "status"];
    let mut text = format!("work-precision, {case}, cfl {cfl}\n") + &aligned(&widths, header);
    for r in &rows {
        let ppc = r.ppc.map(|p| p.to_string()).unwrap_or_default();
        let l1 = r.l1_rho.map_or("-".into(), |e| format!("{e:.4e}"));
        let (n, seconds) = (r.n.to_string(), format!("{:.4e}", r.seconds));
        text += &aligned(&widths, [&r.method, &n, &ppc, &seconds, &l1, &r.status]);
    }
    for target in [1e-2, 3e-3, 1e-3] {
        let found = cheapest_at(&rows, target);
        let found = found.map(|r| format!("{} at n = {} ({:.3e} s)", r.method, r.n, r.seconds));
        let found = found.unwrap_or_else(|| "none on this ladder".into());
        text += &format!("cheapest to L1(rho) <= {target:e}: {found}\n");
    }
    Ok(text + &format!("wrote {}\n", common.out.display()))
}
