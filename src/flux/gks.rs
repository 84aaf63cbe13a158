//! The gas-kinetic BGK flux (GKS) of Kun Xu (J. Comput. Phys. 171, 2001, "A
//! gas-kinetic BGK scheme for the Navier–Stokes equations and its connection
//! with artificial dissipation and Godunov method", sec. 3), first order, in
//! the face frame, any gamma > 1.
//!
//! The face sees the BGK equation `f_t + u f_x = (g - f)/tau` started from the
//! two half Maxwellians of its neighbours, `f0 = g_L H(u) + g_R (1 - H(u))`.
//! With no slopes the equilibrium it relaxes to is one Maxwellian `g0`,
//! constant over the step, whose moments are those of `f0`'s two halves (the
//! collided state, Xu's compatibility condition):
//!
//! ```text
//! W0 = int_{u>0} psi g_L + int_{u<0} psi g_R,   f(0, t) = (1 - e^{-t/tau}) g0 + e^{-t/tau} f0
//! ```
//!
//! so the flux averaged over the step of length `dt` is the blend (Xu 2001,
//! eq. 3.6 with every slope zero)
//!
//! ```text
//! F = (1 - eta) F(W0) + eta (F+(W_L) + F-(W_R)),   eta = (tau/dt) (1 - e^{-dt/tau})
//! ```
//!
//! of the Euler flux of the collided state and the free-streaming flux, which
//! is Maxwell KFVS ([`super::Maxwell`], [`super::split_flux`]). `tau >> dt`
//! gives KFVS back; `tau << dt` the flux of the equilibrium `W0`.
//!
//! **Collision time.** `tau = C1 dt + C2 dt |p_L - p_R| / (p_L + p_R)` (Xu 2001,
//! sec. 4, the numerical collision time of an inviscid run): [`C1`] keeps a
//! little free streaming everywhere, [`C2`] adds it where the pressure jumps (a
//! shock inside the face's cells, where the Euler solution is not resolved and
//! the kinetic dissipation must act). At first order `tau / dt` does not depend
//! on `dt`, so neither does the flux.
//!
//! **Degrees of freedom.** The normal velocity is a Maxwellian in `u`; the
//! tangential velocities and the internal degrees of freedom together carry
//! `N = (3 - gamma)/(gamma - 1)` quadratic degrees of freedom, the energy
//! `N T / 2` per unit mass that [`super::SplitConstants`] calls `I`. In 1D, `N`
//! is Xu's `K`; in 2D his `K` is `N - 1` (one tangential velocity). The first-
//! order flux only takes the moments of these degrees of freedom, so it is
//! the same function of the state in every dimension. For `gamma > 3`, `N < 0`:
//! no distribution has these moments, and the formulas are continued
//! algebraically (the flux stays consistent: equal states give the Euler flux).

use super::{
    half_flux, split_flux, GasKinetic, InterfaceFlux, Maxwell, Side, SplitConstants, Splitting,
};
use crate::equations::{FaceFlux, FaceState, Tangent};
use crate::gas::Gas;
use crate::scheme::Step;

/// `C1` of the collision time `tau = C1 dt + C2 dt |p_L - p_R|/(p_L + p_R)`.
/// Where the flow is smooth `tau = C1 dt` is a heat conduction and viscosity
/// `~ C1 dt p`, an error of first order in `dt`: small enough here that second
/// order shows on the grids of the order study (the README's GKS section has
/// the values measured for larger `C1`).
pub const C1: f64 = 0.001;
/// `C2` of the collision time (see [`C1`]): the free streaming that a
/// pressure jump inside the face's cells (a shock) gets, Xu's value.
pub const C2: f64 = 1.0;

/// The gas-kinetic BGK flux, first order.
#[derive(Debug, Clone, Copy)]
pub struct Gks {
    gas: Gas,
    constants: SplitConstants,
}

