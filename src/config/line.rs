//! A 1D scene: a shock tube from a built-in case ([`crate::cases`]) or from
//! the `left`, `right`, `x0`, `domain` and `gamma` keys, on `n` cells.

use std::path::{Path, PathBuf};

use serde::Serialize;

use super::{boxes, check_numerics, finite_positive, require, Layer, Layers, Numerics, Origin};
use super::{Outputs, DEFAULT_CASE, DEFAULT_CFL, DEFAULT_N};
use crate::boundary::{Boundaries, BoundarySpec, Side};
use crate::cases::{self, RiemannProblem};
use crate::error::{with_hint, KfvsError, Result};
use crate::flux::FluxName;
use crate::gas::Primitive;
use crate::particles::{self, Mode};
use crate::scheme::FV_CFL_LIMIT;

/// Largest number of cells a 1D run accepts: the state and its double buffer
/// take 48 bytes a cell, so this is about 4.8 GB.
pub const MAX_CELLS: usize = 100_000_000;

/// The effective configuration of a 1D run, after all layers.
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
    #[serde(flatten)]
    pub numerics: Numerics,
    pub boundary: BoundarySpec,
    pub out: PathBuf,
    pub particle_regions: Vec<[f64; 2]>,
    #[serde(flatten)]
    pub outputs: Outputs,
    /// Layers applied, lowest precedence first.
    pub sources: Vec<String>,
}

impl RunConfig {
    pub fn problem(&self) -> RiemannProblem {
        let primitive = |a: [f64; 3]| Primitive::new(a[0], a[1], a[2]);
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
        self.numerics.mode == Mode::Particles || !self.particle_regions.is_empty()
    }

    pub fn to_toml(&self) -> String {
        super::effective_toml(self, &self.kfvs_version, &self.sources, &[])
    }
}

/// Checks of the 1D keys of one layer.
pub(super) fn check(layer: &Layer, origin: &Origin) -> Result<()> {
    let name = |key: &str| origin.name(key);
    if let Some(case) = &layer.case {
        if cases::find(case).is_none() {
            return Err(KfvsError::invalid(
                format!("{} (unknown case)", name("case")),
                case,
                with_hint(
                    format!("valid cases are {}", cases::names()),
                    case,
                    cases::CASES.iter().map(|c| c.name),
                ),
            ));
        }
    }
    for (key, state) in [("left", layer.left), ("right", layer.right)] {
        let Some([rho, u, p]) = state.map(|s| s.map(Some)) else {
            continue;
        };
        let what = |part: &str| format!("{} {part}", name(key));
        let msg = "density must be finite and > 0 (states are rho,u,p)";
        require(what("density rho"), rho, finite_positive, msg)?;
        require(
            what("velocity u"),
            u,
            f64::is_finite,
            "velocity must be finite",
        )?;
        let msg = "pressure must be finite and > 0 (states are rho,u,p)";
        require(what("pressure p"), p, finite_positive, msg)?;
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
    require(name("n"), layer.n, |n| n >= 2, "n (cells) must be >= 2")?;
    if let Some(n) = layer.n.filter(|&n| n > MAX_CELLS) {
        return Err(KfvsError::invalid(
            name("n"),
            n,
            format!(
                "n = {n} cells would need {:.1} GB for the state and its buffer; at most {MAX_CELLS} cells",
                n as f64 * 48.0 / 1e9
            ),
        ));
    }
    if let Some(b) = &layer.boundary {
        Boundaries::of_spec(b, &name("boundary"))?;
    }
    if let Some(r) = &layer.particle_regions {
        let what = name("particle_regions");
        let r = boxes::<2>(&what, r, "[[a, b], ...] in 1D")?;
        particles::check_regions(&what, &r, &[[f64::MIN, f64::MAX]])?;
    }
    Ok(())
}

/// The merged layers over the named case, checked as a whole. Without an
/// output folder in any layer or `default_out`, the folder is `out/<case>`
/// (or `out/custom`), git-ignored.
pub(super) fn resolve(
    layers: &Layers,
    merged: &Layer,
    default_out: Option<&Path>,
) -> Result<RunConfig> {
    let case_name = merged.case.as_deref().unwrap_or(DEFAULT_CASE);
    let case = cases::find(case_name).expect("case names are checked per layer");
    let base = case.problem;
    // The states or gas differ from the named case: say so in the summary (a
    // config.toml, which gives the case's values, keeps the case's name).
    let of = |w: Primitive| [w.rho, w.u, w.p];
    let custom = merged.left.is_some_and(|l| l != of(base.left))
        || merged.right.is_some_and(|r| r != of(base.right))
        || merged.gamma.is_some_and(|g| g != base.gamma);
    let name = (!custom).then(|| case.name.to_string());
    let out = merged.out_folder(default_out, name.as_deref().unwrap_or("custom"));
    let cfg = RunConfig {
        kfvs_version: env!("CARGO_PKG_VERSION").to_string(),
        case: name,
        gamma: merged.gamma.unwrap_or(base.gamma),
        left: merged.left.unwrap_or(of(base.left)),
        right: merged.right.unwrap_or(of(base.right)),
        x0: merged.x0.unwrap_or(base.x0),
        domain: merged.domain.unwrap_or(base.domain),
        t_end: merged.t_end.unwrap_or(base.t_end),
        n: merged.n.unwrap_or(DEFAULT_N),
        numerics: Numerics::of(merged, DEFAULT_CFL),
        boundary: merged
            .boundary
            .clone()
            .unwrap_or_else(|| Boundaries::both(Side::Transmissive).spec()),
        out,
        particle_regions: merged.particle_boxes()?,
        outputs: Outputs::of(merged, merged.t_end.unwrap_or(base.t_end)),
        sources: layers.sources(format!("case {}", case.name)),
    };
    let origin_of = |key: &str| layers.name_of(key, case.name);
    let [a, b] = cfg.domain;
    if !(cfg.x0 > a && cfg.x0 < b) {
        return Err(KfvsError::invalid(
            origin_of("x0"),
            cfg.x0,
            format!("x0 must lie inside the domain ({a}, {b})"),
        ));
    }
    if cfg.has_particles() {
        particles::check_ppc(
            &origin_of("ppc"),
            cfg.numerics.particles.ppc,
            cfg.n,
            cfg.numerics.threads,
        )?;
    }
    check_numerics(
        layers,
        &cfg.numerics,
        cfg.gamma,
        cfg.has_particles(),
        false,
        case.name,
    )?;
    if !cfg.particle_regions.is_empty() {
        let (what, mode) = (origin_of("particle_regions"), cfg.numerics.mode);
        super::check_hybrid(what, &cfg.particle_regions, &[cfg.domain], mode)?;
    }
    Ok(cfg)
}

/// Warnings about a valid but risky configuration, for the command line to print.
pub fn warnings(cfg: &RunConfig) -> Vec<String> {
    let mut w = Vec::new();
    if cfg.numerics.cfl > FV_CFL_LIMIT && cfg.numerics.mode == Mode::Particles {
        w.push(format!(
            "cfl = {} is above {FV_CFL_LIMIT}, the one-cell limit of the finite-volume scheme: the particle runs take it, their finite-volume companions run at cfl = {FV_CFL_LIMIT}",
            cfg.numerics.cfl
        ));
    } else if cfg.numerics.cfl > FV_CFL_LIMIT {
        w.push(format!(
            "cfl = {} is above 1, the one-cell limit of every flux here (CFL is measured against |u| + xi_max sqrt(T), or |u| + c for {}): expect oscillations or blow-up",
            cfg.numerics.cfl,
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
