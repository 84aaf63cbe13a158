//! Identity tests of the splittings at many states.

use super::*;
use crate::gas::Conserved;

/// An interface flux is consistent (equal states give the Euler flux to
/// 1e-14) and keeps the mirror identity `F(R W_R, R W_L) = -R F(W_L, W_R)` bit
/// for bit on a Sod-like pair with tangential velocities; returns that pair's
/// flux for the flux's own checks.
pub(super) fn consistent_and_mirror_symmetric<F: InterfaceFlux>(
    gas: Gas,
) -> (FaceState<f64>, FaceState<f64>, FaceFlux<f64>) {
    let f = F::new(gas);
    let w = FaceState::new(0.8, 0.4, -0.7, 0.6);
    let (a, b) = (f.flux(&w, &w, 0.1), w.euler_flux(gas));
    for (x, y) in [
        (a.mass, b.mass),
        (a.mom_n, b.mom_n),
        (a.mom_t, b.mom_t),
        (a.energy, b.energy),
    ] {
        assert!(
            (x - y).abs() <= 1e-14 * (1.0 + y.abs()),
            "{} at gamma {}: {x} vs {y}",
            F::NAME,
            gas.gamma
        );
    }
    let (l, r) = (
        FaceState::new(1.0, 0.3, 0.5, 1.0),
        FaceState::new(0.125, -0.2, -2.0, 0.1),
    );
    let g = f.flux(&l, &r, 0.1);
    let mirror = |c: &FaceState<f64>| FaceState { u_n: -c.u_n, ..*c };
    let m = f.flux(&mirror(&r), &mirror(&l), 0.1);
    assert_eq!(
        (m.mass, m.mom_n, m.mom_t, m.energy),
        (-g.mass, g.mom_n, -g.mom_t, -g.energy)
    );
    (l, r, g)
}

/// The split fluxes of a 1D state, as conserved triples.
struct SplitFlux1d {
    plus: Conserved,
    minus: Conserved,
}

fn split_flux_of<S: Splitting>(gas: Gas, w: &Primitive) -> SplitFlux1d {
    let f = split_flux::<S, ()>(&SplitConstants::new(gas), w.rho, w.u, (), w.p / w.rho);
    let c = |h: FaceFlux<()>| Conserved::new(h.mass, h.mom_n, h.energy);
    SplitFlux1d {
        plus: c(f.plus),
        minus: c(f.minus),
    }
}

const GAMMAS: [f64; 5] = [1.1, 1.4, 5.0 / 3.0, 2.0, 3.0];

/// States over Mach -5 ... 5 and p/rho over six decades, for each gamma.
fn states() -> Vec<(Gas, Primitive)> {
    let mut out = Vec::new();
    for &gamma in &GAMMAS {
        let gas = Gas::new(gamma);
        for k in 0..=6 {
            let t = 10f64.powi(k - 3); // T = p/rho from 1e-3 to 1e3
            for j in 0..=40 {
                let mach = -5.0 + 0.25 * j as f64;
                for rho in [1e-3, 0.7, 5.0] {
                    let c = (gamma * t).sqrt();
                    out.push((gas, Primitive::new(rho, mach * c, rho * t)));
                }
            }
        }
    }
    out
}

/// Scales of the three flux components, for relative tolerances.
fn scales(gas: Gas, w: &Primitive) -> [f64; 3] {
    let t = w.temperature();
    let a = t.sqrt();
    let speed = w.u.abs() + a;
    let e = gas.conserved(w).e_total;
    [w.rho * speed, w.rho * (w.u * w.u + t), (e + w.p) * speed]
}

