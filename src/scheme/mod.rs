//! The first-order three-point conservative update (one lane kernel).
//!
//! `U_j^{n+1} = U_j^n - dt/dx (G_{j+1/2} - G_{j-1/2})` with the interface flux
//! `G_{j+1/2} = F+(U_j) + F-(U_{j+1})` for a kinetic splitting (KINETIC.md,
//! "three-point update"; Deshpande 1986) or the Godunov flux of the exact Riemann
//! problem between `U_j` and `U_{j+1}` (Toro eq. 6.9 with 6.11).
//!
//! The kernel walks the lane in blocks of [`BLOCK`] cells: it computes the
//! per-cell data (split fluxes, or primitives) of the block and its two
//! neighbours into a stack buffer, then the block's face fluxes, then the new
//! states. Split fluxes are computed once per cell and serve both of its faces.
//! The same pass measures the new state: the largest signal speed (for the next
//! time step) and whether every cell is admissible, so admissibility is checked
//! once per step and never inside a flux. The old and new states are separate
//! buffers, so a failed step leaves the last good state intact and the lane can
//! be cut into chunks that run in parallel with bitwise the same result.

use std::marker::PhantomData;

use rayon::prelude::*;

use crate::flux::{split_flux, Godunov, SplitConstants, SplitFlux, Splitting};
use crate::gas::{Conserved, Gas, Primitive};
use crate::grid::{State, GHOSTS};

/// Cells per block of the lane kernel (the buffers stay in L1).
pub const BLOCK: usize = 256;

/// An interface flux in two parts: what is computed once per cell, and how two
/// neighbouring cells' data make the flux through their common face.
pub trait FaceKernel: Sync {
    type Cell: Copy + Default + Send;
    fn cell(&self, rho: f64, mom: f64, e_total: f64) -> Self::Cell;
    fn face(&self, left: &Self::Cell, right: &Self::Cell) -> Conserved;
}

/// `G = F+(left) + F-(right)` for a kinetic splitting `S`.
pub struct SplitKernel<S> {
    constants: SplitConstants,
    gamma_minus_1: f64,
    _splitting: PhantomData<S>,
}

impl<S: Splitting> SplitKernel<S> {
    pub fn new(gas: Gas) -> Self {
        Self {
            constants: SplitConstants::new(gas),
            gamma_minus_1: gas.gamma - 1.0,
            _splitting: PhantomData,
        }
    }
}

impl<S: Splitting> FaceKernel for SplitKernel<S> {
    type Cell = SplitFlux;

    #[inline(always)]
    fn cell(&self, rho: f64, mom: f64, e_total: f64) -> SplitFlux {
        let inv_rho = 1.0 / rho;
        let u = mom * inv_rho;
        let p = self.gamma_minus_1 * (e_total - 0.5 * mom * u);
        split_flux::<S>(&self.constants, rho, u, p * inv_rho)
    }

    #[inline(always)]
    fn face(&self, left: &SplitFlux, right: &SplitFlux) -> Conserved {
        left.plus + right.minus
    }
}

/// The Godunov flux from the exact Riemann solver.
pub struct GodunovKernel {
    gas: Gas,
}

impl GodunovKernel {
    pub fn new(gas: Gas) -> Self {
        Self { gas }
    }
}

impl FaceKernel for GodunovKernel {
    type Cell = Primitive;

    #[inline(always)]
    fn cell(&self, rho: f64, mom: f64, e_total: f64) -> Primitive {
        self.gas.primitive(&Conserved::new(rho, mom, e_total))
    }

    #[inline(always)]
    fn face(&self, left: &Primitive, right: &Primitive) -> Conserved {
        Godunov::face_flux(self.gas, left, right)
    }
}

/// What a step learnt about the new state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepStats {
    /// `max_j (|u_j| + k sqrt(T_j))` over the new interior cells; infinite if
    /// any cell is not admissible.
    pub max_speed: f64,
    /// Every new cell is finite with `rho > 0` and `p > 0`.
    pub admissible: bool,
}

