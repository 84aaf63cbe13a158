//! Ideal gas law and the two ways of writing a 1D Euler state.
//!
//! Conservative `U = (rho, m, E)` and primitive `W = (rho, u, p)`, related by
//! `u = m / rho`, `p = (gamma - 1) (E - rho u^2 / 2)` (Toro, *Riemann Solvers and
//! Numerical Methods for Fluid Dynamics*, 3rd ed., eq. 3.3 and 1.13 for the
//! ideal gas). Temperature is measured in units of the gas constant: `T = p / rho`,
//! so the sound speed is `c = sqrt(gamma T)`.

/// An ideal (calorically perfect) gas with ratio of specific heats `gamma`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gas {
    pub gamma: f64,
}

impl Gas {
    pub const fn new(gamma: f64) -> Self {
        Self { gamma }
    }

    /// Sound speed `c = sqrt(gamma p / rho)`.
    #[inline]
    pub fn sound_speed(&self, w: &Primitive) -> f64 {
        (self.gamma * w.p / w.rho).sqrt()
    }

    /// Conservative state of a primitive one.
    #[inline]
    pub fn conserved(&self, w: &Primitive) -> Conserved {
        Conserved {
            rho: w.rho,
            mom: w.rho * w.u,
            e_total: w.p / (self.gamma - 1.0) + 0.5 * w.rho * w.u * w.u,
        }
    }

    /// Primitive state of a conservative one. No admissibility check: a state
    /// with `rho <= 0` gives non-finite or negative values, which callers test.
    #[inline]
    pub fn primitive(&self, c: &Conserved) -> Primitive {
        let u = c.mom / c.rho;
        Primitive {
            rho: c.rho,
            u,
            p: (self.gamma - 1.0) * (c.e_total - 0.5 * c.mom * u),
        }
    }

    /// Exact physical flux `F(U) = (m, m u + p, u (E + p))`.
    #[inline]
    pub fn flux(&self, w: &Primitive) -> Conserved {
        let e_total = w.p / (self.gamma - 1.0) + 0.5 * w.rho * w.u * w.u;
        Conserved {
            rho: w.rho * w.u,
            mom: w.rho * w.u * w.u + w.p,
            e_total: w.u * (e_total + w.p),
        }
    }
}

/// Primitive state `(rho, u, p)`.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Primitive {
    pub rho: f64,
    pub u: f64,
    pub p: f64,
}

impl Primitive {
    pub const fn new(rho: f64, u: f64, p: f64) -> Self {
        Self { rho, u, p }
    }

    /// Temperature in units of the gas constant, `T = p / rho` (0 for exact
    /// vacuum, `rho = p = 0`, which particle cells can reach).
    #[inline]
    pub fn temperature(&self) -> f64 {
        if self.rho == 0.0 && self.p == 0.0 {
            0.0
        } else {
            self.p / self.rho
        }
    }

    /// The same state seen in a mirror (`x -> -x`): the velocity flips.
    #[inline]
    pub fn mirrored(&self) -> Self {
        Self {
            u: -self.u,
            ..*self
        }
    }

    /// Admissible for the Euler equations: finite, `rho > 0` and `p > 0`.
    #[inline]
    pub fn is_admissible(&self) -> bool {
        self.rho > 0.0
            && self.p > 0.0
            && self.u.is_finite()
            && self.rho.is_finite()
            && self.p.is_finite()
    }
}

/// Conservative state `(rho, m, E)`, also used for fluxes of the three
/// conserved quantities (mass, momentum, energy).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Conserved {
    pub rho: f64,
    pub mom: f64,
    pub e_total: f64,
}

impl Conserved {
    pub const fn new(rho: f64, mom: f64, e_total: f64) -> Self {
        Self { rho, mom, e_total }
    }

    /// The largest component-wise absolute difference.
    pub fn max_abs_diff(&self, o: &Self) -> f64 {
        (self.rho - o.rho)
            .abs()
            .max((self.mom - o.mom).abs())
            .max((self.e_total - o.e_total).abs())
    }
}

impl std::ops::Add for Conserved {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self::new(self.rho + o.rho, self.mom + o.mom, self.e_total + o.e_total)
    }
}

impl std::ops::Sub for Conserved {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Self::new(self.rho - o.rho, self.mom - o.mom, self.e_total - o.e_total)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed_case_conservative_and_primitive_agree() {
        // KINETIC.md: (rho, m, E) = (2, 0, 2) | (1, 0, 0.5) at gamma = 3 is
        // (rho, u, p) = (2, 0, 4) | (1, 0, 1).
        let gas = Gas::new(3.0);
        let l = gas.primitive(&Conserved::new(2.0, 0.0, 2.0));
        let r = gas.primitive(&Conserved::new(1.0, 0.0, 0.5));
        assert_eq!(l, Primitive::new(2.0, 0.0, 4.0));
        assert_eq!(r, Primitive::new(1.0, 0.0, 1.0));
    }

    #[test]
    fn round_trip() {
        let gas = Gas::new(1.4);
        let w = Primitive::new(0.7, -1.3, 2.5);
        let back = gas.primitive(&gas.conserved(&w));
        assert!((back.rho - w.rho).abs() < 1e-15);
        assert!((back.u - w.u).abs() < 1e-15);
        assert!((back.p - w.p).abs() < 1e-14);
    }
}
