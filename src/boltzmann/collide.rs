//! The collision step of the space-homogeneous Boltzmann equation
//! `f_t = Q(f)` on one ensemble, for one time step `dt` (course sec. 2.2.2;
//! in a cell of a space-inhomogeneous run the same step follows the free
//! flight, course sec. 2.2.3 with the cell kernel `beta_h`).
//!
//! Every binary collision keeps the pair's centre-of-mass velocity
//! `G = (v + w) / 2` and relative speed `g = |v - w|` and turns the relative
//! velocity into a direction `omega` drawn uniformly on the sphere:
//! `v' = G + g omega / 2`, `w' = G - g omega / 2` (isotropic scattering: the
//! hard-sphere law, and pseudo-Maxwell molecules). So each collision keeps
//! momentum and energy to round-off, and so does every scheme here.

use super::{dot, mean_velocity, moments_of, Collisions, Law};
use crate::particles::sampling::CellRng;
use crate::special::inverse_normal::inverse_normal_cdf;

/// What one collision step did.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CollisionStats {
    /// Pairs that collided (BGK: particles redrawn).
    pub collisions: u64,
    /// Pairs examined (Nanbu–Babovsky: all pairs; Bird: the candidates).
    pub candidates: u64,
    /// Nanbu–Babovsky pairs whose probability `dt rho k(g)` exceeded 1 and
    /// was cut to 1 (the time-step restriction of course eq. 2.2.19 broken
    /// for them: take a smaller `dt` if this is not rare).
    pub clipped: u64,
}

impl CollisionStats {
    pub fn merge(self, o: Self) -> Self {
        CollisionStats {
            collisions: self.collisions + o.collisions,
            candidates: self.candidates + o.candidates,
            clipped: self.clipped + o.clipped,
        }
    }
}

/// A unit vector uniform on the sphere: `cos theta = 2 u1 - 1`,
/// `phi = 2 pi u2` (course ch. 1.2, inverse distribution functions).
#[inline]
fn direction(rng: &mut CellRng) -> [f64; 3] {
    let (u1, u2) = (rng.unit(), rng.unit());
    let cos_theta = 2.0 * u1 - 1.0;
    let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
    let (s, c) = (2.0 * std::f64::consts::PI * u2).sin_cos();
    [sin_theta * c, sin_theta * s, cos_theta]
}

/// The binary collision of particles `a` and `b` (see the module doc).
#[inline]
fn collide_pair(v: &mut [[f64; 3]], a: usize, b: usize, omega: [f64; 3]) {
    let (va, vb) = (v[a], v[b]);
    let rel = [va[0] - vb[0], va[1] - vb[1], va[2] - vb[2]];
    let half_g = 0.5 * dot(&rel, &rel).sqrt();
    for k in 0..3 {
        let centre = 0.5 * (va[k] + vb[k]);
        v[a][k] = centre + half_g * omega[k];
        v[b][k] = centre - half_g * omega[k];
    }
}

#[inline]
fn relative_speed(v: &[[f64; 3]], a: usize, b: usize) -> f64 {
    let rel = [v[a][0] - v[b][0], v[a][1] - v[b][1], v[a][2] - v[b][2]];
    dot(&rel, &rel).sqrt()
}

/// One collision step of scheme `scheme` with law `law` on the equal-weight
/// particles `v` of one cell, of density `rho`; `order` is scratch (no
/// allocation once it has the cell's length).
pub fn collide(
    scheme: Collisions,
    v: &mut [[f64; 3]],
    rho: f64,
    law: &Law,
    dt: f64,
    rng: &mut CellRng,
    order: &mut Vec<usize>,
) -> CollisionStats {
    match scheme {
        Collisions::NanbuBabovsky => nanbu_babovsky(v, rho, law, dt, rng, order),
        Collisions::Bird => bird(v, rho, law, dt, rng),
        Collisions::Bgk => bgk(v, rho, law, dt, rng, order),
    }
}

/// Nanbu's scheme with Babovsky's pairing (course sec. 2.2.2): a random
/// permutation splits the particles into `N / 2` disjoint pairs (an odd one
/// out waits), and each pair collides with probability `dt rho k(g)`, the
/// explicit step `f + dt Q(f)` of eq. 2.2.17 in measure form (eq. 2.2.20).
/// Each particle collides at the rate `rho k`, first order in `dt`; pairing
/// without repetition keeps momentum and energy in every step.
pub fn nanbu_babovsky(
    v: &mut [[f64; 3]],
    rho: f64,
    law: &Law,
    dt: f64,
    rng: &mut CellRng,
    order: &mut Vec<usize>,
) -> CollisionStats {
    let n = v.len();
    shuffle(order, n, rng);
    let mut stats = CollisionStats::default();
    for pair in order.chunks_exact(2) {
        let (a, b) = (pair[0], pair[1]);
        let p = dt * rho * law.pair_rate(relative_speed(v, a, b));
        stats.candidates += 1;
        stats.clipped += u64::from(p > 1.0);
        if rng.unit() < p {
            let omega = direction(rng);
            collide_pair(v, a, b, omega);
            stats.collisions += 1;
        }
    }
    stats
}

