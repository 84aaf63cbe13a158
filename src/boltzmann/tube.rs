//! `kfvs rarefied-tube`: a shock tube in a rarefied monatomic gas, solved by
//! Boltzmann particles (direct simulation: free flight, then collisions in
//! each cell; course sec. 2.2.3, the splitting 2.2.24/2.2.25 with the cell
//! kernel `beta_h`), between the Euler limit and free-molecular flow.
//!
//! The Knudsen number is `Kn = lambda_L / L`, the mean free path of the left
//! state over the tube length. As `Kn -> 0` the solution tends to Euler's
//! (gamma = 5/3, [`crate::riemann`]); as `Kn -> infinity` to free flight,
//! whose density is exact: with each side a Maxwellian of drift `u`,
//! temperature `T` filling its half-line (the reservoirs below make the
//! tube a window on that infinite line),
//! `rho(x, t) = rho_L Q(s_L) + rho_R Phi(s_R)`, `s = (x - x0 - u t) / (t sqrt(T))`,
//! `Q = 1 - Phi`; cell averages use `int Phi = s Phi(s) + phi(s)`.
//!
//! Boundaries are reservoirs: particles that leave are removed, and each
//! step a strip of width `dt (|u| + 6 sqrt(T))` beside each end is filled
//! with particles of the end's initial state, flown for `dt`, and those that
//! land inside are kept (the inflow of a Maxwellian half-space, exact up to
//! the 6-sigma cut, 1e-9 of the flux).
//!
//! Time step: `dt = min(dx / (2 (|u| + 3 sqrt(T))), 0.2 / nu)` over the two
//! initial states, `nu` the collision frequency, so a particle crosses at
//! most about half a cell and collides about once in five steps at most.
//! With the switch (`--switch`) the step is the flight limit alone, as in the
//! course's coupled scheme (sec. 5.3): Euler cells are projected once per
//! step, Boltzmann cells collide over the whole step (Bird's scheme has no
//! bound on `nu dt`; Nanbu–Babovsky clips pairs above probability 1 and
//! counts them), and `||phi||` after one flight measures what a step of
//! flight does to the equilibrium. (With steps much shorter than a cell
//! crossing, `||phi||` after one flight stays near the sampling noise.)

use std::path::PathBuf;
use std::time::Instant;

use super::collide::{collide, project, CollisionStats};
use super::{moments_of, Collisions, Law, Molecules, Moments};
use crate::error::{KfvsError, Result};
use crate::gas::{Gas, Primitive};
use crate::output::{prepare_dir, write_csv, write_text};
use crate::particles::sampling::{cell_stream, CellRng};
use crate::plot::{draw_png, Figure, Series, Style};
use crate::riemann::ExactRiemann;
use crate::special::inverse_normal::{inverse_normal_cdf, normal_cdf};
use crate::special::normal_density;

/// Flags of `kfvs rarefied-tube`.
#[derive(Debug, Clone, clap::Args)]
pub struct TubeArgs {
    /// Left state rho,u,p (Sod's by default).
    #[arg(long, value_delimiter = ',', num_args = 1, default_values_t = [1.0, 0.0, 1.0], allow_hyphen_values = true)]
    pub left: Vec<f64>,
    /// Right state rho,u,p.
    #[arg(long, value_delimiter = ',', num_args = 1, default_values_t = [0.125, 0.0, 0.1], allow_hyphen_values = true)]
    pub right: Vec<f64>,
    /// Knudsen number: the left state's mean free path over the tube length 1.
    #[arg(long, default_value_t = 0.01)]
    pub knudsen: f64,
    #[arg(long, value_enum, default_value = "bird")]
    pub collisions: Collisions,
    #[arg(long, value_enum, default_value = "hard-spheres")]
    pub molecules: Molecules,
    /// Cells on [0, 1].
    #[arg(long, default_value_t = 200)]
    pub n: usize,
    /// Particles per cell of the left state (others in proportion to density).
    #[arg(long, default_value_t = 100)]
    pub ppc: usize,
    #[arg(long, default_value_t = 0.15)]
    pub t_end: f64,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The particle-mode switch: each step a cell whose ||phi|| (after the
    /// flight) reaches --phi-threshold becomes a Boltzmann cell (collisions),
    /// one below --phi-return an Euler cell (projected onto its Maxwellian).
    #[arg(long)]
    pub switch: bool,
    #[arg(long, default_value_t = 0.4)]
    pub phi_threshold: f64,
    #[arg(long, default_value_t = 0.3)]
    pub phi_return: f64,
    #[arg(long, default_value = "out/rarefied-tube")]
    pub out: PathBuf,
}

/// A validated tube problem.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Tube {
    pub left: [f64; 3],
    pub right: [f64; 3],
    pub knudsen: f64,
    pub collisions: Collisions,
    pub molecules: Molecules,
    pub n: usize,
    pub ppc: usize,
    pub t_end: f64,
    pub dt: f64,
    pub seed: u64,
    /// The switch's thresholds (enter Boltzmann, return to Euler), if on.
    pub switch: Option<(f64, f64)>,
    /// The mass of one particle, `rho_L dx / ppc`.
    pub weight: f64,
}

