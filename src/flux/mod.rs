//! Kinetic flux-vector splittings and the interface fluxes built from them.
//!
//! A splitting is a symmetric velocity density `f*(xi)` with `int f* = 1` and
//! `int xi^2 f* = 1`; the molecules of a cell move with `v = u + sqrt(T) xi`.
//! All a splitting supplies is its half-range moments
//! `M_k^+(s) = int_{xi > -s} xi^k f*(xi) dxi` and `M_k^-(s) = int_{xi < -s} ...`,
//! `k = 0..3`, at `s = u / sqrt(T)` ([`Splitting::half_moments`]). The split fluxes
//! `F+` and `F-` of a cell are then assembled for any gamma by one function,
//! [`split_flux`] (Deshpande 1986; Mandal & Deshpande 1994; KINETIC.md):
//!
//! ```text
//! F_mass   = rho (u M0 + a M1)
//! F_mom    = rho (u^2 M0 + 2 u a M1 + T M2)
//! F_energy = rho/2 (u^3 M0 + 3 u^2 a M1 + 3 u T M2 + a^3 M3) + I F_mass
//! ```
//!
//! with `a = sqrt(T)`, `T = p / rho` and `I = T/(gamma - 1) - T/2` the energy of
//! the degrees of freedom that the normal velocity does not carry. `I >= 0` needs
//! `gamma <= 3`: the kinetic splittings are defined for `1 < gamma <= 3` only.
//!
//! Both halves are evaluated with the same formula (never as `F - F+`), and every
//! splitting computes its minus moments as the mirror image of its plus moments,
//! so that `F-(U) = -R F+(R U)` (R flips the velocity) holds bit for bit, and
//! mirror-image problems give mirror-image solutions to round-off.

pub mod godunov;
pub mod kaniel;
pub mod maxwell;
pub mod sanders_prendergast;

pub use godunov::Godunov;
pub use kaniel::Kaniel;
pub use maxwell::Maxwell;
pub use sanders_prendergast::SandersPrendergast;

use crate::gas::{Conserved, Gas, Primitive};

/// The four moments `M0..M3` of one half of a velocity density.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Moments {
    pub m0: f64,
    pub m1: f64,
    pub m2: f64,
    pub m3: f64,
}

impl Moments {
    /// `(-1)^k M_k`: the moments of the mirror-image half (`xi -> -xi`).
    #[inline(always)]
    pub fn mirrored(self) -> Self {
        Self {
            m0: self.m0,
            m1: -self.m1,
            m2: self.m2,
            m3: -self.m3,
        }
    }
}

/// Moments of both halves, `xi > -s` (`plus`) and `xi < -s` (`minus`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HalfMoments {
    pub plus: Moments,
    pub minus: Moments,
}

/// A velocity distribution for kinetic flux-vector splitting.
///
/// Implementors supply half-range moments only; everything else is shared.
/// The moments of `minus` at `s` must be, bit for bit, `(-1)^k` times the
/// moments of `plus` at `-s` (the mirror identity), and `plus + minus` must be
/// the full moments `(1, 0, 1, 0)` to round-off.
pub trait Splitting: Copy + Send + Sync + 'static {
    /// The name used on the command line, in TOML, file names and legends.
    const NAME: &'static str;
    /// Largest `|xi|` a molecule is given credit for in the time step:
    /// `dt (|u| + XI_MAX sqrt(T)) <= CFL dx`. Exact support bound for bounded
    /// distributions; a convention for Maxwell (documented there).
    const XI_MAX: f64;
    /// Half-range moments at `s = u / sqrt(T)`.
    fn half_moments(s: f64) -> HalfMoments;

    /// The particle sampler beside the moments: the inverse distribution
    /// function of `f*`, the `xi` below which a fraction `q` of the molecules
    /// lie, for `0 < q < 1`. Uniform or low-discrepancy points in `q` mapped
    /// through it are samples of `f*` (inverse transform sampling).
    fn inverse_cdf(q: f64) -> f64;

    /// A discrete `f*` lists its beams `(xi, weight)` here (weights summing to
    /// 1), and particle sampling then gives every beam its exact weight instead
    /// of drawing beam velocities at random; empty for a density.
    const BEAMS: &'static [(f64, f64)] = &[];

    /// Largest `|xi|` the particle samplers produce in practice: the support for
    /// bounded densities, the quantile of the smallest `q` used (`2^-53`) for
    /// Maxwell. It sizes how far a particle can fly in one step (the step grows
    /// the reach if a moment-matched sample goes further).
    const XI_SAMPLE_MAX: f64 = Self::XI_MAX;
}

