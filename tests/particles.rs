//! Particle mode and the hybrid: conservation, equivalence with the
//! finite-volume scheme as ppc grows, the check against the exact solution,
//! reproducibility, vacuum, and bad input.

mod common;

use common::*;
use kfvs::boundary::{Boundaries, Side};
use kfvs::flux::FluxName;
use kfvs::gas::{Gas, Primitive};
use kfvs::grid::{Grid, State};
use kfvs::particles::study::SeedReference;
use kfvs::particles::{run_particles, CellKinds, ParticleParams, Sampling, Shape};
use kfvs::solver::run;
use kfvs::study::fitted_rate;
use kfvs::time_loop::RunParams;

fn pp(ppc: usize, sampling: Sampling, seed: u64, conserve: bool) -> ParticleParams {
    ParticleParams {
        ppc,
        sampling,
        seed,
        conserve,
        shape: Shape::Point,
    }
}

fn steps_params(flux: FluxName, steps: usize, b: Side<Primitive>) -> RunParams<Boundaries> {
    RunParams {
        max_steps: Some(steps),
        ..RunParams::new(flux, 0.8, f64::INFINITY, Boundaries::both(b))
    }
}

#[test]
fn conservation_after_100_steps_on_a_periodic_domain() {
    for gamma in [1.4, 3.0] {
        let gas = Gas::new(gamma);
        let (grid, cells) = periodic_data(100);
        let start = State::from_primitive(gas, &cells).totals(grid.dx);
        for flux in [
            FluxName::Kaniel,
            FluxName::Maxwell,
            FluxName::SandersPrendergast,
        ] {
            for sampling in [Sampling::Random, Sampling::Halton, Sampling::Optimal] {
                for conserve in [true, false] {
                    let r = run_particles(
                        gas,
                        grid,
                        &cells,
                        &steps_params(flux, 100, Side::Periodic),
                        &pp(100, sampling, 3, conserve),
                        &CellKinds::all(100, true),
                    )
                    .unwrap();
                    assert_eq!(r.result.steps, 100);
                    let end = r.result.state.totals(grid.dx);
                    let what = format!("{flux} {sampling} conserve={conserve} gamma {gamma}");
                    // Every particle's moments land somewhere in the domain; what
                    // is left is the rounding of sums of ~100 particles per cell
                    // and of the per-cell moment matching, ~1e-16 relative per cell
                    // and step: 1e-13 of O(1) totals is ample (measured ~4e-16).
                    assert!((end.rho - start.rho).abs() < 1e-13, "{what}: mass");
                    let (dm, de) = (
                        (end.mom - start.mom).abs(),
                        (end.e_total - start.e_total).abs(),
                    );
                    // Exact beams (three deltas) conserve everything either way.
                    if conserve || flux == FluxName::SandersPrendergast {
                        assert!(dm < 1e-13 && de < 1e-13, "{what}: {dm:e} {de:e}");
                    } else if sampling == Sampling::Random {
                        // Without moment matching the sampled momentum and energy
                        // are noisy: far from round-off.
                        assert!(dm.max(de) > 1e-8, "{what}: {dm:e} {de:e}");
                    }
                }
            }
        }
    }
}

