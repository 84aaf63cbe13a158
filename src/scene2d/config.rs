//! The configuration of a 2D scene (`runs/*.toml` with `dim = 2`): the case it
//! starts from (the 2D catalogue, [`crate::two_d::cases`]), the scheme keys
//! shared with 1D, the grid, the boundaries of the four sides, and the outputs.
//!
//! Layers, lowest precedence first: the case, a scheme preset
//! (`schemes/*.toml`, flux/cfl/order/limiter only), the scene file, the command
//! line. Files are parsed with `deny_unknown_fields`; every error names the
//! file and line (or the flag) and what would be valid.
//!
//! Mixing is refused: a 2D scene holding a 1D key (`n`, `left`, `right`, `x0`,
//! `domain`, `particle_regions`, a `boundary` string) or a 1D scene holding a
//! 2D key (`nx`, `ny`, `every`, `images`, `vtk`, `cuts`, a `[boundary]` table)
//! is an error naming the key, and so are 1D-only flags on a 2D scene. A
//! `[boundary]` table must give all four sides. A grid whose state would not
//! fit in the memory available is refused before anything is allocated.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::boundary::{BoundarySpec, Side, SidesSpec};
use crate::config::{line_of, line_of_key, read_toml, FluxList, OrderList, Origin, SchemeFile};
use crate::error::{KfvsError, Result};
use crate::flux::FluxName;
use crate::gas::Gas;
use crate::particles::{Mode, ParticleParams, Sampling, Shape};
use crate::scheme::{LimiterName, Order};
use crate::two_d::cases::{self, Case2d};
use crate::two_d::field::Field;
use crate::two_d::output::{line_cut, Cut};
use crate::two_d::regions::{self, Region, StateSpec};
use crate::two_d::{Boundaries2d, State2d};

/// Keys that only a 1D scene has.
/// (`particle_regions` is a key of both: intervals in 1D, rectangles in 2D.)
pub const KEYS_1D: &[&str] = &["n", "left", "right", "x0", "domain"];
/// Keys that only a 2D scene has.
pub const KEYS_2D: &[&str] = &[
    "nx",
    "ny",
    "every",
    "images",
    "vtk",
    "cuts",
    "x_range",
    "y_range",
    "background",
    "region",
];

/// The keys of a 2D scene file.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene2dFile {
    /// Must be 2.
    pub dim: Option<i64>,
    pub description: Option<String>,
    /// Built-in 2D case; without one, `background` and `[[region]]` give the
    /// initial data.
    pub case: Option<String>,
    pub gamma: Option<f64>,
    /// Domain `[x0, x1]` and `[y0, y1]`.
    pub x_range: Option<[f64; 2]>,
    pub y_range: Option<[f64; 2]>,
    /// The state everywhere before the regions, `[rho, u, v, p]`.
    pub background: Option<StateSpec>,
    /// Regions painted over the case's data (or the background), in order.
    pub region: Option<Vec<Region>>,
    pub scheme: Option<PathBuf>,
    pub nx: Option<usize>,
    pub ny: Option<usize>,
    pub t_end: Option<f64>,
    pub cfl: Option<f64>,
    pub flux: Option<FluxList>,
    pub order: Option<OrderList>,
    pub limiter: Option<String>,
    pub boundary: Option<BoundarySpec>,
    pub threads: Option<usize>,
    pub out: Option<PathBuf>,
    pub mode: Option<String>,
    pub ppc: Option<usize>,
    pub sampling: Option<String>,
    pub seed: Option<u64>,
    /// Moment matching of each cell's sample.
    pub conserve: Option<bool>,
    /// `point` or `cell` (a particle is a cell-sized rectangle at deposit).
    pub shape: Option<String>,
    /// Rectangles `[[x0, x1, y0, y1], ...]` that run as particles in an `fv`
    /// run (the hybrid).
    pub particle_regions: Option<Vec<[f64; 4]>>,
    /// Fields drawn as PNG at the end: rho, u, v, p, T, mach, e_total.
    pub images: Option<Vec<String>>,
    /// Write VTK image data (.vti) of all fields.
    pub vtk: Option<bool>,
    /// Line cuts written as CSV: `x@Y` (along x at y = Y), `y@X`, `diagonal`.
    pub cuts: Option<Vec<String>>,
    /// Snapshot interval in time (VTK and cuts at t = every, 2 every, ...).
    pub every: Option<f64>,
}

