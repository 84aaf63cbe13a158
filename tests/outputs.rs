//! What a run leaves on disk: every file complete under its name (written
//! under a temporary name and renamed), the files of an earlier run into the
//! same folder removed (and only those), nothing touched by a run that is
//! refused, the VTK image data and NumPy archives of 1D and 2D states, and
//! 1D snapshots.

mod common;

use std::path::Path;
use std::time::Duration;

use common::vti::{attr, read_vti};
use common::{complete, kfvs, spawn_kfvs, walk};
use kfvs::gas::Gas;
use kfvs::output::VTI_ARRAYS;
use kfvs::two_d::output::write_vti;
use kfvs::two_d::{Field, Grid2d, Primitive2d, State2d};

fn files(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = walk(dir)
        .iter()
        .map(|p| p.strip_prefix(dir).unwrap().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

fn run_ok(args: &[&str]) {
    let out = kfvs(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn a_rerun_removes_the_earlier_runs_files_and_only_those() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let o = out.to_str().unwrap();
    run_ok(&[
        "riemann",
        "--flux",
        "kaniel,maxwell",
        "--n",
        "40",
        "--out",
        o,
    ]);
    assert!(out.join("maxwell.csv").is_file());
    std::fs::write(out.join("notes.txt"), "mine").unwrap();

    run_ok(&["riemann", "--flux", "kaniel", "--n", "40", "--out", o]);
    let now = files(&out);
    assert!(!now.contains(&"maxwell.csv".to_string()), "{now:?}");
    assert!(now.contains(&"kaniel.csv".to_string()), "{now:?}");
    assert_eq!(
        std::fs::read_to_string(out.join("notes.txt")).unwrap(),
        "mine"
    );

    // 2D, with snapshots in a subfolder: a second run with other fluxes and
    // no snapshots leaves no snapshot of the first.
    let out2 = dir.path().join("plane");
    let o2 = out2.to_str().unwrap();
    let scene = "runs/explosion.toml";
    let small = ["--nx", "16", "--ny", "16", "--order", "1", "--out", o2];
    let first = [
        &["run", scene, "--flux", "kaniel,maxwell", "--every", "0.1"][..],
        &small,
    ]
    .concat();
    run_ok(&first);
    assert!(out2.join("snapshots/maxwell-0001.vti").is_file());
    run_ok(&[&["run", scene, "--flux", "godunov"][..], &small].concat());
    let now = files(&out2);
    assert!(
        now.iter()
            .all(|f| !f.contains("kaniel") && !f.contains("maxwell")),
        "{now:?}"
    );
    assert!(
        !out2.join("snapshots").exists(),
        "the emptied folder is removed"
    );
}

#[test]
fn a_refused_run_leaves_the_earlier_run_untouched() {
    let dir = tempfile::tempdir().unwrap();
    let o = dir.path().to_str().unwrap();
    run_ok(&["riemann", "--flux", "kaniel", "--n", "40", "--out", o]);
    let before: Vec<(String, Vec<u8>)> = files(dir.path())
        .into_iter()
        .map(|f| (f.clone(), std::fs::read(dir.path().join(&f)).unwrap()))
        .collect();
    let refused = kfvs(&["riemann", "--flux", "kaniel", "--n", "0", "--out", o]);
    assert_eq!(refused.status.code(), Some(2));
    let after: Vec<(String, Vec<u8>)> = files(dir.path())
        .into_iter()
        .map(|f| (f.clone(), std::fs::read(dir.path().join(&f)).unwrap()))
        .collect();
    assert_eq!(before, after);
}

/// A 2D run writing large snapshots often (most of its time is writing), killed
/// (SIGKILL, no chance to clean up) at several moments: every file under its
/// own name is complete. Before files were renamed into place, some of these
/// kills left a cut-off `.vti`.
#[test]
fn a_killed_run_leaves_only_complete_files() {
    let dir = tempfile::tempdir().unwrap();
    for (k, delay_ms) in [150u64, 300, 450, 600, 750, 900].into_iter().enumerate() {
        let out = dir.path().join(format!("kill-{k}"));
        let args = [
            "run",
            "runs/explosion.toml",
            "--flux",
            "kaniel",
            "--order",
            "1",
            "--nx",
            "300",
            "--ny",
            "300",
            "--every",
            "0.01",
        ];
        let mut child = spawn_kfvs(&args, &out);
        std::thread::sleep(Duration::from_millis(delay_ms));
        let _ = child.kill();
        child.wait().unwrap();
        for path in walk(&out) {
            let name = path.file_name().unwrap().to_string_lossy();
            if name.starts_with('.') {
                continue; // the manifest, and a partial file of the write that was cut
            }
            assert!(
                complete(&path),
                "kill after {delay_ms} ms left {path:?} cut off"
            );
        }
    }
}

/// Runs that would never end are refused before anything is written, with
/// the number of steps they would need: a tiny CFL, a huge end time (1D and
/// 2D), and a run above a lowered `max_steps`; `max_steps = 0` is no limit
/// but a bad value.
#[test]
fn runs_that_would_not_end_are_refused_with_their_step_count() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("never");
    let o = out.to_str().unwrap();
    let cases: [&[&str]; 5] = [
        &["riemann", "--cfl", "1e-300", "--out", o],
        &["riemann", "--t-end", "1e300", "--out", o],
        &["riemann", "--n", "100", "--max-steps", "10", "--out", o],
        &[
            "run",
            "runs/explosion.toml",
            "--nx",
            "16",
            "--ny",
            "16",
            "--t-end",
            "1e9",
            "--out",
            o,
        ],
        &["riemann", "--max-steps", "0", "--out", o],
    ];
    for args in cases {
        let r = kfvs(args);
        let stderr = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains("max_steps"), "{args:?}: {stderr}");
        assert!(!out.exists(), "{args:?} wrote {out:?}");
    }
    let r = kfvs(&["riemann", "--cfl", "1e-300", "--out", o]);
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert!(
        stderr.contains("would take about")
            && stderr.contains("e301 steps")
            && stderr.contains("0.15 / 1e-300"),
        "{stderr}"
    );
    // The seed case at n = 100 takes 51 steps with kaniel (estimate 46).
    run_ok(&[
        "riemann",
        "--n",
        "100",
        "--max-steps",
        "100",
        "--flux",
        "kaniel",
        "--out",
        o,
    ]);
}

/// A 2D state's `.vti` read back: the image of the grid's cells, the time,
/// and every array bit for bit in cell order (x fastest).
#[test]
fn vti_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("snap.vti");
    let grid = Grid2d::new(5, 3, [-0.5, 2.0], [0.25, 1.0]);
    let g = Gas::new(1.4);
    // rho = 1 + x + 2y, u = x, v = -y, p = 1 + y.
    let state = State2d::from_fn(g, &grid, |x, y| {
        Primitive2d::new(1.0 + x + 2.0 * y, x, -y, 1.0 + y)
    });
    write_vti(&path, g, &grid, &state, 0.125).unwrap();
    let vti = read_vti(&path);
    let file = vti.tag("VTKFile ");
    assert_eq!(attr(file, "type"), "ImageData");
    assert_eq!(attr(file, "byte_order"), "LittleEndian");
    assert_eq!(attr(file, "header_type"), "UInt64");
    let image = vti.tag("ImageData ");
    assert_eq!(attr(image, "WholeExtent"), "0 5 0 3 0 0");
    assert_eq!(attr(image, "Origin"), "-0.5 0.25 0");
    let spacing: Vec<f64> = attr(image, "Spacing")
        .split(' ')
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(spacing, vec![grid.dx, grid.dy, 1.0]);
    assert_eq!(attr(vti.tag("Piece "), "Extent"), "0 5 0 3 0 0");
    let time = vti.tag("DataArray type=\"Float64\" Name=\"TimeValue\"");
    assert!(time.ends_with(">0.125"), "{time}");
    let names: Vec<&str> = vti.arrays.iter().map(|a| a.0.as_str()).collect();
    assert_eq!(names, VTI_ARRAYS.map(|a| a.0));
    for (name, comps, values) in &vti.arrays {
        assert_eq!(values.len(), 15 * comps, "{name}");
        for j in 0..3 {
            for i in 0..5 {
                let c = state.get(i, j);
                let k = (j * 5 + i) * comps;
                let want: Vec<f64> = match name.as_str() {
                    "velocity" => {
                        let w = c.primitive(g);
                        vec![w.u, w.v, 0.0]
                    }
                    other => vec![other.parse::<Field>().unwrap().of(g, &c)],
                };
                let got = &values[k..k + comps];
                assert!(
                    got.iter()
                        .zip(&want)
                        .all(|(a, b)| a.to_bits() == b.to_bits()),
                    "{name} ({i}, {j}): {got:?} {want:?}"
                );
            }
        }
    }
}

