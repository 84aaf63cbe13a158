//! Uniform 1D cell-centred grid and the conservative state on it.
//!
//! Cells `i = 0..n` cover `[x_min, x_max]` with width `dx = (x_max - x_min)/n`;
//! cell `i` is centred at `x_min + (i + 1/2) dx`. The state arrays carry
//! [`GHOSTS`] ghost cells on each side (three: the face fluxes of a cell's
//! neighbour with WENO5's five-cell stencil reach three cells out), so cell `i`
//! is stored at `i + GHOSTS`.

use ndarray::Array1;

use crate::gas::{Conserved, Gas, Primitive};

/// Ghost cells on each side of the domain.
pub const GHOSTS: usize = 3;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    pub n: usize,
    pub x_min: f64,
    pub x_max: f64,
    pub dx: f64,
}

impl Grid {
    /// Needs `n >= 1` and `x_max > x_min` (validated by the caller).
    pub fn new(n: usize, x_min: f64, x_max: f64) -> Self {
        Self {
            n,
            x_min,
            x_max,
            dx: (x_max - x_min) / n as f64,
        }
    }

    /// Centre of cell `i`.
    #[inline]
    pub fn x(&self, i: usize) -> f64 {
        self.x_min + (i as f64 + 0.5) * self.dx
    }

    pub fn centres(&self) -> Vec<f64> {
        (0..self.n).map(|i| self.x(i)).collect()
    }
}

/// Conservative state in structure-of-arrays form, ghost cells included.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    pub rho: Array1<f64>,
    pub mom: Array1<f64>,
    pub e_total: Array1<f64>,
}

impl State {
    /// A state of `n` cells (plus ghosts), all zero.
    pub fn zeros(n: usize) -> Self {
        let len = n + 2 * GHOSTS;
        Self {
            rho: Array1::zeros(len),
            mom: Array1::zeros(len),
            e_total: Array1::zeros(len),
        }
    }

    /// Number of interior cells.
    pub fn n(&self) -> usize {
        self.rho.len() - 2 * GHOSTS
    }

    pub fn from_primitive(gas: Gas, cells: &[Primitive]) -> Self {
        let mut s = Self::zeros(cells.len());
        for (i, w) in cells.iter().enumerate() {
            s.set(i, gas.conserved(w));
        }
        s
    }

    /// Interior cell `i` (0-based, ghosts excluded).
    #[inline]
    pub fn get(&self, i: usize) -> Conserved {
        let k = i + GHOSTS;
        Conserved::new(self.rho[k], self.mom[k], self.e_total[k])
    }

    #[inline]
    pub fn set(&mut self, i: usize, c: Conserved) {
        let k = i + GHOSTS;
        self.rho[k] = c.rho;
        self.mom[k] = c.mom;
        self.e_total[k] = c.e_total;
    }

    pub fn primitive(&self, gas: Gas, i: usize) -> Primitive {
        gas.primitive(&self.get(i))
    }

    pub fn primitives(&self, gas: Gas) -> Vec<Primitive> {
        (0..self.n()).map(|i| self.primitive(gas, i)).collect()
    }

    /// Totals of mass, momentum and energy over the interior, `sum U_i dx`.
    /// Summed in cell order (reproducible), with Neumaier compensation so that
    /// conservation can be checked to round-off of the update, not of the sum.
    pub fn totals(&self, dx: f64) -> Conserved {
        let n = self.n();
        let sum = |a: &Array1<f64>| compensated_sum(a.iter().skip(GHOSTS).take(n).copied()) * dx;
        Conserved::new(sum(&self.rho), sum(&self.mom), sum(&self.e_total))
    }
}

/// Kahan's compensated sum (Kahan, Comm. ACM 8, 1965), branch-free: the
/// running sum and the low-order part lost from it, error about
/// `2 eps sum |v|` whatever the count. The time series' totals (one pass
/// over the cells per row, several sums at once); [`compensated_sum`] is the
/// more robust (and slower) Neumaier form for single totals.
#[derive(Debug, Clone, Copy, Default)]
pub struct Kahan {
    sum: f64,
    lost: f64,
}

impl Kahan {
    #[inline]
    pub fn add(&mut self, v: f64) {
        let y = v - self.lost;
        let t = self.sum + y;
        self.lost = (t - self.sum) - y;
        self.sum = t;
    }

    pub fn value(self) -> f64 {
        self.sum
    }
}

/// Neumaier's compensated sum (Neumaier, ZAMM 54, 1974).
pub fn compensated_sum(values: impl Iterator<Item = f64>) -> f64 {
    let (mut sum, mut c) = (0.0f64, 0.0f64);
    for v in values {
        let t = sum + v;
        if sum.abs() >= v.abs() {
            c += (sum - t) + v;
        } else {
            c += (v - t) + sum;
        }
        sum = t;
    }
    sum + c
}
