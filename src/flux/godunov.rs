//! The Godunov interface flux: the physical flux of the exact Riemann
//! solution sampled on the face, `F(W(0; W_L, W_R))` (Godunov 1959; Toro sec. 6.2,
//! eq. 6.11). The classical reference beside the kinetic splittings; any gamma > 1.

use crate::gas::{Conserved, Gas, Primitive};
use crate::riemann::ExactRiemann;

#[derive(Debug, Clone, Copy, Default)]
pub struct Godunov;

impl Godunov {
    /// Flux through a face with `left` and `right` neighbours. States are
    /// checked once per step by the caller; should the solver fail anyway the
    /// flux is NaN, which the step's admissibility check reports.
    #[inline]
    pub fn face_flux(gas: Gas, left: &Primitive, right: &Primitive) -> Conserved {
        match ExactRiemann::new(gas, *left, *right) {
            Ok(solution) => {
                let w = solution.sample(0.0);
                if w.rho > 0.0 {
                    gas.flux(&w)
                } else {
                    // Vacuum on the face carries nothing.
                    Conserved::default()
                }
            }
            Err(_) => Conserved::new(f64::NAN, f64::NAN, f64::NAN),
        }
    }
}
