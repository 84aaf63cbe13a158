//! Boundary conditions, applied by filling ghost cells before each step.
//!
//! - `transmissive`: zero-gradient extrapolation, ghost = nearest interior cell
//!   (Toro sec. 6.3.3); waves leave the domain with small reflections.
//! - `reflective`: a solid wall; ghost `k` mirrors interior cell `k` with the
//!   momentum reversed (Toro sec. 6.3.3).
//! - `periodic`: ghosts wrap around; must be chosen on both sides.

use crate::grid::{State, GHOSTS};

#[derive(
    Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize, clap::ValueEnum,
)]
#[serde(rename_all = "kebab-case")]
pub enum Boundary {
    Transmissive,
    Reflective,
    Periodic,
}

impl Boundary {
    pub const VALID: &'static str = "transmissive, reflective, periodic";

    pub fn as_str(self) -> &'static str {
        match self {
            Boundary::Transmissive => "transmissive",
            Boundary::Reflective => "reflective",
            Boundary::Periodic => "periodic",
        }
    }

    pub fn parse(name: &str) -> Option<Self> {
        match name.trim().to_ascii_lowercase().as_str() {
            "transmissive" | "outflow" => Some(Boundary::Transmissive),
            "reflective" | "wall" => Some(Boundary::Reflective),
            "periodic" => Some(Boundary::Periodic),
            _ => None,
        }
    }
}

/// The boundary on the left and on the right of the domain.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Boundaries {
    pub left: Boundary,
    pub right: Boundary,
}

impl Boundaries {
    pub const fn both(b: Boundary) -> Self {
        Self { left: b, right: b }
    }

    /// Periodicity is a property of the pair: one periodic side alone is refused.
    pub fn is_consistent(&self) -> bool {
        (self.left == Boundary::Periodic) == (self.right == Boundary::Periodic)
    }

    /// Parse `NAME` (both sides) or `LEFT,RIGHT`.
    pub fn parse(text: &str) -> Result<Self, String> {
        let parts: Vec<&str> = text.split(',').collect();
        let one = |s: &str| {
            Boundary::parse(s).ok_or_else(|| {
                format!(
                    "unknown boundary {:?}: valid are {}",
                    s.trim(),
                    Boundary::VALID
                )
            })
        };
        let b = match parts.as_slice() {
            [b] => Self::both(one(b)?),
            [l, r] => Self {
                left: one(l)?,
                right: one(r)?,
            },
            _ => return Err(format!("boundary {text:?}: give NAME or LEFT,RIGHT")),
        };
        if !b.is_consistent() {
            return Err(format!(
                "boundary {text:?}: periodic must be chosen on both sides"
            ));
        }
        Ok(b)
    }

    pub fn describe(&self) -> String {
        if self.left == self.right {
            self.left.as_str().to_string()
        } else {
            format!("{},{}", self.left.as_str(), self.right.as_str())
        }
    }

    /// Fill the ghost cells of `s` from its interior.
    pub fn fill(&self, s: &mut State) {
        let n = s.n();
        let g = GHOSTS;
        for k in 0..g {
            // Left ghost at index g-1-k (k = 0 is next to the boundary).
            let ghost = g - 1 - k;
            let (src, sign) = match self.left {
                Boundary::Transmissive => (g, 1.0),
                Boundary::Reflective => (g + k, -1.0),
                Boundary::Periodic => (g + n - 1 - k, 1.0),
            };
            copy_cell(s, src, ghost, sign);
            // Right ghost at index g+n+k.
            let ghost = g + n + k;
            let (src, sign) = match self.right {
                Boundary::Transmissive => (g + n - 1, 1.0),
                Boundary::Reflective => (g + n - 1 - k, -1.0),
                Boundary::Periodic => (g + k, 1.0),
            };
            copy_cell(s, src, ghost, sign);
        }
    }
}

#[inline]
fn copy_cell(s: &mut State, src: usize, dst: usize, mom_sign: f64) {
    s.rho[dst] = s.rho[src];
    s.mom[dst] = mom_sign * s.mom[src];
    s.e_total[dst] = s.e_total[src];
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gas::{Conserved, Gas, Primitive};

    fn ramp(n: usize) -> State {
        let gas = Gas::new(1.4);
        let cells: Vec<Primitive> = (0..n)
            .map(|i| Primitive::new(1.0 + i as f64, 0.5 + i as f64, 2.0 + i as f64))
            .collect();
        State::from_primitive(gas, &cells)
    }

    #[test]
    fn ghosts_of_each_kind() {
        let n = 5;
        let mut s = ramp(n);
        let interior = |s: &State, i: usize| s.get(i);
        let raw = |s: &State, k: usize| Conserved::new(s.rho[k], s.mom[k], s.e_total[k]);

        Boundaries::both(Boundary::Periodic).fill(&mut s);
        assert_eq!(raw(&s, GHOSTS - 1), interior(&s, n - 1));
        assert_eq!(raw(&s, 0), interior(&s, n - 2));
        assert_eq!(raw(&s, GHOSTS + n), interior(&s, 0));
        assert_eq!(raw(&s, GHOSTS + n + 1), interior(&s, 1));

        Boundaries::both(Boundary::Reflective).fill(&mut s);
        let c0 = interior(&s, 0);
        assert_eq!(
            raw(&s, GHOSTS - 1),
            Conserved::new(c0.rho, -c0.mom, c0.e_total)
        );
        let c1 = interior(&s, 1);
        assert_eq!(raw(&s, 0), Conserved::new(c1.rho, -c1.mom, c1.e_total));
        let cn = interior(&s, n - 1);
        assert_eq!(
            raw(&s, GHOSTS + n),
            Conserved::new(cn.rho, -cn.mom, cn.e_total)
        );

        Boundaries::both(Boundary::Transmissive).fill(&mut s);
        assert_eq!(raw(&s, 0), interior(&s, 0));
        assert_eq!(raw(&s, GHOSTS + n + 1), interior(&s, n - 1));
    }

    #[test]
    fn parse_pairs() {
        assert_eq!(
            Boundaries::parse("reflective,transmissive").unwrap(),
            Boundaries {
                left: Boundary::Reflective,
                right: Boundary::Transmissive
            }
        );
        assert!(Boundaries::parse("periodic,reflective").is_err());
        assert!(Boundaries::parse("sticky")
            .unwrap_err()
            .contains("transmissive"));
    }
}
