//! `kfvs study order`: observed convergence orders on a smooth periodic problem.
//!
//! For each method the L1 errors against the exact solution (cell averages)
//! on a ladder of grids give the observed order between neighbouring grids,
//! `log(e_coarse/e_fine) / log(n_fine/n_coarse)`, and the least-squares rate
//! over the whole ladder.
//!
//! At third order (WENO5-Z + SSP-RK3) the time step shrinks like `dx^(5/3)`,
//! the CFL number at `n` being `CFL (n_0 / n)^(2/3)` with `n_0` the coarsest
//! grid (Jiang & Shu 1996, J. Comput. Phys. 126, sec. 4, for the same
//! purpose), so that the `O(dt^3)` error of SSP-RK3 falls like the
//! reconstruction's `O(dx^5)` and the table shows the spatial order; at a
//! fixed CFL number it shows 3, the time integrator's. The CFL number of
//! each run is in `order.csv`.

use super::command::{exact_case, Common};
use super::report::{aligned, rates_text, write_csv};
use super::{each_on_ladder, ladder_rates, observed_orders, run_once, status};
use super::{LadderPoint, Method, Progress, Rates, Scenario};
use crate::error::Result;
use crate::output::prepare_dir;
use crate::scheme::Order;

#[derive(Debug, Clone, serde::Serialize)]
pub struct OrderRow {
    pub method: String,
    pub n: usize,
    /// The CFL number of the run (module doc).
    pub cfl: f64,
    pub l1_rho: Option<f64>,
    pub l1_u: Option<f64>,
    pub l1_p: Option<f64>,
    /// Observed order of `L1(rho)` against the previous (coarser) grid.
    pub order_rho: Option<f64>,
    pub status: String,
}

/// The rows of every method on every grid, and per method the fitted rate of
/// `L1(rho)` over the ladder (None if a run failed).
pub fn run(
    s: &Scenario,
    methods: &[Method],
    ladder: &[usize],
    cfl: f64,
    progress: Progress<'_>,
) -> (Vec<OrderRow>, Rates) {
    let coarsest = ladder.iter().copied().min().unwrap_or(1) as f64;
    let mut rows = each_on_ladder(methods, ladder, progress, |m, n| {
        let cfl = match m.order {
            Order::Third => cfl * (coarsest / n as f64).powf(2.0 / 3.0),
            _ => cfl,
        };
        let (r, e) = run_once(s, m, n, cfl);
        OrderRow {
            method: m.label(),
            n,
            cfl,
            l1_rho: e.map(|e| e.rho),
            l1_u: e.map(|e| e.u),
            l1_p: e.map(|e| e.p),
            order_rho: None,
            status: status(r.failure),
        }
    });
    let points: Vec<LadderPoint> = rows
        .iter()
        .map(|r| (r.method.as_str(), r.n, r.l1_rho))
        .collect();
    let (orders, rates) = (observed_orders(&points), ladder_rates(&points));
    for (row, order) in rows.iter_mut().zip(orders) {
        row.order_rho = order;
    }
    (rows, rates)
}

/// The printed table: every row, then the fitted rate per method.
pub fn table(rows: &[OrderRow], rates: &Rates) -> String {
    let widths = [-24, 6, 12, 8];
    let mut s = aligned(&widths, ["method", "n", "L1_rho", "order"]);
    for r in rows {
        let l1 = r.l1_rho.map_or(r.status.clone(), |e| format!("{e:.4e}"));
        let order = r.order_rho.map(|o| format!("{o:.3}")).unwrap_or_default();
        s += &aligned(&widths, [r.method.clone(), r.n.to_string(), l1, order]);
    }
    s + "\nfitted order of L1(rho) over the ladder:\n" + &rates_text(rates)
}

/// `kfvs study order`: validate, run, write `order.csv`, return the table.
pub fn order_study(
    common: &Common,
    case: &str,
    ladder: &[usize],
    cfl: f64,
    progress: Progress<'_>,
) -> Result<String> {
    let s = exact_case(case, ladder, cfl, "order", || Ok(()))?;
    prepare_dir(&common.out)?;
    let (rows, rates) = run(&s, &common.methods(), ladder, cfl, progress);
    let path = common.out.join("order.csv");
    write_csv(&path, &rows)?;
    Ok(format!(
        "order study, {case}, cfl {cfl}\n{}wrote {}\n",
        table(&rows, &rates),
        path.display()
    ))
}
