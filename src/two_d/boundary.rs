//! The ghost layers of a 2D grid from one [`Side`] per side (the kinds and
//! their rules in [`crate::boundary`], shared with 1D).
//!
//! The x ghost columns are filled for the interior rows first, then the y ghost
//! rows over the whole stored width, so corners are defined (the unsplit
//! first-order update does not read them). A split side gives each ghost the
//! segment of its own centre's coordinate along the side.

use super::grid::{Conserved2d, Grid2d, Primitive2d, State2d, GHOSTS};
use crate::boundary::{check_periodic_pair, BoundarySpec, InflowState, Side, SidesSpec};
use crate::error::{KfvsError, Result};
use crate::gas::Gas;

impl InflowState for Primitive2d {
    const LAYOUT: &'static str = "[rho, u, v, p]";
    fn from_values(values: &[f64]) -> Option<Self> {
        match values {
            &[rho, u, v, p] => Some(Primitive2d::new(rho, u, v, p)),
            _ => None,
        }
    }
    fn values(&self) -> Vec<f64> {
        vec![self.rho, self.u, self.v, self.p]
    }
    fn is_admissible(&self) -> bool {
        let finite = self.rho.is_finite() && self.p.is_finite();
        finite && self.rho > 0.0 && self.p > 0.0 && self.u.is_finite() && self.v.is_finite()
    }
}

/// The boundaries of the four sides.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Boundaries2d {
    pub left: Side<Primitive2d>,
    pub right: Side<Primitive2d>,
    pub bottom: Side<Primitive2d>,
    pub top: Side<Primitive2d>,
}

impl Boundaries2d {
    pub const fn all(side: Side<Primitive2d>) -> Self {
        Self {
            left: side,
            right: side,
            bottom: side,
            top: side,
        }
    }

    /// Periodic sides come in opposite pairs; split points are finite and
    /// inflow states admissible.
    pub fn validate(&self) -> Result<()> {
        check_periodic_pair("left/right", self.left, self.right)?;
        check_periodic_pair("bottom/top", self.bottom, self.top)?;
        for side in [self.left, self.right, self.bottom, self.top] {
            side.validate()?;
        }
        Ok(())
    }

    /// The boundaries of a scene's `boundary` key: one name for all four
    /// sides, or a table of all four (see [`BoundarySpec`]).
    pub fn of_spec(spec: &BoundarySpec, what: &str) -> Result<Self> {
        let b = match spec {
            BoundarySpec::Name(text) => match Side::parse(text) {
                Some(side) => Self::all(side),
                None => {
                    return Err(KfvsError::invalid(
                        what,
                        format!("{text:?}"),
                        format!(
                        "one of {} for all four sides, or a table of left, right, bottom and top",
                        Side::<Primitive2d>::NAMES
                    ),
                    ))
                }
            },
            BoundarySpec::Sides(sides) => {
                let s = sides.sides(what, &["left", "right", "bottom", "top"])?;
                Self {
                    left: s[0],
                    right: s[1],
                    bottom: s[2],
                    top: s[3],
                }
            }
        };
        b.validate()?;
        Ok(b)
    }

    /// How the boundaries are written in `config.toml`: the table of all
    /// four sides.
    pub fn spec(&self) -> BoundarySpec {
        BoundarySpec::Sides(SidesSpec {
            left: Some(self.left.spec()),
            right: Some(self.right.spec()),
            bottom: Some(self.bottom.spec()),
            top: Some(self.top.spec()),
        })
    }

    /// Fill the ghost layers of `s` (on `grid`) at time `t`.
    pub fn fill(&self, gas: Gas, grid: &Grid2d, t: f64, s: &mut State2d) {
        let (nx, ny, stride) = (s.nx, s.ny, s.stride());
        // Centre of stored column `is` / stored row `js` (ghosts included).
        let x_of = |is: usize| grid.x_min + (is as f64 - GHOSTS as f64 + 0.5) * grid.dx;
        let y_of = |js: usize| grid.y_min + (js as f64 - GHOSTS as f64 + 0.5) * grid.dy;
        // x ghosts of the interior rows. Stored column of interior column i: i + G.
        for js in GHOSTS..GHOSTS + ny {
            let row = js * stride;
            let (left, right) = (self.left.at(y_of(js), t), self.right.at(y_of(js), t));
            for d in 1..=GHOSTS {
                let ghost_l = row + GHOSTS - d;
                let ghost_r = row + GHOSTS + nx - 1 + d;
                let (src_l, src_r) = (row + GHOSTS + nx - d, row + GHOSTS + d - 1);
                side_fill(
                    gas,
                    s,
                    left,
                    ghost_l,
                    src_l,
                    row + GHOSTS,
                    row + GHOSTS + d - 1,
                    true,
                );
                side_fill(
                    gas,
                    s,
                    right,
                    ghost_r,
                    src_r,
                    row + GHOSTS + nx - 1,
                    row + GHOSTS + nx - d,
                    true,
                );
            }
        }
        // y ghosts over the whole stored width.
        let at = |js: usize, is: usize| js * stride + is;
        for is in 0..stride {
            let (bottom, top) = (self.bottom.at(x_of(is), t), self.top.at(x_of(is), t));
            for d in 1..=GHOSTS {
                let ghost_b = at(GHOSTS - d, is);
                let ghost_t = at(GHOSTS + ny - 1 + d, is);
                let (src_b, src_t) = (at(GHOSTS + ny - d, is), at(GHOSTS + d - 1, is));
                side_fill(
                    gas,
                    s,
                    bottom,
                    ghost_b,
                    src_b,
                    at(GHOSTS, is),
                    at(GHOSTS + d - 1, is),
                    false,
                );
                side_fill(
                    gas,
                    s,
                    top,
                    ghost_t,
                    src_t,
                    at(GHOSTS + ny - 1, is),
                    at(GHOSTS + ny - d, is),
                    false,
                );
            }
        }
    }
}

/// Fill ghost `ghost` for boundary `side`: from `periodic_src`, the nearest
/// interior cell `nearest` (transmissive) or the mirror cell `mirror`
/// (reflective, the momentum normal to the side flipped: `m_x` if `normal_x`).
#[allow(clippy::too_many_arguments)]
#[inline]
fn side_fill(
    gas: Gas,
    s: &mut State2d,
    side: Side<Primitive2d>,
    ghost: usize,
    periodic_src: usize,
    nearest: usize,
    mirror: usize,
    normal_x: bool,
) {
    let c = match side {
        Side::Periodic => s.get_stored(periodic_src),
        Side::Transmissive => s.get_stored(nearest),
        Side::Reflective => {
            let mut c = s.get_stored(mirror);
            if normal_x {
                c.mom_x = -c.mom_x;
            } else {
                c.mom_y = -c.mom_y;
            }
            c
        }
        Side::Inflow(w) => Conserved2d::of(gas, &w),
        Side::Split(_) => unreachable!("resolved to a segment by Side::at"),
    };
    s.set_stored(ghost, c);
}
