//! What one 2D source cell deposits where, in one step: sample, fly, bin.
//!
//! A source cell has `(2R + 1)^2` bins, one per landing offset
//! `(o_x, o_y)`, `|o| <= R`. Particle `(xi_x, xi_y)` at position
//! `(p_x, p_y)` (fractions of the cell) lands at offset
//! `(floor(p_x + l_x), floor(p_y + l_y))`, `l_x = (u + a xi_x) dt/dx`,
//! `l_y = (v + a xi_y) dt/dy`; as a `dx x dy` rectangle (`shape = cell`) it
//! covers the four cells from `(floor(l_x), floor(l_y))` with the bilinear
//! area weights `(1 - f_x)(1 - f_y)`, `f_x (1 - f_y)`, `(1 - f_x) f_y`,
//! `f_x f_y`, `f = l - floor(l)`.
//!
//! Bins sum, in the cell's own frame (no cancellation at large `u`), the
//! particles' mass fractions `c`, `S_x = sum c xi_x`, `S_y = sum c xi_y` and
//! `S_2 = sum c (xi_x^2 + xi_y^2)`, and turn them into moments once per bin
//! (`M = rho dx dy`):
//!
//! ```text
//! mass = M c,   m_x = M (u c + a S_x),   m_y = M (v c + a S_y),
//! E    = M ((u^2 + v^2) c / 2 + a (u S_x + v S_y) + T S_2 / 2 + I c)
//! ```
//!
//! which add up to the cell's content (exactly with the beams or moment
//! matching, `sum c = 1`, `S_x = S_y = 0`, `S_2 = 2`). No allocation, no
//! dynamic dispatch: the splitting is a type parameter, the sampling a `match`
//! per cell outside the particle loops, the scratch the caller's.

use crate::equations::FaceFlux;
use crate::flux::{split_flux, Splitting};
use crate::particles::emit::{
    beam_count, bin_of, emit_fv, matching, reset_bins, sample_velocities, slab_bins, EmitInfo,
    Scratch, StepContext,
};
use crate::particles::sampling::{beam_lattice, cell_key, cell_stream, shifted};
use crate::particles::step::Target;
use crate::particles::{Sampling, Shape};
use crate::two_d::grid::{primitive, Conserved2d};

#[inline(always)]
fn add(bin: &mut [f64; 4], c: f64, xi_x: f64, xi_y: f64) {
    bin[0] += c;
    bin[1] += c * xi_x;
    bin[2] += c * xi_y;
    bin[3] += c * (xi_x * xi_x + xi_y * xi_y);
}

/// Deposit one particle of mass fraction `c` and velocity `(xi_x, xi_y)`:
/// a point at `(p_x + l_x, p_y + l_y)` or a rectangle shifted by `(l_x, l_y)`.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn land(
    bins: &mut [[f64; 4]],
    shape: Shape,
    reach: usize,
    far: &mut usize,
    pos: (f64, f64),
    shift: (f64, f64),
    c: f64,
    xi: (f64, f64),
) {
    let width = 2 * reach + 1;
    match shape {
        Shape::Point => {
            let bx = bin_of(pos.0 + shift.0, reach, far);
            let by = bin_of(pos.1 + shift.1, reach, far);
            add(&mut bins[by * width + bx], c, xi.0, xi.1);
        }
        Shape::Cell => {
            let (bx, fx) = slab_bins(shift.0, reach, far);
            let (by, fy) = slab_bins(shift.1, reach, far);
            let (gx, gy) = (1.0 - fx, 1.0 - fy);
            let k = by * width + bx;
            add(&mut bins[k], c * (gx * gy), xi.0, xi.1);
            add(&mut bins[k + 1], c * (fx * gy), xi.0, xi.1);
            add(&mut bins[k + width], c * (gx * fy), xi.0, xi.1);
            add(&mut bins[k + width + 1], c * (fx * fy), xi.0, xi.1);
        }
    }
}

