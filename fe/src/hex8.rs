//! The 8-node hexahedron with one-point (uniform-strain) integration and
//! Flanagan-Belytschko hourglass control, the analogue of Abaqus C3D8R.
//!
//! References:
//! - D. P. Flanagan, T. Belytschko, "A uniform strain hexahedron and
//!   quadrilateral with orthogonal hourglass control", IJNME 17 (1981)
//!   679-706 (below "FB81").
//! - T. Belytschko, W. K. Liu, B. Moran, "Nonlinear Finite Elements for
//!   Continua and Structures", Wiley 2000, section 8.7 (below "BLM").
//!
//! [`HexGeometry`] is the element's geometry (uniform-strain gradient
//! operator, hourglass vectors, volume, lumped-mass weights) for any nodal
//! coordinates. [`internal_forces`] is the small-strain, total-formulation
//! kernel: it works on the nodal displacements `u` from the reference
//! configuration. For the bar and the plate (strains of order 1e-4 to 1e-2)
//! geometric nonlinearity is negligible, and the total form makes the nodal
//! forces of an elastic body an exact linear function of `u`, so strain and
//! hourglass energies are exact quadratic forms and the state is just `u, v`
//! (plus the material history).
//!
//! Tensors are [`Sym`] = `[xx, yy, zz, xy, yz, zx]`, tensor shear components.
//!
//! Node numbering (natural coordinates xi, eta, zeta of node I):
//! nodes 0-3 are the face zeta = -1 counter-clockwise seen from zeta = +1,
//! nodes 4-7 the face zeta = +1 in the same order.

use crate::lanes::{Real, F4};
use crate::material::{Material, Sym};

/// Natural coordinates of the nodes.
pub const XI: [[f64; 3]; 8] = [
    [-1.0, -1.0, -1.0],
    [1.0, -1.0, -1.0],
    [1.0, 1.0, -1.0],
    [-1.0, 1.0, -1.0],
    [-1.0, -1.0, 1.0],
    [1.0, -1.0, 1.0],
    [1.0, 1.0, 1.0],
    [-1.0, 1.0, 1.0],
];

/// The six faces, local nodes ordered counter-clockwise seen from outside
/// the element (outward right-hand normal).
pub const FACES: [[usize; 4]; 6] = [
    [0, 3, 2, 1],
    [4, 5, 6, 7],
    [0, 1, 5, 4],
    [1, 2, 6, 5],
    [2, 3, 7, 6],
    [3, 0, 4, 7],
];

/// The four hourglass base vectors of FB81 eq. (21):
/// `h1 = eta zeta, h2 = zeta xi, h3 = xi eta, h4 = xi eta zeta` at the nodes.
pub fn hourglass_base() -> [[f64; 8]; 4] {
    let mut h = [[0.0; 8]; 4];
    for (i, n) in XI.iter().enumerate() {
        h[0][i] = n[1] * n[2];
        h[1][i] = n[2] * n[0];
        h[2][i] = n[0] * n[1];
        h[3][i] = n[0] * n[1] * n[2];
    }
    h
}

/// [`hourglass_base`] as a constant, for the element kernels (this one and
/// the updated-Lagrangian [`crate::ul`]).
pub const HG: [[f64; 8]; 4] = [
    [1.0, 1.0, -1.0, -1.0, -1.0, -1.0, 1.0, 1.0],
    [1.0, -1.0, -1.0, 1.0, -1.0, 1.0, 1.0, -1.0],
    [1.0, -1.0, 1.0, -1.0, 1.0, -1.0, 1.0, -1.0],
    [-1.0, 1.0, -1.0, 1.0, 1.0, -1.0, 1.0, -1.0],
];

/// Trilinear shape functions and their natural derivatives at a point.
pub fn shape(p: [f64; 3]) -> ([f64; 8], [[f64; 3]; 8]) {
    let mut n = [0.0; 8];
    let mut d = [[0.0; 3]; 8];
    for (i, c) in XI.iter().enumerate() {
        let a = 1.0 + c[0] * p[0];
        let b = 1.0 + c[1] * p[1];
        let e = 1.0 + c[2] * p[2];
        n[i] = 0.125 * a * b * e;
        d[i] = [
            0.125 * c[0] * b * e,
            0.125 * a * c[1] * e,
            0.125 * a * b * c[2],
        ];
    }
    (n, d)
}

/// Reference geometry of one element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HexGeometry {
    /// Uniform-strain gradient operator `B_iI = (1/V) int dN_I/dx_i dV`
    /// (FB81 eqs. 13-16), as `b[i][I]`.
    pub b: [[f64; 8]; 3],
    /// FB81 hourglass shape vectors `gamma_aI = (h_aI - (h_a . x_i) B_iI) / 8`
    /// (FB81 eq. 32 with the 1/8 normalisation), orthogonal to every linear
    /// field, so they never resist a homogeneous strain (patch test).
    pub gamma: [[f64; 8]; 4],
    /// `h_a . x_j` (m), so that `gamma_aI = (h_aI - hx_aj B_jI) / 8`.
    pub hx: [[f64; 3]; 4],
    /// Volume (m^3), exact for the trilinear map.
    pub volume: f64,
    /// `int N_I dV` (m^3): the row-sum lumped mass per unit density.
    pub node_volume: [f64; 8],
    /// Characteristic length `V / A_max` (largest face area), as LS-DYNA and
    /// BLM section 6.3 use for the stable time step of a hexahedron (m).
    pub char_length: f64,
    /// `B_iI B_iI` (1/m^2), for the hourglass stiffness scaling.
    pub bb: f64,
    /// Extent of the element along z (m) and its centroid z (m), for gauges.
    pub z_extent: f64,
    pub z_centroid: f64,
}

