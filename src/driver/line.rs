//! The 1D part of the driver ([`super::Driven`] for a [`RunConfig`]): the
//! exact solution (the reference of the L1 errors when no wave reached a
//! non-transmissive end by `t_end`), the state files of each snapshot
//! ([`super::Watch`]) and of the end (the CSV profile `<method>.csv`, the
//! VTK image `<method>.vti` and on request the NumPy archive `<method>.npz`),
//! `exact.csv` (and `exact.npz`), the particle or hybrid twin of
//! each first-order kinetic method, the figures `density.png`, `velocity.png`, `temperature.png`, and
//! the table of L1 errors.

use std::path::Path;

use super::{Driven, Runs, Watch};
use crate::analysis::{l1_errors, line_fields, ranges, L1Errors, Oscillation};
use crate::boundary::Side;
use crate::checkpoint::Series;
use crate::config::RunConfig;
use crate::error::{KfvsError, Result};
use crate::flux::FluxName;
use crate::gas::{Gas, Primitive};
use crate::grid::{Grid, Kahan, State};
use crate::output::{self, RunSummary, TotalsChange};
use crate::particles::line::primitives_with_vacuum;
use crate::particles::{self, CellKinds, Mode};
use crate::riemann::ExactRiemann;
use crate::scheme::{Order, FV_CFL_LIMIT};
use crate::solver::run_observed;
use crate::time_loop::{Hooks, RunParams};
use crate::two_d::Primitive2d;

/// The name of a method in file names, tables and CSV: the flux at first
/// order, `<flux>-o2` at second order.
pub fn method_label(flux: FluxName, order: Order) -> String {
    match order {
        Order::First => flux.to_string(),
        Order::Second => format!("{flux}-o2"),
        Order::Third => format!("{flux}-o3"),
    }
}

/// The totals (mass, momentum, energy) and the smallest density and
/// pressure of `s`, a row of `history.csv` (a particle cell left empty is
/// vacuum: density and pressure 0).
fn history_row(gas: Gas, grid: Grid, s: &State) -> Vec<f64> {
    // One pass, Kahan sums in cell order (the same bits for any thread count).
    let (mut totals, mut min) = ([Kahan::default(); 3], [f64::INFINITY; 2]);
    for i in 0..s.n() {
        let c = s.get(i);
        for (total, v) in totals.iter_mut().zip([c.rho, c.mom, c.e_total]) {
            total.add(v);
        }
        let p = if c.rho == 0.0 {
            0.0
        } else {
            gas.primitive(&c).p
        };
        min = [min[0].min(c.rho), min[1].min(p)];
    }
    let totals = totals.map(|t| t.value() * grid.dx);
    vec![totals[0], totals[1], totals[2], min[0], min[1]]
}

/// What the methods of a 1D scene share.
pub struct Line {
    gas: Gas,
    grid: Grid,
    x: Vec<f64>,
    initial: Vec<Primitive>,
    exact: ExactRiemann,
    exact_cells: Vec<Primitive>,
    exact_is_reference: bool,
    /// Every profile run so far, with its legend, for the figures.
    drawn: Vec<(String, Vec<Primitive>)>,
    /// Whether the states are written as VTK and as NumPy archives too.
    vtk: bool,
    npz: bool,
}

impl Line {
    /// Write `cells` at time `t` as a NumPy archive: the arrays of
    /// [`profile_fields`] and `t`.
    fn write_npz(&self, path: &Path, t: f64, cells: &[Primitive]) -> Result<()> {
        let n = cells.len();
        let fields = profile_fields(&self.x, cells).into_iter();
        let mut arrays: Vec<output::NpzArray> = fields
            .map(|(name, values)| (name, vec![n], values))
            .collect();
        arrays.push(("t", vec![], vec![t]));
        output::write_npz(path, arrays)
    }