/// The effective configuration of a 2D run, written beside its outputs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Scene2d {
    pub kfvs_version: String,
    pub dim: u8,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub case: Option<String>,
    pub description: String,
    pub gamma: f64,
    pub nx: usize,
    pub ny: usize,
    pub x_range: [f64; 2],
    pub y_range: [f64; 2],
    pub t_end: f64,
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
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub particle_regions: Vec<[f64; 4]>,
    pub images: Vec<String>,
    pub vtk: bool,
    pub cuts: Vec<String>,
    pub every: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub background: Option<StateSpec>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub region: Vec<Region>,
    /// Layers applied, lowest precedence first.
    pub sources: Vec<String>,
    /// The case's own boundaries, or those of the `[boundary]` table
    /// (written as `boundary`).
    #[serde(skip)]
    pub boundaries: Boundaries2d,
    /// The boundaries are the case's own (then `config.toml` leaves them to
    /// the case: a split side has no file form).
    #[serde(skip)]
    pub boundaries_from_case: bool,
}

impl Scene2d {
    pub fn orders(&self) -> Vec<Order> {
        self.order
            .iter()
            .filter_map(|&o| Order::from_number(o))
            .collect()
    }

    pub fn fields(&self) -> Vec<Field> {
        self.images.iter().filter_map(|f| f.parse().ok()).collect()
    }

    pub fn particle_params(&self) -> ParticleParams {
        ParticleParams {
            ppc: self.ppc,
            sampling: self.sampling,
            seed: self.seed,
            conserve: self.conserve,
            shape: self.shape,
        }
    }

    /// The effective configuration as a scene file that `kfvs run` takes as
    /// it is (and reproduces the run with): provenance in comments.
    pub fn to_toml(&self) -> String {
        let omit: &[&str] = if self.boundaries_from_case {
            &["boundary"]
        } else {
            &[]
        };
        crate::config::effective_toml(self, &self.kfvs_version, &self.sources, omit)
    }

    /// The name of the scene's initial data: its case, or `custom`.
    pub fn case_name(&self) -> &str {
        self.case.as_deref().unwrap_or("custom")
    }

    /// The initial state on `grid`: the case's data with the regions painted
    /// over it, or the background and regions alone.
    pub fn initial_state(&self, gas: Gas, grid: &crate::two_d::Grid2d) -> Result<State2d> {
        match self.case.as_deref().and_then(cases::case2d) {
            Some(case) => {
                let mut state = case.initial.state(gas, grid);
                regions::paint_over(gas, grid, &self.region, &mut state);
                Ok(state)
            }
            None => regions::state_of(gas, grid, self.background.as_ref(), &self.region),
        }
    }
}

/// Bytes a cell needs at most during a run: the state and its double buffer
/// (2 x 4 doubles), the second-order stage (4 doubles), and the image and
/// output buffers (about 4 doubles).
pub const BYTES_PER_CELL_RUN: usize = 128;

/// Dimension of a scene file: `dim = 2` makes it 2D; otherwise 1D, and then
/// no 2D key may appear. A 2D file with a 1D key is refused here too.
pub fn scene_dim(path: &Path) -> Result<u8> {
    let text = std::fs::read_to_string(path).map_err(|e| KfvsError::Config {
        path: path.to_path_buf(),
        line: None,
        msg: format!("cannot read: {e}"),
    })?;
    let table: toml::Table = toml::from_str(&text).map_err(|e| KfvsError::Config {
        path: path.to_path_buf(),
        line: e.span().map(|s| line_of(&text, s.start)),
        msg: e.message().trim().to_string(),
    })?;
    let at = |key: &str| KfvsError::Config {
        path: path.to_path_buf(),
        line: line_of_key(&text, key),
        msg: String::new(),
    };
    let with = |key: &str, msg: String| match at(key) {
        KfvsError::Config { path, line, .. } => KfvsError::Config { path, line, msg },
        e => e,
    };
    let dim = match table.get("dim") {
        None => 1,
        Some(toml::Value::Integer(d @ (1 | 2))) => *d as u8,
        Some(v) => {
            return Err(with(
                "dim",
                format!(
                    "dim = {v} is not valid: a scene is 1D (dim = 1, the default) or 2D (dim = 2)"
                ),
            ))
        }
    };
    if dim == 2 {
        if let Some(k) = KEYS_1D.iter().find(|k| table.contains_key(**k)) {
            return Err(with(
                k,
                format!("{k} is a 1D key and this scene has dim = 2: a 2D scene takes nx, ny, a boundary for all sides or a [boundary] table of left, right, bottom, top, and a 2D case ({})", cases::CASES_2D.join(", ")),
            ));
        }
    } else {
        if let Some(k) = KEYS_2D.iter().find(|k| table.contains_key(**k)) {
            return Err(with(
                k,
                format!("{k} is a 2D key and this scene is 1D: add dim = 2 (with a 2D case) or remove {k}"),
            ));
        }
    }
    Ok(dim)
}