fn det3<T: Real>(j: &[[T; 3]; 3]) -> T {
    j[0][0] * (j[1][1] * j[2][2] - j[1][2] * j[2][1])
        - j[0][1] * (j[1][0] * j[2][2] - j[1][2] * j[2][0])
        + j[0][2] * (j[1][0] * j[2][1] - j[1][1] * j[2][0])
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn norm(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// Area of a (possibly warped) quadrilateral, half the cross product of its diagonals.
pub fn quad_area(p: [[f64; 3]; 4]) -> f64 {
    0.5 * norm(cross(sub(p[2], p[0]), sub(p[3], p[1])))
}

impl HexGeometry {
    /// Geometry from the reference node coordinates. Integrates with 2x2x2
    /// Gauss points, which is exact for `V`, `int N_I dV` and the uniform
    /// gradient (integrands of degree <= 3 per direction). Fails for an
    /// element whose Jacobian is not positive at every Gauss point.
    pub fn new(x: &[[f64; 3]; 8]) -> Result<Self, String> {
        let g = 1.0 / 3f64.sqrt();
        let mut b = [[0.0; 8]; 3];
        let mut vol = 0.0;
        let mut nv = [0.0; 8];
        for gp in XI.iter() {
            let p = [gp[0] * g, gp[1] * g, gp[2] * g];
            let (n, d) = shape(p);
            // J_ij = dx_i / dxi_j
            let mut j = [[0.0; 3]; 3];
            for a in 0..8 {
                for i in 0..3 {
                    for k in 0..3 {
                        j[i][k] += x[a][i] * d[a][k];
                    }
                }
            }
            let det = det3(&j);
            if det.is_nan() || det <= 0.0 {
                return Err(format!("non-positive Jacobian {det:.3e} at a Gauss point"));
            }
            // inverse of J (cofactors / det): dN/dx_i = dN/dxi_k (J^-1)_ki
            let inv = [
                [
                    (j[1][1] * j[2][2] - j[1][2] * j[2][1]) / det,
                    (j[0][2] * j[2][1] - j[0][1] * j[2][2]) / det,
                    (j[0][1] * j[1][2] - j[0][2] * j[1][1]) / det,
                ],
                [
                    (j[1][2] * j[2][0] - j[1][0] * j[2][2]) / det,
                    (j[0][0] * j[2][2] - j[0][2] * j[2][0]) / det,
                    (j[0][2] * j[1][0] - j[0][0] * j[1][2]) / det,
                ],
                [
                    (j[1][0] * j[2][1] - j[1][1] * j[2][0]) / det,
                    (j[0][1] * j[2][0] - j[0][0] * j[2][1]) / det,
                    (j[0][0] * j[1][1] - j[0][1] * j[1][0]) / det,
                ],
            ];
            for a in 0..8 {
                for i in 0..3 {
                    let mut s = 0.0;
                    for k in 0..3 {
                        s += d[a][k] * inv[k][i];
                    }
                    b[i][a] += s * det;
                }
                nv[a] += n[a] * det;
            }
            vol += det;
        }
        for row in b.iter_mut() {
            for v in row.iter_mut() {
                *v /= vol;
            }
        }
        let h = hourglass_base();
        let mut gamma = [[0.0; 8]; 4];
        let mut hxs = [[0.0; 3]; 4];
        for al in 0..4 {
            let mut hx = [0.0; 3];
            for a in 0..8 {
                for i in 0..3 {
                    hx[i] += h[al][a] * x[a][i];
                }
            }
            for a in 0..8 {
                let mut s = h[al][a];
                for i in 0..3 {
                    s -= hx[i] * b[i][a];
                }
                gamma[al][a] = 0.125 * s;
            }
            hxs[al] = hx;
        }
        let amax = FACES
            .iter()
            .map(|f| quad_area([x[f[0]], x[f[1]], x[f[2]], x[f[3]]]))
            .fold(0.0, f64::max);
        let bb = b.iter().flatten().map(|v| v * v).sum();
        let zmin = x.iter().map(|p| p[2]).fold(f64::INFINITY, f64::min);
        let zmax = x.iter().map(|p| p[2]).fold(f64::NEG_INFINITY, f64::max);
        let zc = nv.iter().zip(x.iter()).map(|(w, p)| w * p[2]).sum::<f64>() / vol;
        Ok(HexGeometry {
            b,
            gamma,
            hx: hxs,
            volume: vol,
            node_volume: nv,
            char_length: vol / amax,
            bb,
            z_extent: zmax - zmin,
            z_centroid: zc,
        })
    }

    /// Small strain (tensor components, [`Sym`] order) of nodal displacements `u`.
    #[inline(always)]
    pub fn strain(&self, u: &[[f64; 3]; 8]) -> Sym {
        small_strain(&self.grad(u))
    }

    /// Displacement gradient `H_ij = du_i/dx_j = u_iI B_jI`.
    #[inline(always)]
    pub fn grad(&self, u: &[[f64; 3]; 8]) -> [[f64; 3]; 3] {
        let mut h = [[0.0; 3]; 3];
        for a in 0..8 {
            for i in 0..3 {
                for j in 0..3 {
                    h[i][j] += u[a][i] * self.b[j][a];
                }
            }
        }
        h
    }

    /// Hourglass generalised displacements `q_ai = gamma_aI u_iI` (FB81 eq. 33).
    #[inline(always)]
    pub fn hourglass_modes(&self, u: &[[f64; 3]; 8]) -> [[f64; 3]; 4] {
        let mut q = [[0.0; 3]; 4];
        for al in 0..4 {
            for a in 0..8 {
                for i in 0..3 {
                    q[al][i] += self.gamma[al][a] * u[a][i];
                }
            }
        }
        q
    }
}

/// What one element evaluation returns besides its nodal forces.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ElementEval {
    /// Strain energy `V sigma:eps / 2` (J).
    pub strain_energy: f64,
    /// Hourglass energy `k q_ai q_ai / 2` (J).
    pub hourglass_energy: f64,
    /// `det(I + H)`, the volume ratio of the deformed element at its centre;
    /// `<= 0` (or NaN) means the element inverted.
    pub jacobian_ratio: f64,
    /// The material has eroded the element ([`Material::erode_at`]): it
    /// carries no force and its volume ratio is not checked.
    pub eroded: bool,
}

impl ElementEval {
    /// False if the element inverted or went non-finite (an eroded element
    /// is always fine).
    #[inline]
    pub fn is_sound(&self) -> bool {
        self.eroded || (self.jacobian_ratio > 0.0 && self.strain_energy.is_finite())
    }
}

/// `sym(H)` of a displacement gradient, in [`Sym`] order `[xx, yy, zz, xy, yz, zx]`.
#[inline(always)]
pub fn small_strain<T: Real>(h: &[[T; 3]; 3]) -> [T; 6] {
    let half = T::splat(0.5);
    [
        h[0][0],
        h[1][1],
        h[2][2],
        half * (h[0][1] + h[1][0]),
        half * (h[1][2] + h[2][1]),
        half * (h[2][0] + h[0][2]),
    ]
}

/// Internal (resisting) nodal forces of one element. Displacements and
/// forces are laid out by component: `u[i][I]`, `f[8 i + I]`. The material's
/// history `state` is updated from the element's strain.
///
/// `f_iI = V sigma_ij B_jI` (BLM eq. 4.5.23 at the one point) plus the
/// stiffness-form hourglass resistance `f_iI += k gamma_aI q_ai`,
/// `q_ai = gamma_aJ u_iJ` (FB81 eqs. 33-35, stiffness form), with
/// `k = Q (lambda + 2G) V B_jJ B_jJ`, the FB81 scaling
/// `(lambda + 2 mu) b_jJ b_jJ / V` with `b = V B`; `Q` is the dimensionless
/// hourglass coefficient.
#[inline(always)]
pub fn internal_forces<M: Material>(
    g: &HexGeometry,
    k_hg: f64,
    mat: &M,
    state: &mut M::State,
    u: &[[f64; 8]; 3],
    f: &mut [f64; 24],
) -> ElementEval {
    internal_forces_with(g, mat, state, u, f, |_, q, kq| {
        elastic_hourglass(k_hg, q, kq)
    })
}

/// [`internal_forces`] with a full hourglass stiffness matrix `K` on the
/// 12 generalised hourglass displacements `q_ai` (index `3 a + i`): the
/// hourglass forces are `f_iI += gamma_aI (K q)_ai` and the hourglass
/// energy `q.K.q / 2` (see [`crate::hourglass`]).
#[inline(always)]
pub fn internal_forces_matrix<M: Material>(
    g: &HexGeometry,
    k: &crate::hourglass::HgMatrix,
    mat: &M,
    state: &mut M::State,
    u: &[[f64; 8]; 3],
    f: &mut [f64; 24],
) -> ElementEval {
    internal_forces_with(g, mat, state, u, f, |_, q, kq| {
        let mut e = 0.0;
        for al in 0..4 {
            for i in 0..3 {
                let acc = row_times(&k[3 * al + i], q);
                kq[al][i] = 0.125 * acc;
                e += acc * q[al][i];
            }
        }
        (0.5 * e, 0.0)
    })
}

#[inline(always)]
fn row_times(row: &[f64; 12], q: &[[f64; 3]; 4]) -> f64 {
    let mut acc = 0.0;
    for be in 0..4 {
        acc += row[3 * be] * q[be][0] + row[3 * be + 1] * q[be][1] + row[3 * be + 2] * q[be][2];
    }
    acc
}

/// [`internal_forces_matrix`] for a material whose hourglass stiffness
/// follows its history: `K = w0 K0 + w1 K1` with the weights
/// [`Material::hourglass_weights`] of the updated state (e.g. a damaging
/// ply: `K0` of the intact, `K1` of the cracked material). When the
/// weights drop, the energy they release is passed to
/// [`Material::add_dissipated`]: the trapezoidal work of the hourglass
/// forces minus the change of the stored hourglass energy, `q_p.(K(w_p) -
/// K(w)).q / 2` (`q_p` the hourglass displacements of the previous call,
/// kept in `q_prev`), so that the central-difference energy balance closes
/// exactly (as for the material's own dissipation).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn internal_forces_weighted<M: Material>(
    g: &HexGeometry,
    k0: &crate::hourglass::HgMatrix,
    k1: &crate::hourglass::HgMatrix,
    mat: &M,
    state: &mut M::State,
    u: &[[f64; 8]; 3],
    f: &mut [f64; 24],
    q_prev: &mut [f64; 12],
) -> ElementEval {
    let wp = mat.hourglass_weights(state);
    let qp = *q_prev;
    let r = internal_forces_with(g, mat, state, u, f, |st, q, kq| {
        let w = mat.hourglass_weights(st);
        let dw = [wp[0] - w[0], wp[1] - w[1]];
        let (mut e0, mut e1, mut r0, mut r1) = (0.0, 0.0, 0.0, 0.0);
        for al in 0..4 {
            for i in 0..3 {
                let a0 = row_times(&k0[3 * al + i], q);
                let a1 = if w[1] != 0.0 || wp[1] != 0.0 {
                    row_times(&k1[3 * al + i], q)
                } else {
                    0.0
                };
                kq[al][i] = 0.125 * (w[0] * a0 + w[1] * a1);
                e0 += a0 * q[al][i];
                e1 += a1 * q[al][i];
                r0 += a0 * qp[3 * al + i];
                r1 += a1 * qp[3 * al + i];
            }
        }
        let energy = 0.5 * (w[0] * e0 + w[1] * e1);
        let released = if dw == [0.0, 0.0] {
            0.0
        } else {
            0.5 * (dw[0] * r0 + dw[1] * r1)
        };
        (energy, released)
    });
    *q_prev = hourglass_displacements(g, u);
    r
}

