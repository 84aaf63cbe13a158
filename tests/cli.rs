//! The command line as a user meets it: files, headers, exit codes, messages.

mod common;

use common::kfvs;

use std::path::Path;
use std::process::Output;

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn csv_rows(path: &Path) -> (Vec<String>, usize) {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header = r.headers().unwrap().iter().map(str::to_string).collect();
    (header, r.records().count())
}

#[test]
fn the_headline_command_writes_every_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let o = kfvs(&[
        "riemann",
        "--flux",
        "kaniel",
        "--n",
        "100",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("L1_rho") && stdout.contains("kaniel"),
        "{stdout}"
    );
    for f in ["kaniel.csv", "exact.csv"] {
        let (header, rows) = csv_rows(&out.join(f));
        assert_eq!(&header[..5], ["x", "rho", "u", "p", "T"], "{f}");
        assert_eq!(rows, 100, "{f}");
    }
    for f in ["density.png", "velocity.png", "temperature.png"] {
        let bytes = std::fs::read(out.join(f)).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{f}");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let run = &summary["runs"][0];
    assert_eq!(run["flux"], "kaniel");
    assert_eq!(run["status"], "ok");
    assert!(run["l1"]["rho"].as_f64().unwrap() > 0.0);
    assert!(run["steps"].as_u64().unwrap() > 0);
    let config = std::fs::read_to_string(out.join("config.toml")).unwrap();
    assert!(
        config.contains("flux = [\"kaniel\"]") && config.contains("n = 100"),
        "{config}"
    );
}

#[test]
fn a_scene_file_with_flags_over_it() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s");
    let o = kfvs(&[
        "run",
        "runs/seed.toml",
        "--n",
        "60",
        "--flux",
        "sp,godunov",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (_, rows) = csv_rows(&out.join("sanders-prendergast.csv"));
    assert_eq!(rows, 60, "--n overrides the scene's n");
    assert!(out.join("godunov.csv").is_file());
    assert!(
        !out.join("kaniel.csv").exists(),
        "--flux overrides the scheme's list"
    );
}

#[test]
fn bad_input_exits_2_naming_the_value() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x");
    let out = out.to_str().unwrap();
    let broken = dir.path().join("broken.toml");
    std::fs::write(&broken, "n = [oops\n").unwrap();
    let unknown = dir.path().join("unknown.toml");
    std::fs::write(&unknown, "n = 10\nwibble = 3\n").unwrap();
    let every = dir.path().join("every.toml");
    std::fs::write(&every, "case = \"sod\"\nevery = nan\n").unwrap();
    let blocked = dir.path().join("file");
    std::fs::write(&blocked, "").unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["riemann", "--left", "-1,0,1", "--out", out],
            "density rho = -1",
        ),
        (
            vec!["riemann", "--right", "1,0,0", "--out", out],
            "pressure p = 0",
        ),
        (
            vec!["riemann", "--case", "sod", "--gamma", "1.0", "--out", out],
            "gamma = 1",
        ),
        (
            vec![
                "riemann", "--gamma", "3.5", "--flux", "maxwell", "--out", out,
            ],
            "gamma <= 3",
        ),
        (vec!["riemann", "--n", "1", "--out", out], "n = 1"),
        (vec!["riemann", "--cfl", "0", "--out", out], "cfl = 0"),
        (vec!["riemann", "--cfl", "-0.5", "--out", out], "cfl = -0.5"),
        (vec!["riemann", "--t-end", "0", "--out", out], "t-end = 0"),
        (vec!["riemann", "--x0", "1.5", "--out", out], "x0 = 1.5"),
        (vec!["riemann", "--every", "0", "--out", out], "every = 0"),
        (vec!["riemann", "--every", "-1", "--out", out], "every = -1"),
        (
            vec!["riemann", "--history-every", "0", "--out", out],
            "history-every = 0",
        ),
        (
            vec!["run", every.to_str().unwrap()],
            "every.toml:2: every = NaN",
        ),
        (
            vec!["riemann", "--domain", "1,0", "--out", out],
            "domain = 1,0",
        ),
        (
            vec!["riemann", "--flux", "nonsense", "--out", out],
            "valid are kaniel",
        ),
        (
            vec!["riemann", "--case", "nonsense", "--out", out],
            "seed, sod",
        ),
        (
            vec!["riemann", "--boundary", "sticky", "--out", out],
            "sticky",
        ),
        (
            vec!["riemann", "--boundary", "periodic,reflective", "--out", out],
            "both sides",
        ),
        (vec!["riemann", "--left", "1,0", "--out", out], "RHO,U,P"),
        (
            vec!["riemann", "--out", blocked.to_str().unwrap()],
            "output folder",
        ),
        (vec!["run", broken.to_str().unwrap()], "broken.toml:1"),
        (
            vec!["run", unknown.to_str().unwrap()],
            "unknown.toml:2: unknown field `wibble`",
        ),
        (vec!["run", "no-such-scene.toml"], "no-such-scene.toml"),
        (vec!["bench", "--flux", "nonsense"], "nonsense"),
        (vec!["bench", "--n", "1"], "--n = 1"),
        (vec!["bench", "--dim", "3"], "--dim = 3"),
        (vec!["bench", "--dim", "2", "--n", "100000"], "GB"),
        (
            vec![
                "bench",
                "--dim",
                "2",
                "--n",
                "8",
                "--mode",
                "particles",
                "--order",
                "2",
            ],
            "--order",
        ),
    ];
    for (args, word) in cases {
        let o = kfvs(&args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "kfvs {args:?}: {err}");
        assert!(!err.contains("panicked"), "kfvs {args:?}: {err}");
        assert!(
            err.contains(word),
            "kfvs {args:?}: message does not name {word:?}: {err}"
        );
        assert_eq!(
            err.trim()
                .lines()
                .filter(|l| l.starts_with("error"))
                .count(),
            1,
            "one line: {err}"
        );
    }
}

