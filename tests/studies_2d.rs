//! The 2D study commands (`kfvs study quirk`, `kfvs study vortex`) on
//! reduced sizes: files, headers, what the numbers say, bad input. The
//! default runs, compared with the committed outputs in plots/, are ignored
//! (seconds in release, longer in debug).

mod common;

use std::collections::HashMap;
use std::path::Path;

use common::kfvs;
use kfvs::flux::FluxName;

fn read_csv(path: &Path) -> (Vec<String>, Vec<csv::StringRecord>) {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header = r.headers().unwrap().iter().map(String::from).collect();
    (header, r.records().map(|r| r.unwrap()).collect())
}

fn is_png(path: &Path) -> bool {
    std::fs::read(path).is_ok_and(|b| b.starts_with(b"\x89PNG"))
}

/// Growth factor (final / seed of max_rel_rho) per method from quirk.csv.
fn growth(rows: &[csv::StringRecord]) -> HashMap<String, f64> {
    let mut first_last: HashMap<String, (f64, f64)> = HashMap::new();
    for r in rows {
        let v: f64 = r[2].parse().unwrap();
        first_last
            .entry(r[0].to_string())
            .and_modify(|e| e.1 = v)
            .or_insert((v, v));
    }
    first_last
        .into_iter()
        .map(|(m, (seed, last))| (m, last / seed))
        .collect()
}

