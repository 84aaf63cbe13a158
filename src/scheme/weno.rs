//! Fifth-order WENO-Z face values (Borges, Carmona, Costa & Don 2008,
//! J. Comput. Phys. 227, 3191: the Z weights of its sec. 3, with the exponent
//! `p = 2` of Castro, Costa & Don 2011, J. Comput. Phys. 230, 1766, which
//! keeps fifth order at first-order critical points) from a cell's five-cell
//! stencil, in the local characteristic variables of the primitive Euler
//! system.
//!
//! **Which variables, and why.** Component-wise reconstruction of conserved
//! or primitive variables mixes the waves of a Riemann problem in one
//! stencil and oscillates next to strong shocks; projecting the stencil on
//! the eigenvectors of the cell's own state (frozen at the centre) lets each
//! wave family be reconstructed on its own (Qiu & Shu 2002, J. Comput.
//! Phys. 183, 187). The primitive system `W_t + A(W) W_x = 0`, `W = (rho, u_n,
//! p)`, has the characteristic variables (Toro 2009, ch. 3, the primitive-variable eigenvectors)
//! `q1 = (p - rho_c c u_n) / (2 c^2)`, `q2 = rho - p / c^2`,
//! `q3 = (p + rho_c c u_n) / (2 c^2)` (speeds `u - c`, `u`, `u + c`), and
//! each tangential velocity its own (speed `u`); back:
//! `rho = q2 + (q1 + q3)`, `u_n = c (q3 - q1) / rho_c`, `p = c^2 (q1 + q3)`.
//! The maps are linear, so a constant state is reproduced to round-off, and
//! the face frame makes the same code serve every direction.
//!
//! **Positivity.** Face values with `rho` or `p` below a small fraction of
//! the cell's are pulled toward the cell state by one factor `theta`
//! (`W_c + theta (W_f - W_c)`, the scaling of Zhang & Shu 2010, J. Comput.
//! Phys. 229, 3091, applied to the primitive face values, where `rho` and `p`
//! are linear in `theta`), and the cell counts as a fallback. This makes
//! every face value admissible; it is not Zhang & Shu's whole limiter (no
//! interior quadrature points, no reduced CFL), so an inadmissible new cell
//! is still possible and is mended as at second order by the first-order
//! flux correction ([`super::correction`]).

use super::kernels::{FaceStates, Reconstruction, Stencil};
use crate::equations::{FaceState, Tangent};
use crate::gas::Gas;

/// The smallest face `rho` and `p` kept, as a fraction of the cell's.
const FLOOR: f64 = 1e-10;

/// Borges et al.'s epsilon: it only avoids a division by zero (the Z weights
/// need no larger one).
const EPSILON: f64 = 1e-40;

/// The WENO5-Z value at the right face `x_{i+1/2}` of the middle cell of
/// `[v_{i-2}, v_{i-1}, v_i, v_{i+1}, v_{i+2}]` (the left face: the stencil
/// reversed). The three candidates and their smoothness indicators of Jiang
/// & Shu (1996, J. Comput. Phys. 126, sec. 2), `tau5 = |beta_0 - beta_2|`
/// and the weights
/// `alpha_k = d_k (1 + (tau5 / (beta_k + eps))^2)`, `d = (1, 6, 3) / 10`.
#[inline(always)]
pub fn weno5z([a, b, c, d, e]: [f64; 5]) -> f64 {
    let p0 = (2.0 * a - 7.0 * b + 11.0 * c) / 6.0;
    let p1 = (-b + 5.0 * c + 2.0 * d) / 6.0;
    let p2 = (2.0 * c + 5.0 * d - e) / 6.0;
    let square = |x: f64| x * x;
    let beta0 = 13.0 / 12.0 * square(a - 2.0 * b + c) + 0.25 * square(a - 4.0 * b + 3.0 * c);
    let beta1 = 13.0 / 12.0 * square(b - 2.0 * c + d) + 0.25 * square(b - d);
    let beta2 = 13.0 / 12.0 * square(c - 2.0 * d + e) + 0.25 * square(3.0 * c - 4.0 * d + e);
    let tau5 = (beta0 - beta2).abs();
    let alpha = |d: f64, beta: f64| d * (1.0 + square(tau5 / (beta + EPSILON)));
    let (alpha0, alpha1, alpha2) = (alpha(0.1, beta0), alpha(0.6, beta1), alpha(0.3, beta2));
    (alpha0 * p0 + alpha1 * p1 + alpha2 * p2) / (alpha0 + alpha1 + alpha2)
}