/// The `.vti` of every kind of 1D run (finite volume at both orders,
/// particles, the hybrid): an image of n x 1 cells from (x_min, 0) with
/// spacing dx, the arrays of 2D, and cell by cell the values of the run's
/// `<method>.csv` as the CSV prints them (velocity `(u, 0, 0)`).
#[test]
fn a_1d_run_writes_the_values_of_its_csv_as_vtk() {
    let dir = tempfile::tempdir().unwrap();
    let runs = [
        (
            &["--order", "1,2", "--mode", "particles", "--ppc", "20"][..],
            &["kaniel", "kaniel-o2", "kaniel-particles"][..],
        ),
        (&["--particle-regions", "0.2,0.4"], &["kaniel-hybrid"]),
    ];
    for (k, (flags, methods)) in runs.into_iter().enumerate() {
        let out = dir.path().join(k.to_string());
        let o = out.to_str().unwrap();
        let sod = ["riemann", "--case", "sod", "--flux", "kaniel", "--n", "40"];
        run_ok(&[&sod[..], flags, &["--out", o]].concat());
        for m in methods {
            let vti = read_vti(&out.join(format!("{m}.vti")));
            let image = vti.tag("ImageData ");
            assert_eq!(attr(image, "WholeExtent"), "0 40 0 1 0 0", "{m}");
            assert_eq!(attr(image, "Origin"), "0.0 0.0 0", "{m}");
            assert_eq!(attr(image, "Spacing"), "0.025 0.025 1", "{m}");
            let names: Vec<&str> = vti.arrays.iter().map(|a| a.0.as_str()).collect();
            assert_eq!(names, VTI_ARRAYS.map(|a| a.0));
            let mut csv = csv::Reader::from_path(out.join(format!("{m}.csv"))).unwrap();
            let header = csv.headers().unwrap().clone();
            let rows: Vec<csv::StringRecord> = csv.records().map(Result::unwrap).collect();
            assert_eq!(rows.len(), 40, "{m}");
            let velocity = vti.array("velocity");
            for (i, row) in rows.iter().enumerate() {
                assert_eq!(velocity[3 * i + 1..3 * i + 3], [0.0, 0.0], "{m} {i}");
                let column = |name: &str| &row[header.iter().position(|h| h == name).unwrap()];
                for (name, value) in [
                    ("rho", vti.array("rho")[i]),
                    ("u", velocity[3 * i]),
                    ("p", vti.array("p")[i]),
                    ("T", vti.array("T")[i]),
                    ("e_total", vti.array("e_total")[i]),
                ] {
                    assert_eq!(format!("{value:.15e}"), column(name), "{m} cell {i} {name}");
                }
            }
        }
    }
}

