//! 2D Euler on uniform Cartesian grids with the same kinetic splittings.
//!
//! - [`grid`]: the `nx x ny` grid and the conservative state (structure of
//!   arrays, row-major, two ghost layers);
//! - [`boundary`]: the ghost layers from one [`crate::boundary::Side`] per
//!   side (the side kinds and their rules are shared with 1D);
//! - [`scheme`]: the fast unsplit first-order update of the kinetic
//!   splittings, row by row in tiles;
//! - [`faces`]: the face-based unsplit update generic over a face kernel of
//!   [`crate::scheme::kernels`] (every flux, both orders);
//! - [`solver`]: the band kernel and the face update as steppers of the one
//!   time loop ([`crate::time_loop`]), and what a 2D run validates;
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
//!
//! The faces normal to x and to y use the same code with the components
//! swapped: for the splittings the same split-flux assembly
//! ([`crate::flux::split_flux`]: the normal velocity is split, the
//! tangential momentum and energy are carried, KINETIC.md), for Godunov the
//! exact Riemann solver on the normal components with the tangential velocity
//! of the upwind side of the contact. The kernels are the 1D ones with one
//! tangential component, monomorphized, so a 1D run does not pay for 2D.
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
pub mod output;
pub mod regions;
pub mod scheme;
pub mod solver;
pub mod vortex;

pub use crate::particles::{
    run_particles2d, run_particles2d_observed, ParticleParams2d, ParticleRun2d,
};
pub use boundary::Boundaries2d;
pub use cases::{case2d, Case2d, Initial2d, CASES_2D};
pub use field::Field;
pub use grid::{Grid2d, Primitive2d, State2d};
pub use solver::{run2d, run2d_observed};
pub use vortex::{isentropic_vortex, IsentropicVortex};

#[cfg(test)]
mod face_tests;
#[cfg(test)]
mod tests;
