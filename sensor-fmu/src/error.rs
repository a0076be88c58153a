//! Errors of the bar library.

use thiserror::Error;

/// What can go wrong building or running a bar.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum BarError {
    /// A parameter outside its allowed range.
    #[error("{name} = {value}: allowed {allowed}")]
    OutOfRange {
        name: String,
        value: String,
        allowed: String,
    },
    /// A mesh that cannot be used (bad file, inverted or degenerate element, ...).
    #[error("mesh: {0}")]
    Mesh(String),
    /// The explicit integration became unstable or an element inverted.
    #[error("unstable at t = {time:.6e} s: {message}")]
    Unstable { time: f64, message: String },
    /// An input of the wrong length or with non-finite values.
    #[error("input: {0}")]
    Input(String),
    /// A state that does not belong to this bar.
    #[error("state: {0}")]
    State(String),
}

impl BarError {
    pub(crate) fn range(name: &str, value: impl std::fmt::Display, allowed: &str) -> Self {
        BarError::OutOfRange {
            name: name.to_string(),
            value: value.to_string(),
            allowed: allowed.to_string(),
        }
    }
}

impl From<fe::FeError> for BarError {
    fn from(e: fe::FeError) -> Self {
        match e {
            fe::FeError::OutOfRange {
                name,
                value,
                allowed,
            } => BarError::OutOfRange {
                name,
                value,
                allowed,
            },
            fe::FeError::Mesh(m) => BarError::Mesh(m),
            fe::FeError::Unstable { time, message } => BarError::Unstable { time, message },
            fe::FeError::Input(m) => BarError::Input(m),
        }
    }
}

/// Result alias of the crate.
pub type Result<T> = std::result::Result<T, BarError>;
