//! Layered run configuration: built-in defaults < case < scheme preset
//! (`schemes/*.toml`) < scene file (`runs/*.toml`) < command line.
//!
//! Every layer is the same flat set of optional keys ([`Layer`]); a scheme preset
//! may only hold scheme keys ([`SchemeFile`]). Files are parsed with
//! `deny_unknown_fields`, and errors name the file, the line and the key. Values
//! are checked in the layer that gives them (so the message names the flag or
//! the file), and the merged configuration is checked as a whole
//! ([`resolve`]). The result, [`RunConfig`], is what is written beside
//! every output as `config.toml`.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::boundary::{Boundaries, BoundarySpec, Side};
use crate::cases::{self, RiemannProblem};
use crate::error::{KfvsError, Result};
use crate::flux::FluxName;
use crate::gas::Primitive;
use crate::particles::{self, Mode, Sampling, Shape};
use crate::scheme::{LimiterName, Order};

/// Largest number of cells a 1D run accepts: the state and its double buffer
/// take 48 bytes a cell, so this is about 4.8 GB.
pub const MAX_CELLS: usize = 100_000_000;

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
                        .map_err(|_| format!("{:?} is not 1 or 2", p.trim()))
                })
                .collect::<std::result::Result<_, _>>()?,
        };
        let mut out = Vec::new();
        for n in numbers {
            let o = u8::try_from(n)
                .ok()
                .and_then(Order::from_number)
                .ok_or_else(|| format!("order {n}: valid orders are 1 and 2 (or a list, 1,2)"))?;
            if !out.contains(&o) {
                out.push(o);
            }
        }
        if out.is_empty() {
            return Err("empty order list: valid orders are 1 and 2".into());
        }
        Ok(out)
    }
}

/// One layer of configuration: every key optional. The keys of a scene file.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Layer {
    /// Free text, ignored by the solver.
    pub description: Option<String>,
    /// Built-in case whose problem is the starting point.
    pub case: Option<String>,
    /// Scheme preset file (relative to the scene file).
    pub scheme: Option<PathBuf>,
    pub gamma: Option<f64>,
    /// Primitive `(rho, u, p)` left of the diaphragm.
    pub left: Option<[f64; 3]>,
    pub right: Option<[f64; 3]>,
    pub x0: Option<f64>,
    pub domain: Option<[f64; 2]>,
    pub t_end: Option<f64>,
    pub n: Option<usize>,
    pub cfl: Option<f64>,
    pub flux: Option<FluxList>,
    /// Spatial order(s): 1, 2 or both.
    pub order: Option<OrderList>,
    /// Slope limiter of second order.
    pub limiter: Option<String>,
    /// A name, `LEFT,RIGHT`, or a table `{ left = ..., right = ... }` whose
    /// sides may be `{ inflow = [rho, u, p] }`.
    pub boundary: Option<BoundarySpec>,
    pub threads: Option<usize>,
    /// Output folder (relative to the working directory).
    pub out: Option<PathBuf>,
    /// `fv` or `particles` (the whole domain as particles).
    pub mode: Option<String>,
    /// Particles per cell and step.
    pub ppc: Option<usize>,
    /// `random`, `halton` or `optimal`.
    pub sampling: Option<String>,
    /// Seed of the particle streams.
    pub seed: Option<u64>,
    /// Moment matching of each cell's sample (mass, momentum, energy exact).
    pub conserve: Option<bool>,
    /// `point` or `cell` (particles spread over their cell's width).
    pub shape: Option<String>,
    /// x-intervals `[[a, b], ...]` that run as particles in an `fv` run (the hybrid).
    pub particle_regions: Option<Vec<[f64; 2]>>,
}

/// A scheme preset: only numerical-method keys.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SchemeFile {
    pub description: Option<String>,
    pub flux: Option<FluxList>,
    pub cfl: Option<f64>,
    pub order: Option<OrderList>,
    pub limiter: Option<String>,
}

