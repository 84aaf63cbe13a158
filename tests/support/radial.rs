//! A fine 1D reference for radially symmetric flow: the cylindrical explosion
//! (Toro, *Riemann Solvers*, 3rd ed., sec. 17.1) solved in the radius alone.
//!
//! With `alpha = 0, 1, 2` for planar, cylindrical and spherical symmetry, the
//! radially symmetric Euler equations are `U_t + F(U)_r = -(alpha / r) G(U)`,
//! `G = (rho u, rho u^2, u (E + p))` (the geometric source term with which
//! Toro sec. 17.1 computes the 1D reference of the explosion). Multiplied by `r^alpha`
//! they read
//!
//! ```text
//! (r^alpha U)_t + (r^alpha F(U))_r = (0, alpha r^(alpha-1) p, 0)
//! ```
//!
//! and this form is what is discretised: cells `[r_{i-1/2}, r_{i+1/2}]` of width
//! `dr` on `[0, r_max]`, face areas `A = r^alpha`, volumes
//! `V_i = (r_{i+1/2}^(alpha+1) - r_{i-1/2}^(alpha+1)) / (alpha + 1)`, and
//!
//! ```text
//! dU_i/dt = -(A_{i+1/2} F_{i+1/2} - A_{i-1/2} F_{i-1/2}) / V_i + (0, p_i (A_{i+1/2} - A_{i-1/2}) / V_i, 0).
//! ```
//!
//! The momentum source is written with the same face areas as the pressure
//! flux, so a gas at rest at uniform pressure stays at rest to round-off, and
//! the face at `r = 0` has zero area (no flux, no singular `1/r`).
//!
//! Second order: MUSCL reconstruction of the primitive variables with van Leer's
//! limiter ([`kfvs::scheme::limiter`]), the HLLC flux ([`Hllc`]) or the
//! exact-solver Godunov flux ([`Godunov`]) on the faces
//! ([`RadialFlux`]), Heun's two-stage SSP Runge-Kutta in
//! time (Shu & Osher 1988), `dt = CFL dr / max(|u| + c)`. Mirror ghosts at
//! `r = 0` (the axis is a wall for the radial velocity), copies of the last
//! cell at `r_max` (transmissive: put `r_max` beyond the fastest wave).
//! Limits: no vacuum; second order only where the solution is smooth (the
//! reference is first order at the shock and contact like any capturing
//! scheme, so it has to be much finer than what it judges).

use kfvs::error::{KfvsError, Result};
use kfvs::flux::{flux_1d, Godunov, Hllc, InterfaceFlux};
use kfvs::gas::{Conserved, Gas, Primitive};
use kfvs::scheme::limiter::{Limiter, VanLeer};

/// The symmetry of the flow: the power `alpha` of `r` in the face area.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Geometry {
    /// `alpha = 0`: a 1D tube with a wall at `r = 0` (checks the scheme against
    /// the exact Riemann solver).
    Planar,
    /// `alpha = 1`: flow symmetric about an axis (the 2D explosion).
    Cylindrical,
    /// `alpha = 2`: flow symmetric about a point.
    Spherical,
}

impl Geometry {
    pub fn alpha(self) -> i32 {
        match self {
            Geometry::Planar => 0,
            Geometry::Cylindrical => 1,
            Geometry::Spherical => 2,
        }
    }
}

/// The face flux of the radial scheme.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RadialFlux {
    /// [`Hllc`]: the default, several times cheaper than the exact solver.
    Hllc,
    /// [`Godunov`], the exact Riemann solver on each face.
    Exact,
}

/// Numerical parameters of a radial reference run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RadialParams {
    pub geometry: Geometry,
    pub r_max: f64,
    pub cells: usize,
    pub t_end: f64,
    /// Against `|u| + c`; 0.45 keeps Heun + MUSCL positive on the explosion.
    pub cfl: f64,
    pub flux: RadialFlux,
}

/// The solution of a radial run at its end time.
#[derive(Debug, Clone, PartialEq)]
pub struct RadialSolution {
    pub dr: f64,
    pub t: f64,
    pub steps: usize,
    /// Cell values, cell `i` centred at `(i + 1/2) dr`.
    pub cells: Vec<Primitive>,
}

impl RadialSolution {
    /// Centre of cell `i`.
    pub fn r(&self, i: usize) -> f64 {
        (i as f64 + 0.5) * self.dr
    }

