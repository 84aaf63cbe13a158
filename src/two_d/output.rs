//! Data files of a 2D run: VTK ImageData snapshots (`.vti`, with a `.pvd`
//! index for a series) and CSV line cuts.
//!
//! **VTK.** [`write_vti`] writes a state as VTK XML ImageData with
//! [`crate::output::write_cells_vti`] (the format is described there): the
//! image's cells are the grid's cells, origin `(x_min, y_min, 0)`, spacing
//! `(dx, dy, 1)`, the cell data [`VTI_ARRAYS`] (those of 1D runs too), x
//! fastest then y (VTK's order, the same as the state's rows). Checked by
//! reading a 1000 x 1000 file back with VTK 9.7's `vtkXMLImageDataReader`
//! (dimensions, origin, spacing, `TimeValue` and every array); a 1000 x 1000
//! grid is 64 MB. [`write_pvd`] indexes a series of them.
//!
//! **Line cuts.** [`write_line_cut`] writes one CSV row per cell on a line
//! ([`Cut`]): along x at a height `y`, along y at a position `x`, or along
//! the diagonal from `(x_min, y_min)` to `(x_max, y_max)`. The cells taken are
//! those whose centres are nearest the line: the row (column) of cells that
//! contains `y` (`x`), the upper (right) one when `y` (`x`) is on a face, the
//! last one at `y_max` (`x_max`); on the diagonal, `max(nx, ny)` points at
//! equal steps `t = (k + 1/2) / max(nx, ny)` and the cell containing each,
//! which on a grid with `nx = ny` is the cells `(i, i)`, centres exactly on
//! the diagonal. Columns: [`CUT_HEADER`]; `s` is the distance along the cut
//! from its start (`x - x_min`, `y - y_min`, or the projection of the cell
//! centre on the diagonal), `x`, `y` the cell centre (so an x-cut's `y` is
//! the row's centre, not the asked height).

use std::fmt;
use std::path::Path;
use std::str::FromStr;

use super::field::{check_shape, Field};
use super::grid::{Grid2d, State2d};
use crate::error::{KfvsError, Result};
use crate::gas::Gas;
pub use crate::output::{write_cells_vti, write_pvd, VTI_ARRAYS};

/// CSV columns of a line cut; the quantities are spelled as [`Field::name`]
/// (so as the 1D CSV's `rho`, `u`, `p`, `T`).
pub const CUT_HEADER: [&str; 9] = [
    "s",
    "x",
    "y",
    Field::Rho.name(),
    Field::U.name(),
    Field::V.name(),
    Field::P.name(),
    Field::Temperature.name(),
    Field::Mach.name(),
];

/// Where a line cut runs. In TOML and JSON it is its spec string
/// (`"x@0.5"`, `"y@0.25"`, `"diagonal"`), parsed by [`Cut::from_str`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(try_from = "String", into = "String")]
pub enum Cut {
    /// Along x at height `y` (spec `x@<y>`).
    AlongX { y: f64 },
    /// Along y at position `x` (spec `y@<x>`).
    AlongY { x: f64 },
    /// From `(x_min, y_min)` to `(x_max, y_max)` (spec `diagonal`).
    Diagonal,
}

const CUT_SPECS: &str = "x@<y> (along x at height y), y@<x> (along y at position x) or diagonal";

impl FromStr for Cut {
    type Err = KfvsError;

    /// `x@0.5` (along x at y = 0.5), `y@0.25` (along y at x = 0.25) or
    /// `diagonal`; the number is any finite `f64`. Whether it lies in the
    /// domain is checked against the grid by [`line_cut`].
    fn from_str(spec: &str) -> Result<Self> {
        let bad = || KfvsError::invalid("line cut", format!("{spec:?}"), CUT_SPECS);
        let spec_t = spec.trim();
        if spec_t == "diagonal" {
            return Ok(Cut::Diagonal);
        }
        let (axis, at) = spec_t.split_once('@').ok_or_else(bad)?;
        let at: f64 = at.trim().parse().map_err(|_| bad())?;
        if !at.is_finite() {
            return Err(bad());
        }
        match axis.trim() {
            "x" => Ok(Cut::AlongX { y: at }),
            "y" => Ok(Cut::AlongY { x: at }),
            _ => Err(bad()),
        }
    }
}

impl TryFrom<String> for Cut {
    type Error = KfvsError;
    fn try_from(spec: String) -> Result<Self> {
        spec.parse()
    }
}

impl From<Cut> for String {
    fn from(c: Cut) -> String {
        c.to_string()
    }
}

impl fmt::Display for Cut {
    /// The spec string, which parses back to the same cut.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Cut::AlongX { y } => write!(f, "x@{y}"),
            Cut::AlongY { x } => write!(f, "y@{x}"),
            Cut::Diagonal => f.write_str("diagonal"),
        }
    }
}

