//! The one scene reader, for 1D and 2D: layered run configuration, built-in
//! defaults < case < scheme preset (`schemes/*.toml`) < scene file
//! (`runs/*.toml`) < command line.
//!
//! Every layer is the same flat set of optional, typed keys ([`Layer`]: one
//! list, written once, for the scene file, the command line and the
//! `config.toml` a run writes); a scheme preset may only hold scheme keys
//! ([`SchemeFile`]). The same list is the command line of `kfvs riemann` and
//! `kfvs run`: `Layer` derives clap's `Args`, so a key that is a flag has its
//! help line and value syntax beside its type (see `layer!`), and the command
//! line is parsed straight into a layer. Enums (flux, limiter, mode, sampling, shape, image
//! fields) are parsed by serde and clap from their own definitions, aliases
//! included. Files are parsed with `deny_unknown_fields`, and errors name the
//! file, the line and the key. Every value is checked in the layer that gives
//! it ([`check`], so the message names the flag or the file and line), then
//! the merged configuration of the scene's dimension is checked as a whole:
//! [`line`] (a 1D shock tube, [`RunConfig`]) or [`plane`] (a 2D scene,
//! [`Scene2d`]). Both share [`Numerics`], the method keys with one set of
//! defaults. Nothing is written before the whole configuration is valid.
//!
//! Mixing dimensions is refused: a key or flag of the other dimension
//! ([`KEYS_1D`], [`KEYS_2D`]) is an error naming it.

use std::path::{Path, PathBuf};

use clap::builder::{StringValueParser, TypedValueParser};
use serde::{Deserialize, Serialize};

use crate::boundary::BoundarySpec;
use crate::error::{KfvsError, Result};
use crate::flux::FluxName;
use crate::particles::{self, Mode, ParticleParams, Sampling, Shape};
use crate::scenes::{BuiltIn, Catalogue, PRESETS, SCENES};
use crate::scheme::{LimiterName, Order};
use crate::time_loop::RunParams;
use crate::two_d::field::Field;
use crate::two_d::regions::{Region, StateSpec};

pub mod line;
pub mod plane;

pub use line::{RunConfig, MAX_CELLS};
pub use plane::{available_bytes, check_memory, Scene2d, BYTES_PER_CELL_RUN};

/// The defaults of every scene, 1D and 2D alike (the particle default is
/// [`crate::particles::DEFAULT_PPC`], the flux default every flux):
/// threads for the update (the results are the same bits for any count,
/// tested; two is the cores of the design machine);
pub const DEFAULT_THREADS: usize = 2;

/// The most steps a run may be estimated to take ([`Numerics::check_steps`]):
/// ten million, hours of a fine 1D grid; a run beyond it is almost always a
/// mistyped `t_end` or `cfl`.
pub const DEFAULT_MAX_STEPS: usize = 10_000_000;
/// cells of a 1D run;
pub const DEFAULT_N: usize = 100;
/// the CFL number (against each flux's own largest speed; in 2D against the
/// unsplit rate, see [`crate::two_d::solver`]).
pub const DEFAULT_CFL: f64 = 0.8;
pub const DEFAULT_CASE: &str = "seed";

/// Keys that only a 1D scene has, in the order a refusal looks for the one
/// it names. (`particle_regions` is a key of both: intervals in 1D,
/// rectangles in 2D.)
pub const KEYS_1D: &[&str] = &["left", "right", "x0", "domain", "n"];
/// Keys that only a 2D scene has, in the order a refusal looks for the one
/// it names.
pub const KEYS_2D: &[&str] = &[
    "x_range",
    "y_range",
    "background",
    "region",
    "nx",
    "ny",
    "images",
    "contours",
    "schlieren",
    "frames",
    "cuts",
];

/// A list of fluxes in a file: `"kaniel"`, `"kaniel,maxwell"`, `"all"` or an array.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum FluxList {
    One(String),
    Many(Vec<String>),
}

impl FluxList {
    /// The list as the user wrote it.
    pub fn text(&self) -> String {
        match self {
            FluxList::One(s) => format!("{s:?}"),
            FluxList::Many(v) => format!("{v:?}"),
        }
    }

    pub(crate) fn parse(&self) -> std::result::Result<Vec<FluxName>, String> {
        match self {
            FluxList::One(s) => FluxName::parse_list(s),
            FluxList::Many(v) => FluxName::parse_list(&v.join(",")),
        }
    }
}

/// Why order 3 is refused in 2D (scenes, studies, the benchmark).
pub const NO_THIRD_ORDER_IN_2D: &str = "valid orders in 2D are 1 and 2 (order 3, WENO5-Z + SSP-RK3, is 1D only for now: the 2D face loop holds one neighbour each side of a cell, WENO5 reads two)";

/// Orders in a file: `2` or `[1, 2]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum OrderList {
    One(i64),
    Many(Vec<i64>),
    /// From the command line: `"1,2"`.
    Text(String),
}

