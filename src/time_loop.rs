//! The one time loop of every run (finite volume, particles, their hybrid),
//! for every dimension: the time step from the CFL number, forward Euler,
//! SSP-RK2 or SSP-RK3 stages, admissibility after every stage, a structured stop on a
//! non-physical state ([`NonPhysical`]), and observers for snapshots at fixed
//! times and progress.
//!
//! A dimension supplies a [`Mesh`] (its grid, with the state, boundary and
//! cell-index types) and a [`Stepper`]: one monomorphized scheme on that mesh
//! (ghost filling, one forward-Euler stage, the speed measure and the time
//! step it allows). The loop itself is written once:
//!
//! - time step `dt = stepper.time_step(CFL, s)` from the speed measure `s` of
//!   the last state (1D: `CFL dx / max (|u| + k sqrt(T))`; 2D: `CFL / max ((|u|
//!   + k sqrt(T))/dx + (|v| + k sqrt(T))/dy)`, `k` the flux's speed
//!   coefficient, see [`crate::flux::FluxName::speed_coefficient`]);
//! - the step before a snapshot time and the last step are cut so that the run
//!   lands exactly on them ([`Schedule`]);
//! - second order is one forward-Euler stage for a gas-kinetic flux (its face
//!   flux evolves the slopes over the step, [`crate::flux::GasKinetic`]), and
//!   otherwise SSP-RK2 (Shu and Osher 1988; Gottlieb, Shu and Tadmor,
//!   SIAM Rev. 43, 2001, eq. 3.1): `U1 = E(U^n)`, `U^{n+1} = (U^n + E(U1))/2`,
//!   the ghosts of `U1` filled at `t + dt`; its SSP coefficient is 1, so it
//!   takes the forward-Euler time step; but its second stage starts from
//!   `U1`, whose speeds can exceed those of `U^n` by more than `1/CFL` (a
//!   strong collision), so a second stage that fails beyond the one-cell
//!   limit ([`FV_CFL_LIMIT`]) of `U1`'s speeds takes the step again with the
//!   time step `CFL` gives on `U1`'s speeds, if that is shorter (and again,
//!   at most [`MAX_RETRIES`] times). Runs whose stages never fail take the
//!   usual step, bit for bit;
//! - third order is SSP-RK3 (Shu and Osher 1988 eq. 2.18; Gottlieb, Shu and
//!   Tadmor 2001: SSP coefficient 1): `U1 = E(U^n)`, `U2 = 3/4 U^n +
//!   1/4 E(U1)`, `U^{n+1} = 1/3 U^n + 2/3 E(U2)`, the ghosts of `U1` filled at
//!   `t + dt` and of `U2` at `t + dt/2`, with the same retry on the fastest
//!   of the stages' speeds ([`later_stages`]);
//! - a stage whose new state has a cell that is not finite with `rho > 0` and
//!   `p > 0` stops the run: the result keeps the last good state and names the
//!   step, the time it would have reached, the first bad cell and its state;
//! - with a history interval `h` ([`Hooks::history`]), a time-series row
//!   ([`Event::History`]) of the initial state, of the first step at or past
//!   each multiple of `h`, and of the last state (of a run that ended, not of
//!   one stopped on request: its restart goes on with the same rows);
//! - a state in which nothing moves (speed measure 0, which only particle
//!   cells can reach: vacuum, or cold gas at rest) ends the run cleanly;
//! - a stop request (SIGINT, SIGTERM: [`crate::interrupt`]), read once before
//!   every step, ends the run between two steps with its [`Position`]: with
//!   the state, all that continuing it needs ([`Hooks::resume`]). A resumed
//!   run takes the path the uninterrupted one took: the time step from the
//!   speed measure the last step found (not measured again), the schedule at
//!   its next snapshot, the stepper's own counters ([`Stepper::carried`]).
//!
//! Limits: the time step is explicit and global (no local time stepping); the
//! observers are called once per step, never per cell.

use std::time::Instant;

use serde::{Deserialize, Serialize};

use crate::error::Result;
use crate::flux::FluxName;
use crate::gas::Gas;
use crate::scheme::limiter::{LimiterName, Order};
use crate::scheme::FV_CFL_LIMIT;