/// The effective configuration of a run, after all layers.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunConfig {
    pub kfvs_version: String,
    pub case: Option<String>,
    pub gamma: f64,
    pub left: [f64; 3],
    pub right: [f64; 3],
    pub x0: f64,
    pub domain: [f64; 2],
    pub t_end: f64,
    pub n: usize,
    pub cfl: f64,
    pub flux: Vec<FluxName>,
    pub order: Vec<u8>,
    pub limiter: LimiterName,
    pub boundary: BoundarySpec,
    pub threads: usize,
    pub out: PathBuf,
    pub mode: Mode,
    pub ppc: usize,
    pub sampling: Sampling,
    pub seed: u64,
    pub conserve: bool,
    pub shape: Shape,
    pub particle_regions: Vec<[f64; 2]>,
    /// Layers applied, lowest precedence first.
    pub sources: Vec<String>,
}

impl RunConfig {
    pub fn orders(&self) -> Vec<Order> {
        self.order
            .iter()
            .filter_map(|&o| Order::from_number(o))
            .collect()
    }

    pub fn problem(&self) -> RiemannProblem {
        RiemannProblem {
            gamma: self.gamma,
            left: primitive(self.left),
            right: primitive(self.right),
            x0: self.x0,
            domain: self.domain,
            t_end: self.t_end,
        }
    }

    pub fn boundaries(&self) -> Boundaries {
        Boundaries::of_spec(&self.boundary, "boundary").expect("validated in resolve")
    }

    /// Whether any cell runs as particles.
    pub fn has_particles(&self) -> bool {
        self.mode == Mode::Particles || !self.particle_regions.is_empty()
    }

    pub fn particle_params(&self) -> particles::ParticleParams {
        particles::ParticleParams {
            ppc: self.ppc,
            sampling: self.sampling,
            seed: self.seed,
            conserve: self.conserve,
            shape: self.shape,
        }
    }

    pub fn to_toml(&self) -> String {
        effective_toml(self, &self.kfvs_version, &self.sources, &[])
    }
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

fn primitive(a: [f64; 3]) -> Primitive {
    Primitive::new(a[0], a[1], a[2])
}

/// The defaults of every scene, 1D and 2D alike (the particle default is
/// [`crate::particles::DEFAULT_PPC`], the flux default every flux):
/// threads for the update (the results are the same bits for any count,
/// tested; two is the cores of the design machine);
pub const DEFAULT_THREADS: usize = 2;
/// cells of a 1D run;
pub const DEFAULT_N: usize = 100;
/// the CFL number (against each flux's own largest speed; in 2D against the
/// unsplit rate, see [`crate::two_d::solver`]).
pub const DEFAULT_CFL: f64 = 0.8;
pub const DEFAULT_CASE: &str = "seed";

/// Read and parse a TOML file into `T`, with file and line in every error.
pub(crate) fn read_toml<T: for<'de> Deserialize<'de>>(path: &Path) -> Result<(T, String)> {
    let text = std::fs::read_to_string(path).map_err(|e| KfvsError::Config {
        path: path.to_path_buf(),
        line: None,
        msg: format!("cannot read: {e}"),
    })?;
    match toml::from_str::<T>(&text) {
        Ok(v) => Ok((v, text)),
        Err(e) => Err(KfvsError::Config {
            path: path.to_path_buf(),
            line: e.span().map(|s| line_of(&text, s.start)),
            msg: e.message().trim().to_string(),
        }),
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
        })
        .map(|i| i + 1)
}

/// Where a layer came from, for messages: a flag prefix or a file.
#[derive(Debug, Clone)]
pub(crate) enum Origin {
    CommandLine,
    File { path: PathBuf, text: String },
}

