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

use super::command::{check_cfl, Common};
use super::report::write_csv;
use super::{fitted_rate, median, Method, Progress};
use crate::analysis::observed_order;
use crate::error::{KfvsError, Result};
use crate::output::prepare_dir;
use crate::plot::{draw_png, Figure, Series, Style};
use crate::scheme::Order;
use crate::time_loop::RunParams;
use crate::two_d::{run2d, Case2d, Initial2d};

/// The default end time of `order` (module doc).
pub fn default_t_end(order: Order) -> f64 {
    match order {
        Order::First => 0.25,
        Order::Second => 1.0,
    }
}

/// One method on one grid: a row of `vortex.csv`.
#[derive(Debug, Clone, serde::Serialize)]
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

/// The fitted rate of each method over the ladder (None if a run failed).
pub type Rates = Vec<(String, Option<f64>)>;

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
        return Err(KfvsError::invalid(
            "case",
            case.name,
            "the isentropic vortex",
        ));
    };
    let total = methods.len() * ladder.len();
    let (mut rows, mut rates) = (Vec::new(), Vec::new());
    let mut done = 0;
    for m in methods {
        let t_end = t_end.unwrap_or_else(|| default_t_end(m.order));
        let mut params = RunParams {
            cfl,
            t_end,
            ..case.params(m.flux)
        };
        if m.order == Order::Second {
            params = params.second_order(m.limiter);
        }
        let mut errors = Vec::new();
        for &n in ladder {
            progress(done, total, &format!("{} n={n}", m.label()));
            let mut times = Vec::new();
            let mut row = VortexRow {
                method: m.label(),
                order: m.order.number(),
                n,
                t_end,
                steps: 0,
                l1_rho: None,
                wall_seconds: f64::NAN,
                status: "ok".into(),
            };
            for k in 0..repeats {
                let (gas, grid, state, _) = case.build(n, n)?;
                let r = run2d(gas, grid, state, &params)?;
                times.push(r.wall_seconds);
                if let Some(f) = r.failure {
                    row.status = format!("failed: {f}");
                    break;
                }
                if k == 0 {
                    row.steps = r.steps;
                    let mut sum = 0.0;
                    for j in 0..n {
                        for i in 0..n {
                            let exact = vortex.state(grid.x(i), grid.y(j), r.t);
                            sum += (r.state.get(i, j).rho - exact.rho).abs();
                        }
                    }
                    row.l1_rho = Some(sum / (n * n) as f64);
                }
            }
            row.wall_seconds = median(times);
            errors.push(row.l1_rho);
            rows.push(row);
            done += 1;
        }
        let rate = errors
            .iter()
            .copied()
            .collect::<Option<Vec<f64>>>()
            .map(|e| {
                let x: Vec<f64> = ladder.iter().map(|&n| n as f64).collect();
                -fitted_rate(&x, &e)
            });
        rates.push((m.label(), rate));
    }
    progress(total, total, "done");
    Ok((rows, rates))
}

/// The table of `vortex.txt`: every row with its observed order against the
/// coarser grid, then the fitted rate per method.
pub fn table(rows: &[VortexRow], rates: &Rates, cfl: f64) -> String {
    let mut s = format!(
        "isentropic vortex (Yee et al. 1999), periodic [-5, 5]^2, carried by (1, 1), cfl {cfl}\n\
         L1_rho = mean |rho - rho_exact| over the n x n cell centres; order = against the coarser grid\n"
    );
    s += &format!(
        "{:<24} {:>6} {:>6} {:>7} {:>12} {:>8} {:>11}  status\n",
        "method", "t_end", "n", "steps", "L1_rho", "order", "seconds"
    );
    for (k, r) in rows.iter().enumerate() {
        let previous = k
            .checked_sub(1)
            .map(|j| &rows[j])
            .filter(|p| p.method == r.method);
        let order = match (previous.and_then(|p| p.l1_rho.map(|e| (p.n, e))), r.l1_rho) {
            (Some((n0, e0)), Some(e)) => format!("{:.3}", observed_order(e0, e, n0, r.n)),
            _ => String::new(),
        };
        s += &format!(
            "{:<24} {:>6} {:>6} {:>7} {:>12} {:>8} {:>11.4e}  {}\n",
            r.method,
            r.t_end,
            r.n,
            r.steps,
            r.l1_rho.map(|e| format!("{e:.4e}")).unwrap_or("-".into()),
            order,
            r.wall_seconds,
            r.status
        );
    }
    s += "\nfitted rate of L1(rho) over the ladder (least squares, log L1 against log 1/n):\n";
    for (m, rate) in rates {
        s += &format!(
            "{m:<24} {}\n",
            rate.map(|r| format!("{r:.3}"))
                .unwrap_or_else(|| "failed".into())
        );
    }
    s
}

