//! A 2D scene (`dim = 2`): the case it starts from (the 2D catalogue,
//! [`crate::two_d::cases`]) or its own `background` and `[[region]]` tables,
//! the grid, the boundaries of the four sides, and the outputs. A
//! `[boundary]` table must give all four sides. A grid whose state would not
//! fit in the memory available is refused before anything is allocated.

use std::path::{Path, PathBuf};

use serde::Serialize;

use super::{
    boxes, check_numerics, require, Layer, Layers, Numerics, Origin, Outputs, DEFAULT_CFL,
};
use crate::boundary::{BoundarySpec, Side};
use crate::error::{with_hint, KfvsError, Result};
use crate::gas::Gas;
use crate::particles::Mode;
use crate::two_d::cases::{self, Case2d};
use crate::two_d::field::Field;
use crate::two_d::output::{line_cut, Cut};
use crate::two_d::regions::{self, Region, StateSpec};
use crate::two_d::{Boundaries2d, Grid2d, State2d};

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
    #[serde(flatten)]
    pub numerics: Numerics,
    pub boundary: BoundarySpec,
    pub out: PathBuf,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub particle_regions: Vec<[f64; 4]>,
    pub images: Vec<Field>,
    /// Contour levels over each image (none when absent).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contours: Option<usize>,
    /// The K of the schlieren image (none when absent).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub schlieren: Option<f64>,
    /// The images at every snapshot too (`snapshots/<method>-<k>-<field>.png`).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub frames: bool,
    pub cuts: Vec<String>,
    #[serde(flatten)]
    pub outputs: Outputs,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub background: Option<StateSpec>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub region: Vec<Region>,
    /// Layers applied, lowest precedence first.
    pub sources: Vec<String>,
    /// The case's own boundaries, or those of the `boundary` key.
    #[serde(skip)]
    pub boundaries: Boundaries2d,
    /// The boundaries are the case's own (then `config.toml` leaves them to
    /// the case: a split side has no file form).
    #[serde(skip)]
    pub boundaries_from_case: bool,
}

impl Scene2d {
    /// The effective configuration as a scene file that `kfvs run` takes as
    /// it is (and reproduces the run with): provenance in comments.
    pub fn to_toml(&self) -> String {
        let omit: &[&str] = if self.boundaries_from_case {
            &["boundary"]
        } else {
            &[]
        };
        super::effective_toml(self, &self.kfvs_version, &self.sources, omit)
    }

    /// The name of the scene's initial data: its case, or `custom`.
    pub fn case_name(&self) -> &str {
        self.case.as_deref().unwrap_or("custom")
    }

