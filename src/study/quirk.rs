//! `kfvs study quirk`: Quirk's odd-even decoupling test for every 2D flux.
//!
//! The case `quirk` ([`crate::two_d::cases`]): a Mach 6 shock runs down a
//! straight channel whose row above the centre line carries a 1e-6 zig-zag
//! of the density. A flux that decouples odd and even rows along a shock
//! grows the seed into the "carbuncle"-like corrugation of Quirk (Int. J.
//! Numer. Meth. Fluids 18, 1994, sec. 3.4); a flux with enough dissipation
//! across the shock damps it. Measured by
//! [`odd_even_history`]: `max_rel_rho`, the largest
//! relative departure of a cell's density from the mean of its column, and
//! `max |v|`, at `samples` equal steps of the end time.
//!
//! The growth factor of a method is `max_rel_rho` at the end over its value
//! at `t = 0` (the seed); the conclusion sentence of the report is built from
//! these factors, never typed in.

use std::path::Path;
use std::time::Instant;

use super::command::{case2d, check_cfl, require, within, Common};
use super::report::{aligned, by_key, draw_charts, write_csv, Chart};
use super::{each, Method, Progress};
use crate::boundary::Side;
use crate::error::{KfvsError, Result};
use crate::gas::Gas;
use crate::output::{prepare_dir, write_text};
use crate::time_loop::RunParams;
use crate::two_d::{run2d, Boundaries2d, Case2d, State2d};

/// One sample of one method: a row of `quirk.csv`.
#[derive(Debug, Clone, serde::Serialize)]
pub struct QuirkRow {
    pub method: String,
    pub t: f64,
    pub max_rel_rho: f64,
    pub max_abs_v: f64,
}

/// The history of one method, or why it stopped.
#[derive(Debug, Clone)]
pub struct QuirkRun {
    pub method: Method,
    /// `(t, measures)` at `t = 0` and after each sample, or the error of a
    /// run that left the physical states.
    pub history: std::result::Result<Vec<(f64, OddEven)>, String>,
    /// Wall seconds of the whole history (all pieces, setup included).
    pub wall_seconds: f64,
}

impl QuirkRun {
    /// `max_rel_rho` at `t = 0`, at the end, and their ratio.
    pub fn growth(&self) -> Option<(f64, f64, f64)> {
        let h = self.history.as_ref().ok()?;
        let (seed, last) = (h.first()?.1.max_rel_rho, h.last()?.1.max_rel_rho);
        Some((seed, last, last / seed))
    }
}

/// Every method on `nx x ny` cells, `samples` samples each. A method whose
/// run fails is recorded with its error and the study goes on.
pub fn run(
    case: &Case2d,
    methods: &[Method],
    (nx, ny): (usize, usize),
    samples: usize,
    cfl: f64,
    progress: Progress<'_>,
) -> Vec<QuirkRun> {
    let what = |m: Method| format!("{} {nx}x{ny}", m.label());
    each(methods, progress, what, |m| {
        let start = Instant::now();
        let params = m.apply(RunParams {
            cfl,
            ..case.params(m.flux)
        });
        let history = odd_even_history(case, params, nx, ny, samples).map_err(|e| e.to_string());
        QuirkRun {
            method: m,
            history,
            wall_seconds: start.elapsed().as_secs_f64(),
        }
    })
}

/// The CSV rows of every successful history, in method order.
pub fn rows(runs: &[QuirkRun]) -> Vec<QuirkRow> {
    runs.iter()
        .filter_map(|r| Some((r.method.label(), r.history.as_ref().ok()?)))
        .flat_map(|(label, h)| {
            h.iter().map(move |(t, m)| QuirkRow {
                method: label.clone(),
                t: *t,
                max_rel_rho: m.max_rel_rho,
                max_abs_v: m.max_abs_v,
            })
        })
        .collect()
}

/// One sentence from the growth factors: which methods grow the seed and
/// which damp it, with their factors (`x5.8e5`); the kinetic splittings are
/// named as a group when all of those run fall in one group.
pub fn conclusion(runs: &[QuirkRun]) -> String {
    let factor = |g: f64| format!("x{g:.1e}");
    let mut grows = Vec::new();
    let mut damps = Vec::new();
    let mut failed = Vec::new();
    for r in runs {
        match r.growth() {
            Some((_, _, g)) if g > 1.0 => grows.push((r, g)),
            Some((_, _, g)) => damps.push((r, g)),
            None => failed.push(r),
        }
    }
    let kinetic_run = runs.iter().filter(|r| r.method.flux.is_kinetic()).count();
    let phrase = |group: &[(&QuirkRun, f64)], verb_one: &str, verb_many: &str, object: &str| {
        let all_kinetic = group.len() == kinetic_run
            && group.len() >= 2
            && group.iter().all(|(r, _)| r.method.flux.is_kinetic());
        let (lo, hi) = group.iter().fold((f64::MAX, f64::MIN), |(lo, hi), (_, g)| {
            (lo.min(*g), hi.max(*g))
        });
        let range = if group.len() > 1 && factor(lo) != factor(hi) {
            format!("{} to {}", factor(lo), factor(hi))
        } else {
            factor(hi)
        };
        if all_kinetic {
            format!("the kinetic splittings {verb_many} {object} ({range})")
        } else if group.len() == 1 {
            let method = group[0].0.method.label();
            format!("{method} {verb_one} {object} ({range})")
        } else {
            let each: Vec<String> = group
                .iter()
                .map(|(r, g)| format!("{} {}", r.method.label(), factor(*g)))
                .collect();
            format!("{} {verb_many} {object}", each.join(", "))
        }
    };
    let mut parts: Vec<String> = Vec::new();
    for (group, one, many) in [(grows, "grows", "grow"), (damps, "damps", "damp")] {
        // The first clause names the perturbation, the second says "it".
        let object = if parts.is_empty() {
            "the perturbation"
        } else {
            "it"
        };
        if !group.is_empty() {
            parts.push(phrase(&group, one, many, object));
        }
    }
    for r in failed {
        parts.push(format!("{} failed", r.method.label()));
    }
    parts.join("; ")
}