/// The generalised hourglass displacements `q_ai` (index `3 a + i`) of the
/// element displacements `u` (as in the kernel).
#[inline(always)]
fn hourglass_displacements(g: &HexGeometry, u: &[[f64; 8]; 3]) -> [f64; 12] {
    let (_, q) = kinematics(&g.b, &g.hx, u);
    let mut flat = [0.0; 12];
    for al in 0..4 {
        flat[3 * al..3 * al + 3].copy_from_slice(&q[al]);
    }
    flat
}

/// The element kernel with the hourglass law `hg(state, q, kq) -> (energy,
/// released)`, which fills `kq` with one eighth of the generalised
/// hourglass forces; `released` is hourglass energy dissipated by a drop
/// of the stiffness (J), booked to the material's dissipation.
#[inline(always)]
fn internal_forces_with<M: Material>(
    g: &HexGeometry,
    mat: &M,
    state: &mut M::State,
    u: &[[f64; 8]; 3],
    f: &mut [f64; 24],
    hg: impl Fn(&M::State, &[[f64; 3]; 4], &mut [[f64; 3]; 4]) -> (f64, f64),
) -> ElementEval {
    let (h, q) = kinematics(&g.b, &g.hx, u);
    let (s, kq, r) = material_point(g.volume, mat, state, &h, &q, hg);
    let mut fo = [[0.0; 8]; 3];
    nodal_forces(&g.b, &g.hx, g.volume, &s, &kq, &mut fo);
    for i in 0..3 {
        f[8 * i..8 * i + 8].copy_from_slice(&fo[i]);
    }
    r
}

