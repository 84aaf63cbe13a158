//! `kfvs relax`: the space-homogeneous Boltzmann equation `f_t = Q(f)` by
//! particles (course sec. 5.6.1), from two Maxwellians (eq. 5.6.26) or from
//! the Bobylev–Krook–Wu (BKW) solution, with the distance from equilibrium
//! `||phi||` (eq. 5.5.22) and the exact references below.
//!
//! Exact references, for isotropic scattering at the collision frequency
//! `nu` of one particle (moment equations of the collision rule in
//! [`super::collide`]; `c = v - u`, `T` constant in a homogeneous gas):
//! - Maxwell molecules (Nanbu–Babovsky, Bird): the stress decays as
//!   `tau(t) = tau(0) exp(-nu t / 2)`, the heat flux as `exp(-nu t / 3)`
//!   (Prandtl number 2/3), and `D = <|c|^4> - 15 T^2` obeys
//!   `D' = -nu/3 (D + |tau|^2 / rho^2)`, so
//!   `D(t) = (D0 - S0/2) exp(-nu t/3) + S0/2 exp(-nu t)`, `S0 = |tau(0)|^2 / rho^2`.
//!   With `q(0) = 0` (both initial data here), `||phi||(t) = ||phi||(0) exp(-nu t / 2)`.
//! - BKW (Krook & Wu 1977; Bobylev 1976), `rho = T = 1`:
//!   `f = exp(-|v|^2 / 2K) / (2 (2 pi K)^(3/2)) ((5K - 3)/K + (1 - K) |v|^2 / K^2)`
//!   with `K(t) = 1 - (1 - K0) exp(-nu t / 6)`, `3/5 <= K0 < 1`; its fourth
//!   moment is `15 K (2 - K)` (the `D` above with `S0 = 0`).
//! - BGK: every moment that is not conserved decays as `exp(-nu t)`.
//! - Hard spheres: no closed form; the run reports the collision rate
//!   against `rho sigma <g>` of the final Maxwellian and the relaxation.
//!
//! The schemes are first order in `dt` (Nanbu–Babovsky, Bird) or exact in
//! time (BGK's redraw probability). A step multiplies the mean stress by
//! `1 - nu dt / 2` and the fourth-moment deviation by `1 - nu dt / 3`, so
//! the default `nu dt = 0.02` makes those decay rates `nu dt / 4` and
//! `nu dt / 6` (relative) faster than the exact ones.

use std::path::PathBuf;
use std::time::Instant;

use super::collide::{collide, CollisionStats};
use super::{Collisions, Ensemble, Law, Molecules, Moments};
use crate::error::{KfvsError, Result};
use crate::output::{prepare_dir, write_csv, write_text};
use crate::particles::sampling::{cell_stream, CellRng};
use crate::plot::{draw_png, Figure, Series, Style};
use crate::special::inverse_normal::inverse_normal_cdf;

/// The initial distribution.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Initial {
    /// `rho / 2 (M(v - U) + M(v + U))`, `U = (shift, 0, 0)`, both at `temperature`
    /// (course eq. 5.6.26).
    TwoMaxwellians,
    /// The BKW distribution at `K = bkw_k0`, `rho = T = 1`.
    Bkw,
}

/// Flags of `kfvs relax`.
#[derive(Debug, Clone, clap::Args)]
pub struct RelaxArgs {
    #[arg(long, value_enum, default_value = "two-maxwellians")]
    pub initial: Initial,
    #[arg(long, value_enum, default_value = "nanbu-babovsky")]
    pub collisions: Collisions,
    #[arg(long, value_enum, default_value = "maxwell")]
    pub molecules: Molecules,
    /// Number of particles (the course's Fig. 5.2 uses 1000).
    #[arg(long, default_value_t = 1000)]
    pub particles: usize,
    /// Two Maxwellians: the shift U of each from the mean velocity.
    #[arg(long, default_value_t = 1.5)]
    pub shift: f64,
    /// Two Maxwellians: the temperature of each (R = 1).
    #[arg(long, default_value_t = 1.0)]
    pub temperature: f64,
    /// BKW: K at t = 0, in [0.6, 1) (the distribution is negative below 0.6).
    #[arg(long, default_value_t = 0.6)]
    pub bkw_k0: f64,
    /// Mean free path at the initial density and final temperature; sets the
    /// collision frequency nu = sqrt(8 T / pi) / mean_free_path (Bird's definition).
    #[arg(long, default_value_t = 1.0)]
    pub mean_free_path: f64,
    /// Time step [default: 0.02 / nu].
    #[arg(long)]
    pub dt: Option<f64>,
    /// End time [default: 10 / nu, ten collision times].
    #[arg(long)]
    pub t_end: Option<f64>,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    #[arg(long, default_value = "out/relax")]
    pub out: PathBuf,
}

