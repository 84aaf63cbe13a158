//! Second and third order: convergence orders on smooth waves, the seed case
//! against the lower orders.

mod common;

use common::*;
use kfvs::flux::FluxName;
use kfvs::scheme::{LimiterName, Order};
use kfvs::study::{methods, order, scenario};

/// Observed L1(rho) orders on the density wave (n = 50 ... 800, CFL 0.8):
/// measured 0.94-0.96 at first order and 1.99-2.02 at second order with van
/// Leer, for every flux. The bounds are the issue's: >= 0.9 and >= 1.8.
#[test]
fn observed_orders_on_the_density_wave() {
    let s = scenario::find("density-wave").unwrap();
    let ms = methods(
        FluxName::ALL,
        &[Order::First, Order::Second],
        LimiterName::VanLeer,
    );
    let ladder = [50, 100, 200, 400, 800];
    let (_, rates) = order::run(&s, &ms, &ladder, 0.8, &|_, _, _| {});
    for (m, (label, rate)) in ms.iter().zip(rates) {
        let rate = rate.unwrap_or_else(|| panic!("{label} failed"));
        let bound = match m.order {
            Order::First => 0.9,
            _ => 1.8,
        };
        assert!(rate >= bound, "{label}: observed order {rate} < {bound}");
        // And no better than the formal order allows (a sign of a wrong reference).
        assert!(
            rate < m.order.number() as f64 + 0.3,
            "{label}: order {rate}"
        );
    }
}

/// Observed L1(rho) orders at third order (WENO5-Z + SSP-RK3) on the
/// density wave, n = 50, 100, 200 (the time step shrinking like
/// `dx^(5/3)`, CFL 0.8 at n = 50; `kfvs::study::order`'s doc): the spatial
/// order, five (the study on n = 50 ... 800: 4.80-4.99, maxwell the lowest,
/// its errors reaching 1e-12 at 800; the test stops at 200 to keep the
/// suite short). Bounds: at least 4.5 (the issue's), below 5.3 (a wrong
/// reference would show more).
#[test]
fn fifth_order_on_the_density_wave() {
    let s = scenario::find("density-wave").unwrap();
    let ms = methods(FluxName::ALL, &[Order::Third], LimiterName::VanLeer);
    let (_, rates) = order::run(&s, &ms, &[50, 100, 200], 0.8, &|_, _, _| {});
    for (label, rate) in rates {
        let rate = rate.unwrap_or_else(|| panic!("{label} failed"));
        assert!((4.5..5.3).contains(&rate), "{label}: observed order {rate}");
    }
}

/// At a fixed CFL number the same ladder shows SSP-RK3's third order: the
/// time error dominates (measured 3.0-3.1), which is why the order study
/// shrinks the time step at third order.
#[test]
fn third_order_in_time_at_a_fixed_time_step_ratio() {
    let s = scenario::find("density-wave").unwrap();
    let ms = methods(&[FluxName::Kaniel], &[Order::Third], LimiterName::VanLeer);
    let errors: Vec<f64> = [100, 200]
        .iter()
        .map(|&n| kfvs::study::run_once(&s, &ms[0], n, 0.8).1.unwrap().rho)
        .collect();
    let rate = (errors[0] / errors[1]).log2();
    assert!((2.7..3.5).contains(&rate), "order {rate}: {errors:?}");
}

/// The acoustic wave (amplitude 1e-6) at second order with every limiter
/// (kaniel, n = 50 ... 400). Limiters clip the slope at smooth extrema; the
/// compressive superbee also squares the wave off, and both cost order.
/// Measured fitted rates: van Leer 1.95, mc 1.89, minmod 1.62, superbee 1.39;
/// bounds 0.1-0.15 below.
#[test]
fn acoustic_wave_at_second_order_with_every_limiter() {
    let s = scenario::find("acoustic-wave").unwrap();
    for (limiter, bound) in [
        (LimiterName::VanLeer, 1.8),
        (LimiterName::Mc, 1.75),
        (LimiterName::Minmod, 1.5),
        (LimiterName::Superbee, 1.25),
    ] {
        let ms = methods(&[FluxName::Kaniel], &[Order::Second], limiter);
        let (_, rates) = order::run(&s, &ms, &[50, 100, 200, 400], 0.8, &|_, _, _| {});
        let rate = rates[0].1.expect("runs");
        assert!(rate > bound, "{limiter}: order {rate} <= {bound}");
    }
}

/// Seed case at n = 100: second order with van Leer has at most 0.6 of the
/// first-order L1(rho) of the same flux (measured 0.35-0.54).
#[test]
fn second_order_improves_the_seed_case() {
    let p = problem("seed");
    for &flux in FluxName::ALL {
        let (_, first) = solve_order(&p, flux, Order::First, 100, 0.8);
        let (r, second) = solve_order(&p, flux, Order::Second, 100, 0.8);
        assert!(
            second.rho <= 0.6 * first.rho,
            "{flux}: {} vs {}",
            second.rho,
            first.rho
        );
        assert_eq!(
            r.fallbacks, 0,
            "{flux}: limited face values of positive cells are positive"
        );
    }
}

/// Seed case at n = 100, CFL 0.8: third order (WENO5-Z + SSP-RK3) has at
/// most 0.8 of the second-order L1(rho) of the same flux (measured
/// 0.62-0.75), except gks, whose second order is its own one-stage BGK
/// solution with slopes (gks-o2 0.00626, gks-o3 0.00649); the best third-order
/// method is below 0.0065 (the goal; measured gks-o3 0.006489, so
/// this bound is tight: an error 0.02% larger fails it).
#[test]
fn third_order_improves_the_seed_case() {
    let p = problem("seed");
    let mut best = f64::INFINITY;
    for &flux in FluxName::ALL {
        let (_, second) = solve_order(&p, flux, Order::Second, 100, 0.8);
        let (r, third) = solve_order(&p, flux, Order::Third, 100, 0.8);
        assert!(r.failure.is_none(), "{flux}: {:?}", r.failure);
        if !flux.one_stage() {
            assert!(
                third.rho <= 0.8 * second.rho,
                "{flux}: {} vs {}",
                third.rho,
                second.rho
            );
        }
        best = best.min(third.rho);
    }
    assert!(best < 0.0065, "best third order L1(rho) {best}");
}
