//! Tests of the face update (`faces.rs`, `kernels.rs`): 1D consistency at both
//! orders and for Godunov, the first-order cross-check against the band
//! kernel, and the isentropic vortex's convergence rates.

use super::faces::Step2d;
use super::faces::{correct, FaceUpdate, PlaneStage};
use super::grid::{Grid2d, Primitive2d, State2d};
use super::scheme::{advance, Measure2d};
use super::tests::{assert_rows_are_the_lane, lopsided, profile, Along, Method, MethodParams};
use super::vortex::IsentropicVortex;
use super::*;
use crate::boundary::{Boundaries, Side};
use crate::flux::{FluxName, Kaniel, Maxwell, SandersPrendergast, SplitConstants, Splitting};
use crate::gas::{Gas, Primitive};
use crate::grid::State;
use crate::scheme::correction::CorrectableStage;
use crate::scheme::{
    self as scheme1d, with_kernel, Kernel, KernelVisitor, LimiterName, Measure, Order, SplitKernel,
    Step,
};

/// `steps` steps of the 1D lane kernel `k1` and of the 2D face update with
/// `k2` (the same flux and order), both driven with the same `dt/dx` (and
/// `dt/dy = dt/dx`), forward Euler or SSP-RK2 with ghosts filled between the
/// stages, on a profile along `along`: every row (column) equals the 1D lane
/// bit for bit. Sizes cross the band (16) edges. A stage with a bad cell is
/// corrected as the steppers do ([`scheme1d::correct`], [`super::faces::correct`]);
/// returns the faces corrected in 1D and in 2D.
fn face_path_consistent_with_1d<K: Kernel>(
    k: &K,
    second: bool,
    along: Along,
    what: &str,
    (profile, steps): (fn(f64) -> Primitive, usize),
) -> (u64, u64) {
    let (k1, k2) = (k, k);
    let gas = Gas::new(1.4);
    let (n, m) = (120usize, 19usize);
    let line = crate::grid::Grid::new(n, 0.0, 1.0);
    let cells: Vec<Primitive> = (0..n).map(|i| profile(line.x(i))).collect();
    let mut lane = State::from_primitive(gas, &cells);
    let (nx, ny) = match along {
        Along::X => (n, m),
        Along::Y => (m, n),
    };
    let across = [0.0, m as f64 / n as f64];
    let grid = match along {
        Along::X => Grid2d::new(nx, ny, [0.0, 1.0], across),
        Along::Y => Grid2d::new(nx, ny, across, [0.0, 1.0]),
    };
    let mut plane = State2d::from_fn(gas, &grid, |x, y| match along {
        Along::X => {
            let w = profile(x);
            Primitive2d::new(w.rho, w.u, 0.0, w.p)
        }
        Along::Y => {
            let w = profile(y);
            Primitive2d::new(w.rho, 0.0, w.u, w.p)
        }
    });
    let (across_side, along_side) = (Side::Periodic, Side::Transmissive);
    let boundaries = match along {
        Along::X => Boundaries2d {
            left: along_side,
            right: along_side,
            bottom: across_side,
            top: across_side,
        },
        Along::Y => Boundaries2d {
            left: across_side,
            right: across_side,
            bottom: along_side,
            top: along_side,
        },
    };
    let lane_b = Boundaries::both(Side::Transmissive);
    let measure = Measure {
        gamma_minus_1: gas.gamma - 1.0,
        speed_coefficient: 3.0,
    };
    let measure_2d = Measure2d {
        gamma_minus_1: gas.gamma - 1.0,
        speed_coefficient: 3.0,
        inv_dx: 1.0 / grid.dx,
        inv_dy: 1.0 / grid.dy,
    };
    let mut update = FaceUpdate::new(k2, nx, ny);
    let (mut lane_stage, mut lane_new) = (lane.clone(), lane.clone());
    let (mut plane_stage, mut plane_new) = (plane.clone(), plane.clone());
    let mut fallbacks = (0u64, 0u64);
    let mut corrected = (0u64, 0u64);
    for step in 0..steps {
        let parallel = step % 2 == 0;
        lane_b.fill(gas, &mut lane);
        boundaries.fill(gas, &grid, 0.0, &mut plane);
        let dt_dx = 0.4 / measure.state(&lane).max_speed;
        // dt = dt_dx (dx = 1/120 would do as well: no flux here uses dt).
        let (step1, step2) = (
            Step { dt: dt_dx, dt_dx },
            Step2d {
                dt: dt_dx,
                dt_dx,
                dt_dy: dt_dx,
            },
        );
        let mut lane_stage_of = |input: &State, base: Option<&State>, out: &mut State| {
            let blend = base.map(|b| (b, 0.5));
            let a = scheme1d::advance(k1, &measure, input, blend, out, step1, 1);
            fallbacks.0 += a.fallbacks;
            if !a.admissible {
                let c = scheme1d::correct(k1, &measure, input, blend, out, step1, &lane_b);
                corrected.0 += c
                    .unwrap_or_else(|| panic!("{what}: first order is admissible here"))
                    .corrected_faces;
            }
        };
        if second {
            lane_stage_of(&lane, None, &mut lane_stage);
            lane_b.fill(gas, &mut lane_stage);
            lane_stage_of(&lane_stage, Some(&lane), &mut lane_new);
        } else {
            lane_stage_of(&lane, None, &mut lane_new);
        }
        let mut plane_stage_of = |input: &State2d, base: Option<&State2d>, out: &mut State2d| {
            let a = update.advance(&measure_2d, input, base, out, step2, parallel);
            fallbacks.1 += a.fallbacks;
            if a.max_rate == f64::INFINITY {
                let c = correct(k2, &measure_2d, input, base, out, step2, &boundaries);
                corrected.1 += c.expect("first order is admissible here").faces;
            }
        };
        if second {
            plane_stage_of(&plane, None, &mut plane_stage);
            boundaries.fill(gas, &grid, 0.0, &mut plane_stage);
            plane_stage_of(&plane_stage, Some(&plane), &mut plane_new);
        } else {
            plane_stage_of(&plane, None, &mut plane_new);
        }
        std::mem::swap(&mut lane, &mut lane_new);
        std::mem::swap(&mut plane, &mut plane_new);
    }
    assert_rows_are_the_lane(&lane, &plane, along, what);
    // The 1D kernel counts its blocks' neighbour cells too, the 2D update
    // interior cells only, so the counts are compared only for "none".
    if fallbacks.0 == 0 {
        assert_eq!(fallbacks.1, 0, "{what}: fallbacks");
    }
    corrected
}