/// The most times one step is taken again with a shorter time step.
pub const MAX_RETRIES: usize = 8;

/// A grid of one dimension and the types that live on it.
pub trait Mesh: Copy + std::fmt::Debug + PartialEq + Send + Sync {
    /// The conservative state on the grid, ghost cells included.
    type State: Clone + Send + Sync + std::fmt::Debug;
    /// A cell's index, one entry per direction (`[usize; D]`).
    type Index: Copy + std::fmt::Debug + PartialEq + AsRef<[usize]>;
    /// A point or a velocity, one entry per direction (`[f64; D]`).
    type Point: Copy + std::fmt::Debug + PartialEq + AsRef<[f64]>;
    /// The report of `cell` of state `s` at `step`, time `t`.
    fn non_physical(
        &self,
        gas: Gas,
        s: &Self::State,
        cell: Self::Index,
        step: usize,
        t: f64,
    ) -> NonPhysical<Self>;
}

/// Numerical parameters of one finite-volume run with boundaries `B` (one
/// per side of the mesh).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunParams<B> {
    pub flux: FluxName,
    /// First order, second order (MUSCL + SSP-RK2; one stage for a
    /// gas-kinetic flux) or third (WENO5-Z + SSP-RK3).
    pub order: Order,
    /// Slope limiter of the second-order reconstruction (unused at first
    /// and third order).
    pub limiter: LimiterName,
    pub cfl: f64,
    pub t_end: f64,
    pub boundaries: B,
    /// Threads for the update (1: no rayon at all).
    pub threads: usize,
    /// Stop after this many steps even before `t_end` (benchmarks).
    pub max_steps: Option<usize>,
}

impl<B> RunParams<B> {
    /// First order (van Leer's limiter if raised to second), one thread, no
    /// step limit.
    pub fn new(flux: FluxName, cfl: f64, t_end: f64, boundaries: B) -> Self {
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
pub struct NonPhysical<M: Mesh> {
    /// The step that produced the bad state (1-based; 0: the initial state).
    pub step: usize,
    /// The time the failed step would have reached.
    pub t: f64,
    /// The first bad cell (0-based, row by row in 2D) and its centre.
    pub cell: M::Index,
    pub centre: M::Point,
    /// Its primitive state.
    pub rho: f64,
    pub velocity: M::Point,
    pub p: f64,
}

impl<M: Mesh> std::fmt::Display for NonPhysical<M> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let list = |values: &[usize]| -> String {
            let items: Vec<String> = values.iter().map(|v| v.to_string()).collect();
            match items.as_slice() {
                [one] => one.clone(),
                many => format!("({})", many.join(", ")),
            }
        };
        let named = |names: [&str; 3], values: &[f64], precision: usize, exp: bool| -> String {
            let items: Vec<String> = names
                .iter()
                .zip(values)
                .map(|(name, v)| match exp {
                    true => format!("{name} = {v:.precision$e}"),
                    false => format!("{name} = {v:.precision$}"),
                })
                .collect();
            items.join(", ")
        };
        write!(
            f,
            "non-physical state at step {} (t = {:.6e}) in cell {} ({}): rho = {:.6e}, {}, p = {:.6e}",
            self.step,
            self.t,
            list(self.cell.as_ref()),
            named(["x", "y", "z"], self.centre.as_ref(), 6, false),
            self.rho,
            named(["u", "v", "w"], self.velocity.as_ref(), 6, true),
            self.p
        )
    }
}

/// The outcome of a run: the last good state and how the run went.
#[derive(Debug, Clone)]
pub struct RunResult<M: Mesh> {
    pub flux: FluxName,
    pub order: Order,
    pub grid: M,
    pub gas: Gas,
    /// Last good state (ghosts included and filled).
    pub state: M::State,
    /// Time of `state`.
    pub t: f64,
    /// Completed steps.
    pub steps: usize,
    /// Wall time of the loop (not of setting it up).
    pub wall_seconds: f64,
    /// Cell-stages (2D: cell, direction and stage) whose reconstruction fell
    /// back to first order, the failed step's included.
    pub fallbacks: u64,
    /// Face-stages whose flux the first-order correction replaced to keep
    /// every cell admissible ([`crate::scheme::correction`]).
    pub corrected_faces: u64,
    /// Cell-stages given the round-off floor of internal energy (the same).
    pub floored_cells: u64,
    /// Steps taken again on the first stage's speeds (SSP-RK2's second
    /// stage failed past the one-cell limit; see the module doc).
    pub retaken_steps: u64,
    pub failure: Option<NonPhysical<M>>,
    /// Where a run stopped on request ([`crate::interrupt`]), to continue from.
    pub interrupted: Option<Position>,
}

