//! The face kernels, for every dimension: what is computed once per cell from
//! its stencil along one direction, and how two neighbours' data make the flux
//! through their common face. States are in the face frame
//! ([`crate::equations`]): `(rho, u, p)` in 1D; `(rho, u_n, u_t, p)` in 2D, with
//! `u_n = u, u_t = v` on faces normal to x and `u_n = v, u_t = u` on faces
//! normal to y. The same code serves every direction and dimension, so swapping
//! x and y swaps the fluxes bit for bit, and a 2D profile along x gives the 1D
//! fluxes bit for bit.
//!
//! - First order, kinetic: `G_{j+1/2} = F+(W_j) + F-(W_{j+1})` (KINETIC.md;
//!   Deshpande 1986) with the split fluxes of [`split_flux`], computed once per
//!   cell and used at both its faces ([`SplitKernel`]).
//! - First order, any [`InterfaceFlux`] (Godunov, HLLC): the flux between
//!   `W_j` and `W_{j+1}` ([`StateKernel`]).
//! - Second order (MUSCL, van Leer 1979): limited slopes `sigma_j` of the
//!   primitive variables `(rho, u_n, u_t, p)`, face values `W_j -+ sigma_j / 2`,
//!   and the first-order flux of the two face values next to each face:
//!   `F+(W_j + sigma_j/2) + F-(W_{j+1} - sigma_{j+1}/2)` (Deshpande & Mandal's
//!   second-order KFVS, [`ReconstructedSplitKernel`]), or the interface flux
//!   between them (Toro sec. 14.4, [`ReconstructedStateKernel`]). A cell whose
//!   face values are not admissible falls back to zero slope (first order in
//!   that cell) and is counted.
//! - Fifth order: the same two kernels with the WENO5-Z face values of
//!   [`super::weno`] in place of MUSCL's ([`Reconstruction`]).

use std::marker::PhantomData;

use super::limiter::Limiter;
use super::Step;
use crate::equations::{FaceFlux, FaceState, Tangent};
use crate::flux::{
    split_flux, GasKinetic, InterfaceFlux, Side, SplitConstants, SplitFlux, Splitting,
};
use crate::gas::Gas;

/// A cell and its neighbours along one direction: two on each side (the
/// five-cell stencil of [`super::weno`]; the three-point kernels and MUSCL
/// read `left`, `centre`, `right` only).
#[derive(Debug, Clone, Copy)]
pub struct Stencil<T> {
    pub far_left: FaceState<T>,
    pub left: FaceState<T>,
    pub centre: FaceState<T>,
    pub right: FaceState<T>,
    pub far_right: FaceState<T>,
}

impl<T: Tangent> Stencil<T> {
    /// The stencil of a loop that holds one neighbour each side (the 2D
    /// faces, whose ghost layers are two deep): the far cells repeat the
    /// near ones, so it serves only kernels of half-width 1
    /// ([`Reconstruction::HALF_WIDTH`]; the 2D stepper checks it).
    #[inline(always)]
    pub fn three(left: FaceState<T>, centre: FaceState<T>, right: FaceState<T>) -> Self {
        Self {
            far_left: left,
            left,
            centre,
            right,
            far_right: right,
        }
    }
}

/// How a cell's two face values come from its stencil: MUSCL with a limiter
/// ([`Muscl`]) or WENO5-Z ([`super::weno::Weno5Z`]).
pub trait Reconstruction: Sync + Send {
    /// Neighbours each side the reconstruction reads: 1 (MUSCL) or 2 (WENO5).
    const HALF_WIDTH: usize;
    fn new(gas: Gas) -> Self;
    /// The face values `at_left` (at `x_{j-1/2}`) and `at_right`, and whether
    /// they were limited toward the cell state (a fallback).
    fn faces<T: Tangent>(&self, s: &Stencil<T>) -> (FaceStates<T>, bool);
}

/// MUSCL face values with limiter `L` ([`reconstruct`]).
pub struct Muscl<L>(PhantomData<L>);

impl<L: Limiter> Reconstruction for Muscl<L> {
    const HALF_WIDTH: usize = 1;
    fn new(_: Gas) -> Self {
        Muscl(PhantomData)
    }
    #[inline(always)]
    fn faces<T: Tangent>(&self, s: &Stencil<T>) -> (FaceStates<T>, bool) {
        reconstruct::<L, T>(s)
    }
}

