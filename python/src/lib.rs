//! `kfvs._kfvs`, the extension behind the Python module `kfvs`
//! (`pysrc/kfvs/__init__.py` turns keywords into flags and assembles the
//! results). Each call takes the command line `kfvs riemann ...` or `kfvs run
//! SCENE ...` as a list of words and reads it exactly as the command line
//! does (clap, then [`kfvs::config`]), so values, defaults and messages are
//! the CLI's; the scene runs through the CLI's driver, in memory unless told
//! to write its files. A bad value raises `ValueError` with the message the
//! CLI prints after `error: `; a panic raises `RuntimeError`, never unwinds
//! into Python.

use std::panic::{catch_unwind, AssertUnwindSafe};

use clap::CommandFactory;
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1};
use pyo3::exceptions::{PyOSError, PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use kfvs::cli::{self, Cli, Command};
use kfvs::config::{self, RunConfig, Scene};
use kfvs::driver::{self, line::profile_fields, Report};
use kfvs::error::KfvsError;
use kfvs::grid::Grid;
use kfvs::two_d::Grid2d;

/// A kfvs error as the Python exception of its kind, with the CLI's message.
fn raise(e: KfvsError) -> PyErr {
    match e {
        KfvsError::Invalid { .. } | KfvsError::Config { .. } => {
            PyValueError::new_err(e.to_string())
        }
        KfvsError::Io { .. } => PyOSError::new_err(e.to_string()),
        _ => PyRuntimeError::new_err(e.to_string()),
    }
}

/// `body`'s result, or its panic as `RuntimeError`.
fn guarded<T>(body: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    catch_unwind(AssertUnwindSafe(body)).unwrap_or_else(|panic| {
        let text = panic.downcast_ref::<&str>().map(|s| s.to_string());
        let text = text.or_else(|| panic.downcast_ref::<String>().cloned());
        Err(PyRuntimeError::new_err(format!(
            "kfvs panicked (a bug, please report it): {}",
            text.unwrap_or_default()
        )))
    })
}

/// The scene of the command line `argv`, read as `kfvs` reads it; clap's
/// refusals raise `ValueError` with their first line (after `error: `).
fn scene_of(argv: Vec<String>) -> PyResult<Scene> {
    let parsed = cli::parse(argv).map_err(|e| {
        let text = e.to_string();
        let line = text.lines().next().unwrap_or_default();
        PyValueError::new_err(line.trim_start_matches("error: ").to_string())
    })?;
    match parsed.command {
        Command::Riemann(layer) => config::read(None, layer, None),
        Command::Run {
            restart: Some(out), ..
        } => Err(KfvsError::invalid(
            "restart",
            out.display(),
            "a run from Python starts anew: continue a stopped run with kfvs run --restart OUT",
        )),
        Command::Run { scene, args, .. } => cli::read_run(&scene.unwrap_or_default(), args),
        _ => unreachable!("the module builds only riemann and run command lines"),
    }
    .map_err(raise)
}

/// The 1D scene of `argv` (a `kfvs riemann` command line is always 1D).
fn line_of(argv: Vec<String>) -> PyResult<RunConfig> {
    match scene_of(argv)? {
        Scene::Line(cfg) => Ok(cfg),
        Scene::Plane(_) => Err(PyValueError::new_err("a 1D scene is needed here")),
    }
}

/// Named fields as a dict of numpy arrays, each of `shape`.
fn arrays<'py>(
    py: Python<'py>,
    fields: Vec<(&'static str, Vec<f64>)>,
    shape: &[usize],
) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    for (name, values) in fields {
        let array = PyArray1::from_vec(py, values);
        match shape {
            [nx, ny] => dict.set_item(name, array.reshape([*ny, *nx])?)?,
            _ => dict.set_item(name, array)?,
        }
    }
    Ok(dict)
}