impl StepStats {
    fn merge(self, o: Self) -> Self {
        Self {
            max_speed: self.max_speed.max(o.max_speed),
            admissible: self.admissible && o.admissible,
        }
    }

    const EMPTY: Self = Self {
        max_speed: 0.0,
        admissible: true,
    };

    fn from_max(max_speed: f64) -> Self {
        Self {
            max_speed,
            admissible: max_speed.is_finite(),
        }
    }
}

/// Constants of the state measurement: `p = (gamma-1)(E - m u/2)`,
/// speed `|u| + k sqrt(p/rho)`.
#[derive(Debug, Clone, Copy)]
pub struct Measure {
    pub gamma_minus_1: f64,
    pub speed_coefficient: f64,
}

impl Measure {
    /// Signal speed of one state, or `+inf` if it is not admissible (not
    /// finite, `rho <= 0` or `p <= 0`). Branch-free, so the update loop vectorizes.
    #[inline(always)]
    pub fn speed(&self, rho: f64, mom: f64, e_total: f64) -> f64 {
        let inv_rho = 1.0 / rho;
        let u = mom * inv_rho;
        let p = self.gamma_minus_1 * (e_total - 0.5 * mom * u);
        let speed = u.abs() + self.speed_coefficient * (p * inv_rho).sqrt();
        let ok = (rho > 0.0) & (p > 0.0) & (speed < f64::INFINITY);
        if ok {
            speed
        } else {
            f64::INFINITY
        }
    }

    /// Measure the interior of a state (for the first time step).
    pub fn state(&self, s: &State) -> StepStats {
        let n = s.n();
        let mut max_speed = 0.0f64;
        for k in GHOSTS..GHOSTS + n {
            max_speed = max_speed.max(self.speed(s.rho[k], s.mom[k], s.e_total[k]));
        }
        StepStats::from_max(max_speed)
    }
}

/// Read-only view of the old state's arrays (ghosts included).
#[derive(Clone, Copy)]
struct OldLane<'a> {
    rho: &'a [f64],
    mom: &'a [f64],
    e_total: &'a [f64],
}

/// The new states of a chunk of cells.
struct NewLane<'a> {
    rho: &'a mut [f64],
    mom: &'a mut [f64],
    e_total: &'a mut [f64],
}

/// Lanes of the max-speed reduction (a multiple of every SIMD width used).
const LANES: usize = 8;

/// Largest of `values`, reduced in `LANES` independent lanes so that it
/// vectorizes (max is exact, so the order does not matter).
#[inline(always)]
fn max_of(values: &[f64]) -> f64 {
    let mut acc = [0.0f64; LANES];
    let chunks = values.chunks_exact(LANES);
    let rest = chunks.remainder();
    for c in chunks {
        for l in 0..LANES {
            acc[l] = if c[l] > acc[l] { c[l] } else { acc[l] };
        }
    }
    let mut m = rest.iter().fold(0.0f64, |m, &v| if v > m { v } else { m });
    for a in acc {
        m = if a > m { a } else { m };
    }
    m
}