/// A validated relaxation problem.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Relaxation {
    pub initial: Initial,
    pub collisions: Collisions,
    pub molecules: Molecules,
    pub particles: usize,
    pub shift: f64,
    pub temperature: f64,
    pub bkw_k0: f64,
    pub mean_free_path: f64,
    /// The collision frequency of one particle in the final Maxwellian.
    pub collision_frequency: f64,
    pub dt: f64,
    pub t_end: f64,
    pub seed: u64,
}

/// One row of `relax.csv`.
#[derive(Debug, Clone, Copy)]
pub struct Row {
    pub t: f64,
    pub moments: Moments,
    /// The standard error of the fourth moment, `sqrt((<|c|^8> - <|c|^4>^2) / N)`.
    pub fourth_error: f64,
    /// Collisions per particle since the previous row.
    pub collisions: u64,
}

/// What a relaxation run gives.
#[derive(Debug, Clone)]
pub struct RelaxRun {
    pub rows: Vec<Row>,
    pub stats: CollisionStats,
    /// The largest change of total momentum (relative to `rho sqrt(T)`) and of
    /// total energy (relative) over the run.
    pub momentum_change: f64,
    pub energy_change: f64,
    pub seconds: f64,
}

impl RelaxArgs {
    /// Check every value; nothing is written before this passes.
    pub fn validate(&self) -> Result<Relaxation> {
        if !(2..=100_000_000).contains(&self.particles) {
            return Err(KfvsError::invalid(
                "particles",
                self.particles,
                "2 ... 10^8",
            ));
        }
        if !(self.temperature > 0.0 && self.temperature.is_finite()) {
            return Err(KfvsError::invalid(
                "temperature",
                self.temperature,
                "a finite number > 0",
            ));
        }
        if !self.shift.is_finite() {
            return Err(KfvsError::invalid("shift", self.shift, "a finite number"));
        }
        if !(0.6..1.0).contains(&self.bkw_k0) {
            return Err(KfvsError::invalid("bkw_k0", self.bkw_k0, "0.6 <= K0 < 1"));
        }
        let t_final = match self.initial {
            Initial::TwoMaxwellians => self.temperature + self.shift * self.shift / 3.0,
            Initial::Bkw => 1.0,
        };
        let law = Law::with_mean_free_path(self.molecules, self.mean_free_path, 1.0, t_final)?;
        let nu = law.frequency(1.0, t_final);
        let dt = self.dt.unwrap_or(0.02 / nu);
        let t_end = self.t_end.unwrap_or(10.0 / nu);
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(KfvsError::invalid("dt", dt, "a finite number > 0"));
        }
        if !(t_end >= 0.0 && t_end.is_finite()) || t_end / dt > 1e7 {
            return Err(KfvsError::invalid(
                "t_end",
                t_end,
                "a finite number >= 0 with at most 10^7 steps of dt",
            ));
        }
        Ok(Relaxation {
            initial: self.initial,
            collisions: self.collisions,
            molecules: self.molecules,
            particles: self.particles,
            shift: self.shift,
            temperature: self.temperature,
            bkw_k0: self.bkw_k0,
            mean_free_path: self.mean_free_path,
            collision_frequency: nu,
            dt,
            t_end,
            seed: self.seed,
        })
    }

    /// `kfvs relax`: validate, run, write `relax.csv`, `summary.json` and the
    /// two charts into `--out`, return the printed table.
    pub fn run(&self) -> Result<String> {
        let r = self.validate()?;
        prepare_dir(&self.out)?;
        let run = r.run();
        write_outputs(&r, &run, &self.out)?;
        Ok(r.table(&run))
    }
}

