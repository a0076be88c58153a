//! Small-strain materials of the explicit FE solids. A [`Material`] maps
//! the small strain of an element to its Cauchy stress, with a history
//! state per element ([`Material::State`]: `()` for elasticity, damage
//! variables for a damaging ply). The linear elastic one is the reference
//! model's aluminium (reference document section 3.3, data.md section 2).
//! Finite-strain, rate-form models (the ice) live in the `materials` crate.

use serde::{Deserialize, Serialize};

use crate::error::{FeError, Result};
use crate::lanes::{Real, F4};
pub use materials::Sym;

/// A material law for the one-point element (small strain, total form).
/// Tensors are [`Sym`], `[xx, yy, zz, xy, yz, zx]` with tensor (not
/// engineering) shear components.
pub trait Material: Send + Sync {
    /// History of one element (damage variables, ...); `()` when there is none.
    type State: Copy
        + Default
        + Send
        + Sync
        + std::fmt::Debug
        + PartialEq
        + Serialize
        + serde::de::DeserializeOwned;
    /// Stress from the small strain tensor. A material with history updates
    /// `state` from the strain; the solver calls this once per step and
    /// element, and keeps the state between steps.
    fn stress(&self, strain: &Sym, state: &mut Self::State) -> Sym;
    /// Stress of four elements at once, lane `l` the strain of element `l`,
    /// for a material without history: the same IEEE operations as
    /// [`Material::stress`] in each lane, so that an element gets the same
    /// bits either way. `None` (the default) makes the element kernel call
    /// [`Material::stress`] element by element.
    fn stress4(&self, _strain: &[F4; 6]) -> Option<[F4; 6]> {
        None
    }
    /// Energy dissipated so far by the history (J/m^3), for the energy
    /// balance; zero for a material without history.
    fn dissipated(&self, _state: &Self::State) -> f64 {
        0.0
    }
    /// Weights `[w0, w1]` of the element's hourglass stiffness `w0 K0 + w1
    /// K1` in the current state (see `hex8::internal_forces_weighted`;
    /// only used when the solver has a second matrix set). Default: the
    /// undamaged matrix alone.
    fn hourglass_weights(&self, _state: &Self::State) -> [f64; 2] {
        [1.0, 0.0]
    }
    /// Book `w` (J/m^3) of energy released by the element's hourglass
    /// stiffness dropping into the history's dissipation. Default: nothing
    /// (a material without history never changes its weights).
    fn add_dissipated(&self, _state: &mut Self::State, _w: f64) {}
    /// Element erosion: called by the kernel before [`Material::stress`]
    /// with the element's volume ratio `det(I + grad u)`; returns true if
    /// the element is (now) eroded. An eroded element's material must
    /// return zero stress (booking the released strain energy in its
    /// dissipation) and zero hourglass weights; its volume ratio is no
    /// longer checked. Default: never.
    fn erode_at(&self, _state: &mut Self::State, _jacobian_ratio: f64) -> bool {
        false
    }
    /// Mass density (kg/m^3).
    fn density(&self) -> f64;
    /// Dilatational (P-wave) modulus `lambda + 2 G` (Pa), which sets the
    /// stable time step and scales the hourglass stiffness.
    fn p_wave_modulus(&self) -> f64;
    /// Young's modulus used by the strain-gauge reading `F = E A eps` (Pa).
    fn youngs_modulus(&self) -> f64;
    /// Dilatational wave speed `sqrt((lambda + 2G) / rho)` (m/s).
    fn dilatational_wave_speed(&self) -> f64 {
        (self.p_wave_modulus() / self.density()).sqrt()
    }
    /// One-dimensional bar wave speed `c0 = sqrt(E / rho)` (m/s).
    fn bar_wave_speed(&self) -> f64 {
        (self.youngs_modulus() / self.density()).sqrt()
    }
}

/// Isotropic linear elasticity, `sigma = lambda tr(eps) I + 2 G eps`.
#[allow(non_snake_case)]
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LinearElastic {
    /// Young's modulus (Pa). Default 70 GPa (aluminium, reference document 3.3).
    pub E_Pa: f64,
    /// Poisson's ratio (-). Default 0.33.
    pub nu: f64,
    /// Density (kg/m^3). Default 2700.
    pub rho_kgpm3: f64,
}

impl Default for LinearElastic {
    fn default() -> Self {
        Self::ALUMINIUM
    }
}

impl LinearElastic {
    /// The reference model's aluminium: E = 70,000 MPa, nu = 0.33, rho = 2700 kg/m^3.
    pub const ALUMINIUM: LinearElastic = LinearElastic {
        E_Pa: 70.0e9,
        nu: 0.33,
        rho_kgpm3: 2700.0,
    };

