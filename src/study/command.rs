//! The study commands end to end: what every study takes and the checks
//! they share. Each study validates, runs, writes its files and returns the
//! text to print in its own file (`kfvs study order|precision|stability`
//! in 1D, `kfvs study quirk|vortex` in 2D).

use std::path::{Path, PathBuf};

pub use super::order::order_study;
pub use super::precision::precision_study;
pub use super::quirk::quirk_study;
pub use super::robustness::robustness_study;
use super::scenario::{self, Scenario};
pub use super::stability::stability_study;
pub use super::vortex2d::vortex_study;
use super::{methods, Method};
use crate::error::{KfvsError, Result};
use crate::flux::FluxName;
use crate::scheme::{LimiterName, Order};
use crate::two_d::Case2d;

/// What every study takes.
#[derive(Debug, Clone)]
pub struct Common {
    pub fluxes: Vec<FluxName>,
    pub orders: Vec<Order>,
    pub limiter: LimiterName,
    pub out: PathBuf,
}

impl Common {
    pub(super) fn methods(&self) -> Vec<Method> {
        methods(&self.fluxes, &self.orders, self.limiter)
    }
}

pub(super) fn scenario(name: &str) -> Result<Scenario> {
    let valid = || {
        let text = format!("valid cases are {}", scenario::names());
        crate::error::with_hint(text, name, scenario::all_names())
    };
    scenario::find(name).ok_or_else(|| KfvsError::invalid("--case", name, valid()))
}

/// Nothing if `ok`, else the refusal of `value` for `what`, saying what is valid.
pub(super) fn require(
    ok: bool,
    what: &str,
    value: impl ToString,
    valid: impl Into<String>,
) -> Result<()> {
    ok.then_some(())
        .ok_or_else(|| KfvsError::invalid(what, value, valid))
}

/// Nothing if `lo <= value <= hi`, else the refusal of `value` for `what`
/// saying `lo ... hi` and then `unit`.
pub(super) fn within<T>(what: &str, value: T, (lo, hi): (T, T), unit: &str) -> Result<()>
where
    T: PartialOrd + std::fmt::Display,
{
    let valid = format!("{lo} ... {hi}{unit}");
    require(lo <= value && value <= hi, what, value, valid)
}

/// The scenario `case` of a study of errors against the exact solution,
/// with its ladder, `cfl` and then `more` checked.
pub(super) fn exact_case(
    case: &str,
    ladder: &[usize],
    cfl: f64,
    study: &str,
    more: impl FnOnce() -> Result<()>,
) -> Result<Scenario> {
    let s = scenario(case)?;
    let example = "give at least one n, e.g. 25,50,100";
    require(!ladder.is_empty(), "--ladder", "(empty)", example)?;
    let (max, why) = (crate::config::MAX_CELLS, "every n must be 2 ... ");
    for &n in ladder {
        require((2..=max).contains(&n), "--ladder", n, format!("{why}{max}"))?;
    }
    check_cfl(cfl)?;
    more()?;
    let why = format!("the {study} study needs a case with an exact solution");
    require(s.exact(&s.grid(ladder[0])).is_some(), "--case", case, why)?;
    Ok(s)
}

pub(super) fn check_cfl(cfl: f64) -> Result<()> {
    let ok = cfl.is_finite() && cfl > 0.0;
    require(ok, "--cfl", cfl, "cfl must be finite and > 0")
}

/// Largest timed repeats per point.
pub const MAX_REPEATS: usize = 100;

pub(super) fn check_repeats(repeats: usize) -> Result<()> {
    within("--repeats", repeats, (1, MAX_REPEATS), "")
}

/// The built-in 2D case `name` of a 2D study.
pub(super) fn case2d(name: &str) -> Result<Case2d> {
    let missing = "a built-in 2D case (missing from the catalogue)";
    crate::two_d::case2d(name).ok_or_else(|| KfvsError::invalid("case", name, missing))
}

/// Default output folder of a study.
pub fn default_out(study: &str) -> PathBuf {
    Path::new("out").join(format!("study-{study}"))
}
