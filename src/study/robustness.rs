//! The robustness study: random Riemann problems of the kinds where schemes
//! fail, every method on each, and what became of the runs.
//!
//! A problem of `count` is drawn from a seeded stream (the same `seed` gives
//! the same problems on every machine): `gamma` uniform in [1.1, 3], each
//! side's density and pressure log-uniform in [1e-3, 1e3], velocities by
//! [`Category`], on [0, 1] with the diaphragm at 0.5, `n` cells, periodic
//! ends (so the seam at 0 = 1 is a second Riemann problem, the mirror of the
//! first), at the CFL number given (0.8 by default), until `t_end = 0.3
//! / s` where `s` bounds the physical signal speeds (`max(|u| + c)` of the two
//! sides plus `(gamma + 1)/2` times the closing speed `max(0, u_L - u_R)`, an
//! upper bound of the shock speeds of a collision).
//!
//! A run is `ok`, `stopped` (a non-physical state with finite values),
//! `nan` (a non-finite one) or `conservation` (it ended but a total changed:
//! a periodic run must keep `sum U dx` to round-off; tolerance `1e-10` of
//! the total's scale `(|U_L| + |U_R|)/2`, far above the `~1e-14` of a sum of
//! `n` cells over a hundred steps).

use clap::ValueEnum;

use super::command::{check_cfl, within, Common};
use super::report::{aligned, name, write_csv};
use super::{finite_failure, Method, Progress};
use crate::boundary::{Boundaries, Side};
use crate::error::Result;
use crate::gas::{Gas, Primitive};
use crate::grid::{Grid, State};
use crate::output::prepare_dir;
use crate::particles::sampling::cell_stream;
use crate::scheme::LimiterName;
use crate::solver;
use crate::time_loop::{NonPhysical, RunParams};

/// The kinds of random problems (named as in CSV, [`super::report::name`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, serde::Serialize, ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Category {
    /// Two rarefactions that open a vacuum: `u_R - u_L` from 1 to 1.5 times
    /// the critical `2 (c_L + c_R) / (gamma - 1)`.
    Vacuum,
    /// Two rarefactions close to it: 0.8 to 1 times the critical speed.
    NearVacuum,
    /// Colliding gases, closing speed up to 5 times the larger sound speed,
    /// with the density and pressure ratios of the draw (up to 10^6).
    StrongShock,
    /// Velocities uniform in [-5 c, 5 c] on each side (`c` its sound speed).
    Generic,
}

/// One random problem.
#[derive(Debug, Clone, Copy)]
pub struct Problem {
    pub category: Category,
    pub gamma: f64,
    pub left: Primitive,
    pub right: Primitive,
    pub t_end: f64,
}

/// The `index`-th problem of the stream `seed` (categories in turn).
pub fn problem(seed: u64, index: usize) -> Problem {
    let mut rng = cell_stream(seed, 0, index as i64);
    let all = Category::value_variants();
    let category = all[index % all.len()];
    let gamma = 1.1 + 1.9 * rng.unit();
    let log_uniform = |u: f64| 10f64.powf(-3.0 + 6.0 * u);
    let (rho_l, p_l) = (log_uniform(rng.unit()), log_uniform(rng.unit()));
    let (rho_r, p_r) = (log_uniform(rng.unit()), log_uniform(rng.unit()));
    let (c_l, c_r) = ((gamma * p_l / rho_l).sqrt(), (gamma * p_r / rho_r).sqrt());
    let critical = 2.0 * (c_l + c_r) / (gamma - 1.0);
    let (u_l, u_r) = match category {
        Category::Vacuum | Category::NearVacuum => {
            let factor = match category {
                Category::Vacuum => 1.0 + 0.5 * rng.unit(),
                _ => 0.8 + 0.2 * rng.unit(),
            };
            let opening = factor * critical;
            let centre = (rng.unit() - 0.5) * c_l.max(c_r);
            (centre - 0.5 * opening, centre + 0.5 * opening)
        }
        Category::StrongShock => {
            let closing = 5.0 * c_l.max(c_r) * rng.unit();
            let centre = (rng.unit() - 0.5) * c_l.max(c_r);
            (centre + 0.5 * closing, centre - 0.5 * closing)
        }
        Category::Generic => (
            5.0 * c_l * (2.0 * rng.unit() - 1.0),
            5.0 * c_r * (2.0 * rng.unit() - 1.0),
        ),
    };
    let closing = (u_l - u_r).max(0.0);
    let speed = (u_l.abs() + c_l).max(u_r.abs() + c_r) + 0.5 * (gamma + 1.0) * closing;
    Problem {
        category,
        gamma,
        left: Primitive::new(rho_l, u_l, p_l),
        right: Primitive::new(rho_r, u_r, p_r),
        t_end: 0.3 / speed,
    }
}

