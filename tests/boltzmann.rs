//! Boltzmann particles in a homogeneous gas (`kfvs relax`): conservation in
//! every collision step, the distance from equilibrium of known ensembles,
//! the exact relaxation of Maxwell molecules (BKW, stress decay), BGK's
//! rate, and the hard-sphere collision rate.
//!
//! Statistical checks use a fixed seed, so each is deterministic; each bound
//! is a number of standard errors (or a relative noise level) stated at the
//! check, and where it matters the check also shows that a wrong rate would
//! fail it.

mod common;

use common::kfvs;
use kfvs::boltzmann::collide::collide;
use kfvs::boltzmann::relaxation::{Initial, RelaxArgs, RelaxRun, Relaxation};
use kfvs::boltzmann::{Collisions, Ensemble, Law, Molecules};
use kfvs::particles::sampling::cell_stream;

fn args(initial: Initial, collisions: Collisions, molecules: Molecules, n: usize) -> RelaxArgs {
    RelaxArgs {
        initial,
        collisions,
        molecules,
        particles: n,
        shift: 1.5,
        temperature: 1.0,
        bkw_k0: 0.6,
        mean_free_path: 1.0,
        dt: None,
        t_end: None,
        seed: 7,
        out: "unused".into(),
    }
}

/// Run `a` to `t_end` collision times (`nu t_end`).
fn run(mut a: RelaxArgs, collision_times: f64) -> (Relaxation, RelaxRun) {
    let nu = a.validate().unwrap().collision_frequency;
    a.t_end = Some(collision_times / nu);
    let r = a.validate().unwrap();
    let run = r.run();
    (r, run)
}

/// The row nearest to `nu t = collision_times`.
fn at(r: &Relaxation, collision_times: f64) -> usize {
    let t = collision_times / r.collision_frequency;
    (t / r.dt).round() as usize
}

const ALL: [(Collisions, Molecules); 6] = [
    (Collisions::NanbuBabovsky, Molecules::Maxwell),
    (Collisions::NanbuBabovsky, Molecules::HardSpheres),
    (Collisions::Bird, Molecules::Maxwell),
    (Collisions::Bird, Molecules::HardSpheres),
    (Collisions::Bgk, Molecules::Maxwell),
    (Collisions::Bgk, Molecules::HardSpheres),
];

#[test]
fn every_collision_step_keeps_momentum_and_energy_to_round_off() {
    for (collisions, molecules) in ALL {
        let r = args(Initial::TwoMaxwellians, collisions, molecules, 1001)
            .validate()
            .unwrap();
        let mut e = r.initial_ensemble();
        // A drift, so that momentum is not zero by symmetry.
        for v in &mut e.velocities {
            v[1] += 3.0;
        }
        let law = r.law();
        let mut order = vec![];
        let (m0, e0) = e.totals();
        let mut collided = 0;
        // nu dt = 0.5: many collisions per step.
        for step in 0..20 {
            let mut rng = cell_stream(1, step, 0);
            let dt = 0.5 / r.collision_frequency;
            let rho = e.rho();
            collided += collide(
                collisions,
                &mut e.velocities,
                rho,
                &law,
                dt,
                &mut rng,
                &mut order,
            )
            .collisions;
            let (m, en) = e.totals();
            for k in 0..3 {
                // Sums of 1001 terms of size ~5: round-off ~1e-13 of |m| + 1.
                assert!(
                    (m[k] - m0[k]).abs() < 1e-12,
                    "{collisions:?} {molecules:?} step {step}"
                );
            }
            assert!(
                ((en - e0) / e0).abs() < 1e-13,
                "{collisions:?} {molecules:?} step {step}"
            );
        }
        assert!(
            collided > 1000,
            "{collisions:?} {molecules:?}: {collided} collisions"
        );
    }
}