/// The cells at the end of a run.
#[derive(Debug, Clone)]
pub struct TubeRun {
    /// Per cell: moments (None where no particle landed).
    pub cells: Vec<Option<Moments>>,
    pub particles: usize,
    pub steps: u64,
    /// The last step's map: true for a Boltzmann cell.
    pub boltzmann: Vec<bool>,
    /// The fraction of all cell steps that were Boltzmann cells (a cell with
    /// fewer than two particles counts as neither kind).
    pub boltzmann_fraction: f64,
    pub stats: CollisionStats,
    pub seconds: f64,
}

const X0: f64 = 0.5;

impl TubeArgs {
    pub fn validate(&self) -> Result<Tube> {
        let state = |what: &str, s: &[f64]| -> Result<[f64; 3]> {
            match s {
                [rho, u, p]
                    if *rho > 0.0
                        && *p > 0.0
                        && rho.is_finite()
                        && p.is_finite()
                        && u.is_finite() =>
                {
                    Ok([*rho, *u, *p])
                }
                _ => Err(KfvsError::invalid(
                    what,
                    format!("{s:?}"),
                    "rho,u,p with rho > 0, p > 0, finite",
                )),
            }
        };
        let (left, right) = (state("left", &self.left)?, state("right", &self.right)?);
        if !(self.knudsen > 0.0 && self.knudsen.is_finite()) {
            return Err(KfvsError::invalid(
                "knudsen",
                self.knudsen,
                "a finite number > 0",
            ));
        }
        if !(4..=1_000_000).contains(&self.n) {
            return Err(KfvsError::invalid("n", self.n, "4 ... 10^6"));
        }
        if !(1..=100_000).contains(&self.ppc) || self.ppc * self.n > 100_000_000 {
            return Err(KfvsError::invalid(
                "ppc",
                self.ppc,
                "1 ... 10^5, with n ppc <= 10^8",
            ));
        }
        if !(self.t_end > 0.0 && self.t_end.is_finite()) {
            return Err(KfvsError::invalid(
                "t_end",
                self.t_end,
                "a finite number > 0",
            ));
        }
        let switch = match self.switch {
            false => None,
            true if 0.0 < self.phi_return
                && self.phi_return <= self.phi_threshold
                && self.phi_threshold.is_finite() =>
            {
                Some((self.phi_threshold, self.phi_return))
            }
            true => {
                return Err(KfvsError::invalid(
                    "phi_return",
                    format!(
                        "{} with phi_threshold {}",
                        self.phi_return, self.phi_threshold
                    ),
                    "0 < phi_return <= phi_threshold (finite)",
                ))
            }
        };
        let dx = 1.0 / self.n as f64;
        let law =
            Law::with_mean_free_path(self.molecules, self.knudsen, left[0], left[2] / left[0])?;
        let dt = [left, right]
            .iter()
            .map(|&[rho, u, p]| {
                let t = p / rho;
                let flight = dx / (2.0 * (u.abs() + 3.0 * t.sqrt()));
                match switch {
                    None => flight.min(0.2 / law.frequency(rho, t)),
                    Some(_) => flight,
                }
            })
            .fold(f64::INFINITY, f64::min);
        if self.t_end / dt > 1e7 {
            return Err(KfvsError::invalid(
                "knudsen",
                self.knudsen,
                format!(
                    "at most 10^7 steps ({:.1e} here: the step follows the collision time)",
                    self.t_end / dt
                ),
            ));
        }
        Ok(Tube {
            left,
            right,
            knudsen: self.knudsen,
            collisions: self.collisions,
            molecules: self.molecules,
            n: self.n,
            ppc: self.ppc,
            t_end: self.t_end,
            dt,
            seed: self.seed,
            switch,
            weight: left[0] * dx / self.ppc as f64,
        })
    }

