//! Files a run writes in every dimension: the output folder, `summary.json`
//! (one [`RunSummary`] per method, the same record in 1D and 2D), the
//! effective `config.toml`, CSV files ([`write_csv`]: 1D profiles here, 2D
//! line cuts in [`crate::two_d::output`]), VTK image data
//! ([`write_image_data`], with a [`write_pvd`] index for a series; the
//! arrays of every dimension in [`write_cells_vti`]); and the 1D figures.
//!
//! **VTK.** [`write_image_data`] writes the VTK XML ImageData format (VTK
//! file formats, "XML File Formats": `ImageData`, `CellData`, `FieldData`,
//! `AppendedData`), readable by ParaView and VisIt: `nx x ny` cells, so
//! `(nx + 1) x (ny + 1) x 1` points (a line of cells is `n x 1`), origin
//! `(x0, y0, 0)`, spacing `(dx, dy, 1)`; cell arrays of `Float64`, x fastest
//! then y. The time is `TimeValue` in the field data (the conventional name,
//! which ParaView uses as the time of a file series; the `.pvd` index of
//! [`write_pvd`] carries the times too). Arrays are raw binary in the
//! appended section (`encoding="raw"`, `header_type="UInt64"`, little
//! endian): each block is its byte count as a `u64`, then the values.
//!
//! **NumPy.** [`write_npz`] writes a `.npz` archive of named `f64` arrays
//! (the state files of a run with `npz = true`).
//!
//! Profile CSV columns: `x,rho,u,p,T,mom,e_total` (one row per cell centre; `T = p/rho`).

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::analysis::{L1Errors, Oscillation};
use crate::error::{KfvsError, Result};
use crate::gas::{Gas, Primitive};
use crate::plot::{draw_panels_png, draw_png, order_of, Figure, Series, Style};
use crate::scheme::{LimiterName, Order};
use crate::time_loop::{Mesh, RunResult};
use crate::two_d::{Field, Primitive2d};

pub const CSV_HEADER: [&str; 7] = ["x", "rho", "u", "p", "T", "mom", "e_total"];

/// The record, in every output folder, of the files the run writes there:
/// one path a line, relative to the folder, each added before its file is
/// created, so that even a run that was killed has listed all it left.
pub const MANIFEST: &str = ".kfvs-files";

/// The prefix of the temporary name a file is written under until it is
/// complete ([`atomically`]).
pub const PARTIAL_PREFIX: &str = ".partial-";

/// Create the output folder (or say why it cannot be), remove the files an
/// earlier kfvs run wrote there (those its [`MANIFEST`] lists, and the
/// temporary files of writes that were cut off), and start a new record.
/// Other files in the folder are left alone.
pub fn prepare_dir(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| KfvsError::io("create output folder", dir, e))?;
    // Creating an existing folder succeeds even when it is read-only: probe.
    let probe = dir.join(".kfvs-write-test");
    std::fs::write(&probe, b"").map_err(|e| KfvsError::io("write into output folder", dir, e))?;
    let _ = std::fs::remove_file(&probe);
    remove_earlier_run(dir);
    let manifest = dir.join(MANIFEST);
    std::fs::write(&manifest, b"").map_err(|e| KfvsError::io("write", manifest, e))
}

/// Remove what an earlier run listed in `dir`'s manifest (plain relative
/// paths only: nothing outside `dir`), the partial files beside them, and
/// the subfolders that are then empty.
fn remove_earlier_run(dir: &Path) {
    use std::path::Component;
    let listed = std::fs::read_to_string(dir.join(MANIFEST)).unwrap_or_default();
    let mut folders = vec![dir.to_path_buf()];
    for line in listed.lines() {
        let rel = Path::new(line);
        if line.is_empty() || !rel.components().all(|c| matches!(c, Component::Normal(_))) {
            continue;
        }
        let _ = std::fs::remove_file(dir.join(rel));
        if let Some(parent) = rel.parent().filter(|p| !p.as_os_str().is_empty()) {
            folders.push(dir.join(parent));
        }
    }
    folders.sort();
    folders.dedup();
    for folder in &folders {
        let partials = std::fs::read_dir(folder).into_iter().flatten().flatten();
        for entry in partials {
            if entry
                .file_name()
                .to_string_lossy()
                .starts_with(PARTIAL_PREFIX)
            {
                let _ = std::fs::remove_file(entry.path());
            }
        }
        if folder != dir {
            let _ = std::fs::remove_dir(folder);
        }
    }
}

