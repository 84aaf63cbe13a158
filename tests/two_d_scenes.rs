//! The 2D scenes (src/two_d/cases.rs) against their references
//! (tests/support/judges.rs, tests/support/radial.rs): exact 1D solutions along
//! the normal for Sod at three angles, the fine radial solution for the
//! explosion, symmetry and a finer run for Lax-Liu, the exact incident shock
//! for the double Mach reflection, and the odd-even growth in Quirk's channel.
//!
//! Errors on two grids are golden data (`tests/golden/two_d_*.csv`, recorded
//! by `KFVS_BLESS=1 cargo test --release --test two_d_scenes`, the one way
//! to change them): each error at most its golden value + 5%, the rate at
//! least the golden rate minus a margin (one-sided, so an improvement
//! passes). Other bounds are stated in each test. Each test runs in a few
//! seconds in release; the studies behind the tables of the report are
//! `#[ignore]`d.

mod common;
mod support {
    pub mod judges;
    pub mod radial;
}

use common::golden;
use kfvs::flux::FluxName;
use kfvs::gas::{Gas, Primitive};
use kfvs::riemann::ExactRiemann;
use kfvs::scheme::limiter::LimiterName;
use kfvs::study::quirk::{odd_even, odd_even_history};
use kfvs::time_loop::{RunParams, RunResult};
use kfvs::two_d::cases::{double_mach_shock_x, post_shock};
use kfvs::two_d::Boundaries2d;
use kfvs::two_d::{case2d, run2d, Case2d, Grid2d, Initial2d, Primitive2d, CASES_2D};
use support::judges::{
    diagonal_asymmetry, front_x, l1_rho_to_finer, min_rho_p, planar_l1_rho, radial_l1_rho,
    radial_reference,
};
use support::radial::{solve_radial, Geometry, RadialFlux, RadialParams, RadialSolution};

fn case(name: &str) -> Case2d {
    case2d(name).unwrap_or_else(|| panic!("case {name}"))
}

/// Run `case` with `flux` on `nx x ny` at its CFL and end time; a failed
/// step fails the test.
fn run(
    case: &Case2d,
    params: RunParams<Boundaries2d>,
    nx: usize,
    ny: usize,
) -> (Gas, Grid2d, RunResult<Grid2d>) {
    let (gas, grid, state, _) = case.build(nx, ny).unwrap();
    let r = run2d(gas, grid, state, &params).unwrap();
    if let Some(f) = r.failure {
        panic!("{} with {}: {f}", case.name, params.flux);
    }
    assert_eq!(r.t, params.t_end, "{} with {}", case.name, params.flux);
    (gas, grid, r)
}

fn rate(coarse: f64, fine: f64) -> f64 {
    (coarse / fine).log2()
}

#[test]
fn every_case_resolves_builds_and_validates() {
    assert_eq!(CASES_2D.len(), 9);
    for &name in CASES_2D {
        let c = case(name);
        assert_eq!(c.name, name);
        assert!(!c.description.is_empty() && c.t_end > 0.0, "{name}");
        assert!(c.x[0] < c.x[1] && c.y[0] < c.y[1], "{name}");
        c.boundaries.validate().unwrap();
        let (gas, grid, state, boundaries) = c.build(c.nx, c.ny).unwrap();
        assert_eq!((grid.nx, grid.ny), (c.nx, c.ny));
        assert_eq!(boundaries, c.boundaries);
        let (rho, p) = min_rho_p(gas, &state);
        assert!(rho > 0.0 && p > 0.0, "{name}: min rho {rho}, min p {p}");
        assert_eq!(c.params(FluxName::Kaniel).t_end, c.t_end);
    }
    assert_eq!(case("SOD-X ").name, "sod-x", "names are case-insensitive");
    assert!(case2d("sod-z").is_none());
    let e = case("explosion").build(0, 10).unwrap_err();
    assert_eq!(e.exit_code(), 2, "{e}");
}

