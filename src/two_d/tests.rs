//! Tests of the 2D solver: consistency with 1D, symmetries, conservation,
//! positivity, thread independence, failures and bad input.

use super::grid::{Conserved2d, Grid2d, Primitive2d, State2d};
use super::scheme::{advance, Measure2d};
use super::*;
use crate::boundary::{Boundaries, Side};
use crate::config::DEFAULT_CFL;
use crate::flux::{FluxName, Kaniel, Maxwell, SandersPrendergast, SplitConstants, Splitting};
use crate::gas::{Gas, Primitive};
use crate::grid::State;
use crate::scheme::{self as scheme1d, LimiterName, Measure, SplitKernel};
use crate::time_loop::{RunParams, RunResult};

pub(super) use crate::scheme::Method;

/// The 2D run parameters of a method.
pub(super) trait MethodParams {
    fn params(self, cfl: f64, t_end: f64, b: Boundaries2d) -> RunParams<Boundaries2d>;
}

impl MethodParams for Method {
    fn params(self, cfl: f64, t_end: f64, b: Boundaries2d) -> RunParams<Boundaries2d> {
        RunParams {
            order: self.order,
            limiter: self.limiter,
            ..RunParams::new(self.flux, cfl, t_end, b)
        }
    }
}

/// A Sod-like profile with a moving, heated right part (not symmetric).
pub(super) fn profile(x: f64) -> Primitive {
    if x < 0.37 {
        Primitive::new(1.0, 0.2, 1.0)
    } else {
        Primitive::new(0.125 + 0.3 * x, -0.4 * x, 0.1 + x * x)
    }
}

/// Which way the 1D profile is laid out on the 2D grid.
#[derive(Clone, Copy)]
pub(super) enum Along {
    X,
    Y,
}

/// `steps` steps of the 1D scheme and of the 2D scheme with the same
/// `dt/dx` on a profile along `along`: every row (column) equals the 1D lane
/// bit for bit. Sizes cross the band kernel's tile and band edges.
fn consistent_with_1d<S: Splitting>(along: Along) {
    let gas = Gas::new(1.4);
    let (n, m) = (super::scheme::BLOCK + 76, super::scheme::BAND + 5);
    // Both grids span [0, 1] along the profile, so the cell centres agree bitwise.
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
    let mut plane = State2d::from_fn(gas, &grid, |x, y| {
        let w = profile(match along {
            Along::X => x,
            Along::Y => y,
        });
        match along {
            Along::X => Primitive2d::new(w.rho, w.u, 0.0, w.p),
            Along::Y => Primitive2d::new(w.rho, 0.0, w.u, w.p),
        }
    });
    let boundaries = match along {
        Along::X => Boundaries2d {
            left: Side::Transmissive,
            right: Side::Transmissive,
            bottom: Side::Periodic,
            top: Side::Periodic,
        },
        Along::Y => Boundaries2d {
            left: Side::Periodic,
            right: Side::Periodic,
            bottom: Side::Transmissive,
            top: Side::Transmissive,
        },
    };
    let kernel = SplitKernel::<S>::new(gas);
    let measure = Measure {
        gamma_minus_1: gas.gamma - 1.0,
        speed_coefficient: S::XI_MAX,
    };
    let measure_2d = Measure2d {
        gamma_minus_1: gas.gamma - 1.0,
        speed_coefficient: S::XI_MAX,
        inv_dx: 1.0 / grid.dx,
        inv_dy: 1.0 / grid.dy,
    };
    let constants = SplitConstants::new(gas);
    let mut lane_new = lane.clone();
    let mut plane_new = plane.clone();
    for step in 0..40 {
        Boundaries::both(Side::Transmissive).fill(gas, &mut lane);
        boundaries.fill(gas, &grid, 0.0, &mut plane);
        let dt_dx = 0.4 / measure.state(&lane).max_speed;
        let sizes = scheme1d::Step { dt: dt_dx, dt_dx };
        scheme1d::advance(&kernel, &measure, &lane, None, &mut lane_new, sizes, 1);
        advance::<S>(
            &constants,
            &measure_2d,
            &plane,
            &mut plane_new,
            dt_dx,
            dt_dx,
            step % 2 == 0,
        );
        std::mem::swap(&mut lane, &mut lane_new);
        std::mem::swap(&mut plane, &mut plane_new);
    }
    assert_rows_are_the_lane(&lane, &plane, along, S::NAME);
}

