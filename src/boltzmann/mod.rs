//! Boltzmann particles: a monatomic gas (gamma = 5/3) whose particles carry
//! three velocity components and collide (course ch. 2; issue 12's first
//! step: the space-homogeneous Boltzmann equation).
//!
//! - [`Ensemble`] holds equal-weight particle velocities; [`Moments`] are its
//!   density, velocity, temperature, stress and heat flux, and
//!   [`Moments::phi`] the course's distance from local equilibrium
//!   (eq. 5.5.22), the criterion of the particle-mode switch.
//! - [`collide`]: the collision step by Nanbu–Babovsky pairing (course
//!   sec. 2.2.2), Bird's no-time-counter scheme, or BGK relaxation, for
//!   Maxwell molecules or hard spheres.
//! - [`relaxation`]: `kfvs relax`, the space-homogeneous relaxation (two
//!   Maxwellians, course eq. 5.6.26, and the Bobylev–Krook–Wu solution) with
//!   its exact references.
//!
//! Units: particle mass m = 1 and gas constant R = 1, so the temperature is
//! `T = p / rho` and the mean speed of a Maxwellian `sqrt(8 T / pi)`.

pub mod collide;
pub mod relaxation;
pub mod tube;

use crate::error::{KfvsError, Result};

/// The molecular model: how the collision rate depends on the relative speed
/// `g` (course example 19, `k = |g|^alpha h(theta)`, with isotropic
/// scattering in the centre-of-mass frame for both).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "kebab-case")]
pub enum Molecules {
    /// `alpha = 0`: the rate does not depend on `g` (pseudo-Maxwell molecules
    /// with isotropic scattering, the model of the BKW solution).
    Maxwell,
    /// `alpha = 1`: rate `n sigma g`, the billiard balls.
    HardSpheres,
}

/// How the collision step is done.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "kebab-case")]
pub enum Collisions {
    /// Nanbu's scheme with Babovsky's pairing: particles paired without
    /// repetition, each pair collides with probability `dt k` (course
    /// sec. 2.2.2).
    NanbuBabovsky,
    /// Bird's no-time-counter scheme: a number of candidate pairs from the
    /// majorant of `sigma g`, each accepted with `sigma g / (sigma g)_max`.
    Bird,
    /// BGK relaxation: each particle is redrawn from the ensemble's
    /// Maxwellian with probability `1 - exp(-dt nu)`.
    Bgk,
}

impl Molecules {
    pub fn as_str(self) -> &'static str {
        match self {
            Molecules::Maxwell => "maxwell",
            Molecules::HardSpheres => "hard-spheres",
        }
    }
}

impl Collisions {
    pub fn as_str(self) -> &'static str {
        match self {
            Collisions::NanbuBabovsky => "nanbu-babovsky",
            Collisions::Bird => "bird",
            Collisions::Bgk => "bgk",
        }
    }
}

/// The collision law of one gas: the model and its one constant, fixed from
/// the mean free path `lambda` at a reference state (`rho_ref`, `t_ref`)
/// with Bird's definition `lambda = c_mean / nu` (Bird 1994, ch. 4), so
/// that both models have the collision frequency `nu_ref = c_mean / lambda`
/// there (`c_mean = sqrt(8 T / pi)`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Law {
    pub molecules: Molecules,
    /// Maxwell molecules: the rate constant `kappa` (pair rate `n kappa`);
    /// hard spheres: the cross-section `sigma` (pair rate `n sigma g`).
    pub constant: f64,
}

impl Law {
    /// The law whose collision frequency at (`rho_ref`, `t_ref`) is `nu_ref`.
    /// For hard spheres the mean relative speed of a Maxwellian is
    /// `sqrt(2) c_mean`, so `sigma = nu / (rho sqrt(2) c_mean)`, which is
    /// `lambda = 1 / (sqrt(2) n sigma)`, the hard-sphere mean free path.
    pub fn with_frequency(molecules: Molecules, nu_ref: f64, rho_ref: f64, t_ref: f64) -> Self {
        let constant = match molecules {
            Molecules::Maxwell => nu_ref / rho_ref,
            Molecules::HardSpheres => nu_ref / (rho_ref * 2f64.sqrt() * mean_speed(t_ref)),
        };
        Law {
            molecules,
            constant,
        }
    }

    /// `nu = c_mean / lambda` at the reference state, then [`Law::with_frequency`].
    pub fn with_mean_free_path(
        molecules: Molecules,
        lambda: f64,
        rho: f64,
        t: f64,
    ) -> Result<Self> {
        if !(lambda > 0.0 && lambda.is_finite()) {
            return Err(KfvsError::invalid(
                "mean_free_path",
                lambda,
                "a finite number > 0",
            ));
        }
        Ok(Self::with_frequency(
            molecules,
            mean_speed(t) / lambda,
            rho,
            t,
        ))
    }

    /// The rate `k(g)` at which one pair with relative speed `g` collides per
    /// unit density: `kappa` or `sigma g`.
    #[inline]
    pub fn pair_rate(&self, g: f64) -> f64 {
        match self.molecules {
            Molecules::Maxwell => self.constant,
            Molecules::HardSpheres => self.constant * g,
        }
    }