#[test]
fn hybrid_conserves_to_round_off_and_matches_the_finite_volume_run() {
    let p = problem("seed");
    let gas = Gas::new(p.gamma);
    let grid = Grid::new(100, 0.0, 1.0);
    let init = p.initial_cells(&grid);
    let kinds = CellKinds::from_regions(&grid, &[[0.0, 0.2], [0.8, 1.0]]);
    assert_eq!(kinds.count(), 40);
    // Conservation: periodic ends (nothing leaves), particles at both interfaces.
    let start = State::from_primitive(gas, &init).totals(grid.dx);
    let periodic = params(FluxName::Kaniel, 0.8, p.t_end, Side::Periodic);
    let r = run_particles(
        gas,
        grid,
        &init,
        &periodic,
        &pp(1000, Sampling::Random, 1, true),
        &kinds,
    )
    .unwrap();
    let end = r.result.state.totals(grid.dx);
    for (a, b, what) in [
        (start.rho, end.rho, "mass"),
        (start.mom, end.mom, "momentum"),
        (start.e_total, end.e_total, "energy"),
    ] {
        // As above: round-off of the per-cell sums (measured ~4e-16).
        assert!((a - b).abs() < 1e-13, "{what}: {a} -> {b}");
    }
    // Matching: the seed case as given (transmissive); the hybrid's distance to
    // the finite-volume run is below that of the all-particle run at the same
    // ppc (fewer noisy cells, and its particle cells sit where the flow is
    // quiet), and that is itself the noise measured in the study.
    let transmissive = params(FluxName::Kaniel, 0.8, p.t_end, Side::Transmissive);
    let fv = run(gas, grid, &init, &transmissive).primitives();
    let distance = |cells: &[Primitive]| -> f64 {
        cells
            .iter()
            .zip(&fv)
            .map(|(a, b)| (a.rho - b.rho).abs())
            .sum::<f64>()
            * grid.dx
    };
    let (mut hybrid, mut full) = (0.0, 0.0);
    for seed in 1..=3 {
        let q = pp(1000, Sampling::Random, seed, true);
        hybrid += distance(
            &run_particles(gas, grid, &init, &transmissive, &q, &kinds)
                .unwrap()
                .primitives(),
        );
        full += distance(
            &run_particles(
                gas,
                grid,
                &init,
                &transmissive,
                &q,
                &CellKinds::all(100, true),
            )
            .unwrap()
            .primitives(),
        );
    }
    // Measured (mean of 3 seeds): hybrid 0.031, all particles 0.048 (the noise
    // of random sampling at ppc = 1000 in the study); bound = measured + 30%.
    assert!(hybrid < full, "hybrid {hybrid} vs all-particle {full}");
    assert!(hybrid / 3.0 < 0.04, "hybrid mean distance {}", hybrid / 3.0);
}

#[test]
fn a_hybrid_without_particle_cells_is_the_three_point_scheme() {
    let p = problem("sod");
    let gas = Gas::new(p.gamma);
    let grid = Grid::new(200, 0.0, 1.0);
    let init = p.initial_cells(&grid);
    for b in [Side::Transmissive, Side::Reflective, Side::Periodic] {
        let prm = params(FluxName::Maxwell, 0.8, p.t_end, b);
        let fv = run(gas, grid, &init, &prm);
        let h = run_particles(
            gas,
            grid,
            &init,
            &prm,
            &pp(10, Sampling::Random, 1, true),
            &CellKinds::all(200, false),
        )
        .unwrap();
        assert_eq!(h.result.steps, fv.steps);
        for i in 0..200 {
            // Same fluxes, summed in another order: round-off only.
            let d = h.result.state.get(i).max_abs_diff(&fv.state.get(i));
            assert!(d < 1e-13, "{b:?} cell {i}: {d:e}");
        }
    }
}

/// Mean over `seeds` of the L1(rho) distance between particle and FV results.
fn mean_distance(r: &SeedReference, ppc: usize, sampling: Sampling, seeds: u64) -> f64 {
    (1..=seeds)
        .map(|s| r.particle_distance(&pp(ppc, sampling, s, true)).unwrap().0)
        .sum::<f64>()
        / seeds as f64
}

#[test]
fn particles_converge_to_the_three_point_scheme_as_ppc_grows() {
    let ppcs = [10.0, 100.0, 1000.0];
    for flux in [FluxName::Kaniel, FluxName::SandersPrendergast] {
        let r = SeedReference::new(flux, 100, 0.8);
        let rate = |s| {
            let d: Vec<f64> = ppcs
                .iter()
                .map(|&p| mean_distance(&r, p as usize, s, 2))
                .collect();
            (fitted_rate(&ppcs, &d), d)
        };
        let (random, d_random) = rate(Sampling::Random);
        let (halton, d_halton) = rate(Sampling::Halton);
        // Measured: kaniel random -0.45, halton -0.70; sanders-prendergast random
        // -0.40, halton -0.72 (README, "Particle mode"). Monte Carlo is -1/2 per
        // cell; bounds leave 0.15 for the fit's own noise over two seeds.
        assert!(random < -0.3, "{flux} random rate {random} {d_random:?}");
        assert!(
            halton < random - 0.15,
            "{flux} halton rate {halton} vs random {random} {d_halton:?}"
        );
    }
}