/// `vortex.png` (L1(rho) against n) and `vortex-time.png` (against wall
/// seconds: the 2D work-precision chart), one line per method, log-log;
/// failed points are left out.
pub fn figures(dir: &Path, rows: &[VortexRow]) -> Result<()> {
    let mut methods: Vec<&str> = Vec::new();
    for r in rows {
        if !methods.contains(&r.method.as_str()) {
            methods.push(&r.method);
        }
    }
    type Line = (String, Vec<f64>, Vec<f64>, Vec<f64>);
    let lines: Vec<Line> = methods
        .iter()
        .map(|m| {
            let mine: Vec<&VortexRow> = rows
                .iter()
                .filter(|r| r.method == *m && r.l1_rho.is_some())
                .collect();
            (
                m.to_string(),
                mine.iter().map(|r| r.n as f64).collect(),
                mine.iter().map(|r| r.wall_seconds).collect(),
                mine.iter().map(|r| r.l1_rho.unwrap_or(f64::NAN)).collect(),
            )
        })
        .collect();
    if lines.iter().all(|l| l.3.is_empty()) {
        return Err(KfvsError::RunFailed(
            "every run of the vortex study failed: nothing to draw".into(),
        ));
    }
    for (file, x_label, use_time) in [
        ("vortex.png", "cells per side n", false),
        (
            "vortex-time.png",
            "wall seconds of the time loop (median)",
            true,
        ),
    ] {
        let series = lines
            .iter()
            .map(|(m, n, t, e)| Series {
                label: m.clone(),
                x: if use_time { t } else { n },
                y: e,
                style: Style::LineMarkers,
            })
            .collect();
        let fig = Figure {
            title: format!(
                "isentropic vortex: L1(rho) against {}",
                if use_time { "wall time" } else { "n" }
            ),
            x_label: x_label.into(),
            y_label: "mean absolute density error".into(),
            series,
            log_x: true,
            log_y: true,
        };
        draw_png(&fig, &dir.join(file), 1000, 700)?;
    }
    Ok(())
}

/// Largest timed repeats per point.
pub const MAX_REPEATS: usize = 100;

/// What `kfvs study vortex` takes besides [`Common`].
#[derive(Debug, Clone)]
pub struct VortexArgs {
    /// Cells per side, at least two sizes.
    pub ladder: Vec<usize>,
    /// One end time for every order, or None for [`default_t_end`].
    pub t_end: Option<f64>,
    pub cfl: f64,
    pub repeats: usize,
}

/// `kfvs study vortex`: validate, run every method of `common` on the
/// ladder, write the files into `common.out` and return the table.
pub fn vortex_study(common: &Common, args: &VortexArgs, progress: Progress<'_>) -> Result<String> {
    let case = crate::two_d::case2d("vortex").ok_or_else(|| {
        KfvsError::invalid(
            "case",
            "vortex",
            "a built-in 2D case (missing from the catalogue)",
        )
    })?;
    let ladder = &args.ladder;
    if ladder.len() < 2 {
        return Err(KfvsError::invalid(
            "--ladder",
            format!("{ladder:?}"),
            "at least two grid sizes for a rate, e.g. 32,64,128",
        ));
    }
    if let Some(n) = ladder.iter().find(|&&n| n < 4) {
        return Err(KfvsError::invalid(
            "--ladder",
            n,
            "every n must be at least 4",
        ));
    }
    let mut sorted = ladder.clone();
    sorted.sort_unstable();
    sorted.dedup();
    if sorted.len() != ladder.len() {
        return Err(KfvsError::invalid(
            "--ladder",
            format!("{ladder:?}"),
            "distinct grid sizes",
        ));
    }
    for &n in ladder {
        crate::config::check_memory("--ladder", n, n)?;
    }
    if let Some(t) = args.t_end {
        if !(t.is_finite() && t > 0.0) {
            return Err(KfvsError::invalid("--t-end", t, "a finite end time > 0"));
        }
    }
    check_cfl(args.cfl)?;
    if !(1..=MAX_REPEATS).contains(&args.repeats) {
        return Err(KfvsError::invalid(
            "--repeats",
            args.repeats,
            format!("1 ... {MAX_REPEATS}"),
        ));
    }
    prepare_dir(&common.out)?;
    let (rows, rates) = run(
        &case,
        &common.methods(),
        ladder,
        args.t_end,
        args.cfl,
        args.repeats,
        progress,
    )?;
    let mut text = write(&common.out, &rows, &rates, args.cfl)?;
    text += &format!("wrote {}\n", common.out.display());
    Ok(text)
}

/// Write `vortex.csv`, the figures and `vortex.txt`; return the table.
pub fn write(dir: &Path, rows: &[VortexRow], rates: &Rates, cfl: f64) -> Result<String> {
    write_csv(&dir.join("vortex.csv"), rows)?;
    figures(dir, rows)?;
    let text = table(rows, rates, cfl);
    let path = dir.join("vortex.txt");
    std::fs::write(&path, &text).map_err(|e| KfvsError::io("write", path, e))?;
    Ok(text)
}