/// Source cell `(i, j)` with content `c` per unit area: sample, fly, bin,
/// and add each bin's moments to `target` at the landing cell. A cell with
/// `rho <= 0` is vacuum and emits nothing. Inlined into the band loop of each
/// compiled variant ([`crate::simd::Variant`]) of [`crate::particles::step`].
#[inline(always)]
pub fn emit_cell<S: Splitting>(
    ctx: &StepContext<'_, 2>,
    scratch: &mut Scratch<2>,
    i: i64,
    j: i64,
    c: Conserved2d,
    target: &mut Target<'_>,
) -> EmitInfo {
    if c.rho <= 0.0 {
        return EmitInfo::default();
    }
    let r = ctx.reach;
    let width = 2 * r + 1;
    let [_, u, v, _, t] = primitive(ctx.gamma_minus_1, c.rho, c.mom_x, c.mom_y, c.e_total);
    // Round-off can leave p a hair below zero in a cold cell: no spread then.
    let t = t.max(0.0);
    let a = t.sqrt();
    let mut internal = ctx.internal_per_t * t;
    let p = ctx.params;
    let mut rng = cell_stream(p.seed, ctx.step, cell_key(i, j));
    let mut far = 0usize;
    reset_bins(&mut scratch.bins, width * width);
    let (shape, sampling) = (p.shape, p.sampling);
    let [dt_dx, dt_dy] = ctx.dt_over_width;
    let (base_x, base_y) = (u * dt_dx, v * dt_dy);
    let (spread_x, spread_y) = (a * dt_dx, a * dt_dy);
    let particles;
    let scale;

    if !S::BEAMS.is_empty() {
        // Discrete f*: each beam (a, b) with its exact weight w_a w_b.
        let bins = &mut scratch.bins;
        let mut count = 0u64;
        for (beam_a, &(xi_a, w_a)) in S::BEAMS.iter().enumerate() {
            for (beam_b, &(xi_b, w_b)) in S::BEAMS.iter().enumerate() {
                let w = w_a * w_b;
                let shift = (base_x + spread_x * xi_a, base_y + spread_y * xi_b);
                if shape == Shape::Cell {
                    // A rectangle lands the same wherever in its cell it starts.
                    land(bins, shape, r, &mut far, (0.0, 0.0), shift, w, (xi_a, xi_b));
                    count += 1;
                    continue;
                }
                let nb = beam_count(p.ppc, w);
                let c_particle = w / nb as f64;
                // A macro rather than a closure: closures are compiled apart
                // from the band loop's target features unless inlined.
                macro_rules! put {
                    ($pos:expr) => {
                        land(
                            bins,
                            shape,
                            r,
                            &mut far,
                            $pos,
                            shift,
                            c_particle,
                            (xi_a, xi_b),
                        )
                    };
                }
                match sampling {
                    Sampling::Random => {
                        for _ in 0..nb {
                            put!(rng.unit_pair());
                        }
                    }
                    Sampling::Halton => {
                        let s = (rng.unit(), rng.unit());
                        let tables = ctx.tables;
                        let [hx, hy] = &tables.beam_position;
                        let halton = hx[..nb].iter().zip(&hy[..nb]);
                        for (&hx, &hy) in halton {
                            put!((shifted(hx, s.0), shifted(hy, s.1)));
                        }
                    }
                    Sampling::Optimal => {
                        let s = (rng.unit(), rng.unit());
                        let k = ctx.beam_multipliers[beam_a * S::BEAMS.len() + beam_b];
                        for p in 0..nb {
                            put!(beam_lattice(p, nb, k, s));
                        }
                    }
                }
                count += nb as u64;
            }
        }
        particles = count;
        scale = c.rho * ctx.volume;
    } else {
        // A density: velocities first (so that they can be moment-matched),
        // then positions, flight and binning in one pass.
        let n = p.ppc;
        let tables = ctx.tables;
        let [xi_x, xi_y] =
            sample_velocities::<S, 2>(sampling, n, &mut rng, &mut scratch.xi, tables);
        let exact = tables.velocity_exact;
        let [(mean_x, scale_x), (mean_y, scale_y)] =
            matching([xi_x, xi_y], p.conserve && !exact, t, &mut internal);
        let bins = &mut scratch.bins;
        macro_rules! put {
            ($pos:expr, $x:expr, $y:expr) => {{
                let xi = (($x - mean_x) * scale_x, ($y - mean_y) * scale_y);
                let shift = (base_x + spread_x * xi.0, base_y + spread_y * xi.1);
                land(bins, shape, r, &mut far, $pos, shift, 1.0, xi);
            }};
        }
        match (sampling, shape) {
            (_, Shape::Cell) => {
                for (&x, &y) in xi_x.iter().zip(xi_y) {
                    put!((0.0, 0.0), x, y);
                }
            }
            (Sampling::Random, Shape::Point) => {
                for (&x, &y) in xi_x.iter().zip(xi_y) {
                    put!(rng.unit_pair(), x, y);
                }
            }
            (Sampling::Halton | Sampling::Optimal, Shape::Point) => {
                let s = (rng.unit(), rng.unit());
                let positions = tables.position[0].iter().zip(&tables.position[1]);
                for ((&x, &y), (&hx, &hy)) in xi_x.iter().zip(xi_y).zip(positions) {
                    put!((shifted(hx, s.0), shifted(hy, s.1)), x, y);
                }
            }
        }
        particles = n as u64;
        scale = c.rho * ctx.volume / n as f64;
    }

    // Moments of each bin, added to the landing cell.
    let q2 = u * u + v * v;
    let stride = target.row_stride as isize;
    for (k, bin) in scratch.bins.iter().enumerate() {
        let [cw, sx, sy, s2] = *bin;
        if cw == 0.0 {
            continue;
        }
        let ox = (k % width) as isize - r as isize;
        let oy = (k / width) as isize - r as isize;
        let at = (target.source as isize + oy * stride + 4 * ox) as usize;
        let out = &mut target.buffer[at..at + 4];
        out[0] += scale * cw;
        out[1] += scale * (u * cw + a * sx);
        out[2] += scale * (v * cw + a * sy);
        out[3] += scale * (0.5 * (q2 * cw + t * s2) + a * (u * sx + v * sy) + internal * cw);
    }
    EmitInfo {
        particles,
        max_offset: far,
    }
}