/// Sod with kaniel on 40 cells and `flags`, into `dir/name`.
fn sod_run(dir: &Path, name: &str, flags: &[&str]) -> std::path::PathBuf {
    let out = dir.join(name);
    let sod = ["riemann", "--case", "sod", "--flux", "kaniel", "--n", "40"];
    run_ok(&[&sod[..], flags, &["--out", out.to_str().unwrap()]].concat());
    out
}

/// `--every` in 1D as in 2D: the state files at t = 0, every, 2 every, ... <
/// t_end and at t_end in `snapshots/`, the `.pvd` series of them and their
/// times in `summary.json`; the snapshot at t = every is the run ended there,
/// bit for bit, and the first is the initial state, the last the final one.
/// `--vtk false` writes no VTK file, at the end or in the snapshots.
#[test]
fn a_1d_run_takes_snapshots_every_dt() {
    let dir = tempfile::tempdir().unwrap();
    let run = |name: &str, flags: &[&str]| sod_run(dir.path(), name, flags);
    let snapshots = run("every", &["--every", "0.05"]);
    // Sod ends at t = 0.2 = 4 x 0.05: frames 0 ... 4.
    let times: Vec<f64> = (0..=4).map(|k| k as f64 * 0.05).collect();
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(snapshots.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["runs"][0]["snapshots"], serde_json::json!(times));
    let pvd = std::fs::read_to_string(snapshots.join("snapshots/kaniel.pvd")).unwrap();
    assert_eq!(pvd.matches("<DataSet").count(), 5, "{pvd}");
    for (k, t) in times.iter().enumerate() {
        let entry = format!("timestep=\"{t:?}\" group=\"\" part=\"0\" file=\"kaniel-{k:04}.vti\"");
        assert!(pvd.contains(&entry), "{pvd}");
    }
    let ended = run("ended", &["--t-end", "0.05"]);
    for ext in ["csv", "vti"] {
        let snapshot =
            |k: usize| std::fs::read(snapshots.join(format!("snapshots/kaniel-{k:04}.{ext}")));
        let end = std::fs::read(ended.join(format!("kaniel.{ext}")));
        assert_eq!(snapshot(1).unwrap(), end.unwrap(), "{ext}");
        let last = std::fs::read(snapshots.join(format!("kaniel.{ext}")));
        assert_eq!(snapshot(4).unwrap(), last.unwrap(), "{ext}: the last frame");
    }
    let profile = std::fs::read_to_string(snapshots.join("snapshots/kaniel-0000.csv")).unwrap();
    let initial: Vec<f64> = profile
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    let sod = |x: f64| if x < 0.5 { 1.0 } else { 0.125 };
    let centres = (0..40).map(|i| (i as f64 + 0.5) / 40.0);
    assert_eq!(
        initial,
        centres.map(sod).collect::<Vec<_>>(),
        "the first frame is the initial state"
    );
    let plain = run("no-vtk", &["--every", "0.05", "--vtk", "false"]);
    let now = files(&plain);
    assert!(
        now.iter()
            .all(|f| !f.ends_with(".vti") && !f.ends_with(".pvd")),
        "{now:?}"
    );
    assert!(
        now.contains(&"snapshots/kaniel-0004.csv".to_string()),
        "{now:?}"
    );
}