#[test]
fn optimal_sampling_against_the_exact_solution() {
    // The check: optimal + conserve at ppc = 100 within 15% of the
    // finite-volume L1(rho). Point particles do not make it (measured 0.0588
    // against 0.0203: the noise of "which cell a particle lands in" is ~3% per
    // cell at 100 particles); particles spread over their cell width do
    // (measured 0.020295 against 0.020295: the velocity quadrature of the
    // midpoint set is O(N^-2) accurate). Both are recorded here as measured.
    let r = SeedReference::new(FluxName::Kaniel, 100, 0.8);
    let point = r
        .particle_distance(&pp(100, Sampling::Optimal, 1, true))
        .unwrap()
        .1;
    assert!(
        point > 1.15 * r.fv_to_exact,
        "point particles now within 15%: update README ({point})"
    );
    let cell = ParticleParams {
        shape: Shape::Cell,
        ..pp(100, Sampling::Optimal, 1, true)
    };
    let cell = r.particle_distance(&cell).unwrap().1;
    assert!(
        (cell - r.fv_to_exact).abs() < 0.15 * r.fv_to_exact,
        "cell-wide particles: {cell} vs finite volume {}",
        r.fv_to_exact
    );
}

#[test]
fn same_seed_same_bits_for_any_thread_count_and_different_seeds_differ() {
    let p = problem("seed");
    let gas = Gas::new(p.gamma);
    let grid = Grid::new(300, 0.0, 1.0);
    let init = p.initial_cells(&grid);
    let kinds = CellKinds::all(300, true);
    for sampling in [Sampling::Random, Sampling::Halton, Sampling::Optimal] {
        let go = |threads, seed| {
            let prm = RunParams {
                threads,
                ..params(FluxName::Maxwell, 0.8, p.t_end, Side::Transmissive)
            };
            run_particles(
                gas,
                grid,
                &init,
                &prm,
                &pp(200, sampling, seed, true),
                &kinds,
            )
            .unwrap()
            .result
            .state
        };
        let a = go(1, 5);
        assert_eq!(a, go(1, 5), "{sampling}: rerun");
        assert_eq!(a, go(2, 5), "{sampling}: two threads");
        assert_eq!(a, go(3, 5), "{sampling}: three threads");
        let b = go(1, 6);
        assert_ne!(a, b, "{sampling}: another seed");
        // Independent noise of two seeds differs by sqrt(2) times one run's
        // distance to the FV run. Measured ratios: random 1.0; halton 0.41 and
        // optimal ~0.4, because part of their distance to the FV run is the same
        // for every seed (the point set is fixed, only its shifts are random):
        // a bias of the deterministic sets, reported in README.
        let fv = run(
            gas,
            grid,
            &init,
            &params(FluxName::Maxwell, 0.8, p.t_end, Side::Transmissive),
        )
        .state;
        let l1 = |x: &State, y: &State| {
            (0..300)
                .map(|i| (x.get(i).rho - y.get(i).rho).abs())
                .sum::<f64>()
                * grid.dx
        };
        let ratio = l1(&a, &b) / (std::f64::consts::SQRT_2 * 0.5 * (l1(&a, &fv) + l1(&b, &fv)));
        let expected = if sampling == Sampling::Random {
            0.7..1.4
        } else {
            0.2..1.4
        };
        assert!(expected.contains(&ratio), "{sampling}: ratio {ratio}");
        eprintln!("{sampling}: seed-to-seed / noise ratio {ratio:.3}");
    }
}

