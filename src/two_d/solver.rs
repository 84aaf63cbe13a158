//! 2D runs: the unsplit updates as [`Stepper`]s of the one time loop
//! ([`crate::time_loop`]), and what a 2D run validates before it starts.
//!
//! Time step (unsplit, so both directions share one CFL number):
//! `dt = CFL / max_ij ( (|u| + k sqrt(T)) / dx + (|v| + k sqrt(T)) / dy )`
//! with `k` the flux's speed coefficient ([`crate::flux::FluxName::speed_coefficient`], the
//! same as in 1D): the splitting's `XI_MAX` (`sqrt3` for kaniel and
//! sanders-prendergast, `3` for maxwell), so `k sqrt(T)` is the largest
//! molecular speed relative to the gas; for godunov `k = sqrt(gamma)`, so
//! `k sqrt(T) = c = sqrt(gamma p / rho)`, the sound speed (Toro eq. 6.17 in 1D).
//!
//! Why this form: with `s_x = |u| + k sqrt(T)`, `s_y` likewise and
//! `sigma = dt (s_x/dx + s_y/dy) <= CFL`, the unsplit step
//! `U - dt/dx dF - dt/dy dG` is the convex combination
//! `theta (U - dt/(theta dx) dF) + (1 - theta) (U - dt/((1 - theta) dy) dG)`
//! with `theta = dt s_x / (dx sigma)`, of two 1D steps each at the 1D Courant
//! number `sigma`. So CFL = 1 is the bound under which the first-order unsplit
//! update keeps what the 1D first-order update has at Courant number 1
//! (positivity for the kinetic splittings, one-cell-per-step molecules; the
//! usual `|u| + c` stability limit for Godunov). For a problem that varies
//! along x only, it is at most the 1D step at `dx = dy` (the y molecules or
//! waves count too), half of it when `|u| = k sqrt(T)`. The last step is cut
//! to land on `t_end`.
//!
//! Second order (MUSCL per direction + SSP-RK2, [`super::faces`]) takes the
//! same time step, as 1D does: SSP-RK2 has SSP coefficient 1, each stage is a
//! forward-Euler step under the same condition. A face value that is not
//! admissible falls back to zero slope (counted in [`RunResult::fallbacks`]);
//! a stage that leaves a bad cell is mended by the first-order flux correction
//! ([`crate::scheme::correction`], counted in [`RunResult::corrected_faces`]),
//! and one that first order cannot mend stops the run cleanly.
//!
//! Which update runs (one `match` per run, monomorphized over flux x order x
//! limiter): first-order kinetic splittings use the band kernel of
//! [`super::scheme`] (the fast path); Godunov (either order) and second order
//! use the face update of [`super::faces`] with a kernel of [`crate::scheme::kernels`].
//!

use super::boundary::Boundaries2d;
use super::faces::{correct, FaceUpdate, Step2d};
use super::grid::{Grid2d, State2d};
use super::scheme::{advance, Measure2d};
use crate::error::{KfvsError, Result};
use crate::flux::{SplitConstants, Splitting};
use crate::gas::Gas;
use crate::scheme::{with_kernel, FaceKernel, Kernel, KernelVisitor, Method};
use crate::time_loop::{self, Hooks, Mesh, NonPhysical, RunParams, RunResult, Stage, Stepper};

impl Mesh for Grid2d {
    type State = State2d;
    type Index = [usize; 2];
    type Point = [f64; 2];

    fn non_physical(
        &self,
        gas: Gas,
        s: &State2d,
        [i, j]: [usize; 2],
        step: usize,
        t: f64,
    ) -> NonPhysical<Grid2d> {
        let w = s.get(i, j).primitive(gas);
        NonPhysical {
            step,
            t,
            cell: [i, j],
            centre: [self.x(i), self.y(j)],
            rho: w.rho,
            velocity: [w.u, w.v],
            p: w.p,
        }
    }
}