/// Write `path` through `write(temporary)`: the file is written under
/// [`PARTIAL_PREFIX`]`name` in the same folder and renamed to its name only
/// when complete, so a name on disk is never a cut-off file. It is recorded in
/// the manifest of its folder or of the folder above (a run's `snapshots/`)
/// before it is created. `io` turns a failed rename into the writer's error.
pub fn atomically<T, E>(
    path: &Path,
    io: impl Fn(std::io::Error) -> E,
    write: impl FnOnce(&Path) -> std::result::Result<T, E>,
) -> std::result::Result<T, E> {
    let name = path.file_name().unwrap_or_default().to_string_lossy();
    let dir = path.parent().unwrap_or(Path::new(""));
    record(dir, &name).map_err(&io)?;
    let partial = dir.join(format!("{PARTIAL_PREFIX}{name}"));
    match write(&partial) {
        Ok(value) => {
            std::fs::rename(&partial, path).map_err(&io)?;
            Ok(value)
        }
        Err(e) => {
            let _ = std::fs::remove_file(&partial);
            Err(e)
        }
    }
}

/// Add `name` to the manifest of `dir`, or as `sub/name` to the one of
/// `dir`'s parent; nothing when neither folder has one (a file written
/// outside a run folder).
fn record(dir: &Path, name: &str) -> std::io::Result<()> {
    use std::io::Write;
    let mut places = vec![(dir.join(MANIFEST), name.to_string())];
    if let (Some(parent), Some(sub)) = (dir.parent(), dir.file_name()) {
        let sub = sub.to_string_lossy();
        places.push((parent.join(MANIFEST), format!("{sub}/{name}")));
    }
    for (manifest, line) in places {
        if manifest.is_file() {
            let mut file = std::fs::OpenOptions::new().append(true).open(manifest)?;
            return writeln!(file, "{line}");
        }
    }
    Ok(())
}

/// Write a profile as CSV ([`CSV_HEADER`]).
pub fn write_profile(path: &Path, gas: Gas, x: &[f64], cells: &[Primitive]) -> Result<()> {
    let rows = x.iter().zip(cells).map(|(x, c)| {
        let u = gas.conserved(c);
        [*x, c.rho, c.u, c.p, c.temperature(), u.mom, u.e_total]
    });
    write_csv(path, &CSV_HEADER, rows)
}

/// Write a CSV file of `header` and `rows`, every value as `{:.15e}`: the
/// 1D profiles and the 2D line cuts.
pub fn write_csv<R: AsRef<[f64]>>(
    path: &Path,
    header: &[&str],
    rows: impl Iterator<Item = R>,
) -> Result<()> {
    write_csv_with(path, |w| {
        w.write_record(header)?;
        for row in rows {
            w.write_record(row.as_ref().iter().map(|v| format!("{v:.15e}")))?;
        }
        Ok(())
    })
}

/// Write a CSV file ([`atomically`]) with `fill`: every CSV kfvs writes
/// (profiles, cuts, the studies' tables).
pub fn write_csv_with(
    path: &Path,
    fill: impl FnOnce(&mut csv::Writer<File>) -> csv::Result<()>,
) -> Result<()> {
    let io = |e: csv::Error| {
        let source = match e.into_kind() {
            csv::ErrorKind::Io(e) => e,
            other => std::io::Error::other(format!("{other:?}")),
        };
        KfvsError::io("write", path, source)
    };
    let io_error = |e| KfvsError::io("write", path, e);
    atomically(path, io_error, |partial| {
        let mut w = csv::Writer::from_path(partial).map_err(io)?;
        fill(&mut w).map_err(io)?;
        w.flush().map_err(io_error)
    })
}