/// The split fluxes of one cell.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SplitFlux {
    pub plus: Conserved,
    pub minus: Conserved,
}

/// Per-gas constants of the split-flux assembly, computed once per run.
#[derive(Debug, Clone, Copy)]
pub struct SplitConstants {
    /// `I / T = 1/(gamma - 1) - 1/2`: internal energy per unit mass and temperature
    /// that the normal velocity does not carry (0 for gamma = 3).
    pub internal_per_t: f64,
}

impl SplitConstants {
    pub fn new(gas: Gas) -> Self {
        Self {
            internal_per_t: 1.0 / (gas.gamma - 1.0) - 0.5,
        }
    }
}

/// One half of the kinetic flux from its moments (KINETIC.md, "half-range moments").
#[inline(always)]
fn half_flux(rho: f64, u: f64, a: f64, t: f64, internal: f64, m: &Moments) -> Conserved {
    let mass = rho * (u * m.m0 + a * m.m1);
    let u2 = u * u;
    let mom = rho * (u2 * m.m0 + 2.0 * u * a * m.m1 + t * m.m2);
    let energy =
        0.5 * rho * (u2 * u * m.m0 + 3.0 * u2 * a * m.m1 + 3.0 * u * t * m.m2 + a * t * m.m3)
            + internal * mass;
    Conserved::new(mass, mom, energy)
}

/// `F+` and `F-` of a cell with density, velocity and temperature `T = p/rho`, for any
/// `1 < gamma <= 3` (KINETIC.md; Mandal & Deshpande, Computers & Fluids 23, 1994,
/// eqs. for the 1D split fluxes, generalised to any half-range moments).
///
/// Limits: needs `rho > 0`, `T > 0` (checked by the caller once per step).
#[inline(always)]
pub fn split_flux<S: Splitting>(c: &SplitConstants, rho: f64, u: f64, t: f64) -> SplitFlux {
    split_flux_carrying::<S>(rho, u, t, c.internal_per_t * t)
}

/// The 1D assembly with the energy per unit mass `internal` that the molecules
/// carry besides their normal kinetic energy.
#[inline(always)]
fn split_flux_carrying<S: Splitting>(rho: f64, u: f64, t: f64, internal: f64) -> SplitFlux {
    let inv_a = 1.0 / t.sqrt();
    let a = t * inv_a;
    let s = u * inv_a;
    let m = S::half_moments(s);
    SplitFlux {
        plus: half_flux(rho, u, a, t, internal, &m.plus),
        minus: half_flux(rho, u, a, t, internal, &m.minus),
    }
}

/// A flux through a face of a 2D grid in the face's frame: mass, normal and
/// tangential momentum, energy.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct NormalFlux {
    pub mass: f64,
    pub mom_normal: f64,
    pub mom_tangential: f64,
    pub energy: f64,
}

impl std::ops::Add for NormalFlux {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self {
            mass: self.mass + o.mass,
            mom_normal: self.mom_normal + o.mom_normal,
            mom_tangential: self.mom_tangential + o.mom_tangential,
            energy: self.energy + o.energy,
        }
    }
}

/// The split fluxes of one 2D cell normal to one family of faces.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SplitFlux2d {
    pub plus: NormalFlux,
    pub minus: NormalFlux,
}

/// `F+` and `F-` normal to a face of a 2D cell with density `rho`, velocity
/// `u_normal` across the face and `u_tangential` along it, temperature `T`
/// (KINETIC.md, "2D, face normal x"): only the normal velocity is split; the
/// molecules carry the tangential velocity, so `F+_{m_t} = u_t F+_mass`, and
/// its kinetic energy `u_t^2 / 2` joins `I` in the energy line. It is the 1D
/// assembly ([`split_flux`]) with `I + u_t^2/2`, not a copy of it: for
/// `u_t = 0` it gives the 1D fluxes bit for bit (`I + 0 = I`).
///
/// Limits: as [`split_flux`], `rho > 0`, `T > 0`, `1 < gamma <= 3`.
#[inline(always)]
pub fn split_flux_2d<S: Splitting>(
    c: &SplitConstants,
    rho: f64,
    u_normal: f64,
    u_tangential: f64,
    t: f64,
) -> SplitFlux2d {
    let internal = c.internal_per_t * t + 0.5 * u_tangential * u_tangential;
    let f = split_flux_carrying::<S>(rho, u_normal, t, internal);
    let face = |h: Conserved| NormalFlux {
        mass: h.rho,
        mom_normal: h.mom,
        mom_tangential: u_tangential * h.rho,
        energy: h.e_total,
    };
    SplitFlux2d {
        plus: face(f.plus),
        minus: face(f.minus),
    }
}

