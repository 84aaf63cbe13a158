//! The face-based unsplit update of the 2D grid, generic over a 2D face
//! kernel ([`FaceKernel<f64>`]): second order, the Godunov flux, and (as a
//! cross-check of the fast band kernel of [`super::scheme`]) first-order
//! kinetic splittings.
//!
//! ```text
//! E(U)_ij = U_ij - ( dt/dx (F_{i+1/2,j} - F_{i-1/2,j}) + dt/dy (G_{i,j+1/2} - G_{i,j-1/2}) )
//! ```
//!
//! with `F` the kernel's flux through the faces normal to x (`u` normal, `v`
//! tangential) and `G` through those normal to y (`v` normal, `u` tangential),
//! both computed by the same kernel code with the components swapped. One step
//! is `E` once at first order; at second order it is SSP-RK2 (Shu & Osher,
//! J. Comput. Phys. 77, 1988, eq. 2.15), `U* = E(U^n)`, `U^{n+1} = (U^n + E(U*))/2`,
//! the same stages and the same blend (`BLEND`) as the 1D lane kernel
//! (`crate::scheme`).
//!
//! The grid is cut into bands of [`BAND`] rows, the parallel tasks. A band
//! walks its rows upwards keeping three rows of primitive states (this row and
//! the two above it; one array per variable, computed once per cell for both
//! directions), the kernel data of two rows along y and the y-face fluxes
//! below and above the current row; each x face of a row and each y face inside
//! a band is computed once and serves both its cells (the y faces between two
//! bands are computed by both, with the same operations on the same inputs).
//! The new cells of a row and their rates are written by a loop of their own
//! (output rows known not to alias, rates reduced in lanes as the band kernel
//! does), so that it vectorizes. Scratch buffers are allocated once per run
//! ([`FaceUpdate::new`]). The band loop is compiled also for AVX2 and AVX-512
//! and chosen at run time ([`crate::simd::Variant`]), as the band kernel is.
//!
//! Bitwise properties (each tested in `tests.rs`): every new cell value is the
//! same sequence of operations whatever the band or thread count; the two
//! directions' increments are added before they are subtracted from `U`, so at
//! `dx = dy` swapping x and y gives the swapped result bit for bit; data that
//! vary in x only give the 1D update bit for bit (zero y increment, `u_t = 0`);
//! at first order with a kinetic splitting it is the band kernel bit for bit.

use super::boundary::Boundaries2d;
use super::grid::{primitive, BandOut, State2d, GHOSTS};
use super::scheme::{max_of, Measure2d};
use crate::boundary::Side;
use crate::equations::{FaceFlux, FaceState};
use crate::scheme::correction::{self, CorrectableStage, Correction};
use crate::scheme::{FaceKernel, Stencil, Step};
use crate::simd::Variant;

/// The length of a step (or stage) and its ratios to the cell sizes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step2d {
    pub dt: f64,
    pub dt_dx: f64,
    pub dt_dy: f64,
}

impl Step2d {
    /// The step seen by the faces normal to x and by those normal to y.
    #[inline(always)]
    pub fn directions(self) -> (Step, Step) {
        let Self { dt, dt_dx, dt_dy } = self;
        (Step { dt, dt_dx }, Step { dt, dt_dx: dt_dy })
    }
}

/// Rows per parallel task.
pub const BAND: usize = 16;

const _: () = assert!(GHOSTS >= 2, "second order reads two cells beyond each face");

/// What one forward-Euler stage learnt about its new state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaceStats {
    /// Largest [`Measure2d::rate`] of the new interior (`+inf` if a cell is bad).
    pub max_rate: f64,
    /// Interior (cell, direction) pairs whose reconstruction fell back to
    /// zero slope.
    pub fallbacks: u64,
}

impl FaceStats {
    const EMPTY: Self = Self {
        max_rate: 0.0,
        fallbacks: 0,
    };

    /// Max and integer sum: exact, so any reduction order gives the same bits.
    fn merge(self, o: Self) -> Self {
        Self {
            max_rate: if o.max_rate > self.max_rate {
                o.max_rate
            } else {
                self.max_rate
            },
            fallbacks: self.fallbacks + o.fallbacks,
        }
    }
}

