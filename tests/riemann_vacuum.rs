//! The exact solver at the vacuum threshold, through the command line: a problem
//! whose data sit exactly at `u_R - u_L = 2 (c_L + c_R) / (gamma - 1)` runs to the
//! end with every flux, and converges to the two-rarefactions-into-vacuum solution.

mod common;

use common::kfvs;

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
        let o = kfvs(&args);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(0), "n = {n}: {stderr}");
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap())
                .unwrap();
        assert_eq!(summary["exact_is_reference"], true);
        let runs = summary["runs"].as_array().unwrap();
        assert_eq!(runs.len(), 5, "every flux");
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
