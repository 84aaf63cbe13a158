//! kfvs: a finite-volume kinetic flux-vector-splitting (KFVS) solver for the
//! Euler equations, with the exact Riemann solver as judge.
//!
//! Layout (one job per module):
//! - [`gas`]: ideal gas, conservative and primitive states;
//! - [`flux`]: the splittings (half-range moments) behind one trait, the
//!   shared F+/F- assembly, and the Godunov reference flux;
//! - [`riemann`]: exact Riemann solver (Toro ch. 4);
//! - [`time_loop`]: the one time loop of every dimension (time step, stages,
//!   admissibility, [`time_loop::NonPhysical`], snapshots and progress);
//! - [`grid`], [`boundary`], [`scheme`] (the three-point lane kernel),
//!   [`solver`] (the lane scheme as a stepper of the time loop);
//! - [`cases`] (built-in problems), [`analysis`] (errors, orders);
//! - [`config`] (layered TOML/CLI configuration), [`output`] and [`plot`]
//!   (CSV, JSON, PNG), [`driver`] (a configured scene of either dimension
//!   end to end), [`interrupt`] and [`checkpoint`] (a run stopped by a
//!   signal, and its restart);
//! - [`study`]: convergence orders, work-precision, stability maps;
//! - [`two_d`]: 2D Cartesian grids (kinetic splittings and Godunov, first and
//!   second order), the same face flux code normal to each family of faces;
//! - [`boltzmann`]: Boltzmann particles (three velocity components) and their
//!   collisions, the distance from equilibrium `||phi||`, `kfvs relax`;
//! - [`cli`], [`bench`](mod@bench): the command line.

pub mod analysis;
pub mod bench;
pub mod boltzmann;
pub mod boundary;
pub mod cases;
pub mod checkpoint;
pub mod cli;
pub mod config;
pub mod driver;
pub mod equations;
pub mod error;
pub mod flux;
pub mod gas;
pub mod grid;
pub mod interrupt;
pub mod output;
pub mod particles;
pub mod plot;
pub mod riemann;
pub mod scenes;
pub mod scheme;
pub mod simd;
pub mod solver;
pub mod special;
pub mod study;
pub mod time_loop;
pub mod two_d;
