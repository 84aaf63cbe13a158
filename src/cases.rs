//! Built-in Riemann problems (shock tubes) and their cell initial data.
//!
//! - `seed`: gamma = 3, `(rho, m, E) = (2, 0, 2) | (1, 0, 0.5)`, i.e.
//!   `(rho, u, p) = (2, 0, 4) | (1, 0, 1)`, x0 = 0.5 on [0, 1], t = 0.15.
//! - `sod`: Sod (J. Comput. Phys. 27, 1978), gamma 1.4, x0 = 0.5, t = 0.2.
//! - `toro1` ... `toro5`: Toro's tests 1-5 (table 4.1 states, KINETIC.md), gamma
//!   1.4, diaphragms 0.3, 0.5, 0.5, 0.4, 0.8, end times 0.2, 0.15, 0.012, 0.035,
//!   0.035 (Toro sec. 6.4).
//! - `toro1-sonic`: Toro's modified Sod with `u_L = 0.75` (a sonic rarefaction;
//!   Toro sec. 6.4 test 1), x0 = 0.3, t = 0.2.
//! - `lax`: Lax (Comm. Pure Appl. Math. 7, 1954), gamma 1.4,
//!   (0.445, 0.698, 3.528) | (0.5, 0, 0.571), x0 = 0.5, t = 0.14.

use crate::gas::Primitive;
use crate::grid::Grid;

/// A Riemann problem on an interval.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RiemannProblem {
    pub gamma: f64,
    pub left: Primitive,
    pub right: Primitive,
    pub x0: f64,
    pub domain: [f64; 2],
    pub t_end: f64,
}

impl RiemannProblem {
    /// Point values at cell centres: left state for `x < x0`, right otherwise.
    pub fn initial_cells(&self, grid: &Grid) -> Vec<Primitive> {
        (0..grid.n)
            .map(|i| {
                if grid.x(i) < self.x0 {
                    self.left
                } else {
                    self.right
                }
            })
            .collect()
    }
}

/// A named built-in case.
#[derive(Debug, Clone, Copy)]
pub struct Case {
    pub name: &'static str,
    pub description: &'static str,
    pub problem: RiemannProblem,
}

const fn case(
    name: &'static str,
    description: &'static str,
    gamma: f64,
    left: (f64, f64, f64),
    right: (f64, f64, f64),
    x0: f64,
    t_end: f64,
) -> Case {
    Case {
        name,
        description,
        problem: RiemannProblem {
            gamma,
            left: Primitive::new(left.0, left.1, left.2),
            right: Primitive::new(right.0, right.1, right.2),
            x0,
            domain: [0.0, 1.0],
            t_end,
        },
    }
}

pub const CASES: [Case; 9] = [
    case(
        "seed",
        "gamma 3, (rho,m,E) = (2,0,2)|(1,0,0.5)",
        3.0,
        (2.0, 0.0, 4.0),
        (1.0, 0.0, 1.0),
        0.5,
        0.15,
    ),
    case(
        "sod",
        "Sod's shock tube",
        1.4,
        (1.0, 0.0, 1.0),
        (0.125, 0.0, 0.1),
        0.5,
        0.2,
    ),
    case(
        "toro1",
        "Toro test 1 (Sod)",
        1.4,
        (1.0, 0.0, 1.0),
        (0.125, 0.0, 0.1),
        0.3,
        0.2,
    ),
    case(
        "toro1-sonic",
        "Toro's modified Sod, sonic rarefaction",
        1.4,
        (1.0, 0.75, 1.0),
        (0.125, 0.0, 0.1),
        0.3,
        0.2,
    ),
    case(
        "toro2",
        "Toro test 2 (123 problem)",
        1.4,
        (1.0, -2.0, 0.4),
        (1.0, 2.0, 0.4),
        0.5,
        0.15,
    ),
    case(
        "toro3",
        "Toro test 3 (left blast)",
        1.4,
        (1.0, 0.0, 1000.0),
        (1.0, 0.0, 0.01),
        0.5,
        0.012,
    ),
    case(
        "toro4",
        "Toro test 4 (right blast)",
        1.4,
        (1.0, 0.0, 0.01),
        (1.0, 0.0, 100.0),
        0.4,
        0.035,
    ),
    case(
        "toro5",
        "Toro test 5 (colliding shocks)",
        1.4,
        (5.99924, 19.5975, 460.894),
        (5.99242, -6.19633, 46.0950),
        0.8,
        0.035,
    ),
    case(
        "lax",
        "Lax's shock tube",
        1.4,
        (0.445, 0.698, 3.528),
        (0.5, 0.0, 0.571),
        0.5,
        0.14,
    ),
];

pub fn names() -> String {
    CASES.iter().map(|c| c.name).collect::<Vec<_>>().join(", ")
}

pub fn find(name: &str) -> Option<&'static Case> {
    CASES
        .iter()
        .find(|c| c.name.eq_ignore_ascii_case(name.trim()))
}