/// Every row (`Along::X`) or column (`Along::Y`) of `plane` equals `lane`
/// bit for bit, with no tangential momentum.
pub(super) fn assert_rows_are_the_lane(
    lane: &crate::grid::State,
    plane: &State2d,
    along: Along,
    what: &str,
) {
    let (n, m) = match along {
        Along::X => (plane.nx, plane.ny),
        Along::Y => (plane.ny, plane.nx),
    };
    for k in 0..n {
        let want = lane.get(k);
        for l in 0..m {
            let (got, normal, tangential) = match along {
                Along::X => {
                    let c = plane.get(k, l);
                    (c, c.mom_x, c.mom_y)
                }
                Along::Y => {
                    let c = plane.get(l, k);
                    (c, c.mom_y, c.mom_x)
                }
            };
            let at = format!("{what} cell {k} of lane {l}");
            assert_eq!(got.rho, want.rho, "rho, {at}");
            assert_eq!(normal, want.mom, "normal momentum, {at}");
            assert_eq!(got.e_total, want.e_total, "energy, {at}");
            assert_eq!(tangential, 0.0, "tangential momentum, {at}");
        }
    }
}

#[test]
fn data_varying_in_x_only_reproduce_the_1d_run_bitwise() {
    consistent_with_1d::<Kaniel>(Along::X);
    consistent_with_1d::<Maxwell>(Along::X);
    consistent_with_1d::<SandersPrendergast>(Along::X);
}

#[test]
fn data_varying_in_y_only_reproduce_the_1d_run_bitwise() {
    consistent_with_1d::<Kaniel>(Along::Y);
    consistent_with_1d::<Maxwell>(Along::Y);
    consistent_with_1d::<SandersPrendergast>(Along::Y);
}

/// An asymmetric 2D problem on [0,1]^2: an off-centre high-pressure disc in
/// a gas that moves along x and shears along y.
pub(super) fn lopsided(x: f64, y: f64) -> Primitive2d {
    let r2 = (x - 0.3).powi(2) + (y - 0.6).powi(2);
    if r2 < 0.04 {
        Primitive2d::new(1.0, 0.1, -0.2, 1.0)
    } else {
        Primitive2d::new(0.125 + 0.1 * y, 0.3 * y, 0.1 * x, 0.1 + 0.05 * x)
    }
}

fn run(
    method: Method,
    grid: Grid2d,
    s: State2d,
    b: Boundaries2d,
    t_end: f64,
    threads: usize,
) -> RunResult<Grid2d> {
    let params = RunParams {
        threads,
        ..method.params(DEFAULT_CFL, t_end, b)
    };
    let r = run2d(Gas::new(1.4), grid, s, &params).expect("valid run");
    assert!(r.failure.is_none(), "{method}: {}", r.failure.unwrap());
    r
}

/// Every method: bit for bit under x -> -x (to round-off for the
/// second-order gas-kinetic flux) and under x <-> y.
#[test]
fn mirror_images_give_mirrored_solutions_bitwise() {
    let gas = Gas::new(1.4);
    let n = 40;
    let grid = Grid2d::new(n, n, [0.0, 1.0], [0.0, 1.0]);
    let b = Boundaries2d {
        left: Side::Reflective,
        right: Side::Transmissive,
        bottom: Side::Reflective,
        top: Side::Transmissive,
    };
    for flux in Method::every() {
        let base = run(
            flux,
            grid,
            State2d::from_fn(gas, &grid, lopsided),
            b,
            0.1,
            1,
        );
        // x -> -x: the problem seen in a mirror at x = 1/2, sides swapped.
        // Built cell by cell from the original (1 - x is not the mirrored
        // cell centre to the bit).
        let original = State2d::from_fn(gas, &grid, lopsided);
        let mut flipped = original.clone();
        for j in 0..n {
            for i in 0..n {
                let c = original.get(n - 1 - i, j);
                flipped.set(
                    i,
                    j,
                    Conserved2d {
                        mom_x: -c.mom_x,
                        ..c
                    },
                );
            }
        }
        let b_flipped = Boundaries2d {
            left: b.right,
            right: b.left,
            ..b
        };
        let mirror = run(flux, grid, flipped, b_flipped, 0.1, 1);
        // x <-> y: the problem seen in a mirror on the diagonal.
        let swapped = State2d::from_fn(gas, &grid, |x, y| {
            let w = lopsided(y, x);
            Primitive2d::new(w.rho, w.v, w.u, w.p)
        });
        let b_swapped = Boundaries2d {
            left: b.bottom,
            right: b.top,
            bottom: b.left,
            top: b.right,
        };
        let transposed = run(flux, grid, swapped, b_swapped, 0.1, 1);
        assert_eq!(base.steps, mirror.steps);
        assert_eq!(base.steps, transposed.steps);
        for j in 0..n {
            for i in 0..n {
                let c = base.state.get(i, j);
                let m = mirror.state.get(n - 1 - i, j);
                let want_m = Conserved2d {
                    mom_x: -c.mom_x,
                    ..c
                };
                // The second-order gas-kinetic flux sums its moments in an
                // order that is not mirror-symmetric: to round-off there.
                if flux.flux.one_stage() && flux.order == crate::scheme::Order::Second {
                    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * (1.0 + b.abs());
                    let ok = close(m.rho, want_m.rho)
                        && close(m.mom_x, want_m.mom_x)
                        && close(m.mom_y, want_m.mom_y)
                        && close(m.e_total, want_m.e_total);
                    assert!(ok, "{flux} x -> -x at ({i}, {j}): {m:?} vs {want_m:?}");
                } else {
                    assert_eq!(m, want_m, "{flux} x -> -x at ({i}, {j})");
                }
                let s = transposed.state.get(j, i);
                let want_s = Conserved2d {
                    mom_x: c.mom_y,
                    mom_y: c.mom_x,
                    ..c
                };
                assert_eq!(s, want_s, "{flux} x <-> y at ({i}, {j})");
            }
        }
    }
}

