//! Energy bookkeeping of the bar: the shared solid's energies
//! (kinetic, strain, hourglass, external work, far-end dashpot loss as
//! `boundary_loss`; `dissipated` is zero for the elastic bar).

pub use fe::Energies;