/// The table of `quirk.txt`: seed, final value, growth factor, final `max |v|`
/// and wall time per method, then the conclusion.
pub fn table(runs: &[QuirkRun], (nx, ny): (usize, usize), samples: usize, t_end: f64) -> String {
    let widths = [-24, 11, 11, 10, 12, 9, 0];
    let header = [
        "method",
        "seed",
        "final",
        "growth",
        "final max|v|",
        "seconds",
    ];
    let mut s = format!(
        "Quirk's odd-even test: Mach 6 shock down a channel, {nx} x {ny} cells, t = 0 ... {t_end} in {samples} samples\n\
         max_rel_rho = max |rho - column mean| / column mean; growth = final / seed\n"
    ) + &aligned(&widths, header.iter().chain(&["status"]));
    for r in runs {
        let (numbers, status) = match (&r.history, r.growth()) {
            (Ok(h), Some((seed, last, g))) => {
                let v = h.last().map_or(f64::NAN, |x| x.1.max_abs_v);
                let e3 = |x: f64| format!("{x:.3e}");
                ([e3(seed), e3(last), format!("{g:.2e}"), e3(v)], "ok".into())
            }
            (Err(e), _) => (["-"; 4].map(String::from), format!("failed: {e}")),
            (Ok(_), None) => continue,
        };
        let (method, seconds) = (r.method.label(), format!("{:.2}", r.wall_seconds));
        let cells = std::iter::once(method).chain(numbers);
        s += &aligned(&widths, cells.chain([seconds, status]));
    }
    s + &format!("conclusion: {}\n", conclusion(runs))
}

/// `quirk.png` (`max_rel_rho` against t) and `quirk-v.png` (`max |v|`), one
/// line per method, log y (zeros, such as `max |v|` at `t = 0`, are left out).
pub fn figures(
    dir: &Path,
    rows: &[QuirkRow],
    (nx, ny): (usize, usize),
    (case, cfl): (&Case2d, f64),
) -> Result<()> {
    let lines = by_key(rows, |r| r.method.clone());
    if lines.is_empty() {
        let why = "every method of the Quirk study failed: nothing to draw";
        return Err(KfvsError::RunFailed(why.into()));
    }
    let title = |what| format!("Quirk's odd-even test, {nx} x {ny}: {what} against t");
    let rho = ("t", "max |rho - column mean| / column mean (log scale)");
    let v = ("t", "max |v| (log scale)");
    let (departure, speed) = (title("odd-even density departure"), title("max |v|"));
    let none = (&[][..], &[][..]);
    let charts: [Chart<QuirkRow>; 2] = [
        (
            "quirk.png",
            departure,
            rho,
            |r| (r.t, Some(r.max_rel_rho)),
            none,
        ),
        ("quirk-v.png", speed, v, |r| (r.t, Some(r.max_abs_v)), none),
    ];
    let (t, gamma) = (case.t_end, case.gamma);
    let subtitle = format!("t_end = {t}, n = {nx} x {ny}, CFL = {cfl}, gamma = {gamma}");
    draw_charts(dir, &subtitle, (false, true), &lines, &charts)
}

/// Largest number of samples of a history.
pub const MAX_SAMPLES: usize = 1000;