#[test]
fn mach_10_shock_state_is_woodward_and_colellas() {
    // W&C 1984: (rho, |u|, p) = (8, 8.25, 116.5) behind a Mach 10 shock into (1.4, 0, 1).
    let w = post_shock(
        Gas::new(1.4),
        Primitive2d::new(1.4, 0.0, 0.0, 1.0),
        10.0,
        [1.0, 0.0],
    );
    for (got, want) in [(w.rho, 8.0), (w.u, 8.25), (w.p, 116.5), (w.v, 0.0)] {
        assert!((got - want).abs() <= 1e-13 * want.max(1.0), "{w:?}");
    }
    // The double Mach case carries it at 30 degrees below the x axis.
    let Initial2d::Painted { base: before, .. } = case("double-mach").initial else {
        panic!("planar data")
    };
    assert!((before.u - 8.25 * 0.75f64.sqrt()).abs() < 1e-13);
    assert!((before.v + 8.25 * 0.5).abs() < 1e-13);
}

/// L1(rho) on the cut at n = 100 and 200 along the tube, 4 cells across,
/// every kinetic flux (golden `two_d_sod.csv`; a rate of about 0.67);
/// rate >= golden - 0.05.
#[test]
fn sod_along_x_and_y_match_the_exact_solution_with_a_rate() {
    let mut measured = vec![];
    let (x, y) = (case("sod-x"), case("sod-y"));
    for flux in FluxName::kinetic() {
        let mut errors = vec![];
        for n in [100, 200] {
            let (gas, grid, along_x) = run(&x, x.params(flux), n, 4);
            let (_, grid_y, along_y) = run(&y, y.params(flux), 4, n);
            let e = planar_l1_rho(gas, &grid, &along_x.state, &x.initial, along_x.t).unwrap();
            let e_y = planar_l1_rho(gas, &grid_y, &along_y.state, &y.initial, along_y.t).unwrap();
            // The transposed problem is the same computation (bitwise, see
            // src/two_d/tests.rs), so the errors agree exactly.
            assert_eq!(e, e_y, "{flux} n = {n}");
            errors.push(e);
        }
        measured.push((flux.to_string(), errors[0], errors[1]));
    }
    golden::check_two_grids("two_d_sod.csv", "two_d_scenes", &measured, rate, 0.05);
}

/// The 45 degree tube on n x n cells, cut along the diagonal (coordinate
/// along the normal, spacing dx sqrt2): L1(rho) at n = 64, 128 for every
/// kinetic flux (golden `two_d_sod_diagonal.csv`; the diagonal smears about
/// 15% more than the tube along x at comparable resolution). Rate >= golden
/// - 0.05; symmetric about the diagonal bitwise.
#[test]
fn sod_on_the_diagonal_matches_the_exact_solution_with_a_rate() {
    let mut measured = vec![];
    let c = case("sod-diagonal");
    for flux in FluxName::kinetic() {
        let mut errors = vec![];
        for n in [64, 128] {
            let (gas, grid, res) = run(&c, c.params(flux), n, n);
            assert_eq!(diagonal_asymmetry(&res.state), 0.0, "{flux} n = {n}");
            errors.push(planar_l1_rho(gas, &grid, &res.state, &c.initial, res.t).unwrap());
        }
        measured.push((flux.to_string(), errors[0], errors[1]));
    }
    golden::check_two_grids(
        "two_d_sod_diagonal.csv",
        "two_d_scenes",
        &measured,
        rate,
        0.05,
    );
}

