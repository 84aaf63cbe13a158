//! `kfvs study stability`: where each method fails. Two sweeps over hard
//! cases: the CFL number at one grid, and the grid (`n` up to 6400) at one
//! CFL number, so that a method that fails only on fine grids shows. Every
//! run is classified:
//!
//! - `non-finite`: the run stopped on a NaN or infinite state;
//! - `negative`: it stopped on `rho <= 0` or `p <= 0`;
//! - `oscillatory`: it finished, but one of the run's oscillation indicators
//!   ([`crate::analysis::Oscillation`], the same as every run's
//!   `summary.json`) is above its tolerance: its density or pressure leaves
//!   the range of the true solution (`[lo, hi]`, from the exact solution
//!   sampled on 4000 cells, or a fine reference run where none is known) by
//!   more than 5% of the range `hi - lo` (new extrema, not smearing), or a
//!   grid-scale odd-even mode of more than 5% of the range appeared at a
//!   checked step ([`crate::analysis::odd_even`]);
//! - `ok`.

use std::path::Path;

use clap::ValueEnum;

use super::command::{require, scenario, within, Common};
use super::report::{aligned, by_key, name, write_csv};
use super::{finite_failure, run_watched, Method, Progress, Scenario};
use crate::analysis::{line_fields, Oscillation};
use crate::error::Result;
use crate::grid::Grid;
use crate::output::prepare_dir;
use crate::plot::{draw_heatmap_png, Heatmap};
use crate::time_loop::RunResult;

/// What became of a run (named as in CSV, [`super::report::name`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Status {
    Ok,
    Oscillatory,
    Negative,
    NonFinite,
}

#[derive(Debug, Clone, serde::Serialize)]
pub struct StabilityRow {
    pub method: String,
    pub case: String,
    pub n: usize,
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
    /// Largest odd-even amplitude over the checked steps (fraction of the
    /// field's range), its cell and step.
    pub odd_even: f64,
    pub odd_even_cell: usize,
    pub odd_even_step: usize,
}

/// The CFL numbers of a sweep from `min` to `max` (inclusive) in `step`s.
pub fn sweep(min: f64, max: f64, step: f64) -> Vec<f64> {
    let count = ((max - min) / step + 1e-9).floor() as usize;
    (0..=count)
        .map(|k| ((min + k as f64 * step) * 1e6).round() / 1e6)
        .collect()
}

/// The row of one run of `m` on `s` with `n` cells at `cfl`, classified
/// against the true `ranges` of density and pressure (module doc).
fn classify(
    s: &Scenario,
    m: &Method,
    (n, cfl): (usize, f64),
    (r, mut oscillation): (RunResult<Grid>, Oscillation),
    ranges: &[(f64, f64); 2],
) -> StabilityRow {
    let status = match r.failure {
        Some(f) if finite_failure(&f) => Status::Negative,
        Some(_) => Status::NonFinite,
        None => {
            let fields = line_fields(&r.primitives());
            oscillation.against(r.steps, r.t, &fields, ranges, &[n]);
            match oscillation.oscillatory() {
                true => Status::Oscillatory,
                false => Status::Ok,
            }
        }
    };
    let peak = oscillation.odd_even.as_ref();
    let odd_even = peak.map_or((0.0, 0, 0), |p| (p.size, p.cell[0], p.step));
    let worst = oscillation.new_extremum;
    StabilityRow {
        method: m.label(),
        case: s.name.clone(),
        n,
        cfl,
        status,
        steps: r.steps,
        fail_step: r.failure.map(|f| f.step),
        fail_t: r.failure.map(|f| f.t),
        fail_cell: r.failure.map(|f| f.cell[0]),
        overshoot: worst.as_ref().map(|o| o.size),
        overshoot_cell: worst.and_then(|o| (o.size > 0.0).then_some(o.cell[0])),
        odd_even: odd_even.0,
        odd_even_cell: odd_even.1,
        odd_even_step: odd_even.2,
    }
}

/// Every method on every case at every `(n, cfl)` of `points`, the runs of
/// a case on rayon's threads (each run on one: the rows are the same, in the
/// same order, for any thread count).
pub fn run(
    cases: &[Scenario],
    methods: &[Method],
    points: &[(usize, f64)],
    progress: Progress<'_>,
) -> Vec<StabilityRow> {
    use rayon::prelude::*;
    use std::sync::atomic::{AtomicUsize, Ordering};
    let total = cases.len() * methods.len() * points.len();
    let done = AtomicUsize::new(0);
    let mut rows = Vec::with_capacity(total);
    for s in cases {
        let what = format!("{}: reference range", s.name);
        progress(done.load(Ordering::Relaxed), total, &what);
        let range = s.reference_range();
        let runs: Vec<(&Method, (usize, f64))> = methods
            .iter()
            .flat_map(|m| points.iter().map(move |&point| (m, point)))
            .collect();
        rows.par_extend(runs.into_par_iter().map(|(m, (n, cfl))| {
            let row = classify(s, m, (n, cfl), run_watched(s, m, n, cfl), &range);
            let what = format!("{} {} n = {n} cfl = {cfl}", s.name, m.label());
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, total, &what);
            row
        }));
    }
    progress(total, total, "done");
    rows
}

