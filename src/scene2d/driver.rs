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

use crate::config::Scene2d;
use crate::driver::method_label;
use crate::error::{KfvsError, Result};
use crate::flux::FluxName;
use crate::gas::Gas;
use crate::output::{prepare_dir, write_text, RunSummary, TotalsChange};
use crate::particles::{CellKinds, Mode};
use crate::scheme::Order;
use crate::time_loop::{Event, RunParams};
use crate::two_d::output::{write_line_cut, write_pvd, write_vti, Cut};
use crate::two_d::{image, Grid2d, ParticleParams2d, State2d};

#[derive(Debug, Clone, Serialize)]
struct Summary2d<'a> {
    kfvs_version: &'static str,
    config: &'a Scene2d,
    runs: &'a [RunSummary],
}

/// What a 2D scene did, for printing.
#[derive(Debug, Clone)]
pub struct Report2d {
    pub scene: Scene2d,
    pub runs: Vec<RunSummary>,
}

impl Report2d {
    pub fn table(&self) -> String {
        let s = &self.scene;
        let mut t = format!(
            "{} {} x {} cfl = {} t_end = {} gamma = {}\n",
            s.case_name(),
            s.nx,
            s.ny,
            s.numerics.cfl,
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
                r.failure.as_ref().map_or(&r.status, |f| &f.message)
            );
        }
        t
    }

    pub fn failures(&self) -> Vec<String> {
        self.runs
            .iter()
            .filter_map(RunSummary::failure_line)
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
    for &flux in &scene.numerics.flux {
        for order in scene.numerics.orders() {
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

fn write_summary(scene: &Scene2d, runs: &[RunSummary]) -> Result<()> {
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
) -> Result<RunSummary> {
    // A hybrid (particle regions in an fv scene) is named as in 1D.
    let hybrid = scene.numerics.mode == Mode::Fv && !scene.particle_regions.is_empty();
    let method = if hybrid {
        format!("{flux}-hybrid")
    } else {
        method_label_2d(flux, order, scene.numerics.mode)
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
    let mut params = RunParams {
        threads: scene.numerics.threads,
        ..RunParams::new(flux, scene.numerics.cfl, scene.t_end, scene.boundaries)
    };
    if order == Order::Second {
        params = params.second_order(scene.numerics.limiter);
    }
    let mut on_event = |e: Event<'_, State2d>| -> Result<()> {
        match e {
            Event::Progress {
                steps,
                t,
                wall_seconds,
            } => progress.update(steps, t, wall_seconds),
            Event::Snapshot { index, t, state } => {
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
    let kinds = match scene.numerics.mode {
        Mode::Fv => CellKinds::from_rectangles(&grid, &scene.particle_regions),
        Mode::Particles => CellKinds::all(grid.nx * grid.ny, true),
    };
    // Without a particle cell the run is the finite-volume solver itself.
    let (result, particle_stats) = if kinds.count() == 0 {
        let r =
            crate::two_d::run2d_observed(gas, grid, initial, &params, scene.every, &mut on_event)?;
        (r, None)
    } else {
        let p = crate::two_d::run_particles2d_observed(
            gas,
            grid,
            initial,
            &ParticleParams2d::from_parts(&params, &scene.numerics.particles),
            &kinds,
            scene.every,
            &mut on_event,
        )?;
        (p.result, Some(p.stats))
    };
    progress.finish();
    let wall = start.elapsed().as_secs_f64();
    let state = &result.state;
    write_state(scene, &scene.out, &method, gas, &grid, state, result.t)?;
    for &field in &scene.images {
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
    let change = TotalsChange {
        mass: totals.rho - totals0.rho,
        momentum: vec![totals.mom_x - totals0.mom_x, totals.mom_y - totals0.mom_y],
        energy: totals.e_total - totals0.e_total,
    };
    let mut summary = RunSummary::of(
        method,
        scene.numerics.limiter,
        &result,
        grid.nx * grid.ny,
        wall,
        [min_rho, min_p],
        change,
    );
    summary.snapshots = snapshots;
    summary.particles = particle_stats;
    Ok(summary)
}