impl OrderList {
    pub(crate) fn text(&self) -> String {
        match self {
            OrderList::One(o) => o.to_string(),
            OrderList::Many(v) => format!("{v:?}"),
            OrderList::Text(s) => format!("{s:?}"),
        }
    }

    pub(crate) fn parse(&self) -> std::result::Result<Vec<Order>, String> {
        let numbers: Vec<i64> = match self {
            OrderList::One(o) => vec![*o],
            OrderList::Many(v) => v.clone(),
            OrderList::Text(s) => s
                .split(',')
                .map(|p| {
                    p.trim()
                        .parse::<i64>()
                        .map_err(|_| format!("{:?} is not 1, 2 or 3", p.trim()))
                })
                .collect::<std::result::Result<_, _>>()?,
        };
        let mut out = Vec::new();
        for n in numbers {
            let o = u8::try_from(n)
                .ok()
                .and_then(Order::from_number)
                .ok_or_else(|| {
                    format!("order {n}: valid orders are 1, 2 and 3 (or a list, 1,2)")
                })?;
            if !out.contains(&o) {
                out.push(o);
            }
        }
        if out.is_empty() {
            return Err("empty order list: valid orders are 1, 2 and 3".into());
        }
        Ok(out)
    }
}

/// The keys of a layer, written once: the struct (every key optional), the
/// list of keys it gives, the overlay of one layer on another, and the
/// command-line flags of `kfvs riemann` and `kfvs run` (clap's `Args`).
///
/// `flags` are the keys that are also flags, in the order of `--help`: each
/// is `--key` (`t_end` is `--t-end`), its doc comment is its help line (so
/// it is written for the command line: `RHO,U,P` rather than `[rho, u, p]`)
/// and an `#[arg(...)]` gives its value syntax where clap's default for the
/// type is not it. `file_only` keys are read from files only.
macro_rules! layer {
    (
        flags { $($(#[$flag_meta:meta])* $flag:ident: $flag_ty:ty,)* }
        file_only { $($(#[$file_meta:meta])* $file:ident: $file_ty:ty,)* }
    ) => {
        layer! {
            $($(#[$flag_meta])* #[arg(long)] $flag: $flag_ty,)*
            $($(#[$file_meta])* #[arg(skip)] $file: $file_ty,)*
        }
    };
    ($($(#[$meta:meta])* $key:ident: $ty:ty,)*) => {
        /// One layer of configuration: every key optional. The keys of a
        /// scene file, of the command line and of a run's `config.toml`.
        #[derive(Debug, Clone, Default, PartialEq, Deserialize, clap::Args)]
        #[serde(deny_unknown_fields)]
        pub struct Layer {
            $($(#[$meta])* pub $key: Option<$ty>,)*
        }

        impl Layer {
            /// The keys this layer gives.
            pub fn keys(&self) -> Vec<&'static str> {
                let mut keys = Vec::new();
                $(if self.$key.is_some() {
                    keys.push(stringify!($key));
                })*
                keys
            }

            /// Every key `top` gives replaces this layer's.
            fn overlay(&mut self, top: &Layer) {
                $(if top.$key.is_some() {
                    self.$key = top.$key.clone();
                })*
            }
        }
    };
}

layer! {
    flags {
        /// Built-in case: seed (default), sod, toro1 ... toro5, toro1-sonic, lax.
        // In a file also a 2D case (the 2D catalogue).
        case: String,
        /// Left state, primitive RHO,U,P (default: the case's).
        // 1D: left of the diaphragm; in a file `[rho, u, p]`.
        #[arg(value_name = "RHO,U,P", allow_hyphen_values = true, value_parser = |t: &str| numbers::<3>(t, "RHO,U,P"))]
        left: [f64; 3],
        /// Right state, primitive RHO,U,P (default: the case's).
        #[arg(value_name = "RHO,U,P", allow_hyphen_values = true, value_parser = |t: &str| numbers::<3>(t, "RHO,U,P"))]
        right: [f64; 3],
        /// Ratio of specific heats, 1 < gamma (<= 3 for the kinetic splittings;
        /// default: the case's).
        #[arg(allow_hyphen_values = true)]
        gamma: f64,
        /// Diaphragm position (default: the case's).
        #[arg(allow_hyphen_values = true)]
        x0: f64,
        /// Domain A,B (default: the case's).
        #[arg(value_name = "A,B", allow_hyphen_values = true, value_parser = |t: &str| numbers::<2>(t, "A,B"))]
        domain: [f64; 2],
        /// End time (default: the case's).
        #[arg(allow_hyphen_values = true)]
        t_end: f64,
        /// Number of cells (default 100).
        // 1D only; a 2D scene has nx and ny.
        n: usize,
        /// CFL number against each flux's own largest signal speed (default 0.8;
        /// see README).
        #[arg(allow_hyphen_values = true)]
        cfl: f64,
        #[arg(value_name = "NAME[,NAME...]|all", help = FluxName::help("Flux or comma-separated fluxes (default all)"))]
        #[arg(value_parser = StringValueParser::new().map(FluxList::One))]
        flux: FluxList,
        /// Spatial order: 1 (three-point, the default), 2 (MUSCL + SSP-RK2),
        /// 3 (WENO5-Z + SSP-RK3; 1D only), or a list such as 1,2.
        #[arg(value_name = "1|2|3|1,2", value_parser = StringValueParser::new().map(OrderList::Text))]
        order: OrderList,
        /// Slope limiter at second order (default van-leer).
        limiter: LimiterName,
        /// Boundary: transmissive (default; 2D: the case's), reflective, periodic
        /// (every side), or LEFT,RIGHT in 1D.
        // In a file also a table of sides, each a name or `{ inflow = [...] }`.
        #[arg(value_parser = StringValueParser::new().map(BoundarySpec::Name))]
        boundary: BoundarySpec,
        /// Scheme preset: a file (schemes/*.toml) or a built-in preset's name
        /// (kfvs scenes; default none).
        // In a file, relative to that file's folder (see `read_toml`).
        scheme: PathBuf,
        /// Threads for the update (default 2; 1: serial; the same bits for any
        /// count).
        threads: usize,
        /// Refuse a run whose step count, estimated from the initial data's
        /// fastest signal, is above this (default 10000000).
        max_steps: usize,
        /// Output folder (default: out/CASE, git-ignored).
        // Relative to the working directory.
        out: PathBuf,
        /// fv (finite volume, the default; with --particle-regions the hybrid) or
        /// particles (every cell).
        mode: Mode,
        /// Particles per cell and step (particle cells; default 1000).
        ppc: usize,
        /// Particle sampling (default random).
        sampling: Sampling,
        /// Seed of the particle streams (default 1).
        seed: u64,
        /// Moment matching of each cell's sample: true (default) or false.
        #[arg(value_name = "true|false")]
        conserve: bool,
        /// Particle shape at deposit: point (default) or cell (spread over the cell width).
        shape: Shape,
        /// 2D scenes: cells along x (default: the case's).
        nx: usize,
        /// 2D scenes: cells along y (default: the case's).
        ny: usize,
        /// 2D scenes: contour lines drawn over each image, at this many
        /// evenly spaced levels (1 to 64; default none).
        contours: usize,
        /// 2D scenes: also draw a schlieren image of the density,
        /// exp(-K |grad rho| / max |grad rho|), with this K > 0 (e.g. 15; default none).
        #[arg(value_name = "K")]
        schlieren: f64,
        /// 2D scenes: draw the images at every snapshot too (a PNG frame
        /// series in snapshots/; needs --every): true or false (default).
        #[arg(value_name = "true|false")]
        frames: bool,
        /// Snapshot interval in time (state files at every multiple, in
        /// snapshots/; default none).
        #[arg(allow_hyphen_values = true)]
        every: f64,
        /// Time-series rows (history.csv) at least this far apart in time
        /// (default t_end / 100; the first and last states always).
        #[arg(allow_hyphen_values = true)]
        history_every: f64,
        /// Write VTK image data (.vti) of all fields: true (default) or false.
        #[arg(value_name = "true|false")]
        vtk: bool,
        /// Write each state file as a NumPy archive (.npz: x, rho, u, p, T
        /// in 1D; x, y and rho, u, v, p, T as ny x nx arrays in 2D) too: true
        /// or false (default).
        #[arg(value_name = "true|false")]
        npz: bool,
        /// Regions that run as particles in an fv run: intervals A,B[;A,B...]
        /// in 1D, rectangles X0,X1,Y0,Y1[;...] in 2D (default none).
        // In a file `[[a, b], ...]` or `[[x0, x1, y0, y1], ...]`. The full
        // path `std::vec::Vec` makes clap read the whole list from one value
        // (a bare `Vec` would be one value per occurrence of the flag).
        #[arg(value_name = "A,B[;A,B...]", allow_hyphen_values = true, value_parser = regions)]
        particle_regions: std::vec::Vec<Vec<f64>>,
    }
    file_only {
        /// 1 (the default) or 2.
        dim: i64,
        /// Free text, ignored by the solver.
        description: String,
        /// 2D: domain `[x0, x1]` and `[y0, y1]`.
        x_range: [f64; 2],
        y_range: [f64; 2],
        /// 2D: the state everywhere before the regions, `[rho, u, v, p]`.
        background: StateSpec,
        /// 2D: regions painted over the case's data (or the background), in order.
        region: Vec<Region>,
        /// 2D: fields drawn as PNG at the end.
        images: Vec<Field>,
        /// 2D: line cuts written as CSV: `x@Y` (along x at y = Y), `y@X`, `diagonal`.
        cuts: Vec<String>,
    }
}

/// The numbers of a comma list `part` of the flag value `text`; a message
/// names the one that is not a number, then `expected`.
fn comma_numbers(part: &str, text: &str, expected: &str) -> std::result::Result<Vec<f64>, String> {
    part.split(',')
        .map(|v| {
            let v = v.trim();
            v.parse::<f64>()
                .map_err(|_| format!("{v:?} in {text:?} is not a number{expected}"))
        })
        .collect()
}

/// `N` comma-separated numbers (`what` names them in the message): the
/// command-line form of `left`, `right` and `domain`.
fn numbers<const N: usize>(text: &str, what: &str) -> std::result::Result<[f64; N], String> {
    if text.split(',').count() != N {
        return Err(format!(
            "expected {what} ({N} comma-separated numbers), got {text:?}"
        ));
    }
    let numbers = comma_numbers(text, text, &format!(" (expected {what})"))?;
    Ok(numbers.try_into().expect("N numbers"))
}

/// A list of regions, `A,B;C,D` (each a comma list of numbers): the
/// command-line form of `particle_regions`.
fn regions(text: &str) -> std::result::Result<Vec<Vec<f64>>, String> {
    text.split(';')
        .filter(|t| !t.trim().is_empty())
        .map(|r| comma_numbers(r, text, ""))
        .collect()
}

impl Layer {
    /// The output folder of a merged layer: its `out`, else `default_out`,
    /// else `out/<name>` (git-ignored).
    fn out_folder(&self, default_out: Option<&Path>, name: &str) -> PathBuf {
        let default = || default_out.map_or_else(|| Path::new("out").join(name), Path::to_path_buf);
        self.out.clone().unwrap_or_else(default)
    }

    /// The particle regions of a merged layer as `N`-number boxes (none
    /// without the key; each layer's were checked).
    fn particle_boxes<const N: usize>(&self) -> Result<Vec<[f64; N]>> {
        let regions = self.particle_regions.as_deref().unwrap_or_default();
        boxes::<N>("particle_regions", regions, "")
    }
}

/// A scheme preset: only numerical-method keys.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SchemeFile {
    pub description: Option<String>,
    pub flux: Option<FluxList>,
    pub cfl: Option<f64>,
    pub order: Option<OrderList>,
    pub limiter: Option<LimiterName>,
}

/// The method keys of every scene, resolved: one set of defaults for 1D and
/// 2D, written flat into `config.toml`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Numerics {
    pub cfl: f64,
    pub flux: Vec<FluxName>,
    pub order: Vec<u8>,
    pub limiter: LimiterName,
    pub threads: usize,
    pub max_steps: usize,
    pub mode: Mode,
    #[serde(flatten)]
    pub particles: ParticleParams,
}

impl Numerics {
    /// The merged layer's method keys over the defaults (`cfl` is the case's
    /// own CFL number or [`DEFAULT_CFL`]). Values were checked per layer.
    fn of(merged: &Layer, cfl: f64) -> Self {
        Numerics {
            cfl: merged.cfl.unwrap_or(cfl),
            flux: merged.flux.as_ref().map_or(FluxName::ALL.to_vec(), |f| {
                f.parse().expect("checked per layer")
            }),
            order: merged.order.as_ref().map_or(vec![1], |o| {
                let orders = o.parse().expect("checked per layer");
                orders.iter().map(|o| o.number()).collect()
            }),
            limiter: merged.limiter.unwrap_or(LimiterName::VanLeer),
            threads: merged.threads.unwrap_or(DEFAULT_THREADS),
            max_steps: merged.max_steps.unwrap_or(DEFAULT_MAX_STEPS),
            mode: merged.mode.unwrap_or(Mode::Fv),
            particles: ParticleParams {
                ppc: merged.ppc.unwrap_or(particles::DEFAULT_PPC),
                sampling: merged.sampling.unwrap_or(Sampling::Random),
                seed: merged.seed.unwrap_or(particles::DEFAULT_SEED),
                conserve: merged.conserve.unwrap_or(true),
                shape: merged.shape.unwrap_or(Shape::Point),
            },
        }
    }

    /// Refuse a run that would take more than `max_steps` steps: `t_end`
    /// times `rate`, the initial data's largest signal speed per unit length
    /// (1D `max (|u| + k sqrt(T)) / dx`, 2D the sum over directions) for the
    /// fastest of the scene's fluxes, over `cfl`. An estimate: the speeds of a
    /// run can grow, and a particle run's time step is noisier.
    pub fn check_steps(&self, t_end: f64, rate: f64) -> Result<()> {
        let steps = t_end * rate / self.cfl;
        if steps > self.max_steps as f64 || !steps.is_finite() {
            return Err(KfvsError::invalid(
                "t_end / cfl",
                format!("{t_end:?} / {:?}", self.cfl),
                format!(
                    "the run would take about {steps:.3e} steps (from the initial data's fastest signal), above max_steps = {}: lower t_end, raise cfl or raise max_steps",
                    self.max_steps
                ),
            ));
        }
        Ok(())
    }

    /// The largest speed coefficient of the scene's fluxes (the fastest
    /// signal a step must resolve, see [`FluxName::speed_coefficient`]).
    pub fn speed_coefficient(&self, gas: crate::gas::Gas) -> f64 {
        self.flux
            .iter()
            .map(|f| f.speed_coefficient(gas))
            .fold(0.0, f64::max)
    }

    pub fn orders(&self) -> Vec<Order> {
        self.order
            .iter()
            .filter_map(|&o| Order::from_number(o))
            .collect()
    }

    /// The time loop's parameters of one method (`flux` at `order`) of a
    /// scene that ends at `t_end` with `boundaries`.
    pub fn params<B>(
        &self,
        flux: FluxName,
        order: Order,
        t_end: f64,
        boundaries: B,
    ) -> RunParams<B> {
        RunParams {
            order,
            limiter: self.limiter,
            threads: self.threads,
            ..RunParams::new(flux, self.cfl, t_end, boundaries)
        }
    }
}

/// The output keys of every scene, resolved, with one set of defaults for 1D
/// and 2D, written flat into `config.toml`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Outputs {
    /// VTK image data of every state written (default true).
    pub vtk: bool,
    /// A NumPy `.npz` archive of every state written (default false).
    pub npz: bool,
    /// The snapshot interval in time (none: no snapshots).
    pub every: Option<f64>,
    /// The interval of the time-series rows in `history.csv` (default
    /// `t_end / 100`, [`HISTORY_ROWS`]: a row costs a pass over the cells,
    /// about a third of a first-order 1D step).
    pub history_every: f64,
}

/// The time-series rows of a run by default (besides its first state).
pub const HISTORY_ROWS: f64 = 100.0;

impl Outputs {
    fn of(merged: &Layer, t_end: f64) -> Self {
        Outputs {
            vtk: merged.vtk.unwrap_or(true),
            npz: merged.npz.unwrap_or(false),
            every: merged.every,
            history_every: merged.history_every.unwrap_or(t_end / HISTORY_ROWS),
        }
    }
}

/// A resolved scene of either dimension (read once, so the size
/// difference of the two does not matter).
/// Serialized as the configuration it holds.
#[derive(Debug, Clone, Serialize)]
#[serde(untagged)]
#[allow(clippy::large_enum_variant)]
pub enum Scene {
    Line(RunConfig),
    Plane(Scene2d),
}

impl Scene {
    /// The output folder and the layers applied.
    pub fn out_and_sources(&mut self) -> (&mut PathBuf, &mut Vec<String>) {
        match self {
            Scene::Line(c) => (&mut c.out, &mut c.sources),
            Scene::Plane(s) => (&mut s.out, &mut s.sources),
        }
    }

    /// Warnings about a valid but risky configuration, for the command line
    /// to print.
    pub fn warnings(&self) -> Vec<String> {
        match self {
            Scene::Line(c) => line::warnings(c),
            Scene::Plane(s) => plane::warnings(s),
        }
    }
}

/// Read and check a run: the scene file (none for `kfvs riemann`), the
/// scheme presets the layers name, and the command line. `default_out` is
/// the output folder when no layer names one.
pub fn read(scene: Option<&Path>, cli: Layer, default_out: Option<&Path>) -> Result<Scene> {
    let mut layers = Vec::new();
    if let Some(path) = scene {
        let (layer, origin) = read_toml(path, None, &SCENES, "scene")?;
        Sourced { layer, origin }.push_onto(&mut layers)?;
    }
    Sourced {
        layer: cli,
        origin: Origin::CommandLine,
    }
    .push_onto(&mut layers)?;
    let dim = dim_of(&layers)?;
    for l in &layers {
        check(&l.layer, &l.origin, dim)?;
    }
    let mut merged = Layer::default();
    for l in &layers {
        merged.overlay(&l.layer);
    }
    let layers = Layers(layers);
    Ok(match dim {
        1 => Scene::Line(line::resolve(&layers, &merged, default_out)?),
        _ => Scene::Plane(plane::resolve(&layers, &merged, default_out)?),
    })
}

/// Dimension of a scene file: `dim = 2` makes it 2D; otherwise 1D.
pub fn scene_dim(path: &Path) -> Result<u8> {
    let (layer, origin) = read_toml(path, None, &SCENES, "scene")?;
    dim_of(&[Sourced { layer, origin }])
}

/// The dimension the layers give (the last `dim`, else 1), each `dim` checked.
fn dim_of(layers: &[Sourced]) -> Result<u8> {
    let mut dim = 1;
    for l in layers {
        match l.layer.dim {
            None => {}
            Some(d @ (1 | 2)) => dim = d as u8,
            Some(v) => {
                return Err(l.origin.error(
                    "dim",
                    v,
                    format!(
                    "dim = {v} is not valid: a scene is 1D (dim = 1, the default) or 2D (dim = 2)"
                ),
                ))
            }
        }
    }
    Ok(dim)
}

/// Read and parse a scene file or preset (`catalogue` says which) into
/// `T`, with file and line in every error: the file `written`, relative to
/// `folder` if given; or, when there is none and `written` is a bare name
/// (no folder, no extension), the built-in file of that name (`what` names
/// the flag or key in an error). The file is the origin of the keys it gives.
fn read_toml<T: for<'de> Deserialize<'de>>(
    written: &Path,
    folder: Option<&Path>,
    catalogue: &Catalogue,
    what: impl Into<String>,
) -> Result<(T, Origin)> {
    let path = folder.map_or_else(|| written.to_path_buf(), |f| f.join(written));
    let bare = written.components().count() == 1 && written.extension().is_none();
    if bare && !path.is_file() {
        return parse_built_in(catalogue.find(what, &written.to_string_lossy())?, catalogue);
    }
    let text = std::fs::read_to_string(&path).map_err(|e| {
        let stem = written.file_stem().unwrap_or_default().to_string_lossy();
        let hint = match catalogue.names().find(|&name| name == stem) {
            Some(name) => format!(" (`{name}` alone names the built-in {})", catalogue.what),
            None => String::new(),
        };
        KfvsError::Config {
            path: path.clone(),
            line: None,
            msg: format!("cannot read: {e}{hint}"),
        }
    })?;
    parse_toml(text, path, false)
}

/// Parse the built-in `file` of `catalogue`: its origin is
/// `built-in FOLDER/NAME.toml`.
fn parse_built_in<T: for<'de> Deserialize<'de>>(
    file: &BuiltIn,
    catalogue: &Catalogue,
) -> Result<(T, Origin)> {
    let path = format!("built-in {}/{}.toml", catalogue.folder, file.name);
    parse_toml(file.text.to_string(), path.into(), true)
}

/// Parse the `text` of the file `path` into `T` (errors name its line).
fn parse_toml<T: for<'de> Deserialize<'de>>(
    text: String,
    path: PathBuf,
    built_in: bool,
) -> Result<(T, Origin)> {
    match toml::from_str::<T>(&text) {
        Ok(v) => Ok((
            v,
            Origin::File {
                path,
                text,
                built_in,
            },
        )),
        Err(e) => Err(KfvsError::Config {
            line: e.span().map(|s| line_of(&text, s.start)),
            path,
            msg: hint_unknown(e.message().trim()),
        }),
    }
}

/// serde's "unknown field `x`, expected one of `a`, `b`" (or "unknown
/// variant", or "expected `a` or `b`") with "; did you mean NAME?" when one of
/// the expected names is near `x` ([`crate::error::nearest`]).
fn hint_unknown(msg: &str) -> String {
    let quoted: Vec<&str> = msg.split('`').skip(1).step_by(2).collect();
    match (msg.starts_with("unknown "), quoted.split_first()) {
        (true, Some((value, expected))) => {
            crate::error::with_hint(msg.to_string(), value, expected.iter().copied())
        }
        _ => msg.to_string(),
    }
}

pub(crate) fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

/// Line of the first `key = ...` (or `[key]` table header) in a TOML text,
/// for messages.
pub(crate) fn line_of_key(text: &str, key: &str) -> Option<usize> {
    text.lines()
        .position(|l| {
            let l = l.trim_start();
            l.strip_prefix(key)
                .is_some_and(|rest| rest.trim_start().starts_with('='))
                || l.trim_end() == format!("[{key}]")
                || l.trim_end() == format!("[[{key}]]")
        })
        .map(|i| i + 1)
}

/// Where a layer came from, for messages: a flag prefix or a file.
#[derive(Debug, Clone)]
pub(crate) enum Origin {
    CommandLine,
    /// A file on disk, or built into the binary ([`crate::scenes`]).
    File {
        path: PathBuf,
        text: String,
        built_in: bool,
    },
}

impl Origin {
    /// The key as the user wrote it: `--flag`, or `file:line: key`.
    pub(crate) fn name(&self, key: &str) -> String {
        match self {
            Origin::CommandLine => format!("--{}", key.replace('_', "-")),
            Origin::File { path, text, .. } => match line_of_key(text, key) {
                Some(line) => format!("{}:{line}: {key}", path.display()),
                None => format!("{}: {key}", path.display()),
            },
        }
    }

    pub(crate) fn label(&self) -> String {
        match self {
            Origin::CommandLine => "command line".into(),
            Origin::File { path, .. } => path.display().to_string(),
        }
    }

    /// An error at `key`: `file:line: msg` in a file, `--flag = value: msg`
    /// on the command line.
    fn error(&self, key: &str, value: impl ToString, msg: String) -> KfvsError {
        match self {
            Origin::CommandLine => KfvsError::invalid(self.name(key), value, msg),
            Origin::File { path, text, .. } => KfvsError::Config {
                path: path.clone(),
                line: line_of_key(text, key),
                msg,
            },
        }
    }
}

/// A layer with its origin.
#[derive(Debug, Clone)]
pub(crate) struct Sourced {
    layer: Layer,
    origin: Origin,
}

impl Sourced {
    /// Push this layer, after the scheme preset it names (resolved against
    /// its own file's folder; in a built-in scene, the built-in preset of
    /// that file stem), which it overrides.
    fn push_onto(self, layers: &mut Vec<Sourced>) -> Result<()> {
        if let Some(scheme) = &self.layer.scheme {
            let what = self.origin.name("scheme");
            let (preset, origin): (SchemeFile, Origin) = match &self.origin {
                Origin::File { built_in: true, .. } => {
                    let stem = scheme.file_stem().unwrap_or_default().to_string_lossy();
                    parse_built_in(PRESETS.find(what, &stem)?, &PRESETS)?
                }
                Origin::File { path, .. } => read_toml(scheme, path.parent(), &PRESETS, what)?,
                Origin::CommandLine => read_toml(scheme, None, &PRESETS, what)?,
            };
            let layer = Layer {
                flux: preset.flux,
                cfl: preset.cfl,
                order: preset.order,
                limiter: preset.limiter,
                ..Layer::default()
            };
            layers.push(Sourced { layer, origin });
        }
        layers.push(self);
        Ok(())
    }
}

/// The layers of a run, lowest precedence first.
pub(crate) struct Layers(Vec<Sourced>);

impl Layers {
    /// The key as written in the last layer that gives it.
    pub(crate) fn origin_of(&self, key: &str) -> Option<String> {
        self.0
            .iter()
            .rev()
            .find(|l| l.layer.keys().contains(&key))
            .map(|l| l.origin.name(key))
    }

    /// The key as written in the last layer that gives it, else the key
    /// `(from case CASE)`: the name of a merged value in a message.
    pub(crate) fn name_of(&self, key: &str, case: &str) -> String {
        self.origin_of(key)
            .unwrap_or_else(|| format!("{key} (from case {case})"))
    }

    /// The layers' labels, lowest precedence first, after `first`.
    pub(crate) fn sources(&self, first: String) -> Vec<String> {
        std::iter::once(first)
            .chain(self.0.iter().map(|l| l.origin.label()))
            .collect()
    }
}

/// Refuse `value` of `what`, when a layer gives it, unless `valid` holds
/// for it (`msg` says what is valid).
pub(crate) fn require<T: Copy + ToString>(
    what: String,
    value: Option<T>,
    valid: impl Fn(T) -> bool,
    msg: &str,
) -> Result<()> {
    match value {
        Some(v) if !valid(v) => Err(KfvsError::invalid(what, v, msg)),
        _ => Ok(()),
    }
}

pub(crate) fn finite_positive(v: f64) -> bool {
    v.is_finite() && v > 0.0
}

/// Per-value checks of one layer of a `dim`-dimensional scene; each message
/// names the flag or the file and line.
fn check(layer: &Layer, origin: &Origin, dim: u8) -> Result<()> {
    let other = if dim == 1 { KEYS_2D } else { KEYS_1D };
    let keys = layer.keys();
    if let Some(&key) = other.iter().find(|k| keys.contains(k)) {
        let msg = match (dim, origin) {
            (1, Origin::File { .. }) => format!(
                "{key} is a 2D key and this scene is 1D: add dim = 2 (with a 2D case) or remove {key}"
            ),
            (1, Origin::CommandLine) => "a 2D flag does not apply to a 1D run: 2D scenes are scene files with dim = 2 (kfvs run runs/explosion.toml); a 1D run takes --n".into(),
            (_, Origin::File { .. }) => format!(
                "{key} is a 1D key and this scene has dim = 2: a 2D scene takes nx, ny, a boundary for all sides or a [boundary] table of left, right, bottom, top, and a 2D case ({})",
                crate::two_d::cases::CASES_2D.join(", ")
            ),
            (_, Origin::CommandLine) => "a 1D flag does not apply to a 2D scene (dim = 2): use --nx/--ny for the grid; the initial data come from the 2D case or the scene's background and regions".into(),
        };
        return Err(origin.error(key, "given", msg));
    }
    let name = |key: &str| origin.name(key);
    let msg = "gamma must be a finite number > 1 (and <= 3 for the kinetic splittings)";
    let above_one = |g: f64| g.is_finite() && g > 1.0;
    require(name("gamma"), layer.gamma, above_one, msg)?;
    for (key, value) in [("t_end", layer.t_end), ("cfl", layer.cfl)] {
        let msg = format!("{key} must be finite and > 0");
        require(name(key), value, finite_positive, &msg)?;
    }
    let msg = "threads must be 1 ... 1024";
    require(name("threads"), layer.threads, |t| t <= 1024 && t > 0, msg)?;
    let msg = "max_steps must be at least 1";
    require(name("max_steps"), layer.max_steps, |s| s > 0, msg)?;
    let msg = "ppc (particles per cell) must be >= 1";
    require(name("ppc"), layer.ppc, |p| p > 0, msg)?;
    if let Some(list) = &layer.flux {
        list.parse()
            .map_err(|msg| KfvsError::invalid(name("flux"), list.text(), msg))?;
    }
    if let Some(list) = &layer.order {
        list.parse()
            .map_err(|msg| KfvsError::invalid(name("order"), list.text(), msg))?;
    }
    let msg = "a snapshot interval, finite and > 0";
    require(name("every"), layer.every, finite_positive, msg)?;
    let msg = "a time-series interval, finite and > 0";
    require(
        name("history_every"),
        layer.history_every,
        finite_positive,
        msg,
    )?;
    match dim {
        1 => line::check(layer, origin),
        _ => plane::check(layer, origin),
    }
}

/// The particle regions of a layer as `N`-number boxes (`N` = 2 in 1D, 4 in
/// 2D), or an error naming the key and the form a box takes.
pub(crate) fn boxes<const N: usize>(
    what: &str,
    regions: &[Vec<f64>],
    form: &str,
) -> Result<Vec<[f64; N]>> {
    regions
        .iter()
        .map(|r| {
            <[f64; N]>::try_from(r.as_slice()).map_err(|_| {
                KfvsError::invalid(
                    what,
                    format!("{r:?}"),
                    format!("{N} numbers a region: particle_regions = {form}"),
                )
            })
        })
        .collect()
}

/// The hybrid's particle regions (`what` names them), checked against the
/// domain `bounds` (one interval per axis) and the mode: they go with `fv`.
fn check_hybrid<const N: usize>(
    what: String,
    regions: &[[f64; N]],
    bounds: &[[f64; 2]],
    mode: Mode,
) -> Result<()> {
    particles::check_regions(&what, regions, bounds)?;
    if mode == Mode::Particles {
        return Err(KfvsError::invalid(
            what,
            format!("{regions:?}"),
            "particle_regions go with mode = fv (the rest of the domain runs finite-volume); mode = particles already runs every cell as particles",
        ));
    }
    Ok(())
}

/// Cross checks of both dimensions on merged values of a scene from `case`:
/// particle runs need a kinetic flux (`all_kinetic`: every listed flux, else
/// at least one), and the kinetic splittings need gamma <= 3.
pub(crate) fn check_numerics(
    layers: &Layers,
    numerics: &Numerics,
    gamma: f64,
    particles: bool,
    all_kinetic: bool,
    case: &str,
) -> Result<()> {
    let what = |key: &str| layers.name_of(key, case);
    let flux = &numerics.flux;
    if particles {
        let refused: Vec<&str> = if all_kinetic {
            flux.iter()
                .filter(|f| !f.is_kinetic())
                .take(1)
                .map(|f| f.as_str())
                .collect()
        } else if flux.iter().any(|f| f.is_kinetic()) {
            Vec::new()
        } else {
            flux.iter().map(|f| f.as_str()).collect()
        };
        if !refused.is_empty() {
            let given = refused.join(",");
            return Err(KfvsError::invalid(
                what("flux"),
                &given,
                crate::flux::particle_refusal_reason(&given),
            ));
        }
    }
    if gamma > 3.0 {
        if let Some(f) = flux.iter().find(|f| f.is_kinetic()) {
            return Err(KfvsError::invalid(
                what("gamma"),
                gamma,
                format!(
                    "the kinetic splitting {f} needs 1 < gamma <= 3 (the internal energy I = T/(gamma-1) - T/2 of a molecule would be negative); only the Riemann-solver fluxes ({}) take gamma > 3",
                    FluxName::names(false)
                ),
            ));
        }
    }
    Ok(())
}

/// An effective configuration as a scene file that `kfvs run` takes as it is
/// (and reproduces the run with): its keys in declaration order, the version
/// and the layers as comments, without `omit` (keys a file leaves to its case).
pub fn effective_toml<T: Serialize>(
    value: &T,
    version: &str,
    sources: &[String],
    omit: &[&str],
) -> String {
    let mut table = match toml::Table::try_from(value) {
        Ok(t) => t,
        Err(e) => return format!("# not serialisable: {e}\n"),
    };
    for key in ["kfvs_version", "sources"].iter().chain(omit) {
        table.remove(*key);
    }
    let body = toml::to_string(&table).unwrap_or_else(|e| format!("# not serialisable: {e}\n"));
    format!(
        "# The effective configuration of a kfvs {version} run; `kfvs run` takes this file as it is.\n# Layers, lowest precedence first: {}\n{body}",
        sources.join(" < ")
    )
}

#[cfg(test)]
mod tests;
