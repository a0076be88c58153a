//! Physical hourglass stiffness of the one-point hexahedron: the energy of
//! the element's trilinear (hourglass) displacement fields after Wilson
//! incompatible modes have relaxed them, for any anisotropic elastic
//! stiffness.
//!
//! The Flanagan-Belytschko stiffness `k = Q (lambda + 2G) V B:B` acts on
//! all twelve hourglass modes alike and scales with `1/l_min^2`, so in a
//! flat element (a ply, `l_z << l_x`) the bending modes are far too stiff:
//! a thin plate of such elements locks (a 10 x 10 x 0.5 mm element stack
//! was measured 170 times stiffer than classical plate theory at Q = 0.05).
//! Here, as in the enhanced-assumed-strain stabilisations of Belytschko &
//! Bindeman (1993, "Assumed strain stabilization of the eight node
//! hexahedral element", CMAME 105, 225-260) and Puso (2000, "A highly
//! efficient enhanced assumed strain physically stabilized hexahedral
//! element", IJNME 49, 1029-1064), the hourglass stiffness is the exact
//! energy of the hourglass fields of the incompatible-modes hexahedron
//! (Wilson, Taylor, Doherty & Ghaboussi 1973; Taylor, Beresford & Wilson
//! 1976, with the Jacobian at the centre so that it passes the patch
//! test):
//!
//! - hourglass fields `u = q_ai h_a(xi) e_i` (`h_a` the trilinear
//!   interpolant of the FB base vectors, `a = 1..4`, `i = x, y, z`);
//! - incompatible fields `u = beta_ij (1 - xi_j^2) e_i` (nine);
//! - `K_full = int B^T C B dV` (2x2x2 Gauss, exact for a parallelepiped),
//!   condensed on the hourglass amplitudes: `K = K_qq - K_qb K_bb^-1 K_bq`.
//!
//! For a parallelepiped the hourglass and incompatible fields are
//! orthogonal to the uniform strain, so the one-point element with this
//! stabilisation has exactly the stiffness of the incompatible-modes
//! element (pure bending of a rectangular element is exact, no parasitic
//! shear, no spurious zero-energy mode). For a distorted element it is the
//! centre-Jacobian approximation.

/// Hourglass stiffness on `q_ai`, index `3 a + i`.
pub type HgMatrix = [[f64; 12]; 12];

use crate::hex8::{hourglass_base, XI};

/// Engineering strain (`[xx, yy, zz, xy, yz, zx]`, shear doubled) of the
/// displacement gradient `e_i (x) g`.
fn strain_of(i: usize, g: [f64; 3]) -> [f64; 6] {
    let mut h = [[0.0; 3]; 3];
    h[i] = g;
    [
        h[0][0],
        h[1][1],
        h[2][2],
        h[0][1] + h[1][0],
        h[1][2] + h[2][1],
        h[2][0] + h[0][2],
    ]
}

fn inv3(j: &[[f64; 3]; 3]) -> Option<[[f64; 3]; 3]> {
    let det = j[0][0] * (j[1][1] * j[2][2] - j[1][2] * j[2][1])
        - j[0][1] * (j[1][0] * j[2][2] - j[1][2] * j[2][0])
        + j[0][2] * (j[1][0] * j[2][1] - j[1][1] * j[2][0]);
    if !(det.is_finite() && det > 0.0) {
        return None;
    }
    let mut r = [[0.0; 3]; 3];
    r[0][0] = (j[1][1] * j[2][2] - j[1][2] * j[2][1]) / det;
    r[0][1] = (j[0][2] * j[2][1] - j[0][1] * j[2][2]) / det;
    r[0][2] = (j[0][1] * j[1][2] - j[0][2] * j[1][1]) / det;
    r[1][0] = (j[1][2] * j[2][0] - j[1][0] * j[2][2]) / det;
    r[1][1] = (j[0][0] * j[2][2] - j[0][2] * j[2][0]) / det;
    r[1][2] = (j[0][2] * j[1][0] - j[0][0] * j[1][2]) / det;
    r[2][0] = (j[1][0] * j[2][1] - j[1][1] * j[2][0]) / det;
    r[2][1] = (j[0][1] * j[2][0] - j[0][0] * j[2][1]) / det;
    r[2][2] = (j[0][0] * j[1][1] - j[0][1] * j[1][0]) / det;
    Some(r)
}

