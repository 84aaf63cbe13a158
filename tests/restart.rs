//! Runs stopped by SIGINT or SIGTERM and continued with `kfvs run --restart`:
//! the stopped run's folder holds only complete files, a checkpoint and a
//! `summary.json` that says `interrupted`; the restart leaves exactly what an
//! uninterrupted run writes (every file byte for byte, `summary.json` field by
//! field but the wall-time ones). The stop at a chosen step is the test hook
//! `KFVS_INTERRUPT_AT_STEP` ([`kfvs::interrupt`]); one test sends a real
//! signal at a random moment.

mod common;

use std::path::Path;
use std::process::{Command, Output};
use std::time::Duration;

use common::{complete, spawn_kfvs, walk};
use serde_json::Value;

/// `kfvs ARGS --out OUT`, stopped after the process's `stop_after`-th step
/// when given.
fn run(args: &[&str], out: &Path, stop_after: Option<usize>) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_kfvs"));
    command.args(args).arg("--out").arg(out);
    if let Some(n) = stop_after {
        command.env("KFVS_INTERRUPT_AT_STEP", n.to_string());
    }
    command.current_dir(env!("CARGO_MANIFEST_DIR"));
    command.output().expect("the binary runs")
}

fn restart(out: &Path, flags: &[&str]) -> Output {
    let dir = out.to_str().unwrap();
    common::kfvs(&[&["run", "--restart", dir][..], flags].concat())
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn summary(dir: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(dir.join("summary.json")).unwrap()).unwrap()
}

/// Steps of each run of a folder's summary.
fn steps(dir: &Path) -> Vec<usize> {
    let runs = summary(dir)["runs"].as_array().unwrap().clone();
    runs.iter()
        .map(|r| r["steps"].as_u64().unwrap() as usize)
        .collect()
}