/// Quirk's test at 100 x 10 with 3 samples (a tenth of a second in release).
/// Measured growth factors at this size: godunov 1.16e2, hllc 7.90e1 (HLLC
/// has Godunov's odd-even instability, Quirk 1994); kaniel 3.98e-3, maxwell
/// 4.40e-3, sanders-prendergast 8.90e-3. Bounds: each Riemann-solver flux > 10
/// (about a tenth of the measured), every kinetic splitting < 0.1 (11 times the
/// worst measured), so the Riemann solvers' factors exceed each kinetic one by
/// 100 at least.
#[test]
fn quirk_study_writes_its_files_and_godunov_grows_the_seed() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let o = kfvs(&[
        "study",
        "quirk",
        "--nx",
        "100",
        "--ny",
        "10",
        "--samples",
        "3",
        "--out",
        out,
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (header, rows) = read_csv(&dir.path().join("quirk.csv"));
    assert_eq!(header, ["method", "t", "max_rel_rho", "max_abs_v"]);
    // Every flux x (t = 0 and 3 samples).
    assert_eq!(rows.len(), FluxName::ALL.len() * 4);
    let last_t: f64 = rows[3][1].parse().unwrap();
    assert_eq!(last_t, 2.5, "the last sample is the case's end time");
    let g = growth(&rows);
    let (kinetic, riemann): (Vec<FluxName>, Vec<FluxName>) =
        FluxName::ALL.iter().partition(|f| f.is_kinetic());
    for r in &riemann {
        assert!(g[r.as_str()] > 10.0, "{r}: {g:?}");
        for m in &kinetic {
            assert!(g[m.as_str()] < 0.1, "{m}: {g:?}");
            assert!(g[r.as_str()] > 100.0 * g[m.as_str()], "{r} vs {m}: {g:?}");
        }
    }
    for f in ["quirk.png", "quirk-v.png"] {
        assert!(is_png(&dir.path().join(f)), "{f}");
    }
    let text = std::fs::read_to_string(dir.path().join("quirk.txt")).unwrap();
    assert!(
        text.contains(
            "conclusion: godunov x1.2e2, hllc x7.9e1, gks x2.2e1 grow the perturbation; the kinetic splittings damp it"
        ),
        "{text}"
    );
    assert!(String::from_utf8_lossy(&o.stdout).contains(&text));
}

/// The vortex on 16 and 32 cells per side (a tenth of a second in release).
/// Measured rates between them: first order 0.885 ... 0.914, second order
/// 1.658 ... 1.766. Bounds: above 0.8 and 1.5 (about 0.1 and 0.15 below the
/// lowest measured).
#[test]
fn vortex_study_writes_its_files_with_positive_rates() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let o = kfvs(&[
        "study",
        "vortex",
        "--ladder",
        "16,32",
        "--repeats",
        "1",
        "--out",
        out,
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (header, rows) = read_csv(&dir.path().join("vortex.csv"));
    for col in ["method", "n", "t_end", "l1_rho", "wall_seconds", "status"] {
        assert!(header.iter().any(|h| h == col), "vortex.csv lacks {col}");
    }
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (method, n, t_end, l1) = (col("method"), col("n"), col("t_end"), col("l1_rho"));
    // Every flux x 2 orders x 2 grids.
    assert_eq!(rows.len(), FluxName::ALL.len() * 2 * 2);
    for pair in rows.chunks(2) {
        assert_eq!(&pair[0][method], &pair[1][method]);
        assert_eq!((&pair[0][n], &pair[1][n]), ("16", "32"));
        let (e16, e32): (f64, f64) = (pair[0][l1].parse().unwrap(), pair[1][l1].parse().unwrap());
        let rate = (e16 / e32).log2();
        let second = pair[0][method].ends_with("-o2");
        assert_eq!(&pair[0][t_end], if second { "1.0" } else { "0.25" });
        // gks-o2 is first order in time in 2D (no derivatives along the face
        // in its one-stage flux; README, "The gas-kinetic flux"): measured 1.29.
        let bound = match (second, pair[0][method].starts_with("gks")) {
            (true, false) => 1.5,
            (true, true) => 1.1,
            (false, _) => 0.8,
        };
        assert!(rate > bound, "{}: rate {rate}", &pair[0][method]);
    }
    for f in ["vortex.png", "vortex-time.png"] {
        assert!(is_png(&dir.path().join(f)), "{f}");
    }
    let text = std::fs::read_to_string(dir.path().join("vortex.txt")).unwrap();
    assert!(
        text.contains("fitted rate") && text.contains("godunov-o2"),
        "{text}"
    );
}

#[test]
fn study_2d_bad_input_exits_2() {
    let cases: [(&[&str], &str); 9] = [
        (&["study", "quirk", "--flux", "roe"], "unknown flux"),
        (&["study", "quirk", "--samples", "0"], "--samples"),
        (&["study", "quirk", "--ny", "1"], "--ny"),
        (&["study", "quirk", "--order", "3"], "valid orders"),
        (&["study", "quirk", "--cfl", "-1"], "--cfl"),
        (
            &["study", "vortex", "--ladder", "32"],
            "at least two grid sizes",
        ),
        (&["study", "vortex", "--ladder", "32,32"], "distinct"),
        (&["study", "vortex", "--flux", "kaniel,roe"], "unknown flux"),
        (&["study", "vortex", "--t-end", "-1"], "--t-end"),
    ];
    for (args, word) in cases {
        let dir = tempfile::tempdir().unwrap();
        let mut all = args.to_vec();
        all.extend(["--out", dir.path().to_str().unwrap()]);
        let o = kfvs(&all);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "kfvs {args:?}: {err}");
        assert!(err.contains(word), "kfvs {args:?}: {err}");
        assert!(!err.contains("panicked"));
        // Nothing was run: no files.
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            0,
            "{args:?}"
        );
    }
}

/// The committed plots/quirk and plots/vortex are what the documented
/// commands (`kfvs study quirk --out plots/quirk`, `kfvs study vortex --out
/// plots/vortex`) write: every column but the wall times, bit for bit (the
/// runs are deterministic). `cargo test --release --test studies_2d -- --ignored`.
#[test]
#[ignore = "the default runs: about 10 s in release"]
fn committed_2d_study_outputs_are_what_the_commands_write() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("plots");
    for (study, file) in [("quirk", "quirk.csv"), ("vortex", "vortex.csv")] {
        let dir = tempfile::tempdir().unwrap();
        let o = kfvs(&["study", study, "--out", dir.path().to_str().unwrap()]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let (header, fresh) = read_csv(&dir.path().join(file));
        let (committed_header, committed) = read_csv(&root.join(study).join(file));
        assert_eq!(header, committed_header, "{file}");
        assert_eq!(fresh.len(), committed.len(), "{file}");
        let timing = header.iter().position(|h| h == "wall_seconds");
        for (a, b) in fresh.iter().zip(&committed) {
            for (k, (x, y)) in a.iter().zip(b.iter()).enumerate() {
                if Some(k) != timing {
                    assert_eq!(x, y, "{file}: {:?} vs {:?}", a, b);
                }
            }
        }
    }
}
