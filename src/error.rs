//! The library's errors: structured, carrying the values they are about.
//! The library never prints or exits; the binary maps these to messages and
//! exit codes ([`KfvsError::exit_code`]).

use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum KfvsError {
    /// A value given by the user (flag, scene key or case) that is not valid.
    #[error("{what} = {value} is not valid: {valid}")]
    Invalid {
        what: String,
        value: String,
        valid: String,
    },

    /// A configuration file that cannot be read or parsed.
    #[error("{path}{}: {msg}", line.map(|l| format!(":{l}")).unwrap_or_default())]
    Config {
        path: PathBuf,
        line: Option<usize>,
        msg: String,
    },

    /// A file or folder that cannot be written or read.
    #[error("cannot {action} {path}: {source}")]
    Io {
        action: &'static str,
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },

    #[error(transparent)]
    Plot(#[from] crate::plot::PlotError),

    /// A run reached a non-physical state; the outputs of its last good step
    /// were written.
    #[error("{0}")]
    RunFailed(String),

    /// A run stopped by a signal (number `signal`) after writing its checkpoint.
    #[error("{message}")]
    Interrupted { signal: i32, message: String },
}

impl KfvsError {
    pub fn invalid(
        what: impl Into<String>,
        value: impl ToString,
        valid: impl Into<String>,
    ) -> Self {
        Self::Invalid {
            what: what.into(),
            value: value.to_string(),
            valid: valid.into(),
        }
    }

    pub fn io(action: &'static str, path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Self::Io {
            action,
            path: path.into(),
            source,
        }
    }

    /// Exit code of the command line: 2 for bad input (values, files, an
    /// output folder that cannot be written), 3 for a run that failed, 128 +
    /// the signal's number for a run stopped by a signal (130: SIGINT, 143:
    /// SIGTERM).
    pub fn exit_code(&self) -> i32 {
        match self {
            KfvsError::RunFailed(_) => 3,
            KfvsError::Interrupted { signal, .. } => 128 + signal,
            KfvsError::Plot(_) => 1,
            _ => 2,
        }
    }
}

pub type Result<T> = std::result::Result<T, KfvsError>;

/// The name among `names` nearest to `value`, for a "did you mean" hint: the
/// highest Jaro–Winkler similarity (case-insensitive, `_` read as `-`) if it
/// is at least 0.8, clap's own threshold for its suggestions (clap_builder's
/// `did_you_mean`). None when no name is that close or `value` is a name.
pub fn nearest<'a>(value: &str, names: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let value = value.to_ascii_lowercase().replace('_', "-");
    names
        .into_iter()
        .map(|name| (strsim::jaro_winkler(&value, name), name))
        .filter(|&(similarity, name)| similarity >= 0.8 && name != value)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, name)| name)
}

/// `text` followed by "; did you mean NAME?" when [`nearest`] finds one.
pub fn with_hint<'a>(
    text: String,
    value: &str,
    names: impl IntoIterator<Item = &'a str>,
) -> String {
    match nearest(value, names) {
        Some(name) => format!("{text}; did you mean {name}?"),
        None => text,
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_nearest_name_is_offered_only_when_close() {
        let names = ["kaniel", "maxwell", "godunov", "hllc", "gks"];
        assert_eq!(super::nearest("kanel", names), Some("kaniel"));
        assert_eq!(super::nearest("Maxwel", names), Some("maxwell"));
        assert_eq!(super::nearest("roe", names), None);
        assert_eq!(super::nearest("kaniel", names), None);
        let cases = ["toro1", "toro1-sonic", "toro2"];
        assert_eq!(super::nearest("toro1_sonc", cases), Some("toro1-sonic"));
    }
}
