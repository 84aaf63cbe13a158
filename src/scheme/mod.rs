//! The conservative update of a lane of cells: the three-point scheme at
//! first order, MUSCL + SSP-RK2 at second order (a gas-kinetic flux: MUSCL
//! face values and one stage, [`kernels::GasKineticKernel`]).
//!
//! `U_j^{n+1} = U_j^n - dt/dx (G_{j+1/2} - G_{j-1/2})` with the interface flux `G`
//! of a [`FaceKernel`] (`kernels.rs`). Second order applies this forward-Euler
//! step twice, `U* = E(U^n)`, `U^{n+1} = (U^n + E(U*)) / 2`: the SSP-RK2 (Heun)
//! method of Shu & Osher (J. Comput. Phys. 77, 1988, eq. 2.15). We chose it over
//! MUSCL–Hancock because it uses the flux as a black box (the kinetic `F+`/`F-`
//! unchanged, no primitive-variable predictor), and because as a convex
//! combination of forward-Euler steps it keeps whatever property those steps
//! have under the same CFL number. The MUSCL forward-Euler step by itself is
//! not positive (primitive face values do not average to the cell state); a
//! stage with a bad cell is mended by the first-order flux correction
//! ([`correction`]).
//!
//! The kernel walks the lane in blocks of [`BLOCK`] cells: primitives of the
//! block and two neighbours each side into stack buffers, then the per-cell data
//! (split fluxes of the cell or of its face values, computed once and used at
//! both faces), then the face fluxes, then the new states. The same pass measures
//! the new state: the largest signal speed (for the next time step) and whether
//! every cell is admissible, so admissibility is checked once per step and never
//! inside a flux. Input and output are separate buffers, so a failed step leaves
//! the last good state intact and the lane can be cut into chunks that run in
//! parallel with bitwise the same result.

pub mod correction;
pub mod kernels;
pub mod limiter;
pub mod weno;

use rayon::prelude::*;

pub use kernels::{
    CellSides, FaceKernel, FaceStates, GasKineticKernel, Muscl, ReconstructedGasKineticKernel,
    ReconstructedSplitKernel, ReconstructedStateKernel, Reconstruction, SplitKernel, StateKernel,
    Stencil,
};
pub use limiter::{LimiterName, Order};

use crate::boundary::{Boundaries, Side};
use crate::equations::{FaceFlux, FaceState};
use crate::flux::{FluxName, FluxVisitor, GasKinetic, InterfaceFlux, Splitting};
use crate::gas::Gas;
use crate::grid::{State, GHOSTS};
use crate::simd::Variant;
use correction::CorrectableStage;
use limiter::{Limiter, LimiterVisitor};
use weno::Weno5Z;

/// The CFL number at which no finite-volume method here moves information
/// more than one cell a step (the CFL is measured against each flux's own
/// largest signal speed, see the README): the most the finite-volume
/// companion of a particle run takes.
pub const FV_CFL_LIMIT: f64 = 1.0;

/// A method: flux, order and limiter (the limiter matters at second order).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Method {
    pub flux: FluxName,
    pub order: Order,
    pub limiter: LimiterName,
}

impl Method {
    pub const fn first(flux: FluxName) -> Self {
        Self {
            flux,
            order: Order::First,
            limiter: LimiterName::VanLeer,
        }
    }

    pub const fn second(flux: FluxName, limiter: LimiterName) -> Self {
        Self {
            flux,
            order: Order::Second,
            limiter,
        }
    }

    /// WENO5-Z + SSP-RK3 (the limiter is not used).
    pub const fn third(flux: FluxName) -> Self {
        Self {
            flux,
            order: Order::Third,
            limiter: LimiterName::VanLeer,
        }
    }

    /// [`Self::every`] and every flux at third order: the methods of a 1D
    /// test of "every method" (2D runs orders 1 and 2 only).
    pub fn every_1d() -> Vec<Method> {
        let third = FluxName::ALL.iter().map(|&f| Method::third(f));
        Self::every().into_iter().chain(third).collect()
    }

    /// Every flux of the table at first order, then every flux at second order
    /// with the limiters taken in turn (so each limiter is used): the methods
    /// a test of "every method" runs, from the tables alone.
    pub fn every() -> Vec<Method> {
        let first = FluxName::ALL.iter().map(|&f| Method::first(f));
        let second = FluxName::ALL
            .iter()
            .zip(LimiterName::ALL.iter().cycle())
            .map(|(&f, &l)| Method::second(f, l));
        first.chain(second).collect()
    }
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.order {
            Order::First => write!(f, "{} order 1", self.flux),
            Order::Second => write!(f, "{} order 2 {}", self.flux, self.limiter),
            Order::Third => write!(f, "{} order 3 weno5-z", self.flux),
        }
    }
}

/// A face kernel for every dimension: the kernels are written once in the
/// face frame, so each is a kernel for 1D (`()`), 2D (`f64`) and 3D faces.
pub trait Kernel: FaceKernel<()> + FaceKernel<f64> + FaceKernel<[f64; 2]> {}

