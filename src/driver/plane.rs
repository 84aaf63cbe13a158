//! The 2D part of the driver ([`super::Driven`] for a [`Scene2d`]): per
//! method, the state files (VTK and line cuts) of each snapshot
//! ([`super::Watch`]) and of the end, and the PNG images; the table of
//! throughput, minima and mass change.

use std::path::Path;
use std::time::Instant;

use super::{method_label, Driven, Runs, Watch};
use crate::config::Scene2d;
use crate::error::Result;
use crate::flux::FluxName;
use crate::gas::Gas;
use crate::grid::Kahan;
use crate::output::{write_npz, NpzArray, RunSummary, TotalsChange};
use crate::particles::{CellKinds, Mode};
use crate::scheme::Order;
use crate::two_d::output::{write_line_cut, write_vti, Cut};
use crate::two_d::{image, run2d_observed, run_particles2d_observed};
use crate::two_d::{Field, Grid2d, ParticleParams2d, State2d};

/// The fields of a state that the Python module keeps and `.npz` holds.
const KEPT: [Field; 5] = [Field::Rho, Field::U, Field::V, Field::P, Field::Temperature];

impl Driven for Scene2d {
    /// The gas and the grid.
    type Setup = (Gas, Grid2d);

    fn out(&self) -> &Path {
        &self.out
    }

    fn config_toml(&self) -> String {
        self.to_toml()
    }

    fn setup(&self) -> Result<(Gas, Grid2d)> {
        let (gas, grid) = (
            Gas::new(self.gamma),
            Grid2d::new(self.nx, self.ny, self.x_range, self.y_range),
        );
        let k = self.numerics.speed_coefficient(gas);
        let initial = self.initial_state(gas, &grid)?;
        let mut rate = 0.0f64;
        for j in 0..grid.ny {
            for i in 0..grid.nx {
                let w = initial.get(i, j).primitive(gas);
                let a = k * (w.p / w.rho).sqrt();
                rate = rate.max((w.u.abs() + a) / grid.dx + (w.v.abs() + a) / grid.dy);
            }
        }
        self.numerics.check_steps(self.t_end, rate)?;
        Ok((gas, grid))
    }

    fn methods(&self) -> Vec<(FluxName, Order)> {
        let orders = self.numerics.orders();
        let flux = self.numerics.flux.iter();
        flux.flat_map(|&f| orders.iter().map(move |&o| (f, o)))
            .collect()
    }

    fn cells(&self) -> Vec<usize> {
        vec![self.nx, self.ny]
    }

    /// Run one method from the scene's initial state (or a restart's
    /// checkpoint) and write its files.
    fn run_method(
        &self,
        &mut (gas, grid): &mut (Gas, Grid2d),
        flux: FluxName,
        order: Order,
        runs: &mut Runs,
    ) -> Result<()> {
        let (initial, n) = (self.initial_state(gas, &grid)?, &self.numerics);
        // Named as in 1D: a hybrid is particle regions in an fv scene.
        let method = match n.mode {
            Mode::Particles => format!("{flux}-particles"),
            Mode::Fv if !self.particle_regions.is_empty() => format!("{flux}-hybrid"),
            Mode::Fv => method_label(flux, order),
        };
        let Some((resume, mut oscillation)) = runs.start(&method, &initial)? else {
            return Ok(());
        };
        let totals0 = initial.totals(grid.dx, grid.dy);
        let params = n.params(flux, order, self.t_end, self.boundaries);
        let shape = [grid.nx, grid.ny];
        let fields =
            |state: &State2d| [Field::Rho, Field::P].map(|f| (f.name(), f.values(gas, state)));
        let cells = grid.nx * grid.ny;
        let outputs = runs.outputs(self.outputs);
        let watch = Watch::new(method.clone(), self.t_end, cells, &self.out, outputs);
        let check = |steps, t, state: &State2d| oscillation.check(steps, t, &fields(state), &shape);
        let (cfl, gamma) = (n.cfl, self.gamma);
        let scene = format!(
            "{} {method} {} x {}, CFL {cfl}, gamma {gamma}",
            self.case_name(),
            grid.nx,
            grid.ny
        );
        let options = image::ImageOptions {
            contours: self.contours,
            schlieren: self.schlieren,
        };
        let images = (self.images.as_slice(), options);
        let write = |dir: &Path, stem: &str, t, state: &State2d| {
            write_state(self, dir, stem, gas, &grid, state, t)?;
            if self.frames {
                image::write_field_pngs(dir, (stem, &scene, t), images, gas, &grid, state)?;
            }
            Ok(())
        };
        let start = Instant::now();
        let kinds = match n.mode {
            Mode::Fv => CellKinds::from_rectangles(&grid, &self.particle_regions),
            Mode::Particles => CellKinds::all(cells, true),
        };
        // Without a particle cell the run is the finite-volume solver itself.
        let history = (&mut runs.history, |s: &State2d| history_row(gas, &grid, s));
        let ((result, particle_stats), snapshots) =
            watch.run(resume, check, history, write, |hooks| {
                if kinds.count() == 0 {
                    Ok((run2d_observed(gas, grid, initial, &params, hooks)?, None))
                } else {
                    let pp = ParticleParams2d::from_parts(&params, &n.particles);
                    let p = run_particles2d_observed(gas, grid, initial, &pp, &kinds, hooks)?;
                    Ok((p.result, Some(p.stats)))
                }
            })?;
        let wall = start.elapsed().as_secs_f64();
        let state = &result.state;
        if runs.files {
            write_state(self, &self.out, &method, gas, &grid, state, result.t)?;
            let names = (method.as_str(), scene.as_str(), result.t);
            image::write_field_pngs(&self.out, names, images, gas, &grid, state)?;
        }
        runs.keep(&method, || {
            KEPT.map(|f| (f.name(), f.values(gas, state))).into()
        });
        let totals = state.totals(grid.dx, grid.dy);
        let min = [Field::Rho, Field::P].map(|f| {
            f.values(gas, state)
                .into_iter()
                .fold(f64::INFINITY, f64::min)
        });
        let change = TotalsChange {
            mass: totals.rho - totals0.rho,
            momentum: vec![totals.mom_x - totals0.mom_x, totals.mom_y - totals0.mom_y],
            energy: totals.e_total - totals0.e_total,
        };
        let mut summary = RunSummary::of(method, n.limiter, &result, cells, wall, min, change);
        // The indicators of the last state; a stopped run's checkpoint keeps
        // them as they were before it.
        let watched = oscillation.clone();
        oscillation.check(result.steps, result.t, &fields(state), &shape);
        summary.set_oscillation(oscillation, particle_stats.is_none());
        summary.snapshots = snapshots;
        summary.particles = particle_stats;
        runs.record(summary, &result, watched);
        Ok(())
    }

