//! `kfvs study vortex`: 2D convergence and work-precision on the isentropic
//! vortex (case `vortex`; Yee, Sandham & Djomehri, J. Comput. Phys. 150,
//! 1999; the exact solution [`crate::two_d::IsentropicVortex`]).
//!
//! Every method on `n x n` cells of the periodic `[-5, 5]^2` for each `n` of
//! a ladder, run to `t_end`; the error is the mean absolute density error
//! over the cells, `sum |rho_ij - rho_exact(x_i, y_j, t)| / n^2` (the L1 norm
//! divided by the area), as in the test
//! `isentropic_vortex_converges_at_first_and_second_order`. Initial data and
//! exact values are cell-centre point values; they differ from cell averages
//! by `O(h^2)`, the size of the second-order error itself, and the measured
//! second-order rates (about 2.2) show that this does not limit them.
//!
//! Default end times: `t = 0.25` at first order, where the rate is asymptotic
//! on 32 ... 128 cells (at `t = 1` it is not: the `O(h^2)` part of the error
//! of a vortex smeared over its whole core still counts, pairwise rates 0.63
//! ... 0.91 from 16 to 256 cells for kaniel), and `t = 1` at second order.
//!
//! The fitted rate is the least-squares slope of `log L1` against `log(1/n)`
//! ([`super::fitted_rate`]).

use std::path::Path;

use super::command::{case2d, check_cfl, check_repeats, require, Common};
use super::report::{aligned, by_key, draw_charts, rates_text, write_csv, Chart, SECONDS};
use super::{each_on_ladder, ladder_rates, observed_orders, status, timed};
use super::{LadderPoint, Method, Progress, Rates};
use crate::error::{KfvsError, Result};
use crate::output::{prepare_dir, write_text};
use crate::scheme::Order;
use crate::time_loop::RunParams;
use crate::two_d::{run2d, Case2d, Initial2d};

/// The default end time of `order` (module doc).
pub fn default_t_end(order: Order) -> f64 {
    match order {
        Order::First => 0.25,
        Order::Second | Order::Third => 1.0,
    }
}

/// One method on one grid: a row of `vortex.csv`.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct VortexRow {
    pub method: String,
    pub order: u8,
    pub n: usize,
    pub t_end: f64,
    pub steps: usize,
    /// Mean absolute density error over the cells (module doc).
    pub l1_rho: Option<f64>,
    /// Median wall seconds of the time loop over the repeats.
    pub wall_seconds: f64,
    pub status: String,
}

/// The points of a ladder of rows, for [`observed_orders`] and [`ladder_rates`].
fn points(rows: &[VortexRow]) -> Vec<LadderPoint<'_>> {
    rows.iter()
        .map(|r| (r.method.as_str(), r.n, r.l1_rho))
        .collect()
}

/// Every method on every grid of `ladder`, each to its `t_end` (`None`: the
/// order's [`default_t_end`]) at `cfl`, timed `repeats` times (median).
pub fn run(
    case: &Case2d,
    methods: &[Method],
    ladder: &[usize],
    t_end: Option<f64>,
    cfl: f64,
    repeats: usize,
    progress: Progress<'_>,
) -> Result<(Vec<VortexRow>, Rates)> {
    let Initial2d::Vortex(vortex) = case.initial else {
        let why = "the isentropic vortex";
        return Err(KfvsError::invalid("case", case.name, why));
    };
    let rows = each_on_ladder(methods, ladder, progress, |m, n| {
        let t_end = t_end.unwrap_or_else(|| default_t_end(m.order));
        let params = m.apply(RunParams {
            cfl,
            t_end,
            ..case.params(m.flux)
        });
        let once = || {
            let (gas, grid, state, _) = case.build(n, n)?;
            run2d(gas, grid, state, &params)
        };
        let (r, wall_seconds) = timed(once, |r| r, |_| repeats);
        let r = r?;
        let l1_rho = r.failure.is_none().then(|| {
            let mut sum = 0.0;
            for j in 0..n {
                for i in 0..n {
                    let exact = vortex.state(r.grid.x(i), r.grid.y(j), r.t);
                    sum += (r.state.get(i, j).rho - exact.rho).abs();
                }
            }
            sum / (n * n) as f64
        });
        Ok(VortexRow {
            method: m.label(),
            order: m.order.number(),
            n,
            t_end,
            steps: if l1_rho.is_some() { r.steps } else { 0 },
            l1_rho,
            wall_seconds,
            status: status(r.failure),
        })
    });
    let rows = rows.into_iter().collect::<Result<Vec<_>>>()?;
    let rates = ladder_rates(&points(&rows));
    Ok((rows, rates))
}

