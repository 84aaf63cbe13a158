//! What one source cell of a line deposits where, in one step (the plane's
//! kernels are [`super::emit2d`]; [`bin_of`], [`slab_bins`] and [`EmitInfo`]
//! serve both).
//!
//! A source cell `j` writes `2R + 1` bins, one per landing offset
//! `o = -R..R` (landing cell `j + o` on the unfolded line, before boundaries),
//! each holding the mass, momentum and energy (times `dx`) it hands to that cell.
//! The bins of a cell always sum to its content `U_j dx` (to round-off; exactly
//! in expectation without `--conserve`), which is what makes every layout of
//! particle and finite-volume cells conservative.
//!
//! - [`emit_fv`]: the three-point scheme as emission (KINETIC.md): keep
//!   `U dx - dt (F+ - F-)`, give `dt F+` to `j + 1` and `-dt F-` to `j - 1`.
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

use crate::flux::{split_flux, SplitConstants, Splitting};
use crate::particles::sampling::{
    cell_stream, match_coefficients, open_quantile, shifted, PointTables, Sampling,
};
use crate::particles::{ParticleParams, Shape};

/// Constants of one step, shared by every source cell.
#[derive(Clone, Copy)]
pub struct StepContext<'a> {
    /// Bins reach `R` cells each way.
    pub reach: usize,
    pub dx: f64,
    pub dt: f64,
    pub gamma_minus_1: f64,
    pub constants: SplitConstants,
    pub params: ParticleParams,
    pub tables: &'a PointTables,
    /// Step number (0-based), part of every stream's key.
    pub step: u64,
}

/// Per-worker scratch: the velocities of one cell and the bin accumulators.
#[derive(Debug, Clone, Default)]
pub struct Scratch {
    xi: Vec<f64>,
    count: Vec<f64>,
    sum_xi: Vec<f64>,
    sum_xi2: Vec<f64>,
}

impl Scratch {
    pub fn new(ppc: usize) -> Self {
        Self {
            xi: vec![0.0; ppc],
            ..Self::default()
        }
    }

    fn reset_bins(&mut self, width: usize) {
        for v in [&mut self.count, &mut self.sum_xi, &mut self.sum_xi2] {
            v.clear();
            v.resize(width, 0.0);
        }
    }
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

/// `bins[3 b ..]` += `(mass, mom, energy)`.
#[inline(always)]
fn add(bins: &mut [f64], b: usize, mass: f64, mom: f64, energy: f64) {
    bins[3 * b] += mass;
    bins[3 * b + 1] += mom;
    bins[3 * b + 2] += energy;
}

/// A finite-volume source cell (needs `rho > 0`, `p > 0`; checked per step).
#[inline]
pub fn emit_fv<S: Splitting>(ctx: &StepContext<'_>, rho: f64, mom: f64, e: f64, bins: &mut [f64]) {
    let u = mom / rho;
    let t = ctx.gamma_minus_1 * (e - 0.5 * mom * u) / rho;
    let f = split_flux::<S, ()>(&ctx.constants, rho, u, (), t);
    let (dx, dt, r) = (ctx.dx, ctx.dt, ctx.reach);
    add(
        bins,
        r,
        rho * dx - dt * (f.plus.mass - f.minus.mass),
        mom * dx - dt * (f.plus.mom_n - f.minus.mom_n),
        e * dx - dt * (f.plus.energy - f.minus.energy),
    );
    add(
        bins,
        r + 1,
        dt * f.plus.mass,
        dt * f.plus.mom_n,
        dt * f.plus.energy,
    );
    add(
        bins,
        r - 1,
        -dt * f.minus.mass,
        -dt * f.minus.mom_n,
        -dt * f.minus.energy,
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
    ctx: &StepContext<'_>,
    scratch: &mut Scratch,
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
    let mut internal = ctx.constants.internal_per_t * t;
    let dt_dx = ctx.dt / ctx.dx;
    let mass = rho * ctx.dx;
    let p = ctx.params;
    let mut rng = cell_stream(p.seed, ctx.step, cell);
    let mut far = 0usize;

    if !S::BEAMS.is_empty() {
        // Discrete f*: exact weight per beam, positions from the sampler.
        let mut particles = 0u64;
        for &(xi_b, w_b) in S::BEAMS {
            let nb = ((p.ppc as f64 * w_b).round() as usize).max(1);
            let weight = mass * w_b / nb as f64;
            let v = u + a * xi_b;
            let shift = v * dt_dx;
            scratch.reset_bins(width);
            let count = &mut scratch.count;
            let mut land = |pos: f64| match p.shape {
                Shape::Point => count[bin_of(pos + shift, r, &mut far)] += 1.0,
                Shape::Cell => {
                    let (b, right) = slab_bins(shift, r, &mut far);
                    count[b] += 1.0 - right;
                    count[b + 1] += right;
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
                    for &h in &ctx.tables.position[..nb] {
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
            for (b, &c) in count.iter().enumerate() {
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
    let xi: &[f64] = match p.sampling {
        Sampling::Random => {
            for x in scratch.xi[..n].iter_mut() {
                *x = S::inverse_cdf(rng.quantile());
            }
            &scratch.xi[..n]
        }
        Sampling::Halton => {
            let s = rng.unit();
            for (x, &h) in scratch.xi[..n].iter_mut().zip(&tables.velocity) {
                *x = S::inverse_cdf(open_quantile(shifted(h, s)));
            }
            &scratch.xi[..n]
        }
        Sampling::Optimal => &tables.velocity[..n],
    };
    let (mean, scale) = if p.conserve && !tables.velocity_exact {
        let (mean, scale) = match_coefficients(xi);
        if scale == 0.0 {
            // One particle (or no spread): it moves with u and carries the
            // thermal energy T/2 of the normal direction as internal energy.
            internal += 0.5 * t;
        }
        (mean, scale)
    } else {
        (0.0, 1.0)
    };
    let (count, sum_xi, sum_xi2) = {
        scratch.count.clear();
        scratch.count.resize(width, 0.0);
        scratch.sum_xi.clear();
        scratch.sum_xi.resize(width, 0.0);
        scratch.sum_xi2.clear();
        scratch.sum_xi2.resize(width, 0.0);
        (
            &mut scratch.count,
            &mut scratch.sum_xi,
            &mut scratch.sum_xi2,
        )
    };
    let base = u * dt_dx;
    let spread = a * dt_dx;
    let shape = p.shape;
    let mut deposit = |pos: f64, x: f64| {
        let x = (x - mean) * scale;
        match shape {
            Shape::Point => {
                let b = bin_of(pos + base + spread * x, r, &mut far);
                count[b] += 1.0;
                sum_xi[b] += x;
                sum_xi2[b] += x * x;
            }
            Shape::Cell => {
                let (b, right) = slab_bins(base + spread * x, r, &mut far);
                let left = 1.0 - right;
                count[b] += left;
                sum_xi[b] += left * x;
                sum_xi2[b] += left * x * x;
                count[b + 1] += right;
                sum_xi[b + 1] += right * x;
                sum_xi2[b + 1] += right * x * x;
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
            for (&x, &h) in xi.iter().zip(&tables.position) {
                deposit(shifted(h, s), x);
            }
        }
    }
    let w = mass / n as f64;
    for b in 0..width {
        let c = count[b];
        if c > 0.0 {
            let (s1, s2) = (sum_xi[b], sum_xi2[b]);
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
