//! Boundary conditions of every dimension: one [`Side`] per side of the mesh,
//! applied by filling the ghost cells before each stage (Toro sec. 6.3.3).
//!
//! - `transmissive`: zero-gradient extrapolation, ghost = nearest interior
//!   cell of its row or column; waves leave with small reflections;
//! - `reflective`: a solid wall; the ghost at distance `d` mirrors interior
//!   cell `d - 1` with the momentum normal to the wall reversed;
//! - `periodic`: ghosts wrap around; must be chosen on both opposite sides;
//! - `inflow`: ghosts hold a fixed primitive state (supersonic inflow, or a
//!   reservoir);
//! - `split`: one kind before a point of the side and another after it, the
//!   point moving at a fixed speed (Woodward and Colella's double Mach
//!   reflection, J. Comput. Phys. 54, 1984); a side of a 2D mesh only, since
//!   a 1D side is a point.
//!
//! The 1D fill is here ([`Boundaries`]); the 2D one, with its rows and columns,
//! in [`crate::two_d::boundary`]. Both read the same [`Side`] values and are
//! validated by the same rules; in a scene file both are written the same way
//! ([`BoundarySpec`]).

use serde::{Deserialize, Serialize};

use crate::error::{KfvsError, Result};
use crate::gas::{Gas, Primitive};
use crate::grid::{State, GHOSTS};

/// A primitive state of one dimension that can be written as an inflow:
/// `[rho, u, p]` in 1D, `[rho, u, v, p]` in 2D.
pub trait InflowState: Copy + PartialEq + std::fmt::Debug {
    /// How the values are written, for messages.
    const LAYOUT: &'static str;
    fn from_values(values: &[f64]) -> Option<Self>;
    fn values(&self) -> Vec<f64>;
    /// Finite with `rho > 0` and `p > 0`.
    fn is_admissible(&self) -> bool;
}

impl InflowState for Primitive {
    const LAYOUT: &'static str = "[rho, u, p]";
    fn from_values(values: &[f64]) -> Option<Self> {
        match values {
            &[rho, u, p] => Some(Primitive::new(rho, u, p)),
            _ => None,
        }
    }
    fn values(&self) -> Vec<f64> {
        vec![self.rho, self.u, self.p]
    }
    fn is_admissible(&self) -> bool {
        Primitive::is_admissible(self)
    }
}

/// The boundary of one side of a mesh; `W` is the dimension's primitive state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Side<W> {
    Transmissive,
    Reflective,
    Periodic,
    Inflow(W),
    Split(Split<W>),
}

/// A side that is one [`Segment`] before the point `at + speed t` of its side
/// (coordinate x on the bottom and top, y on the left and right) and another
/// after it. A ghost takes the segment of its own centre's coordinate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Split<W> {
    pub at: f64,
    pub speed: f64,
    pub before: Segment<W>,
    pub after: Segment<W>,
}

/// The kinds of boundary a [`Split`] side is made of.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Segment<W> {
    Transmissive,
    Reflective,
    Inflow(W),
}

impl<W: InflowState> Segment<W> {
    fn side(self) -> Side<W> {
        match self {
            Segment::Transmissive => Side::Transmissive,
            Segment::Reflective => Side::Reflective,
            Segment::Inflow(w) => Side::Inflow(w),
        }
    }

    fn describe(self) -> String {
        match self {
            Segment::Transmissive => "transmissive".into(),
            Segment::Reflective => "reflective".into(),
            Segment::Inflow(w) => {
                let values: Vec<String> = w.values().iter().map(|v| v.to_string()).collect();
                format!("inflow [{}]", values.join(", "))
            }
        }
    }
}

impl<W: InflowState> Side<W> {
    /// The sides that have a name alone (inflow takes a state, split is
    /// defined by cases).
    pub const NAMES: &'static str = "transmissive, reflective, periodic";

