//! Particle mode in 2D: the kinetic scheme of [`crate::two_d`] written as a
//! particle code, as the 1D particle mode ([`crate::particles`]) does on a line
//! (KINETIC.md, "Particle mode"; Pullin, J. Comput. Phys. 34, 1980).
//!
//! **Particles.** Every step each cell's state `(rho, m_x, m_y, E)` is
//! represented by particles drawn from the product distribution
//! `f*(xi_x) f*(xi_y)`: velocity `(u + a xi_x, v + a xi_y)`, `a = sqrt(T)`,
//! `T = p/rho`, `xi_x` and `xi_y` independent, each from the splitting's 1D
//! `f*` ([`crate::flux::Splitting::inverse_cdf`]; the three deltas give the
//! `3 x 3` beam set `{-sqrt3, 0, sqrt3}^2` with weights `w_a w_b`,
//! `w = (1/6, 2/3, 1/6)`, each beam with its exact weight). The product
//! distribution is what the 2D split fluxes assume: the x flux splits `xi_x`
//! and carries the tangential momentum with the mean `v` and the tangential
//! thermal energy `T/2` inside its internal energy
//! ([`crate::flux::split_flux`]); a particle has a real tangential spread,
//! so it carries the internal energy of the degrees of freedom beyond the two
//! translational ones only:
//!
//! ```text
//! I = T/(gamma - 1) - T        per unit mass
//! ```
//!
//! and the cloud's moments `(1, v_x, v_y, |v|^2/2 + I)` are `(rho, m_x, m_y, E)`
//! (exactly with moment matching, `conserve`, or the beams; in expectation
//! otherwise): `<|v|^2>/2 = (u^2 + v^2)/2 + T` and `T + I = T/(gamma - 1)`.
//!
//! **gamma.** `I >= 0` needs `gamma <= 2` (2 is the monatomic gas of a plane:
//! two translational degrees of freedom, `I = 0`). For `2 < gamma <= 3`, which
//! the finite-volume 2D scheme accepts, the particles would have to carry a
//! negative internal energy. Totals would still be conserved (it is
//! bookkeeping), but the projection would lose its positivity: a cell is a sum
//! of particles, and its pressure `(gamma - 1)(sum m (|v - u_cell|^2/2 + I))`
//! can be negative when it receives few particles of similar velocities (a
//! single beam, say). So 2D particle mode refuses `gamma > 2` with an error
//! that says so.
//!
//! **Step.** Sampling, free flight `x += v_x dt`, `y += v_y dt` and deposit are
//! fused per source cell ([`emit`]): nothing is kept per particle, memory is
//! `O(cells + ppc)`. Boundaries act on the particles ([`step`]): reflective
//! mirrors position and velocity, periodic wraps, a transmissive or inflow
//! side drops what leaves and has `R` layers of ghost source cells outside
//! (the nearest interior state, or the inflow state) that emit particles into
//! the domain, as the 1D transmissive boundary does. `Side::Split` is refused.
//! `shape = point` deposits a particle in the cell it lands in; `shape = cell`
//! makes it a `dx x dy` rectangle whose overlaps with the (up to four) cells it
//! covers get area-weighted shares (bilinear weights).
//!
//! **Time step.** The 2D finite-volume rule ([`crate::two_d::solver`]), so that
//! CFL means the same in both 2D modes: `dt = CFL / max((|u| + k a)/dx + (|v| +
//! k a)/dy)`, `k` the splitting's `XI_MAX`. Particles may cross more than one
//! cell (Maxwell samples reach `|xi| ~ 8.3`): the deposit bins reach `R` cells
//! each way, `R` from `XI_SAMPLE_MAX` as in 1D, and a step in which a particle
//! flew farther is redone with a larger reach (same streams, same particles).
//!
//! **Determinism.** Every source cell draws from its own stream keyed by
//! `(seed, step, i, j)`; source rows are cut into fixed bands of
//! [`step::BAND_ROWS`] rows, each band deposits into its own buffer in a fixed
//! order, and the buffers are summed in band order. Results are bitwise
//! independent of the thread count (tested).
//!
//! **Against the finite-volume scheme.** With the three deltas and
//! `shape = cell` the step is deterministic (no position or velocity is
//! sampled) and equals the unsplit first-order update of
//! [`crate::two_d::scheme`] plus a corner term: a beam's rectangle that moves
//! by `(l_x dx, l_y dy)` leaves the fraction `|l_x l_y|` in the diagonal
//! neighbour, where the unsplit update (which adds the x and y transfers
//! `|l_x|`, `|l_y|` independently) keeps it in the two edge neighbours and the
//! source. So particle = FV + `sum |l_x l_y| (source + diagonal - x edge - y
//! edge)` over beams, to round-off, while no particle crosses more than one
//! cell (tested). The term is `O(dt^2)` (a discrete mixed derivative: the
//! particle step is the corner-transport upwind variant), vanishes for data
//! that vary along one axis only, and cannot be removed without giving up the
//! particles' free flight.

