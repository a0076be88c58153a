//! Errors of the plate library.

use thiserror::Error;

/// What can go wrong building or running a plate.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PlateError {
    /// A parameter outside its allowed range.
    #[error("{name} = {value}: allowed {allowed}")]
    OutOfRange {
        name: String,
        value: String,
        allowed: String,
    },
    /// A stacking sequence that cannot be parsed.
    #[error("plate.layup_deg = \"{text}\": {message}")]
    Layup { text: String, message: String },
    /// A model file that cannot be read or parsed.
    #[error("{0}")]
    Input(String),
    /// An analytic solution asked of a laminate it does not apply to.
    #[error("{0}")]
    NotApplicable(String),
}

impl PlateError {
    pub(crate) fn range(name: &str, value: impl std::fmt::Display, allowed: &str) -> Self {
        PlateError::OutOfRange {
            name: name.to_string(),
            value: value.to_string(),
            allowed: allowed.to_string(),
        }
    }
}

/// Result alias of the crate.
pub type Result<T> = std::result::Result<T, PlateError>;

/// `value` finite and inside `(lo, hi)` (open bounds), else an error naming `name`.
pub(crate) fn check_open(name: &str, value: f64, lo: f64, hi: f64, unit: &str) -> Result<()> {
    if value.is_finite() && value > lo && value < hi {
        Ok(())
    } else {
        Err(PlateError::range(
            name,
            value,
            &format!("({lo:e}, {hi:e}) {unit}"),
        ))
    }
}