    /// A side by name (`outflow` and `wall` are accepted as aliases).
    pub fn parse(name: &str) -> Option<Self> {
        match name.trim().to_ascii_lowercase().as_str() {
            "transmissive" | "outflow" => Some(Side::Transmissive),
            "reflective" | "wall" => Some(Side::Reflective),
            "periodic" => Some(Side::Periodic),
            _ => None,
        }
    }

    /// The name of a side that has one; `None` for inflow and split.
    pub fn name(self) -> Option<&'static str> {
        match self {
            Side::Transmissive => Some("transmissive"),
            Side::Reflective => Some("reflective"),
            Side::Periodic => Some("periodic"),
            Side::Inflow(_) | Side::Split(_) => None,
        }
    }

    /// The plain boundary that applies at coordinate `s` along the side at
    /// time `t`.
    #[inline]
    pub fn at(self, s: f64, t: f64) -> Self {
        match self {
            Side::Split(split) if s < split.at + split.speed * t => split.before.side(),
            Side::Split(split) => split.after.side(),
            plain => plain,
        }
    }

    /// A finite split point and admissible inflow states.
    pub fn validate(self) -> Result<()> {
        let inflows: Vec<W> = match self {
            Side::Inflow(w) => vec![w],
            Side::Split(split) => {
                if !(split.at.is_finite() && split.speed.is_finite()) {
                    return Err(KfvsError::invalid(
                        "split boundary",
                        format!("at = {}, speed = {}", split.at, split.speed),
                        "finite numbers",
                    ));
                }
                [split.before, split.after]
                    .into_iter()
                    .filter_map(|g| match g {
                        Segment::Inflow(w) => Some(w),
                        _ => None,
                    })
                    .collect()
            }
            _ => vec![],
        };
        for w in inflows {
            if !w.is_admissible() {
                return Err(KfvsError::invalid(
                    "inflow state",
                    format!("{:?}", w.values()),
                    format!("{} finite with rho > 0 and p > 0", W::LAYOUT),
                ));
            }
        }
        Ok(())
    }

    /// How the side is written in a scene file (a split side, which only
    /// cases define, as a description).
    pub fn spec(self) -> SideSpec {
        match self {
            Side::Inflow(w) => SideSpec::Inflow { inflow: w.values() },
            Side::Split(split) => SideSpec::Name(format!(
                "split at {} + {} t: {} before, {} after",
                split.at,
                split.speed,
                split.before.describe(),
                split.after.describe()
            )),
            named => SideSpec::Name(named.name().expect("a named side").into()),
        }
    }
}

/// Periodic sides come in opposite pairs: `what` names the pair.
pub fn check_periodic_pair<W: InflowState>(what: &str, a: Side<W>, b: Side<W>) -> Result<()> {
    if (a == Side::Periodic) != (b == Side::Periodic) {
        return Err(KfvsError::invalid(
            format!("{what} boundaries"),
            format!("{}/{}", a.spec(), b.spec()),
            "periodic on both opposite sides or on neither",
        ));
    }
    Ok(())
}

/// One side in a scene file: a name, or `{ inflow = [rho, u, p] }` in 1D and
/// `{ inflow = [rho, u, v, p] }` in 2D.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(untagged)]
pub enum SideSpec {
    Name(String),
    Inflow { inflow: Vec<f64> },
}

impl std::fmt::Display for SideSpec {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SideSpec::Name(n) => write!(f, "{n}"),
            SideSpec::Inflow { inflow } => write!(f, "{{ inflow = {inflow:?} }}"),
        }
    }
}

impl SideSpec {
    /// The side this spelling means; `what` names the key for messages.
    pub fn side<W: InflowState>(&self, what: &str) -> Result<Side<W>> {
        let valid = format!("{}, or {{ inflow = {} }}", Side::<W>::NAMES, W::LAYOUT);
        match self {
            SideSpec::Name(n) => {
                Side::parse(n).ok_or_else(|| KfvsError::invalid(what, format!("{n:?}"), valid))
            }
            SideSpec::Inflow { inflow } => {
                let side = W::from_values(inflow)
                    .filter(|w| w.is_admissible())
                    .map(Side::Inflow);
                side.ok_or_else(|| {
                    KfvsError::invalid(
                        what,
                        format!("inflow = {inflow:?}"),
                        format!(
                            "an inflow state {} with finite values, rho > 0 and p > 0",
                            W::LAYOUT
                        ),
                    )
                })
            }
        }
    }
}