/// The radial scheme with alpha = 0 is a 1D MUSCL-HLLC scheme with a wall
/// at r = 0: on Sod (diaphragm 0.5, t = 0.2, the wall not yet reached) it
/// must match the exact solution. Measured L1(rho): 200 cells 2.93e-3, 400
/// cells 1.63e-3 (rate 0.85; a first-order kinetic run at 200 cells has
/// 0.0133). Bounds +5%, rate >= 0.75.
#[test]
fn radial_scheme_in_planar_geometry_matches_the_exact_riemann_solution() {
    let gas = Gas::new(1.4);
    let (left, right) = (
        Primitive::new(1.0, 0.0, 1.0),
        Primitive::new(0.125, 0.0, 0.1),
    );
    let exact = ExactRiemann::new(gas, left, right).unwrap();
    let mut errors = vec![];
    for cells in [200, 400] {
        let params = RadialParams {
            geometry: Geometry::Planar,
            r_max: 1.0,
            cells,
            t_end: 0.2,
            cfl: 0.45,
            flux: RadialFlux::Hllc,
        };
        let s = solve_radial(gas, &params, |r| if r < 0.5 { left } else { right }).unwrap();
        let e: f64 = (0..cells)
            .map(|i| (s.cells[i].rho - exact.sample((s.r(i) - 0.5) / 0.2).rho).abs())
            .sum::<f64>()
            * s.dr;
        errors.push(e);
    }
    assert!(errors[0] <= 1.05 * 2.93e-3, "{errors:?}");
    assert!(errors[1] <= 1.05 * 1.63e-3, "{errors:?}");
    assert!(rate(errors[0], errors[1]) >= 0.75, "{errors:?}");
}

/// Gas at rest at uniform pressure stays at rest in every geometry: the
/// momentum source is written with the pressure flux's own face areas.
#[test]
fn radial_scheme_keeps_a_gas_at_rest_at_rest() {
    let gas = Gas::new(1.4);
    for geometry in [Geometry::Planar, Geometry::Cylindrical, Geometry::Spherical] {
        let params = RadialParams {
            geometry,
            r_max: 1.0,
            cells: 100,
            t_end: 0.3,
            cfl: 0.45,
            flux: RadialFlux::Hllc,
        };
        // Density varies (a contact at rest), pressure does not.
        let s = solve_radial(gas, &params, |r| Primitive::new(1.0 + r, 0.0, 1.0)).unwrap();
        for (i, w) in s.cells.iter().enumerate() {
            // Measured: |u| <= 1e-16 and |p - 1| <= 4e-16 (round-off of the
            // flux differences); 1e-14 leaves a margin of 25.
            assert!(
                w.u.abs() < 1e-14 && (w.p - 1.0).abs() < 1e-14,
                "{geometry:?} cell {i}: {w:?}"
            );
        }
    }
}

/// The reference of the explosion: 2000 cells on [0, 1] (the shock is at
/// r = 0.86 at t = 0.25) with HLLC. Measured: 0.4-0.8 s; its own error, the
/// disc-weighted L1(rho) `sum |rho - rho_8000| 2 pi r dr`, is 7.9e-4 (4000
/// cells: 2.9e-4; the exact-solver flux at 2000 cells: within 9e-5 of HLLC),
/// under 2% of what the 2D runs below are judged by.
fn explosion_reference(c: &Case2d) -> RadialSolution {
    radial_reference(c, 1.0, 2000, RadialFlux::Hllc).unwrap()
}

/// 2D density against the radial reference at each cell's radius, over the
/// disc r < 0.9 (the whole solution but the corners), at n x n, n = 100, 200,
/// every kinetic flux (golden `two_d_explosion.csv`; a rate of about 0.6),
/// rate >= golden - 0.05. Positive everywhere at the default CFL (min rho = 0.125,
/// min p = 0.1: the outer gas; nothing undershoots it), symmetric about the
/// diagonal bitwise.
#[test]
fn explosion_matches_the_radial_reference_with_a_rate_and_stays_positive() {
    let c = case("explosion");
    let reference = explosion_reference(&c);
    let mut measured = vec![];
    for flux in FluxName::kinetic() {
        let mut errors = vec![];
        for n in [100, 200] {
            let (gas, grid, res) = run(&c, c.params(flux), n, n);
            let (rho, p) = min_rho_p(gas, &res.state);
            // Round-off below the outer state is allowed, nothing more.
            assert!(
                rho > 0.125 * (1.0 - 1e-12) && p > 0.1 * (1.0 - 1e-12),
                "{flux}: {rho}, {p}"
            );
            assert_eq!(diagonal_asymmetry(&res.state), 0.0, "{flux} n = {n}");
            errors.push(radial_l1_rho(
                &grid,
                &res.state,
                [0.0, 0.0],
                &reference,
                0.9,
            ));
        }
        measured.push((flux.to_string(), errors[0], errors[1]));
    }
    golden::check_two_grids("two_d_explosion.csv", "two_d_scenes", &measured, rate, 0.05);
}