/// Two rarefactions opening a near vacuum (the README's smallest case of a
/// second-order stage with a negative pressure): second order needs the
/// first-order correction here.
fn opening(x: f64) -> Primitive {
    match x < 0.5 {
        true => Primitive::new(1.0, -5.0, 0.4),
        false => Primitive::new(1.0, 5.0, 0.4),
    }
}

/// Every method of the flux table at both orders (the second order with
/// each limiter), along x and along y.
#[test]
fn face_path_with_1d_data_reproduces_the_1d_run_bitwise_at_both_orders() {
    struct BothWays(Order, String);
    impl KernelVisitor for BothWays {
        type Output = u64;
        fn kernel<K: Kernel>(self, k: &K) -> u64 {
            let second = self.0 == Order::Second;
            let mut corrected_1d = 0;
            for along in [Along::X, Along::Y] {
                let what = &self.1;
                face_path_consistent_with_1d(k, second, along, what, (profile, 30));
                let corrected = face_path_consistent_with_1d(k, second, along, what, (opening, 80));
                assert_eq!(corrected.0 == 0, corrected.1 == 0, "{what}: {corrected:?}");
                corrected_1d += corrected.0;
            }
            corrected_1d
        }
    }
    let gas = Gas::new(1.4);
    let mut corrected = 0;
    for method in Method::every() {
        corrected += with_kernel(gas, method, BothWays(method.order, method.to_string()));
    }
    assert!(
        corrected > 0,
        "the opening problem exercises the correction"
    );
}