/// Write a text file ([`atomically`]).
pub fn write_text(path: &Path, text: &str) -> Result<()> {
    let io = |e| KfvsError::io("write", path, e);
    atomically(path, io, |partial| {
        std::fs::write(partial, text).map_err(io)
    })
}

/// One array of a `.npz` file: its name in the archive (without `.npy`),
/// its shape (C order, the last index fastest) and its values.
pub type NpzArray<'a> = (&'a str, Vec<usize>, Vec<f64>);

/// Write a NumPy `.npz` archive ([`atomically`]): one `<name>.npy` member
/// per array, little-endian `f64` (`<f8`), C order, stored without
/// compression (NumPy's `savez`; format described in NumPy's
/// `numpy.lib.format`, NEP 1), so `numpy.load(path)["rho"]` is the array.
/// A shape whose product is not the number of values is a bug of the
/// caller and panics.
pub fn write_npz(path: &Path, arrays: Vec<NpzArray<'_>>) -> Result<()> {
    let io = |e| KfvsError::io("write", path, e);
    let npz = |e: ndarray_npy::WriteNpzError| io(std::io::Error::other(e.to_string()));
    atomically(path, io, |partial| {
        let file = File::create(partial).map_err(io)?;
        let mut npz_file = ndarray_npy::NpzWriter::new(BufWriter::new(file));
        for (name, shape, values) in arrays {
            let array = ndarray::ArrayD::from_shape_vec(shape, values)
                .expect("an npz array's shape matches its values");
            npz_file.add_array(name, &array).map_err(npz)?;
        }
        let mut writer = npz_file.finish().map_err(npz)?;
        writer.flush().map_err(io)
    })
}

/// Shortest decimal that reads back to the same `f64` (Rust's `Debug`/
/// `Display` of `f64` is round-trip exact).
fn num(v: f64) -> String {
    format!("{v:?}")
}

/// The cells of an image: `[nx, ny]`, the origin and the spacing.
pub type ImageGrid = ([usize; 2], [f64; 2], [f64; 2]);

/// Write a VTK XML ImageData file (see the module doc) of the cells
/// `image` at time `t`: one cell array per `(name, components)` of
/// `arrays` (components 1 or 3; `rho` and `velocity` are named the active
/// scalars and vectors), the value of array `a` at cell `(i, j)` the first
/// components of `value(a, i, j)`.
pub fn write_image_data(
    path: &Path,
    image: ImageGrid,
    t: f64,
    arrays: &[(&str, usize)],
    value: impl Fn(usize, usize, usize) -> [f64; 3],
) -> Result<()> {
    let io = |e: std::io::Error| KfvsError::io("write", path, e);
    atomically(path, io, |partial| {
        let file = File::create(partial).map_err(io)?;
        let mut w = BufWriter::with_capacity(1 << 20, file);
        write_image_data_to(&mut w, image, t, arrays, value).map_err(io)?;
        w.flush().map_err(io)
    })
}