#[test]
fn projection_keeps_momentum_and_energy_and_removes_the_stress() {
    // The Euler cell of the switch: a redraw from the cell's Maxwellian,
    // mapped back to the cell's momentum and energy.
    let r = args(
        Initial::TwoMaxwellians,
        Collisions::Bgk,
        Molecules::Maxwell,
        10_000,
    )
    .validate()
    .unwrap();
    let mut e = r.initial_ensemble();
    for v in &mut e.velocities {
        v[2] -= 2.0;
    }
    let (m0, e0) = e.totals();
    let phi0 = e.moments().phi();
    let rho = e.rho();
    kfvs::boltzmann::collide::project(
        &mut e.velocities,
        rho,
        &mut cell_stream(2, 0, 0),
        &mut vec![],
    );
    let (m, en) = e.totals();
    for k in 0..3 {
        assert!((m[k] - m0[k]).abs() < 1e-12, "{k}: {} {}", m[k], m0[k]);
    }
    assert!(((en - e0) / e0).abs() < 1e-13);
    // From 0.74 to the noise floor of 10^4 particles (about sqrt(8 / N) = 0.03).
    let phi = e.moments().phi();
    assert!(phi0 > 0.7 && phi < 0.1, "{phi0} {phi}");
}

#[test]
fn phi_of_known_ensembles() {
    // Two particles at +-a along x: T = a^2 / 3, tau = w a^2 diag(4, -2, -2) / 3,
    // q = 0, so ||phi|| = ||tau|| / (sqrt(2) rho T) = sqrt(3) (eq. 5.5.22).
    let e = Ensemble {
        velocities: vec![[2.0, 0.0, 0.0], [-2.0, 0.0, 0.0]],
        weight: 0.25,
        volume: 1.0,
    };
    let m = e.moments();
    assert!((m.temperature - 4.0 / 3.0).abs() < 1e-15);
    assert!((m.phi() - 3f64.sqrt()).abs() < 1e-14, "{}", m.phi());
    // Three particles on a line at 0, 0, 3 (mean 1): c = -1, -1, 2, so per
    // unit weight P_xx = 6, T = 2/3 (rho = 3), q_x = (-1 - 1 + 8) / 2 = 3,
    // ||tau||^2 = 16 + 4 + 4 = 24: ||phi||^2 = 2*9/(5*9*8/27) + 24/(2*9*4/9).
    let e = Ensemble {
        velocities: vec![[0.0; 3], [0.0; 3], [3.0, 0.0, 0.0]],
        weight: 1.0,
        volume: 1.0,
    };
    let m = e.moments();
    let expected = (18.0 / (5.0 * 9.0 * 8.0 / 27.0) + 24.0 / 8.0f64).sqrt();
    assert!((m.heat_flux[0] - 3.0).abs() < 1e-14);
    assert!((m.phi() - expected).abs() < 1e-13, "{} {expected}", m.phi());
    // A Maxwellian sample: ||phi|| falls as N^(-1/2) (the noise floor of Fig. 5.2).
    let floor = |n| {
        let a = RelaxArgs {
            shift: 0.0,
            ..args(
                Initial::TwoMaxwellians,
                Collisions::Bgk,
                Molecules::Maxwell,
                n,
            )
        };
        a.validate().unwrap().initial_ensemble().moments().phi()
    };
    let (small, large) = (floor(1_000), floor(100_000));
    assert!(small > 0.02 && small < 0.3, "{small}");
    assert!(large < small / 4.0, "{large} {small}");
}

#[test]
fn bkw_fourth_moment_within_three_standard_errors_at_1e5_particles() {
    for collisions in [Collisions::NanbuBabovsky, Collisions::Bird] {
        let a = args(Initial::Bkw, collisions, Molecules::Maxwell, 100_000);
        let (r, run) = run(a, 8.0);
        let k_at = |rate: f64, t: f64| 1.0 - 0.4 * (-rate * r.collision_frequency * t).exp();
        for times in [0.0, 1.0, 2.0, 4.0, 8.0] {
            let row = &run.rows[at(&r, times)];
            let exact = r.exact_fourth(row.t).unwrap();
            let k = k_at(1.0 / 6.0, row.t);
            assert!((exact - 15.0 * k * (2.0 - k)).abs() < 1e-12);
            let z = (row.moments.fourth - exact) / row.fourth_error;
            println!("{collisions:?} BKW nu t = {times}: z = {z:.2}");
            assert!(z.abs() < 3.0, "{collisions:?} nu t = {times}: z = {z}");
            // A rate twice or half BKW's would be seen at nu t = 2 and 4.
            if times == 2.0 || times == 4.0 {
                for wrong in [1.0 / 3.0, 1.0 / 12.0] {
                    let k = k_at(wrong, row.t);
                    let z = (row.moments.fourth - 15.0 * k * (2.0 - k)) / row.fourth_error;
                    assert!(
                        z.abs() > 3.0,
                        "{collisions:?} nu t = {times}: wrong-rate z = {z}"
                    );
                }
            }
        }
    }
}

