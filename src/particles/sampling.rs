//! Point sets for particle sampling, and the seeded per-cell random streams.
//!
//! A particle is a point `(p, q)` of the unit square: `p` its position as a
//! fraction of its cell, `q` its velocity quantile (`xi = F*^-1(q)`). Three sets:
//!
//! - `random`: `p, q` pseudo-random (xoshiro256++), error `~ N^-1/2`;
//! - `halton`: the 2D Halton set (van der Corput in base 2 for `q`, base 3 for
//!   `p`), points `i = 1..N`, with a random Cranley–Patterson shift of both
//!   coordinates per cell and step (mod 1) so that errors do not lock in
//!   (Niederreiter, *Random Number Generation and Quasi-Monte Carlo Methods*,
//!   1992, ch. 3; the seed's chapter 1);
//! - `optimal`: velocity quantiles `q_i = (2i - 1)/(2N)`, the best 1D set for
//!   the star discrepancy (the seed's Corollary 1), mapped through the inverse
//!   distribution function (Theorem 10), paired with exactly stratified
//!   positions: the rank-1 lattice `p_i = frac(i K / N + U)`, `K` coprime to `N`
//!   near `N / phi` (golden ratio), shifted by one uniform `U` per cell and step.
//!   Each stratum `[k/N, (k+1)/N)` holds one position, and every particle's
//!   position is uniform in the cell, so the expectation is the exact scheme.
//!
//! Quantiles are kept on the grid `(k + 1/2) 2^-52`, so `q` is never 0 or 1 and
//! `|xi| <= 8.2` for Maxwell.
//!
//! **Streams.** The stream of cell `j` in step `s` is xoshiro256++ seeded from a
//! hash of `(seed, s, j)` (SplitMix64's finalizer, Steele, Lea & Flood 2014), so
//! a cell's particles do not depend on the thread that draws them: same seed,
//! same bits, for any thread count.
//!
//! **In a plane.** Point sets of the 2D particle mode and the key of a cell's
//! stream.
//!
//! A particle is a point `(q_x, q_y, p_x, p_y)` of the unit 4-cube: velocity
//! quantiles (`xi = F*^-1(q)`) and position as fractions of its cell. The three
//! samplings of the line, one dimension up:
//!
//! - `random`: two 52-bit quantiles (velocity) and one draw split into two
//!   32-bit halves (position) per particle, from the cell's stream;
//! - `halton`: the 4D Halton set (radical inverses in bases 2, 3 for the
//!   quantiles and 5, 7 for the position), points `i = 1..N`, with one random
//!   Cranley–Patterson shift of each coordinate per cell and step (mod 1)
//!   (Niederreiter 1992, ch. 3);
//! - `optimal`: a rank-1 (Korobov) lattice `(i, i K, i K^2, i K^3) mod N`, `K`
//!   coprime to `N` near `N / phi` ([`lattice_multiplier`]), centred on the
//!   strata for the quantiles, `q = (k + 1/2)/N`, and shifted by two uniforms
//!   per cell and step for the position. Each coordinate alone is a permutation
//!   of the `N` strata, so each velocity component is exactly the 1D
//!   midpoint set of the 1D `optimal` sampling (moment-matched once when
//!   conserving), and the pairs `(q_x, q_y)` are the Fibonacci-like 2D lattice;
//!   every position is uniform in the cell, so the expectation is exact.
//!
//! With the three deltas the velocities are the beams themselves; beam `(a, b)`
//! gets `n_ab` particles whose positions are the first `n_ab` Halton points in
//! bases 2, 3 (`halton`), the 2D rank-1 lattice of `n_ab` points (`optimal`),
//! or random, each shifted per cell and step.

use rand_xoshiro::rand_core::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use serde::Serialize;

/// How particles are placed in `(position, velocity)`.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize, clap::ValueEnum, Default,
)]
#[serde(rename_all = "kebab-case")]
pub enum Sampling {
    #[default]
    Random,
    Halton,
    Optimal,
}

impl Sampling {
    pub fn as_str(self) -> &'static str {
        match self {
            Sampling::Random => "random",
            Sampling::Halton => "halton",
            Sampling::Optimal => "optimal",
        }
    }
}

impl std::fmt::Display for Sampling {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// SplitMix64's output function (a bijective 64-bit mixer).
#[inline]
fn mix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The random stream of source cell `cell` (ghosts negative) in step `step`.
pub fn cell_stream(seed: u64, step: u64, cell: i64) -> CellRng {
    let key = mix64(mix64(mix64(seed) ^ step) ^ (cell as u64));
    CellRng(Xoshiro256PlusPlus::seed_from_u64(key))
}

/// A per-cell stream of quantiles.
pub struct CellRng(Xoshiro256PlusPlus);

const TWO_POW_M53: f64 = 1.0 / 9_007_199_254_740_992.0;
const TWO_POW_M52: f64 = 1.0 / 4_503_599_627_370_496.0;

impl CellRng {
    /// Uniform on `[0, 1)`, 53 bits.
    #[inline(always)]
    pub fn unit(&mut self) -> f64 {
        (self.0.next_u64() >> 11) as f64 * TWO_POW_M53
    }

