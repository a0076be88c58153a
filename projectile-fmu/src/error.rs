//! Errors of the SPH library.

/// What can go wrong building or running a simulation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SphError {
    /// A parameter or model-file value outside its allowed range.
    #[error("invalid {field} = {value}: {allowed}")]
    Invalid {
        field: String,
        value: String,
        allowed: String,
    },
    /// The run went unstable: the first offending particle and quantity.
    #[error("unstable at t = {time:.6e} s (step {step}): {}{quantity} = {value:e}: {reason}", particle_label(.particle))]
    Unstable {
        time: f64,
        step: u64,
        /// Particle index, or `usize::MAX` for a global quantity (energy).
        particle: usize,
        quantity: String,
        value: f64,
        reason: String,
    },
    /// File output or model-file parsing.
    #[error("{0}")]
    Io(String),
}

fn particle_label(p: &usize) -> String {
    if *p == usize::MAX {
        String::new()
    } else {
        format!("particle {p}, ")
    }
}

impl SphError {
    pub(crate) fn invalid(field: &str, value: impl std::fmt::Display, allowed: &str) -> Self {
        SphError::Invalid {
            field: field.to_string(),
            value: value.to_string(),
            allowed: allowed.to_string(),
        }
    }
}

impl From<materials::MaterialError> for SphError {
    fn from(e: materials::MaterialError) -> Self {
        match e {
            materials::MaterialError::Invalid {
                field,
                value,
                allowed,
            } => SphError::Invalid {
                field,
                value,
                allowed,
            },
            materials::MaterialError::Io(m) => SphError::Io(m),
        }
    }
}