#[test]
fn a_run_that_blows_up_exits_3_and_keeps_its_last_good_step() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("b");
    let o = kfvs(&[
        "riemann",
        "--case",
        "toro3",
        "--flux",
        "godunov",
        "--cfl",
        "1.6",
        "--out",
        out.to_str().unwrap(),
    ]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(
        err.contains("warning: cfl = 1.6"),
        "a CFL above 1 is warned about: {err}"
    );
    assert!(
        err.contains("step") && err.contains("cell") && err.contains("t = "),
        "{err}"
    );
    let (_, rows) = csv_rows(&out.join("godunov.csv"));
    assert_eq!(rows, 100);
    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
    assert!(summary.contains("\"failed\""), "{summary}");
}

#[test]
fn bench_prints_cells_per_second() {
    let o = kfvs(&[
        "bench",
        "--flux",
        "maxwell",
        "--n",
        "2000",
        "--steps",
        "5",
        "--repeats",
        "3",
        "--threads",
        "2",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let line = String::from_utf8_lossy(&o.stdout);
    let rate: f64 = line
        .split_whitespace()
        .find_map(|w| w.strip_prefix("cells_per_s="))
        .expect("cells_per_s=<number>")
        .parse()
        .unwrap();
    assert!(rate > 0.0, "{line}");
}

#[test]
fn bench_dim_2_prints_cells_per_second_and_bytes_per_cell() {
    let o = kfvs(&[
        "bench",
        "--dim",
        "2",
        "--flux",
        "kaniel",
        "--n",
        "96",
        "--steps",
        "3",
        "--repeats",
        "1",
        "--threads",
        "2",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let line = String::from_utf8_lossy(&o.stdout);
    let value = |key: &str| -> f64 {
        line.split_whitespace()
            .find_map(|w| w.strip_prefix(key))
            .unwrap_or_else(|| panic!("{key}<number> in {line}"))
            .parse()
            .unwrap()
    };
    assert!(value("cells_per_s=") > 0.0, "{line}");
    // Two states of four f64, ghost layers included: 64 (100/96)^2 = 69.4.
    assert!((value("bytes_per_cell=") - 69.4).abs() < 0.1, "{line}");
    assert_eq!(value("cells="), 9216.0);
    // Godunov and second order run in 2D too, and the line says which order ran.
    let o = kfvs(&[
        "bench",
        "--dim",
        "2",
        "--flux",
        "godunov",
        "--order",
        "2",
        "--limiter",
        "mc",
        "--n",
        "24",
        "--steps",
        "2",
        "--repeats",
        "1",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let line = String::from_utf8_lossy(&o.stdout);
    assert!(
        line.contains("flux=godunov order=2 ") && line.contains("steps=2 "),
        "{line}"
    );
    // Particle mode in 2D prints particles_per_s too.
    let o = kfvs(&[
        "bench",
        "--dim",
        "2",
        "--mode",
        "particles",
        "--ppc",
        "20",
        "--n",
        "24",
        "--steps",
        "2",
        "--repeats",
        "1",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let line = String::from_utf8_lossy(&o.stdout);
    assert!(
        line.contains("dim=2 ") && line.contains("mode=particles ppc=20 "),
        "{line}"
    );
    let rate: f64 = line
        .split_whitespace()
        .find_map(|w| w.strip_prefix("particles_per_s="))
        .unwrap()
        .parse()
        .unwrap();
    assert!(rate > 0.0, "{line}");
}

/// A near miss gets the nearest valid name: a flux (flag and scene file),
/// a 1D and a 2D case, a study case, a scene key and a limiter in a file
/// (serde's unknown field and variant); a name far from every valid one gets
/// no guess. Each still exits 2 with the list of valid names.
#[test]
fn near_misses_are_answered_with_the_nearest_name() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let o = out.to_str().unwrap();
    let file = |name: &str, text: &str| {
        let path = dir.path().join(name);
        std::fs::write(&path, text).unwrap();
        path.to_str().unwrap().to_string()
    };
    let key = file("key.toml", "case = \"sod\"\nfluxx = \"kaniel\"\n");
    let limiter = file("limiter.toml", "order = 2\nlimiter = \"minmd\"\n");
    let flux = file("flux.toml", "flux = \"maxwel\"\n");
    let plane = file("plane.toml", "dim = 2\ncase = \"explosoin\"\n");
    let cases: [(&[&str], &str); 8] = [
        (
            &["riemann", "--flux", "kanel", "--out", o],
            "did you mean kaniel?",
        ),
        (
            &["riemann", "--case", "toro1_sonc", "--out", o],
            "did you mean toro1-sonic?",
        ),
        (&["run", &key, "--out", o], "did you mean flux?"),
        (&["run", &limiter, "--out", o], "did you mean minmod?"),
        (&["run", &flux, "--out", o], "did you mean maxwell?"),
        (&["run", &plane, "--out", o], "did you mean explosion?"),
        (
            &["study", "order", "--case", "density-wav", "--out", o],
            "did you mean density-wave?",
        ),
        (&["riemann", "--flux", "roe", "--out", o], "valid are"),
    ];
    for (args, hint) in cases {
        let r = kfvs(args);
        let err = stderr(&r);
        assert_eq!(r.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(hint), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: one line: {err}");
        assert!(!out.exists(), "{args:?} wrote {out:?}");
    }
    assert!(!stderr(&kfvs(&["riemann", "--flux", "roe", "--out", o])).contains("did you mean"));
}

/// `--quiet` prints nothing (the files are written as always); `--verbose`
/// also prints each row of `history.csv` as it comes (one line per row, its
/// method, step, time, time step and mass those of the file), which the
/// default does not; both print a progress line (with the ETA) per method.
#[test]
fn quiet_prints_nothing_and_verbose_echoes_the_history() {
    let dir = tempfile::tempdir().unwrap();
    let run = |name: &str, flag: &str| {
        let out = dir.path().join(name);
        let o = out.to_str().unwrap();
        let scene = ["run", "runs/explosion.toml", "--nx", "64", "--ny", "64"];
        let args = [&scene[..], &["--flux", "kaniel,maxwell", "--out", o, flag]].concat();
        let r = kfvs(&args[..args.len() - usize::from(flag.is_empty())]);
        assert!(r.status.success(), "{flag}: {}", stderr(&r));
        assert!(out.join("summary.json").is_file() && out.join("history.csv").is_file());
        (String::from_utf8_lossy(&r.stdout).into_owned(), stderr(&r))
    };
    let (stdout, stderr_quiet) = run("quiet", "--quiet");
    assert_eq!((stdout.as_str(), stderr_quiet.as_str()), ("", ""));
    let (normal_out, normal) = run("normal", "");
    assert!(normal_out.contains("cells_per_s"), "{normal_out}");
    let (_, verbose) = run("verbose", "--verbose");
    let progress = |text: &str| text.lines().filter(|l| l.contains("ETA")).count();
    assert!(
        progress(&normal) >= 4 && progress(&verbose) >= 4,
        "{normal}"
    );
    let rows = |text: &str| -> Vec<String> {
        let echoed = text.lines().filter(|l| l.contains(" dt = "));
        echoed.map(String::from).collect()
    };
    assert!(rows(&normal).is_empty(), "{normal}");
    let history = std::fs::read_to_string(dir.path().join("verbose/history.csv")).unwrap();
    let file: Vec<&str> = history.lines().skip(1).collect();
    let echoed = rows(&verbose);
    assert_eq!(echoed.len(), file.len(), "one line per row");
    for (line, row) in echoed.iter().zip(&file) {
        let cols: Vec<&str> = row.split(',').collect();
        let number = |k: usize| cols[k].parse::<f64>().unwrap();
        let (t, dt, mass) = (number(2), number(3), number(4));
        let expected = format!(
            "{}: step {} t = {t:.6e} dt = {dt:.6e} mass = {mass:.12e}",
            cols[0], cols[1]
        );
        assert!(line.starts_with(&expected), "{line} against {expected}");
    }
    let r = kfvs(&["--quiet", "--verbose", "riemann"]);
    assert_eq!(r.status.code(), Some(2), "{}", stderr(&r));
}

/// Every flag of `riemann`, `run`, `bench` and the studies says its default
/// in `--help` (clap's `[default: ...]` or the help line's "default"), and
/// the numbers the 1D/2D scene flags give are the library's own constants.
#[test]
fn every_help_gives_the_defaults() {
    let help = |args: &[&str]| {
        let r = kfvs(&[args, &["--help"]].concat());
        assert!(r.status.success());
        String::from_utf8_lossy(&r.stdout).into_owned()
    };
    let commands: [&[&str]; 6] = [
        &["riemann"],
        &["run"],
        &["bench"],
        &["study", "order"],
        &["study", "precision"],
        &["study", "robustness"],
    ];
    for command in commands {
        let text = help(command);
        // Each option's block: from its `--name` line to the next.
        let blocks = text.split("\n  -").skip(1);
        for block in blocks {
            let name = block.split_whitespace().next().unwrap_or("");
            if ["-help", "-restart", "-quiet", "-verbose", "h,", "V,"].contains(&name) {
                continue;
            }
            assert!(
                block.contains("default") || block.contains("Default"),
                "{command:?} -{name} gives no default:\n{block}"
            );
        }
    }
    let riemann = help(&["riemann"]);
    for expected in [
        format!("(default {})", kfvs::config::DEFAULT_N),
        format!("(default {};", kfvs::config::DEFAULT_CFL),
        format!("(default {};", kfvs::config::DEFAULT_THREADS),
        format!("default {})", kfvs::particles::DEFAULT_PPC),
        format!("(default {})", kfvs::particles::DEFAULT_SEED),
        format!("(default {})", kfvs::config::DEFAULT_MAX_STEPS),
        format!("{} (default)", kfvs::config::DEFAULT_CASE),
    ] {
        assert!(
            riemann.contains(&expected),
            "riemann --help lacks {expected:?}:\n{riemann}"
        );
    }
}