#[test]
fn two_maxwellians_relax_at_the_exact_rates() {
    // Maxwell molecules: ||phi|| ~ exp(-nu t / 2) (stress), BGK: exp(-nu t).
    // At N = 10^5 the noise of ||phi|| is about 0.005 (the Maxwellian floor
    // measured in phi_of_known_ensembles); the bound is 3 times that plus
    // 2% for the first-order time step.
    for (collisions, rate) in [
        (Collisions::NanbuBabovsky, 0.5),
        (Collisions::Bird, 0.5),
        (Collisions::Bgk, 1.0),
    ] {
        let a = args(
            Initial::TwoMaxwellians,
            collisions,
            Molecules::Maxwell,
            100_000,
        );
        let (r, run) = run(a, 3.0);
        for times in [0.5, 1.0, 2.0, 3.0] {
            let row = &run.rows[at(&r, times)];
            let exact = r.exact_phi(row.t).unwrap();
            let phi = row.moments.phi();
            assert!(
                (phi - exact).abs() < 0.015 + 0.02 * exact,
                "{collisions:?} nu t = {times}: {phi} against {exact}"
            );
            let wrong = exact * (-(rate * 0.5) * r.collision_frequency * row.t).exp();
            if times >= 2.0 {
                assert!(
                    (phi - wrong).abs() > 0.015 + 0.02 * exact,
                    "{collisions:?}: {wrong}"
                );
            }
            if collisions != Collisions::Bgk {
                let f = r.exact_fourth(row.t).unwrap();
                let z = (row.moments.fourth - f) / row.fourth_error;
                assert!(
                    z.abs() < 3.0,
                    "{collisions:?} nu t = {times}: fourth z = {z}"
                );
            }
        }
    }
}

#[test]
fn hard_spheres_collide_at_rho_sigma_mean_relative_speed() {
    // A Maxwellian (no shift): the measured collisions per particle per unit
    // time against rho sigma <g> = law.frequency. 2 x 10^5 collisions give a
    // Poisson error of 0.25%; bound 1% (Bird: (N - 1)/N is 1e-5 off).
    for collisions in [Collisions::NanbuBabovsky, Collisions::Bird] {
        let a = RelaxArgs {
            shift: 0.0,
            ..args(
                Initial::TwoMaxwellians,
                collisions,
                Molecules::HardSpheres,
                100_000,
            )
        };
        let (r, run) = run(a, 2.0);
        let law = Law::with_mean_free_path(Molecules::HardSpheres, 1.0, 1.0, 1.0).unwrap();
        assert!((law.frequency(1.0, 1.0) - r.collision_frequency).abs() < 1e-12);
        let measured = 2.0 * run.stats.collisions as f64 / (r.particles as f64 * r.t_end);
        let ratio = measured / r.collision_frequency;
        println!("{collisions:?}: collision rate / (rho sigma <g>) = {ratio:.4}");
        assert!((ratio - 1.0).abs() < 0.01, "{collisions:?}: {ratio}");
        assert_eq!(run.stats.clipped, 0);
    }
}