/// Primitive states `(rho, u, v, p, T)` of one stored row, `T = p / rho` as
/// the band kernel writes it, one array per variable so that the row loops
/// vectorize.
#[derive(Debug, Clone, Default)]
struct PrimRow([Vec<f64>; 5]);

impl PrimRow {
    fn new(stride: usize) -> Self {
        Self(std::array::from_fn(|_| vec![0.0; stride]))
    }

    /// Columns `start .. start + n`, as slices of length `n` (so that the
    /// loops over them need no bounds checks).
    #[inline(always)]
    fn view(&self, start: usize, n: usize) -> RowView<'_> {
        RowView(self.0.each_ref().map(|c| &c[start..start + n]))
    }
}

/// A run of columns of a [`PrimRow`].
#[derive(Clone, Copy)]
struct RowView<'a>([&'a [f64]; 5]);

impl RowView<'_> {
    /// Column `i` in the frame of the faces normal to x (`along_x`) or y.
    #[inline(always)]
    fn normal(&self, i: usize, along_x: bool) -> FaceState<f64> {
        in_frame(self.0.map(|c| c[i]), along_x)
    }
}

/// `(rho, u, v, p, T)` in the frame of the faces normal to x (`along_x`: `u`
/// normal, `v` tangential) or y (`v` normal, `u` tangential).
#[inline(always)]
fn in_frame([rho, u, v, p, temperature]: [f64; 5], along_x: bool) -> FaceState<f64> {
    let (u_n, u_t) = if along_x { (u, v) } else { (v, u) };
    FaceState {
        rho,
        u_n,
        u_t,
        p,
        temperature,
    }
}

/// The buffers of one band.
struct BandScratch<D> {
    /// Three stored rows of primitive states (full stored width).
    prims: [PrimRow; 3],
    /// Kernel data along y of two rows (interior columns).
    y_data: [Vec<D>; 2],
    /// Kernel data along x of one row (interior columns and one ghost each side).
    x_data: Vec<D>,
    /// x-face fluxes of one row (`nx + 1`).
    x_faces: Vec<FaceFlux<f64>>,
    /// y-face fluxes below and above a row (interior columns).
    y_faces: [Vec<FaceFlux<f64>>; 2],
    /// [`Measure2d::rate`] of the new cells of one row (interior columns).
    rates: Vec<f64>,
}

impl<D: Copy + Default> BandScratch<D> {
    fn new(nx: usize) -> Self {
        let stride = nx + 2 * GHOSTS;
        Self {
            prims: std::array::from_fn(|_| PrimRow::new(stride)),
            y_data: std::array::from_fn(|_| vec![D::default(); nx]),
            x_data: vec![D::default(); nx + 2],
            x_faces: vec![FaceFlux::<f64>::default(); nx + 1],
            y_faces: std::array::from_fn(|_| vec![FaceFlux::<f64>::default(); nx]),
            rates: vec![0.0; nx],
        }
    }
}

/// The face-based update of one grid size with kernel `K`, and its scratch.
pub struct FaceUpdate<'k, K: FaceKernel<f64>> {
    kernel: &'k K,
    /// The compiled variant of the band loop (detected from the CPU).
    variant: Variant,
    nx: usize,
    ny: usize,
    bands: Vec<BandScratch<K::Data>>,
}

impl<'k, K: FaceKernel<f64>> FaceUpdate<'k, K> {
    /// Scratch for an `nx x ny` grid (allocated here, once).
    pub fn new(kernel: &'k K, nx: usize, ny: usize) -> Self {
        let bands = (0..ny.div_ceil(BAND))
            .map(|_| BandScratch::new(nx))
            .collect();
        Self {
            kernel,
            variant: Variant::detect(),
            nx,
            ny,
            bands,
        }
    }

