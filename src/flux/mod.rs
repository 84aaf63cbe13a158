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

pub mod gks;
pub mod godunov;
pub mod hllc;
pub mod kaniel;
pub mod maxwell;
pub mod sanders_prendergast;
pub mod sanders_prendergast_stable;

pub use gks::Gks;
pub use godunov::Godunov;
pub use hllc::Hllc;
pub use kaniel::Kaniel;
pub use maxwell::Maxwell;
pub use sanders_prendergast::SandersPrendergast;
pub use sanders_prendergast_stable::SandersPrendergastStable;

use crate::equations::{FaceFlux, FaceState, Tangent};
use crate::gas::{Conserved, Gas, Primitive};
use crate::scheme::Step;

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
    /// Other names accepted for it on the command line and in TOML.
    const ALIASES: &'static [&'static str] = &[];
    /// Largest `|xi|` a molecule is given credit for in the time step:
    /// `dt (|u| + XI_MAX sqrt(T)) <= CFL dx`. Exact support bound for bounded
    /// distributions; a convention for Maxwell, a stability bound for
    /// sanders-prendergast-stable (documented there).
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

/// The split fluxes of one cell normal to one face, in the face frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SplitFlux<T = ()> {
    pub plus: FaceFlux<T>,
    pub minus: FaceFlux<T>,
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

/// One half of the kinetic flux from its moments (KINETIC.md, "half-range
/// moments"): mass, normal momentum, energy.
#[inline(always)]
pub(crate) fn half_flux(rho: f64, u: f64, a: f64, t: f64, internal: f64, m: &Moments) -> [f64; 3] {
    let mass = rho * (u * m.m0 + a * m.m1);
    let u2 = u * u;
    let mom = rho * (u2 * m.m0 + 2.0 * u * a * m.m1 + t * m.m2);
    let energy =
        0.5 * rho * (u2 * u * m.m0 + 3.0 * u2 * a * m.m1 + 3.0 * u * t * m.m2 + a * t * m.m3)
            + internal * mass;
    [mass, mom, energy]
}

/// `F+` and `F-` normal to a face of a cell with density `rho`, velocity
/// `u_n` across the face and `u_t` along it, temperature `T = p/rho`, for any
/// `1 < gamma <= 3` (KINETIC.md; Mandal & Deshpande, Computers & Fluids 23,
/// 1994, the 1D split fluxes generalised to any half-range moments; KINETIC.md
/// "2D, face normal x" for the tangential part). Only the normal velocity is
/// split: the molecules carry the tangential velocity, so `F+_{m_t} = u_t
/// F+_mass`, and its kinetic energy `|u_t|^2 / 2` joins `I` in the energy line.
/// With no tangential component (1D) it is the 1D assembly bit for bit.
///
/// Limits: needs `rho > 0`, `T > 0` (checked by the caller once per step).
#[inline(always)]
pub fn split_flux<S: Splitting, T: Tangent>(
    c: &SplitConstants,
    rho: f64,
    u_n: f64,
    u_t: T,
    temperature: f64,
) -> SplitFlux<T> {
    let internal = u_t.plus_half_square(c.internal_per_t * temperature);
    let t = temperature;
    let inv_a = 1.0 / t.sqrt();
    let a = t * inv_a;
    let s = u_n * inv_a;
    let m = S::half_moments(s);
    let face = |[mass, mom_n, energy]: [f64; 3]| FaceFlux {
        mass,
        mom_n,
        mom_t: u_t.scaled(mass),
        energy,
    };
    SplitFlux {
        plus: face(half_flux(rho, u_n, a, t, internal, &m.plus)),
        minus: face(half_flux(rho, u_n, a, t, internal, &m.minus)),
    }
}