/// Where a run stands between two steps: with its state, all that continuing
/// it needs (a checkpoint's content, [`crate::checkpoint`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Position {
    /// Time and completed steps.
    pub t: f64,
    pub steps: usize,
    /// The counters of [`RunResult`] so far.
    pub fallbacks: u64,
    pub corrected_faces: u64,
    pub floored_cells: u64,
    #[serde(default)]
    pub retaken_steps: u64,
    /// Index of the next snapshot ([`Schedule`]).
    pub next_snapshot: usize,
    /// Index of the next time-series row, and the step of the last one.
    #[serde(default)]
    pub next_row: usize,
    #[serde(default)]
    pub last_row: Option<usize>,
    /// The speed measure the last step found: the next time step's.
    pub speed: f64,
    /// What the stepper carries between steps ([`Stepper::carried`]).
    pub carried: Vec<u64>,
}

/// A run to continue: its state (ghosts included) and where it stood.
#[derive(Debug, Clone)]
pub struct Resume<S> {
    pub state: S,
    pub at: Position,
}

/// What the caller adds to a run beside its numerics: snapshots every
/// `every` in time, time-series rows at least `history` apart in time, an
/// observer of its events, and a stopped run to continue.
pub struct Hooks<'a, S> {
    pub every: Option<f64>,
    pub history: Option<f64>,
    pub observer: Option<Observer<'a, S>>,
    /// Continue from this state and position instead of the initial state.
    pub resume: Option<Resume<S>>,
}

impl<S> Hooks<'_, S> {
    /// No snapshots, no observer, from the initial state.
    pub fn none() -> Self {
        Self {
            every: None,
            history: None,
            observer: None,
            resume: None,
        }
    }
}

/// What one forward-Euler stage learnt about its new state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stage {
    /// The speed measure of the new state ([`Stepper::measure`]): `+inf` if a
    /// cell is not admissible.
    pub speed: f64,
    /// Reconstructions that fell back to first order.
    pub fallbacks: u64,
    /// Faces whose flux the first-order correction replaced
    /// ([`crate::scheme::correction`]).
    pub corrected_faces: u64,
    /// Cells given the round-off floor of internal energy (the same).
    pub floored_cells: u64,
}

/// One scheme on one mesh, monomorphized: what the time loop calls.
pub trait Stepper {
    type Mesh: Mesh;
    /// The mesh and the gas the stepper runs on.
    fn mesh(&self) -> Self::Mesh;
    fn gas(&self) -> Gas;
    /// Fill the ghost cells of `s` for time `t`.
    fn fill(&self, t: f64, s: &mut <Self::Mesh as Mesh>::State);
    /// The speed measure of the interior of `s`: positive, `+inf` if a cell is
    /// not admissible, 0 if nothing moves any more (a particle state of
    /// vacuum or cold gas at rest): the run ends there.
    fn measure(&self, s: &<Self::Mesh as Mesh>::State) -> f64;
    /// One forward-Euler stage `out = E(input)` of length `dt` (ghosts of
    /// `input` filled), or with `base = (U, w)` a later Runge–Kutta stage
    /// `out = w U + (1 - w) E(input)` ([`later_stages`]; `w = 1/2` is
    /// computed as `(U + E(input)) / 2`).
    fn stage(
        &mut self,
        input: &<Self::Mesh as Mesh>::State,
        base: Option<(&<Self::Mesh as Mesh>::State, f64)>,
        out: &mut <Self::Mesh as Mesh>::State,
        dt: f64,
    ) -> Stage;
    /// The time step `cfl` allows after a state of measure `speed`.
    fn time_step(&self, cfl: f64, speed: f64) -> f64;
    /// The report of the first bad cell of `s` (the slow path after a failure).
    fn non_physical(
        &self,
        s: &<Self::Mesh as Mesh>::State,
        step: usize,
        t: f64,
    ) -> NonPhysical<Self::Mesh>;
    /// What the stepper carries from one step to the next beside the state,
    /// for a checkpoint: nothing by default (the particle runs: their step
    /// key, counters and bin reach).
    fn carried(&self) -> Vec<u64> {
        Vec::new()
    }
    /// Take up what [`Self::carried`] gave, to continue a stopped run (or
    /// say that `carried` is not of this stepper).
    fn restore(&mut self, carried: &[u64]) -> Result<()> {
        match carried {
            [] => Ok(()),
            _ => Err(crate::error::KfvsError::invalid(
                "checkpoint's carried values",
                carried.len(),
                "none for a finite-volume run",
            )),
        }
    }
}