/// The `boundary` key of a scene: one name for every side (1D also
/// `"LEFT,RIGHT"`), or a table of sides (`left`, `right`; in 2D also `bottom`
/// and `top`), each a name or an inflow state.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(untagged)]
pub enum BoundarySpec {
    Name(String),
    Sides(SidesSpec),
}

/// The table form of [`BoundarySpec`]: every side of the mesh given.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SidesSpec {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub left: Option<SideSpec>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub right: Option<SideSpec>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bottom: Option<SideSpec>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub top: Option<SideSpec>,
}

impl SidesSpec {
    /// The sides `names` of this table, in that order, each read as a side
    /// of `W`; every one of them must be given, and no other.
    pub fn sides<W: InflowState>(&self, what: &str, names: &[&str]) -> Result<Vec<Side<W>>> {
        let all = [
            ("left", &self.left),
            ("right", &self.right),
            ("bottom", &self.bottom),
            ("top", &self.top),
        ];
        let wanted = |k: &str| names.contains(&k);
        let valid = format!(
            "all of {}: each {}, or {{ inflow = {} }}",
            names.join(", "),
            Side::<W>::NAMES,
            W::LAYOUT
        );
        let missing: Vec<&str> = all
            .iter()
            .filter(|(k, v)| wanted(k) && v.is_none())
            .map(|(k, _)| *k)
            .collect();
        if !missing.is_empty() {
            return Err(KfvsError::invalid(
                what,
                format!("a table without {}", missing.join(", ")),
                valid,
            ));
        }
        if let Some((k, _)) = all.iter().find(|(k, v)| !wanted(k) && v.is_some()) {
            return Err(KfvsError::invalid(
                format!("{what}.{k}"),
                "given",
                format!("the sides of this mesh only: {valid}"),
            ));
        }
        names
            .iter()
            .map(|k| {
                let (_, v) = all.iter().find(|(name, _)| name == k).expect("a side");
                v.as_ref().expect("checked").side(&format!("{what}.{k}"))
            })
            .collect()
    }
}

/// The boundaries of a 1D mesh: its left and right ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Boundaries {
    pub left: Side<Primitive>,
    pub right: Side<Primitive>,
}

impl Boundaries {
    pub const fn both(b: Side<Primitive>) -> Self {
        Self { left: b, right: b }
    }

    /// Periodic on both ends or neither, admissible inflow states, no split
    /// (a 1D side is a point).
    pub fn validate(&self) -> Result<()> {
        check_periodic_pair("left/right", self.left, self.right)?;
        for side in [self.left, self.right] {
            if let Side::Split(_) = side {
                return Err(KfvsError::invalid(
                    "boundary",
                    "split",
                    "transmissive, reflective, periodic or inflow in 1D (a split side needs a side of some length)",
                ));
            }
            side.validate()?;
        }
        Ok(())
    }

    /// Parse `NAME` (both ends) or `LEFT,RIGHT`, each a named side.
    pub fn parse(text: &str) -> std::result::Result<Self, String> {
        let one = |s: &str| {
            Side::parse(s).ok_or_else(|| {
                format!(
                    "unknown boundary {:?}: valid are {}",
                    s.trim(),
                    Side::<Primitive>::NAMES
                )
            })
        };
        let parts: Vec<&str> = text.split(',').collect();
        let b = match parts.as_slice() {
            [b] => Self::both(one(b)?),
            [l, r] => Self {
                left: one(l)?,
                right: one(r)?,
            },
            _ => return Err(format!("boundary {text:?}: give NAME or LEFT,RIGHT")),
        };
        if b.validate().is_err() {
            return Err(format!(
                "boundary {text:?}: periodic must be chosen on both sides"
            ));
        }
        Ok(b)
    }

