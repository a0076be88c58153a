//! The explicit solid: a small-strain hexahedral body with lumped masses,
//! constraints and dashpots per degree of freedom, advanced by central
//! differences. The pressure bar and the composite plate are this solver
//! with their own mesh, materials, boundaries and read-outs.
//!
//! Time integration (Belytschko, Liu & Moran, *Nonlinear Finite Elements
//! for Continua and Structures*, section 6.2, Box 6.1, in its equivalent
//! "kick-drift-kick" form, exact central difference for a constant step):
//!
//! ```text
//! v(n+1/2) = v(n) + dt/2 M^-1 (f_ext - f_int(u(n)) - C v(n))
//! u(n+1)   = u(n) + dt v(n+1/2)
//! v(n+1)   = v(n+1/2) + dt/2 M^-1 (f_ext - f_int(u(n+1)) - C v(n+1))
//! ```
//!
//! `M` is the row-sum lumped mass, `C` the diagonal dashpot matrix; the
//! dashpot is taken implicitly in the second half (a diagonal solve), which
//! makes it the trapezoidal rule and unconditionally stable for the damper.
//! A constrained degree of freedom has zero inverse mass. The stable step is
//! `dt = safety * min_e(l_e / c_d,e)` with `l_e = V_e / A_max,e` and
//! `c_d = sqrt((lambda + 2G) / rho)` the dilatational wave speed of the
//! element's material (BLM eq. 6.3.40 and section 6.3.4). `advance(t_end)`
//! divides `[t, t_end]` into equal sub-steps no longer than the stable
//! step, so it lands on `t_end` exactly.
//!
//! Parallelism (rayon), deterministic whatever the thread count:
//! - layered meshes ([`Layers`]: element layer `k` touches only node layers
//!   `k` and `k + 1`): the even layers are processed in parallel, each
//!   adding its forces straight into the two node layers it owns, then the
//!   odd layers the same way; every node receives its contributions in a
//!   fixed order;
//! - other meshes: the element loop runs over fixed chunks of elements and
//!   writes each element's 24 nodal forces into its own slot of a buffer; a
//!   node loop then gathers its forces from the slots of its elements in a
//!   fixed order (precomputed adjacency).
//!
//! No float atomics and no reduction whose order depends on the thread
//! count, so results are bit-identical for any number of threads. Nothing
//! is allocated per step.

use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use crate::error::{FeError, Result};
use crate::hex8::{
    internal_forces, internal_forces4, internal_forces4_avx2, internal_forces_matrix,
    internal_forces_weighted, HexGeometry,
};
use crate::hourglass::HgMatrix;
use crate::lanes::F4;
use crate::material::Material;
use crate::mesh::{Layers, Mesh};

const ELEM_CHUNK: usize = 256;
const NODE_CHUNK: usize = 512;

/// Numerical settings of an explicit solid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SolidParams {
    /// Dimensionless Flanagan-Belytschko hourglass coefficient `Q`:
    /// `k = Q (lambda + 2G) V B:B` (FB81 stiffness form).
    pub hourglass_coefficient: f64,
    /// Safety factor on the stable step, in (0, 1].
    pub dt_safety: f64,
}

/// Energies of a solid (J). With the explicit central-difference scheme
/// `external_work = kinetic + strain + hourglass + boundary_loss + dissipated`
/// holds to second order in the time step.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Energies {
    /// `sum m_I |v_I|^2 / 2` at the current time.
    pub kinetic: f64,
    /// `sum_e V sigma:eps / 2` (one-point element strain energy).
    pub strain: f64,
    /// `sum_e k q_ai q_ai / 2`, the energy stored in the hourglass springs.
    pub hourglass: f64,
    /// Work of the external nodal forces, `sum f . du` per sub-step.
    pub external_work: f64,
    /// Energy absorbed by the dashpots (>= 0).
    pub boundary_loss: f64,
    /// Energy dissipated by the materials' history (damage), `sum_e V d_e`.
    #[serde(default)]
    pub dissipated: f64,
}

impl Energies {
    /// `external_work - (kinetic + strain + hourglass + boundary_loss + dissipated)`.
    pub fn residual(&self) -> f64 {
        self.external_work
            - (self.kinetic + self.strain + self.hourglass + self.boundary_loss + self.dissipated)
    }
    /// `|residual| / external_work` (0 when no work was done).
    pub fn relative_error(&self) -> f64 {
        if self.external_work.abs() > 0.0 {
            self.residual().abs() / self.external_work.abs()
        } else {
            0.0
        }
    }
}