/// The arrays of the `.npz` archive at `path`, by name (without `.npy`),
/// each with its shape.
fn read_npz(path: &Path) -> std::collections::BTreeMap<String, (Vec<usize>, Vec<f64>)> {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut npz = ndarray_npy::NpzReader::new(file).unwrap();
    let names = npz.names().unwrap();
    names
        .into_iter()
        .map(|name| {
            let array: ndarray::ArrayD<f64> = npz.by_name(&name).unwrap();
            let shape = array.shape().to_vec();
            let name = name.trim_end_matches(".npy").to_string();
            (name, (shape, array.iter().copied().collect()))
        })
        .collect()
}

/// `--npz true` in 1D: `<method>.npz` and `exact.npz` hold the CSV's
/// columns `x, rho, u, p, T` (the same values to the CSV's 16 digits) and
/// the time; a snapshot's archive at t_end is the final one byte for byte.
/// Without the flag no archive is written.
#[test]
fn a_1d_run_writes_its_state_as_a_numpy_archive() {
    let dir = tempfile::tempdir().unwrap();
    let run = |name: &str, flags: &[&str]| sod_run(dir.path(), name, flags);
    let out = run(
        "npz",
        &["--npz", "true", "--order", "1,2", "--every", "0.1"],
    );
    for stem in ["kaniel", "kaniel-o2", "exact"] {
        let arrays = read_npz(&out.join(format!("{stem}.npz")));
        let names: Vec<&str> = arrays.keys().map(String::as_str).collect();
        assert_eq!(names, ["T", "p", "rho", "t", "u", "x"], "{stem}");
        assert_eq!(arrays["t"], (vec![], vec![0.2]), "{stem}: Sod's t_end");
        let mut csv = csv::Reader::from_path(out.join(format!("{stem}.csv"))).unwrap();
        let header = csv.headers().unwrap().clone();
        let rows: Vec<csv::StringRecord> = csv.records().map(Result::unwrap).collect();
        for name in ["x", "rho", "u", "p", "T"] {
            let (shape, values) = &arrays[name];
            assert_eq!(shape, &[40], "{stem} {name}");
            let k = header.iter().position(|h| h == name).unwrap();
            for (i, row) in rows.iter().enumerate() {
                assert_eq!(format!("{:.15e}", values[i]), &row[k], "{stem} {name} {i}");
            }
        }
    }
    let last = std::fs::read(out.join("snapshots/kaniel-0002.npz")).unwrap();
    assert_eq!(last, std::fs::read(out.join("kaniel.npz")).unwrap());
    let first = read_npz(&out.join("snapshots/kaniel-0000.npz"));
    assert_eq!(first["t"].1, [0.0]);
    assert_eq!(first["rho"].1[..2], [1.0, 1.0], "Sod's left state");
    let plain = run("plain", &["--every", "0.1"]);
    let now = files(&plain);
    assert!(now.iter().all(|f| !f.ends_with(".npz")), "{now:?}");
}