    /// Check the constants: E > 0, -1 < nu < 0.5, rho > 0, all finite.
    /// Errors name the field as `{prefix}.E_Pa` etc.
    pub fn validate(&self, prefix: &str) -> Result<()> {
        if !(self.E_Pa.is_finite() && self.E_Pa > 0.0) {
            return Err(FeError::range(
                &format!("{prefix}.E_Pa"),
                self.E_Pa,
                "> 0 Pa",
            ));
        }
        if !(self.nu > -1.0 && self.nu < 0.5) {
            return Err(FeError::range(
                &format!("{prefix}.nu"),
                self.nu,
                "(-1, 0.5)",
            ));
        }
        if !(self.rho_kgpm3.is_finite() && self.rho_kgpm3 > 0.0) {
            return Err(FeError::range(
                &format!("{prefix}.rho_kgpm3"),
                self.rho_kgpm3,
                "> 0 kg/m^3",
            ));
        }
        Ok(())
    }
    /// Bulk modulus `K = E / (3 (1 - 2 nu))` (reference document eq. 1).
    pub fn bulk_modulus(&self) -> f64 {
        self.E_Pa / (3.0 * (1.0 - 2.0 * self.nu))
    }
    /// Shear modulus `G = E / (2 (1 + nu))` (reference document eq. 2).
    pub fn shear_modulus(&self) -> f64 {
        self.E_Pa / (2.0 * (1.0 + self.nu))
    }
    /// First Lame constant `lambda = K - 2G/3 = E nu / ((1 + nu)(1 - 2 nu))`.
    pub fn lambda(&self) -> f64 {
        self.E_Pa * self.nu / ((1.0 + self.nu) * (1.0 - 2.0 * self.nu))
    }
}

/// [`LinearElastic`] with its Lame constants precomputed, for the element loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PreparedElastic {
    pub lambda: f64,
    pub two_g: f64,
    pub rho: f64,
    pub youngs: f64,
}

impl LinearElastic {
    /// The constants the element loop needs, computed once.
    pub fn prepare(&self) -> PreparedElastic {
        PreparedElastic {
            lambda: self.lambda(),
            two_g: 2.0 * self.shear_modulus(),
            rho: self.rho_kgpm3,
            youngs: self.E_Pa,
        }
    }
}

impl PreparedElastic {
    /// `sigma = lambda tr(eps) I + 2 G eps` in any [`Real`].
    #[inline(always)]
    fn hooke<T: Real>(&self, e: &[T; 6]) -> [T; 6] {
        let p = T::splat(self.lambda) * (e[0] + e[1] + e[2]);
        let g2 = T::splat(self.two_g);
        [
            p + g2 * e[0],
            p + g2 * e[1],
            p + g2 * e[2],
            g2 * e[3],
            g2 * e[4],
            g2 * e[5],
        ]
    }
}

impl Material for PreparedElastic {
    type State = ();
    #[inline(always)]
    fn stress(&self, e: &Sym, _: &mut ()) -> Sym {
        self.hooke(e)
    }
    #[inline(always)]
    fn stress4(&self, e: &[F4; 6]) -> Option<[F4; 6]> {
        Some(self.hooke(e))
    }
    fn density(&self) -> f64 {
        self.rho
    }
    fn p_wave_modulus(&self) -> f64 {
        self.lambda + self.two_g
    }
    fn youngs_modulus(&self) -> f64 {
        self.youngs
    }
}

impl Material for LinearElastic {
    type State = ();
    #[inline(always)]
    fn stress(&self, e: &Sym, _: &mut ()) -> Sym {
        let lam = self.lambda();
        let g2 = 2.0 * self.shear_modulus();
        let p = lam * (e[0] + e[1] + e[2]);
        [
            p + g2 * e[0],
            p + g2 * e[1],
            p + g2 * e[2],
            g2 * e[3],
            g2 * e[4],
            g2 * e[5],
        ]
    }
    fn density(&self) -> f64 {
        self.rho_kgpm3
    }
    fn p_wave_modulus(&self) -> f64 {
        self.lambda() + 2.0 * self.shear_modulus()
    }
    fn youngs_modulus(&self) -> f64 {
        self.E_Pa
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moduli_of_aluminium() {
        let m = LinearElastic::ALUMINIUM;
        let (k, g, l) = (m.bulk_modulus(), m.shear_modulus(), m.lambda());
        assert!((l - (k - 2.0 * g / 3.0)).abs() < 1e-6 * k);
        // uniaxial stress: E recovered from lambda, G
        let e = g * (3.0 * l + 2.0 * g) / (l + g);
        assert!((e - m.E_Pa).abs() < 1e-6 * m.E_Pa);
        assert!((m.bar_wave_speed() - 5091.75).abs() < 0.1);
    }
}