/// The dynamic state of a solid: everything that changes during a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(bound = "S: Serialize + DeserializeOwned")]
pub struct SolidState<S> {
    pub time: f64,
    pub steps: u64,
    /// Nodal displacements, 3 per node.
    pub u: Vec<f64>,
    /// Nodal velocities, 3 per node.
    pub v: Vec<f64>,
    /// Material history, one per element.
    pub material: Vec<S>,
    /// Work of the external forces so far (J).
    pub external_work: f64,
    /// Energy absorbed by the dashpots so far (J).
    pub boundary_loss: f64,
}

/// A small-strain hexahedral solid advanced by explicit central differences.
#[derive(Debug)]
pub struct ExplicitSolid<M: Material> {
    mesh: Mesh,
    geo: Vec<HexGeometry>,
    materials: Vec<M>,
    /// Material of each element (empty: all use material 0).
    mat_of: Vec<u16>,
    /// Hourglass stiffness per (material, geometry class): `k_hg[m * ncls + c]`.
    k_hg: Vec<f64>,
    /// Full hourglass stiffness per (material, geometry class), replacing
    /// `k_hg` when set ([`ExplicitSolid::set_hourglass_matrices`]).
    k_mat: Option<Vec<HgMatrix>>,
    /// Second hourglass stiffness per (material, geometry class), weighted
    /// by the material's state ([`ExplicitSolid::set_damaged_hourglass_matrices`]).
    k_mat1: Option<Vec<HgMatrix>>,
    /// Hourglass displacements of each element at the last force
    /// evaluation (a function of `u`; for the exact release of the weighted
    /// hourglass energy), one per element.
    hg_prev: Vec<[f64; 12]>,
    ncls: usize,
    mass: Vec<f64>,
    inv_mass: Vec<f64>,
    damp: Vec<f64>,
    damped: Vec<u32>,
    damped_v: Vec<[f64; 2]>,
    loaded: Option<Vec<u32>>,
    adj_start: Vec<u32>,
    adj: Vec<u32>,
    layers: Option<Layers>,
    dt_stable: f64,
    st: SolidState<M::State>,
    f_int: Vec<f64>,
    f_ext: Vec<f64>,
    buf: Vec<f64>,
    elen: Vec<[f64; 2]>,
}