/// `--npz true` in 2D: `x` (nx) and `y` (ny) are the cell centres and each
/// field is an `ny x nx` array whose row `j` is the VTK image's row `j`,
/// every bit (VTK is raw binary, x fastest).
#[test]
fn a_2d_run_writes_its_state_as_a_numpy_archive() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("explosion");
    run_ok(&[
        "run",
        "explosion",
        "--flux",
        "kaniel",
        "--order",
        "2",
        "--nx",
        "24",
        "--ny",
        "16",
        "--t-end",
        "0.05",
        "--npz",
        "true",
        "--out",
        out.to_str().unwrap(),
    ]);
    let arrays = read_npz(&out.join("kaniel-o2.npz"));
    let names: Vec<&str> = arrays.keys().map(String::as_str).collect();
    assert_eq!(names, ["T", "p", "rho", "t", "u", "v", "x", "y"]);
    assert_eq!(arrays["t"], (vec![], vec![0.05]));
    // The explosion's domain is [-1, 1]^2.
    let centres = |n: usize| {
        let dx = 2.0 / n as f64;
        (0..n).map(move |i| -1.0 + (i as f64 + 0.5) * dx)
    };
    assert_eq!(arrays["x"], (vec![24], centres(24).collect()));
    assert_eq!(arrays["y"], (vec![16], centres(16).collect()));
    let vti = read_vti(&out.join("kaniel-o2.vti"));
    let velocity = vti.array("velocity");
    let u: Vec<f64> = velocity.iter().step_by(3).copied().collect();
    let v: Vec<f64> = velocity.iter().skip(1).step_by(3).copied().collect();
    for (name, expected) in [
        ("rho", vti.array("rho")),
        ("u", &u[..]),
        ("v", &v[..]),
        ("p", vti.array("p")),
        ("T", vti.array("T")),
    ] {
        assert_eq!(arrays[name].0, [16, 24], "{name}");
        assert_eq!(arrays[name].1, expected, "{name}");
    }
}

/// The rows of `history.csv` in `dir`: per method, each row's columns by name.
fn history(dir: &Path) -> Vec<(String, Vec<std::collections::BTreeMap<String, f64>>)> {
    let mut reader = csv::Reader::from_path(dir.join("history.csv")).unwrap();
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    let mut methods: Vec<(String, Vec<_>)> = Vec::new();
    for record in reader.records() {
        let record = record.unwrap();
        let row = header[1..]
            .iter()
            .zip(record.iter().skip(1))
            .map(|(k, v)| (k.clone(), v.parse::<f64>().unwrap()))
            .collect();
        match methods.last_mut() {
            Some((m, rows)) if m == &record[0] => rows.push(row),
            _ => methods.push((record[0].to_string(), vec![row])),
        }
    }
    methods
}