/// What became of one run (named as in CSV, [`super::report::name`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, serde::Serialize, ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Outcome {
    Ok,
    Stopped,
    Nan,
    Conservation,
}

/// Run `m` on `problem` with `n` cells at CFL `cfl`: the outcome, for a
/// stopped run where it stopped, and the steps it took again.
pub fn run_one(
    problem: &Problem,
    m: &Method,
    n: usize,
    cfl: f64,
) -> (Outcome, Option<NonPhysical<Grid>>, u64) {
    let gas = Gas::new(problem.gamma);
    let grid = Grid::new(n, 0.0, 1.0);
    let side = |i| match grid.x(i) < 0.5 {
        true => problem.left,
        false => problem.right,
    };
    let initial: Vec<Primitive> = (0..n).map(side).collect();
    let boundaries = Boundaries::both(Side::Periodic);
    let params = m.apply(RunParams::new(m.flux, cfl, problem.t_end, boundaries));
    let result = solver::run(gas, grid, &initial, &params);
    if let Some(f) = &result.failure {
        let outcome = match finite_failure(f) {
            true => Outcome::Stopped,
            false => Outcome::Nan,
        };
        return (outcome, Some(*f), result.retaken_steps);
    }
    let start = State::from_primitive(gas, &initial).totals(grid.dx);
    let end = result.state.totals(grid.dx);
    let (ul, ur) = (gas.conserved(&problem.left), gas.conserved(&problem.right));
    let balance = [
        (end.rho - start.rho, ul.rho + ur.rho),
        (end.mom - start.mom, ul.mom.abs() + ur.mom.abs()),
        (end.e_total - start.e_total, ul.e_total + ur.e_total),
    ];
    let conserved = balance
        .iter()
        .all(|&(change, scale)| change.abs() <= 1e-10 * 0.5 * scale);
    let outcome = match conserved {
        true => Outcome::Ok,
        false => Outcome::Conservation,
    };
    (outcome, None, result.retaken_steps)
}

/// Counts of outcomes per method and category ([`Tally::of`] the [`records`]).
#[derive(Debug, Clone, Default)]
pub struct Tally {
    /// `(method label, category, outcome) -> count`, sorted.
    pub counts: std::collections::BTreeMap<(String, Category, Outcome), usize>,
}

impl Tally {
    pub fn of(records: &[Record]) -> Tally {
        let mut tally = Tally::default();
        for r in records {
            let key = (r.method.clone(), r.category, r.outcome);
            *tally.counts.entry(key).or_default() += 1;
        }
        tally
    }

    pub fn count(&self, method: &str, category: Category, outcome: Outcome) -> usize {
        let key = (method.to_string(), category, outcome);
        self.counts.get(&key).copied().unwrap_or(0)
    }
}

/// One run of the study: the problem, the method and what became of it.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Record {
    pub problem: usize,
    pub category: Category,
    pub gamma: f64,
    pub rho_left: f64,
    pub u_left: f64,
    pub p_left: f64,
    pub rho_right: f64,
    pub u_right: f64,
    pub p_right: f64,
    pub t_end: f64,
    pub method: String,
    pub outcome: Outcome,
    /// A stopped run: the step that produced the bad state and its cell.
    pub fail_step: Option<usize>,
    pub fail_cell: Option<usize>,
    /// Steps taken again with a shorter time step (the time loop's retry).
    pub retaken_steps: u64,
}

impl Record {
    /// The `kfvs riemann` command that repeats this run (the study's `n`,
    /// CFL and limiter, periodic ends).
    pub fn command(&self, n: usize, cfl: f64, limiter: LimiterName) -> String {
        let (flux, order) = match self.method.strip_suffix("-o2") {
            Some(flux) => (flux, 2),
            None => (self.method.as_str(), 1),
        };
        format!(
            "kfvs riemann --left={:e},{:e},{:e} --right={:e},{:e},{:e} --gamma {:e} --t-end {:e} --n {n} --cfl {cfl} --boundary periodic --flux {flux} --order {order} --limiter {}",
            self.rho_left, self.u_left, self.p_left, self.rho_right, self.u_right, self.p_right,
            self.gamma, self.t_end, limiter.as_str()
        )
    }
}