/// Both Lax-Liu configurations at 100 x 100 with every kinetic flux at the
/// default CFL: positive, with no density or pressure below the smallest
/// initial value (configuration 3: 0.138 and 0.029, kept exactly where the
/// data are untouched; configuration 12: 0.5313 and 0.4, measured minima
/// 0.53139 ... 0.53156 and 0.40009 ... 0.40029), and symmetric about the
/// diagonal bitwise (both are symmetric problems: quadrants 2 and 4 swap
/// under x <-> y).
#[test]
fn lax_liu_stay_positive_and_symmetric_about_the_diagonal() {
    for name in ["lax-liu-3", "lax-liu-12"] {
        let c = case(name);
        let floor = if name == "lax-liu-3" {
            (0.138, 0.029)
        } else {
            (0.5, 0.39)
        };
        for flux in FluxName::kinetic() {
            let (gas, _, res) = run(&c, c.params(flux), 100, 100);
            let (rho, p) = min_rho_p(gas, &res.state);
            assert!(
                rho >= floor.0 * (1.0 - 1e-12) && p >= floor.1 * (1.0 - 1e-12),
                "{name} {flux}: min rho {rho}, min p {p}"
            );
            assert_eq!(diagonal_asymmetry(&res.state), 0.0, "{name} {flux}");
        }
    }
}

/// L1(rho) distance of 32^2 and 64^2 runs to a 256^2 run (averaged onto the
/// coarse cells), kaniel, configurations 3 and 12 (golden
/// `two_d_lax_liu.csv`): the distance halves, or nearly, per refinement;
/// ratio >= golden - 0.15.
#[test]
fn lax_liu_distance_to_a_finer_run_halves_with_refinement() {
    let mut measured = vec![];
    for name in ["lax-liu-3", "lax-liu-12"] {
        let c = case(name);
        let params = c.params(FluxName::Kaniel);
        let (_, fine_grid, fine) = run(&c, params, 256, 256);
        let mut d = vec![];
        for n in [32, 64] {
            let (_, grid, res) = run(&c, params, n, n);
            d.push(l1_rho_to_finer(&grid, &res.state, &fine_grid, &fine.state).unwrap());
        }
        measured.push((name.to_string(), d[0], d[1]));
    }
    golden::check_two_grids(
        "two_d_lax_liu.csv",
        "two_d_scenes",
        &measured,
        |a, b| a / b,
        0.15,
    );
}

