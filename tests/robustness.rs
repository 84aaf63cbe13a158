//! The robustness study (`kfvs::study::robustness`): random Riemann problems
//! with vacuum, near vacuum, strong shocks and generic data, every method.
//! First order never fails on them; second order does (issue 10), so the
//! default suite checks only what holds today: every first-order run ends
//! `ok`. The whole table is an ignored test.

use kfvs::flux::FluxName;
use kfvs::scheme::{LimiterName, Order};
use kfvs::study::robustness::{tally, Category, Outcome, Tally};

fn every_method() -> Vec<(FluxName, Order)> {
    let orders = [Order::First, Order::Second];
    orders
        .iter()
        .flat_map(|&o| FluxName::ALL.iter().map(move |&f| (f, o)))
        .collect()
}

fn table(t: &Tally, methods: &[(FluxName, Order)]) -> String {
    let mut s = String::new();
    for &(flux, order) in methods {
        let label = kfvs::driver::method_label(flux, order);
        for c in Category::ALL {
            let counts: Vec<String> = Outcome::ALL
                .iter()
                .map(|&o| format!("{} {}", o.name(), t.count(&label, c, o)))
                .collect();
            s += &format!("{label:<24} {:<13} {}\n", c.name(), counts.join("  "));
        }
    }
    s
}

/// Print the whole table: `KFVS_COUNT=3000 [KFVS_CFL=0.8] cargo test
/// --release --test robustness -- --ignored --nocapture`.
#[test]
#[ignore]
fn robustness_table() {
    let count = std::env::var("KFVS_COUNT")
        .ok()
        .and_then(|c| c.parse().ok())
        .unwrap_or(3000);
    let methods = every_method();
    let cfl: f64 = std::env::var("KFVS_CFL")
        .ok()
        .and_then(|c| c.parse().ok())
        .unwrap_or(0.8);
    let t = tally(
        &methods,
        LimiterName::VanLeer,
        count,
        1,
        100,
        |_| cfl,
        |_, _| {},
    );
    println!("{}", table(&t, &methods));
}

/// 200 problems (50 of each kind), every flux at first order, CFL 0.8: none
/// stops, turns non-finite or loses mass, momentum or energy (periodic: the
/// totals to round-off). The conservation check would catch a flux whose
/// `F+ + F-` is not `F`, or a boundary that leaks.
#[test]
fn first_order_never_fails_on_random_problems() {
    let methods: Vec<_> = FluxName::ALL.iter().map(|&f| (f, Order::First)).collect();
    let t = tally(
        &methods,
        LimiterName::VanLeer,
        200,
        2,
        100,
        |_| 0.8,
        |_, _| {},
    );
    let bad: Vec<_> = t
        .counts
        .iter()
        .filter(|((_, _, o), _)| *o != Outcome::Ok)
        .collect();
    assert!(bad.is_empty(), "{bad:?}\n{}", table(&t, &methods));
    assert_eq!(t.counts.values().sum::<usize>(), 200 * methods.len());
}
