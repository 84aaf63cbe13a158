//! What one source cell deposits where, in one step: what both dimensions
//! share (the step's constants, the scratch, the bins, the velocity sample and
//! its moment matching) and the line's two kernels (the plane's are
//! [`super::emit2d`]).
//!
//! A source cell `j` of a line writes `2R + 1` bins, one per landing offset
//! `o = -R..R` (landing cell `j + o` on the unfolded line, before boundaries),
//! each holding the mass, momentum and energy (times `dx`) it hands to that cell.
//! The bins of a cell always sum to its content `U_j dx` (to round-off; exactly
//! in expectation without `--conserve`), which is what makes every layout of
//! particle and finite-volume cells conservative.
//!
//! - [`emit_fv`] (both dimensions), [`emit_fv_line`]: the three-point scheme
//!   as emission (KINETIC.md): keep `U dx - dt (F+ - F-)`, give `dt F+` to
//!   `j + 1` and `-dt F-` to `j - 1`.
//! - [`emit_particles`]: sample, fly, bin. Particle `i` has velocity
//!   `v = u + a xi_i` (`a = sqrt(T)`) and position `x_j + p_i dx`; it lands at
//!   offset `o = floor(p_i + v dt/dx)`. Bins count particles and sum `xi` and
//!   `xi^2` (in the cell's own frame, so no cancellation at large `u`), and
//!   turn them into moments once per bin:
//!   `mass = w c`, `mom = w (u c + a S1)`,
//!   `energy = w ((u^2 c + 2 u a S1 + T S2)/2 + I c)`, `w = rho dx / N`.
//!
//! No allocation and no dynamic dispatch: the splitting is a type parameter,
//! the sampling a `match` per cell outside the particle loops, and the
//! scratch belongs to the caller.

use crate::equations::FaceFlux;
use crate::flux::{split_flux, SplitConstants, Splitting};
use crate::gas::{Conserved, Gas};
use crate::particles::sampling::{
    cell_stream, match_coefficients, open_quantile, shifted, CellRng, PointTables, Sampling,
};
use crate::particles::step::Target;
use crate::particles::{ParticleParams, Shape};

/// Constants of one step, shared by every source cell of a line (`D = 1`) or
/// a plane (`D = 2`).
#[derive(Clone, Copy)]
pub struct StepContext<'a, const D: usize> {
    /// Bins reach `R` cells each way in each direction.
    pub reach: usize,
    /// `dt / h` per direction, `h` the cell's width along it.
    pub dt_over_width: [f64; D],
    /// Volume of a cell (`dx`, `dx dy`): content per unit state.
    pub volume: f64,
    /// `dt` times the size of the faces normal to each direction (`dt` on a
    /// line; `dt dy`, `dt dx` in a plane): a finite-volume cell's transfers.
    pub dt_face: [f64; D],
    pub gamma_minus_1: f64,
    /// `I / T = 1/(gamma - 1) - D/2`: the internal energy per unit mass and
    /// temperature of the degrees of freedom beyond a particle's `D`
    /// translational ones.
    pub internal_per_t: f64,
    pub constants: SplitConstants,
    pub params: ParticleParams,
    pub tables: &'a PointTables<D>,
    /// Lattice multipliers of the beams' particle counts (`optimal` in a plane).
    pub beam_multipliers: &'a [usize],
    /// Step number (0-based), part of every stream's key.
    pub step: u64,
}

impl<'a, const D: usize> StepContext<'a, D> {
    /// The constants of a step of `dt` on cells `width` wide per direction.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        reach: usize,
        dt: f64,
        width: [f64; D],
        gas: Gas,
        params: ParticleParams,
        tables: &'a PointTables<D>,
        beam_multipliers: &'a [usize],
        step: u64,
    ) -> Self {
        let gamma_minus_1 = gas.gamma - 1.0;
        Self {
            reach,
            dt_over_width: width.map(|h| dt / h),
            volume: width.iter().product(),
            dt_face: std::array::from_fn(|d| {
                (0..D).filter(|&e| e != d).fold(dt, |f, e| f * width[e])
            }),
            gamma_minus_1,
            internal_per_t: 1.0 / gamma_minus_1 - D as f64 / 2.0,
            constants: SplitConstants::new(gas),
            params,
            tables,
            beam_multipliers,
            step,
        }
    }
}