    /// The collision frequency of one particle in a Maxwellian gas of
    /// density `rho` and temperature `t`: `rho kappa`, or `rho sigma <g>` with
    /// `<g> = sqrt(2) c_mean = 4 sqrt(T / pi)`, the mean relative speed of a
    /// Maxwellian (Bird 1994, ch. 4).
    pub fn frequency(&self, rho: f64, t: f64) -> f64 {
        match self.molecules {
            Molecules::Maxwell => rho * self.constant,
            Molecules::HardSpheres => rho * self.constant * 2f64.sqrt() * mean_speed(t),
        }
    }
}

/// The mean speed of a Maxwellian, `sqrt(8 T / pi)` (R = 1).
pub fn mean_speed(t: f64) -> f64 {
    (8.0 * t / std::f64::consts::PI).sqrt()
}

/// Equal-weight particles in one cell of volume `volume`, each carrying mass
/// `weight`: density `rho = N weight / volume`.
#[derive(Debug, Clone, PartialEq)]
pub struct Ensemble {
    pub velocities: Vec<[f64; 3]>,
    pub weight: f64,
    pub volume: f64,
}

/// The moments of an ensemble (course sec. 5.5 with R = 1): density,
/// velocity, temperature `T = p / rho` with `p = tr(P) / 3`, the stress
/// `tau = P - p I` (traceless) and the heat flux
/// `q = 1/2 sum w (v - u) |v - u|^2 / V`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Moments {
    pub rho: f64,
    pub velocity: [f64; 3],
    pub temperature: f64,
    pub stress: [[f64; 3]; 3],
    pub heat_flux: [f64; 3],
    /// `sum w |v - u|^4 / (V rho)`, the fourth central moment per unit mass
    /// (`15 T^2` in equilibrium).
    pub fourth: f64,
    /// `sum w |v - u|^8 / (V rho)`, for the standard error of `fourth`.
    pub eighth: f64,
}

impl Ensemble {
    /// The total momentum and energy (`sum w v`, `sum w |v|^2 / 2`): what a
    /// collision step must keep.
    pub fn totals(&self) -> ([f64; 3], f64) {
        let mut m = [0.0; 3];
        let mut e = 0.0;
        for v in &self.velocities {
            for k in 0..3 {
                m[k] += self.weight * v[k];
            }
            e += 0.5 * self.weight * dot(v, v);
        }
        (m, e)
    }

    /// The density `N weight / volume`.
    pub fn rho(&self) -> f64 {
        self.velocities.len() as f64 * self.weight / self.volume
    }

    /// The moments ([`moments_of`]).
    pub fn moments(&self) -> Moments {
        moments_of(&self.velocities, self.rho())
    }
}

/// The mean velocity `sum v / N` of equal-weight particles.
pub fn mean_velocity(velocities: &[[f64; 3]]) -> [f64; 3] {
    let mut u = [0.0; 3];
    for v in velocities {
        for k in 0..3 {
            u[k] += v[k];
        }
    }
    u.map(|s| s / velocities.len() as f64)
}

/// The moments of equal-weight particles of density `rho`, in two passes
/// (the mean first, then central moments, so a large mean velocity costs no
/// accuracy in `T`).
pub fn moments_of(velocities: &[[f64; 3]], rho: f64) -> Moments {
    let n = velocities.len() as f64;
    let u = mean_velocity(velocities);
    let mut p = [[0.0; 3]; 3];
    let mut q = [0.0; 3];
    let (mut fourth, mut eighth) = (0.0, 0.0);
    for v in velocities {
        let c = [v[0] - u[0], v[1] - u[1], v[2] - u[2]];
        let c2 = dot(&c, &c);
        for i in 0..3 {
            for j in 0..3 {
                p[i][j] += c[i] * c[j];
            }
            q[i] += 0.5 * c[i] * c2;
        }
        fourth += c2 * c2;
        eighth += (c2 * c2) * (c2 * c2);
    }
    // Per unit volume: each particle carries mass rho / N.
    let per_volume = rho / n;
    let pressure = (p[0][0] + p[1][1] + p[2][2]) / 3.0 * per_volume;
    let mut stress = p.map(|row| row.map(|x| x * per_volume));
    for (i, row) in stress.iter_mut().enumerate() {
        row[i] -= pressure;
    }
    Moments {
        rho,
        velocity: u,
        temperature: pressure / rho,
        stress,
        heat_flux: q.map(|x| x * per_volume),
        fourth: fourth / n,
        eighth: eighth / n,
    }
}

impl Moments {
    /// The distance from local equilibrium of the course's eq. 5.5.22 (R = 1):
    /// `||phi|| = (2 |q|^2 / (5 rho^2 T^3) + ||tau||^2 / (2 rho^2 T^2))^(1/2)`,
    /// from Grad's 13-moment expansion `f = f_M (1 + phi)` (eq. 5.5.21), so
    /// it sees only heat flux and stress (not, e.g., the fourth moment).
    /// Zero for a Maxwellian; from `N` particles its noise floor is of order
    /// `N^(-1/2)`.
    pub fn phi(&self) -> f64 {
        let (rho, t) = (self.rho, self.temperature);
        let q2 = dot(&self.heat_flux, &self.heat_flux);
        let tau2: f64 = self.stress.iter().flatten().map(|x| x * x).sum();
        (2.0 * q2 / (5.0 * rho * rho * t * t * t) + tau2 / (2.0 * rho * rho * t * t)).sqrt()
    }
}

#[inline]
pub(crate) fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
