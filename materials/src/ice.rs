//! The ice model file (`models/ice/tippmann.toml`): values and tables of the
//! Tippmann model, read with serde and validated.

use crate::error::MaterialError;
use serde::{Deserialize, Serialize};

/// The default model file, compiled in.
pub const DEFAULT_ICE_TOML: &str = include_str!("../../models/ice/tippmann.toml");

/// Hardening table: equivalent plastic strain -> multiplier of `sigma0`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Hardening {
    /// Equivalent plastic strain (-), strictly increasing, first >= 0.
    pub eps_pl: Vec<f64>,
    /// Multiplier of `sigma0` (-), positive.
    pub factor: Vec<f64>,
}

/// Strain-rate table: equivalent plastic strain rate -> `R`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RateTable {
    /// Equivalent plastic strain rate (1/s), positive, strictly increasing.
    pub rate_per_s: Vec<f64>,
    /// Rate factor `R` (-), positive.
    pub factor: Vec<f64>,
}

/// Parameters of the Tippmann ice model (data.md section 1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IceModel {
    /// Young's modulus (Pa).
    #[serde(rename = "E")]
    pub e: f64,
    /// Poisson's ratio (-).
    pub nu: f64,
    /// Density (kg/m^3).
    pub rho: f64,
    /// Quasi-static yield strength `sigma0` (Pa).
    pub sigma0: f64,
    /// Tensile failure pressure (Pa): failure when `-p >= p_max`.
    pub p_max: f64,
    /// Scale `s` of the rate effect: `R_eff = 1 + s (R - 1)`; 1 = the table,
    /// 0 = rate independent.
    #[serde(default = "one")]
    pub rate_factor_scale: f64,
    /// Tensile failure switch.
    #[serde(default = "yes")]
    pub failure: bool,
    /// Plasticity switch (off: linear elastic).
    #[serde(default = "yes")]
    pub plasticity: bool,
    /// Hardening table.
    pub hardening: Hardening,
    /// Rate table.
    pub rate: RateTable,
}

fn one() -> f64 {
    1.0
}
fn yes() -> bool {
    true
}

impl Default for IceModel {
    fn default() -> Self {
        IceModel::from_toml(DEFAULT_ICE_TOML).expect("built-in ice model file is valid")
    }
}

impl IceModel {
    /// Parse and validate a model file.
    pub fn from_toml(text: &str) -> Result<Self, MaterialError> {
        let m: IceModel =
            toml::from_str(text).map_err(|e| MaterialError::Io(format!("ice model file: {e}")))?;
        m.validate()?;
        Ok(m)
    }

    /// Read and validate a model file from disk.
    pub fn from_file(path: &std::path::Path) -> Result<Self, MaterialError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| MaterialError::Io(format!("{}: {e}", path.display())))?;
        Self::from_toml(&text)
    }

    /// Bulk modulus `K = E / (3 (1 - 2 nu))` (reference eq. 1).
    pub fn bulk_modulus(&self) -> f64 {
        self.e / (3.0 * (1.0 - 2.0 * self.nu))
    }

    /// Shear modulus `G = E / (2 (1 + nu))` (reference eq. 2).
    pub fn shear_modulus(&self) -> f64 {
        self.e / (2.0 * (1.0 + self.nu))
    }

    /// Check every value; the error names the field and what is allowed.
    pub fn validate(&self) -> Result<(), MaterialError> {
        let pos = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(MaterialError::invalid(name, v, "must be finite and > 0"))
            }
        };
        pos("ice.E", self.e)?;
        pos("ice.rho", self.rho)?;
        pos("ice.sigma0", self.sigma0)?;
        pos("ice.p_max", self.p_max)?;
        if !(self.nu > -1.0 && self.nu < 0.5) {
            return Err(MaterialError::invalid(
                "ice.nu",
                self.nu,
                "must be in (-1, 0.5)",
            ));
        }
        if !(self.rate_factor_scale.is_finite() && self.rate_factor_scale >= 0.0) {
            return Err(MaterialError::invalid(
                "ice.rate_factor_scale",
                self.rate_factor_scale,
                "must be finite and >= 0",
            ));
        }
        let h = &self.hardening;
        table(
            "ice.hardening.eps_pl",
            &h.eps_pl,
            "ice.hardening.factor",
            &h.factor,
            0.0,
        )?;
        let r = &self.rate;
        table(
            "ice.rate.rate_per_s",
            &r.rate_per_s,
            "ice.rate.factor",
            &r.factor,
            f64::MIN_POSITIVE,
        )?;
        if r.factor.windows(2).any(|w| w[1] < w[0]) {
            return Err(MaterialError::invalid(
                "ice.rate.factor",
                format!("{:?}", r.factor),
                "must be non-decreasing in rate (the return mapping needs a monotone yield)",
            ));
        }
        if h.factor.windows(2).any(|w| w[1] < w[0]) {
            return Err(MaterialError::invalid(
                "ice.hardening.factor",
                format!("{:?}", h.factor),
                "must be non-decreasing (softening is not supported)",
            ));
        }
        Ok(())
    }
}

fn table(xn: &str, x: &[f64], yn: &str, y: &[f64], xmin: f64) -> Result<(), MaterialError> {
    if x.is_empty() {
        return Err(MaterialError::invalid(xn, "[]", "needs at least one row"));
    }
    if x.len() != y.len() {
        return Err(MaterialError::invalid(
            yn,
            format!("{} values", y.len()),
            &format!("must have as many values as {xn} ({})", x.len()),
        ));
    }
    if x.iter().any(|v| !v.is_finite() || *v < xmin) {
        return Err(MaterialError::invalid(
            xn,
            format!("{x:?}"),
            &format!("values must be finite and >= {xmin:e}"),
        ));
    }
    if x.windows(2).any(|w| w[1] <= w[0]) {
        return Err(MaterialError::invalid(
            xn,
            format!("{x:?}"),
            "must be strictly increasing",
        ));
    }
    if y.iter().any(|v| !v.is_finite() || *v <= 0.0) {
        return Err(MaterialError::invalid(
            yn,
            format!("{y:?}"),
            "values must be finite and > 0",
        ));
    }
    Ok(())
}