/// [`internal_forces`] of four elements at once, one per lane of [`F4`]
/// (`u[i][I]` holds component `i` of node `I` of the four elements): the
/// kinematics and the nodal forces run lane-wise, the material and the
/// hourglass law element by element; every element gets the same bits as
/// from [`internal_forces`]. The forces come back in the same lane layout.
#[inline(always)]
pub fn internal_forces4<M: Material>(
    g: [&HexGeometry; 4],
    k_hg: [f64; 4],
    mat: [&M; 4],
    state: &mut [M::State],
    u: &[[F4; 8]; 3],
    f: &mut [[F4; 8]; 3],
) -> [ElementEval; 4] {
    let mut b = [[F4::splat(0.0); 8]; 3];
    for i in 0..3 {
        for a in 0..8 {
            b[i][a] = F4([g[0].b[i][a], g[1].b[i][a], g[2].b[i][a], g[3].b[i][a]]);
        }
    }
    let mut hx = [[F4::splat(0.0); 3]; 4];
    for al in 0..4 {
        for j in 0..3 {
            hx[al][j] = F4([
                g[0].hx[al][j],
                g[1].hx[al][j],
                g[2].hx[al][j],
                g[3].hx[al][j],
            ]);
        }
    }
    let vol = F4([g[0].volume, g[1].volume, g[2].volume, g[3].volume]);
    let (h4, q4) = kinematics(&b, &hx, u);
    if let Some(r) = lanewise_material_point(k_hg, mat, state, &h4, &q4, vol) {
        let (s4, kq4, out) = r;
        nodal_forces(&b, &hx, vol, &s4, &kq4, f);
        return out;
    }
    let mut s4 = [F4::splat(0.0); 6];
    let mut kq4 = [[F4::splat(0.0); 3]; 4];
    let mut out = [ElementEval::default(); 4];
    for l in 0..4 {
        let mut h = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                h[i][j] = h4[i][j].0[l];
            }
        }
        let mut q = [[0.0; 3]; 4];
        for al in 0..4 {
            for i in 0..3 {
                q[al][i] = q4[al][i].0[l];
            }
        }
        let (s, kq, r) = material_point(g[l].volume, mat[l], &mut state[l], &h, &q, |_, q, kq| {
            elastic_hourglass(k_hg[l], q, kq)
        });
        for c in 0..6 {
            s4[c].0[l] = s[c];
        }
        for al in 0..4 {
            for i in 0..3 {
                kq4[al][i].0[l] = kq[al][i];
            }
        }
        out[l] = r;
    }
    nodal_forces(&b, &hx, vol, &s4, &kq4, f);
    out
}

