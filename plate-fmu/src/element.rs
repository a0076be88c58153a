//! The ply as an [`fe::Material`]: the orthotropic ply rotated to its angle
//! in the laminate, elastic or with the Hashin damage of [`crate::hashin`]
//! (history [`PlyState`] per element). The element, mass and integration
//! code is the shared `fe` crate's (one-point hexahedron, Flanagan-
//! Belytschko hourglass control, lumped mass, central differences).

use fe::{Material, Sym};

use crate::error::Result;
use crate::hashin::{HashinPly, PlyState};
use crate::ply::{eng, Mat6, PlyMaterial, Rotation};

/// One ply of the laminate as the FE material of its elements.
#[derive(Debug, Clone, PartialEq)]
pub struct PlyElement {
    hashin: HashinPly,
    rot: Rotation,
    /// Undamaged engineering stiffness in the laminate frame.
    c_bar: Mat6,
    damage: bool,
    rho: f64,
    p_wave: f64,
    e1: f64,
}

impl PlyElement {
    /// Ply `ply` at `angle_deg` in elements of in-plane size `lc` (the
    /// crack-band width); `damage = false` keeps it linear elastic.
    pub fn new(ply: &PlyMaterial, angle_deg: f64, lc: f64, damage: bool) -> Result<Self> {
        let hashin = HashinPly::new(ply, lc)?;
        let rot = Rotation::from_deg(angle_deg);
        let c_bar = rot.rotate_stiffness(hashin.stiffness0());
        Ok(PlyElement {
            c_bar,
            rot,
            damage,
            rho: ply.rho_kgpm3,
            p_wave: ply.p_wave_modulus(),
            e1: ply.E1_Pa,
            hashin,
        })
    }

    /// The damage model of the ply.
    pub fn hashin(&self) -> &HashinPly {
        &self.hashin
    }

    /// Undamaged engineering stiffness in the laminate frame.
    pub fn stiffness(&self) -> &Mat6 {
        &self.c_bar
    }

    /// The ply's rotation.
    pub fn rotation(&self) -> &Rotation {
        &self.rot
    }

    /// Stress of a laminate-frame strain without touching any history (for
    /// read-outs: interface stresses, maps).
    pub fn peek_stress(&self, eps: &Sym, st: &PlyState) -> Sym {
        let mut s = *st;
        self.stress(eps, &mut s)
    }
}

impl Material for PlyElement {
    type State = PlyState;

    #[inline]
    fn stress(&self, eps: &Sym, st: &mut PlyState) -> Sym {
        if self.damage {
            self.hashin.stress_laminate(&self.rot, eps, st)
        } else {
            let e = eng(eps);
            let c = &self.c_bar;
            let mut s = [0.0; 6];
            for i in 0..6 {
                s[i] = c[i][0] * e[0]
                    + c[i][1] * e[1]
                    + c[i][2] * e[2]
                    + c[i][3] * e[3]
                    + c[i][4] * e[4]
                    + c[i][5] * e[5];
            }
            s
        }
    }

    fn dissipated(&self, st: &PlyState) -> f64 {
        st.dissipated
    }

    fn density(&self) -> f64 {
        self.rho
    }

    /// The largest normal stiffness of the ply (along the fibres): the
    /// fastest dilatational wave, which sets the stable step.
    fn p_wave_modulus(&self) -> f64 {
        self.p_wave
    }

    fn youngs_modulus(&self) -> f64 {
        self.e1
    }
}