/// The incident shock in the rows above y = 1/2 (above the Mach stem and
/// triple point), where the density crosses the mid value 4.7 between 1.4
/// and 8, against `x_s(t) = 1/6 + (y + 20 t)/sqrt3`, in cells. Measured at
/// the default 240 x 60: offsets -0.05 ... +1.12 (kaniel), up to 1.38
/// (maxwell), 1.14 (sanders-prendergast): the captured front sits within
/// about one cell ahead, depending on the row's phase against the grid (at
/// 480 x 120, kaniel: -0.03 ... 1.23 cells, so the error in x halves).
/// Bound: |offset| <= 1.6 cells. Positive throughout, minima the pre-shock
/// state (rho = 1.4, p = 1).
#[test]
fn double_mach_stays_positive_and_its_incident_shock_is_where_the_exact_one_is() {
    let c = case("double-mach");
    for flux in FluxName::kinetic() {
        let (gas, grid, res) = run(&c, c.params(flux), c.nx, c.ny);
        let (rho, p) = min_rho_p(gas, &res.state);
        assert!(
            rho >= 1.4 * (1.0 - 1e-12) && p >= 1.0 - 1e-12,
            "{flux}: {rho}, {p}"
        );
        for j in (0..grid.ny).filter(|&j| grid.y(j) > 0.5) {
            let x = front_x(&grid, &res.state, j, 0.5 * (1.4 + 8.0)).expect("a shock in the row");
            let offset = (x - double_mach_shock_x(grid.y(j), res.t)) / grid.dx;
            assert!(offset.abs() <= 1.6, "{flux} row {j}: {offset} cells");
        }
    }
}

/// The split (moving) boundaries do not break thread independence.
#[test]
fn double_mach_does_not_depend_on_the_thread_count() {
    let c = case("double-mach");
    let one = RunParams {
        t_end: 0.05,
        ..c.params(FluxName::Maxwell)
    };
    let two = RunParams { threads: 2, ..one };
    let (_, _, a) = run(&c, one, 120, 30);
    let (_, _, b) = run(&c, two, 120, 30);
    assert_eq!(a.state, b.state);
}

/// Quirk's channel at its default 400 x 20 with a kinetic flux: the 1e-6
/// seed (max relative departure from the column mean 9.5e-7 at t = 0) decays.
/// Measured at t = 2.5 (shock at x = 16): max_rel_rho 2.1e-9 (kaniel), 2.3e-9
/// (maxwell), 4.9e-9 (sanders-prendergast); max |v| over the run at most 2.1e-8
/// (sanders-prendergast at t = 0.5), against a post-shock speed 4.86.
/// Bounds: final max_rel_rho <= 1e-8 (the seed / 95, about twice the worst
/// measured), max |v| <= 1e-7 at every sample.
#[test]
fn quirk_kinetic_splittings_do_not_grow_the_odd_even_perturbation() {
    let c = case("quirk");
    for flux in FluxName::kinetic() {
        let history = odd_even_history(&c, c.params(flux), c.nx, c.ny, 5).unwrap();
        let seed = history[0].1;
        assert!(seed.max_rel_rho > 9e-7 && seed.max_abs_v == 0.0, "{seed:?}");
        let last = history.last().unwrap().1;
        assert!(last.max_rel_rho <= 1e-8, "{flux}: {history:?}");
        for (t, m) in &history {
            assert!(m.max_abs_v <= 1e-7, "{flux} at t = {t}: {m:?}");
        }
    }
}

/// Godunov's exact-solver flux is the classical victim of the odd-even
/// decoupling (Quirk 1994): the same seed grows. Measured (400 x 20, first
/// order, CFL 0.8 against |u| + c), max_rel_rho at t = 0, 0.5, ..., 2.5:
/// 9.5e-7, 1.5e-6, 2.1e-4, 2.6e-2, 0.30, 0.55; max |v| at t = 2.5: 0.90 (a
/// fifth of the post-shock speed), against at most 2.1e-8 for the kinetic
/// splittings. Bounds: growth at every sample, and at t = 2.5 max_rel_rho >
/// 0.1 and max |v| > 0.1 (a fifth and a ninth of the measured values).
#[test]
fn quirk_godunov_grows_the_odd_even_perturbation() {
    let c = case("quirk");
    let history = odd_even_history(&c, c.params(FluxName::Godunov), c.nx, c.ny, 5).unwrap();
    for pair in history.windows(2) {
        assert!(pair[1].1.max_rel_rho > pair[0].1.max_rel_rho, "{history:?}");
    }
    let last = history.last().unwrap().1;
    assert!(
        last.max_rel_rho > 0.1 && last.max_abs_v > 0.1,
        "{history:?}"
    );
}

