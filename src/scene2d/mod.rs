//! 2D scenes: `kfvs run SCENE` for a scene file with `dim = 2` (read by
//! [`crate::config`]): every method's run with snapshots and progress, and
//! the outputs (PNG images, VTK, line cuts, summary, config).

pub mod driver;

pub use crate::config::Scene2d;
pub use driver::{execute, Report2d};
