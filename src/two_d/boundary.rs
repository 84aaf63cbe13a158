//! Boundary conditions of the 2D grid, one per side, applied by filling the
//! two ghost layers before each step (as in 1D, Toro sec. 6.3.3):
//!
//! - `Transmissive`: ghost = nearest interior cell of its row or column;
//! - `Reflective`: ghost at distance `d` mirrors interior cell `d - 1` with the
//!   momentum normal to the wall reversed (a solid wall);
//! - `Periodic`: ghosts wrap around; must be chosen on both opposite sides;
//! - `Inflow`: ghosts hold a fixed primitive state (supersonic inflow).
//!
//! The x ghost columns are filled for the interior rows first, then the y ghost
//! rows over the whole stored width, so corners are defined (the unsplit
//! first-order update does not read them).

use super::grid::{Conserved2d, Primitive2d, State2d, GHOSTS};
use crate::error::{KfvsError, Result};
use crate::gas::Gas;

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Side {
    Transmissive,
    Reflective,
    Periodic,
    Inflow(Primitive2d),
}

/// The boundaries of the four sides.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Boundaries2d {
    pub left: Side,
    pub right: Side,
    pub bottom: Side,
    pub top: Side,
}

impl Boundaries2d {
    pub const fn all(side: Side) -> Self {
        Self {
            left: side,
            right: side,
            bottom: side,
            top: side,
        }
    }

    /// Periodic sides come in opposite pairs; inflow states must be admissible.
    pub fn validate(&self) -> Result<()> {
        let periodic = |s: Side| s == Side::Periodic;
        for (name, a, b) in [
            ("left/right", self.left, self.right),
            ("bottom/top", self.bottom, self.top),
        ] {
            if periodic(a) != periodic(b) {
                return Err(KfvsError::invalid(
                    format!("{name} boundaries"),
                    format!("{a:?}/{b:?}"),
                    "periodic on both opposite sides or on neither",
                ));
            }
        }
        for side in [self.left, self.right, self.bottom, self.top] {
            if let Side::Inflow(w) = side {
                let ok = w.rho > 0.0 && w.p > 0.0 && w.u.is_finite() && w.v.is_finite();
                if !ok || !w.rho.is_finite() || !w.p.is_finite() {
                    return Err(KfvsError::invalid(
                        "inflow state",
                        format!("{w:?}"),
                        "finite with rho > 0 and p > 0",
                    ));
                }
            }
        }
        Ok(())
    }

    /// Fill the ghost layers of `s`.
    pub fn fill(&self, gas: Gas, s: &mut State2d) {
        let (nx, ny, stride) = (s.nx, s.ny, s.stride());
        // x ghosts of the interior rows. Stored column of interior column i: i + G.
        for js in GHOSTS..GHOSTS + ny {
            let row = js * stride;
            for d in 1..=GHOSTS {
                let ghost_l = row + GHOSTS - d;
                let ghost_r = row + GHOSTS + nx - 1 + d;
                let (src_l, src_r) = (row + GHOSTS + nx - d, row + GHOSTS + d - 1);
                side_fill(
                    gas,
                    s,
                    self.left,
                    ghost_l,
                    src_l,
                    row + GHOSTS,
                    row + GHOSTS + d - 1,
                    true,
                );
                side_fill(
                    gas,
                    s,
                    self.right,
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
            for d in 1..=GHOSTS {
                let ghost_b = at(GHOSTS - d, is);
                let ghost_t = at(GHOSTS + ny - 1 + d, is);
                let (src_b, src_t) = (at(GHOSTS + ny - d, is), at(GHOSTS + d - 1, is));
                side_fill(
                    gas,
                    s,
                    self.bottom,
                    ghost_b,
                    src_b,
                    at(GHOSTS, is),
                    at(GHOSTS + d - 1, is),
                    false,
                );
                side_fill(
                    gas,
                    s,
                    self.top,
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
    side: Side,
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
    };
    s.set_stored(ghost, c);
}
