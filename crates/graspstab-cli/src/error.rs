//! What can go wrong in a command, and its exit code.

use std::fmt;

use graspstab_core::file::FileError;

/// A failed command.
#[derive(Debug)]
pub enum CliError {
    /// Invalid input: one or more grasp files (or parameter keys) that cannot be used.
    /// Exit code 1; each error is printed as `file:line:column: key: reason`.
    Input(Vec<FileError>),
    /// A command line that clap accepts but that makes no sense (e.g. `-` given twice).
    /// Exit code 2.
    Usage(String),
    /// Writing the results failed. Exit code 1 (0 for a closed pipe).
    Output(std::io::Error),
    /// Some inputs failed after the results (with their errors) were printed and each
    /// error shown; this summary closes the list. Exit code 1.
    Reported(String),
}

impl CliError {
    /// The process exit code of this error.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Input(_) | CliError::Output(_) | CliError::Reported(_) => 1,
            CliError::Usage(_) => 2,
        }
    }

    /// True when the reader of stdout went away (`graspstab sweep ... | head`).
    pub fn is_broken_pipe(&self) -> bool {
        matches!(self, CliError::Output(e) if e.kind() == std::io::ErrorKind::BrokenPipe)
    }
}

impl From<FileError> for CliError {
    fn from(e: FileError) -> Self {
        CliError::Input(vec![e])
    }
}

impl From<std::io::Error> for CliError {
    fn from(e: std::io::Error) -> Self {
        CliError::Output(e)
    }
}

impl From<csv::Error> for CliError {
    fn from(e: csv::Error) -> Self {
        match e.into_kind() {
            csv::ErrorKind::Io(io) => CliError::Output(io),
            other => CliError::Output(std::io::Error::other(format!("{other:?}"))),
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Input(errors) => {
                for (i, e) in errors.iter().enumerate() {
                    if i > 0 {
                        writeln!(f)?;
                    }
                    write!(f, "{e}")?;
                }
                Ok(())
            }
            CliError::Usage(msg) => {
                write!(f, "error: {msg}\n\nFor more information, try '--help'.")
            }
            CliError::Output(e) => write!(f, "error: cannot write the output: {e}"),
            CliError::Reported(msg) => write!(f, "error: {msg}"),
        }
    }
}

/// An error about the file `origin` as a whole (no position, no key).
pub fn file_error(origin: &str, key: &str, reason: impl Into<String>) -> FileError {
    FileError {
        file: origin.to_owned(),
        line: None,
        column: None,
        key: key.to_owned(),
        reason: reason.into(),
    }
}