/// Second order (MUSCL with van Leer's limiter + SSP-RK2) on the Sod strip,
/// n = 100 and 200, every flux (golden `two_d_sod_o2.csv`: a third to a
/// quarter of first order, a rate of about 0.9); rate >= golden - 0.05.
#[test]
fn sod_strip_at_second_order_matches_the_exact_solution_with_a_rate() {
    let c = case("sod-x");
    let mut measured = vec![];
    for flux in FluxName::ALL.iter().copied() {
        let params = c.params(flux).second_order(LimiterName::VanLeer);
        let errors: Vec<f64> = [100, 200]
            .iter()
            .map(|&n| {
                let (gas, grid, res) = run(&c, params, n, 4);
                planar_l1_rho(gas, &grid, &res.state, &c.initial, res.t).unwrap()
            })
            .collect();
        measured.push((flux.to_string(), errors[0], errors[1]));
    }
    golden::check_two_grids("two_d_sod_o2.csv", "two_d_scenes", &measured, rate, 0.05);
}

/// The explosion at second order with kaniel against the radial reference
/// (disc r < 0.9) at n = 100, 200 (golden `two_d_explosion_o2.csv`: a rate
/// of about 1, well below first order's errors); rate >= golden - 0.06.
/// Still positive and symmetric about the diagonal bitwise.
#[test]
fn explosion_at_second_order_matches_the_radial_reference_with_a_rate() {
    let c = case("explosion");
    let reference = explosion_reference(&c);
    let params = c
        .params(FluxName::Kaniel)
        .second_order(LimiterName::VanLeer);
    let mut errors = vec![];
    for n in [100, 200] {
        let (gas, grid, res) = run(&c, params, n, n);
        let (rho, p) = min_rho_p(gas, &res.state);
        assert!(
            rho > 0.125 * (1.0 - 1e-12) && p > 0.1 * (1.0 - 1e-12),
            "{rho}, {p}"
        );
        assert_eq!(diagonal_asymmetry(&res.state), 0.0, "n = {n}");
        errors.push(radial_l1_rho(
            &grid,
            &res.state,
            [0.0, 0.0],
            &reference,
            0.9,
        ));
    }
    golden::check_two_grids(
        "two_d_explosion_o2.csv",
        "two_d_scenes",
        &[("kaniel-o2".to_string(), errors[0], errors[1])],
        rate,
        0.06,
    );
}

/// Every 2D flux, both orders, on Lax-Liu at 48^2 and the double Mach
/// reflection at 96 x 24 (2-5 s: maxwell at second order costs about four
/// times kaniel): no density or pressure below the smallest initial
/// value (measured at 100^2 and 240 x 60: none for any flux and order; the
/// minima are the untouched initial states).
#[test]
fn lax_liu_and_double_mach_stay_above_their_initial_minima_at_both_orders() {
    for (name, nx, ny) in [
        ("lax-liu-3", 48, 48),
        ("lax-liu-12", 48, 48),
        ("double-mach", 96, 24),
    ] {
        let c = case(name);
        let (gas, _, start, _) = c.build(nx, ny).unwrap();
        let (rho_0, p_0) = min_rho_p(gas, &start);
        for &flux in FluxName::ALL {
            for params in [
                c.params(flux),
                c.params(flux).second_order(LimiterName::VanLeer),
            ] {
                let (_, _, res) = run(&c, params, nx, ny);
                let (rho, p) = min_rho_p(gas, &res.state);
                // gks is not monotone: its collided state's Euler flux
                // undershoots at the contacts of Lax-Liu 3 (measured at 48^2,
                // first order: min p 0.02792 against 0.029, min rho 0.1379997
                // against 0.138), so it is held to 5% there.
                let slack = if flux == FluxName::Gks { 0.05 } else { 1e-12 };
                assert!(
                    rho >= rho_0 * (1.0 - slack) && p >= p_0 * (1.0 - slack),
                    "{name} {flux} order {}: min rho {rho} (start {rho_0}), min p {p} (start {p_0})",
                    params.order.number()
                );
            }
        }
    }
}