    /// The solution at radius `r >= 0`, linear between cell centres, the end
    /// cells' values beyond the first and last centres.
    pub fn at(&self, r: f64) -> Primitive {
        let n = self.cells.len();
        let s = r / self.dr - 0.5;
        if s <= 0.0 {
            return self.cells[0];
        }
        let i = s.floor() as usize;
        if i + 1 >= n {
            return self.cells[n - 1];
        }
        let w = s - i as f64;
        let (a, b) = (self.cells[i], self.cells[i + 1]);
        Primitive::new(
            a.rho + w * (b.rho - a.rho),
            a.u + w * (b.u - a.u),
            a.p + w * (b.p - a.p),
        )
    }
}

/// Ghost cells on each side (MUSCL needs two).
const GHOSTS: usize = 2;

/// Geometry of the cells: face areas and volumes.
struct Cells {
    /// `A_{i-1/2}` for `i = 0..=n`.
    area: Vec<f64>,
    /// `V_i`.
    volume: Vec<f64>,
}

impl Cells {
    fn new(geometry: Geometry, n: usize, dr: f64) -> Self {
        let alpha = geometry.alpha();
        let r_face = |i: usize| i as f64 * dr;
        let area = (0..=n).map(|i| r_face(i).powi(alpha)).collect();
        let volume = (0..n)
            .map(|i| {
                (r_face(i + 1).powi(alpha + 1) - r_face(i).powi(alpha + 1)) / (alpha + 1) as f64
            })
            .collect();
        Self { area, volume }
    }
}

/// Run the radial Euler equations from `initial(r)` (point values at the
/// cell centres) until `params.t_end`. Errors: bad parameters, an
/// inadmissible initial state, or a state that turns inadmissible.
pub fn solve_radial(
    gas: Gas,
    params: &RadialParams,
    initial: impl Fn(f64) -> Primitive,
) -> Result<RadialSolution> {
    match params.flux {
        RadialFlux::Hllc => solve_with(gas, params, initial, Hllc::new(gas)),
        RadialFlux::Exact => solve_with(gas, params, initial, Godunov::new(gas)),
    }
}

/// [`solve_radial`] with the face flux `flux`, monomorphized.
fn solve_with<F: InterfaceFlux>(
    gas: Gas,
    params: &RadialParams,
    initial: impl Fn(f64) -> Primitive,
    flux: F,
) -> Result<RadialSolution> {
    let p = params;
    if p.cells < 2 {
        return Err(KfvsError::invalid("radial cells", p.cells, ">= 2"));
    }
    if !(p.r_max > 0.0 && p.r_max.is_finite()) {
        return Err(KfvsError::invalid(
            "radial r_max",
            p.r_max,
            "a finite number > 0",
        ));
    }
    if !(p.cfl > 0.0 && p.cfl <= 1.0) {
        return Err(KfvsError::invalid("radial cfl", p.cfl, "0 < cfl <= 1"));
    }
    if !(p.t_end >= 0.0 && p.t_end.is_finite()) {
        return Err(KfvsError::invalid(
            "radial t_end",
            p.t_end,
            ">= 0 and finite",
        ));
    }
    if !(gas.gamma > 1.0 && gas.gamma.is_finite()) {
        return Err(KfvsError::invalid("gamma", gas.gamma, "> 1"));
    }
    let n = p.cells;
    let dr = p.r_max / n as f64;
    let geometry = Cells::new(p.geometry, n, dr);
    let mut u: Vec<Conserved> = (0..n)
        .map(|i| gas.conserved(&initial((i as f64 + 0.5) * dr)))
        .collect();
    if let Some(i) = first_bad(gas, &u) {
        return Err(KfvsError::invalid(
            "radial initial state",
            format!("{:?} at cell {i}", gas.primitive(&u[i])),
            "finite with rho > 0 and p > 0",
        ));
    }
    let mut work = Work::new(n);
    let mut stage = u.clone();
    let (mut t, mut steps) = (0.0f64, 0usize);
    while t < p.t_end {
        let speed = u
            .iter()
            .map(|c| {
                let w = gas.primitive(c);
                w.u.abs() + gas.sound_speed(&w)
            })
            .fold(0.0f64, f64::max);
        let mut dt = p.cfl * dr / speed;
        let last = t + dt >= p.t_end;
        if last {
            dt = p.t_end - t;
        }
        // Heun: U1 = U + dt L(U); U^{n+1} = (U + U1 + dt L(U1)) / 2.
        work.rate(gas, &geometry, &u, &flux);
        for (s, (c, l)) in stage.iter_mut().zip(u.iter().zip(&work.rate)) {
            *s = axpy(*c, dt, *l);
        }
        check(gas, &stage, t + dt)?;
        work.rate(gas, &geometry, &stage, &flux);
        for (c, (s, l)) in u.iter_mut().zip(stage.iter().zip(&work.rate)) {
            let s1 = axpy(*s, dt, *l);
            *c = Conserved::new(
                0.5 * (c.rho + s1.rho),
                0.5 * (c.mom + s1.mom),
                0.5 * (c.e_total + s1.e_total),
            );
        }
        check(gas, &u, t + dt)?;
        t = if last { p.t_end } else { t + dt };
        steps += 1;
    }
    Ok(RadialSolution {
        dr,
        t,
        steps,
        cells: u.iter().map(|c| gas.primitive(c)).collect(),
    })
}