/// The exact 2D Euler flux normal to a face, `(rho u_n, rho u_n^2 + p,
/// rho u_n u_t, u_n (E + p))` (Toro eq. 3.68, rotated to the face), of the state
/// `(rho, u_n, u_t, p)`.
pub fn euler_flux_2d(gas: Gas, rho: f64, u_normal: f64, u_tangential: f64, p: f64) -> NormalFlux {
    let e_total =
        p / (gas.gamma - 1.0) + 0.5 * rho * (u_normal * u_normal + u_tangential * u_tangential);
    NormalFlux {
        mass: rho * u_normal,
        mom_normal: rho * u_normal * u_normal + p,
        mom_tangential: rho * u_normal * u_tangential,
        energy: u_normal * (e_total + p),
    }
}

/// `split_flux` of a primitive state.
pub fn split_flux_of<S: Splitting>(gas: Gas, w: &Primitive) -> SplitFlux {
    split_flux::<S>(&SplitConstants::new(gas), w.rho, w.u, w.p / w.rho)
}

/// The interface fluxes a user can choose: the three kinetic splittings and the
/// exact-solver Godunov flux as the classical reference.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "kebab-case")]
pub enum FluxName {
    Kaniel,
    Maxwell,
    SandersPrendergast,
    Godunov,
}

impl FluxName {
    pub const ALL: [FluxName; 4] = [
        FluxName::Kaniel,
        FluxName::Maxwell,
        FluxName::SandersPrendergast,
        FluxName::Godunov,
    ];

    pub fn as_str(self) -> &'static str {
        match self {
            FluxName::Kaniel => Kaniel::NAME,
            FluxName::Maxwell => Maxwell::NAME,
            FluxName::SandersPrendergast => SandersPrendergast::NAME,
            FluxName::Godunov => "godunov",
        }
    }

    /// Whether the flux is a kinetic splitting (and so needs `gamma <= 3`).
    pub fn is_kinetic(self) -> bool {
        !matches!(self, FluxName::Godunov)
    }

    /// The speed coefficient `k` of the time step `dt = CFL dx / max(|u| + k sqrt(T))`:
    /// the splitting's `XI_MAX`, or `sqrt(gamma)` (so `|u| + c`, Toro eq. 6.17) for Godunov.
    pub fn speed_coefficient(self, gas: Gas) -> f64 {
        match self {
            FluxName::Kaniel => Kaniel::XI_MAX,
            FluxName::Maxwell => Maxwell::XI_MAX,
            FluxName::SandersPrendergast => SandersPrendergast::XI_MAX,
            FluxName::Godunov => gas.gamma.sqrt(),
        }
    }

    /// Names and aliases accepted on the command line and in TOML.
    pub const VALID: &'static str =
        "kaniel, maxwell, sanders-prendergast (alias sp), godunov (alias exact-godunov), or all";

    /// Parse one name (or alias).
    pub fn parse(name: &str) -> Option<FluxName> {
        match name.trim().to_ascii_lowercase().as_str() {
            "kaniel" | "uniform" => Some(FluxName::Kaniel),
            "maxwell" | "efm" => Some(FluxName::Maxwell),
            "sanders-prendergast" | "sanders_prendergast" | "sp" | "three-delta" => {
                Some(FluxName::SandersPrendergast)
            }
            "godunov" | "exact-godunov" => Some(FluxName::Godunov),
            _ => None,
        }
    }

    /// Parse a comma-separated list, or `all`.
    pub fn parse_list(list: &str) -> Result<Vec<FluxName>, String> {
        let mut out = Vec::new();
        for name in list.split(',') {
            if name.trim().eq_ignore_ascii_case("all") {
                for f in FluxName::ALL {
                    if !out.contains(&f) {
                        out.push(f);
                    }
                }
                continue;
            }
            let f = FluxName::parse(name).ok_or_else(|| {
                format!(
                    "unknown flux {:?}: valid are {}",
                    name.trim(),
                    FluxName::VALID
                )
            })?;
            if !out.contains(&f) {
                out.push(f);
            }
        }
        if out.is_empty() {
            return Err(format!("empty flux list: valid are {}", FluxName::VALID));
        }
        Ok(out)
    }
}

impl std::fmt::Display for FluxName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

#[cfg(test)]
mod tests;