/// The standard normal quantile of one open uniform.
fn normal(rng: &mut CellRng) -> f64 {
    inverse_normal_cdf(rng.quantile())
}

impl Relaxation {
    /// The law of the run (its constant from the mean free path).
    pub fn law(&self) -> Law {
        Law::with_frequency(
            self.molecules,
            self.collision_frequency,
            1.0,
            self.final_temperature(),
        )
    }

    fn final_temperature(&self) -> f64 {
        match self.initial {
            Initial::TwoMaxwellians => self.temperature + self.shift * self.shift / 3.0,
            Initial::Bkw => 1.0,
        }
    }

    /// `N` particles of the initial distribution, density 1 (weight `1 / N`,
    /// unit volume), from stream `(seed, step 0)`. Two Maxwellians: particles
    /// alternate between the two; BKW: a mixture of a Maxwellian of variance
    /// `K` (weight `(5K - 3) / 2K`) and `sqrt(K)` times a chi-5 speed in a
    /// uniform direction (weight `3 (1 - K) / 2K`, the `|v|^2 M` part).
    pub fn initial_ensemble(&self) -> Ensemble {
        let n = self.particles;
        let mut rng = cell_stream(self.seed, 0, 0);
        let velocities = (0..n)
            .map(|i| match self.initial {
                Initial::TwoMaxwellians => {
                    let sd = self.temperature.sqrt();
                    let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
                    [
                        sign * self.shift + sd * normal(&mut rng),
                        sd * normal(&mut rng),
                        sd * normal(&mut rng),
                    ]
                }
                Initial::Bkw => {
                    let k = self.bkw_k0;
                    let z: [f64; 3] = std::array::from_fn(|_| normal(&mut rng));
                    if rng.unit() < (5.0 * k - 3.0) / (2.0 * k) {
                        z.map(|x| k.sqrt() * x)
                    } else {
                        let chi5 = (0..5).map(|_| normal(&mut rng).powi(2)).sum::<f64>().sqrt();
                        let len = super::dot(&z, &z).sqrt();
                        z.map(|x| k.sqrt() * chi5 * x / len)
                    }
                }
            })
            .collect();
        Ensemble {
            velocities,
            weight: 1.0 / n as f64,
            volume: 1.0,
        }
    }

    /// The exact `||phi||(t)` where the module doc gives one: two Maxwellians
    /// start at `||phi|| = U^2 / (sqrt(3) T_final)` (stress only: `q = 0`,
    /// `tau = rho U^2 diag(2, -1, -1) / 3`); BKW is isotropic (`||phi|| = 0`
    /// at all times: what the particles show is their noise), so None.
    pub fn exact_phi(&self, t: f64) -> Option<f64> {
        let nu = self.collision_frequency;
        if self.initial == Initial::Bkw {
            return None;
        }
        let phi0 = self.shift * self.shift / (3f64.sqrt() * self.final_temperature());
        match (self.collisions, self.molecules) {
            (Collisions::Bgk, _) => Some(phi0 * (-nu * t).exp()),
            (_, Molecules::Maxwell) => Some(phi0 * (-0.5 * nu * t).exp()),
            _ => None,
        }
    }

    /// The exact fourth moment `<|c|^4>(t)` where the module doc gives one.
    pub fn exact_fourth(&self, t: f64) -> Option<f64> {
        let nu = self.collision_frequency;
        let tf = self.final_temperature();
        let (d0, s0) = match self.initial {
            Initial::TwoMaxwellians => {
                let u4 = self.shift.powi(4);
                (-2.0 / 3.0 * u4, 2.0 / 3.0 * u4)
            }
            Initial::Bkw => {
                let k = self.bkw_k0;
                (15.0 * k * (2.0 - k) - 15.0, 0.0)
            }
        };
        let d = match (self.collisions, self.molecules) {
            (Collisions::Bgk, _) => d0 * (-nu * t).exp(),
            (_, Molecules::Maxwell) => {
                (d0 - 0.5 * s0) * (-nu * t / 3.0).exp() + 0.5 * s0 * (-nu * t).exp()
            }
            _ => return None,
        };
        Some(15.0 * tf * tf + d)
    }