impl<M: Material> ExplicitSolid<M> {
    /// Build a solid on `mesh` with `materials` (element `e` uses
    /// `materials[mat_of[e]]`; an empty `mat_of` gives every element
    /// material 0), at rest and unloaded.
    pub fn new(
        mesh: Mesh,
        materials: Vec<M>,
        mat_of: Vec<u16>,
        params: SolidParams,
    ) -> Result<Self> {
        if !(params.hourglass_coefficient.is_finite() && params.hourglass_coefficient >= 0.0) {
            return Err(FeError::range(
                "hourglass_coefficient",
                params.hourglass_coefficient,
                "finite and >= 0",
            ));
        }
        if !(params.dt_safety > 0.0 && params.dt_safety <= 1.0) {
            return Err(FeError::range("dt_safety", params.dt_safety, "(0, 1]"));
        }
        if materials.is_empty() {
            return Err(FeError::Input("no material".into()));
        }
        let nn = mesh.nodes.len();
        let ne = mesh.elements.len();
        if ne == 0 {
            return Err(FeError::Mesh("no elements".into()));
        }
        if mesh.class.len() != ne {
            return Err(FeError::Mesh(
                "class list length differs from element count".into(),
            ));
        }
        if !mat_of.is_empty() && mat_of.len() != ne {
            return Err(FeError::Input(format!(
                "material index list has {} entries for {ne} elements",
                mat_of.len()
            )));
        }
        if let Some(&m) = mat_of.iter().find(|&&m| m as usize >= materials.len()) {
            return Err(FeError::Input(format!(
                "material index {m} but only {} materials",
                materials.len()
            )));
        }
        if let Some((e, c)) = mesh
            .elements
            .iter()
            .enumerate()
            .find(|(_, c)| c.iter().any(|&n| n as usize >= nn))
        {
            return Err(FeError::Mesh(format!(
                "element {e} uses a missing node: {c:?}"
            )));
        }
        // geometry per class, from the first element of each class
        let ncls = mesh
            .class
            .iter()
            .map(|&c| c as usize + 1)
            .max()
            .unwrap_or(0);
        let mut geo: Vec<Option<HexGeometry>> = vec![None; ncls];
        for (e, &c) in mesh.class.iter().enumerate() {
            if geo[c as usize].is_none() {
                let x: [[f64; 3]; 8] =
                    std::array::from_fn(|i| mesh.nodes[mesh.elements[e][i] as usize]);
                let g =
                    HexGeometry::new(&x).map_err(|m| FeError::Mesh(format!("element {e}: {m}")))?;
                geo[c as usize] = Some(g);
            }
        }
        let geo: Vec<HexGeometry> = geo
            .into_iter()
            .map(|g| g.ok_or_else(|| FeError::Mesh("unused geometry class".into())))
            .collect::<Result<_>>()?;
        let q = params.hourglass_coefficient;
        let mut k_hg = Vec::with_capacity(materials.len() * ncls);
        for m in &materials {
            let pm = m.p_wave_modulus();
            k_hg.extend(geo.iter().map(|g| q * pm * g.volume * g.bb));
        }
        let mat_index = |e: usize| {
            if mat_of.is_empty() {
                0
            } else {
                mat_of[e] as usize
            }
        };
        let mut dt_stable = f64::INFINITY;
        for e in 0..ne {
            let m = &materials[mat_index(e)];
            let l = geo[mesh.class[e] as usize].char_length;
            dt_stable = dt_stable.min(params.dt_safety * l / m.dilatational_wave_speed());
        }
        if !(dt_stable.is_finite() && dt_stable > 0.0) {
            return Err(FeError::Mesh(format!("stable time step {dt_stable:e} s")));
        }

        // lumped masses (row sum) and adjacency
        let mut mass = vec![0.0; nn];
        let mut count = vec![0u32; nn + 1];
        for (e, c) in mesh.elements.iter().enumerate() {
            let g = &geo[mesh.class[e] as usize];
            let rho = materials[mat_index(e)].density();
            for a in 0..8 {
                mass[c[a] as usize] += rho * g.node_volume[a];
                count[c[a] as usize + 1] += 1;
            }
        }
        if mass.iter().any(|&m| m.is_nan() || m <= 0.0) {
            return Err(FeError::Mesh("a node belongs to no element".into()));
        }
        let layers = mesh.layers.filter(|l| {
            l.elements_per_layer * l.element_layers == ne
                && l.nodes_per_layer * (l.element_layers + 1) == nn
                && mesh.elements.iter().enumerate().all(|(e, c)| {
                    let k = e / l.elements_per_layer;
                    c.iter().all(|&n| {
                        let n = n as usize;
                        n >= k * l.nodes_per_layer && n < (k + 2) * l.nodes_per_layer
                    })
                })
        });
        let (adj_start, adj) = if layers.is_some() {
            (Vec::new(), Vec::new())
        } else {
            for i in 0..nn {
                count[i + 1] += count[i];
            }
            let start = count.clone();
            let mut fill = count;
            let mut adj = vec![0u32; 8 * ne];
            for (e, c) in mesh.elements.iter().enumerate() {
                for a in 0..8 {
                    let n = c[a] as usize;
                    adj[fill[n] as usize] = (24 * e + a) as u32;
                    fill[n] += 1;
                }
            }
            (start, adj)
        };
        let inv_mass = mass.iter().flat_map(|m| [1.0 / m; 3]).collect();
        let mut solid = ExplicitSolid {
            geo,
            materials,
            mat_of,
            k_hg,
            k_mat: None,
            k_mat1: None,
            hg_prev: vec![[0.0; 12]; ne],
            ncls,
            inv_mass,
            damp: vec![0.0; 3 * nn],
            damped: Vec::new(),
            damped_v: Vec::new(),
            loaded: None,
            mass,
            adj_start,
            adj,
            dt_stable,
            buf: if layers.is_some() {
                Vec::new()
            } else {
                vec![0.0; 24 * ne]
            },
            layers,
            st: SolidState {
                time: 0.0,
                steps: 0,
                u: vec![0.0; 3 * nn],
                v: vec![0.0; 3 * nn],
                material: vec![M::State::default(); ne],
                external_work: 0.0,
                boundary_loss: 0.0,
            },
            f_int: vec![0.0; 3 * nn],
            f_ext: vec![0.0; 3 * nn],
            elen: vec![[0.0; 2]; ne],
            mesh,
        };
        solid.refresh()?;
        Ok(solid)
    }

    /// Replace the Flanagan-Belytschko hourglass stiffness by full 12 x 12
    /// matrices on the generalised hourglass displacements, one per
    /// (material, geometry class), index `m * classes + c` (e.g. the
    /// physical stiffness of [`crate::hourglass::enhanced_hourglass_stiffness`]).
    /// The stable step is unchanged: a physical hourglass stiffness is below
    /// the fully integrated element's.
    pub fn set_hourglass_matrices(&mut self, k: Vec<HgMatrix>) -> Result<()> {
        if k.len() != self.materials.len() * self.ncls {
            return Err(FeError::Input(format!(
                "hourglass matrices: {} given, expected materials x classes = {}",
                k.len(),
                self.materials.len() * self.ncls
            )));
        }
        if k.iter().flatten().flatten().any(|v| !v.is_finite()) {
            return Err(FeError::Input(
                "hourglass matrices: non-finite entry".into(),
            ));
        }
        self.k_mat = Some(k);
        self.refresh()
    }