    /// `kfvs rarefied-tube`: validate, run, write `tube.csv`, `summary.json`
    /// and `density.png`; return the printed lines.
    pub fn run(&self) -> Result<String> {
        let tube = self.validate()?;
        prepare_dir(&self.out)?;
        let run = tube.run();
        tube.write(&run, &self.out)
    }
}

/// A particle: position and velocity.
type Particle = (f64, [f64; 3]);

fn maxwellian(rng: &mut CellRng, u: f64, t: f64) -> [f64; 3] {
    let sd = t.sqrt();
    [
        u + sd * inverse_normal_cdf(rng.quantile()),
        sd * inverse_normal_cdf(rng.quantile()),
        sd * inverse_normal_cdf(rng.quantile()),
    ]
}

/// `count` particles uniform on `[a, b)` from a Maxwellian, count rounded at
/// random from `mass / weight`.
fn fill(
    out: &mut Vec<Particle>,
    rng: &mut CellRng,
    (a, b): (f64, f64),
    state: [f64; 3],
    weight: f64,
) {
    let [rho, u, p] = state;
    let count = (rho * (b - a) / weight + rng.unit()).floor() as usize;
    for _ in 0..count {
        let x = a + (b - a) * rng.unit();
        out.push((x, maxwellian(rng, u, p / rho)));
    }
}

impl Tube {
    pub fn law(&self) -> Law {
        let [rho, _, p] = self.left;
        Law::with_mean_free_path(self.molecules, self.knudsen, rho, p / rho).expect("validated")
    }

    fn dx(&self) -> f64 {
        1.0 / self.n as f64
    }

    /// The initial particles, cell by cell (stream `(seed, 0, cell)`).
    pub fn initial(&self) -> Vec<Particle> {
        let dx = self.dx();
        let mut particles = vec![];
        for c in 0..self.n {
            let mut rng = cell_stream(self.seed, 0, c as i64);
            let x = c as f64 * dx;
            let state = if x + 0.5 * dx < X0 {
                self.left
            } else {
                self.right
            };
            fill(&mut particles, &mut rng, (x, x + dx), state, self.weight);
        }
        particles
    }

