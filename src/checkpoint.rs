//! A run stopped by a signal ([`crate::interrupt`]) and its restart: the
//! checkpoint it leaves in its folder, and what `kfvs run --restart OUT`
//! reads back to continue it bit for bit.
//!
//! A scene stops in one run (its other runs have finished or not started),
//! so a folder holds at most one checkpoint, [`FILE`], written atomically and
//! listed in the folder's manifest (a fresh run into the folder removes it).
//! It holds what continuing needs and nothing else: the format and kfvs
//! versions, the run (method name, flux, order), the cells per direction,
//! the loop's [`Position`] (time, steps, the counters of the result, the next
//! snapshot, the speed measure of the next time step, what the stepper
//! carries: the particle runs' step key, counters and bin reach), the
//! conservative state (every cell, ghosts included), and what the driver
//! carries from run to run for the closing files ([`Series`]: the 1D
//! profiles drawn so far). The particle streams are keyed by (seed, step,
//! cell), so nothing else of a particle run lives between steps.
//!
//! Format: one line of JSON (the header: `[`[`Checkpoint`]`, lengths]`), a
//! newline, then the values as raw little-endian `f64`, the state's first,
//! then each series' (their lengths in the header): the bits exactly.
//!
//! A restart ([`read_restart`]) reads the scene from the folder's
//! `config.toml` and the records of the runs that had finished from its
//! `summary.json`, and refuses (exit 2, naming the value, nothing changed)
//! a folder without a checkpoint, a checkpoint of another format or kfvs
//! version, a checkpoint whose grid or method is not the scene's, a
//! `config.toml` that no longer gives the run `summary.json` records, and
//! every flag but `--threads` (the results are the same bits for any thread
//! count).

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::analysis::Oscillation;
use crate::config::{self, Layer, Scene};
use crate::error::{KfvsError, Result};
use crate::flux::FluxName;
use crate::grid::State;
use crate::output::{atomically, RunSummary, INTERRUPTED};
use crate::scheme::Order;
use crate::time_loop::{Mesh, Position, RunResult};
use crate::two_d::State2d;

/// The checkpoint's name in a run's folder.
pub const FILE: &str = "checkpoint.bin";
/// The format this kfvs writes and reads.
pub const FORMAT: u32 = 1;

/// A conservative state as a list of values, for a checkpoint.
pub trait Cells: Sized {
    /// Cells per direction (ghosts not counted).
    fn shape(&self) -> Vec<usize>;
    /// Every value, ghosts included, one field after the other.
    fn values(&self) -> Vec<f64>;
    /// A state shaped as `self` holding `values`, if they are as many.
    fn with_values(&self, values: &[f64]) -> Option<Self>;
}

impl Cells for State {
    fn shape(&self) -> Vec<usize> {
        vec![self.n()]
    }
    fn values(&self) -> Vec<f64> {
        [&self.rho, &self.mom, &self.e_total]
            .into_iter()
            .flatten()
            .copied()
            .collect()
    }
    fn with_values(&self, values: &[f64]) -> Option<Self> {
        let mut fields = fields(values, 3, self.rho.len())?.map(|f| f.to_vec().into());
        let mut next = || fields.next().expect("3 fields");
        Some(State {
            rho: next(),
            mom: next(),
            e_total: next(),
        })
    }
}

impl Cells for State2d {
    fn shape(&self) -> Vec<usize> {
        vec![self.nx, self.ny]
    }
    fn values(&self) -> Vec<f64> {
        [&self.rho, &self.mom_x, &self.mom_y, &self.e_total]
            .map(Vec::as_slice)
            .concat()
    }
    fn with_values(&self, values: &[f64]) -> Option<Self> {
        let mut fields = fields(values, 4, self.rho.len())?.map(<[f64]>::to_vec);
        let mut next = || fields.next().expect("4 fields");
        Some(State2d {
            rho: next(),
            mom_x: next(),
            mom_y: next(),
            e_total: next(),
            ..*self
        })
    }
}

/// `values` cut into `count` fields of `len`, if they are that many.
fn fields(values: &[f64], count: usize, len: usize) -> Option<std::slice::ChunksExact<'_, f64>> {
    (values.len() == count * len && len > 0).then(|| values.chunks_exact(len))
}