/// Per-worker scratch: the velocities of one cell, one array per direction,
/// and its bins.
#[derive(Debug, Clone)]
pub struct Scratch<const D: usize> {
    pub(crate) xi: [Vec<f64>; D],
    /// Per bin: mass fraction `c`, `S_x = sum c xi_x`, `S_y = sum c xi_y`
    /// (0 on a line) and `S_2 = sum c |xi|^2`.
    pub(crate) bins: Vec<[f64; 4]>,
}

impl<const D: usize> Scratch<D> {
    pub fn new(ppc: usize) -> Self {
        Self {
            xi: std::array::from_fn(|_| vec![0.0; ppc]),
            bins: Vec::new(),
        }
    }
}

/// `bins` emptied to `width` zero bins.
#[inline(always)]
pub(crate) fn reset_bins(bins: &mut Vec<[f64; 4]>, width: usize) -> &mut [[f64; 4]] {
    bins.clear();
    bins.resize(width, [0.0; 4]);
    bins
}

/// What a source cell reports: particles it moved, the farthest offset reached.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EmitInfo {
    pub particles: u64,
    pub max_offset: usize,
}

impl EmitInfo {
    pub fn merge(self, o: Self) -> Self {
        Self {
            particles: self.particles + o.particles,
            max_offset: self.max_offset.max(o.max_offset),
        }
    }
}

/// Particles of a beam of weight `w` for `ppc` per cell: `max(1, round(ppc w))`.
#[inline(always)]
pub fn beam_count(ppc: usize, w: f64) -> usize {
    ((ppc as f64 * w).round() as usize).max(1)
}

/// The velocities `xi` of a density's `n` particles, one slice per
/// direction, from the splitting's `f*` through its inverse distribution
/// function (`xi = F*^-1(q)`): `random` quantiles from the cell's stream
/// (a particle's directions in turn), `halton` the tables' quantiles with one
/// Cranley–Patterson shift per direction, `optimal` the tables themselves.
/// (Loops rather than array closures here and in [`matching`]: a closure is
/// compiled apart from the band loop's target features unless inlined.)
#[inline(always)]
pub fn sample_velocities<'s, S: Splitting, const D: usize>(
    sampling: Sampling,
    n: usize,
    rng: &mut CellRng,
    xi: &'s mut [Vec<f64>; D],
    tables: &'s PointTables<D>,
) -> [&'s [f64]; D] {
    let mut out: [&[f64]; D] = [&[]; D];
    match sampling {
        // Written per dimension: the zipped loop of the plane is what the
        // compiler keeps tight (a loop over the directions inside is not).
        Sampling::Random => match xi.as_mut_slice() {
            [x] => {
                for x in x[..n].iter_mut() {
                    *x = S::inverse_cdf(rng.quantile());
                }
            }
            [x, y] => {
                for (x, y) in x[..n].iter_mut().zip(&mut y[..n]) {
                    *x = S::inverse_cdf(rng.quantile());
                    *y = S::inverse_cdf(rng.quantile());
                }
            }
            _ => unimplemented!("particles on a line or in a plane"),
        },
        Sampling::Halton => {
            let mut shift = [0.0; D];
            for s in &mut shift {
                *s = rng.unit();
            }
            for ((x, h), s) in xi.iter_mut().zip(&tables.velocity).zip(shift) {
                for (x, &h) in x[..n].iter_mut().zip(h) {
                    *x = S::inverse_cdf(open_quantile(shifted(h, s)));
                }
            }
        }
        Sampling::Optimal => {}
    }
    let source = if sampling == Sampling::Optimal {
        &tables.velocity
    } else {
        &*xi
    };
    for (o, x) in out.iter_mut().zip(source) {
        *o = &x[..n];
    }
    out
}

/// Moment matching (`conserve`): per direction the mean and scale `1/std`
/// ([`match_coefficients`]) that map the sample to mean 0 and variance 1,
/// `(0, 1)` when `on` is false. A direction without spread (one particle)
/// moves with the mean and carries its thermal energy `T/2` as internal
/// energy, added to `internal`.
#[inline(always)]
pub fn matching<const D: usize>(
    xi: [&[f64]; D],
    on: bool,
    t: f64,
    internal: &mut f64,
) -> [(f64, f64); D] {
    let mut coefficients = [(0.0, 1.0); D];
    if on {
        for (m, x) in coefficients.iter_mut().zip(xi) {
            *m = match_coefficients(x);
            if m.1 == 0.0 {
                *internal += 0.5 * t;
            }
        }
    }
    coefficients
}