    /// Run to `t_end`: flight with reservoir ends, a counting sort into
    /// cells, the collisions of each cell (stream `(seed, step, cell)`).
    pub fn run(&self) -> TubeRun {
        let (n, dx) = (self.n, self.dx());
        let law = self.law();
        let mut particles = self.initial();
        let mut sorted: Vec<Particle> = Vec::with_capacity(particles.len());
        let mut starts = vec![0usize; n + 1];
        let mut next = vec![0usize; n + 1];
        let mut velocities: Vec<[f64; 3]> = vec![];
        let mut order = vec![];
        let mut stats = CollisionStats::default();
        let steps = (self.t_end / self.dt).ceil() as u64;
        let mut boltzmann = vec![self.switch.is_none(); n];
        let mut boltzmann_steps = 0u64;
        let start = Instant::now();
        for step in 1..=steps {
            let dt = self.t_end.min(step as f64 * self.dt) - (step - 1) as f64 * self.dt;
            // Free flight; the reservoirs' strips fly in from both ends.
            let mut rng = cell_stream(self.seed, step, -1);
            for (end, state) in [(0.0, self.left), (1.0, self.right)] {
                let [rho, u, p] = state;
                let width = dt * (u.abs() + 6.0 * (p / rho).sqrt());
                let strip = if end == 0.0 {
                    (-width, 0.0)
                } else {
                    (1.0, 1.0 + width)
                };
                fill(&mut particles, &mut rng, strip, state, self.weight);
            }
            for p in particles.iter_mut() {
                p.0 += p.1[0] * dt;
            }
            particles.retain(|p| (0.0..1.0).contains(&p.0));
            // Counting sort by cell (stable: the order within a cell is the
            // order of arrival, so the run is deterministic).
            starts.iter_mut().for_each(|s| *s = 0);
            let cell_of = |x: f64| ((x / dx) as usize).min(n - 1);
            for p in &particles {
                starts[cell_of(p.0) + 1] += 1;
            }
            for c in 0..n {
                starts[c + 1] += starts[c];
            }
            sorted.clear();
            sorted.resize(particles.len(), (0.0, [0.0; 3]));
            next.copy_from_slice(&starts);
            for p in &particles {
                let c = cell_of(p.0);
                sorted[next[c]] = *p;
                next[c] += 1;
            }
            std::mem::swap(&mut particles, &mut sorted);
            // Collisions cell by cell (or, with the switch, projection in
            // the Euler cells).
            for c in 0..n {
                let cell = &mut particles[starts[c]..starts[c + 1]];
                if cell.len() < 2 {
                    continue;
                }
                velocities.clear();
                velocities.extend(cell.iter().map(|p| p.1));
                let rho = cell.len() as f64 * self.weight / dx;
                let mut rng = cell_stream(self.seed, step, c as i64);
                if let Some((enter, leave)) = self.switch {
                    let phi = moments_of(&velocities, rho).phi();
                    boltzmann[c] = if boltzmann[c] {
                        phi >= leave
                    } else {
                        phi >= enter
                    };
                }
                if boltzmann[c] {
                    let s = collide(
                        self.collisions,
                        &mut velocities,
                        rho,
                        &law,
                        dt,
                        &mut rng,
                        &mut order,
                    );
                    stats = stats.merge(s);
                    boltzmann_steps += 1;
                } else {
                    project(&mut velocities, rho, &mut rng, &mut order);
                }
                for (p, v) in cell.iter_mut().zip(&velocities) {
                    p.1 = *v;
                }
            }
        }
        let seconds = start.elapsed().as_secs_f64();
        let cells = (0..n)
            .map(|c| {
                let cell = &particles[starts[c]..starts[c + 1]];
                (!cell.is_empty()).then(|| {
                    let v: Vec<[f64; 3]> = cell.iter().map(|p| p.1).collect();
                    moments_of(&v, cell.len() as f64 * self.weight / dx)
                })
            })
            .collect();
        TubeRun {
            cells,
            particles: particles.len(),
            steps,
            boltzmann,
            boltzmann_fraction: boltzmann_steps as f64 / (steps as f64 * n as f64),
            stats,
            seconds,
        }
    }

    /// The Euler solution (gamma = 5/3) at the cell centres.
    pub fn euler(&self) -> Vec<Primitive> {
        let gas = Gas::new(5.0 / 3.0);
        let w = |s: [f64; 3]| Primitive::new(s[0], s[1], s[2]);
        let exact = ExactRiemann::new(gas, w(self.left), w(self.right)).expect("valid states");
        let x: Vec<f64> = (0..self.n).map(|c| (c as f64 + 0.5) * self.dx()).collect();
        exact.sample_at(&x, X0, self.t_end)
    }

    /// The free-molecular density averaged over each cell (module doc).
    pub fn free_molecular_density(&self) -> Vec<f64> {
        let t = self.t_end;
        let integral = |s: f64| s * normal_cdf(s) + normal_density(s);
        let side = |[rho, u, p]: [f64; 3], a: f64, b: f64, from_left: bool| {
            let scale = t * (p / rho).sqrt();
            let (sa, sb) = ((a - X0 - u * t) / scale, (b - X0 - u * t) / scale);
            let phi_mean = (integral(sb) - integral(sa)) / (sb - sa);
            rho * if from_left { 1.0 - phi_mean } else { phi_mean }
        };
        (0..self.n)
            .map(|c| {
                let (a, b) = (c as f64 * self.dx(), (c + 1) as f64 * self.dx());
                side(self.left, a, b, true) + side(self.right, a, b, false)
            })
            .collect()
    }

    /// The `L1(rho)` distance that sampling noise alone gives: a cell of
    /// density `rho` holds `N = rho dx / weight` particles, counted with a
    /// Poisson-like spread, so `E|rho_hat - rho| = sqrt(2 / pi) rho / sqrt(N)`;
    /// summed over the cells of `density` (times `dx`).
    pub fn noise(&self, density: &[f64]) -> f64 {
        let dx = self.dx();
        let per_cell =
            |rho: f64| (2.0 / std::f64::consts::PI).sqrt() * (rho * self.weight / dx).sqrt();
        density.iter().map(|&rho| per_cell(rho)).sum::<f64>() * dx
    }