/// The swept value (`key`: the CFL number or `n`) of a row.
pub type Swept = fn(&StabilityRow) -> f64;

/// The largest `key` of the sweep up to which every run of `method` on
/// `case` is `ok` (None if the smallest already fails).
pub fn largest_ok(rows: &[StabilityRow], method: &str, case: &str, key: Swept) -> Option<f64> {
    let mut mine: Vec<&StabilityRow> = rows
        .iter()
        .filter(|r| r.method == method && r.case == case)
        .collect();
    mine.sort_by(|a, b| key(a).total_cmp(&key(b)));
    let ok = mine.iter().take_while(|r| r.status == Status::Ok);
    ok.last().map(|r| key(r))
}

/// Methods, cases and the largest stable CFL of each (method, case).
pub type StabilityMap = (Vec<String>, Vec<String>, Vec<Vec<Option<f64>>>);

/// The [`StabilityMap`] of a sweep of `key`.
pub fn grid(rows: &[StabilityRow], key: Swept) -> StabilityMap {
    let names = |name: fn(&StabilityRow) -> String| -> Vec<String> {
        let groups = by_key(rows.iter().map(name), String::clone);
        groups.into_iter().map(|(k, _)| k).collect()
    };
    let (methods, cases) = (names(|r| r.method.clone()), names(|r| r.case.clone()));
    let grid = methods
        .iter()
        .map(|m| cases.iter().map(|c| largest_ok(rows, m, c, key)).collect())
        .collect();
    (methods, cases, grid)
}

/// What one map shows: the swept quantity, how an entry is written, and the
/// colour scale (entries are coloured by `value(entry)`; a case where even
/// the smallest point fails is `below` and drawn at the bottom); the
/// `theory` columns of the table (none, or `min` and `theory`) give each
/// method's smallest entry and its [`Method::theoretical_cfl`].
struct MapStyle<'a> {
    title: String,
    swept: &'a str,
    below: String,
    text: fn(f64) -> String,
    value: fn(f64) -> f64,
    value_range: (f64, f64),
    note: String,
    theory: &'a [&'a str],
    /// The last point of the sweep: an entry there is a lower bound (`≥`).
    top: f64,
}

impl MapStyle<'_> {
    /// How an entry of the map is written.
    fn entry(&self, v: &Option<f64>) -> String {
        v.map_or(self.below.clone(), self.text)
    }
}

/// `f` of every entry of a map, row by row.
fn per_entry<T>(grid: &[Vec<Option<f64>>], f: impl Fn(&Option<f64>) -> T) -> Vec<Vec<T>> {
    grid.iter()
        .map(|row| row.iter().map(&f).collect())
        .collect()
}

/// Draw the method x case `map` of largest `ok` values as a PNG.
fn figure(path: &Path, style: &MapStyle, (methods, cases, grid): &StabilityMap) -> Result<()> {
    let cell_text = per_entry(grid, |v| match v {
        Some(v) if *v >= style.top => format!("≥ {}", (style.text)(*v)),
        _ => style.entry(v),
    });
    let bottom = style.value_range.0;
    let values = per_entry(grid, |v| Some(v.map_or(bottom, style.value)));
    let h = Heatmap {
        title: style.title.clone(),
        row_labels: methods.to_vec(),
        column_labels: cases.to_vec(),
        values,
        cell_text,
        value_range: style.value_range,
        colour_label: format!("largest {} with every run up to it ok", style.swept),
        note: Some(style.note.clone()),
    };
    draw_heatmap_png(&h, path, 1400, 800)?;
    Ok(())
}

/// The text table of `map`.
fn table(style: &MapStyle, methods: &[Method], (_, cases, grid): &StabilityMap) -> String {
    let tail = style.theory;
    let widths = [vec![-24], vec![12; cases.len()], vec![9; tail.len()]].concat();
    let header = ["method"]
        .into_iter()
        .chain(cases.iter().map(String::as_str));
    let mut text = format!(
        "{}; entries: largest {} with every run up to it ok\n",
        style.title, style.swept
    ) + &aligned(&widths, header.chain(tail.iter().copied()));
    for (method, row) in methods.iter().zip(grid) {
        let cells = row.iter().map(|v| style.entry(v));
        let worst = row.iter().fold(f64::MAX, |w, v| w.min(v.unwrap_or(0.0)));
        let theory = [worst, method.theoretical_cfl()].map(|c| format!("{c:.2}"));
        let first = std::iter::once(method.label()).chain(cells);
        text += &aligned(&widths, first.chain(theory.into_iter().take(tail.len())));
    }
    text
}

