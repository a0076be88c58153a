//! The one-point hexahedron in the current configuration: the
//! updated-Lagrangian (large-deformation) element of the explicit solid
//! ([`crate::impact`]), next to the small-strain total-Lagrangian element of
//! the bar.
//!
//! References:
//! - D. P. Flanagan, T. Belytschko, "A uniform strain hexahedron and
//!   quadrilateral with orthogonal hourglass control", IJNME 17 (1981)
//!   679-706 ("FB81").
//! - T. Belytschko, W. K. Liu, B. Moran, "Nonlinear Finite Elements for
//!   Continua and Structures", Wiley 2000, box 4.1 and section 8.7 ("BLM").
//!
//! Per element and step (BLM box 6.1 with the one-point hexahedron):
//! - the uniform gradient `b_iI = int dN_I/dx_i dV = dV/dx_iI` (FB81 eqs.
//!   13-16) of the *current* node coordinates, and `V = b_1I x_1I`;
//!   `B = b / V`. It is exact for every linear velocity field, so a
//!   homogeneous deformation rate gives the exact `L` (patch test);
//! - the velocity gradient `L_ij = v_iI B_jI` with `B` of the mid-step
//!   geometry `x^{n+1/2}` (so a rigid rotation gives a skew `L` and, with the
//!   Jaumann rate, no stress), the density `rho = rho0 V0 / V` of the
//!   end-of-step volume, and the Cauchy stress from the shared
//!   [`materials::ConstitutiveModel`] (rate form, one [`MatState`] per
//!   element);
//! - the internal force `f_iI = V sigma_ij B_jI = sigma_ij b_jI` (BLM eq.
//!   4.5.23 at the one point) plus the FB81 hourglass force in stiffness
//!   form, integrated in rate form in the current configuration:
//!   `Q_ia += k dt qdot_ia`, `qdot_ia = v_iI gamma_aI`, `f_iI += Q_ia gamma_aI`,
//!   `gamma_aI = (h_aI - (h_a . x_j) B_jI) / 8` (FB81 eq. 32) orthogonal to
//!   every linear field, so a homogeneous deformation has no hourglass
//!   force; `k = kappa (K + 4G/3) V B_jJ B_jJ` (the FB81 scaling the bar
//!   uses, `kappa` dimensionless);
//! - an optional bulk viscosity (the Abaqus/Explicit form, Abaqus Theory
//!   Manual 3.4.5 / Wilkins 1980): `q = rho l (b1 c (-tr D) + b2^2 l (tr
//!   D)^2)` in compression, [`BulkViscosity::pressure`] (the one formula of
//!   the SPH stone too, in `materials`), added to the pressure of the forces only;
//! - the element's stable step `l / (xi + sqrt(xi^2 + c^2))`, `l = V / A_max`
//!   (BLM eq. 6.3.40 with the bulk-viscosity correction of the Abaqus
//!   manual, [`BulkViscosity::stable_step`]), `c^2 = (K + 4G/3) / rho` of the current density.

/// The bulk viscosity of the Abaqus/Explicit form (`q = rho l (b1 c (-tr D)
/// + b2^2 l (tr D)^2)` in compression), the one formula the SPH stone uses
/// too: [`materials::BulkViscosity`].
pub use materials::BulkViscosity;
use materials::{ConstitutiveModel, MatState};
use serde::{Deserialize, Serialize};

use crate::hex8::shape;
pub use crate::hex8::{quad_area, FACES, HG, XI};

/// Nodal coordinates or velocities of one element, `x[I][i]`.
pub type Nodes = [[f64; 3]; 8];

/// The current-configuration kinematics of one element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gradient {
    /// `b[i][I] = int dN_I/dx_i dV` (m^2); `B = b / V`.
    pub b: [[f64; 8]; 3],
    /// Volume (m^3), exact for the trilinear map.
    pub volume: f64,
    /// Smallest Jacobian determinant of the 2x2x2 Gauss points (m^3 per
    /// unit natural volume); `<= 0` means the element has inverted.
    pub min_jacobian: f64,
}