/// The Runge–Kutta stages of a step after the first forward-Euler stage
/// `U1 = E(U^n)`, in Shu & Osher's form (J. Comput. Phys. 77, 1988): each is
/// `w U^n + (1 - w) E(U_prev)`, given as (the time of `U_prev` as a fraction
/// of `dt` after `t^n`, where its ghosts are filled; `w`). SSP-RK2 (eq.
/// 2.15): `U^{n+1} = (U^n + E(U1)) / 2`. SSP-RK3 (eq. 2.18):
/// `U2 = 3/4 U^n + 1/4 E(U1)` (U1 at `t + dt`), `U^{n+1} = 1/3 U^n +
/// 2/3 E(U2)` (U2 at `t + dt/2`). None at first order, nor for a flux whose
/// second order is one stage (the gas-kinetic flux).
fn later_stages(order: Order, one_stage: bool) -> &'static [(f64, f64)] {
    match (order, one_stage) {
        (Order::First, _) | (Order::Second, true) => &[],
        (Order::Second, false) => &[(1.0, 0.5)],
        (Order::Third, _) => &[(1.0, 0.75), (0.5, 1.0 / 3.0)],
    }
}

/// Whether a speed measure is that of an admissible state (0 included).
#[inline]
fn admissible(speed: f64) -> bool {
    (0.0..f64::INFINITY).contains(&speed)
}

