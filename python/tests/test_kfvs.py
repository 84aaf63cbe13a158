"""The Python module against the command line built from the same source.

The CLI binary is `kfvs` of `cargo build --release` in the repository (a
no-op after the root's tests), or $KFVS_BIN. Every expected value is read from
what that binary writes or prints in the same run.
"""

import csv
import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import kfvs

ROOT = Path(__file__).resolve().parents[2]
# Timings and the output folder differ between two runs of one scene.
VOLATILE = {"wall_seconds", "cells_per_s"}


@pytest.fixture(scope="session")
def cli():
    if os.environ.get("KFVS_BIN"):
        return os.environ["KFVS_BIN"]
    build = subprocess.run(
        ["cargo", "build", "--release", "--bin", "kfvs", "--message-format=json"],
        cwd=ROOT, capture_output=True, text=True, check=True,
    )
    for line in build.stdout.splitlines():
        message = json.loads(line)
        if message.get("reason") == "compiler-artifact" and message.get("executable"):
            if message["target"]["name"] == "kfvs":
                return message["executable"]
    raise RuntimeError("cargo built no kfvs binary")


def run_cli(cli, tmp_path, *args):
    """`kfvs riemann ARGS --out TMP`: its summary and folder."""
    out = tmp_path / "cli"
    subprocess.run([cli, "riemann", *args, "--out", str(out)], check=True, capture_output=True)
    return json.loads((out / "summary.json").read_text()), out


def cli_error(cli, *args):
    """The first stderr line of a refused command line (exit 2): the whole
    of a kfvs refusal, the message of clap's (before its usage hint)."""
    done = subprocess.run([cli, *args], capture_output=True, text=True)
    assert done.returncode == 2, done
    return done.stderr.splitlines()[0]


