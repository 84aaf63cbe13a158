//! Studies: convergence orders, work-precision, stability maps (1D), and in
//! 2D Quirk's odd-even test and the isentropic vortex's convergence.
//!
//! Each study runs a set of [`Method`]s (flux x order) on [`Scenario`]s and
//! returns rows that the command line writes as CSV and figures. A method that
//! fails is recorded in its row and the study goes on. Progress is reported
//! through a callback (the library prints nothing).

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

use crate::analysis::{l1_errors, L1Errors};
use crate::boundary::Boundaries;
use crate::driver::method_label;
use crate::flux::FluxName;
use crate::grid::Grid;
use crate::scheme::{LimiterName, Order};
use crate::solver;
use crate::time_loop::{RunParams, RunResult};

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
        RunParams {
            order: self.order,
            limiter: self.limiter,
            ..RunParams::new(self.flux, cfl, s.t_end, s.boundaries)
        }
    }

    /// The theoretical CFL limit (CFL measured against the flux's own largest
    /// signal speed): 1 at first order, the one-cell condition under which the
    /// kinetic scheme is a positive combination (Perthame 1992; Tang & Xu 1999;
    /// for Maxwell only for the 99.7% of molecules the time step counts) and
    /// Godunov's Courant limit; 1/2 at second order, where the limited face
    /// values average to the cell value with weights 1/2 (Perthame & Shu,
    /// Numer. Math. 73, 1996), and SSP-RK2 keeps the forward-Euler limit.
    pub fn theoretical_cfl(&self) -> f64 {
        match self.order {
            Order::First => 1.0,
            Order::Second => 0.5,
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
    let errors = match (&r.failure, s.exact(&grid)) {
        (None, Some(exact)) => Some(l1_errors(grid.dx, &r.primitives(), &exact)),
        _ => None,
    };
    (r, errors)
}

/// Median of a non-empty list.
pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let k = v.len() / 2;
    if v.len() % 2 == 1 {
        v[k]
    } else {
        0.5 * (v[k - 1] + v[k])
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
    let k = pts.len() as f64;
    let (sx, sy) = pts
        .iter()
        .fold((0.0, 0.0), |(sx, sy), (a, b)| (sx + a, sy + b));
    let (mx, my) = (sx / k, sy / k);
    let (num, den) = pts.iter().fold((0.0, 0.0), |(num, den), (a, b)| {
        (num + (a - mx) * (b - my), den + (a - mx) * (a - mx))
    });
    num / den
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