    /// The kernel the update runs.
    pub fn kernel(&self) -> &'k K {
        self.kernel
    }

    /// The same with a given compiled variant (tests: every variant gives the same bits).
    #[cfg(test)]
    pub(crate) fn with_variant(kernel: &'k K, nx: usize, ny: usize, variant: Variant) -> Self {
        Self {
            variant,
            ..Self::new(kernel, nx, ny)
        }
    }

    /// One forward-Euler stage `out = E(input)` (ghosts of `input` filled), or
    /// with `base`, the SSP-RK2 completion `out = (base + E(input)) / 2`. The
    /// ghosts of `out` are left alone. With `parallel`, the bands run as rayon
    /// tasks in the current pool: bitwise the same result.
    #[allow(clippy::too_many_arguments)]
    pub fn advance(
        &mut self,
        measure: &Measure2d,
        input: &State2d,
        base: Option<&State2d>,
        out: &mut State2d,
        step: Step2d,
        parallel: bool,
    ) -> FaceStats {
        assert_eq!((input.nx, input.ny), (self.nx, self.ny), "grid size");
        assert_eq!((out.nx, out.ny), (self.nx, self.ny), "grid size");
        match base {
            None => self.advance_all::<false>(measure, input, input, out, step, parallel),
            Some(b) => {
                assert_eq!((b.nx, b.ny), (self.nx, self.ny), "grid size");
                self.advance_all::<true>(measure, input, b, out, step, parallel)
            }
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn advance_all<const BLEND: bool>(
        &mut self,
        measure: &Measure2d,
        input: &State2d,
        base: &State2d,
        out: &mut State2d,
        step: Step2d,
        parallel: bool,
    ) -> FaceStats {
        let (kernel, variant) = (self.kernel, self.variant);
        let merge = (FaceStats::EMPTY, FaceStats::merge);
        out.map_bands(BAND, &mut self.bands, parallel, merge, |b, scratch, out| {
            advance_band::<K, BLEND>(
                variant,
                kernel,
                measure,
                input,
                base,
                b * BAND,
                step,
                out,
                scratch,
            )
        })
    }
}

/// Primitive states of stored row `js` (full stored width), as the band
/// kernel computes them: `p = (gamma-1)(E - (m_x u + m_y v)/2)`, `T = p / rho`
/// as `p * (1/rho)` ([`primitive`]).
#[inline(always)]
fn load_row(s: &State2d, js: usize, gamma_minus_1: f64, out: &mut PrimRow) {
    let stride = s.stride();
    let k0 = js * stride;
    let [rho, mom_x, mom_y, e_total] = s.cells(k0, stride);
    let [rho_out, u_out, v_out, p_out, t_out] = out.0.each_mut().map(|c| &mut c[..stride]);
    for b in 0..stride {
        let [rho, u, v, p, t] = primitive(gamma_minus_1, rho[b], mom_x[b], mom_y[b], e_total[b]);
        rho_out[b] = rho;
        u_out[b] = u;
        v_out[b] = v;
        p_out[b] = p;
        t_out[b] = t;
    }
}

/// Kernel data along y of the interior cells of the row `here`, with the rows
/// `below` and `above`; returns the number of fallbacks.
#[inline(always)]
fn y_data_row<K: FaceKernel<f64>>(
    kernel: &K,
    below: &PrimRow,
    here: &PrimRow,
    above: &PrimRow,
    out: &mut [K::Data],
) -> u64 {
    let mut fell_back = 0u64;
    let n = out.len();
    let (below, here, above) = (
        below.view(GHOSTS, n),
        here.view(GHOSTS, n),
        above.view(GHOSTS, n),
    );
    for (i, d) in out.iter_mut().enumerate() {
        let stencil = Stencil::three(
            below.normal(i, false),
            here.normal(i, false),
            above.normal(i, false),
        );
        let (value, f) = kernel.cell(&stencil);
        *d = value;
        fell_back += f as u64;
    }
    fell_back
}

/// Face fluxes between two rows of kernel data (`lower`, `upper`), column by column.
#[inline(always)]
fn y_faces_row<K: FaceKernel<f64>>(
    kernel: &K,
    lower: &[K::Data],
    upper: &[K::Data],
    step: Step,
    out: &mut [FaceFlux<f64>],
) {
    for ((f, l), u) in out.iter_mut().zip(lower).zip(upper) {
        *f = kernel.face(l, u, step);
    }
}

/// Kernel data along x of cells `-1 ..= nx` of a row and the `nx + 1` x-face
/// fluxes; returns the fallbacks of the interior cells.
#[inline(always)]
fn x_faces_row<K: FaceKernel<f64>>(
    kernel: &K,
    row: &PrimRow,
    data: &mut [K::Data],
    step: Step,
    faces: &mut [FaceFlux<f64>],
) -> u64 {
    let n = data.len();
    let mut fell_back = 0u64;
    // data[b] is interior cell b - 1, stored column b + GHOSTS - 1.
    let (left, centre, right) = (
        row.view(GHOSTS - 2, n),
        row.view(GHOSTS - 1, n),
        row.view(GHOSTS, n),
    );
    for (b, d) in data.iter_mut().enumerate() {
        let stencil = Stencil::three(
            left.normal(b, true),
            centre.normal(b, true),
            right.normal(b, true),
        );
        let (value, f) = kernel.cell(&stencil);
        *d = value;
        fell_back += (f & (b >= 1) & (b + 1 < n)) as u64;
    }
    for (f, pair) in faces.iter_mut().zip(data.windows(2)) {
        *f = kernel.face(&pair[0], &pair[1], step);
    }
    fell_back
}

/// One new cell, `E(U)` of the module docs, from its conservative values
/// `cell` and its faces, `f` normal to x (x frame) and `g` normal to y (y
/// frame), lower face first; with `base`, `(base + E(U)) / 2`.
#[inline(always)]
fn updated(
    cell: [f64; 4],
    (dt_dx, dt_dy): (f64, f64),
    [f_lo, f_hi]: [&FaceFlux<f64>; 2],
    [g_lo, g_hi]: [&FaceFlux<f64>; 2],
    base: Option<[f64; 4]>,
) -> [f64; 4] {
    let [rho, mom_x, mom_y, e_total] = cell;
    let new = [
        rho - (dt_dx * (f_hi.mass - f_lo.mass) + dt_dy * (g_hi.mass - g_lo.mass)),
        mom_x - (dt_dx * (f_hi.mom_n - f_lo.mom_n) + dt_dy * (g_hi.mom_t - g_lo.mom_t)),
        mom_y - (dt_dx * (f_hi.mom_t - f_lo.mom_t) + dt_dy * (g_hi.mom_n - g_lo.mom_n)),
        e_total - (dt_dx * (f_hi.energy - f_lo.energy) + dt_dy * (g_hi.energy - g_lo.energy)),
    ];
    match base {
        Some(b) => std::array::from_fn(|c| 0.5 * (b[c] + new[c])),
        None => new,
    }
}

/// The new cells of one row, `E(U)` of the module docs (with `BLEND`, `(base +
/// E(U)) / 2`), and the largest of their rates. A function of its own so that
/// the output rows are known not to alias and the loop vectorizes.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn update_row<const BLEND: bool>(
    measure: &Measure2d,
    dt_dx: f64,
    dt_dy: f64,
    x_faces: &[FaceFlux<f64>],
    g_lo: &[FaceFlux<f64>],
    g_hi: &[FaceFlux<f64>],
    input: [&[f64]; 4],
    base: [&[f64]; 4],
    rho_out: &mut [f64],
    mom_x_out: &mut [f64],
    mom_y_out: &mut [f64],
    e_out: &mut [f64],
    rates: &mut [f64],
) -> f64 {
    let nx = rates.len();
    let [rho_in, mom_x_in, mom_y_in, e_in] = input.map(|c| &c[..nx]);
    let [rho_base, mom_x_base, mom_y_base, e_base] = base.map(|c| &c[..nx]);
    let (x_faces, g_lo, g_hi) = (&x_faces[..nx + 1], &g_lo[..nx], &g_hi[..nx]);
    let (rho_out, mom_x_out, mom_y_out, e_out) = (
        &mut rho_out[..nx],
        &mut mom_x_out[..nx],
        &mut mom_y_out[..nx],
        &mut e_out[..nx],
    );
    for i in 0..nx {
        let [rho, mom_x, mom_y, e] = updated(
            [rho_in[i], mom_x_in[i], mom_y_in[i], e_in[i]],
            (dt_dx, dt_dy),
            [&x_faces[i], &x_faces[i + 1]],
            [&g_lo[i], &g_hi[i]],
            BLEND.then(|| [rho_base[i], mom_x_base[i], mom_y_base[i], e_base[i]]),
        );
        rho_out[i] = rho;
        mom_x_out[i] = mom_x;
        mom_y_out[i] = mom_y;
        e_out[i] = e;
        rates[i] = measure.rate(rho, mom_x, mom_y, e);
    }
    max_of(rates)
}