pub mod emit;
pub mod sampling;
pub mod step;

#[cfg(test)]
mod tests;

pub use step::{run_particles2d, run_particles2d_observed};

use crate::boundary::Side;
use crate::error::{KfvsError, Result};
use crate::flux::FluxName;
use crate::gas::Gas;
use crate::particles::{ParticleParams, ParticleStats, Sampling, Shape, MEMORY_BUDGET_BYTES};
use crate::time_loop::{RunParams, RunResult};
use crate::two_d::{Boundaries2d, Grid2d, Primitive2d, State2d};

/// Everything a 2D particle run needs; field names are the config keys
/// (`flux`, `cfl`, `t_end`, `ppc`, `sampling`, `seed`, `conserve`, `shape`,
/// `threads`, `max_steps`). [`ParticleParams2d::from_parts`] builds it from the
/// finite-volume 2D parameters and the 1D particle parameters the config
/// already produces.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParticleParams2d {
    /// A kinetic splitting (kaniel, maxwell, sanders-prendergast).
    pub flux: FluxName,
    pub cfl: f64,
    pub t_end: f64,
    /// No `Side::Split` (refused).
    pub boundaries: Boundaries2d,
    /// Particles per cell and step. The three deltas give beam `(a, b)`
    /// `max(1, round(ppc w_a w_b))` particles (`ppc = 9` gives 12), and with
    /// `shape = cell` a single rectangle carrying the beam's whole weight
    /// (where its particles sit does not matter then), so `ppc` does not change
    /// that result.
    pub ppc: usize,
    pub sampling: Sampling,
    /// Seed of the per-cell streams (`random`, and the shifts of `halton` and `optimal`).
    pub seed: u64,
    /// Moment matching: each cell's `xi_x` and `xi_y` samples are shifted and
    /// scaled to mean 0 and variance 1, so each cell's particles carry its
    /// mass, momentum and energy exactly.
    pub conserve: bool,
    pub shape: Shape,
    /// Threads (1: no rayon at all).
    pub threads: usize,
    /// Stop after this many steps even before `t_end`.
    pub max_steps: Option<usize>,
}

impl ParticleParams2d {
    /// The 2D run parameters (order and limiter are not used: particle mode is
    /// the first-order kinetic scheme) with the particle keys of the 1D mode.
    pub fn from_parts(run: &RunParams<Boundaries2d>, particles: &ParticleParams) -> Self {
        Self {
            flux: run.flux,
            cfl: run.cfl,
            t_end: run.t_end,
            boundaries: run.boundaries,
            ppc: particles.ppc,
            sampling: particles.sampling,
            seed: particles.seed,
            conserve: particles.conserve,
            shape: particles.shape,
            threads: run.threads,
            max_steps: run.max_steps,
        }
    }

    /// Defaults of the 1D particle mode: `ppc` 1000, random, seed 1,
    /// conserving, point particles, one thread.
    pub fn new(flux: FluxName, cfl: f64, t_end: f64, boundaries: Boundaries2d) -> Self {
        Self {
            flux,
            cfl,
            t_end,
            boundaries,
            ppc: crate::particles::DEFAULT_PPC,
            sampling: Sampling::Random,
            seed: crate::particles::DEFAULT_SEED,
            conserve: true,
            shape: Shape::Point,
            threads: 1,
            max_steps: None,
        }
    }
}

/// A finished 2D particle run: the 2D result (last good state, `t`, steps,
/// wall seconds, failure) and the particle counters of the 1D mode.
#[derive(Debug, Clone)]
pub struct ParticleRun2d {
    pub result: RunResult<Grid2d>,
    pub stats: ParticleStats,
}