/// An interface flux from the two states next to a face, in the face frame:
/// the classical approximate and exact Riemann solvers, and any flux that is
/// not a sum of per-cell halves. `dt` is the step (or stage) the flux is used
/// for, for fluxes that depend on it (gas-kinetic); others ignore it.
pub trait InterfaceFlux: Copy + Send + Sync + 'static {
    /// The name used on the command line, in TOML, file names and legends.
    const NAME: &'static str;
    /// Other names accepted for it.
    const ALIASES: &'static [&'static str] = &[];
    /// The constants of the flux for one gas (computed once per run).
    fn new(gas: Gas) -> Self;
    /// The speed coefficient `k` of the time step `dt = CFL dx / max(|u| + k
    /// sqrt(T))`; `sqrt(gamma)` gives `|u| + c` (Toro eq. 6.17).
    fn speed_coefficient(gas: Gas) -> f64 {
        gas.gamma.sqrt()
    }
    /// The flux through the face between `left` and `right` (admissible,
    /// checked once per stage by the caller; a flux that cannot be evaluated
    /// returns [`FaceFlux::nan`]).
    fn flux<T: Tangent>(&self, left: &FaceState<T>, right: &FaceState<T>, dt: f64) -> FaceFlux<T>;
}

/// A gas-kinetic flux: the face's distribution evolved by the BGK equation
/// over the step. Its second order takes the cells' slopes and evolves them
/// in time itself, so it runs in one stage (forward Euler, no SSP-RK2); its
/// collisionless limit is a kinetic splitting, the positivity-preserving flux
/// the first-order correction ([`crate::scheme::correction`]) falls back to.
pub trait GasKinetic: InterfaceFlux {
    /// The flux through the face from each side's centre state and face
    /// value over `step`.
    fn flux_second_order<T: Tangent>(
        &self,
        left: &Side<T>,
        right: &Side<T>,
        step: Step,
    ) -> FaceFlux<T>;
    /// The collisionless limit (`tau -> infinity`) between two cell states
    /// (with their temperatures, as the cells' stencils carry them).
    fn flux_collisionless<T: Tangent>(
        &self,
        left: &FaceState<T>,
        right: &FaceState<T>,
    ) -> FaceFlux<T>;
}

/// One side of a face at second order: the cell's centre state and its
/// reconstructed value at this face.
#[derive(Debug, Clone, Copy, Default)]
pub struct Side<T> {
    pub centre: FaceState<T>,
    pub face: FaceState<T>,
}

/// The 1D flux of an interface flux between two primitive states.
pub fn flux_1d<F: InterfaceFlux>(flux: &F, left: &Primitive, right: &Primitive) -> Conserved {
    let state = |w: &Primitive| FaceState::new(w.rho, w.u, (), w.p);
    let f = flux.flux(&state(left), &state(right), 0.0);
    Conserved::new(f.mass, f.mom_n, f.energy)
}

/// Why the particle mode refuses a flux that has no molecules.
pub fn particle_refusal_reason(name: &str) -> String {
    format!(
        "particle mode needs a kinetic splitting ({}): {name} has no molecules",
        FluxName::names(true)
    )
}

/// The refusal of a flux that has no molecules in the particle mode.
pub fn particle_refusal(name: &str) -> crate::error::KfvsError {
    crate::error::KfvsError::invalid("flux (particle mode)", name, particle_refusal_reason(name))
}

/// What to do with the type behind a [`FluxName`] ([`FluxName::visit`]): the
/// one place where a run-time flux name becomes monomorphized code.
pub trait FluxVisitor {
    type Output;
    fn splitting<S: Splitting>(self) -> Self::Output;
    fn interface<F: InterfaceFlux>(self) -> Self::Output;
    /// A gas-kinetic flux: by default as any interface flux.
    fn gas_kinetic<G: GasKinetic>(self) -> Self::Output
    where
        Self: Sized,
    {
        self.interface::<G>()
    }
}

