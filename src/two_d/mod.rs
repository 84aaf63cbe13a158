//! 2D Euler on uniform Cartesian grids with the same kinetic splittings.
//!
//! - [`grid`]: the `nx x ny` grid and the conservative state (structure of
//!   arrays, row-major, two ghost layers);
//! - [`boundary`]: one boundary per side (transmissive, reflective, periodic,
//!   fixed inflow, or split at a moving point), applied by filling ghost cells;
//! - [`scheme`]: the fast unsplit first-order update of the kinetic
//!   splittings, row by row in tiles;
//! - [`kernels`]: the 2D face kernels in the face frame `(rho, u_n, u_t, p)`:
//!   kinetic and Godunov, first order and MUSCL second order;
//! - [`faces`]: the face-based unsplit update generic over a face kernel
//!   (second order with SSP-RK2, the Godunov flux);
//! - [`solver`]: the time loops (time step, admissibility once per step or
//!   stage, clean stop on a non-physical state);
//! - [`observe`]: snapshots at fixed times and progress events of a running loop;
//! - particle mode in 2D lives in [`crate::particles`] (one particle core for
//!   both dimensions), re-exported here;
//! - [`field`]: the written quantities (`rho`, `u`, `v`, `p`, `T`, `mach`,
//!   `e_total`), one name each;
//! - [`output`]: VTK ImageData snapshots (`.vti`, `.pvd`) and CSV line cuts;
//! - [`image`]: PNG images of one field with axes and a colour bar;
//! - [`vortex`]: the exact isentropic vortex (Yee et al.), a smooth 2D
//!   solution for convergence tests;
//! - [`cases`]: the named 2D scenes (Sod at three angles, the explosion,
//!   Lax-Liu, double Mach, the vortex, Quirk's channel) and their builder;
//! - [`radial`]: the fine 1D radial reference of the explosion;
//! - [`mod@reference`]: what the scenes are judged by (errors, symmetry, shock
//!   positions, odd-even growth).
//!
//! The faces normal to x and to y use the same code with the components
//! swapped: for the splittings the same split-flux assembly
//! ([`crate::flux::split_flux_2d`]: the normal velocity is split, the
//! tangential momentum and energy are carried, KINETIC.md), for Godunov the
//! exact Riemann solver on the normal components with the tangential velocity
//! of the upwind side of the contact. The 1D code is not touched by any of
//! this, so a 1D run does not pay for 2D.
//!
//! Not (yet) here: a second-order (or Godunov) path as fast as the
//! first-order band kernel (the face update computes its cell data per
//! direction, with array-of-structure buffers); hybrid particle regions in 2D.

pub mod boundary;
pub mod cases;
pub mod faces;
pub mod field;
pub mod grid;
pub mod image;
pub mod observe;
pub mod output;
pub mod radial;
pub mod reference;
pub mod regions;
pub mod scheme;
pub mod solver;
pub mod vortex;

pub use crate::particles::{
    run_particles2d, run_particles2d_observed, ParticleParams2d, ParticleRun2d,
};
pub use boundary::{Boundaries2d, Segment, Side, Split};
pub use cases::{case2d, Case2d, Initial2d, CASES_2D};
pub use field::Field;
pub use grid::{Grid2d, Primitive2d, State2d};
pub use observe::{Event2d, Observer};
pub use solver::{run2d, run2d_observed, Failure2d, RunParams2d, RunResult2d};
pub use vortex::{isentropic_vortex, IsentropicVortex};

#[cfg(test)]
mod face_tests;
#[cfg(test)]
mod tests;
