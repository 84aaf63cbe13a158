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
