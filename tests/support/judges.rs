//! What the 2D scenes are judged by: errors against exact and reference
//! solutions, symmetry, positivity, shock positions and the growth of the
//! odd-even perturbation.
//!
//! - planar Riemann problems (the Sod cases): a line cut along the normal
//!   against [`kfvs::riemann::ExactRiemann`] with the normal velocity;
//! - the explosion: the density against the fine radial solution of
//!   [`super::radial`] at each cell's radius, over a disc;
//! - the Lax-Liu problems: the distance to the transposed solution (they are
//!   symmetric about the diagonal) and the L1 distance to a finer run,
//!   averaged onto the coarse cells;
//! - the double Mach reflection: the incident shock's position in a row
//!   against `x_s(t)`;
//! - Quirk's test: how far the solution has left y-independence
//!   ([`kfvs::study::quirk::odd_even`], in the library for the Quirk study).
//!
//! All L1 measures are absolute (`sum |q - q_ref| * cell size`), as in
//! [`kfvs::analysis`].

use super::radial::{solve_radial, Geometry, RadialFlux, RadialParams, RadialSolution};
use kfvs::error::{KfvsError, Result};
use kfvs::gas::{Gas, Primitive};
use kfvs::riemann::ExactRiemann;
use kfvs::two_d::cases::{Case2d, Initial2d};
use kfvs::two_d::grid::{Grid2d, Primitive2d, State2d};
use kfvs::two_d::regions::{primitive, Region};

/// The cells of a line cut along the normal of a planar problem: for each,
/// its signed distance `s` from the diaphragm along the normal and its
/// density. `ds` is the spacing of the cut points.
#[derive(Debug, Clone, PartialEq)]
pub struct NormalCut {
    pub s: Vec<f64>,
    pub ds: f64,
    pub rho: Vec<f64>,
}

