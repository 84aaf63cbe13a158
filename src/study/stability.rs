//! `kfvs study stability`: where each method fails. A sweep of the CFL number
//! over hard cases, every run classified:
//!
//! - `non-finite`: the run stopped on a NaN or infinite state;
//! - `negative`: it stopped on `rho <= 0` or `p <= 0`;
//! - `oscillatory`: it finished, but its density or pressure leaves the range of
//!   the true solution (`[lo, hi]`, from the exact solution sampled on 4000 cells,
//!   or a fine reference run where none is known) by more than 5% of the range
//!   `hi - lo`: `max((lo - min q)/(hi - lo), (max q - hi)/(hi - lo)) > 0.05` for
//!   `q = rho, p`. This counts new extrema, not smearing;
//! - `ok`.

use std::path::Path;

use super::command::{require, scenario, Common};
use super::report::{aligned, by_key, write_csv};
use super::{run_once, Method, Progress, Scenario};
use crate::error::Result;
use crate::grid::Grid;
use crate::output::prepare_dir;
use crate::plot::{draw_heatmap_png, Heatmap};
use crate::time_loop::RunResult;

/// Overshoot beyond the true range, as a fraction of the range, that makes a
/// run `oscillatory`.
pub const OSCILLATION_TOLERANCE: f64 = 0.05;

#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Status {
    Ok,
    Oscillatory,
    Negative,
    NonFinite,
}

impl Status {
    pub const ALL: [Status; 4] = [
        Status::Ok,
        Status::Oscillatory,
        Status::Negative,
        Status::NonFinite,
    ];

    pub fn as_str(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Oscillatory => "oscillatory",
            Status::Negative => "negative",
            Status::NonFinite => "non-finite",
        }
    }
}

#[derive(Debug, Clone, serde::Serialize)]
pub struct StabilityRow {
    pub method: String,
    pub case: String,
    pub cfl: f64,
    pub status: Status,
    /// Steps completed.
    pub steps: usize,
    /// Failure: the step and time that produced the bad state, and its cell.
    pub fail_step: Option<usize>,
    pub fail_t: Option<f64>,
    pub fail_cell: Option<usize>,
    /// Largest overshoot beyond the true range (fraction of the range), and where.
    pub overshoot: Option<f64>,
    pub overshoot_cell: Option<usize>,
}

/// The CFL numbers of a sweep from `min` to `max` (inclusive) in `step`s.
pub fn sweep(min: f64, max: f64, step: f64) -> Vec<f64> {
    let count = ((max - min) / step + 1e-9).floor() as usize;
    (0..=count)
        .map(|k| ((min + k as f64 * step) * 1e6).round() / 1e6)
        .collect()
}

/// Largest overshoot of `values` beyond `[lo, hi]`, relative to `hi - lo`, and its index.
fn overshoot(values: impl Iterator<Item = f64>, lo: f64, hi: f64) -> (f64, usize) {
    let range = if hi > lo {
        hi - lo
    } else {
        hi.abs().max(1e-300)
    };
    values
        .enumerate()
        .map(|(i, v)| (((lo - v).max(v - hi)) / range, i))
        .fold((f64::MIN, 0), |a, b| if b.0 > a.0 { b } else { a })
}

/// The row of one run of `m` on `s` at `cfl`, classified against the true
/// range `(rho_lo, rho_hi, p_lo, p_hi)` (module doc).
fn classify(
    s: &Scenario,
    m: &Method,
    cfl: f64,
    r: RunResult<Grid>,
    (rho_lo, rho_hi, p_lo, p_hi): (f64, f64, f64, f64),
) -> StabilityRow {
    let (status, worst) = match r.failure {
        Some(f) if f.rho.is_finite() && f.velocity[0].is_finite() && f.p.is_finite() => {
            (Status::Negative, None)
        }
        Some(_) => (Status::NonFinite, None),
        None => {
            let cells = r.primitives();
            let rho = overshoot(cells.iter().map(|w| w.rho), rho_lo, rho_hi);
            let p = overshoot(cells.iter().map(|w| w.p), p_lo, p_hi);
            let (o, c) = if rho.0 >= p.0 { rho } else { p };
            let status = if o > OSCILLATION_TOLERANCE {
                Status::Oscillatory
            } else {
                Status::Ok
            };
            (status, Some((o, c)))
        }
    };
    StabilityRow {
        method: m.label(),
        case: s.name.clone(),
        cfl,
        status,
        steps: r.steps,
        fail_step: r.failure.map(|f| f.step),
        fail_t: r.failure.map(|f| f.t),
        fail_cell: r.failure.map(|f| f.cell[0]),
        overshoot: worst.map(|(o, _)| o.max(0.0)),
        overshoot_cell: worst.and_then(|(o, c)| (o > 0.0).then_some(c)),
    }
}

pub fn run(
    cases: &[Scenario],
    methods: &[Method],
    cfls: &[f64],
    n: usize,
    progress: Progress<'_>,
) -> Vec<StabilityRow> {
    let total = cases.len() * methods.len() * cfls.len();
    let mut rows = Vec::new();
    let mut done = 0;
    for s in cases {
        progress(done, total, &format!("{}: reference range", s.name));
        let range = s.reference_range();
        for m in methods {
            progress(done, total, &format!("{} {}", s.name, m.label()));
            for &cfl in cfls {
                rows.push(classify(s, m, cfl, run_once(s, m, n, cfl).0, range));
                done += 1;
            }
        }
    }
    progress(total, total, "done");
    rows
}