/// The table of `vortex.txt`: every row with its observed order against the
/// coarser grid, then the fitted rate per method.
pub fn table(rows: &[VortexRow], rates: &Rates, cfl: f64) -> String {
    let widths = [-24, 6, 6, 7, 12, 8, 11, 0];
    let header = [
        "method", "t_end", "n", "steps", "L1_rho", "order", "seconds", "status",
    ];
    let mut s = format!(
        "isentropic vortex (Yee et al. 1999), periodic [-5, 5]^2, carried by (1, 1), cfl {cfl}\n\
         L1_rho = mean |rho - rho_exact| over the n x n cell centres; order = against the coarser grid\n"
    ) + &aligned(&widths, header);
    for (r, order) in rows.iter().zip(observed_orders(&points(rows))) {
        let l1 = r.l1_rho.map_or("-".into(), |e| format!("{e:.4e}"));
        let order = order.map(|o| format!("{o:.3}")).unwrap_or_default();
        let (t_end, n, steps) = (r.t_end.to_string(), r.n.to_string(), r.steps.to_string());
        let seconds = format!("{:.4e}", r.wall_seconds);
        let cells = [
            &r.method, &t_end, &n, &steps, &l1, &order, &seconds, &r.status,
        ];
        s += &aligned(&widths, cells);
    }
    s + "\nfitted rate of L1(rho) over the ladder (least squares, log L1 against log 1/n):\n"
        + &rates_text(rates)
}

/// `vortex.png` (L1(rho) against n) and `vortex-time.png` (against wall
/// seconds: the 2D work-precision chart), one line per method, log-log;
/// failed points are left out; against n with reference slopes 1 and 2 and a
/// tick at each n of the `ladder`. Each line's legend says its end time (the
/// orders' default end times differ).
pub fn figures(
    dir: &Path,
    rows: &[VortexRow],
    (ladder, cfl, gamma): (&[usize], f64, f64),
) -> Result<()> {
    if rows.iter().all(|r| r.l1_rho.is_none()) {
        let why = "every run of the vortex study failed: nothing to draw";
        return Err(KfvsError::RunFailed(why.into()));
    }
    let lines = by_key(rows, |r| format!("{} (t_end = {})", r.method, r.t_end));
    let title = |against| format!("isentropic vortex: L1(rho) against {against}");
    let y = "mean absolute density error";
    let (by_n, by_time) = (title("n"), title("wall time"));
    let (n, time) = (("cells per side n", y), (SECONDS, y));
    let ticks: Vec<f64> = ladder.iter().map(|&n| n as f64).collect();
    let charts: [Chart<VortexRow>; 2] = [
        (
            "vortex.png",
            by_n,
            n,
            |r| (r.n as f64, r.l1_rho),
            (&[1.0, 2.0], &ticks),
        ),
        (
            "vortex-time.png",
            by_time,
            time,
            |r| (r.wall_seconds, r.l1_rho),
            (&[], &[]),
        ),
    ];
    let subtitle =
        format!("t_end in the legend, n x n for n = {ladder:?}, CFL = {cfl}, gamma = {gamma}");
    draw_charts(dir, &subtitle, (true, true), &lines, &charts)
}

/// `kfvs study vortex`: validate, run every method of `common` on the
/// `ladder` (cells per side, at least two sizes), each to `t_end` (None: the
/// order's [`default_t_end`]) at `cfl`, timed `repeats` times, write the files
/// into `common.out` and return the table.
pub fn vortex_study(
    common: &Common,
    ladder: &[usize],
    (t_end, cfl, repeats): (Option<f64>, f64, usize),
    progress: Progress<'_>,
) -> Result<String> {
    let (case, dir) = (case2d("vortex")?, &common.out);
    let listed = format!("{ladder:?}");
    let why = "at least two grid sizes for a rate, e.g. 32,64,128";
    require(ladder.len() >= 2, "--ladder", &listed, why)?;
    for &n in ladder {
        require(n >= 4, "--ladder", n, "every n must be at least 4")?;
    }
    let distinct = (1..ladder.len()).all(|k| !ladder[..k].contains(&ladder[k]));
    require(distinct, "--ladder", &listed, "distinct grid sizes")?;
    for &n in ladder {
        crate::config::check_memory("--ladder", n, n)?;
    }
    if let Some(t) = t_end {
        let ok = t.is_finite() && t > 0.0;
        require(ok, "--t-end", t, "a finite end time > 0")?;
    }
    check_cfl(cfl)?;
    check_repeats(repeats)?;
    prepare_dir(dir)?;
    let methods = common.methods();
    let (rows, rates) = run(&case, &methods, ladder, t_end, cfl, repeats, progress)?;
    write_csv(&dir.join("vortex.csv"), &rows)?;
    figures(dir, &rows, (ladder, cfl, case.gamma))?;
    let text = table(&rows, &rates, cfl);
    write_text(&dir.join("vortex.txt"), &text)?;
    Ok(text + &format!("wrote {}\n", dir.display()))
}
