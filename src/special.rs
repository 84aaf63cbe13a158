//! Special functions used by the splittings.
//!
//! `erfc` wraps libm's (fdlibm's `s_erf.c`: within 1 ulp of erf and 2 ulp of erfc,
//! CRATES.md). Kept behind this one name so that a vectorizable version can
//! replace it in one place, tested against libm.

/// Complementary error function `erfc(x) = 1 - erf(x)`.
#[inline(always)]
pub fn erfc(x: f64) -> f64 {
    libm::erfc(x)
}