/// Run the scene of `argv` (writing its files only when `files`): a dict of
/// `summary` (the text of `summary.json`), `states` (method -> fields),
/// `warnings` (what the CLI would print as `warning:`, and the failures it
/// would exit 3 with), the cell centres `x` (and `y` in 2D, whose fields are
/// `ny x nx` arrays) and, in 1D, `exact` (the exact solution on the cells).
#[pyfunction]
fn run_argv<'py>(py: Python<'py>, argv: Vec<String>, files: bool) -> PyResult<Bound<'py, PyDict>> {
    guarded(|| {
        let scene = scene_of(argv)?;
        let report: Report = py
            .detach(|| match &scene {
                Scene::Line(cfg) => driver::execute_kept(cfg, files),
                Scene::Plane(s) => driver::execute_kept(s, files),
            })
            .map_err(raise)?;
        let mut warnings = scene.warnings();
        warnings.extend(report.runs.iter().filter_map(|r| r.oscillation_line()));
        warnings.extend(report.failures());
        let result = PyDict::new(py);
        let (shape, centres) = match &scene {
            Scene::Line(cfg) => {
                let x = Grid::new(cfg.n, cfg.domain[0], cfg.domain[1]).centres();
                let exact = cfg.exact().map_err(raise)?.sample_at(&x, cfg.x0, cfg.t_end);
                let exact = profile_fields(&x, &exact);
                result.set_item("exact", arrays(py, exact, &[cfg.n])?)?;
                (vec![cfg.n], vec![("x", x)])
            }
            Scene::Plane(s) => {
                let g = Grid2d::new(s.nx, s.ny, s.x_range, s.y_range);
                let x = (0..g.nx).map(|i| g.x(i)).collect();
                let y = (0..g.ny).map(|j| g.y(j)).collect();
                (vec![s.nx, s.ny], vec![("x", x), ("y", y)])
            }
        };
        for (name, values) in centres {
            result.set_item(name, PyArray1::from_vec(py, values))?;
        }
        let states = PyDict::new(py);
        for state in report.states {
            states.set_item(state.method, arrays(py, state.fields, &shape)?)?;
        }
        result.set_item("states", states)?;
        result.set_item("summary", report.summary)?;
        result.set_item("warnings", warnings)?;
        Ok(result)
    })
}

/// The exact solution of the Riemann problem of the `kfvs riemann` command
/// line `argv` at the points `x` (default: the run's cell centres) and time
/// `t` (default: its `t_end`): `x, rho, u, p, T`.
#[pyfunction]
#[pyo3(signature = (argv, x=None, t=None))]
fn exact_argv<'py>(
    py: Python<'py>,
    argv: Vec<String>,
    x: Option<PyReadonlyArray1<'py, f64>>,
    t: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    guarded(|| {
        let cfg = line_of(argv)?;
        let x = match x {
            Some(x) => x.as_slice()?.to_vec(),
            None => Grid::new(cfg.n, cfg.domain[0], cfg.domain[1]).centres(),
        };
        let t = t.unwrap_or(cfg.t_end);
        if !(t.is_finite() && t >= 0.0) {
            return Err(raise(KfvsError::invalid("t", t, "a finite time >= 0")));
        }
        let cells = cfg.exact().map_err(raise)?.sample_at(&x, cfg.x0, t);
        arrays(py, profile_fields(&x, &cells), &[x.len()])
    })
}

/// Refuse, as Python refuses an unknown keyword (`TypeError`, with the
/// nearest name), a key of `keys` that is no flag of `kfvs COMMAND`.
#[pyfunction]
fn check_keywords(command: &str, function: &str, keys: Vec<String>) -> PyResult<()> {
    let cli = Cli::command();
    let sub = cli.find_subcommand(command).expect("a command of kfvs");
    let flags: Vec<&str> = sub.get_arguments().filter_map(|a| a.get_long()).collect();
    match keys
        .iter()
        .find(|k| k.as_str() == "help" || !flags.contains(&k.replace('_', "-").as_str()))
    {
        None => Ok(()),
        Some(key) => {
            let hint = kfvs::error::nearest(key, flags.iter().copied());
            let hint = hint.map_or(String::new(), |n| {
                format!("; did you mean {}?", n.replace('-', "_"))
            });
            Err(PyTypeError::new_err(format!(
                "{function}() got an unexpected keyword argument '{key}'{hint}"
            )))
        }
    }
}

/// The CLI's `--help` of `kfvs COMMAND`: the keywords' help (`--t-end` is `t_end`).
#[pyfunction]
fn help(command: &str) -> String {
    let mut cli = Cli::command();
    let sub = cli.find_subcommand_mut(command).expect("a command of kfvs");
    sub.render_long_help().to_string()
}

/// A panic inside the guard, for the tests of the guard.
#[pyfunction]
fn panic_for_test() -> PyResult<()> {
    guarded(|| panic!("a test of the guard"))
}

#[pymodule]
fn _kfvs(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(run_argv, m)?)?;
    m.add_function(wrap_pyfunction!(exact_argv, m)?)?;
    m.add_function(wrap_pyfunction!(check_keywords, m)?)?;
    m.add_function(wrap_pyfunction!(help, m)?)?;
    m.add_function(wrap_pyfunction!(panic_for_test, m)?)?;
    Ok(())
}