/// Named values the driver carries from run to run (1D: a profile drawn in
/// the figures, `rho, u, p` per cell).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Series {
    pub name: String,
    #[serde(skip)]
    pub values: Vec<f64>,
}

/// The checkpoint of a stopped run (see the module doc).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    pub format: u32,
    pub kfvs_version: String,
    /// The run's name in `summary.json` and file names, its flux and order.
    pub method: String,
    pub flux: String,
    pub order: u8,
    /// Cells per direction.
    pub cells: Vec<usize>,
    pub at: Position,
    /// The state's values ([`Cells::values`]).
    #[serde(skip)]
    pub state: Vec<f64>,
    pub series: Vec<Series>,
    /// The run's oscillation indicators so far ([`Oscillation`]).
    pub oscillation: Oscillation,
    /// The rows of `history.csv` so far, every method's (the driver's).
    #[serde(default)]
    pub history: String,
}

impl Checkpoint {
    /// The checkpoint of `result`, run as `method`, stopped at `at`; the
    /// series are the driver's to add.
    pub fn of<M: Mesh>(method: &str, result: &RunResult<M>, at: Position) -> Self
    where
        M::State: Cells,
    {
        Self {
            format: FORMAT,
            kfvs_version: env!("CARGO_PKG_VERSION").into(),
            method: method.into(),
            flux: result.flux.to_string(),
            order: result.order.number(),
            cells: result.state.shape(),
            at,
            state: result.state.values(),
            series: Vec::new(),
            oscillation: Oscillation::default(),
            history: String::new(),
        }
    }

