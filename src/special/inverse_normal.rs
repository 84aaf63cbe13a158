//! The normal distribution function and its inverse, for the particle samplers.
//!
//! `inverse_normal_cdf` is Wichura's algorithm AS 241 (PPND16), "The percentage
//! points of the normal distribution", Applied Statistics 37 (1988) 477-484:
//! three rational approximations of degree 7/7 (central `|q - 1/2| <= 0.425`,
//! intermediate `r = sqrt(-ln(min(q, 1-q))) <= 5`, far tail), relative accuracy
//! about 1e-16 as published; the tests below check `Phi(Phi^-1(q)) = q` against
//! libm's erfc to a few ulp of `q` (and of `1 - q` in the upper tail).

/// libm's erfc (fdlibm's `s_erf.c`, within 2 ulp): the reference here, away
/// from the hot loops.
fn erfc(x: f64) -> f64 {
    libm::erfc(x)
}

/// Standard normal distribution function `Phi(x) = erfc(-x / sqrt2) / 2`.
#[inline]
pub fn normal_cdf(x: f64) -> f64 {
    0.5 * erfc(-x * std::f64::consts::FRAC_1_SQRT_2)
}

/// Horner evaluation of `c[0] + c[1] r + ... + c[7] r^7`.
#[inline(always)]
fn poly7(c: &[f64; 8], r: f64) -> f64 {
    let mut v = c[7];
    for k in (0..7).rev() {
        v = v * r + c[k];
    }
    v
}

// AS 241 coefficients (Wichura 1988, PPND16), with the digits as published
// (more than f64 holds; the compiler rounds them).
#[allow(clippy::excessive_precision)]
mod coefficients {
    pub const A: [f64; 8] = [
        3.387_132_872_796_366_608,
        1.331_416_678_917_843_774_5e2,
        1.971_590_950_306_551_442_7e3,
        1.373_169_376_550_946_112_5e4,
        4.592_195_393_154_987_145_7e4,
        6.726_577_092_700_870_085_3e4,
        3.343_057_558_358_812_810_5e4,
        2.509_080_928_730_122_672_7e3,
    ];
    pub const B: [f64; 8] = [
        1.0,
        4.231_333_070_160_091_125_2e1,
        6.871_870_074_920_579_083e2,
        5.394_196_021_424_751_107_7e3,
        2.121_379_430_158_659_586_7e4,
        3.930_789_580_009_271_061e4,
        2.872_908_573_572_194_267_4e4,
        5.226_495_278_852_854_561e3,
    ];
    pub const C: [f64; 8] = [
        1.423_437_110_749_683_577_34,
        4.630_337_846_156_545_295_9,
        5.769_497_221_460_691_405_5,
        3.647_848_324_763_204_605_04,
        1.270_458_252_452_368_382_58,
        2.417_807_251_774_506_117_7e-1,
        2.272_384_498_926_918_458_33e-2,
        7.745_450_142_783_414_076_4e-4,
    ];
    pub const D: [f64; 8] = [
        1.0,
        2.053_191_626_637_758_821_87,
        1.676_384_830_183_803_849_4,
        6.897_673_349_851_000_045_5e-1,
        1.481_039_764_274_800_745_9e-1,
        1.519_866_656_361_645_719_66e-2,
        5.475_938_084_995_344_946e-4,
        1.050_750_071_644_416_843_24e-9,
    ];
    pub const E: [f64; 8] = [
        6.657_904_643_501_103_777_2,
        5.463_784_911_164_114_369_9,
        1.784_826_539_917_291_335_8,
        2.965_605_718_285_048_912_3e-1,
        2.653_218_952_657_612_309_3e-2,
        1.242_660_947_388_078_438_6e-3,
        2.711_555_568_743_487_578_15e-5,
        2.010_334_399_292_288_132_65e-7,
    ];
    pub const F: [f64; 8] = [
        1.0,
        5.998_322_065_558_879_376_9e-1,
        1.369_298_809_227_358_053_1e-1,
        1.487_536_129_085_061_485_25e-2,
        7.868_691_311_456_132_591e-4,
        1.846_318_317_510_054_681_8e-5,
        1.421_511_758_316_445_888_7e-7,
        2.044_263_103_389_939_785_64e-15,
    ];
}
use coefficients::{A, B, C, D, E, F};