/// The face update with a first-order splitting is the band kernel of
/// `scheme.rs` bit for bit (same fluxes, same update expression), serial and
/// parallel, on a 2D problem whose sizes cross the band edges.
fn face_path_is_the_band_kernel<S: Splitting>() {
    let gas = Gas::new(1.4);
    let grid = Grid2d::new(45, 37, [0.0, 1.0], [0.0, 0.8]);
    let b = Boundaries2d {
        left: Side::Reflective,
        right: Side::Transmissive,
        bottom: Side::Periodic,
        top: Side::Periodic,
    };
    let measure = Measure2d {
        gamma_minus_1: gas.gamma - 1.0,
        speed_coefficient: S::XI_MAX,
        inv_dx: 1.0 / grid.dx,
        inv_dy: 1.0 / grid.dy,
    };
    let constants = SplitConstants::new(gas);
    let kernel = SplitKernel::<S>::new(gas);
    let mut update = FaceUpdate::new(&kernel, grid.nx, grid.ny);
    let mut band = State2d::from_fn(gas, &grid, lopsided);
    let mut faces = band.clone();
    let (mut band_new, mut faces_new) = (band.clone(), band.clone());
    for step in 0..25 {
        b.fill(gas, &grid, 0.0, &mut band);
        b.fill(gas, &grid, 0.0, &mut faces);
        let rate = measure.state(&band);
        let (dt_dx, dt_dy) = (0.8 / rate / grid.dx, 0.8 / rate / grid.dy);
        let parallel = step % 2 == 1;
        let r1 = advance::<S>(
            &constants,
            &measure,
            &band,
            &mut band_new,
            dt_dx,
            dt_dy,
            parallel,
        );
        let sizes = Step2d {
            dt: 0.8 / rate,
            dt_dx,
            dt_dy,
        };
        let r2 = update.advance(&measure, &faces, None, &mut faces_new, sizes, !parallel);
        assert_eq!(r1, r2.max_rate, "{} rate, step {step}", S::NAME);
        assert_eq!(r2.fallbacks, 0);
        std::mem::swap(&mut band, &mut band_new);
        std::mem::swap(&mut faces, &mut faces_new);
    }
    for j in 0..grid.ny {
        for i in 0..grid.nx {
            assert_eq!(band.get(i, j), faces.get(i, j), "{} at ({i}, {j})", S::NAME);
        }
    }
}

#[test]
fn first_order_face_path_equals_the_band_kernel_bitwise() {
    face_path_is_the_band_kernel::<Kaniel>();
    face_path_is_the_band_kernel::<Maxwell>();
    face_path_is_the_band_kernel::<SandersPrendergast>();
}

/// L1(rho) error, `sum |rho - rho_exact| dx dy / area`, of `method` on the
/// standard isentropic vortex (`gamma = 1.4`, `beta = 5`, periodic `[-5, 5]^2`,
/// carried by `(1, 1)`) at `t_end`, on `n x n` cells at CFL 0.8. Initial data
/// and the exact solution are both cell-centre point values: they differ from
/// cell averages by `O(h^2)`, the order of the second-order error itself, and
/// the measured second-order rates (2.2) show that this does not limit them.
fn vortex_error(method: Method, n: usize, t_end: f64) -> f64 {
    let vortex = IsentropicVortex::standard([1.0, 1.0]);
    let gas = Gas::new(vortex.gamma);
    let grid = Grid2d::new(n, n, [-5.0, 5.0], [-5.0, 5.0]);
    let start = State2d::from_fn(gas, &grid, |x, y| vortex.state(x, y, 0.0));
    let params = method.params(0.8, t_end, Boundaries2d::all(Side::Periodic));
    let r = run2d(gas, grid, start, &params).expect("valid run");
    assert!(r.failure.is_none(), "{method}: {}", r.failure.unwrap());
    assert_eq!(r.t, t_end);
    let mut sum = 0.0;
    for j in 0..n {
        for i in 0..n {
            let exact = vortex.state(grid.x(i), grid.y(j), t_end);
            sum += (r.state.get(i, j).rho - exact.rho).abs();
        }
    }
    sum / (n * n) as f64
}

/// Least-squares slope of `log(error)` against `log(1/n)`.
fn fitted_rate(ns: &[usize], errors: &[f64]) -> f64 {
    let xs: Vec<f64> = ns.iter().map(|&n| -(n as f64).ln()).collect();
    let ys: Vec<f64> = errors.iter().map(|e| e.ln()).collect();
    let k = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / k, ys.iter().sum::<f64>() / k);
    let num: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let den: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    num / den
}

