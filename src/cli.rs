//! Command-line interface (clap): `kfvs riemann`, `kfvs run`, `kfvs bench`,
//! `kfvs study`.
//!
//! The flags of `riemann` and `run` are not written here: they are the
//! configuration layer itself ([`Layer`], flattened), whose keys, help lines
//! and value syntax are written once in [`crate::config`]; each flag is the
//! key of the same name (`--t-end` is `t_end`) and overrides it. The studies
//! share their method flags ([`StudyArgs`]).

use std::path::PathBuf;

use clap::{Args, CommandFactory, Parser, Subcommand};

use crate::bench::{self, BenchParams};
use crate::checkpoint::{self, Restart};
use crate::config::{self, Layer, OrderList, Scene};
use crate::driver;
use crate::error::KfvsError;
use crate::flux::FluxName;
use crate::particles::{Mode, Sampling, Shape};
use crate::scheme::{LimiterName, Order};
use crate::study::command::{self, Common};
use crate::study::scenario::STABILITY_CASES;

#[derive(Debug, Parser)]
#[command(
    name = "kfvs",
    version,
    about = "Kinetic flux-vector splitting for the Euler equations, judged by the exact Riemann solver"
)]
pub struct Cli {
    /// Print no progress and no table (warnings and errors still go to
    /// stderr; the files are written as always).
    #[arg(long, global = true, conflicts_with = "verbose")]
    pub quiet: bool,
    /// Print each run's time-series rows (step, t, dt, mass, min rho, min p:
    /// history.csv) as they come, and off a terminal a progress line every
    /// 0.25 s (every item of a study) instead of one per tenth.
    #[arg(long, global = true)]
    pub verbose: bool,
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Solve a shock-tube (Riemann) problem with each flux and compare with the exact solution.
    Riemann(Layer),
    /// Run a scene file (runs/*.toml) or a built-in scene by name; flags override its values.
    Run {
        /// Scene file, or the name of a built-in scene (kfvs scenes; an existing file comes first).
        #[arg(required_unless_present = "restart")]
        scene: Option<PathBuf>,
        /// Continue the run that a signal stopped in folder OUT, from its
        /// config.toml and checkpoint (no scene file; only --threads).
        #[arg(long, value_name = "OUT")]
        restart: Option<PathBuf>,
        #[command(flatten)]
        args: Layer,
    },
    /// Time fixed steps of the seed case and print cells_per_s (cell updates per second).
    Bench(BenchArgs),
    /// Space-homogeneous Boltzmann relaxation by particles (two Maxwellians or
    /// BKW): ||phi||, the fourth moment and their exact values.
    Relax(crate::boltzmann::relaxation::RelaxArgs),
    /// A shock tube in a rarefied gas by Boltzmann particles, beside the Euler
    /// and free-flight exact solutions.
    RarefiedTube(crate::boltzmann::tube::TubeArgs),
    /// Studies: convergence orders, work-precision chart, stability map.
    Study {
        #[command(subcommand)]
        study: StudyCommand,
    },
    /// List the built-in scenes (kfvs run NAME), one line each, and the scheme presets.
    Scenes,
    /// Print the shell completion script for SHELL.
    ///
    /// For example kfvs completions bash > ~/.local/share/bash-completion/completions/kfvs
    Completions { shell: clap_complete::Shell },
    /// Print the man page kfvs(1) as roff, or write every page into a folder.
    ///
    /// kfvs man > kfvs.1 && man ./kfvs.1
    Man {
        /// Write kfvs.1 and one page per subcommand (kfvs-run.1, kfvs-study-vortex.1, ...) into DIR.
        #[arg(long)]
        dir: Option<PathBuf>,
    },
}

