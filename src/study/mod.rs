//! Studies: convergence orders, work-precision, stability maps (1D), and in
//! 2D Quirk's odd-even test and the isentropic vortex's convergence.
//!
//! Each study runs a set of [`Method`]s (flux x order) on [`Scenario`]s (or
//! 2D cases) and writes its rows as CSV, text tables and charts through
//! [`report`]; the command of each study is in its own file, the checks they
//! share in [`command`]. A method that fails is recorded in its row and the
//! study goes on. Progress is reported through a callback (the library prints
//! nothing).
//!
//! One way for every study: [`each`] runs the points in turn and reports
//! progress, [`run_once`] / [`run_particles_once`] run a method on a case,
//! [`timed`] takes the median wall time of repeats, [`fitted_rate`] (via
//! [`ladder_rates`]) fits a rate, and [`observed_orders`] gives the orders
//! between neighbouring grids.

pub mod command;
pub mod order;
pub mod precision;
pub mod quirk;
pub mod report;
pub mod robustness;
pub mod scenario;
pub mod stability;
pub mod vortex2d;

pub use scenario::Scenario;

use crate::analysis::{l1_errors, line_fields, observed_order, L1Errors, Oscillation};
use crate::boundary::Boundaries;
use crate::driver::method_label;
use crate::error::Result;
use crate::flux::FluxName;
use crate::gas::Primitive;
use crate::grid::{Grid, State};
use crate::particles::{run_particles, CellKinds, ParticleParams, ParticleRun};
use crate::scheme::{LimiterName, Order};
use crate::solver;
use crate::time_loop::{Event, Hooks, Mesh, NonPhysical, RunParams, RunResult};

/// A numerical method: flux, order and (at second order) limiter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Method {
    pub flux: FluxName,
    pub order: Order,
    pub limiter: LimiterName,
}

impl Method {
    /// `kaniel`, `kaniel-o2`, ...
    pub fn label(&self) -> String {
        method_label(self.flux, self.order)
    }

    pub fn params(&self, s: &Scenario, cfl: f64) -> RunParams<Boundaries> {
        self.apply(RunParams::new(self.flux, cfl, s.t_end, s.boundaries))
    }

    /// `p` (in 1D or 2D) with the order and limiter of this method.
    pub fn apply<B>(&self, p: RunParams<B>) -> RunParams<B> {
        RunParams {
            order: self.order,
            limiter: self.limiter,
            ..p
        }
    }

    /// The theoretical CFL limit (CFL measured against the flux's own largest
    /// signal speed): 1 at first order, the one-cell condition under which the
    /// kinetic scheme is a positive combination (Perthame 1992; Tang & Xu 1999;
    /// for Maxwell only for the 99.7% of molecules the time step counts) and
    /// Godunov's Courant limit; 1/2 at second order, the limit of Perthame &
    /// Shu (Numer. Math. 73, 1996) for a reconstruction whose face states
    /// average to the cell state, with SSP-RK2 keeping the forward-Euler
    /// limit. Our MUSCL on primitive variables is not such a reconstruction,
    /// so at second order this is the reference line of the map, not a
    /// guarantee (what keeps second order admissible is the first-order flux
    /// correction, [`crate::scheme::correction`], at first order's limit).
    /// At third order 1/12, Zhang & Shu's limit (J. Comput. Phys. 229, 2010)
    /// for fifth-order WENO face values with their positivity limiter (the
    /// Gauss–Lobatto weight 1/12 of the face points); ours limits the face
    /// values only ([`crate::scheme::weno`]), so this too is a reference line.
    pub fn theoretical_cfl(&self) -> f64 {
        match self.order {
            Order::First => 1.0,
            Order::Second => 0.5,
            Order::Third => 1.0 / 12.0,
        }
    }
}

/// Every flux at each order.
pub fn methods(fluxes: &[FluxName], orders: &[Order], limiter: LimiterName) -> Vec<Method> {
    orders
        .iter()
        .flat_map(|&order| {
            fluxes.iter().map(move |&flux| Method {
                flux,
                order,
                limiter,
            })
        })
        .collect()
}

