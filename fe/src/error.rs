//! Errors of the FE library.

use thiserror::Error;

/// What can go wrong building or running an FE model.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FeError {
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
}

impl FeError {
    /// An [`FeError::OutOfRange`] naming the field, its value and what is allowed.
    pub fn range(name: &str, value: impl std::fmt::Display, allowed: &str) -> Self {
        FeError::OutOfRange {
            name: name.to_string(),
            value: value.to_string(),
            allowed: allowed.to_string(),
        }
    }
}

/// Result alias of the crate.
pub type Result<T> = std::result::Result<T, FeError>;