#[derive(Debug, Subcommand)]
pub enum StudyCommand {
    /// Observed convergence orders on a smooth periodic case.
    Order(OrderArgs),
    /// Error against wall time for every method on a ladder of grids.
    Precision(PrecisionArgs),
    /// Particle noise against the finite-volume result on the seed case, over ppc,
    /// sampling and --conserve, with fitted rates.
    Particles(ParticleStudyArgs),
    /// 2D: Quirk's odd-even decoupling test (Mach 6 shock down a channel,
    /// centre row perturbed by 1e-6): growth of the perturbation per flux.
    Quirk(QuirkArgs),
    /// 2D: convergence and work-precision on the isentropic vortex (exact
    /// solution), with a fitted rate per method.
    Vortex(VortexArgs),
    /// Sweep the CFL number over hard cases and classify where each method fails.
    Stability(StabilityArgs),
    /// Random Riemann problems (vacuum, near vacuum, strong shocks, generic):
    /// every method on each, counted ok / stopped / nan / conservation.
    Robustness(RobustnessArgs),
}

/// Flags of `kfvs study order`.
#[derive(Debug, Args)]
pub struct OrderArgs {
    #[command(flatten)]
    pub common: StudyArgs,
    /// density-wave or acoustic-wave (or any case with an exact solution).
    #[arg(long, default_value = "density-wave")]
    pub case: String,
    /// Grids, comma-separated.
    #[arg(long, default_value = "50,100,200,400,800", value_delimiter = ',', value_parser = parse_ladder)]
    pub ladder: Vec<usize>,
    #[arg(long, default_value_t = 0.8, allow_hyphen_values = true)]
    pub cfl: f64,
}

/// Flags of `kfvs study precision`.
#[derive(Debug, Args)]
pub struct PrecisionArgs {
    #[command(flatten)]
    pub common: StudyArgs,
    #[arg(long, default_value = "seed")]
    pub case: String,
    #[arg(long, default_value = "25,50,100,200,400,800,1600,3200", value_delimiter = ',', value_parser = parse_ladder)]
    pub ladder: Vec<usize>,
    #[arg(long, default_value_t = 0.8, allow_hyphen_values = true)]
    pub cfl: f64,
    /// Timed repeats per point (fewer for long runs); the median is used.
    #[arg(long, default_value_t = 5)]
    pub repeats: usize,
    /// Particles per cell of the particle-mode lines (optimal sampling,
    /// conserve); an empty list leaves them out.
    #[arg(long, default_value = "100,1000", value_delimiter = ',')]
    pub ppc: Vec<usize>,
    /// Largest grid of the particle-mode lines.
    #[arg(long, default_value_t = 400)]
    pub particle_max_n: usize,
}

/// Flags of `kfvs study stability`.
#[derive(Debug, Args)]
pub struct StabilityArgs {
    #[command(flatten)]
    pub common: StudyArgs,
    /// Cases, comma-separated (default: the twelve hard cases).
    #[arg(long, value_delimiter = ',')]
    pub cases: Option<Vec<String>>,
    #[arg(long, default_value_t = 200)]
    pub n: usize,
    #[arg(long, default_value_t = 0.1, allow_hyphen_values = true)]
    pub cfl_min: f64,
    #[arg(long, default_value_t = 1.5, allow_hyphen_values = true)]
    pub cfl_max: f64,
    #[arg(long, default_value_t = 0.1, allow_hyphen_values = true)]
    pub cfl_step: f64,
    /// Grids of the second sweep, comma-separated (methods that fail only on
    /// fine grids show there).
    #[arg(long, default_value = "100,200,400,800,1600,3200,6400", value_delimiter = ',', value_parser = parse_ladder)]
    pub ladder: Vec<usize>,
    /// CFL number of the sweep over grids.
    #[arg(long, default_value_t = config::DEFAULT_CFL, allow_hyphen_values = true)]
    pub ladder_cfl: f64,
}

