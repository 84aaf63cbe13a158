//! The boundary kinds of the one side type, tried where an exact answer is
//! known: a supersonic inflow in 1D is the Riemann problem of the inflow
//! state against the initial state, started at the inflow end, as long as
//! every wave of that problem moves into the domain.

mod common;

use kfvs::analysis::l1_errors;
use kfvs::boundary::{Boundaries, Side};
use kfvs::flux::FluxName;
use kfvs::gas::{Gas, Primitive};
use kfvs::grid::Grid;
use kfvs::riemann::ExactRiemann;
use kfvs::scheme::{LimiterName, Order};
use kfvs::solver::run;
use kfvs::time_loop::RunParams;

/// L1(rho) of a 1D run on [0, 1] with `inflow` at the left end and gas at rest
/// inside, against the exact solution of `inflow | rest` at x = 0.
fn inflow_error(flux: FluxName, order: Order, n: usize) -> f64 {
    let gas = Gas::new(1.4);
    let inflow = Primitive::new(2.0, 3.0, 1.0);
    let rest = Primitive::new(1.0, 0.0, 1.0);
    let exact = ExactRiemann::new(gas, inflow, rest).expect("a solvable problem");
    // The premise: the slowest wave moves into the domain, so the exact
    // solution on [0, 1] does not depend on what is left of x = 0.
    let (slowest, _) = exact.left_wave_speeds();
    assert!(slowest > 0.0, "every wave enters the domain: {slowest}");
    let grid = Grid::new(n, 0.0, 1.0);
    let t_end = 0.15;
    let boundaries = Boundaries {
        left: Side::Inflow(inflow),
        right: Side::Transmissive,
    };
    let params = RunParams {
        order,
        limiter: LimiterName::VanLeer,
        ..RunParams::new(flux, 0.8, t_end, boundaries)
    };
    let r = run(gas, grid, &vec![rest; n], &params);
    assert!(r.failure.is_none(), "{flux:?} {order:?}: {:?}", r.failure);
    let centres = grid.centres();
    l1_errors(
        grid.dx,
        &r.primitives(),
        &exact.sample_at(&centres, 0.0, t_end),
    )
    .rho
}

#[test]
fn supersonic_inflow_is_the_riemann_problem_at_the_inflow_end() {
    for flux in FluxName::ALL.iter().copied() {
        for order in [Order::First, Order::Second, Order::Third] {
            let coarse = inflow_error(flux, order, 100);
            let fine = inflow_error(flux, order, 400);
            // A strong shock and a contact: the L1 error falls at least like
            // h^(1/2) (first order smears the contact over ~ sqrt(n) cells),
            // so four times the cells must at least halve it (measured: 0.43
            // at first order, 0.33 at second, for every flux). The bounds on
            // the fine grid are about 1.4 times the largest errors measured
            // (0.073 and 0.028, maxwell); a ghost that did not hold the inflow
            // state would leave the gas at rest, an error of order 1. Third
            // order (whose stencils reach the third ghost) keeps the
            // second-order bound.
            let bound = match order {
                Order::First => 0.1,
                Order::Second | Order::Third => 0.04,
            };
            assert!(
                fine < 0.5 * coarse,
                "{flux:?} {order:?}: {coarse} -> {fine}"
            );
            assert!(fine < bound, "{flux:?} {order:?}: L1(rho) {fine}");
        }
    }
}

#[test]
fn split_sides_and_lone_periodic_ends_are_refused_in_1d() {
    let lone = Boundaries {
        left: Side::Periodic,
        right: Side::Transmissive,
    };
    assert!(lone
        .validate()
        .unwrap_err()
        .to_string()
        .contains("periodic"));
    let bad_inflow = Boundaries {
        left: Side::Inflow(Primitive::new(1.0, 0.0, -1.0)),
        right: Side::Transmissive,
    };
    assert!(bad_inflow
        .validate()
        .unwrap_err()
        .to_string()
        .contains("p > 0"));
}

/// The particle code's inflow end: with no particle cell the hybrid machinery
/// (every cell emits its kept part and its fluxes, ghost sources of the inflow
/// state emit theirs) is the finite-volume run with the inflow ghosts, to
/// round-off; with every cell as particles the run stays within the particle
/// noise of it.
#[test]
fn particle_cells_take_inflow_ends_from_ghost_sources() {
    use kfvs::particles::{run_particles, CellKinds, ParticleParams, Sampling, Shape};
    let gas = Gas::new(1.4);
    let n = 100;
    let grid = Grid::new(n, 0.0, 1.0);
    let rest = vec![Primitive::new(1.0, 0.0, 1.0); n];
    let boundaries = Boundaries {
        left: Side::Inflow(Primitive::new(2.0, 3.0, 1.0)),
        right: Side::Transmissive,
    };
    let params = RunParams::new(FluxName::Kaniel, 0.8, 0.15, boundaries);
    let fv = run(gas, grid, &rest, &params);
    let particles = ParticleParams {
        ppc: 1000,
        sampling: Sampling::Optimal,
        seed: 1,
        conserve: true,
        shape: Shape::Point,
    };
    let distance = |kinds: &CellKinds| -> f64 {
        let r = run_particles(gas, grid, &rest, &params, &particles, kinds).unwrap();
        assert!(r.result.failure.is_none());
        assert_eq!(r.result.steps, fv.steps);
        let cells = r.primitives();
        let fv_cells = fv.primitives();
        cells
            .iter()
            .zip(&fv_cells)
            .map(|(a, b)| (a.rho - b.rho).abs())
            .sum::<f64>()
            * grid.dx
    };
    // Round-off of the per-cell sums (measured 1.5e-15).
    let none = distance(&CellKinds::all(n, false));
    assert!(none < 1e-12, "finite-volume cells only: {none}");
    // Measured 0.011, against 0.15 between the finite-volume run and the
    // exact solution (the test above): the bound is the noise with a margin,
    // and a lost inflow (gas left at rest) would be of order 1.
    let all = distance(&CellKinds::all(n, true));
    assert!(all < 0.03, "all particles: {all}");
}
