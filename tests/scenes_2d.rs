//! Every 2D scene in runs/ (`dim = 2`) resolves and runs to its end time
//! through the same path as `kfvs run`, stays positive, and writes its files.
//! What each scene is judged by (exact 1D solution, radial reference, shock
//! positions, symmetry, odd-even growth) is in tests/two_d_scenes.rs.

use std::path::{Path, PathBuf};

use kfvs::config::{self, Layer, Scene};
use kfvs::driver;

fn scenes_2d() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("runs");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .filter(|p| config::scene_dim(p).unwrap() == 2)
        .collect();
    files.sort();
    files
}

#[test]
fn every_2d_scene_runs_stays_positive_and_writes_its_files() {
    let scenes = scenes_2d();
    let names: Vec<String> = scenes
        .iter()
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    for want in [
        "sod-x",
        "sod-y",
        "sod-diagonal",
        "explosion",
        "lax-liu-3",
        "lax-liu-12",
        "double-mach",
        "vortex",
        "quirk",
    ] {
        assert!(names.iter().any(|n| n == want), "runs/{want}.toml");
    }
    for scene in scenes {
        let out = tempfile::tempdir().unwrap();
        let cli = Layer {
            out: Some(out.path().to_path_buf()),
            ..Layer::default()
        };
        let Scene::Plane(cfg) = config::read(Some(&scene), cli, None)
            .unwrap_or_else(|e| panic!("{}: {e}", scene.display()))
        else {
            panic!("{}: a 2D scene", scene.display());
        };
        let report = driver::execute(&cfg).unwrap_or_else(|e| panic!("{}: {e}", scene.display()));
        assert!(
            report.failures().is_empty(),
            "{}: {:?}",
            scene.display(),
            report.failures()
        );
        assert_eq!(
            report.runs.len(),
            cfg.numerics.flux.len() * cfg.numerics.order.len(),
            "{}",
            scene.display()
        );
        for r in &report.runs {
            let what = format!("{} {}", scene.display(), r.method);
            assert_eq!(r.t, cfg.t_end, "{what}");
            // Positivity at the default CFL for every flux (issue 5).
            assert!(r.min_rho > 0.0 && r.min_p > 0.0, "{what}: {r:?}");
            for f in &cfg.images {
                let png = out.path().join(format!("{}-{}.png", r.method, f.name()));
                assert!(png.is_file(), "{what}: {}", png.display());
            }
            assert!(
                out.path().join(format!("{}.vti", r.method)).is_file(),
                "{what}"
            );
            for cut in &cfg.cuts {
                let c: kfvs::two_d::output::Cut = cut.parse().unwrap();
                let csv = out
                    .path()
                    .join(format!("{}-{}.csv", r.method, c.file_stem()));
                assert!(csv.is_file(), "{what}: {}", csv.display());
            }
            // A periodic box conserves its totals to round-off (relative to
            // the mass, 100 in the vortex box; measured: below 1e-12).
            if cfg.case.as_deref() == Some("vortex") {
                for (k, d) in r.totals_change.components().iter().enumerate() {
                    assert!(d.abs() < 1e-10, "{what}: total {k} changed by {d}");
                }
            }
        }
        for f in ["summary.json", "config.toml"] {
            assert!(out.path().join(f).is_file(), "{}: {f}", scene.display());
        }
    }
}