/// The vortex data are isentropic (`p = rho^gamma`, `T = p/rho`) with the
/// stream's velocity at the centre, and a first-order run stays positive.
#[test]
fn vortex_data_are_isentropic_and_a_run_stays_positive() {
    let c = case("vortex");
    let gas = c.gas();
    for (x, y) in [(0.0, 0.0), (0.5, -1.0), (-4.0, 4.0), (2.3, 1.1)] {
        let w = c.initial.at(x, y);
        let isentropic = w.rho.powf(gas.gamma);
        assert!((w.p - isentropic).abs() <= 1e-14 * isentropic, "{w:?}");
    }
    let Initial2d::Vortex(vortex) = c.initial else {
        panic!("vortex data")
    };
    assert_eq!(vortex.gamma, c.gamma);
    let centre = c.initial.at(0.0, 0.0);
    assert_eq!((centre.u, centre.v), (1.0, 1.0));
    assert!(centre.rho < 0.5, "the core is rarefied: {centre:?}");
    let params = RunParams {
        t_end: 1.0,
        ..c.params(FluxName::Kaniel)
    };
    let (gas, _, res) = run(&c, params, 32, 32);
    let (rho, p) = min_rho_p(gas, &res.state);
    assert!(rho > 0.4 && p > 0.3, "{rho}, {p}");
}

/// The odd-even measures see a seed put by hand, and nothing in a planar state.
#[test]
fn odd_even_measures_a_y_dependence() {
    let c = case("quirk");
    let (gas, grid, mut state, _) = c.build(40, 8).unwrap();
    let planar = kfvs::two_d::State2d::from_fn(gas, &grid, |x, y| c.initial.at(x, y));
    let flat = odd_even(gas, &planar);
    // Column means of equal values may round by an ulp.
    assert!(
        flat.max_abs_v == 0.0 && flat.max_rel_rho < 1e-15,
        "{flat:?}"
    );
    let k = state.index(30, 2);
    state.mom_y[k] = 1e-3 * state.rho[k];
    assert!((odd_even(gas, &state).max_abs_v - 1e-3).abs() < 1e-15);
}

