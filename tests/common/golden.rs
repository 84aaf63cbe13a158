//! Golden data of the tests: one CSV per table under `tests/golden/`, with one
//! regeneration path. `KFVS_BLESS=1 cargo test --release --test NAME` makes
//! the test write what it measures into its file (and pass); without it the
//! test reads the file and compares. A value the table lacks fails the test
//! with the command that records it.

use std::collections::HashMap;
use std::path::PathBuf;

/// Whether this run records golden data instead of checking it.
pub fn blessing() -> bool {
    std::env::var("KFVS_BLESS").is_ok_and(|v| v == "1")
}

fn path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(name)
}

/// The rows of golden file `name`, keyed by the values of `key` columns
/// joined with spaces.
pub fn read(name: &str, key: &[&str]) -> HashMap<String, HashMap<String, f64>> {
    let p = path(name);
    let mut reader = csv::Reader::from_path(&p)
        .unwrap_or_else(|e| panic!("{}: {e}; record it with KFVS_BLESS=1", p.display()));
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    let mut out = HashMap::new();
    for row in reader.records() {
        let row = row.unwrap();
        let mut k = Vec::new();
        let mut values = HashMap::new();
        for (h, v) in header.iter().zip(row.iter()) {
            if key.contains(&h.as_str()) {
                k.push(v.to_string());
            } else {
                values.insert(h.clone(), v.parse().expect("a number"));
            }
        }
        out.insert(k.join(" "), values);
    }
    out
}

/// Write golden file `name` (under a temporary name, then renamed).
pub fn write(name: &str, header: &[&str], rows: &[Vec<String>]) {
    let p = path(name);
    let tmp = p.with_extension("csv.tmp");
    let mut w = csv::Writer::from_path(&tmp).unwrap();
    w.write_record(header).unwrap();
    for r in rows {
        w.write_record(r).unwrap();
    }
    w.flush().unwrap();
    drop(w);
    std::fs::rename(&tmp, &p).unwrap();
    eprintln!("blessed {}", p.display());
}

/// Errors measured on a coarse and a fine grid, one row per `key` (a flux,
/// a case), against golden file `name` of test file `test`: with
/// `KFVS_BLESS=1` they are recorded; otherwise each error must be at most its
/// golden value + 5% (one-sided: an improvement passes, and is reported), and
/// the convergence measure `rate(coarse, fine)` at least the golden one's
/// minus `slack`. A key the file lacks fails with the command that records it.
pub fn check_two_grids(
    name: &str,
    test: &str,
    measured: &[(String, f64, f64)],
    rate: fn(f64, f64) -> f64,
    slack: f64,
) {
    if blessing() {
        let rows: Vec<Vec<String>> = measured
            .iter()
            .map(|(k, a, b)| vec![k.clone(), format!("{a:.6e}"), format!("{b:.6e}")])
            .collect();
        write(name, &["key", "coarse", "fine"], &rows);
        return;
    }
    let table = read(name, &["key"]);
    for (key, coarse, fine) in measured {
        let row = table.get(key).unwrap_or_else(|| {
            panic!("{key}: not in tests/golden/{name}; record it with KFVS_BLESS=1 cargo test --release --test {test}")
        });
        let (a, b) = (row["coarse"], row["fine"]);
        assert!(
            *coarse <= 1.05 * a && *fine <= 1.05 * b,
            "{name} {key}: errors {coarse}, {fine} above the golden {a}, {b} + 5%"
        );
        assert!(
            rate(*coarse, *fine) >= rate(a, b) - slack,
            "{name} {key}: rate {} below the golden {} - {slack}",
            rate(*coarse, *fine),
            rate(a, b)
        );
        if *coarse < 0.95 * a || *fine < 0.95 * b {
            eprintln!("{name} {key}: errors {coarse}, {fine} more than 5% below the golden {a}, {b}: re-bless to record the improvement");
        }
    }
}
