//! The quantities a 2D run writes (images, VTK arrays, CSV line cuts), each
//! with one name used everywhere: file names, colour-bar labels, VTK array
//! names and CSV headers. The names are the 1D CSV's where it has the
//! quantity ([`crate::output::CSV_HEADER`]: `rho`, `u`, `p`, `T`, `e_total`),
//! plus `v` and `mach`.
//!
//! Temperature is in units of the gas constant, `T = p / rho`, with the 1D
//! rule for exact vacuum ([`crate::gas::Primitive::temperature`]); the Mach
//! number is `|vel| / c` with the ideal-gas sound speed `c = sqrt(gamma p / rho)`
//! of [`Gas::sound_speed`]. A state with `rho <= 0` or
//! `p < 0` gives a non-finite or meaningless Mach number; the writers show
//! non-finite values as such.

use std::fmt;
use std::str::FromStr;

use super::grid::{Conserved2d, Grid2d, Primitive2d, State2d};
use crate::error::KfvsError;
use crate::gas::{Gas, Primitive};

/// One cell quantity of a 2D state; in TOML and JSON it is its name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Field {
    /// Density.
    #[serde(rename = "rho")]
    Rho,
    /// Velocity along x.
    #[serde(rename = "u")]
    U,
    /// Velocity along y.
    #[serde(rename = "v")]
    V,
    /// Pressure.
    #[serde(rename = "p")]
    P,
    /// Temperature `T = p / rho`.
    #[serde(rename = "T")]
    Temperature,
    /// Mach number `|vel| / c`.
    #[serde(rename = "mach")]
    Mach,
    /// Total energy per unit volume.
    #[serde(rename = "e_total")]
    ETotal,
}

impl Field {
    /// Every field, in CSV/VTK order.
    pub const ALL: [Field; 7] = [
        Field::Rho,
        Field::U,
        Field::V,
        Field::P,
        Field::Temperature,
        Field::Mach,
        Field::ETotal,
    ];

    /// The fields drawn as images by default.
    pub const IMAGE_SET: [Field; 4] = [Field::Rho, Field::P, Field::Temperature, Field::Mach];

    /// The name in file names, CSV headers and VTK arrays.
    pub const fn name(self) -> &'static str {
        match self {
            Field::Rho => "rho",
            Field::U => "u",
            Field::V => "v",
            Field::P => "p",
            Field::Temperature => "T",
            Field::Mach => "mach",
            Field::ETotal => "e_total",
        }
    }

    /// A description for figures (colour-bar label), with the name as a word.
    pub const fn label(self) -> &'static str {
        match self {
            Field::Rho => "density rho",
            Field::U => "velocity u",
            Field::V => "velocity v",
            Field::P => "pressure p",
            Field::Temperature => "temperature T = p/rho",
            Field::Mach => "Mach number mach = |vel|/c",
            Field::ETotal => "total energy e_total",
        }
    }

    /// The value of this field for one cell.
    #[inline]
    pub fn of(self, gas: Gas, c: &Conserved2d) -> f64 {
        match self {
            Field::Rho => c.rho,
            Field::U => c.primitive(gas).u,
            Field::V => c.primitive(gas).v,
            Field::P => c.primitive(gas).p,
            Field::Temperature => c.primitive(gas).temperature(),
            Field::Mach => c.primitive(gas).mach(gas),
            Field::ETotal => c.e_total,
        }
    }

    /// The field over the interior, row-major from `(0, 0)` (`j = 0` first,
    /// x fastest): `nx * ny` values. The match is taken once, outside the loop.
    pub fn values(self, gas: Gas, state: &State2d) -> Vec<f64> {
        fn collect(state: &State2d, f: impl Fn(&Conserved2d) -> f64) -> Vec<f64> {
            let mut out = Vec::with_capacity(state.nx * state.ny);
            for j in 0..state.ny {
                out.extend((0..state.nx).map(|i| f(&state.get(i, j))));
            }
            out
        }
        match self {
            Field::Rho => collect(state, |c| c.rho),
            Field::U => collect(state, |c| c.primitive(gas).u),
            Field::V => collect(state, |c| c.primitive(gas).v),
            Field::P => collect(state, |c| c.primitive(gas).p),
            Field::Temperature => collect(state, |c| c.primitive(gas).temperature()),
            Field::Mach => collect(state, |c| c.primitive(gas).mach(gas)),
            Field::ETotal => collect(state, |c| c.e_total),
        }
    }
}

impl fmt::Display for Field {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Field {
    type Err = KfvsError;