    /// Write [`FILE`] into `dir` (atomically: a second signal meanwhile
    /// leaves the earlier file or none, never a cut-off one).
    pub fn write(&self, dir: &Path) -> Result<()> {
        let path = dir.join(FILE);
        let lengths: Vec<usize> = std::iter::once(self.state.len())
            .chain(self.series.iter().map(|s| s.values.len()))
            .collect();
        let io = |e| KfvsError::io("write", &path, e);
        let mut bytes = serde_json::to_vec(&(self, &lengths)).map_err(|e| io(e.into()))?;
        bytes.push(b'\n');
        let series = self.series.iter().flat_map(|s| &s.values);
        for v in self.state.iter().chain(series) {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
        atomically(&path, io, |partial| {
            std::fs::write(partial, &bytes).map_err(io)
        })
    }

    /// Read [`FILE`] of `dir`, or say why it cannot be continued from.
    pub fn read(dir: &Path) -> Result<Self> {
        let path = dir.join(FILE);
        let bytes = std::fs::read(&path).map_err(|_| {
            KfvsError::invalid(
                "--restart",
                dir.display(),
                format!(
                    "no {FILE} in it: only a run stopped by SIGINT or SIGTERM can be continued"
                ),
            )
        })?;
        let what = path.display().to_string();
        let bad = |msg: String| KfvsError::invalid(&what, "this file", msg);
        let end = bytes
            .iter()
            .position(|&b| b == b'\n')
            .unwrap_or(bytes.len());
        let not_ours = |e: serde_json::Error| bad(format!("not a kfvs checkpoint ({e})"));
        let header: serde_json::Value = serde_json::from_slice(&bytes[..end]).map_err(not_ours)?;
        let version = env!("CARGO_PKG_VERSION");
        let ours: [(&str, serde_json::Value); 2] =
            [("format", FORMAT.into()), ("kfvs_version", version.into())];
        for (key, value) in ours {
            let given: &serde_json::Value = &header[0][key];
            if *given != value {
                let valid = format!(
                    "this kfvs reads {key} {value} (a run continues with the kfvs that started it)"
                );
                return Err(KfvsError::invalid(format!("{what}: {key}"), given, valid));
            }
        }
        let (mut c, lengths): (Checkpoint, Vec<usize>) =
            serde_json::from_value(header).map_err(not_ours)?;
        let payload = &bytes[(end + 1).min(bytes.len())..];
        let count: usize = lengths.iter().sum();
        if lengths.len() != c.series.len() + 1 || payload.len() != 8 * count {
            return Err(bad(format!(
                "cut off: {} bytes of values, not 8 x {count}",
                payload.len()
            )));
        }
        let mut values = payload
            .chunks_exact(8)
            .map(|b| f64::from_le_bytes(b.try_into().expect("8 bytes")));
        c.state = values.by_ref().take(lengths[0]).collect();
        for (s, &n) in c.series.iter_mut().zip(&lengths[1..]) {
            s.values = values.by_ref().take(n).collect();
        }
        Ok(c)
    }

    /// Refuse a checkpoint whose grid or method is not one of the scene's
    /// (`cells` per direction, `methods`).
    pub fn check(&self, cells: &[usize], methods: &[(FluxName, Order)]) -> Result<()> {
        let what = |key: &str| format!("{FILE}: {key}");
        if self.cells != cells {
            let valid = format!("the cells of config.toml's grid, {cells:?}");
            return Err(KfvsError::invalid(
                what("cells"),
                format!("{:?}", self.cells),
                valid,
            ));
        }
        let method =
            |&(f, o): &(FluxName, Order)| f.to_string() == self.flux && o.number() == self.order;
        if !methods.iter().any(method) {
            let valid = "a method (flux and order) of config.toml";
            let given = format!("{} at order {}", self.flux, self.order);
            return Err(KfvsError::invalid(what("method"), given, valid));
        }
        Ok(())
    }
}

/// What a restart continues from: the records of the runs that had
/// finished (in order) and the stopped run's checkpoint.
#[derive(Debug, Clone)]
pub struct Restart {
    pub finished: Vec<RunSummary>,
    pub checkpoint: Checkpoint,
}

/// The scene of the run in folder `out` and what continuing it needs (see the
/// module doc for what is refused); `cli` is the command line's layer.
pub fn read_restart(out: &Path, cli: Layer) -> Result<(Scene, Restart)> {
    if let Some(key) = cli.keys().into_iter().find(|&k| k != "threads") {
        return Err(KfvsError::invalid(
            format!("--{}", key.replace('_', "-")),
            "given",
            "--restart continues the run as OUT/config.toml gives it: only --threads may be given (the results are the same bits for any thread count)",
        ));
    }
    let checkpoint = Checkpoint::read(out)?;
    #[derive(Deserialize)]
    struct Written {
        config: serde_json::Value,
        runs: Vec<RunSummary>,
    }
    let path = out.join("summary.json");
    let written: Written = std::fs::read_to_string(&path)
        .map_err(|e| KfvsError::io("read", &path, e))
        .and_then(|text| {
            serde_json::from_str(&text).map_err(|e| KfvsError::Config {
                path: path.clone(),
                line: Some(e.line()),
                msg: e.to_string(),
            })
        })?;
    let mut scene = config::read(Some(&out.join("config.toml")), cli, None)?;
    let sources = serde_json::from_value(written.config["sources"].clone()).unwrap_or_default();
    let (scene_out, scene_sources) = scene.out_and_sources();
    // The folder keeps the name it was written under, unless it moved.
    let same = |a: &Path, b: &Path| {
        a.canonicalize()
            .ok()
            .is_some_and(|a| b.canonicalize().ok() == Some(a))
    };
    if !same(scene_out, out) {
        *scene_out = out.to_path_buf();
    }
    *scene_sources = sources;
    let config =
        serde_json::to_value(&scene).map_err(|e| KfvsError::io("read", &path, e.into()))?;
    let differs = config
        .as_object()
        .into_iter()
        .flatten()
        .find(|(key, value)| {
            !["threads", "out"].contains(&key.as_str())
                && written.config.get(key.as_str()) != Some(value)
        });
    if let Some((key, value)) = differs {
        return Err(KfvsError::invalid(
            format!("{}: {key}", out.join("config.toml").display()),
            value,
            "not the value of the run summary.json records: --restart continues that run as it was",
        ));
    }
    let finished = written
        .runs
        .into_iter()
        .filter(|r| r.status != INTERRUPTED)
        .collect();
    Ok((
        scene,
        Restart {
            finished,
            checkpoint,
        },
    ))
}
