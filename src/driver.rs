//! Runs a resolved configuration end to end: every flux, the exact reference,
//! errors, and all output files. Used by `kfvs riemann` and `kfvs run`.
//! Prints nothing; the caller gets a [`Report`].

use crate::analysis::{l1_errors, L1Errors};
use crate::boundary::Side;
use crate::config::RunConfig;
use crate::error::{KfvsError, Result};
use crate::flux::FluxName;
use crate::gas::{Gas, Primitive};
use crate::grid::Grid;
use crate::output::{self, Profile, RunSummary, Summary};
use crate::particles::{self, CellKinds, Mode};
use crate::riemann::ExactRiemann;
use crate::scheme::Order;
use crate::solver::run;
use crate::time_loop::RunParams;

/// The name of a method in file names, tables and CSV: the flux at first
/// order, `<flux>-o2` at second order.
pub fn method_label(flux: FluxName, order: Order) -> String {
    match order {
        Order::First => flux.to_string(),
        Order::Second => format!("{flux}-o2"),
    }
}

/// What a run did, for printing.
#[derive(Debug, Clone)]
pub struct Report {
    pub config: RunConfig,
    pub exact_is_reference: bool,
    pub runs: Vec<RunSummary>,
}

impl Report {
    /// The table of L1 errors per flux, as printed by the command line.
    pub fn table(&self) -> String {
        let mut s = format!(
            "{} n = {} cfl = {} t_end = {} gamma = {}  (L1 = sum dx |q - q_exact|)\n",
            self.config.case.as_deref().unwrap_or("custom problem"),
            self.config.n,
            self.config.numerics.cfl,
            self.config.t_end,
            self.config.gamma
        );
        s += &format!(
            "{:<22} {:>7} {:>10} {:>12} {:>12} {:>12} {:>12}  status\n",
            "method", "steps", "wall_ms", "L1_rho", "L1_u", "L1_p", "L1_T"
        );
        for r in &self.runs {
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
        if !self.exact_is_reference {
            s += "(no errors: a wave reached a non-transmissive boundary before t_end, so the exact solution of the Riemann problem is no reference)\n";
        }
        s
    }

    pub fn failures(&self) -> Vec<String> {
        self.runs
            .iter()
            .filter_map(RunSummary::failure_line)
            .collect()
    }
}

/// Run every flux of `cfg` and write its outputs into `cfg.out`.
/// A flux whose run fails is recorded (and its last good step written); the
/// others still run. Returns an error only for what stops all output.
pub fn execute(cfg: &RunConfig) -> Result<Report> {
    output::prepare_dir(&cfg.out)?;
    output::write_text(&cfg.out.join("config.toml"), &cfg.to_toml())?;
    let problem = cfg.problem();
    let gas = Gas::new(problem.gamma);
    let grid = Grid::new(cfg.n, problem.domain[0], problem.domain[1]);
    let x = grid.centres();
    let initial = problem.initial_cells(&grid);
    let exact = ExactRiemann::new(gas, problem.left, problem.right).map_err(|e| {
        KfvsError::invalid("Riemann problem", format!("{problem:?}"), e.to_string())
    })?;
    let exact_cells = exact.sample_at(&x, problem.x0, problem.t_end);
    let boundaries = cfg.boundaries();
    let (s_min, s_max) = exact.wave_speeds();
    let inside = problem.x0 + s_min * problem.t_end >= grid.x_min
        && problem.x0 + s_max * problem.t_end <= grid.x_max;
    let exact_is_reference =
        inside || (boundaries.left == Side::Transmissive && boundaries.right == Side::Transmissive);

    let mut results: Vec<Drawn> = Vec::new();
    let mut runs = Vec::new();
    // Particle cells only when the scene asks for them (no allocation otherwise).
    let kinds = match cfg.numerics.mode {
        Mode::Particles => CellKinds::all(grid.n, true),
        Mode::Fv => CellKinds::from_regions(&grid, &cfg.particle_regions),
    };
    let particle_label = if cfg.numerics.mode == Mode::Particles {
        "particles"
    } else {
        "hybrid"
    };
    let start_totals = crate::grid::State::from_primitive(gas, &initial).totals(grid.dx);
    let methods = cfg
        .numerics
        .orders()
        .into_iter()
        .flat_map(|o| cfg.numerics.flux.iter().map(move |&f| (f, o)));
    for (flux, order) in methods {
        let params = RunParams {
            order,
            limiter: cfg.numerics.limiter,
            threads: cfg.numerics.threads,
            ..RunParams::new(flux, cfg.numerics.cfl, problem.t_end, boundaries)
        };
        let method = method_label(flux, order);
        let result = run(gas, grid, &initial, &params);
        let cells = result.primitives();
        output::write_profile(&cfg.out.join(format!("{method}.csv")), gas, &x, &cells)?;
        let legend = match order {
            Order::First => flux.to_string(),
            Order::Second => format!("{flux} (2nd order, {})", cfg.numerics.limiter),
        };
        let mut variants = vec![(method.clone(), legend, result, cells, None)];
        // The particle form is the first-order kinetic scheme's twin.
        let particles_wanted = cfg.has_particles() && flux.is_kinetic() && order == Order::First;
        if particles_wanted && kinds.count() > 0 {
            let p = particles::run_particles(
                gas,
                grid,
                &initial,
                &params,
                &cfg.numerics.particles,
                &kinds,
            )?;
            let cells = p.primitives();
            output::write_profile(
                &cfg.out.join(format!("{flux}-{particle_label}.csv")),
                gas,
                &x,
                &cells,
            )?;
            variants.push((
                format!("{flux}-{particle_label}"),
                format!("{flux} ({particle_label})"),
                p.result,
                cells,
                Some(p.stats),
            ));
        }
        for (method, label, result, cells, particle_stats) in variants {
            let end = result.state.totals(grid.dx);
            let change = end - start_totals;
            let min = cells
                .iter()
                .fold([f64::INFINITY; 2], |m, w| [m[0].min(w.rho), m[1].min(w.p)]);
            let change = crate::output::TotalsChange {
                mass: change.rho,
                momentum: vec![change.mom],
                energy: change.e_total,
            };
            let mut summary = RunSummary::of(
                method,
                cfg.numerics.limiter,
                &result,
                grid.n,
                result.wall_seconds,
                min,
                change,
            );
            summary.l1 = (exact_is_reference && result.failure.is_none())
                .then(|| l1_errors(grid.dx, &cells, &exact_cells));
            summary.particles = particle_stats;
            runs.push(summary);
            results.push(Drawn {
                label: match result.failure {
                    None => label,
                    Some(_) => format!("{label} (failed at t = {:.4})", result.t),
                },
                cells,
            });
        }
    }

    output::write_profile(&cfg.out.join("exact.csv"), gas, &x, &exact_cells)?;
    write_figures(cfg, &grid, &x, &results, &exact, exact_is_reference)?;
    let summary = Summary {
        kfvs_version: env!("CARGO_PKG_VERSION"),
        config: cfg,
        exact_is_reference,
        runs: runs.clone(),
    };
    output::write_summary(&cfg.out.join("summary.json"), &summary)?;
    Ok(Report {
        config: cfg.clone(),
        exact_is_reference,
        runs,
    })
}

/// One profile of the figures.
struct Drawn {
    label: String,
    cells: Vec<Primitive>,
}

fn write_figures(
    cfg: &RunConfig,
    grid: &Grid,
    x: &[f64],
    results: &[Drawn],
    exact: &ExactRiemann,
    exact_is_reference: bool,
) -> Result<()> {
    let problem = cfg.problem();
    // The exact solution drawn finely enough to show its discontinuities sharply.
    let fine = Grid::new(2000.max(2 * grid.n).min(20_000), grid.x_min, grid.x_max);
    let exact_x = fine.centres();
    let exact_fine: Vec<Primitive> = exact.sample_at(&exact_x, problem.x0, problem.t_end);
    let profiles: Vec<Profile<'_>> = results
        .iter()
        .map(|r| Profile {
            label: &r.label,
            cells: &r.cells,
        })
        .collect();
    let title = format!(
        "{}, n = {}, t = {}",
        cfg.case.as_deref().unwrap_or("custom"),
        cfg.n,
        cfg.t_end
    );
    output::write_figures(
        &cfg.out,
        &title,
        x,
        &profiles,
        &exact_x,
        exact_is_reference.then_some(exact_fine.as_slice()),
        grid.n <= 200,
    )
}