    /// A second set of hourglass matrices `K1` (same layout as
    /// [`ExplicitSolid::set_hourglass_matrices`], which must be set first):
    /// each element then uses `w0 K0 + w1 K1` with its material's
    /// [`Material::hourglass_weights`], e.g. the physical hourglass
    /// stiffness of the cracked ply for a damaging one.
    pub fn set_damaged_hourglass_matrices(&mut self, k: Vec<HgMatrix>) -> Result<()> {
        let n = self.materials.len() * self.ncls;
        if self.k_mat.is_none() {
            return Err(FeError::Input(
                "damaged hourglass matrices without the undamaged ones".into(),
            ));
        }
        if k.len() != n {
            return Err(FeError::Input(format!(
                "damaged hourglass matrices: {} given, expected materials x classes = {n}",
                k.len()
            )));
        }
        if k.iter().flatten().flatten().any(|x| !x.is_finite()) {
            return Err(FeError::Input(
                "damaged hourglass matrices: non-finite entry".into(),
            ));
        }
        self.k_mat1 = Some(k);
        self.refresh()
    }

    /// Number of geometry classes.
    pub fn class_count(&self) -> usize {
        self.ncls
    }

    /// Constrain degree of freedom `dir` (0 x, 1 y, 2 z) of `node` to zero
    /// velocity (and keep its displacement): zero inverse mass.
    pub fn fix(&mut self, node: u32, dir: usize) {
        let j = 3 * node as usize + dir;
        self.inv_mass[j] = 0.0;
        self.st.v[j] = 0.0;
    }

    /// A dashpot `c` (N s/m) on degree of freedom `dir` of `node`, to ground.
    pub fn set_dashpot(&mut self, node: u32, dir: usize, c: f64) {
        let j = 3 * node as usize + dir;
        self.damp[j] = c;
        self.damped = (0..self.damp.len() as u32)
            .filter(|&j| self.damp[j as usize] != 0.0)
            .collect();
        self.damped_v = vec![[0.0; 2]; self.damped.len()];
    }

    /// The nodes that can carry external forces (ascending), so that the
    /// external work is summed over them only; by default all nodes.
    pub fn set_loaded_nodes(&mut self, nodes: &[u32]) {
        let mut n = nodes.to_vec();
        n.sort_unstable();
        n.dedup();
        self.loaded = Some(n);
    }

    /// External nodal forces (N, 3 per node), held until changed. Forces on
    /// nodes outside [`ExplicitSolid::set_loaded_nodes`] do no counted work.
    pub fn f_ext_mut(&mut self) -> &mut [f64] {
        &mut self.f_ext
    }

    /// External nodal forces (N, 3 per node).
    pub fn f_ext(&self) -> &[f64] {
        &self.f_ext
    }

    /// Add further internal forces `extra(u, f_int)` at the current
    /// displacements (after [`ExplicitSolid::refresh`] or a state restore,
    /// so that the next sub-step starts from the complete force).
    pub fn add_internal_forces<F: FnOnce(&[f64], &mut [f64])>(&mut self, extra: F) {
        extra(&self.st.u, &mut self.f_int);
    }

    /// Recompute the internal forces and element energies from the state.
    pub fn refresh(&mut self) -> Result<()> {
        if !self.compute_internal() {
            return Err(self.unstable());
        }
        Ok(())
    }

    #[inline]
    fn k_of(&self, e: usize) -> f64 {
        self.k_hg[self.mat_index(e) * self.ncls + self.mesh.class[e] as usize]
    }

    #[inline]
    fn mat_index(&self, e: usize) -> usize {
        material_of(&self.mat_of, e)
    }

    /// Internal nodal forces `f_int(u)` and element energies. Returns false
    /// if an element inverted or went non-finite.
    fn compute_internal(&mut self) -> bool {
        match self.layers {
            Some(l) => self.layered_pass(l),
            None => {
                let ok = self.element_pass();
                self.gather_forces();
                ok
            }
        }
    }

