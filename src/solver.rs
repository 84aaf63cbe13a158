//! 1D runs: the lane scheme ([`crate::scheme::advance`]) as a [`Stepper`] of
//! the one time loop ([`crate::time_loop`]).
//!
//! Time step: `dt = CFL dx / max_j (|u_j| + k sqrt(T_j))` with `k` the flux's
//! speed coefficient ([`crate::flux::FluxName::speed_coefficient`]): the splitting's largest
//! molecular speed (`sqrt3` for kaniel and sanders-prendergast, `3` for maxwell),
//! or `sqrt(gamma)` for godunov and hllc, where it is the usual `|u| + c` (Toro
//! eq. 6.17). CFL = 1 is then the one-cell limit of each method.

use crate::boundary::Boundaries;
use crate::gas::{Gas, Primitive};
use crate::grid::{Grid, State};
use crate::scheme::{
    advance, correct, with_kernel, FaceKernel, Kernel, KernelVisitor, Measure, Method, Step,
    StepStats,
};
use crate::time_loop::{self, Hooks, Mesh, NonPhysical, RunParams, RunResult, Stage, Stepper};

impl Mesh for Grid {
    type State = State;
    type Index = [usize; 1];
    type Point = [f64; 1];

    fn non_physical(
        &self,
        gas: Gas,
        s: &State,
        [cell]: [usize; 1],
        step: usize,
        t: f64,
    ) -> NonPhysical<Grid> {
        let w = gas.primitive(&s.get(cell));
        NonPhysical {
            step,
            t,
            cell: [cell],
            centre: [self.x(cell)],
            rho: w.rho,
            velocity: [w.u],
            p: w.p,
        }
    }
}

impl RunResult<Grid> {
    /// The primitive states of the interior cells.
    pub fn primitives(&self) -> Vec<Primitive> {
        self.state.primitives(self.gas)
    }
}

/// Run `params.flux` from the initial cell states until `t_end` (or
/// `max_steps`), on a thread pool of `params.threads` when that is above 1.
/// Never panics on a bad state: the run stops and reports a [`NonPhysical`].
pub fn run(
    gas: Gas,
    grid: Grid,
    initial: &[Primitive],
    params: &RunParams<Boundaries>,
) -> RunResult<Grid> {
    run_observed(gas, grid, initial, params, Hooks::none())
        .expect("a run without an observer has no error to return")
}

/// [`run`] with the snapshots, observer and resumed state of `hooks`.
pub fn run_observed(
    gas: Gas,
    grid: Grid,
    initial: &[Primitive],
    params: &RunParams<Boundaries>,
    hooks: Hooks<'_, State>,
) -> crate::error::Result<RunResult<Grid>> {
    struct Lane<'a, 'o> {
        gas: Gas,
        grid: Grid,
        start: State,
        params: &'a RunParams<Boundaries>,
        hooks: Hooks<'o, State>,
    }
    impl KernelVisitor for Lane<'_, '_> {
        type Output = crate::error::Result<RunResult<Grid>>;
        fn kernel<K: Kernel>(self, kernel: &K) -> Self::Output {
            let p = self.params;
            let mut stepper = LaneStepper {
                kernel,
                measure: Measure {
                    gamma_minus_1: self.gas.gamma - 1.0,
                    speed_coefficient: p.flux.speed_coefficient(self.gas),
                },
                gas: self.gas,
                grid: self.grid,
                boundaries: p.boundaries,
                threads: p.threads,
            };
            time_loop::run(&mut stepper, self.start, p, self.hooks)
        }
    }
    let lane = Lane {
        gas,
        grid,
        start: State::from_primitive(gas, initial),
        params,
        hooks,
    };
    let method = Method {
        flux: params.flux,
        order: params.order,
        limiter: params.limiter,
    };
    time_loop::with_threads(params.threads, || with_kernel(gas, method, lane))
}

/// The lane kernel `K` on a 1D grid.
struct LaneStepper<'k, K> {
    kernel: &'k K,
    measure: Measure,
    gas: Gas,
    grid: Grid,
    boundaries: Boundaries,
    threads: usize,
}

