//! Runs a resolved 2D scene end to end: every method (flux x order), with
//! snapshots every `every` in time (VTK and cuts in `snapshots/`, with a
//! ParaView series `snapshots/<method>.pvd` rewritten at each), a progress line, and at the end the PNG
//! images, the VTK file, the line cuts, `summary.json` and `config.toml`.
//!
//! A run that reaches a non-physical state stops with its step, time and
//! cell; what it had written stays, and its last good state is written like a
//! finished one (the caller exits with code 3). Prints only the progress line
//! (stderr); the caller gets a [`Report2d`].

use std::io::IsTerminal;
use std::path::Path;
use std::time::Instant;

use serde::Serialize;

use super::config::Scene2d;
use crate::driver::method_label;
use crate::error::{KfvsError, Result};
use crate::flux::FluxName;
use crate::gas::Gas;
use crate::output::{prepare_dir, write_text, TotalsChange};
use crate::particles::{CellKinds, Mode};
use crate::scheme::Order;
use crate::two_d::output::{write_line_cut, write_pvd, write_vti, Cut};
use crate::two_d::{image, Event2d, Grid2d, ParticleParams2d, RunParams2d, State2d};

/// The record of one method's 2D run in `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct Run2dSummary {
    pub method: String,
    pub flux: String,
    pub order: u8,
    pub limiter: Option<String>,
    /// `ok` or `failed`.
    pub status: String,
    pub steps: usize,
    pub t: f64,
    pub wall_seconds: f64,
    /// Cell updates per second of wall time (`nx ny steps / wall`).
    pub cells_per_s: f64,
    /// Smallest density and pressure of the last state.
    pub min_rho: f64,
    pub min_p: f64,
    /// Change of the totals `sum U dx dy` (mass, x and y momentum, energy)
    /// over the run: round-off on periodic domains, boundary fluxes otherwise.
    pub totals_change: TotalsChange,
    /// Snapshots written (times).
    pub snapshots: Vec<f64>,
    pub failure: Option<String>,
}

#[derive(Debug, Clone, Serialize)]
struct Summary2d<'a> {
    kfvs_version: &'static str,
    config: &'a Scene2d,
    runs: &'a [Run2dSummary],
}

/// What a 2D scene did, for printing.
#[derive(Debug, Clone)]
pub struct Report2d {
    pub scene: Scene2d,
    pub runs: Vec<Run2dSummary>,
}

impl Report2d {
    pub fn table(&self) -> String {
        let s = &self.scene;
        let mut t = format!(
            "{} {} x {} cfl = {} t_end = {} gamma = {}\n",
            s.case_name(),
            s.nx,
            s.ny,
            s.cfl,
            s.t_end,
            s.gamma
        );
        t += &format!(
            "{:<26} {:>7} {:>10} {:>12} {:>12} {:>12} {:>12}  status\n",
            "method", "steps", "wall_ms", "cells_per_s", "min_rho", "min_p", "d_mass"
        );
        for r in &self.runs {
            t += &format!(
                "{:<26} {:>7} {:>10.1} {:>12.4e} {:>12.5e} {:>12.5e} {:>12.3e}  {}\n",
                r.method,
                r.steps,
                r.wall_seconds * 1e3,
                r.cells_per_s,
                r.min_rho,
                r.min_p,
                r.totals_change.mass,
                r.failure.as_deref().unwrap_or(&r.status)
            );
        }
        t
    }

    pub fn failures(&self) -> Vec<String> {
        self.runs
            .iter()
            .filter_map(|r| r.failure.as_ref().map(|f| format!("{}: {f}", r.method)))
            .collect()
    }
}

/// The name of a 2D method in file names: as 1D, `-particles` in particle mode.
pub fn method_label_2d(flux: FluxName, order: Order, mode: Mode) -> String {
    match mode {
        Mode::Fv => method_label(flux, order),
        Mode::Particles => format!("{flux}-particles"),
    }
}