    /// Element loop of a layered mesh, assembling directly: first the even
    /// element layers in parallel (layer `2j` owns node layers `2j, 2j+1`),
    /// then the odd ones.
    fn layered_pass(&mut self, l: Layers) -> bool {
        let ok = AtomicBool::new(true);
        let (s3, q) = (3 * l.nodes_per_layer, l.elements_per_layer);
        self.f_int
            .par_chunks_mut(3 * NODE_CHUNK)
            .for_each(|c| c.fill(0.0));
        let u = &self.st.u;
        let geo = &self.geo;
        let khg = &self.k_hg;
        let kmat = self.k_mat.as_deref();
        let kmat1 = self.k_mat1.as_deref();
        let mats = &self.materials;
        let mat_of = &self.mat_of;
        let ncls = self.ncls;
        let els = &self.mesh.elements;
        let cls = &self.mesh.class;
        let avx2 = crate::hex8::avx2();
        for parity in 0..2 {
            let (_, fr) = self.f_int.split_at_mut(parity * s3);
            let (_, er) = self.elen.split_at_mut(parity * q);
            let (_, sr) = self.st.material.split_at_mut(parity * q);
            let (_, hr) = self.hg_prev.split_at_mut(parity * q);
            fr.par_chunks_mut(2 * s3)
                .zip(er.par_chunks_mut(2 * q))
                .zip(sr.par_chunks_mut(2 * q))
                .zip(hr.par_chunks_mut(2 * q))
                .enumerate()
                .for_each(|(j, (((fc, ec), sc), hc))| {
                    let layer = 2 * j + parity;
                    let base = layer * l.nodes_per_layer;
                    let mut good = true;
                    let mut f = [0.0; 24];
                    let mut k = 0;
                    while k < q {
                        // four elements at a time in lanes where the
                        // hourglass law is the scalar one (the bar): the
                        // same bits as one at a time, added in the same order
                        if kmat.is_none() && k + 4 <= q {
                            let e0 = layer * q + k;
                            let conns = [&els[e0], &els[e0 + 1], &els[e0 + 2], &els[e0 + 3]];
                            let ue = gather_u4(u, conns);
                            let mut g4 = [&geo[0]; 4];
                            let mut k4 = [0.0; 4];
                            let mut m4 = [&mats[0]; 4];
                            for l in 0..4 {
                                let e = e0 + l;
                                let cl = cls[e] as usize;
                                let m = material_of(mat_of, e);
                                g4[l] = &geo[cl];
                                k4[l] = khg[m * ncls + cl];
                                m4[l] = &mats[m];
                            }
                            let mut f4 = [[F4::default(); 8]; 3];
                            let st = &mut sc[k..k + 4];
                            let r = if avx2 {
                                // SAFETY: `avx2` is true only if the CPU has AVX2
                                unsafe { internal_forces4_avx2(g4, k4, m4, st, &ue, &mut f4) }
                            } else {
                                internal_forces4(g4, k4, m4, st, &ue, &mut f4)
                            };
                            for l in 0..4 {
                                ec[k + l] = [r[l].strain_energy, r[l].hourglass_energy];
                                good &= r[l].is_sound();
                                for a in 0..8 {
                                    let o = 3 * (conns[l][a] as usize - base);
                                    fc[o] += f4[0][a].0[l];
                                    fc[o + 1] += f4[1][a].0[l];
                                    fc[o + 2] += f4[2][a].0[l];
                                }
                            }
                            k += 4;
                            continue;
                        }
                        let e = layer * q + k;
                        let conn = &els[e];
                        let ue = gather_u(u, conn);
                        let cl = cls[e] as usize;
                        let m = material_of(mat_of, e);
                        let r = match (kmat, kmat1) {
                            (None, _) => internal_forces(
                                &geo[cl],
                                khg[m * ncls + cl],
                                &mats[m],
                                &mut sc[k],
                                &ue,
                                &mut f,
                            ),
                            (Some(km), None) => internal_forces_matrix(
                                &geo[cl],
                                &km[m * ncls + cl],
                                &mats[m],
                                &mut sc[k],
                                &ue,
                                &mut f,
                            ),
                            (Some(km), Some(k1)) => internal_forces_weighted(
                                &geo[cl],
                                &km[m * ncls + cl],
                                &k1[m * ncls + cl],
                                &mats[m],
                                &mut sc[k],
                                &ue,
                                &mut f,
                                &mut hc[k],
                            ),
                        };
                        ec[k] = [r.strain_energy, r.hourglass_energy];
                        good &= r.is_sound();
                        for a in 0..8 {
                            let o = 3 * (conn[a] as usize - base);
                            fc[o] += f[a];
                            fc[o + 1] += f[8 + a];
                            fc[o + 2] += f[16 + a];
                        }
                        k += 1;
                    }
                    if !good {
                        ok.store(false, Ordering::Relaxed);
                    }
                });
        }
        ok.load(Ordering::Relaxed)
    }