/// A finite-volume source cell of a hybrid (needs `rho > 0`, `p > 0`; checked
/// per step): the unsplit first-order update of [`crate::two_d::scheme`]
/// written as what the cell emits, [`emit_fv`] with `F±` its split fluxes
/// normal to x and `G±` normal to y ([`split_flux`], the tangential velocity
/// carried): it keeps `U dx dy - dt dy (F+ - F-) - dt dx (G+ - G-)`, gives
/// `dt dy F+` to its right neighbour, `-dt dy F-` to its left one, `dt dx G+`
/// to the one above and `-dt dx G-` to the one below.
// Not inlined: kept out of the particle kernel's band loop, whose code it
// would otherwise enlarge (measured: 6% more instructions for kaniel cells).
#[inline(never)]
pub fn emit_fv2d<S: Splitting>(ctx: &StepContext<'_, 2>, c: Conserved2d, target: &mut Target<'_>) {
    let [_, u, v, _, t] = primitive(ctx.gamma_minus_1, c.rho, c.mom_x, c.mom_y, c.e_total);
    let f = split_flux::<S, f64>(&ctx.constants, c.rho, u, v, t);
    let g = split_flux::<S, f64>(&ctx.constants, c.rho, v, u, t);
    // [mass, m_x, m_y, E] of the x fluxes (normal x) and the y fluxes (normal y).
    let fx = |h: &FaceFlux<f64>| [h.mass, h.mom_n, h.mom_t, h.energy];
    let gy = |h: &FaceFlux<f64>| [h.mass, h.mom_t, h.mom_n, h.energy];
    let fluxes = [[fx(&f.plus), fx(&f.minus)], [gy(&g.plus), gy(&g.minus)]];
    let content = [c.rho, c.mom_x, c.mom_y, c.e_total];
    let stride = [4, target.row_stride];
    emit_fv(ctx, content, fluxes, target.buffer, target.source, stride);
}