/// Run every method of `scene` and write its outputs into `scene.out`.
pub fn execute(scene: &Scene2d) -> Result<Report2d> {
    prepare_dir(&scene.out)?;
    write_text(&scene.out.join("config.toml"), &scene.to_toml())?;
    let gas = Gas::new(scene.gamma);
    let grid = Grid2d::new(scene.nx, scene.ny, scene.x_range, scene.y_range);
    let mut runs = Vec::new();
    for &flux in &scene.flux {
        for order in scene.orders() {
            let initial = scene.initial_state(gas, &grid)?;
            let summary = run_method(scene, gas, grid, initial, flux, order)?;
            runs.push(summary);
            write_summary(scene, &runs)?;
        }
    }
    Ok(Report2d {
        scene: scene.clone(),
        runs,
    })
}

fn write_summary(scene: &Scene2d, runs: &[Run2dSummary]) -> Result<()> {
    let path = scene.out.join("summary.json");
    let summary = Summary2d {
        kfvs_version: env!("CARGO_PKG_VERSION"),
        config: scene,
        runs,
    };
    let text = serde_json::to_string_pretty(&summary)
        .map_err(|e| KfvsError::io("write", &path, e.into()))?;
    write_text(&path, &(text + "\n"))
}

/// Write the state files of one method at one time: VTK and the cuts into
/// `dir`, named `<stem>.vti` and `<stem>-cut-<cut>.csv`.
fn write_state(
    scene: &Scene2d,
    dir: &Path,
    stem: &str,
    gas: Gas,
    grid: &Grid2d,
    state: &State2d,
    t: f64,
) -> Result<()> {
    if scene.vtk {
        write_vti(&dir.join(format!("{stem}.vti")), gas, grid, state, t)?;
    }
    for spec in &scene.cuts {
        let cut: Cut = spec.parse()?;
        let path = dir.join(format!("{stem}-{}.csv", cut.file_stem()));
        write_line_cut(&path, gas, grid, state, cut)?;
    }
    Ok(())
}

/// A progress line: a bar on a terminal, else a line at every tenth of `t_end`.
struct Progress {
    bar: Option<indicatif::ProgressBar>,
    next_tenth: usize,
    method: String,
    t_end: f64,
    cells: f64,
}

