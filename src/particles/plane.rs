//! The plane (2D): particle mode of [`crate::two_d`]'s cells, and its hybrid
//! with the first-order finite-volume scheme (KINETIC.md, "Particle mode";
//! Pullin, J. Comput. Phys. 34, 1980).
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
//! ([`crate::flux::split_flux_2d`]); a particle has a real tangential spread,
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
//! fused per source cell ([`super::emit2d`]): nothing is kept per particle, memory is
//! `O(cells + ppc)`. Boundaries act on the particles ([`super::step`]): reflective
//! mirrors position and velocity, periodic wraps, a transmissive or inflow
//! side drops what leaves and has `R` layers of ghost source cells outside
//! (the nearest interior state, or the inflow state) that emit particles into
//! the domain, as the 1D transmissive boundary does. `Side::Split` is refused.
//! `shape = point` deposits a particle in the cell it lands in; `shape = cell`
//! makes it a `dx x dy` rectangle whose overlaps with the (up to four) cells it
//! covers get area-weighted shares (bilinear weights).
//!
//! **Hybrid.** With [`CellKinds`] from rectangles (the scene key
//! `particle_regions`), the other cells run the first-order finite-volume
//! scheme as emission ([`super::emit2d::emit_fv2d`]): every cell, of either
//! kind, hands all its content to the cells it reaches, as on a line
//! ([`super`], "Hybrid"), so the totals are conserved to round-off for any
//! layout, and a layout without particle cells is the unsplit first-order
//! update to round-off (tested). A ghost source has the kind of the nearest
//! interior cell. A finite-volume cell needs `rho > 0` and `p > 0`.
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
//! `BAND_ROWS` = 8 rows, each band deposits into its own buffer in a fixed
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

use crate::error::{KfvsError, Result};
use crate::flux::{particle_refusal, FluxName, FluxVisitor, InterfaceFlux, Splitting};
use crate::gas::Gas;
use crate::particles::emit::{beam_count, EmitInfo, Scratch, StepContext};
use crate::particles::emit2d::{emit_cell, emit_fv2d};
use crate::particles::sampling::{lattice_multiplier, PointTables};
use crate::particles::step::{self, Edge, Frame, Measured, Space, Target};
use crate::particles::{
    check_ppc_budget, CellKinds, ParticleParams, ParticleRun2d, Sampling, Shape,
};
use crate::simd::Variant;
use crate::time_loop::{Hooks, Mesh, NonPhysical, RunParams};
use crate::two_d::grid::{primitive, Conserved2d};
use crate::two_d::{Boundaries2d, Grid2d, Primitive2d, State2d};

/// Source rows per band (the parallel task, and the unit of the fixed
/// summation order).
pub const BAND_ROWS: usize = 8;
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
/// tables of `ppc`; and per band of `BAND_ROWS` source rows a deposit
/// buffer of `(BAND_ROWS + 2R) x (nx + 4R)` cells of four values.
pub fn memory_estimate(nx: usize, ny: usize, ppc: usize, threads: usize, reach: usize) -> f64 {
    let width = (2 * reach + 1) as f64;
    let per_worker = 16.0 * ppc as f64 + 32.0 * width * width;
    let tables = 32.0 * ppc as f64;
    let rows = ny + 4 * reach;
    let bands = rows.div_ceil(BAND_ROWS) as f64;
    let band = ((BAND_ROWS + 2 * reach) * (nx + 4 * reach)) as f64 * 32.0;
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
    crate::two_d::solver::check_run(p.cfl, p.t_end, p.threads, grid, initial)?;
    let need = memory_estimate(grid.nx, grid.ny, p.ppc, p.threads, 3);
    let cells = format!(" on {} x {} cells", grid.nx, grid.ny);
    let parts = "the particle tables, the per-thread scratch and the deposit buffers";
    check_ppc_budget("ppc", p.ppc, need, &cells, parts)?;
    edges(gas, p.boundaries)?;
    p.boundaries.validate()
}

/// The sides as the particles see them, `([left, right], [bottom, top])`;
/// a split side is refused.
fn edges(gas: Gas, b: Boundaries2d) -> Result<[[Edge<Conserved2d>; 2]; 2]> {
    let edge = |name, side| Edge::of(name, side, |w| Conserved2d::of(gas, w));
    Ok([
        [edge("left", b.left)?, edge("right", b.right)?],
        [edge("bottom", b.bottom)?, edge("top", b.top)?],
    ])
}

/// Run `params.flux` in 2D particle mode from `initial` until `t_end` (or
/// `max_steps`), on `params.threads` threads. Bad parameters are errors
/// ([`validate`]); a bad state during the run stops it with a [`crate::time_loop::NonPhysical`]
/// and the last good state.
pub fn run_particles2d(
    gas: Gas,
    grid: Grid2d,
    initial: State2d,
    params: &ParticleParams2d,
) -> Result<ParticleRun2d> {
    let kinds = CellKinds::all(grid.nx * grid.ny, true);
    let hooks = Hooks::none();
    run_variant(gas, grid, initial, params, &kinds, Variant::detect(), hooks)
}