fn check_all<S: Splitting>() {
    for (gas, w) in states() {
        let f = split_flux_of::<S>(gas, &w);
        let exact = gas.flux(&w);
        let sum = f.plus + f.minus;
        let sc = scales(gas, &w);
        // F+ + F- = F: a few dozen rounding errors of the terms, each at most
        // the scale times 1.1e-16; 1e-14 relative leaves a margin of ~10.
        for (got, want, s) in [
            (sum.rho, exact.rho, sc[0]),
            (sum.mom, exact.mom, sc[1]),
            (sum.e_total, exact.e_total, sc[2]),
        ] {
            assert!(
                (got - want).abs() <= 1e-14 * s,
                "{}: F+ + F- = {got} but F = {want} at {w:?}, gamma {}",
                S::NAME,
                gas.gamma
            );
        }
        // Mirror symmetry, bit for bit: F-(W) = -R F+(R W).
        let m = split_flux_of::<S>(gas, &w.mirrored());
        assert_eq!(f.minus.rho, -m.plus.rho, "{} mirror mass at {w:?}", S::NAME);
        assert_eq!(
            f.minus.mom,
            m.plus.mom,
            "{} mirror momentum at {w:?}",
            S::NAME
        );
        assert_eq!(
            f.minus.e_total,
            -m.plus.e_total,
            "{} mirror energy at {w:?}",
            S::NAME
        );
        // Direction of the mass flux. Mathematically F+_mass >= 0 >= F-_mass;
        // deep in the tail it is the difference of two nearly equal terms, so
        // allow a rounding error of the larger term (1e-15 of the scale).
        assert!(
            f.plus.rho >= -1e-15 * sc[0],
            "{} F+ mass {} at {w:?}",
            S::NAME,
            f.plus.rho
        );
        assert!(
            f.minus.rho <= 1e-15 * sc[0],
            "{} F- mass {} at {w:?}",
            S::NAME,
            f.minus.rho
        );
    }
}

#[test]
fn kaniel_identities() {
    check_all::<Kaniel>();
}

#[test]
fn maxwell_identities() {
    check_all::<Maxwell>();
}

#[test]
fn sanders_prendergast_identities() {
    check_all::<SandersPrendergast>();
    check_all::<SandersPrendergastStable>();
}

fn check_moments<S: Splitting>() {
    for j in 0..=400 {
        let s = -10.0 + 0.05 * j as f64;
        let m = S::half_moments(s);
        let full = [
            m.plus.m0 + m.minus.m0,
            m.plus.m1 + m.minus.m1,
            m.plus.m2 + m.minus.m2,
            m.plus.m3 + m.minus.m3,
        ];
        // Plus and minus halves make the full moments (1, 0, 1, 0); rounding
        // of terms of size ~ (s^2 + 2) phi and 1 gives 4e-16.
        for (k, (got, want)) in full.iter().zip([1.0, 0.0, 1.0, 0.0]).enumerate() {
            assert!(
                (got - want).abs() < 4e-16 * (1.0 + s * s),
                "{} M{k} at s = {s}: {got}",
                S::NAME
            );
        }
    }
}

#[test]
fn half_moments_add_up() {
    check_moments::<Kaniel>();
    check_moments::<Maxwell>();
    check_moments::<SandersPrendergast>();
    check_moments::<SandersPrendergastStable>();
}

/// The Maxwellian split flux in the closed form of Pullin's EFM (KINETIC.md;
/// Mandal & Deshpande 1994), with `beta = rho/(2p)`, `s = u sqrt(beta)`:
/// `F+ = (rho u A + rho B, (p + rho u^2) A + rho u B, (E + p) u A + (E + p/2) B)`.
fn efm_plus(gas: Gas, w: &Primitive) -> Conserved {
    let beta = w.rho / (2.0 * w.p);
    let s = w.u * beta.sqrt();
    let a = 0.5 * (1.0 + libm::erf(s));
    let b = (-s * s).exp() / (2.0 * (std::f64::consts::PI * beta).sqrt());
    let e = gas.conserved(w).e_total;
    Conserved::new(
        w.rho * w.u * a + w.rho * b,
        (w.p + w.rho * w.u * w.u) * a + w.rho * w.u * b,
        (e + w.p) * w.u * a + (e + 0.5 * w.p) * b,
    )
}