    /// Write the state files of one method at time `t` into `dir`: the
    /// profile `<stem>.csv` of `cells`; with `npz`, `<stem>.npz` of its
    /// [`profile_fields`] and `t`; with VTK, `<stem>.vti`, an image of
    /// `n x 1` cells from `(x_min, 0)`, spacing `dx` both ways.
    fn write_state(&self, dir: &Path, stem: &str, t: f64, cells: &[Primitive]) -> Result<()> {
        output::write_profile(&dir.join(format!("{stem}.csv")), self.gas, &self.x, cells)?;
        if self.npz {
            self.write_npz(&dir.join(format!("{stem}.npz")), t, cells)?;
        }
        if !self.vtk {
            return Ok(());
        }
        let g = &self.grid;
        let image = ([g.n, 1], [g.x_min, 0.0], [g.dx, g.dx]);
        let path = dir.join(format!("{stem}.vti"));
        output::write_cells_vti(&path, self.gas, image, t, |i, _| {
            let w = cells[i];
            let e_total = self.gas.conserved(&w).e_total;
            (Primitive2d::new(w.rho, w.u, 0.0, w.p), e_total)
        })
    }
}

/// A profile as named fields: `x, rho, u, p, T` (`T = p/rho`).
pub fn profile_fields(x: &[f64], cells: &[Primitive]) -> Vec<(&'static str, Vec<f64>)> {
    let field = |f: fn(&Primitive) -> f64| cells.iter().map(f).collect();
    vec![
        ("x", x.to_vec()),
        ("rho", field(|w| w.rho)),
        ("u", field(|w| w.u)),
        ("p", field(|w| w.p)),
        ("T", field(Primitive::temperature)),
    ]
}

impl RunConfig {
    /// The exact solution of the run's Riemann problem, or why there is none.
    pub fn exact(&self) -> Result<ExactRiemann> {
        let problem = self.problem();
        ExactRiemann::new(Gas::new(problem.gamma), problem.left, problem.right).map_err(|e| {
            KfvsError::invalid("Riemann problem", format!("{problem:?}"), e.to_string())
        })
    }
}

impl Driven for RunConfig {
    type Setup = Line;

    fn out(&self) -> &Path {
        &self.out
    }

    fn config_toml(&self) -> String {
        self.to_toml()
    }

    fn setup(&self) -> Result<Line> {
        let problem = self.problem();
        let gas = Gas::new(problem.gamma);
        let grid = Grid::new(self.n, problem.domain[0], problem.domain[1]);
        let x = grid.centres();
        let initial = problem.initial_cells(&grid);
        let k = self.numerics.speed_coefficient(gas);
        let speed = initial
            .iter()
            .map(|w| w.u.abs() + k * w.temperature().sqrt());
        let rate = speed.fold(0.0, f64::max) / grid.dx;
        self.numerics.check_steps(problem.t_end, rate)?;
        let exact = self.exact()?;
        let exact_cells = exact.sample_at(&x, problem.x0, problem.t_end);
        let boundaries = self.boundaries();
        let (s_min, s_max) = exact.wave_speeds();
        let inside = problem.x0 + s_min * problem.t_end >= grid.x_min
            && problem.x0 + s_max * problem.t_end <= grid.x_max;
        let transmissive =
            boundaries.left == Side::Transmissive && boundaries.right == Side::Transmissive;
        Ok(Line {
            gas,
            grid,
            x,
            initial,
            exact,
            exact_cells,
            exact_is_reference: inside || transmissive,
            drawn: Vec::new(),
            vtk: self.outputs.vtk,
            npz: self.outputs.npz,
        })
    }

    fn methods(&self) -> Vec<(FluxName, Order)> {
        let orders = self.numerics.orders();
        orders
            .into_iter()
            .flat_map(|o| self.numerics.flux.iter().map(move |&f| (f, o)))
            .collect()
    }

    fn cells(&self) -> Vec<usize> {
        vec![self.n]
    }

