use super::*;

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn line(scene: Option<&Path>, cli: Layer) -> Result<RunConfig> {
    match read(scene, cli, None)? {
        Scene::Line(cfg) => Ok(cfg),
        Scene::Plane(_) => panic!("a 1D scene"),
    }
}

#[test]
fn precedence_case_scheme_scene_cli() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "s.toml", "flux = \"maxwell\"\ncfl = 0.5\n");
    let scene = write(
        dir.path(),
        "scene.toml",
        "case = \"sod\"\nscheme = \"s.toml\"\ncfl = 0.6\nn = 50\n",
    );
    let cli = Layer {
        n: Some(70),
        ..Layer::default()
    };
    let cfg = line(Some(&scene), cli).unwrap();
    assert_eq!(cfg.case.as_deref(), Some("sod"));
    assert_eq!(cfg.gamma, 1.4);
    assert_eq!(cfg.numerics.flux, vec![FluxName::Maxwell]);
    assert_eq!(cfg.numerics.cfl, 0.6); // scene over scheme
    assert_eq!(cfg.n, 70); // command line over scene
    assert_eq!(cfg.out, Path::new("out/sod"));
}

#[test]
fn the_same_defaults_in_1d_and_2d() {
    let dir = tempfile::tempdir().unwrap();
    let plane = write(dir.path(), "p.toml", "dim = 2\ncase = \"sod-x\"\n");
    let Scene::Plane(s) = read(Some(&plane), Layer::default(), None).unwrap() else {
        panic!("a 2D scene");
    };
    let cfg = line(None, Layer::default()).unwrap();
    assert_eq!(s.numerics, cfg.numerics);
    assert_eq!(cfg.numerics.flux, FluxName::ALL.to_vec());
    assert_eq!(cfg.numerics.threads, DEFAULT_THREADS);
    assert_eq!(cfg.numerics.particles.ppc, particles::DEFAULT_PPC);
}

#[test]
fn typed_keys_take_their_aliases_and_name_the_valid_values() {
    let dir = tempfile::tempdir().unwrap();
    let ok = write(
        dir.path(),
        "ok.toml",
        "limiter = \"vanleer\"\nmode = \"finite-volume\"\nshape = \"slab\"\nsampling = \"halton\"\n",
    );
    let cfg = line(Some(&ok), Layer::default()).unwrap();
    assert_eq!(cfg.numerics.limiter, LimiterName::VanLeer);
    assert_eq!(cfg.numerics.mode, Mode::Fv);
    assert_eq!(cfg.numerics.particles.shape, Shape::Cell);
    assert_eq!(cfg.numerics.particles.sampling, Sampling::Halton);
    let bad = write(dir.path(), "bad.toml", "n = 10\nsampling = \"sobol\"\n");
    let msg = read(Some(&bad), Layer::default(), None)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("bad.toml:2"), "{msg}");
    assert!(msg.contains("sobol") && msg.contains("optimal"), "{msg}");
}

#[test]
fn unknown_key_names_key_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "bad.toml", "n = 10\nwibble = 3\n");
    let msg = read(Some(&p), Layer::default(), None)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("bad.toml:2"), "{msg}");
    assert!(msg.contains("wibble"), "{msg}");
}

#[test]
fn bad_value_in_file_names_file_line_and_key() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "bad.toml", "case = \"sod\"\ncfl = -1\n");
    let msg = read(Some(&p), Layer::default(), None)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("bad.toml:2: cfl"), "{msg}");
    // A bad value is refused even where a higher layer overrides it.
    let cli = Layer {
        cfl: Some(0.5),
        ..Layer::default()
    };
    assert!(read(Some(&p), cli, None).is_err());
}

#[test]
fn gamma_above_three_only_for_the_riemann_solver_fluxes() {
    let cli = Layer {
        gamma: Some(3.5),
        flux: Some(FluxList::One("kaniel".into())),
        ..Layer::default()
    };
    let err = line(None, cli).unwrap_err();
    assert!(err.to_string().contains("gamma"));
    let cli = Layer {
        gamma: Some(3.5),
        flux: Some(FluxList::One("godunov".into())),
        ..Layer::default()
    };
    assert!(line(None, cli).is_ok());
}

#[test]
fn x0_outside_domain() {
    let cli = Layer {
        x0: Some(1.5),
        ..Layer::default()
    };
    let err = line(None, cli).unwrap_err();
    assert!(err.to_string().contains("--x0"), "{err}");
}

#[test]
fn regions_of_the_wrong_dimension_are_refused_naming_the_form() {
    let cli = Layer {
        particle_regions: Some(vec![vec![0.1, 0.2, 0.3]]),
        ..Layer::default()
    };
    let err = line(None, cli).unwrap_err().to_string();
    assert!(
        err.contains("--particle-regions") && err.contains("[[a, b]"),
        "{err}"
    );
}
