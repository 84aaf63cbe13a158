//! The 2D scenes: named cases with their gas, domain, default grid, end time,
//! boundaries and initial data, and a builder for the grid, state and sides.
//!
//! | name | what | source |
//! |---|---|---|
//! | `sod-x`, `sod-y` | Sod's tube along x (along y), four cells across, periodic across | Sod, J. Comput. Phys. 27 (1978) |
//! | `sod-diagonal` | Sod's tube at 45 degrees, diaphragm on `x + y = 1` | the same, rotated |
//! | `explosion` | cylindrical explosion, `r < 0.4` at `(rho, p) = (1, 1)`, `(0.125, 0.1)` outside | Toro, *Riemann Solvers*, 3rd ed., sec. 17.1 |
//! | `lax-liu-3` | four shocks (configuration 3) | Lax & Liu, SIAM J. Sci. Comput. 19 (1998); Schulz-Rinne, Collins & Glaz, SIAM J. Sci. Comput. 14 (1993) |
//! | `lax-liu-12` | two shocks and two contacts (configuration 12) | the same |
//! | `double-mach` | Mach 10 shock at 60 degrees on a wall | Woodward & Colella, J. Comput. Phys. 54 (1984) |
//! | `vortex` | isentropic vortex carried by `(1, 1)` once across `[-5, 5]^2`, periodic | Yee, Sandham & Djomehri, J. Comput. Phys. 150 (1999); [`super::vortex`] |
//! | `quirk` | Mach 6 shock down a straight channel, centre row perturbed by 1e-6 | Quirk, Int. J. Numer. Meth. Fluids 18 (1994) |
//!
//! Initial data are point values at the cell centres (as in the 1D cases).
//! The Lax-Liu states are the four-digit numbers of the paper (as tabulated
//! again by Kurganov & Tadmor, Numer. Meth. PDE 18, 2002, and Liska &
//! Wendroff, SIAM J. Sci. Comput. 25, 2003), quadrants numbered
//! counter-clockwise from the upper right around `(1/2, 1/2)` on `[0, 1]^2`.

use super::boundary::Boundaries2d;

use super::grid::{Conserved2d, Grid2d, Primitive2d, State2d};
use super::regions::{spec, Region};
use crate::boundary::{Segment, Side, Split};

use super::vortex::IsentropicVortex;
use crate::config::DEFAULT_CFL;
use crate::error::{KfvsError, Result};
use crate::flux::FluxName;
use crate::gas::Gas;
use crate::time_loop::RunParams;

/// The names of the built-in 2D cases, in catalogue order.
pub const CASES_2D: &[&str] = &[
    "sod-x",
    "sod-y",
    "sod-diagonal",
    "explosion",
    "lax-liu-3",
    "lax-liu-12",
    "double-mach",
    "vortex",
    "quirk",
];

/// Initial data of a 2D case, as a closed set of shapes (no closures, so a
/// case is `Copy` and can be printed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Initial2d {
    /// `base` with `region` painted over it, as a scene's `[[region]]`
    /// ([`Region::at`]): a planar Riemann problem is the half-plane ahead
    /// over the state behind, the explosion a disc over the outer gas,
    /// Lax-Liu four quadrants (which cover every point).
    Painted { base: Primitive2d, region: Region },
    /// The isentropic vortex at `t = 0` ([`IsentropicVortex::state`]; its
    /// own gamma, which the case's must equal).
    Vortex(IsentropicVortex),
    /// A planar shock normal to x at `x_shock`, `post` behind (left) and `pre`
    /// ahead, with the odd-even seed of Quirk's test: in the row just above the
    /// centre line (`j = ny / 2`) every pre-shock cell has its density
    /// multiplied by `1 + amplitude (-1)^i` (pressure and velocity unchanged).
    ///
    /// Quirk (1994, sec. on the odd-even decoupling) perturbs the grid's centre
    /// line; a Cartesian code cannot, so the same tiny departure from a
    /// y-independent solution is put into the data instead: a zig-zag entropy
    /// perturbation at rest, which the shock meets along its whole path.
    PerturbedShock {
        x_shock: f64,
        pre: Primitive2d,
        post: Primitive2d,
        amplitude: f64,
    },
}

