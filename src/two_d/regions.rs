//! 2D initial data written in a scene file: a background state and regions
//! painted over it in order (a later region wins where regions overlap), so
//! that a user can set up Lax–Liu, a new Riemann configuration or a bubble
//! without Rust. Values are point values at the cell centres, as for the
//! built-in cases ([`super::cases`]).
//!
//! ```toml
//! background = [1.0, 0.0, 0.0, 1.0]           # rho, u, v, p everywhere first
//! [[region]]
//! shape = "rectangle"                          # x0 <= x < x1, y0 <= y < y1
//! x = [0.5, 1.0]
//! y = [0.5, 1.0]
//! state = [1.5, 0.0, 0.0, 1.5]
//! [[region]]
//! shape = "disc"                               # |(x, y) - centre| < radius
//! centre = [0.5, 0.5]
//! radius = 0.2
//! state = [0.1, 0.0, 0.0, 0.1]
//! [[region]]
//! shape = "half-plane"                         # normal . ((x, y) - through) >= 0
//! normal = [1.0, 1.0]
//! through = [0.5, 0.5]
//! state = [0.125, 0.0, 0.0, 0.1]
//! [[region]]
//! shape = "quadrants"                          # four states around centre,
//! centre = [0.5, 0.5]                          # as Lax & Liu number them
//! upper_right = [1.5, 0.0, 0.0, 1.5]
//! upper_left = [0.5323, 1.206, 0.0, 0.3]
//! lower_left = [0.138, 1.206, 1.206, 0.029]
//! lower_right = [0.5323, 0.0, 1.206, 0.3]
//! ```
//!
//! Over a built-in case the regions paint over the case's data; without a
//! case every cell must be covered (by `background` or the regions), which is
//! checked before a run starts.

use serde::{Deserialize, Serialize};

use super::grid::{Conserved2d, Grid2d, Primitive2d, State2d};
use crate::error::{KfvsError, Result};
use crate::gas::Gas;

/// A primitive state `[rho, u, v, p]` as written in a file.
pub type StateSpec = [f64; 4];

/// One region of a scene file (`[[region]]`).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(tag = "shape", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Region {
    /// `x[0] <= x < x[1]` and `y[0] <= y < y[1]`.
    Rectangle {
        x: [f64; 2],
        y: [f64; 2],
        state: StateSpec,
    },
    /// `|(x, y) - centre| < radius`.
    Disc {
        centre: [f64; 2],
        radius: f64,
        state: StateSpec,
    },
    /// `normal . ((x, y) - through) >= 0`: the side the normal points to.
    HalfPlane {
        normal: [f64; 2],
        through: [f64; 2],
        state: StateSpec,
    },
    /// Four states around `centre`, the whole plane: `upper_right` for
    /// `x >= cx, y >= cy`, then counter-clockwise (Lax & Liu's quadrants 1-4).
    Quadrants {
        centre: [f64; 2],
        upper_right: StateSpec,
        upper_left: StateSpec,
        lower_left: StateSpec,
        lower_right: StateSpec,
    },
}

/// The state a file's `[rho, u, v, p]` stands for.
pub fn primitive(s: &StateSpec) -> Primitive2d {
    Primitive2d::new(s[0], s[1], s[2], s[3])
}

/// A state as a file writes it, `[rho, u, v, p]`.
pub fn spec(w: Primitive2d) -> StateSpec {
    [w.rho, w.u, w.v, w.p]
}

/// `s` is an admissible state: finite, `rho > 0`, `p > 0`.
pub fn check_state(what: &str, s: &StateSpec) -> Result<()> {
    let ok = s.iter().all(|v| v.is_finite()) && s[0] > 0.0 && s[3] > 0.0;
    if ok {
        Ok(())
    } else {
        Err(KfvsError::invalid(
            what,
            format!("{s:?}"),
            "a state [rho, u, v, p] with finite values, rho > 0 and p > 0",
        ))
    }
}

