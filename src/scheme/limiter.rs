//! Slope limiters of the MUSCL reconstruction (van Leer, J. Comput. Phys. 32,
//! 1979; Toro sec. 13.8 / 14.3 for the slope form).
//!
//! Each limits the slope of a cell from the one-sided differences `a = W_j -
//! W_{j-1}` and `b = W_{j+1} - W_j`, and returns 0 at an extremum (`a b <= 0`).
//! All are symmetric in `(a, b)` and odd, `L(-b, -a) = -L(a, b)`, bit for bit,
//! so mirror-image problems stay mirror images. All keep the reconstructed face
//! values between the neighbouring cell values (TVD region of Sweby, SIAM J.
//! Numer. Anal. 21, 1984), so positive cell values give positive face values.

/// A slope limiter, chosen once per run and monomorphized.
pub trait Limiter: Copy + Send + Sync + 'static {
    const NAME: &'static str;
    fn slope(a: f64, b: f64) -> f64;
}

/// `sign(a) min(|a|, |b|)` when `a` and `b` share a sign: the most diffusive.
#[derive(Debug, Clone, Copy)]
pub struct Minmod;

/// Harmonic mean `2 a b / (a + b)` (van Leer 1974).
#[derive(Debug, Clone, Copy)]
pub struct VanLeer;

/// Monotonized central, `minmod(2a, (a + b)/2, 2b)` (van Leer 1977).
#[derive(Debug, Clone, Copy)]
pub struct MonotonizedCentral;

/// Roe's superbee, `max(minmod(2a, b), minmod(a, 2b))`: the least diffusive.
#[derive(Debug, Clone, Copy)]
pub struct Superbee;

/// Both strictly positive or both strictly negative (no product: it could underflow).
#[inline(always)]
fn same_sign(a: f64, b: f64) -> bool {
    ((a > 0.0) & (b > 0.0)) | ((a < 0.0) & (b < 0.0))
}

impl Limiter for Minmod {
    const NAME: &'static str = "minmod";
    #[inline(always)]
    fn slope(a: f64, b: f64) -> f64 {
        let m = a.abs().min(b.abs());
        if same_sign(a, b) {
            m.copysign(a)
        } else {
            0.0
        }
    }
}

impl Limiter for VanLeer {
    const NAME: &'static str = "van-leer";
    #[inline(always)]
    fn slope(a: f64, b: f64) -> f64 {
        if same_sign(a, b) {
            2.0 * (a * b) / (a + b)
        } else {
            0.0
        }
    }
}

impl Limiter for MonotonizedCentral {
    const NAME: &'static str = "mc";
    #[inline(always)]
    fn slope(a: f64, b: f64) -> f64 {
        let m = (2.0 * a.abs()).min(2.0 * b.abs()).min(0.5 * (a + b).abs());
        if same_sign(a, b) {
            m.copysign(a)
        } else {
            0.0
        }
    }
}

impl Limiter for Superbee {
    const NAME: &'static str = "superbee";
    #[inline(always)]
    fn slope(a: f64, b: f64) -> f64 {
        let (x, y) = (a.abs(), b.abs());
        let m = (2.0 * x).min(y).max(x.min(2.0 * y));
        if same_sign(a, b) {
            m.copysign(a)
        } else {
            0.0
        }
    }
}

/// The limiters by name, as on the command line and in TOML.
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Hash,
    PartialOrd,
    Ord,
    serde::Serialize,
    serde::Deserialize,
    clap::ValueEnum,
)]
#[serde(rename_all = "kebab-case")]
pub enum LimiterName {
    Minmod,
    #[serde(alias = "vanleer", alias = "van_leer")]
    #[value(alias = "vanleer", alias = "van_leer")]
    VanLeer,
    #[serde(alias = "monotonized-central")]
    #[value(alias = "monotonized-central")]
    Mc,
    Superbee,
}