    /// Run from [`Relaxation::initial_ensemble`] to `t_end`, the collisions of
    /// step `k` from stream `(seed, k)`; a row after every step.
    pub fn run(&self) -> RelaxRun {
        let mut e = self.initial_ensemble();
        let law = self.law();
        let (m0, e0) = e.totals();
        let scale = self.final_temperature().sqrt();
        let (mut momentum_change, mut energy_change) = (0.0f64, 0.0f64);
        let mut order = Vec::with_capacity(e.velocities.len());
        let mut rows = vec![row(&e, 0.0, 0)];
        let mut stats = CollisionStats::default();
        let steps = (self.t_end / self.dt).ceil() as u64;
        let start = Instant::now();
        for step in 1..=steps {
            let t = (step as f64 * self.dt).min(self.t_end);
            let dt = t - (step - 1) as f64 * self.dt;
            let mut rng = cell_stream(self.seed, step, 0);
            let rho = e.rho();
            let s = collide(
                self.collisions,
                &mut e.velocities,
                rho,
                &law,
                dt,
                &mut rng,
                &mut order,
            );
            stats = stats.merge(s);
            let (m, en) = e.totals();
            for k in 0..3 {
                momentum_change = momentum_change.max((m[k] - m0[k]).abs() / scale);
            }
            energy_change = energy_change.max((en - e0).abs() / e0);
            rows.push(row(&e, t, s.collisions));
        }
        RelaxRun {
            rows,
            stats,
            momentum_change,
            energy_change,
            seconds: start.elapsed().as_secs_f64(),
        }
    }

    /// The printed table: about ten rows of t, ||phi|| and the fourth moment
    /// beside their exact values, then the totals and the speed.
    pub fn table(&self, run: &RelaxRun) -> String {
        let mut s = format!(
            "relax: {} from {}, {} molecules, N = {}, nu = {:.6}, dt = {:.4e}, t_end = {}\n",
            self.collisions.as_str(),
            match self.initial {
                Initial::TwoMaxwellians => "two Maxwellians",
                Initial::Bkw => "BKW",
            },
            self.molecules.as_str(),
            self.particles,
            self.collision_frequency,
            self.dt,
            self.t_end
        );
        s += &format!(
            "{:>10} {:>10} {:>10} {:>10} {:>10} {:>8}\n",
            "t", "phi", "phi_exact", "fourth", "exact", "z"
        );
        let every = (run.rows.len() / 10).max(1);
        for r in run.rows.iter().step_by(every) {
            let phi_exact = self.exact_phi(r.t);
            let fourth_exact = self.exact_fourth(r.t);
            let opt = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.4}"));
            let z = fourth_exact.map(|x| format!("{:.2}", (r.moments.fourth - x) / r.fourth_error));
            s += &format!(
                "{:>10.4} {:>10.4} {:>10} {:>10.4} {:>10} {:>8}\n",
                r.t,
                r.moments.phi(),
                opt(phi_exact),
                r.moments.fourth,
                opt(fourth_exact),
                z.unwrap_or("-".into())
            );
        }
        let per_particle = run.stats.collisions as f64 * 2.0 / self.particles as f64;
        let rate = per_particle / self.t_end.max(f64::MIN_POSITIVE);
        s += &format!(
            "collisions: {} ({:.4} per particle per unit time; nu = {:.4}), clipped pairs: {}\n",
            run.stats.collisions, rate, self.collision_frequency, run.stats.clipped
        );
        s += &format!(
            "largest change of total momentum {:.2e}, of total energy {:.2e} (relative)\n",
            run.momentum_change, run.energy_change
        );
        s + &format!(
            "collisions_per_s {:.4e} ({:.3} s)\n",
            run.stats.collisions as f64 / run.seconds.max(1e-9),
            run.seconds
        )
    }
}