fn write_image_data_to(
    w: &mut impl Write,
    ([nx, ny], origin, spacing): ImageGrid,
    t: f64,
    arrays: &[(&str, usize)],
    value: impl Fn(usize, usize, usize) -> [f64; 3],
) -> std::io::Result<()> {
    let extent = format!("0 {nx} 0 {ny} 0 0");
    let ([x0, y0], [dx, dy], t) = (origin.map(num), spacing.map(num), num(t));
    write!(
        w,
        r#"<?xml version="1.0"?>
<VTKFile type="ImageData" version="1.0" byte_order="LittleEndian" header_type="UInt64">
  <ImageData WholeExtent="{extent}" Origin="{x0} {y0} 0" Spacing="{dx} {dy} 1">
    <FieldData>
      <DataArray type="Float64" Name="TimeValue" NumberOfTuples="1" format="ascii">{t}</DataArray>
    </FieldData>
    <Piece Extent="{extent}">
      <CellData Scalars="rho" Vectors="velocity">
"#
    )?;
    let mut offset = 0u64;
    for &(name, components) in arrays {
        let comp = if components > 1 {
            format!(r#" NumberOfComponents="{components}""#)
        } else {
            String::new()
        };
        writeln!(
            w,
            r#"        <DataArray type="Float64" Name="{name}"{comp} format="appended" offset="{offset}"/>"#
        )?;
        offset += 8 + 8 * (nx * ny * components) as u64;
    }
    write!(
        w,
        "      </CellData>\n    </Piece>\n  </ImageData>\n  <AppendedData encoding=\"raw\">\n   _"
    )?;
    // Each block: the byte count as a `u64`, then the values, x fastest.
    for (a, &(_, components)) in arrays.iter().enumerate() {
        w.write_all(&(8 * (nx * ny * components) as u64).to_le_bytes())?;
        for j in 0..ny {
            for i in 0..nx {
                for c in &value(a, i, j)[..components] {
                    w.write_all(&c.to_le_bytes())?;
                }
            }
        }
    }
    write!(w, "\n  </AppendedData>\n</VTKFile>\n")?;
    w.flush()
}

/// A cell array of the VTK files of a run: name, components (1 or 3) and
/// its value at a cell of primitive state `w` and total energy `e_total` (a
/// scalar in the first component).
pub type VtiArray = (&'static str, usize, fn(Gas, &Primitive2d, f64) -> [f64; 3]);

/// The VTK cell arrays of a state of either dimension, in file order: `rho`,
/// `velocity` (3 components `(u, v, 0)`; `v = 0` in 1D), `p`, `T`, `mach`,
/// `e_total`, as [`Field`] names and computes them.
pub const VTI_ARRAYS: [VtiArray; 6] = [
    (Field::Rho.name(), 1, |_, w, _| [w.rho, 0.0, 0.0]),
    ("velocity", 3, |_, w, _| [w.u, w.v, 0.0]),
    (Field::P.name(), 1, |_, w, _| [w.p, 0.0, 0.0]),
    (Field::Temperature.name(), 1, |_, w, _| {
        [w.temperature(), 0.0, 0.0]
    }),
    (Field::Mach.name(), 1, |gas, w, _| [w.mach(gas), 0.0, 0.0]),
    (Field::ETotal.name(), 1, |_, _, e| [e, 0.0, 0.0]),
];

/// Write the cells `image` at time `t` as VTK image data of [`VTI_ARRAYS`]
/// (see the module doc), `cell(i, j)` the primitive state and total energy
/// of a cell: the `.vti` files of every dimension.
pub fn write_cells_vti(
    path: &Path,
    gas: Gas,
    image: ImageGrid,
    t: f64,
    cell: impl Fn(usize, usize) -> (Primitive2d, f64),
) -> Result<()> {
    let arrays = VTI_ARRAYS.map(|a| (a.0, a.1));
    write_image_data(path, image, t, &arrays, |a, i, j| {
        let (w, e_total) = cell(i, j);
        VTI_ARRAYS[a].2(gas, &w, e_total)
    })
}

/// Write a ParaView collection (`.pvd`) listing the snapshots `(t, file)` of
/// a series, `file` relative to the `.pvd`'s folder; ParaView then plays
/// them as one time series.
pub fn write_pvd<S: AsRef<str>>(path: &Path, snapshots: &[(f64, S)]) -> Result<()> {
    let mut text = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n  <Collection>\n",
    );
    for (t, file) in snapshots {
        let file = file
            .as_ref()
            .replace('&', "&amp;")
            .replace('"', "&quot;")
            .replace('<', "&lt;");
        text.push_str(&format!(
            "    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{file}\"/>\n",
            num(*t)
        ));
    }
    text.push_str("  </Collection>\n</VTKFile>\n");
    write_text(path, &text)
}

/// The [`RunSummary::status`] of a run stopped by a signal.
pub const INTERRUPTED: &str = "interrupted";

/// The record of one method's run in `summary.json`, the same in 1D and 2D
/// (read back by a restart, [`crate::checkpoint`]).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RunSummary {
    /// `<flux>` at first order, `<flux>-o2` at second order (the files' name).
    pub method: String,
    pub flux: String,
    pub order: u8,
    /// The limiter, at second order.
    pub limiter: Option<String>,
    /// Reconstructions that fell back to first order (1D: cell-stages; 2D:
    /// cell, direction and stage).
    pub fallbacks: u64,
    /// Face-stages whose flux the first-order correction replaced to keep
    /// every cell admissible ([`crate::scheme::correction`]; 0 at first order).
    pub corrected_faces: u64,
    /// Cell-stages whose internal energy, lost to round-off, was given the
    /// round-off floor (the same).
    pub floored_cells: u64,
    /// Steps taken again with a shorter time step ([`crate::time_loop`]).
    #[serde(default)]
    pub retaken_steps: u64,
    /// `ok`, `oscillatory` (finished, with an oscillation indicator above its
    /// tolerance, [`Oscillation::oscillatory`]), `failed`, or [`INTERRUPTED`]
    /// (stopped by a signal after `steps` steps at `t`, its checkpoint beside
    /// it; the runs after it absent).
    pub status: String,
    pub steps: usize,
    /// Time reached (the end time, or the last good step's).
    pub t: f64,
    /// Wall time of the run with its outputs.
    pub wall_seconds: f64,
    /// Cell updates per second of the time loop's wall time.
    pub cells_per_s: f64,
    /// Smallest density and pressure of the last (good) state.
    pub min_rho: f64,
    pub min_p: f64,
    /// L1 errors against the exact solution: 1D runs whose exact solution is
    /// a valid reference (no wave reached a non-transmissive boundary);
    /// `null` otherwise and in 2D.
    pub l1: Option<L1Errors>,
    /// Change of the totals over the run (`sum U dV`).
    pub totals_change: TotalsChange,
    /// Times of the snapshots written.
    pub snapshots: Vec<f64>,
    /// Where and how the run stopped on a non-physical state.
    pub failure: Option<FailureRecord>,
    /// Particle runs: particle cells, particles moved, empty (vacuum) cells.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub particles: Option<crate::particles::ParticleStats>,
    /// The CFL number of this run, when it is not the scene's: the
    /// finite-volume companions of a particle scene past the one-cell limit.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cfl: Option<f64>,
    /// The odd-even and new-extremum indicators ([`Oscillation`]).
    #[serde(default)]
    pub oscillation: Oscillation,
}

