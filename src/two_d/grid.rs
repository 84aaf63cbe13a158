//! Uniform 2D cell-centred grid and the conservative state on it.
//!
//! Cells `(i, j)`, `i = 0..nx`, `j = 0..ny`, cover `[x_min, x_max] x [y_min, y_max]`
//! with widths `dx`, `dy`; cell `(i, j)` is centred at
//! `(x_min + (i + 1/2) dx, y_min + (j + 1/2) dy)`. The state is four flat
//! arrays (structure of arrays) of `(nx + 4) x (ny + 4)` values, row-major
//! (x fastest), [`GHOSTS`] ghost layers on every side: cell `(i, j)` is stored
//! at `(j + GHOSTS) * stride + i + GHOSTS`, `stride = nx + 4`. A row is
//! contiguous, so the x faces of a row are a 1D lane; the y faces of a tile
//! of a row read three rows at the same columns.

use rayon::prelude::*;

use crate::gas::Gas;

/// Ghost layers on every side: two, the three-cell stencils of orders 1
/// and 2 and one more for the faces of the neighbour cells (1D has three,
/// [`crate::grid::GHOSTS`], for WENO5; 2D runs orders 1 and 2 only).
pub const GHOSTS: usize = 2;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid2d {
    pub nx: usize,
    pub ny: usize,
    pub x_min: f64,
    pub x_max: f64,
    pub y_min: f64,
    pub y_max: f64,
    pub dx: f64,
    pub dy: f64,
}

impl Grid2d {
    /// Needs `nx, ny >= 1` and non-empty ranges (validated by the caller).
    pub fn new(nx: usize, ny: usize, x: [f64; 2], y: [f64; 2]) -> Self {
        Self {
            nx,
            ny,
            x_min: x[0],
            x_max: x[1],
            y_min: y[0],
            y_max: y[1],
            dx: (x[1] - x[0]) / nx as f64,
            dy: (y[1] - y[0]) / ny as f64,
        }
    }

    /// Centre of column `i`.
    #[inline]
    pub fn x(&self, i: usize) -> f64 {
        self.x_min + (i as f64 + 0.5) * self.dx
    }

    /// Centre of row `j`.
    #[inline]
    pub fn y(&self, j: usize) -> f64 {
        self.y_min + (j as f64 + 0.5) * self.dy
    }
}

/// Primitive 2D state `(rho, u, v, p)`, `u` along x and `v` along y.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Primitive2d {
    pub rho: f64,
    pub u: f64,
    pub v: f64,
    pub p: f64,
}

impl Primitive2d {
    pub const fn new(rho: f64, u: f64, v: f64, p: f64) -> Self {
        Self { rho, u, v, p }
    }
}

/// Conservative 2D state `(rho, m_x, m_y, E)`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Conserved2d {
    pub rho: f64,
    pub mom_x: f64,
    pub mom_y: f64,
    pub e_total: f64,
}

impl Conserved2d {
    /// `E = p / (gamma - 1) + rho u^2 / 2 + rho v^2 / 2`, each term rounded as
    /// in [`Gas::conserved`], so that a state with `v = 0` (or `u = 0`) has the
    /// 1D energy bit for bit.
    pub fn of(gas: Gas, w: &Primitive2d) -> Self {
        let kinetic_x = 0.5 * w.rho * w.u * w.u;
        let kinetic_y = 0.5 * w.rho * w.v * w.v;
        Self {
            rho: w.rho,
            mom_x: w.rho * w.u,
            mom_y: w.rho * w.v,
            e_total: w.p / (gas.gamma - 1.0) + (kinetic_x + kinetic_y),
        }
    }

    /// `p = (gamma - 1)(E - (m_x u + m_y v)/2)`, written as the kernel does
    /// ([`primitive`]).
    pub fn primitive(&self, gas: Gas) -> Primitive2d {
        let c = self;
        let [rho, u, v, p, _] = primitive(gas.gamma - 1.0, c.rho, c.mom_x, c.mom_y, c.e_total);
        Primitive2d { rho, u, v, p }
    }
}

/// `(rho, u, v, p, T)` of a stored state, `p = (gamma-1)(E - (m_x u + m_y v)/2)`
/// and `T = p / rho` as `p * (1/rho)`: the operations of
/// [`Conserved2d::primitive`], of every 2D kernel and of the 2D particle step.
#[inline(always)]
pub(crate) fn primitive(
    gamma_minus_1: f64,
    rho: f64,
    mom_x: f64,
    mom_y: f64,
    e_total: f64,
) -> [f64; 5] {
    let inv_rho = 1.0 / rho;
    let u = mom_x * inv_rho;
    let v = mom_y * inv_rho;
    let p = gamma_minus_1 * (e_total - 0.5 * (mom_x * u + mom_y * v));
    [rho, u, v, p, p * inv_rho]
}

/// Conservative state in structure of arrays, ghost layers included.
#[derive(Debug, Clone, PartialEq)]
pub struct State2d {
    pub nx: usize,
    pub ny: usize,
    pub rho: Vec<f64>,
    pub mom_x: Vec<f64>,
    pub mom_y: Vec<f64>,
    pub e_total: Vec<f64>,
}

/// Rows of one band of a [`State2d`] (full stored width), see
/// [`State2d::map_bands`].
pub(super) struct BandOut<'a> {
    pub(super) rho: &'a mut [f64],
    pub(super) mom_x: &'a mut [f64],
    pub(super) mom_y: &'a mut [f64],
    pub(super) e_total: &'a mut [f64],
}