fn row(e: &Ensemble, t: f64, collisions: u64) -> Row {
    let moments = e.moments();
    let n = e.velocities.len() as f64;
    Row {
        t,
        moments,
        fourth_error: ((moments.eighth - moments.fourth * moments.fourth).max(0.0) / n).sqrt(),
        collisions,
    }
}

/// `relax.csv` (one row per step), `summary.json`, `phi.png` (log scale) and
/// `fourth.png`, each beside its exact curve where there is one.
fn write_outputs(r: &Relaxation, run: &RelaxRun, out: &std::path::Path) -> Result<()> {
    let phi0 = run.rows[0].moments.phi();
    let nan = f64::NAN;
    let header = [
        "t",
        "phi",
        "phi_exact",
        "fourth",
        "fourth_exact",
        "fourth_error",
        "temperature",
        "stress_xx",
        "stress_yy",
        "stress_zz",
        "stress_xy",
        "stress_xz",
        "stress_yz",
        "heat_flux_x",
        "heat_flux_y",
        "heat_flux_z",
        "collisions",
    ];
    let rows = run.rows.iter().map(|w| {
        let m = &w.moments;
        let s = &m.stress;
        [
            w.t,
            m.phi(),
            r.exact_phi(w.t).unwrap_or(nan),
            m.fourth,
            r.exact_fourth(w.t).unwrap_or(nan),
            w.fourth_error,
            m.temperature,
            s[0][0],
            s[1][1],
            s[2][2],
            s[0][1],
            s[0][2],
            s[1][2],
            m.heat_flux[0],
            m.heat_flux[1],
            m.heat_flux[2],
            w.collisions as f64,
        ]
    });
    write_csv(&out.join("relax.csv"), &header, rows)?;
    let last = run.rows.last().expect("the initial row");
    let summary = serde_json::json!({
        "relaxation": r,
        "collisions": run.stats.collisions,
        "candidates": run.stats.candidates,
        "clipped": run.stats.clipped,
        "momentum_change": run.momentum_change,
        "energy_change": run.energy_change,
        "phi_initial": phi0,
        "phi_final": last.moments.phi(),
        "fourth_final": last.moments.fourth,
        "fourth_exact_final": r.exact_fourth(last.t),
        "seconds": run.seconds,
        "collisions_per_s": run.stats.collisions as f64 / run.seconds.max(1e-9),
    });
    let text = serde_json::to_string_pretty(&summary).expect("plain data") + "\n";
    write_text(&out.join("summary.json"), &text)?;
    let t: Vec<f64> = run.rows.iter().map(|w| w.t).collect();
    let column = |f: &dyn Fn(&Row) -> Option<f64>| -> Vec<f64> {
        run.rows.iter().map(|w| f(w).unwrap_or(nan)).collect()
    };
    let draw = |stem: &str, y_label: &str, log_y: bool, exact: Vec<f64>, measured: Vec<f64>| {
        let mut series = vec![];
        if exact.iter().any(|v| v.is_finite()) {
            series.push(Series {
                label: "exact".into(),
                x: &t,
                y: &exact,
                style: Style::Line,
            });
        }
        series.push(Series {
            label: format!("{} particles", r.particles),
            x: &t,
            y: &measured,
            style: Style::Line,
        });
        let fig = Figure {
            title: format!(
                "{} relaxation, {} molecules, N = {}, nu = {:.3}",
                r.collisions.as_str(),
                r.molecules.as_str(),
                r.particles,
                r.collision_frequency
            ),
            x_label: "t".into(),
            y_label: y_label.to_string(),
            series,
            log_x: false,
            log_y,
            ..Default::default()
        };
        draw_png(&fig, &out.join(format!("{stem}.png")), 1000, 700)
    };
    draw(
        "phi",
        "||phi|| (course eq. 5.5.22)",
        true,
        column(&|w| r.exact_phi(w.t)),
        column(&|w| Some(w.moments.phi())),
    )?;
    draw(
        "fourth",
        "<|v - u|^4>",
        false,
        column(&|w| r.exact_fourth(w.t)),
        column(&|w| Some(w.moments.fourth)),
    )?;
    Ok(())
}