/// Tables of the report: the reference's own convergence, and the scenes on
/// finer grids for every flux. `cargo test --release --test two_d_scenes -- --ignored --nocapture`.
#[test]
#[ignore = "study: tens of seconds"]
fn scene_study_tables() {
    let c = case("explosion");
    let finest = radial_reference(&c, 1.0, 8000, RadialFlux::Hllc).unwrap();
    let disc_l1 = |s: &RadialSolution| {
        (0..s.cells.len())
            .map(|i| (s.cells[i].rho - finest.at(s.r(i)).rho).abs() * s.r(i))
            .sum::<f64>()
            * s.dr
            * 2.0
            * std::f64::consts::PI
    };
    println!("| radial cells | flux | disc L1(rho) to 8000 | seconds |");
    for (cells, flux) in [
        (1000, RadialFlux::Hllc),
        (2000, RadialFlux::Hllc),
        (4000, RadialFlux::Hllc),
        (2000, RadialFlux::Exact),
    ] {
        let start = std::time::Instant::now();
        let s = radial_reference(&c, 1.0, cells, flux).unwrap();
        println!(
            "| {cells} | {flux:?} | {:.3e} | {:.2} |",
            disc_l1(&s),
            start.elapsed().as_secs_f64()
        );
    }
    let reference = explosion_reference(&c);
    println!("| flux | explosion n | L1(rho) r < 0.9 |");
    for flux in FluxName::kinetic() {
        for n in [100, 200, 400] {
            let (_, grid, res) = run(&c, c.params(flux), n, n);
            let e = radial_l1_rho(&grid, &res.state, [0.0, 0.0], &reference, 0.9);
            println!("| {flux} | {n} | {e:.4e} |");
        }
    }
    println!("| case | flux | L1(rho) 40^2 to 320^2 | 80^2 to 320^2 | ratio |");
    for name in ["lax-liu-3", "lax-liu-12"] {
        let lc = case(name);
        for flux in FluxName::kinetic() {
            let (_, fg, fine) = run(&lc, lc.params(flux), 320, 320);
            let d: Vec<f64> = [40, 80]
                .iter()
                .map(|&n| {
                    let (_, g, r) = run(&lc, lc.params(flux), n, n);
                    l1_rho_to_finer(&g, &r.state, &fg, &fine.state).unwrap()
                })
                .collect();
            println!(
                "| {name} | {flux} | {:.4e} | {:.4e} | {:.2} |",
                d[0],
                d[1],
                d[0] / d[1]
            );
        }
    }
    let dm = case("double-mach");
    println!("| flux | double Mach grid | incident shock offset, cells (rows y > 0.5) |");
    for flux in FluxName::kinetic() {
        for (nx, ny) in [(240, 60), (480, 120)] {
            let (_, grid, res) = run(&dm, dm.params(flux), nx, ny);
            let offsets: Vec<f64> = (0..ny)
                .filter(|&j| grid.y(j) > 0.5)
                .map(|j| {
                    let x = front_x(&grid, &res.state, j, 4.7).unwrap();
                    (x - double_mach_shock_x(grid.y(j), res.t)) / grid.dx
                })
                .collect();
            let lo = offsets.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = offsets.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            println!("| {flux} | {nx} x {ny} | {lo:.2} ... {hi:.2} |");
        }
    }
    let q = case("quirk");
    println!("| flux | Quirk t | max_rel_rho | max abs v |");
    for flux in FluxName::kinetic() {
        for (t, m) in odd_even_history(&q, q.params(flux), q.nx, q.ny, 5).unwrap() {
            println!(
                "| {flux} | {t} | {:.3e} | {:.3e} |",
                m.max_rel_rho, m.max_abs_v
            );
        }
    }
}

/// The HLLC flux (the radial scheme's): consistent (`F(U, U) = F(U)` to round-off)
/// and mirror symmetric (`F(R W_r, R W_l) = -R F(W_l, W_r)`, R flipping the
/// velocity) to round-off.
#[test]
fn hllc_is_consistent_and_mirror_symmetric() {
    use kfvs::flux::{flux_1d, Hllc, InterfaceFlux};
    let gas = Gas::new(1.4);
    let hllc = |_: Gas, l: &Primitive, r: &Primitive| flux_1d(&Hllc::new(gas), l, r);
    let states = [
        Primitive::new(1.0, 0.0, 1.0),
        Primitive::new(0.125, 0.3, 0.1),
        Primitive::new(2.0, -1.5, 0.4),
        Primitive::new(8.0, 8.25, 116.5),
    ];
    for w in states {
        let (f, exact) = (hllc(gas, &w, &w), gas.flux(&w));
        let scale = exact.rho.abs() + exact.mom.abs() + exact.e_total.abs();
        // Measured: at most 2 ulp of the scale; 1e-14 relative is ample.
        assert!(
            f.max_abs_diff(&exact) <= 1e-14 * scale,
            "{w:?}: {f:?} vs {exact:?}"
        );
        for v in states {
            let f = hllc(gas, &w, &v);
            let m = hllc(gas, &v.mirrored(), &w.mirrored());
            assert!(
                (f.rho + m.rho).abs() <= 1e-13 * (1.0 + f.rho.abs())
                    && (f.mom - m.mom).abs() <= 1e-13 * (1.0 + f.mom.abs())
                    && (f.e_total + m.e_total).abs() <= 1e-13 * (1.0 + f.e_total.abs()),
                "{w:?} | {v:?}: {f:?} vs mirror {m:?}"
            );
        }
    }
}