impl<K: FaceKernel<()> + FaceKernel<f64> + FaceKernel<[f64; 2]>> Kernel for K {}

/// What a time loop does with the kernel of its method ([`with_kernel`]).
pub trait KernelVisitor: Sized {
    type Output;
    /// Run with face kernel `kernel`.
    fn kernel<K: Kernel>(self, kernel: &K) -> Self::Output;
    /// First order with the kinetic splitting `S`: [`SplitKernel`] unless the
    /// loop has a faster path of its own (the 2D band kernel).
    fn first_order_splitting<S: Splitting>(self, gas: Gas) -> Self::Output {
        self.kernel(&SplitKernel::<S>::new(gas))
    }
}

/// The one dispatch of the code: flux x order x limiter, chosen at run time,
/// handed to `visitor` as a monomorphized kernel. Every time loop (1D lane, 2D
/// faces) goes through here, so a new flux or limiter is added in its table
/// ([`crate::flux`], [`limiter`]) and nowhere else.
pub fn with_kernel<V: KernelVisitor>(gas: Gas, method: Method, visitor: V) -> V::Output {
    struct ByFlux<V> {
        gas: Gas,
        method: Method,
        visitor: V,
    }
    struct Limited<V, M> {
        gas: Gas,
        visitor: V,
        _marker: std::marker::PhantomData<M>,
    }
    /// Marks a splitting `S`, an interface flux `F` or a gas-kinetic flux
    /// `G` for [`Limited`].
    struct Split<S>(S);
    struct Interface<F>(F);
    struct Kinetic<G>(G);
    impl<V: KernelVisitor, S: Splitting> LimiterVisitor for Limited<V, Split<S>> {
        type Output = V::Output;
        fn limiter<L: Limiter>(self) -> V::Output {
            self.visitor
                .kernel(&ReconstructedSplitKernel::<S, Muscl<L>>::new(self.gas))
        }
    }
    impl<V: KernelVisitor, F: InterfaceFlux> LimiterVisitor for Limited<V, Interface<F>> {
        type Output = V::Output;
        fn limiter<L: Limiter>(self) -> V::Output {
            self.visitor
                .kernel(&ReconstructedStateKernel::<F, Muscl<L>>::new(self.gas))
        }
    }
    impl<V: KernelVisitor, G: GasKinetic> LimiterVisitor for Limited<V, Kinetic<G>> {
        type Output = V::Output;
        fn limiter<L: Limiter>(self) -> V::Output {
            self.visitor
                .kernel(&GasKineticKernel::<G, L, true>::new(self.gas))
        }
    }
    impl<V: KernelVisitor> FluxVisitor for ByFlux<V> {
        type Output = V::Output;
        fn splitting<S: Splitting>(self) -> V::Output {
            match self.method.order {
                Order::First => self.visitor.first_order_splitting::<S>(self.gas),
                Order::Second => self.method.limiter.visit(Limited::<V, Split<S>> {
                    gas: self.gas,
                    visitor: self.visitor,
                    _marker: std::marker::PhantomData,
                }),
                Order::Third => self
                    .visitor
                    .kernel(&ReconstructedSplitKernel::<S, Weno5Z>::new(self.gas)),
            }
        }
        fn interface<F: InterfaceFlux>(self) -> V::Output {
            match self.method.order {
                Order::First => self.visitor.kernel(&StateKernel::<F>::new(self.gas)),
                Order::Second => self.method.limiter.visit(Limited::<V, Interface<F>> {
                    gas: self.gas,
                    visitor: self.visitor,
                    _marker: std::marker::PhantomData,
                }),
                Order::Third => self
                    .visitor
                    .kernel(&ReconstructedStateKernel::<F, Weno5Z>::new(self.gas)),
            }
        }
        fn gas_kinetic<G: GasKinetic>(self) -> V::Output {
            match self.method.order {
                Order::First => {
                    self.visitor
                        .kernel(&GasKineticKernel::<G, limiter::Minmod, false>::new(
                            self.gas,
                        ))
                }
                Order::Second => self.method.limiter.visit(Limited::<V, Kinetic<G>> {
                    gas: self.gas,
                    visitor: self.visitor,
                    _marker: std::marker::PhantomData,
                }),
                // The BGK flux between the WENO face values, each stage.
                Order::Third => self
                    .visitor
                    .kernel(&ReconstructedGasKineticKernel::<G, Weno5Z>::new(self.gas)),
            }
        }
    }
    method.flux.visit(ByFlux {
        gas,
        method,
        visitor,
    })
}

/// Cells per block of the lane kernel (the buffers stay in L1).
pub const BLOCK: usize = 256;

/// The length of a step (or stage) and its ratio to the cell size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    pub dt: f64,
    pub dt_dx: f64,
}