/// `bins[3 b ..]` += `(mass, mom, energy)`.
#[inline(always)]
fn add(bins: &mut [f64], b: usize, mass: f64, mom: f64, energy: f64) {
    bins[3 * b] += mass;
    bins[3 * b + 1] += mom;
    bins[3 * b + 2] += energy;
}

/// A finite-volume source cell as emission (KINETIC.md), in `D` directions:
/// with `F+_d`, `F-_d` its split fluxes normal to direction `d` (as
/// `[mass, momentum.., energy]`), `V` its volume and `A_d` the size of its
/// faces normal to `d`, it keeps `U V - sum_d dt A_d (F+_d - F-_d)`, gives
/// `dt A_d F+_d` to its neighbour above along `d` and `-dt A_d F-_d` to the one
/// below, whatever their kind. The parts sum to its content, so every layout
/// of kinds conserves the totals. `buffer[source + k]` is the cell's value
/// `k`, its neighbours along `d` are `stride[d]` values away.
#[inline(always)]
pub fn emit_fv<const D: usize, const N: usize>(
    ctx: &StepContext<'_, D>,
    content: [f64; N],
    fluxes: [[[f64; N]; 2]; D],
    buffer: &mut [f64],
    source: usize,
    stride: [usize; D],
) {
    for k in 0..N {
        let mut kept = content[k] * ctx.volume;
        for ([plus, minus], dt_face) in fluxes.iter().zip(ctx.dt_face) {
            kept -= dt_face * (plus[k] - minus[k]);
        }
        buffer[source + k] += kept;
        for (([plus, minus], dt_face), stride) in fluxes.iter().zip(ctx.dt_face).zip(stride) {
            buffer[source + stride + k] += dt_face * plus[k];
            buffer[source - stride + k] -= dt_face * minus[k];
        }
    }
}

/// A finite-volume source cell of a line (needs `rho > 0`, `p > 0`; checked
/// per step): the three-point scheme, [`emit_fv`] with the split fluxes
/// ([`split_flux`]) of its state.
#[inline]
pub fn emit_fv_line<S: Splitting>(ctx: &StepContext<'_, 1>, c: Conserved, target: &mut Target<'_>) {
    let (rho, mom, e) = (c.rho, c.mom, c.e_total);
    let u = mom / rho;
    let t = ctx.gamma_minus_1 * (e - 0.5 * mom * u) / rho;
    let f = split_flux::<S, ()>(&ctx.constants, rho, u, (), t);
    let moments = |h: &FaceFlux<()>| [h.mass, h.mom_n, h.energy];
    let fluxes = [[moments(&f.plus), moments(&f.minus)]];
    emit_fv(
        ctx,
        [rho, mom, e],
        fluxes,
        target.buffer,
        target.source,
        [3],
    );
}

/// Bin of a landing position `y` (in cells from the source cell's left face):
/// `floor(y) + R`, clamped into the bins; `far` records `|floor(y)|`.
#[inline(always)]
pub fn bin_of(y: f64, reach: usize, far: &mut usize) -> usize {
    let o = y.floor() as i64;
    *far = (*far).max(o.unsigned_abs() as usize);
    (o + reach as i64).clamp(0, 2 * reach as i64) as usize
}

/// A particle spread over its cell width, shifted by `shift` cells, covers
/// `[shift, shift + 1)`: it gives `1 - frac(shift)` to bin `floor(shift) + R`
/// and `frac(shift)` to the next. Returns the first bin and the fraction in the
/// next; `far` records the farthest offset touched.
#[inline(always)]
pub fn slab_bins(shift: f64, reach: usize, far: &mut usize) -> (usize, f64) {
    let o = shift.floor();
    let right = shift - o;
    let o = o as i64;
    *far = (*far)
        .max(o.unsigned_abs() as usize)
        .max((o + 1).unsigned_abs() as usize);
    let b = (o + reach as i64).clamp(0, 2 * reach as i64 - 1) as usize;
    (b, right)
}