/// WENO5-Z in characteristic variables with the positivity scaling (module doc).
pub struct Weno5Z {
    gamma: f64,
}

impl Reconstruction for Weno5Z {
    const HALF_WIDTH: usize = 2;

    fn new(gas: Gas) -> Self {
        Weno5Z { gamma: gas.gamma }
    }

    #[inline(always)]
    fn faces<T: Tangent>(&self, s: &Stencil<T>) -> (FaceStates<T>, bool) {
        let centre = s.centre;
        let cells = [s.far_left, s.left, centre, s.right, s.far_right];
        let c2 = self.gamma * centre.p / centre.rho;
        let c = c2.sqrt();
        let (inv_c2, rho_c) = (1.0 / c2, centre.rho * c);
        // The characteristic variables of each cell, frozen at the centre.
        let q = cells.map(|w| {
            let (p, m) = (w.p, rho_c * w.u_n);
            [
                0.5 * (p - m) * inv_c2,
                w.rho - p * inv_c2,
                0.5 * (p + m) * inv_c2,
            ]
        });
        let both = |k: usize| {
            let v = q.map(|q| q[k]);
            let reversed = [v[4], v[3], v[2], v[1], v[0]];
            (weno5z(reversed), weno5z(v))
        };
        let ((q1_l, q1_r), (q2_l, q2_r), (q3_l, q3_r)) = (both(0), both(1), both(2));
        let tangential = |right: bool| {
            T::from_fn(|k| {
                let v = cells.map(|w| w.u_t.component(k));
                match right {
                    true => weno5z(v),
                    false => weno5z([v[4], v[3], v[2], v[1], v[0]]),
                }
            })
        };
        // `q2 + (q1 + q3)`: the mirror image (q1 and q3 swapped) rounds alike.
        let back = |q1: f64, q2: f64, q3: f64, u_t: T| FaceState {
            rho: q2 + (q1 + q3),
            u_n: c * (q3 - q1) / centre.rho,
            u_t,
            p: c2 * (q1 + q3),
            temperature: 0.0,
        };
        let at_left = back(q1_l, q2_l, q3_l, tangential(false));
        let at_right = back(q1_r, q2_r, q3_r, tangential(true));
        scaled_to_admissible(centre, at_left, at_right)
    }
}