fn check_point(what: &str, p: &[f64; 2]) -> Result<()> {
    if p.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(KfvsError::invalid(what, format!("{p:?}"), "finite numbers"))
    }
}

impl Region {
    /// The state this region gives the point `(x, y)`, if it covers it.
    #[inline]
    pub fn at(&self, x: f64, y: f64) -> Option<Primitive2d> {
        match self {
            Region::Rectangle {
                x: rx,
                y: ry,
                state,
            } => (rx[0] <= x && x < rx[1] && ry[0] <= y && y < ry[1]).then(|| primitive(state)),
            Region::Disc {
                centre,
                radius,
                state,
            } => {
                let (dx, dy) = (x - centre[0], y - centre[1]);
                (dx * dx + dy * dy < radius * radius).then(|| primitive(state))
            }
            Region::HalfPlane {
                normal,
                through,
                state,
            } => {
                // Both terms rounded the same way for (x, y) and (y, x): a
                // diagonal normal gives data symmetric about the diagonal bitwise.
                ((x - through[0]) * normal[0] + (y - through[1]) * normal[1] >= 0.0)
                    .then(|| primitive(state))
            }
            Region::Quadrants {
                centre,
                upper_right,
                upper_left,
                lower_left,
                lower_right,
            } => Some(primitive(match (x >= centre[0], y >= centre[1]) {
                (true, true) => upper_right,
                (false, true) => upper_left,
                (false, false) => lower_left,
                (true, false) => lower_right,
            })),
        }
    }

    /// Every refusal names the region (`what`, e.g. `region[2]`), the value
    /// and what would be valid.
    pub fn validate(&self, what: &str) -> Result<()> {
        let state = |s: &StateSpec| check_state(&format!("{what}.state"), s);
        match self {
            Region::Rectangle { x, y, state: s } => {
                for (key, r) in [("x", x), ("y", y)] {
                    if !(r[0].is_finite() && r[1].is_finite() && r[0] < r[1]) {
                        return Err(KfvsError::invalid(
                            format!("{what}.{key}"),
                            format!("{r:?}"),
                            "a range [lo, hi] of finite numbers with lo < hi",
                        ));
                    }
                }
                state(s)
            }
            Region::Disc {
                centre,
                radius,
                state: s,
            } => {
                check_point(&format!("{what}.centre"), centre)?;
                if !(radius.is_finite() && *radius > 0.0) {
                    return Err(KfvsError::invalid(
                        format!("{what}.radius"),
                        radius,
                        "a finite number > 0",
                    ));
                }
                state(s)
            }
            Region::HalfPlane {
                normal,
                through,
                state: s,
            } => {
                check_point(&format!("{what}.through"), through)?;
                check_point(&format!("{what}.normal"), normal)?;
                if normal[0] == 0.0 && normal[1] == 0.0 {
                    return Err(KfvsError::invalid(
                        format!("{what}.normal"),
                        format!("{normal:?}"),
                        "a non-zero vector (the side it points to is the region)",
                    ));
                }
                state(s)
            }
            Region::Quadrants {
                centre,
                upper_right,
                upper_left,
                lower_left,
                lower_right,
            } => {
                check_point(&format!("{what}.centre"), centre)?;
                for (key, s) in [
                    ("upper_right", upper_right),
                    ("upper_left", upper_left),
                    ("lower_left", lower_left),
                    ("lower_right", lower_right),
                ] {
                    check_state(&format!("{what}.{key}"), s)?;
                }
                Ok(())
            }
        }
    }
}

/// The state at `(x, y)`: the last region covering it, else `base`.
#[inline]
pub fn paint(regions: &[Region], x: f64, y: f64, base: Option<Primitive2d>) -> Option<Primitive2d> {
    regions.iter().rev().find_map(|r| r.at(x, y)).or(base)
}

