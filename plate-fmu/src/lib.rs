//! `plate-fmu`: a flat rectangular composite laminate, the first target of
//! the hail co-simulation that is not the pressure bar (issue 12).
//!
//! - [`ply`]: the unidirectional ply material (model files under
//!   `models/plate/`), its 3-D orthotropic stiffness and the rotation to the
//!   ply angle;
//! - [`layup`]: the stacking sequence `plate.layup_deg`;
//! - [`clt`]: classical laminate theory (A, B, D) and the Navier solutions
//!   (static centre deflection, natural frequency) the FE model is checked
//!   against;
//! - [`hashin`]: the intralaminar damage model, Hashin (1980) criteria per
//!   mode with energy-regularised linear softening (crack band, Bazant & Oh
//!   1983; Lapczyk & Hurtado 2007);
//! - [`element`], [`plate`]: the plate in explicit FE on the shared `fe`
//!   crate (the bar's element, mass and integration code);
//! - [`delamination`]: the quadratic interlaminar-stress onset criterion
//!   at each ply interface (Brewer & Lagace 1988).

pub mod clt;
pub mod delamination;
pub mod element;
pub mod error;
pub mod hashin;
pub mod layup;
pub mod plate;
pub mod ply;

pub use clt::Abd;
pub use error::{PlateError, Result};
pub use hashin::{HashinPly, Mode, PlyState};
pub use layup::Layup;
pub use element::PlyElement;
pub use plate::{Edges, Plate, PlateParams, PlateState};
pub use ply::{PlyMaterial, Rotation};