    /// Element loop: nodal forces of every element into `buf`, energies
    /// into `elen`.
    fn element_pass(&mut self) -> bool {
        let ok = AtomicBool::new(true);
        let u = &self.st.u;
        let geo = &self.geo;
        let khg = &self.k_hg;
        let kmat = self.k_mat.as_deref();
        let kmat1 = self.k_mat1.as_deref();
        let mats = &self.materials;
        let mat_of = &self.mat_of;
        let ncls = self.ncls;
        let els = &self.mesh.elements;
        let cls = &self.mesh.class;
        self.buf
            .par_chunks_mut(24 * ELEM_CHUNK)
            .zip(self.elen.par_chunks_mut(ELEM_CHUNK))
            .zip(self.st.material.par_chunks_mut(ELEM_CHUNK))
            .zip(self.hg_prev.par_chunks_mut(ELEM_CHUNK))
            .enumerate()
            .for_each(|(c, (((fb, eb), sb), hb))| {
                let mut good = true;
                for (k, (((f, en), s), qp)) in fb
                    .chunks_exact_mut(24)
                    .zip(eb.iter_mut())
                    .zip(sb.iter_mut())
                    .zip(hb.iter_mut())
                    .enumerate()
                {
                    let e = c * ELEM_CHUNK + k;
                    let ue = gather_u(u, &els[e]);
                    let cl = cls[e] as usize;
                    let m = material_of(mat_of, e);
                    let f: &mut [f64; 24] = f.try_into().expect("chunks of 24");
                    let r = match (kmat, kmat1) {
                        (None, _) => {
                            internal_forces(&geo[cl], khg[m * ncls + cl], &mats[m], s, &ue, f)
                        }
                        (Some(km), None) => internal_forces_matrix(
                            &geo[cl],
                            &km[m * ncls + cl],
                            &mats[m],
                            s,
                            &ue,
                            f,
                        ),
                        (Some(km), Some(k1)) => internal_forces_weighted(
                            &geo[cl],
                            &km[m * ncls + cl],
                            &k1[m * ncls + cl],
                            &mats[m],
                            s,
                            &ue,
                            f,
                            qp,
                        ),
                    };
                    *en = [r.strain_energy, r.hourglass_energy];
                    good &= r.is_sound();
                }
                if !good {
                    ok.store(false, Ordering::Relaxed);
                }
            });
        ok.load(Ordering::Relaxed)
    }

    fn gather_forces(&mut self) {
        let buf = &self.buf;
        let adj = &self.adj;
        let start = &self.adj_start;
        self.f_int
            .par_chunks_mut(3 * NODE_CHUNK)
            .enumerate()
            .for_each(|(c, fc)| {
                for (k, f) in fc.chunks_exact_mut(3).enumerate() {
                    let n = c * NODE_CHUNK + k;
                    let mut s = [0.0; 3];
                    for &slot in &adj[start[n] as usize..start[n + 1] as usize] {
                        let o = slot as usize;
                        s[0] += buf[o];
                        s[1] += buf[o + 8];
                        s[2] += buf[o + 16];
                    }
                    f.copy_from_slice(&s);
                }
            });
    }

    /// The error of a run that went unstable, naming the first bad element.
    fn unstable(&self) -> FeError {
        let mut msg = String::from("an element inverted or a value became non-finite");
        for (e, conn) in self.mesh.elements.iter().enumerate() {
            let ue = gather_u(&self.st.u, conn);
            let cl = self.mesh.class[e] as usize;
            let mut f = [0.0; 24];
            let mut s = self.st.material[e];
            let m = &self.materials[self.mat_index(e)];
            let j = self.mat_index(e) * self.ncls + cl;
            let r = match (&self.k_mat, &self.k_mat1) {
                (None, _) => internal_forces(&self.geo[cl], self.k_of(e), m, &mut s, &ue, &mut f),
                (Some(km), None) => {
                    internal_forces_matrix(&self.geo[cl], &km[j], m, &mut s, &ue, &mut f)
                }
                (Some(km), Some(k1)) => internal_forces_weighted(
                    &self.geo[cl],
                    &km[j],
                    &k1[j],
                    m,
                    &mut s,
                    &ue,
                    &mut f,
                    &mut self.hg_prev[e].clone(),
                ),
            };
            if !r.is_sound() {
                msg = format!(
                    "element {e}: volume ratio det(I + grad u) = {:.3e}, strain energy = {:.3e} J",
                    r.jacobian_ratio, r.strain_energy
                );
                break;
            }
        }
        FeError::Unstable {
            time: self.st.time,
            message: msg,
        }
    }

    /// One central-difference sub-step of length `dt`.
    pub fn substep(&mut self, dt: f64) -> Result<()> {
        self.substep_with(dt, |_, _| {})
    }