/// Advance the cells `first .. first + new.rho.len()` of the lane by one step.
#[inline(always)]
fn advance_chunk_body<K: FaceKernel>(
    kernel: &K,
    measure: &Measure,
    old: OldLane<'_>,
    first: usize,
    dt_dx: f64,
    new: NewLane<'_>,
) -> StepStats {
    let mut cells = [K::Cell::default(); BLOCK + 2];
    let mut face_rho = [0.0f64; BLOCK + 1];
    let mut face_mom = [0.0f64; BLOCK + 1];
    let mut face_e = [0.0f64; BLOCK + 1];
    let mut speeds = [0.0f64; BLOCK];
    let mut max_speed = 0.0f64;
    let len = new.rho.len();
    let mut start = 0;
    while start < len {
        let m = BLOCK.min(len - start);
        // Stored index of the block's left neighbour cell.
        let base = first + start + GHOSTS - 1;
        let (rho, mom, e_total) = (
            &old.rho[base..base + m + 2],
            &old.mom[base..base + m + 2],
            &old.e_total[base..base + m + 2],
        );
        for i in 0..m + 2 {
            cells[i] = kernel.cell(rho[i], mom[i], e_total[i]);
        }
        for i in 0..m + 1 {
            let f = kernel.face(&cells[i], &cells[i + 1]);
            face_rho[i] = f.rho;
            face_mom[i] = f.mom;
            face_e[i] = f.e_total;
        }
        let rho_out = &mut new.rho[start..start + m];
        let mom_out = &mut new.mom[start..start + m];
        let e_out = &mut new.e_total[start..start + m];
        for i in 0..m {
            let r = rho[i + 1] - dt_dx * (face_rho[i + 1] - face_rho[i]);
            let q = mom[i + 1] - dt_dx * (face_mom[i + 1] - face_mom[i]);
            let e = e_total[i + 1] - dt_dx * (face_e[i + 1] - face_e[i]);
            rho_out[i] = r;
            mom_out[i] = q;
            e_out[i] = e;
            speeds[i] = measure.speed(r, q, e);
        }
        max_speed = max_speed.max(max_of(&speeds[..m]));
        start += m;
    }
    StepStats::from_max(max_speed)
}

/// The kernel compiled for wider vector units, chosen at run time. No
/// `mul_add` is used, so every build gives bitwise the results of the portable one.
macro_rules! simd_variant {
    ($name:ident, $features:literal) => {
        /// # Safety
        /// The CPU must support the enabled target features.
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = $features)]
        unsafe fn $name<K: FaceKernel>(
            kernel: &K,
            measure: &Measure,
            old: OldLane<'_>,
            first: usize,
            dt_dx: f64,
            new: NewLane<'_>,
        ) -> StepStats {
            advance_chunk_body(kernel, measure, old, first, dt_dx, new)
        }
    };
}

simd_variant!(advance_chunk_avx512, "avx512f,avx2,fma");
simd_variant!(advance_chunk_avx2, "avx2,fma");

fn advance_chunk<K: FaceKernel>(
    kernel: &K,
    measure: &Measure,
    old: OldLane<'_>,
    first: usize,
    dt_dx: f64,
    new: NewLane<'_>,
) -> StepStats {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::is_x86_feature_detected as has;
        if has!("avx512f") && has!("avx2") && has!("fma") {
            // SAFETY: the features were detected on this CPU.
            return unsafe { advance_chunk_avx512(kernel, measure, old, first, dt_dx, new) };
        }
        if has!("avx2") && has!("fma") {
            // SAFETY: the features were detected on this CPU.
            return unsafe { advance_chunk_avx2(kernel, measure, old, first, dt_dx, new) };
        }
    }
    advance_chunk_body(kernel, measure, old, first, dt_dx, new)
}