/// What a step learnt about the new state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepStats {
    /// `max_j (|u_j| + k sqrt(T_j))` over the new interior cells; infinite if
    /// any cell is not admissible.
    pub max_speed: f64,
    /// Every new cell is finite with `rho > 0` and `p > 0`.
    pub admissible: bool,
    /// Cells whose reconstruction fell back to first order.
    pub fallbacks: u64,
    /// Faces whose flux the first-order correction replaced ([`correct`]).
    pub corrected_faces: u64,
    /// Cells given the round-off floor of internal energy ([`correct`]).
    pub floored_cells: u64,
}

impl StepStats {
    fn merge(self, o: Self) -> Self {
        Self {
            max_speed: self.max_speed.max(o.max_speed),
            admissible: self.admissible && o.admissible,
            fallbacks: self.fallbacks + o.fallbacks,
            corrected_faces: self.corrected_faces + o.corrected_faces,
            floored_cells: self.floored_cells + o.floored_cells,
        }
    }

    const EMPTY: Self = Self {
        max_speed: 0.0,
        admissible: true,
        fallbacks: 0,
        corrected_faces: 0,
        floored_cells: 0,
    };

    fn from_max(max_speed: f64, fallbacks: u64) -> Self {
        Self {
            max_speed,
            admissible: max_speed.is_finite(),
            fallbacks,
            corrected_faces: 0,
            floored_cells: 0,
        }
    }
}

/// Constants of the state measurement: `p = (gamma-1)(E - m u/2)`,
/// speed `|u| + k sqrt(p/rho)`.
#[derive(Debug, Clone, Copy)]
pub struct Measure {
    pub gamma_minus_1: f64,
    pub speed_coefficient: f64,
}

impl Measure {
    /// Signal speed of one state, or `+inf` if it is not admissible (not
    /// finite, `rho <= 0` or `p <= 0`). Branch-free, so the update loop vectorizes.
    #[inline(always)]
    pub fn speed(&self, rho: f64, mom: f64, e_total: f64) -> f64 {
        let inv_rho = 1.0 / rho;
        let u = mom * inv_rho;
        let p = self.gamma_minus_1 * (e_total - 0.5 * mom * u);
        let speed = u.abs() + self.speed_coefficient * (p * inv_rho).sqrt();
        let ok = (rho > 0.0) & (p > 0.0) & (speed < f64::INFINITY);
        if ok {
            speed
        } else {
            f64::INFINITY
        }
    }

    /// Measure the interior of a state (for the first time step).
    pub fn state(&self, s: &State) -> StepStats {
        let n = s.n();
        let mut max_speed = 0.0f64;
        for k in GHOSTS..GHOSTS + n {
            max_speed = max_speed.max(self.speed(s.rho[k], s.mom[k], s.e_total[k]));
        }
        StepStats::from_max(max_speed, 0)
    }
}

/// Read-only view of the old state's arrays (ghosts included).
#[derive(Clone, Copy)]
struct OldLane<'a> {
    rho: &'a [f64],
    mom: &'a [f64],
    e_total: &'a [f64],
}

/// The new states of a chunk of cells.
struct NewLane<'a> {
    rho: &'a mut [f64],
    mom: &'a mut [f64],
    e_total: &'a mut [f64],
}

/// Lanes of the max-speed reduction (a multiple of every SIMD width used).
const LANES: usize = 8;

/// Largest of `values`, reduced in `LANES` independent lanes so that it
/// vectorizes (max is exact, so the order does not matter).
#[inline(always)]
fn max_of(values: &[f64]) -> f64 {
    let mut acc = [0.0f64; LANES];
    let chunks = values.chunks_exact(LANES);
    let rest = chunks.remainder();
    for c in chunks {
        for l in 0..LANES {
            acc[l] = if c[l] > acc[l] { c[l] } else { acc[l] };
        }
    }
    let mut m = rest.iter().fold(0.0f64, |m, &v| if v > m { v } else { m });
    for a in acc {
        m = if a > m { a } else { m };
    }
    m
}

/// The face-frame primitive state of a stored cell, `T = p / rho` as
/// `p * (1/rho)`: the lane kernel's operations, shared with the correction.
#[inline(always)]
fn primitive(gamma_minus_1: f64, rho: f64, mom: f64, e_total: f64) -> FaceState<()> {
    let inv_rho = 1.0 / rho;
    let u = mom * inv_rho;
    let p = gamma_minus_1 * (e_total - 0.5 * mom * u);
    FaceState {
        rho,
        u_n: u,
        u_t: (),
        p,
        temperature: p * inv_rho,
    }
}

/// How a stage combines its forward-Euler result with the step's start
/// ([`crate::time_loop::Stepper::stage`]): not at all.
const PLAIN: u8 = 0;
/// `(base + E) / 2`: SSP-RK2's second stage.
const HALF: u8 = 1;
/// `w base + (1 - w) E`, computed as `base + (1 - w) (E - base)` (so that a
/// stage that changes nothing leaves the cell's bits): SSP-RK3's later stages.
const WEIGHTED: u8 = 2;