    /// The initial state on `grid`: the case's data with the regions painted
    /// over it, or the background and regions alone.
    pub fn initial_state(&self, gas: Gas, grid: &Grid2d) -> Result<State2d> {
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

/// Checks of the 2D keys of one layer.
pub(super) fn check(layer: &Layer, origin: &Origin) -> Result<()> {
    let name = |key: &str| origin.name(key);
    if let Some(c) = &layer.case {
        if cases::case2d(c).is_none() {
            return Err(KfvsError::invalid(
                name("case"),
                format!("{c:?}"),
                with_hint(
                    format!("valid 2D cases are {}", cases::CASES_2D.join(", ")),
                    c,
                    cases::CASES_2D.iter().copied(),
                ),
            ));
        }
    }
    for (key, range) in [("x_range", layer.x_range), ("y_range", layer.y_range)] {
        if let Some(r) = range {
            if !(r[0].is_finite() && r[1].is_finite() && r[0] < r[1]) {
                return Err(KfvsError::invalid(
                    name(key),
                    format!("{r:?}"),
                    "a range [lo, hi] of finite numbers with lo < hi",
                ));
            }
        }
    }
    if let Some(b) = &layer.background {
        regions::check_state(&name("background"), b)?;
    }
    for (k, r) in layer.region.iter().flatten().enumerate() {
        r.validate(&format!("{}[{}]", name("region"), k + 1))?;
    }
    for (key, n) in [("nx", layer.nx), ("ny", layer.ny)] {
        require(name(key), n, |n| n > 0, "at least 1 cell")?;
    }
    let levels = "1 to 64 contour levels";
    require(
        name("contours"),
        layer.contours,
        |n| (1..=64).contains(&n),
        levels,
    )?;
    let k = "a finite K > 0, e.g. 15";
    require(
        name("schlieren"),
        layer.schlieren,
        super::finite_positive,
        k,
    )?;
    if let Some(b) = &layer.boundary {
        Boundaries2d::of_spec(b, &name("boundary"))?;
    }
    if let Some(r) = &layer.particle_regions {
        boxes::<4>(
            &name("particle_regions"),
            r,
            "[[x0, x1, y0, y1], ...] in 2D",
        )?;
    }
    Ok(())
}

/// The merged layers over the case (or, without one, gamma 1.4 on the unit
/// square, 100 x 100 cells, transmissive sides), checked as a whole. The
/// output folder is the last layer's `out`, else `default_out`, else
/// `out/<case>`.
pub(super) fn resolve(
    layers: &Layers,
    merged: &Layer,
    default_out: Option<&Path>,
) -> Result<Scene2d> {
    let case: Option<Case2d> = merged.case.as_deref().and_then(cases::case2d);
    if case.is_none() {
        if merged.background.is_none() && merged.region.is_none() {
            return Err(KfvsError::invalid(
                "case",
                "missing",
                format!(
                    "a 2D scene names its case (one of {}) or gives its initial data: background = [rho, u, v, p] and [[region]] tables",
                    cases::CASES_2D.join(", ")
                ),
            ));
        }
        if merged.t_end.is_none() {
            return Err(KfvsError::invalid(
                "t_end",
                "missing",
                "a 2D scene without a case gives its end time, t_end = T (finite, > 0)",
            ));
        }
    }
    let case_name = case.map_or("custom", |c| c.name);
    let t_end = merged.t_end.or(case.map(|c| c.t_end)).expect("checked");
    let mut s = Scene2d {
        kfvs_version: env!("CARGO_PKG_VERSION").to_string(),
        dim: 2,
        case: case.map(|c| c.name.to_string()),
        description: merged.description.clone().unwrap_or_else(|| {
            case.map_or(
                "initial data from the scene's background and regions",
                |c| c.description,
            )
            .to_string()
        }),
        gamma: merged.gamma.unwrap_or(case.map_or(1.4, |c| c.gamma)),
        nx: merged.nx.unwrap_or(case.map_or(100, |c| c.nx)),
        ny: merged.ny.unwrap_or(case.map_or(100, |c| c.ny)),
        x_range: merged.x_range.unwrap_or(case.map_or([0.0, 1.0], |c| c.x)),
        y_range: merged.y_range.unwrap_or(case.map_or([0.0, 1.0], |c| c.y)),
        t_end,
        numerics: Numerics::of(merged, case.and_then(|c| c.cfl).unwrap_or(DEFAULT_CFL)),
        boundary: BoundarySpec::Name(String::new()),
        out: merged.out_folder(default_out, case_name),
        particle_regions: merged.particle_boxes()?,
        images: merged
            .images
            .clone()
            .unwrap_or_else(|| Field::IMAGE_SET.to_vec()),
        contours: merged.contours,
        schlieren: merged.schlieren,
        frames: merged.frames.unwrap_or(false),
        cuts: merged.cuts.clone().unwrap_or_default(),
        outputs: Outputs::of(merged, t_end),
        background: merged.background,
        region: merged.region.clone().unwrap_or_default(),
        sources: layers.sources(match case {
            Some(c) => format!("case {}", c.name),
            None => "defaults of a scene without a case".to_string(),
        }),
        boundaries: match (&merged.boundary, case) {
            (Some(b), _) => Boundaries2d::of_spec(b, "boundary")?,
            (None, Some(c)) => c.boundaries,
            (None, None) => Boundaries2d::all(Side::Transmissive),
        },
        boundaries_from_case: merged.boundary.is_none() && case.is_some(),
    };
    s.boundary = s.boundaries.spec();
    let what = |key: &str| layers.name_of(key, case_name);
    if s.frames && s.outputs.every.is_none() {
        let msg = "frames draws the images at every snapshot: give the snapshot interval too (every = DT, --every DT)";
        return Err(KfvsError::invalid(what("frames"), true, msg));
    }
    let grid = Grid2d::new(s.nx, s.ny, s.x_range, s.y_range);
    if s.case.is_none() {
        regions::check_coverage(&what("region"), &grid, s.background.as_ref(), &s.region)?;
    }
    for cut in &s.cuts {
        let named =
            |e: KfvsError| KfvsError::invalid(what("cuts"), format!("{cut:?}"), e.to_string());
        let c: Cut = cut.parse().map_err(named)?;
        line_cut(&grid, c).map_err(named)?;
    }
    let grid_key = if layers.origin_of("ny").is_some() && layers.origin_of("nx").is_none() {
        "ny"
    } else {
        "nx"
    };
    check_memory(&what(grid_key), s.nx, s.ny)?;
    let hybrid = !s.particle_regions.is_empty();
    if hybrid {
        let regions = what("particle_regions");
        let bounds = [s.x_range, s.y_range];
        super::check_hybrid(
            regions.clone(),
            &s.particle_regions,
            &bounds,
            s.numerics.mode,
        )?;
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
    let particles = s.numerics.mode == Mode::Particles || hybrid;
    if particles && !(s.gamma > 1.0 && s.gamma <= 2.0) {
        return Err(KfvsError::invalid(
            what("gamma"),
            s.gamma,
            "1 < gamma <= 2 with particles (mode = particles or particle_regions): a particle of a plane has two translational degrees of freedom, so its remaining internal energy T/(gamma-1) - T is negative for gamma > 2",
        ));
    }
    check_numerics(layers, &s.numerics, s.gamma, particles, true, case_name)?;
    if s.numerics.order.contains(&3) {
        return Err(KfvsError::invalid(
            what("order"),
            format!("{:?}", s.numerics.order),
            super::NO_THIRD_ORDER_IN_2D,
        ));
    }
    if particles && s.numerics.order.iter().any(|&o| o != 1) {
        return Err(KfvsError::invalid(
            what("order"),
            format!("{:?}", s.numerics.order),
            "1: the particle mode (and a hybrid's particle regions) is the first-order kinetic scheme's twin",
        ));
    }
    Ok(s)
}

/// Warnings about a valid but risky 2D configuration, for the command line
/// to print.
pub fn warnings(scene: &Scene2d) -> Vec<String> {
    let numerics = &scene.numerics;
    let mut warnings = Vec::new();
    if numerics.cfl > 1.0 {
        warnings.push(format!(
            "cfl = {} is above 1, the bound of the unsplit 2D update (see README): expect blow-up",
            numerics.cfl
        ));
    }
    if numerics.order.contains(&2) && numerics.flux.iter().any(|f| f.one_stage()) {
        warnings.push(
            "gks at order 2 in 2D converges at first order (rate 1.1 on the isentropic vortex): its one-stage flux does not yet take the derivatives along the face (README, \"The gas-kinetic flux\")"
                .to_string(),
        );
    }
    warnings
}

/// Bytes a cell needs at most during a run: the state and its double buffer
/// (2 x 4 doubles), the second-order stage (4 doubles), and the image and
/// output buffers (about 4 doubles).
pub const BYTES_PER_CELL_RUN: usize = 128;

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