/// An interface flux in two parts, for faces with tangential velocities `T`.
pub trait FaceKernel<T: Tangent>: Sync {
    type Data: Copy + Default + Send + Sync;
    /// Neighbours each side [`Self::cell`] reads (1: `left`, `centre`,
    /// `right`; 2: the whole five-cell stencil).
    const HALF_WIDTH: usize = 1;
    /// The cell's data, and whether its reconstruction fell back to first order.
    fn cell(&self, s: &Stencil<T>) -> (Self::Data, bool);
    /// The cell's data at first order (zero slope, the centre state as the
    /// first-order kernel of the same flux takes it): what a face whose flux
    /// is corrected to first order uses ([`crate::scheme::correction`]).
    fn cell_first_order(&self, s: &Stencil<T>) -> Self::Data;
    /// The flux through the face between `left` and `right`, for a step (or
    /// stage) `step` (its length, and its ratio to the cell width across the face).
    fn face(&self, left: &Self::Data, right: &Self::Data, step: Step) -> FaceFlux<T>;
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

impl<S: Splitting, T: Tangent> FaceKernel<T> for SplitKernel<S> {
    type Data = SplitFlux<T>;

    #[inline(always)]
    fn cell(&self, s: &Stencil<T>) -> (SplitFlux<T>, bool) {
        let c = &s.centre;
        let f = split_flux::<S, T>(&self.constants, c.rho, c.u_n, c.u_t, c.temperature);
        (f, false)
    }

    #[inline(always)]
    fn cell_first_order(&self, s: &Stencil<T>) -> SplitFlux<T> {
        <Self as FaceKernel<T>>::cell(self, s).0
    }

    #[inline(always)]
    fn face(&self, left: &SplitFlux<T>, right: &SplitFlux<T>, _step: Step) -> FaceFlux<T> {
        left.plus + right.minus
    }
}

/// First-order interface flux `F` between the two cell states.
pub struct StateKernel<F> {
    flux: F,
}

impl<F: InterfaceFlux> StateKernel<F> {
    pub fn new(gas: Gas) -> Self {
        Self { flux: F::new(gas) }
    }
}

impl<F: InterfaceFlux, T: Tangent> FaceKernel<T> for StateKernel<F> {
    type Data = FaceState<T>;

    #[inline(always)]
    fn cell(&self, s: &Stencil<T>) -> (FaceState<T>, bool) {
        (s.centre, false)
    }

    #[inline(always)]
    fn cell_first_order(&self, s: &Stencil<T>) -> FaceState<T> {
        s.centre
    }

    #[inline(always)]
    fn face(&self, left: &FaceState<T>, right: &FaceState<T>, step: Step) -> FaceFlux<T> {
        self.flux.flux(left, right, step.dt)
    }
}

/// Face values of one cell along one direction: `at_left = W - sigma/2`,
/// `at_right = W + sigma/2` (temperature not filled in).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FaceStates<T> {
    pub at_left: FaceState<T>,
    pub at_right: FaceState<T>,
}

/// The two face values of a cell limited by `L`, each primitive component
/// alike: `half = L(c - l, r - c) / 2`, `c -+ half`; zero slope (both equal to
/// the cell state) if either is not admissible (flag).
#[inline(always)]
fn reconstruct<L: Limiter, T: Tangent>(s: &Stencil<T>) -> (FaceStates<T>, bool) {
    let (l, c, r) = (&s.left, &s.centre, &s.right);
    let half = |l: f64, c: f64, r: f64| 0.5 * L::slope(c - l, r - c);
    let half_rho = half(l.rho, c.rho, r.rho);
    let half_u_n = half(l.u_n, c.u_n, r.u_n);
    let (d_left, d_right) = (
        c.u_t.zip(l.u_t, |c, l| c - l),
        r.u_t.zip(c.u_t, |r, c| r - c),
    );
    let half_u_t = d_left.zip(d_right, |a, b| 0.5 * L::slope(a, b));
    let half_p = half(l.p, c.p, r.p);
    let face = |sign: f64| FaceState {
        rho: c.rho + sign * half_rho,
        u_n: c.u_n + sign * half_u_n,
        u_t: c.u_t.zip(half_u_t, |v, h| v + sign * h),
        p: c.p + sign * half_p,
        temperature: 0.0,
    };
    let (minus, plus) = (face(-1.0), face(1.0));
    let ok = (minus.rho > 0.0) & (minus.p > 0.0) & (plus.rho > 0.0) & (plus.p > 0.0);
    if ok {
        (
            FaceStates {
                at_left: minus,
                at_right: plus,
            },
            false,
        )
    } else {
        let centre = FaceState {
            temperature: 0.0,
            ..*c
        };
        (
            FaceStates {
                at_left: centre,
                at_right: centre,
            },
            true,
        )
    }
}