    /// Two uniforms on `(0, 1)` from one draw, 32 bits each, on the grid
    /// `(k + 1/2) 2^-32` (for positions in a cell: a 2^-32 grid is far finer
    /// than anything a particle's landing cell can resolve, and one draw is
    /// half the cost of two).
    #[inline(always)]
    pub fn unit_pair(&mut self) -> (f64, f64) {
        const TWO_POW_M32: f64 = 1.0 / 4_294_967_296.0;
        let z = self.0.next_u64();
        (
            ((z >> 32) as f64 + 0.5) * TWO_POW_M32,
            ((z & 0xFFFF_FFFF) as f64 + 0.5) * TWO_POW_M32,
        )
    }

    /// Uniform on the open grid `(k + 1/2) 2^-52`, never 0 or 1 (for quantiles;
    /// 52 bits, so that `1 - 2^-53` at the top is still a double below 1).
    #[inline(always)]
    pub fn quantile(&mut self) -> f64 {
        ((self.0.next_u64() >> 12) as f64 + 0.5) * TWO_POW_M52
    }
}

/// `frac(a + b)` for `a, b` in `[0, 1)`.
#[inline(always)]
pub fn shifted(a: f64, b: f64) -> f64 {
    let s = a + b;
    if s >= 1.0 {
        s - 1.0
    } else {
        s
    }
}

/// A quantile in `[0, 1]` moved onto the open grid `(k + 1/2) 2^-52` (never 0 or 1).
#[inline(always)]
pub fn open_quantile(q: f64) -> f64 {
    ((q * 4_503_599_627_370_496.0)
        .floor()
        .min(4_503_599_627_370_495.0)
        + 0.5)
        * TWO_POW_M52
}

/// Van der Corput's radical inverse of `i` in base `b`.
pub fn radical_inverse(mut i: u64, base: u64) -> f64 {
    let inv = 1.0 / base as f64;
    let (mut f, mut r) = (inv, 0.0);
    while i > 0 {
        r += f * (i % base) as f64;
        i /= base;
        f *= inv;
    }
    r
}

fn gcd(a: usize, b: usize) -> usize {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

/// The lattice multiplier: the integer coprime to `n` nearest to `n / phi`.
pub fn lattice_multiplier(n: usize) -> usize {
    if n <= 2 {
        return 1;
    }
    let target = (n as f64 / 1.618_033_988_749_895).round() as usize;
    (0..n)
        .flat_map(|d| [target.saturating_sub(d), target + d])
        .find(|&k| k >= 1 && k < n && gcd(k, n) == 1)
        .unwrap_or(1)
}

/// Halton bases, the first primes: the velocity quantiles of a `D`-dimensional
/// density take the first `D`, its positions the next `D`.
const HALTON_BASES: [u64; 6] = [2, 3, 5, 7, 11, 13];

/// Point tables shared by every cell of a run (read-only in the step), one
/// table per direction (`D = 1` on a line, 2 in a plane).
#[derive(Debug, Clone)]
pub struct PointTables<const D: usize> {
    /// `halton`: radical inverses in bases `2, 3, ..` (the first `D` primes;
    /// quantiles); `optimal`: the velocities `xi` themselves (moment-matched
    /// once when conserving).
    pub velocity: [Vec<f64>; D],
    /// `halton`: radical inverses in the next `D` primes; `optimal`: lattice
    /// positions `i K^(D + d) / N mod 1` of direction `d`.
    pub position: [Vec<f64>; D],
    /// `optimal` with `conserve`: the velocity tables already have mean 0 and
    /// variance 1 in each direction.
    pub velocity_exact: bool,
    /// Beams with `halton`: the positions of a beam's particles, radical
    /// inverses in base 3 on a line (its density's position base) and in bases
    /// 2, 3 in a plane (kept so that both give the bits they gave).
    pub beam_position: [Vec<f64>; D],
}

/// `i k mod n` as a fraction of `n`, without overflow.
fn lattice_point(i: usize, k: u128, n: usize) -> f64 {
    ((i as u128 * k) % n as u128) as f64 / n as f64
}

impl<const D: usize> PointTables<D> {
    fn empty() -> Self {
        Self {
            velocity: std::array::from_fn(|_| Vec::new()),
            position: std::array::from_fn(|_| Vec::new()),
            velocity_exact: false,
            beam_position: std::array::from_fn(|_| Vec::new()),
        }
    }

    /// Tables for `n` points per cell (`beams`: the splitting is discrete, and
    /// only the beam position tables are needed); `inverse_cdf` maps quantiles
    /// to `xi`. `optimal` is the rank-1 (Korobov) lattice
    /// `(i, i K, .., i K^(2D - 1)) mod N` (module doc), its first `D`
    /// coordinates centred on the strata, `q = (k + 1/2)/N`.
    pub fn new(
        sampling: Sampling,
        n: usize,
        conserve: bool,
        beams: bool,
        inverse_cdf: impl Fn(f64) -> f64,
    ) -> Self {
        let halton = |base| (1..=n as u64).map(|i| radical_inverse(i, base)).collect();
        match (sampling, beams) {
            (Sampling::Halton, true) => Self {
                beam_position: std::array::from_fn(|d| {
                    halton(if D == 1 { 3 } else { HALTON_BASES[d] })
                }),
                ..Self::empty()
            },
            (Sampling::Random, _) | (_, true) => Self::empty(),
            (Sampling::Halton, false) => Self {
                velocity: std::array::from_fn(|d| halton(HALTON_BASES[d])),
                position: std::array::from_fn(|d| halton(HALTON_BASES[D + d])),
                ..Self::empty()
            },
            (Sampling::Optimal, false) => {
                let k = lattice_multiplier(n) as u128;
                // K^c mod N for the coordinates c = 0..2D.
                let mut multiplier = [1u128; 6];
                for c in 1..2 * D {
                    multiplier[c] = (multiplier[c - 1] * k) % n as u128;
                }
                let quantile = |i: usize, m: u128| {
                    let stratum = (i as u128 * m) % n as u128;
                    (2 * stratum + 1) as f64 / (2 * n) as f64
                };
                let mut velocity: [Vec<f64>; D] = std::array::from_fn(|d| {
                    (0..n)
                        .map(|i| inverse_cdf(quantile(i, multiplier[d])))
                        .collect()
                });
                let mut exact = false;
                if conserve {
                    exact = true;
                    for v in &mut velocity {
                        exact &= moment_match(v);
                    }
                }
                Self {
                    velocity,
                    position: std::array::from_fn(|d| {
                        (0..n)
                            .map(|i| lattice_point(i, multiplier[D + d], n))
                            .collect()
                    }),
                    velocity_exact: exact,
                    ..Self::empty()
                }
            }
        }
    }
}

/// Shift and scale `xi` to mean 0 and (population) variance 1. Returns false
/// (and sets every `xi` to 0) when the sample has no spread (`N = 1`).
pub fn moment_match(xi: &mut [f64]) -> bool {
    let (mean, scale) = match_coefficients(xi);
    for x in xi.iter_mut() {
        *x = (*x - mean) * scale;
    }
    scale != 0.0
}

/// Mean and the scale `1/std` of a sample (scale 0 when it has no spread).
#[inline]
pub fn match_coefficients(xi: &[f64]) -> (f64, f64) {
    let n = xi.len() as f64;
    let mean = xi.iter().sum::<f64>() / n;
    let var = xi.iter().map(|&x| (x - mean) * (x - mean)).sum::<f64>() / n;
    let scale = if var > 0.0 { 1.0 / var.sqrt() } else { 0.0 };
    (mean, scale)
}

// ---- The plane (2D): see the module doc ----

/// The key of the stream of source cell `(i, j)` (ghosts negative or beyond the
/// grid) for [`crate::particles::sampling::cell_stream`]: the row in the high
/// 32 bits, the column in the low 32 (unique while `|i|, |j| < 2^31`), so a
/// cell's particles depend on its place only, never on a thread or on the
/// bins' reach.
#[inline]
pub fn cell_key(i: i64, j: i64) -> i64 {
    (j << 32) ^ (i & 0xFFFF_FFFF)
}

/// The 2D rank-1 lattice of `n` points, `((i + s_x)/n, frac(i K/n + s_y))`,
/// `K` = [`lattice_multiplier`]`(n)`: stratified in each coordinate (for the
/// positions of a beam's particles with `optimal`).
#[inline(always)]
pub fn beam_lattice(i: usize, n: usize, k: usize, shift: (f64, f64)) -> (f64, f64) {
    let inv = 1.0 / n as f64;
    let x = (i as f64 + shift.0) * inv;
    let y = shifted(((i * k) % n) as f64 * inv, shift.1);
    (x, y)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_depend_on_seed_step_and_cell_only() {
        let a: Vec<f64> = {
            let mut r = cell_stream(7, 3, -1);
            (0..5).map(|_| r.unit()).collect()
        };
        let b: Vec<f64> = {
            let mut r = cell_stream(7, 3, -1);
            (0..5).map(|_| r.unit()).collect()
        };
        assert_eq!(a, b);
        for (s, t, c) in [(8, 3, -1), (7, 4, -1), (7, 3, 0)] {
            let mut r = cell_stream(s, t, c);
            assert_ne!(r.unit(), a[0]);
        }
    }

    #[test]
    fn quantiles_are_open_and_mean_half() {
        let mut r = cell_stream(1, 0, 0);
        let n = 100_000;
        let mut sum = 0.0;
        for _ in 0..n {
            let q = r.quantile();
            assert!(q > 0.0 && q < 1.0);
            sum += q;
        }
        // Standard error of the mean of n uniforms: 1/sqrt(12 n) = 9e-4; 5 sigma.
        assert!((sum / n as f64 - 0.5).abs() < 5e-3);
        assert!(open_quantile(0.0) > 0.0 && open_quantile(1.0) < 1.0);
        assert!(open_quantile(1.0 - 1e-17) < 1.0);
        // The top of the stream's grid is a double below 1.
        const { assert!((4_503_599_627_370_495.0 + 0.5) * TWO_POW_M52 < 1.0) };
    }

    #[test]
    fn lattice_positions_are_stratified() {
        for n in [1, 2, 3, 10, 100, 1000, 1024] {
            let t = PointTables::<1>::new(Sampling::Optimal, n, false, false, |q| q);
            let mut strata: Vec<usize> = t.position[0]
                .iter()
                .map(|p| (p * n as f64).round() as usize)
                .collect();
            strata.sort();
            assert_eq!(strata, (0..n).collect::<Vec<_>>(), "n = {n}");
        }
        assert_eq!(radical_inverse(1, 2), 0.5);
        assert_eq!(radical_inverse(3, 2), 0.75);
        assert!((radical_inverse(5, 3) - (2.0 / 3.0 + 1.0 / 9.0)).abs() < 1e-15);
    }

    #[test]
    fn moment_matching_gives_exact_mean_and_variance() {
        let mut r = cell_stream(3, 1, 2);
        let mut xi: Vec<f64> = (0..1000).map(|_| r.unit() - 0.3).collect();
        assert!(moment_match(&mut xi));
        let n = xi.len() as f64;
        let mean = xi.iter().sum::<f64>() / n;
        let var = xi.iter().map(|x| x * x).sum::<f64>() / n;
        // Round-off of sums of 1000 O(1) terms.
        assert!(
            mean.abs() < 1e-15 && (var - 1.0).abs() < 1e-14,
            "{mean} {var}"
        );
        let mut one = vec![0.7];
        assert!(!moment_match(&mut one));
        assert_eq!(one, vec![0.0]);
    }

    #[test]
    fn keys_are_distinct_near_the_grid() {
        let mut keys = Vec::new();
        for j in -4..40i64 {
            for i in -4..40i64 {
                keys.push(cell_key(i, j));
            }
        }
        let n = keys.len();
        keys.sort();
        keys.dedup();
        assert_eq!(keys.len(), n);
    }

    #[test]
    fn optimal_tables_stratify_every_coordinate() {
        for n in [1usize, 2, 9, 100, 1000] {
            let t = PointTables::<2>::new(Sampling::Optimal, n, false, false, |q| q);
            for (what, v, centred) in [
                ("q_x", &t.velocity[0], true),
                ("q_y", &t.velocity[1], true),
                ("p_x", &t.position[0], false),
                ("p_y", &t.position[1], false),
            ] {
                let mut strata: Vec<usize> = v
                    .iter()
                    .map(|&q| {
                        let s = if centred {
                            q * n as f64 - 0.5
                        } else {
                            q * n as f64
                        };
                        s.round() as usize
                    })
                    .collect();
                strata.sort();
                assert_eq!(strata, (0..n).collect::<Vec<_>>(), "{what}, n = {n}");
            }
        }
    }

    #[test]
    fn conserving_optimal_tables_have_unit_moments_in_each_component() {
        let t = PointTables::<2>::new(Sampling::Optimal, 100, true, false, |q| {
            crate::special::inverse_normal_cdf(q)
        });
        assert!(t.velocity_exact);
        for v in &t.velocity {
            let mean = v.iter().sum::<f64>() / 100.0;
            let var = v.iter().map(|x| x * x).sum::<f64>() / 100.0;
            // Round-off of sums of 100 O(1) terms.
            assert!(mean.abs() < 1e-15 && (var - 1.0).abs() < 1e-14);
        }
    }
}
