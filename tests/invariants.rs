//! Invariants of the finite-volume scheme: conservation, uniform states,
//! mirror images, positivity, thread-count independence.

mod common;

use common::*;
use kfvs::boundary::Side;
use kfvs::flux::FluxName;
use kfvs::gas::Gas;
use kfvs::grid::{Grid, State};
use kfvs::solver::run;

#[test]
fn conservation_to_round_off_on_a_periodic_domain() {
    for gamma in [1.4, 3.0] {
        let gas = Gas::new(gamma);
        for &flux in FluxName::ALL {
            let (grid, cells) = periodic_data(200);
            let start = State::from_primitive(gas, &cells).totals(grid.dx);
            let r = run(gas, grid, &cells, &params(flux, 0.8, 0.3, Side::Periodic));
            assert!(r.failure.is_none(), "{flux}: {:?}", r.failure);
            assert!(r.steps > 50);
            let end = r.state.totals(grid.dx);
            // Each step adds and subtracts the same face fluxes; what is left is
            // the rounding of U - dt/dx (G_r - G_l), ~1e-16 per cell and step,
            // which cancels on average: 1e-13 of the totals (O(1)) is ample.
            for (a, b, what) in [
                (start.rho, end.rho, "mass"),
                (start.mom, end.mom, "momentum"),
                (start.e_total, end.e_total, "energy"),
            ] {
                assert!(
                    (a - b).abs() < 1e-13,
                    "{flux} gamma {gamma}: {what} {a} -> {b}"
                );
            }
        }
    }
}

#[test]
fn a_uniform_state_stays_uniform() {
    for (flux, order) in methods() {
        for (gamma, w) in [(1.4, prim(1.3, 0.7, 2.1)), (3.0, prim(0.2, -3.0, 0.05))] {
            let gas = Gas::new(gamma);
            for b in [Side::Transmissive, Side::Periodic] {
                let grid = Grid::new(64, 0.0, 1.0);
                let r = run(
                    gas,
                    grid,
                    &vec![w; 64],
                    &method_params(flux, order, 0.9, 0.2, b),
                );
                let u0 = gas.conserved(&w);
                for i in 0..64 {
                    // Every face carries the same flux (slopes are zero), so the
                    // difference is an exact zero; at second order the average
                    // (U + U)/2 is exact too.
                    assert_eq!(r.state.get(i), u0, "{flux} {order:?} {b:?} cell {i}");
                }
            }
        }
    }
}

#[test]
fn mirror_image_problems_give_mirror_image_solutions() {
    for case in [
        "seed",
        "sod",
        "toro1",
        "toro2",
        "toro3",
        "toro4",
        "toro5",
        "lax",
        "toro1-sonic",
    ] {
        let p = problem(case);
        let m = mirrored(&p);
        for (flux, order) in methods() {
            let (a, _) = solve_order(&p, flux, order, 100, 0.8);
            let (b, _) = solve_order(&m, flux, order, 100, 0.8);
            assert_eq!(a.steps, b.steps, "{case} {flux} {order:?}");
            let n = 100;
            for i in 0..n {
                let (ua, ub) = (a.state.get(i), b.state.get(n - 1 - i));
                if flux.is_kinetic() {
                    // The splittings' halves are mirror images bit for bit, the
                    // limiters are symmetric and odd, and the update is symmetric
                    // in its operations: exact.
                    assert_eq!(ua.rho, ub.rho, "{case} {flux} {order:?} cell {i}");
                    assert_eq!(ua.mom, -ub.mom, "{case} {flux} {order:?} cell {i}");
                    assert_eq!(ua.e_total, ub.e_total, "{case} {flux} {order:?} cell {i}");
                } else {
                    // The exact solver's Newton iteration is not bitwise symmetric
                    // in its two sides: round-off of the iteration, 1e-12 relative.
                    let scale = 1.0 + ua.e_total.abs();
                    assert!(
                        (ua.rho - ub.rho).abs() < 1e-12 * scale,
                        "{case} {flux} cell {i}"
                    );
                    assert!(
                        (ua.mom + ub.mom).abs() < 1e-12 * scale,
                        "{case} {flux} cell {i}"
                    );
                    assert!(
                        (ua.e_total - ub.e_total).abs() < 1e-12 * scale,
                        "{case} {flux} cell {i}"
                    );
                }
            }
        }
    }
}

#[test]
fn positivity_on_toro_tests_at_the_default_cfl_at_every_order() {
    let cfl = kfvs::config::DEFAULT_CFL;
    for case in ["toro1", "toro2", "toro3", "toro4", "toro5", "toro1-sonic"] {
        let p = problem(case);
        for (flux, order) in methods() {
            for n in [100, 400] {
                let (r, _) = solve_order(&p, flux, order, n, cfl);
                assert!(
                    r.failure.is_none(),
                    "{case} {flux} {order:?} n {n}: {:?}",
                    r.failure
                );
                let min_rho = r
                    .primitives()
                    .iter()
                    .map(|w| w.rho)
                    .fold(f64::MAX, f64::min);
                let min_p = r.primitives().iter().map(|w| w.p).fold(f64::MAX, f64::min);
                assert!(
                    min_rho > 0.0 && min_p > 0.0,
                    "{case} {flux}: {min_rho} {min_p}"
                );
            }
        }
    }
}

#[test]
fn thread_count_does_not_change_a_bit() {
    // Large enough that the lane is cut into chunks (4 blocks per thread at least).
    let p = problem("seed");
    let gas = Gas::new(p.gamma);
    let grid = Grid::new(5000, 0.0, 1.0);
    let cells = p.initial_cells(&grid);
    for (flux, order) in methods() {
        let mut one = method_params(flux, order, 0.8, 0.02, Side::Transmissive);
        let a = run(gas, grid, &cells, &one);
        one.threads = 2;
        let b = run(gas, grid, &cells, &one);
        one.threads = 3;
        let c = run(gas, grid, &cells, &one);
        assert_eq!(a.steps, b.steps);
        assert_eq!(a.state, b.state, "{flux}: 1 vs 2 threads");
        assert_eq!(a.state, c.state, "{flux}: 1 vs 3 threads");
    }
}

#[test]
fn the_last_step_lands_on_t_end() {
    for &flux in FluxName::ALL {
        let (r, _) = solve(&problem("seed"), flux, 100, 0.8);
        assert_eq!(r.t, 0.15, "{flux}");
    }
}

#[test]
fn a_blow_up_stops_with_step_time_and_cell_and_keeps_the_last_good_state() {
    // Far above the one-cell limit the three-point scheme is unstable.
    let p = problem("toro3");
    let gas = Gas::new(p.gamma);
    let grid = Grid::new(100, 0.0, 1.0);
    let r = run(
        gas,
        grid,
        &p.initial_cells(&grid),
        &params(
            FluxName::SandersPrendergast,
            3.0,
            p.t_end,
            Side::Transmissive,
        ),
    );
    let f = r.failure.expect("CFL 3 must fail");
    assert_eq!(f.step, r.steps + 1);
    assert!(f.t > r.t && f.cell[0] < 100);
    assert!(
        r.primitives().iter().all(|w| w.is_admissible()),
        "the kept state is the last good one"
    );
}