/// Every file of `dir` but its manifest (the folder's record of what to
/// remove), by path.
fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = walk(dir)
        .into_iter()
        .filter(|p| p.file_name().unwrap() != ".kfvs-files")
        .map(|p| p.strip_prefix(dir).unwrap().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// The files of [`names`] with their bytes.
fn contents(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let read = |name: String| (std::fs::read(dir.join(&name)).unwrap(), name);
    names(dir)
        .into_iter()
        .map(read)
        .map(|(b, n)| (n, b))
        .collect()
}

/// `summary.json` without the wall-time fields.
fn without_wall(mut summary: Value) -> Value {
    for run in summary["runs"].as_array_mut().unwrap() {
        let run = run.as_object_mut().unwrap();
        run.remove("wall_seconds");
        run.remove("cells_per_s");
    }
    summary
}

/// `dir` holds what `reference` does: every file byte for byte, `summary.json`
/// but its wall-time fields.
fn assert_same(reference: &Path, dir: &Path, what: &str) {
    assert_eq!(names(reference), names(dir), "{what}: the files");
    for name in names(reference).iter().filter(|n| *n != "summary.json") {
        let [x, y] = [reference, dir].map(|d| std::fs::read(d.join(name)).unwrap());
        assert!(x == y, "{what}: {name} differs");
    }
    assert_eq!(
        without_wall(summary(reference)),
        without_wall(summary(dir)),
        "{what}: summary.json"
    );
}

/// Run `args` uninterrupted into `dir/reference`; then, for each step count
/// `stops` gives from the reference's steps per run, into `dir/run` stopped
/// after that many steps (exit 143, a checkpoint, the stopped run recorded
/// `interrupted`, every file complete) and continued with `--restart`: the
/// folder then holds what the reference does.
fn stop_and_restart(args: &[&str], stops: impl Fn(&[usize]) -> Vec<usize>) {
    let dir = tempfile::tempdir().unwrap();
    let (reference, out) = (dir.path().join("reference"), dir.path().join("run"));
    // Both written as `run`, so that config.toml and summary.json name the same folder.
    let first = run(args, &out, None);
    assert!(first.status.success(), "{args:?}: {}", stderr(&first));
    std::fs::rename(&out, &reference).unwrap();
    for n in stops(&steps(&reference)) {
        let what = format!("{args:?} stopped after step {n}");
        let stopped = run(args, &out, Some(n));
        assert_eq!(
            stopped.status.code(),
            Some(143),
            "{what}: {}",
            stderr(&stopped)
        );
        assert!(
            stderr(&stopped).contains("--restart"),
            "{what}: {}",
            stderr(&stopped)
        );
        assert!(out.join("checkpoint.bin").is_file(), "{what}");
        let runs = summary(&out)["runs"].as_array().unwrap().clone();
        assert_eq!(runs.last().unwrap()["status"], "interrupted", "{what}");
        assert_eq!(steps(&out).iter().sum::<usize>(), n, "{what}");
        assert!(walk(&out).iter().all(|p| complete(p)), "{what}");
        let again = restart(&out, &[]);
        assert!(again.status.success(), "{what}: {}", stderr(&again));
        assert!(!out.join("checkpoint.bin").exists(), "{what}");
        assert_same(&reference, &out, &what);
    }
}

/// 1D, finite volume at both orders: stopped in the first run, in a
/// second-order run (SSP-RK2, its counters), and at its first step.
#[test]
fn a_1d_run_stopped_and_restarted_is_the_uninterrupted_run() {
    let args = [
        "riemann",
        "--case",
        "sod",
        "--flux",
        "kaniel,hllc",
        "--order",
        "1,2",
        "--n",
        "120",
    ];
    stop_and_restart(&args, |s| {
        vec![s[0] / 2, s[0] + s[1] + s[2] / 3, s[0] + s[1]]
    });
}

/// 2D with snapshots (VTK, cuts, the ParaView series): stopped between two
/// snapshots of the first run and in the second.
#[test]
fn a_2d_run_with_snapshots_stopped_and_restarted_is_the_uninterrupted_run() {
    let args = [
        "run",
        "runs/explosion.toml",
        "--nx",
        "30",
        "--ny",
        "30",
        "--every",
        "0.04",
        "--flux",
        "kaniel,hllc",
        "--order",
        "1,2",
    ];
    stop_and_restart(&args, |s| vec![s[0] / 2 + 1, s[0] + s[1] + s[2] / 2]);
}

/// Particle mode past the one-cell limit (the finite-volume companion at its
/// own CFL) and the hybrid (1D with snapshots): stopped in the companion and
/// in the particle runs, whose step key, counters and bin reach the
/// checkpoint carries.
#[test]
fn particle_and_hybrid_runs_stopped_and_restarted_are_the_uninterrupted_runs() {
    let particles = [
        "riemann",
        "--flux",
        "kaniel,maxwell",
        "--n",
        "100",
        "--mode",
        "particles",
        "--ppc",
        "40",
        "--cfl",
        "2",
    ];
    stop_and_restart(&particles, |s| {
        vec![s[0] / 2, s[0] + s[1] / 2, s[0] + s[1] + s[2] + 3]
    });
    let hybrid = [
        "run",
        "runs/seed-hybrid.toml",
        "--n",
        "100",
        "--ppc",
        "40",
        "--every",
        "0.05",
    ];
    stop_and_restart(&hybrid, |s| vec![s[0] + s[1] / 2]);
    let plane = [
        "run",
        "runs/explosion-hybrid.toml",
        "--nx",
        "24",
        "--ny",
        "24",
        "--ppc",
        "20",
        "--every",
        "0.05",
    ];
    stop_and_restart(&plane, |s| vec![s[0] / 2 + 1]);
}

/// A real SIGTERM at a random moment of a 2D run with snapshots: every file
/// left is complete, the exit code is 143, and the restart gives the
/// uninterrupted run's files bit for bit. SIGINT exits 130.
///
/// The moment is a random fraction (0.3 to 0.7) of the uninterrupted run's
/// measured wall time, so the test does not depend on the machine's speed
/// (a fixed 60 to 460 ms missed a run of 70 ms on a fast machine). A run
/// that finished before the signal (exit 0: the machine was less loaded than
/// when the reference ran) is tried again with half the delay, at most four
/// times; the handlers are installed after parsing the scene, a few
/// milliseconds into a run of about 150 ms.
#[test]
fn a_real_signal_at_a_random_moment_stops_cleanly_and_the_restart_is_exact() {
    let dir = tempfile::tempdir().unwrap();
    let (reference, out) = (dir.path().join("reference"), dir.path().join("run"));
    let args = [
        "run",
        "runs/explosion.toml",
        "--nx",
        "200",
        "--ny",
        "200",
        "--every",
        "0.02",
        "--flux",
        "kaniel",
        "--order",
        "1",
    ];
    let clock = std::time::Instant::now();
    assert!(run(&args, &out, None).status.success());
    let wall_ms = clock.elapsed().as_secs_f64() * 1e3;
    std::fs::rename(&out, &reference).unwrap();
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap();
    let fraction = 0.3 + 0.4 * f64::from(nanos.subsec_nanos() % 1000) / 1000.0;
    let random_ms = (fraction * wall_ms) as u64;
    for (signal, code) in [("TERM", 143), ("INT", 130)] {
        let mut delay_ms = random_ms;
        let stopped = (0..4).any(|_| {
            let mut child = spawn_kfvs(&args, &out);
            std::thread::sleep(Duration::from_millis(delay_ms));
            let pid = child.id().to_string();
            Command::new("kill")
                .args([&format!("-{signal}"), &pid])
                .status()
                .unwrap();
            let exit = child.wait().unwrap().code();
            for path in walk(&out) {
                assert!(
                    complete(&path),
                    "SIG{signal} after {delay_ms} ms left {path:?} cut off"
                );
            }
            if exit == Some(0) {
                delay_ms /= 2;
                return false;
            }
            assert_eq!(exit, Some(code), "SIG{signal} after {delay_ms} ms");
            true
        });
        assert!(
            stopped,
            "the run ({wall_ms:.0} ms uninterrupted) always ended before SIG{signal}"
        );
        let again = restart(&out, &["--threads", "2"]);
        assert!(again.status.success(), "{}", stderr(&again));
        assert_same(
            &reference,
            &out,
            &format!("SIG{signal} after {delay_ms} ms"),
        );
    }
}

/// What `--restart` refuses, with exit 2, a one-line message naming the
/// value, and the folder left as it was: a folder without a checkpoint, a
/// checkpoint of another format, grid or method, a config.toml that is no
/// longer the run's, a scene file or a flag that would change the run. A
/// fresh run into the folder removes the checkpoint.
#[test]
fn restart_refusals_leave_the_folder_as_it_was() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let args = ["riemann", "--flux", "kaniel,hllc", "--n", "80"];
    assert!(run(&args, &out, None).status.success());
    let refused = |flags: &[&str], names: &str| {
        let before = contents(&out);
        let r = restart(&out, flags);
        let message = stderr(&r);
        assert_eq!(r.status.code(), Some(2), "{flags:?}: {message}");
        assert_eq!(message.trim().lines().count(), 1, "{flags:?}: {message}");
        assert!(
            message.contains(names),
            "{flags:?}: {message} does not name {names}"
        );
        assert_eq!(before, contents(&out), "{flags:?} changed the folder");
    };
    refused(&[], "no checkpoint.bin");
    assert_eq!(run(&args, &out, Some(30)).status.code(), Some(143));
    refused(&["--n", "100"], "--n");
    refused(&["--out", "elsewhere"], "--out");
    let o = out.to_str().unwrap();
    let with_scene = common::kfvs(&["run", "runs/seed.toml", "--restart", o]);
    assert_eq!(with_scene.status.code(), Some(2), "{}", stderr(&with_scene));
    assert!(
        stderr(&with_scene).contains("runs/seed.toml"),
        "{}",
        stderr(&with_scene)
    );
    // Edited files, one at a time (each edit undone after).
    let edit = |file: &str, from: &str, to: &str, names: &str| {
        let path = out.join(file);
        let bytes = std::fs::read(&path).unwrap();
        let text = String::from_utf8_lossy(&bytes).into_owned();
        let at = text
            .find(from)
            .unwrap_or_else(|| panic!("{from} in {file}"));
        let edited = [&bytes[..at], to.as_bytes(), &bytes[at + from.len()..]].concat();
        std::fs::write(&path, edited).unwrap();
        refused(&[], names);
        std::fs::write(&path, bytes).unwrap();
    };
    edit("checkpoint.bin", "\"format\":1", "\"format\":7", "format");
    edit(
        "checkpoint.bin",
        "\"cells\":[80]",
        "\"cells\":[81]",
        "cells",
    );
    edit("checkpoint.bin", "\"order\":1", "\"order\":3", "method");
    edit("config.toml", "n = 80", "n = 90", "config.toml: n");
    let again = restart(&out, &[]);
    assert!(again.status.success(), "{}", stderr(&again));
    // A fresh run into a stopped run's folder removes its checkpoint.
    assert_eq!(run(&args, &out, Some(10)).status.code(), Some(143));
    assert!(run(&args, &out, None).status.success());
    assert!(!out.join("checkpoint.bin").exists());
}