    /// One central-difference sub-step in which `extra(u, f_int)` adds
    /// further internal forces (e.g. [`crate::cohesive`] interfaces) at the
    /// new displacements, after the element pass and before the second
    /// half kick; they also act in the next step's first half kick, like
    /// the element forces. Energies of such forces are the caller's.
    pub fn substep_with<F: FnMut(&[f64], &mut [f64])>(
        &mut self,
        dt: f64,
        mut extra: F,
    ) -> Result<()> {
        let h = 0.5 * dt;
        for (k, &j) in self.damped.iter().enumerate() {
            self.damped_v[k][0] = self.st.v[j as usize];
        }
        {
            let (fi, fe, im, dp) = (&self.f_int, &self.f_ext, &self.inv_mass, &self.damp);
            self.st
                .u
                .par_chunks_mut(3 * NODE_CHUNK)
                .zip(self.st.v.par_chunks_mut(3 * NODE_CHUNK))
                .enumerate()
                .for_each(|(c, (uc, vc))| {
                    let j0 = 3 * c * NODE_CHUNK;
                    for (k, (u, v)) in uc.iter_mut().zip(vc.iter_mut()).enumerate() {
                        let j = j0 + k;
                        let mut f = fe[j] - fi[j];
                        if dp[j] != 0.0 {
                            f -= dp[j] * *v;
                        }
                        let vh = *v + h * im[j] * f;
                        *v = vh;
                        *u += dt * vh;
                    }
                });
        }
        // work of the held external forces over the drift, f . dt v(n+1/2)
        let mut w = 0.0;
        match &self.loaded {
            Some(nodes) => {
                for &n in nodes {
                    let j = 3 * n as usize;
                    for i in 0..3 {
                        w += self.f_ext[j + i] * dt * self.st.v[j + i];
                    }
                }
            }
            None => {
                for (f, v) in self.f_ext.iter().zip(&self.st.v) {
                    w += f * dt * v;
                }
            }
        }
        self.st.external_work += w;
        for (k, &j) in self.damped.iter().enumerate() {
            self.damped_v[k][1] = self.st.v[j as usize];
        }
        if !self.compute_internal() {
            self.st.time += dt;
            return Err(self.unstable());
        }
        extra(&self.st.u, &mut self.f_int);
        {
            let (fi, fe, im, dp) = (&self.f_int, &self.f_ext, &self.inv_mass, &self.damp);
            self.st
                .v
                .par_chunks_mut(3 * NODE_CHUNK)
                .enumerate()
                .for_each(|(c, vc)| {
                    let j0 = 3 * c * NODE_CHUNK;
                    for (k, v) in vc.iter_mut().enumerate() {
                        let j = j0 + k;
                        let m = im[j];
                        let vh = *v + h * m * (fe[j] - fi[j]);
                        *v = if dp[j] != 0.0 {
                            vh / (1.0 + h * m * dp[j])
                        } else {
                            vh
                        };
                    }
                });
        }
        // dashpot dissipation, c (v(n) + v(n+1)) / 2 . dt v(n+1/2)
        let mut b = 0.0;
        for (k, &j) in self.damped.iter().enumerate() {
            let j = j as usize;
            let vn1 = self.st.v[j];
            b += self.damp[j] * 0.5 * (self.damped_v[k][0] + vn1) * dt * self.damped_v[k][1];
        }
        self.st.boundary_loss += b;
        self.st.time += dt;
        self.st.steps += 1;
        Ok(())
    }

    /// Advance to `t_end` in equal sub-steps no longer than the stable step.
    /// Does nothing if `t_end <= time()`.
    pub fn advance(&mut self, t_end: f64) -> Result<()> {
        if !t_end.is_finite() {
            return Err(FeError::Input(format!(
                "advance to non-finite time {t_end}"
            )));
        }
        let span = t_end - self.st.time;
        if span <= 0.0 {
            return Ok(());
        }
        let n = (span / self.dt_stable).ceil().max(1.0) as u64;
        let dt = span / n as f64;
        for _ in 0..n {
            self.substep(dt)?;
        }
        self.st.time = t_end;
        Ok(())
    }

    /// Energies at the current time.
    pub fn energies(&self) -> Energies {
        let mut ke = 0.0;
        for (n, m) in self.mass.iter().enumerate() {
            let v = &self.st.v[3 * n..3 * n + 3];
            ke += 0.5 * m * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        }
        let (mut se, mut hg) = (0.0, 0.0);
        for e in &self.elen {
            se += e[0];
            hg += e[1];
        }
        let mut dis = 0.0;
        for (e, s) in self.st.material.iter().enumerate() {
            let d = self.materials[self.mat_index(e)].dissipated(s);
            if d != 0.0 {
                dis += d * self.geo[self.mesh.class[e] as usize].volume;
            }
        }
        Energies {
            kinetic: ke,
            strain: se,
            hourglass: hg,
            external_work: self.st.external_work,
            boundary_loss: self.st.boundary_loss,
            dissipated: dis,
        }
    }