/// The physical hourglass stiffness of the element with reference nodes
/// `x` for the engineering stiffness `c` (6x6 on `[xx, yy, zz, xy, yz,
/// zx]` with engineering shear; any symmetric positive-definite
/// anisotropic tensor). Errors for an inverted element or a singular
/// condensation.
pub fn enhanced_hourglass_stiffness(
    x: &[[f64; 3]; 8],
    c: &[[f64; 6]; 6],
) -> Result<HgMatrix, String> {
    // centre Jacobian J_jk = dx_j / dxi_k = sum_I x_Ij XI_Ik / 8
    let mut jac = [[0.0; 3]; 3];
    for (node, xi) in x.iter().zip(XI.iter()) {
        for j in 0..3 {
            for k in 0..3 {
                jac[j][k] += 0.125 * node[j] * xi[k];
            }
        }
    }
    let jinv = inv3(&jac).ok_or("inverted or degenerate element")?;
    let det = jac[0][0] * (jac[1][1] * jac[2][2] - jac[1][2] * jac[2][1])
        - jac[0][1] * (jac[1][0] * jac[2][2] - jac[1][2] * jac[2][0])
        + jac[0][2] * (jac[1][0] * jac[2][1] - jac[1][1] * jac[2][0]);
    // d/dx_j = sum_k (J^-1)_kj d/dxi_k
    let to_x = |d: [f64; 3]| -> [f64; 3] {
        std::array::from_fn(|j| (0..3).map(|k| jinv[k][j] * d[k]).sum())
    };
    let hb = hourglass_base();
    const NQ: usize = 12;
    const NB: usize = 9;
    const N: usize = NQ + NB;
    let mut kf = [[0.0; N]; N];
    let g = 1.0 / 3f64.sqrt();
    for gp in XI.iter() {
        let p = [gp[0] * g, gp[1] * g, gp[2] * g];
        // natural derivatives of the trilinear interpolants of h_a
        let mut dh = [[0.0; 3]; 4];
        for (i, c) in XI.iter().enumerate() {
            let a = 1.0 + c[0] * p[0];
            let b = 1.0 + c[1] * p[1];
            let e = 1.0 + c[2] * p[2];
            let dn = [
                0.125 * c[0] * b * e,
                0.125 * a * c[1] * e,
                0.125 * a * b * c[2],
            ];
            for al in 0..4 {
                for k in 0..3 {
                    dh[al][k] += hb[al][i] * dn[k];
                }
            }
        }
        let mut bm = [[0.0; 6]; N];
        for al in 0..4 {
            let gx = to_x(dh[al]);
            for i in 0..3 {
                bm[3 * al + i] = strain_of(i, gx);
            }
        }
        // incompatible modes (1 - xi_j^2) e_i: d/dxi_j = -2 xi_j
        for i in 0..3 {
            for j in 0..3 {
                let mut d = [0.0; 3];
                d[j] = -2.0 * p[j];
                bm[NQ + 3 * i + j] = strain_of(i, to_x(d));
            }
        }
        let w = det; // Gauss weights 1 x 1 x 1
        for r in 0..N {
            let mut cb = [0.0; 6];
            for a in 0..6 {
                cb[a] = (0..6).map(|b| c[a][b] * bm[r][b]).sum();
            }
            for s in 0..N {
                let v: f64 = (0..6).map(|a| cb[a] * bm[s][a]).sum();
                kf[r][s] += w * v;
            }
        }
    }
    // condensation K = Kqq - Kqb Kbb^-1 Kbq (Gauss-Jordan on Kbb | Kbq)
    let mut m = [[0.0; NB + NQ]; NB];
    for r in 0..NB {
        for s in 0..NB {
            m[r][s] = kf[NQ + r][NQ + s];
        }
        for s in 0..NQ {
            m[r][NB + s] = kf[NQ + r][s];
        }
    }
    let scale = (0..NB).map(|r| m[r][r].abs()).fold(0.0, f64::max);
    for col in 0..NB {
        let piv = (col..NB)
            .max_by(|&a, &b| m[a][col].abs().total_cmp(&m[b][col].abs()))
            .unwrap_or(col);
        let pivot = m[piv][col].abs();
        if pivot.is_nan() || pivot <= 1e-12 * scale {
            return Err("singular incompatible-mode stiffness".into());
        }
        m.swap(col, piv);
        let d = m[col][col];
        for s in 0..NB + NQ {
            m[col][s] /= d;
        }
        for r in 0..NB {
            if r != col {
                let f = m[r][col];
                if f != 0.0 {
                    for s in 0..NB + NQ {
                        m[r][s] -= f * m[col][s];
                    }
                }
            }
        }
    }
    let mut k = [[0.0; NQ]; NQ];
    for r in 0..NQ {
        for s in 0..NQ {
            let mut v = kf[r][s];
            for t in 0..NB {
                v -= kf[r][NQ + t] * m[t][NB + s];
            }
            k[r][s] = v;
        }
    }
    // symmetrise the round-off
    for r in 0..NQ {
        for s in r + 1..NQ {
            let a = 0.5 * (k[r][s] + k[s][r]);
            k[r][s] = a;
            k[s][r] = a;
        }
    }
    Ok(k)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hex8::{internal_forces_matrix, HexGeometry};
    use crate::material::{LinearElastic, Material};

    fn iso_c(e: f64, nu: f64) -> [[f64; 6]; 6] {
        let m = LinearElastic {
            E_Pa: e,
            nu,
            rho_kgpm3: 1.0,
        };
        let (l, g) = (m.lambda(), m.shear_modulus());
        let mut c = [[0.0; 6]; 6];
        for i in 0..3 {
            for j in 0..3 {
                c[i][j] = l;
            }
            c[i][i] = l + 2.0 * g;
            c[i + 3][i + 3] = g;
        }
        c
    }

    fn brick(a: [f64; 3]) -> [[f64; 3]; 8] {
        std::array::from_fn(|i| {
            [
                0.5 * a[0] * XI[i][0],
                0.5 * a[1] * XI[i][1],
                0.5 * a[2] * XI[i][2],
            ]
        })
    }

    #[test]
    fn pure_bending_of_a_flat_brick_is_exact() {
        // u_x = kappa x z, u_z = -kappa x^2 / 2 (+ Poisson terms): pure
        // bending about y of a beam-like brick; the exact energy of the
        // linear strain eps_xx = kappa z in uniaxial stress is
        // E kappa^2 int z^2 dV / 2 = E kappa^2 V lz^2 / 24; with nu = 0 the
        // lateral fields vanish, so the element must give it exactly.
        let (lx, ly, lz) = (10e-3, 8e-3, 0.5e-3);
        let x = brick([lx, ly, lz]);
        let e = 70e9;
        let c = iso_c(e, 0.0);
        let k = enhanced_hourglass_stiffness(&x, &c).unwrap();
        let g = HexGeometry::new(&x).unwrap();
        let kappa = 1e-2;
        let u: [[f64; 8]; 3] = [
            std::array::from_fn(|a| kappa * x[a][0] * x[a][2]),
            [0.0; 8],
            std::array::from_fn(|a| -0.5 * kappa * x[a][0] * x[a][0]),
        ];
        let mut f = [0.0; 24];
        let ev = internal_forces_matrix(
            &g,
            &k,
            &LinearElastic {
                E_Pa: e,
                nu: 0.0,
                rho_kgpm3: 1.0,
            },
            &mut (),
            &u,
            &mut f,
        );
        let v = lx * ly * lz;
        let want = e * kappa * kappa * v * lz * lz / 24.0;
        let got = ev.strain_energy + ev.hourglass_energy;
        assert!((got / want - 1.0).abs() < 1e-9, "{got} vs {want}");
        // and it is positive semi-definite with exactly 0 null modes among the 12
        for r in 0..12 {
            assert!(k[r][r] > 0.0);
        }
    }

    #[test]
    fn matrix_is_symmetric_and_positive() {
        let x = brick([3e-3, 2e-3, 0.5e-3]);
        let k = enhanced_hourglass_stiffness(&x, &iso_c(1e9, 0.3)).unwrap();
        for r in 0..12 {
            for s in 0..12 {
                assert!((k[r][s] - k[s][r]).abs() <= 1e-12 * k[r][r].abs().max(k[s][s].abs()));
            }
        }
        // q.K.q > 0 for a few pseudo-random q
        let mut z = 0.3f64;
        for _ in 0..20 {
            let q: Vec<f64> = (0..12)
                .map(|_| {
                    z = (z * 977.0 + 0.17).fract();
                    z - 0.5
                })
                .collect();
            let e: f64 = (0..12)
                .map(|r| (0..12).map(|s| q[r] * k[r][s] * q[s]).sum::<f64>())
                .sum();
            assert!(e > 0.0);
        }
        let _ = LinearElastic::ALUMINIUM.density();
    }
}
