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
        let u = mom / rho;
        let p = self.gamma_minus_1 * (e_total - 0.5 * mom * u);
        split_flux::<S>(&self.constants, rho, u, p)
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
    /// `max_j (|u_j| + k sqrt(T_j))` over the new interior cells.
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
}

/// Constants of the state measurement: `p = (gamma-1)(E - m u/2)`,
/// speed `|u| + k sqrt(p/rho)`.
#[derive(Debug, Clone, Copy)]
pub struct Measure {
    pub gamma_minus_1: f64,
    pub speed_coefficient: f64,
}

impl Measure {
    /// Signal speed of one state, and whether it is admissible.
    #[inline(always)]
    pub fn speed(&self, rho: f64, mom: f64, e_total: f64) -> (f64, bool) {
        let u = mom / rho;
        let p = self.gamma_minus_1 * (e_total - 0.5 * mom * u);
        let speed = u.abs() + self.speed_coefficient * (p / rho).sqrt();
        (speed, rho > 0.0 && p > 0.0 && speed.is_finite())
    }

    /// Measure the interior of a state (for the first time step).
    pub fn state(&self, s: &State) -> StepStats {
        let n = s.n();
        let mut stats = StepStats::EMPTY;
        for k in GHOSTS..GHOSTS + n {
            let (speed, ok) = self.speed(s.rho[k], s.mom[k], s.e_total[k]);
            stats.max_speed = stats.max_speed.max(speed);
            stats.admissible &= ok;
        }
        stats
    }
}

/// Read-only view of the old state's arrays (ghosts included).
#[derive(Clone, Copy)]
struct OldLane<'a> {
    rho: &'a [f64],
    mom: &'a [f64],
    e_total: &'a [f64],
}

/// Advance the cells `first .. first + rho.len()` of the lane by one step,
/// writing their new states into the given slices.
#[inline(always)]
fn advance_chunk<K: FaceKernel>(
    kernel: &K,
    measure: &Measure,
    old: OldLane<'_>,
    first: usize,
    dt_dx: f64,
    rho_new: &mut [f64],
    mom_new: &mut [f64],
    e_new: &mut [f64],
) -> StepStats {
    let mut cells = [K::Cell::default(); BLOCK + 2];
    let mut faces = [Conserved::default(); BLOCK + 1];
    let mut max_speed = 0.0f64;
    let mut admissible = true;
    let len = rho_new.len();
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
            faces[i] = kernel.face(&cells[i], &cells[i + 1]);
        }
        let rho_out = &mut rho_new[start..start + m];
        let mom_out = &mut mom_new[start..start + m];
        let e_out = &mut e_new[start..start + m];
        for i in 0..m {
            let (f_l, f_r) = (faces[i], faces[i + 1]);
            let r = rho[i + 1] - dt_dx * (f_r.rho - f_l.rho);
            let q = mom[i + 1] - dt_dx * (f_r.mom - f_l.mom);
            let e = e_total[i + 1] - dt_dx * (f_r.e_total - f_l.e_total);
            rho_out[i] = r;
            mom_out[i] = q;
            e_out[i] = e;
            let (speed, ok) = measure.speed(r, q, e);
            max_speed = max_speed.max(speed);
            admissible &= ok;
        }
        start += m;
    }
    StepStats {
        max_speed,
        admissible,
    }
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
        return advance_chunk(kernel, measure, lane, 0, dt_dx, rho_new, mom_new, e_new);
    }
    let chunk = n.div_ceil(threads).div_ceil(BLOCK) * BLOCK;
    rho_new
        .par_chunks_mut(chunk)
        .zip(mom_new.par_chunks_mut(chunk))
        .zip(e_new.par_chunks_mut(chunk))
        .enumerate()
        .map(|(c, ((r, q), e))| advance_chunk(kernel, measure, lane, c * chunk, dt_dx, r, q, e))
        .reduce(|| StepStats::EMPTY, StepStats::merge)
}
