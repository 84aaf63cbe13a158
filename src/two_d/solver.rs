//! The time loop of a 2D run: ghosts, time step, unsplit update,
//! admissibility once per step (or stage), and a clean stop on a non-physical
//! state.
//!
//! Time step (unsplit, so both directions share one CFL number):
//! `dt = CFL / max_ij ( (|u| + k sqrt(T)) / dx + (|v| + k sqrt(T)) / dy )`
//! with `k` the flux's speed coefficient ([`FluxName::speed_coefficient`], the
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
//! forward-Euler step under the same condition. No positivity bound is claimed
//! for the MUSCL stages beyond this; a face value that is not admissible falls
//! back to zero slope (counted in [`RunResult2d::fallbacks`]), and a bad cell
//! after any stage stops the run cleanly.
//!
//! Which update runs (one `match` per run, monomorphized over flux x order x
//! limiter): first-order kinetic splittings use the band kernel of
//! [`super::scheme`] (the fast path); Godunov (either order) and second order
//! use the face update of [`super::faces`] with a kernel of [`super::kernels`].
//! Ghosts are filled at the step's time before the first stage and at `t + dt`
//! before the second.

use std::time::Instant;

use super::boundary::Boundaries2d;
use super::faces::{FaceUpdate, Step2d};
use super::grid::{Grid2d, Primitive2d, State2d};
use super::observe::{Observer, Schedule};
use super::scheme::{advance, Measure2d};
use crate::error::{KfvsError, Result};
use crate::flux::{FluxName, SplitConstants, Splitting};
use crate::gas::Gas;
use crate::scheme::limiter::{LimiterName, Order};
use crate::scheme::{with_kernel, FaceKernel, Kernel, KernelVisitor, Method};

/// Numerical parameters of one 2D run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunParams2d {
    pub flux: FluxName,
    pub cfl: f64,
    pub t_end: f64,
    pub boundaries: Boundaries2d,
    /// First order (three-point) or second order (MUSCL + SSP-RK2).
    pub order: Order,
    /// Slope limiter of the second-order reconstruction.
    pub limiter: LimiterName,
    /// Threads for the update (1: no rayon at all).
    pub threads: usize,
    /// Stop after this many steps even before `t_end` (benchmarks).
    pub max_steps: Option<usize>,
}

impl RunParams2d {
    /// First order, one thread, no step limit.
    pub fn new(flux: FluxName, cfl: f64, t_end: f64, boundaries: Boundaries2d) -> Self {
        Self {
            flux,
            cfl,
            t_end,
            boundaries,
            order: Order::First,
            limiter: LimiterName::VanLeer,
            threads: 1,
            max_steps: None,
        }
    }
}

impl RunParams2d {
    /// The same at second order with `limiter`.
    pub fn second_order(self, limiter: LimiterName) -> Self {
        Self {
            order: Order::Second,
            limiter,
            ..self
        }
    }
}

/// Where and how a 2D run stopped on a non-physical state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Failure2d {
    /// The step that produced the bad state (1-based).
    pub step: usize,
    /// Time the failed step would have reached.
    pub t: f64,
    /// First bad cell (row by row) and its centre.
    pub i: usize,
    pub j: usize,
    pub x: f64,
    pub y: f64,
    /// Its (bad) primitive state.
    pub state: Primitive2d,
}

impl std::fmt::Display for Failure2d {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let w = &self.state;
        write!(
            f,
            "non-physical state at step {} (t = {:.6e}) in cell ({}, {}) (x = {:.6}, y = {:.6}): rho = {:.6e}, u = {:.6e}, v = {:.6e}, p = {:.6e}",
            self.step, self.t, self.i, self.j, self.x, self.y, w.rho, w.u, w.v, w.p
        )
    }
}

/// The outcome of a 2D run: the last good state and how the run went.
#[derive(Debug, Clone)]
pub struct RunResult2d {
    /// Last good state (ghosts filled for it).
    pub state: State2d,
    /// Time of `state`.
    pub t: f64,
    /// Completed steps.
    pub steps: usize,
    /// Wall time of the time loop (setup excluded).
    pub wall_seconds: f64,
    /// Interior (cell, direction) pairs, summed over stages, whose
    /// second-order reconstruction fell back to zero slope (0 at first order).
    pub fallbacks: u64,
    pub failure: Option<Failure2d>,
}

