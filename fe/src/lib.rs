//! `fe`: the explicit finite elements of the hail co-simulation, in one
//! place for every FE model of the project: the pressure bar
//! (`sensor-fmu`), the composite plate and the FE hailstone of the
//! solid-phase check.
//!
//! - [`hex8`]: the 8-node hexahedron with one-point (uniform-strain)
//!   integration and Flanagan-Belytschko (1981) hourglass control, the
//!   analogue of Abaqus C3D8R;
//! - [`material`]: the small-strain [`material::Material`] trait (with a
//!   per-element history state) and isotropic linear elasticity;
//! - [`mesh`]: the [`mesh::Mesh`] type, a structured block generator,
//!   Abaqus `.inp` / Gmsh `.msh` readers;
//! - [`surface`]: planar faces of a mesh (contact surfaces, boundaries);
//! - [`solver`]: [`solver::ExplicitSolid`], lumped masses, constraints and
//!   dashpots per degree of freedom, explicit central differences with the
//!   stable step, deterministic parallel element loop, energies, state.
//!
//! Tensors are [`Sym`] (`[xx, yy, zz, xy, yz, zx]`, tensor shear
//! components), the order of the `materials` crate, so finite-strain
//! constitutive models (the ice) and the elements share one convention.

pub mod error;
pub mod hex8;
pub mod material;
pub mod mesh;
pub mod solver;
pub mod surface;

pub use error::{FeError, Result};
pub use material::{LinearElastic, Material};
pub use materials::Sym;
pub use mesh::{Layers, Mesh};
pub use solver::{Energies, ExplicitSolid, SolidParams, SolidState};
pub use surface::{plane_face, Face};