/// Everything a run needs, checked before it starts (an error names the
/// value and what is valid).
fn validate(gas: Gas, grid: &Grid2d, initial: &State2d, p: &RunParams<Boundaries2d>) -> Result<()> {
    if p.flux.is_kinetic() && !(gas.gamma > 1.0 && gas.gamma <= 3.0) {
        return Err(KfvsError::invalid(
            "gamma",
            gas.gamma,
            "1 < gamma <= 3 for the kinetic splittings",
        ));
    }
    if !(gas.gamma > 1.0 && gas.gamma.is_finite()) {
        return Err(KfvsError::invalid(
            "gamma",
            gas.gamma,
            "a finite number > 1",
        ));
    }
    check_run(p.cfl, p.t_end, p.threads, grid, initial)?;
    p.boundaries.validate()?;
    let measure = measure_of(gas, grid, p);
    match measure.first_bad(initial) {
        Some((i, j)) => Err(KfvsError::invalid(
            "initial state",
            format!("{:?} at cell ({i}, {j})", initial.get(i, j).primitive(gas)),
            "finite with rho > 0 and p > 0 everywhere",
        )),
        None => Ok(()),
    }
}

/// The checks every 2D run (finite volume or particles) makes of its CFL
/// number, end time, thread count and grid.
pub(crate) fn check_run(
    cfl: f64,
    t_end: f64,
    threads: usize,
    grid: &Grid2d,
    initial: &State2d,
) -> Result<()> {
    if !(cfl > 0.0 && cfl.is_finite()) {
        return Err(KfvsError::invalid("cfl", cfl, "a finite number > 0"));
    }
    if t_end.is_nan() || t_end < 0.0 {
        return Err(KfvsError::invalid("t_end", t_end, ">= 0"));
    }
    if !(1..=1024).contains(&threads) {
        return Err(KfvsError::invalid("threads", threads, "1 ... 1024"));
    }
    if grid.nx < 1 || grid.ny < 1 || (initial.nx, initial.ny) != (grid.nx, grid.ny) {
        return Err(KfvsError::invalid(
            "initial state",
            format!("{} x {} cells", initial.nx, initial.ny),
            format!("the grid's {} x {} cells, at least 1 x 1", grid.nx, grid.ny),
        ));
    }
    Ok(())
}

/// Run `params.flux` from `initial` until `t_end` (or `max_steps`), on a
/// thread pool of `params.threads` when that is above 1. Bad input is an
/// error; a bad state during the run stops it with a [`NonPhysical`] report.
pub fn run2d(
    gas: Gas,
    grid: Grid2d,
    initial: State2d,
    params: &RunParams<Boundaries2d>,
) -> Result<RunResult<Grid2d>> {
    run2d_observed(gas, grid, initial, params, Hooks::none())
}

/// [`run2d`] with the snapshots, observer and resumed state of `hooks`.
pub fn run2d_observed(
    gas: Gas,
    grid: Grid2d,
    initial: State2d,
    params: &RunParams<Boundaries2d>,
    hooks: Hooks<'_, State2d>,
) -> Result<RunResult<Grid2d>> {
    validate(gas, &grid, &initial, params)?;
    struct Plane<'a, 'o> {
        gas: Gas,
        grid: Grid2d,
        initial: State2d,
        p: &'a RunParams<Boundaries2d>,
        hooks: Hooks<'o, State2d>,
    }
    impl Plane<'_, '_> {
        fn run<St: Stepper<Mesh = Grid2d>>(self, mut stepper: St) -> Result<RunResult<Grid2d>> {
            time_loop::run(&mut stepper, self.initial, self.p, self.hooks)
        }
        fn plane(&self) -> Plane2d {
            Plane2d {
                gas: self.gas,
                grid: self.grid,
                measure: measure_of(self.gas, &self.grid, self.p),
                boundaries: self.p.boundaries,
                parallel: self.p.threads > 1,
            }
        }
    }
    impl KernelVisitor for Plane<'_, '_> {
        type Output = Result<RunResult<Grid2d>>;
        fn kernel<K: Kernel>(self, kernel: &K) -> Self::Output {
            // The 2D stencils are three cells wide (Stencil::three).
            let half_width = <K as FaceKernel<f64>>::HALF_WIDTH;
            assert_eq!(
                half_width, 1,
                "order 3 in 2D is refused by the configuration"
            );
            let update = FaceUpdate::new(kernel, self.grid.nx, self.grid.ny);
            let plane = self.plane();
            self.run(FaceStepper { plane, update })
        }
        fn first_order_splitting<S: Splitting>(self, gas: Gas) -> Self::Output {
            let plane = self.plane();
            self.run(BandStepper::<S> {
                plane,
                constants: SplitConstants::new(gas),
                splitting: std::marker::PhantomData,
            })
        }
    }
    let method = Method {
        flux: params.flux,
        order: params.order,
        limiter: params.limiter,
    };
    let plane = Plane {
        gas,
        grid,
        initial,
        p: params,
        hooks,
    };
    time_loop::with_threads(params.threads, || with_kernel(gas, method, plane))
}