/// A particle source cell `cell` (ghosts negative or `>= n`) with content
/// `(rho, mom, e)` per unit length. A cell with `rho <= 0` is vacuum and
/// emits nothing.
pub fn emit_particles<S: Splitting>(
    ctx: &StepContext<'_, 1>,
    scratch: &mut Scratch<1>,
    cell: i64,
    rho: f64,
    mom: f64,
    e: f64,
    bins: &mut [f64],
) -> EmitInfo {
    if rho <= 0.0 {
        return EmitInfo::default();
    }
    let r = ctx.reach;
    let width = 2 * r + 1;
    let u = mom / rho;
    // Round-off can leave p a hair below zero in a cold cell: no spread then.
    let t = (ctx.gamma_minus_1 * (e - 0.5 * mom * u) / rho).max(0.0);
    let a = t.sqrt();
    let mut internal = ctx.internal_per_t * t;
    let dt_dx = ctx.dt_over_width[0];
    let mass = rho * ctx.volume;
    let p = ctx.params;
    let mut rng = cell_stream(p.seed, ctx.step, cell);
    let mut far = 0usize;

    if !S::BEAMS.is_empty() {
        // Discrete f*: exact weight per beam, positions from the sampler.
        let mut particles = 0u64;
        for &(xi_b, w_b) in S::BEAMS {
            let nb = beam_count(p.ppc, w_b);
            let weight = mass * w_b / nb as f64;
            let v = u + a * xi_b;
            let shift = v * dt_dx;
            let count = reset_bins(&mut scratch.bins, width);
            let mut land = |pos: f64| match p.shape {
                Shape::Point => count[bin_of(pos + shift, r, &mut far)][0] += 1.0,
                Shape::Cell => {
                    let (b, right) = slab_bins(shift, r, &mut far);
                    count[b][0] += 1.0 - right;
                    count[b + 1][0] += right;
                }
            };
            match p.sampling {
                Sampling::Random => {
                    for _ in 0..nb {
                        land(rng.unit());
                    }
                }
                Sampling::Halton => {
                    let s = rng.unit();
                    for &h in &ctx.tables.beam_position[0][..nb] {
                        land(shifted(h, s));
                    }
                }
                Sampling::Optimal => {
                    // Stratified: one particle per 1/nb of the cell, one shift.
                    let s = rng.unit();
                    let inv = 1.0 / nb as f64;
                    for i in 0..nb {
                        land((i as f64 + s) * inv);
                    }
                }
            }
            let e_particle = 0.5 * v * v + internal;
            for (b, &[c, ..]) in count.iter().enumerate() {
                if c > 0.0 {
                    let m = weight * c;
                    add(bins, b, m, m * v, m * e_particle);
                }
            }
            particles += nb as u64;
        }
        return EmitInfo {
            particles,
            max_offset: far,
        };
    }

    // A density: velocities first (so that they can be moment-matched), then
    // positions, flight and binning in one pass.
    let n = p.ppc;
    let tables = ctx.tables;
    let [xi] = sample_velocities::<S, 1>(p.sampling, n, &mut rng, &mut scratch.xi, tables);
    let [(mean, scale)] = matching([xi], p.conserve && !tables.velocity_exact, t, &mut internal);
    let sums = reset_bins(&mut scratch.bins, width);
    let base = u * dt_dx;
    let spread = a * dt_dx;
    let shape = p.shape;
    let mut deposit = |pos: f64, x: f64| {
        let x = (x - mean) * scale;
        match shape {
            Shape::Point => {
                let bin = &mut sums[bin_of(pos + base + spread * x, r, &mut far)];
                bin[0] += 1.0;
                bin[1] += x;
                bin[3] += x * x;
            }
            Shape::Cell => {
                let (b, right) = slab_bins(base + spread * x, r, &mut far);
                let left = 1.0 - right;
                for (bin, f) in [(b, left), (b + 1, right)] {
                    let bin = &mut sums[bin];
                    bin[0] += f;
                    bin[1] += f * x;
                    bin[3] += f * x * x;
                }
            }
        }
    };
    match p.sampling {
        Sampling::Random => {
            for &x in xi {
                deposit(rng.unit(), x);
            }
        }
        Sampling::Halton | Sampling::Optimal => {
            let s = rng.unit();
            for (&x, &h) in xi.iter().zip(&tables.position[0]) {
                deposit(shifted(h, s), x);
            }
        }
    }
    let w = mass / n as f64;
    for (b, &[c, s1, _, s2]) in sums.iter().enumerate() {
        if c > 0.0 {
            add(
                bins,
                b,
                w * c,
                w * (u * c + a * s1),
                w * (0.5 * (u * u * c + 2.0 * u * a * s1 + t * s2) + internal * c),
            );
        }
    }
    EmitInfo {
        particles: n as u64,
        max_offset: far,
    }
}