crate::simd::variants! {
    /// The band loop compiled for the vector units of `variant`, chosen at
    /// run time as in the band kernel. No `mul_add` is used, so every variant
    /// gives bitwise the results of the portable one (tested).
    fn advance_band[K: FaceKernel<f64>, const BLEND: bool][K, BLEND](
        kernel: &K,
        measure: &Measure2d,
        input: &State2d,
        base: &State2d,
        j0: usize,
        step: Step2d,
        out: BandOut<'_>,
        scratch: &mut BandScratch<K::Data>,
    ) -> FaceStats = advance_band_body
}

/// Advance the rows of the band starting at interior row `j0`.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn advance_band_body<K: FaceKernel<f64>, const BLEND: bool>(
    kernel: &K,
    measure: &Measure2d,
    input: &State2d,
    base: &State2d,
    j0: usize,
    step: Step2d,
    out: BandOut<'_>,
    scratch: &mut BandScratch<K::Data>,
) -> FaceStats {
    let Step2d { dt_dx, dt_dy, .. } = step;
    let (x_step, y_step) = step.directions();
    let (nx, stride) = (input.nx, input.stride());
    let rows = out.rho.len() / stride;
    let gamma_minus_1 = measure.gamma_minus_1;
    let js0 = j0 + GHOSTS;
    let BandScratch {
        prims,
        y_data,
        x_data,
        x_faces,
        y_faces,
        rates,
    } = scratch;
    // Start: primitives of rows j0-2, j0-1, j0, the y data of row j0-1.
    load_row(input, js0 - 2, gamma_minus_1, &mut prims[0]);
    load_row(input, js0 - 1, gamma_minus_1, &mut prims[1]);
    load_row(input, js0, gamma_minus_1, &mut prims[2]);
    y_data_row(kernel, &prims[0], &prims[1], &prims[2], &mut y_data[0]);
    // Row j0 + 1, the y data of row j0 and the face j0 - 1/2.
    load_row(input, js0 + 1, gamma_minus_1, &mut prims[0]);
    let mut fallbacks = y_data_row(kernel, &prims[1], &prims[2], &prims[0], &mut y_data[1]);
    {
        let [lower, upper] = &*y_data;
        y_faces_row(kernel, lower, upper, y_step, &mut y_faces[0]);
    }
    // Slots: prims of rows j, j + 1 and a free one; y data of rows j, j + 1;
    // y faces j - 1/2 and j + 1/2.
    let (mut here, mut up, mut free) = (2usize, 0usize, 1usize);
    let (mut data_here, mut data_up) = (1usize, 0usize);
    let (mut face_lo, mut face_hi) = (0usize, 1usize);
    let mut max_rate = 0.0f64;
    for r in 0..rows {
        let js = js0 + r;
        load_row(input, js + 2, gamma_minus_1, &mut prims[free]);
        let fell_back = y_data_row(
            kernel,
            &prims[here],
            &prims[up],
            &prims[free],
            &mut y_data[data_up],
        );
        // Row j + 1 belongs to the next band (or is a ghost) except inside the band.
        if r + 1 < rows {
            fallbacks += fell_back;
        }
        {
            let (lower, upper) = (&y_data[data_here], &y_data[data_up]);
            y_faces_row(kernel, lower, upper, y_step, &mut y_faces[face_hi]);
        }
        fallbacks += x_faces_row(kernel, &prims[here], x_data, x_step, x_faces);
        let (g_lo, g_hi) = (&y_faces[face_lo], &y_faces[face_hi]);
        let k0 = js * stride + GHOSTS;
        let o0 = r * stride + GHOSTS;
        let rate = update_row::<BLEND>(
            measure,
            dt_dx,
            dt_dy,
            &x_faces[..nx + 1],
            &g_lo[..nx],
            &g_hi[..nx],
            input.cells(k0, nx),
            base.cells(k0, nx),
            &mut out.rho[o0..o0 + nx],
            &mut out.mom_x[o0..o0 + nx],
            &mut out.mom_y[o0..o0 + nx],
            &mut out.e_total[o0..o0 + nx],
            &mut rates[..nx],
        );
        max_rate = if rate > max_rate { rate } else { max_rate };
        (here, up, free) = (up, free, here);
        (data_here, data_up) = (data_up, data_here);
        (face_lo, face_hi) = (face_hi, face_lo);
    }
    FaceStats {
        max_rate,
        fallbacks,
    }
}