/// The isentropic vortex on 32^2, 64^2, 128^2 cells: fitted L1(rho) rate at
/// least 0.9 at first order and 1.8 at second (the requirement), and
/// the finest error within 10% of its measured value (the runs are
/// deterministic; 10% allows other compilers' rounding, ~1e-12 relative, many
/// times over while catching a real change of the scheme).
///
/// Measured (release, x86_64), L1(rho) at n = 32, 64, 128 and fitted rate:
///
/// | method | t | errors | rate |
/// |---|---|---|---|
/// | kaniel 1 | 0.25 | 2.579e-3, 1.351e-3, 6.95e-4 | 0.946 |
/// | godunov 1 | 0.25 | 3.049e-3, 1.589e-3, 8.16e-4 | 0.951 |
/// | kaniel 2 van-leer | 1 | 1.979e-3, 4.60e-4, 9.58e-5 | 2.18 |
/// | godunov 2 van-leer | 1 | 1.898e-3, 4.41e-4, 9.21e-5 | 2.18 |
///
/// First order runs to t = 0.25 because at t = 1 it is still pre-asymptotic
/// on these grids (measured pairwise rates 0.63, 0.76, 0.85, 0.91 from n = 16
/// to 256 for kaniel; 0.69 ... 0.93 for godunov: the O(h^2) part of the error
/// of a vortex smeared over its whole core still counts), and n = 256 would
/// take most of a minute.
#[test]
fn isentropic_vortex_converges_at_first_and_second_order() {
    let ns = [32usize, 64, 128];
    for (method, t_end, min_rate, finest) in [
        (Method::first(FluxName::Kaniel), 0.25, 0.9, 6.95e-4),
        (Method::first(FluxName::Godunov), 0.25, 0.9, 8.16e-4),
        (
            Method::second(FluxName::Kaniel, LimiterName::VanLeer),
            1.0,
            1.8,
            9.58e-5,
        ),
        (
            Method::second(FluxName::Godunov, LimiterName::VanLeer),
            1.0,
            1.8,
            9.21e-5,
        ),
    ] {
        let errors: Vec<f64> = ns.iter().map(|&n| vortex_error(method, n, t_end)).collect();
        let rate = fitted_rate(&ns, &errors);
        eprintln!("vortex {method}, t = {t_end}: L1(rho) {errors:?}, rate {rate:.3}");
        assert!(
            rate >= min_rate,
            "{method}: rate {rate} < {min_rate} ({errors:?})"
        );
        assert!(errors[2] <= 1.1 * finest, "{method}: {errors:?}");
    }
}

/// Every compiled variant of the face update gives the same bits (both stages
/// of SSP-RK2) on a lopsided 2D state whose sizes cross the band edges.
fn face_variants_same_bits<K: Kernel>(kernel: &K, what: &str) {
    use crate::simd::Variant;
    let gas = Gas::new(1.4);
    let grid = Grid2d::new(41, 35, [0.0, 1.0], [0.0, 0.85]);
    let b = Boundaries2d::all(Side::Transmissive);
    let mut old = State2d::from_fn(gas, &grid, lopsided);
    b.fill(gas, &grid, 0.0, &mut old);
    let measure = Measure2d {
        gamma_minus_1: gas.gamma - 1.0,
        speed_coefficient: 3.0,
        inv_dx: 1.0 / grid.dx,
        inv_dy: 1.0 / grid.dy,
    };
    let run = |v: Variant| {
        let mut update = FaceUpdate::with_variant(kernel, grid.nx, grid.ny, v);
        let mut stage = old.clone();
        let mut new = old.clone();
        let step = Step2d {
            dt: 0.1 * grid.dx,
            dt_dx: 0.1,
            dt_dy: 0.12,
        };
        let a = update.advance(&measure, &old, None, &mut stage, step, false);
        b.fill(gas, &grid, 0.0, &mut stage);
        let s = update.advance(&measure, &stage, Some(&old), &mut new, step, true);
        (new, a, s)
    };
    let portable = run(Variant::Portable);
    for v in Variant::available() {
        assert_eq!(run(v), portable, "{what} {v:?}");
    }
}