#[test]
fn maxwell_matches_efm_closed_form_for_every_gamma() {
    for (gas, w) in states() {
        let ours = split_flux_of::<Maxwell>(gas, &w).plus;
        let efm = efm_plus(gas, &w);
        let sc = scales(gas, &w);
        // Two algebraically equal forms; libm erf vs erfc differ by ~2 ulp.
        assert!((ours.rho - efm.rho).abs() <= 1e-14 * sc[0], "{w:?}");
        assert!((ours.mom - efm.mom).abs() <= 1e-14 * sc[1], "{w:?}");
        assert!((ours.e_total - efm.e_total).abs() <= 1e-14 * sc[2], "{w:?}");
    }
}

/// Kaniel's F+ integrated directly in velocity space: molecules uniform on
/// `[u - sqrt3 a, u + sqrt3 a]`, those with `v > 0` carry `v (1, v, v^2/2 + I)`.
/// For gamma = 3 (`I = 0`) this is the seed's closed form with `g(x)`.
fn kaniel_plus_direct(gas: Gas, w: &Primitive) -> Conserved {
    let t = w.temperature();
    let a = t.sqrt();
    let r3 = 3f64.sqrt();
    let hi = (w.u + r3 * a).max(0.0);
    let lo = (w.u - r3 * a).max(0.0);
    let k = w.rho / (2.0 * r3 * a);
    let i = t / (gas.gamma - 1.0) - 0.5 * t;
    let mass = k * (hi * hi - lo * lo) / 2.0;
    Conserved::new(
        mass,
        k * (hi.powi(3) - lo.powi(3)) / 3.0,
        k * (hi.powi(4) - lo.powi(4)) / 8.0 + i * mass,
    )
}

#[test]
fn kaniel_matches_velocity_space_integral() {
    for (gas, w) in states() {
        let ours = split_flux_of::<Kaniel>(gas, &w).plus;
        let direct = kaniel_plus_direct(gas, &w);
        let sc = scales(gas, &w);
        // Same integral, different rounding: 1e-14 relative.
        assert!(
            (ours.rho - direct.rho).abs() <= 1e-14 * sc[0],
            "{w:?}: {ours:?} vs {direct:?}"
        );
        assert!((ours.mom - direct.mom).abs() <= 1e-14 * sc[1], "{w:?}");
        assert!(
            (ours.e_total - direct.e_total).abs() <= 1e-14 * sc[2],
            "{w:?}"
        );
    }
}

/// Steger–Warming's F+ (Steger & Warming, J. Comput. Phys. 40, 1981; Toro
/// sec. 8.4.2): eigenvalues `u - c, u, u + c`, positive parts `l+ = (l + |l|)/2`.
fn steger_warming_plus(gamma: f64, w: &Primitive) -> Conserved {
    let c = (gamma * w.p / w.rho).sqrt();
    let pos = |l: f64| 0.5 * (l + l.abs());
    let (l1, l2, l3) = (pos(w.u - c), pos(w.u), pos(w.u + c));
    let k = w.rho / (2.0 * gamma);
    let g1 = gamma - 1.0;
    Conserved::new(
        k * (2.0 * g1 * l2 + l1 + l3),
        k * (2.0 * g1 * l2 * w.u + l1 * (w.u - c) + l3 * (w.u + c)),
        k * (g1 * l2 * w.u * w.u
            + 0.5 * l1 * (w.u - c).powi(2)
            + 0.5 * l3 * (w.u + c).powi(2)
            + (3.0 - gamma) * (l1 + l3) * c * c / (2.0 * g1)),
    )
}

#[test]
fn sanders_prendergast_is_steger_warming_at_gamma_3() {
    let gas = Gas::new(3.0);
    for (g, w) in states() {
        if g.gamma != 3.0 {
            continue;
        }
        let ours = split_flux_of::<SandersPrendergast>(gas, &w).plus;
        let sw = steger_warming_plus(3.0, &w);
        let sc = scales(gas, &w);
        assert!(
            (ours.rho - sw.rho).abs() <= 1e-14 * sc[0],
            "{w:?}: {ours:?} vs {sw:?}"
        );
        assert!((ours.mom - sw.mom).abs() <= 1e-14 * sc[1], "{w:?}");
        assert!((ours.e_total - sw.e_total).abs() <= 1e-14 * sc[2], "{w:?}");
    }
}