/// The new `(rho, m, E)` of a cell from its old value, the fluxes through its
/// left (`lo`) and right (`hi`) faces, and as `BLEND` says the step's start
/// `base` with weight `w`.
#[inline(always)]
fn new_cell<const BLEND: u8>(
    old: [f64; 3],
    (base, w): ([f64; 3], f64),
    dt_dx: f64,
    lo: [f64; 3],
    hi: [f64; 3],
) -> [f64; 3] {
    let mut new = [0.0; 3];
    for c in 0..3 {
        new[c] = old[c] - dt_dx * (hi[c] - lo[c]);
        match BLEND {
            HALF => new[c] = 0.5 * (base[c] + new[c]),
            WEIGHTED => new[c] = base[c] + (1.0 - w) * (new[c] - base[c]),
            _ => {}
        }
    }
    new
}

/// Advance the cells `first .. first + new.rho.len()` of the lane by one
/// forward-Euler step from `input`, combined with `base` as `BLEND` says
/// ([`new_cell`]).
#[inline(always)]
fn advance_chunk_body<K: FaceKernel<()>, const BLEND: u8>(
    kernel: &K,
    measure: &Measure,
    input: OldLane<'_>,
    (base, weight): (OldLane<'_>, f64),
    first: usize,
    step: Step,
    new: NewLane<'_>,
) -> StepStats {
    let Step { dt_dx, .. } = step;
    // The block, the one neighbour each side whose data the faces need, and
    // the two cells each side of those that five-cell stencils read.
    let mut prim_rho = [0.0f64; BLOCK + 6];
    let mut prim_u = [0.0f64; BLOCK + 6];
    let mut prim_p = [0.0f64; BLOCK + 6];
    let mut prim_t = [0.0f64; BLOCK + 6];
    let mut data = [K::Data::default(); BLOCK + 2];
    let mut face_rho = [0.0f64; BLOCK + 1];
    let mut face_mom = [0.0f64; BLOCK + 1];
    let mut face_e = [0.0f64; BLOCK + 1];
    let mut speeds = [0.0f64; BLOCK];
    let mut max_speed = 0.0f64;
    let mut fallbacks = 0u64;
    let gamma_minus_1 = measure.gamma_minus_1;
    let len = new.rho.len();
    let mut start = 0;
    while start < len {
        let m = BLOCK.min(len - start);
        // Stored index of the cell three to the left of the block.
        let lo = first + start + GHOSTS - 3;
        let (rho, mom, e_total) = (
            &input.rho[lo..lo + m + 6],
            &input.mom[lo..lo + m + 6],
            &input.e_total[lo..lo + m + 6],
        );
        for i in 0..m + 6 {
            let w = primitive(gamma_minus_1, rho[i], mom[i], e_total[i]);
            prim_rho[i] = w.rho;
            prim_u[i] = w.u_n;
            prim_p[i] = w.p;
            prim_t[i] = w.temperature;
        }
        let cell = |i: usize| FaceState {
            rho: prim_rho[i],
            u_n: prim_u[i],
            u_t: (),
            p: prim_p[i],
            temperature: prim_t[i],
        };
        let mut fell_back = 0u64;
        for (i, d) in data[..m + 2].iter_mut().enumerate() {
            let stencil = Stencil {
                far_left: cell(i),
                left: cell(i + 1),
                centre: cell(i + 2),
                right: cell(i + 3),
                far_right: cell(i + 4),
            };
            let (value, f) = kernel.cell(&stencil);
            *d = value;
            fell_back += f as u64;
        }
        // The two neighbour cells are counted by their own blocks.
        fallbacks += fell_back;
        for i in 0..m + 1 {
            let f = kernel.face(&data[i], &data[i + 1], step);
            face_rho[i] = f.mass;
            face_mom[i] = f.mom_n;
            face_e[i] = f.energy;
        }
        let rho_out = &mut new.rho[start..start + m];
        let mom_out = &mut new.mom[start..start + m];
        let e_out = &mut new.e_total[start..start + m];
        let (rho_in, mom_in, e_in) = (&rho[3..m + 3], &mom[3..m + 3], &e_total[3..m + 3]);
        let (rho_base, mom_base, e_base) = if BLEND != PLAIN {
            let b = lo + 3;
            (
                &base.rho[b..b + m],
                &base.mom[b..b + m],
                &base.e_total[b..b + m],
            )
        } else {
            (rho_in, mom_in, e_in)
        };
        for i in 0..m {
            let [r, q, e] = new_cell::<BLEND>(
                [rho_in[i], mom_in[i], e_in[i]],
                ([rho_base[i], mom_base[i], e_base[i]], weight),
                dt_dx,
                [face_rho[i], face_mom[i], face_e[i]],
                [face_rho[i + 1], face_mom[i + 1], face_e[i + 1]],
            );
            rho_out[i] = r;
            mom_out[i] = q;
            e_out[i] = e;
            speeds[i] = measure.speed(r, q, e);
        }
        max_speed = max_speed.max(max_of(&speeds[..m]));
        start += m;
    }
    StepStats::from_max(max_speed, fallbacks)
}

/// The kernel compiled for wider vector units, chosen at run time. No
/// `mul_add` is used, so every build gives bitwise the results of the portable one.
macro_rules! simd_variant {
    ($name:ident, $features:literal) => {
        /// # Safety
        /// The CPU must support the enabled target features.
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = $features)]
        unsafe fn $name<K: FaceKernel<()>, const BLEND: u8>(
            kernel: &K,
            measure: &Measure,
            input: OldLane<'_>,
            base: (OldLane<'_>, f64),
            first: usize,
            step: Step,
            new: NewLane<'_>,
        ) -> StepStats {
            advance_chunk_body::<K, BLEND>(kernel, measure, input, base, first, step, new)
        }
    };
}