fn measure_of(gas: Gas, grid: &Grid2d, p: &RunParams<Boundaries2d>) -> Measure2d {
    Measure2d {
        gamma_minus_1: gas.gamma - 1.0,
        speed_coefficient: p.flux.speed_coefficient(gas),
        inv_dx: 1.0 / grid.dx,
        inv_dy: 1.0 / grid.dy,
    }
}

/// What both 2D steppers share: the grid, its boundaries and the measure.
struct Plane2d {
    gas: Gas,
    grid: Grid2d,
    measure: Measure2d,
    boundaries: Boundaries2d,
    parallel: bool,
}

/// The face update with kernel `K` (any flux, either order).
struct FaceStepper<'k, K: FaceKernel<f64>> {
    plane: Plane2d,
    update: FaceUpdate<'k, K>,
}

/// The first-order band kernel of splitting `S` (the fast path).
struct BandStepper<S> {
    plane: Plane2d,
    constants: SplitConstants,
    splitting: std::marker::PhantomData<S>,
}

/// The parts of [`Stepper`] that do not depend on the update.
macro_rules! plane_stepper {
    () => {
        type Mesh = Grid2d;
        fn mesh(&self) -> Grid2d {
            self.plane.grid
        }
        fn gas(&self) -> Gas {
            self.plane.gas
        }
        fn fill(&self, t: f64, s: &mut State2d) {
            let p = &self.plane;
            p.boundaries.fill(p.gas, &p.grid, t, s);
        }
        fn measure(&self, s: &State2d) -> f64 {
            self.plane.measure.state(s)
        }
        fn time_step(&self, cfl: f64, rate: f64) -> f64 {
            cfl / rate
        }
        fn non_physical(&self, s: &State2d, step: usize, t: f64) -> NonPhysical<Grid2d> {
            let p = &self.plane;
            let (i, j) = p.measure.first_bad(s).expect("an inadmissible cell");
            p.grid.non_physical(p.gas, s, [i, j], step, t)
        }
    };
}

impl<K: FaceKernel<f64>> Stepper for FaceStepper<'_, K> {
    plane_stepper!();
    fn stage(
        &mut self,
        input: &State2d,
        base: Option<(&State2d, f64)>,
        out: &mut State2d,
        dt: f64,
    ) -> Stage {
        // The 2D faces have SSP-RK2's completion only (order 3 is refused
        // in 2D by the configuration).
        let base = base.map(|(b, w)| {
            assert_eq!(w, 0.5, "the 2D stage takes SSP-RK2 stages only");
            b
        });
        let p = &self.plane;
        let step = Step2d {
            dt,
            dt_dx: dt / p.grid.dx,
            dt_dy: dt / p.grid.dy,
        };
        let stats = self
            .update
            .advance(&p.measure, input, base, out, step, p.parallel);
        let mut stage = Stage {
            speed: stats.max_rate,
            fallbacks: stats.fallbacks,
            corrected_faces: 0,
            floored_cells: 0,
        };
        if stats.max_rate == f64::INFINITY {
            let (k, m, b) = (self.update.kernel(), &p.measure, &p.boundaries);
            if let Some(c) = correct(k, m, input, base, out, step, b) {
                stage.speed = m.state(out);
                stage.corrected_faces = c.faces;
                stage.floored_cells = c.floored_cells;
            }
        }
        stage
    }
}

impl<S: Splitting> Stepper for BandStepper<S> {
    plane_stepper!();
    fn stage(
        &mut self,
        input: &State2d,
        base: Option<(&State2d, f64)>,
        out: &mut State2d,
        dt: f64,
    ) -> Stage {
        assert!(base.is_none(), "the band kernel is first order");
        let p = &self.plane;
        let rate = advance::<S>(
            &self.constants,
            &p.measure,
            input,
            out,
            dt / p.grid.dx,
            dt / p.grid.dy,
            p.parallel,
        );
        Stage {
            speed: rate,
            fallbacks: 0,
            corrected_faces: 0,
            floored_cells: 0,
        }
    }
}