impl ParticleRun2d {
    /// Primitive state of cell `(i, j)`, exact vacuum (`rho = 0`) as all zeros
    /// rather than NaN.
    pub fn primitive(&self, gas: Gas, i: usize, j: usize) -> Primitive2d {
        let c = self.result.state.get(i, j);
        if c.rho == 0.0 {
            Primitive2d::default()
        } else {
            c.primitive(gas)
        }
    }
}

/// Bytes a 2D particle run needs beyond its two states: per worker two
/// velocity arrays of `ppc` and `(2R + 1)^2` bins of four values; four point
/// tables of `ppc`; and per band of [`step::BAND_ROWS`] source rows a deposit
/// buffer of `(BAND_ROWS + 2R) x (nx + 4R)` cells of four values.
pub fn memory_estimate(nx: usize, ny: usize, ppc: usize, threads: usize, reach: usize) -> f64 {
    let width = (2 * reach + 1) as f64;
    let per_worker = 16.0 * ppc as f64 + 32.0 * width * width;
    let tables = 32.0 * ppc as f64;
    let rows = ny + 4 * reach;
    let bands = rows.div_ceil(step::BAND_ROWS) as f64;
    let band = ((step::BAND_ROWS + 2 * reach) * (nx + 4 * reach)) as f64 * 32.0;
    threads as f64 * per_worker + tables + bands * band
}

/// Check what 2D particle mode supports; every refusal names the value and why.
pub fn validate(gas: Gas, grid: &Grid2d, initial: &State2d, p: &ParticleParams2d) -> Result<()> {
    if !p.flux.is_kinetic() {
        return Err(crate::flux::particle_refusal(p.flux.as_str()));
    }
    if !(gas.gamma > 1.0 && gas.gamma <= 2.0) {
        return Err(KfvsError::invalid(
            "gamma (2D particle mode)",
            gas.gamma,
            "1 < gamma <= 2: a particle of a plane has two translational degrees of freedom, \
             so its remaining internal energy T/(gamma-1) - T is negative for gamma > 2 and \
             the projection could give negative pressures (the finite-volume 2D mode takes \
             gamma up to 3)",
        ));
    }
    if !(p.cfl > 0.0 && p.cfl.is_finite()) {
        return Err(KfvsError::invalid("cfl", p.cfl, "a finite number > 0"));
    }
    if p.t_end.is_nan() || p.t_end < 0.0 {
        return Err(KfvsError::invalid("t_end", p.t_end, ">= 0"));
    }
    if p.threads < 1 || p.threads > 1024 {
        return Err(KfvsError::invalid("threads", p.threads, "1 ... 1024"));
    }
    if grid.nx < 1 || grid.ny < 1 || (initial.nx, initial.ny) != (grid.nx, grid.ny) {
        return Err(KfvsError::invalid(
            "initial state",
            format!("{} x {} cells", initial.nx, initial.ny),
            format!("the grid's {} x {} cells, at least 1 x 1", grid.nx, grid.ny),
        ));
    }
    if p.ppc < 1 {
        return Err(KfvsError::invalid(
            "ppc",
            p.ppc,
            "ppc (particles per cell) must be >= 1",
        ));
    }
    let need = memory_estimate(grid.nx, grid.ny, p.ppc, p.threads, 3);
    if need > MEMORY_BUDGET_BYTES {
        return Err(KfvsError::invalid(
            "ppc",
            p.ppc,
            format!(
                "ppc = {} on {} x {} cells would need {:.1} GB for the particle tables, the \
                 per-thread scratch and the deposit buffers; the budget is {:.1} GB",
                p.ppc,
                grid.nx,
                grid.ny,
                need / 1e9,
                MEMORY_BUDGET_BYTES / 1e9
            ),
        ));
    }
    let b = p.boundaries;
    for (name, side) in [
        ("left", b.left),
        ("right", b.right),
        ("bottom", b.bottom),
        ("top", b.top),
    ] {
        if matches!(side, Side::Split(_)) {
            return Err(KfvsError::invalid(
                format!("{name} boundary (2D particle mode)"),
                "split",
                "transmissive, reflective, periodic or inflow: split sides (a moving switch \
                 point, for the double Mach reflection) are finite-volume only",
            ));
        }
    }
    b.validate()
}
