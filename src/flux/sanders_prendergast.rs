//! Sanders–Prendergast's splitting: three beams of molecules.
//!
//! `f*(xi) = w d(xi + x0) + (1 - 2w) d(xi) + w d(xi - x0)` (Sanders & Prendergast,
//! "The possible relation of the three-kiloparsec arm to explosions in the
//! galactic nucleus", Astrophys. J. 188, 1974; KINETIC.md). Unit variance needs
//! `2 w x0^2 = 1`, which leaves one parameter. We take `x0 = sqrt3`, `w = 1/6`
//! (centre weight 2/3): the 3-point Gauss–Hermite rule, which also matches the
//! Maxwellian's fourth moment `int xi^4 f* = 3`. With this choice and gamma = 3
//! the splitting is identical to Steger–Warming's (the beam speeds are
//! `u - c, u, u + c`), sonic-point glitch included.
//!
//! A beam exactly at `xi = -s` (zero velocity in the lab frame) is split half and
//! half between the two halves, so that the mirror identity holds at `s = 0` and
//! `s = +-sqrt3`; such a beam carries no flux anyway.
//! Branch-free (selects), so the cell loop vectorizes.

use super::{HalfMoments, Moments, Splitting};

const SQRT3: f64 = 1.732_050_807_568_877_2;

#[derive(Debug, Clone, Copy, Default)]
pub struct SandersPrendergast;

/// Heaviside step with `H(0) = 1/2`.
#[inline(always)]
fn step(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        0.0
    } else {
        0.5
    }
}

/// Moments of the beams with `xi > -s`: `h_fast` is the indicator of the beam at
/// `+x0`, `h_slow` of the beam at `-x0`, `h_mid` of the beam at 0.
#[inline(always)]
fn beams(h_fast: f64, h_mid: f64, h_slow: f64) -> Moments {
    const W: f64 = 1.0 / 6.0;
    const W_MID: f64 = 2.0 / 3.0;
    Moments {
        m0: W * (h_fast + h_slow) + W_MID * h_mid,
        // w x0 = sqrt3/6, w x0^2 = 1/2, w x0^3 = sqrt3/2.
        m1: (SQRT3 / 6.0) * (h_fast - h_slow),
        m2: 0.5 * (h_fast + h_slow),
        m3: (0.5 * SQRT3) * (h_fast - h_slow),
    }
}

impl Splitting for SandersPrendergast {
    const NAME: &'static str = "sanders-prendergast";
    const ALIASES: &'static [&'static str] = &["sp", "sanders_prendergast", "three-delta"];
    /// The fastest beam sits at `sqrt3`.
    const XI_MAX: f64 = SQRT3;

    #[inline(always)]
    fn half_moments(s: f64) -> HalfMoments {
        // Beam at xi is in the plus half when xi + s > 0.
        let plus = beams(step(s + SQRT3), step(s), step(s - SQRT3));
        // Beam at xi is in the minus half when -xi - s > 0; the beam at -x0 plays
        // the part of the fast beam of the mirrored state.
        let m = beams(step(-s + SQRT3), step(-s), step(-s - SQRT3));
        HalfMoments {
            plus,
            minus: m.mirrored(),
        }
    }

    /// The step function of the three beams: `-sqrt3` below `q = 1/6`, `0` up to
    /// `5/6`, `+sqrt3` above. Particle sampling does not draw from it: it uses
    /// [`Splitting::BEAMS`] with exact per-beam weights.
    #[inline(always)]
    fn inverse_cdf(q: f64) -> f64 {
        if q < 1.0 / 6.0 {
            -SQRT3
        } else if q < 5.0 / 6.0 {
            0.0
        } else {
            SQRT3
        }
    }

    const BEAMS: &'static [(f64, f64)] =
        &[(-SQRT3, 1.0 / 6.0), (0.0, 2.0 / 3.0), (SQRT3, 1.0 / 6.0)];
}