/// `history.csv` on periodic domains (1D Sod on a ring, every kinetic flux
/// and Godunov at both orders; the 2D vortex): the totals of every row equal
/// the first row's to round-off (1e-13 relative: a few hundred steps of
/// updates of size 1, summed with Kahan's compensation), and each method's
/// rows run from step 0 at t = 0 to the step and time `summary.json` gives;
/// with `--history-every 1e-9` every step is a row, so the `dt` column adds
/// up to t_end; `--history-every 0.03` keeps the first step at or past each
/// multiple of it.
#[test]
fn history_of_a_periodic_run_keeps_the_totals_to_round_off() {
    let dir = tempfile::tempdir().unwrap();
    let ring = dir.path().join("ring");
    let sod = [
        "riemann",
        "--case",
        "sod",
        "--boundary",
        "periodic",
        "--n",
        "100",
    ];
    let methods = [
        "--flux",
        "kaniel,maxwell,godunov",
        "--order",
        "1,2",
        "--history-every",
        "1e-9",
    ];
    run_ok(&[&sod[..], &methods, &["--out", ring.to_str().unwrap()]].concat());
    let vortex = dir.path().join("vortex");
    let v = vortex.to_str().unwrap();
    let small = [
        "--nx",
        "24",
        "--ny",
        "24",
        "--flux",
        "kaniel",
        "--history-every",
        "1e-9",
        "--out",
        v,
    ];
    run_ok(&[&["run", "runs/vortex.toml"][..], &small].concat());
    for out in [&ring, &vortex] {
        let summary: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
        let t_end = summary["config"]["t_end"].as_f64().unwrap();
        let methods = history(out);
        assert_eq!(methods.len(), summary["runs"].as_array().unwrap().len());
        for ((method, rows), run) in methods.iter().zip(summary["runs"].as_array().unwrap()) {
            assert_eq!(method, run["method"].as_str().unwrap());
            let (first, last) = (&rows[0], rows.last().unwrap());
            assert_eq!((first["step"], first["t"], first["dt"]), (0.0, 0.0, 0.0));
            assert_eq!(last["step"], run["steps"].as_f64().unwrap(), "{method}");
            assert_eq!(last["t"], t_end, "{method}");
            assert_eq!(rows.len(), run["steps"].as_u64().unwrap() as usize + 1);
            let sum_dt: f64 = rows.iter().map(|r| r["dt"]).sum();
            assert!((sum_dt - t_end).abs() < 1e-12 * t_end, "{method}: {sum_dt}");
            for key in ["mass", "momentum_x", "momentum_y", "energy"] {
                let Some(start) = first.get(key) else {
                    continue;
                };
                for row in rows {
                    let change = (row[key] - start).abs() / start.abs().max(1.0);
                    assert!(
                        change < 1e-13,
                        "{method} {key} at step {}: {change:e}",
                        row["step"]
                    );
                }
            }
        }
    }
    let thinned = dir.path().join("thinned");
    let every = [
        "--history-every",
        "0.03",
        "--flux",
        "kaniel",
        "--order",
        "1",
    ];
    run_ok(&[&sod[..], &every, &["--out", thinned.to_str().unwrap()]].concat());
    let rows = &history(&thinned)[0].1;
    // Sod ends at 0.2: rows at 0, past 0.03, 0.06, ..., 0.18, and at 0.2.
    assert_eq!(rows.len(), 8, "{rows:?}");
    for (k, pair) in rows[1..rows.len() - 1].iter().enumerate() {
        let due = 0.03 * (k + 1) as f64;
        assert!(
            pair["t"] >= due && pair["t"] - pair["dt"] < due,
            "row {k}: {pair:?}"
        );
    }
}

/// The double Mach reflection's `history.csv` shows its inflow: the mass
/// gained by each row is the exact plane shock's inflow through the domain's
/// sides integrated to the row's time (post-shock gas `rho = 8` entering on
/// the left at `u = 8.25 cos 30`, through the top for `x < x_s(t)` at
/// `v = -8.25 sin 30` and leaving through the bottom for `x < 1/6`; nothing
/// through the wall and the still air on the right):
/// `dM/dt = 8 * 8.25 (cos 30 - sin 30 / 6 + sin 30 x_s(t))`,
/// `x_s = 1/6 + (1 + 20 t)/sqrt 3`. Kaniel at first order on 120 x 30 is
/// within 0.32% of it at every row (the smeared shock where it crosses the
/// top is what differs); the bound is 1%.
#[test]
fn history_of_the_double_mach_run_shows_its_inflow() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("dmr");
    let o = out.to_str().unwrap();
    let flags = [
        "--nx", "120", "--ny", "30", "--flux", "kaniel", "--order", "1",
    ];
    run_ok(&[&["run", "runs/double-mach.toml", "--out", o][..], &flags].concat());
    let rows = &history(&out)[0].1;
    let (sqrt3, q) = (3f64.sqrt(), 8.0 * 8.25);
    let (cos30, sin30) = (sqrt3 / 2.0, 0.5);
    let rate0 = q * (cos30 - sin30 / 6.0 + sin30 * (1.0 / 6.0 + 1.0 / sqrt3));
    let growth = q * sin30 * 20.0 / sqrt3;
    assert!(rows.len() >= 100, "{} rows", rows.len());
    for row in &rows[1..] {
        let t = row["t"];
        let exact = rate0 * t + growth * t * t / 2.0;
        let gained = row["mass"] - rows[0]["mass"];
        let error = (gained - exact).abs() / exact;
        assert!(error < 0.01, "t = {t}: gained {gained}, inflow {exact}");
    }
}