/// A [`crate::time_loop::NonPhysical`] stop as `summary.json` writes it: the message and its
/// parts by name.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FailureRecord {
    pub message: String,
    pub step: usize,
    pub t: f64,
    pub cell: Vec<usize>,
    pub centre: Vec<f64>,
    pub rho: f64,
    pub velocity: Vec<f64>,
    pub p: f64,
}

impl RunSummary {
    /// Record the run's oscillation indicators; a finished run above their
    /// tolerances is `oscillatory` when it is `deterministic` (particle runs
    /// carry sampling noise at the grid scale, of relative size about
    /// `1/sqrt(ppc)`: their indicators are recorded, their status is not
    /// changed by them).
    pub fn set_oscillation(&mut self, oscillation: Oscillation, deterministic: bool) {
        if deterministic && self.status == "ok" && oscillation.oscillatory() {
            self.status = "oscillatory".into();
        }
        self.oscillation = oscillation;
    }

    /// `<method>: oscillatory (...)`, naming the indicator above its
    /// tolerance, its size, variable, cell and step, of an oscillatory run.
    pub fn oscillation_line(&self) -> Option<String> {
        let o = &self.oscillation;
        let above = [
            (
                &o.odd_even,
                "odd-even mode",
                crate::analysis::ODD_EVEN_TOLERANCE,
            ),
            (
                &o.new_extremum,
                "new extremum",
                crate::analysis::NEW_EXTREMUM_TOLERANCE,
            ),
        ];
        let parts: Vec<String> = above
            .iter()
            .filter_map(|(peak, what, tolerance)| {
                peak.as_ref()
                    .filter(|p| p.size > *tolerance)
                    .map(|p| (p, what))
            })
            .map(|(p, what)| {
                format!(
                    "{what} of {:.3} of the range of {} in cell {:?} at step {}",
                    p.size, p.variable, p.cell, p.step
                )
            })
            .collect();
        (self.status == "oscillatory")
            .then(|| format!("{}: oscillatory ({})", self.method, parts.join("; ")))
    }