/// Flags of `kfvs run` that a 2D scene takes; the 1D-only ones must be `None`
/// (checked by the caller, [`reject_1d_flags`]).
#[derive(Debug, Clone, Default)]
pub struct Flags2d {
    pub case: Option<String>,
    pub scheme: Option<PathBuf>,
    pub nx: Option<usize>,
    pub ny: Option<usize>,
    pub t_end: Option<f64>,
    pub cfl: Option<f64>,
    pub flux: Option<String>,
    pub order: Option<String>,
    pub limiter: Option<String>,
    pub threads: Option<usize>,
    pub out: Option<PathBuf>,
    pub mode: Option<String>,
    pub ppc: Option<usize>,
    pub sampling: Option<String>,
    pub seed: Option<u64>,
    pub conserve: Option<bool>,
    pub shape: Option<String>,
    pub every: Option<f64>,
    pub vtk: Option<bool>,
}

impl Flags2d {
    fn file(self) -> Scene2dFile {
        Scene2dFile {
            case: self.case,
            scheme: self.scheme,
            nx: self.nx,
            ny: self.ny,
            t_end: self.t_end,
            cfl: self.cfl,
            flux: self.flux.map(FluxList::One),
            order: self.order.map(OrderList::Text),
            limiter: self.limiter,
            threads: self.threads,
            out: self.out,
            mode: self.mode,
            ppc: self.ppc,
            sampling: self.sampling,
            seed: self.seed,
            conserve: self.conserve,
            shape: self.shape,
            every: self.every,
            vtk: self.vtk,
            ..Scene2dFile::default()
        }
    }
}

/// The 1D-only flags given on the command line of a 2D scene, by name.
pub fn reject_1d_flags(given: &[(&str, bool)]) -> Result<()> {
    if let Some((name, _)) = given.iter().find(|(_, g)| *g) {
        return Err(KfvsError::invalid(
            format!("--{name}"),
            "given",
            if *name == "particle-regions" {
                "a 1D flag does not apply to a 2D scene (dim = 2): its particle regions are rectangles, the scene key particle_regions = [[x0, x1, y0, y1], ...]"
            } else {
                "a 1D flag does not apply to a 2D scene (dim = 2): use --nx/--ny for the grid; the initial data and boundaries come from the 2D case and the scene's boundary key"
            },
        ));
    }
    Ok(())
}

/// Resolve a 2D scene: case < scheme preset < scene < command line.
pub fn resolve(scene: &Path, flags: Flags2d, default_out: &Path) -> Result<Scene2d> {
    let (file, text): (Scene2dFile, String) = read_toml(scene)?;
    let file_origin = Origin::File {
        path: scene.to_path_buf(),
        text,
    };
    let mut layers: Vec<(Scene2dFile, Origin)> = Vec::new();
    let scheme_of = |f: &Scene2dFile, origin: &Origin| -> Result<Option<(Scene2dFile, Origin)>> {
        let Some(s) = &f.scheme else { return Ok(None) };
        let path = match origin {
            Origin::File { path, .. } if s.is_relative() => path
                .parent()
                .map(|d| d.join(s))
                .unwrap_or_else(|| s.clone()),
            _ => s.clone(),
        };
        let (preset, text): (SchemeFile, String) = read_toml(&path)?;
        Ok(Some((
            Scene2dFile {
                flux: preset.flux,
                cfl: preset.cfl,
                order: preset.order,
                limiter: preset.limiter,
                ..Scene2dFile::default()
            },
            Origin::File { path, text },
        )))
    };
    if let Some(l) = scheme_of(&file, &file_origin)? {
        layers.push(l);
    }
    layers.push((file, file_origin));
    let cli = flags.file();
    if let Some(l) = scheme_of(&cli, &Origin::CommandLine)? {
        layers.push(l);
    }
    layers.push((cli, Origin::CommandLine));
    merge(&layers, default_out)
}