/// Flags of `kfvs study robustness`.
#[derive(Debug, Args)]
pub struct RobustnessArgs {
    #[command(flatten)]
    pub common: StudyArgs,
    /// Problems (each run with every method).
    #[arg(long, default_value_t = 3000)]
    pub count: usize,
    /// Seed of the problems' stream (the same seed, the same problems).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Cells of every run.
    #[arg(long, default_value_t = 100)]
    pub n: usize,
    #[arg(long, default_value_t = config::DEFAULT_CFL, allow_hyphen_values = true)]
    pub cfl: f64,
}

/// Flags of `kfvs study particles`.
#[derive(Debug, Args)]
pub struct ParticleStudyArgs {
    #[arg(long, default_value = "kaniel", help = FluxName::help("Kinetic fluxes (comma list)"))]
    pub flux: String,
    /// Cells of the seed case.
    #[arg(long, default_value_t = 100)]
    pub n: usize,
    /// Particles per cell, comma list.
    #[arg(long, default_value = "10,100,1000,10000", value_delimiter = ',')]
    pub ppc: Vec<usize>,
    /// Samplings, comma list.
    #[arg(long, default_value = "random,halton,optimal", value_delimiter = ',')]
    pub sampling: Vec<Sampling>,
    /// Particle shape.
    #[arg(long, default_value = "point")]
    pub shape: Shape,
    /// Seeds averaged per point.
    #[arg(long, default_value_t = 3)]
    pub seeds: u64,
    /// Output folder (default out/study-particles).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Flags of `kfvs study quirk`: the study flags, at first order unless told
/// (`--out` listed last in the help).
#[derive(Debug, Args)]
#[command(mut_arg("order", |a| a.default_value("1")
    .help("Orders: 1, 2 or 1,2 (second order: MUSCL + SSP-RK2 with --limiter)")))]
#[command(mut_arg("out", |a| a.help("Output folder (default out/study-quirk)").display_order(100)))]
pub struct QuirkArgs {
    #[command(flatten)]
    pub common: StudyArgs,
    /// Cells along the channel [0, 20].
    #[arg(long, default_value_t = 400)]
    pub nx: usize,
    /// Cells across the channel [0, 1] (the seed is in row ny / 2).
    #[arg(long, default_value_t = 20)]
    pub ny: usize,
    /// Samples of the history: t_end = 2.5 in equal pieces.
    #[arg(long, default_value_t = 10)]
    pub samples: usize,
    /// CFL number (default: the case's, 0.8).
    #[arg(long, allow_hyphen_values = true)]
    pub cfl: Option<f64>,
}

/// Flags of `kfvs study vortex`.
#[derive(Debug, Args)]
pub struct VortexArgs {
    #[command(flatten)]
    pub common: StudyArgs,
    /// Cells per side of the n x n grids, comma-separated (at least two).
    #[arg(long, default_value = "32,64,128", value_delimiter = ',', value_parser = parse_ladder)]
    pub ladder: Vec<usize>,
    /// End time for every order. Default: 0.25 at first order, 1 at second.
    /// First order needs the short time: at t = 1 the O(h^2) part of its error
    /// (a vortex smeared over its whole core) still counts on 32 ... 128
    /// cells and the fitted rate is pre-asymptotic (pairwise 0.63 ... 0.91
    /// from 16 to 256 cells); at t = 0.25 it is 0.95. Second order is
    /// asymptotic at t = 1 (rate 2.2).
    #[arg(long, allow_hyphen_values = true)]
    pub t_end: Option<f64>,
    /// CFL number of the unsplit 2D update (0.8, as in the vortex convergence test).
    #[arg(long, default_value_t = 0.8, allow_hyphen_values = true)]
    pub cfl: f64,
    /// Timed repeats per point; the median wall time is used.
    #[arg(long, default_value_t = 3)]
    pub repeats: usize,
}