#[test]
fn supersonic_limits() {
    for &gamma in &GAMMAS {
        let gas = Gas::new(gamma);
        let c = gamma.sqrt();
        // Bounded supports: past |u| = sqrt3 a every molecule moves one way,
        // and the other half is zero to the bit.
        for mach in [2.0, 3.0, 5.0] {
            let w = Primitive::new(1.0, mach * c, 1.0);
            if w.u > 3f64.sqrt() {
                for f in [
                    split_flux_of::<Kaniel>(gas, &w),
                    split_flux_of::<SandersPrendergast>(gas, &w),
                ] {
                    assert_eq!(f.minus, Conserved::default(), "gamma {gamma} Mach {mach}");
                    let full = gas.flux(&w);
                    assert!(f.plus.max_abs_diff(&full) < 1e-14 * full.e_total.abs());
                }
                let back = split_flux_of::<Kaniel>(gas, &w.mirrored());
                assert_eq!(back.plus, Conserved::default());
            }
        }
        // Maxwell: the tail beyond s = 10 carries exp(-50) ~ 2e-22 of the flux.
        let w = Primitive::new(1.0, 10.0, 1.0);
        let f = split_flux_of::<Maxwell>(gas, &w);
        let full = gas.flux(&w);
        assert!(f.minus.rho.abs() < 1e-20 * full.rho);
        assert!(f.minus.e_total.abs() < 1e-20 * full.e_total);
    }
}

#[test]
fn flux_names_round_trip() {
    for &f in FluxName::EVERY {
        assert_eq!(FluxName::parse(f.as_str()), Some(f));
    }
    assert_eq!(FluxName::parse_list("all").unwrap(), FluxName::ALL.to_vec());
    assert!(!FluxName::ALL.contains(&FluxName::SandersPrendergastStable));
    assert_eq!(
        FluxName::parse_list("sp,kaniel").unwrap(),
        vec![FluxName::SandersPrendergast, FluxName::Kaniel]
    );
    let err = FluxName::parse_list("nonsense").unwrap_err();
    assert!(err.contains("kaniel") && err.contains("nonsense"));
}

/// The 2D split fluxes normal to a face at every 1D test state, with tangential
/// velocities from -3 to 3 times the thermal speed.
fn check_all_2d<S: Splitting>() {
    for (gas, w) in states() {
        let c = SplitConstants::new(gas);
        let t = w.temperature();
        let one_d = split_flux_of::<S>(gas, &w);
        for k in -3..=3 {
            let u_t = k as f64 * t.sqrt();
            let f = split_flux::<S, f64>(&c, w.rho, w.u, u_t, t);
            let exact = FaceState::new(w.rho, w.u, u_t, w.p).euler_flux(gas);
            let sum = f.plus + f.minus;
            // The tangential kinetic energy enters the scales of mass, momentum
            // and energy like the normal one: the 1D relative bound of 1e-14
            // (a few dozen rounding errors, margin ~10) with these scales.
            let speed = w.u.abs() + u_t.abs() + t.sqrt();
            let e_total = w.p / (gas.gamma - 1.0) + 0.5 * w.rho * (w.u * w.u + u_t * u_t);
            for (what, got, want, scale) in [
                ("mass", sum.mass, exact.mass, w.rho * speed),
                ("mom_n", sum.mom_n, exact.mom_n, w.rho * speed * speed),
                ("mom_t", sum.mom_t, exact.mom_t, w.rho * speed * speed),
                ("energy", sum.energy, exact.energy, (e_total + w.p) * speed),
            ] {
                assert!(
                    (got - want).abs() <= 1e-14 * scale,
                    "{} 2D {what}: F+ + F- = {got} but F = {want} at {w:?}, u_t {u_t}, gamma {}",
                    S::NAME,
                    gas.gamma
                );
            }
            // Mirror in the normal direction, bit for bit: F-(W) = -R_n F+(R_n W).
            let m = split_flux::<S, f64>(&c, w.rho, -w.u, u_t, t);
            assert_eq!(f.minus.mass, -m.plus.mass, "{} normal mirror", S::NAME);
            assert_eq!(f.minus.mom_n, m.plus.mom_n);
            assert_eq!(f.minus.mom_t, -m.plus.mom_t);
            assert_eq!(f.minus.energy, -m.plus.energy);
            // Mirror in the tangential direction, bit for bit: only m_t flips.
            let r = split_flux::<S, f64>(&c, w.rho, w.u, -u_t, t);
            for (a, b) in [(f.plus, r.plus), (f.minus, r.minus)] {
                assert_eq!(a.mass, b.mass, "{} tangential mirror", S::NAME);
                assert_eq!(a.mom_n, b.mom_n);
                assert_eq!(a.mom_t, -b.mom_t);
                assert_eq!(a.energy, b.energy);
            }
            // No tangential velocity: the 1D fluxes, bit for bit.
            if k == 0 {
                for (a, b) in [(f.plus, one_d.plus), (f.minus, one_d.minus)] {
                    assert_eq!(a.mass, b.rho, "{} 2D = 1D mass at {w:?}", S::NAME);
                    assert_eq!(a.mom_n, b.mom);
                    assert_eq!(a.energy, b.e_total);
                    assert_eq!(a.mom_t, 0.0);
                }
            }
        }
    }
}