/// `kfvs study stability`: validate, run both sweeps (the CFL numbers of
/// `cfl_range` at `n` cells; the grids of `ladder` at `ladder_cfl`), write
/// `stability.csv`, `stability-n.csv` and their maps, return the tables of
/// the largest `ok` CFL numbers and grids.
pub fn stability_study(
    common: &Common,
    cases: &[String],
    (n, cfl_range): (usize, (f64, f64, f64)),
    (ladder, ladder_cfl): (&[usize], f64),
    progress: Progress<'_>,
) -> Result<String> {
    let (min, max, step) = cfl_range;
    let ok = min.is_finite() && max.is_finite() && min > 0.0 && min < max;
    let why = "need 0 < cfl-min < cfl-max";
    require(ok, "--cfl-min/--cfl-max", format!("{min}/{max}"), why)?;
    let ok = step.is_finite() && step > 0.0 && step <= max - min;
    let why = format!("need 0 < step <= {}", max - min);
    require(ok, "--cfl-step", step, why)?;
    within("--n", n, (2, 100_000), " cells")?;
    let example = "e.g. 100,400,1600,6400";
    require(!ladder.is_empty(), "--ladder", "(empty)", example)?;
    for &n in ladder {
        within("--ladder", n, (2, 100_000), " cells")?;
    }
    let ok = ladder_cfl.is_finite() && ladder_cfl > 0.0;
    require(ok, "--ladder-cfl", ladder_cfl, "finite and > 0")?;
    let scenarios: Vec<Scenario> = cases.iter().map(|c| scenario(c)).collect::<Result<_>>()?;
    let valid = format!("valid cases are {}", super::scenario::names());
    require(!scenarios.is_empty(), "--cases", "(empty)", valid)?;
    prepare_dir(&common.out)?;
    let methods = common.methods();
    let cfl_points: Vec<(usize, f64)> = sweep(min, max, step).into_iter().map(|c| (n, c)).collect();
    let not_ok = "not ok = new extrema beyond 5% of the exact range or an odd-even mode beyond 5% of the range, negative rho or p, or non-finite";
    let cfl_style = MapStyle {
        title: format!("stability map: largest CFL that stays ok (n = {n})"),
        swept: "CFL",
        below: format!("<{min}"),
        text: |c| format!("{c:.2}"),
        value: |c| c,
        value_range: (0.0, max),
        note: format!("CFL swept {min} ... {max} in steps of {step}, measured against each flux's largest signal speed; each case at its own t_end and gamma; ≥: ok to the end of the sweep; {not_ok}"),
        theory: &["min", "theory"],
        top: cfl_points.last().map_or(max, |p| p.1),
    };
    let (smallest, largest) = (ladder.iter().min(), ladder.iter().max());
    let (smallest, largest) = (*smallest.unwrap_or(&2), *largest.unwrap_or(&2));
    let n_style = MapStyle {
        title: format!("stability map: largest n that stays ok (CFL {ladder_cfl})"),
        swept: "n",
        below: format!("<{smallest}"),
        text: |n| format!("{n}"),
        value: f64::log2,
        value_range: ((smallest as f64).log2() - 1.0, (largest as f64).log2()),
        note: format!("n swept over {ladder:?} (colour: log2 n); each case at its own t_end and gamma; ≥: ok to the end of the sweep; {not_ok}"),
        theory: &[],
        top: largest as f64,
    };
    let n_points = ladder.iter().map(|&n| (n, ladder_cfl)).collect();
    let sweeps: [(_, Vec<(usize, f64)>, _, Swept); 2] = [
        (cfl_style, cfl_points, "stability", |r| r.cfl),
        (n_style, n_points, "stability-n", |r| r.n as f64),
    ];
    let (mut text, mut all) = (String::new(), Vec::new());
    for (style, points, file, key) in sweeps {
        let rows = run(&scenarios, &methods, &points, progress);
        write_csv(&common.out.join(format!("{file}.csv")), &rows)?;
        let map = grid(&rows, key);
        figure(&common.out.join(format!("{file}.png")), &style, &map)?;
        text += &table(&style, &methods, &map);
        all.extend(rows);
    }
    let count = |s: Status| all.iter().filter(|r| r.status == s).count();
    let counts: Vec<String> = Status::value_variants()
        .iter()
        .map(|&s| format!("{}: {}", name(s), count(s)))
        .collect();
    Ok(text + &counts.join(", ") + &format!("\nwrote {}\n", common.out.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sweeps() {
        assert_eq!(sweep(0.1, 0.5, 0.1), vec![0.1, 0.2, 0.3, 0.4, 0.5]);
    }
}