/// A 2D stage for the first-order flux correction
/// ([`crate::scheme::correction`]): cell `c = j nx + i`; face `j (nx + 1) + i`
/// is the x face left of cell `(i, j)`, face `(nx + 1) ny + j nx + i` the y face
/// below it.
pub(super) struct PlaneStage<'a, K> {
    pub(super) kernel: &'a K,
    pub(super) measure: &'a Measure2d,
    pub(super) input: &'a State2d,
    pub(super) base: Option<&'a State2d>,
    pub(super) out: &'a mut State2d,
    pub(super) step: Step2d,
    /// Periodic along x, along y.
    pub(super) periodic: [bool; 2],
}

impl<K: FaceKernel<f64>> PlaneStage<'_, K> {
    fn x_faces(&self) -> usize {
        (self.input.nx + 1) * self.input.ny
    }

    /// The face-frame state of stored cell `(is, js)`, normal along x or y.
    fn state(&self, is: usize, js: usize, along_x: bool) -> FaceState<f64> {
        let s = self.input;
        let k = js * s.stride() + is;
        let w = primitive(
            self.measure.gamma_minus_1,
            s.rho[k],
            s.mom_x[k],
            s.mom_y[k],
            s.e_total[k],
        );
        in_frame(w, along_x)
    }

    /// The flux through the face between stored cell `(is, js)` and the next
    /// one along x (`along_x`) or y, first order or as the stage has it.
    fn flux(&self, (is, js): (usize, usize), along_x: bool, first_order: bool) -> FaceFlux<f64> {
        let step = |d: isize| match along_x {
            true => (is.wrapping_add_signed(d), js),
            false => (is, js.wrapping_add_signed(d)),
        };
        let stencil = |d: isize| {
            let at = |e: isize| {
                let (a, b) = step(d + e);
                self.state(a, b, along_x)
            };
            Stencil::three(at(-1), at(0), at(1))
        };
        let (left, right) = (stencil(0), stencil(1));
        let k = self.kernel;
        let (x_step, y_step) = self.step.directions();
        let step = if along_x { x_step } else { y_step };
        match first_order {
            true => k.face(
                &k.cell_first_order(&left),
                &k.cell_first_order(&right),
                step,
            ),
            false => k.face(&k.cell(&left).0, &k.cell(&right).0, step),
        }
    }
}