#[test]
fn diagonal_sod_stays_symmetric_about_the_diagonal_bitwise() {
    let gas = Gas::new(1.4);
    let n = 64;
    let grid = Grid2d::new(n, n, [0.0, 1.0], [0.0, 1.0]);
    let sod = |x: f64, y: f64| {
        if x + y < 1.0 {
            Primitive2d::new(1.0, 0.0, 0.0, 1.0)
        } else {
            Primitive2d::new(0.125, 0.0, 0.0, 0.1)
        }
    };
    for flux in Method::every() {
        let r = run(
            flux,
            grid,
            State2d::from_fn(gas, &grid, sod),
            Boundaries2d::all(Side::Transmissive),
            0.1,
            2,
        );
        for j in 0..n {
            for i in 0..n {
                let c = r.state.get(i, j);
                let d = r.state.get(j, i);
                assert_eq!(
                    c,
                    Conserved2d {
                        mom_x: d.mom_y,
                        mom_y: d.mom_x,
                        ..d
                    },
                    "{flux} at ({i}, {j})"
                );
            }
        }
        // The solution is not trivially uniform: the diaphragm has moved.
        assert!(r.state.get(n / 2 + 3, n / 2 + 3).mom_x > 0.0);
    }
}

#[test]
fn totals_are_conserved_to_round_off_on_a_periodic_domain() {
    let gas = Gas::new(1.4);
    let (nx, ny) = (48, 36);
    let grid = Grid2d::new(nx, ny, [0.0, 1.0], [0.0, 0.75]);
    let b = Boundaries2d::all(Side::Periodic);
    for flux in Method::every() {
        let start = State2d::from_fn(gas, &grid, lopsided);
        let before = start.totals(grid.dx, grid.dy);
        let r = run(flux, grid, start, b, 0.2, 2);
        assert!(r.steps > 20);
        let after = r.state.totals(grid.dx, grid.dy);
        // Each step (stage) adds and subtracts the same face fluxes: the totals
        // move by the rounding of the updates, ~1e-16 per cell and stage
        // relative to the state (measured: the compensated totals agree to the
        // bit after 20+ steps for every method here, except godunov order 1's
        // mom_x, off by 7e-18 of the scale); 1e-13 of the scale is ample.
        for (what, a, b, scale) in [
            ("mass", after.rho, before.rho, before.rho),
            ("mom_x", after.mom_x, before.mom_x, before.e_total),
            ("mom_y", after.mom_y, before.mom_y, before.e_total),
            ("energy", after.e_total, before.e_total, before.e_total),
        ] {
            assert!((a - b).abs() <= 1e-13 * scale, "{flux} {what}: {b} -> {a}");
        }
    }
}

/// Toro's cylindrical explosion (Toro sec. 17.1.1): r < 0.4: rho = 1, p = 1;
/// outside rho = 0.125, p = 0.1; gamma 1.4 on [-1,1]^2.
fn explosion(x: f64, y: f64) -> Primitive2d {
    if x * x + y * y < 0.16 {
        Primitive2d::new(1.0, 0.0, 0.0, 1.0)
    } else {
        Primitive2d::new(0.125, 0.0, 0.0, 0.1)
    }
}

