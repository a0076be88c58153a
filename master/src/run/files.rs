//! The records a run writes besides its results: `parameters.json`
//! ([`RunRecord`]) and the JSON writer (temp file, then rename) of it and
//! of `summary.json`.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Serialize;

use crate::error::{Error, Result};
use crate::package;

/// What `hail run` set on each unit and how it coupled them
/// (`DIR/parameters.json`): enough to repeat the run with another master,
/// e.g. fmpy (tests/python/fmu_tools.py).
#[derive(Debug, Clone, Serialize)]
pub struct RunRecord {
    /// unit name -> FMU parameter name -> value
    pub parameters: BTreeMap<String, BTreeMap<String, serde_json::Value>>,
    pub coupling: CouplingRecord,
    pub run: RunTimeRecord,
}

#[derive(Debug, Clone, Serialize)]
pub struct CouplingRecord {
    pub algorithm: String,
    pub step_s: f64,
    /// unit name -> step multiple of the base step
    pub multiples: BTreeMap<String, u64>,
}

#[derive(Debug, Clone, Serialize)]
pub struct RunTimeRecord {
    pub end_time_s: f64,
}

/// Write a JSON file (temp file, then rename).
pub(super) fn write_json(path: &Path, value: &impl Serialize) -> Result<()> {
    let tmp = package::tmp_name(path);
    let mut text = serde_json::to_string_pretty(value).unwrap_or_default();
    text.push('\n');
    std::fs::write(&tmp, text).map_err(|e| Error::io(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| Error::io(path, e))
}
