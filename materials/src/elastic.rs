//! Linear (hypo)elastic solid, for verification: `p = K ln(rho/rho0)`,
//! Jaumann rate of `S = 2G eps_dev`.

use crate::constitutive::{pressure, ConstitutiveModel, MatState};
use crate::tensor::jaumann_trial;
use serde::{Deserialize, Serialize};

/// Isotropic linear elastic material.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Elastic {
    pub k: f64,
    pub g: f64,
    pub rho0: f64,
}

impl Elastic {
    /// From Young's modulus, Poisson's ratio and density.
    pub fn new(e: f64, nu: f64, rho0: f64) -> Self {
        Elastic {
            k: e / (3.0 * (1.0 - 2.0 * nu)),
            g: e / (2.0 * (1.0 + nu)),
            rho0,
        }
    }
}

impl ConstitutiveModel for Elastic {
    fn rho0(&self) -> f64 {
        self.rho0
    }
    fn bulk_modulus(&self) -> f64 {
        self.k
    }
    fn shear_modulus(&self) -> f64 {
        self.g
    }
    fn update(&self, rho: f64, l: &[f64; 9], dt: f64, st: &mut MatState) -> f64 {
        st.p = pressure(self.k, self.rho0, rho);
        st.s = jaumann_trial(self.g, &st.s, l, dt);
        0.0
    }
}