/// Kinetic splitting `S` at the face values of reconstruction `R` (MUSCL:
/// second order; WENO5-Z: fifth).
pub struct ReconstructedSplitKernel<S, R> {
    constants: SplitConstants,
    reconstruction: R,
    _splitting: PhantomData<S>,
}

impl<S: Splitting, R: Reconstruction> ReconstructedSplitKernel<S, R> {
    pub fn new(gas: Gas) -> Self {
        Self {
            constants: SplitConstants::new(gas),
            reconstruction: R::new(gas),
            _splitting: PhantomData,
        }
    }
}

impl<S: Splitting, R: Reconstruction, T: Tangent> FaceKernel<T> for ReconstructedSplitKernel<S, R> {
    /// `plus` is `F+` at the right face value, `minus` is `F-` at the left one.
    type Data = SplitFlux<T>;
    const HALF_WIDTH: usize = R::HALF_WIDTH;

    #[inline(always)]
    fn cell(&self, s: &Stencil<T>) -> (SplitFlux<T>, bool) {
        let (w, fell_back) = self.reconstruction.faces(s);
        let (l, r) = (&w.at_left, &w.at_right);
        let c = &self.constants;
        let at_right = split_flux::<S, T>(c, r.rho, r.u_n, r.u_t, r.p / r.rho);
        let at_left = split_flux::<S, T>(c, l.rho, l.u_n, l.u_t, l.p / l.rho);
        (
            SplitFlux {
                plus: at_right.plus,
                minus: at_left.minus,
            },
            fell_back,
        )
    }

    /// The first-order splitting's data ([`SplitKernel`]), bit for bit.
    #[inline(always)]
    fn cell_first_order(&self, s: &Stencil<T>) -> SplitFlux<T> {
        let c = &s.centre;
        split_flux::<S, T>(&self.constants, c.rho, c.u_n, c.u_t, c.temperature)
    }

    #[inline(always)]
    fn face(&self, left: &SplitFlux<T>, right: &SplitFlux<T>, _step: Step) -> FaceFlux<T> {
        left.plus + right.minus
    }
}

/// Interface flux `F` at the face values of reconstruction `R`: the flux
/// between the two face values next to the face.
pub struct ReconstructedStateKernel<F, R> {
    flux: F,
    reconstruction: R,
}

impl<F: InterfaceFlux, R: Reconstruction> ReconstructedStateKernel<F, R> {
    pub fn new(gas: Gas) -> Self {
        Self {
            flux: F::new(gas),
            reconstruction: R::new(gas),
        }
    }
}

impl<F: InterfaceFlux, R: Reconstruction, T: Tangent> FaceKernel<T>
    for ReconstructedStateKernel<F, R>
{
    type Data = FaceStates<T>;
    const HALF_WIDTH: usize = R::HALF_WIDTH;

    #[inline(always)]
    fn cell(&self, s: &Stencil<T>) -> (FaceStates<T>, bool) {
        self.reconstruction.faces(s)
    }

    /// Both face values the centre state, as [`StateKernel`] takes it.
    #[inline(always)]
    fn cell_first_order(&self, s: &Stencil<T>) -> FaceStates<T> {
        FaceStates {
            at_left: s.centre,
            at_right: s.centre,
        }
    }

    #[inline(always)]
    fn face(&self, left: &FaceStates<T>, right: &FaceStates<T>, step: Step) -> FaceFlux<T> {
        self.flux.flux(&left.at_right, &right.at_left, step.dt)
    }
}

/// The face values and the centre of a cell for a gas-kinetic flux
/// ([`GasKineticKernel`]): `slopes` when its face values are reconstructed
/// (second order, no fallback), `safe` when the first-order correction asks
/// for the positivity-preserving flux.
#[derive(Debug, Clone, Copy, Default)]
pub struct CellSides<T> {
    pub faces: FaceStates<T>,
    pub centre: FaceState<T>,
    pub slopes: bool,
    pub safe: bool,
}

