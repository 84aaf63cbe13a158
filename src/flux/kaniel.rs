//! Kaniel's splitting: molecules uniformly distributed in velocity.
//!
//! `f*(xi) = 1/(2 sqrt3)` on `[-sqrt3, sqrt3]` (unit variance), Kaniel,
//! "A kinetic model for the compressible flow equations", Indiana Univ. Math. J.
//! 37 (1988); KINETIC.md table. With `l = clamp(-s, -sqrt3, sqrt3)` the positive
//! half is `[l, sqrt3]` and
//!
//! ```text
//! M0+ = (sqrt3 - l) / (2 sqrt3)
//! M1+ = (sqrt3 - l)(sqrt3 + l) / (4 sqrt3)             = (3 - l^2) / (4 sqrt3)
//! M2+ = (sqrt3 - l)(3 + sqrt3 l + l^2) / (6 sqrt3)     = (3 sqrt3 - l^3) / (6 sqrt3)
//! M3+ = (sqrt3 - l)(sqrt3 + l)(3 + l^2) / (8 sqrt3)    = (9 - l^4) / (8 sqrt3)
//! ```
//!
//! The factored forms make the supersonic limits exact: for `|s| >= sqrt3` one half
//! is zero to the bit. The minus half is the same with `l -> -l` and `(-1)^k`.
//! Branch-free (a clamp), so the cell loop vectorizes.

use super::{HalfMoments, Moments, Splitting};

const SQRT3: f64 = 1.732_050_807_568_877_2;

#[derive(Debug, Clone, Copy, Default)]
pub struct Kaniel;

/// Moments of `xi^k / (2 sqrt3)` over `[l, sqrt3]`.
#[inline(always)]
fn upper(l: f64) -> Moments {
    let d = SQRT3 - l; // length of the interval
    let e = SQRT3 + l;
    let inv = 1.0 / (2.0 * SQRT3);
    Moments {
        m0: d * inv,
        m1: 0.5 * d * e * inv,
        m2: d * (3.0 + SQRT3 * l + l * l) * (inv / 3.0),
        m3: 0.25 * d * e * (3.0 + l * l) * inv,
    }
}

impl Splitting for Kaniel {
    const NAME: &'static str = "kaniel";
    const ALIASES: &'static [&'static str] = &["uniform"];
    /// The support is exactly `[-sqrt3, sqrt3]`.
    const XI_MAX: f64 = SQRT3;

    #[inline(always)]
    fn half_moments(s: f64) -> HalfMoments {
        let l = (-s).clamp(-SQRT3, SQRT3);
        let plus = upper(l);
        // Minus half: the interval [-sqrt3, l] is the mirror of [-l, sqrt3].
        let m = upper(-l);
        HalfMoments {
            plus,
            minus: m.mirrored(),
        }
    }

    /// `xi = sqrt3 (2q - 1)`: the uniform density's inverse distribution function.
    #[inline(always)]
    fn inverse_cdf(q: f64) -> f64 {
        SQRT3 * (2.0 * q - 1.0)
    }
}
