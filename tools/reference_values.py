#!/usr/bin/env python3
"""High-precision reference values for the tests of src/special.rs (mpmath, 40 digits).

    python3 tools/reference_values.py table
        prints the Rust tables ERFC_REF / PHI_REF / EXP_HI_LO_REF embedded in the
        unit tests (arguments and the correctly rounded f64 value).

    python3 tools/reference_values.py file DIR [N] [SEED]
        writes DIR/ref_erfc.txt, DIR/ref_phi.txt, DIR/ref_exp.txt and
        DIR/ref_tail.txt (erfc(|s|/sqrt2) for s = the argument) with N random
        arguments each; every line is "x  v  e" where v is the correctly rounded
        f64 value and e = (true - v) / ulp(v) (so the error of a candidate w in ulp
        is (w - v)/ulp(v) - e).  Used by the ignored test `accuracy_vs_mpmath_files`
        (SPECIAL_REF_DIR=DIR cargo test --release -- --ignored accuracy_vs_mpmath).
"""
import os
import random
import sys

import mpmath as mp

mp.mp.dps = 40

ERFC_X = [0.0, 1e-300, 1e-10, 1e-3, 0.1, 0.46875, 0.5, 0.84375, 1.0, 1.25, 2.0,
          1 / 0.35, 3.0, 4.0, 5.0, 6.0, 6.5, 8.0, 10.0, 13.0, 16.0, 20.0, 22.0,
          24.0, 26.0, 26.5, 26.6, 27.0, 27.2, 27.22]
PHI_S = [0.0, 1e-8, 0.5, 1.0, 1.5, 2.0, -3.0, 5.0, 8.0, 10.0, 15.0, 20.0, 25.0,
         30.0, 35.0, 37.0, 37.5, 38.0, 38.5]


# (hi, lo) pairs for exp_hi_lo: lo is not absorbed by hi + lo in f64 arithmetic.
EXP_HI_LO_ARGS = [(-0.25, -1e-17), (1.0, 3e-17), (-512.0, 2.5e-14), (700.5, -1.1e-13),
                  (-1.5, -0.75), (-739.84, 3.7e-14), (-744.5, 1.25e-14), (-20.0, 0.3)]


def erfc(x):
    return mp.erfc(mp.mpf(x))


def phi(s):
    s = mp.mpf(s)
    return mp.exp(-s * s / 2) / mp.sqrt(2 * mp.pi)


def tail(s):
    """erfc(|s|/sqrt2) with the exact quotient (the second result of
    normal_density_and_tail)."""
    return mp.erfc(abs(mp.mpf(s)) / mp.sqrt(2))


def ulp(v):
    v = abs(v)
    if v < 2.2250738585072014e-308:
        return mp.mpf(2) ** -1074
    _, e = mp.frexp(v)  # v = m 2^e, m in [0.5, 1)
    return mp.mpf(2) ** (e - 53)


def to_f64(v):
    """Correctly rounded conversion (mpf -> float rounds to 53 bits first, which
    would double-round subnormal results)."""
    if abs(v) < mp.mpf(2) ** -1022:
        return float(int(mp.nint(v * mp.mpf(2) ** 1074))) * 2.0 ** -1074
    return float(v)


def table():
    for name, f, xs in (("ERFC_REF", erfc, ERFC_X), ("PHI_REF", phi, PHI_S)):
        print(f"const {name}: [(f64, f64); {len(xs)}] = [")
        for x in xs:
            print(f"    ({float(x)!r}, {to_f64(f(x))!r}),")
        print("];")
    print(f"const EXP_HI_LO_REF: [(f64, f64, f64); {len(EXP_HI_LO_ARGS)}] = [")
    for hi, lo in EXP_HI_LO_ARGS:
        v = mp.exp(mp.mpf(hi) + mp.mpf(lo))
        print(f"    ({hi!r}, {lo!r}, {to_f64(v)!r}),")
    print("];")


def files(out_dir, n, seed):
    rng = random.Random(seed)

    def erfc_arg(i):
        k = i % 4
        if k == 0:
            return rng.uniform(0, 1)
        if k == 1:
            return rng.uniform(0, 27.3)
        if k == 2:
            return rng.uniform(0, 6)
        return 10 ** rng.uniform(-8, 0)

    def phi_arg(i):
        return rng.uniform(-38.6, 38.6) if i % 2 else rng.uniform(-4, 4)

    def exp_arg(i):
        return rng.uniform(-745.2, 709.78) if i % 2 else rng.uniform(-2, 2)

    def tail_arg(i):
        return rng.uniform(-38.6, 38.6) if i % 2 else rng.uniform(-8, 8)

    for name, f, arg in (("erfc", erfc, erfc_arg), ("phi", phi, phi_arg),
                         ("exp", lambda x: mp.exp(mp.mpf(x)), exp_arg),
                         ("tail", tail, tail_arg)):
        with open(os.path.join(out_dir, f"ref_{name}.txt"), "w") as fh:
            for i in range(n):
                x = arg(i)
                v = f(x)
                r = to_f64(v)
                fh.write(f"{x!r} {r!r} {float((v - mp.mpf(r)) / ulp(r))!r}\n")


if __name__ == "__main__":
    if len(sys.argv) >= 2 and sys.argv[1] == "table":
        table()
    elif len(sys.argv) >= 3 and sys.argv[1] == "file":
        files(sys.argv[2], int(sys.argv[3]) if len(sys.argv) > 3 else 100000,
              int(sys.argv[4]) if len(sys.argv) > 4 else 1)
    else:
        sys.exit(__doc__)
