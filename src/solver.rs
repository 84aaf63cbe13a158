//! The time loop of a 1D run: boundary ghosts, time step, three-point update,
//! admissibility once per step, and a clean stop on a non-physical state.
//!
//! Time step: `dt = CFL dx / max_j (|u_j| + k sqrt(T_j))` with `k` the flux's
//! speed coefficient ([`FluxName::speed_coefficient`]): the splitting's largest
//! molecular speed (`sqrt3` for kaniel and sanders-prendergast, `3` for maxwell),
//! or `sqrt(gamma)` for godunov, where it is the usual `|u| + c` (Toro eq. 6.17).
//! CFL = 1 is then the one-cell limit of each method. The last step is cut so
//! that the run lands exactly on `t_end`. Second order takes the same time step
//! (SSP-RK2 has SSP coefficient 1) and two forward-Euler stages per step.

use std::time::Instant;

use crate::boundary::Boundaries;
use crate::flux::FluxName;
use crate::gas::{Gas, Primitive};
use crate::grid::{Grid, State};
use crate::scheme::{
    advance, with_kernel, FaceKernel, Kernel, KernelVisitor, LimiterName, Measure, Method, Order,
    Step,
};

/// Numerical parameters of one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunParams {
    pub flux: FluxName,
    /// First order (three-point) or second order (MUSCL + SSP-RK2).
    pub order: Order,
    /// Slope limiter of the second-order reconstruction.
    pub limiter: LimiterName,
    pub cfl: f64,
    pub t_end: f64,
    pub boundaries: Boundaries,
    /// Threads for the update (1: no rayon at all).
    pub threads: usize,
    /// Stop after this many steps even before `t_end` (benchmarks).
    pub max_steps: Option<usize>,
}

impl RunParams {
    /// First order, transmissive, one thread, no step limit.
    pub fn new(flux: FluxName, cfl: f64, t_end: f64, boundaries: Boundaries) -> Self {
        Self {
            flux,
            order: Order::First,
            limiter: LimiterName::VanLeer,
            cfl,
            t_end,
            boundaries,
            threads: 1,
            max_steps: None,
        }
    }

    pub fn second_order(self, limiter: LimiterName) -> Self {
        Self {
            order: Order::Second,
            limiter,
            ..self
        }
    }
}

/// Where and how a run stopped on a non-physical state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Failure {
    /// The step that produced the bad state (1-based).
    pub step: usize,
    /// Time the failed step would have reached.
    pub t: f64,
    /// First bad cell (0-based) and its centre.
    pub cell: usize,
    pub x: f64,
    pub rho: f64,
    pub u: f64,
    pub p: f64,
}

impl Failure {
    /// The failure of `cell` of state `s` at `step`, time `t`.
    pub fn at(s: &State, gas: Gas, grid: Grid, cell: usize, step: usize, t: f64) -> Self {
        let w = gas.primitive(&s.get(cell));
        Failure {
            step,
            t,
            cell,
            x: grid.x(cell),
            rho: w.rho,
            u: w.u,
            p: w.p,
        }
    }
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "non-physical state at step {} (t = {:.6e}) in cell {} (x = {:.6}): rho = {:.6e}, u = {:.6e}, p = {:.6e}",
            self.step, self.t, self.cell, self.x, self.rho, self.u, self.p
        )
    }
}

/// The outcome of a run: the last good state and how the run went.
#[derive(Debug, Clone)]
pub struct RunResult {
    pub flux: FluxName,
    pub order: Order,
    pub grid: Grid,
    pub gas: Gas,
    /// Last good state (ghosts included).
    pub state: State,
    /// Time of `state`.
    pub t: f64,
    /// Completed steps.
    pub steps: usize,
    pub wall_seconds: f64,
    /// Cell-stages whose reconstruction fell back to first order.
    pub fallbacks: u64,
    pub failure: Option<Failure>,
}

impl RunResult {
    pub fn primitives(&self) -> Vec<Primitive> {
        self.state.primitives(self.gas)
    }
}