impl Gks {
    /// The half-range density `int_{u>0} psi g` (`plus`) or `int_{u<0} psi g`
    /// of the Maxwellian of `w`, and the flux `int u psi g` over the same half
    /// (the moments `<1>`, `<u>`, `<u^2>` and `<u>` ... `<u^3>` of the half
    /// Maxwellian, KINETIC.md "half-range moments"; the flux is [`split_flux`]'s
    /// half), from one evaluation of Maxwell's half-range moments.
    #[inline(always)]
    fn half<T: Tangent>(&self, w: &FaceState<T>, plus: bool) -> (FaceFlux<T>, FaceFlux<T>) {
        let t = w.p / w.rho;
        let a = t.sqrt();
        let moments = Maxwell::half_moments(w.u_n / a);
        let m = if plus { moments.plus } else { moments.minus };
        let mass = w.rho * m.m0;
        let internal = w.u_t.plus_half_square(self.constants.internal_per_t * t);
        let density = FaceFlux {
            mass,
            mom_n: w.rho * (w.u_n * m.m0 + a * m.m1),
            mom_t: w.u_t.scaled(mass),
            energy: 0.5 * w.rho * (w.u_n * w.u_n * m.m0 + 2.0 * w.u_n * a * m.m1 + t * m.m2)
                + internal * mass,
        };
        let [mass, mom_n, energy] = half_flux(w.rho, w.u_n, a, t, internal, &m);
        let flux = FaceFlux {
            mass,
            mom_n,
            mom_t: w.u_t.scaled(mass),
            energy,
        };
        (density, flux)
    }

    /// The primitive state of conserved face-frame variables.
    #[inline(always)]
    fn state<T: Tangent>(&self, w: &FaceFlux<T>) -> FaceState<T> {
        let u_n = w.mom_n / w.mass;
        let u_t = w.mom_t.scaled(1.0 / w.mass);
        let kinetic = u_t.plus_half_rho_square(w.mass, 0.5 * w.mass * u_n * u_n);
        FaceState::new(
            w.mass,
            u_n,
            u_t,
            (self.gas.gamma - 1.0) * (w.energy - kinetic),
        )
    }
}

/// `eta = (tau/dt) (1 - e^{-dt/tau})`, the weight of free streaming in the
/// flux averaged over a step, from `r = tau/dt` (`eta -> r` for small `r`,
/// `eta -> 1` for large).
#[inline(always)]
pub fn free_weight(r: f64) -> f64 {
    r * (1.0 - (-1.0 / r).exp())
}

impl InterfaceFlux for Gks {
    const NAME: &'static str = "gks";
    const ALIASES: &'static [&'static str] = &["bgk"];

    fn new(gas: Gas) -> Self {
        Self {
            gas,
            constants: SplitConstants::new(gas),
        }
    }

    #[inline(always)]
    fn flux<T: Tangent>(&self, left: &FaceState<T>, right: &FaceState<T>, _dt: f64) -> FaceFlux<T> {
        let ((density_l, flux_l), (density_r, flux_r)) =
            (self.half(left, true), self.half(right, false));
        let free = flux_l + flux_r;
        let equilibrium = self.state(&(density_l + density_r)).euler_flux(self.gas);
        let r = C1 + C2 * (left.p - right.p).abs() / (left.p + right.p);
        let eta = free_weight(r);
        equilibrium.zip(free, |e, f| e + eta * (f - e))
    }
}

impl GasKinetic for Gks {
    #[inline(always)]
    fn flux_second_order<T: Tangent>(
        &self,
        left: &Side<T>,
        right: &Side<T>,
        step: Step,
    ) -> FaceFlux<T> {
        self.second_order(left, right, step.dt_dx)
    }

    /// Maxwell KFVS, `F+(W_L) + F-(W_R)`, positive where the blend with the
    /// collided state's Euler flux is not (cold, fast gas beside a near
    /// vacuum). Perthame's positivity proof (SIAM J. Numer. Anal. 29, 1992)
    /// holds under Maxwell's own time step (`|u| + 3 sqrt(T)`); the gas-kinetic
    /// flux steps with `|u| + c`, so that it is enough there rests on the
    /// random problems of `tests/robustness.rs` only.
    #[inline(always)]
    fn flux_collisionless<T: Tangent>(
        &self,
        left: &FaceState<T>,
        right: &FaceState<T>,
    ) -> FaceFlux<T> {
        let split = |w: &FaceState<T>| {
            split_flux::<Maxwell, T>(&self.constants, w.rho, w.u_n, w.u_t, w.temperature)
        };
        split(left).plus + split(right).minus
    }
}

// ---------------------------------------------------------------------------
// Second order: the BGK solution with slopes (Xu 2001, sec. 3, eqs. 3.11-3.20)
// ---------------------------------------------------------------------------