impl Origin {
    pub(crate) fn name(&self, key: &str) -> String {
        match self {
            Origin::CommandLine => format!("--{}", key.replace('_', "-")),
            Origin::File { path, text } => match line_of_key(text, key) {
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
}

/// A layer with its origin, values checked.
#[derive(Debug, Clone)]
pub struct SourcedLayer {
    layer: Layer,
    fluxes: Option<Vec<FluxName>>,
    orders: Option<Vec<Order>>,
    limiter: Option<LimiterName>,
    origin: Origin,
}

impl SourcedLayer {
    /// The command-line layer.
    pub fn command_line(layer: Layer) -> Result<Self> {
        Self::checked(layer, Origin::CommandLine)
    }

    /// A scene file (`runs/*.toml`).
    pub fn scene_file(path: &Path) -> Result<Self> {
        let (layer, text): (Layer, String) = read_toml(path)?;
        Self::checked(
            layer,
            Origin::File {
                path: path.to_path_buf(),
                text,
            },
        )
    }

    /// A scheme preset file (`schemes/*.toml`).
    pub fn scheme_file(path: &Path) -> Result<Self> {
        let (scheme, text): (SchemeFile, String) = read_toml(path)?;
        let layer = Layer {
            description: scheme.description,
            flux: scheme.flux,
            cfl: scheme.cfl,
            order: scheme.order,
            limiter: scheme.limiter,
            ..Layer::default()
        };
        Self::checked(
            layer,
            Origin::File {
                path: path.to_path_buf(),
                text,
            },
        )
    }

    /// The scheme file this layer names, resolved against its own file's folder.
    pub fn scheme_path(&self) -> Option<PathBuf> {
        let scheme = self.layer.scheme.as_ref()?;
        Some(match &self.origin {
            Origin::File { path, .. } if scheme.is_relative() => path
                .parent()
                .map(|d| d.join(scheme))
                .unwrap_or_else(|| scheme.clone()),
            _ => scheme.clone(),
        })
    }

    /// Per-value checks; each message names the flag or the file and line.
    fn checked(layer: Layer, origin: Origin) -> Result<Self> {
        let name = |key: &str| origin.name(key);
        if let Some(case) = &layer.case {
            if cases::find(case).is_none() {
                return Err(KfvsError::invalid(
                    format!("{} (unknown case)", name("case")),
                    case,
                    format!("valid cases are {}", cases::names()),
                ));
            }
        }
        if let Some(g) = layer.gamma {
            if !(g.is_finite() && g > 1.0) {
                return Err(KfvsError::invalid(
                    name("gamma"),
                    g,
                    "gamma must be a finite number > 1 (and <= 3 for the kinetic splittings)",
                ));
            }
        }
        for (key, state) in [("left", layer.left), ("right", layer.right)] {
            if let Some([rho, u, p]) = state {
                if !(rho.is_finite() && rho > 0.0) {
                    return Err(KfvsError::invalid(
                        format!("{} density rho", name(key)),
                        rho,
                        "density must be finite and > 0 (states are rho,u,p)",
                    ));
                }
                if !u.is_finite() {
                    return Err(KfvsError::invalid(
                        format!("{} velocity u", name(key)),
                        u,
                        "velocity must be finite",
                    ));
                }
                if !(p.is_finite() && p > 0.0) {
                    return Err(KfvsError::invalid(
                        format!("{} pressure p", name(key)),
                        p,
                        "pressure must be finite and > 0 (states are rho,u,p)",
                    ));
                }
            }
        }
        if let Some([a, b]) = layer.domain {
            if !(a.is_finite() && b.is_finite() && a < b) {
                return Err(KfvsError::invalid(
                    name("domain"),
                    format!("{a},{b}"),
                    "domain must be A,B with finite A < B",
                ));
            }
        }
        if let Some(t) = layer.t_end {
            if !(t.is_finite() && t > 0.0) {
                return Err(KfvsError::invalid(
                    name("t_end"),
                    t,
                    "t_end must be finite and > 0",
                ));
            }
        }
        if let Some(n) = layer.n {
            if n < 2 {
                return Err(KfvsError::invalid(name("n"), n, "n (cells) must be >= 2"));
            }
            if n > MAX_CELLS {
                return Err(KfvsError::invalid(
                    name("n"),
                    n,
                    format!(
                        "n = {n} cells would need {:.1} GB for the state and its buffer; at most {MAX_CELLS} cells",
                        n as f64 * 48.0 / 1e9
                    ),
                ));
            }
        }
        if let Some(c) = layer.cfl {
            if !(c.is_finite() && c > 0.0) {
                return Err(KfvsError::invalid(
                    name("cfl"),
                    c,
                    "cfl must be finite and > 0",
                ));
            }
        }
        if let Some(t) = layer.threads {
            if !(1..=1024).contains(&t) {
                return Err(KfvsError::invalid(
                    name("threads"),
                    t,
                    "threads must be 1 ... 1024",
                ));
            }
        }
        if let Some(b) = &layer.boundary {
            Boundaries::of_spec(b, &name("boundary"))?;
        }
        let orders = match &layer.order {
            Some(list) => Some(
                list.parse()
                    .map_err(|msg| KfvsError::invalid(name("order"), list.text(), msg))?,
            ),
            None => None,
        };
        let limiter = match &layer.limiter {
            Some(l) => Some(LimiterName::parse(l).ok_or_else(|| {
                KfvsError::invalid(
                    name("limiter"),
                    format!("{l:?}"),
                    format!("valid limiters are {}", LimiterName::VALID),
                )
            })?),
            None => None,
        };
        if let Some(m) = &layer.mode {
            Mode::parse(m).ok_or_else(|| {
                KfvsError::invalid(name("mode"), m, format!("valid are {}", Mode::VALID))
            })?;
        }
        if let Some(m) = &layer.sampling {
            Sampling::parse(m).ok_or_else(|| {
                KfvsError::invalid(
                    format!("{} (unknown sampling)", name("sampling")),
                    m,
                    format!("valid are {}", Sampling::VALID),
                )
            })?;
        }
        if let Some(m) = &layer.shape {
            Shape::parse(m).ok_or_else(|| {
                KfvsError::invalid(name("shape"), m, format!("valid are {}", Shape::VALID))
            })?;
        }
        if let Some(ppc) = layer.ppc {
            if ppc < 1 {
                return Err(KfvsError::invalid(
                    name("ppc"),
                    ppc,
                    "ppc (particles per cell) must be >= 1",
                ));
            }
        }
        if let Some(r) = &layer.particle_regions {
            particles::check_regions(&name("particle_regions"), r, &[[f64::MIN, f64::MAX]])?;
        }
        let fluxes = match &layer.flux {
            Some(list) => Some(
                list.parse()
                    .map_err(|msg| KfvsError::invalid(name("flux"), list.text(), msg))?,
            ),
            None => None,
        };
        Ok(Self {
            layer,
            fluxes,
            orders,
            limiter,
            origin,
        })
    }
}

/// Merge layers (lowest precedence first) over the named case and check the whole.
/// `default_out` is used when no layer names an output folder; without one the
/// folder is `out/<case>` (or `out/custom`), git-ignored.
pub fn resolve(layers: &[SourcedLayer], default_out: Option<&Path>) -> Result<RunConfig> {
    let last = |f: &dyn Fn(&SourcedLayer) -> bool| layers.iter().rev().find(|l| f(l));
    let case_name = last(&|l| l.layer.case.is_some())
        .and_then(|l| l.layer.case.clone())
        .unwrap_or_else(|| DEFAULT_CASE.to_string());
    let case = cases::find(&case_name).expect("case names are checked per layer");
    let base = case.problem;
    let mut cfg = RunConfig {
        kfvs_version: env!("CARGO_PKG_VERSION").to_string(),
        case: Some(case.name.to_string()),
        gamma: base.gamma,
        left: [base.left.rho, base.left.u, base.left.p],
        right: [base.right.rho, base.right.u, base.right.p],
        x0: base.x0,
        domain: base.domain,
        t_end: base.t_end,
        n: DEFAULT_N,
        cfl: DEFAULT_CFL,
        flux: FluxName::ALL.to_vec(),
        order: vec![1],
        limiter: LimiterName::VanLeer,
        boundary: Boundaries::both(Side::Transmissive).spec(),
        threads: DEFAULT_THREADS,
        out: PathBuf::new(),
        mode: Mode::Fv,
        ppc: particles::DEFAULT_PPC,
        sampling: Sampling::Random,
        seed: particles::DEFAULT_SEED,
        conserve: true,
        shape: Shape::Point,
        particle_regions: Vec::new(),
        sources: vec![format!("case {}", case.name)],
    };
    let mut custom = false;
    let mut out = None;
    for l in layers {
        let y = &l.layer;
        custom |= y.left.is_some() || y.right.is_some() || y.gamma.is_some();
        macro_rules! take {
            ($($field:ident),*) => { $( if let Some(v) = y.$field.clone() { cfg.$field = v; } )* };
        }
        take!(gamma, left, right, x0, domain, t_end, n, cfl, boundary, threads);
        take!(ppc, seed, conserve, particle_regions);
        // Names were checked per layer.
        if let Some(m) = y.mode.as_deref().and_then(Mode::parse) {
            cfg.mode = m;
        }
        if let Some(m) = y.sampling.as_deref().and_then(Sampling::parse) {
            cfg.sampling = m;
        }
        if let Some(m) = y.shape.as_deref().and_then(Shape::parse) {
            cfg.shape = m;
        }
        if let Some(o) = &y.out {
            out = Some(o.clone());
        }
        if let Some(f) = &l.fluxes {
            cfg.flux = f.clone();
        }
        if let Some(o) = &l.orders {
            cfg.order = o.iter().map(|o| o.number()).collect();
        }
        if let Some(lim) = l.limiter {
            cfg.limiter = lim;
        }
        cfg.sources.push(l.origin.label());
    }
    if custom {
        // The states or gas differ from the named case: say so in the summary.
        cfg.case = None;
    }
    cfg.out = out
        .or_else(|| default_out.map(Path::to_path_buf))
        .unwrap_or_else(|| Path::new("out").join(cfg.case.as_deref().unwrap_or("custom")));
    let origin_of = |key: &str, has: &dyn Fn(&Layer) -> bool| {
        layers
            .iter()
            .rev()
            .find(|l| has(&l.layer))
            .map(|l| l.origin.name(key))
            .unwrap_or_else(|| format!("{key} (from case {})", case.name))
    };
    // Cross checks on the merged values.
    let [a, b] = cfg.domain;
    if !(cfg.x0 > a && cfg.x0 < b) {
        return Err(KfvsError::invalid(
            origin_of("x0", &|l| l.x0.is_some()),
            cfg.x0,
            format!("x0 must lie inside the domain ({a}, {b})"),
        ));
    }
    if cfg.has_particles() {
        particles::check_ppc(
            &origin_of("ppc", &|l| l.ppc.is_some()),
            cfg.ppc,
            cfg.n,
            cfg.threads,
        )?;
        if !cfg.flux.iter().any(|f| f.is_kinetic()) {
            let given: Vec<&str> = cfg.flux.iter().map(|f| f.as_str()).collect();
            let given = given.join(",");
            return Err(KfvsError::invalid(
                origin_of("flux", &|l| l.flux.is_some()),
                &given,
                crate::flux::particle_refusal_reason(&given),
            ));
        }
    }
    if !cfg.particle_regions.is_empty() {
        let what = origin_of("particle_regions", &|l| l.particle_regions.is_some());
        particles::check_regions(&what, &cfg.particle_regions, &[cfg.domain])?;
        if cfg.mode == Mode::Particles {
            return Err(KfvsError::invalid(
                what,
                format!("{:?}", cfg.particle_regions),
                "particle_regions go with mode = fv (the rest of the domain runs finite-volume); mode = particles already runs every cell as particles",
            ));
        }
    }
    if cfg.gamma > 3.0 {
        if let Some(f) = cfg.flux.iter().find(|f| f.is_kinetic()) {
            return Err(KfvsError::invalid(
                origin_of("gamma", &|l| l.gamma.is_some()),
                cfg.gamma,
                format!(
                    "the kinetic splitting {f} needs 1 < gamma <= 3 (the internal energy I = T/(gamma-1) - T/2 of a molecule would be negative); only the Riemann-solver fluxes ({}) take gamma > 3",
                    FluxName::names(false)
                ),
            ));
        }
    }
    Ok(cfg)
}

/// Warnings about a valid but risky configuration, for the command line to print.
pub fn warnings(cfg: &RunConfig) -> Vec<String> {
    let mut w = Vec::new();
    if cfg.cfl > 1.0 {
        w.push(format!(
            "cfl = {} is above 1, the one-cell limit of every flux here (CFL is measured against |u| + xi_max sqrt(T), or |u| + c for {}): expect oscillations or blow-up",
            cfg.cfl,
            FluxName::names(false)
        ));
    }
    let boundaries = cfg.boundaries();
    if !boundaries.is_transmissive() {
        w.push(format!(
            "boundary {}: the exact solution is only a reference until the first wave reaches the boundary",
            boundaries.describe()
        ));
    }
    w
}

/// The layers of `kfvs run SCENE`: the scheme file it names (if any), the scene
/// itself, then the command line (which may name another scheme file, applied
/// just below the command line).
pub fn scene_layers(scene: &Path, cli: Layer) -> Result<Vec<SourcedLayer>> {
    let scene_layer = SourcedLayer::scene_file(scene)?;
    let cli_layer = SourcedLayer::command_line(cli)?;
    let mut layers = Vec::new();
    if let Some(p) = scene_layer.scheme_path() {
        layers.push(SourcedLayer::scheme_file(&p)?);
    }
    layers.push(scene_layer);
    if let Some(p) = cli_layer.scheme_path() {
        layers.push(SourcedLayer::scheme_file(&p)?);
    }
    layers.push(cli_layer);
    Ok(layers)
}

/// The layers of `kfvs riemann`: an optional scheme file, then the command line.
pub fn command_line_layers(cli: Layer) -> Result<Vec<SourcedLayer>> {
    let cli_layer = SourcedLayer::command_line(cli)?;
    let mut layers = Vec::new();
    if let Some(p) = cli_layer.scheme_path() {
        layers.push(SourcedLayer::scheme_file(&p)?);
    }
    layers.push(cli_layer);
    Ok(layers)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    #[test]
    fn precedence_case_scheme_scene_cli() {
        let dir = tempfile::tempdir().unwrap();
        write(dir.path(), "s.toml", "flux = \"maxwell\"\ncfl = 0.5\n");
        let scene = write(
            dir.path(),
            "scene.toml",
            "case = \"sod\"\nscheme = \"s.toml\"\ncfl = 0.6\nn = 50\n",
        );
        let cli = Layer {
            n: Some(70),
            ..Layer::default()
        };
        let cfg = resolve(&scene_layers(&scene, cli).unwrap(), None).unwrap();
        assert_eq!(cfg.case.as_deref(), Some("sod"));
        assert_eq!(cfg.gamma, 1.4);
        assert_eq!(cfg.flux, vec![FluxName::Maxwell]);
        assert_eq!(cfg.cfl, 0.6); // scene over scheme
        assert_eq!(cfg.n, 70); // command line over scene
        assert_eq!(cfg.out, Path::new("out/sod"));
    }

    #[test]
    fn unknown_key_names_key_file_and_line() {
        let dir = tempfile::tempdir().unwrap();
        let p = write(dir.path(), "bad.toml", "n = 10\nwibble = 3\n");
        let msg = SourcedLayer::scene_file(&p).unwrap_err().to_string();
        assert!(msg.contains("bad.toml:2"), "{msg}");
        assert!(msg.contains("wibble"), "{msg}");
    }

    #[test]
    fn bad_value_in_file_names_file_line_and_key() {
        let dir = tempfile::tempdir().unwrap();
        let p = write(dir.path(), "bad.toml", "case = \"sod\"\ncfl = -1\n");
        let msg = SourcedLayer::scene_file(&p).unwrap_err().to_string();
        assert!(msg.contains("bad.toml:2: cfl"), "{msg}");
    }

    #[test]
    fn gamma_above_three_only_for_godunov() {
        let cli = Layer {
            gamma: Some(3.5),
            flux: Some(FluxList::One("kaniel".into())),
            ..Layer::default()
        };
        let err = resolve(&command_line_layers(cli).unwrap(), None).unwrap_err();
        assert!(err.to_string().contains("gamma"));
        let cli = Layer {
            gamma: Some(3.5),
            flux: Some(FluxList::One("godunov".into())),
            ..Layer::default()
        };
        assert!(resolve(&command_line_layers(cli).unwrap(), None).is_ok());
    }

    #[test]
    fn x0_outside_domain() {
        let cli = Layer {
            x0: Some(1.5),
            ..Layer::default()
        };
        let err = resolve(&command_line_layers(cli).unwrap(), None).unwrap_err();
        assert!(err.to_string().contains("--x0"), "{err}");
    }
}