/// Check what the 2D solver supports.
fn validate(gas: Gas, grid: &Grid2d, initial: &State2d, p: &RunParams2d) -> Result<()> {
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
    if !(p.cfl > 0.0 && p.cfl.is_finite()) {
        return Err(KfvsError::invalid("cfl", p.cfl, "a finite number > 0"));
    }
    if p.t_end.is_nan() || p.t_end < 0.0 {
        return Err(KfvsError::invalid("t_end", p.t_end, ">= 0"));
    }
    if p.threads < 1 || p.threads > 1024 {
        return Err(KfvsError::invalid("threads", p.threads, "1 ... 1024"));
    }
    if grid.nx < 1 || grid.ny < 1 || (initial.nx, initial.ny) != (grid.nx, grid.ny) {
        return Err(KfvsError::invalid(
            "initial state",
            format!("{} x {} cells", initial.nx, initial.ny),
            format!("the grid's {} x {} cells, at least 1 x 1", grid.nx, grid.ny),
        ));
    }
    p.boundaries.validate()
}

/// Run `params.flux` from `initial` until `t_end` (or `max_steps`), on a thread
/// pool of `params.threads` when that is above 1. Bad parameters or a bad
/// initial state are errors; a bad state during the run stops it with a
/// [`Failure2d`] and the last good state.
pub fn run2d(
    gas: Gas,
    grid: Grid2d,
    initial: State2d,
    params: &RunParams2d,
) -> Result<RunResult2d> {
    run2d_with(gas, grid, initial, params, None, None)
}

/// [`run2d`] that lands on every multiple of `every` in time and hands the
/// state there, and progress events, to `observer` ([`super::observe`]).
/// Landing on a snapshot time cuts the step before it, so the steps differ
/// from an unobserved run's only when `every` is given.
pub fn run2d_observed(
    gas: Gas,
    grid: Grid2d,
    initial: State2d,
    params: &RunParams2d,
    every: Option<f64>,
    observer: Observer<'_>,
) -> Result<RunResult2d> {
    run2d_with(gas, grid, initial, params, every, Some(observer))
}

fn run2d_with(
    gas: Gas,
    grid: Grid2d,
    initial: State2d,
    params: &RunParams2d,
    every: Option<f64>,
    observer: Option<Observer<'_>>,
) -> Result<RunResult2d> {
    validate(gas, &grid, &initial, params)?;
    let mut w = Watch {
        schedule: Schedule::new(every, params.t_end),
        observer,
    };
    if params.threads > 1 {
        if let Ok(pool) = rayon::ThreadPoolBuilder::new()
            .num_threads(params.threads)
            .build()
        {
            return pool.install(|| by_flux(gas, grid, initial, params, &mut w));
        }
    }
    by_flux(gas, grid, initial, params, &mut w)
}

/// The snapshot schedule and the observer of one run.
struct Watch<'a> {
    schedule: Schedule,
    observer: Option<Observer<'a>>,
}

impl Watch<'_> {
    fn after_step(&mut self, steps: usize, t: f64, state: &State2d) -> Result<()> {
        self.schedule
            .after_step(steps, t, state, &mut self.observer)
    }
}

/// Run the method's monomorphized loop ([`with_kernel`], the one dispatch):
/// the band kernel for first-order splittings, the face update otherwise.
fn by_flux(
    gas: Gas,
    grid: Grid2d,
    initial: State2d,
    p: &RunParams2d,
    w: &mut Watch<'_>,
) -> Result<RunResult2d> {
    struct Plane<'a, 'w> {
        gas: Gas,
        grid: Grid2d,
        initial: State2d,
        p: &'a RunParams2d,
        w: &'a mut Watch<'w>,
    }
    impl KernelVisitor for Plane<'_, '_> {
        type Output = Result<RunResult2d>;
        fn kernel<K: Kernel>(self, kernel: &K) -> Self::Output {
            face_loop(kernel, self.gas, self.grid, self.initial, self.p, self.w)
        }
        fn first_order_splitting<S: Splitting>(self, _gas: Gas) -> Self::Output {
            time_loop::<S>(self.gas, self.grid, self.initial, self.p, self.w)
        }
    }
    let method = Method {
        flux: p.flux,
        order: p.order,
        limiter: p.limiter,
    };
    with_kernel(
        gas,
        method,
        Plane {
            gas,
            grid,
            initial,
            p,
            w,
        },
    )
}

/// The measurement of a run's states (rate of the time step, admissibility).
fn measure_of(gas: Gas, grid: &Grid2d, p: &RunParams2d) -> Measure2d {
    Measure2d {
        gamma_minus_1: gas.gamma - 1.0,
        speed_coefficient: p.flux.speed_coefficient(gas),
        inv_dx: 1.0 / grid.dx,
        inv_dy: 1.0 / grid.dy,
    }
}

/// The initial state must be admissible everywhere.
fn check_initial(gas: Gas, measure: &Measure2d, s: &State2d) -> Result<()> {
    match measure.first_bad(s) {
        Some((i, j)) => Err(KfvsError::invalid(
            "initial state",
            format!("{:?} at cell ({i}, {j})", s.get(i, j).primitive(gas)),
            "finite with rho > 0 and p > 0 everywhere",
        )),
        None => Ok(()),
    }
}

