//! The face kernels: what is computed once per cell from its stencil, and how
//! two neighbours' data make the flux through their common face.
//!
//! - First order: `G_{j+1/2} = F+(W_j) + F-(W_{j+1})` (KINETIC.md; Deshpande
//!   1986), or the Godunov flux between `W_j` and `W_{j+1}` (Toro eq. 6.11).
//! - Second order (MUSCL, van Leer 1979): limited slopes `sigma_j` of the
//!   primitive variables `(rho, u, p)`, face values `W_j -+ sigma_j / 2`, and
//!   `G_{j+1/2} = F+(W_j + sigma_j/2) + F-(W_{j+1} - sigma_{j+1}/2)` (Deshpande &
//!   Mandal's second-order KFVS), or the Godunov flux between those face states
//!   (Toro sec. 14.4). A cell whose face values are not admissible falls back to
//!   zero slope (first order in that cell) and is counted.

use std::marker::PhantomData;

use super::limiter::Limiter;
use crate::flux::{split_flux, Godunov, SplitConstants, SplitFlux, Splitting};
use crate::gas::{Conserved, Gas, Primitive};

/// Primitive state of a cell with its temperature `T = p / rho`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Cell {
    pub rho: f64,
    pub u: f64,
    pub p: f64,
    pub t: f64,
}

/// A cell and its two neighbours.
#[derive(Debug, Clone, Copy)]
pub struct Stencil {
    pub left: Cell,
    pub centre: Cell,
    pub right: Cell,
}

/// An interface flux in two parts.
pub trait FaceKernel: Sync {
    type Data: Copy + Default + Send;
    /// The cell's data, and whether its reconstruction fell back to first order.
    fn cell(&self, s: &Stencil) -> (Self::Data, bool);
    fn face(&self, left: &Self::Data, right: &Self::Data) -> Conserved;
}

/// First-order kinetic splitting `S`: `F+` and `F-` of the cell state.
pub struct SplitKernel<S> {
    constants: SplitConstants,
    _splitting: PhantomData<S>,
}

impl<S: Splitting> SplitKernel<S> {
    pub fn new(gas: Gas) -> Self {
        Self {
            constants: SplitConstants::new(gas),
            _splitting: PhantomData,
        }
    }
}

impl<S: Splitting> FaceKernel for SplitKernel<S> {
    type Data = SplitFlux;

    #[inline(always)]
    fn cell(&self, s: &Stencil) -> (SplitFlux, bool) {
        let c = &s.centre;
        (split_flux::<S>(&self.constants, c.rho, c.u, c.t), false)
    }

    #[inline(always)]
    fn face(&self, left: &SplitFlux, right: &SplitFlux) -> Conserved {
        left.plus + right.minus
    }
}

/// First-order Godunov flux from the exact Riemann solver.
pub struct GodunovKernel {
    gas: Gas,
}

impl GodunovKernel {
    pub fn new(gas: Gas) -> Self {
        Self { gas }
    }
}

impl FaceKernel for GodunovKernel {
    type Data = Primitive;

    #[inline(always)]
    fn cell(&self, s: &Stencil) -> (Primitive, bool) {
        let c = &s.centre;
        (Primitive::new(c.rho, c.u, c.p), false)
    }

    #[inline(always)]
    fn face(&self, left: &Primitive, right: &Primitive) -> Conserved {
        Godunov::face_flux(self.gas, left, right)
    }
}

/// The two face values of a cell, `W_j - sigma/2` (left face) and
/// `W_j + sigma/2` (right face), limited by `L`; zero slope if either is not
/// admissible (second flag).
#[inline(always)]
fn reconstruct<L: Limiter>(s: &Stencil) -> (Primitive, Primitive, bool) {
    let (l, c, r) = (&s.left, &s.centre, &s.right);
    let half_rho = 0.5 * L::slope(c.rho - l.rho, r.rho - c.rho);
    let half_u = 0.5 * L::slope(c.u - l.u, r.u - c.u);
    let half_p = 0.5 * L::slope(c.p - l.p, r.p - c.p);
    let minus = Primitive::new(c.rho - half_rho, c.u - half_u, c.p - half_p);
    let plus = Primitive::new(c.rho + half_rho, c.u + half_u, c.p + half_p);
    let ok = (minus.rho > 0.0) & (minus.p > 0.0) & (plus.rho > 0.0) & (plus.p > 0.0);
    let centre = Primitive::new(c.rho, c.u, c.p);
    if ok {
        (minus, plus, false)
    } else {
        (centre, centre, true)
    }
}

/// Second-order (MUSCL) kinetic splitting `S` with limiter `L`.
pub struct MusclSplitKernel<S, L> {
    constants: SplitConstants,
    _marker: PhantomData<(S, L)>,
}

impl<S: Splitting, L: Limiter> MusclSplitKernel<S, L> {
    pub fn new(gas: Gas) -> Self {
        Self {
            constants: SplitConstants::new(gas),
            _marker: PhantomData,
        }
    }
}

impl<S: Splitting, L: Limiter> FaceKernel for MusclSplitKernel<S, L> {
    /// `plus` is `F+` at the right face value, `minus` is `F-` at the left one.
    type Data = SplitFlux;

    #[inline(always)]
    fn cell(&self, s: &Stencil) -> (SplitFlux, bool) {
        let (minus, plus, fell_back) = reconstruct::<L>(s);
        let at_right = split_flux::<S>(&self.constants, plus.rho, plus.u, plus.p / plus.rho);
        let at_left = split_flux::<S>(&self.constants, minus.rho, minus.u, minus.p / minus.rho);
        (
            SplitFlux {
                plus: at_right.plus,
                minus: at_left.minus,
            },
            fell_back,
        )
    }

    #[inline(always)]
    fn face(&self, left: &SplitFlux, right: &SplitFlux) -> Conserved {
        left.plus + right.minus
    }
}

/// The face values of a cell for the second-order Godunov flux.
#[derive(Debug, Clone, Copy, Default)]
pub struct FaceStates {
    pub at_left: Primitive,
    pub at_right: Primitive,
}

/// Second-order (MUSCL) Godunov flux with limiter `L`.
pub struct MusclGodunovKernel<L> {
    gas: Gas,
    _limiter: PhantomData<L>,
}

impl<L: Limiter> MusclGodunovKernel<L> {
    pub fn new(gas: Gas) -> Self {
        Self {
            gas,
            _limiter: PhantomData,
        }
    }
}

impl<L: Limiter> FaceKernel for MusclGodunovKernel<L> {
    type Data = FaceStates;

    #[inline(always)]
    fn cell(&self, s: &Stencil) -> (FaceStates, bool) {
        let (at_left, at_right, fell_back) = reconstruct::<L>(s);
        (FaceStates { at_left, at_right }, fell_back)
    }

    #[inline(always)]
    fn face(&self, left: &FaceStates, right: &FaceStates) -> Conserved {
        Godunov::face_flux(self.gas, &left.at_right, &right.at_left)
    }
}
