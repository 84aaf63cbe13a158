//! Particle mode: the kinetic scheme written as a particle code (KINETIC.md,
//! "Particle mode"; Pullin, J. Comput. Phys. 34, 1980, the equilibrium particle
//! method), on the same cells as the finite-volume scheme, and the per-region
//! hybrid of the two.
//!
//! Every step, each particle cell's state `U_j` is represented by `ppc`
//! particles drawn from `f(U_j, v)`: positions in the cell, velocities
//! `v = u_j + sqrt(T_j) xi` with `xi` from the splitting's `f*`
//! ([`crate::flux::Splitting::inverse_cdf`], or exact beams for the three deltas),
//! equal mass weights `rho_j dx / ppc`, and the internal energy
//! `I_j = T_j/(gamma-1) - T_j/2` per unit mass of their cell. They fly freely for
//! `dt`, boundaries act on them, and the new `U_k` is the sum of the moments
//! `(1, v, v^2/2 + I)` of the particles that land in cell `k`, divided by `dx`.
//!
//! **Memory.** Sampling, flight and projection are fused per source cell: a
//! cell's particles live only in a per-thread scratch of `ppc` velocities while
//! that cell is processed, and what they deposit is binned by the cell they land
//! in. So a step needs no particle arrays at all: memory is `O(cells + ppc)`
//! (8 bytes per particle of one cell per thread, plus the point tables), not
//! `O(cells * ppc)`. Nothing is carried across steps but the cell states, which
//! is what the method is (every step resamples).
//!
//! **Hybrid.** A cell is either finite-volume or particle ([`CellKinds`]). Every
//! cell, of either kind, hands all its content to the cells it reaches:
//! a finite-volume cell keeps `U dx - dt (F+ - F-)` and gives `dt F+` to its right
//! neighbour and `-dt F-` to its left one (the three-point scheme, written as
//! what each cell emits), whatever kind the neighbour is; a particle cell gives
//! each particle's moments to the cell it lands in, of whatever kind. Each cell's
//! emissions sum to its content exactly, so totals are conserved to round-off
//! for any layout of regions, and a run with only finite-volume cells is the
//! three-point scheme (equal to round-off). Runs with no particle cell use the
//! finite-volume solver itself ([`crate::solver`]) and allocate nothing here.
//!
//! Modules: [`sampling`] (point sets and seeded streams), [`emit`] (what one
//! source cell deposits where), [`step`] (one step: every source, then the
//! gather with boundaries, and the time loop).

pub mod emit;
pub mod emit2d;
pub mod line;
pub mod plane;
pub mod sampling;
pub mod step;
pub mod study;

#[cfg(test)]
mod tests2d;

pub use line::{run_particles, ParticleRun};
pub use plane::{run_particles2d, run_particles2d_observed, ParticleParams2d, ParticleRun2d};
pub use sampling::Sampling;

use serde::Serialize;

use crate::error::{KfvsError, Result};
use crate::grid::Grid;

/// Finite-volume or particle: the scheme of a whole run.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize, clap::ValueEnum, Default,
)]
#[serde(rename_all = "kebab-case")]
pub enum Mode {
    /// The three-point finite-volume scheme (with `particle_regions`, the hybrid).
    #[default]
    Fv,
    /// Every cell runs as particles.
    Particles,
}

impl Mode {
    pub const VALID: &'static str = "fv, particles";

    pub fn as_str(self) -> &'static str {
        match self {
            Mode::Fv => "fv",
            Mode::Particles => "particles",
        }
    }

    pub fn parse(name: &str) -> Option<Self> {
        match name.trim().to_ascii_lowercase().as_str() {
            "fv" | "finite-volume" => Some(Mode::Fv),
            "particles" | "particle" => Some(Mode::Particles),
            _ => None,
        }
    }
}

/// Numerical parameters of the particle part of a run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ParticleParams {
    /// Particles per cell and step (the three-delta splitting gives each beam
    /// `max(1, round(ppc w))` particles, so it may use a few more than `ppc`).
    pub ppc: usize,
    pub sampling: Sampling,
    /// Seed of the per-cell random streams (`random`, and the shifts of `halton`
    /// and `optimal`).
    pub seed: u64,
    /// Moment matching: each cell's sample is shifted and scaled so that its mass,
    /// momentum and energy are the cell's exactly.
    pub conserve: bool,
    /// Point particles (the textbook method) or particles spread over their
    /// cell's width.
    pub shape: Shape,
}