simd_variant!(advance_chunk_avx512, "avx512f,avx2,fma");
simd_variant!(advance_chunk_avx2, "avx2,fma");

fn advance_chunk<K: FaceKernel<()>, const BLEND: u8>(
    kernel: &K,
    measure: &Measure,
    input: OldLane<'_>,
    base: (OldLane<'_>, f64),
    first: usize,
    step: Step,
    new: NewLane<'_>,
) -> StepStats {
    match Variant::detect() {
        Variant::Portable => {
            advance_chunk_body::<K, BLEND>(kernel, measure, input, base, first, step, new)
        }
        // SAFETY: the variant was detected on this CPU.
        #[cfg(target_arch = "x86_64")]
        Variant::Avx2 => unsafe {
            advance_chunk_avx2::<K, BLEND>(kernel, measure, input, base, first, step, new)
        },
        // SAFETY: the variant was detected on this CPU.
        #[cfg(target_arch = "x86_64")]
        Variant::Avx512 => unsafe {
            advance_chunk_avx512::<K, BLEND>(kernel, measure, input, base, first, step, new)
        },
    }
}

fn lane(s: &State) -> OldLane<'_> {
    OldLane {
        rho: s.rho.as_slice().expect("state arrays are contiguous"),
        mom: s.mom.as_slice().expect("state arrays are contiguous"),
        e_total: s.e_total.as_slice().expect("state arrays are contiguous"),
    }
}

/// One forward-Euler step `out = E(input)` (ghosts of `input` filled), or with
/// `base = (U, w)` a later Runge–Kutta stage `out = w U + (1 - w) E(input)`
/// (`w = 1/2`, SSP-RK2's completion, as `(U + E(input)) / 2`).
/// `threads > 1` cuts the lane into that many chunks run by rayon (in the
/// current pool); the result is bitwise the same for any thread count.
pub fn advance<K: FaceKernel<()>>(
    kernel: &K,
    measure: &Measure,
    input: &State,
    base: Option<(&State, f64)>,
    out: &mut State,
    step: Step,
    threads: usize,
) -> StepStats {
    let (k, m) = (kernel, measure);
    match base {
        None => advance_lane::<K, PLAIN>(k, m, input, (input, 0.0), out, step, threads),
        Some((b, w)) if w == 0.5 => {
            advance_lane::<K, HALF>(k, m, input, (b, w), out, step, threads)
        }
        Some((b, w)) => advance_lane::<K, WEIGHTED>(k, m, input, (b, w), out, step, threads),
    }
}

fn advance_lane<K: FaceKernel<()>, const BLEND: u8>(
    kernel: &K,
    measure: &Measure,
    input: &State,
    (base, weight): (&State, f64),
    out: &mut State,
    step: Step,
    threads: usize,
) -> StepStats {
    let n = input.n();
    let (input, base) = (lane(input), (lane(base), weight));
    let rho_new = &mut out.rho.as_slice_mut().expect("contiguous")[GHOSTS..GHOSTS + n];
    let mom_new = &mut out.mom.as_slice_mut().expect("contiguous")[GHOSTS..GHOSTS + n];
    let e_new = &mut out.e_total.as_slice_mut().expect("contiguous")[GHOSTS..GHOSTS + n];
    if threads <= 1 || n < 4 * BLOCK {
        let new = NewLane {
            rho: rho_new,
            mom: mom_new,
            e_total: e_new,
        };
        return advance_chunk::<K, BLEND>(kernel, measure, input, base, 0, step, new);
    }
    let chunk = n.div_ceil(threads).div_ceil(BLOCK) * BLOCK;
    rho_new
        .par_chunks_mut(chunk)
        .zip(mom_new.par_chunks_mut(chunk))
        .zip(e_new.par_chunks_mut(chunk))
        .enumerate()
        .map(|(c, ((rho, mom), e_total))| {
            let new = NewLane { rho, mom, e_total };
            advance_chunk::<K, BLEND>(kernel, measure, input, base, c * chunk, step, new)
        })
        .reduce(|| StepStats::EMPTY, StepStats::merge)
}

/// A 1D stage for the first-order flux correction ([`correction`]): cell `c`
/// is stored at `c + GHOSTS`, face `f` lies between cells `f - 1` and `f`.
struct LaneStage<'a, K> {
    kernel: &'a K,
    measure: &'a Measure,
    input: OldLane<'a>,
    base: Option<(OldLane<'a>, f64)>,
    out: &'a mut State,
    step: Step,
    periodic: bool,
}