    /// `<method>: <message>` of a failed run.
    pub fn failure_line(&self) -> Option<String> {
        let f = self.failure.as_ref()?;
        Some(format!("{}: {}", self.method, f.message))
    }

    /// The record of `result`, run as `method` on `cells` cells, whose totals
    /// changed by `totals_change` and whose last state has the smallest
    /// density and pressure `min`; `l1`, `snapshots` and `particles` are the
    /// caller's to fill.
    pub fn of<M: Mesh>(
        method: String,
        limiter: LimiterName,
        result: &RunResult<M>,
        cells: usize,
        wall_seconds: f64,
        min: [f64; 2],
        totals_change: TotalsChange,
    ) -> Self {
        let failure = result.failure.as_ref().map(|f| FailureRecord {
            message: f.to_string(),
            step: f.step,
            t: f.t,
            cell: f.cell.as_ref().to_vec(),
            centre: f.centre.as_ref().to_vec(),
            rho: f.rho,
            velocity: f.velocity.as_ref().to_vec(),
            p: f.p,
        });
        Self {
            method,
            flux: result.flux.to_string(),
            order: result.order.number(),
            limiter: (result.order == Order::Second).then(|| limiter.to_string()),
            fallbacks: result.fallbacks,
            corrected_faces: result.corrected_faces,
            floored_cells: result.floored_cells,
            retaken_steps: result.retaken_steps,
            status: match (&failure, &result.interrupted) {
                (Some(_), _) => "failed",
                (None, Some(_)) => INTERRUPTED,
                (None, None) => "ok",
            }
            .into(),
            steps: result.steps,
            t: result.t,
            wall_seconds,
            cells_per_s: (cells * result.steps) as f64 / result.wall_seconds.max(1e-12),
            cfl: None,
            min_rho: min[0],
            min_p: min[1],
            l1: None,
            totals_change,
            snapshots: Vec::new(),
            failure,
            particles: None,
            oscillation: Oscillation::default(),
        }
    }
}

/// `summary.json`: the version, the effective configuration (a 1D
/// [`crate::config::RunConfig`] or a 2D [`crate::config::Scene2d`]) and one record per method.
#[derive(Debug, Clone, Serialize)]
pub struct Summary<'a, C> {
    pub kfvs_version: &'static str,
    pub config: &'a C,
    /// 1D: whether the exact solution is a valid reference at `t_end`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub exact_is_reference: Option<bool>,
    pub runs: &'a [RunSummary],
}

/// `summary` as pretty JSON with a final newline: the text of `summary.json`.
pub fn summary_text<C: Serialize>(summary: &Summary<'_, C>) -> Result<String> {
    let text = serde_json::to_string_pretty(summary)
        .map_err(|e| KfvsError::io("write", "summary.json", e.into()))?;
    Ok(text + "\n")
}

/// One quantity of the profile figures: its axis label, the exact curve
/// (empty without one) and each profile's (legend, values).
struct Curves {
    label: String,
    exact: Vec<f64>,
    profiles: Vec<(String, Vec<f64>)>,
}