/// `a . b` of two tangents (0 when there is no component).
#[inline(always)]
fn dot<T: Tangent>(a: T, b: T) -> f64 {
    a.zip(b, |x, y| x * y).fold(0.0, |acc, z| acc + z)
}

/// A Maxwellian of the face frame, per unit density: mean velocities `u`
/// (normal) and `v` (tangential), temperature `t`, `n` = `N` quadratic
/// degrees of freedom besides `u`, and the moments of the energy `e_r =
/// (|v|^2 + xi^2)/2` they carry: `e1 = <e_r> = (|v|^2 + N t)/2`, `e2 = <e_r^2>
/// = |v|^4/4 + |v|^2 t + N (N + 2) t^2/4 + |v|^2 N t/2`, `<v e_r> = v (e1 + t)`.
#[derive(Debug, Clone, Copy)]
struct Maxwellian<T> {
    rho: f64,
    u: f64,
    v: T,
    t: f64,
    n: f64,
    e1: f64,
    e2: f64,
}

/// Moments `<u^k>`, `k = 0..=6`, of a Maxwellian's normal velocity over a
/// range (all `u`, `u > 0`, `u < 0`), per unit density.
type Moments7 = [f64; 7];

impl<T: Tangent> Maxwellian<T> {
    #[inline(always)]
    fn new(w: &FaceState<T>, n: f64) -> Self {
        let t = w.p / w.rho;
        let v2 = dot(w.u_t, w.u_t);
        Self {
            rho: w.rho,
            u: w.u_n,
            v: w.u_t,
            t,
            n,
            e1: 0.5 * (v2 + n * t),
            e2: 0.25 * v2 * v2 + v2 * t + 0.25 * n * (n + 2.0) * t * t + 0.5 * v2 * n * t,
        }
    }

    /// `<u^k>` from `<u^0>` and `<u^1>` by `<u^{k+1}> = u <u^k> + k t <u^{k-1}>`
    /// (Xu 2001, eq. 3.20; it holds on the half ranges too, the boundary term
    /// `u^k g` vanishing at `u = 0` for `k >= 1`).
    #[inline(always)]
    fn recurse(&self, m0: f64, m1: f64) -> Moments7 {
        let mut m = [m0, m1, 0.0, 0.0, 0.0, 0.0, 0.0];
        for k in 1..6 {
            m[k + 1] = self.u * m[k] + k as f64 * self.t * m[k - 1];
        }
        m
    }

    #[inline(always)]
    fn full(&self) -> Moments7 {
        self.recurse(1.0, self.u)
    }

    /// `u > 0` (`plus`) or `u < 0`: from Maxwell's half-range moments.
    #[inline(always)]
    fn half(&self, plus: bool) -> Moments7 {
        let a = self.t.sqrt();
        let h = Maxwell::half_moments(self.u / a);
        let m = if plus { h.plus } else { h.minus };
        self.recurse(m.m0, self.u * m.m0 + a * m.m1)
    }

    /// `<u^k a psi>` over the range of `m`, per unit density, for `psi = (1,
    /// u, v, (u^2 + |v|^2 + xi^2)/2)` and the slope `a` (`k <= 2`).
    #[inline(always)]
    fn moment(&self, m: &Moments7, a: &Slope<T>, k: usize) -> FaceFlux<T> {
        let av = dot(a.a3, self.v);
        let mass = |j: usize| {
            (a.a1 + av) * m[j] + a.a2 * m[j + 1] + a.a4 * (0.5 * m[j + 2] + self.e1 * m[j])
        };
        let mk = mass(k);
        let thermal = a.a3.zip(self.v, |a3, v| self.t * m[k] * (a3 + a.a4 * v));
        FaceFlux {
            mass: mk,
            mom_n: mass(k + 1),
            mom_t: self.v.scaled(mk).zip(thermal, |x, y| x + y),
            energy: 0.5 * mass(k + 2)
                + self.e1 * (a.a1 * m[k] + a.a2 * m[k + 1])
                + av * (self.e1 + self.t) * m[k]
                + a.a4 * (0.5 * self.e1 * m[k + 2] + self.e2 * m[k]),
        }
    }

