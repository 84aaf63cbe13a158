//! The README's conclusions, checked against the committed CSVs of plots/
//! (made by `kfvs study precision --out plots/precision` and
//! `kfvs study stability --out plots/stability`). If a regeneration changes
//! what the data say, this test fails and the README must be rewritten.

use std::collections::HashMap;
use std::path::Path;

fn table(path: &str) -> Vec<HashMap<String, String>> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
    let mut r = csv::Reader::from_path(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let header: Vec<String> = r.headers().unwrap().iter().map(str::to_string).collect();
    r.records()
        .map(|rec| {
            header
                .iter()
                .cloned()
                .zip(rec.unwrap().iter().map(str::to_string))
                .collect()
        })
        .collect()
}

fn f(row: &HashMap<String, String>, key: &str) -> f64 {
    row[key].parse().unwrap_or(f64::NAN)
}

#[test]
fn work_precision_conclusions() {
    let rows = table("plots/precision/precision.csv");
    let at = |m: &str, n: usize| {
        rows.iter()
            .find(|r| r["method"] == m && r["n"] == n.to_string() && r["ppc"].is_empty())
            .unwrap_or_else(|| panic!("{m} n={n}"))
    };
    // The particle mode is noise-bound and costly: from n = 100 on, above the
    // finite-volume error of its flux at 100x the time or more.
    let particle_rows: Vec<_> = rows.iter().filter(|r| !r["ppc"].is_empty()).collect();
    assert!(particle_rows.len() >= 18, "particle lines present");
    for r in particle_rows {
        let e = f(r, "l1_rho");
        assert!(
            (1.4e-2..0.3).contains(&e),
            "{} ppc {} n {}: {e}",
            r["method"],
            r["ppc"],
            r["n"]
        );
        let n: usize = r["n"].parse().unwrap();
        let fv = at(&r["flux"], n);
        if n >= 100 {
            assert!(e > f(fv, "l1_rho"), "{} n {n}", r["method"]);
        }
        assert!(
            f(r, "seconds") > 10.0 * f(fv, "seconds"),
            "{} n {n}",
            r["method"]
        );
    }
    // The cheapest method to any error below 1e-2 is a second-order kinetic one.
    for target in [1e-2, 5e-3, 3e-3, 1e-3, 6e-4] {
        let best = rows
            .iter()
            .filter(|r| f(r, "l1_rho") <= target)
            .min_by(|a, b| f(a, "seconds").total_cmp(&f(b, "seconds")))
            .unwrap();
        assert!(
            ["kaniel-o2", "sanders-prendergast-o2"].contains(&best["method"].as_str()),
            "cheapest to {target}: {}",
            best["method"]
        );
    }
    // kaniel needs n = 3200 for 2.5e-3, kaniel-o2 only n = 400, at least 10x cheaper.
    assert!(f(at("kaniel", 3200), "l1_rho") < 2.6e-3);
    assert!(f(at("kaniel-o2", 400), "l1_rho") < 3.4e-3);
    assert!(f(at("kaniel", 3200), "seconds") > 10.0 * f(at("kaniel-o2", 400), "seconds"));
    for n in [100, 200, 400, 800, 1600, 3200] {
        // Godunov costs several times kaniel, Maxwell in between.
        let ratio = f(at("godunov", n), "seconds") / f(at("kaniel", n), "seconds");
        assert!(ratio > 4.0, "godunov/kaniel time at n={n}: {ratio}");
        let ratio = f(at("maxwell", n), "seconds") / f(at("kaniel", n), "seconds");
        assert!(ratio > 1.2, "maxwell/kaniel time at n={n}: {ratio}");
        // First-order Godunov is the most accurate first-order method at a given n.
        for m in ["kaniel", "maxwell", "sanders-prendergast"] {
            assert!(
                f(at("godunov", n), "l1_rho") < f(at(m, n), "l1_rho"),
                "{m} n={n}"
            );
        }
        // Second-order fluxes agree within 30%.
        let e: Vec<f64> = [
            "kaniel-o2",
            "maxwell-o2",
            "sanders-prendergast-o2",
            "godunov-o2",
        ]
        .iter()
        .map(|m| f(at(m, n), "l1_rho"))
        .collect();
        let (lo, hi) = e
            .iter()
            .fold((f64::MAX, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
        assert!(hi < 1.3 * lo, "second-order spread at n={n}: {e:?}");
        // The gas-kinetic flux is below all of them, and below Godunov at first order.
        let gks = f(at("gks-o2", n), "l1_rho");
        assert!(
            gks < lo.min(f(at("hllc-o2", n), "l1_rho")),
            "gks-o2 n={n}: {gks}"
        );
        assert!(
            f(at("gks", n), "l1_rho") < f(at("godunov", n), "l1_rho"),
            "gks n={n}"
        );
    }
}

/// The largest `key` (the swept CFL or n) of the stability study's `rows`
/// up to which every run of `method` on `case` is `ok`.
fn largest_ok(
    rows: &[HashMap<String, String>],
    method: &str,
    case: &str,
    key: &str,
) -> Option<f64> {
    let mut mine: Vec<_> = rows
        .iter()
        .filter(|r| r["method"] == method && r["case"] == case)
        .collect();
    mine.sort_by(|a, b| f(a, key).total_cmp(&f(b, key)));
    mine.iter()
        .take_while(|r| r["status"] == "ok")
        .last()
        .map(|r| f(r, key))
}

#[test]
fn stability_conclusions() {
    let rows = table("plots/stability/stability.csv");
    let largest_ok = |m: &str, case: &str| largest_ok(&rows, m, case, "cfl");
    let cases: Vec<String> = {
        let mut c: Vec<String> = rows.iter().map(|r| r["case"].clone()).collect();
        c.dedup();
        c.sort();
        c.dedup();
        c
    };
    assert_eq!(cases.len(), 12);
    // Godunov at first order: last ok CFL 1.0-1.2 on at least ten cases.
    let near_courant = cases
        .iter()
        .filter(|c| largest_ok("godunov", c).is_some_and(|v| (1.0..=1.2 + 1e-9).contains(&v)))
        .count();
    assert!(near_courant >= 10, "{near_courant}");
    // Maxwell ok on every case up to 1.3.
    for c in &cases {
        assert!(
            largest_ok("maxwell", c).is_some_and(|v| v >= 1.3 - 1e-9),
            "maxwell {c}"
        );
    }
    // Second order: past 1/2 everywhere; 1.0 and more but for
    // sanders-prendergast-o2, whose seed-case odd-even instability (above
    // CFL 0.697 where |u| is small, README) stops it at 0.8.
    for m in [
        "kaniel-o2",
        "maxwell-o2",
        "sanders-prendergast-o2",
        "godunov-o2",
        "hllc-o2",
    ] {
        let floor = if m == "sanders-prendergast-o2" {
            0.8
        } else {
            1.0
        };
        for c in &cases {
            assert!(
                largest_ok(m, c).is_some_and(|v| v >= floor - 1e-9),
                "{m} {c}"
            );
        }
    }
    assert!(largest_ok("sanders-prendergast-o2", "seed").is_some_and(|v| v < 0.9 + 1e-9));
    // The stable variant's time step puts the same runs past 1.0.
    for c in &cases {
        let v = largest_ok("sanders-prendergast-stable-o2", c);
        assert!(v.is_some_and(|v| v >= 1.1 - 1e-9), "{c}: {v:?}");
    }
    // The one failure at small CFL.
    assert!(rows
        .iter()
        .filter(|r| r["method"] == "sanders-prendergast" && r["case"] == "toro5")
        .all(|r| r["status"] == "oscillatory"));
    // No method goes negative on the vacuum case up to CFL 1 (godunov-o2 did
    // at 0.1 before the first-order flux correction).
    assert!(rows
        .iter()
        .filter(|r| r["case"] == "vacuum")
        .all(|r| r["status"] != "negative" || f(r, "cfl") > 1.0));
}

#[test]
fn stability_over_grids_conclusions() {
    let rows = table("plots/stability/stability-n.csv");
    let largest_ok = |m: &str, case: &str| largest_ok(&rows, m, case, "n");
    let row = |m: &str, case: &str, n: f64| {
        rows.iter()
            .find(|r| r["method"] == m && r["case"] == case && f(r, "n") == n)
            .unwrap()
    };
    assert!(rows.iter().all(|r| f(r, "cfl") == 0.8));
    let cases: std::collections::BTreeSet<&str> = rows.iter().map(|r| r["case"].as_str()).collect();
    assert_eq!(cases.len(), 12);
    // Godunov and HLLC: ok everywhere up to 6400.
    for m in ["godunov", "hllc", "godunov-o2", "hllc-o2"] {
        for c in &cases {
            assert_eq!(largest_ok(m, c), Some(6400.0), "{m} {c}");
        }
    }
    // toro5's outflow overshoot grows with n for the kinetic fluxes.
    for (m, n) in [
        ("kaniel", 200.0),
        ("maxwell", 200.0),
        ("kaniel-o2", 400.0),
        ("maxwell-o2", 1600.0),
        ("sanders-prendergast-o2", 3200.0),
    ] {
        assert_eq!(largest_ok(m, "toro5"), Some(n), "{m}");
    }
    let (k, mx) = (
        row("kaniel", "toro5", 6400.0),
        row("maxwell", "toro5", 6400.0),
    );
    assert!(
        (0.075..0.085).contains(&f(k, "overshoot")),
        "{}",
        f(k, "overshoot")
    );
    assert!((0.068..0.078).contains(&f(mx, "overshoot")));
    // No odd-even mode there: the indicator stays below 1e-3 of the range,
    // but for the gas-kinetic flux's small one (below 3e-3).
    let gks = |r: &&HashMap<String, String>| r["method"].starts_with("gks");
    let toro5 = rows.iter().filter(|r| r["case"] == "toro5");
    assert!(toro5
        .clone()
        .filter(|r| !gks(r))
        .all(|r| f(r, "odd_even") < 1e-3));
    assert!(toro5.clone().filter(gks).all(|r| f(r, "odd_even") < 3e-3));
    // gks: ok on every other case; on toro5 oscillatory at 400 ... 1600 only
    // (the overshoot between 5% and 6%), gks-o2 ok everywhere.
    for c in cases.iter().filter(|&&c| c != "toro5") {
        assert_eq!(largest_ok("gks", c), Some(6400.0), "gks {c}");
    }
    for c in &cases {
        assert_eq!(largest_ok("gks-o2", c), Some(6400.0), "gks-o2 {c}");
    }
    for n in [100.0, 200.0, 400.0, 800.0, 1600.0, 3200.0, 6400.0] {
        let r = row("gks", "toro5", n);
        let failing = (400.0..=1600.0).contains(&n);
        assert_eq!(r["status"] == "oscillatory", failing, "gks toro5 {n}");
        assert!(f(r, "overshoot") < 0.06, "gks toro5 {n}");
    }
    // The seed case: the original fails only at 6400, the stable variant never.
    for m in ["sanders-prendergast", "sanders-prendergast-o2"] {
        assert_eq!(largest_ok(m, "seed"), Some(3200.0), "{m}");
        let r = row(m, "seed", 6400.0);
        assert!(
            (0.26..0.30).contains(&f(r, "odd_even")),
            "{m}: {}",
            f(r, "odd_even")
        );
    }
    for m in [
        "sanders-prendergast-stable",
        "sanders-prendergast-stable-o2",
    ] {
        assert_eq!(largest_ok(m, "seed"), Some(6400.0), "{m}");
    }
}