impl Cut {
    /// A file-name-safe stem: `cut-x-0.5`, `cut-y-0.25`, `cut-diagonal`.
    pub fn file_stem(&self) -> String {
        match self {
            Cut::AlongX { y } => format!("cut-x-{y}"),
            Cut::AlongY { x } => format!("cut-y-{x}"),
            Cut::Diagonal => "cut-diagonal".into(),
        }
    }
}

/// The cells of a cut, in order along it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LineCut {
    /// `(i, j)` of each cell.
    pub cells: Vec<(usize, usize)>,
    /// Distance along the cut from its start.
    pub s: Vec<f64>,
    /// Cell centres.
    pub x: Vec<f64>,
    pub y: Vec<f64>,
}

/// Index of the cell of `n` cells of width `d` from `lo` that contains `at`
/// (the upper one on a face, the last one at the upper end).
fn cell_of(at: f64, lo: f64, d: f64, n: usize) -> usize {
    (((at - lo) / d).floor().max(0.0) as usize).min(n - 1)
}

/// The cells of `cut` on `grid` (see the module doc for which). A position
/// outside the domain (or not finite) is an error naming it and the range;
/// so is a grid without cells.
pub fn line_cut(grid: &Grid2d, cut: Cut) -> Result<LineCut> {
    if grid.nx == 0 || grid.ny == 0 {
        return Err(KfvsError::invalid(
            format!("line cut {cut}: grid"),
            format!("{} x {} cells", grid.nx, grid.ny),
            "at least one cell each way",
        ));
    }
    let check = |name: &str, v: f64, lo: f64, hi: f64| {
        if v.is_finite() && lo <= v && v <= hi {
            Ok(())
        } else {
            Err(KfvsError::invalid(
                format!("line cut {cut}: {name}"),
                v,
                format!("inside the domain, {lo} <= {name} <= {hi}"),
            ))
        }
    };
    let mut out = LineCut::default();
    let mut push = |i: usize, j: usize, s: f64| {
        out.cells.push((i, j));
        out.s.push(s);
        out.x.push(grid.x(i));
        out.y.push(grid.y(j));
    };
    match cut {
        Cut::AlongX { y } => {
            check("y", y, grid.y_min, grid.y_max)?;
            let j = cell_of(y, grid.y_min, grid.dy, grid.ny);
            (0..grid.nx).for_each(|i| push(i, j, grid.x(i) - grid.x_min));
        }
        Cut::AlongY { x } => {
            check("x", x, grid.x_min, grid.x_max)?;
            let i = cell_of(x, grid.x_min, grid.dx, grid.nx);
            (0..grid.ny).for_each(|j| push(i, j, grid.y(j) - grid.y_min));
        }
        Cut::Diagonal => {
            let (lx, ly) = (grid.x_max - grid.x_min, grid.y_max - grid.y_min);
            let len = lx.hypot(ly);
            let n = grid.nx.max(grid.ny);
            for k in 0..n {
                // Cell containing the point at t = (k + 1/2) / n: index
                // floor(t nx), computed in integers so (i, i) is exact.
                let i = ((2 * k + 1) * grid.nx / (2 * n)).min(grid.nx - 1);
                let j = ((2 * k + 1) * grid.ny / (2 * n)).min(grid.ny - 1);
                let (cx, cy) = (grid.x(i) - grid.x_min, grid.y(j) - grid.y_min);
                push(i, j, (cx * lx + cy * ly) / len);
            }
        }
    }
    Ok(out)
}

/// Write the CSV line cut `cut` of `state` ([`CUT_HEADER`], values as the 1D
/// CSV writes them, `{:.15e}`).
pub fn write_line_cut(
    path: &Path,
    gas: Gas,
    grid: &Grid2d,
    state: &State2d,
    cut: Cut,
) -> Result<()> {
    check_shape(grid, state)?;
    let line = line_cut(grid, cut)?;
    let rows = line.cells.iter().enumerate().map(|(k, &(i, j))| {
        let c = state.get(i, j);
        let p = c.primitive(gas);
        [
            line.s[k],
            line.x[k],
            line.y[k],
            p.rho,
            p.u,
            p.v,
            p.p,
            p.temperature(),
            p.mach(gas),
        ]
    });
    crate::output::write_csv(path, &CUT_HEADER, rows)
}

