//! Shared helpers of the integration tests.
#![allow(dead_code)]

pub mod golden;
pub mod vti;

use std::path::{Path, PathBuf};

use kfvs::analysis::{l1_errors, L1Errors};
use kfvs::boundary::{Boundaries, Side};
use kfvs::cases::{self, RiemannProblem};
use kfvs::flux::FluxName;
use kfvs::gas::{Gas, Primitive};
use kfvs::grid::Grid;
use kfvs::riemann::ExactRiemann;
use kfvs::scheme::Order;
use kfvs::solver::run;
use kfvs::time_loop::{RunParams, RunResult};

pub fn problem(case: &str) -> RiemannProblem {
    cases::find(case).expect("built-in case").problem
}

pub fn params(flux: FluxName, cfl: f64, t_end: f64, b: Side<Primitive>) -> RunParams<Boundaries> {
    RunParams::new(flux, cfl, t_end, Boundaries::both(b))
}

/// Every method: each flux at first order, at second order with van Leer and
/// at third (WENO5-Z + SSP-RK3).
pub fn methods() -> Vec<(FluxName, Order)> {
    [Order::First, Order::Second, Order::Third]
        .into_iter()
        .flat_map(|o| FluxName::ALL.iter().map(move |&f| (f, o)))
        .collect()
}

/// The run parameters of a method.
pub fn method_params(
    flux: FluxName,
    order: Order,
    cfl: f64,
    t_end: f64,
    b: Side<Primitive>,
) -> RunParams<Boundaries> {
    RunParams {
        order,
        ..params(flux, cfl, t_end, b)
    }
}

/// Run a Riemann problem with transmissive boundaries; return the result and
/// its L1 errors against the exact solution at the cell centres.
pub fn solve(
    p: &RiemannProblem,
    flux: FluxName,
    n: usize,
    cfl: f64,
) -> (RunResult<Grid>, L1Errors) {
    solve_order(p, flux, Order::First, n, cfl)
}

/// `solve` at a given order (second order with van Leer).
pub fn solve_order(
    p: &RiemannProblem,
    flux: FluxName,
    order: Order,
    n: usize,
    cfl: f64,
) -> (RunResult<Grid>, L1Errors) {
    let gas = Gas::new(p.gamma);
    let grid = Grid::new(n, p.domain[0], p.domain[1]);
    let params = method_params(flux, order, cfl, p.t_end, Side::Transmissive);
    let r = run(gas, grid, &p.initial_cells(&grid), &params);
    let exact =
        ExactRiemann::new(gas, p.left, p.right)
            .unwrap()
            .sample_at(&grid.centres(), p.x0, p.t_end);
    let e = l1_errors(grid.dx, &r.primitives(), &exact);
    (r, e)
}

/// The mirror image of a problem on its domain: x -> a + b - x.
pub fn mirrored(p: &RiemannProblem) -> RiemannProblem {
    RiemannProblem {
        left: p.right.mirrored(),
        right: p.left.mirrored(),
        x0: p.domain[0] + p.domain[1] - p.x0,
        ..*p
    }
}

pub fn prim(rho: f64, u: f64, p: f64) -> Primitive {
    Primitive::new(rho, u, p)
}

/// A periodic profile with a density wave and a jump, moving both ways.
pub fn periodic_data(n: usize) -> (Grid, Vec<Primitive>) {
    let grid = Grid::new(n, 0.0, 1.0);
    let cells = (0..n)
        .map(|i| {
            let x = grid.x(i);
            let s = (2.0 * std::f64::consts::PI * x).sin();
            if x < 0.5 {
                prim(1.0 + 0.3 * s, 0.4 + 0.2 * s, 1.0)
            } else {
                prim(0.3, -0.2, 0.2 + 0.05 * s)
            }
        })
        .collect();
    (grid, cells)
}

/// Run the `kfvs` binary from the crate root.
pub fn kfvs(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_kfvs"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the binary runs")
}

/// The `kfvs` binary started from the crate root with `args` and `--out
/// out`, its output discarded.
pub fn spawn_kfvs(args: &[&str], out: &Path) -> std::process::Child {
    std::process::Command::new(env!("CARGO_BIN_EXE_kfvs"))
        .args(args)
        .arg("--out")
        .arg(out)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("the binary starts")
}

/// Every file under `dir`, its subfolders' included.
pub fn walk(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let path = entry.path();
        if path.is_dir() {
            out.extend(walk(&path));
        } else {
            out.push(path);
        }
    }
    out
}

/// Whether `path` is a whole file of its kind: VTK and ParaView files end
/// with their closing tag, PNG with its IEND chunk, JSON parses, CSV rows
/// have the header's width and the last ends with a newline.
pub fn complete(path: &Path) -> bool {
    let bytes = std::fs::read(path).unwrap();
    let text = || String::from_utf8_lossy(&bytes).into_owned();
    match path.extension().and_then(|e| e.to_str()) {
        Some("vti" | "pvd") => bytes.ends_with(b"</VTKFile>\n"),
        Some("png") => bytes.len() > 12 && &bytes[bytes.len() - 8..bytes.len() - 4] == b"IEND",
        Some("json") => serde_json::from_slice::<serde_json::Value>(&bytes).is_ok(),
        Some("csv") => {
            let t = text();
            let mut lines = t.lines();
            let width = lines.next().map_or(0, |h| h.split(',').count());
            t.ends_with('\n') && width > 0 && lines.all(|l| l.split(',').count() == width)
        }
        _ => true,
    }
}
