//! The Euler equations in the frame of a face, for any number of dimensions.
//!
//! Every face flux of the code is written once, in the frame of the face it
//! crosses: the velocity normal to the face `u_n`, and the velocities along
//! it, `u_t`, which the normal Riemann problem only carries (they are passive
//! scalars of the split equations, Toro 3rd ed. sec. 3.2.4 and ch. 4 "the split
//! multi-dimensional case"; KINETIC.md "2D, face normal x" for the molecules).
//! The dimension enters only through the type of `u_t`, a [`Tangent`]:
//!
//! | dimension | `Tangent` | face frame |
//! |---|---|---|
//! | 1 | `()` | `(rho, u, p)` |
//! | 2 | `f64` | `(rho, u_n, u_t, p)`: `u_t = v` on x faces, `u` on y faces |
//! | 3 | `[f64; 2]` | `(rho, u_n, u_t1, u_t2, p)` |
//!
//! The operations of a tangent are written so that `()` adds nothing at all:
//! `x + |u_t|^2/2` is `x` itself, not `x + 0.0`, so the 1D fluxes are the
//! fluxes of the face frame with no tangential velocity bit for bit, and a 1D
//! run pays nothing for the generality. With one tangential component the
//! rounding is the one the 2D code always had (`x + 0.5 v v`).

use crate::gas::Gas;

/// The velocity components along a face: none (1D), one (2D) or two (3D).
pub trait Tangent: Copy + Default + PartialEq + std::fmt::Debug + Send + Sync + 'static {
    /// `f` applied to each component.
    fn map(self, f: impl Fn(f64) -> f64) -> Self;
    /// `f` applied to each pair of components.
    fn zip(self, o: Self, f: impl Fn(f64, f64) -> f64) -> Self;
    /// `f(f(init, v_1), v_2) ...`: `init` itself when there is no component.
    fn fold(self, init: f64, f: impl Fn(f64, f64) -> f64) -> f64;
    /// The velocities whose component `k` is `f(k)` (for a function of
    /// several states' components, such as a reconstruction).
    fn from_fn(f: impl Fn(usize) -> f64) -> Self;
    /// Component `k` (`k` below the number of components).
    fn component(self, k: usize) -> f64;

    /// `x + |v|^2 / 2` (`x` when there is no component).
    #[inline(always)]
    fn plus_half_square(self, x: f64) -> f64 {
        self.fold(x, |acc, v| acc + 0.5 * v * v)
    }

    /// `x + rho |v|^2 / 2`, each term rounded as `0.5 rho v v`.
    #[inline(always)]
    fn plus_half_rho_square(self, rho: f64, x: f64) -> f64 {
        self.fold(x, |acc, v| acc + 0.5 * rho * v * v)
    }

    /// `s v`, component by component (the momentum a mass flux `s` carries).
    #[inline(always)]
    fn scaled(self, s: f64) -> Self {
        self.map(|v| v * s)
    }
}

impl Tangent for () {
    #[inline(always)]
    fn map(self, _: impl Fn(f64) -> f64) -> Self {}
    #[inline(always)]
    fn zip(self, _: Self, _: impl Fn(f64, f64) -> f64) -> Self {}
    #[inline(always)]
    fn fold(self, init: f64, _: impl Fn(f64, f64) -> f64) -> f64 {
        init
    }
    #[inline(always)]
    fn from_fn(_: impl Fn(usize) -> f64) -> Self {}
    #[inline(always)]
    fn component(self, _: usize) -> f64 {
        unreachable!("no tangential velocity in 1D")
    }
}

impl Tangent for f64 {
    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> Self {
        f(self)
    }
    #[inline(always)]
    fn zip(self, o: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        f(self, o)
    }
    #[inline(always)]
    fn fold(self, init: f64, f: impl Fn(f64, f64) -> f64) -> f64 {
        f(init, self)
    }
    #[inline(always)]
    fn from_fn(f: impl Fn(usize) -> f64) -> Self {
        f(0)
    }
    #[inline(always)]
    fn component(self, _: usize) -> f64 {
        self
    }
}

impl Tangent for [f64; 2] {
    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> Self {
        [f(self[0]), f(self[1])]
    }
    #[inline(always)]
    fn zip(self, o: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        [f(self[0], o[0]), f(self[1], o[1])]
    }
    #[inline(always)]
    fn fold(self, init: f64, f: impl Fn(f64, f64) -> f64) -> f64 {
        f(f(init, self[0]), self[1])
    }
    #[inline(always)]
    fn from_fn(f: impl Fn(usize) -> f64) -> Self {
        [f(0), f(1)]
    }
    #[inline(always)]
    fn component(self, k: usize) -> f64 {
        self[k]
    }
}

/// The primitive state of a cell seen from a face, with its temperature
/// `T = p / rho` (in units of the gas constant).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FaceState<T> {
    pub rho: f64,
    /// Velocity along the face normal.
    pub u_n: f64,
    /// Velocities along the face.
    pub u_t: T,
    pub p: f64,
    /// `p / rho`; kernels that do not need it may leave it 0.
    pub temperature: f64,
}