impl Curves {
    /// The figure of the curves over the cell centres `x` (the exact one
    /// over `exact_x`), the profiles drawn in `style`.
    fn figure<'a>(
        &'a self,
        (x, exact_x): (&'a [f64], &'a [f64]),
        style: Style,
        (title, subtitle): (String, &str),
    ) -> Figure<'a> {
        let exact = (!self.exact.is_empty()).then(|| Series {
            label: "exact".into(),
            x: exact_x,
            y: &self.exact,
            style: Style::Line,
        });
        let profiles = (self.profiles.iter()).map(|(label, y)| Series {
            label: label.clone(),
            x,
            y,
            style,
        });
        Figure {
            title,
            subtitle: subtitle.into(),
            x_label: "x".into(),
            y_label: self.label.clone(),
            series: exact.into_iter().chain(profiles).collect(),
            ..Figure::default()
        }
    }
}

/// A quantity of the figures: file stem, axis label, and how to get it.
type Quantity = (&'static str, &'static str, fn(&Primitive) -> f64);

/// `density.png`, `velocity.png`, `pressure.png`, `temperature.png`: every
/// profile `(legend, cells)` (with markers on coarse grids) over the exact
/// solution (a finely sampled line), as the seed's figures 3.1-3.3, titled
/// `title` with `subtitle` (end time, n, CFL, gamma) under it; and, when the
/// profiles have both orders, `compare.png`: the density with one panel per
/// order.
pub fn write_figures(
    dir: &Path,
    (title, subtitle): (&str, &str),
    x: &[f64],
    profiles: &[(String, Vec<Primitive>)],
    (exact_x, exact): (&[f64], Option<&[Primitive]>),
    markers: bool,
) -> Result<()> {
    let quantities: [Quantity; 4] = [
        ("density", "density rho", |w| w.rho),
        ("velocity", "velocity u", |w| w.u),
        ("pressure", "pressure p", |w| w.p),
        ("temperature", "temperature T = p/rho", |w| w.temperature()),
    ];
    let style = if markers {
        Style::LineMarkers
    } else {
        Style::Line
    };
    // The curves of `get` over the profiles `keep` picks (by legend).
    let curves =
        |(label, get): (&str, fn(&Primitive) -> f64), keep: &dyn Fn(&str) -> bool| Curves {
            label: label.to_string(),
            exact: exact.map_or_else(Vec::new, |e| e.iter().map(get).collect()),
            profiles: (profiles.iter())
                .filter(|(legend, _)| keep(legend))
                .map(|(legend, cells)| (legend.clone(), cells.iter().map(get).collect()))
                .collect(),
        };
    let xs = (x, exact_x);
    for (file, label, get) in quantities {
        let c = curves((label, get), &|_| true);
        let fig = c.figure(xs, style, (format!("{title}: {label}"), subtitle));
        draw_png(&fig, &dir.join(format!("{file}.png")), 1000, 700)?;
    }
    // One panel per order drawn, when there are two or more.
    let density = (quantities[0].1, quantities[0].2);
    let mut orders: Vec<u8> = profiles.iter().map(|p| order_of(&p.0)).collect();
    orders.sort_unstable();
    orders.dedup();
    if orders.len() > 1 {
        let names = ["first", "second", "third"];
        let each: Vec<(Curves, String)> = (orders.iter())
            .map(|&o| {
                let c = curves(density, &|l| order_of(l) == o);
                (c, format!("{title}: {} order", names[o as usize - 1]))
            })
            .collect();
        let panels: Vec<Figure> = (each.iter())
            .map(|(c, title)| c.figure(xs, style, (title.clone(), subtitle)))
            .collect();
        let width = 800 * panels.len() as u32;
        draw_panels_png(&panels, &dir.join("compare.png"), width, 700)?;
    }
    Ok(())
}

/// Change of the totals `sum U dV` over a run, by name: round-off on a
/// periodic domain, the boundary fluxes otherwise. `momentum` has one
/// component per dimension (`[x]` in 1D, `[x, y]` in 2D).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TotalsChange {
    pub mass: f64,
    pub momentum: Vec<f64>,
    pub energy: f64,
}

impl TotalsChange {
    /// Mass, the momentum components, energy, in that order.
    pub fn components(&self) -> Vec<f64> {
        let mut all = vec![self.mass];
        all.extend(&self.momentum);
        all.push(self.energy);
        all
    }
}