impl LimiterName {
    pub const ALL: [LimiterName; 4] = [
        LimiterName::Minmod,
        LimiterName::VanLeer,
        LimiterName::Mc,
        LimiterName::Superbee,
    ];

    pub fn as_str(self) -> &'static str {
        match self {
            LimiterName::Minmod => Minmod::NAME,
            LimiterName::VanLeer => VanLeer::NAME,
            LimiterName::Mc => MonotonizedCentral::NAME,
            LimiterName::Superbee => Superbee::NAME,
        }
    }
}

/// What to do with the type behind a [`LimiterName`] ([`LimiterName::visit`]).
pub trait LimiterVisitor {
    type Output;
    fn limiter<L: Limiter>(self) -> Self::Output;
}

impl LimiterName {
    /// Hand the limiter's type to `v`.
    pub fn visit<V: LimiterVisitor>(self, v: V) -> V::Output {
        match self {
            LimiterName::Minmod => v.limiter::<Minmod>(),
            LimiterName::VanLeer => v.limiter::<VanLeer>(),
            LimiterName::Mc => v.limiter::<MonotonizedCentral>(),
            LimiterName::Superbee => v.limiter::<Superbee>(),
        }
    }
}

impl std::fmt::Display for LimiterName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Spatial order of the scheme.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
pub enum Order {
    /// Piecewise-constant states, forward Euler: the three-point scheme.
    First,
    /// MUSCL reconstruction of (rho, u, p) with a limiter, SSP-RK2 in time.
    Second,
    /// WENO5-Z face values in characteristic variables, SSP-RK3 in time
    /// (`--order 3`; fifth order in space, third in time).
    Third,
}

impl Order {
    pub fn number(self) -> u8 {
        match self {
            Order::First => 1,
            Order::Second => 2,
            Order::Third => 3,
        }
    }

    pub fn from_number(n: u8) -> Option<Self> {
        match n {
            1 => Some(Order::First),
            2 => Some(Order::Second),
            3 => Some(Order::Third),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check<L: Limiter>() {
        let values = [-3.0, -1.0, -0.25, -1e-300, 0.0, 1e-300, 0.3, 1.0, 2.0, 7.5];
        for &a in &values {
            for &b in &values {
                let s = L::slope(a, b);
                assert_eq!(
                    s.to_bits(),
                    L::slope(b, a).to_bits(),
                    "{} symmetric",
                    L::NAME
                );
                assert_eq!(L::slope(-b, -a), -s, "{} odd", L::NAME);
                if !same_sign(a, b) {
                    assert_eq!(s, 0.0, "{} zero at extrema", L::NAME);
                } else {
                    // TVD region (Sweby): the slope shares the sign and at most
                    // doubles the smaller difference, so W_j + s/2 stays between
                    // neighbours. (Van Leer's 2ab/(a+b) may underflow to 0 for
                    // differences near 1e-300.)
                    assert!(s == 0.0 || s.signum() == a.signum(), "{} sign", L::NAME);
                    assert!(
                        s.abs() <= 2.0 * a.abs().min(b.abs()) * (1.0 + 1e-15),
                        "{}",
                        L::NAME
                    );
                }
            }
        }
        // Consistency: a linear profile keeps its slope.
        assert!((L::slope(0.7, 0.7) - 0.7).abs() < 1e-15, "{}", L::NAME);
    }

    #[test]
    fn limiters_are_symmetric_odd_and_tvd() {
        check::<Minmod>();
        check::<VanLeer>();
        check::<MonotonizedCentral>();
        check::<Superbee>();
        assert_eq!(Minmod::slope(1.0, 3.0), 1.0);
        assert_eq!(VanLeer::slope(1.0, 3.0), 1.5);
        assert_eq!(MonotonizedCentral::slope(1.0, 3.0), 2.0);
        assert_eq!(Superbee::slope(1.0, 3.0), 2.0);
        assert_eq!(Superbee::slope(1.0, 1.5), 1.5);
    }
}