/// Bird's no-time-counter scheme (Bird 1994, ch. 11): with `k_max` a bound
/// of `k(g)` over all pairs, `(N - 1) rho k_max dt / 2` candidate pairs
/// (rounded at random, so the mean is exact) are drawn with repetition and
/// each collides with probability `k(g) / k_max`. Here `k_max` is the exact
/// bound from `g <= 2 max |v - u|`, so no pair is under-counted (Bird updates
/// a running estimate instead); each particle collides at the rate
/// `(N - 1) / N rho k`.
pub fn bird(v: &mut [[f64; 3]], rho: f64, law: &Law, dt: f64, rng: &mut CellRng) -> CollisionStats {
    let n = v.len();
    if n < 2 {
        return CollisionStats::default();
    }
    let u = mean_velocity(v);
    let max_c = v
        .iter()
        .map(|v| {
            let c = [v[0] - u[0], v[1] - u[1], v[2] - u[2]];
            dot(&c, &c)
        })
        .fold(0.0, f64::max)
        .sqrt();
    let k_max = law.pair_rate(2.0 * max_c);
    if k_max <= 0.0 {
        return CollisionStats::default();
    }
    let expected = 0.5 * (n - 1) as f64 * rho * k_max * dt;
    let candidates = (expected + rng.unit()).floor() as u64;
    let mut stats = CollisionStats {
        candidates,
        ..CollisionStats::default()
    };
    for _ in 0..candidates {
        let a = (rng.unit() * n as f64) as usize;
        let mut b = (rng.unit() * (n - 1) as f64) as usize;
        b += usize::from(b >= a);
        if rng.unit() * k_max < law.pair_rate(relative_speed(v, a, b)) {
            let omega = direction(rng);
            collide_pair(v, a, b, omega);
            stats.collisions += 1;
        }
    }
    stats
}

/// BGK relaxation `f_t = nu (M[f] - f)` by particles: each particle is redrawn
/// from the Maxwellian `M[f]` of the ensemble with probability
/// `1 - exp(-nu dt)` (exact in time for the linear relaxation), with
/// `nu = law.frequency(rho, T)`. The redrawn set then gets its old mean and
/// its old energy back by `v -> m_old + s (v - m_new)` with
/// `s = sqrt(E_old / E_new)` (central energies), so the step keeps momentum
/// and energy to round-off; a set of fewer than two is left as it was.
pub fn bgk(
    v: &mut [[f64; 3]],
    rho: f64,
    law: &Law,
    dt: f64,
    rng: &mut CellRng,
    order: &mut Vec<usize>,
) -> CollisionStats {
    let n = v.len();
    if n < 2 {
        return CollisionStats::default();
    }
    let m = moments_of(v, rho);
    let p = 1.0 - (-law.frequency(m.rho, m.temperature) * dt).exp();
    order.clear();
    order.extend((0..n).filter(|_| rng.unit() < p));
    if order.len() < 2 {
        return CollisionStats {
            candidates: n as u64,
            ..CollisionStats::default()
        };
    }
    redraw(v, order, &m, rng);
    CollisionStats {
        collisions: order.len() as u64,
        candidates: n as u64,
        clipped: 0,
    }
}

/// The projection of a cell onto its equilibrium (course sec. 5.4, the
/// Maxwellian class): every particle redrawn from the Maxwellian of the
/// cell's moments, then shifted and scaled back to the cell's momentum and
/// energy as in [`bgk`], so that the cell keeps both to round-off. This is
/// the step of an Euler cell in the particle-mode switch.
pub fn project(v: &mut [[f64; 3]], rho: f64, rng: &mut CellRng, order: &mut Vec<usize>) {
    if v.len() < 2 {
        return;
    }
    let m = moments_of(v, rho);
    order.clear();
    order.extend(0..v.len());
    redraw(v, order, &m, rng);
}

/// Redraw the particles `set` from the Maxwellian of `m`, then map them by
/// `v -> m_old + s (v - m_new)`, `s = sqrt(E_old / E_new)` (central energies
/// of the set before and after), so the set keeps its momentum and energy.
fn redraw(v: &mut [[f64; 3]], set: &[usize], m: &super::Moments, rng: &mut CellRng) {
    let (old_mean, old_energy) = central(v, set);
    let sd = m.temperature.sqrt();
    for &i in set {
        v[i] = std::array::from_fn(|k| m.velocity[k] + sd * inverse_normal_cdf(rng.quantile()));
    }
    let (new_mean, new_energy) = central(v, set);
    let s = (old_energy / new_energy).sqrt();
    for &i in set {
        let w = &mut v[i];
        for k in 0..3 {
            w[k] = old_mean[k] + s * (w[k] - new_mean[k]);
        }
    }
}

/// The mean and the central energy `sum |v - mean|^2` of the particles `set`.
fn central(v: &[[f64; 3]], set: &[usize]) -> ([f64; 3], f64) {
    let mut mean = [0.0; 3];
    for &i in set {
        for k in 0..3 {
            mean[k] += v[i][k];
        }
    }
    mean = mean.map(|s| s / set.len() as f64);
    let energy = set
        .iter()
        .map(|&i| {
            let c = [v[i][0] - mean[0], v[i][1] - mean[1], v[i][2] - mean[2]];
            dot(&c, &c)
        })
        .sum();
    (mean, energy)
}

/// `order` becomes a uniform random permutation of `0..n` (Fisher–Yates).
fn shuffle(order: &mut Vec<usize>, n: usize, rng: &mut CellRng) {
    order.clear();
    order.extend(0..n);
    for i in (1..n).rev() {
        let j = (rng.unit() * (i + 1) as f64) as usize;
        order.swap(i, j.min(i));
    }
}