fn merge(layers: &[(Scene2dFile, Origin)], default_out: &Path) -> Result<Scene2d> {
    let origin_of = |key: &str, has: &dyn Fn(&Scene2dFile) -> bool| {
        layers
            .iter()
            .rev()
            .find(|(l, _)| has(l))
            .map(|(_, o)| o.name(key))
    };
    let case_name = layers.iter().rev().find_map(|(l, _)| l.case.clone());
    let case: Option<Case2d> = match &case_name {
        Some(name) => Some(cases::case2d(name).ok_or_else(|| {
            KfvsError::invalid(
                origin_of("case", &|l| l.case.is_some()).unwrap_or("case".into()),
                format!("{name:?}"),
                format!("valid 2D cases are {}", cases::CASES_2D.join(", ")),
            )
        })?),
        None => {
            let given = layers
                .iter()
                .any(|(l, _)| l.background.is_some() || l.region.is_some());
            if !given {
                return Err(KfvsError::invalid(
                    "case",
                    "missing",
                    format!(
                        "a 2D scene names its case (one of {}) or gives its initial data: background = [rho, u, v, p] and [[region]] tables",
                        cases::CASES_2D.join(", ")
                    ),
                ));
            }
            if !layers.iter().any(|(l, _)| l.t_end.is_some()) {
                return Err(KfvsError::invalid(
                    "t_end",
                    "missing",
                    "a 2D scene without a case gives its end time, t_end = T (finite, > 0)",
                ));
            }
            None
        }
    };
    // Without a case: gamma 1.4 on the unit square, 100 x 100 cells,
    // transmissive sides; t_end is required (checked above).
    let mut s = Scene2d {
        kfvs_version: env!("CARGO_PKG_VERSION").to_string(),
        dim: 2,
        case: case.map(|c| c.name.to_string()),
        description: case
            .map_or(
                "initial data from the scene's background and regions",
                |c| c.description,
            )
            .to_string(),
        gamma: case.map_or(1.4, |c| c.gamma),
        nx: case.map_or(100, |c| c.nx),
        ny: case.map_or(100, |c| c.ny),
        x_range: case.map_or([0.0, 1.0], |c| c.x),
        y_range: case.map_or([0.0, 1.0], |c| c.y),
        t_end: case.map_or(f64::NAN, |c| c.t_end),
        cfl: case
            .and_then(|c| c.cfl)
            .unwrap_or(crate::config::DEFAULT_CFL),
        flux: FluxName::ALL.to_vec(),
        order: vec![1],
        limiter: LimiterName::VanLeer,
        boundary: BoundarySpec::Sides(SidesSpec::default()),
        threads: crate::config::DEFAULT_THREADS,
        out: default_out.to_path_buf(),
        mode: Mode::Fv,
        ppc: crate::particles::DEFAULT_PPC,
        sampling: Sampling::Random,
        seed: crate::particles::DEFAULT_SEED,
        conserve: true,
        shape: Shape::Point,
        particle_regions: Vec::new(),
        images: Field::IMAGE_SET
            .iter()
            .map(|f| f.name().to_string())
            .collect(),
        vtk: true,
        cuts: Vec::new(),
        every: None,
        background: None,
        region: Vec::new(),
        sources: vec![match case {
            Some(c) => format!("case {}", c.name),
            None => "defaults of a scene without a case".to_string(),
        }],
        boundaries: case.map_or(Boundaries2d::all(Side::Transmissive), |c| c.boundaries),
        boundaries_from_case: case.is_some(),
    };
    for (l, origin) in layers {
        let name = |key: &str| origin.name(key);
        if let Some(d) = l.dim {
            if d != 2 {
                return Err(KfvsError::invalid(name("dim"), d, "2 in a 2D scene"));
            }
        }
        if let Some(d) = &l.description {
            s.description = d.clone();
        }
        if let Some(g) = l.gamma {
            if !(g.is_finite() && g > 1.0) {
                return Err(KfvsError::invalid(name("gamma"), g, "a finite number > 1"));
            }
            s.gamma = g;
        }
        for (key, range, target) in [
            ("x_range", l.x_range, &mut s.x_range),
            ("y_range", l.y_range, &mut s.y_range),
        ] {
            if let Some(r) = range {
                if !(r[0].is_finite() && r[1].is_finite() && r[0] < r[1]) {
                    return Err(KfvsError::invalid(
                        name(key),
                        format!("{r:?}"),
                        "a range [lo, hi] of finite numbers with lo < hi",
                    ));
                }
                *target = r;
            }
        }
        if let Some(b) = &l.background {
            regions::check_state(&name("background"), b)?;
            s.background = Some(*b);
        }
        if let Some(list) = &l.region {
            for (k, r) in list.iter().enumerate() {
                r.validate(&format!("{}[{}]", name("region"), k + 1))?;
            }
            s.region = list.clone();
        }
        if let Some(n) = l.nx {
            s.nx = n;
        }
        if let Some(n) = l.ny {
            s.ny = n;
        }
        for (key, n) in [("nx", l.nx), ("ny", l.ny)] {
            if n == Some(0) {
                return Err(KfvsError::invalid(name(key), 0, "at least 1 cell"));
            }
        }
        if let Some(t) = l.t_end {
            if !(t.is_finite() && t > 0.0) {
                return Err(KfvsError::invalid(name("t_end"), t, "finite and > 0"));
            }
            s.t_end = t;
        }
        if let Some(c) = l.cfl {
            if !(c.is_finite() && c > 0.0) {
                return Err(KfvsError::invalid(name("cfl"), c, "a finite number > 0"));
            }
            s.cfl = c;
        }
        if let Some(f) = &l.flux {
            s.flux = f.parse().map_err(|e| {
                KfvsError::invalid(
                    name("flux"),
                    f.text(),
                    format!("{e}; valid: {}", FluxName::valid()),
                )
            })?;
        }
        if let Some(o) = &l.order {
            s.order = o
                .parse()
                .map_err(|e| KfvsError::invalid(name("order"), o.text(), e))?
                .iter()
                .map(|o| o.number())
                .collect();
        }
        if let Some(lim) = &l.limiter {
            s.limiter = LimiterName::parse(lim)
                .ok_or_else(|| KfvsError::invalid(name("limiter"), lim, LimiterName::VALID))?;
        }
        if let Some(b) = &l.boundary {
            s.boundaries = Boundaries2d::of_spec(b, &name("boundary"))?;
            s.boundaries_from_case = false;
        }
        if let Some(t) = l.threads {
            if !(1..=1024).contains(&t) {
                return Err(KfvsError::invalid(name("threads"), t, "1 ... 1024"));
            }
            s.threads = t;
        }
        if let Some(o) = &l.out {
            s.out = o.clone();
        }
        if let Some(m) = &l.mode {
            s.mode =
                Mode::parse(m).ok_or_else(|| KfvsError::invalid(name("mode"), m, Mode::VALID))?;
        }
        if let Some(p) = l.ppc {
            s.ppc = p;
        }
        if let Some(m) = &l.sampling {
            s.sampling = Sampling::parse(m)
                .ok_or_else(|| KfvsError::invalid(name("sampling"), m, Sampling::VALID))?;
        }
        if let Some(seed) = l.seed {
            s.seed = seed;
        }
        if let Some(c) = l.conserve {
            s.conserve = c;
        }
        if let Some(m) = &l.shape {
            s.shape = Shape::parse(m)
                .ok_or_else(|| KfvsError::invalid(name("shape"), m, Shape::VALID))?;
        }
        if let Some(r) = &l.particle_regions {
            s.particle_regions = r.clone();
        }
        if let Some(images) = &l.images {
            for f in images {
                if f.parse::<Field>().is_err() {
                    let valid: Vec<&str> = Field::ALL.iter().map(|f| f.name()).collect();
                    return Err(KfvsError::invalid(
                        name("images"),
                        format!("{f:?}"),
                        format!("fields to draw, from {}", valid.join(", ")),
                    ));
                }
            }
            s.images = images.clone();
        }
        if let Some(v) = l.vtk {
            s.vtk = v;
        }
        if let Some(cuts) = &l.cuts {
            s.cuts = cuts.clone();
        }
        if let Some(e) = l.every {
            if !(e.is_finite() && e > 0.0) {
                return Err(KfvsError::invalid(
                    name("every"),
                    e,
                    "a snapshot interval, finite and > 0",
                ));
            }
            s.every = Some(e);
        }
        s.sources.push(origin.label());
    }
    // Cross checks on the merged values.
    let what = |key: &str, has: &dyn Fn(&Scene2dFile) -> bool| {
        origin_of(key, has).unwrap_or_else(|| format!("{key} (from case {})", s.case_name()))
    };
    let grid = crate::two_d::Grid2d::new(s.nx, s.ny, s.x_range, s.y_range);
    if s.case.is_none() {
        regions::check_coverage(
            &what("region", &|l| l.region.is_some()),
            &grid,
            s.background.as_ref(),
            &s.region,
        )?;
    }
    for cut in &s.cuts {
        let named = |e: KfvsError| {
            KfvsError::invalid(
                what("cuts", &|l| l.cuts.is_some()),
                format!("{cut:?}"),
                e.to_string(),
            )
        };
        let c: Cut = cut.parse().map_err(named)?;
        line_cut(&grid, c).map_err(named)?;
    }
    check_memory(
        &what("nx", &|l| l.nx.is_some() || l.ny.is_some()),
        s.nx,
        s.ny,
    )?;
    let hybrid = !s.particle_regions.is_empty();
    if hybrid {
        let regions = what("particle_regions", &|l| l.particle_regions.is_some());
        crate::particles::check_regions(&regions, &s.particle_regions, &[s.x_range, s.y_range])?;
        if s.mode == Mode::Particles {
            return Err(KfvsError::invalid(
                regions,
                format!("{:?}", s.particle_regions),
                "particle_regions go with mode = fv (the rest of the domain runs finite-volume); mode = particles already runs every cell as particles",
            ));
        }
        if !(s.gamma > 1.0 && s.gamma <= 2.0) {
            return Err(KfvsError::invalid(
                what("gamma", &|l| l.gamma.is_some()),
                s.gamma,
                "1 < gamma <= 2 with particle_regions: a particle of a plane has two translational degrees of freedom, so its remaining internal energy T/(gamma-1) - T is negative for gamma > 2",
            ));
        }
        let b = s.boundaries;
        if [b.left, b.right, b.bottom, b.top]
            .iter()
            .any(|b| matches!(b, Side::Split(_)))
        {
            return Err(KfvsError::invalid(
                regions,
                format!("{:?}", s.particle_regions),
                "a scene without split boundary sides: split sides (a moving switch point, for the double Mach reflection) are finite-volume only; give a [boundary] table",
            ));
        }
    }
    if s.mode == Mode::Particles || hybrid {
        if let Some(f) = s.flux.iter().find(|f| !f.is_kinetic()) {
            return Err(KfvsError::invalid(
                what("flux", &|l| l.flux.is_some()),
                f,
                crate::flux::particle_refusal_reason(f.as_str()),
            ));
        }
        if s.order.iter().any(|&o| o != 1) {
            return Err(KfvsError::invalid(
                what("order", &|l| l.order.is_some()),
                format!("{:?}", s.order),
                "1: the particle mode (and a hybrid's particle regions) is the first-order kinetic scheme's twin",
            ));
        }
    }
    if s.gamma > 3.0 {
        if let Some(f) = s.flux.iter().find(|f| f.is_kinetic()) {
            return Err(KfvsError::invalid(
                "gamma",
                s.gamma,
                format!("the kinetic splitting {f} needs 1 < gamma <= 3"),
            ));
        }
    }
    s.boundary = s.boundaries.spec();
    Ok(s)
}

/// Memory available to this process: `MemAvailable` of /proc/meminfo, or
/// 8 GiB where that cannot be read.
pub fn available_bytes() -> f64 {
    std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("MemAvailable:"))
                .and_then(|l| l.split_whitespace().nth(1)?.parse::<f64>().ok())
        })
        .map(|kib| kib * 1024.0)
        .unwrap_or(8.0 * 1024.0 * 1024.0 * 1024.0)
}

/// Refuse a grid whose run would need more than the memory available
/// (estimate: [`BYTES_PER_CELL_RUN`] a cell, ghosts included).
pub fn check_memory(what: &str, nx: usize, ny: usize) -> Result<()> {
    let cells = (nx as f64 + 4.0) * (ny as f64 + 4.0);
    let need = cells * BYTES_PER_CELL_RUN as f64;
    let have = available_bytes();
    if need > have {
        return Err(KfvsError::invalid(
            what,
            format!("{nx} x {ny} cells"),
            format!(
                "a grid that fits in memory: this one needs about {:.1} GiB ({BYTES_PER_CELL_RUN} bytes a cell) and {:.1} GiB are available",
                need / 1024f64.powi(3),
                have / 1024f64.powi(3)
            ),
        ));
    }
    Ok(())
}