/// One step of the three-point scheme from `old` (ghosts filled) into `new`.
/// `threads > 1` cuts the lane into that many chunks run by rayon (in the
/// current pool); the result is bitwise the same for any thread count.
pub fn advance<K: FaceKernel>(
    kernel: &K,
    measure: &Measure,
    old: &State,
    new: &mut State,
    dt_dx: f64,
    threads: usize,
) -> StepStats {
    let n = old.n();
    let lane = OldLane {
        rho: old.rho.as_slice().expect("state arrays are contiguous"),
        mom: old.mom.as_slice().expect("state arrays are contiguous"),
        e_total: old.e_total.as_slice().expect("state arrays are contiguous"),
    };
    let rho_new = &mut new.rho.as_slice_mut().expect("contiguous")[GHOSTS..GHOSTS + n];
    let mom_new = &mut new.mom.as_slice_mut().expect("contiguous")[GHOSTS..GHOSTS + n];
    let e_new = &mut new.e_total.as_slice_mut().expect("contiguous")[GHOSTS..GHOSTS + n];
    if threads <= 1 || n < 4 * BLOCK {
        let new = NewLane {
            rho: rho_new,
            mom: mom_new,
            e_total: e_new,
        };
        return advance_chunk(kernel, measure, lane, 0, dt_dx, new);
    }
    let chunk = n.div_ceil(threads).div_ceil(BLOCK) * BLOCK;
    rho_new
        .par_chunks_mut(chunk)
        .zip(mom_new.par_chunks_mut(chunk))
        .zip(e_new.par_chunks_mut(chunk))
        .enumerate()
        .map(|(c, ((rho, mom), e_total))| {
            let new = NewLane { rho, mom, e_total };
            advance_chunk(kernel, measure, lane, c * chunk, dt_dx, new)
        })
        .reduce(|| StepStats::EMPTY, StepStats::merge)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flux::{Kaniel, Maxwell, SandersPrendergast};

    /// Every compiled variant of the kernel gives the same bits (no FMA
    /// contraction, same operations per cell), on a lane with a shock tube.
    fn same_bits<K: FaceKernel>(kernel: &K, gas: Gas) {
        let n = 3 * BLOCK + 17;
        let cells: Vec<Primitive> = (0..n)
            .map(|i| {
                let x = i as f64 / n as f64;
                if x < 0.4 {
                    Primitive::new(2.0 + x, 0.3, 4.0)
                } else {
                    Primitive::new(1.0, -0.7 * x, 0.5 + x)
                }
            })
            .collect();
        let mut old = State::from_primitive(gas, &cells);
        crate::boundary::Boundaries::both(crate::boundary::Boundary::Transmissive).fill(&mut old);
        let measure = Measure {
            gamma_minus_1: gas.gamma - 1.0,
            speed_coefficient: 3.0,
        };
        let lane = OldLane {
            rho: old.rho.as_slice().unwrap(),
            mom: old.mom.as_slice().unwrap(),
            e_total: old.e_total.as_slice().unwrap(),
        };
        let run = |variant: usize| {
            let mut new = State::zeros(n);
            let nl = NewLane {
                rho: &mut new.rho.as_slice_mut().unwrap()[GHOSTS..GHOSTS + n],
                mom: &mut new.mom.as_slice_mut().unwrap()[GHOSTS..GHOSTS + n],
                e_total: &mut new.e_total.as_slice_mut().unwrap()[GHOSTS..GHOSTS + n],
            };
            let stats = match variant {
                0 => advance_chunk_body(kernel, &measure, lane, 0, 0.1, nl),
                #[cfg(target_arch = "x86_64")]
                1 => unsafe { advance_chunk_avx2(kernel, &measure, lane, 0, 0.1, nl) },
                #[cfg(target_arch = "x86_64")]
                _ => unsafe { advance_chunk_avx512(kernel, &measure, lane, 0, 0.1, nl) },
                #[cfg(not(target_arch = "x86_64"))]
                _ => unreachable!(),
            };
            (new, stats)
        };
        let portable = run(0);
        #[cfg(target_arch = "x86_64")]
        {
            use std::arch::is_x86_feature_detected as has;
            if has!("avx2") && has!("fma") {
                assert_eq!(run(1), portable, "avx2 variant");
            }
            if has!("avx512f") && has!("avx2") && has!("fma") {
                assert_eq!(run(2), portable, "avx512 variant");
            }
        }
    }

    #[test]
    fn every_simd_variant_gives_the_same_bits() {
        let gas = Gas::new(1.4);
        same_bits(&SplitKernel::<Kaniel>::new(gas), gas);
        same_bits(&SplitKernel::<Maxwell>::new(gas), gas);
        same_bits(&SplitKernel::<SandersPrendergast>::new(gas), gas);
        same_bits(&GodunovKernel::new(gas), gas);
    }
}