/// The cut through `through` along `normal` of `state`: the row of cells
/// through it for a normal along x, the column for one along y, and the
/// cells `(i, i)` for the diagonal normal `(1, 1)/sqrt2` on a square grid of
/// square cells with `through` at its centre. Other cuts are an error.
pub fn normal_cut(
    grid: &Grid2d,
    state: &State2d,
    normal: [f64; 2],
    through: [f64; 2],
) -> Result<NormalCut> {
    let nearest =
        |v: f64, min: f64, d: f64, n: usize| (((v - min) / d).floor().max(0.0) as usize).min(n - 1);
    let s_of = |x: f64, y: f64| (x - through[0]) * normal[0] + (y - through[1]) * normal[1];
    let cells: Vec<(usize, usize)> = if normal == [1.0, 0.0] {
        let j = nearest(through[1], grid.y_min, grid.dy, grid.ny);
        (0..grid.nx).map(|i| (i, j)).collect()
    } else if normal == [0.0, 1.0] {
        let i = nearest(through[0], grid.x_min, grid.dx, grid.nx);
        (0..grid.ny).map(|j| (i, j)).collect()
    } else {
        let centred = (through[0] - 0.5 * (grid.x_min + grid.x_max)).abs() < 1e-12
            && (through[1] - 0.5 * (grid.y_min + grid.y_max)).abs() < 1e-12;
        let diagonal = (normal[0] - normal[1]).abs() < 1e-15
            && (normal[0] - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-15;
        if !(diagonal && centred && grid.nx == grid.ny && grid.dx == grid.dy) {
            return Err(KfvsError::invalid(
                "line cut",
                format!("normal {normal:?} through {through:?} on {} x {}", grid.nx, grid.ny),
                "a normal along x or y, or (1, 1)/sqrt2 through the centre of a square grid of square cells",
            ));
        }
        (0..grid.nx).map(|i| (i, i)).collect()
    };
    let ds = if normal == [0.0, 1.0] {
        grid.dy
    } else if normal == [1.0, 0.0] {
        grid.dx
    } else {
        grid.dx * std::f64::consts::SQRT_2
    };
    Ok(NormalCut {
        s: cells
            .iter()
            .map(|&(i, j)| s_of(grid.x(i), grid.y(j)))
            .collect(),
        ds,
        rho: cells.iter().map(|&(i, j)| state.get(i, j).rho).collect(),
    })
}

/// The exact solution of a planar Riemann problem along its normal, with the
/// normal velocity as the 1D velocity (the tangential one is carried).
/// Errors for other initial data.
pub fn planar_exact(gas: Gas, initial: &Initial2d) -> Result<ExactRiemann> {
    let Initial2d::Painted {
        base: before,
        region: Region::HalfPlane { normal, state, .. },
    } = *initial
    else {
        return Err(KfvsError::invalid(
            "initial data",
            format!("{initial:?}"),
            "a planar Riemann problem",
        ));
    };
    let along = |w: Primitive2d| Primitive::new(w.rho, w.u * normal[0] + w.v * normal[1], w.p);
    ExactRiemann::new(gas, along(before), along(primitive(&state)))
        .map_err(|e| KfvsError::invalid("planar Riemann problem", e, "a solvable problem"))
}

/// L1 error of the density on the normal cut of a planar Riemann problem at
/// time `t > 0`: `sum_k |rho_k - rho_exact(s_k / t)| ds`.
pub fn planar_l1_rho(
    gas: Gas,
    grid: &Grid2d,
    state: &State2d,
    initial: &Initial2d,
    t: f64,
) -> Result<f64> {
    let exact = planar_exact(gas, initial)?;
    let Initial2d::Painted {
        region: Region::HalfPlane {
            normal, through, ..
        },
        ..
    } = *initial
    else {
        unreachable!("checked by planar_exact")
    };
    let cut = normal_cut(grid, state, normal, through)?;
    Ok(cut
        .s
        .iter()
        .zip(&cut.rho)
        .map(|(&s, &rho)| (rho - exact.sample(s / t).rho).abs())
        .sum::<f64>()
        * cut.ds)
}

/// The fine radial reference of a case whose data are a disc (the
/// explosion): cylindrical symmetry on `[0, r_max]` with `cells` cells at
/// CFL 0.45 with `flux`, until the case's end time.
pub fn radial_reference(
    case: &Case2d,
    r_max: f64,
    cells: usize,
    flux: RadialFlux,
) -> Result<RadialSolution> {
    let Initial2d::Painted {
        base: outside,
        region: Region::Disc { radius, state, .. },
    } = case.initial
    else {
        return Err(KfvsError::invalid(
            "initial data",
            case.name,
            "a disc (radially symmetric data)",
        ));
    };
    let inside = primitive(&state);
    let radial = |w: Primitive2d| Primitive::new(w.rho, 0.0, w.p);
    if inside.u != 0.0 || inside.v != 0.0 || outside.u != 0.0 || outside.v != 0.0 {
        return Err(KfvsError::invalid(
            "disc data",
            case.name,
            "gas at rest inside and outside (radially symmetric)",
        ));
    }
    let params = RadialParams {
        geometry: Geometry::Cylindrical,
        r_max,
        cells,
        t_end: case.t_end,
        cfl: 0.45,
        flux,
    };
    solve_radial(case.gas(), &params, |r| {
        if r < radius {
            radial(inside)
        } else {
            radial(outside)
        }
    })
}

/// L1 distance of the density to the radial reference over the disc
/// `|x - centre| < r_limit`: `sum |rho_ij - rho_ref(r_ij)| dx dy`.
pub fn radial_l1_rho(
    grid: &Grid2d,
    state: &State2d,
    centre: [f64; 2],
    reference: &RadialSolution,
    r_limit: f64,
) -> f64 {
    let mut sum = 0.0;
    for j in 0..grid.ny {
        for i in 0..grid.nx {
            let (dx, dy) = (grid.x(i) - centre[0], grid.y(j) - centre[1]);
            let r = (dx * dx + dy * dy).sqrt();
            if r < r_limit {
                sum += (state.get(i, j).rho - reference.at(r).rho).abs();
            }
        }
    }
    sum * grid.dx * grid.dy
}

/// Largest difference between the solution and its mirror image in the
/// diagonal `x = y`: `max |U(i, j) - T U(j, i)|` over the cells and the four
/// components, `T` swapping the momenta. Zero for a symmetric solution
/// computed symmetrically. Needs `nx = ny`.
pub fn diagonal_asymmetry(state: &State2d) -> f64 {
    assert_eq!(state.nx, state.ny, "a square grid");
    let mut worst = 0.0f64;
    for j in 0..state.ny {
        for i in 0..state.nx {
            let (a, b) = (state.get(i, j), state.get(j, i));
            worst = worst
                .max((a.rho - b.rho).abs())
                .max((a.mom_x - b.mom_y).abs())
                .max((a.mom_y - b.mom_x).abs())
                .max((a.e_total - b.e_total).abs());
        }
    }
    worst
}

/// L1 distance of the density of a coarse run to a fine run of the same
/// domain, the fine cells averaged in blocks onto the coarse ones: `sum
/// |rho_c - mean(rho_f)| dx_c dy_c`. The fine grid must refine the coarse one
/// by whole factors.
pub fn l1_rho_to_finer(
    coarse_grid: &Grid2d,
    coarse: &State2d,
    fine_grid: &Grid2d,
    fine: &State2d,
) -> Result<f64> {
    let (fx, fy) = (
        fine_grid.nx / coarse_grid.nx.max(1),
        fine_grid.ny / coarse_grid.ny.max(1),
    );
    if fx == 0
        || fy == 0
        || fx * coarse_grid.nx != fine_grid.nx
        || fy * coarse_grid.ny != fine_grid.ny
    {
        return Err(KfvsError::invalid(
            "fine grid",
            format!("{} x {}", fine_grid.nx, fine_grid.ny),
            format!(
                "whole multiples of the coarse {} x {}",
                coarse_grid.nx, coarse_grid.ny
            ),
        ));
    }
    let mut sum = 0.0;
    let inv = 1.0 / (fx * fy) as f64;
    for j in 0..coarse_grid.ny {
        for i in 0..coarse_grid.nx {
            let mut mean = 0.0;
            for l in 0..fy {
                for k in 0..fx {
                    mean += fine.get(i * fx + k, j * fy + l).rho;
                }
            }
            sum += (coarse.get(i, j).rho - mean * inv).abs();
        }
    }
    Ok(sum * coarse_grid.dx * coarse_grid.dy)
}

/// Smallest density and pressure over the interior cells.
pub fn min_rho_p(gas: Gas, state: &State2d) -> (f64, f64) {
    let (mut rho, mut p) = (f64::INFINITY, f64::INFINITY);
    for j in 0..state.ny {
        for i in 0..state.nx {
            let w = state.get(i, j).primitive(gas);
            rho = rho.min(w.rho);
            p = p.min(w.p);
        }
    }
    (rho, p)
}

/// Where the density of row `j` last crosses `level` going right: between
/// the rightmost cell above `level` and its right neighbour, the crossing
/// interpolated linearly between their centres. `None` if no cell of the row
/// (but the last) is above `level`.
pub fn front_x(grid: &Grid2d, state: &State2d, j: usize, level: f64) -> Option<f64> {
    let i = (0..grid.nx - 1)
        .rev()
        .find(|&i| state.get(i, j).rho > level)?;
    let (a, b) = (state.get(i, j).rho, state.get(i + 1, j).rho);
    Some(grid.x(i) + grid.dx * (a - level) / (a - b))
}