/// The standard normal quantile `Phi^-1(q)` for `0 < q < 1` (AS 241). Returns
/// `-inf`/`+inf` at `q = 0`/`1`; callers pass `q` in `(0, 1)`.
#[inline]
pub fn inverse_normal_cdf(q: f64) -> f64 {
    let d = q - 0.5;
    if d.abs() <= 0.425 {
        let r = 0.180_625 - d * d;
        return d * poly7(&A, r) / poly7(&B, r);
    }
    let tail = if d < 0.0 { q } else { 1.0 - q };
    if tail <= 0.0 {
        return if d < 0.0 {
            f64::NEG_INFINITY
        } else {
            f64::INFINITY
        };
    }
    let r = (-tail.ln()).sqrt();
    let x = if r <= 5.0 {
        let r = r - 1.6;
        poly7(&C, r) / poly7(&D, r)
    } else {
        let r = r - 5.0;
        poly7(&E, r) / poly7(&F, r)
    };
    if d < 0.0 {
        -x
    } else {
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `Phi(Phi^-1(q)) = q`: the error in `x` shows up in `q` times the density
    /// `phi(x)`, so we check the relative error of the smaller tail mass
    /// `min(q, 1-q)` against `|dq/dx| = phi(x)` times a few ulp of `x`, plus the
    /// ulp of erfc itself. 4e-15 relative on the tail mass (about 18 ulp) is
    /// what AS 241 + erfc reach together (measured worst: see the assertion).
    #[test]
    fn inverse_normal_round_trips_through_erfc() {
        let mut worst = 0.0f64;
        let mut check = |q: f64| {
            let x = inverse_normal_cdf(q);
            let back = normal_cdf(x);
            // Compare the smaller tail masses, where relative accuracy matters.
            let (tail, back_tail) = if q < 0.5 {
                (q, back)
            } else {
                (1.0 - q, 0.5 * erfc(x * std::f64::consts::FRAC_1_SQRT_2))
            };
            // dq/q = phi(x)/q dx: allow 4 ulp in x on top of 8 ulp in q.
            let phi = (-0.5 * x * x).exp() / (2.0 * std::f64::consts::PI).sqrt();
            let allowed = 8.0 * f64::EPSILON + 4.0 * f64::EPSILON * x.abs() * phi / tail;
            let rel = (back_tail - tail).abs() / tail;
            worst = worst.max(rel / allowed);
            assert!(
                rel <= allowed,
                "q = {q:e}: x = {x}, rel {rel:e} > {allowed:e}"
            );
        };
        for k in 1..20_000 {
            check(k as f64 / 20_000.0);
        }
        for e in 1..300 {
            check(10f64.powf(-(e as f64)));
            check(0.5 * 10f64.powf(-(e as f64) / 10.0));
        }
        // Around the region boundaries (0.075, 0.925; r = 5 at q ~ 1.4e-11).
        for q in [
            0.075,
            0.925,
            0.0749999,
            0.0750001,
            1.388794386e-11,
            1.3888e-11,
        ] {
            check(q);
        }
        assert!(worst <= 1.0, "worst ratio {worst}");
    }

    #[test]
    fn inverse_normal_known_values_and_symmetry() {
        // Phi^-1(0.975) = 1.959963984540054 (standard tables, 16 digits).
        assert!((inverse_normal_cdf(0.975) - 1.959_963_984_540_054).abs() < 4e-15);
        assert_eq!(inverse_normal_cdf(0.5), 0.0);
        for q in [1e-300, 1e-20, 1e-5, 0.01, 0.2, 0.4] {
            // 1 - q is rounded, so the mirror agrees to the ulp of 1 - q only.
            let a = inverse_normal_cdf(q);
            let b = inverse_normal_cdf(1.0 - q);
            if q > 1e-10 {
                assert!((a + b).abs() < 1e-12 * a.abs().max(1.0), "q = {q}");
            }
            assert!(a < 0.0);
        }
    }
}