impl Gradient {
    /// `b` and `V` of the nodes `x`: `int dN_I/dx_i dV = sum_g dN_I/dxi_k
    /// cof(J)_ik` over the 2x2x2 Gauss points (unit weights), exact since
    /// the integrand is of degree <= 3 per natural direction.
    pub fn new(x: &Nodes) -> Self {
        let g = 1.0 / 3f64.sqrt();
        let mut b = [[0.0; 8]; 3];
        let mut min_j = f64::INFINITY;
        for gp in XI.iter() {
            let (_, d) = shape([gp[0] * g, gp[1] * g, gp[2] * g]);
            let mut j = [[0.0; 3]; 3];
            for a in 0..8 {
                for i in 0..3 {
                    for k in 0..3 {
                        j[i][k] += x[a][i] * d[a][k];
                    }
                }
            }
            // cofactors: cof[i][k] = d det / d J_ik
            let cof = [
                [
                    j[1][1] * j[2][2] - j[1][2] * j[2][1],
                    j[1][2] * j[2][0] - j[1][0] * j[2][2],
                    j[1][0] * j[2][1] - j[1][1] * j[2][0],
                ],
                [
                    j[0][2] * j[2][1] - j[0][1] * j[2][2],
                    j[0][0] * j[2][2] - j[0][2] * j[2][0],
                    j[0][1] * j[2][0] - j[0][0] * j[2][1],
                ],
                [
                    j[0][1] * j[1][2] - j[0][2] * j[1][1],
                    j[0][2] * j[1][0] - j[0][0] * j[1][2],
                    j[0][0] * j[1][1] - j[0][1] * j[1][0],
                ],
            ];
            let det = j[0][0] * cof[0][0] + j[0][1] * cof[0][1] + j[0][2] * cof[0][2];
            min_j = min_j.min(det);
            for a in 0..8 {
                for i in 0..3 {
                    b[i][a] += d[a][0] * cof[i][0] + d[a][1] * cof[i][1] + d[a][2] * cof[i][2];
                }
            }
        }
        let volume = (0..8).map(|a| b[0][a] * x[a][0]).sum::<f64>();
        Gradient {
            b,
            volume,
            min_jacobian: min_j,
        }
    }

    /// `B = b / V` (1/m).
    #[inline]
    pub fn bmat(&self) -> [[f64; 8]; 3] {
        let mut o = self.b;
        let iv = 1.0 / self.volume;
        for row in o.iter_mut() {
            for v in row.iter_mut() {
                *v *= iv;
            }
        }
        o
    }

    /// Velocity gradient `L[a*3+b] = dv_a/dx_b = v_aI B_bI` (row-major, the
    /// layout of [`ConstitutiveModel::update`]).
    #[inline]
    pub fn velocity_gradient(&self, v: &Nodes) -> [f64; 9] {
        let iv = 1.0 / self.volume;
        let mut l = [0.0; 9];
        for a in 0..3 {
            for c in 0..3 {
                let mut s = 0.0;
                for n in 0..8 {
                    s += v[n][a] * self.b[c][n];
                }
                l[a * 3 + c] = s * iv;
            }
        }
        l
    }

    /// FB81 hourglass shape vectors `gamma_aI = (h_aI - (h_a . x_j) B_jI) / 8`.
    #[inline]
    pub fn gamma(&self, x: &Nodes) -> [[f64; 8]; 4] {
        let iv = 1.0 / self.volume;
        let mut g = [[0.0; 8]; 4];
        for al in 0..4 {
            let mut hx = [0.0; 3];
            for n in 0..8 {
                for i in 0..3 {
                    hx[i] += HG[al][n] * x[n][i];
                }
            }
            for n in 0..8 {
                let s = HG[al][n]
                    - (hx[0] * self.b[0][n] + hx[1] * self.b[1][n] + hx[2] * self.b[2][n]) * iv;
                g[al][n] = 0.125 * s;
            }
        }
        g
    }

    /// `B_jJ B_jJ` (1/m^2).
    #[inline]
    pub fn bb(&self) -> f64 {
        let iv2 = 1.0 / (self.volume * self.volume);
        self.b.iter().flatten().map(|v| v * v).sum::<f64>() * iv2
    }
}

/// Characteristic length `V / A_max` (largest face area), the length of
/// the hexahedron's stable step (BLM section 6.3; LS-DYNA's choice).
#[inline]
pub fn char_length(x: &Nodes, volume: f64) -> f64 {
    let amax = FACES
        .iter()
        .map(|f| quad_area([x[f[0]], x[f[1]], x[f[2]], x[f[3]]]))
        .fold(0.0, f64::max);
    volume / amax
}

/// Row-sum lumped nodal volumes `int N_I dV` (m^3) of the reference
/// configuration (2x2x2 Gauss, exact), the lumped mass per unit density,
/// and the volume. Errors on a non-positive Jacobian.
pub fn node_volumes(x: &Nodes) -> Result<([f64; 8], f64), String> {
    let g = 1.0 / 3f64.sqrt();
    let mut nv = [0.0; 8];
    let mut vol = 0.0;
    for gp in XI.iter() {
        let (n, d) = shape([gp[0] * g, gp[1] * g, gp[2] * g]);
        let mut j = [[0.0; 3]; 3];
        for a in 0..8 {
            for i in 0..3 {
                for k in 0..3 {
                    j[i][k] += x[a][i] * d[a][k];
                }
            }
        }
        let det = j[0][0] * (j[1][1] * j[2][2] - j[1][2] * j[2][1])
            - j[0][1] * (j[1][0] * j[2][2] - j[1][2] * j[2][0])
            + j[0][2] * (j[1][0] * j[2][1] - j[1][1] * j[2][0]);
        if det.is_nan() || det <= 0.0 {
            return Err(format!("non-positive Jacobian {det:.3e} at a Gauss point"));
        }
        for a in 0..8 {
            nv[a] += n[a] * det;
        }
        vol += det;
    }
    Ok((nv, vol))
}