/// A progress callback: `(done, total, what is running)`.
pub type Progress<'a> = &'a (dyn Fn(usize, usize, &str) + Sync);

/// `run` on every item in turn, reporting `what(item)` before each and
/// `done` at the end: the one loop of the studies.
pub fn each<T: Copy, R>(
    items: &[T],
    progress: Progress<'_>,
    what: impl Fn(T) -> String,
    mut run: impl FnMut(T) -> R,
) -> Vec<R> {
    let mut out = Vec::with_capacity(items.len());
    for &item in items {
        progress(out.len(), items.len(), &what(item));
        out.push(run(item));
    }
    progress(items.len(), items.len(), "done");
    out
}

/// `run` on every `(method, n)` of a ladder, method by method ([`each`]).
pub fn each_on_ladder<R>(
    methods: &[Method],
    ladder: &[usize],
    progress: Progress<'_>,
    mut run: impl FnMut(&Method, usize) -> R,
) -> Vec<R> {
    let points: Vec<(&Method, usize)> = methods
        .iter()
        .flat_map(|m| ladder.iter().map(move |&n| (m, n)))
        .collect();
    let what = |(m, n): (&Method, usize)| format!("{} n={n}", m.label());
    each(&points, progress, what, |(m, n)| run(m, n))
}

/// One run of a method on a scenario, with its errors against the exact
/// solution when it is known and the run succeeded.
pub fn run_once(
    s: &Scenario,
    m: &Method,
    n: usize,
    cfl: f64,
) -> (RunResult<Grid>, Option<L1Errors>) {
    let grid = s.grid(n);
    let r = solver::run(s.gas(), grid, &s.initial_cells(&grid), &m.params(s, cfl));
    let errors = errors_if_ok(s, &grid, r.failure.is_none(), || r.primitives());
    (r, errors)
}

/// One run of a method on a scenario with its oscillation indicators
/// ([`Oscillation`]) checked during the run as a scene's run checks them
/// (every [`crate::time_loop::CHECK_EVERY`] steps) and on its last state; the
/// new-extremum indicator is the caller's (it needs the true range).
pub fn run_watched(s: &Scenario, m: &Method, n: usize, cfl: f64) -> (RunResult<Grid>, Oscillation) {
    let (grid, gas) = (s.grid(n), s.gas());
    let mut oscillation = Oscillation::default();
    let mut observe = |e: Event<'_, State>| {
        if let Event::Check { steps, t, state } = e {
            oscillation.check(steps, t, &line_fields(&state.primitives(gas)), &[n]);
        }
        Ok(())
    };
    let initial = s.initial_cells(&grid);
    let hooks = Hooks {
        observer: Some(&mut observe),
        ..Hooks::none()
    };
    let r = solver::run_observed(gas, grid, &initial, &m.params(s, cfl), hooks)
        .expect("an observer that never fails");
    oscillation.check(r.steps, r.t, &line_fields(&r.primitives()), &[n]);
    (r, oscillation)
}

/// One particle run of `m` (at first order: its kinetic splitting) on `s`,
/// every cell a particle cell.
pub fn run_particles_once(
    s: &Scenario,
    m: &Method,
    n: usize,
    cfl: f64,
    particles: &ParticleParams,
) -> Result<ParticleRun> {
    let (grid, params) = (s.grid(n), m.params(s, cfl));
    let (initial, kinds) = (s.initial_cells(&grid), CellKinds::all(n, true));
    run_particles(s.gas(), grid, &initial, &params, particles, &kinds)
}

/// The L1 errors of `cells` against the exact solution of `s`, when it is
/// known and the run did not fail.
pub fn errors_if_ok(
    s: &Scenario,
    grid: &Grid,
    ok: bool,
    cells: impl FnOnce() -> Vec<Primitive>,
) -> Option<L1Errors> {
    let exact = s.exact(grid)?;
    ok.then(|| l1_errors(grid.dx, &cells(), &exact))
}

/// Whether the bad state of a failed 1D run is finite (a density or
/// pressure at or below zero) rather than NaN or infinite.
pub fn finite_failure(f: &NonPhysical<Grid>) -> bool {
    f.rho.is_finite() && f.p.is_finite() && f.velocity.iter().all(|v| v.is_finite())
}