/// Run `stepper` from `start` (or from `hooks.resume`) with the order, CFL
/// number, end time and step limit of `params`, with the snapshots and
/// observer of `hooks` (see the module doc). An observer's error (a snapshot
/// that cannot be written) stops the run with it; a non-physical state and a
/// stop request do not: they are reported in the result.
pub fn run<St: Stepper, B>(
    stepper: &mut St,
    start: <St::Mesh as Mesh>::State,
    params: &RunParams<B>,
    hooks: Hooks<'_, <St::Mesh as Mesh>::State>,
) -> Result<RunResult<St::Mesh>> {
    let mut schedule = Schedule::new(hooks.every, params.t_end).with_history(hooks.history);
    let mut observer = hooks.observer;
    let (mut old, resumed) = match hooks.resume {
        Some(Resume { state, at }) => (state, Some(at)),
        None => (start, None),
    };
    let (mut t, mut steps) = resumed
        .as_ref()
        .map_or((0.0f64, 0usize), |at| (at.t, at.steps));
    stepper.fill(t, &mut old);
    let mut new = old.clone();
    // The Runge–Kutta stages after the first ([`later_stages`]) and a state
    // for each stage before the last: none at first order nor for a
    // one-stage second order.
    let later = later_stages(params.order, params.flux.one_stage());
    let mut stages: Vec<_> = later.iter().map(|_| old.clone()).collect();
    let (mut fallbacks, mut corrected_faces, mut floored_cells) = (0u64, 0u64, 0u64);
    let mut retaken_steps = 0u64;
    let mut speed = match &resumed {
        Some(at) => {
            stepper.restore(&at.carried)?;
            schedule.next = at.next_snapshot;
            (schedule.next_row, schedule.last_row) = (at.next_row, at.last_row);
            (fallbacks, corrected_faces, floored_cells) =
                (at.fallbacks, at.corrected_faces, at.floored_cells);
            retaken_steps = at.retaken_steps;
            at.speed
        }
        None => {
            schedule.history_row(steps, t, 0.0, 0, &old, &mut observer)?;
            schedule.frame(0, t, &old, &mut observer)?;
            stepper.measure(&old)
        }
    };
    let mut failure = (!admissible(speed)).then(|| stepper.non_physical(&old, steps, t));
    let max_steps = params.max_steps.unwrap_or(usize::MAX);
    let (stop, mut interrupted) = (crate::interrupt::Stop::new(), false);
    let clock = Instant::now();
    while failure.is_none() && t < params.t_end && steps < max_steps && speed > 0.0 {
        if stop.requested() {
            interrupted = true;
            break;
        }
        let (mut dt, mut t_new) = schedule.clamp(t, stepper.time_step(params.cfl, speed));
        let mut retries = 0;
        let last = loop {
            if stages.is_empty() {
                break stepper.stage(&old, None, &mut new, dt);
            }
            // Stage k + 1 reads stage k; the last writes `new`.
            let first = stepper.stage(&old, None, &mut stages[0], dt);
            fallbacks += first.fallbacks;
            corrected_faces += first.corrected_faces;
            floored_cells += first.floored_cells;
            if !admissible(first.speed) {
                break first;
            }
            let mut fastest = first.speed;
            let mut stage = first;
            for (k, &(time, weight)) in later.iter().enumerate() {
                // At t + dt exactly as the step ends (t_new may be t_end).
                let at = if time == 1.0 { t_new } else { t + time * dt };
                stepper.fill(at, &mut stages[k]);
                let (done, rest) = stages.split_at_mut(k + 1);
                let out = rest.first_mut().unwrap_or(&mut new);
                stage = stepper.stage(&done[k], Some((&old, weight)), out, dt);
                if !admissible(stage.speed) || k + 1 == later.len() {
                    break;
                }
                fallbacks += stage.fallbacks;
                corrected_faces += stage.corrected_faces;
                floored_cells += stage.floored_cells;
                fastest = fastest.max(stage.speed);
            }
            // The last stage's counters are added below.
            if admissible(stage.speed) {
                break stage;
            }
            let failed = stage;
            // A later stage is a forward-Euler step from an earlier one with
            // the dt chosen on U^n's speeds: if it failed past the one-cell
            // limit of the stages' speeds, the step is taken again on them.
            let retry = stepper.time_step(params.cfl, fastest);
            let limit = stepper.time_step(FV_CFL_LIMIT, fastest);
            retries += 1;
            if dt <= limit || retry >= dt || retries > MAX_RETRIES {
                break failed;
            }
            fallbacks += failed.fallbacks;
            corrected_faces += failed.corrected_faces;
            floored_cells += failed.floored_cells;
            retaken_steps += 1;
            (dt, t_new) = (retry, t + retry);
        };
        fallbacks += last.fallbacks;
        corrected_faces += last.corrected_faces;
        floored_cells += last.floored_cells;
        if !admissible(last.speed) {
            let bad = stages
                .iter()
                .find(|s| !admissible(stepper.measure(s)))
                .unwrap_or(&new);
            failure = Some(stepper.non_physical(bad, steps + 1, t_new));
            break;
        }
        std::mem::swap(&mut old, &mut new);
        t = t_new;
        stepper.fill(t, &mut old);
        steps += 1;
        speed = last.speed;
        schedule.after_step(steps, t, &old, &mut observer)?;
        schedule.history_row(steps, t, dt, fallbacks, &old, &mut observer)?;
        stop.stepped();
    }
    if !interrupted && schedule.last_row != Some(steps) {
        schedule.row(steps, t, 0.0, fallbacks, &old, &mut observer)?;
    }
    if !interrupted {
        schedule.frame(schedule.next, t, &old, &mut observer)?;
    }
    let interrupted = interrupted.then(|| Position {
        t,
        steps,
        fallbacks,
        corrected_faces,
        floored_cells,
        retaken_steps,
        next_snapshot: schedule.next,
        next_row: schedule.next_row,
        last_row: schedule.last_row,
        speed,
        carried: stepper.carried(),
    });
    Ok(RunResult {
        flux: params.flux,
        order: params.order,
        grid: stepper.mesh(),
        gas: stepper.gas(),
        state: old,
        t,
        steps,
        wall_seconds: clock.elapsed().as_secs_f64(),
        fallbacks,
        corrected_faces,
        floored_cells,
        retaken_steps,
        failure,
        interrupted,
    })
}