impl Progress {
    fn new(method: &str, t_end: f64, cells: f64) -> Self {
        let bar = std::io::stderr().is_terminal().then(|| {
            let bar = indicatif::ProgressBar::new(1000);
            bar.set_style(
                indicatif::ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {msg}")
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            bar
        });
        Self {
            bar,
            next_tenth: 1,
            method: method.to_string(),
            t_end,
            cells,
        }
    }

    fn update(&mut self, steps: usize, t: f64, wall: f64) {
        let rate = self.cells * steps as f64 / wall.max(1e-9);
        let msg = format!(
            "{}: step {steps} t = {t:.4e} / {:.4e}, {rate:.3e} cells/s",
            self.method, self.t_end
        );
        let fraction = (t / self.t_end).clamp(0.0, 1.0);
        match &self.bar {
            Some(bar) => {
                bar.set_position((fraction * 1000.0) as u64);
                bar.set_message(msg);
            }
            None => {
                let tenth = (fraction * 10.0 + 1e-9).floor() as usize;
                if tenth >= self.next_tenth {
                    eprintln!("{msg}");
                    self.next_tenth = tenth + 1;
                }
            }
        }
    }

    fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

fn run_method(
    scene: &Scene2d,
    gas: Gas,
    grid: Grid2d,
    initial: State2d,
    flux: FluxName,
    order: Order,
) -> Result<Run2dSummary> {
    // A hybrid (particle regions in an fv scene) is named as in 1D.
    let hybrid = scene.mode == Mode::Fv && !scene.particle_regions.is_empty();
    let method = if hybrid {
        format!("{flux}-hybrid")
    } else {
        method_label_2d(flux, order, scene.mode)
    };
    let cells = (grid.nx * grid.ny) as f64;
    let totals0 = initial.totals(grid.dx, grid.dy);
    let snapshot_dir = scene.out.join("snapshots");
    if scene.every.is_some() {
        prepare_dir(&snapshot_dir)?;
    }
    let mut snapshots = Vec::new();
    let mut vti_files: Vec<(f64, String)> = Vec::new();
    let mut progress = Progress::new(&method, scene.t_end, cells);
    let mut params = RunParams2d {
        threads: scene.threads,
        ..RunParams2d::new(flux, scene.cfl, scene.t_end, scene.boundaries)
    };
    if order == Order::Second {
        params = params.second_order(scene.limiter);
    }
    let mut on_event = |e: Event2d<'_>| -> Result<()> {
        match e {
            Event2d::Progress {
                steps,
                t,
                wall_seconds,
            } => progress.update(steps, t, wall_seconds),
            Event2d::Snapshot { index, t, state } => {
                let stem = format!("{method}-{index:04}");
                write_state(scene, &snapshot_dir, &stem, gas, &grid, state, t)?;
                snapshots.push(t);
                if scene.vtk {
                    // The series so far, so that ParaView can play a run that
                    // was stopped.
                    vti_files.push((t, format!("{stem}.vti")));
                    let list: Vec<(f64, &str)> =
                        vti_files.iter().map(|(t, f)| (*t, f.as_str())).collect();
                    write_pvd(&snapshot_dir.join(format!("{method}.pvd")), &list)?;
                }
            }
        }
        Ok(())
    };
    let start = Instant::now();
    let kinds = match scene.mode {
        Mode::Fv => CellKinds::from_rectangles(&grid, &scene.particle_regions),
        Mode::Particles => CellKinds::all(grid.nx * grid.ny, true),
    };
    // Without a particle cell the run is the finite-volume solver itself.
    let result = if kinds.count() == 0 {
        crate::two_d::run2d_observed(gas, grid, initial, &params, scene.every, &mut on_event)?
    } else {
        crate::two_d::run_particles2d_observed(
            gas,
            grid,
            initial,
            &ParticleParams2d::from_parts(&params, &scene.particle_params()),
            &kinds,
            scene.every,
            &mut on_event,
        )?
        .result
    };
    progress.finish();
    let wall = start.elapsed().as_secs_f64();
    let state = &result.state;
    write_state(scene, &scene.out, &method, gas, &grid, state, result.t)?;
    for field in scene.fields() {
        let title = image::field_title(
            &format!("{} {method} {} x {}", scene.case_name(), grid.nx, grid.ny),
            field,
            result.t,
        );
        image::draw_field_png(
            &scene.out.join(format!("{method}-{}.png", field.name())),
            gas,
            &grid,
            state,
            field,
            &title,
        )?;
    }
    let totals = state.totals(grid.dx, grid.dy);
    let (mut min_rho, mut min_p) = (f64::INFINITY, f64::INFINITY);
    for j in 0..grid.ny {
        for i in 0..grid.nx {
            let w = state.get(i, j).primitive(gas);
            min_rho = min_rho.min(w.rho);
            min_p = min_p.min(w.p);
        }
    }
    Ok(Run2dSummary {
        method,
        flux: flux.to_string(),
        order: order.number(),
        limiter: (order == Order::Second).then(|| scene.limiter.to_string()),
        status: if result.failure.is_some() {
            "failed"
        } else {
            "ok"
        }
        .into(),
        steps: result.steps,
        t: result.t,
        wall_seconds: wall,
        cells_per_s: cells * result.steps as f64 / result.wall_seconds.max(1e-12),
        min_rho,
        min_p,
        totals_change: TotalsChange {
            mass: totals.rho - totals0.rho,
            momentum: vec![totals.mom_x - totals0.mom_x, totals.mom_y - totals0.mom_y],
            energy: totals.e_total - totals0.e_total,
        },
        snapshots,
        failure: result.failure.map(|f| f.to_string()),
    })
}