#[test]
fn vacuum_cells_are_reported_never_nan() {
    let gas = Gas::new(1.4);
    let grid = Grid::new(100, 0.0, 1.0);
    let init: Vec<Primitive> = (0..100)
        .map(|i| {
            if i < 50 {
                prim(1.0, 0.0, 1.0)
            } else {
                prim(0.0, 0.0, 0.0)
            }
        })
        .collect();
    for b in [Side::Transmissive, Side::Reflective] {
        let r = run_particles(
            gas,
            grid,
            &init,
            &steps_params(FluxName::Kaniel, 20, b),
            &pp(50, Sampling::Random, 1, true),
            &CellKinds::all(100, true),
        )
        .unwrap();
        assert!(r.result.failure.is_none(), "{:?}", r.result.failure);
        assert!(r.stats.empty_cell_events > 0 && r.stats.empty_cells_final > 0);
        for w in r.primitives() {
            assert!(
                w.rho.is_finite() && w.u.is_finite() && w.p.is_finite(),
                "{w:?}"
            );
            assert!(w.temperature().is_finite());
        }
    }
    // The 123 problem (near vacuum in the middle) in particle mode.
    let p = problem("toro2");
    let r = run_particles(
        Gas::new(p.gamma),
        grid,
        &p.initial_cells(&grid),
        &params(FluxName::Maxwell, 0.8, p.t_end, Side::Transmissive),
        &pp(100, Sampling::Optimal, 1, true),
        &CellKinds::all(100, true),
    )
    .unwrap();
    assert!(r.result.failure.is_none());
    assert!(r
        .primitives()
        .iter()
        .all(|w| w.p.is_finite() && w.u.is_finite()));
}

