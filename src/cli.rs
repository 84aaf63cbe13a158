//! Command-line interface (clap): `kfvs riemann`, `kfvs run`, `kfvs bench`.
//! Flags have the names of the TOML keys (`--t-end` is `t_end`).

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

use crate::bench::{self, BenchParams};
use crate::config::{self, FluxList, Layer, OrderList, Scene};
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
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Solve a shock-tube (Riemann) problem with each flux and compare with the exact solution.
    Riemann(ProblemArgs),
    /// Run a scene file (runs/*.toml); flags override the file's values.
    Run {
        /// Scene file.
        scene: PathBuf,
        #[command(flatten)]
        args: ProblemArgs,
    },
    /// Time fixed steps of the seed case and print cells_per_s (cell updates per second).
    Bench(BenchArgs),
    /// Studies: convergence orders, work-precision chart, stability map.
    Study {
        #[command(subcommand)]
        study: StudyCommand,
    },
}

#[derive(Debug, Subcommand)]
pub enum StudyCommand {
    /// Observed convergence orders on a smooth periodic case.
    Order {
        #[command(flatten)]
        common: StudyArgs,
        /// density-wave or acoustic-wave (or any case with an exact solution).
        #[arg(long, default_value = "density-wave")]
        case: String,
        /// Grids, comma-separated.
        #[arg(long, default_value = "50,100,200,400,800", value_delimiter = ',', value_parser = parse_ladder)]
        ladder: Vec<usize>,
        #[arg(long, default_value_t = 0.8, allow_hyphen_values = true)]
        cfl: f64,
    },
    /// Error against wall time for every method on a ladder of grids.
    Precision {
        #[command(flatten)]
        common: StudyArgs,
        #[arg(long, default_value = "seed")]
        case: String,
        #[arg(long, default_value = "25,50,100,200,400,800,1600,3200", value_delimiter = ',', value_parser = parse_ladder)]
        ladder: Vec<usize>,
        #[arg(long, default_value_t = 0.8, allow_hyphen_values = true)]
        cfl: f64,
        /// Timed repeats per point (fewer for long runs); the median is used.
        #[arg(long, default_value_t = 5)]
        repeats: usize,
        /// Particles per cell of the particle-mode lines (optimal sampling,
        /// conserve); an empty list leaves them out.
        #[arg(long, default_value = "100,1000", value_delimiter = ',')]
        ppc: Vec<usize>,
        /// Largest grid of the particle-mode lines.
        #[arg(long, default_value_t = 400)]
        particle_max_n: usize,
    },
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
    Stability {
        #[command(flatten)]
        common: StudyArgs,
        /// Cases, comma-separated (default: the twelve hard cases).
        #[arg(long, value_delimiter = ',')]
        cases: Option<Vec<String>>,
        #[arg(long, default_value_t = 200)]
        n: usize,
        #[arg(long, default_value_t = 0.1, allow_hyphen_values = true)]
        cfl_min: f64,
        #[arg(long, default_value_t = 1.5, allow_hyphen_values = true)]
        cfl_max: f64,
        #[arg(long, default_value_t = 0.1, allow_hyphen_values = true)]
        cfl_step: f64,
    },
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

/// Flags of `kfvs study quirk`.
#[derive(Debug, Args)]
pub struct QuirkArgs {
    #[arg(long, default_value = "all", help = FluxName::help("Fluxes (comma list or all)"))]
    pub flux: String,
    /// Orders: 1, 2 or 1,2 (second order: MUSCL + SSP-RK2 with --limiter).
    #[arg(long, default_value = "1")]
    pub order: String,
    /// Limiter at second order.
    #[arg(long, default_value = "van-leer")]
    pub limiter: LimiterName,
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
    /// Output folder (default out/study-quirk).
    #[arg(long)]
    pub out: Option<PathBuf>,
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
    /// Orders: 1, 2 or 1,2.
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
    fn common(&self, study: &str) -> crate::error::Result<Common> {
        study_common(&self.flux, &self.order, self.limiter, &self.out, study)
    }
}

/// The flags every study takes, checked.
fn study_common(
    flux: &str,
    order: &str,
    limiter: LimiterName,
    out: &Option<PathBuf>,
    study: &str,
) -> crate::error::Result<Common> {
    let fluxes =
        FluxName::parse_list(flux).map_err(|msg| KfvsError::invalid("--flux", flux, msg))?;
    let orders = OrderList::Text(order.to_string())
        .parse()
        .map_err(|msg| KfvsError::invalid("--order", order, msg))?;
    Ok(Common {
        fluxes,
        orders,
        limiter,
        out: out.clone().unwrap_or_else(|| command::default_out(study)),
    })
}

fn parse_ladder(text: &str) -> std::result::Result<usize, String> {
    text.trim()
        .parse::<usize>()
        .map_err(|_| format!("{text:?} is not a number of cells"))
}

/// Flags shared by `riemann` and `run`; each overrides the key of the same name.
#[derive(Debug, Args, Default)]
pub struct ProblemArgs {
    /// Built-in case: seed, sod, toro1 ... toro5, toro1-sonic, lax.
    #[arg(long)]
    pub case: Option<String>,
    /// Left state, primitive RHO,U,P.
    #[arg(long, value_name = "RHO,U,P", allow_hyphen_values = true, value_parser = parse_triple)]
    pub left: Option<[f64; 3]>,
    /// Right state, primitive RHO,U,P.
    #[arg(long, value_name = "RHO,U,P", allow_hyphen_values = true, value_parser = parse_triple)]
    pub right: Option<[f64; 3]>,
    /// Ratio of specific heats (1 < gamma <= 3 for the kinetic splittings).
    #[arg(long, allow_hyphen_values = true)]
    pub gamma: Option<f64>,
    /// Diaphragm position.
    #[arg(long, allow_hyphen_values = true)]
    pub x0: Option<f64>,
    /// Domain A,B.
    #[arg(long, value_name = "A,B", allow_hyphen_values = true, value_parser = parse_pair)]
    pub domain: Option<[f64; 2]>,
    /// End time.
    #[arg(long, allow_hyphen_values = true)]
    pub t_end: Option<f64>,
    /// Number of cells.
    #[arg(long)]
    pub n: Option<usize>,
    /// CFL number against each flux's own largest signal speed (see README).
    #[arg(long, allow_hyphen_values = true)]
    pub cfl: Option<f64>,
    #[arg(long, value_name = "NAME[,NAME...]|all", help = FluxName::help("Flux or comma-separated fluxes"))]
    pub flux: Option<String>,
    /// Spatial order: 1 (three-point), 2 (MUSCL + SSP-RK2), or 1,2 for both.
    #[arg(long, value_name = "1|2|1,2")]
    pub order: Option<String>,
    /// Slope limiter at second order.
    #[arg(long)]
    pub limiter: Option<LimiterName>,
    /// Boundary: transmissive, reflective, periodic (every side), or LEFT,RIGHT in 1D.
    #[arg(long)]
    pub boundary: Option<String>,
    /// Scheme preset file (schemes/*.toml).
    #[arg(long)]
    pub scheme: Option<PathBuf>,
    /// Threads for the update (1: serial).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Output folder (default: out/CASE, git-ignored).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// fv (finite volume; with --particle-regions the hybrid) or particles (every cell).
    #[arg(long)]
    pub mode: Option<Mode>,
    /// Particles per cell and step (particle cells).
    #[arg(long)]
    pub ppc: Option<usize>,
    /// Particle sampling.
    #[arg(long)]
    pub sampling: Option<Sampling>,
    /// Seed of the particle streams.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Moment matching of each cell's sample: true (default) or false.
    #[arg(long, value_name = "true|false")]
    pub conserve: Option<bool>,
    /// Particle shape at deposit: point (default) or cell (spread over the cell width).
    #[arg(long)]
    pub shape: Option<Shape>,
    /// 2D scenes: cells along x.
    #[arg(long)]
    pub nx: Option<usize>,
    /// 2D scenes: cells along y.
    #[arg(long)]
    pub ny: Option<usize>,
    /// 2D scenes: snapshot interval in time (VTK and line cuts at every multiple).
    #[arg(long, allow_hyphen_values = true)]
    pub every: Option<f64>,
    /// 2D scenes: write VTK image data (.vti) of all fields: true (default) or false.
    #[arg(long, value_name = "true|false")]
    pub vtk: Option<bool>,
    /// Regions that run as particles in an fv run: intervals A,B[;A,B...]
    /// in 1D, rectangles X0,X1,Y0,Y1[;...] in 2D.
    #[arg(long, value_name = "A,B[;A,B...]", allow_hyphen_values = true, value_parser = parse_regions)]
    pub particle_regions: Option<Regions>,
}

/// A list of regions, `A,B;C,D` (each a comma list of numbers).
#[derive(Debug, Clone, PartialEq)]
pub struct Regions(pub Vec<Vec<f64>>);

fn parse_regions(text: &str) -> std::result::Result<Regions, String> {
    text.split(';')
        .filter(|t| !t.trim().is_empty())
        .map(|r| {
            r.split(',')
                .map(|v| {
                    v.trim()
                        .parse::<f64>()
                        .map_err(|_| format!("{:?} in {text:?} is not a number", v.trim()))
                })
                .collect()
        })
        .collect::<std::result::Result<Vec<_>, _>>()
        .map(Regions)
}

impl ProblemArgs {
    /// The command line as a configuration layer.
    pub fn layer(&self) -> Layer {
        Layer {
            case: self.case.clone(),
            scheme: self.scheme.clone(),
            gamma: self.gamma,
            left: self.left,
            right: self.right,
            x0: self.x0,
            domain: self.domain,
            t_end: self.t_end,
            n: self.n,
            cfl: self.cfl,
            flux: self.flux.clone().map(FluxList::One),
            order: self.order.clone().map(OrderList::Text),
            limiter: self.limiter,
            boundary: self
                .boundary
                .clone()
                .map(crate::boundary::BoundarySpec::Name),
            threads: self.threads,
            out: self.out.clone(),
            mode: self.mode,
            ppc: self.ppc,
            sampling: self.sampling,
            seed: self.seed,
            conserve: self.conserve,
            shape: self.shape,
            particle_regions: self.particle_regions.clone().map(|r| r.0),
            nx: self.nx,
            ny: self.ny,
            every: self.every,
            vtk: self.vtk,
            ..Layer::default()
        }
    }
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
    /// Spatial order, 1 or 2.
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

fn parse_numbers<const N: usize>(text: &str, what: &str) -> std::result::Result<[f64; N], String> {
    let parts: Vec<&str> = text.split(',').collect();
    if parts.len() != N {
        return Err(format!(
            "expected {what} ({N} comma-separated numbers), got {text:?}"
        ));
    }
    let mut out = [0.0; N];
    for (o, p) in out.iter_mut().zip(parts) {
        *o = p.trim().parse().map_err(|_| {
            format!(
                "{:?} in {text:?} is not a number (expected {what})",
                p.trim()
            )
        })?;
    }
    Ok(out)
}

fn parse_triple(text: &str) -> std::result::Result<[f64; 3], String> {
    parse_numbers(text, "RHO,U,P")
}

fn parse_pair(text: &str) -> std::result::Result<[f64; 2], String> {
    parse_numbers(text, "A,B")
}

/// What a command printed, for main to show: normal output and warnings.
pub struct Outcome {
    pub stdout: String,
    pub warnings: Vec<String>,
}

/// Run a parsed command. Errors carry their exit code ([`KfvsError::exit_code`]).
pub fn execute(cli: Cli) -> std::result::Result<Outcome, (KfvsError, Outcome)> {
    match cli.command {
        Command::Riemann(args) => solve(config::read(None, args.layer(), None).map_err(no_output)?),
        Command::Run { scene, args } => {
            let stem = scene
                .file_stem()
                .map(PathBuf::from)
                .unwrap_or_else(|| "scene".into());
            let default_out = PathBuf::from("out").join(stem);
            solve(config::read(Some(&scene), args.layer(), Some(&default_out)).map_err(no_output)?)
        }
        Command::Study { study } => {
            let progress = progress_reporter();
            let text = run_study(study, &progress).map_err(no_output)?;
            Ok(Outcome {
                stdout: text,
                warnings: vec![],
            })
        }
        Command::Bench(args) => {
            let flux = FluxName::parse(&args.flux)
                .ok_or_else(|| {
                    KfvsError::invalid(
                        "--flux",
                        &args.flux,
                        format!("one of {}", FluxName::valid()),
                    )
                })
                .map_err(no_output)?;
            let order = Order::from_number(args.order)
                .ok_or_else(|| KfvsError::invalid("--order", args.order, "1 or 2"))
                .map_err(no_output)?;
            let limiter = args.limiter;
            let particles = bench_particles(&args).map_err(no_output)?;
            if particles.is_some() && order == Order::Second {
                return Err(no_output(KfvsError::invalid(
                    "--order",
                    2,
                    "the particle mode is the first-order kinetic scheme's twin: use --order 1 with --mode particles",
                )));
            }
            let params = BenchParams {
                flux,
                order,
                limiter,
                n: args.n,
                steps: args.steps,
                threads: args.threads,
                repeats: args.repeats,
                particles,
                dim: args.dim,
            };
            let line = bench::run(&params).map_err(no_output)?;
            Ok(Outcome {
                stdout: line + "\n",
                warnings: vec![],
            })
        }
    }
}

/// The particle parameters of `kfvs bench --mode particles`, checked.
fn bench_particles(
    args: &BenchArgs,
) -> std::result::Result<Option<crate::particles::ParticleParams>, KfvsError> {
    use crate::particles;
    if args.mode == Mode::Fv {
        return Ok(None);
    }
    particles::check_ppc("--ppc", args.ppc, args.n, args.threads)?;
    Ok(Some(particles::ParticleParams {
        ppc: args.ppc,
        sampling: args.sampling,
        seed: particles::DEFAULT_SEED,
        conserve: args.conserve,
        shape: args.shape,
    }))
}

fn no_output(e: KfvsError) -> (KfvsError, Outcome) {
    (
        e,
        Outcome {
            stdout: String::new(),
            warnings: vec![],
        },
    )
}

/// Run a scene of either dimension: its table and `wrote <out>` on stdout; a
/// run that stopped on a non-physical state is an error (exit 3) after its
/// outputs.
fn solve(scene: Scene) -> std::result::Result<Outcome, (KfvsError, Outcome)> {
    let (report, out, warnings) = match &scene {
        Scene::Line(cfg) => (driver::execute(cfg), &cfg.out, config::warnings(cfg)),
        Scene::Plane(scene) => {
            let cfl = scene.numerics.cfl;
            let warning = format!(
                "cfl = {cfl} is above 1, the bound of the unsplit 2D update (see README): expect blow-up"
            );
            let warnings = (cfl > 1.0).then_some(warning).into_iter().collect();
            (driver::execute(scene), &scene.out, warnings)
        }
    };
    let report = match report {
        Ok(r) => r,
        Err(e) => {
            let stdout = String::new();
            return Err((e, Outcome { stdout, warnings }));
        }
    };
    let failures = report.failures();
    let stdout = report.table + &format!("wrote {}\n", out.display());
    let outcome = Outcome { stdout, warnings };
    if failures.is_empty() {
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
        StudyCommand::Order {
            common,
            case,
            ladder,
            cfl,
        } => command::order_study(&common.common("order")?, &case, &ladder, cfl, progress),
        StudyCommand::Precision {
            common,
            case,
            ladder,
            cfl,
            repeats,
            ppc,
            particle_max_n,
        } => {
            let particles = command::ParticleLadder {
                ppcs: ppc,
                max_n: particle_max_n,
            };
            command::precision_study(
                &common.common("precision")?,
                &case,
                &ladder,
                cfl,
                repeats,
                &particles,
                progress,
            )
        }
        StudyCommand::Particles(a) => particle_study(&a, progress),
        StudyCommand::Quirk(a) => command::quirk_study(
            &study_common(&a.flux, &a.order, a.limiter, &a.out, "quirk")?,
            (a.nx, a.ny),
            a.samples,
            a.cfl,
            progress,
        ),
        StudyCommand::Vortex(a) => command::vortex_study(
            &a.common.common("vortex")?,
            &command::VortexArgs {
                ladder: a.ladder,
                t_end: a.t_end,
                cfl: a.cfl,
                repeats: a.repeats,
            },
            progress,
        ),
        StudyCommand::Stability {
            common,
            cases,
            n,
            cfl_min,
            cfl_max,
            cfl_step,
        } => {
            let cases =
                cases.unwrap_or_else(|| STABILITY_CASES.iter().map(|c| c.to_string()).collect());
            command::stability_study(
                &common.common("stability")?,
                &cases,
                n,
                (cfl_min, cfl_max, cfl_step),
                progress,
            )
        }
    }
}

/// A progress bar on a terminal; on a pipe or log, a line at every tenth.
fn progress_reporter() -> impl Fn(usize, usize, &str) + Sync {
    use std::io::IsTerminal;
    let bar = indicatif::ProgressBar::new(0);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} {msg}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let terminal = std::io::stderr().is_terminal();
    let last_tenth = std::sync::atomic::AtomicUsize::new(usize::MAX);
    let start = std::time::Instant::now();
    move |done: usize, total: usize, what: &str| {
        if terminal {
            bar.set_length(total as u64);
            bar.set_position(done as u64);
            bar.set_message(what.to_string());
            if done == total {
                bar.finish_and_clear();
            }
        } else if let Some(tenth) = (done * 10).checked_div(total) {
            if last_tenth.swap(tenth, std::sync::atomic::Ordering::Relaxed) != tenth {
                eprintln!(
                    "[{:>6.1} s] {done}/{total} {what}",
                    start.elapsed().as_secs_f64()
                );
            }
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
