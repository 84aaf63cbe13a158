//! The HLLC flux of Toro, Spruce & Speares (Shock Waves 4, 1994; Toro, *Riemann
//! Solvers and Numerical Methods for Fluid Dynamics*, 3rd ed., sec. 10.4), in the
//! face frame, any gamma > 1.
//!
//! The HLL fan between the wave speeds `S_L <= S_R` is split at the contact
//! speed (Toro eq. 10.37)
//!
//! ```text
//! S* = (p_R - p_L + rho_L u_L (S_L - u_L) - rho_R u_R (S_R - u_R)) / (rho_L (S_L - u_L) - rho_R (S_R - u_R))
//! ```
//!
//! with the star states (eq. 10.39, the tangential velocities carried as in
//! its multi-dimensional form)
//!
//! ```text
//! U*_K = rho_K (S_K - u_K)/(S_K - S*) (1, S*, u_t,K, E_K/rho_K + (S* - u_K)(S* + p_K/(rho_K (S_K - u_K))))
//! ```
//!
//! and the fluxes `F*_K = F_K + S_K (U*_K - U_K)` (eq. 10.38): `F_L` for
//! `0 <= S_L`, `F*_L` for `S_L < 0 <= S*`, `F*_R` for `S* < 0 < S_R`, `F_R` for
//! `S_R <= 0`.
//!
//! Wave speeds: Davis's direct estimates (SIAM J. Sci. Stat. Comput. 9, 1988;
//! Toro eq. 10.48), `S_L = min(u_L - c_L, u_R - c_R)`, `S_R = max(u_L + c_L,
//! u_R + c_R)`. We chose them over Einfeldt's Roe-averaged speeds because they
//! need no averages and are bounded by the cells' own `|u| + c`, so the time
//! step `dt = CFL dx / max(|u| + c)` keeps every wave inside its cell at
//! CFL <= 1. Limits: no vacuum (admissible states, checked once per stage by
//! the caller); like every HLL-type flux, not exact for a vacuum-generating
//! rarefaction.

use super::InterfaceFlux;
use crate::equations::{FaceFlux, FaceState, Tangent};
use crate::gas::Gas;

#[derive(Debug, Clone, Copy)]
pub struct Hllc {
    gas: Gas,
}

impl InterfaceFlux for Hllc {
    const NAME: &'static str = "hllc";

    fn new(gas: Gas) -> Self {
        Self { gas }
    }

    #[inline(always)]
    fn flux<T: Tangent>(&self, left: &FaceState<T>, right: &FaceState<T>, _dt: f64) -> FaceFlux<T> {
        let gas = self.gas;
        let sound = |w: &FaceState<T>| (gas.gamma * w.p / w.rho).sqrt();
        let (c_l, c_r) = (sound(left), sound(right));
        let s_l = (left.u_n - c_l).min(right.u_n - c_r);
        let s_r = (left.u_n + c_l).max(right.u_n + c_r);
        if s_l >= 0.0 {
            return left.euler_flux(gas);
        }
        if s_r <= 0.0 {
            return right.euler_flux(gas);
        }
        let (m_l, m_r) = (left.rho * (s_l - left.u_n), right.rho * (s_r - right.u_n));
        // Grouped as (p_R - p_L) + (u_L m_L - u_R m_R), so that the mirror image
        // (sides swapped, velocities flipped) gives -S* bit for bit.
        let s_star = ((right.p - left.p) + (left.u_n * m_l - right.u_n * m_r)) / (m_l - m_r);
        let star_flux = |w: &FaceState<T>, s_k: f64, m_k: f64| {
            let u_k = w.conserved(gas);
            let scale = m_k / (s_k - s_star);
            let star = FaceFlux {
                mass: scale,
                mom_n: scale * s_star,
                mom_t: w.u_t.scaled(scale),
                energy: scale * (u_k.energy / w.rho + (s_star - w.u_n) * (s_star + w.p / m_k)),
            };
            w.euler_flux(gas)
                .zip(star.zip(u_k, |a, b| a - b), |f, d| f + s_k * d)
        };
        if s_star > 0.0 {
            star_flux(left, s_l, m_l)
        } else if s_star < 0.0 {
            star_flux(right, s_r, m_r)
        } else {
            // A contact on the face (a wall, a standing contact): both star
            // fluxes are the same in exact arithmetic; their mean keeps mirror
            // images bit for bit.
            let (l, r) = (star_flux(left, s_l, m_l), star_flux(right, s_r, m_r));
            l.zip(r, |a, b| 0.5 * (a + b))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flux::flux_1d;
    use crate::gas::Primitive;

    /// Consistency (identical states give the physical flux), the mirror
    /// identity `F(R W_R, R W_L) = -R F(W_L, W_R)` bit for bit, a stationary
    /// contact resolved exactly (HLLC's point over HLL), and Galilean upwinding
    /// of the tangential velocity.
    #[test]
    fn hllc_is_consistent_mirror_symmetric_and_exact_at_contacts() {
        let gas = Gas::new(1.4);
        let f = Hllc::new(gas);
        let (_, _, g) = crate::flux::tests::consistent_and_mirror_symmetric::<Hllc>(gas);
        // Sod-like: S* > 0, the face carries the left tangential velocity.
        assert_eq!(g.mom_t, g.mass * 0.5);
        // A standing contact: no mass flux, pressure flux exactly p.
        let (l, r) = (
            Primitive::new(10.0, 0.0, 2.0),
            Primitive::new(0.01, 0.0, 2.0),
        );
        let c = flux_1d(&f, &l, &r);
        assert_eq!(c.rho, 0.0);
        assert_eq!(c.mom, 2.0);
        assert_eq!(c.e_total, 0.0);
    }

    /// The mirror identity bit for bit on 20,000 pseudo-random pairs (gamma
    /// 1.1 to 3, densities and pressures over six decades, normal velocities
    /// up to 5 sound speeds, tangential up to 3), including `S* = 0` exactly
    /// (each state against its own mirror image).
    #[test]
    fn hllc_mirror_identity_holds_bit_for_bit_on_random_states() {
        let mut x = 0x9e37_79b9_7f4a_7c15u64;
        let mut uniform = move || {
            // SplitMix64 (Steele, Lea & Flood 2014): a fixed, portable sequence.
            x = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = x;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        };
        let mirror = |c: &FaceState<f64>| FaceState { u_n: -c.u_n, ..*c };
        for _ in 0..10_000 {
            let gas = Gas::new(1.1 + 1.9 * uniform());
            let f = Hllc::new(gas);
            let mut state = || {
                let rho = 10f64.powf(6.0 * uniform() - 3.0);
                let p = 10f64.powf(6.0 * uniform() - 3.0);
                let c = (gas.gamma * p / rho).sqrt();
                FaceState::new(
                    rho,
                    5.0 * c * (2.0 * uniform() - 1.0),
                    3.0 * c * (2.0 * uniform() - 1.0),
                    p,
                )
            };
            let (l, r) = (state(), state());
            for (a, b) in [(l, r), (l, mirror(&l))] {
                let g = f.flux(&a, &b, 0.0);
                let m = f.flux(&mirror(&b), &mirror(&a), 0.0);
                assert_eq!(
                    (m.mass, m.mom_n, m.mom_t, m.energy),
                    (-g.mass, g.mom_n, -g.mom_t, -g.energy),
                    "{a:?} | {b:?} at gamma {}",
                    gas.gamma
                );
            }
        }
    }
}