fn axpy(c: Conserved, dt: f64, l: Conserved) -> Conserved {
    Conserved::new(
        c.rho + dt * l.rho,
        c.mom + dt * l.mom,
        c.e_total + dt * l.e_total,
    )
}

fn first_bad(gas: Gas, u: &[Conserved]) -> Option<usize> {
    u.iter().position(|c| !gas.primitive(c).is_admissible())
}

fn check(gas: Gas, u: &[Conserved], t: f64) -> Result<()> {
    match first_bad(gas, u) {
        None => Ok(()),
        Some(i) => Err(KfvsError::invalid(
            "radial reference run",
            format!("{:?} at cell {i}, t = {t:.6e}", gas.primitive(&u[i])),
            "an admissible state (lower the CFL number or refine)",
        )),
    }
}

/// Buffers of one evaluation of the semi-discrete right-hand side.
struct Work {
    /// Primitive cells with ghosts.
    w: Vec<Primitive>,
    /// Limited slopes of the primitive variables (same indexing as `w`).
    slope: Vec<Primitive>,
    /// Face fluxes `F_{i-1/2}`, `i = 0..=n`.
    flux: Vec<Conserved>,
    rate: Vec<Conserved>,
}

impl Work {
    fn new(n: usize) -> Self {
        Self {
            w: vec![Primitive::default(); n + 2 * GHOSTS],
            slope: vec![Primitive::default(); n + 2 * GHOSTS],
            flux: vec![Conserved::default(); n + 1],
            rate: vec![Conserved::default(); n],
        }
    }

    /// `rate = L(u)`, the right-hand side of the module's semi-discrete form.
    fn rate<F: InterfaceFlux>(&mut self, gas: Gas, cells: &Cells, u: &[Conserved], flux: &F) {
        let n = u.len();
        let g = GHOSTS;
        for (w, c) in self.w[g..g + n].iter_mut().zip(u) {
            *w = gas.primitive(c);
        }
        // Axis: mirror images; outer end: copies.
        for d in 1..=g {
            self.w[g - d] = self.w[g + d - 1].mirrored();
            self.w[g + n - 1 + d] = self.w[g + n - 1];
        }
        for k in 1..n + 2 * g - 1 {
            let (a, b, c) = (self.w[k - 1], self.w[k], self.w[k + 1]);
            self.slope[k] = Primitive::new(
                VanLeer::slope(b.rho - a.rho, c.rho - b.rho),
                VanLeer::slope(b.u - a.u, c.u - b.u),
                VanLeer::slope(b.p - a.p, c.p - b.p),
            );
        }
        // Face i - 1/2 lies between stored cells k = g + i - 1 and k + 1.
        for i in 0..=n {
            let k = g + i - 1;
            let (wl, sl) = (self.w[k], self.slope[k]);
            let (wr, sr) = (self.w[k + 1], self.slope[k + 1]);
            let left = Primitive::new(wl.rho + 0.5 * sl.rho, wl.u + 0.5 * sl.u, wl.p + 0.5 * sl.p);
            let right = Primitive::new(wr.rho - 0.5 * sr.rho, wr.u - 0.5 * sr.u, wr.p - 0.5 * sr.p);
            self.flux[i] = flux_1d(flux, &left, &right);
        }
        for i in 0..n {
            let (a_l, a_r) = (cells.area[i], cells.area[i + 1]);
            let (f_l, f_r) = (self.flux[i], self.flux[i + 1]);
            let inv_v = 1.0 / cells.volume[i];
            let p = self.w[g + i].p;
            self.rate[i] = Conserved::new(
                -(a_r * f_r.rho - a_l * f_l.rho) * inv_v,
                (-(a_r * f_r.mom - a_l * f_l.mom) + p * (a_r - a_l)) * inv_v,
                -(a_r * f_r.e_total - a_l * f_l.e_total) * inv_v,
            );
        }
    }
}