    fn run_method(
        &self,
        l: &mut Line,
        flux: FluxName,
        order: Order,
        runs: &mut Runs,
    ) -> Result<()> {
        let (gas, grid, initial) = (l.gas, l.grid, &l.initial);
        let n = &self.numerics;
        let particle_params = n.params(flux, order, self.t_end, self.boundaries());
        // Particles may go past the one-cell limit; their finite-volume
        // companion runs at that limit instead (and says so).
        let companion_cfl =
            (n.mode == Mode::Particles && n.cfl > FV_CFL_LIMIT).then_some(FV_CFL_LIMIT);
        let params = RunParams {
            cfl: companion_cfl.unwrap_or(n.cfl),
            ..particle_params
        };
        let start = State::from_primitive(gas, initial);
        let start_totals = start.totals(grid.dx);
        let shape = [grid.n];
        let check = |o: &mut Oscillation, steps, t, s: &State| {
            let fields = line_fields(&primitives_with_vacuum(s, gas));
            o.check(steps, t, &fields, &shape);
        };
        let write = |dir: &Path, stem: &str, t, s: &State| {
            l.write_state(dir, stem, t, &primitives_with_vacuum(s, gas))
        };
        // The particle form is the first-order kinetic scheme's twin: particle
        // cells only when the scene asks for them.
        let twin = self.has_particles() && flux.is_kinetic() && order == Order::First;
        let kinds = match n.mode {
            Mode::Particles => CellKinds::all(grid.n, twin),
            Mode::Fv => CellKinds::from_regions(&grid, &self.particle_regions),
        };
        let label = match n.mode {
            Mode::Particles => "particles",
            Mode::Fv => "hybrid",
        };
        let legend = match order {
            Order::First => flux.to_string(),
            Order::Second => format!("{flux} (2nd order, {})", n.limiter),
            Order::Third => format!("{flux} (WENO5-Z + SSP-RK3)"),
        };
        // The finite-volume run, then its particle twin: (method, legend,
        // particle cells, cfl when it is not the scene's).
        let mut variants = vec![(method_label(flux, order), legend, None, companion_cfl)];
        if twin && kinds.count() > 0 {
            let twin = (format!("{flux}-{label}"), format!("{flux} ({label})"));
            variants.push((twin.0, twin.1, Some(&kinds), None));
        }
        let exact_ranges = l
            .exact_is_reference
            .then(|| ranges(&line_fields(&l.exact_cells)));
        let mut drawn = Vec::new();
        for (method, legend, kinds, cfl) in variants {
            let Some((resume, mut watched)) = runs.start(&method, &start)? else {
                continue;
            };
            let checked = |steps, t, s: &State| check(&mut watched, steps, t, s);
            let run = |hooks: Hooks<'_, State>| match kinds {
                None => run_observed(gas, grid, initial, &params, hooks).map(|r| (r, None)),
                Some(kinds) => {
                    let (pp, params) = (&n.particles, &particle_params);
                    let p = particles::run_particles_observed(
                        gas, grid, initial, params, pp, kinds, hooks,
                    )?;
                    Ok((p.result, Some(p.stats)))
                }
            };
            let outputs = runs.outputs(self.outputs);
            let watch = Watch::new(method.clone(), self.t_end, grid.n, &self.out, outputs);
            let history = (&mut runs.history, |s: &State| history_row(gas, grid, s));
            let ((result, particle_stats), snapshots) =
                watch.run(resume, checked, history, write, run)?;
            let cells = match particle_stats {
                None => result.primitives(),
                Some(_) => primitives_with_vacuum(&result.state, gas),
            };
            if runs.files {
                l.write_state(&self.out, &method, result.t, &cells)?;
            }
            runs.keep(&method, || profile_fields(&l.x, &cells));
            // The indicators of the last state; a stopped run's checkpoint
            // keeps them as they were before it.
            let mut oscillation = watched.clone();
            let fields = line_fields(&cells);
            oscillation.check(result.steps, result.t, &fields, &shape);
            if let Some(ranges) = exact_ranges {
                oscillation.against(result.steps, result.t, &fields, &ranges, &shape);
            }
            let change = result.state.totals(grid.dx) - start_totals;
            let change = TotalsChange {
                mass: change.rho,
                momentum: vec![change.mom],
                energy: change.e_total,
            };
            let min = cells
                .iter()
                .fold([f64::INFINITY; 2], |m, w| [m[0].min(w.rho), m[1].min(w.p)]);
            let mut summary = RunSummary::of(
                method,
                n.limiter,
                &result,
                grid.n,
                result.wall_seconds,
                min,
                change,
            );
            let stopped = result.failure.is_some() || result.interrupted.is_some();
            summary.l1 = (l.exact_is_reference && !stopped)
                .then(|| l1_errors(grid.dx, &cells, &l.exact_cells));
            summary.set_oscillation(oscillation, particle_stats.is_none());
            summary.particles = particle_stats;
            summary.cfl = cfl;
            summary.snapshots = snapshots;
            runs.record(summary, &result, watched);
            let legend = match result.failure {
                None => legend,
                Some(_) => format!("{legend} (failed at t = {:.4})", result.t),
            };
            // A stopped run is drawn when it has finished (after a restart);
            // the runs after it wait for the restart too.
            if result.interrupted.is_some() {
                break;
            }
            drawn.push((legend, cells));
        }
        l.drawn.extend(drawn);
        Ok(())
    }

    /// The profiles drawn so far, `rho, u, p` per cell.
    fn carried(l: &Line) -> Vec<Series> {
        let series = l.drawn.iter().map(|(name, cells)| Series {
            name: name.clone(),
            values: cells.iter().flat_map(|w| [w.rho, w.u, w.p]).collect(),
        });
        series.collect()
    }

    fn restore(l: &mut Line, series: &[Series]) {
        l.drawn = series
            .iter()
            .map(|s| {
                let cells = s.values.chunks_exact(3);
                let cells = cells.map(|w| Primitive::new(w[0], w[1], w[2]));
                (s.name.clone(), cells.collect())
            })
            .collect();
    }

    /// `exact.csv` and the three figures: every profile over the exact
    /// solution (when it is the reference), drawn finely enough to show its
    /// discontinuities sharply.
    fn finish(&self, l: &Line) -> Result<()> {
        output::write_profile(&self.out.join("exact.csv"), l.gas, &l.x, &l.exact_cells)?;
        if l.npz {
            l.write_npz(&self.out.join("exact.npz"), self.t_end, &l.exact_cells)?;
        }
        let fine = Grid::new(2000.max(2 * self.n).min(20_000), l.grid.x_min, l.grid.x_max);
        let exact_x = fine.centres();
        let exact_fine = l.exact.sample_at(&exact_x, self.x0, self.t_end);
        let case = self.case.as_deref().unwrap_or("custom");
        let (cfl, gamma) = (self.numerics.cfl, self.gamma);
        let subtitle = format!(
            "t_end = {}, n = {}, CFL = {cfl}, gamma = {gamma}",
            self.t_end, self.n
        );
        output::write_figures(
            &self.out,
            (
                &format!("{case}, n = {}, t = {}", self.n, self.t_end),
                &subtitle,
            ),
            &l.x,
            &l.drawn,
            (
                &exact_x,
                l.exact_is_reference.then_some(exact_fine.as_slice()),
            ),
            self.n <= 200,
        )
    }

    fn exact_is_reference(l: &Line) -> Option<bool> {
        Some(l.exact_is_reference)
    }

    /// The table of L1 errors per method.
    fn table(&self, l: &Line, runs: &[RunSummary]) -> String {
        let mut s = format!(
            "{} n = {} cfl = {} t_end = {} gamma = {}  (L1 = sum dx |q - q_exact|)\n",
            self.case.as_deref().unwrap_or("custom problem"),
            self.n,
            self.numerics.cfl,
            self.t_end,
            self.gamma
        );
        s += &format!(
            "{:<22} {:>7} {:>10} {:>12} {:>12} {:>12} {:>12}  status\n",
            "method", "steps", "wall_ms", "L1_rho", "L1_u", "L1_p", "L1_T"
        );
        for r in runs {
            let e = |f: fn(&L1Errors) -> f64| {
                r.l1.as_ref()
                    .map(|l| format!("{:>12.5e}", f(l)))
                    .unwrap_or(format!("{:>12}", "-"))
            };
            s += &format!(
                "{:<22} {:>7} {:>10.2} {} {} {} {}  {}\n",
                r.method,
                r.steps,
                r.wall_seconds * 1e3,
                e(|l| l.rho),
                e(|l| l.u),
                e(|l| l.p),
                e(|l| l.t),
                r.status
            );
        }
        if let Some(cfl) = runs.iter().find_map(|r| r.cfl) {
            s += &format!(
                "(finite-volume runs at cfl = {cfl}, their one-cell limit; the particle runs at cfl = {})\n",
                self.numerics.cfl
            );
        }
        if !l.exact_is_reference {
            s += "(no errors: a wave reached a non-transmissive boundary before t_end, so the exact solution of the Riemann problem is no reference)\n";
        }
        s
    }
}
