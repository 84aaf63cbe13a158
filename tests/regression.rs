//! Regression against the exact solution: every flux of the flux table on
//! `seed`, `sod` and `toro2`, an L1(rho) bound at n = 100 and n = 400 and a
//! bound on the ratio L1(400)/L1(100), at the default CFL 0.8.
//!
//! The measured values are golden data (`tests/golden/regression.csv`, written
//! by `KFVS_BLESS=1 cargo test --release --test regression`, the one way to
//! change them). Bounds are one-sided, so that an improvement never fails: the
//! measured value plus 5% for the errors (tight enough that a change of scheme
//! behaviour shows, loose enough for a different libm or compiler) and plus
//! 0.03 for the ratios. A first-order scheme's L1 error on a problem with a
//! contact falls like n^-(1/2 ... 1): the ratio 0.41-0.45 measured here is an
//! observed order of about 0.6. A value more than 5% below the table is
//! reported (re-bless to record the improvement), not failed. Last, the exact
//! solver's vacuum threshold through the command line.

mod common;

use common::golden;
use common::*;
use kfvs::flux::FluxName::{self, *};

const CASES: [&str; 3] = ["seed", "sod", "toro2"];
const GOLDEN: &str = "regression.csv";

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

/// The gas-kinetic flux against Athena++ on the seed case (CFL 0.8, the
/// figures of issue 11, measured outside this repository): at n = 100, 400,
/// 3200 its HLLC at first order gives L1(rho) = 0.0179, 0.0077, 0.0020, its
/// PLM + VL2 at second order 0.0080, 0.0026, 0.00042. One-sided: gks at each
/// order and n at most Athena++'s value (an improvement must not fail).
/// Measured: 0.01422, 0.00584, 0.00140 and 0.00626, 0.00209, 0.000323.
#[test]
fn gks_on_the_seed_case_is_below_athena_at_every_grid() {
    let p = problem("seed");
    let athena = [
        (kfvs::scheme::Order::First, [0.0179, 0.0077, 0.0020]),
        (kfvs::scheme::Order::Second, [0.0080, 0.0026, 0.00042]),
    ];
    for (order, bounds) in athena {
        for (n, bound) in [100, 400, 3200].into_iter().zip(bounds) {
            let (_, l1) = solve_order(&p, Gks, order, n, 0.8);
            assert!(
                l1.rho <= bound,
                "{order:?} n = {n}: L1(rho) {} vs Athena++ {bound}",
                l1.rho
            );
        }
    }
}

#[test]
fn l1_density_bounds_and_convergence_ratios() {
    let cfl = kfvs::config::DEFAULT_CFL;
    let mut measured = Vec::new();
    for case in CASES {
        let p = problem(case);
        for &flux in FluxName::ALL {
            let (_, coarse) = solve(&p, flux, 100, cfl);
            let (_, fine) = solve(&p, flux, 400, cfl);
            measured.push((case, flux, coarse.rho, fine.rho));
        }
    }
    if golden::blessing() {
        let rows: Vec<Vec<String>> = measured
            .iter()
            .map(|(c, f, a, b)| {
                vec![
                    c.to_string(),
                    f.to_string(),
                    format!("{a:.6e}"),
                    format!("{b:.6e}"),
                ]
            })
            .collect();
        golden::write(GOLDEN, &["case", "flux", "l1_rho_100", "l1_rho_400"], &rows);
        return;
    }
    let table = golden::read(GOLDEN, &["case", "flux"]);
    for (case, flux, coarse, fine) in measured {
        let row = table.get(&format!("{case} {flux}")).unwrap_or_else(|| {
            panic!("{case} {flux}: not in tests/golden/{GOLDEN}; record it with KFVS_BLESS=1 cargo test --release --test regression")
        });
        let (e100, e400) = (row["l1_rho_100"], row["l1_rho_400"]);
        assert!(
            coarse <= 1.05 * e100,
            "{case} {flux} n=100: L1(rho) {coarse} > {e100} + 5%"
        );
        assert!(
            fine <= 1.05 * e400,
            "{case} {flux} n=400: L1(rho) {fine} > {e400} + 5%"
        );
        if coarse < 0.95 * e100 || fine < 0.95 * e400 {
            eprintln!(
                "{case} {flux}: L1(rho) {coarse}, {fine} is more than 5% below the golden {e100}, {e400}: re-bless to record the improvement"
            );
        }
        let ratio = fine / coarse;
        let golden_ratio = e400 / e100;
        assert!(
            ratio <= golden_ratio + 0.03,
            "{case} {flux}: L1(400)/L1(100) = {ratio}, golden {golden_ratio}"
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

/// The exact solver at the vacuum threshold, through the command line: a
/// problem whose data sit exactly at `u_R - u_L = 2 (c_L + c_R) / (gamma - 1)`
/// runs to the end with every flux, and converges to the
/// two-rarefactions-into-vacuum solution.
///
/// gamma = 1.1, rho = p = 1 each side, u = ∓ c / (gamma - 1) = ∓ 20.976176963403013:
/// the vacuum threshold to the last bit (Toro sec. 4.6). Once the Godunov flux gave
/// NaN at step 1 here (face states a rounding off the threshold).
const THRESHOLD: [&str; 4] = [
    "--left=1,-20.976176963403013,1",
    "--right=1,20.976176963403013,1",
    "--gamma",
    "1.1",
];

#[test]
fn the_gamma_1_1_threshold_runs_to_the_end_and_converges_to_the_vacuum_solution() {
    let dir = tempfile::tempdir().unwrap();
    let mut l1 = Vec::new();
    for n in ["20", "80", "320"] {
        let out = dir.path().join(n);
        let mut args = vec!["riemann", "--flux", "all", "--n", n, "--t-end", "0.01"];
        args.extend(THRESHOLD);
        args.extend(["--out", out.to_str().unwrap()]);
        let o = common::kfvs(&args);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(0), "n = {n}: {stderr}");
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap())
                .unwrap();
        assert_eq!(summary["exact_is_reference"], true);
        let runs = summary["runs"].as_array().unwrap();
        assert_eq!(runs.len(), kfvs::flux::FluxName::ALL.len(), "every flux");
        l1.push(
            runs.iter()
                .map(|run| {
                    assert_eq!(run["status"], "ok", "n = {n}: {run}");
                    let rho = run["l1"]["rho"].as_f64().unwrap();
                    assert!(rho.is_finite(), "n = {n}: {run}");
                    (run["flux"].as_str().unwrap().to_string(), rho)
                })
                .collect::<Vec<_>>(),
        );
    }
    // L1(rho) against the exact vacuum profile falls at each refinement (by 4) for
    // every flux: the runs converge to that solution.
    for (flux, rho) in &l1[0] {
        let errors: Vec<f64> = l1
            .iter()
            .map(|runs| runs.iter().find(|r| &r.0 == flux).unwrap().1)
            .collect();
        assert!(
            errors.windows(2).all(|e| e[1] < e[0]),
            "{flux}: {errors:?} from {rho}"
        );
    }
}