/// The flux table: each flux once, with its type. Everything that lists or
/// dispatches on fluxes (names, aliases, `all`, CLI help, the time step, the
/// monomorphized kernels, tests, studies) comes from here, so a new flux is its
/// file plus one line below. `variants` are splittings accepted by name but left
/// out of `all` (and of the defaults and the "every flux" tests): a variant of a
/// flux above, run beside it on request.
macro_rules! flux_table {
    (
        splittings { $($s_variant:ident => $s_type:ty),* $(,)? }
        interface { $($i_variant:ident => $i_type:ty),* $(,)? }
        gas_kinetic { $($g_variant:ident => $g_type:ty),* $(,)? }
        variants { $($v_variant:ident => $v_type:ty),* $(,)? }
    ) => {
        /// The interface fluxes a user can choose: the kinetic splittings and the
        /// classical Riemann-solver fluxes.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum FluxName {
            $($s_variant,)*
            $($i_variant,)*
            $($g_variant,)*
            $($v_variant,)*
        }

        impl FluxName {
            /// Every flux of `all`, splittings first, in table order.
            pub const ALL: &'static [FluxName] =
                &[$(FluxName::$s_variant,)* $(FluxName::$i_variant,)* $(FluxName::$g_variant,)*];
            /// [`Self::ALL`] and the variants: every flux a name selects.
            pub const EVERY: &'static [FluxName] =
                &[$(FluxName::$s_variant,)* $(FluxName::$i_variant,)* $(FluxName::$g_variant,)* $(FluxName::$v_variant,)*];

            /// The name used on the command line, in TOML, file names and legends.
            pub fn as_str(self) -> &'static str {
                match self {
                    $(FluxName::$s_variant => <$s_type as Splitting>::NAME,)*
                    $(FluxName::$i_variant => <$i_type as InterfaceFlux>::NAME,)*
                    $(FluxName::$g_variant => <$g_type as InterfaceFlux>::NAME,)*
                    $(FluxName::$v_variant => <$v_type as Splitting>::NAME,)*
                }
            }

            /// Other accepted names.
            pub fn aliases(self) -> &'static [&'static str] {
                match self {
                    $(FluxName::$s_variant => <$s_type as Splitting>::ALIASES,)*
                    $(FluxName::$i_variant => <$i_type as InterfaceFlux>::ALIASES,)*
                    $(FluxName::$g_variant => <$g_type as InterfaceFlux>::ALIASES,)*
                    $(FluxName::$v_variant => <$v_type as Splitting>::ALIASES,)*
                }
            }

            /// Whether the flux is a kinetic splitting (molecules: particle mode,
            /// and `gamma <= 3`).
            pub fn is_kinetic(self) -> bool {
                match self {
                    $(FluxName::$s_variant => true,)*
                    $(FluxName::$i_variant => false,)*
                    $(FluxName::$g_variant => false,)*
                    $(FluxName::$v_variant => true,)*
                }
            }

            /// The speed coefficient `k` of the time step `dt = CFL dx / max(|u| + k sqrt(T))`:
            /// the splitting's `XI_MAX`, or the interface flux's own (`sqrt(gamma)`, so
            /// `|u| + c`, Toro eq. 6.17, for the Riemann solvers).
            pub fn speed_coefficient(self, gas: Gas) -> f64 {
                match self {
                    $(FluxName::$s_variant => <$s_type as Splitting>::XI_MAX,)*
                    $(FluxName::$i_variant => <$i_type as InterfaceFlux>::speed_coefficient(gas),)*
                    $(FluxName::$g_variant => <$g_type as InterfaceFlux>::speed_coefficient(gas),)*
                    $(FluxName::$v_variant => <$v_type as Splitting>::XI_MAX,)*
                }
            }

            /// Whether the flux's second order takes one stage (the gas-kinetic
            /// fluxes, [`GasKinetic`]; MUSCL + SSP-RK2 otherwise).
            pub fn one_stage(self) -> bool {
                match self {
                    $(FluxName::$s_variant => false,)*
                    $(FluxName::$i_variant => false,)*
                    $(FluxName::$g_variant => true,)*
                    $(FluxName::$v_variant => false,)*
                }
            }

            /// Hand the flux's type to `v`.
            pub fn visit<V: FluxVisitor>(self, v: V) -> V::Output {
                match self {
                    $(FluxName::$s_variant => v.splitting::<$s_type>(),)*
                    $(FluxName::$i_variant => v.interface::<$i_type>(),)*
                    $(FluxName::$g_variant => v.gas_kinetic::<$g_type>(),)*
                    $(FluxName::$v_variant => v.splitting::<$v_type>(),)*
                }
            }
        }
    };
}