/// The failure report of the first bad cell of `s` (the slow path).
fn failure_at(
    gas: Gas,
    grid: &Grid2d,
    measure: &Measure2d,
    s: &State2d,
    step: usize,
    t: f64,
) -> Failure2d {
    let (i, j) = measure.first_bad(s).expect("an inadmissible cell");
    Failure2d {
        step,
        t,
        i,
        j,
        x: grid.x(i),
        y: grid.y(j),
        state: s.get(i, j).primitive(gas),
    }
}

/// The time loop of the face update with kernel `K`: forward Euler at first
/// order, SSP-RK2 at second (ghosts of the stage filled at `t + dt`).
fn face_loop<K: FaceKernel<f64>>(
    kernel: &K,
    gas: Gas,
    grid: Grid2d,
    initial: State2d,
    p: &RunParams2d,
    w: &mut Watch<'_>,
) -> Result<RunResult2d> {
    let measure = measure_of(gas, &grid, p);
    check_initial(gas, &measure, &initial)?;
    let mut old = initial;
    p.boundaries.fill(gas, &grid, 0.0, &mut old);
    let mut new = old.clone();
    // The first stage of SSP-RK2; not allocated at first order.
    let mut stage = match p.order {
        Order::First => None,
        Order::Second => Some(old.clone()),
    };
    let mut update = FaceUpdate::new(kernel, grid.nx, grid.ny);
    let mut rate = measure.state(&old);
    let (mut t, mut steps, mut fallbacks, mut failure) = (0.0f64, 0usize, 0u64, None);
    let parallel = p.threads > 1;
    let start = Instant::now();
    while t < p.t_end && p.max_steps.is_none_or(|m| steps < m) {
        let (dt, t_new) = w.schedule.clamp(t, p.cfl / rate);
        let step = Step2d {
            dt,
            dt_dx: dt / grid.dx,
            dt_dy: dt / grid.dy,
        };
        let stats = match stage.as_mut() {
            None => update.advance(&measure, &old, None, &mut new, step, parallel),
            Some(stage) => {
                let first = update.advance(&measure, &old, None, stage, step, parallel);
                fallbacks += first.fallbacks;
                if first.max_rate == f64::INFINITY {
                    failure = Some(failure_at(gas, &grid, &measure, stage, steps + 1, t_new));
                    break;
                }
                p.boundaries.fill(gas, &grid, t_new, stage);
                update.advance(&measure, stage, Some(&old), &mut new, step, parallel)
            }
        };
        fallbacks += stats.fallbacks;
        if stats.max_rate == f64::INFINITY {
            failure = Some(failure_at(gas, &grid, &measure, &new, steps + 1, t_new));
            break;
        }
        std::mem::swap(&mut old, &mut new);
        t = t_new;
        p.boundaries.fill(gas, &grid, t, &mut old);
        steps += 1;
        rate = stats.max_rate;
        w.after_step(steps, t, &old)?;
    }
    Ok(RunResult2d {
        state: old,
        t,
        steps,
        wall_seconds: start.elapsed().as_secs_f64(),
        fallbacks,
        failure,
    })
}

/// The first-order kinetic time loop on the band kernel (the fast path).
fn time_loop<S: Splitting>(
    gas: Gas,
    grid: Grid2d,
    initial: State2d,
    p: &RunParams2d,
    w: &mut Watch<'_>,
) -> Result<RunResult2d> {
    let constants = SplitConstants::new(gas);
    let measure = measure_of(gas, &grid, p);
    check_initial(gas, &measure, &initial)?;
    let mut old = initial;
    p.boundaries.fill(gas, &grid, 0.0, &mut old);
    let mut new = old.clone();
    let mut rate = measure.state(&old);
    let (mut t, mut steps, mut failure) = (0.0f64, 0usize, None);
    let parallel = p.threads > 1;
    let start = Instant::now();
    while t < p.t_end && p.max_steps.is_none_or(|m| steps < m) {
        let (dt, t_new) = w.schedule.clamp(t, p.cfl / rate);
        let new_rate = advance::<S>(
            &constants,
            &measure,
            &old,
            &mut new,
            dt / grid.dx,
            dt / grid.dy,
            parallel,
        );
        if new_rate == f64::INFINITY {
            failure = Some(failure_at(gas, &grid, &measure, &new, steps + 1, t_new));
            break;
        }
        std::mem::swap(&mut old, &mut new);
        t = t_new;
        p.boundaries.fill(gas, &grid, t, &mut old);
        steps += 1;
        rate = new_rate;
        w.after_step(steps, t, &old)?;
    }
    Ok(RunResult2d {
        state: old,
        t,
        steps,
        wall_seconds: start.elapsed().as_secs_f64(),
        fallbacks: 0,
        failure,
    })
}