/// `at_left` and `at_right` pulled toward `centre` by the largest `theta` in
/// `[0, 1]` that keeps `rho` and `p` of both at or above [`FLOOR`] times the
/// centre's, and whether `theta < 1` (also for a non-finite face value,
/// which gives `theta = 0`: the centre state).
#[inline(always)]
fn scaled_to_admissible<T: Tangent>(
    centre: FaceState<T>,
    at_left: FaceState<T>,
    at_right: FaceState<T>,
) -> (FaceStates<T>, bool) {
    let (rho_min, p_min) = (FLOOR * centre.rho, FLOOR * centre.p);
    let room = |c: f64, f: f64, min: f64| {
        if f >= min {
            1.0
        } else if f.is_finite() {
            (c - min) / (c - f)
        } else {
            0.0
        }
    };
    let theta = room(centre.rho, at_left.rho, rho_min)
        .min(room(centre.rho, at_right.rho, rho_min))
        .min(room(centre.p, at_left.p, p_min))
        .min(room(centre.p, at_right.p, p_min));
    let finite = |w: &FaceState<T>| (w.u_n + w.u_t.fold(0.0, |a, v| a + v)).is_finite();
    let theta = if finite(&at_left) && finite(&at_right) {
        theta
    } else {
        0.0
    };
    if theta >= 1.0 {
        return (FaceStates { at_left, at_right }, false);
    }
    let pull = |f: FaceState<T>| FaceState {
        rho: centre.rho + theta * (f.rho - centre.rho),
        u_n: centre.u_n + theta * (f.u_n - centre.u_n),
        u_t: centre.u_t.zip(f.u_t, |c, f| c + theta * (f - c)),
        p: centre.p + theta * (f.p - centre.p),
        temperature: 0.0,
    };
    (
        FaceStates {
            at_left: pull(at_left),
            at_right: pull(at_right),
        },
        true,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Cell averages of `f` on cells of width `h` centred at `x + k h`,
    /// `k = -2 ..= 2`, by the exact antiderivative `big_f`.
    fn averages(big_f: impl Fn(f64) -> f64, x: f64, h: f64) -> [f64; 5] {
        [-2.0, -1.0, 0.0, 1.0, 2.0].map(|k: f64| {
            let lo = x + (k - 0.5) * h;
            (big_f(lo + h) - big_f(lo)) / h
        })
    }

    #[test]
    fn reproduces_polynomials_of_degree_two_from_averages() {
        // Every candidate is exact for quadratics, so any convex weights are.
        let big_f = |x: f64| x * x * x / 3.0 - x * x + 3.0 * x;
        let f = |x: f64| x * x - 2.0 * x + 3.0;
        let (x, h) = (0.3, 0.1);
        let v = averages(big_f, x, h);
        assert!((weno5z(v) - f(x + 0.5 * h)).abs() < 1e-14);
        let r = [v[4], v[3], v[2], v[1], v[0]];
        assert!((weno5z(r) - f(x - 0.5 * h)).abs() < 1e-14);
    }

    #[test]
    fn fifth_order_on_a_smooth_function_with_a_critical_point() {
        // sin at its maximum x = pi/2 (f' = 0): the error of the face value
        // falls like h^5 (the exponent p = 2 keeps fifth order there,
        // Castro et al. 2011).
        let error = |h: f64| {
            let x = std::f64::consts::FRAC_PI_2 - 0.5 * h;
            let v = averages(|x| -x.cos(), x, h);
            (weno5z(v) - (x + 0.5 * h).sin()).abs()
        };
        let (e1, e2) = (error(0.02), error(0.01));
        let order = (e1 / e2).log2();
        assert!(order > 4.7, "order {order} ({e1:e}, {e2:e})");
    }

    #[test]
    fn a_jump_takes_the_smooth_side() {
        // The face value next to a jump comes from the smooth stencil: no
        // overshoot beyond the data.
        let v = [1.0, 1.0, 1.0, 0.0, 0.0];
        let at_right = weno5z(v);
        assert!((0.0..=1.0).contains(&at_right), "{at_right}");
        assert!((weno5z([1.0, 1.0, 1.0, 1.0, 0.0]) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn constant_states_are_kept_and_bad_faces_pulled_back() {
        let gas = Gas::new(1.4);
        let w = FaceState::new(0.7, -0.3, 1.25, 2.0);
        let s = Stencil {
            far_left: w,
            left: w,
            centre: w,
            right: w,
            far_right: w,
        };
        let (faces, limited) = Weno5Z::new(gas).faces(&s);
        assert!(!limited);
        for f in [faces.at_left, faces.at_right] {
            let close = |a: f64, b: f64| (a - b).abs() <= 1e-15 * b.abs().max(1.0);
            assert!(close(f.rho, w.rho) && close(f.u_n, w.u_n), "{f:?}");
            assert!(close(f.u_t, w.u_t) && close(f.p, w.p), "{f:?}");
        }
        // A near-vacuum right neighbour pair: the right face value's
        // pressure would go negative; pulled back, both stay positive.
        let at = |rho: f64, p: f64| FaceState::new(rho, 0.0, 0.0, p);
        let s = Stencil {
            far_left: at(1.0, 1000.0),
            left: at(1.0, 1000.0),
            centre: at(1.0, 1000.0),
            right: at(1e-3, 1e-4),
            far_right: at(1e-3, 1e-4),
        };
        let (faces, _) = Weno5Z::new(gas).faces(&s);
        for f in [faces.at_left, faces.at_right] {
            assert!(f.rho > 0.0 && f.p > 0.0, "{f:?}");
        }
    }
}