/// How a particle is deposited where it lands.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize, clap::ValueEnum, Default,
)]
#[serde(rename_all = "kebab-case")]
pub enum Shape {
    /// A point: all of it goes to the cell its position lands in.
    #[default]
    Point,
    /// A slab as wide as its cell (KINETIC.md's "position spread over its cell
    /// width"): its cell moved by `v dt` overlaps two cells, and each gets the
    /// overlapping fraction. Position noise disappears; only the velocity
    /// sample is left, and the expectation is still the kinetic scheme.
    Cell,
}

impl Shape {
    pub const VALID: &'static str = "point, cell";

    pub fn as_str(self) -> &'static str {
        match self {
            Shape::Point => "point",
            Shape::Cell => "cell",
        }
    }

    pub fn parse(name: &str) -> Option<Self> {
        match name.trim().to_ascii_lowercase().as_str() {
            "point" => Some(Shape::Point),
            "cell" | "slab" | "cloud" => Some(Shape::Cell),
            _ => None,
        }
    }
}

impl std::fmt::Display for Shape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

pub const DEFAULT_PPC: usize = 1000;
pub const DEFAULT_SEED: u64 = 1;

/// Memory the particle part may take (the fused step needs 8 bytes per particle of
/// one cell per thread plus 16 for the point tables, and 24 bytes per cell and
/// bin): beyond this a run is refused before it starts.
pub const MEMORY_BUDGET_BYTES: f64 = 4.0e9;

/// Bytes the particle part of a run needs: point tables (`2 ppc` values), one
/// scratch of `ppc` velocities per thread, and the per-cell deposit bins
/// (`(n + 2R)(2R + 1)` bins of three values, `R` the reach in cells).
pub fn memory_estimate(n: usize, ppc: usize, threads: usize, reach: usize) -> f64 {
    let per_particle = 8.0 * (2.0 + threads as f64);
    let bins = ((n + 2 * reach) * (2 * reach + 1)) as f64 * 24.0;
    ppc as f64 * per_particle + bins
}

/// Check `ppc` against the memory budget, naming the number it would need.
pub fn check_ppc(what: &str, ppc: usize, n: usize, threads: usize) -> Result<()> {
    if ppc < 1 {
        return Err(KfvsError::invalid(
            what,
            ppc,
            "ppc (particles per cell) must be >= 1",
        ));
    }
    let need = memory_estimate(n, ppc, threads, 3);
    if need > MEMORY_BUDGET_BYTES {
        return Err(KfvsError::invalid(
            what,
            ppc,
            format!(
                "ppc = {ppc} would need {:.1} GB for the particle tables and the per-thread scratch \
                 (8 bytes per particle times (2 + threads) = {:.0} bytes per particle, plus the cells); \
                 the budget is {:.1} GB",
                need / 1e9,
                8.0 * (2.0 + threads as f64),
                MEMORY_BUDGET_BYTES / 1e9
            ),
        ));
    }
    Ok(())
}

/// Which cells run as particles.
#[derive(Debug, Clone, PartialEq)]
pub struct CellKinds {
    /// `true` for a particle cell, per interior cell.
    pub particle: Vec<bool>,
}

impl CellKinds {
    pub fn all(n: usize, particle: bool) -> Self {
        Self {
            particle: vec![particle; n],
        }
    }

    /// Cells whose centre lies in one of the intervals `[a, b]` are particle cells.
    pub fn from_regions(grid: &Grid, regions: &[[f64; 2]]) -> Self {
        Self {
            particle: (0..grid.n)
                .map(|i| {
                    let x = grid.x(i);
                    regions.iter().any(|&[a, b]| x >= a && x <= b)
                })
                .collect(),
        }
    }

    /// Cells of a 2D grid whose centre lies in one of the rectangles
    /// `[x0, x1, y0, y1]` (edges included) are particle cells; row by row.
    pub fn from_rectangles(grid: &crate::two_d::Grid2d, rectangles: &[[f64; 4]]) -> Self {
        let mut particle = Vec::with_capacity(grid.nx * grid.ny);
        for j in 0..grid.ny {
            let y = grid.y(j);
            for i in 0..grid.nx {
                let x = grid.x(i);
                particle.push(
                    rectangles
                        .iter()
                        .any(|&[x0, x1, y0, y1]| x >= x0 && x <= x1 && y >= y0 && y <= y1),
                );
            }
        }
        Self { particle }
    }