/// Coefficient `c_v` (kg/s) of the Flanagan-Belytschko viscous hourglass
/// resistance `Q_ia = c_v qdot_ia`, `qdot_ia = v_iI gamma_aI`, `f_iI +=
/// Q_ia gamma_aI` (FB81, viscous hourglass control; LS-DYNA's IHQ = 2-3,
/// the form explicit codes use for fluids, Hallquist, LS-DYNA Theory
/// Manual, "Hourglass control"): the hourglass force is proportional to the
/// hourglass *velocity*, scaled with `rho c` and the element's size as the
/// stiffness form `k = kappa (K + 4G/3) V B_jJ B_jJ` is:
///
/// `c_v = kappa_v rho c V sqrt(B_jJ B_jJ)`,
///
/// i.e. `2 sqrt(k m)` of a mode of stiffness `k` at `kappa = kappa_v^2 / 4`
/// and modal mass `m = rho V`: `kappa_v` is twice the damping ratio of a
/// hourglass mode whose stiffness would be `kappa = 1`. With `gamma` of
/// FB81 eq. 32 (the `1/8` included) and a cube of side `h` (`V sqrt(B:B)` =
/// `1.225 h^2`) LS-DYNA's `a_h = QH rho c V^(2/3) / 4` on its `+-1` base
/// vectors is `kappa_v = 16 QH / 1.225 = 13.06 QH` (its default `QH` = 0.1:
/// `kappa_v` = 1.31). `c` is the element's dilatational wave speed, as in
/// the stiffness form.
#[inline]
pub fn viscous_hourglass_coefficient(kappa_v: f64, rho: f64, c: f64, vol: f64, bb: f64) -> f64 {
    kappa_v * rho * c * vol * bb.sqrt()
}

/// Per-element state of the updated-Lagrangian element.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct UlState {
    /// Material point state (stress, plastic strain, failure).
    pub mat: MatState,
    /// Hourglass generalised stresses `Q[a][i]` (N/m... per unit gamma).
    pub q_hg: [[f64; 3]; 4],
    /// Energy the material dissipated (plastic work and elastic energy
    /// released at failure), J.
    pub dissipated: f64,
    /// Work done on the hourglass resistance (J): the stiffness form's
    /// (stored and released) and the viscous form's (dissipated).
    pub hourglass_work: f64,
    /// Work done on the bulk viscosity (J), >= 0.
    pub viscous_work: f64,
    /// Extremes of the material pressure seen so far (Pa, compression
    /// positive): `p_low` the most tensile (negative), `p_high` the most
    /// compressive.
    pub p_low: f64,
    pub p_high: f64,
}

/// Fixed data of one element.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct UlElement {
    /// Node indices.
    pub nodes: [u32; 8],
    /// Reference volume `V0` (m^3).
    pub v0: f64,
}

/// Result of one element step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UlEval {
    /// Internal (resisting) nodal forces `f[I][i]` (N).
    pub f: Nodes,
    /// Current volume (m^3).
    pub volume: f64,
    /// The element's stable step (s).
    pub dt_crit: f64,
    /// Smallest Gauss-point Jacobian of the end-of-step geometry.
    pub min_jacobian: f64,
}

