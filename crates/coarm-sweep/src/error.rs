//! Why a sweep cannot start or go on (exit code 2 of `coarm sweep`).

use std::path::PathBuf;

/// A problem with the sweep's arguments or files, found before any row is evaluated or
/// when the output cannot be written. Problems of single rows are never errors: they
/// are that row's verdict.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// A `--vary KEY=SPEC` argument that cannot be read.
    #[error("--vary {arg}: expected {expected}, found {found}")]
    Vary {
        /// The argument as given.
        arg: String,
        /// What it should look like.
        expected: String,
        /// What it holds instead.
        found: String,
    },
    /// Another option with a value it cannot take, or options that do not go together.
    #[error("{option}: expected {expected}, found {found}")]
    Option {
        /// The option, e.g. `--samples`.
        option: &'static str,
        /// What it should hold.
        expected: String,
        /// What it holds.
        found: String,
    },
    /// The scene file cannot be read or is not TOML.
    #[error("{path}: {message}")]
    Scene {
        /// The scene file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// An output or input file of rows that is not what it must be.
    #[error("{path}: {message}")]
    Rows {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// Reading or writing a file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
}

impl SweepError {
    /// A bad file of rows.
    pub(crate) fn rows(path: &std::path::Path, message: impl Into<String>) -> Self {
        SweepError::Rows {
            path: path.to_path_buf(),
            message: message.into(),
        }
    }

    /// A failed read or write.
    pub(crate) fn io(path: &std::path::Path) -> impl FnOnce(std::io::Error) -> Self + '_ {
        move |source| SweepError::Io {
            path: path.to_path_buf(),
            source,
        }
    }
}