/// Flags every study takes.
#[derive(Debug, Args)]
pub struct StudyArgs {
    #[arg(long, default_value = "all", help = FluxName::help("Fluxes (comma list or all)"))]
    pub flux: String,
    /// Orders: 1, 2, 3 (WENO5-Z + SSP-RK3, 1D studies only) or a list, 1,2.
    #[arg(long, default_value = "1,2")]
    pub order: String,
    /// Limiter at second order.
    #[arg(long, default_value = "van-leer")]
    pub limiter: LimiterName,
    /// Output folder (default out/study-NAME).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

impl StudyArgs {
    /// The flags, checked; the output folder defaults to `out/study-STUDY`.
    fn common(&self, study: &str) -> crate::error::Result<Common> {
        let flux = &self.flux;
        let fluxes =
            FluxName::parse_list(flux).map_err(|msg| KfvsError::invalid("--flux", flux, msg))?;
        let orders = OrderList::Text(self.order.clone())
            .parse()
            .map_err(|msg| KfvsError::invalid("--order", &self.order, msg))?;
        let two_d = matches!(study, "quirk" | "vortex");
        if two_d && orders.contains(&Order::Third) {
            let refused = config::NO_THIRD_ORDER_IN_2D;
            return Err(KfvsError::invalid("--order", &self.order, refused));
        }
        Ok(Common {
            fluxes,
            orders,
            limiter: self.limiter,
            out: self
                .out
                .clone()
                .unwrap_or_else(|| command::default_out(study)),
        })
    }
}

fn parse_ladder(text: &str) -> std::result::Result<usize, String> {
    text.trim()
        .parse::<usize>()
        .map_err(|_| format!("{text:?} is not a number of cells"))
}

#[derive(Debug, Args)]
pub struct BenchArgs {
    #[arg(long, default_value = "kaniel", help = FluxName::help("One flux"))]
    pub flux: String,
    /// Number of cells (per side with --dim 2).
    #[arg(long, default_value_t = 1_000_000)]
    pub n: usize,
    /// 1: a lane of n cells (the seed case); 2: an n x n grid (Toro's
    /// cylindrical explosion, any flux and order, fv or --mode particles).
    #[arg(long, default_value_t = 1)]
    pub dim: usize,
    /// Steps per repeat.
    #[arg(long, default_value_t = 100)]
    pub steps: usize,
    /// Threads (K > 1 uses rayon).
    #[arg(long, default_value_t = 1)]
    pub threads: usize,
    /// Spatial order: 1, 2 (MUSCL + SSP-RK2) or 3 (WENO5-Z + SSP-RK3; 1D only).
    #[arg(long, default_value_t = 1)]
    pub order: u8,
    /// Slope limiter at second order.
    #[arg(long, default_value = "van-leer")]
    pub limiter: LimiterName,
    /// Timed repeats; the median is reported.
    #[arg(long, default_value_t = 5)]
    pub repeats: usize,
    /// fv or particles (then particles_per_s is printed too).
    #[arg(long, default_value = "fv")]
    pub mode: Mode,
    /// Particles per cell (particle mode).
    #[arg(long, default_value_t = crate::particles::DEFAULT_PPC)]
    pub ppc: usize,
    /// Particle sampling.
    #[arg(long, default_value = "random")]
    pub sampling: Sampling,
    /// Moment matching: true or false.
    #[arg(long, default_value_t = true, action = clap::ArgAction::Set, value_name = "true|false")]
    pub conserve: bool,
    /// Particle shape.
    #[arg(long, default_value = "point")]
    pub shape: Shape,
}

/// What a command printed, for main to show: normal output and warnings.
#[derive(Default)]
pub struct Outcome {
    pub stdout: String,
    pub warnings: Vec<String>,
}

/// Run a parsed command. Errors carry their exit code ([`KfvsError::exit_code`]).
pub fn execute(cli: Cli) -> std::result::Result<Outcome, (KfvsError, Outcome)> {
    driver::set_verbosity(match (cli.quiet, cli.verbose) {
        (true, _) => driver::Verbosity::Quiet,
        (false, true) => driver::Verbosity::Verbose,
        (false, false) => driver::Verbosity::Normal,
    });
    let printed = |text: crate::error::Result<String>| {
        text.map(|stdout| Outcome {
            stdout,
            warnings: vec![],
        })
        .map_err(no_output)
    };
    match cli.command {
        Command::Riemann(args) => solve(config::read(None, args, None).map_err(no_output)?, None),
        Command::Run {
            scene: Some(scene),
            restart: Some(_),
            ..
        } => Err(no_output(KfvsError::invalid(
            "scene file",
            scene.display(),
            "--restart continues the run of OUT/config.toml: give no scene file with it",
        ))),
        Command::Run {
            restart: Some(out),
            args,
            ..
        } => {
            let (scene, restart) = checkpoint::read_restart(&out, args).map_err(no_output)?;
            solve(scene, Some(restart))
        }
        Command::Run { scene, args, .. } => {
            let scene = read_run(&scene.unwrap_or_default(), args);
            solve(scene.map_err(no_output)?, None)
        }
        Command::Relax(args) => printed(args.run()),
        Command::RarefiedTube(args) => printed(args.run()),
        Command::Study { study } => printed(run_study(study, &progress_reporter())),
        Command::Bench(args) => {
            printed(args.params().and_then(|p| bench::run(&p)).map(|l| l + "\n"))
        }
        Command::Scenes => printed(crate::scenes::list()),
        Command::Completions { shell } => {
            let mut script = Vec::new();
            clap_complete::generate(shell, &mut Cli::command(), "kfvs", &mut script);
            printed(Ok(String::from_utf8_lossy(&script).into_owned()))
        }
        Command::Man { dir } => printed(man_page(dir)),
    }
}

/// The man page kfvs(1) as roff; with `dir`, every page (kfvs.1 and one
/// per subcommand) written there instead, and their folder named.
fn man_page(dir: Option<PathBuf>) -> crate::error::Result<String> {
    let Some(dir) = dir else {
        let mut roff = Vec::new();
        let page = clap_mangen::Man::new(Cli::command()).render(&mut roff);
        page.map_err(|e| KfvsError::io("render", "kfvs.1", e))?;
        return Ok(String::from_utf8_lossy(&roff).into_owned());
    };
    std::fs::create_dir_all(&dir)
        .and_then(|()| clap_mangen::generate_to(Cli::command(), &dir))
        .map_err(|e| KfvsError::io("write man pages into", &dir, e))?;
    Ok(format!("wrote {}\n", dir.display()))
}

/// The scene of `kfvs run SCENE` with the flags `args`; its output folder
/// is `out/<SCENE's stem>` unless a layer names one.
pub fn read_run(scene: &std::path::Path, args: Layer) -> crate::error::Result<Scene> {
    let stem = scene
        .file_stem()
        .map(PathBuf::from)
        .unwrap_or_else(|| "scene".into());
    let default_out = PathBuf::from("out").join(stem);
    config::read(Some(scene), args, Some(&default_out))
}

impl BenchArgs {
    /// The flags, checked: one flux, order 1, 2 or 3 (1 or 2 in 2D), and
    /// with `--mode particles` a valid ppc at first order.
    fn params(&self) -> crate::error::Result<BenchParams> {
        use crate::particles::{self, ParticleParams};
        let flux = FluxName::parse(&self.flux).ok_or_else(|| {
            let valid = format!("one of {}", FluxName::valid());
            KfvsError::invalid("--flux", &self.flux, valid)
        })?;
        let order = Order::from_number(self.order)
            .ok_or_else(|| KfvsError::invalid("--order", self.order, "1, 2 or 3"))?;
        if self.dim == 2 && order == Order::Third {
            let refused = config::NO_THIRD_ORDER_IN_2D;
            return Err(KfvsError::invalid("--order", self.order, refused));
        }
        let particles = if self.mode == Mode::Fv {
            None
        } else {
            particles::check_ppc("--ppc", self.ppc, self.n, self.threads)?;
            if order != Order::First {
                return Err(KfvsError::invalid(
                    "--order",
                    self.order,
                    "the particle mode is the first-order kinetic scheme's twin: use --order 1 with --mode particles",
                ));
            }
            Some(ParticleParams {
                ppc: self.ppc,
                sampling: self.sampling,
                seed: particles::DEFAULT_SEED,
                conserve: self.conserve,
                shape: self.shape,
            })
        };
        Ok(BenchParams {
            flux,
            order,
            limiter: self.limiter,
            n: self.n,
            steps: self.steps,
            threads: self.threads,
            repeats: self.repeats,
            particles,
            dim: self.dim,
        })
    }
}

fn no_output(e: KfvsError) -> (KfvsError, Outcome) {
    (e, Outcome::default())
}

/// Run a scene of either dimension (or continue it, `restart`): its table
/// and `wrote <out>` on stdout; a run that stopped on a non-physical state is
/// an error (exit 3) after its outputs, one stopped by SIGINT or SIGTERM
/// ([`crate::interrupt`], installed here) too (exit 130 or 143).
fn solve(
    scene: Scene,
    restart: Option<Restart>,
) -> std::result::Result<Outcome, (KfvsError, Outcome)> {
    let installed = crate::interrupt::install();
    let mut warnings = scene.warnings();
    let (report, out) = match &scene {
        Scene::Line(cfg) => (driver::execute_from(cfg, restart), &cfg.out),
        Scene::Plane(scene) => (driver::execute_from(scene, restart), &scene.out),
    };
    if let Err(e) = installed {
        warnings.push(format!(
            "signals stop the run at once, without a checkpoint: {e}"
        ));
    }
    let report = match report {
        Ok(r) => r,
        Err(e) => {
            let stdout = String::new();
            return Err((e, Outcome { stdout, warnings }));
        }
    };
    warnings.extend(report.runs.iter().filter_map(|r| r.oscillation_line()));
    let failures = report.failures();
    let stopped = report.interrupted().map(|r| {
        let signal = crate::interrupt::signal().unwrap_or(signal_hook::consts::SIGTERM);
        let message = format!(
            "stopped by {} in {} at step {} (t = {:e}): its checkpoint and last state written to {out}; continue with kfvs run --restart {out}",
            crate::interrupt::name(signal),
            r.method,
            r.steps,
            r.t,
            out = out.display()
        );
        KfvsError::Interrupted { signal, message }
    });
    let stdout = report.table + &format!("wrote {}\n", out.display());
    let outcome = Outcome { stdout, warnings };
    if let Some(e) = stopped {
        Err((e, outcome))
    } else if failures.is_empty() {
        Ok(outcome)
    } else {
        let msg = format!(
            "{} (outputs of the last good step written to {})",
            failures.join("; "),
            out.display()
        );
        Err((KfvsError::RunFailed(msg), outcome))
    }
}

/// Parse `std::env::args`-style arguments (for tests).
pub fn parse<I, T>(args: I) -> std::result::Result<Cli, clap::Error>
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    Cli::try_parse_from(args)
}