impl<K: FaceKernel<()>> Stepper for LaneStepper<'_, K> {
    type Mesh = Grid;

    fn mesh(&self) -> Grid {
        self.grid
    }

    fn gas(&self) -> Gas {
        self.gas
    }

    fn fill(&self, _t: f64, s: &mut State) {
        self.boundaries.fill(self.gas, s);
    }

    fn measure(&self, s: &State) -> f64 {
        self.measure.state(s).max_speed
    }

    fn stage(
        &mut self,
        input: &State,
        base: Option<(&State, f64)>,
        out: &mut State,
        dt: f64,
    ) -> Stage {
        let step = Step {
            dt,
            dt_dx: dt / self.grid.dx,
        };
        let mut stats = advance(
            self.kernel,
            &self.measure,
            input,
            base,
            out,
            step,
            self.threads,
        );
        if !stats.admissible {
            let (k, m, b) = (self.kernel, &self.measure, &self.boundaries);
            if let Some(corrected) = correct(k, m, input, base, out, step, b) {
                stats = StepStats {
                    fallbacks: stats.fallbacks,
                    ..corrected
                };
            }
        }
        Stage {
            speed: if stats.admissible {
                stats.max_speed
            } else {
                f64::INFINITY
            },
            fallbacks: stats.fallbacks,
            corrected_faces: stats.corrected_faces,
            floored_cells: stats.floored_cells,
        }
    }

    fn time_step(&self, cfl: f64, speed: f64) -> f64 {
        cfl * self.grid.dx / speed
    }

    fn non_physical(&self, s: &State, step: usize, t: f64) -> NonPhysical<Grid> {
        // The first cell the stage's measure finds bad (a `Primitive`, with
        // `m / rho` in place of `m (1/rho)`, could disagree at round-off).
        let cell = (0..s.n())
            .find(|&c| {
                let k = c + crate::grid::GHOSTS;
                self.measure.speed(s.rho[k], s.mom[k], s.e_total[k]) == f64::INFINITY
            })
            .unwrap_or(0);
        self.grid.non_physical(self.gas, s, [cell], step, t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::boundary::Side;
    use crate::flux::FluxName;
    use crate::time_loop::{Event, CHECK_EVERY};

    /// A 1D run hands its observer a snapshot at every multiple of `every`
    /// (landed on exactly) and a last progress event at `t_end`; a run
    /// without snapshots is the plain run bit for bit.
    #[test]
    fn one_d_observers_see_snapshots_and_progress() {
        let gas = Gas::new(1.4);
        let grid = Grid::new(50, 0.0, 1.0);
        let initial: Vec<Primitive> = (0..50)
            .map(|i| match i < 25 {
                true => Primitive::new(1.0, 0.0, 1.0),
                false => Primitive::new(0.125, 0.0, 0.1),
            })
            .collect();
        let params = RunParams::new(
            FluxName::Kaniel,
            0.8,
            0.2,
            Boundaries::both(Side::Transmissive),
        );
        let (mut snapshots, mut last_progress, mut checks) = (Vec::new(), None, Vec::new());
        let mut rows = Vec::new();
        let mut observe = |e: Event<'_, State>| {
            match e {
                Event::Snapshot { index, t, state } => snapshots.push((index, t, state.n())),
                Event::Progress { t, .. } => last_progress = Some(t),
                Event::Check { steps, .. } => checks.push(steps),
                Event::History { steps, t, dt, .. } => rows.push((steps, t, dt)),
            }
            Ok(())
        };
        let hooks = Hooks {
            every: Some(0.05),
            history: Some(0.04),
            observer: Some(&mut observe),
            resume: None,
        };
        let r = run_observed(gas, grid, &initial, &params, hooks).unwrap();
        let times = [0.0, 0.05, 0.1, 0.15000000000000002, 0.2];
        let expected: Vec<_> = times.iter().enumerate().map(|(k, &t)| (k, t, 50)).collect();
        assert_eq!(
            snapshots, expected,
            "the first state, each multiple, the last"
        );
        assert_eq!(last_progress, Some(0.2));
        assert_eq!(r.t, 0.2);
        let every: Vec<usize> = (1..=r.steps / CHECK_EVERY)
            .map(|k| k * CHECK_EVERY)
            .collect();
        assert_eq!(checks, every, "a check every CHECK_EVERY steps");
        // Rows: the initial state, the first step at or past each multiple
        // of 0.04, and the last; each row's dt is its step's.
        assert_eq!(rows[0], (0, 0.0, 0.0));
        assert_eq!(rows.last().map(|r| (r.0, r.1)), Some((r.steps, 0.2)));
        for k in 1..=4 {
            let first = rows.iter().position(|row| row.1 >= 0.04 * k as f64);
            let row = rows[first.expect("a row past each multiple")];
            assert!(
                row.1 - row.2 < 0.04 * k as f64,
                "row {k} is the first step past"
            );
        }
        assert_eq!(
            rows.len(),
            6,
            "one row per multiple, the first and the last"
        );
        let mut ignore = |_: Event<'_, State>| Ok(());
        let hooks = Hooks {
            observer: Some(&mut ignore),
            ..Hooks::none()
        };
        let watched = run_observed(gas, grid, &initial, &params, hooks).unwrap();
        let plain = run(gas, grid, &initial, &params);
        assert_eq!(watched.state, plain.state, "an observer changes nothing");
        let quiet = run_observed(gas, grid, &initial, &params, Hooks::none()).unwrap();
        assert_eq!(plain.state, quiet.state);
        assert_eq!(plain.steps, quiet.steps);
    }
}