/// [`run_particles2d`] with the cells of `kinds` as particles and the others
/// as the first-order finite-volume scheme (the hybrid), with the snapshots,
/// observer and resumed state of `hooks` ([`crate::time_loop`]).
pub fn run_particles2d_observed(
    gas: Gas,
    grid: Grid2d,
    initial: State2d,
    params: &ParticleParams2d,
    kinds: &CellKinds,
    hooks: Hooks<'_, State2d>,
) -> Result<ParticleRun2d> {
    run_variant(gas, grid, initial, params, kinds, Variant::detect(), hooks)
}

/// [`run_particles2d_observed`] with a given compiled variant (the tests
/// compare them).
pub fn run_variant(
    gas: Gas,
    grid: Grid2d,
    initial: State2d,
    params: &ParticleParams2d,
    kinds: &CellKinds,
    variant: Variant,
    hooks: Hooks<'_, State2d>,
) -> Result<ParticleRun2d> {
    validate(gas, &grid, &initial, params)?;
    if kinds.particle.len() != grid.nx * grid.ny {
        return Err(KfvsError::invalid(
            "cell kinds",
            format!("{} cells", kinds.particle.len()),
            format!("one per cell of the {} x {} grid", grid.nx, grid.ny),
        ));
    }
    let [cols, rows] = edges(gas, params.boundaries)?;
    struct Particles<'a, 'o> {
        gas: Gas,
        grid: Grid2d,
        initial: State2d,
        params: &'a ParticleParams2d,
        kinds: &'a CellKinds,
        edges: [[Edge<Conserved2d>; 2]; 2],
        variant: Variant,
        hooks: Hooks<'o, State2d>,
    }
    impl FluxVisitor for Particles<'_, '_> {
        type Output = Result<ParticleRun2d>;
        fn splitting<S: Splitting>(self) -> Self::Output {
            let Particles {
                gas,
                grid,
                params: p,
                edges: [cols, rows],
                ..
            } = self;
            let plane = Plane::new::<S>(gas, grid, p, self.kinds, cols, rows);
            let run = RunParams {
                threads: p.threads,
                max_steps: p.max_steps,
                ..RunParams::new(p.flux, p.cfl, p.t_end, ())
            };
            let (mut result, stats) =
                step::run::<S, _, _>(&plane, self.initial, &run, self.hooks, self.variant)?;
            // A bad initial state is an error in 2D, as in the finite-volume runs.
            if let Some(NonPhysical {
                step: 0,
                cell: [i, j],
                ..
            }) = result.failure
            {
                return Err(KfvsError::invalid(
                    "initial state",
                    format!(
                        "{:?} at cell ({i}, {j})",
                        result.state.get(i, j).primitive(gas)
                    ),
                    "finite with rho > 0 and p >= 0 everywhere (or exact vacuum)",
                ));
            }
            // The ghosts, which the particle step does not read, for the result.
            p.boundaries.fill(gas, &grid, result.t, &mut result.state);
            Ok(ParticleRun2d { result, stats })
        }
        fn interface<F: InterfaceFlux>(self) -> Self::Output {
            Err(particle_refusal(F::NAME))
        }
    }
    crate::time_loop::with_threads(params.threads, move || {
        params.flux.visit(Particles {
            gas,
            grid,
            initial,
            params,
            kinds,
            edges: [cols, rows],
            variant,
            hooks,
        })
    })
}

/// A plane of cells as [`Space`] sees it.
struct Plane<'a> {
    gas: Gas,
    grid: Grid2d,
    params: &'a ParticleParams2d,
    frame: Frame<'a, Conserved2d>,
    tables: PointTables<2>,
    beam_multipliers: Vec<usize>,
    gamma_minus_1: f64,
    /// The splitting's `XI_MAX`.
    k: f64,
}

impl<'a> Plane<'a> {
    fn new<S: Splitting>(
        gas: Gas,
        grid: Grid2d,
        p: &'a ParticleParams2d,
        kinds: &'a CellKinds,
        cols: [Edge<Conserved2d>; 2],
        rows: [Edge<Conserved2d>; 2],
    ) -> Self {
        let beams = !S::BEAMS.is_empty();
        Self {
            gas,
            grid,
            params: p,
            frame: Frame {
                cols: grid.nx,
                rows: grid.ny,
                col_edges: cols,
                row_edges: rows,
                kinds,
                volume: grid.dx * grid.dy,
            },
            tables: PointTables::new(p.sampling, p.ppc, p.conserve, beams, S::inverse_cdf),
            beam_multipliers: S::BEAMS
                .iter()
                .flat_map(|&(_, w_a)| S::BEAMS.iter().map(move |&(_, w_b)| w_a * w_b))
                .map(|w| lattice_multiplier(beam_count(p.ppc, w)))
                .collect(),
            gamma_minus_1: gas.gamma - 1.0,
            k: S::XI_MAX,
        }
    }
}