    /// One of the names of [`Field::name`].
    fn from_str(s: &str) -> Result<Self, KfvsError> {
        Field::ALL
            .into_iter()
            .find(|f| f.name() == s)
            .ok_or_else(|| {
                let names: Vec<&str> = Field::ALL.iter().map(|f| f.name()).collect();
                KfvsError::invalid("field", s, format!("one of {}", names.join(", ")))
            })
    }
}

impl Primitive2d {
    /// `T = p / rho` with the 1D rule (0 for exact vacuum).
    #[inline]
    pub fn temperature(&self) -> f64 {
        Primitive::new(self.rho, self.u, self.p).temperature()
    }

    /// Mach number `sqrt(u^2 + v^2) / sqrt(gamma p / rho)`.
    #[inline]
    pub fn mach(&self, gas: Gas) -> f64 {
        let w = Primitive::new(self.rho, self.u, self.p);
        (self.u * self.u + self.v * self.v).sqrt() / gas.sound_speed(&w)
    }
}

/// The error for a state whose size is not the grid's.
pub(crate) fn check_shape(grid: &Grid2d, state: &State2d) -> Result<(), KfvsError> {
    let want = (grid.nx + 2 * super::grid::GHOSTS) * (grid.ny + 2 * super::grid::GHOSTS);
    let arrays = [&state.rho, &state.mom_x, &state.mom_y, &state.e_total];
    if state.nx != grid.nx || state.ny != grid.ny || arrays.iter().any(|a| a.len() != want) {
        return Err(KfvsError::invalid(
            "2D state size",
            format!("{} x {}", state.nx, state.ny),
            format!(
                "the grid's {} x {} cells ({want} values per array with ghosts)",
                grid.nx, grid.ny
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::two_d::Primitive2d;

    #[test]
    fn names_round_trip_and_match_the_1d_header() {
        for f in Field::ALL {
            assert_eq!(f.name().parse::<Field>().unwrap(), f);
            assert!(f.label().split(' ').any(|w| w == f.name()), "{}", f.label());
        }
        for f in [
            Field::Rho,
            Field::U,
            Field::P,
            Field::Temperature,
            Field::ETotal,
        ] {
            assert!(crate::output::CSV_HEADER.contains(&f.name()), "{f}");
        }
        for f in Field::ALL {
            let json = serde_json::to_string(&f).unwrap();
            assert_eq!(json, format!("\"{}\"", f.name()));
            assert_eq!(serde_json::from_str::<Field>(&json).unwrap(), f);
        }
        let e = "temperature".parse::<Field>().unwrap_err().to_string();
        assert!(
            e.contains("temperature") && e.contains("rho, u, v, p, T, mach, e_total"),
            "{e}"
        );
    }

    #[test]
    fn values_of_a_known_state() {
        // gamma = 1.4, (rho, u, v, p) = (2, 3, 4, 1.4 * 2): c = sqrt(1.4 * 2.8 / 2)
        // = 1.4, |vel| = 5, so mach = 5 / 1.4; T = 2.8 / 2 = 1.4.
        let gas = Gas::new(1.4);
        let c = Conserved2d::of(gas, &Primitive2d::new(2.0, 3.0, 4.0, 2.8));
        // Round-off of E -> p: a few ulp of the values (checked below at 1e-14).
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-14 * b.abs();
        assert_eq!(Field::Rho.of(gas, &c), 2.0);
        assert!(close(Field::U.of(gas, &c), 3.0));
        assert!(close(Field::V.of(gas, &c), 4.0));
        assert!(close(Field::P.of(gas, &c), 2.8));
        assert!(close(Field::Temperature.of(gas, &c), 1.4));
        assert!(close(Field::Mach.of(gas, &c), 5.0 / 1.4));
        assert_eq!(Field::ETotal.of(gas, &c), 2.8 / 0.4 + 0.5 * 2.0 * 25.0);
    }

    #[test]
    fn values_are_row_major_and_agree_with_of() {
        let gas = Gas::new(1.4);
        let grid = Grid2d::new(3, 2, [0.0, 3.0], [0.0, 2.0]);
        let s = State2d::from_fn(gas, &grid, |x, y| {
            Primitive2d::new(1.0 + x + 2.0 * y, x, -y, 1.0 + y)
        });
        for f in Field::ALL {
            let v = f.values(gas, &s);
            assert_eq!(v.len(), 6);
            for j in 0..2 {
                for i in 0..3 {
                    assert_eq!(v[j * 3 + i].to_bits(), f.of(gas, &s.get(i, j)).to_bits());
                }
            }
        }
    }
}