/// Bytes the state of one cell takes (four `f64`); a run holds two states.
pub const BYTES_PER_CELL_STATE: usize = 4 * std::mem::size_of::<f64>();

impl State2d {
    pub fn zeros(nx: usize, ny: usize) -> Self {
        let len = (nx + 2 * GHOSTS) * (ny + 2 * GHOSTS);
        Self {
            nx,
            ny,
            rho: vec![0.0; len],
            mom_x: vec![0.0; len],
            mom_y: vec![0.0; len],
            e_total: vec![0.0; len],
        }
    }

    /// Values per stored row.
    #[inline]
    pub fn stride(&self) -> usize {
        self.nx + 2 * GHOSTS
    }

    /// Stored index of interior cell `(i, j)`.
    #[inline]
    pub fn index(&self, i: usize, j: usize) -> usize {
        (j + GHOSTS) * self.stride() + i + GHOSTS
    }

    /// The conservative values of `n` consecutive stored cells from `k0`.
    #[inline(always)]
    pub(super) fn cells(&self, k0: usize, n: usize) -> [&[f64]; 4] {
        [
            &self.rho[k0..k0 + n],
            &self.mom_x[k0..k0 + n],
            &self.mom_y[k0..k0 + n],
            &self.e_total[k0..k0 + n],
        ]
    }

    /// `f(b, &mut per_band[b], rows)` for every band `b` of `band` interior
    /// rows (the last may have fewer), `rows` the band's rows of this state,
    /// the results reduced by `merge` from `empty`: as rayon tasks in the
    /// current pool with `parallel`, else in order. `merge` must be exact (a
    /// max, an integer sum), so that both give the same bits.
    pub(super) fn map_bands<T: Send, R: Copy + Send + Sync>(
        &mut self,
        band: usize,
        per_band: &mut [T],
        parallel: bool,
        (empty, merge): (R, impl Fn(R, R) -> R + Sync + Send),
        f: impl Fn(usize, &mut T, BandOut<'_>) -> R + Sync + Send,
    ) -> R {
        let (ny, stride) = (self.ny, self.stride());
        let interior = GHOSTS * stride..(GHOSTS + ny) * stride;
        let chunk = band * stride;
        let rho = &mut self.rho[interior.clone()];
        let mom_x = &mut self.mom_x[interior.clone()];
        let mom_y = &mut self.mom_y[interior.clone()];
        let e_total = &mut self.e_total[interior];
        let run = |(b, (t, (((rho, mom_x), mom_y), e_total))): (usize, (&mut T, _))| {
            let out = BandOut {
                rho,
                mom_x,
                mom_y,
                e_total,
            };
            f(b, t, out)
        };
        // The same chain with rayon's iterators or the standard ones.
        macro_rules! bands {
            ($iter:ident, $chunks:ident) => {
                per_band
                    .$iter()
                    .zip(
                        rho.$chunks(chunk)
                            .zip(mom_x.$chunks(chunk))
                            .zip(mom_y.$chunks(chunk))
                            .zip(e_total.$chunks(chunk)),
                    )
                    .enumerate()
                    .map(run)
            };
        }
        if parallel {
            bands!(par_iter_mut, par_chunks_mut).reduce(|| empty, &merge)
        } else {
            bands!(iter_mut, chunks_mut).fold(empty, &merge)
        }
    }

    /// The state with cell `(i, j)` set to `f(x, y)`.
    pub fn from_fn(gas: Gas, grid: &Grid2d, f: impl Fn(f64, f64) -> Primitive2d) -> Self {
        let mut s = Self::zeros(grid.nx, grid.ny);
        for j in 0..grid.ny {
            for i in 0..grid.nx {
                s.set(i, j, Conserved2d::of(gas, &f(grid.x(i), grid.y(j))));
            }
        }
        s
    }

    #[inline]
    pub fn get(&self, i: usize, j: usize) -> Conserved2d {
        self.get_stored(self.index(i, j))
    }

    #[inline]
    pub fn get_stored(&self, k: usize) -> Conserved2d {
        Conserved2d {
            rho: self.rho[k],
            mom_x: self.mom_x[k],
            mom_y: self.mom_y[k],
            e_total: self.e_total[k],
        }
    }

    #[inline]
    pub fn set(&mut self, i: usize, j: usize, c: Conserved2d) {
        let k = self.index(i, j);
        self.set_stored(k, c);
    }

    #[inline]
    pub fn set_stored(&mut self, k: usize, c: Conserved2d) {
        self.rho[k] = c.rho;
        self.mom_x[k] = c.mom_x;
        self.mom_y[k] = c.mom_y;
        self.e_total[k] = c.e_total;
    }

    /// Totals `sum U dx dy` over the interior, in cell order with Neumaier
    /// compensation (reproducible, and exact enough to see the update's round-off).
    pub fn totals(&self, dx: f64, dy: f64) -> Conserved2d {
        let sum = |a: &[f64]| {
            let cells = (0..self.ny)
                .flat_map(move |j| (0..self.nx).map(move |i| (i, j)))
                .map(|(i, j)| a[self.index(i, j)]);
            crate::grid::compensated_sum(cells) * dx * dy
        };
        Conserved2d {
            rho: sum(&self.rho),
            mom_x: sum(&self.mom_x),
            mom_y: sum(&self.mom_y),
            e_total: sum(&self.e_total),
        }
    }
}