    pub fn count(&self) -> usize {
        self.particle.iter().filter(|&&p| p).count()
    }
}

/// Check 2D particle regions against the domain: each rectangle `[x0, x1, y0,
/// y1]` has finite `x0 < x1` and `y0 < y1`, lies inside `x_range x y_range`,
/// and no two overlap (they may share an edge). The message says which.
pub fn check_rectangles(
    what: &str,
    rectangles: &[[f64; 4]],
    x_range: [f64; 2],
    y_range: [f64; 2],
) -> Result<()> {
    let text = |r: &[[f64; 4]]| {
        r.iter()
            .map(|[a, b, c, d]| format!("[{a}, {b}, {c}, {d}]"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    for &[x0, x1, y0, y1] in rectangles {
        let finite = [x0, x1, y0, y1].iter().all(|v| v.is_finite());
        if !(finite && x0 < x1 && y0 < y1) {
            return Err(KfvsError::invalid(
                what,
                text(rectangles),
                format!(
                    "rectangle [{x0}, {x1}, {y0}, {y1}]: each region is [x0, x1, y0, y1] with \
                     finite x0 < x1 and y0 < y1"
                ),
            ));
        }
        if x0 < x_range[0] || x1 > x_range[1] || y0 < y_range[0] || y1 > y_range[1] {
            return Err(KfvsError::invalid(
                what,
                text(rectangles),
                format!(
                    "rectangle [{x0}, {x1}, {y0}, {y1}] lies outside the domain [{}, {}] x [{}, {}]",
                    x_range[0], x_range[1], y_range[0], y_range[1]
                ),
            ));
        }
    }
    for (k, a) in rectangles.iter().enumerate() {
        for b in &rectangles[k + 1..] {
            if a[0] < b[1] && b[0] < a[1] && a[2] < b[3] && b[2] < a[3] {
                return Err(KfvsError::invalid(
                    what,
                    text(rectangles),
                    format!(
                        "rectangles [{}, {}, {}, {}] and [{}, {}, {}, {}] overlap",
                        a[0], a[1], a[2], a[3], b[0], b[1], b[2], b[3]
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// Check a list of particle regions against the domain: each `a < b`, inside the
/// domain, and no two overlapping. The message says which.
pub fn check_regions(what: &str, regions: &[[f64; 2]], domain: [f64; 2]) -> Result<()> {
    let text = |r: &[[f64; 2]]| {
        r.iter()
            .map(|[a, b]| format!("[{a}, {b}]"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    for &[a, b] in regions {
        if !(a.is_finite() && b.is_finite() && a < b) {
            return Err(KfvsError::invalid(
                what,
                text(regions),
                format!("region [{a}, {b}]: each region is [A, B] with finite A < B"),
            ));
        }
        if a < domain[0] || b > domain[1] {
            return Err(KfvsError::invalid(
                what,
                text(regions),
                format!(
                    "region [{a}, {b}] lies outside the domain [{}, {}]",
                    domain[0], domain[1]
                ),
            ));
        }
    }
    let mut sorted = regions.to_vec();
    sorted.sort_by(|x, y| x[0].total_cmp(&y[0]));
    for w in sorted.windows(2) {
        if w[1][0] < w[0][1] {
            return Err(KfvsError::invalid(
                what,
                text(regions),
                format!(
                    "regions [{}, {}] and [{}, {}] overlap",
                    w[0][0], w[0][1], w[1][0], w[1][1]
                ),
            ));
        }
    }
    Ok(())
}

/// What the particle part of a run did, for the summary.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct ParticleStats {
    /// Cells that ran as particles.
    pub particle_cells: usize,
    /// Particles sampled, moved and projected, summed over the steps.
    pub particles_moved: u64,
    /// (cell, step) pairs in which a particle cell received no mass at all
    /// (vacuum): such a cell is kept as exact vacuum, `rho = m = E = 0`, emits
    /// nothing, and is written with `u = p = T = 0`.
    pub empty_cell_events: u64,
    /// Particle cells empty at the end.
    pub empty_cells_final: usize,
    /// Largest distance in cells a particle flew in one step (the reach of the
    /// deposit bins).
    pub reach_cells: usize,
}
