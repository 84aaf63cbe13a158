//! Regression against the exact solution: every flux on `seed`, `sod` and
//! `toro2`, an L1(rho) bound at n = 100 and n = 400 and a bound on the ratio
//! L1(400)/L1(100), at the default CFL 0.8.
//!
//! Bounds are the measured values (in the comments, kfvs 0.1.0) plus 5% for the
//! errors and plus 0.03 for the ratios: tight enough that a change of scheme
//! behaviour shows, loose enough for a different libm or compiler. A first-order
//! scheme's L1 error on a problem with a contact falls like n^-(1/2 ... 1): the
//! ratio 0.41-0.45 measured here is an observed order of about 0.6.

mod common;

use common::*;
use kfvs::flux::FluxName::{self, *};

/// (case, flux, measured L1(rho) at n = 100, at n = 400)
const MEASURED: [(&str, FluxName, f64, f64); 15] = [
    ("seed", Kaniel, 2.02953e-2, 8.93705e-3),
    ("seed", Maxwell, 2.68038e-2, 1.15618e-2),
    ("seed", SandersPrendergast, 2.22756e-2, 9.89912e-3),
    ("seed", Godunov, 1.77886e-2, 7.65349e-3),
    ("seed", Hllc, 1.78946e-2, 7.67821e-3),
    ("sod", Kaniel, 1.94779e-2, 8.11667e-3),
    ("sod", Maxwell, 2.05187e-2, 8.48970e-3),
    ("sod", SandersPrendergast, 1.70178e-2, 7.07120e-3),
    ("sod", Godunov, 1.46372e-2, 6.02929e-3),
    ("sod", Hllc, 1.54652e-2, 6.25629e-3),
    ("toro2", Kaniel, 2.44923e-2, 1.08010e-2),
    ("toro2", Maxwell, 2.96353e-2, 1.32835e-2),
    ("toro2", SandersPrendergast, 2.45573e-2, 1.07990e-2),
    ("toro2", Godunov, 2.10062e-2, 9.14113e-3),
    ("toro2", Hllc, 1.97484e-2, 8.93112e-3),
];

/// The table covers every flux of the flux table on every case: a flux added
/// without its measured errors fails here.
#[test]
fn the_measured_table_covers_every_flux() {
    for case in ["seed", "sod", "toro2"] {
        for &flux in FluxName::ALL {
            assert!(
                MEASURED.iter().any(|&(c, f, _, _)| c == case && f == flux),
                "{case} {flux}: no measured L1(rho) in MEASURED"
            );
        }
    }
}

/// HLLC against Athena++ on the seed case (n = 100, CFL 0.8): Athena++'s HLLC
/// at first order gives L1(rho) = 0.0179, its PLM + VL2 at second order 0.0080
/// (measured outside this repository, the figures of issue 9). Ours: within 5%
/// at first order (same flux, same first-order update: only the wave-speed
/// estimate differs); within 25% at second order, where the gap is the
/// reconstruction and time stepping (our MUSCL on primitive variables + SSP-RK2
/// against Athena++'s PLM + VL2), not the flux. Measured: 0.017895 and 0.009553.
#[test]
fn hllc_on_the_seed_case_is_within_reach_of_athena() {
    let p = problem("seed");
    let (_, first) = solve_order(&p, Hllc, kfvs::scheme::Order::First, 100, 0.8);
    let (_, second) = solve_order(&p, Hllc, kfvs::scheme::Order::Second, 100, 0.8);
    assert!(
        (first.rho / 0.0179 - 1.0).abs() <= 0.05,
        "first order L1(rho) {} vs Athena++ 0.0179",
        first.rho
    );
    assert!(
        (second.rho / 0.0080 - 1.0).abs() <= 0.25,
        "second order L1(rho) {} vs Athena++ 0.0080",
        second.rho
    );
}

#[test]
fn l1_density_bounds_and_convergence_ratios() {
    let cfl = kfvs::config::DEFAULT_CFL;
    for (case, flux, e100, e400) in MEASURED {
        let p = problem(case);
        let (_, coarse) = solve(&p, flux, 100, cfl);
        let (_, fine) = solve(&p, flux, 400, cfl);
        assert!(
            coarse.rho <= 1.05 * e100,
            "{case} {flux} n=100: L1(rho) {} > {e100} + 5%",
            coarse.rho
        );
        assert!(
            fine.rho <= 1.05 * e400,
            "{case} {flux} n=400: L1(rho) {} > {e400} + 5%",
            fine.rho
        );
        // A sudden improvement is as suspicious as a regression: the errors must
        // also stay above 95% of the measured ones.
        assert!(
            coarse.rho >= 0.95 * e100,
            "{case} {flux} n=100: L1(rho) {} far below {e100}",
            coarse.rho
        );
        let ratio = fine.rho / coarse.rho;
        let measured = e400 / e100;
        assert!(
            ratio <= measured + 0.03,
            "{case} {flux}: L1(400)/L1(100) = {ratio}, measured {measured}"
        );
        assert!(
            ratio < 0.5,
            "{case} {flux}: ratio {ratio} says the scheme does not converge at order >= 1/2"
        );
    }
}

/// The seed case in words of KINETIC.md: first-order kinetic L1(rho) at n = 100
/// is of order 0.02, a little above Godunov's.
#[test]
fn seed_case_kinetic_schemes_are_a_little_more_diffusive_than_godunov() {
    let p = problem("seed");
    let (_, godunov) = solve(&p, Godunov, 100, 0.8);
    for flux in FluxName::kinetic() {
        let (_, e) = solve(&p, flux, 100, 0.8);
        assert!(
            e.rho > godunov.rho && e.rho < 2.0 * godunov.rho,
            "{flux}: {} vs godunov {}",
            e.rho,
            godunov.rho
        );
    }
}