impl<T: Tangent> CellSides<T> {
    /// A cell at first order whose faces take the collisionless
    /// (positivity-preserving) flux: the first-order correction's.
    #[inline(always)]
    fn safe(centre: FaceState<T>) -> Self {
        CellSides {
            faces: FaceStates {
                at_left: centre,
                at_right: centre,
            },
            centre,
            slopes: false,
            safe: true,
        }
    }
}

/// A gas-kinetic flux `G` ([`GasKinetic`]) at first order (`SECOND = false`:
/// the flux between the cell states) or at second order in one stage (the
/// MUSCL face values limited by `L` and the centre states, evolved over the
/// step by [`GasKinetic::flux_second_order`]; the first-order flux at a face
/// of a cell that fell back). Faces of the first-order correction take the
/// collisionless limit ([`GasKinetic::flux_collisionless`]).
pub struct GasKineticKernel<G, L, const SECOND: bool> {
    flux: G,
    _limiter: PhantomData<L>,
}

impl<G: GasKinetic, L: Limiter, const SECOND: bool> GasKineticKernel<G, L, SECOND> {
    pub fn new(gas: Gas) -> Self {
        Self {
            flux: G::new(gas),
            _limiter: PhantomData,
        }
    }
}

impl<G: GasKinetic, L: Limiter, T: Tangent, const SECOND: bool> FaceKernel<T>
    for GasKineticKernel<G, L, SECOND>
{
    type Data = CellSides<T>;

    #[inline(always)]
    fn cell(&self, s: &Stencil<T>) -> (CellSides<T>, bool) {
        let (faces, fell_back) = match SECOND {
            true => reconstruct::<L, T>(s),
            false => (self.cell_first_order(s).faces, false),
        };
        let sides = CellSides {
            faces,
            centre: s.centre,
            slopes: SECOND & !fell_back,
            safe: false,
        };
        (sides, fell_back)
    }

    #[inline(always)]
    fn cell_first_order(&self, s: &Stencil<T>) -> CellSides<T> {
        CellSides::safe(s.centre)
    }

    #[inline(always)]
    fn face(&self, left: &CellSides<T>, right: &CellSides<T>, step: Step) -> FaceFlux<T> {
        if left.safe | right.safe {
            return self.flux.flux_collisionless(&left.centre, &right.centre);
        }
        if !(left.slopes & right.slopes) {
            return self.flux.flux(&left.centre, &right.centre, step.dt);
        }
        let side = |c: &CellSides<T>, face: FaceState<T>| Side {
            centre: c.centre,
            face,
        };
        self.flux.flux_second_order(
            &side(left, left.faces.at_right),
            &side(right, right.faces.at_left),
            step,
        )
    }
}

/// A gas-kinetic flux `G` between the face values of reconstruction `R`
/// (order 3: every SSP-RK3 stage takes the BGK flux of the two WENO5-Z face
/// values over the stage's `dt`, without slopes). Faces of the first-order
/// correction take the collisionless limit, as at second order
/// ([`GasKineticKernel`]).
/// It holds what [`ReconstructedStateKernel`] holds; only its data differ.
pub struct ReconstructedGasKineticKernel<G, R>(ReconstructedStateKernel<G, R>);

impl<G: GasKinetic, R: Reconstruction> ReconstructedGasKineticKernel<G, R> {
    pub fn new(gas: Gas) -> Self {
        Self(ReconstructedStateKernel::new(gas))
    }
}

impl<G: GasKinetic, R: Reconstruction, T: Tangent> FaceKernel<T>
    for ReconstructedGasKineticKernel<G, R>
{
    type Data = CellSides<T>;
    const HALF_WIDTH: usize = R::HALF_WIDTH;

    #[inline(always)]
    fn cell(&self, s: &Stencil<T>) -> (CellSides<T>, bool) {
        let (faces, fell_back) = self.0.reconstruction.faces(s);
        let sides = CellSides {
            faces,
            centre: s.centre,
            slopes: false,
            safe: false,
        };
        (sides, fell_back)
    }

    #[inline(always)]
    fn cell_first_order(&self, s: &Stencil<T>) -> CellSides<T> {
        CellSides::safe(s.centre)
    }

    #[inline(always)]
    fn face(&self, left: &CellSides<T>, right: &CellSides<T>, step: Step) -> FaceFlux<T> {
        if left.safe | right.safe {
            return self.0.flux.flux_collisionless(&left.centre, &right.centre);
        }
        (self.0.flux).flux(&left.faces.at_right, &right.faces.at_left, step.dt)
    }
}