    /// Current time (s).
    pub fn time(&self) -> f64 {
        self.st.time
    }
    /// Sub-steps taken so far.
    pub fn steps(&self) -> u64 {
        self.st.steps
    }
    /// Stable time step (s), safety factor included.
    pub fn dt_stable(&self) -> f64 {
        self.dt_stable
    }
    /// The mesh.
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }
    /// Element geometry by class.
    pub fn geometry(&self) -> &[HexGeometry] {
        &self.geo
    }
    /// Geometry of element `e`.
    pub fn element_geometry(&self, e: usize) -> &HexGeometry {
        &self.geo[self.mesh.class[e] as usize]
    }
    /// The materials.
    pub fn materials(&self) -> &[M] {
        &self.materials
    }
    /// Material of element `e`.
    pub fn element_material(&self, e: usize) -> &M {
        &self.materials[self.mat_index(e)]
    }
    /// Number of elements.
    pub fn element_count(&self) -> usize {
        self.mesh.elements.len()
    }
    /// Lumped nodal masses (kg).
    pub fn mass(&self) -> &[f64] {
        &self.mass
    }
    /// Total mass (kg).
    pub fn total_mass(&self) -> f64 {
        self.mass.iter().sum()
    }
    /// Nodal displacements (3 per node).
    pub fn displacements(&self) -> &[f64] {
        &self.st.u
    }
    /// Nodal velocities (3 per node).
    pub fn velocities(&self) -> &[f64] {
        &self.st.v
    }
    /// Internal nodal forces at the current displacements (3 per node).
    pub fn internal_forces(&self) -> &[f64] {
        &self.f_int
    }
    /// Strain and hourglass energy of each element at the current time (J).
    pub fn element_energies(&self) -> &[[f64; 2]] {
        &self.elen
    }
    /// Set displacements and velocities directly (3 per node), e.g. for a patch test.
    pub fn set_motion(&mut self, u: &[f64], v: &[f64]) -> Result<()> {
        if u.len() != self.st.u.len() || v.len() != self.st.v.len() {
            return Err(FeError::Input("set_motion: wrong lengths".into()));
        }
        self.st.u.copy_from_slice(u);
        self.st.v.copy_from_slice(v);
        self.refresh()
    }
    /// The dynamic state.
    pub fn state(&self) -> &SolidState<M::State> {
        &self.st
    }
    /// Replace the dynamic state by one taken from a solid with the same
    /// mesh and materials; the derived arrays are recomputed, so the run
    /// continues bit for bit.
    pub fn set_state(&mut self, st: SolidState<M::State>) -> Result<()> {
        if st.u.len() != self.st.u.len()
            || st.v.len() != self.st.v.len()
            || st.material.len() != self.st.material.len()
        {
            return Err(FeError::Input("state of a different mesh".into()));
        }
        // recompute the forces without advancing the history twice
        let history = st.material.clone();
        self.st = st;
        let r = self.refresh();
        self.st.material = history;
        r
    }
}

#[inline(always)]
fn gather_u(u: &[f64], conn: &[u32; 8]) -> [[f64; 8]; 3] {
    let mut ue = [[0.0; 8]; 3];
    for a in 0..8 {
        let n = 3 * conn[a] as usize;
        ue[0][a] = u[n];
        ue[1][a] = u[n + 1];
        ue[2][a] = u[n + 2];
    }
    ue
}

/// Index of element `e`'s material: `mat_of[e]`, or 0 when every element
/// has the one material (`mat_of` empty).
#[inline(always)]
fn material_of(mat_of: &[u16], e: usize) -> usize {
    if mat_of.is_empty() {
        0
    } else {
        mat_of[e] as usize
    }
}

/// The nodal displacements of four elements, one per lane (see
/// `hex8::internal_forces4`).
#[inline(always)]
fn gather_u4(u: &[f64], conn: [&[u32; 8]; 4]) -> [[F4; 8]; 3] {
    let mut ue = [[F4::default(); 8]; 3];
    for a in 0..8 {
        let n = [
            3 * conn[0][a] as usize,
            3 * conn[1][a] as usize,
            3 * conn[2][a] as usize,
            3 * conn[3][a] as usize,
        ];
        for (i, ui) in ue.iter_mut().enumerate() {
            ui[a] = F4([u[n[0] + i], u[n[1] + i], u[n[2] + i], u[n[3] + i]]);
        }
    }
    ue
}