/// The largest CFL of the sweep up to which every run of `method` on `case`
/// is `ok` (None if the smallest already fails).
pub fn largest_ok(rows: &[StabilityRow], method: &str, case: &str) -> Option<f64> {
    let mut mine: Vec<&StabilityRow> = rows
        .iter()
        .filter(|r| r.method == method && r.case == case)
        .collect();
    mine.sort_by(|a, b| a.cfl.total_cmp(&b.cfl));
    let ok = mine.iter().take_while(|r| r.status == Status::Ok);
    ok.last().map(|r| r.cfl)
}

/// Methods, cases and the largest stable CFL of each (method, case).
pub type StabilityMap = (Vec<String>, Vec<String>, Vec<Vec<Option<f64>>>);

/// The [`StabilityMap`] of a sweep.
pub fn grid(rows: &[StabilityRow]) -> StabilityMap {
    let names = |name: fn(&StabilityRow) -> String| -> Vec<String> {
        by_key(rows.iter().map(name), String::clone)
            .into_iter()
            .map(|(k, _)| k)
            .collect()
    };
    let (methods, cases) = (names(|r| r.method.clone()), names(|r| r.case.clone()));
    let grid = methods
        .iter()
        .map(|m| cases.iter().map(|c| largest_ok(rows, m, c)).collect())
        .collect();
    (methods, cases, grid)
}

/// `stability.png`: the method x case grid coloured by the largest CFL up
/// to which every run of the sweep is `ok`.
pub fn figure(
    path: &Path,
    n: usize,
    (min, max, step): (f64, f64, f64),
    (methods, cases, grid): &StabilityMap,
) -> Result<()> {
    let cell_text = grid
        .iter()
        .map(|row| {
            row.iter()
                .map(|v| v.map_or(format!("<{min}"), |c| format!("{c:.1}")))
                .collect()
        })
        .collect();
    // A case where even the smallest CFL fails is drawn at the bottom of the scale.
    let values = grid
        .iter()
        .map(|row| row.iter().map(|v| Some(v.unwrap_or(0.0))).collect())
        .collect();
    let h = Heatmap {
        title: format!("stability map: largest CFL that stays ok (n = {n})"),
        row_labels: methods.to_vec(),
        column_labels: cases.to_vec(),
        values,
        cell_text,
        value_range: (0.0, max),
        colour_label: "largest CFL with every run up to it ok".into(),
        note: Some(format!(
            "CFL swept {min} ... {max} in steps of {step}, measured against each flux's largest signal speed; not ok = new extrema beyond 5% of the exact range, negative rho or p, or non-finite"
        )),
    };
    draw_heatmap_png(&h, path, 1400, 800)?;
    Ok(())
}

/// `kfvs study stability`: validate, run the sweep, write `stability.csv`
/// and the map, return the table of the largest stable CFL numbers.
pub fn stability_study(
    common: &Common,
    cases: &[String],
    n: usize,
    cfl_range: (f64, f64, f64),
    progress: Progress<'_>,
) -> Result<String> {
    let (min, max, step) = cfl_range;
    let ok = min.is_finite() && max.is_finite() && min > 0.0 && min < max;
    let why = "need 0 < cfl-min < cfl-max";
    require(ok, "--cfl-min/--cfl-max", format!("{min}/{max}"), why)?;
    let ok = step.is_finite() && step > 0.0 && step <= max - min;
    let why = format!("need 0 < step <= {}", max - min);
    require(ok, "--cfl-step", step, why)?;
    require((2..=100_000).contains(&n), "--n", n, "2 ... 100000 cells")?;
    let scenarios: Vec<Scenario> = cases.iter().map(|c| scenario(c)).collect::<Result<_>>()?;
    let valid = format!("valid cases are {}", super::scenario::names());
    require(!scenarios.is_empty(), "--cases", "(empty)", valid)?;
    prepare_dir(&common.out)?;
    let methods = common.methods();
    let rows = run(&scenarios, &methods, &sweep(min, max, step), n, progress);
    write_csv(&common.out.join("stability.csv"), &rows)?;
    let map = grid(&rows);
    figure(&common.out.join("stability.png"), n, cfl_range, &map)?;
    let (_, case_names, grid) = map;
    let widths = [vec![-24], vec![12; case_names.len()], vec![9, 7]].concat();
    let header = ["method"]
        .into_iter()
        .chain(case_names.iter().map(String::as_str));
    let mut text = format!("stability map: n = {n}, CFL {min} ... {max} step {step}; entries: largest CFL with every run up to it ok\n")
        + &aligned(&widths, header.chain(["min", "theory"]));
    for (method, row) in methods.iter().zip(&grid) {
        let worst = row
            .iter()
            .map(|v| v.unwrap_or(0.0))
            .fold(f64::MAX, f64::min);
        let cells = row
            .iter()
            .map(|v| v.map_or(format!("<{min}"), |c| format!("{c:.2}")));
        let tail = [
            format!("{worst:.2}"),
            format!("{:.2}", method.theoretical_cfl()),
        ];
        text += &aligned(
            &widths,
            std::iter::once(method.label()).chain(cells).chain(tail),
        );
    }
    let count = |s: &Status| rows.iter().filter(|r| r.status == *s).count();
    let counts: Vec<String> = Status::ALL
        .iter()
        .map(|s| format!("{}: {}", s.as_str(), count(s)))
        .collect();
    Ok(text + &counts.join(", ") + &format!("\nwrote {}\n", common.out.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sweeps_and_overshoots() {
        assert_eq!(sweep(0.1, 0.5, 0.1), vec![0.1, 0.2, 0.3, 0.4, 0.5]);
        let (o, i) = overshoot([1.0, 2.2, 0.5].into_iter(), 1.0, 2.0);
        assert!((o - 0.5).abs() < 1e-12 && i == 2);
    }
}
