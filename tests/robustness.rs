//! The robustness study (`kfvs::study::robustness`): random Riemann problems
//! with vacuum, near vacuum, strong shocks and generic data, every method.
//! No run may stop, turn non-finite or lose conservation: first order by
//! itself, second order through the first-order flux correction
//! (`kfvs::scheme::correction`), third order through the same and the
//! scaling of its face values. The whole table: `kfvs study robustness`.

use kfvs::flux::FluxName;
use kfvs::scheme::{LimiterName, Order};
use kfvs::study::methods;
use kfvs::study::robustness::{records, Outcome, Tally};
use kfvs::study::Method;

fn every_method() -> Vec<Method> {
    methods(
        FluxName::ALL,
        &[Order::First, Order::Second],
        LimiterName::VanLeer,
    )
}

/// Every flux at second order with `limiter`.
fn second_order(limiter: LimiterName) -> Vec<Method> {
    methods(FluxName::ALL, &[Order::Second], limiter)
}

/// Past the one-cell limit a second-order run may fail, but it ends: the
/// retaken step of the time loop does not repeat forever when the CFL
/// number itself is above the limit (it did, on the stability study, before
/// the retry was bounded). 100 problems, CFL 1.5, every flux.
#[test]
fn second_order_past_the_one_cell_limit_ends() {
    let second = second_order(LimiterName::VanLeer);
    let runs = records(&second, (100, 5), 100, 1.5, |_, _| {});
    let t = Tally::of(&runs);
    assert_eq!(t.counts.values().sum::<usize>(), 100 * second.len());
    let stopped: usize = t
        .counts
        .iter()
        .filter(|((_, _, o), _)| *o == Outcome::Stopped)
        .map(|(_, n)| n)
        .sum();
    assert!(stopped > 0, "CFL 1.5 is past the limit of some runs");
}

/// Runs `methods` on `count` problems of stream `seed` at CFL 0.8 (the
/// default) and fails on any outcome but `ok`.
fn never_fails(methods: &[Method], count: usize, seed: u64) {
    let t = Tally::of(&records(methods, (count, seed), 100, 0.8, |_, _| {}));
    let bad: Vec<_> = t
        .counts
        .iter()
        .filter(|((_, _, o), _)| *o != Outcome::Ok)
        .collect();
    assert!(bad.is_empty(), "{}: {bad:?}", methods[0].limiter);
    assert_eq!(t.counts.values().sum::<usize>(), count * methods.len());
}

/// 3000 problems (750 of each kind), every flux at both orders with the
/// default limiter, and 500 more with each other limiter at second order, at
/// the default CFL 0.8: none stops, turns non-finite or loses mass, momentum
/// or energy (periodic: the totals to round-off). Before the first-order
/// flux correction, 18-68% of the second-order runs stopped on a negative
/// pressure (README); without the round-off floor, 42 of the 15,000 runs
/// stopped (maxwell 34, kaniel 5, sanders-prendergast 3). The conservation
/// check would catch a flux whose `F+ + F-` is not `F`, a boundary that
/// leaks, or a correction that gives a face two fluxes.
#[test]
fn no_method_fails_on_random_problems() {
    never_fails(&every_method(), 3000, 1);
    for limiter in [LimiterName::Minmod, LimiterName::Mc, LimiterName::Superbee] {
        never_fails(&second_order(limiter), 500, 3);
    }
}

/// The same 3000 problems at third order (WENO5-Z + SSP-RK3), every flux:
/// none stops or loses conservation. The WENO face values are made
/// admissible by their scaling toward the cell state, the new cells by the
/// first-order flux correction (`kfvs::scheme::weno`).
#[test]
fn no_third_order_method_fails_on_random_problems() {
    let third = methods(FluxName::ALL, &[Order::Third], LimiterName::VanLeer);
    never_fails(&third, 3000, 1);
}

/// At the one-cell limit itself (CFL 1), a strong collision can make
/// SSP-RK2's second stage fail on the first stage's faster speeds: the time
/// loop takes the step again on those speeds, counts it (`retaken_steps`,
/// also in `summary.json`), and the run ends `ok`. Problems 0..40 of
/// stream 1 hold four such runs of hllc-o2.
#[test]
fn steps_retaken_at_the_one_cell_limit_are_counted_and_end_ok() {
    let methods = methods(&[FluxName::Hllc], &[Order::Second], LimiterName::VanLeer);
    let runs = records(&methods, (40, 1), 100, 1.0, |_, _| {});
    let retaken: Vec<_> = runs.iter().filter(|r| r.retaken_steps > 0).collect();
    assert!(retaken.len() >= 2, "{}", retaken.len());
    assert!(runs.iter().all(|r| r.outcome == Outcome::Ok));
}
