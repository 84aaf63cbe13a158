//! `kfvs study order`: observed convergence orders on a smooth periodic problem.
//!
//! For each method the L1 errors against the exact solution (cell averages)
//! on a ladder of grids give the observed order between neighbouring grids,
//! `log(e_coarse/e_fine) / log(n_fine/n_coarse)`, and the least-squares rate
//! over the whole ladder.

use super::{fitted_rate, run_once, Method, Progress, Scenario};
use crate::analysis::observed_order;

#[derive(Debug, Clone, serde::Serialize)]
pub struct OrderRow {
    pub method: String,
    pub n: usize,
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
) -> (Vec<OrderRow>, Vec<(String, Option<f64>)>) {
    let total = methods.len() * ladder.len();
    let mut rows = Vec::new();
    let mut rates = Vec::new();
    let mut done = 0;
    for m in methods {
        let mut errors: Vec<Option<f64>> = Vec::new();
        for (k, &n) in ladder.iter().enumerate() {
            progress(done, total, &format!("{} n={n}", m.label()));
            let (r, e) = run_once(s, m, n, cfl);
            done += 1;
            let l1 = e.map(|e| e.rho);
            let order_rho = match (k.checked_sub(1).and_then(|j| errors[j]), l1) {
                (Some(prev), Some(cur)) => Some(observed_order(prev, cur, ladder[k - 1], n)),
                _ => None,
            };
            errors.push(l1);
            rows.push(OrderRow {
                method: m.label(),
                n,
                l1_rho: l1,
                l1_u: e.map(|e| e.u),
                l1_p: e.map(|e| e.p),
                order_rho,
                status: match r.failure {
                    None => "ok".into(),
                    Some(f) => format!("failed: {f}"),
                },
            });
        }
        let rate = if errors.iter().all(Option::is_some) {
            let x: Vec<f64> = ladder.iter().map(|&n| n as f64).collect();
            let y: Vec<f64> = errors.iter().map(|e| e.unwrap_or(f64::NAN)).collect();
            Some(-fitted_rate(&x, &y))
        } else {
            None
        };
        rates.push((m.label(), rate));
    }
    progress(total, total, "done");
    (rows, rates)
}