/// Run `params.flux` from the initial cell states until `t_end` (or
/// `max_steps`), on a thread pool of `params.threads` when that is above 1.
/// Never panics on a bad state: the run stops and reports a [`Failure`].
pub fn run(gas: Gas, grid: Grid, initial: &[Primitive], params: &RunParams) -> RunResult {
    let start = State::from_primitive(gas, initial);
    if params.threads > 1 {
        match rayon::ThreadPoolBuilder::new()
            .num_threads(params.threads)
            .build()
        {
            Ok(pool) => return pool.install(|| run_state(gas, grid, start, params)),
            // Fall back to one thread if the OS refuses threads.
            Err(_) => {
                let serial = RunParams {
                    threads: 1,
                    ..*params
                };
                return run_state(gas, grid, start, &serial);
            }
        }
    }
    run_state(gas, grid, start, params)
}

/// Run the method's monomorphized loop ([`with_kernel`], the one dispatch).
fn run_state(gas: Gas, grid: Grid, start: State, params: &RunParams) -> RunResult {
    struct Lane<'a> {
        gas: Gas,
        grid: Grid,
        start: State,
        params: &'a RunParams,
    }
    impl KernelVisitor for Lane<'_> {
        type Output = RunResult;
        fn kernel<K: Kernel>(self, kernel: &K) -> RunResult {
            time_loop(kernel, self.gas, self.grid, self.start, self.params)
        }
    }
    let method = Method {
        flux: params.flux,
        order: params.order,
        limiter: params.limiter,
    };
    with_kernel(
        gas,
        method,
        Lane {
            gas,
            grid,
            start,
            params,
        },
    )
}

fn time_loop<K: FaceKernel<()>>(
    kernel: &K,
    gas: Gas,
    grid: Grid,
    start: State,
    params: &RunParams,
) -> RunResult {
    let measure = Measure {
        gamma_minus_1: gas.gamma - 1.0,
        speed_coefficient: params.flux.speed_coefficient(gas),
    };
    let mut old = start;
    let mut new = old.clone();
    // The first stage of SSP-RK2; not allocated at first order.
    let mut stage = match params.order {
        Order::First => None,
        Order::Second => Some(old.clone()),
    };
    let clock = Instant::now();
    let mut t = 0.0;
    let mut steps = 0;
    let mut fallbacks = 0;
    let max_steps = params.max_steps.unwrap_or(usize::MAX);
    let mut stats = measure.state(&old);
    let mut failure = None;
    if !stats.admissible {
        failure = Some(first_bad_cell(&old, gas, grid, 0, 0.0));
    }
    while failure.is_none() && t < params.t_end && steps < max_steps {
        let mut dt = params.cfl * grid.dx / stats.max_speed;
        let last = t + dt >= params.t_end;
        if last {
            dt = params.t_end - t;
        }
        let step = Step {
            dt,
            dt_dx: dt / grid.dx,
        };
        let t_new = if last { params.t_end } else { t + dt };
        params.boundaries.fill(&mut old);
        stats = match stage.as_mut() {
            None => advance(kernel, &measure, &old, None, &mut new, step, params.threads),
            Some(stage) => {
                let first = advance(kernel, &measure, &old, None, stage, step, params.threads);
                if !first.admissible {
                    failure = Some(first_bad_cell(stage, gas, grid, steps + 1, t_new));
                    break;
                }
                params.boundaries.fill(stage);
                let second = advance(
                    kernel,
                    &measure,
                    stage,
                    Some(&old),
                    &mut new,
                    step,
                    params.threads,
                );
                crate::scheme::StepStats {
                    fallbacks: first.fallbacks + second.fallbacks,
                    ..second
                }
            }
        };
        fallbacks += stats.fallbacks;
        if !(stats.admissible && stats.max_speed > 0.0) {
            failure = Some(first_bad_cell(&new, gas, grid, steps + 1, t_new));
            break;
        }
        std::mem::swap(&mut old, &mut new);
        t = t_new;
        steps += 1;
    }
    RunResult {
        flux: params.flux,
        order: params.order,
        grid,
        gas,
        state: old,
        t,
        steps,
        wall_seconds: clock.elapsed().as_secs_f64(),
        fallbacks,
        failure,
    }
}

/// The first non-admissible cell of a state (the slow path after a failed step).
fn first_bad_cell(s: &State, gas: Gas, grid: Grid, step: usize, t: f64) -> Failure {
    let cell = s
        .primitives(gas)
        .iter()
        .position(|w| !w.is_admissible())
        .unwrap_or(0);
    Failure::at(s, gas, grid, cell, step, t)
}