def csv_columns(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {key: [row[key] for row in rows] for key in rows[0]}


def as_csv(values):
    """Values as the CLI's CSV writes them: Rust's `{:.15e}` (correctly
    rounded, as Python's), whose exponent has no sign `+` nor leading zero."""
    parts = (f"{v:.15e}".split("e") for v in values)
    return [f"{mantissa}e{int(exponent)}" for mantissa, exponent in parts]


def without(record, keys):
    return {k: v for k, v in record.items() if k not in keys}


def test_seed_l1_and_summary_are_the_clis(cli, tmp_path):
    r = kfvs.riemann(case="seed", flux="kaniel", n=100)
    summary, _ = run_cli(cli, tmp_path, "--case", "seed", "--flux", "kaniel", "--n", "100")
    # To the bit: the same configuration, run by the same driver.
    assert r["l1"]["rho"] == summary["runs"][0]["l1"]["rho"]
    assert round(r["l1"]["rho"], 4) == 0.0203
    assert [without(x, VOLATILE) for x in r["summary"]["runs"]] == [
        without(x, VOLATILE) for x in summary["runs"]
    ]
    config = r["summary"]["config"]
    assert without(config, {"out"}) == without(summary["config"], {"out"})
    assert config["out"] == "out/seed"  # the CLI's default; nothing written there


def test_profiles_and_exact_are_the_clis_files(cli, tmp_path):
    flags = ["--case", "sod", "--flux", "kaniel,godunov", "--order", "1,2", "--n", "64"]
    _, out = run_cli(cli, tmp_path, *flags)
    r = kfvs.riemann(case="sod", flux=["kaniel", "godunov"], order=(1, 2), n=64)
    assert sorted(r["methods"]) == ["godunov", "godunov-o2", "kaniel", "kaniel-o2"]
    assert "l1" not in r  # several methods: no top-level method entries
    for method, state in r["methods"].items():
        columns = csv_columns(out / f"{method}.csv")
        for key in ("x", "rho", "u", "p", "T"):
            assert as_csv(state[key]) == columns[key], (method, key)
    columns = csv_columns(out / "exact.csv")
    for e in (r["exact"], kfvs.exact(case="sod", n=64)):
        for key in ("x", "rho", "u", "p", "T"):
            assert as_csv(e[key]) == columns[key], key


def test_exact_at_given_points_and_times():
    x = np.linspace(0.0, 1.0, 41)
    on_cells = kfvs.exact(case="sod", n=50)
    again = kfvs.exact(x=on_cells["x"], t=0.2, case="sod", n=50)  # sod's t_end is 0.2
    assert all(np.array_equal(on_cells[k], again[k]) for k in ("rho", "u", "p", "T"))
    start = kfvs.exact(x=x, t=0.0, case="sod")
    left = x < 0.5
    assert np.all(start["rho"][left] == 1.0) and np.all(start["rho"][~left] == 0.125)
    # Self-similar: the solution at (x0 + s t) depends on s only.
    s = np.linspace(-2.0, 2.0, 33)
    a = kfvs.exact(x=0.5 + 0.1 * s, t=0.1, case="sod", domain=(-1, 2))
    b = kfvs.exact(x=0.5 + 0.05 * s, t=0.05, case="sod", domain=(-1, 2))
    np.testing.assert_allclose(a["p"], b["p"], rtol=1e-12)
    with pytest.raises(ValueError, match="t = -1"):
        kfvs.exact(x=x, t=-1.0, case="sod")


def test_periodic_run_conserves_and_a_mirror_problem_stays_mirrored():
    # Colliding streams: the mirror image of the data is the data, so the
    # solution is mirror symmetric (rho even, u odd about x0 = 0.5).
    r = kfvs.riemann(left=(1, 0.7, 1), right=(1, -0.7, 1), flux="kaniel", n=80, t_end=0.15)
    rho, u = r["rho"], r["u"]
    assert r["status"] == "ok" and rho.max() > 1.3  # two shocks compressed the middle
    np.testing.assert_allclose(rho, rho[::-1], rtol=1e-12)
    np.testing.assert_allclose(u, -u[::-1], atol=1e-12)
    # Periodic: mass and energy stay at their initial totals (round-off).
    with pytest.warns(RuntimeWarning, match="boundary periodic: the exact solution is only"):
        r = kfvs.riemann(case="sod", flux="maxwell", order=2, n=60, boundary="periodic", t_end=0.3)
    dx = r["x"][1] - r["x"][0]
    mass = 0.5 * (1.0 + 0.125)
    assert abs(r["rho"].sum() * dx - mass) < 1e-13
    assert abs(r["totals_change"]["mass"]) < 1e-13
    energy = (1.0 * 0.5 + 0.1 * 0.5) / 0.4
    e = r["p"] / 0.4 + 0.5 * r["rho"] * r["u"] ** 2
    assert abs(e.sum() * dx - energy) < 1e-12
    assert r["summary"]["exact_is_reference"] is False
    assert r["l1"] is None


@pytest.mark.parametrize(
    "flags, cli_flags",
    [
        ({"flux": "kanel"}, ["--flux", "kanel"]),
        ({"n": 1}, ["--n", "1"]),
        ({"n": -3}, ["--n=-3"]),
        ({"case": "sood"}, ["--case", "sood"]),
        ({"left": (1, 0)}, ["--left", "1,0"]),
    ],
)
def test_bad_values_raise_the_clis_message(cli, flags, cli_flags):
    line = cli_error(cli, "riemann", *cli_flags)
    with pytest.raises(ValueError) as refused:
        kfvs.riemann(**flags)
    assert f"error: {refused.value}" == line
    with pytest.raises(ValueError) as refused:
        kfvs.exact(**flags)
    assert f"error: {refused.value}" == line


def test_unknown_keywords_and_panics_are_python_errors(tmp_path):
    with pytest.raises(TypeError, match="unexpected keyword argument 'fluxx'; did you mean flux"):
        kfvs.riemann(fluxx="kaniel")
    with pytest.raises(TypeError, match="'t_edn'; did you mean t_end"):
        kfvs.exact(t_edn=0.1)
    with pytest.raises(RuntimeError, match="panicked.*a test of the guard"):
        kfvs._kfvs.panic_for_test()
    scene = tmp_path / "bad.toml"
    scene.write_text('case = "sod"\nfluxes = "all"\n')
    with pytest.raises(ValueError, match="bad.toml:2"):
        kfvs.run(scene)


def test_out_writes_the_clis_files(tmp_path):
    r = kfvs.riemann(case="toro1", flux="gks", n=40, out=tmp_path / "toro1")
    written = json.loads((tmp_path / "toro1" / "summary.json").read_text())
    assert written == r["summary"]
    assert (tmp_path / "toro1" / "density.png").stat().st_size > 0
    columns = csv_columns(tmp_path / "toro1" / "gks.csv")
    assert as_csv(r["rho"]) == columns["rho"]


def test_npz_files_load_as_the_returned_arrays(tmp_path):
    # The archives `npz=True` writes are the arrays the call returns, every
    # bit, in 1D (with the exact solution) and in 2D (ny x nx).
    r = kfvs.riemann(case="sod", flux="kaniel", n=40, npz=True, out=tmp_path / "sod")
    for stem, state in (("kaniel", r), ("exact", r["exact"])):
        with np.load(tmp_path / "sod" / f"{stem}.npz") as f:
            assert sorted(f.files) == ["T", "p", "rho", "t", "u", "x"]
            for key in ("x", "rho", "u", "p", "T"):
                assert np.array_equal(f[key], state[key]), (stem, key)
            assert f["t"] == 0.2
    scene = ROOT / "runs" / "explosion.toml"
    two = kfvs.run(scene, flux="hllc", order=2, nx=12, ny=8, t_end=0.02, npz=True, out=tmp_path / "x")
    with np.load(tmp_path / "x" / "hllc-o2.npz") as f:
        for key in ("x", "y", "rho", "u", "v", "p", "T"):
            assert np.array_equal(f[key], two[key]), key
        assert f["rho"].shape == (8, 12)


def test_run_of_a_2d_scene_gives_arrays_of_its_grid(tmp_path):
    scene = tmp_path / "blast.toml"
    scene.write_text(
        'dim = 2\ncase = "explosion"\nflux = "kaniel,hllc"\nnx = 24\nny = 16\nt_end = 0.02\n'
    )
    r = kfvs.run(scene, order=(1, 2), vtk=False)
    assert sorted(r["methods"]) == ["hllc", "hllc-o2", "kaniel", "kaniel-o2"]
    assert r["x"].shape == (24,) and r["y"].shape == (16,)
    for state in r["methods"].values():
        for key in ("rho", "u", "v", "p", "T"):
            assert state[key].shape == (16, 24), key
        np.testing.assert_allclose(state["T"], state["p"] / state["rho"], rtol=1e-14)
        assert state["status"] == "ok" and state["t"] == pytest.approx(0.02)
    # A disc at the centre of the square: the state is mirror symmetric in
    # x and in y (u odd in x, v odd in y), and no wave has left by t_end.
    assert r["summary"]["config"]["x_range"] == r["summary"]["config"]["y_range"]
    for state in r["methods"].values():
        np.testing.assert_allclose(state["rho"], state["rho"][:, ::-1], rtol=1e-12)
        np.testing.assert_allclose(state["rho"], state["rho"][::-1, :], rtol=1e-12)
        np.testing.assert_allclose(state["u"], -state["u"][:, ::-1], atol=1e-12)
        np.testing.assert_allclose(state["v"], -state["v"][::-1, :], atol=1e-12)
        assert abs(state["totals_change"]["mass"]) < 1e-13
    assert r["summary"]["config"]["nx"] == 24 and r["summary"]["config"]["vtk"] is False
    one = kfvs.run(ROOT / "runs" / "explosion.toml", flux="kaniel", order=1, nx=12, ny=12, t_end=0.01)
    assert one["rho"].shape == (12, 12) and one["method"] == "kaniel"
