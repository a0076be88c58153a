//! The one error type of the `hail` library.
//!
//! Every fallible function of the library returns [`Error`]. Its
//! [`Error::kind`] tells the CLI which exit code to use: input errors
//! (scenario, `--set`, FMU files, system description: anything that is wrong
//! before the first step) exit with 2, a run that fails while stepping exits
//! with 1.

use std::path::PathBuf;

/// What went wrong, coarse enough to pick an exit code.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// The user's input is wrong (scenario file, override, FMU, SSD): exit code 2.
    Input,
    /// The simulation failed while running (an FMU returned an error from
    /// `doStep`, instability, ...): exit code 1.
    Run,
    /// Writing outputs or another I/O problem on the output side: exit code 1.
    Output,
}

impl ErrorKind {
    /// The process exit code for this kind of error.
    pub fn exit_code(self) -> i32 {
        match self {
            ErrorKind::Input => 2,
            ErrorKind::Run | ErrorKind::Output => 1,
        }
    }
}

/// The error type of the library.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A scenario file or a `--set` override is invalid. `origin` is
    /// `FILE:LINE` or `--set a.b`.
    #[error("{origin}: {field}: {message}")]
    Scenario {
        origin: String,
        field: String,
        message: String,
    },
    /// An FMU file cannot be used (bad zip, bad XML, missing binary or
    /// symbol, wrong FMI version, unknown variable, ...).
    #[error("FMU {path}: {message}")]
    Fmu { path: PathBuf, message: String },
    /// A system structure description (SSD) is malformed or inconsistent.
    #[error("system description{}: {message}", origin.as_ref().map(|p| format!(" {}", p.display())).unwrap_or_default())]
    Ssp {
        origin: Option<PathBuf>,
        message: String,
    },
    /// An FMI call returned a status other than OK/Warning.
    #[error("{instance}: {call} returned {status}{}", fmt_log(log))]
    FmiCall {
        instance: String,
        call: String,
        status: String,
        /// Messages the FMU sent through the logger callback (newest last).
        log: Vec<String>,
        /// `true` when this happened before the first `doStep` (input error).
        before_stepping: bool,
    },
    /// The run failed: instability or a physical quantity out of bounds.
    #[error("run failed at t = {time_s:.6e} s in {unit}: {message}")]
    RunFailed {
        time_s: f64,
        unit: String,
        message: String,
    },
    /// Packaging FMUs failed (unit library not found, ...).
    #[error("fmu build: {0}")]
    Package(String),
    /// An I/O error with the path it concerns. The message includes the
    /// I/O error's (`summary.json` records it), so it is not also given as
    /// the error's source (a CLI printing the chain would say it twice).
    #[error("{}: {error}", path.display())]
    Io {
        path: PathBuf,
        error: std::io::Error,
    },
}

fn fmt_log(log: &[String]) -> String {
    if log.is_empty() {
        String::new()
    } else {
        let tail: Vec<&str> = log.iter().rev().take(5).rev().map(|s| s.as_str()).collect();
        format!("; FMU log: {}", tail.join(" | "))
    }
}

impl Error {
    /// The kind of the error (which exit code the CLI uses).
    pub fn kind(&self) -> ErrorKind {
        match self {
            Error::Scenario { .. } | Error::Fmu { .. } | Error::Ssp { .. } | Error::Package(_) => {
                ErrorKind::Input
            }
            Error::FmiCall {
                before_stepping, ..
            } => {
                if *before_stepping {
                    ErrorKind::Input
                } else {
                    ErrorKind::Run
                }
            }
            Error::RunFailed { .. } => ErrorKind::Run,
            Error::Io { .. } => ErrorKind::Output,
        }
    }

    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            error: source,
        }
    }

    pub(crate) fn fmu(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        Error::Fmu {
            path: path.into(),
            message: message.into(),
        }
    }

    pub(crate) fn ssp(message: impl Into<String>) -> Self {
        Error::Ssp {
            origin: None,
            message: message.into(),
        }
    }
}

/// Result with the library's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;