    /// The table of throughput, minima and mass change per method.
    fn table(&self, _: &(Gas, Grid2d), runs: &[RunSummary]) -> String {
        let mut t = format!(
            "{} {} x {} cfl = {} t_end = {} gamma = {}\n",
            self.case_name(),
            self.nx,
            self.ny,
            self.numerics.cfl,
            self.t_end,
            self.gamma
        );
        t += &format!(
            "{:<26} {:>7} {:>10} {:>12} {:>12} {:>12} {:>12}  status\n",
            "method", "steps", "wall_ms", "cells_per_s", "min_rho", "min_p", "d_mass"
        );
        for r in runs {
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
}

/// The totals (mass, momentum along x and y, energy) and the smallest
/// density and pressure of `state`, a row of `history.csv`.
fn history_row(gas: Gas, grid: &Grid2d, state: &State2d) -> Vec<f64> {
    // One pass, Kahan sums in cell order (the same bits for any thread count).
    let (mut totals, mut min) = ([Kahan::default(); 4], [f64::INFINITY; 2]);
    for j in 0..grid.ny {
        for i in 0..grid.nx {
            let c = state.get(i, j);
            for (total, v) in totals.iter_mut().zip([c.rho, c.mom_x, c.mom_y, c.e_total]) {
                total.add(v);
            }
            min = [min[0].min(c.rho), min[1].min(c.primitive(gas).p)];
        }
    }
    let totals = totals.map(|t| t.value() * grid.dx * grid.dy);
    vec![totals[0], totals[1], totals[2], totals[3], min[0], min[1]]
}

/// Write the state files of one method at one time: VTK, the NumPy archive
/// (cell centres `x`, `y`, the fields as `ny x nx` arrays, row `j` at
/// `y[j]`, and `t`) and the cuts into `dir`, named `<stem>.vti`,
/// `<stem>.npz` and `<stem>-cut-<cut>.csv`.
fn write_state(
    scene: &Scene2d,
    dir: &Path,
    stem: &str,
    gas: Gas,
    grid: &Grid2d,
    state: &State2d,
    t: f64,
) -> Result<()> {
    if scene.outputs.vtk {
        write_vti(&dir.join(format!("{stem}.vti")), gas, grid, state, t)?;
    }
    if scene.outputs.npz {
        let shape = vec![grid.ny, grid.nx];
        let mut arrays: Vec<NpzArray> = vec![
            (
                "x",
                vec![grid.nx],
                (0..grid.nx).map(|i| grid.x(i)).collect(),
            ),
            (
                "y",
                vec![grid.ny],
                (0..grid.ny).map(|j| grid.y(j)).collect(),
            ),
        ];
        for f in KEPT {
            arrays.push((f.name(), shape.clone(), f.values(gas, state)));
        }
        arrays.push(("t", vec![], vec![t]));
        write_npz(&dir.join(format!("{stem}.npz")), arrays)?;
    }
    for spec in &scene.cuts {
        let cut: Cut = spec.parse()?;
        let path = dir.join(format!("{stem}-{}.csv", cut.file_stem()));
        write_line_cut(&path, gas, grid, state, cut)?;
    }
    Ok(())
}