impl Initial2d {
    /// The unperturbed state at `(x, y)`.
    pub fn at(&self, x: f64, y: f64) -> Primitive2d {
        match *self {
            Initial2d::Painted { base, region } => region.at(x, y).unwrap_or(base),
            Initial2d::Vortex(vortex) => vortex.state(x, y, 0.0),
            Initial2d::PerturbedShock {
                x_shock, pre, post, ..
            } => {
                if x < x_shock {
                    post
                } else {
                    pre
                }
            }
        }
    }

    /// The conservative state on `grid`, perturbations included.
    pub fn state(&self, gas: Gas, grid: &Grid2d) -> State2d {
        let mut s = State2d::from_fn(gas, grid, |x, y| self.at(x, y));
        if let Initial2d::PerturbedShock {
            x_shock,
            pre,
            amplitude,
            ..
        } = *self
        {
            let j = grid.ny / 2;
            for i in (0..grid.nx).filter(|&i| grid.x(i) >= x_shock) {
                let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
                let w = Primitive2d {
                    rho: pre.rho * (1.0 + sign * amplitude),
                    ..pre
                };
                s.set(i, j, Conserved2d::of(gas, &w));
            }
        }
        s
    }
}

/// The state behind a shock of Mach number `mach` running into `pre` (at
/// rest) along `direction` (a unit vector): the Rankine-Hugoniot relations for
/// an ideal gas in terms of the shock Mach number (Toro sec. 3.1.3; Courant &
/// Friedrichs 1948):
///
/// ```text
/// rho_2 / rho_1 = (gamma + 1) M^2 / ((gamma - 1) M^2 + 2)
/// p_2 / p_1     = (2 gamma M^2 - (gamma - 1)) / (gamma + 1)
/// |u_2|         = M c_1 (1 - rho_1 / rho_2)
/// ```
///
/// Needs `mach >= 1` and `pre` at rest (checked by the caller's data).
/// Mach 10 into `(1.4, 0, 0, 1)` at gamma 1.4 gives Woodward and Colella's
/// `(8, 8.25, 116.5)` (a test).
pub fn post_shock(gas: Gas, pre: Primitive2d, mach: f64, direction: [f64; 2]) -> Primitive2d {
    let g = gas.gamma;
    let m2 = mach * mach;
    let rho = pre.rho * (g + 1.0) * m2 / ((g - 1.0) * m2 + 2.0);
    let p = pre.p * (2.0 * g * m2 - (g - 1.0)) / (g + 1.0);
    let c = (g * pre.p / pre.rho).sqrt();
    let speed = mach * c * (1.0 - pre.rho / rho);
    Primitive2d::new(rho, speed * direction[0], speed * direction[1], p)
}

/// A named 2D case: everything a run needs but the flux and the grid size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Case2d {
    pub name: &'static str,
    /// One line: what it is and where it comes from.
    pub description: &'static str,
    pub gamma: f64,
    /// Domain `[x[0], x[1]] x [y[0], y[1]]`.
    pub x: [f64; 2],
    pub y: [f64; 2],
    /// Default grid (a size that runs in well under a second at first order).
    pub nx: usize,
    pub ny: usize,
    pub t_end: f64,
    /// CFL number when the case needs another than [`DEFAULT_CFL`].
    pub cfl: Option<f64>,
    pub boundaries: Boundaries2d,
    pub initial: Initial2d,
}

impl Case2d {
    pub fn gas(&self) -> Gas {
        Gas::new(self.gamma)
    }

    /// The case's CFL number (its own or the default).
    pub fn cfl(&self) -> f64 {
        self.cfl.unwrap_or(DEFAULT_CFL)
    }