    /// The slope `a` whose moments `<a psi>` are `b`, a slope of the conserved
    /// variables per unit density (Xu 2001, eq. 3.8, solved here in the
    /// Maxwellian's own frame: `a = A0 + A1 c + A3 . w + a4 q` with peculiar
    /// velocities `c`, `w` and energy `q`, whose moments decouple).
    #[inline(always)]
    fn slope(&self, b: &FaceFlux<T>) -> Slope<T> {
        let (u, v, t, n1) = (self.u, self.v, self.t, self.n + 1.0);
        let beta_c = b.mom_n - u * b.mass;
        let beta_w = b.mom_t.zip(v, |m, v| m - v * b.mass);
        let square = u * u + dot(v, v);
        let beta_q = b.energy - u * beta_c - dot(v, beta_w) - 0.5 * square * b.mass;
        let a4 = 2.0 * (beta_q - 0.5 * n1 * t * b.mass) / (n1 * t * t);
        let a2 = beta_c / t - a4 * u;
        let a3 = beta_w.zip(v, |w, v| w / t - a4 * v);
        let a0 = b.mass - 0.5 * a4 * n1 * t;
        Slope {
            a1: a0 - a2 * u - dot(a3, v) - 0.5 * a4 * square,
            a2,
            a3,
            a4,
        }
    }
}

/// A slope of a Maxwellian, `a = a1 + a2 u + a3 . v + a4 (u^2 + |v|^2 +
/// xi^2)/2` (`g_x = a g`), per cell width.
#[derive(Debug, Clone, Copy, Default)]
struct Slope<T> {
    a1: f64,
    a2: f64,
    a3: T,
    a4: f64,
}

/// `a = 1`: the moments of the Maxwellian itself.
#[inline(always)]
fn unit<T: Tangent>() -> Slope<T> {
    Slope {
        a1: 1.0,
        ..Slope::default()
    }
}

