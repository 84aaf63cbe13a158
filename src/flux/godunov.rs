//! The Godunov interface flux: the physical flux of the exact Riemann
//! solution sampled on the face, `F(W(0; W_L, W_R))` (Godunov 1959; Toro sec. 6.2,
//! eq. 6.11). The classical reference beside the kinetic splittings; any gamma > 1.

use super::InterfaceFlux;
use crate::equations::{FaceFlux, FaceState, Tangent};
use crate::gas::{Gas, Primitive};
use crate::riemann::{ExactRiemann, StarRegion};

#[derive(Debug, Clone, Copy)]
pub struct Godunov {
    gas: Gas,
}

impl InterfaceFlux for Godunov {
    const NAME: &'static str = "godunov";
    const ALIASES: &'static [&'static str] = &["exact-godunov"];

    fn new(gas: Gas) -> Self {
        Self { gas }
    }

    /// The exact Riemann solution of the normal components `(rho, u_n, p)`
    /// sampled at `x/t = 0` ([`ExactRiemann::sample`]), and the tangential
    /// velocities of the side of the contact the face lies on: `u_t = u_t,L`
    /// if `u* >= 0`, else `u_t,R`.
    ///
    /// The tangential velocity obeys `(rho u_t)_t + (rho u_n u_t)_n = 0`, the
    /// third equation of the Euler system split along the normal: a passive
    /// scalar advected with the fluid, `u_t,L` left of the contact and `u_t,R`
    /// right of it, unchanged by the nonlinear waves (Toro, 3rd ed., ch. 4, "the
    /// split multi-dimensional case"). `u* >= 0` goes left as `sample` does (it
    /// returns the left star state at `x/t = u*`); in a vacuum case the face sees
    /// the left fluid when `0 < front_l`, and a vacuum on the face carries
    /// nothing. Should the solver fail the flux is NaN, which the step's
    /// admissibility check reports.
    #[inline]
    fn flux<T: Tangent>(&self, left: &FaceState<T>, right: &FaceState<T>, _dt: f64) -> FaceFlux<T> {
        let normal = |c: &FaceState<T>| Primitive::new(c.rho, c.u_n, c.p);
        match ExactRiemann::new(self.gas, normal(left), normal(right)) {
            Ok(solution) => {
                let w = solution.sample(0.0);
                if w.rho > 0.0 {
                    let from_left = match solution.star {
                        StarRegion::Star { u, .. } => 0.0 <= u,
                        StarRegion::Vacuum { front_l, .. } => 0.0 < front_l,
                    };
                    let u_t = if from_left { left.u_t } else { right.u_t };
                    FaceState {
                        rho: w.rho,
                        u_n: w.u,
                        u_t,
                        p: w.p,
                        temperature: 0.0,
                    }
                    .euler_flux(self.gas)
                } else {
                    FaceFlux::default()
                }
            }
            Err(_) => FaceFlux::nan(),
        }
    }
}