flux_table! {
    splittings {
        Kaniel => Kaniel,
        Maxwell => Maxwell,
        SandersPrendergast => SandersPrendergast,
    }
    interface {
        Godunov => Godunov,
        Hllc => Hllc,
    }
    gas_kinetic {
        Gks => Gks,
    }
    variants {
        SandersPrendergastStable => SandersPrendergastStable,
    }
}

impl FluxName {
    /// The kinetic splittings (the fluxes the particle mode can run).
    pub fn kinetic() -> impl Iterator<Item = FluxName> {
        Self::ALL.iter().copied().filter(|f| f.is_kinetic())
    }

    /// Names and aliases accepted on the command line and in TOML, for messages
    /// and help: `kaniel (alias uniform), ..., or all`.
    pub fn valid() -> String {
        let names: Vec<String> = Self::EVERY
            .iter()
            .map(|f| match f.aliases() {
                [] => f.as_str().to_string(),
                a => format!("{} (alias {})", f.as_str(), a.join(", ")),
            })
            .collect();
        format!("{}, or all", names.join(", "))
    }

    /// The names of the kinetic splittings (`kinetic`) or of the other fluxes,
    /// comma-separated.
    pub fn names(kinetic: bool) -> String {
        let names: Vec<&str> = Self::ALL
            .iter()
            .filter(|f| f.is_kinetic() == kinetic)
            .map(|f| f.as_str())
            .collect();
        names.join(", ")
    }

    /// Help text of a `--flux` option: `lead`, then the accepted names.
    pub fn help(lead: &str) -> String {
        format!("{lead}: {}", Self::valid())
    }

    /// Parse one name (or alias).
    pub fn parse(name: &str) -> Option<FluxName> {
        let name = name.trim().to_ascii_lowercase();
        Self::EVERY
            .iter()
            .copied()
            .find(|f| f.as_str() == name || f.aliases().contains(&name.as_str()))
    }

    /// The message for an unknown flux `name`: the valid names and aliases,
    /// and the nearest one.
    pub fn unknown(name: &str) -> String {
        let text = format!("unknown flux {name:?}: valid are {}", Self::valid());
        let names = Self::EVERY
            .iter()
            .flat_map(|f| std::iter::once(f.as_str()).chain(f.aliases().iter().copied()));
        crate::error::with_hint(text, name, names.chain(["all"]))
    }

    /// Parse a comma-separated list, or `all`.
    pub fn parse_list(list: &str) -> Result<Vec<FluxName>, String> {
        let mut out = Vec::new();
        for name in list.split(',') {
            let found: Vec<FluxName> = if name.trim().eq_ignore_ascii_case("all") {
                Self::ALL.to_vec()
            } else {
                vec![FluxName::parse(name).ok_or_else(|| Self::unknown(name.trim()))?]
            };
            for f in found {
                if !out.contains(&f) {
                    out.push(f);
                }
            }
        }
        if out.is_empty() {
            return Err(format!("empty flux list: valid are {}", Self::valid()));
        }
        Ok(out)
    }
}

impl std::fmt::Display for FluxName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl serde::Serialize for FluxName {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.as_str())
    }
}

impl<'de> serde::Deserialize<'de> for FluxName {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = String::deserialize(d)?;
        FluxName::parse(&name).ok_or_else(|| serde::de::Error::custom(FluxName::unknown(&name)))
    }
}

#[cfg(test)]
mod tests;