/// The material point of four elements in lanes, when their material is
/// one and has a lane-wise stress ([`Material::stress4`]) and none of them
/// erodes; `None` otherwise (the caller then goes element by element).
/// The same operations as [`material_point`] with [`elastic_hourglass`],
/// lane by lane.
#[inline(always)]
#[allow(clippy::type_complexity)]
fn lanewise_material_point<M: Material>(
    k_hg: [f64; 4],
    mat: [&M; 4],
    state: &mut [M::State],
    h: &[[F4; 3]; 3],
    q: &[[F4; 3]; 4],
    v: F4,
) -> Option<([F4; 6], [[F4; 3]; 4], [ElementEval; 4])> {
    if !(1..4).all(|l| std::ptr::eq(mat[l], mat[0])) {
        return None;
    }
    let eps = small_strain(h);
    let one = F4::splat(1.0);
    let jr = det3(&[
        [one + h[0][0], h[0][1], h[0][2]],
        [h[1][0], one + h[1][1], h[1][2]],
        [h[2][0], h[2][1], one + h[2][2]],
    ]);
    for l in 0..4 {
        if mat[l].erode_at(&mut state[l], jr.0[l]) {
            return None;
        }
    }
    let s = mat[0].stress4(&eps)?;
    let kh = F4([
        0.125 * k_hg[0],
        0.125 * k_hg[1],
        0.125 * k_hg[2],
        0.125 * k_hg[3],
    ]);
    let mut kq = [[F4::splat(0.0); 3]; 4];
    let mut qq = F4::splat(0.0);
    for al in 0..4 {
        for i in 0..3 {
            kq[al][i] = kh * q[al][i];
            qq = qq + q[al][i] * q[al][i];
        }
    }
    let hourglass_energy = F4::splat(0.5) * F4(k_hg) * qq;
    let se = F4::splat(0.5)
        * v
        * (s[0] * eps[0]
            + s[1] * eps[1]
            + s[2] * eps[2]
            + F4::splat(2.0) * (s[3] * eps[3] + s[4] * eps[4] + s[5] * eps[5]));
    let mut out = [ElementEval::default(); 4];
    for l in 0..4 {
        out[l] = ElementEval {
            strain_energy: se.0[l],
            hourglass_energy: hourglass_energy.0[l],
            jacobian_ratio: jr.0[l],
            eroded: false,
        };
    }
    Some((s, kq, out))
}

/// [`internal_forces4`] compiled for AVX2 (same results bit for bit: the
/// lanes are IEEE operations, no fused multiply-add).
///
/// # Safety
/// The CPU must have AVX2 ([`avx2`]). (Elsewhere than x86-64 this is
/// [`internal_forces4`] itself, and [`avx2`] is false.)
#[cfg_attr(target_arch = "x86_64", target_feature(enable = "avx2"))]
pub unsafe fn internal_forces4_avx2<M: Material>(
    g: [&HexGeometry; 4],
    k_hg: [f64; 4],
    mat: [&M; 4],
    state: &mut [M::State],
    u: &[[F4; 8]; 3],
    f: &mut [[F4; 8]; 3],
) -> [ElementEval; 4] {
    internal_forces4(g, k_hg, mat, state, u, f)
}

/// Whether [`internal_forces4_avx2`] may be called on this CPU.
pub fn avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// The stiffness-form hourglass law of [`internal_forces`]: `kq = k q / 8`,
/// energy `k q.q / 2`.
#[inline(always)]
fn elastic_hourglass(k_hg: f64, q: &[[f64; 3]; 4], kq: &mut [[f64; 3]; 4]) -> (f64, f64) {
    let kh = 0.125 * k_hg;
    let mut qq = 0.0;
    for al in 0..4 {
        for i in 0..3 {
            kq[al][i] = kh * q[al][i];
            qq += q[al][i] * q[al][i];
        }
    }
    (0.5 * k_hg * qq, 0.0)
}

