//! One driver for every scene (`kfvs riemann`, `kfvs run`): [`execute`]
//! prepares the output folder, writes `config.toml`, runs every method (flux x
//! order) with a progress line on stderr and its snapshots ([`Watch`]),
//! records each method's [`RunSummary`] and time series, rewrites
//! `summary.json` and `history.csv` after each method, and hands back a
//! [`Report`]. What depends on the dimension is a
//! [`Driven`] scene's: [`line`] for a 1D [`crate::config::RunConfig`] (exact
//! solution, L1 errors, profiles and VTK, figures, particle twins), [`plane`]
//! for a 2D [`crate::config::Scene2d`] (VTK, line cuts, images).
//!
//! A run that reaches a non-physical state stops with its step, time and
//! cell; what it had written stays, its last good state is written like a
//! finished one, and the other methods still run (the caller exits with code
//! 3). A run stopped by a signal ([`crate::interrupt`]) is written the same
//! way, recorded `interrupted`, and leaves a checkpoint; the methods after it
//! do not run (they are absent from `summary.json`), and the closing files
//! wait for the restart, which keeps the finished runs as they are, continues
//! the stopped one and runs the rest ([`Runs`], [`crate::checkpoint`]).
//! Prints only the progress line (stderr). [`execute_kept`] keeps the last
//! state of every method in the report too, and may write no file (the
//! Python module).

pub mod line;
pub mod plane;

use std::io::IsTerminal;
use std::path::Path;
use std::sync::atomic::{AtomicU8, AtomicUsize, Ordering};

use serde::Serialize;

use crate::analysis::Oscillation;
use crate::checkpoint::{self, Cells, Checkpoint, Restart, Series};
use crate::config::Outputs;
use crate::error::{KfvsError, Result};
use crate::flux::FluxName;
use crate::output::{
    prepare_dir, summary_text, write_pvd, write_text, RunSummary, Summary, INTERRUPTED,
};
use crate::scheme::Order;
use crate::time_loop::{Event, Hooks, Mesh, Resume, RunResult};

pub use line::method_label;

/// A scene the driver runs: what its dimension adds to [`execute`].
pub trait Driven: Serialize {
    /// What the methods share: grid, initial state, reference, and what the
    /// closing files need.
    type Setup;
    fn out(&self) -> &Path;
    /// The effective configuration, as `config.toml` holds it.
    fn config_toml(&self) -> String;
    /// The shared part, or why nothing can run.
    fn setup(&self) -> Result<Self::Setup>;
    /// Every method, in the order it runs and is reported.
    fn methods(&self) -> Vec<(FluxName, Order)>;
    /// Cells per direction.
    fn cells(&self) -> Vec<usize>;
    /// Run one method, write its files and give `runs` its records (1D:
    /// with its particle or hybrid twin).
    fn run_method(
        &self,
        setup: &mut Self::Setup,
        flux: FluxName,
        order: Order,
        runs: &mut Runs,
    ) -> Result<()>;
    /// The files written after every method has run.
    fn finish(&self, _setup: &Self::Setup) -> Result<()> {
        Ok(())
    }
    /// What the runs so far left for [`Self::finish`], for a checkpoint (1D:
    /// the profiles drawn), and its restoring.
    fn carried(_setup: &Self::Setup) -> Vec<Series> {
        Vec::new()
    }
    fn restore(_setup: &mut Self::Setup, _series: &[Series]) {}
    /// `exact_is_reference` of `summary.json` (1D only).
    fn exact_is_reference(_setup: &Self::Setup) -> Option<bool> {
        None
    }
    /// The table the command prints.
    fn table(&self, setup: &Self::Setup, runs: &[RunSummary]) -> String;
}

/// What a scene did, for printing.
#[derive(Debug, Clone)]
pub struct Report {
    pub runs: Vec<RunSummary>,
    /// The table of the methods, as the command line prints it.
    pub table: String,
    /// The text of `summary.json`.
    pub summary: String,
    /// The last state of every method ([`execute_kept`]; none otherwise).
    pub states: Vec<LastState>,
}

/// The last state of one method, as named fields of its cells: 1D `x, rho,
/// u, p, T`; 2D `rho, u, v, p, T`, `nx * ny` values each, x fastest.
#[derive(Debug, Clone)]
pub struct LastState {
    pub method: String,
    pub fields: Vec<(&'static str, Vec<f64>)>,
}

impl Report {
    /// `<method>: <message>` of every failed method.
    pub fn failures(&self) -> Vec<String> {
        self.runs
            .iter()
            .filter_map(RunSummary::failure_line)
            .collect()
    }