/// Run `f` on a rayon pool of `threads` threads when that is above 1 (on the
/// current thread if the OS refuses threads: the results are bitwise the same
/// for any thread count).
pub fn with_threads<R: Send>(threads: usize, f: impl FnOnce() -> R + Send) -> R {
    if threads > 1 {
        if let Ok(pool) = rayon::ThreadPoolBuilder::new().num_threads(threads).build() {
            return pool.install(f);
        }
    }
    f()
}

/// Steps between [`Event::Check`]s: the states the driver's oscillation
/// indicator looks at during a run ([`crate::analysis::Oscillation`]).
pub const CHECK_EVERY: usize = 10;

/// Seconds of wall time between progress events.
pub const PROGRESS_SECONDS: f64 = 0.25;

/// An event of a running loop.
#[derive(Debug)]
pub enum Event<'a, S> {
    /// Steps done, time reached, wall seconds of the loop so far.
    Progress {
        steps: usize,
        t: f64,
        wall_seconds: f64,
    },
    /// The state at `t = index * every`: from index 0, the initial state, to
    /// the last state (at `t_end`, the time reached, not a multiple) of a run
    /// that ended (not of one stopped on request).
    Snapshot { index: usize, t: f64, state: &'a S },
    /// The state after every [`CHECK_EVERY`]-th step.
    Check { steps: usize, t: f64, state: &'a S },
    /// A row of the time series: the state after step `steps` (0: the
    /// initial state), reached with time step `dt` (0 for the initial
    /// state and for a last row that is not a step's), and the fallbacks so far.
    History {
        steps: usize,
        t: f64,
        dt: f64,
        fallbacks: u64,
        state: &'a S,
    },
}

/// The observer of a run: a callback that may fail (a snapshot that cannot be
/// written stops the run with that error). Called once per step at most.
pub type Observer<'a, S> = &'a mut (dyn FnMut(Event<'_, S>) -> Result<()> + Send);

/// Snapshot times and progress pacing of one run: the loop lands exactly on
/// each snapshot time `k every` (the step before is cut, as the last step is
/// cut to land on `t_end`), hands the state to the observer, and goes on; the
/// first state and the last are snapshots too ([`Event::Snapshot`]). Every
/// [`CHECK_EVERY`] steps the state is handed over to be checked. Progress events come
/// at most every [`PROGRESS_SECONDS`] of wall time (and after the last step).
pub struct Schedule {
    every: Option<f64>,
    t_end: f64,
    /// Index of the next snapshot (from 1).
    next: usize,
    /// The time-series interval, the index of the next row (due at the first
    /// step at or past `next_row * history`) and the step of the last row.
    history: Option<f64>,
    next_row: usize,
    last_row: Option<usize>,
    start: Instant,
    last_progress: f64,
}

impl Schedule {
    pub fn new(every: Option<f64>, t_end: f64) -> Self {
        Self {
            every: every.filter(|e| *e > 0.0 && e.is_finite()),
            t_end,
            next: 1,
            history: None,
            next_row: 0,
            last_row: None,
            start: Instant::now(),
            last_progress: 0.0,
        }
    }

    /// The snapshot `index` of `state` at `t` with snapshots on: the first
    /// (index 0) and the last, which are not multiples of `every` before
    /// `t_end` ([`Self::snapshot_at`]).
    fn frame<S>(
        &self,
        index: usize,
        t: f64,
        state: &S,
        observer: &mut Option<Observer<'_, S>>,
    ) -> Result<()> {
        match (self.every, observer) {
            (Some(_), Some(observe)) => observe(Event::Snapshot { index, t, state }),
            _ => Ok(()),
        }
    }

    /// Time-series rows at least `history` apart (none: no rows).
    pub fn with_history(self, history: Option<f64>) -> Self {
        let history = history.filter(|h| *h > 0.0 && h.is_finite());
        Self { history, ..self }
    }

    /// The row of the state after step `steps` at `t`, if one is due (see
    /// [`Event::History`]; the last step's always is).
    fn history_row<S>(
        &mut self,
        steps: usize,
        t: f64,
        dt: f64,
        fallbacks: u64,
        state: &S,
        observer: &mut Option<Observer<'_, S>>,
    ) -> Result<()> {
        let Some(h) = self.history else {
            return Ok(());
        };
        if t < self.next_row as f64 * h && t < self.t_end {
            return Ok(());
        }
        self.next_row = ((t / h).floor() as usize + 1).max(self.next_row + 1);
        self.row(steps, t, dt, fallbacks, state, observer)
    }

    /// The row of the state after step `steps` reached with `dt`, due or not
    /// (with `dt = 0`: the last state of a run that ended between rows: a
    /// failure, a step limit, nothing moving).
    fn row<S>(
        &mut self,
        steps: usize,
        t: f64,
        dt: f64,
        fallbacks: u64,
        state: &S,
        observer: &mut Option<Observer<'_, S>>,
    ) -> Result<()> {
        let (Some(_), Some(observe)) = (self.history, observer) else {
            return Ok(());
        };
        self.last_row = Some(steps);
        observe(Event::History {
            steps,
            t,
            dt,
            fallbacks,
            state,
        })
    }

    /// The time the next step must not pass: the next snapshot time, or `t_end`.
    pub fn stop(&self) -> f64 {
        match self.every {
            Some(e) => (self.next as f64 * e).min(self.t_end),
            None => self.t_end,
        }
    }

    /// After a step that reached `t` (exactly [`Self::stop`] when it was cut
    /// to land there): the snapshot to write, if `t` is a snapshot time before
    /// the end.
    pub fn snapshot_at(&mut self, t: f64) -> Option<usize> {
        let e = self.every?;
        let due = self.next as f64 * e;
        if t >= due && due < self.t_end {
            let index = self.next;
            self.next += 1;
            Some(index)
        } else {
            None
        }
    }

    /// The step from `t` of at most `dt` that does not pass the next stop,
    /// and the time it reaches (exactly the stop when cut).
    pub fn clamp(&self, t: f64, dt: f64) -> (f64, f64) {
        let stop = self.stop();
        if t + dt >= stop {
            (stop - t, stop)
        } else {
            (dt, t + dt)
        }
    }

    /// After a step that reached `t` with `state`: the snapshot due at `t`
    /// and a progress event when one is due.
    pub fn after_step<S>(
        &mut self,
        steps: usize,
        t: f64,
        state: &S,
        observer: &mut Option<Observer<'_, S>>,
    ) -> Result<()> {
        let Some(observe) = observer else {
            return Ok(());
        };
        if let Some(index) = self.snapshot_at(t) {
            observe(Event::Snapshot { index, t, state })?;
        }
        if steps.is_multiple_of(CHECK_EVERY) {
            observe(Event::Check { steps, t, state })?;
        }
        if let Some(wall_seconds) = self.progress_due(t >= self.t_end) {
            observe(Event::Progress {
                steps,
                t,
                wall_seconds,
            })?;
        }
        Ok(())
    }

    /// Whether a progress event is due (or `force`d, after the last step).
    pub fn progress_due(&mut self, force: bool) -> Option<f64> {
        let wall = self.start.elapsed().as_secs_f64();
        if force || wall - self.last_progress >= PROGRESS_SECONDS {
            self.last_progress = wall;
            Some(wall)
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stops_land_on_every_multiple_and_not_on_the_end() {
        let mut s = Schedule::new(Some(0.1), 0.25);
        assert_eq!(s.stop(), 0.1);
        assert_eq!(s.snapshot_at(0.05), None);
        assert_eq!(s.snapshot_at(0.1), Some(1));
        assert_eq!(s.stop(), 0.2);
        assert_eq!(s.snapshot_at(0.2), Some(2));
        assert_eq!(s.stop(), 0.25);
        assert_eq!(s.snapshot_at(0.25), None, "the end is the final output");
        let mut none = Schedule::new(None, 1.0);
        assert_eq!(none.stop(), 1.0);
        assert_eq!(none.snapshot_at(1.0), None);
    }
}