/// Write `state` at time `t` as a VTK XML ImageData file (see the module doc).
pub fn write_vti(path: &Path, gas: Gas, grid: &Grid2d, state: &State2d, t: f64) -> Result<()> {
    check_shape(grid, state)?;
    let image = (
        [grid.nx, grid.ny],
        [grid.x_min, grid.y_min],
        [grid.dx, grid.dy],
    );
    write_cells_vti(path, gas, image, t, |i, j| {
        let c = state.get(i, j);
        (c.primitive(gas), c.e_total)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::two_d::Primitive2d;

    fn gas() -> Gas {
        Gas::new(1.4)
    }

    /// rho = 1 + x + 2y, u = x, v = -y, p = 1 + y: cut values checkable.
    fn linear_state(grid: &Grid2d) -> State2d {
        State2d::from_fn(gas(), grid, |x, y| {
            Primitive2d::new(1.0 + x + 2.0 * y, x, -y, 1.0 + y)
        })
    }

    fn temp_dir() -> tempfile::TempDir {
        tempfile::tempdir().unwrap()
    }

    #[test]
    fn cut_specs_parse_and_print() {
        assert_eq!("x@0.5".parse::<Cut>().unwrap(), Cut::AlongX { y: 0.5 });
        assert_eq!(
            " y@-0.25 ".parse::<Cut>().unwrap(),
            Cut::AlongY { x: -0.25 }
        );
        assert_eq!("diagonal".parse::<Cut>().unwrap(), Cut::Diagonal);
        for c in [
            Cut::AlongX { y: 0.5 },
            Cut::AlongY { x: 1e-3 },
            Cut::Diagonal,
        ] {
            assert_eq!(c.to_string().parse::<Cut>().unwrap(), c);
        }
        assert_eq!(Cut::AlongX { y: 0.5 }.file_stem(), "cut-x-0.5");
        // As a TOML value: the spec string both ways, bad specs named.
        #[derive(Debug, serde::Deserialize, serde::Serialize)]
        struct Doc {
            cuts: Vec<Cut>,
        }
        let doc: Doc = toml::from_str(r#"cuts = ["x@0.5", "diagonal"]"#).unwrap();
        assert_eq!(doc.cuts, [Cut::AlongX { y: 0.5 }, Cut::Diagonal]);
        assert_eq!(
            toml::to_string(&doc).unwrap().trim(),
            r#"cuts = ["x@0.5", "diagonal"]"#
        );
        let e = toml::from_str::<Doc>(r#"cuts = ["z@1"]"#)
            .unwrap_err()
            .to_string();
        assert!(e.contains("\"z@1\"") && e.contains("diagonal"), "{e}");
        for bad in [
            "", "x", "x@", "z@0.5", "x@abc", "x@nan", "y@inf", "diag", "x=0.5",
        ] {
            let e = bad.parse::<Cut>().unwrap_err().to_string();
            assert!(
                e.contains(&format!("{bad:?}")) && e.contains("diagonal"),
                "{e}"
            );
        }
    }

    #[test]
    fn cut_cells_and_out_of_domain_positions() {
        let grid = Grid2d::new(4, 2, [0.0, 2.0], [-1.0, 1.0]); // dx = 0.5, dy = 1
        let c = line_cut(&grid, Cut::AlongX { y: 0.3 }).unwrap();
        assert_eq!(c.cells, vec![(0, 1), (1, 1), (2, 1), (3, 1)]);
        assert_eq!(c.s, vec![0.25, 0.75, 1.25, 1.75]);
        assert_eq!(c.y, vec![0.5; 4]);
        // On a face: the upper row; at the top edge: the last row.
        assert_eq!(
            line_cut(&grid, Cut::AlongX { y: 0.0 }).unwrap().cells[0],
            (0, 1)
        );
        assert_eq!(
            line_cut(&grid, Cut::AlongX { y: 1.0 }).unwrap().cells[0],
            (0, 1)
        );
        assert_eq!(
            line_cut(&grid, Cut::AlongX { y: -1.0 }).unwrap().cells[0],
            (0, 0)
        );
        let c = line_cut(&grid, Cut::AlongY { x: 1.9 }).unwrap();
        assert_eq!(c.cells, vec![(3, 0), (3, 1)]);
        assert_eq!(c.s, vec![0.5, 1.5]);
        for (cut, name, v) in [
            (Cut::AlongX { y: 1.5 }, "y", "1.5"),
            (Cut::AlongX { y: -1.01 }, "y", "-1.01"),
            (Cut::AlongY { x: 2.5 }, "x", "2.5"),
        ] {
            let e = line_cut(&grid, cut).unwrap_err().to_string();
            assert!(e.contains(v) && e.contains(&format!("<= {name} <=")), "{e}");
        }
        // Square grid: the diagonal is the cells (i, i), centres on the line.
        let sq = Grid2d::new(5, 5, [0.0, 2.0], [0.0, 1.0]);
        let d = line_cut(&sq, Cut::Diagonal).unwrap();
        assert_eq!(d.cells, (0..5).map(|i| (i, i)).collect::<Vec<_>>());
        for k in 0..5 {
            // Centre at fraction (k + 1/2)/5 of the diagonal of length sqrt(5).
            let want = (k as f64 + 0.5) / 5.0 * 5f64.sqrt();
            assert!((d.s[k] - want).abs() < 1e-15, "{} {want}", d.s[k]);
        }
        // nx != ny: max(nx, ny) cells, each column once, rows non-decreasing.
        let d = line_cut(&grid, Cut::Diagonal).unwrap();
        assert_eq!(d.cells, vec![(0, 0), (1, 0), (2, 1), (3, 1)]);
        let empty = Grid2d::new(0, 3, [0.0, 1.0], [0.0, 1.0]);
        let e = line_cut(&empty, Cut::AlongX { y: 0.5 })
            .unwrap_err()
            .to_string();
        assert!(e.contains("0 x 3 cells"), "{e}");
    }

    /// Parses a CSV line cut back into its header and rows.
    fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
        let text = std::fs::read_to_string(path).unwrap();
        let mut lines = text.lines();
        let header = lines.next().unwrap().split(',').map(String::from).collect();
        let rows = lines
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect();
        (header, rows)
    }

    #[test]
    fn csv_cuts_have_the_known_values() {
        let dir = temp_dir();
        let grid = Grid2d::new(8, 8, [0.0, 1.0], [0.0, 2.0]);
        let state = linear_state(&grid);
        // Round-off: E -> p and the 15-digit print; 1e-13 relative is a few
        // hundred ulp, far below any real error (a wrong cell is off by >= 0.125).
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-13 * b.abs().max(1.0);
        let cases = [
            (Cut::AlongX { y: 0.6 }, 8usize),
            (Cut::AlongY { x: 0.3 }, 8),
            (Cut::Diagonal, 8),
        ];
        for (cut, n) in cases {
            let path = dir.path().join(format!("{}.csv", cut.file_stem()));
            write_line_cut(&path, gas(), &grid, &state, cut).unwrap();
            let (header, rows) = read_csv(&path);
            assert_eq!(header, CUT_HEADER);
            assert_eq!(rows.len(), n, "{cut}");
            for r in &rows {
                let (s, x, y) = (r[0], r[1], r[2]);
                match cut {
                    // Row j = 2 (y in [0.5, 0.75)), centre 0.625.
                    Cut::AlongX { .. } => assert!(close(y, 0.625) && close(s, x)),
                    // Column i = 2 (x in [0.25, 0.375)), centre 0.3125.
                    Cut::AlongY { .. } => assert!(close(x, 0.3125) && close(s, y)),
                    // y = 2x on the diagonal, s = sqrt(x^2 + y^2).
                    Cut::Diagonal => assert!(close(y, 2.0 * x) && close(s, x.hypot(y))),
                }
                let rho = 1.0 + x + 2.0 * y;
                let (u, v, p) = (x, -y, 1.0 + y);
                let t = p / rho;
                let mach = u.hypot(v) / (1.4 * t).sqrt();
                for (k, want) in [rho, u, v, p, t, mach].into_iter().enumerate() {
                    assert!(
                        close(r[3 + k], want),
                        "{cut} {} {} {want}",
                        CUT_HEADER[3 + k],
                        r[3 + k]
                    );
                }
            }
        }
        let e = write_line_cut(
            &dir.path().join("a.csv"),
            gas(),
            &grid,
            &state,
            Cut::AlongY { x: 7.0 },
        );
        assert!(e.unwrap_err().to_string().contains("0 <= x <= 1"));
    }

    #[test]
    fn vti_bad_shape_and_path_are_errors() {
        let dir = temp_dir();
        let grid = Grid2d::new(5, 3, [0.0, 1.0], [0.0, 1.0]);
        let other = State2d::zeros(4, 3);
        let e = write_vti(&dir.path().join("a.vti"), gas(), &grid, &other, 0.0).unwrap_err();
        assert!(
            e.to_string().contains("4 x 3") && e.to_string().contains("5 x 3"),
            "{e}"
        );
        let state = linear_state(&grid);
        let missing = dir.path().join("no/such/dir/a.vti");
        assert!(matches!(
            write_vti(&missing, gas(), &grid, &state, 0.0),
            Err(KfvsError::Io { .. })
        ));
    }

    #[test]
    fn pvd_lists_the_snapshots() {
        let dir = temp_dir();
        let path = dir.path().join("run.pvd");
        write_pvd(&path, &[(0.0, "snap-0000.vti"), (0.05, "snap-0001.vti")]).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(
            text.contains(r#"<DataSet timestep="0.05" group="" part="0" file="snap-0001.vti"/>"#)
        );
        assert!(text.contains(r#"type="Collection""#) && text.ends_with("</VTKFile>\n"));
    }
}