    /// The run a signal stopped, if one did.
    pub fn interrupted(&self) -> Option<&RunSummary> {
        self.runs.iter().find(|r| r.status == INTERRUPTED)
    }
}

/// The runs of a scene as the driver records them: the records so far, a
/// restart's records of the runs that had finished and checkpoint to continue
/// from, and the checkpoint of a run stopped here; whether the runs write
/// their files, and whether they keep their last states.
#[derive(Debug, Default)]
pub struct Runs {
    records: Vec<RunSummary>,
    /// The rows of `history.csv` so far, every method's ([`Watch::run`]).
    history: String,
    finished: Vec<RunSummary>,
    resume: Option<Checkpoint>,
    stopped: Option<Checkpoint>,
    files: bool,
    states: Option<Vec<LastState>>,
}

impl Runs {
    /// The outputs of a method: no snapshots in memory.
    fn outputs(&self, outputs: Outputs) -> Outputs {
        let every = outputs.every.filter(|_| self.files);
        Outputs { every, ..outputs }
    }

    /// Keep the last state of `method` (`fields()`) when asked to.
    fn keep(&mut self, method: &str, fields: impl FnOnce() -> Vec<(&'static str, Vec<f64>)>) {
        if let Some(states) = &mut self.states {
            let (method, fields) = (method.to_string(), fields());
            states.push(LastState { method, fields });
        }
    }

    /// How `method` starts: `None` when it is a run that had finished
    /// before the interruption a restart continues (its record is kept as it
    /// was, and its files); else the checkpoint's state (shaped as `like`)
    /// and position when it is the run a restart continues, and the
    /// oscillation indicators to watch it with (those of the checkpoint, or
    /// new ones).
    pub fn start<S: Cells>(
        &mut self,
        method: &str,
        like: &S,
    ) -> Result<Option<(Option<Resume<S>>, Oscillation)>> {
        if let Some(k) = self.finished.iter().position(|r| r.method == method) {
            self.records.push(self.finished.remove(k));
            return Ok(None);
        }
        let Some(c) = self.resume.take_if(|c| c.method == method) else {
            return Ok(Some((None, Oscillation::default())));
        };
        let state = like.with_values(&c.state).ok_or_else(|| {
            let valid = format!("the {} of the grid", like.values().len());
            KfvsError::invalid("checkpoint's state values", c.state.len(), valid)
        })?;
        Ok(Some((Some(Resume { state, at: c.at }), c.oscillation)))
    }

    /// Record a run as `summary`; a stopped one leaves its checkpoint, with
    /// the oscillation indicators `watched` so far (before its last state's).
    pub fn record<M: Mesh>(
        &mut self,
        summary: RunSummary,
        result: &RunResult<M>,
        watched: Oscillation,
    ) where
        M::State: Cells,
    {
        if let Some(at) = &result.interrupted {
            let mut checkpoint = Checkpoint::of(&summary.method, result, at.clone());
            checkpoint.oscillation = watched;
            self.stopped = Some(checkpoint);
        }
        self.records.push(summary);
    }
}

/// Run every method of `scene` and write its outputs into its folder.
/// A method whose run fails is recorded (and its last good step written); the
/// others still run. Returns an error only for what stops all output.
pub fn execute<S: Driven>(scene: &S) -> Result<Report> {
    execute_from(scene, None)
}

/// [`execute`], or with `restart` continue the stopped run in the scene's
/// folder (see the module doc).
pub fn execute_from<S: Driven>(scene: &S, restart: Option<Restart>) -> Result<Report> {
    run_scene(scene, restart, (true, false))
}

/// [`execute`] keeping the last state of every method in the report; with
/// `files` false it writes no file (nor snapshots).
pub fn execute_kept<S: Driven>(scene: &S, files: bool) -> Result<Report> {
    run_scene(scene, None, (files, true))
}

fn run_scene<S: Driven>(
    scene: &S,
    restart: Option<Restart>,
    (files, keep): (bool, bool),
) -> Result<Report> {
    let out = scene.out();
    // Set up first: what it refuses (an exact solution that cannot be
    // found, a checkpoint of another grid) leaves the folder and an earlier
    // run in it untouched.
    let mut setup = scene.setup()?;
    let states = keep.then(Vec::new);
    let mut runs = Runs {
        files,
        states,
        ..Runs::default()
    };
    let mut summary_json = String::new();
    match restart {
        Some(Restart {
            finished,
            checkpoint,
        }) => {
            checkpoint.check(&scene.cells(), &scene.methods())?;
            S::restore(&mut setup, &checkpoint.series);
            runs.history = checkpoint.history.clone();
            (runs.finished, runs.resume) = (finished, Some(checkpoint));
        }
        None if !files => {}
        None => {
            prepare_dir(out)?;
            write_text(&out.join("config.toml"), &scene.config_toml())?;
        }
    }
    let header = history_header(scene.cells().len());
    for (flux, order) in scene.methods() {
        scene.run_method(&mut setup, flux, order, &mut runs)?;
        if files {
            write_text(&out.join("history.csv"), &(header.clone() + &runs.history))?;
        }
        if let Some(mut stopped) = runs.stopped.take().filter(|_| files) {
            stopped.series = S::carried(&setup);
            stopped.history = runs.history.clone();
            stopped.write(out)?;
        }
        let summary = Summary {
            kfvs_version: env!("CARGO_PKG_VERSION"),
            config: scene,
            exact_is_reference: S::exact_is_reference(&setup),
            runs: &runs.records,
        };
        summary_json = summary_text(&summary)?;
        if files {
            write_text(&out.join("summary.json"), &summary_json)?;
        }
        if summary.runs.iter().any(|r| r.status == INTERRUPTED) {
            break;
        }
    }
    let report = Report {
        table: scene.table(&setup, &runs.records),
        runs: runs.records,
        summary: summary_json,
        states: runs.states.unwrap_or_default(),
    };
    if files && report.interrupted().is_none() {
        scene.finish(&setup)?;
        let _ = std::fs::remove_file(out.join(checkpoint::FILE));
    }
    Ok(report)
}

/// The header of `history.csv` in dimension `dim`: the method, step, time and
/// time step of each row, the totals `sum U dV` (mass, momentum per axis,
/// energy), the smallest density and pressure, and the fallbacks so far.
fn history_header(dim: usize) -> String {
    let momentum = ["momentum_x", "momentum_y", "momentum_z"][..dim].join(",");
    format!("method,step,t,dt,mass,{momentum},energy,min_rho,min_p,fallbacks\n")
}

/// One method's run as the driver watches it, in every dimension: its
/// progress line, the check of its states, its time series, and its
/// snapshots: at t = 0, at each multiple of `every` and at the end its state
/// files `<method>-<index>` in `snapshots/` and, with VTK, the ParaView series `snapshots/<method>.pvd` of their
/// `.vti` files, rewritten at each (so that ParaView can play a run that was
/// stopped).
struct Watch<'a> {
    method: String,
    t_end: f64,
    cells: usize,
    out: &'a Path,
    outputs: Outputs,
}

impl<'a> Watch<'a> {
    fn new(method: String, t_end: f64, cells: usize, out: &'a Path, outputs: Outputs) -> Self {
        Watch {
            method,
            t_end,
            cells,
            out,
            outputs,
        }
    }