#[test]
fn explosion_stays_positive_at_the_default_cfl_and_does_not_depend_on_threads() {
    let gas = Gas::new(1.4);
    let n = 100;
    let grid = Grid2d::new(n, n, [-1.0, 1.0], [-1.0, 1.0]);
    for flux in Method::every() {
        let start = State2d::from_fn(gas, &grid, explosion);
        let b = Boundaries2d::all(Side::Transmissive);
        let one = run(flux, grid, start.clone(), b, 0.25, 1);
        let two = run(flux, grid, start, b, 0.25, 2);
        assert_eq!(one.state, two.state, "{flux}: 1 and 2 threads differ");
        assert_eq!(one.t, 0.25);
        let mut min_rho = f64::INFINITY;
        let mut min_p = f64::INFINITY;
        for j in 0..n {
            for i in 0..n {
                let w = one.state.get(i, j).primitive(gas);
                min_rho = min_rho.min(w.rho);
                min_p = min_p.min(w.p);
            }
        }
        // Positivity with a wide margin (measured: the minima are the outer
        // state's 0.125 and 0.1 exactly, at 100^2 and 200^2, for every flux).
        assert!(
            min_rho > 0.05 && min_p > 0.05,
            "{flux}: min rho {min_rho}, min p {min_p}"
        );
    }
}

#[test]
fn a_failed_step_reports_its_cell_and_keeps_the_last_good_state() {
    let gas = Gas::new(1.4);
    let n = 40;
    let grid = Grid2d::new(n, n, [-1.0, 1.0], [-1.0, 1.0]);
    // The band kernel, the face path at second order (a failure in either
    // stage), and Godunov.
    for method in [
        Method::first(FluxName::Kaniel),
        Method::second(FluxName::Kaniel, LimiterName::VanLeer),
        Method::first(FluxName::Godunov),
        Method::second(FluxName::Godunov, LimiterName::Mc),
    ] {
        let start = State2d::from_fn(gas, &grid, explosion);
        let params = method.params(6.0, 1.0, Boundaries2d::all(Side::Transmissive));
        let r = run2d(gas, grid, start, &params).unwrap();
        let f = r.failure.expect("CFL 6 fails");
        assert_eq!(f.step, r.steps + 1, "{method}");
        assert!(f.t > r.t, "{method}");
        assert!(f.cell[0] < n && f.cell[1] < n, "{method}");
        assert!(
            !(f.rho > 0.0 && f.p > 0.0 && f.velocity[0].is_finite() && f.velocity[1].is_finite()),
            "{method}"
        );
        let measure = Measure2d {
            gamma_minus_1: 0.4,
            speed_coefficient: method.flux.speed_coefficient(gas),
            inv_dx: 1.0 / grid.dx,
            inv_dy: 1.0 / grid.dy,
        };
        assert_eq!(
            measure.first_bad(&r.state),
            None,
            "{method}: the kept state is good"
        );
    }
}

#[test]
fn bad_input_is_refused() {
    let gas = Gas::new(1.4);
    let grid = Grid2d::new(8, 8, [0.0, 1.0], [0.0, 1.0]);
    let start = State2d::from_fn(gas, &grid, explosion);
    let ok = RunParams::new(
        FluxName::Maxwell,
        0.8,
        0.1,
        Boundaries2d::all(Side::Transmissive),
    );
    let one_periodic = RunParams {
        boundaries: Boundaries2d {
            left: Side::Periodic,
            ..ok.boundaries
        },
        ..ok
    };
    let bad_inflow = RunParams {
        boundaries: Boundaries2d {
            top: Side::Inflow(Primitive2d::new(1.0, 0.0, 0.0, -1.0)),
            ..ok.boundaries
        },
        ..ok
    };
    for p in [one_periodic, bad_inflow] {
        let e = run2d(gas, grid, start.clone(), &p).unwrap_err();
        assert_eq!(e.exit_code(), 2, "{e}");
    }
    assert_eq!(
        run2d(Gas::new(3.5), grid, start.clone(), &ok)
            .unwrap_err()
            .exit_code(),
        2
    );
    // The Godunov flux has no gamma <= 3 limit (in a few steps at gamma = 5/3
    // and 3.5, first and second order); gamma <= 1 is refused for every flux.
    for method in [
        Method::first(FluxName::Godunov),
        Method::second(FluxName::Godunov, LimiterName::Minmod),
    ] {
        let p = method.params(0.8, 0.02, ok.boundaries);
        for gamma in [5.0 / 3.0, 3.5] {
            let r = run2d(Gas::new(gamma), grid, start.clone(), &p).expect("godunov any gamma");
            assert!(r.failure.is_none() && r.t == 0.02, "{method} gamma {gamma}");
        }
        let e = run2d(Gas::new(1.0), grid, start.clone(), &p).unwrap_err();
        assert_eq!(e.exit_code(), 2, "{e}");
    }
    let mut bad = start;
    let k = bad.index(3, 4);
    bad.rho[k] = -1.0;
    let e = run2d(gas, grid, bad, &ok).unwrap_err();
    assert!(e.to_string().contains("(3, 4)"), "{e}");
}