impl<T: Tangent> FaceState<T> {
    /// The state with its temperature `p / rho`.
    #[inline(always)]
    pub fn new(rho: f64, u_n: f64, u_t: T, p: f64) -> Self {
        Self {
            rho,
            u_n,
            u_t,
            p,
            temperature: p / rho,
        }
    }

    /// Total energy per volume, `E = p/(gamma - 1) + rho (u_n^2 + |u_t|^2)/2`
    /// (Toro eq. 3.3), rounded as the 1D [`Gas::conserved`].
    #[inline(always)]
    pub fn total_energy(&self, gas: Gas) -> f64 {
        let kinetic = self
            .u_t
            .plus_half_rho_square(self.rho, 0.5 * self.rho * self.u_n * self.u_n);
        self.p / (gas.gamma - 1.0) + kinetic
    }

    /// The conserved state `(rho, rho u_n, rho u_t, E)`, as a [`FaceFlux`]-shaped
    /// quadruple (HLL-type fluxes mix states and fluxes).
    #[inline(always)]
    pub fn conserved(&self, gas: Gas) -> FaceFlux<T> {
        FaceFlux {
            mass: self.rho,
            mom_n: self.rho * self.u_n,
            mom_t: self.u_t.scaled(self.rho),
            energy: self.total_energy(gas),
        }
    }

    /// The physical flux normal to the face, `(rho u_n, rho u_n^2 + p,
    /// rho u_n u_t, u_n (E + p))` (Toro eq. 3.68, rotated to the face); with no
    /// tangential component it is the 1D [`Gas::flux`] bit for bit.
    #[inline(always)]
    pub fn euler_flux(&self, gas: Gas) -> FaceFlux<T> {
        let mass = self.rho * self.u_n;
        FaceFlux {
            mass,
            mom_n: self.rho * self.u_n * self.u_n + self.p,
            mom_t: self.u_t.scaled(mass),
            energy: self.u_n * (self.total_energy(gas) + self.p),
        }
    }
}

/// A flux through a face in the face's frame (or a conserved state in it):
/// mass, normal momentum, tangential momenta, energy.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FaceFlux<T> {
    pub mass: f64,
    pub mom_n: f64,
    pub mom_t: T,
    pub energy: f64,
}

impl<T: Tangent> FaceFlux<T> {
    /// Every component NaN: what a flux returns when it cannot be evaluated,
    /// so that the step's admissibility check reports the cell.
    pub fn nan() -> Self {
        Self {
            mass: f64::NAN,
            mom_n: f64::NAN,
            mom_t: T::default().map(|_| f64::NAN),
            energy: f64::NAN,
        }
    }

    /// Every component times `s`.
    #[inline(always)]
    pub fn scaled(self, s: f64) -> Self {
        self.zip(self, |x, _| x * s)
    }

    /// `f` applied to each pair of components.
    #[inline(always)]
    pub fn zip(self, o: Self, f: impl Fn(f64, f64) -> f64 + Copy) -> Self {
        Self {
            mass: f(self.mass, o.mass),
            mom_n: f(self.mom_n, o.mom_n),
            mom_t: self.mom_t.zip(o.mom_t, f),
            energy: f(self.energy, o.energy),
        }
    }
}

impl<T: Tangent> std::ops::Add for FaceFlux<T> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        self.zip(o, |a, b| a + b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gas::Primitive;

    /// With no tangential component the face frame is the 1D gas, bit for bit;
    /// with one it is the 2D formulas of the module docs.
    #[test]
    fn face_frame_reduces_to_1d_bit_for_bit() {
        let gas = Gas::new(1.4);
        let w = Primitive::new(0.7, -1.3, 2.5);
        let s = FaceState::new(w.rho, w.u, (), w.p);
        let (f, g) = (s.euler_flux(gas), gas.flux(&w));
        assert_eq!((f.mass, f.mom_n, f.energy), (g.rho, g.mom, g.e_total));
        let (c, u) = (s.conserved(gas), gas.conserved(&w));
        assert_eq!((c.mass, c.mom_n, c.energy), (u.rho, u.mom, u.e_total));
        let s2 = FaceState::new(w.rho, w.u, 0.4, w.p);
        let e = w.p / (gas.gamma - 1.0) + (0.5 * w.rho * w.u * w.u + 0.5 * w.rho * 0.4 * 0.4);
        assert_eq!(s2.total_energy(gas), e);
        assert_eq!(s2.euler_flux(gas).mom_t, w.rho * w.u * 0.4);
        // Two tangential components: |u_t|^2 is the sum of both.
        let s3 = FaceState::new(w.rho, w.u, [0.4, -0.3], w.p);
        let e3 = s3.total_energy(gas);
        assert!((e3 - (w.p / (gas.gamma - 1.0) + 0.5 * w.rho * (w.u * w.u + 0.25))).abs() < 1e-14);
    }
}
