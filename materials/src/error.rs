//! Errors of the material library.

/// A model file that cannot be read or holds a value outside its range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MaterialError {
    /// A parameter or table value outside its allowed range.
    #[error("invalid {field} = {value}: {allowed}")]
    Invalid {
        field: String,
        value: String,
        allowed: String,
    },
    /// Reading or parsing a model file.
    #[error("{0}")]
    Io(String),
}

impl MaterialError {
    pub(crate) fn invalid(field: &str, value: impl std::fmt::Display, allowed: &str) -> Self {
        MaterialError::Invalid {
            field: field.to_string(),
            value: value.to_string(),
            allowed: allowed.to_string(),
        }
    }
}
