//! Every scene in runs/ parses, validates and runs to its end time, writing
//! its files; every preset in schemes/ parses.

use std::path::Path;

use kfvs::config::{self, Layer, Scene};
use kfvs::driver;
use kfvs::gas::Gas;
use kfvs::grid::Grid;
use kfvs::riemann::ExactRiemann;

fn toml_files(dir: &str) -> Vec<std::path::PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

/// The 1D scenes of runs/ (the 2D ones, `dim = 2`, are run by tests/scenes_2d.rs).
fn scenes_1d() -> Vec<std::path::PathBuf> {
    toml_files("runs")
        .into_iter()
        .filter(|p| config::scene_dim(p).unwrap() == 1)
        .collect()
}

#[test]
fn every_scene_runs() {
    let scenes = scenes_1d();
    assert!(
        scenes.len() >= 6,
        "runs/ holds the seed case and the Toro tests"
    );
    for scene in scenes {
        let out = tempfile::tempdir().unwrap();
        let cli = Layer {
            out: Some(out.path().to_path_buf()),
            ..Layer::default()
        };
        let Scene::Line(cfg) = config::read(Some(&scene), cli, None)
            .unwrap_or_else(|e| panic!("{}: {e}", scene.display()))
        else {
            panic!("{}: a 1D scene", scene.display());
        };
        let report = driver::execute(&cfg).unwrap_or_else(|e| panic!("{}: {e}", scene.display()));
        assert!(
            report.failures().is_empty(),
            "{}: {:?}",
            scene.display(),
            report.failures()
        );
        for r in &report.runs {
            assert_eq!(r.t, cfg.t_end, "{} {}", scene.display(), r.flux);
            // Every shipped scene is a shock tube with transmissive ends: the
            // exact solution is the reference, and a first-order scheme on 100+
            // cells is within 10% of the density range in L1 (measured: at most 5.7%, lax with maxwell).
            let l1 = r.l1.expect("errors against the exact solution");
            let length = cfg.domain[1] - cfg.domain[0];
            let range = exact_density_range(&cfg);
            assert!(
                l1.rho < 0.1 * range * length,
                "{} {}: L1(rho) {}",
                scene.display(),
                r.flux,
                l1.rho
            );
        }
        for r in &report.runs {
            assert!(
                out.path().join(format!("{}.csv", r.method)).is_file(),
                "{}",
                r.method
            );
        }
        for f in [
            "exact.csv",
            "density.png",
            "velocity.png",
            "temperature.png",
            "summary.json",
            "config.toml",
        ] {
            assert!(out.path().join(f).is_file(), "{}: {f}", scene.display());
        }
    }
}

/// max - min of the exact density at t_end.
fn exact_density_range(cfg: &config::RunConfig) -> f64 {
    let p = cfg.problem();
    let exact = ExactRiemann::new(Gas::new(p.gamma), p.left, p.right).unwrap();
    let grid = Grid::new(10_000, p.domain[0], p.domain[1]);
    let rho: Vec<f64> = exact
        .sample_at(&grid.centres(), p.x0, p.t_end)
        .iter()
        .map(|w| w.rho)
        .collect();
    rho.iter().copied().fold(f64::MIN, f64::max) - rho.iter().copied().fold(f64::MAX, f64::min)
}

#[test]
fn every_scheme_preset_parses() {
    let presets = toml_files("schemes");
    assert!(!presets.is_empty());
    for p in presets {
        let cli = Layer {
            scheme: Some(p.clone()),
            ..Layer::default()
        };
        config::read(None, cli, None).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    }
}