fn run_study(
    study: StudyCommand,
    progress: crate::study::Progress<'_>,
) -> crate::error::Result<String> {
    match study {
        StudyCommand::Order(a) => {
            let common = a.common.common("order")?;
            command::order_study(&common, &a.case, &a.ladder, a.cfl, progress)
        }
        StudyCommand::Precision(a) => command::precision_study(
            &a.common.common("precision")?,
            &a.case,
            &a.ladder,
            a.cfl,
            a.repeats,
            (&a.ppc, a.particle_max_n),
            progress,
        ),
        StudyCommand::Particles(a) => particle_study(&a, progress),
        StudyCommand::Quirk(a) => command::quirk_study(
            &a.common.common("quirk")?,
            (a.nx, a.ny),
            a.samples,
            a.cfl,
            progress,
        ),
        StudyCommand::Vortex(a) => command::vortex_study(
            &a.common.common("vortex")?,
            &a.ladder,
            (a.t_end, a.cfl, a.repeats),
            progress,
        ),
        StudyCommand::Stability(a) => {
            let cases = a
                .cases
                .unwrap_or_else(|| STABILITY_CASES.iter().map(|c| c.to_string()).collect());
            command::stability_study(
                &a.common.common("stability")?,
                &cases,
                (a.n, (a.cfl_min, a.cfl_max, a.cfl_step)),
                (&a.ladder, a.ladder_cfl),
                progress,
            )
        }
        StudyCommand::Robustness(a) => command::robustness_study(
            &a.common.common("robustness")?,
            (a.count, a.seed),
            a.n,
            a.cfl,
            progress,
        ),
    }
}

