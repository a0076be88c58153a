//! `fe`: shared explicit finite elements (temporary lib.rs of the fe-ice
//! branch; replaced by the lead's when the fe crate lands).

pub mod ball;
pub mod impact;
pub mod ul;