    /// `run` given the hooks that continue `resume`, show the progress line
    /// (cleared after), hand the states to `check`, append a row of
    /// `history.csv` to `history` for each [`Event::History`] (its totals and
    /// minima from `row(state)`: the columns of [`history_header`] after
    /// `dt`) and write each snapshot with `write(folder, stem, t, state)`.
    /// Returns what `run` does and the snapshot times, those of the run
    /// `resume` continues included.
    fn run<S, R>(
        &self,
        resume: Option<Resume<S>>,
        mut check: impl FnMut(usize, f64, &S) + Send,
        (history, mut row): (&mut String, impl FnMut(&S) -> Vec<f64> + Send),
        mut write: impl FnMut(&Path, &str, f64, &S) -> Result<()> + Send,
        run: impl FnOnce(Hooks<S>) -> Result<R>,
    ) -> Result<(R, Vec<f64>)> {
        let (dir, every) = (self.out.join("snapshots"), self.outputs.every);
        if every.is_some() {
            // Inside the run's folder, whose manifest lists the snapshots
            // (prepare_dir cleared the earlier run's at the start).
            std::fs::create_dir_all(&dir)
                .map_err(|e| KfvsError::io("create output folder", &dir, e))?;
        }
        // A continued run's snapshots so far: the first state and one at
        // each multiple of `every`.
        let stem = |index: usize| format!("{}-{index:04}", self.method);
        let written = match (&resume, every) {
            (Some(r), Some(_)) => r.at.next_snapshot,
            _ => 0,
        };
        let times = (0..written).map(|k| (k, k as f64 * every.unwrap_or(0.0)));
        let mut snapshots: Vec<f64> = times.clone().map(|(_, t)| t).collect();
        let mut vti_files: Vec<(f64, String)> = times
            .map(|(k, t)| (t, format!("{}.vti", stem(k))))
            .collect();
        // A line at every tenth of t_end, from the first.
        let progress = Progress::new("{elapsed_precise} [{bar:30}] {msg}", 0);
        let mut on_event = |e: Event<'_, S>| -> Result<()> {
            if let Event::Progress {
                steps,
                t,
                wall_seconds,
            } = e
            {
                let rate = self.cells as f64 * steps as f64 / wall_seconds.max(1e-9);
                // The time still to go at the pace so far (in simulated time).
                let eta = wall_seconds * (self.t_end - t).max(0.0) / t.max(1e-300);
                let msg = format!(
                    "{}: step {steps} t = {t:.4e} / {:.4e}, {rate:.3e} cells/s, {wall_seconds:.1} s, ETA {eta:.1} s",
                    self.method, self.t_end
                );
                let fraction = (t / self.t_end).clamp(0.0, 1.0);
                let tenth = (fraction * 10.0 + 1e-9).floor() as usize;
                progress.show(((fraction * 1000.0) as u64, 1000), tenth, &msg, || {
                    msg.clone()
                });
            }
            if let Event::Check { steps, t, state } = e {
                check(steps, t, state);
            }
            if let Event::History {
                steps,
                t,
                dt,
                fallbacks,
                state,
            } = e
            {
                use std::fmt::Write;
                let _ = write!(history, "{},{steps},{t:.15e},{dt:.15e}", self.method);
                let values = row(state);
                for value in &values {
                    let _ = write!(history, ",{value:.15e}");
                }
                let _ = writeln!(history, ",{fallbacks}");
                if let ([mass, ..], [.., min_rho, min_p]) = (&values[..], &values[..]) {
                    if verbosity() == Verbosity::Verbose {
                        progress.println(&format!(
                            "{}: step {steps} t = {t:.6e} dt = {dt:.6e} mass = {mass:.12e} min_rho = {min_rho:.6e} min_p = {min_p:.6e}",
                            self.method
                        ));
                    }
                }
            }
            if let Event::Snapshot { index, t, state } = e {
                write(&dir, &stem(index), t, state)?;
                snapshots.push(t);
                if self.outputs.vtk {
                    vti_files.push((t, format!("{}.vti", stem(index))));
                    write_pvd(&dir.join(format!("{}.pvd", self.method)), &vti_files)?;
                }
            }
            Ok(())
        };
        let result = run(Hooks {
            every,
            history: Some(self.outputs.history_every),
            observer: Some(&mut on_event),
            resume,
        });
        progress.finish();
        Ok((result?, snapshots))
    }
}