#[test]
fn inflow_and_reflective_sides_fill_their_ghosts() {
    let gas = Gas::new(1.4);
    let grid = Grid2d::new(3, 2, [0.0, 1.0], [0.0, 1.0]);
    let mut s = State2d::from_fn(gas, &grid, |x, y| {
        Primitive2d::new(1.0 + x, 0.5, -0.25, 1.0 + y)
    });
    let inflow = Primitive2d::new(8.0, 8.25, 0.0, 116.5);
    let b = Boundaries2d {
        left: Side::Inflow(inflow),
        right: Side::Reflective,
        bottom: Side::Reflective,
        top: Side::Transmissive,
    };
    b.fill(gas, &grid, 0.0, &mut s);
    let stride = s.stride();
    let at = |s: &State2d, is: usize, js: usize| s.get_stored(js * stride + is);
    let g = super::grid::GHOSTS;
    for j in 0..2 {
        for d in 1..=g {
            assert_eq!(at(&s, g - d, g + j), Conserved2d::of(gas, &inflow));
            let mirror = s.get(3 - d, j);
            assert_eq!(
                at(&s, g + 2 + d, g + j),
                Conserved2d {
                    mom_x: -mirror.mom_x,
                    ..mirror
                }
            );
        }
    }
    for i in 0..3 {
        for d in 1..=g {
            let mirror = s.get(i, d - 1);
            assert_eq!(
                at(&s, g + i, g - d),
                Conserved2d {
                    mom_y: -mirror.mom_y,
                    ..mirror
                }
            );
            assert_eq!(at(&s, g + i, g + 1 + d), s.get(i, 1));
        }
    }
}

/// A split side takes its segment by the ghost's own coordinate along the
/// side and the moving point `at + speed t` (the double Mach reflection's
/// top and bottom).
#[test]
fn split_sides_switch_segment_at_the_moving_point() {
    use crate::boundary::{Segment, Split};
    let gas = Gas::new(1.4);
    let grid = Grid2d::new(8, 2, [0.0, 4.0], [0.0, 1.0]);
    let mut s = State2d::from_fn(gas, &grid, |x, _| {
        Primitive2d::new(1.0 + x, 0.5, -0.25, 1.0)
    });
    let (pre, post) = (
        Primitive2d::new(1.4, 0.0, 0.0, 1.0),
        Primitive2d::new(8.0, 8.25, -4.76, 116.5),
    );
    let b = Boundaries2d {
        left: Side::Transmissive,
        right: Side::Transmissive,
        bottom: Side::Split(Split {
            at: 1.0,
            speed: 0.0,
            before: Segment::Inflow(post),
            after: Segment::Reflective,
        }),
        top: Side::Split(Split {
            at: 1.0,
            speed: 2.0,
            before: Segment::Inflow(post),
            after: Segment::Inflow(pre),
        }),
    };
    b.validate().unwrap();
    // At t = 0.5 the top's point is at x = 2: cells centred at 0.25 ... 1.75 are post-shock.
    b.fill(gas, &grid, 0.5, &mut s);
    let g = super::grid::GHOSTS;
    let stride = s.stride();
    let at = |s: &State2d, is: usize, js: usize| s.get_stored(js * stride + is);
    for i in 0..8 {
        let top = at(&s, g + i, g + 2);
        let want_top = if grid.x(i) < 2.0 { post } else { pre };
        assert_eq!(top, Conserved2d::of(gas, &want_top), "top, column {i}");
        let bottom = at(&s, g + i, g - 1);
        if grid.x(i) < 1.0 {
            assert_eq!(bottom, Conserved2d::of(gas, &post), "bottom, column {i}");
        } else {
            let mirror = s.get(i, 0);
            assert_eq!(bottom.mom_y, -mirror.mom_y, "bottom wall, column {i}");
            assert_eq!(bottom.rho, mirror.rho);
        }
    }
}