/// `a . b` in a fixed pairwise order (the same on every call).
#[inline(always)]
fn dot8<T: Real>(a: &[T; 8], b: &[T; 8]) -> T {
    let s0 = a[0] * b[0] + a[4] * b[4];
    let s1 = a[1] * b[1] + a[5] * b[5];
    let s2 = a[2] * b[2] + a[6] * b[6];
    let s3 = a[3] * b[3] + a[7] * b[7];
    (s0 + s2) + (s1 + s3)
}

/// Displacement gradient `H_ij = u_iI B_jI` and the hourglass modes
/// through the base vectors (FB81 eq. 32 expanded): `q_ai = gamma_aI u_iI
/// = (h_a . u_i - hx_aj H_ij) / 8`.
#[inline(always)]
fn kinematics<T: Real>(
    b: &[[T; 8]; 3],
    hx: &[[T; 3]; 4],
    u: &[[T; 8]; 3],
) -> ([[T; 3]; 3], [[T; 3]; 4]) {
    let z = T::splat(0.0);
    let mut h = [[z; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            h[i][j] = dot8(&u[i], &b[j]);
        }
    }
    let mut q = [[z; 3]; 4];
    for al in 0..4 {
        let mut hg = [z; 8];
        for a in 0..8 {
            hg[a] = T::splat(HG[al][a]);
        }
        for i in 0..3 {
            q[al][i] = T::splat(0.125)
                * (dot8(&hg, &u[i])
                    - (hx[al][0] * h[i][0] + hx[al][1] * h[i][1] + hx[al][2] * h[i][2]));
        }
    }
    (h, q)
}

/// The element's material point: small strain, volume ratio, erosion,
/// stress, hourglass law (see [`internal_forces_with`]) and strain energy
/// `V sigma:eps / 2`.
#[inline(always)]
fn material_point<M: Material>(
    v: f64,
    mat: &M,
    state: &mut M::State,
    h: &[[f64; 3]; 3],
    q: &[[f64; 3]; 4],
    hg: impl Fn(&M::State, &[[f64; 3]; 4], &mut [[f64; 3]; 4]) -> (f64, f64),
) -> (Sym, [[f64; 3]; 4], ElementEval) {
    let eps = small_strain(h);
    let jr = det3(&[
        [1.0 + h[0][0], h[0][1], h[0][2]],
        [h[1][0], 1.0 + h[1][1], h[1][2]],
        [h[2][0], h[2][1], 1.0 + h[2][2]],
    ]);
    let eroded = mat.erode_at(state, jr);
    let s = mat.stress(&eps, state);
    let mut kq = [[0.0; 3]; 4];
    let (hourglass_energy, released) = hg(state, q, &mut kq);
    if released != 0.0 {
        mat.add_dissipated(state, released / v);
    }
    let se = 0.5
        * v
        * (s[0] * eps[0]
            + s[1] * eps[1]
            + s[2] * eps[2]
            + 2.0 * (s[3] * eps[3] + s[4] * eps[4] + s[5] * eps[5]));
    (
        s,
        kq,
        ElementEval {
            strain_energy: se,
            hourglass_energy,
            jacobian_ratio: jr,
            eroded,
        },
    )
}