    /// The boundaries of a scene's `boundary` key (see [`BoundarySpec`]).
    pub fn of_spec(spec: &BoundarySpec, what: &str) -> Result<Self> {
        let b = match spec {
            BoundarySpec::Name(text) => {
                Self::parse(text).map_err(|msg| KfvsError::invalid(what, text, msg))?
            }
            BoundarySpec::Sides(sides) => {
                let s = sides.sides(what, &["left", "right"])?;
                Self {
                    left: s[0],
                    right: s[1],
                }
            }
        };
        b.validate()?;
        Ok(b)
    }

    /// How the boundaries are written in a scene: a name or `LEFT,RIGHT`
    /// where both ends have names, a table otherwise.
    pub fn spec(&self) -> BoundarySpec {
        match (self.left.name(), self.right.name()) {
            (Some(l), Some(r)) if l == r => BoundarySpec::Name(l.into()),
            (Some(l), Some(r)) => BoundarySpec::Name(format!("{l},{r}")),
            _ => BoundarySpec::Sides(SidesSpec {
                left: Some(self.left.spec()),
                right: Some(self.right.spec()),
                ..SidesSpec::default()
            }),
        }
    }

    /// A short description for messages and tables.
    pub fn describe(&self) -> String {
        match self.spec() {
            BoundarySpec::Name(n) => n,
            BoundarySpec::Sides(s) => format!(
                "{},{}",
                s.left.expect("a left side"),
                s.right.expect("a right side")
            ),
        }
    }

    /// Both ends transmissive (the exact solution of a Riemann problem is a
    /// reference only then).
    pub fn is_transmissive(&self) -> bool {
        self.left == Side::Transmissive && self.right == Side::Transmissive
    }

    /// Fill the ghost cells of `s` from its interior (and the inflow states).
    pub fn fill(&self, gas: Gas, s: &mut State) {
        let n = s.n();
        let g = GHOSTS;
        for k in 0..g {
            // Left ghost at index g-1-k (k = 0 is next to the boundary).
            fill_ghost(gas, s, self.left, g - 1 - k, [g, g + k, g + n - 1 - k]);
            // Right ghost at index g+n+k.
            fill_ghost(
                gas,
                s,
                self.right,
                g + n + k,
                [g + n - 1, g + n - 1 - k, g + k],
            );
        }
    }
}