/// A progress bar on a terminal; on a pipe or log, a line at every tenth.
fn progress_reporter() -> impl Fn(usize, usize, &str) + Sync {
    let progress =
        driver::Progress::new("{elapsed_precise} [{bar:40}] {pos}/{len} {msg}", usize::MAX);
    let start = std::time::Instant::now();
    move |done: usize, total: usize, what: &str| {
        let Some(tenth) = (done * 10).checked_div(total) else {
            return;
        };
        let seconds = start.elapsed().as_secs_f64();
        let line = || format!("[{seconds:>6.1} s] {done}/{total} {what}");
        progress.show((done as u64, total as u64), tenth, what, line);
        if done == total {
            progress.finish();
        }
    }
}

fn particle_study(
    a: &ParticleStudyArgs,
    progress: crate::study::Progress<'_>,
) -> crate::error::Result<String> {
    use crate::particles::study::{markdown, markdown_to_exact, noise_study};
    let fluxes =
        FluxName::parse_list(&a.flux).map_err(|msg| KfvsError::invalid("--flux", &a.flux, msg))?;
    if let Some(f) = fluxes.iter().find(|f| !f.is_kinetic()) {
        return Err(KfvsError::invalid(
            "--flux",
            f,
            crate::flux::particle_refusal_reason(f.as_str()),
        ));
    }
    let (samplings, shape) = (a.sampling.clone(), a.shape);
    if a.ppc.is_empty() {
        return Err(KfvsError::invalid(
            "--ppc",
            "(empty)",
            "give at least one ppc",
        ));
    }
    for &ppc in &a.ppc {
        crate::particles::check_ppc("--ppc", ppc, a.n, 1)?;
    }
    if !(2..=100_000).contains(&a.n) {
        return Err(KfvsError::invalid("--n", a.n, "2 ... 100000 cells"));
    }
    if !(1..=100).contains(&a.seeds) {
        return Err(KfvsError::invalid("--seeds", a.seeds, "1 ... 100"));
    }
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| command::default_out("particles"));
    crate::output::prepare_dir(&out)?;
    let mut text = String::new();
    let mut all = Vec::new();
    for (k, &flux) in fluxes.iter().enumerate() {
        progress(k, fluxes.len(), &format!("{flux}"));
        let (reference, points) = noise_study(flux, a.n, &a.ppc, &samplings, shape, a.seeds)?;
        text += &format!(
            "\n{flux}, shape {shape}: L1(rho) between particle and finite-volume results, seed case, n = {} (mean of {} seeds)\n\n",
            a.n, a.seeds
        );
        text += &markdown(&reference, &points);
        text += "\n";
        text += &markdown_to_exact(&points);
        all.extend(points);
    }
    progress(fluxes.len(), fluxes.len(), "done");
    crate::study::report::write_csv(&out.join("particles.csv"), &all)?;
    text += &format!("wrote {}\n", out.join("particles.csv").display());
    Ok(text)
}
