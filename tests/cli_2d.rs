//! The command line of 2D scenes: `kfvs run` on a scene with `dim = 2`, its
//! files, and the input it refuses (exit 2, naming the value).

mod common;

use common::kfvs;

use std::path::Path;
use std::process::Output;

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn scene(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

/// Run `kfvs` and expect exit 2 with every one of `needles` in the message.
fn refused(args: &[&str], needles: &[&str]) {
    let o = kfvs(args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: {n:?} not in {err}");
    }
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn a_2d_scene_writes_images_vtk_cuts_snapshots_and_summary() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let file = scene(
        dir.path(),
        "e.toml",
        "dim = 2\ncase = \"explosion\"\nnx = 40\nny = 40\nt_end = 0.05\nflux = \"kaniel\"\ncuts = [\"x@0\", \"diagonal\"]\n",
    );
    let o = kfvs(&[
        "run",
        &file,
        "--every",
        "0.02",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    // The progress line goes to stderr with steps, time and throughput.
    let err = stderr(&o);
    assert!(err.contains("step") && err.contains("cells/s"), "{err}");
    for f in [
        "kaniel-rho.png",
        "kaniel-p.png",
        "kaniel-T.png",
        "kaniel-mach.png",
    ] {
        let bytes = std::fs::read(out.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{f}");
    }
    let vti = std::fs::read(out.join("kaniel.vti")).unwrap();
    assert!(String::from_utf8_lossy(&vti[..400]).contains("ImageData"));
    for cut in ["kaniel-cut-x-0.csv", "kaniel-cut-diagonal.csv"] {
        let mut r = csv::Reader::from_path(out.join(cut)).unwrap_or_else(|e| panic!("{cut}: {e}"));
        let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
        assert!(header.contains(&"rho".to_string()), "{cut}: {header:?}");
        assert_eq!(r.records().count(), 40, "{cut}");
    }
    // Snapshots at t = 0, 0.02, 0.04 and the end, 0.05.
    let snaps: Vec<_> = std::fs::read_dir(out.join("snapshots"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.ends_with(".vti"))
        .collect();
    assert_eq!(snaps.len(), 4, "{snaps:?}");
    let pvd = std::fs::read_to_string(out.join("snapshots").join("kaniel.pvd")).unwrap();
    assert_eq!(pvd.matches("<DataSet").count(), 4, "{pvd}");
    let last = std::fs::read(out.join("snapshots/kaniel-0003.vti")).unwrap();
    assert_eq!(last, vti, "the last frame is the final state");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let run = &summary["runs"][0];
    assert_eq!(run["status"], "ok");
    assert_eq!(run["t"].as_f64(), Some(0.05));
    assert_eq!(run["snapshots"], serde_json::json!([0.0, 0.02, 0.04, 0.05]));
    let config = std::fs::read_to_string(out.join("config.toml")).unwrap();
    assert!(
        config.contains("nx = 40") && config.contains("dim = 2"),
        "{config}"
    );
}

#[test]
fn bad_2d_input_exits_2_naming_the_value() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // A 2D scene with a 1D key.
    let mixed = scene(d, "m.toml", "dim = 2\ncase = \"explosion\"\nn = 100\n");
    refused(&["run", &mixed], &["m.toml:3", "n is a 1D key"]);
    // A 1D scene with a 2D key.
    let mixed = scene(d, "m1.toml", "case = \"sod\"\nnx = 100\n");
    refused(&["run", &mixed], &["m1.toml:2", "nx is a 2D key"]);
    // A 1D pair in a 2D scene, a 2D side in a 1D scene's table.
    let b = scene(
        d,
        "b.toml",
        "dim = 2\ncase = \"explosion\"\nboundary = \"reflective,transmissive\"\n",
    );
    refused(
        &["run", &b],
        &[
            "\"reflective,transmissive\"",
            "for all four sides, or a table",
        ],
    );
    let b = scene(
        d,
        "b1.toml",
        "case = \"sod\"\n[boundary]\nleft = \"reflective\"\nright = \"reflective\"\nbottom = \"reflective\"\n",
    );
    refused(&["run", &b], &["boundary.bottom", "left, right"]);
    // Missing sides.
    let sides = scene(
        d,
        "s.toml",
        "dim = 2\ncase = \"explosion\"\n[boundary]\nleft = \"reflective\"\nright = \"reflective\"\n",
    );
    refused(
        &["run", &sides],
        &["without bottom, top", "left, right, bottom, top"],
    );
    // A bad side, a bad inflow, periodic on one side only.
    let side = scene(
        d,
        "s2.toml",
        "dim = 2\ncase = \"explosion\"\n[boundary]\nleft = \"sticky\"\nright = \"reflective\"\nbottom = \"reflective\"\ntop = \"reflective\"\n",
    );
    refused(
        &["run", &side],
        &["\"sticky\"", "transmissive, reflective, periodic"],
    );
    let inflow = scene(
        d,
        "s3.toml",
        "dim = 2\ncase = \"explosion\"\n[boundary]\nleft = { inflow = [1.0, 2.0, 0.0, -1.0] }\nright = \"transmissive\"\nbottom = \"reflective\"\ntop = \"reflective\"\n",
    );
    refused(&["run", &inflow], &["inflow", "p > 0"]);
    let periodic = scene(
        d,
        "s4.toml",
        "dim = 2\ncase = \"explosion\"\n[boundary]\nleft = \"periodic\"\nright = \"transmissive\"\nbottom = \"reflective\"\ntop = \"reflective\"\n",
    );
    refused(&["run", &periodic], &["left/right", "both opposite sides"]);
    // The 1D particle-regions flag on a 2D scene names the 2D key.
    refused(
        &[
            "run",
            "runs/explosion-hybrid.toml",
            "--particle-regions",
            "0,0.5",
        ],
        &["--particle-regions", "particle_regions = [[x0, x1, y0, y1]"],
    );
    // A grid that cannot fit in memory is refused before anything is allocated.
    let huge = scene(
        d,
        "h.toml",
        "dim = 2\ncase = \"explosion\"\nnx = 2000000\nny = 2000000\n",
    );
    refused(&["run", &huge], &["2000000 x 2000000", "GiB"]);
    // Unknown case, dim 3, a bad cut, a bad image field, a bad interval.
    let c = scene(d, "c.toml", "dim = 2\ncase = \"nowhere\"\n");
    refused(&["run", &c], &["\"nowhere\"", "explosion"]);
    let c = scene(d, "c3.toml", "dim = 3\ncase = \"explosion\"\n");
    refused(&["run", &c], &["c3.toml:1", "dim = 2"]);
    let c = scene(
        d,
        "cut.toml",
        "dim = 2\ncase = \"explosion\"\ncuts = [\"x@7\"]\n",
    );
    refused(&["run", &c], &["x@7"]);
    let c = scene(
        d,
        "img.toml",
        "dim = 2\ncase = \"explosion\"\nimages = [\"vorticity\"]\n",
    );
    refused(&["run", &c], &["vorticity", "rho"]);
    let ok = scene(
        d,
        "ok.toml",
        "dim = 2\ncase = \"explosion\"\nnx = 8\nny = 8\n",
    );
    refused(&["run", &ok, "--every", "-1"], &["every", "> 0"]);
    // 1D flags on a 2D scene, 2D flags on a 1D run.
    refused(&["run", &ok, "--n", "100"], &["--n", "--nx"]);
    refused(&["run", &ok, "--left", "1,0,1"], &["--left", "2D scene"]);
    refused(&["riemann", "--nx", "10"], &["--nx", "1D run"]);
    // Unknown keys name the key and line, as in 1D.
    let k = scene(d, "k.toml", "dim = 2\ncase = \"explosion\"\nnxx = 4\n");
    refused(&["run", &k], &["k.toml:3", "nxx"]);
}

#[test]
fn a_2d_scene_runs_in_particle_mode() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("p");
    let file = scene(
        dir.path(),
        "p.toml",
        "dim = 2\ncase = \"sod-x\"\nflux = \"kaniel,sp\"\nmode = \"particles\"\nppc = 50\nsampling = \"optimal\"\n[boundary]\nleft = \"reflective\"\nright = \"reflective\"\nbottom = \"periodic\"\ntop = \"periodic\"\n",
    );
    let o = kfvs(&["run", &file, "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let runs = summary["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 2);
    for (run, name) in runs
        .iter()
        .zip(["kaniel-particles", "sanders-prendergast-particles"])
    {
        assert_eq!(run["method"], name);
        assert_eq!(run["status"], "ok");
        // Walls at the ends, periodic across: mass and energy change by
        // round-off only (moment matching; the walls reverse momentum). With
        // transmissive ends the sampled in- and outflow would not cancel.
        for k in ["mass", "energy"] {
            let d = run["totals_change"][k].as_f64().unwrap();
            assert!(d.abs() < 1e-14, "{name}: total {k} changed by {d}");
        }
        assert!(out.join(format!("{name}-rho.png")).is_file());
        // The particle record, as in 1D: every cell of the grid (sod-x is
        // 100 x 4) ran as particles, and every one emitted in every step.
        let p = &run["particles"];
        assert_eq!(p["particle_cells"], 400, "{name}: {p}");
        let steps = run["steps"].as_u64().unwrap();
        assert!(
            p["particles_moved"].as_u64().unwrap() >= 400 * steps,
            "{name}: {p}"
        );
    }
    // Particle mode is first order and kinetic only.
    refused(&["run", &file, "--order", "2"], &["order", "first-order"]);
    refused(
        &["run", &file, "--flux", "godunov"],
        &["godunov", "molecules"],
    );
}

#[test]
fn a_2d_run_that_blows_up_exits_3_names_step_time_and_cell_and_keeps_its_files() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("b");
    let file = scene(
        dir.path(),
        "b.toml",
        "dim = 2\ncase = \"explosion\"\nnx = 40\nny = 40\nflux = \"kaniel\"\ncfl = 4.0\n",
    );
    let o = kfvs(&["run", &file, "--out", out.to_str().unwrap()]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(3), "{err}");
    for w in [
        "non-physical state at step",
        "t = ",
        "in cell (",
        "last good step",
    ] {
        assert!(err.contains(w), "{w:?} not in {err}");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["runs"][0]["status"], "failed");
    // The last good state is written like a finished one.
    assert!(out.join("kaniel-rho.png").is_file() && out.join("kaniel.vti").is_file());

    // A 1D run that blows up the same way: the same record in summary.json,
    // key for key, with one entry per dimension in cell, centre and velocity.
    let out_1d = dir.path().join("b1");
    let file_1d = scene(
        dir.path(),
        "b1.toml",
        "case = \"seed\"\nn = 100\nflux = \"kaniel\"\ncfl = 4.0\n",
    );
    let o = kfvs(&["run", &file_1d, "--out", out_1d.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    let summary_1d: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_1d.join("summary.json")).unwrap())
            .unwrap();
    let keys = |v: &serde_json::Value| -> Vec<String> {
        let mut k: Vec<String> = v.as_object().unwrap().keys().cloned().collect();
        k.sort();
        k
    };
    let (run_2d, run_1d) = (&summary["runs"][0], &summary_1d["runs"][0]);
    assert_eq!(keys(run_1d), keys(run_2d));
    assert_eq!(keys(&run_1d["failure"]), keys(&run_2d["failure"]));
    for (run, dim) in [(run_1d, 1), (run_2d, 2)] {
        let f = &run["failure"];
        for k in ["cell", "centre", "velocity"] {
            assert_eq!(f[k].as_array().unwrap().len(), dim, "{k}: {f}");
        }
        assert_eq!(f["step"], run["steps"].as_u64().unwrap() + 1);
        assert!(f["message"]
            .as_str()
            .unwrap()
            .starts_with("non-physical state at step"));
    }
}

/// The files of a run directory that hold numbers (VTK, CSV cuts), by name.
fn data_files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| matches!(p.extension().and_then(|x| x.to_str()), Some("vti" | "csv")))
        .map(|p| {
            let name = p.file_name().unwrap().to_str().unwrap().to_string();
            (name, std::fs::read(&p).unwrap())
        })
        .collect();
    files.sort();
    files
}

fn run_into(args: &[&str], out: &Path) {
    let mut all: Vec<&str> = args.to_vec();
    all.extend(["--out", out.to_str().unwrap()]);
    let o = kfvs(&all);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
}

/// Lax–Liu 3 written from a background and three rectangles (no case) gives
/// the built-in case's files bit for bit: the same point values at the cell
/// centres, the same run.
#[test]
fn a_scene_from_regions_alone_reproduces_the_built_in_case() {
    let dir = tempfile::tempdir().unwrap();
    let small = [
        "--nx",
        "32",
        "--ny",
        "32",
        "--flux",
        "kaniel,hllc",
        "--vtk",
        "true",
    ];
    let (a, b) = (dir.path().join("case"), dir.path().join("regions"));
    let mut args = vec!["run", "runs/lax-liu-3.toml"];
    args.extend(small);
    run_into(&args, &a);
    let mut args = vec!["run", "runs/lax-liu-3-regions.toml"];
    args.extend(small);
    run_into(&args, &b);
    let (fa, fb) = (data_files(&a), data_files(&b));
    assert_eq!(
        fa.len(),
        5,
        "two methods, a VTK file and a cut each, and history.csv: {fa:?}"
    );
    assert!(fa == fb, "the region scene differs from the case");
}

/// `kfvs run OUT/config.toml` reproduces OUT bit for bit: for a 2D case with a
/// split side (double Mach, whose boundaries the file leaves to the case), for
/// a 2D scene from regions with a gamma of its own and one boundary for all
/// sides, for a 1D scene with hybrid particle regions and a scheme preset, and
/// for a 1D scene with an inflow end.
#[test]
fn the_effective_config_reruns_to_the_same_bits() {
    let dir = tempfile::tempdir().unwrap();
    let regions = scene(
        dir.path(),
        "bubble.toml",
        "dim = 2\ngamma = 1.3\nx_range = [-1.0, 1.0]\ny_range = [0.0, 0.5]\nnx = 24\nny = 12\nt_end = 0.05\nboundary = \"periodic\"\nflux = \"godunov\"\norder = [1, 2]\ncuts = [\"diagonal\"]\nbackground = [1.0, 0.1, 0.0, 1.0]\n[[region]]\nshape = \"disc\"\ncentre = [0.0, 0.25]\nradius = 0.2\nstate = [0.1, 0.0, 0.0, 1.0]\n[[region]]\nshape = \"half-plane\"\nnormal = [1.0, 0.0]\nthrough = [0.6, 0.0]\nstate = [1.0, 0.1, 0.0, 3.0]\n",
    );
    let inflow = scene(
        dir.path(),
        "inflow.toml",
        "case = \"sod\"\nn = 60\nflux = [\"hllc\", \"kaniel\"]\norder = [1, 2]\nboundary = { left = { inflow = [1.0, 0.75, 1.0] }, right = \"reflective\" }\n",
    );
    let two_d = ["--t-end", "0.02", "--vtk", "true"];
    for (name, args) in [
        ("inflow", vec!["run", inflow.as_str()]),
        (
            "mach",
            vec!["run", "runs/double-mach.toml", "--nx", "48", "--ny", "12"],
        ),
        ("bubble", vec!["run", regions.as_str()]),
        ("hybrid", vec!["run", "runs/seed-hybrid.toml"]),
        (
            "hybrid-2d",
            vec![
                "run",
                "runs/explosion-hybrid.toml",
                "--nx",
                "24",
                "--ny",
                "24",
            ],
        ),
    ] {
        let (first, again) = (
            dir.path().join(name),
            dir.path().join(format!("{name}-again")),
        );
        let mut with = args.clone();
        if !["hybrid", "inflow"].contains(&name) {
            with.extend(two_d);
        }
        run_into(&with, &first);
        let config = first.join("config.toml");
        run_into(&["run", config.to_str().unwrap()], &again);
        let (f1, f2) = (data_files(&first), data_files(&again));
        assert!(!f1.is_empty(), "{name}: no data files");
        assert!(f1 == f2, "{name}: the rerun differs");
    }
}

#[test]
fn region_scenes_refuse_bad_regions_and_uncovered_cells() {
    let dir = tempfile::tempdir().unwrap();
    let base = "dim = 2\nt_end = 0.1\nnx = 8\nny = 8\n";
    let cases: [(&str, &[&str]); 5] = [
        ("", &["case", "background"]),
        (
            "background = [1.0, 0.0, 0.0, -1.0]\n",
            &["background", "-1", "p > 0"],
        ),
        (
            "[[region]]\nshape = \"rectangle\"\nx = [0.0, 0.5]\ny = [0.0, 1.0]\nstate = [1.0, 0.0, 0.0, 1.0]\n",
            &["region", "cell (4, 0)", "cover every cell"],
        ),
        (
            "background = [1.0, 0.0, 0.0, 1.0]\n[[region]]\nshape = \"disc\"\ncentre = [0.5, 0.5]\nradius = 0.0\nstate = [1.0, 0.0, 0.0, 1.0]\n",
            &["region[1].radius", "> 0"],
        ),
        (
            "background = [1.0, 0.0, 0.0, 1.0]\n[[region]]\nshape = \"triangle\"\nstate = [1.0, 0.0, 0.0, 1.0]\n",
            &["triangle", "rectangle"],
        ),
    ];
    for (k, (extra, needles)) in cases.iter().enumerate() {
        let file = scene(
            dir.path(),
            &format!("bad{k}.toml"),
            &format!("{base}{extra}"),
        );
        let out = dir.path().join(format!("o{k}"));
        refused(&["run", &file, "--out", out.to_str().unwrap()], needles);
        assert!(
            !out.exists(),
            "bad{k}: nothing is written before the scene is valid"
        );
    }
    // Without a case the end time is required.
    let file = scene(
        dir.path(),
        "no-t.toml",
        "dim = 2\nbackground = [1.0, 0.0, 0.0, 1.0]\n",
    );
    refused(&["run", &file], &["t_end"]);
}

#[test]
fn a_2d_hybrid_runs_particle_rectangles_in_a_finite_volume_plane() {
    let dir = tempfile::tempdir().unwrap();
    // The scene of runs/: the kinetic method runs as a hybrid.
    let out = dir.path().join("h");
    let o = kfvs(&[
        "run",
        "runs/explosion-hybrid.toml",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let run = &summary["runs"][0];
    assert_eq!(run["method"], "kaniel-hybrid");
    assert_eq!(run["status"], "ok");
    assert!(run["steps"].as_u64().unwrap() > 10);
    assert!(out.join("kaniel-hybrid.vti").is_file() && out.join("kaniel-hybrid-rho.png").is_file());
    let config = std::fs::read_to_string(out.join("config.toml")).unwrap();
    assert!(
        config.contains("particle_regions = [[0.2, 0.9, -0.3, 0.3]"),
        "{config}"
    );

    // Rectangles that hold no cell centre (10 x 10 cells on the unit square:
    // centres at 0.05, 0.15, ...): the finite-volume solver's bits.
    let base = "dim = 2\ncase = \"sod-x\"\nnx = 10\nny = 10\nx_range = [0.0, 1.0]\ny_range = [0.0, 1.0]\nt_end = 0.05\n";
    let base = &format!("{base}{}", "flux = \"maxwell\"\n");
    let fv = scene(dir.path(), "fv.toml", base);
    let empty = scene(
        dir.path(),
        "empty.toml",
        &format!("{base}particle_regions = [[0.0, 0.04, 0.0, 1.0], [0.5, 0.54, 0.2, 0.3]]\n"),
    );
    let (a, b) = (dir.path().join("fv"), dir.path().join("empty"));
    run_into(&["run", &fv], &a);
    run_into(&["run", &empty], &b);
    let (x, y) = (
        std::fs::read(a.join("maxwell.vti")).unwrap(),
        std::fs::read(b.join("maxwell-hybrid.vti")).unwrap(),
    );
    assert!(
        x == y,
        "empty particle regions changed the finite-volume run"
    );

    // Refused before anything is written: exit 2, the value and what is valid.
    let bad: [(&str, &[&str]); 8] = [
        (
            "particle_regions = [[0.0, 0.5, 0.0, 0.5], [0.4, 0.8, 0.4, 0.8]]\n",
            &["particle_regions", "[0.4, 0.8, 0.4, 0.8]", "overlap"],
        ),
        (
            "particle_regions = [[0.5, 1.5, 0.0, 1.0]]\n",
            &[
                "particle_regions",
                "1.5",
                "outside the domain [0, 1] x [0, 1]",
            ],
        ),
        (
            "particle_regions = [[0.5, 0.2, 0.0, 1.0]]\n",
            &["particle_regions", "x0 < x1 and y0 < y1"],
        ),
        (
            "particle_regions = [[0.5, 0.7, 0.0, 1.0]]\nmode = \"particles\"\n",
            &["particle_regions", "mode = fv"],
        ),
        (
            "particle_regions = [[0.5, 0.7, 0.0, 1.0]]\n",
            &["flux", "hllc"],
        ),
        (
            "particle_regions = [[0.5, 0.7, 0.0, 1.0]]\norder = 2\n",
            &["order", "first-order"],
        ),
        (
            "particle_regions = [[0.5, 0.7, 0.0, 1.0]]\ngamma = 2.5\n",
            &["gamma", "2.5", "gamma <= 2"],
        ),
        // The whole plane as particles is checked as early (it was refused
        // only at run time, after config.toml had been written).
        (
            "mode = \"particles\"\ngamma = 2.5\n",
            &["gamma", "2.5", "gamma <= 2"],
        ),
    ];
    for (k, (extra, needles)) in bad.iter().enumerate() {
        let file = scene(
            dir.path(),
            &format!("bad{k}.toml"),
            &format!("{base}{extra}"),
        );
        let out = dir.path().join(format!("bad{k}"));
        let mut args = vec!["run", &file, "--out", out.to_str().unwrap()];
        if needles.contains(&"hllc") {
            args.extend(["--flux", "hllc"]);
        }
        refused(&args, needles);
        assert!(!out.exists(), "{extra}: wrote {}", out.display());
    }
}

/// The flags of keys that 1D and 2D share (`--gamma`, `--boundary`,
/// `--particle-regions`, typed `--sampling`) work on a 2D scene as its keys
/// do: a flag gives the same run as the key in the file.
#[test]
fn shared_flags_act_on_a_2d_scene_as_its_keys() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let base = "dim = 2\ncase = \"explosion\"\nnx = 16\nny = 16\nt_end = 0.02\nflux = \"kaniel\"\nimages = []\n";
    let with_keys = scene(
        d,
        "k.toml",
        &format!("{base}gamma = 1.6\nboundary = \"reflective\"\nsampling = \"halton\"\nparticle_regions = [[0.0, 0.5, 0.0, 0.5]]\n"),
    );
    let plain = scene(d, "p.toml", base);
    let (a, b) = (d.join("a"), d.join("b"));
    run_into(&["run", &with_keys], &a);
    run_into(
        &[
            "run",
            &plain,
            "--gamma",
            "1.6",
            "--boundary",
            "reflective",
            "--sampling",
            "halton",
            "--particle-regions",
            "0,0.5,0,0.5",
        ],
        &b,
    );
    let files = data_files(&a);
    assert!(!files.is_empty());
    assert_eq!(files, data_files(&b));
    let config = std::fs::read_to_string(b.join("config.toml")).unwrap();
    assert!(config.contains("gamma = 1.6"), "{config}");
    // A typed value names the valid ones.
    refused(
        &["run", &plain, "--sampling", "sobol"],
        &["sobol", "random", "halton", "optimal"],
    );
}

/// A 2D run with gks at second order warns that it converges at first order
/// there (README, "The gas-kinetic flux"); at first order it does not.
#[test]
fn gks_at_second_order_in_2d_warns_of_its_first_order_in_time() {
    let dir = tempfile::tempdir().unwrap();
    for (order, warns) in [("2", true), ("1", false)] {
        let out = dir.path().join(order);
        let o = kfvs(&[
            "run",
            "runs/explosion.toml",
            "--flux",
            "gks",
            "--order",
            order,
            "--nx",
            "16",
            "--ny",
            "16",
            "--vtk",
            "false",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let said = stderr(&o).contains("gks at order 2 in 2D converges at first order");
        assert_eq!(said, warns, "order {order}: {}", stderr(&o));
    }
}

/// `--frames true` draws each image at every snapshot (a PNG frame series
/// beside the VTK files): one PNG per field and snapshot, the first frame
/// drawn from the initial state (the frames differ as the state changes) and
/// the last frame the final image byte for byte. Without `--every` it is
/// refused (it would draw nothing), and a 1D run refuses it as a 2D key.
#[test]
fn frames_draw_the_images_at_every_snapshot() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("frames");
    let small = [
        "run",
        "runs/explosion.toml",
        "--nx",
        "32",
        "--ny",
        "32",
        "--flux",
        "kaniel",
    ];
    let flags = ["--order", "1", "--every", "0.1", "--frames", "true"];
    run_into(&[&small[..], &flags].concat(), &out);
    let frames = |field: &str| -> Vec<Vec<u8>> {
        (0..4)
            .map(|k| {
                std::fs::read(out.join(format!("snapshots/kaniel-{k:04}-{field}.png"))).unwrap()
            })
            .collect()
    };
    for field in ["rho", "p", "T", "mach"] {
        let series = frames(field);
        assert!(!out
            .join(format!("snapshots/kaniel-0004-{field}.png"))
            .exists());
        assert_ne!(series[0], series[1], "{field}: the state moved");
        let last = std::fs::read(out.join(format!("kaniel-{field}.png"))).unwrap();
        assert_eq!(
            series[3], last,
            "{field}: the last frame is the final image"
        );
    }
    let o = out.to_str().unwrap();
    refused(
        &[&small[..], &["--frames", "true", "--out", o]].concat(),
        &["--frames = true", "--every"],
    );
    refused(&["riemann", "--frames", "true", "--out", o], &["frames"]);
}