/// Fill stored cell `ghost` for `side` from the stored cells `[nearest,
/// mirror, periodic]` (transmissive, reflective with the momentum reversed,
/// periodic), or the inflow state.
#[inline]
fn fill_ghost(gas: Gas, s: &mut State, side: Side<Primitive>, ghost: usize, src: [usize; 3]) {
    let [nearest, mirror, periodic] = src;
    let (rho, mom, e_total) = match side {
        Side::Transmissive => (s.rho[nearest], s.mom[nearest], s.e_total[nearest]),
        Side::Reflective => (s.rho[mirror], -s.mom[mirror], s.e_total[mirror]),
        Side::Periodic => (s.rho[periodic], s.mom[periodic], s.e_total[periodic]),
        Side::Inflow(w) => {
            let c = gas.conserved(&w);
            (c.rho, c.mom, c.e_total)
        }
        Side::Split(_) => unreachable!("refused in 1D by Boundaries::validate"),
    };
    s.rho[ghost] = rho;
    s.mom[ghost] = mom;
    s.e_total[ghost] = e_total;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gas::Conserved;

    fn ramp(n: usize) -> State {
        let gas = Gas::new(1.4);
        let cells: Vec<Primitive> = (0..n)
            .map(|i| Primitive::new(1.0 + i as f64, 0.5 + i as f64, 2.0 + i as f64))
            .collect();
        State::from_primitive(gas, &cells)
    }

    #[test]
    fn ghosts_of_each_kind() {
        let gas = Gas::new(1.4);
        let n = 5;
        let mut s = ramp(n);
        let interior = |s: &State, i: usize| s.get(i);
        let raw = |s: &State, k: usize| Conserved::new(s.rho[k], s.mom[k], s.e_total[k]);
        let mirrored = |c: Conserved| Conserved::new(c.rho, -c.mom, c.e_total);
        // Ghost layer d = 0, 1, ... counted from the boundary: stored at
        // GHOSTS - 1 - d on the left and GHOSTS + n + d on the right.
        let (left, right) = (|d: usize| GHOSTS - 1 - d, |d: usize| GHOSTS + n + d);

        Boundaries::both(Side::Periodic).fill(gas, &mut s);
        for d in 0..GHOSTS {
            assert_eq!(raw(&s, left(d)), interior(&s, n - 1 - d), "periodic {d}");
            assert_eq!(raw(&s, right(d)), interior(&s, d), "periodic {d}");
        }

        Boundaries::both(Side::Reflective).fill(gas, &mut s);
        for d in 0..GHOSTS {
            assert_eq!(
                raw(&s, left(d)),
                mirrored(interior(&s, d)),
                "reflective {d}"
            );
            let near = interior(&s, n - 1 - d);
            assert_eq!(raw(&s, right(d)), mirrored(near), "reflective {d}");
        }

        Boundaries::both(Side::Transmissive).fill(gas, &mut s);
        for d in 0..GHOSTS {
            assert_eq!(raw(&s, left(d)), interior(&s, 0), "transmissive {d}");
            assert_eq!(raw(&s, right(d)), interior(&s, n - 1), "transmissive {d}");
        }

        let w = Primitive::new(2.0, 0.5, 3.0);
        let b = Boundaries {
            left: Side::Inflow(w),
            right: Side::Transmissive,
        };
        b.fill(gas, &mut s);
        for d in 0..GHOSTS {
            assert_eq!(raw(&s, left(d)), gas.conserved(&w), "inflow {d}");
            assert_eq!(raw(&s, right(d)), interior(&s, n - 1), "inflow {d}");
        }
    }

    #[test]
    fn parse_pairs() {
        assert_eq!(
            Boundaries::parse("reflective,transmissive").unwrap(),
            Boundaries {
                left: Side::Reflective,
                right: Side::Transmissive
            }
        );
        assert!(Boundaries::parse("periodic,reflective").is_err());
        assert!(Boundaries::parse("sticky")
            .unwrap_err()
            .contains("transmissive"));
    }

    #[test]
    fn scene_spellings_read_and_write_back() {
        let read = |text: &str| -> Result<Boundaries> {
            #[derive(Deserialize)]
            struct File {
                boundary: BoundarySpec,
            }
            let f: File = toml::from_str(text).expect("toml");
            Boundaries::of_spec(&f.boundary, "boundary")
        };
        let named = read("boundary = \"wall,outflow\"").unwrap();
        assert_eq!(
            named.spec(),
            BoundarySpec::Name("reflective,transmissive".into())
        );
        let table =
            read("boundary = { left = { inflow = [1.0, 2.0, 0.5] }, right = \"reflective\" }")
                .unwrap();
        assert_eq!(table.left, Side::Inflow(Primitive::new(1.0, 2.0, 0.5)));
        assert_eq!(
            Boundaries::of_spec(&table.spec(), "boundary").unwrap(),
            table
        );
        // Refused, each with the key and what is valid.
        for (text, says) in [
            ("boundary = { left = \"reflective\" }", "without right"),
            (
                "boundary = { left = \"wall\", right = \"wall\", top = \"wall\" }",
                "boundary.top",
            ),
            (
                "boundary = { left = { inflow = [1.0, 2.0] }, right = \"wall\" }",
                "[rho, u, p]",
            ),
            (
                "boundary = { left = { inflow = [1.0, 2.0, -1.0] }, right = \"wall\" }",
                "p > 0",
            ),
            (
                "boundary = { left = \"periodic\", right = \"wall\" }",
                "periodic",
            ),
        ] {
            let e = read(text).expect_err(text).to_string();
            assert!(e.contains(says), "{text}: {e}");
        }
    }
}