/// Refuse (as `what`) initial data without a case that leave a cell of
/// `grid` uncovered.
pub fn check_coverage(
    what: &str,
    grid: &Grid2d,
    background: Option<&StateSpec>,
    regions: &[Region],
) -> Result<()> {
    match first_uncovered(grid, background.map(primitive), regions) {
        None => Ok(()),
        Some((i, j)) => Err(KfvsError::invalid(
            what,
            format!(
                "nothing at cell ({i}, {j}), (x, y) = ({:.6}, {:.6})",
                grid.x(i),
                grid.y(j)
            ),
            "a background = [rho, u, v, p], or regions that cover every cell, when the scene names no case",
        )),
    }
}

/// The state of `grid` from `background` and `regions` alone (no case):
/// every cell must be covered.
pub fn state_of(
    gas: Gas,
    grid: &Grid2d,
    background: Option<&StateSpec>,
    regions: &[Region],
) -> Result<State2d> {
    check_coverage("initial state", grid, background, regions)?;
    let base = background.map(primitive);
    Ok(State2d::from_fn(gas, grid, |x, y| {
        paint(regions, x, y, base).expect("covered: checked above")
    }))
}

/// The first cell (row by row) that neither `base` nor a region covers.
pub fn first_uncovered(
    grid: &Grid2d,
    base: Option<Primitive2d>,
    regions: &[Region],
) -> Option<(usize, usize)> {
    if base.is_some()
        || regions
            .iter()
            .any(|r| matches!(r, Region::Quadrants { .. }))
    {
        return None;
    }
    (0..grid.ny)
        .flat_map(|j| (0..grid.nx).map(move |i| (i, j)))
        .find(|&(i, j)| paint(regions, grid.x(i), grid.y(j), None).is_none())
}

/// `regions` painted over the cells of `state` (a case's data).
pub fn paint_over(gas: Gas, grid: &Grid2d, regions: &[Region], state: &mut State2d) {
    if regions.is_empty() {
        return;
    }
    for j in 0..grid.ny {
        for i in 0..grid.nx {
            if let Some(w) = paint(regions, grid.x(i), grid.y(j), None) {
                state.set(i, j, Conserved2d::of(gas, &w));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each shape covers what its docs say; later regions win; coverage is
    /// checked without a case.
    #[test]
    fn regions_paint_in_order_and_coverage_is_checked() {
        let a = [1.0, 0.0, 0.0, 1.0];
        let b = [2.0, 0.5, 0.0, 2.0];
        let rect = Region::Rectangle {
            x: [0.0, 0.5],
            y: [0.0, 1.0],
            state: a,
        };
        let disc = Region::Disc {
            centre: [0.5, 0.5],
            radius: 0.1,
            state: b,
        };
        assert_eq!(rect.at(0.25, 0.5), Some(primitive(&a)));
        assert_eq!(rect.at(0.5, 0.5), None, "half-open on the right");
        let regions = [rect, disc];
        assert_eq!(paint(&regions, 0.45, 0.5, None), Some(primitive(&b)));
        assert_eq!(paint(&regions, 0.75, 0.1, None), None);
        let half = Region::HalfPlane {
            normal: [-1.0, 0.0],
            through: [0.5, 0.0],
            state: b,
        };
        assert!(half.at(0.4, 7.0).is_some() && half.at(0.6, 7.0).is_none());
        let grid = Grid2d::new(4, 2, [0.0, 1.0], [0.0, 1.0]);
        assert_eq!(
            first_uncovered(&grid, None, std::slice::from_ref(&rect)),
            Some((2, 0))
        );
        let right_half = Region::HalfPlane {
            normal: [1.0, 0.0],
            through: [0.5, 0.0],
            state: b,
        };
        assert_eq!(first_uncovered(&grid, None, &[rect, right_half]), None);
        let bad = Region::Disc {
            centre: [0.0, 0.0],
            radius: -1.0,
            state: a,
        };
        let e = bad.validate("region[1]").unwrap_err().to_string();
        assert!(e.contains("region[1].radius") && e.contains("-1"), "{e}");
    }
}