/// `ok`, or `failed: ` and why.
pub fn status(failure: Option<impl std::fmt::Display>) -> String {
    failure.map_or_else(|| "ok".into(), |f| format!("failed: {f}"))
}

/// Run `once` (whose run is `run(result)`), then, if that run reached its
/// end, again up to `repeats(run)` runs in all: the first result and the
/// median wall seconds of the runs that gave one (NaN if none did).
pub fn timed<T, M: Mesh>(
    mut once: impl FnMut() -> Result<T>,
    run: fn(&T) -> &RunResult<M>,
    repeats: impl FnOnce(&RunResult<M>) -> usize,
) -> (Result<T>, f64) {
    let seconds = |r: &Result<T>| Some(run(r.as_ref().ok()?).wall_seconds);
    let first = once();
    let mut times: Vec<f64> = seconds(&first).into_iter().collect();
    let count = match &first {
        Ok(t) if run(t).failure.is_none() => repeats(run(t)),
        _ => 1,
    };
    for _ in 1..count {
        times.extend(seconds(&once()));
    }
    (first, median(times))
}

/// Median of a list (NaN if empty).
pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let k = v.len() / 2;
    match v.len() {
        0 => f64::NAN,
        len if len % 2 == 1 => v[k],
        _ => 0.5 * (v[k - 1] + v[k]),
    }
}

/// Least-squares slope of `log(y)` against `log(x)`: the fitted rate of a
/// power law `y ~ x^rate`.
pub fn fitted_rate(x: &[f64], y: &[f64]) -> f64 {
    let pts: Vec<(f64, f64)> = x
        .iter()
        .zip(y)
        .filter(|(a, b)| **a > 0.0 && **b > 0.0)
        .map(|(a, b)| (a.ln(), b.ln()))
        .collect();
    let mean = |part: fn(&(f64, f64)) -> f64| pts.iter().map(part).sum::<f64>() / pts.len() as f64;
    let (mx, my) = (mean(|p| p.0), mean(|p| p.1));
    let num: f64 = pts.iter().map(|(a, b)| (a - mx) * (b - my)).sum();
    let den: f64 = pts.iter().map(|(a, _)| (a - mx) * (a - mx)).sum();
    num / den
}

/// One point of a convergence ladder: method, cells `n`, and `L1(rho)` if
/// the run succeeded.
pub type LadderPoint<'a> = (&'a str, usize, Option<f64>);

/// The fitted rate of each method over the ladder (None if a run failed).
pub type Rates = Vec<(String, Option<f64>)>;

/// Per point, the observed order against the point before it when that is
/// the same method's coarser grid ([`observed_order`]).
pub fn observed_orders(points: &[LadderPoint<'_>]) -> Vec<Option<f64>> {
    let order = |k: usize| {
        let (m0, n0, e0) = *points.get(k.checked_sub(1)?)?;
        let (m, n, e) = points[k];
        (m0 == m).then_some(())?;
        Some(observed_order(e0?, e?, n0, n))
    };
    (0..points.len()).map(order).collect()
}

/// Per method, in first-seen order: the least-squares rate of `L1(rho)`
/// against `1/n` over its points ([`fitted_rate`]), None if one failed.
pub fn ladder_rates(points: &[LadderPoint<'_>]) -> Rates {
    report::by_key(points, |p| p.0)
        .into_iter()
        .map(|(m, mine)| {
            let n: Vec<f64> = mine.iter().map(|p| p.1 as f64).collect();
            let e: Option<Vec<f64>> = mine.iter().map(|p| p.2).collect();
            (m.to_string(), e.map(|e| -fitted_rate(&n, &e)))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rates_and_medians() {
        let x = [10.0, 100.0, 1000.0];
        let y = [1.0, 0.1, 0.01];
        assert!((fitted_rate(&x, &y) + 1.0).abs() < 1e-12);
        assert_eq!(median(vec![3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(vec![4.0, 1.0, 2.0, 3.0]), 2.5);
    }
}
