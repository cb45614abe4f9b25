//! Typed errors. Every error that comes from bad input names the file (and the line where
//! there is one) so the command line can print it as one readable line and exit with status 2.

use std::path::{Path, PathBuf};

use crate::files::printable;

pub type Result<T, E = Error> = std::result::Result<T, E>;

#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The user's input (a model, a seam file, a project) is wrong. Exit status 2.
    #[error("{}: {}", location(path, *line, *column), printable(message))]
    Input {
        path: PathBuf,
        line: Option<usize>,
        column: Option<usize>,
        message: String,
    },
    /// A command-line value is wrong (a negative size, say). Exit status 2.
    #[error("{}", printable(.0))]
    Usage(String),
    /// Reading or writing a file failed.
    #[error("{}: {source}", printable(&path.display().to_string()))]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
}

fn location(path: &Path, line: Option<usize>, column: Option<usize>) -> String {
    let path = printable(&path.display().to_string()).into_owned();
    match (line, column) {
        (Some(l), Some(c)) => format!("{path}:{l}:{c}"),
        (Some(l), None) => format!("{path}:{l}"),
        _ => path,
    }
}

impl Error {
    /// A RON file that does not parse: bad input at RON's line and column, the message made by
    /// `describe` from RON's own (e.g. "damaged project file: …").
    pub fn ron(
        path: impl Into<PathBuf>,
        e: &ron::error::SpannedError,
        describe: impl FnOnce(&ron::Error) -> String,
    ) -> Self {
        Error::Input {
            path: path.into(),
            line: Some(e.span.start.line),
            column: Some(e.span.start.col),
            message: describe(&e.code),
        }
    }

    /// A bad-input error about a whole file.
    pub fn input(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        Error::Input {
            path: path.into(),
            line: None,
            column: None,
            message: message.into(),
        }
    }

    /// A bad-input error at a line (1-based) of a file.
    pub fn input_at(path: impl Into<PathBuf>, line: usize, message: impl Into<String>) -> Self {
        Error::Input {
            path: path.into(),
            line: Some(line),
            column: None,
            message: message.into(),
        }
    }

    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }

    /// The process exit status for this error: 2 for bad input, 1 for everything else.
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::Input { .. } | Error::Usage(_) => 2,
            Error::Io { source, .. } if source.kind() == std::io::ErrorKind::NotFound => 2,
            Error::Io { .. } => 1,
        }
    }
}

/// Something the user should know that does not stop the run: a capped branch, a closed patch,
/// a missing texture. Kept in the project and shown by the front end.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Warning {
    /// The patch it is about, if any.
    pub patch: Option<String>,
    /// The round (working order, 1-based) it is about, if any.
    pub round: Option<u32>,
    pub message: String,
}

impl Warning {
    pub fn new(message: impl Into<String>) -> Self {
        Warning {
            patch: None,
            round: None,
            message: message.into(),
        }
    }

    pub fn patch(patch: impl Into<String>, message: impl Into<String>) -> Self {
        Warning {
            patch: Some(patch.into()),
            round: None,
            message: message.into(),
        }
    }
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match (&self.patch, self.round) {
            (Some(p), Some(r)) => write!(f, "{p}, round {r}: {}", self.message),
            (Some(p), None) => write!(f, "{p}: {}", self.message),
            _ => f.write_str(&self.message),
        }
    }
}
