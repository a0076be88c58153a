//! `fe`: the explicit finite elements of the hail co-simulation, in one
//! place for every FE model of the project: the pressure bar
//! (`sensor-fmu`), the composite plate and the FE hailstone of the
//! solid-phase check.
//!
//! - [`hex8`]: the 8-node hexahedron with one-point (uniform-strain)
//!   integration and Flanagan-Belytschko (1981) hourglass control, the
//!   analogue of Abaqus C3D8R;
//! - [`hourglass`]: the physical (incompatible-mode) hourglass stiffness
//!   for flat or anisotropic elements (plies), an alternative to FB's;
//! - [`material`]: the small-strain [`material::Material`] trait (with a
//!   per-element history state) and isotropic linear elasticity;
//! - [`mesh`]: the [`mesh::Mesh`] type, a structured block generator,
//!   Abaqus `.inp` / Gmsh `.msh` readers;
//! - [`surface`]: planar faces of a mesh (contact surfaces, boundaries);
//! - [`solver`]: [`solver::ExplicitSolid`], lumped masses, constraints and
//!   dashpots per degree of freedom, explicit central differences with the
//!   stable step, deterministic parallel element loop, energies, state.
//! - [`ul`]: the same hexahedron in the current configuration
//!   (updated Lagrangian, large deformation): FB81 uniform gradient of the
//!   current coordinates, the rate-form [`materials::ConstitutiveModel`]
//!   (the Tippmann ice the SPH uses), rate-form hourglass stiffness, bulk
//!   viscosity;
//! - [`cohesive`]: zero-thickness 8-node interface elements with the
//!   bilinear mixed-mode law of Camanho & Davila (2002) and the
//!   Benzeggagh-Kenane criterion (delamination);
//! - [`ball`]: a body-fitted hexahedral ball (cube-sphere O-grid);
//! - [`impact`]: [`impact::UlSolid`], the updated-Lagrangian explicit solid
//!   on the rigid wall `z = 0` (kinematic or penalty contact, the wall
//!   reaction recorded), and [`impact::run_impact`], the hailstone on the
//!   wall with its force, failed volume fraction and first failure.
//!
//! Tensors are [`Sym`] (`[xx, yy, zz, xy, yz, zx]`, tensor shear
//! components), the order of the `materials` crate, so finite-strain
//! constitutive models (the ice) and the elements share one convention.

pub mod ball;
pub mod cohesive;
pub mod error;
pub mod hex8;
pub mod hourglass;
pub mod impact;
pub mod lanes;
pub mod material;
pub mod mesh;
pub mod solver;
pub mod surface;
pub mod ul;

pub use error::{FeError, Result};
pub use material::{LinearElastic, Material};
pub use materials::Sym;
pub use mesh::{Layers, Mesh};
pub use solver::{Energies, ExplicitSolid, SolidParams, SolidState};
pub use surface::{plane_face, Face};