/// `kfvs study quirk`: validate, run every method of `common` on the case
/// `quirk` with `nx x ny` cells and `samples` samples at `cfl` (None: the
/// case's), write the files into `common.out` and return the table.
pub fn quirk_study(
    common: &Common,
    (nx, ny): (usize, usize),
    samples: usize,
    cfl: Option<f64>,
    progress: Progress<'_>,
) -> Result<String> {
    let case = case2d("quirk")?;
    require(nx >= 2, "--nx", nx, "at least 2 cells along the channel")?;
    let across = "at least 2 cells across (the seed is in row ny / 2)";
    require(ny >= 2, "--ny", ny, across)?;
    crate::config::check_memory("--nx/--ny", nx, ny)?;
    let unit = " samples of the history";
    within("--samples", samples, (1, MAX_SAMPLES), unit)?;
    let cfl = cfl.unwrap_or(case.cfl());
    check_cfl(cfl)?;
    let dir = &common.out;
    prepare_dir(dir)?;
    let runs = run(&case, &common.methods(), (nx, ny), samples, cfl, progress);
    let rows = rows(&runs);
    write_csv(&dir.join("quirk.csv"), &rows)?;
    figures(dir, &rows, (nx, ny), (&case, cfl))?;
    let text = table(&runs, (nx, ny), samples, case.t_end);
    write_text(&dir.join("quirk.txt"), &text)?;
    Ok(text + &format!("wrote {}\n", dir.display()))
}

/// How far a channel flow has left y-independence.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct OddEven {
    /// `max |v|` over the cells (zero for the unperturbed planar shock).
    pub max_abs_v: f64,
    /// `max |rho_ij - mean_j rho_ij| / mean_j rho_ij`: the largest relative
    /// departure of a cell from the mean of its column.
    pub max_rel_rho: f64,
}

/// The [`OddEven`] measures of `state`.
pub fn odd_even(gas: Gas, state: &State2d) -> OddEven {
    let mut m = OddEven::default();
    for i in 0..state.nx {
        let mean = (0..state.ny).map(|j| state.get(i, j).rho).sum::<f64>() / state.ny as f64;
        for j in 0..state.ny {
            let w = state.get(i, j).primitive(gas);
            m.max_abs_v = m.max_abs_v.max(w.v.abs());
            m.max_rel_rho = m.max_rel_rho.max((w.rho - mean).abs() / mean);
        }
    }
    m
}

/// Run `case` with `flux` on `nx x ny` cells in `samples` equal pieces of its
/// end time, and record the [`OddEven`] measures at the start and after each
/// piece: `(t, measures)`. Each piece restarts [`run2d`] from the last state
/// (first order carries nothing else across). Errors: bad input, or a piece
/// that stopped on a non-physical state.
pub fn odd_even_history(
    case: &Case2d,
    params: RunParams<Boundaries2d>,
    nx: usize,
    ny: usize,
    samples: usize,
) -> Result<Vec<(f64, OddEven)>> {
    let b = case.boundaries;
    let moving = [b.left, b.right, b.bottom, b.top]
        .iter()
        .any(|side| matches!(side, Side::Split(split) if split.speed != 0.0));
    let still = "boundaries that do not move (each piece restarts at t = 0)";
    require(!moving, "case for a history in pieces", case.name, still)?;
    let (gas, grid, mut state, _) = case.build(nx, ny)?;
    let samples = samples.max(1);
    let mut history = vec![(0.0, odd_even(gas, &state))];
    for k in 1..=samples {
        let t_end = case.t_end * k as f64 / samples as f64;
        let t_start = history.last().map_or(0.0, |h| h.0);
        let piece = RunParams {
            t_end: t_end - t_start,
            ..params
        };
        let r = run2d(gas, grid, state, &piece)?;
        if let Some(f) = r.failure {
            let what = format!("{} with {}", case.name, params.flux);
            return Err(KfvsError::invalid(what, f, "a run that stays physical"));
        }
        state = r.state;
        history.push((t_end, odd_even(gas, &state)));
    }
    Ok(history)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flux::FluxName;
    use crate::scheme::{LimiterName, Order};

    fn fake(flux: FluxName, seed: f64, last: f64) -> QuirkRun {
        let m = |r| OddEven {
            max_abs_v: 0.0,
            max_rel_rho: r,
        };
        QuirkRun {
            method: Method {
                flux,
                order: Order::First,
                limiter: LimiterName::VanLeer,
            },
            history: Ok(vec![(0.0, m(seed)), (1.0, m(last))]),
            wall_seconds: 0.0,
        }
    }

    /// The sentence follows the numbers: a grower named alone, the kinetic
    /// splittings as a group with their range, a failure named.
    #[test]
    fn the_conclusion_is_built_from_the_growth_factors() {
        let mut runs = vec![
            fake(FluxName::Kaniel, 1e-6, 2e-9),
            fake(FluxName::Maxwell, 1e-6, 3e-9),
            fake(FluxName::Godunov, 1e-6, 0.58),
        ];
        assert_eq!(
            conclusion(&runs),
            "godunov grows the perturbation (x5.8e5); the kinetic splittings damp it (x2.0e-3 to x3.0e-3)"
        );
        runs[2] = fake(FluxName::Godunov, 1e-6, 1e-7);
        runs[1] = fake(FluxName::Maxwell, 1e-6, 2e-6);
        assert_eq!(
            conclusion(&runs),
            "maxwell grows the perturbation (x2.0e0); kaniel x2.0e-3, godunov x1.0e-1 damp it"
        );
        runs[0].history = Err("negative density".into());
        assert!(conclusion(&runs).ends_with("kaniel failed"));
    }
}