/// Run every method of `methods` on problems `0..count` of stream `seed`,
/// `n` cells, CFL `cfl`; `progress(done, total)` after each problem. The
/// records problem by problem, methods in their order.
pub fn records(
    methods: &[Method],
    (count, seed): (usize, u64),
    n: usize,
    cfl: f64,
    mut progress: impl FnMut(usize, usize),
) -> Vec<Record> {
    let mut records = Vec::with_capacity(count * methods.len());
    for index in 0..count {
        let p = problem(seed, index);
        for m in methods {
            let (outcome, failure, retaken_steps) = run_one(&p, m, n, cfl);
            records.push(Record {
                problem: index,
                category: p.category,
                gamma: p.gamma,
                rho_left: p.left.rho,
                u_left: p.left.u,
                p_left: p.left.p,
                rho_right: p.right.rho,
                u_right: p.right.u,
                p_right: p.right.p,
                t_end: p.t_end,
                method: m.label(),
                outcome,
                fail_step: failure.map(|f| f.step),
                fail_cell: failure.map(|f| f.cell[0]),
                retaken_steps,
            });
        }
        progress(index + 1, count);
    }
    records
}

/// A row of `robustness-counts.csv`: one method on one category.
#[derive(Debug, Clone, serde::Serialize)]
struct CountRow {
    method: String,
    category: Category,
    ok: usize,
    stopped: usize,
    nan: usize,
    conservation: usize,
}

/// The most problems a study takes.
pub const MAX_COUNT: usize = 1_000_000;
/// The failed runs whose command the study prints.
const SHOWN_FAILURES: usize = 10;

/// `kfvs study robustness`: validate, run `count` problems of stream `seed`
/// with every method of `common` on `n` cells at CFL `cfl`, write
/// `robustness.csv` (every run, with the problem) and
/// `robustness-counts.csv` (the table), and return the table (method x
/// category: ok / stopped / nan / conservation) with the commands that repeat
/// the first failed runs.
pub fn robustness_study(
    common: &Common,
    (count, seed): (usize, u64),
    n: usize,
    cfl: f64,
    progress: Progress<'_>,
) -> Result<String> {
    within("--count", count, (1, MAX_COUNT), " problems")?;
    within("--n", n, (4, 100_000), " cells")?;
    check_cfl(cfl)?;
    let methods = common.methods();
    prepare_dir(&common.out)?;
    let what = format!("{count} problems x {} methods", methods.len());
    let (limiter, report) = (common.limiter, |done, total| progress(done, total, &what));
    let records = records(&methods, (count, seed), n, cfl, report);
    write_csv(&common.out.join("robustness.csv"), &records)?;
    let tally = Tally::of(&records);
    let mut rows = Vec::new();
    for m in &methods {
        for &category in Category::value_variants() {
            let count = |outcome| tally.count(&m.label(), category, outcome);
            rows.push(CountRow {
                method: m.label(),
                category,
                ok: count(Outcome::Ok),
                stopped: count(Outcome::Stopped),
                nan: count(Outcome::Nan),
                conservation: count(Outcome::Conservation),
            });
        }
    }
    write_csv(&common.out.join("robustness-counts.csv"), &rows)?;
    let widths = [-24, -13, 8, 8, 8, 13];
    let mut text = format!(
        "robustness: {count} random Riemann problems (seed {seed}), n = {n}, CFL {cfl}, limiter {}\n",
        limiter.as_str()
    ) + &aligned(&widths, ["method", "category", "ok", "stopped", "nan", "conservation"]);
    for r in &rows {
        let counts = [r.ok, r.stopped, r.nan, r.conservation].map(|k| k.to_string());
        let first = [r.method.clone(), name(r.category)];
        text += &aligned(&widths, first.into_iter().chain(counts));
    }
    let failed: Vec<&Record> = records
        .iter()
        .filter(|r| r.outcome != Outcome::Ok)
        .collect();
    text += &format!("{} of {} runs not ok\n", failed.len(), records.len());
    for r in failed.iter().take(SHOWN_FAILURES) {
        let (outcome, category) = (name(r.outcome), name(r.category));
        let command = r.command(n, cfl, limiter);
        text += &format!("  {outcome} ({category}): {command}\n");
    }
    Ok(text)
}