    /// Grid of `nx x ny` cells over the case's domain (`nx, ny >= 1`).
    pub fn grid(&self, nx: usize, ny: usize) -> Result<Grid2d> {
        for (what, n) in [("nx", nx), ("ny", ny)] {
            if n < 1 {
                return Err(KfvsError::invalid(
                    format!("{what} ({})", self.name),
                    n,
                    ">= 1",
                ));
            }
        }
        Ok(Grid2d::new(nx, ny, self.x, self.y))
    }

    /// Gas, grid, initial state and boundaries of the case on `nx x ny` cells.
    pub fn build(&self, nx: usize, ny: usize) -> Result<(Gas, Grid2d, State2d, Boundaries2d)> {
        let gas = self.gas();
        let grid = self.grid(nx, ny)?;
        let state = self.initial.state(gas, &grid);
        Ok((gas, grid, state, self.boundaries))
    }

    /// First-order parameters of a run of this case with `flux` at the case's
    /// CFL number and end time (one thread).
    pub fn params(&self, flux: FluxName) -> RunParams<Boundaries2d> {
        RunParams::new(flux, self.cfl(), self.t_end, self.boundaries)
    }
}

/// Sod's states (Sod 1978): `(1, 0, 1) | (0.125, 0, 0.1)`, gamma 1.4.
const SOD_LEFT: Primitive2d = Primitive2d::new(1.0, 0.0, 0.0, 1.0);
const SOD_RIGHT: Primitive2d = Primitive2d::new(0.125, 0.0, 0.0, 0.1);

/// Pre-shock gas of the double Mach reflection and of Quirk's test
/// (`c = 1` at gamma 1.4).
const STILL_AIR: Primitive2d = Primitive2d::new(1.4, 0.0, 0.0, 1.0);

/// Sod along x or y: 100 cells along the tube on `[0, 1]`, four across (a
/// strip as wide as four of the default cells), periodic across, so every
/// row (column) is the 1D problem.
fn sod(along_x: bool) -> Case2d {
    let (n, across) = (100, 4);
    let width = [0.0, across as f64 / n as f64];
    let (normal, through, x, y, nx, ny) = if along_x {
        (
            [1.0, 0.0],
            [0.5, 0.5 * width[1]],
            [0.0, 1.0],
            width,
            n,
            across,
        )
    } else {
        (
            [0.0, 1.0],
            [0.5 * width[1], 0.5],
            width,
            [0.0, 1.0],
            across,
            n,
        )
    };
    let tube = Side::Transmissive;
    let boundaries = if along_x {
        Boundaries2d {
            left: tube,
            right: tube,
            bottom: Side::Periodic,
            top: Side::Periodic,
        }
    } else {
        Boundaries2d {
            left: Side::Periodic,
            right: Side::Periodic,
            bottom: tube,
            top: tube,
        }
    };
    Case2d {
        name: if along_x { "sod-x" } else { "sod-y" },
        description: if along_x {
            "Sod's shock tube along x, periodic across (Sod 1978)"
        } else {
            "Sod's shock tube along y, periodic across (Sod 1978)"
        },
        gamma: 1.4,
        x,
        y,
        nx,
        ny,
        t_end: 0.2,
        cfl: None,
        boundaries,
        initial: Initial2d::Painted {
            base: SOD_LEFT,
            region: Region::HalfPlane {
                normal,
                through,
                state: spec(SOD_RIGHT),
            },
        },
    }
}