impl<K: FaceKernel<()>> LaneStage<'_, K> {
    fn stencil(&self, k: usize) -> Stencil<()> {
        let gamma_minus_1 = self.measure.gamma_minus_1;
        let at = |k: usize| {
            let i = self.input;
            primitive(gamma_minus_1, i.rho[k], i.mom[k], i.e_total[k])
        };
        Stencil {
            far_left: at(k - 2),
            left: at(k - 1),
            centre: at(k),
            right: at(k + 1),
            far_right: at(k + 2),
        }
    }

    fn flux(&self, face: usize, first_order: bool) -> FaceFlux<()> {
        let (left, right) = (self.stencil(face + GHOSTS - 1), self.stencil(face + GHOSTS));
        let k = self.kernel;
        match first_order {
            true => k.face(
                &k.cell_first_order(&left),
                &k.cell_first_order(&right),
                self.step,
            ),
            false => k.face(&k.cell(&left).0, &k.cell(&right).0, self.step),
        }
    }
}

impl<K: FaceKernel<()>> CorrectableStage for LaneStage<'_, K> {
    fn cell_count(&self) -> usize {
        self.out.n()
    }

    fn face_count(&self) -> usize {
        self.out.n() + 1
    }

    fn admissible(&self, cell: usize) -> bool {
        let k = cell + GHOSTS;
        let o = &self.out;
        self.measure.speed(o.rho[k], o.mom[k], o.e_total[k]) < f64::INFINITY
    }

    fn faces(&self, cell: usize, out: &mut Vec<usize>) {
        let n = self.out.n();
        for face in [cell, cell + 1] {
            out.push(face);
            if self.periodic && (face == 0 || face == n) {
                out.push(n - face);
            }
        }
    }

    fn cells(&self, face: usize, out: &mut Vec<usize>) {
        if face >= 1 {
            out.push(face - 1);
        }
        if face < self.out.n() {
            out.push(face);
        }
    }

    fn recompute(&mut self, cell: usize, first_order: &[bool]) {
        let [lo, hi] = [cell, cell + 1].map(|f| {
            let g = self.flux(f, first_order[f]);
            [g.mass, g.mom_n, g.energy]
        });
        let k = cell + GHOSTS;
        let i = self.input;
        let old = [i.rho[k], i.mom[k], i.e_total[k]];
        let dt_dx = self.step.dt_dx;
        let new = match self.base {
            None => new_cell::<PLAIN>(old, (old, 0.0), dt_dx, lo, hi),
            Some((b, w)) => {
                let base = ([b.rho[k], b.mom[k], b.e_total[k]], w);
                match w == 0.5 {
                    true => new_cell::<HALF>(old, base, dt_dx, lo, hi),
                    false => new_cell::<WEIGHTED>(old, base, dt_dx, lo, hi),
                }
            }
        };
        [self.out.rho[k], self.out.mom[k], self.out.e_total[k]] = new;
    }

    fn floor(&mut self, cell: usize) -> bool {
        let k = cell + GHOSTS;
        let o = &mut self.out;
        let w = primitive(self.measure.gamma_minus_1, o.rho[k], o.mom[k], o.e_total[k]);
        let kinetic = 0.5 * o.mom[k] * w.u_n;
        match correction::round_off_floor(o.rho[k], kinetic, o.e_total[k]) {
            Some(e_total) => o.e_total[k] = e_total,
            None => return false,
        }
        self.admissible(cell)
    }
}

