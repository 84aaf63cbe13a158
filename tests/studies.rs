//! The study commands on reduced ladders: files, headers, failures recorded,
//! bad input.

mod common;

use common::kfvs;

fn rows(path: &std::path::Path) -> Vec<csv::StringRecord> {
    csv::Reader::from_path(path)
        .unwrap()
        .records()
        .map(|r| r.unwrap())
        .collect()
}

#[test]
fn precision_study_writes_its_csv_and_figures() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let o = kfvs(&[
        "study",
        "precision",
        "--ladder",
        "25,50",
        "--repeats",
        "1",
        "--flux",
        "kaniel,godunov",
        "--out",
        out,
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let header = csv::Reader::from_path(dir.path().join("precision.csv"))
        .unwrap()
        .headers()
        .unwrap()
        .clone();
    for col in [
        "method", "n", "ppc", "seconds", "l1_rho", "l1_u", "l1_p", "l1_T",
    ] {
        assert!(header.iter().any(|h| h == col), "precision.csv lacks {col}");
    }
    let all = rows(&dir.path().join("precision.csv"));
    let fv = all.iter().filter(|r| r[5].is_empty()).count();
    assert_eq!(fv, 2 * 2 * 2, "2 fluxes x 2 orders x 2 grids");
    // The particle mode of the kinetic flux: 2 ppc values x 2 grids.
    assert_eq!(all.len() - fv, 2 * 2, "kaniel-particles lines");
    assert!(all
        .iter()
        .filter(|r| !r[5].is_empty())
        .all(|r| &r[0] == "kaniel-particles"));
    for f in ["precision.png", "precision-n.png"] {
        assert_eq!(&std::fs::read(dir.path().join(f)).unwrap()[..4], b"\x89PNG");
    }
    assert!(String::from_utf8_lossy(&o.stdout).contains("cheapest to L1(rho)"));
}

#[test]
fn stability_study_records_failures_and_goes_on() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    // CFL up to 3: the three-point scheme must fail somewhere.
    let o = kfvs(&[
        "study",
        "stability",
        "--cases",
        "toro3,seed",
        "--n",
        "50",
        "--cfl-min",
        "0.5",
        "--cfl-max",
        "3",
        "--cfl-step",
        "0.5",
        "--flux",
        "kaniel,godunov",
        "--order",
        "1",
        "--ladder",
        "25,50,100",
        "--out",
        out,
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let all = rows(&dir.path().join("stability.csv"));
    assert_eq!(all.len(), 2 * 2 * 6, "every run is a row, failed or not");
    let status = 4;
    assert!(
        all.iter().any(|r| &r[status] != "ok"),
        "something fails at CFL 3"
    );
    assert!(all.iter().any(|r| &r[status] == "ok"));
    let ladder = rows(&dir.path().join("stability-n.csv"));
    assert_eq!(ladder.len(), 2 * 2 * 3, "every case x method x n");
    assert!(ladder
        .iter()
        .all(|r| ["25", "50", "100"].contains(&&r[2]) && &r[3] == "0.8"));
    for png in ["stability.png", "stability-n.png"] {
        assert_eq!(
            &std::fs::read(dir.path().join(png)).unwrap()[..4],
            b"\x89PNG"
        );
    }
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("theory") && text.contains("kaniel"), "{text}");
    assert!(text.contains("largest n that stays ok (CFL 0.8)"), "{text}");
}

#[test]
fn order_study_prints_orders() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let o = kfvs(&[
        "study", "order", "--ladder", "50,100", "--flux", "sp", "--out", out,
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("fitted order"));
    assert_eq!(rows(&dir.path().join("order.csv")).len(), 4);
}

#[test]
fn particle_study_prints_its_table() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let o = kfvs(&[
        "study",
        "particles",
        "--ppc",
        "10,100",
        "--seeds",
        "1",
        "--n",
        "40",
        "--out",
        out,
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("| optimal | true |") && text.contains("rate"),
        "{text}"
    );
    // 3 samplings x 2 conserve x 2 ppc.
    assert_eq!(rows(&dir.path().join("particles.csv")).len(), 12);
    let o = kfvs(&["study", "particles", "--flux", "godunov"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn study_bad_input_exits_2() {
    let cases: [(&[&str], &str); 11] = [
        (&["study", "precision", "--ladder", ""], "ladder"),
        (&["study", "precision", "--limiter", "smooth"], "van-leer"),
        (&["study", "order", "--order", "4"], "order"),
        (
            &["study", "stability", "--cfl-min", "1", "--cfl-max", "0.5"],
            "cfl-min",
        ),
        (&["study", "stability", "--cases", "nowhere"], "valid cases"),
        (
            &["study", "order", "--case", "blast-waves"],
            "exact solution",
        ),
        (&["riemann", "--order", "4"], "valid orders are 1, 2 and 3"),
        (
            &["study", "vortex", "--order", "3"],
            "valid orders in 2D are 1 and 2",
        ),
        (
            &["run", "runs/explosion.toml", "--order", "1,3"],
            "valid orders in 2D are 1 and 2",
        ),
        (
            &["bench", "--dim", "2", "--order", "3"],
            "valid orders in 2D are 1 and 2",
        ),
        // Typed by clap: the value and the valid ones are named.
        (
            &["riemann", "--order", "2", "--limiter", "smooth"],
            "'smooth' for '--limiter <LIMITER>'\n  [possible values: minmod, van-leer",
        ),
    ];
    for (args, word) in cases {
        let o = kfvs(args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "kfvs {args:?}: {err}");
        assert!(err.contains(word), "kfvs {args:?}: {err}");
        assert!(!err.contains("panicked"));
    }
}

/// `kfvs study robustness` at a small count: every run of every method is in
/// `robustness.csv` with its problem, the counts table adds up, at the
/// default CFL nothing fails, and past the one-cell limit (CFL 1.5, second
/// order) the study finds the stops and prints a command that repeats one
/// exactly (the same step and cell).
#[test]
fn robustness_study_counts_every_run_and_its_commands_repeat_failures() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("ok");
    let o = kfvs(&[
        "study",
        "robustness",
        "--count",
        "24",
        "--seed",
        "3",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let runs = rows(&out.join("robustness.csv"));
    let methods = 2 * kfvs::flux::FluxName::ALL.len();
    assert_eq!(runs.len(), 24 * methods, "every problem with every method");
    assert!(runs.iter().all(|r| &r[11] == "ok"), "default CFL: all ok");
    let counts = rows(&out.join("robustness-counts.csv"));
    assert_eq!(counts.len(), methods * 4, "method x category");
    let sum: usize = counts.iter().map(|r| r[2].parse::<usize>().unwrap()).sum();
    assert_eq!(sum, runs.len(), "the ok column counts every run");
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains(&format!("0 of {} runs not ok", runs.len())),
        "{text}"
    );

    let past = dir.path().join("past");
    let o = kfvs(&[
        "study",
        "robustness",
        "--count",
        "8",
        "--cfl",
        "1.5",
        "--order",
        "2",
        "--flux",
        "kaniel",
        "--out",
        past.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let runs = rows(&past.join("robustness.csv"));
    let stopped = runs
        .iter()
        .find(|r| &r[11] == "stopped")
        .expect("CFL 1.5 stops some");
    let text = String::from_utf8_lossy(&o.stdout);
    let line = text.lines().find(|l| l.contains("kfvs riemann")).unwrap();
    let command = line.split_once(": kfvs ").unwrap().1;
    let repeat = dir.path().join("repeat");
    let mut args: Vec<&str> = command.split(' ').collect();
    args.extend(["--out", repeat.to_str().unwrap()]);
    let r = kfvs(&args);
    assert_eq!(r.status.code(), Some(3), "the repeated run stops too");
    let message = String::from_utf8_lossy(&r.stderr);
    let expected = format!("at step {} ", &stopped[12]);
    assert!(message.contains(&expected), "{message}");
    assert!(
        message.contains(&format!("in cell {} ", &stopped[13])),
        "{message}"
    );

    let bad = kfvs(&[
        "study",
        "robustness",
        "--count",
        "0",
        "--out",
        past.to_str().unwrap(),
    ]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--count"));
}