/// Nodal forces `f_iI = V sigma_ij B_jI + k gamma_aI q_ai` with the
/// hourglass forces `k gamma_aI q_ai = (k/8) (h_aI q_ai - B_jI hx_aj
/// q_ai)`, whose second part joins the stress term (`kq` = `k q / 8`).
/// Same operator as FB81 eqs. 33-35, fewer operations.
#[inline(always)]
fn nodal_forces<T: Real>(
    b: &[[T; 8]; 3],
    hx: &[[T; 3]; 4],
    v: T,
    s: &[T; 6],
    kq: &[[T; 3]; 4],
    f: &mut [[T; 8]; 3],
) {
    // V sigma (full 3x3) minus the hourglass part along B
    let mut sv = [
        [v * s[0], v * s[3], v * s[5]],
        [v * s[3], v * s[1], v * s[4]],
        [v * s[5], v * s[4], v * s[2]],
    ];
    for i in 0..3 {
        for j in 0..3 {
            sv[i][j] = sv[i][j]
                - (kq[0][i] * hx[0][j]
                    + kq[1][i] * hx[1][j]
                    + kq[2][i] * hx[2][j]
                    + kq[3][i] * hx[3][j]);
        }
    }
    let mut hg = [[T::splat(0.0); 8]; 4];
    for al in 0..4 {
        for a in 0..8 {
            hg[al][a] = T::splat(HG[al][a]);
        }
    }
    for i in 0..3 {
        for a in 0..8 {
            f[i][a] = sv[i][0] * b[0][a]
                + sv[i][1] * b[1][a]
                + sv[i][2] * b[2][a]
                + kq[0][i] * hg[0][a]
                + kq[1][i] * hg[1][a]
                + kq[2][i] * hg[2][a]
                + kq[3][i] * hg[3][a];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube(h: f64) -> [[f64; 3]; 8] {
        let mut x = [[0.0; 3]; 8];
        for (i, c) in XI.iter().enumerate() {
            x[i] = [0.5 * h * c[0], 0.5 * h * c[1], 0.5 * h * c[2]];
        }
        x
    }

    /// Four distorted elements with displacements of every kind (strain,
    /// rotation, hourglass modes): the lane kernel gives each the bits of
    /// the one-element kernel, for a material with a lane-wise stress
    /// (`PreparedElastic`) and one without (`LinearElastic`: element by
    /// element inside the lanes), portable and, where the CPU has it, AVX2.
    #[test]
    fn four_lanes_give_the_bits_of_one_element_at_a_time() {
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut geos = Vec::new();
        let mut us = [[[0.0; 8]; 3]; 4];
        for (l, ul) in us.iter_mut().enumerate() {
            let h = 0.004 + 0.001 * l as f64;
            let mut x = cube(h);
            for p in x.iter_mut() {
                for c in p.iter_mut() {
                    *c += 0.1 * h * rnd();
                }
            }
            geos.push(HexGeometry::new(&x).unwrap());
            for ui in ul.iter_mut() {
                for a in ui.iter_mut() {
                    *a = 1e-5 * rnd();
                }
            }
        }
        let g4 = [&geos[0], &geos[1], &geos[2], &geos[3]];
        let k4 = [1.0e7, 2.0e7, 3.0e7, 4.0e7];
        let mut u4 = [[F4::splat(0.0); 8]; 3];
        for i in 0..3 {
            for a in 0..8 {
                u4[i][a] = F4([us[0][i][a], us[1][i][a], us[2][i][a], us[3][i][a]]);
            }
        }
        fn check<M: Material<State = ()>>(
            mat: &M,
            g4: [&HexGeometry; 4],
            k4: [f64; 4],
            us: &[[[f64; 8]; 3]; 4],
            u4: &[[F4; 8]; 3],
        ) {
            let mut f4 = [[F4::splat(0.0); 8]; 3];
            let r4 = internal_forces4(g4, k4, [mat; 4], &mut [(); 4], u4, &mut f4);
            let mut f4v = [[F4::splat(0.0); 8]; 3];
            let r4v = if avx2() {
                // SAFETY: the CPU has AVX2
                unsafe { internal_forces4_avx2(g4, k4, [mat; 4], &mut [(); 4], u4, &mut f4v) }
            } else {
                internal_forces4(g4, k4, [mat; 4], &mut [(); 4], u4, &mut f4v)
            };
            for l in 0..4 {
                let mut f = [0.0; 24];
                let r = internal_forces(g4[l], k4[l], mat, &mut (), &us[l], &mut f);
                assert_eq!(r, r4[l], "lane {l}");
                assert_eq!(r, r4v[l], "lane {l} (AVX2)");
                assert!(r.strain_energy > 0.0 && r.hourglass_energy > 0.0);
                for i in 0..3 {
                    for a in 0..8 {
                        assert_eq!(
                            f[8 * i + a].to_bits(),
                            f4[i][a].0[l].to_bits(),
                            "lane {l} f[{i}][{a}]"
                        );
                        assert_eq!(
                            f[8 * i + a].to_bits(),
                            f4v[i][a].0[l].to_bits(),
                            "lane {l} f[{i}][{a}] (AVX2)"
                        );
                    }
                }
            }
        }
        let al = crate::material::LinearElastic::ALUMINIUM;
        check(&al.prepare(), g4, k4, &us, &u4);
        check(&al, g4, k4, &us, &u4);
    }

    #[test]
    fn cube_geometry() {
        let g = HexGeometry::new(&cube(2.0)).unwrap();
        assert!((g.volume - 8.0).abs() < 1e-12);
        assert!((g.char_length - 2.0).abs() < 1e-12);
        for a in 0..8 {
            assert!((g.node_volume[a] - 1.0).abs() < 1e-12);
            assert!((g.b[0][a] - XI[a][0] / 8.0).abs() < 1e-14);
        }
        // gamma = h / 8 for a parallelepiped
        let h = hourglass_base();
        for al in 0..4 {
            for a in 0..8 {
                assert!((g.gamma[al][a] - h[al][a] / 8.0).abs() < 1e-14);
            }
        }
    }

    #[test]
    fn kernel_equals_the_gamma_form() {
        use crate::material::LinearElastic;
        let mut x = cube(0.01);
        let mut r = 0.37f64;
        let mut rnd = || {
            r = (r * 997.0 + 0.123).fract();
            r - 0.5
        };
        for p in x.iter_mut() {
            for c in p.iter_mut() {
                *c += 0.002 * rnd();
            }
        }
        let g = HexGeometry::new(&x).unwrap();
        let u: [[f64; 8]; 3] = std::array::from_fn(|_| std::array::from_fn(|_| 1e-6 * rnd()));
        let m = LinearElastic::ALUMINIUM.prepare();
        let k = 1e8;
        let mut f = [0.0; 24];
        let ev = internal_forces(&g, k, &m, &mut (), &u, &mut f);
        // reference: f = V sigma B + k gamma^T gamma u
        let ua: [[f64; 3]; 8] = std::array::from_fn(|a| [u[0][a], u[1][a], u[2][a]]);
        let s = m.stress(&g.strain(&ua), &mut ());
        let q = g.hourglass_modes(&ua);
        let sm = [[s[0], s[3], s[5]], [s[3], s[1], s[4]], [s[5], s[4], s[2]]];
        let mut qq = 0.0;
        for row in q.iter() {
            for c in row {
                qq += c * c;
            }
        }
        let fmax = f.iter().map(|v| v.abs()).fold(0.0, f64::max);
        for a in 0..8 {
            for i in 0..3 {
                let mut r = 0.0;
                for j in 0..3 {
                    r += g.volume * sm[i][j] * g.b[j][a];
                }
                for al in 0..4 {
                    r += k * g.gamma[al][a] * q[al][i];
                }
                assert!((f[8 * i + a] - r).abs() < 1e-12 * fmax, "{a} {i}");
            }
        }
        assert!((ev.hourglass_energy - 0.5 * k * qq).abs() < 1e-12 * ev.hourglass_energy);
    }

    #[test]
    fn inverted_element_is_rejected() {
        let mut x = cube(1.0);
        x.swap(0, 4);
        x.swap(1, 5);
        x.swap(2, 6);
        x.swap(3, 7);
        assert!(HexGeometry::new(&x).is_err());
    }
}

#[cfg(test)]
mod weighted_hourglass_tests {
    use super::*;
    use crate::hourglass::enhanced_hourglass_stiffness;
    use serde::{Deserialize, Serialize};

    /// A material with no stress whose hourglass weights drop with a
    /// "damage" that grows with the step count, and that erodes below a
    /// volume ratio.
    struct Softening;
    #[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
    struct St {
        calls: u32,
        dissipated: f64,
        eroded: bool,
    }
    impl Material for Softening {
        type State = St;
        fn stress(&self, _e: &Sym, st: &mut St) -> Sym {
            st.calls += 1;
            [0.0; 6]
        }
        fn dissipated(&self, st: &St) -> f64 {
            st.dissipated
        }
        fn hourglass_weights(&self, st: &St) -> [f64; 2] {
            if st.eroded {
                return [0.0, 0.0];
            }
            let d = (st.calls as f64 / 50.0).min(1.0);
            [1.0 - d, 0.5 * d]
        }
        fn add_dissipated(&self, st: &mut St, w: f64) {
            st.dissipated += w;
        }
        fn erode_at(&self, st: &mut St, jr: f64) -> bool {
            st.eroded |= st.calls > 80 && jr < 1.0;
            st.eroded
        }
        fn density(&self) -> f64 {
            1.0
        }
        fn p_wave_modulus(&self) -> f64 {
            1.0
        }
        fn youngs_modulus(&self) -> f64 {
            1.0
        }
    }

    #[test]
    fn released_hourglass_energy_closes_the_work_balance() {
        // the trapezoidal work of the hourglass forces along a path equals
        // the stored hourglass energy plus the booked release, to round-off
        let (lx, ly, lz) = (2e-3, 2e-3, 0.5e-3);
        let x: [[f64; 3]; 8] = std::array::from_fn(|i| {
            [
                0.5 * lx * XI[i][0],
                0.5 * ly * XI[i][1],
                0.5 * lz * XI[i][2],
            ]
        });
        let mut c = [[0.0; 6]; 6];
        for i in 0..3 {
            c[i][i] = 10e9;
            c[i + 3][i + 3] = 4e9;
        }
        let mut c1 = c;
        c1[0][0] = 3e9;
        let k0 = enhanced_hourglass_stiffness(&x, &c).unwrap();
        let k1 = enhanced_hourglass_stiffness(&x, &c1).unwrap();
        let g = HexGeometry::new(&x).unwrap();
        let mut st = St::default();
        let mut qp = [0.0; 12];
        let (mut f_prev, mut u_prev) = ([0.0; 24], [[0.0; 8]; 3]);
        let mut work = 0.0;
        let mut last = None;
        for n in 0..120 {
            let t = n as f64 / 120.0;
            // a hourglass-rich path (bending and twist of the nodes)
            let u: [[f64; 8]; 3] = std::array::from_fn(|i| {
                std::array::from_fn(|a| {
                    1e-5 * (3.0 * t + i as f64).sin()
                        * XI[a][0]
                        * XI[a][(i + 1) % 3]
                        * (1.0 + 0.3 * XI[a][2])
                })
            });
            let mut f = [0.0; 24];
            let r =
                internal_forces_weighted(&g, &k0, &k1, &Softening, &mut st, &u, &mut f, &mut qp);
            for i in 0..3 {
                for a in 0..8 {
                    work += 0.5 * (f_prev[8 * i + a] + f[8 * i + a]) * (u[i][a] - u_prev[i][a]);
                }
            }
            f_prev = f;
            u_prev = u;
            last = Some(r);
        }
        let r = last.unwrap();
        assert!(st.eroded && r.eroded && r.hourglass_energy == 0.0);
        let booked = st.dissipated * g.volume;
        assert!(booked > 0.1 * work.abs(), "{booked} vs {work}");
        let err = work - (r.hourglass_energy + booked);
        assert!(
            err.abs() < 1e-12 * work.abs().max(booked),
            "work {work}, stored {}, released {booked}",
            r.hourglass_energy
        );
    }
}