#[test]
fn every_simd_variant_of_the_face_update_gives_the_same_bits() {
    struct Variants(String);
    impl KernelVisitor for Variants {
        type Output = ();
        fn kernel<K: Kernel>(self, k: &K) {
            face_variants_same_bits(k, &self.0)
        }
    }
    let gas = Gas::new(1.4);
    for method in Method::every() {
        with_kernel(gas, method, Variants(method.to_string()));
    }
}

/// The first-order face-update stage of a method, from the one dispatch.
struct FirstOrderStage<'a>(&'a State2d, Option<&'a State2d>, Measure2d, Step2d);
impl KernelVisitor for FirstOrderStage<'_> {
    type Output = State2d;
    fn kernel<K: Kernel>(self, kernel: &K) -> State2d {
        let (input, base, measure, step) = (self.0, self.1, self.2, self.3);
        let mut out = input.clone();
        let mut update = FaceUpdate::new(kernel, input.nx, input.ny);
        update.advance(&measure, input, base, &mut out, step, false);
        out
    }
}

/// The 2D correction's recomputation is the face update's arithmetic: with
/// no face corrected it gives every cell of the stage bit for bit, with every
/// face corrected the first-order stage of the same flux bit for bit (both
/// stages of SSP-RK2, on a grid that is not square, dx != dy).
struct CorrectionIsTheStage(Gas, FluxName);
impl KernelVisitor for CorrectionIsTheStage {
    type Output = ();
    fn kernel<K: Kernel>(self, kernel: &K) {
        let (gas, flux) = (self.0, self.1);
        let grid = Grid2d::new(21, 18, [0.0, 1.0], [0.0, 0.8]);
        let b = Boundaries2d::all(Side::Transmissive);
        let mut old = State2d::from_fn(gas, &grid, lopsided);
        let mut other = State2d::from_fn(gas, &grid, |x, y| lopsided(y, x));
        b.fill(gas, &grid, 0.0, &mut old);
        b.fill(gas, &grid, 0.0, &mut other);
        let measure = Measure2d {
            gamma_minus_1: gas.gamma - 1.0,
            speed_coefficient: 3.0,
            inv_dx: 1.0 / grid.dx,
            inv_dy: 1.0 / grid.dy,
        };
        let dt = 0.4 / measure.state(&old);
        let step = Step2d {
            dt,
            dt_dx: dt / grid.dx,
            dt_dy: dt / grid.dy,
        };
        let mut update = FaceUpdate::new(kernel, grid.nx, grid.ny);
        for base in [None, Some(&other)] {
            let mut stage = old.clone();
            update.advance(&measure, &old, base, &mut stage, step, true);
            // A gas-kinetic flux corrects to its collisionless limit, Maxwell KFVS.
            let safe = if flux.one_stage() {
                FluxName::Maxwell
            } else {
                flux
            };
            let first = with_kernel(
                gas,
                Method::first(safe),
                FirstOrderStage(&old, base, measure, step),
            );
            for (corrected, want) in [(false, &stage), (true, &first)] {
                let mut out = old.clone();
                let mut plane_stage = PlaneStage {
                    kernel,
                    measure: &measure,
                    input: &old,
                    base,
                    out: &mut out,
                    step,
                    periodic: [false; 2],
                };
                let faces = vec![corrected; plane_stage.face_count()];
                for c in 0..plane_stage.cell_count() {
                    plane_stage.recompute(c, &faces);
                }
                let what = format!("{flux}, corrected {corrected}, blend {}", base.is_some());
                for j in 0..grid.ny {
                    for i in 0..grid.nx {
                        assert_eq!(out.get(i, j), want.get(i, j), "{what} at ({i}, {j})");
                    }
                }
            }
        }
    }
}

#[test]
fn correction_recomputes_the_face_update_and_its_first_order_stage_bit_for_bit() {
    let gas = Gas::new(1.4);
    for method in Method::every() {
        with_kernel(gas, method, CorrectionIsTheStage(gas, method.flux));
    }
}