/// A Lax-Liu four-quadrant Riemann problem on `[0, 1]^2`, transmissive sides.
fn lax_liu(
    name: &'static str,
    description: &'static str,
    t_end: f64,
    quadrants: [Primitive2d; 4],
) -> Case2d {
    Case2d {
        name,
        description,
        gamma: 1.4,
        x: [0.0, 1.0],
        y: [0.0, 1.0],
        nx: 200,
        ny: 200,
        t_end,
        cfl: None,
        boundaries: Boundaries2d::all(Side::Transmissive),
        initial: Initial2d::Painted {
            base: quadrants[0],
            region: Region::Quadrants {
                centre: [0.5, 0.5],
                upper_right: spec(quadrants[0]),
                upper_left: spec(quadrants[1]),
                lower_left: spec(quadrants[2]),
                lower_right: spec(quadrants[3]),
            },
        },
    }
}

/// Woodward and Colella's double Mach reflection: a Mach 10 shock in still
/// air (`rho = 1.4, p = 1`) meets a wall at 60 degrees. The shock crosses the
/// bottom at `x = 1/6` and makes 60 degrees with it; behind it the post-shock
/// state `(8, 8.25 (cos 30, -sin 30), 116.5)`. Bottom: post-shock inflow for
/// `x < 1/6`, wall beyond; top: post-shock for `x < x_s(t) = 1/6 + (1 + 20 t)/sqrt3`
/// (the exact shock), still air beyond; left post-shock inflow; right
/// transmissive. gamma 1.4, `[0, 4] x [0, 1]`, t = 0.2.
fn double_mach() -> Case2d {
    let gas = Gas::new(1.4);
    let sqrt3 = 3f64.sqrt();
    // The shock's normal, pointing into the still air.
    let normal = [0.5 * sqrt3, -0.5];
    let post = post_shock(gas, STILL_AIR, 10.0, normal);
    let x0 = 1.0 / 6.0;
    Case2d {
        name: "double-mach",
        description: "double Mach reflection of a Mach 10 shock at a 60 degree wall (Woodward & Colella 1984)",
        gamma: 1.4,
        x: [0.0, 4.0],
        y: [0.0, 1.0],
        nx: 240,
        ny: 60,
        t_end: 0.2,
        cfl: None,
        boundaries: Boundaries2d {
            left: Side::Inflow(post),
            right: Side::Transmissive,
            bottom: Side::Split(Split {
                at: x0,
                speed: 0.0,
                before: Segment::Inflow(post),
                after: Segment::Reflective,
            }),
            top: Side::Split(Split {
                at: x0 + 1.0 / sqrt3,
                speed: 20.0 / sqrt3,
                before: Segment::Inflow(post),
                after: Segment::Inflow(STILL_AIR),
            }),
        },
        initial: Initial2d::Painted {
            base: post,
            region: Region::HalfPlane {
                normal,
                through: [x0, 0.0],
                state: spec(STILL_AIR),
            },
        },
    }
}

/// Where the incident shock of the double Mach reflection crosses the height
/// `y` at time `t`: `x_s = 1/6 + (y + 20 t)/sqrt3` (Woodward & Colella 1984;
/// the shock moves at 10 along its normal, 60 degrees to the wall).
pub fn double_mach_shock_x(y: f64, t: f64) -> f64 {
    1.0 / 6.0 + (y + 20.0 * t) / 3f64.sqrt()
}

/// Quirk's odd-even decoupling test, shortened: a Mach 6 shock (pre-shock
/// still air, `c = 1`) starts at `x = 1` and runs down a channel `[0, 20] x [0, 1]`
/// of 400 x 20 square cells (Quirk: 800 x 20) until t = 2.5 (x = 16); walls
/// top and bottom, post-shock inflow on the left, transmissive on the right.
/// The row above the centre line carries the 1e-6 zig-zag of [`Initial2d::PerturbedShock`].
fn quirk() -> Case2d {
    let gas = Gas::new(1.4);
    let post = post_shock(gas, STILL_AIR, 6.0, [1.0, 0.0]);
    Case2d {
        name: "quirk",
        description: "Mach 6 shock down a channel, centre row perturbed by 1e-6: odd-even decoupling (Quirk 1994)",
        gamma: 1.4,
        x: [0.0, 20.0],
        y: [0.0, 1.0],
        nx: 400,
        ny: 20,
        t_end: 2.5,
        cfl: None,
        boundaries: Boundaries2d {
            left: Side::Inflow(post),
            right: Side::Transmissive,
            bottom: Side::Reflective,
            top: Side::Reflective,
        },
        initial: Initial2d::PerturbedShock {
            x_shock: 1.0,
            pre: STILL_AIR,
            post,
            amplitude: 1e-6,
        },
    }
}