    /// `L1(rho)` of the run against the Euler solution and against free flight.
    pub fn distances(&self, run: &TubeRun) -> (f64, f64) {
        let rho: Vec<f64> = run.cells.iter().map(|m| m.map_or(0.0, |m| m.rho)).collect();
        let l1 = |other: &[f64]| {
            rho.iter()
                .zip(other)
                .map(|(a, b)| (a - b).abs())
                .sum::<f64>()
                * self.dx()
        };
        let euler: Vec<f64> = self.euler().iter().map(|w| w.rho).collect();
        (l1(&euler), l1(&self.free_molecular_density()))
    }

    fn write(&self, run: &TubeRun, out: &std::path::Path) -> Result<String> {
        let euler = self.euler();
        let free = self.free_molecular_density();
        let x: Vec<f64> = (0..self.n).map(|c| (c as f64 + 0.5) * self.dx()).collect();
        let nan = f64::NAN;
        let header = [
            "x",
            "rho",
            "u",
            "temperature",
            "phi",
            "boltzmann",
            "rho_euler",
            "u_euler",
            "temperature_euler",
            "rho_free_molecular",
        ];
        let rows = (0..self.n).map(|c| {
            let m = run.cells[c];
            let w = euler[c];
            [
                x[c],
                m.map_or(0.0, |m| m.rho),
                m.map_or(nan, |m| m.velocity[0]),
                m.map_or(nan, |m| m.temperature),
                m.map_or(nan, |m| m.phi()),
                f64::from(u8::from(run.boltzmann[c])),
                w.rho,
                w.u,
                w.p / w.rho,
                free[c],
            ]
        });
        write_csv(&out.join("tube.csv"), &header, rows)?;
        let (to_euler, to_free) = self.distances(run);
        let summary = serde_json::json!({
            "tube": self,
            "l1_rho_to_euler": to_euler,
            "l1_rho_to_free_molecular": to_free,
            "l1_rho_of_noise": self.noise(&free),
            "particles": run.particles,
            "steps": run.steps,
            "boltzmann_fraction": run.boltzmann_fraction,
            "collisions": run.stats.collisions,
            "seconds": run.seconds,
            "particle_steps_per_s": run.particles as f64 * run.steps as f64 / run.seconds.max(1e-9),
        });
        write_text(
            &out.join("summary.json"),
            &(serde_json::to_string_pretty(&summary).expect("plain data") + "\n"),
        )?;
        let rho: Vec<f64> = run.cells.iter().map(|m| m.map_or(0.0, |m| m.rho)).collect();
        let euler_rho: Vec<f64> = euler.iter().map(|w| w.rho).collect();
        let fig = Figure {
            title: format!(
                "rarefied tube, Kn = {}, {} {}, n = {}, ppc = {}, t = {}",
                self.knudsen,
                self.collisions.as_str(),
                self.molecules.as_str(),
                self.n,
                self.ppc,
                self.t_end
            ),
            x_label: "x".into(),
            y_label: "density".into(),
            series: vec![
                Series {
                    label: "Euler (exact)".into(),
                    x: &x,
                    y: &euler_rho,
                    style: Style::Line,
                },
                Series {
                    label: "free flight (exact)".into(),
                    x: &x,
                    y: &free,
                    style: Style::Line,
                },
                Series {
                    label: "Boltzmann particles".into(),
                    x: &x,
                    y: &rho,
                    style: Style::Markers,
                },
            ],
            log_x: false,
            log_y: false,
            ..Default::default()
        };
        draw_png(&fig, &out.join("density.png"), 1000, 700)?;
        Ok(format!(
            "rarefied tube: Kn = {}, {} {}, n = {}, ppc = {}, dt = {:.4e}, {} steps, {} particles\n\
             L1(rho) to Euler {:.4e}, to free flight {:.4e} (sampling noise alone: {:.1e})\n\
             Boltzmann cells {:.1}% of cell steps, collisions {}, particle_steps_per_s {:.4e} ({:.3} s)\n",
            self.knudsen,
            self.collisions.as_str(),
            self.molecules.as_str(),
            self.n,
            self.ppc,
            self.dt,
            run.steps,
            run.particles,
            to_euler,
            to_free,
            self.noise(&free),
            100.0 * run.boltzmann_fraction,
            run.stats.collisions,
            run.particles as f64 * run.steps as f64 / run.seconds.max(1e-9),
            run.seconds
        ))
    }
}