/// How much the command line prints: `Quiet` no progress and no table (only
/// warnings and errors), `Normal`, `Verbose` also each run's time-series rows
/// (step, t, dt, mass, smallest density and pressure: the rows of
/// `history.csv`) and, off a terminal, a progress line at every progress event
/// (every [`crate::time_loop::PROGRESS_SECONDS`] of a run; every item of a
/// study) instead of one per tenth.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum Verbosity {
    Quiet,
    Normal,
    Verbose,
}

/// The process's [`Verbosity`] (set once by the command line).
static VERBOSITY: AtomicU8 = AtomicU8::new(Verbosity::Normal as u8);

pub fn set_verbosity(v: Verbosity) {
    VERBOSITY.store(v as u8, Ordering::Relaxed);
}

pub fn verbosity() -> Verbosity {
    match VERBOSITY.load(Ordering::Relaxed) {
        0 => Verbosity::Quiet,
        2 => Verbosity::Verbose,
        _ => Verbosity::Normal,
    }
}

/// A progress display on stderr: a bar drawn with a template on a terminal,
/// else a line at each new tenth of the way (the runs of a scene, the
/// studies), at every event with [`Verbosity::Verbose`], nothing with `Quiet`.
pub struct Progress {
    bar: Option<indicatif::ProgressBar>,
    /// The tenth whose line was printed last.
    last_tenth: AtomicUsize,
}

impl Progress {
    /// A display drawn with `template`, whose lines start after tenth
    /// `shown` (`usize::MAX`: at the first tenth, 0).
    pub fn new(template: &str, shown: usize) -> Self {
        let style = indicatif::ProgressStyle::with_template(template)
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
        let terminal = std::io::stderr().is_terminal() && verbosity() != Verbosity::Quiet;
        Progress {
            bar: terminal.then(|| indicatif::ProgressBar::new(0).with_style(style)),
            last_tenth: AtomicUsize::new(shown),
        }
    }

    /// Show `done` of `total` with `msg` on the bar; off a terminal, print
    /// `line()` when `tenth` is a new one.
    pub fn show(
        &self,
        (done, total): (u64, u64),
        tenth: usize,
        msg: &str,
        line: impl Fn() -> String,
    ) {
        match &self.bar {
            Some(bar) => {
                bar.set_length(total);
                bar.set_position(done);
                bar.set_message(msg.to_string());
            }
            None => match verbosity() {
                Verbosity::Quiet => {}
                Verbosity::Verbose => eprintln!("{}", line()),
                Verbosity::Normal => {
                    if self.last_tenth.swap(tenth, Ordering::Relaxed) != tenth {
                        eprintln!("{}", line())
                    }
                }
            },
        }
    }

    /// Print `line` on stderr above the bar (or alone, off a terminal).
    pub fn println(&self, line: &str) {
        match &self.bar {
            Some(bar) => bar.println(line),
            None => eprintln!("{line}"),
        }
    }

    /// Clear the bar.
    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}
