//! The Maxwellian splitting: equilibrium flux method (EFM) / Deshpande's KFVS.
//!
//! `f*(xi) = exp(-xi^2/2) / sqrt(2 pi)` (Pullin, J. Comput. Phys. 34, 1980;
//! Deshpande, NASA TP 2613, 1986; KINETIC.md table). With `phi(s) = f*(s)`:
//!
//! ```text
//! M0+ = (1 + erf(s/sqrt2))/2 = erfc(-s/sqrt2)/2    M1+ = phi(s)
//! M2+ = M0+ - s phi(s)                             M3+ = (s^2 + 2) phi(s)
//! M0- = erfc(s/sqrt2)/2   M1- = -phi   M2- = M0- + s phi   M3- = -(s^2 + 2) phi
//! ```
//!
//! The smaller of `M0+`, `M0-` is taken from `erfc(|s|/sqrt2)/2` (accurate to a few
//! ulp, also deep in the tail) and the larger as `1 -` it, so the two halves are
//! exact mirror images and sum to 1 to round-off. `phi` and `erfc` come together
//! from the branch-free [`crate::special::normal_density_and_tail`] (one shared
//! exponential; within 1 and 3 ulp, tested against libm and mpmath), so the
//! cell loop vectorizes.
//!
//! The support is unbounded, so the one-cell restriction of the three-point
//! scheme can only hold for most molecules: the time step counts speeds up to
//! `|u| + 3 sqrt(T)` (99.73% of the molecules; the usual EFM convention).

use super::{HalfMoments, Moments, Splitting};
use crate::special::normal_density_and_tail;

#[derive(Debug, Clone, Copy, Default)]
pub struct Maxwell;

impl Splitting for Maxwell {
    const NAME: &'static str = "maxwell";
    const ALIASES: &'static [&'static str] = &["efm"];
    /// Three standard deviations: see the module documentation.
    const XI_MAX: f64 = 3.0;

    #[inline(always)]
    fn half_moments(s: f64) -> HalfMoments {
        // phi(s) and erfc(|s|/sqrt2) from one shared exponential.
        let (phi, tail) = normal_density_and_tail(s);
        let small = 0.5 * tail;
        let big = 1.0 - small;
        let (m0_plus, m0_minus) = if s >= 0.0 { (big, small) } else { (small, big) };
        let s_phi = s * phi;
        let m3 = (s * s + 2.0) * phi;
        HalfMoments {
            plus: Moments {
                m0: m0_plus,
                m1: phi,
                m2: m0_plus - s_phi,
                m3,
            },
            minus: Moments {
                m0: m0_minus,
                m1: -phi,
                m2: m0_minus + s_phi,
                m3: -m3,
            },
        }
    }

    /// `xi = Phi^-1(q) = sqrt2 erfinv(2q - 1)` (Wichura's AS 241,
    /// [`crate::special::inverse_normal_cdf`]).
    #[inline(always)]
    fn inverse_cdf(q: f64) -> f64 {
        crate::special::inverse_normal_cdf(q)
    }

    /// `Phi^-1(2^-53) = -8.2`: the samplers never use a `q` closer to 0 or 1.
    const XI_SAMPLE_MAX: f64 = 8.3;
}
