//! Boundaries of the bar: the impact face (the contact surface of
//! docs/interface.md) and the far end (free, fixed, or non-reflecting).

use serde::{Deserialize, Serialize};

use crate::error::{BarError, Result};
use crate::mesh::Mesh;
use fe::surface::plane_face;
pub use fe::surface::Face;

/// Condition at the far end `z = -L`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FarEnd {
    /// Traction free: a compressive pulse reflects as tension.
    Free,
    /// All displacements zero: a compressive pulse reflects as compression.
    Fixed,
    /// Axial dashpot `c_I = rho c0 a_I` on every end node (`a_I` its
    /// tributary area, so `sum c_I = rho c0 A`): the impedance of a
    /// semi-infinite bar, which absorbs a long-wavelength pulse (1D bar
    /// theory; lateral motion is left free so the Poisson expansion of the
    /// incoming wave is not resisted).
    #[default]
    NonReflecting,
}

impl FarEnd {
    /// FMI integer code: 0 free, 1 fixed, 2 non-reflecting.
    pub fn code(self) -> i32 {
        match self {
            FarEnd::Free => 0,
            FarEnd::Fixed => 1,
            FarEnd::NonReflecting => 2,
        }
    }
    /// From the FMI integer code.
    pub fn from_code(c: i32) -> Result<Self> {
        match c {
            0 => Ok(FarEnd::Free),
            1 => Ok(FarEnd::Fixed),
            2 => Ok(FarEnd::NonReflecting),
            _ => Err(BarError::range(
                "bar.far_end",
                c,
                "0 (free), 1 (fixed), 2 (non-reflecting)",
            )),
        }
    }
}

/// The end face at the top (`z = 0`, the impact face, `top = true`) or
/// at the far end (`z = -L`) of the bar.
pub fn end_face(mesh: &Mesh, top: bool) -> Result<Face> {
    Ok(plane_face(mesh, top)?)
}