#[test]
fn bad_particle_input_exits_2_with_a_clear_message() {
    let cases: [(&[&str], &str); 7] = [
        (&["riemann", "--mode", "particles", "--ppc", "0"], ">= 1"),
        (
            &[
                "riemann",
                "--mode",
                "particles",
                "--ppc",
                "1000000000",
                "--threads",
                "1",
            ],
            "would need 24.0 GB",
        ),
        (
            &["riemann", "--mode", "particles", "--sampling", "sobol"],
            "random, halton, optimal",
        ),
        (&["riemann", "--mode", "swarm"], "fv, particles"),
        (
            &["riemann", "--particle-regions", "-0.5,0.2"],
            "outside the domain",
        ),
        (&["riemann", "--particle-regions", "0,0.5;0.4,1"], "overlap"),
        (
            &["riemann", "--mode", "particles", "--flux", "godunov"],
            "kinetic splitting",
        ),
    ];
    for (args, needle) in cases {
        let o = kfvs(args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

#[test]
fn particle_mode_writes_files_beside_the_finite_volume_ones() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let o = kfvs(&[
        "riemann",
        "--flux",
        "kaniel",
        "--mode",
        "particles",
        "--ppc",
        "100",
        "--sampling",
        "optimal",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in [
        "kaniel.csv",
        "kaniel-particles.csv",
        "exact.csv",
        "density.png",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let run = &summary["runs"][1];
    assert_eq!(run["method"], "kaniel-particles");
    assert_eq!(run["flux"], "kaniel");
    assert_eq!(run["particles"]["particle_cells"], 100);
    // Interior cells and one inflow ghost a side emit 100 particles a step (the
    // step count is the particle run's own: its time step sees noisy states).
    let steps = run["steps"].as_u64().unwrap();
    assert_eq!(run["particles"]["particles_moved"], 102 * 100 * steps);
    assert!(run["l1"]["rho"].as_f64().unwrap() > 0.0);
    let o = kfvs(&[
        "bench",
        "--mode",
        "particles",
        "--n",
        "100",
        "--ppc",
        "50",
        "--steps",
        "2",
        "--repeats",
        "1",
    ]);
    let line = String::from_utf8_lossy(&o.stdout);
    assert!(
        line.contains("particles_per_s=") && line.contains("cells_per_s="),
        "{line}"
    );
}

/// Particles go past the one-cell limit (issue 10: this run exited 3 because
/// its finite-volume companion blew up at CFL 3): the companion runs at CFL 1
/// and says so; the particle run takes the scene's CFL and stays accurate.
#[test]
fn particle_runs_past_cfl_1_keep_their_companion_at_the_one_cell_limit() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let args = "riemann --case seed --flux kaniel --n 200 --cfl 3 --mode particles --ppc 100 --sampling optimal --shape cell --out";
    let args: Vec<&str> = args.split(' ').chain([out.to_str().unwrap()]).collect();
    let o = kfvs(&args);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(stdout.contains("finite-volume runs at cfl = 1"), "{stdout}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let (fv, particles) = (&summary["runs"][0], &summary["runs"][1]);
    assert_eq!(
        (&fv["method"], &fv["status"], &fv["cfl"]),
        (&"kaniel".into(), &"ok".into(), &1.0.into())
    );
    assert_eq!(particles["method"], "kaniel-particles");
    assert_eq!(particles["status"], "ok");
    assert!(
        particles.get("cfl").is_none(),
        "the particles take the scene's cfl"
    );
    // 0.0105 when this test was written; the finite-volume run at CFL 0.8
    // has 0.0134 on this grid. The bound leaves room for the noise of another
    // sampling implementation, not for a run that lost the shock.
    let l1 = particles["l1"]["rho"].as_f64().unwrap();
    assert!(l1 < 0.013, "L1(rho) = {l1}");
    // Three times fewer steps than the companion's.
    let steps = |r: &serde_json::Value| r["steps"].as_u64().unwrap();
    assert!(
        steps(particles) * 5 < steps(fv) * 2,
        "{} {}",
        steps(particles),
        steps(fv)
    );
}

/// A state in which nothing moves (vacuum, or cold gas at rest: rate 0) ends
/// a particle run cleanly, in both dimensions; a bad initial state is a
/// failure at step 0 on a line and an error in a plane.
#[test]
fn nothing_moving_ends_the_run_and_a_bad_start_is_reported() {
    use kfvs::two_d::{run_particles2d, Boundaries2d, Grid2d, ParticleParams2d, Primitive2d};
    let gas = Gas::new(1.4);
    let grid = Grid::new(20, 0.0, 1.0);
    let kinds = CellKinds::all(20, true);
    let params = RunParams::new(
        FluxName::Kaniel,
        0.8,
        0.1,
        Boundaries::both(Side::Reflective),
    );
    let cold: Vec<Primitive> = (0..20)
        .map(|i| prim(if i < 10 { 1.0 } else { 0.0 }, 0.0, 0.0))
        .collect();
    let r = run_particles(
        gas,
        grid,
        &cold,
        &params,
        &pp(10, Sampling::Random, 1, true),
        &kinds,
    )
    .unwrap();
    assert!(r.result.failure.is_none(), "{:?}", r.result.failure);
    assert_eq!((r.result.steps, r.result.t), (0, 0.0));
    assert_eq!(r.stats.empty_cells_final, 10);
    let mut bad = cold.clone();
    bad[3] = prim(-1.0, 0.0, 1.0);
    let r = run_particles(
        gas,
        grid,
        &bad,
        &params,
        &pp(10, Sampling::Random, 1, true),
        &kinds,
    )
    .unwrap();
    let f = r.result.failure.expect("a bad initial state");
    assert_eq!((f.step, f.t, f.cell, r.result.steps), (0, 0.0, [3], 0));

    let grid2 = Grid2d::new(8, 8, [0.0, 1.0], [0.0, 1.0]);
    let p2 = ParticleParams2d {
        ppc: 10,
        ..ParticleParams2d::new(
            FluxName::Kaniel,
            0.8,
            0.1,
            Boundaries2d::all(Side::Reflective),
        )
    };
    let vacuum = kfvs::two_d::State2d::from_fn(gas, &grid2, |_, _| Primitive2d::default());
    let r = run_particles2d(gas, grid2, vacuum, &p2).unwrap();
    assert!(r.result.failure.is_none(), "{:?}", r.result.failure);
    assert_eq!((r.result.steps, r.stats.empty_cells_final), (0, 64));
    let bad = kfvs::two_d::State2d::from_fn(gas, &grid2, |x, y| match x < 0.2 && y > 0.8 {
        true => Primitive2d::new(1.0, 0.0, 0.0, -1.0),
        false => Primitive2d::new(1.0, 0.0, 0.0, 1.0),
    });
    let e = run_particles2d(gas, grid2, bad, &p2)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("initial state") && e.contains("at cell (0, 6)"),
        "{e}"
    );
}
