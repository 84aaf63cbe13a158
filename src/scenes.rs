//! The scene files (`runs/*.toml`) and scheme presets (`schemes/*.toml`)
//! built into the binary, so that `kfvs run explosion` works from any
//! folder: each is the repository's file, embedded with `include_str!`
//! (`tests/start.rs` checks that every file of both folders is here).
//!
//! Resolution ([`crate::config`]): an argument that names an existing file
//! is that file; otherwise an argument without folder or extension (`seed`,
//! not `seed.toml` or `runs/seed`) is the built-in of that name. A path
//! inside a built-in scene (`scheme = "../schemes/all.toml"`) names the
//! built-in preset of its file stem.

use crate::config::Layer;
use crate::error::{with_hint, KfvsError, Result};

/// A file built into the binary: its name (the file stem) and text.
#[derive(Debug)]
pub struct BuiltIn {
    pub name: &'static str,
    pub text: &'static str,
}

/// The built-in files of one folder of the repository.
#[derive(Debug)]
pub struct Catalogue {
    /// The folder they come from, `runs` or `schemes`.
    pub folder: &'static str,
    /// What a file of it is, for messages: `scene`, `scheme preset`.
    pub what: &'static str,
    pub files: &'static [BuiltIn],
}

/// The files `NAME.toml` of `folder` listed by name, embedded.
macro_rules! catalogue {
    ($folder:literal, $what:literal: $($name:literal)*) => {
        Catalogue {
            folder: $folder,
            what: $what,
            files: &[$(BuiltIn {
                name: $name,
                text: include_str!(concat!("../", $folder, "/", $name, ".toml")),
            },)*],
        }
    };
}

/// Every scene of `runs/`.
pub const SCENES: Catalogue = catalogue!("runs", "scene":
    "double-mach" "explosion" "explosion-hybrid" "lax" "lax-liu-12" "lax-liu-3"
    "lax-liu-3-regions" "quirk" "seed" "seed-both-orders" "seed-hybrid" "sod"
    "sod-custom" "sod-diagonal" "sod-x" "sod-y" "toro1" "toro1-sonic" "toro2" "toro3"
    "toro3-superbee" "toro4" "toro5" "vortex");

/// Every scheme preset of `schemes/`.
pub const PRESETS: Catalogue = catalogue!("schemes", "scheme preset":
    "all" "godunov" "godunov-o2" "kaniel" "kaniel-o2" "maxwell" "maxwell-o2"
    "sanders-prendergast" "sanders-prendergast-o2");

impl Catalogue {
    pub fn names(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.files.iter().map(|f| f.name)
    }

    /// The built-in named `name`; else an error at `what` (the flag or key
    /// that gave it) listing the names, with the nearest one.
    pub fn find(&self, what: impl Into<String>, name: &str) -> Result<&'static BuiltIn> {
        let files: &'static [BuiltIn] = self.files;
        files.iter().find(|f| f.name == name).ok_or_else(|| {
            let names: Vec<&str> = self.names().collect();
            let text = format!(
                "neither a file nor a built-in {} ({})",
                self.what,
                names.join(", ")
            );
            KfvsError::invalid(what, name, with_hint(text, name, names))
        })
    }
}

/// `kfvs scenes`: one line per built-in scene (name, dimension and its
/// `description`), then the preset names.
pub fn list() -> Result<String> {
    let width = SCENES.names().map(str::len).max().unwrap_or(0);
    let mut text = String::new();
    for scene in SCENES.files {
        let layer: Layer = toml::from_str(scene.text).map_err(|e| {
            KfvsError::invalid("built-in scene", scene.name, e.message().to_string())
        })?;
        let description = layer.description.unwrap_or_default();
        let dim = layer.dim.unwrap_or(1);
        text += &format!("{:<width$}  {dim}D  {description}\n", scene.name);
    }
    let presets: Vec<&str> = PRESETS.names().collect();
    text += &format!(
        "scheme presets (scheme = NAME or --scheme NAME): {}\nrun one with kfvs run NAME (a file of that name, if there is one, comes first)\n",
        presets.join(", ")
    );
    Ok(text)
}