#[test]
fn hard_sphere_relaxation_is_the_same_by_both_schemes() {
    // No closed form for hard spheres: Nanbu–Babovsky and Bird solve the same
    // equation by different random rules, so their ||phi|| curves agree
    // within the noise (0.015 at N = 10^5, as above) and both relax.
    let curve = |collisions| {
        let a = args(
            Initial::TwoMaxwellians,
            collisions,
            Molecules::HardSpheres,
            100_000,
        );
        let (r, run) = run(a, 3.0);
        [0.5, 1.0, 2.0, 3.0].map(|t| run.rows[at(&r, t)].moments.phi())
    };
    let (nanbu, bird) = (curve(Collisions::NanbuBabovsky), curve(Collisions::Bird));
    for (a, b) in nanbu.iter().zip(&bird) {
        assert!((a - b).abs() < 0.015 + 0.02 * a, "{nanbu:?} {bird:?}");
    }
    assert!(nanbu[3] < nanbu[0] / 3.0, "{nanbu:?}");
}

#[test]
fn relax_command_writes_its_files_and_refuses_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("relax");
    let o = kfvs(&["relax", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("collisions_per_s"), "{stdout}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert!(summary["momentum_change"].as_f64().unwrap() < 1e-13);
    assert!(summary["energy_change"].as_f64().unwrap() < 1e-13);
    let (first, last) = (
        summary["phi_initial"].as_f64().unwrap(),
        summary["phi_final"].as_f64().unwrap(),
    );
    assert!(last < first / 3.0, "{first} {last}");
    let mut csv = csv::Reader::from_path(out.join("relax.csv")).unwrap();
    assert_eq!(&csv.headers().unwrap()[1], "phi");
    let rows = csv.records().count();
    let steps = (summary["relaxation"]["t_end"].as_f64().unwrap()
        / summary["relaxation"]["dt"].as_f64().unwrap())
    .ceil() as usize;
    assert_eq!(rows, steps + 1);
    for png in ["phi.png", "fourth.png"] {
        assert!(image_size(&out.join(png)) == (1000, 700), "{png}");
    }
    for (flag, value, named) in [
        ("--mean-free-path", "0", "mean_free_path"),
        ("--particles", "1", "particles"),
        ("--bkw-k0", "0.5", "bkw_k0"),
        ("--temperature", "-1", "temperature"),
        ("--dt", "0", "dt"),
    ] {
        let bad = dir.path().join(format!("bad{flag}"));
        let o = kfvs(&[
            "relax",
            &format!("{flag}={value}"),
            "--out",
            bad.to_str().unwrap(),
        ]);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{flag} {value}: {stderr}");
        assert!(stderr.contains(named) && stderr.contains(value), "{stderr}");
        assert!(!bad.exists(), "{flag}: nothing is written");
    }
}

/// Width and height from a PNG's header.
fn image_size(path: &std::path::Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    let word = |at: usize| u32::from_be_bytes(bytes[at..at + 4].try_into().unwrap());
    (word(16), word(20))
}

fn tube(knudsen: f64, ppc: usize) -> (f64, f64, f64) {
    tube_switched(knudsen, ppc, None).0
}

/// The distances of a tube run (to Euler, to free flight, noise) and its
/// fraction of Boltzmann cell steps; `switch` = (threshold, return).
fn tube_switched(knudsen: f64, ppc: usize, switch: Option<(f64, f64)>) -> ((f64, f64, f64), f64) {
    use kfvs::boltzmann::tube::TubeArgs;
    let a = TubeArgs {
        left: vec![1.0, 0.0, 1.0],
        right: vec![0.125, 0.0, 0.1],
        knudsen,
        collisions: Collisions::Bird,
        molecules: Molecules::HardSpheres,
        n: 100,
        ppc,
        t_end: 0.15,
        seed: 3,
        switch: switch.is_some(),
        phi_threshold: switch.map_or(0.4, |s| s.0),
        phi_return: switch.map_or(0.3, |s| s.1),
        out: "unused".into(),
    };
    let t = a.validate().unwrap();
    let run = t.run();
    let (to_euler, to_free) = t.distances(&run);
    let noise = t.noise(&t.free_molecular_density());
    println!(
        "Kn = {knudsen}, switch {switch:?}: L1(rho) to Euler {to_euler:.4}, to free flight \
         {to_free:.4}, noise {noise:.4}, Boltzmann cells {:.3}",
        run.boltzmann_fraction
    );
    ((to_euler, to_free, noise), run.boltzmann_fraction)
}

#[test]
fn the_switch_projects_euler_cells_and_collides_boltzmann_cells() {
    // A threshold no cell reaches: every cell is projected onto its
    // Maxwellian every step (no collision), the particles' Euler limit,
    // closer to Euler than the full Boltzmann run at Kn = 0.01 (0.0259
    // against 0.0345, seed 3; the runs share their initial particles). A threshold
    // every cell reaches: every cell collides.
    let ((euler_projected, _, _), none) = tube_switched(0.01, 2000, Some((1e9, 1e9)));
    assert_eq!(none, 0.0);
    let ((euler_full, _, _), _) = tube_switched(0.01, 2000, None);
    assert!(
        euler_projected < euler_full,
        "{euler_projected} {euler_full}"
    );
    let (_, all) = tube_switched(0.01, 200, Some((1e-12, 1e-12)));
    assert_eq!(all, 1.0);
}

#[test]
fn a_rarefied_tube_goes_from_free_flight_to_euler_as_the_knudsen_number_falls() {
    // Sod's tube (gamma = 5/3), n = 100, 2000 particles in a left cell. At
    // Kn = 10 the density is free flight's to within the sampling noise (the
    // noise estimate, 25% slack) and far from Euler's; as Kn falls the
    // distance to Euler falls and the distance to free flight grows. At fixed
    // cells the Kn -> 0 limit is not Euler: cells of 10 mean free paths
    // (Kn = 1e-3 here) carry a cell-size viscosity, so the distance to Euler
    // stays above the noise (README: "Rarefied tube").
    let (euler_10, free_10, noise) = tube(10.0, 2000);
    assert!(free_10 < 1.25 * noise, "{free_10} {noise}");
    assert!(euler_10 > 3.0 * noise, "{euler_10} {noise}");
    let (euler_01, free_01, _) = tube(0.01, 2000);
    let (euler_0001, free_0001, _) = tube(0.001, 2000);
    assert!(euler_0001 < euler_01 && euler_01 < euler_10);
    assert!(free_0001 > free_01 && free_01 > free_10);
}

#[test]
fn rarefied_tube_refuses_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    for (flag, value, named) in [
        ("--knudsen", "0", "knudsen"),
        ("--knudsen", "1e-9", "knudsen"),
        ("--left", "1,0,-1", "left"),
        ("--ppc", "0", "ppc"),
        ("--n", "2", "n"),
        ("--right", "1,0", "right"),
    ] {
        let bad = dir.path().join("bad");
        let o = kfvs(&[
            "rarefied-tube",
            &format!("{flag}={value}"),
            "--out",
            bad.to_str().unwrap(),
        ]);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{flag} {value}: {stderr}");
        assert!(stderr.contains(named), "{stderr}");
        assert!(!bad.exists(), "{flag}: nothing is written");
    }
}

#[test]
fn rarefied_tube_command_writes_the_profile_the_map_and_the_summary() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("tube");
    let o = kfvs(&[
        "rarefied-tube",
        "--n",
        "40",
        "--ppc",
        "50",
        "--knudsen",
        "0.1",
        "--switch",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut csv = csv::Reader::from_path(out.join("tube.csv")).unwrap();
    let header: Vec<String> = csv.headers().unwrap().iter().map(str::to_string).collect();
    assert_eq!(
        header,
        [
            "x",
            "rho",
            "u",
            "temperature",
            "phi",
            "boltzmann",
            "rho_euler",
            "u_euler",
            "temperature_euler",
            "rho_free_molecular"
        ]
    );
    let rows: Vec<csv::StringRecord> = csv.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 40);
    for r in &rows {
        let kind: f64 = r[5].parse().unwrap();
        assert!(kind == 0.0 || kind == 1.0);
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let fraction = summary["boltzmann_fraction"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&fraction), "{fraction}");
    assert!(image_size(&out.join("density.png")) == (1000, 700));
}