/// After a stage of [`advance`] with a cell that is not admissible: the
/// first-order flux correction ([`correction`]) of `out` in place, and the
/// stats of the corrected state, or `None` if even first order fails.
pub fn correct<K: FaceKernel<()>>(
    kernel: &K,
    measure: &Measure,
    input: &State,
    base: Option<(&State, f64)>,
    out: &mut State,
    step: Step,
    boundaries: &Boundaries,
) -> Option<StepStats> {
    let mut stage = LaneStage {
        kernel,
        measure,
        input: lane(input),
        base: base.map(|(b, w)| (lane(b), w)),
        out,
        step,
        periodic: matches!(boundaries.left, Side::Periodic),
    };
    let corrected = correction::correct(&mut stage)?;
    Some(StepStats {
        corrected_faces: corrected.faces,
        floored_cells: corrected.floored_cells,
        ..measure.state(stage.out)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::equations::Tangent;
    use crate::gas::{Gas, Primitive};

    const STEP: Step = Step {
        dt: 0.1,
        dt_dx: 0.1,
    };

    /// Every compiled variant of the kernel gives the same bits (no FMA
    /// contraction, same operations per cell), on a lane with a shock tube.
    fn same_bits<K: FaceKernel<()>>(kernel: &K, gas: Gas) {
        let n = 3 * BLOCK + 17;
        let cells: Vec<Primitive> = (0..n)
            .map(|i| {
                let x = i as f64 / n as f64;
                if x < 0.4 {
                    Primitive::new(2.0 + x, 0.3, 4.0)
                } else {
                    Primitive::new(1.0, -0.7 * x, 0.5 + x)
                }
            })
            .collect();
        let mut old = State::from_primitive(gas, &cells);
        crate::boundary::Boundaries::both(crate::boundary::Side::Transmissive).fill(gas, &mut old);
        let measure = Measure {
            gamma_minus_1: gas.gamma - 1.0,
            speed_coefficient: 3.0,
        };
        let lane = lane(&old);
        // SSP-RK2's and SSP-RK3's blends of the stage with a base.
        fn blended<K: FaceKernel<()>, const BLEND: u8>(
            variant: Variant,
            kernel: &K,
            measure: &Measure,
            lane: OldLane<'_>,
            n: usize,
        ) -> (State, StepStats) {
            let mut new = State::zeros(n);
            let nl = NewLane {
                rho: &mut new.rho.as_slice_mut().unwrap()[GHOSTS..GHOSTS + n],
                mom: &mut new.mom.as_slice_mut().unwrap()[GHOSTS..GHOSTS + n],
                e_total: &mut new.e_total.as_slice_mut().unwrap()[GHOSTS..GHOSTS + n],
            };
            let base = (lane, if BLEND == HALF { 0.5 } else { 0.75 });
            let stats = match variant {
                Variant::Portable => {
                    advance_chunk_body::<K, BLEND>(kernel, measure, lane, base, 0, STEP, nl)
                }
                // SAFETY: only variants this CPU runs are passed.
                #[cfg(target_arch = "x86_64")]
                Variant::Avx2 => unsafe {
                    advance_chunk_avx2::<K, BLEND>(kernel, measure, lane, base, 0, STEP, nl)
                },
                #[cfg(target_arch = "x86_64")]
                Variant::Avx512 => unsafe {
                    advance_chunk_avx512::<K, BLEND>(kernel, measure, lane, base, 0, STEP, nl)
                },
            };
            (new, stats)
        }
        let run = |variant: Variant| {
            (
                blended::<K, HALF>(variant, kernel, &measure, lane, n),
                blended::<K, WEIGHTED>(variant, kernel, &measure, lane, n),
            )
        };
        let portable = run(Variant::Portable);
        for v in Variant::available() {
            assert_eq!(run(v), portable, "{v:?} variant");
        }
    }

    struct SameBits(Gas);
    impl KernelVisitor for SameBits {
        type Output = ();
        fn kernel<K: Kernel>(self, kernel: &K) {
            same_bits(kernel, self.0)
        }
    }

    /// A shock tube lane with ghosts filled, and a second state for the blend.
    fn shock_tube(gas: Gas, n: usize) -> (State, State) {
        let tube = |shift: f64| -> Vec<Primitive> {
            (0..n)
                .map(|i| match (i as f64 / n as f64) < 0.4 + shift {
                    true => Primitive::new(2.0, 0.3, 4.0),
                    false => Primitive::new(0.2, -0.7, 0.05),
                })
                .collect()
        };
        let fill = |mut s: State| {
            Boundaries::both(Side::Transmissive).fill(gas, &mut s);
            s
        };
        (
            fill(State::from_primitive(gas, &tube(0.0))),
            fill(State::from_primitive(gas, &tube(0.1))),
        )
    }

    /// The first-order stage of a method, from the one dispatch.
    struct FirstOrderStage<'a>(&'a State, Option<(&'a State, f64)>, Measure);
    impl KernelVisitor for FirstOrderStage<'_> {
        type Output = State;
        fn kernel<K: Kernel>(self, kernel: &K) -> State {
            let mut out = self.0.clone();
            advance(kernel, &self.2, self.0, self.1, &mut out, STEP, 1);
            out
        }
    }

    /// The correction's recomputation is the stage's arithmetic: with no face
    /// corrected it gives every cell of the stage bit for bit, with every face
    /// corrected the first-order stage of the same flux (of Maxwell KFVS for
    /// a gas-kinetic flux) bit for bit (both stages of SSP-RK2).
    struct CorrectionIsTheStage(Gas, FluxName);
    impl KernelVisitor for CorrectionIsTheStage {
        type Output = ();
        fn kernel<K: Kernel>(self, kernel: &K) {
            let (gas, flux) = (self.0, self.1);
            let n = 2 * BLOCK + 9;
            let (old, other) = shock_tube(gas, n);
            let measure = Measure {
                gamma_minus_1: gas.gamma - 1.0,
                speed_coefficient: 3.0,
            };
            for base in [None, Some((&other, 0.5)), Some((&other, 0.75))] {
                let mut stage = old.clone();
                advance(kernel, &measure, &old, base, &mut stage, STEP, 1);
                // A gas-kinetic flux corrects to its collisionless limit,
                // Maxwell KFVS.
                let safe = if flux.one_stage() {
                    FluxName::Maxwell
                } else {
                    flux
                };
                let first = with_kernel(
                    gas,
                    Method::first(safe),
                    FirstOrderStage(&old, base, measure),
                );
                for (corrected, want) in [(false, &stage), (true, &first)] {
                    let mut out = old.clone();
                    let mut lane_stage = LaneStage {
                        kernel,
                        measure: &measure,
                        input: lane(&old),
                        base: base.map(|(b, w)| (lane(b), w)),
                        out: &mut out,
                        step: STEP,
                        periodic: false,
                    };
                    let faces = vec![corrected; n + 1];
                    for c in 0..n {
                        lane_stage.recompute(c, &faces);
                    }
                    let blend = base.map(|b| b.1);
                    let what = format!("{flux}, corrected {corrected}, blend {blend:?}");
                    assert_eq!(out.rho, want.rho, "{what}");
                    assert_eq!(out.mom, want.mom, "{what}");
                    assert_eq!(out.e_total, want.e_total, "{what}");
                }
            }
        }
    }

    #[test]
    fn correction_recomputes_the_stage_and_the_first_order_stage_bit_for_bit() {
        let gas = Gas::new(1.4);
        for method in Method::every_1d() {
            with_kernel(gas, method, CorrectionIsTheStage(gas, method.flux));
        }
    }

    /// Every method of the flux table, both orders, two limiters.
    #[test]
    fn every_simd_variant_gives_the_same_bits() {
        let gas = Gas::new(1.4);
        for &flux in FluxName::ALL {
            for (order, limiter) in [
                (Order::First, LimiterName::VanLeer),
                (Order::Second, LimiterName::VanLeer),
                (Order::Second, LimiterName::Superbee),
                (Order::Third, LimiterName::VanLeer),
            ] {
                let method = Method {
                    flux,
                    order,
                    limiter,
                };
                with_kernel(gas, method, SameBits(gas));
            }
        }
    }

    /// Consistency between dimensions at the kernel level, for every method
    /// of the tables: the same kernel on 3D faces with tangential velocities
    /// `(v, 0)` and `(0, v)` gives the 2D fluxes with `v` bit for bit, and on 2D
    /// faces with `v = 0` the 1D fluxes bit for bit (the design admits D = 3
    /// with no new kernel; adding `+ 0.5 * 0 * 0` to a non-zero total is exact).
    struct AcrossDimensions(String);
    impl KernelVisitor for AcrossDimensions {
        type Output = ();
        fn kernel<K: Kernel>(self, k: &K) {
            let what = self.0;
            let cells = [
                (1.0, 0.3, 1.0),
                (0.125, -0.2, 0.1),
                (2.0, 1.5, 0.4),
                (0.9, -0.8, 2.5),
                (1.1, 0.0, 1.2),
            ];
            let tangential = [0.4, -1.1, 0.0, 2.0, -0.3];
            fn flux<T: Tangent, K: FaceKernel<T>>(
                k: &K,
                cells: &[(f64, f64, f64)],
                u_t: &[T],
            ) -> FaceFlux<T> {
                let s = |i: usize| {
                    let (rho, u, p) = cells[i];
                    FaceState::new(rho, u, u_t[i], p)
                };
                let stencil = |i: usize| Stencil::three(s(i - 1), s(i), s(i + 1));
                let (l, _) = k.cell(&stencil(1));
                let (r, _) = k.cell(&stencil(2));
                k.face(
                    &l,
                    &r,
                    Step {
                        dt: 0.01,
                        dt_dx: 1.0,
                    },
                )
            }
            let f1 = flux::<(), K>(k, &cells, &[(); 5]);
            let f2_zero = flux::<f64, K>(k, &cells, &[0.0; 5]);
            assert_eq!(
                (f1.mass, f1.mom_n, f1.energy),
                (f2_zero.mass, f2_zero.mom_n, f2_zero.energy),
                "{what}: 2D with u_t = 0 is 1D"
            );
            let f2 = flux::<f64, K>(k, &cells, &tangential);
            let first: Vec<[f64; 2]> = tangential.iter().map(|&v| [v, 0.0]).collect();
            let second: Vec<[f64; 2]> = tangential.iter().map(|&v| [0.0, v]).collect();
            let f3a = flux::<[f64; 2], K>(k, &cells, &first);
            let f3b = flux::<[f64; 2], K>(k, &cells, &second);
            for (f3, t, other) in [
                (f3a, f3a.mom_t[0], f3a.mom_t[1]),
                (f3b, f3b.mom_t[1], f3b.mom_t[0]),
            ] {
                assert_eq!(
                    (f3.mass, f3.mom_n, t, f3.energy),
                    (f2.mass, f2.mom_n, f2.mom_t, f2.energy),
                    "{what}: 3D with one tangential component is 2D"
                );
                assert_eq!(other, 0.0, "{what}");
            }
        }
    }

    #[test]
    fn kernels_agree_across_dimensions_bit_for_bit() {
        for gamma in [1.4, 3.0] {
            let gas = Gas::new(gamma);
            for method in Method::every() {
                with_kernel(
                    gas,
                    method,
                    AcrossDimensions(format!("{method}, gamma {gamma}")),
                );
            }
        }
    }
}
