//! Shared helpers of the integration tests.
#![allow(dead_code)]

use kfvs::analysis::{l1_errors, L1Errors};
use kfvs::boundary::{Boundaries, Boundary};
use kfvs::cases::{self, RiemannProblem};
use kfvs::flux::FluxName;
use kfvs::gas::{Gas, Primitive};
use kfvs::grid::Grid;
use kfvs::riemann::ExactRiemann;
use kfvs::solver::{run, RunParams, RunResult};

pub fn problem(case: &str) -> RiemannProblem {
    cases::find(case).expect("built-in case").problem
}

pub fn params(flux: FluxName, cfl: f64, t_end: f64, b: Boundary) -> RunParams {
    RunParams {
        flux,
        cfl,
        t_end,
        boundaries: Boundaries::both(b),
        threads: 1,
        max_steps: None,
    }
}

/// Run a Riemann problem with transmissive boundaries; return the result and
/// its L1 errors against the exact solution at the cell centres.
pub fn solve(p: &RiemannProblem, flux: FluxName, n: usize, cfl: f64) -> (RunResult, L1Errors) {
    let gas = Gas::new(p.gamma);
    let grid = Grid::new(n, p.domain[0], p.domain[1]);
    let r = run(
        gas,
        grid,
        &p.initial_cells(&grid),
        &params(flux, cfl, p.t_end, Boundary::Transmissive),
    );
    let exact =
        ExactRiemann::new(gas, p.left, p.right)
            .unwrap()
            .sample_at(&grid.centres(), p.x0, p.t_end);
    let e = l1_errors(grid.dx, &r.primitives(), &exact);
    (r, e)
}

/// The mirror image of a problem on its domain: x -> a + b - x.
pub fn mirrored(p: &RiemannProblem) -> RiemannProblem {
    RiemannProblem {
        left: p.right.mirrored(),
        right: p.left.mirrored(),
        x0: p.domain[0] + p.domain[1] - p.x0,
        ..*p
    }
}

pub fn prim(rho: f64, u: f64, p: f64) -> Primitive {
    Primitive::new(rho, u, p)
}