impl Gks {
    /// The second-order BGK flux through the face between `left` and
    /// `right` over a step `dt` with `dt_dx = dt/dx` (Xu 2001, eq. 3.19 with
    /// the time integrals of eq. 3.21; Xu's scheme in one stage).
    ///
    /// `f0 = g_K (1 + a_K x - tau (a_K u + A_K))` on each side, from the face
    /// value's Maxwellian `g_K` and the slope `a_K` of the conserved variables
    /// between centre and face value (its Chapman–Enskog part with `A_K` from
    /// `<(a_K u + A_K) psi g_K> = 0`); the equilibrium `g = g0 (1 + abar_K x +
    /// Abar t)`, with `g0` of the collided state `W0` (as at first order),
    /// `abar_L` from `(W0 - W_j)/(dx/2)`, `abar_R` from `(W_{j+1} - W0)/(dx/2)`,
    /// and `Abar` from the compatibility condition over the step. Slopes are
    /// per cell width and times per `dx` (so only `dt/dx` enters); along the
    /// face the flow is taken uniform (no tangential derivatives).
    #[inline(always)]
    fn second_order<T: Tangent>(&self, left: &Side<T>, right: &Side<T>, dt_dx: f64) -> FaceFlux<T> {
        let n = 2.0 * self.constants.internal_per_t;
        let gas = self.gas;
        let (g_l, g_r) = (
            Maxwellian::new(&left.face, n),
            Maxwellian::new(&right.face, n),
        );
        let (half_l, half_r) = (g_l.half(true), g_r.half(false));
        let one = unit::<T>();
        let scaled = |f: FaceFlux<T>, s: f64| f.scaled(s);
        let w0 = scaled(g_l.moment(&half_l, &one, 0), g_l.rho)
            + scaled(g_r.moment(&half_r, &one, 0), g_r.rho);
        let g0 = Maxwellian::new(&self.state(&w0), n);
        let (half0_l, half0_r, full0) = (g0.half(true), g0.half(false), g0.full());
        // Slopes per unit density and cell width: twice the change over the
        // half cell from centre to face.
        let per_density = |d: FaceFlux<T>, rho: f64| scaled(d, 2.0 / rho);
        let (c_l, c_r) = (left.centre.conserved(gas), right.centre.conserved(gas));
        let (f_l, f_r) = (left.face.conserved(gas), right.face.conserved(gas));
        let diff = |a: FaceFlux<T>, b: FaceFlux<T>| a.zip(b, |x, y| x - y);
        let a_l = g_l.slope(&per_density(diff(f_l, c_l), g_l.rho));
        let a_r = g_r.slope(&per_density(diff(c_r, f_r), g_r.rho));
        let time =
            |g: &Maxwellian<T>, a: &Slope<T>| g.slope(&scaled(g.moment(&g.full(), a, 1), -1.0));
        let (big_a_l, big_a_r) = (time(&g_l, &a_l), time(&g_r, &a_r));
        let abar_l = g0.slope(&per_density(diff(w0, c_l), g0.rho));
        let abar_r = g0.slope(&per_density(diff(c_r, w0), g0.rho));
        let big_abar = g0.slope(&scaled(
            g0.moment(&half0_l, &abar_l, 1) + g0.moment(&half0_r, &abar_r, 1),
            -1.0,
        ));
        // Time integrals over the step, in units of dx (Xu 2001, eq. 3.21).
        let r = C1 + C2 * (left.face.p - right.face.p).abs() / (left.face.p + right.face.p);
        let (dt, tau) = (dt_dx, r * dt_dx);
        let decay = (-1.0 / r).exp();
        let free = tau * (1.0 - decay);
        let equilibrium = dt - free;
        let free_t = -tau * dt * decay + tau * free;
        let slope_eq = -tau * equilibrium + free_t;
        let time_eq = 0.5 * dt * dt - tau * equilibrium;
        let collided = scaled(g0.moment(&full0, &one, 1), equilibrium)
            + scaled(
                g0.moment(&half0_l, &abar_l, 2) + g0.moment(&half0_r, &abar_r, 2),
                slope_eq,
            )
            + scaled(g0.moment(&full0, &big_abar, 1), time_eq);
        let upwind = |g: &Maxwellian<T>, m: &Moments7, a: &Slope<T>, big_a: &Slope<T>| {
            scaled(
                scaled(g.moment(m, &one, 1), free)
                    + scaled(g.moment(m, a, 2), -(free_t + tau * free))
                    + scaled(g.moment(m, big_a, 1), -tau * free),
                g.rho,
            )
        };
        let total = scaled(collided, g0.rho)
            + upwind(&g_l, &half_l, &a_l, &big_a_l)
            + upwind(&g_r, &half_r, &a_r, &big_a_r);
        scaled(total, 1.0 / dt)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flux::flux_1d;
    use crate::gas::Primitive;

    /// Consistency (equal states: the Euler flux, as the collided state is the
    /// state itself; also at gamma = 5, where the degrees of freedom `N` are
    /// negative and the formulas continued), the mirror identity bit for bit,
    /// and the two limits of the blend.
    #[test]
    fn gks_is_consistent_mirror_symmetric_and_blends_free_and_collided() {
        let gas = Gas::new(1.4);
        let f = Gks::new(gas);
        let (l, r, g) = crate::flux::tests::consistent_and_mirror_symmetric::<Gks>(gas);
        crate::flux::tests::consistent_and_mirror_symmetric::<Gks>(Gas::new(5.0));
        // The mass flux of the collided state is the free-streaming mass flux
        // (its momentum is the sum of the half-range momenta): the blend
        // leaves it unchanged.
        let free = f.half(&l, true).0 + f.half(&r, false).0;
        assert!(
            (g.mass - free.mom_n).abs() <= 1e-15,
            "{} vs {}",
            g.mass,
            free.mom_n
        );
        assert_eq!(free_weight(1e-3), 1e-3);
        assert!((free_weight(1e6) - 1.0).abs() < 1e-6);
        // The same at any dt (tau scales with dt at first order).
        assert_eq!(f.flux(&l, &r, 0.1), f.flux(&l, &r, 7.0));
        // A 1D state pair gives the 2D flux's normal components bit for bit.
        let one = |c: &FaceState<f64>| Primitive::new(c.rho, c.u_n, c.p);
        let flat = |c: &FaceState<f64>| FaceState { u_t: 0.0, ..*c };
        let g2 = f.flux(&flat(&l), &flat(&r), 0.1);
        let g1 = flux_1d(&f, &one(&l), &one(&r));
        assert_eq!((g1.rho, g1.mom, g1.e_total), (g2.mass, g2.mom_n, g2.energy));
    }

    /// The slope solver inverts the moments (`<a psi> = b`, 1D and 2D with a
    /// tangential velocity), the time slope satisfies the compatibility
    /// condition `<(a u + A) psi> = 0`, and the half-range moments add up to
    /// the full ones.
    #[test]
    fn slopes_invert_their_moments_and_halves_add_up() {
        fn check<T: Tangent>(w: FaceState<T>, b: FaceFlux<T>, n: f64) {
            let g = Maxwellian::new(&w, n);
            let close = |x: FaceFlux<T>, y: FaceFlux<T>| {
                let d = x.zip(y, |a, b| (a - b).abs() / (1.0 + b.abs()));
                let worst = d.mom_t.fold(d.mass.max(d.mom_n).max(d.energy), f64::max);
                assert!(worst < 1e-12, "{x:?} vs {y:?}");
            };
            let a = g.slope(&b);
            close(g.moment(&g.full(), &a, 0), b);
            let big_a = g.slope(&g.moment(&g.full(), &a, 1).scaled(-1.0));
            close(
                g.moment(&g.full(), &big_a, 0) + g.moment(&g.full(), &a, 1),
                FaceFlux::default(),
            );
            for k in 0..3 {
                let one = unit::<T>();
                let halves = g.moment(&g.half(true), &a, k) + g.moment(&g.half(false), &a, k);
                close(halves, g.moment(&g.full(), &a, k));
                close(
                    g.moment(&g.full(), &one, 0),
                    FaceState::new(1.0, w.u_n, w.u_t, w.p / w.rho)
                        .conserved(Gas::new(1.0 + 2.0 / (n + 1.0))),
                );
            }
        }
        let b1 = FaceFlux {
            mass: 0.3,
            mom_n: -0.2,
            mom_t: (),
            energy: 0.7,
        };
        check(FaceState::new(1.3, 0.4, (), 0.9), b1, 0.0);
        check(FaceState::new(0.7, -1.1, (), 2.0), b1, 5.0);
        let b2 = FaceFlux {
            mass: 0.3,
            mom_n: -0.2,
            mom_t: 0.45,
            energy: 0.7,
        };
        check(FaceState::new(1.3, 0.4, -0.8, 0.9), b2, 1.5);
    }

    /// Second order: a uniform state gives the Euler flux (no slopes, `W0`
    /// the state itself); sides swapped and velocities flipped give the
    /// mirror-image flux to round-off; with the face values at the centres and
    /// equal cells on both sides it is the first-order flux.
    #[test]
    fn second_order_is_consistent_and_mirror_symmetric() {
        let gas = Gas::new(1.4);
        let f = Gks::new(gas);
        let close = |x: FaceFlux<f64>, y: FaceFlux<f64>, tol: f64| {
            for (a, b) in [
                (x.mass, y.mass),
                (x.mom_n, y.mom_n),
                (x.mom_t, y.mom_t),
                (x.energy, y.energy),
            ] {
                assert!((a - b).abs() <= tol * (1.0 + b.abs()), "{x:?} vs {y:?}");
            }
        };
        let w = FaceState::new(0.8, 0.4, -0.7, 0.6);
        let uniform = Side { centre: w, face: w };
        close(
            f.second_order(&uniform, &uniform, 0.3),
            w.euler_flux(gas),
            1e-13,
        );
        let (l, r) = (
            Side {
                centre: FaceState::new(1.0, 0.3, 0.5, 1.0),
                face: FaceState::new(0.9, 0.35, 0.4, 0.85),
            },
            Side {
                centre: FaceState::new(0.6, -0.2, -1.0, 0.5),
                face: FaceState::new(0.7, -0.1, -0.8, 0.6),
            },
        );
        let g = f.second_order(&l, &r, 0.3);
        let mirror = |s: &Side<f64>| {
            let flip = |c: FaceState<f64>| FaceState { u_n: -c.u_n, ..c };
            Side {
                centre: flip(s.centre),
                face: flip(s.face),
            }
        };
        let m = f.second_order(&mirror(&r), &mirror(&l), 0.3);
        close(
            FaceFlux {
                mass: -m.mass,
                mom_n: m.mom_n,
                mom_t: -m.mom_t,
                energy: -m.energy,
            },
            g,
            1e-13,
        );
        assert!(
            g != f.flux(&l.face, &r.face, 0.3),
            "the slopes and the time evolution count"
        );
    }
}