#[test]
fn split_fluxes_2d_identities() {
    check_all_2d::<Kaniel>();
    check_all_2d::<Maxwell>();
    check_all_2d::<SandersPrendergast>();
    check_all_2d::<SandersPrendergastStable>();
}

/// The speed coefficient of sanders-prendergast-stable is the largest
/// eigenvalue of `D = d(F+ - F-)/dU`, `U = (rho, m, E)`, at `rho = T = 1`,
/// `u = 0`, gamma = 3 (central differences, step 1e-6: rounding ~1e-10, bound
/// 1e-8). There the momentum row and column decouple (their other entries
/// vanish; the kink of `|m|` differences to 0), so the spectrum is `D_mm` and
/// that of the (rho, E) block; the block's is 1.434 times the fastest beam's
/// `sqrt3`, which makes the odd-even mode of the original grow above CFL 0.697.
#[test]
fn sanders_prendergast_stable_step_is_the_odd_even_bound() {
    let c = SplitConstants::new(Gas::new(3.0));
    let q = |u: [f64; 3]| {
        let p = 2.0 * (u[2] - 0.5 * u[1] * u[1] / u[0]);
        let f = split_flux::<SandersPrendergast, ()>(&c, u[0], u[1] / u[0], (), p / u[0]);
        [
            f.plus.mass - f.minus.mass,
            f.plus.mom_n - f.minus.mom_n,
            f.plus.energy - f.minus.energy,
        ]
    };
    let h = 1e-6;
    let d = |i: usize, j: usize| {
        let (mut a, mut b) = ([1.0, 0.0, 0.5], [1.0, 0.0, 0.5]);
        a[j] += h;
        b[j] -= h;
        (q(a)[i] - q(b)[i]) / (2.0 * h)
    };
    for (i, j) in [(0, 1), (1, 0), (1, 2), (2, 1)] {
        assert!(d(i, j).abs() < 1e-8, "D[{i}][{j}] = {}", d(i, j));
    }
    let (trace, det) = (d(0, 0) + d(2, 2), d(0, 0) * d(2, 2) - d(0, 2) * d(2, 0));
    let largest = 0.5 * (trace + (trace * trace - 4.0 * det).sqrt());
    assert!(
        (largest - SandersPrendergastStable::XI_MAX).abs() < 1e-8,
        "{largest}"
    );
    assert!(d(1, 1) < largest);
    assert!(largest / SandersPrendergast::XI_MAX > 1.0 / 0.7);
}