/// The case named `name` (case-insensitive), or `None`; names in [`CASES_2D`].
pub fn case2d(name: &str) -> Option<Case2d> {
    let q = |rho, u, v, p| Primitive2d::new(rho, u, v, p);
    let case = match name.trim().to_ascii_lowercase().as_str() {
        "sod-x" => sod(true),
        "sod-y" => sod(false),
        "sod-diagonal" => Case2d {
            name: "sod-diagonal",
            description: "Sod's shock tube at 45 degrees, diaphragm on x + y = 1 (Sod 1978, rotated)",
            gamma: 1.4,
            x: [0.0, 1.0],
            y: [0.0, 1.0],
            nx: 100,
            ny: 100,
            t_end: 0.2,
            cfl: None,
            boundaries: Boundaries2d::all(Side::Transmissive),
            initial: Initial2d::Painted {
                base: SOD_LEFT,
                region: Region::HalfPlane {
                    normal: [std::f64::consts::FRAC_1_SQRT_2; 2],
                    through: [0.5, 0.5],
                    state: spec(SOD_RIGHT),
                },
            },
        },
        "explosion" => Case2d {
            name: "explosion",
            description: "cylindrical explosion, r < 0.4: rho = p = 1, outside 0.125, 0.1 (Toro sec. 17.1)",
            gamma: 1.4,
            x: [-1.0, 1.0],
            y: [-1.0, 1.0],
            nx: 200,
            ny: 200,
            t_end: 0.25,
            cfl: None,
            boundaries: Boundaries2d::all(Side::Transmissive),
            initial: Initial2d::Painted {
                base: q(0.125, 0.0, 0.0, 0.1),
                region: Region::Disc {
                    centre: [0.0, 0.0],
                    radius: 0.4,
                    state: [1.0, 0.0, 0.0, 1.0],
                },
            },
        },
        "lax-liu-3" => lax_liu(
            "lax-liu-3",
            "four-quadrant Riemann problem, four shocks (Lax & Liu 1998, configuration 3)",
            0.3,
            [
                q(1.5, 0.0, 0.0, 1.5),
                q(0.5323, 1.206, 0.0, 0.3),
                q(0.138, 1.206, 1.206, 0.029),
                q(0.5323, 0.0, 1.206, 0.3),
            ],
        ),
        "lax-liu-12" => lax_liu(
            "lax-liu-12",
            "four-quadrant Riemann problem, two shocks and two contacts (Lax & Liu 1998, configuration 12)",
            0.25,
            [
                q(0.5313, 0.0, 0.0, 0.4),
                q(1.0, 0.7276, 0.0, 1.0),
                q(0.8, 0.0, 0.0, 1.0),
                q(1.0, 0.0, 0.7276, 1.0),
            ],
        ),
        "double-mach" => double_mach(),
        "vortex" => Case2d {
            name: "vortex",
            description: "isentropic vortex (strength 5) carried once across a periodic box (Yee, Sandham & Djomehri 1999)",
            gamma: 1.4,
            x: [-5.0, 5.0],
            y: [-5.0, 5.0],
            nx: 64,
            ny: 64,
            t_end: 10.0,
            cfl: None,
            boundaries: Boundaries2d::all(Side::Periodic),
            initial: Initial2d::Vortex(IsentropicVortex::standard([1.0, 1.0])),
        },
        "quirk" => quirk(),
        _ => return None,
    };
    Some(case)
}