/// Advance one element over `dt`: `x_mid` the mid-step node coordinates
/// (`x^n + dt/2 v`), `x_new` the end-of-step ones, `v` the mid-step node
/// velocities. Updates the state and returns the internal forces at the
/// end of the step. When the new geometry has inverted (`min_jacobian <=
/// 0`) the state is left unchanged and the forces are zero: the caller
/// ends the run (the mesh is too distorted to continue). `kappa_hg` is the
/// hourglass stiffness coefficient of the intact and of the failed material
/// point (`(kappa, kappa)`: the same in both, the default of
/// [`crate::impact::UlConfig`]); when the point fails in this step with
/// `kappa_failed < kappa` its stored hourglass stress is scaled by
/// `kappa_failed / kappa`. `kappa_viscous` is the coefficient of the
/// viscous hourglass form in failed elements ([`viscous_hourglass_coefficient`];
/// 0, the default of [`crate::impact::UlConfig`]: none), added to their
/// stiffness form.
#[inline]
#[allow(clippy::too_many_arguments)]
pub fn element_step<M: ConstitutiveModel>(
    model: &M,
    el: &UlElement,
    kappa_hg: (f64, f64),
    kappa_viscous: f64,
    bulk: BulkViscosity,
    x_mid: &Nodes,
    x_new: &Nodes,
    v: &Nodes,
    dt: f64,
    st: &mut UlState,
) -> UlEval {
    let g_new = Gradient::new(x_new);
    if g_new.min_jacobian <= 0.0 || g_new.volume <= 0.0 || !g_new.volume.is_finite() {
        return UlEval {
            f: [[0.0; 3]; 8],
            volume: g_new.volume,
            dt_crit: 0.0,
            min_jacobian: g_new.min_jacobian,
        };
    }
    let g_mid = Gradient::new(x_mid);
    let l = g_mid.velocity_gradient(v);
    let vol = g_new.volume;
    let rho0 = model.rho0();
    let rho = rho0 * el.v0 / vol;
    let was_failed = st.mat.failed;
    let diss = model.update(rho, &l, dt, &mut st.mat);
    st.dissipated += diss * vol;
    let (kappa_intact, kappa_failed) = kappa_hg;
    let kappa_hg = if st.mat.failed {
        kappa_failed
    } else {
        kappa_intact
    };
    if st.mat.failed && !was_failed && kappa_failed < kappa_intact {
        // a softer failed element: its stored hourglass stress follows the
        // stiffness (the secant reading, `Q = kappa_failed ...`); the
        // energy it held stays booked in `hourglass_work`, as released. A
        // stiffer one keeps its `Q` (scaling it up would create energy).
        let f = kappa_failed / kappa_intact;
        for q in st.q_hg.iter_mut().flatten() {
            *q *= f;
        }
    }
    // the pressure this density means (before a failure cut-off)
    let p_kin = materials::pressure(model.bulk_modulus(), rho0, rho);
    st.p_low = st.p_low.min(p_kin);
    st.p_high = st.p_high.max(p_kin);
    // stress (tension positive): sigma = S - p I, minus the bulk viscosity
    let k = model.bulk_modulus();
    let gm = model.shear_modulus();
    let m_mod = k + 4.0 / 3.0 * gm;
    let c = (m_mod / rho).sqrt();
    let lc = char_length(x_new, vol);
    let trd = l[0] + l[4] + l[8];
    let p_bv = bulk.pressure(rho, c, lc, trd);
    // viscous work rate = p_bv (-tr D) V >= 0
    st.viscous_work += p_bv * (-trd) * vol * dt;
    let s = st.mat.s;
    let p = st.mat.p + p_bv;
    let sig = [
        [s[0] - p, s[3], s[5]],
        [s[3], s[1] - p, s[4]],
        [s[5], s[4], s[2] - p],
    ];
    let mut f = [[0.0; 3]; 8];
    for n in 0..8 {
        for i in 0..3 {
            f[n][i] =
                sig[i][0] * g_new.b[0][n] + sig[i][1] * g_new.b[1][n] + sig[i][2] * g_new.b[2][n];
        }
    }
    // FB81 hourglass control in the current configuration: the hourglass
    // rates `qdot_ia = v_iI gamma_aI`, computed once for the stiffness form
    // and, in failed elements (opt-in), the viscous form
    let cv = if st.mat.failed && kappa_viscous > 0.0 {
        viscous_hourglass_coefficient(kappa_viscous, rho, c, vol, g_new.bb())
    } else {
        0.0
    };
    if kappa_hg > 0.0 || cv > 0.0 {
        let gam = g_new.gamma(x_new);
        let qd: [[f64; 3]; 4] = std::array::from_fn(|al| {
            std::array::from_fn(|i| {
                let mut r = 0.0;
                for n in 0..8 {
                    r += v[n][i] * gam[al][n];
                }
                r
            })
        });
        // stiffness form, rate form: `Q += k dt qdot`, stored
        if kappa_hg > 0.0 {
            let khg = kappa_hg * m_mod * vol * g_new.bb();
            for al in 0..4 {
                for i in 0..3 {
                    let q_old = st.q_hg[al][i];
                    let q_new = q_old + khg * dt * qd[al][i];
                    st.q_hg[al][i] = q_new;
                    st.hourglass_work += 0.5 * (q_old + q_new) * qd[al][i] * dt;
                    for n in 0..8 {
                        f[n][i] += q_new * gam[al][n];
                    }
                }
            }
        }
        // viscous form: `Q_ia = c_v qdot_ia`, a force on the hourglass
        // velocity alone, no stored stress; dissipated, `Q qdot dt >= 0`
        if cv > 0.0 {
            for al in 0..4 {
                for i in 0..3 {
                    let q = cv * qd[al][i];
                    st.hourglass_work += q * qd[al][i] * dt;
                    for n in 0..8 {
                        f[n][i] += q * gam[al][n];
                    }
                }
            }
        }
    }
    // stable step with the bulk-viscosity correction (Abaqus manual); the
    // lagged-velocity damping of a mode of modal mass rho V is stable for
    // dt c_v / (rho V) < 2: keep a factor 2 on it
    let mut dt_crit = bulk.stable_step(c, lc, trd);
    if cv > 0.0 {
        dt_crit = dt_crit.min(rho * vol / cv);
    }
    UlEval {
        f,
        volume: vol,
        dt_crit,
        min_jacobian: g_new.min_jacobian,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use materials::Elastic;

    /// The mid-step and the end-of-step positions of nodes at `x` moving
    /// at `v` over `dt` (the geometries [`element_step`] takes).
    fn advanced(x: &Nodes, v: &Nodes, dt: f64) -> (Nodes, Nodes) {
        let (mut xm, mut xn) = (*x, *x);
        for n in 0..8 {
            for i in 0..3 {
                xm[n][i] += 0.5 * dt * v[n][i];
                xn[n][i] += dt * v[n][i];
            }
        }
        (xm, xn)
    }

    fn distorted() -> Nodes {
        let mut x = [[0.0; 3]; 8];
        for (n, c) in XI.iter().enumerate() {
            x[n] = [
                0.5e-3 * c[0] + 0.07e-3 * c[1] * c[2] + 0.03e-3 * c[0] * c[1],
                0.6e-3 * c[1] + 0.05e-3 * c[0] + 0.04e-3 * c[0] * c[1] * c[2],
                0.45e-3 * c[2] - 0.06e-3 * c[0] * c[1] + 0.02e-3 * c[1],
            ];
        }
        x
    }

    /// `b` is the derivative of the volume: compare with central
    /// differences of `V` (FB81 eq. 16), and `V` with the Gauss volume.
    #[test]
    fn b_is_the_volume_derivative() {
        let x = distorted();
        let g = Gradient::new(&x);
        let (_, v_gauss) = node_volumes(&x).unwrap();
        assert!((g.volume - v_gauss).abs() < 1e-13 * v_gauss);
        for n in 0..8 {
            for i in 0..3 {
                let h = 1e-9;
                let mut xp = x;
                let mut xm = x;
                xp[n][i] += h;
                xm[n][i] -= h;
                let d = (Gradient::new(&xp).volume - Gradient::new(&xm).volume) / (2.0 * h);
                assert!(
                    (d - g.b[i][n]).abs() < 1e-6 * g.b[i][n].abs().max(1e-7),
                    "node {n} dir {i}: {d} vs {}",
                    g.b[i][n]
                );
            }
        }
    }

    /// Patch test: a homogeneous velocity gradient gives exactly that `L`,
    /// and the hourglass rates vanish (gamma is orthogonal to linear fields).
    #[test]
    fn patch_test_exact_l_and_no_hourglass() {
        let x = distorted();
        let a = [[0.3, -1.2, 0.7], [2.1, 0.4, -0.5], [-0.9, 1.6, -0.8]];
        let v0 = [1.0, -2.0, 0.5];
        let mut v = [[0.0; 3]; 8];
        for n in 0..8 {
            for i in 0..3 {
                v[n][i] = v0[i] + (0..3).map(|j| a[i][j] * x[n][j]).sum::<f64>();
            }
        }
        let g = Gradient::new(&x);
        let l = g.velocity_gradient(&v);
        for i in 0..3 {
            for j in 0..3 {
                assert!(
                    (l[i * 3 + j] - a[i][j]).abs() < 1e-10,
                    "L[{i}][{j}] = {}",
                    l[i * 3 + j]
                );
            }
        }
        let gam = g.gamma(&x);
        for al in 0..4 {
            for i in 0..3 {
                let q: f64 = (0..8).map(|n| v[n][i] * gam[al][n]).sum();
                assert!(q.abs() < 1e-15, "hourglass rate {al},{i}: {q:e}");
            }
        }
        // and the full element step: no hourglass stress or work
        let mat = Elastic::new(9.38e9, 0.33, 900.0);
        let el = UlElement {
            nodes: [0; 8],
            v0: g.volume,
        };
        let mut st = UlState::default();
        let dt = 1e-9;
        let (xm, xn) = advanced(&x, &v, dt);
        let ev = element_step(
            &mat,
            &el,
            (0.1, 0.1),
            0.0,
            BulkViscosity::NONE,
            &xm,
            &xn,
            &v,
            dt,
            &mut st,
        );
        let qmax = st.q_hg.iter().flatten().fold(0.0f64, |m, q| m.max(q.abs()));
        let fmax = ev.f.iter().flatten().fold(0.0f64, |m, q| m.max(q.abs()));
        assert!(
            qmax < 1e-9 * fmax,
            "hourglass stress {qmax:e} vs force {fmax:e}"
        );
        // the forces of a homogeneous stress sum to zero
        for i in 0..3 {
            let s: f64 = (0..8).map(|n| ev.f[n][i]).sum();
            assert!(s.abs() < 1e-10 * fmax, "net force {s:e}");
        }
    }

    /// The hourglass stiffness of failed elements (`UlConfig::
    /// hourglass_failed`, docs/solid-phase.md section 13): a failed
    /// Tippmann element (pressure only, no shear) deformed in a pure
    /// hourglass mode (`v_x` ~ `eta zeta` on a cube: no volume change, no
    /// one-point strain rate) resists only through the hourglass stiffness;
    /// with `kappa_failed = 0` it has no force at all, an intact element
    /// keeps its resistance, and an element that fails in the step scales
    /// its stored hourglass stress down with a softer `kappa_failed` (never
    /// up).
    #[test]
    fn failed_elements_can_drop_the_hourglass_stiffness() {
        use materials::{IceModel, Tippmann};
        let mat = Tippmann::new(&IceModel::default());
        let mut x = [[0.0; 3]; 8];
        let mut v = [[0.0; 3]; 8];
        for n in 0..8 {
            for i in 0..3 {
                x[n][i] = 0.5e-3 * XI[n][i];
            }
            v[n][0] = 1.0 * XI[n][1] * XI[n][2];
        }
        let el = UlElement {
            nodes: [0; 8],
            v0: Gradient::new(&x).volume,
        };
        let dt = 1e-8;
        let (xm, xn) = advanced(&x, &v, dt);
        let fmax = |kappa: (f64, f64), failed: bool| {
            let mut st = UlState::default();
            st.mat.failed = failed;
            let ev = element_step(
                &mat,
                &el,
                kappa,
                0.0,
                BulkViscosity::NONE,
                &xm,
                &xn,
                &v,
                dt,
                &mut st,
            );
            ev.f.iter().flatten().fold(0.0f64, |m, f| m.max(f.abs()))
        };
        let with = fmax((0.1, 0.1), true);
        assert!(
            with > 1e-3,
            "hourglass force of the failed element {with:e} N"
        );
        let without = fmax((0.1, 0.0), true);
        assert!(
            without < 1e-9 * with,
            "kappa_failed = 0: {without:e} against {with:e} N"
        );
        let intact = fmax((0.1, 0.0), false);
        assert!(
            intact > 0.5 * with,
            "the intact element keeps its hourglass force: {intact:e} against {with:e} N"
        );
        // an element failing in the step (hydrostatic stretch past p_max)
        // with a stored hourglass stress
        let stretch = 2.0 * IceModel::default().p_max / mat.bulk_modulus();
        let mut xs = x;
        for n in 0..8 {
            for i in 0..3 {
                xs[n][i] *= 1.0 + stretch;
            }
        }
        // (kappa_failed, the stored Q after the step: secant-scaled when
        // softer, kept when equal or stiffer)
        for (kf, stored) in [(0.1, 1.0), (0.0, 0.0), (0.05, 0.5), (0.5, 1.0)] {
            let mut st = UlState::default();
            st.q_hg[0][0] = 1.0;
            element_step(
                &mat,
                &el,
                (0.1, kf),
                0.0,
                BulkViscosity::NONE,
                &xs,
                &xs,
                &[[0.0; 3]; 8],
                dt,
                &mut st,
            );
            assert!(st.mat.failed, "the stretched element fails");
            assert!(
                (st.q_hg[0][0] - stored).abs() < 1e-12,
                "kappa_failed {kf}: stored Q {} against {stored}",
                st.q_hg[0][0]
            );
        }
    }

    /// The viscous hourglass form of failed elements
    /// (`UlConfig::hourglass_failed_viscous`, docs/solid-phase.md section
    /// 14), on a failed Tippmann element (pressure only) with no stiffness
    /// form (`kappa_failed = 0`): in a pure hourglass mode (`v_x = a eta
    /// zeta` on a cube) the force is `c_v a gamma_I` with `c_v = kappa_v rho
    /// c V sqrt(B:B)` recomputed by hand (`B:B = 1.5 / h^2` for a cube of
    /// side `h`), doubles when the rate doubles, and is zero at zero rate
    /// however far the element is distorted in that mode or whatever
    /// hourglass stress it stored; a linear velocity field and a rigid
    /// rotation on a distorted element get none (the forces are those
    /// without it, bit for bit, and no work is booked); an intact element
    /// is unaffected, bit for bit; the booked work is the viscous force
    /// times the velocity, summed over steps, and is positive.
    #[test]
    fn viscous_hourglass_of_failed_elements_acts_on_the_rate_only() {
        use materials::{IceModel, Tippmann};
        let mat = Tippmann::new(&IceModel::default());
        let h = 1e-3;
        let kv = 1.0;
        let cube: Nodes = std::array::from_fn(|n| std::array::from_fn(|i| 0.5 * h * XI[n][i]));
        let mode =
            |a: f64| -> Nodes { std::array::from_fn(|n| [a * XI[n][1] * XI[n][2], 0.0, 0.0]) };
        let el = UlElement {
            nodes: [0; 8],
            v0: h * h * h,
        };
        let dt = 1e-10;
        let step =
            |el: &UlElement, x: &Nodes, v: &Nodes, kv: f64, failed: bool, st: &mut UlState| {
                st.mat.failed |= failed;
                let (xm, xn) = advanced(x, v, dt);
                element_step(
                    &mat,
                    el,
                    (0.1, 0.0),
                    kv,
                    BulkViscosity::NONE,
                    &xm,
                    &xn,
                    v,
                    dt,
                    st,
                )
            };
        // the expected force: c_v a / 8 on every node, sign of h_1
        let rho = mat.rho0();
        let c = ((mat.bulk_modulus() + 4.0 / 3.0 * mat.shear_modulus()) / rho).sqrt();
        let cv = kv * rho * c * h * h * h * 1.5f64.sqrt() / h;
        let a = 0.5;
        let f1 = step(&el, &cube, &mode(a), kv, true, &mut UlState::default()).f;
        let f2 = step(
            &el,
            &cube,
            &mode(2.0 * a),
            kv,
            true,
            &mut UlState::default(),
        )
        .f;
        for n in 0..8 {
            let want = cv * a / 8.0 * XI[n][1] * XI[n][2];
            assert!(
                (f1[n][0] - want).abs() < 1e-6 * want.abs(),
                "node {n}: {} against c_v a gamma = {want} N",
                f1[n][0]
            );
            assert!(
                (f2[n][0] - 2.0 * f1[n][0]).abs() < 1e-6 * f1[n][0].abs(),
                "doubled rate: {} against 2 x {} N",
                f2[n][0],
                f1[n][0]
            );
            assert!(f1[n][1].abs() + f1[n][2].abs() < 1e-9 * want.abs());
        }
        // zero rate, the element distorted by the mode (10 % of h) and a
        // stored hourglass stress: no force
        let mut bent = cube;
        for n in 0..8 {
            bent[n][0] += 0.1 * h * XI[n][1] * XI[n][2];
        }
        let el_bent = UlElement {
            nodes: [0; 8],
            v0: Gradient::new(&bent).volume,
        };
        let mut st = UlState::default();
        st.mat.failed = true;
        st.q_hg[0][0] = 5.0;
        let ev = element_step(
            &mat,
            &el_bent,
            (0.1, 0.0),
            kv,
            BulkViscosity::NONE,
            &bent,
            &bent,
            &[[0.0; 3]; 8],
            dt,
            &mut st,
        );
        let fmax = ev.f.iter().flatten().fold(0.0f64, |m, f| m.max(f.abs()));
        assert!(
            fmax < 1e-9 * cv * a,
            "zero rate: force {fmax:e} N (at rate a: {:e} N)",
            cv * a / 8.0
        );
        assert_eq!(st.hourglass_work, 0.0);
        // linear field and rigid rotation on a distorted element: the same
        // forces as without the viscous form, no work
        let x = distorted();
        let el_d = UlElement {
            nodes: [0; 8],
            v0: Gradient::new(&x).volume,
        };
        let lin = [[0.3, -1.2, 0.7], [2.1, 0.4, -0.5], [-0.9, 1.6, -0.8]];
        let w = [
            [0.0, -800.0, -500.0],
            [800.0, 0.0, -300.0],
            [500.0, 300.0, 0.0],
        ];
        for grad in [lin, w] {
            let v: Nodes = std::array::from_fn(|n| {
                std::array::from_fn(|i| 1.0 + (0..3).map(|j| grad[i][j] * x[n][j]).sum::<f64>())
            });
            let run = |kv: f64| {
                let mut st = UlState::default();
                let ev = step(&el_d, &x, &v, kv, true, &mut st);
                (ev.f, st.hourglass_work)
            };
            let (fa, wa) = run(kv);
            let (fb, _) = run(0.0);
            let scale = fb.iter().flatten().fold(0.0f64, |m, f| m.max(f.abs()));
            for n in 0..8 {
                for i in 0..3 {
                    assert!(
                        (fa[n][i] - fb[n][i]).abs() <= 1e-9 * scale + 1e-12 * cv,
                        "linear field: viscous hourglass force {:e} N",
                        fa[n][i] - fb[n][i]
                    );
                }
            }
            assert!(wa.abs() < 1e-12 * cv * 1e-6, "linear field: work {wa:e} J");
        }
        // intact element: bit for bit the same with and without it
        for v in [mode(a), mode(-3.0)] {
            let (mut sa, mut sb) = (UlState::default(), UlState::default());
            let ea = step(&el, &cube, &v, kv, false, &mut sa);
            let eb = step(&el, &cube, &v, 0.0, false, &mut sb);
            assert_eq!(ea, eb);
            assert_eq!(sa, sb);
        }
        // booked work = sum of (viscous force . velocity) dt over steps with
        // changing, general velocities (the two runs share the kinematics;
        // their difference is the viscous force alone)
        let (mut sa, mut sb) = (UlState::default(), UlState::default());
        let mut xs = x;
        let mut z = 0.37f64;
        let mut fv = 0.0;
        for _ in 0..20 {
            let v: Nodes = std::array::from_fn(|_| {
                std::array::from_fn(|_| {
                    z = (z * 977.0 + 0.17).fract();
                    z - 0.5
                })
            });
            let ea = step(&el_d, &xs, &v, kv, true, &mut sa);
            let eb = step(&el_d, &xs, &v, 0.0, true, &mut sb);
            for n in 0..8 {
                for i in 0..3 {
                    fv += (ea.f[n][i] - eb.f[n][i]) * v[n][i] * dt;
                }
            }
            xs = advanced(&xs, &v, dt).1;
        }
        assert!(sa.hourglass_work > 0.0);
        assert_eq!(sb.hourglass_work, 0.0);
        assert!(
            (sa.hourglass_work - fv).abs() < 1e-9 * fv,
            "booked {:e} J against the force's work {fv:e} J",
            sa.hourglass_work
        );
    }

    /// A rigid rotation at constant angular velocity: with the mid-step
    /// geometry the velocity gradient is skew, and the Jaumann rate keeps an
    /// unstressed element unstressed through a large rotation.
    #[test]
    fn rigid_rotation_gives_no_stress() {
        let mat = Elastic::new(9.38e9, 0.33, 900.0);
        let mut x = distorted();
        let g0 = Gradient::new(&x);
        let el = UlElement {
            nodes: [0; 8],
            v0: g0.volume,
        };
        let mut st = UlState::default();
        let w: [f64; 3] = [300.0, -500.0, 800.0]; // rad/s
        let dt = 2e-6;
        let cross = |a: [f64; 3], b: [f64; 3]| {
            [
                a[1] * b[2] - a[2] * b[1],
                a[2] * b[0] - a[0] * b[2],
                a[0] * b[1] - a[1] * b[0],
            ]
        };
        // exact rotation by Rodrigues' formula over each step; velocities
        // are the chord velocities (x_new - x)/dt, as central differences have
        let wn = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
        let axis = [w[0] / wn, w[1] / wn, w[2] / wn];
        let rot = |p: [f64; 3], ang: f64| {
            let (s, c) = ang.sin_cos();
            let kxp = cross(axis, p);
            let kdp = axis[0] * p[0] + axis[1] * p[1] + axis[2] * p[2];
            [
                p[0] * c + kxp[0] * s + axis[0] * kdp * (1.0 - c),
                p[1] * c + kxp[1] * s + axis[1] * kdp * (1.0 - c),
                p[2] * c + kxp[2] * s + axis[2] * kdp * (1.0 - c),
            ]
        };
        let steps = 1000; // total angle wn * 2 ms = 1.98 rad
        let mut smax = 0.0f64;
        for _ in 0..steps {
            let mut xn = x;
            let mut xm = x;
            let mut v = [[0.0; 3]; 8];
            for n in 0..8 {
                xn[n] = rot(x[n], wn * dt);
                for i in 0..3 {
                    v[n][i] = (xn[n][i] - x[n][i]) / dt;
                    xm[n][i] = 0.5 * (x[n][i] + xn[n][i]);
                }
            }
            element_step(
                &mat,
                &el,
                (0.1, 0.1),
                0.0,
                BulkViscosity::NONE,
                &xm,
                &xn,
                &v,
                dt,
                &mut st,
            );
            smax = smax
                .max(st.mat.p.abs())
                .max(st.mat.s.iter().fold(0.0f64, |m, s| m.max(s.abs())));
            x = xn;
        }
        // a 1e-6 strain would be 4e3 Pa of shear stress
        assert!(
            smax < 1.0,
            "stress after a 1.98 rad rigid rotation: {smax:e} Pa"
        );
    }
}