impl<K: FaceKernel<f64>> CorrectableStage for PlaneStage<'_, K> {
    fn cell_count(&self) -> usize {
        self.input.nx * self.input.ny
    }

    fn face_count(&self) -> usize {
        self.x_faces() + self.input.nx * (self.input.ny + 1)
    }

    fn admissible(&self, cell: usize) -> bool {
        let (i, j) = (cell % self.input.nx, cell / self.input.nx);
        let (o, k) = (&self.out, self.out.index(i, j));
        self.measure
            .rate(o.rho[k], o.mom_x[k], o.mom_y[k], o.e_total[k])
            < f64::INFINITY
    }

    fn faces(&self, cell: usize, out: &mut Vec<usize>) {
        let (nx, ny) = (self.input.nx, self.input.ny);
        let (i, j) = (cell % nx, cell / nx);
        for fi in [i, i + 1] {
            out.push(j * (nx + 1) + fi);
            if self.periodic[0] && (fi == 0 || fi == nx) {
                out.push(j * (nx + 1) + nx - fi);
            }
        }
        for fj in [j, j + 1] {
            out.push(self.x_faces() + fj * nx + i);
            if self.periodic[1] && (fj == 0 || fj == ny) {
                out.push(self.x_faces() + (ny - fj) * nx + i);
            }
        }
    }

    fn cells(&self, face: usize, out: &mut Vec<usize>) {
        let (nx, ny) = (self.input.nx, self.input.ny);
        if face < self.x_faces() {
            let (fi, j) = (face % (nx + 1), face / (nx + 1));
            out.extend((fi >= 1).then(|| j * nx + fi - 1));
            out.extend((fi < nx).then(|| j * nx + fi));
        } else {
            let y = face - self.x_faces();
            let (i, fj) = (y % nx, y / nx);
            out.extend((fj >= 1).then(|| (fj - 1) * nx + i));
            out.extend((fj < ny).then(|| fj * nx + i));
        }
    }

    fn recompute(&mut self, cell: usize, first_order: &[bool]) {
        let (nx, x_faces) = (self.input.nx, self.x_faces());
        let (i, j) = (cell % nx, cell / nx);
        let (is, js) = (i + GHOSTS, j + GHOSTS);
        let x_face = |fi: usize| first_order[j * (nx + 1) + fi];
        let y_face = |fj: usize| first_order[x_faces + fj * nx + i];
        let f_lo = self.flux((is - 1, js), true, x_face(i));
        let f_hi = self.flux((is, js), true, x_face(i + 1));
        let g_lo = self.flux((is, js - 1), false, y_face(j));
        let g_hi = self.flux((is, js), false, y_face(j + 1));
        let Step2d { dt_dx, dt_dy, .. } = self.step;
        let k = self.input.index(i, j);
        let at = |s: &State2d| [s.rho[k], s.mom_x[k], s.mom_y[k], s.e_total[k]];
        let new = updated(
            at(self.input),
            (dt_dx, dt_dy),
            [&f_lo, &f_hi],
            [&g_lo, &g_hi],
            self.base.map(at),
        );
        let o = &mut *self.out;
        [o.rho[k], o.mom_x[k], o.mom_y[k], o.e_total[k]] = new;
    }

    fn floor(&mut self, cell: usize) -> bool {
        let (i, j) = (cell % self.input.nx, cell / self.input.nx);
        let k = self.out.index(i, j);
        let o = &mut *self.out;
        let [_, u, v, _, _] = primitive(
            self.measure.gamma_minus_1,
            o.rho[k],
            o.mom_x[k],
            o.mom_y[k],
            o.e_total[k],
        );
        let kinetic = 0.5 * (o.mom_x[k] * u + o.mom_y[k] * v);
        match correction::round_off_floor(o.rho[k], kinetic, o.e_total[k]) {
            Some(e_total) => o.e_total[k] = e_total,
            None => return false,
        }
        self.admissible(cell)
    }
}

/// After a stage of [`FaceUpdate::advance`] with a cell that is not
/// admissible: the first-order flux correction of `out` in place
/// ([`crate::scheme::correction`]), or `None` if even first order fails.
#[allow(clippy::too_many_arguments)]
pub fn correct<K: FaceKernel<f64>>(
    kernel: &K,
    measure: &Measure2d,
    input: &State2d,
    base: Option<&State2d>,
    out: &mut State2d,
    step: Step2d,
    boundaries: &Boundaries2d,
) -> Option<Correction> {
    let mut stage = PlaneStage {
        kernel,
        measure,
        input,
        base,
        out,
        step,
        periodic: [
            matches!(boundaries.left, Side::Periodic),
            matches!(boundaries.bottom, Side::Periodic),
        ],
    };
    correction::correct(&mut stage)
}