impl Space for Plane<'_> {
    type Moments = [f64; 4];
    type Cell = Conserved2d;
    type State = State2d;
    type Mesh = Grid2d;
    type Scratch = Scratch<2>;
    type Context<'c>
        = StepContext<'c, 2>
    where
        Self: 'c;
    const N: usize = 4;
    const BAND_ROWS: usize = BAND_ROWS;
    const DESCENDING: bool = false;
    const ACROSS: bool = true;

    fn frame(&self) -> &Frame<'_, Conserved2d> {
        &self.frame
    }
    fn mesh(&self) -> Grid2d {
        self.grid
    }
    fn gas(&self) -> Gas {
        self.gas
    }
    fn scratch(&self) -> Scratch<2> {
        Scratch::new(self.params.ppc)
    }
    #[inline]
    fn cell(state: &State2d, i: usize, j: usize) -> Conserved2d {
        state.get(i, j)
    }
    #[inline]
    fn store(state: &mut State2d, i: usize, j: usize, g: &[f64; 4], area: f64) {
        state.set(
            i,
            j,
            Conserved2d {
                rho: g[0] / area,
                mom_x: g[1] / area,
                mom_y: g[2] / area,
                e_total: g[3] / area,
            },
        );
    }

    /// The finite-volume 2D rate `(|u| + k sqrt(T))/dx + (|v| + k sqrt(T))/dy`
    /// ([`crate::two_d::scheme::Measure2d::rate`], the same expression, so the
    /// same bits on the same state) over the cells that are not vacuum. A
    /// particle cell is a sum of particles: `rho > 0` and `p >= 0` up to the
    /// round-off of `E - |m|^2/(2 rho)` (a cold beam has `p = 0`), or exact
    /// vacuum `rho = 0`; a finite-volume cell needs `rho > 0` and `p > 0`.
    fn measure(&self, s: &State2d) -> Measured {
        let mut m = Measured {
            rate: 0.0,
            bad_cell: None,
            empty: 0,
        };
        let (inv_dx, inv_dy) = (1.0 / self.grid.dx, 1.0 / self.grid.dy);
        for j in 0..s.ny {
            for i in 0..s.nx {
                let c = s.get(i, j);
                let particle = self.frame.kinds.particle[j * s.nx + i];
                let finite = c.rho.is_finite()
                    && c.mom_x.is_finite()
                    && c.mom_y.is_finite()
                    && c.e_total.is_finite();
                let vacuum = c.rho == 0.0 && c.mom_x == 0.0 && c.mom_y == 0.0 && c.e_total == 0.0;
                if particle && finite && vacuum {
                    m.empty += 1;
                    continue;
                }
                let [_, u, v, p, t] =
                    primitive(self.gamma_minus_1, c.rho, c.mom_x, c.mom_y, c.e_total);
                let ok = if particle {
                    finite && c.rho > 0.0 && p >= -1e-12 * c.e_total.abs()
                } else {
                    finite && c.rho > 0.0 && p > 0.0
                };
                if !ok {
                    m.bad_cell.get_or_insert(j * s.nx + i);
                    continue;
                }
                let ka = self.k * t.max(0.0).sqrt();
                let rate = (u.abs() + ka) * inv_dx + (v.abs() + ka) * inv_dy;
                if rate > m.rate {
                    m.rate = rate;
                }
            }
        }
        m
    }

    fn dt(&self, cfl: f64, rate: f64) -> f64 {
        cfl / rate
    }

    fn context(&self, reach: usize, dt: f64, step: u64) -> StepContext<'_, 2> {
        let (grid, p) = (&self.grid, self.params);
        let particles = ParticleParams {
            ppc: p.ppc,
            sampling: p.sampling,
            seed: p.seed,
            conserve: p.conserve,
            shape: p.shape,
        };
        let (tables, beams) = (&self.tables, &self.beam_multipliers);
        StepContext::new(
            reach,
            dt,
            [grid.dx, grid.dy],
            self.gas,
            particles,
            tables,
            beams,
            step,
        )
    }

    #[inline(always)]
    fn emit<S: Splitting>(
        ctx: &StepContext<'_, 2>,
        scratch: &mut Scratch<2>,
        i: i64,
        j: i64,
        c: Conserved2d,
        particle: bool,
        target: &mut Target<'_>,
    ) -> EmitInfo {
        if particle {
            emit_cell::<S>(ctx, scratch, i, j, c, target)
        } else {
            emit_fv2d::<S>(ctx, c, target);
            EmitInfo::default()
        }
    }

    fn failure(&self, s: &State2d, cell: usize, step: usize, t: f64) -> NonPhysical<Grid2d> {
        let (i, j) = (cell % s.nx, cell / s.nx);
        self.grid.non_physical(self.gas, s, [i, j], step, t)
    }
}
