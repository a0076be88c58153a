//! Surfaces of a mesh: the planar face a target offers as its contact
//! surface (docs/interface.md) or where a boundary condition acts.

use serde::{Deserialize, Serialize};

use crate::error::{FeError, Result};
use crate::hex8::FACES;
use crate::mesh::Mesh;

/// A planar face of a mesh: its nodes, facets and nodal areas.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Face {
    /// Global node indices, ascending.
    pub nodes: Vec<u32>,
    /// Facets as local indices into `nodes`, counter-clockwise seen from
    /// outside the body (outward right-hand normal).
    pub facets: Vec<[u32; 4]>,
    /// Consistent tributary area `int N_I dA` of each node (m^2).
    pub node_area: Vec<f64>,
    /// Total area (m^2).
    pub area: f64,
}

/// The planar face of the mesh at its top (`z = zmax`, `top = true`) or
/// bottom (`z = zmin`): every element face whose four nodes lie in that
/// plane, oriented with the outward normal, and the consistent nodal areas
/// `int N_I dA` (2x2 Gauss on each bilinear quad).
pub fn plane_face(mesh: &Mesh, top: bool) -> Result<Face> {
    let (mut zmin, mut zmax) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut span = 0.0f64;
    for p in &mesh.nodes {
        zmin = zmin.min(p[2]);
        zmax = zmax.max(p[2]);
        span = span.max(p[0].abs()).max(p[1].abs());
    }
    let tol = 1e-9 * (zmax - zmin).max(span).max(f64::MIN_POSITIVE);
    let z0 = if top { zmax } else { zmin };
    let on: Vec<bool> = mesh
        .nodes
        .iter()
        .map(|p| (p[2] - z0).abs() <= tol)
        .collect();
    let nodes: Vec<u32> = (0..mesh.nodes.len() as u32)
        .filter(|&i| on[i as usize])
        .collect();
    let mut local = vec![u32::MAX; mesh.nodes.len()];
    for (k, &n) in nodes.iter().enumerate() {
        local[n as usize] = k as u32;
    }
    let mut facets = Vec::new();
    for e in &mesh.elements {
        for f in FACES.iter() {
            let g = [e[f[0]], e[f[1]], e[f[2]], e[f[3]]];
            if g.iter().all(|&n| on[n as usize]) {
                let p: [[f64; 3]; 4] = std::array::from_fn(|i| mesh.nodes[g[i] as usize]);
                let d1 = [p[2][0] - p[0][0], p[2][1] - p[0][1]];
                let d2 = [p[3][0] - p[1][0], p[3][1] - p[1][1]];
                let nz = d1[0] * d2[1] - d1[1] * d2[0];
                let want_up = top;
                let mut l = [
                    local[g[0] as usize],
                    local[g[1] as usize],
                    local[g[2] as usize],
                    local[g[3] as usize],
                ];
                if (nz > 0.0) != want_up {
                    l.swap(1, 3);
                }
                facets.push(l);
            }
        }
    }
    if facets.is_empty() {
        return Err(FeError::Mesh(format!(
            "no facets on the {} face",
            if top { "top" } else { "bottom" }
        )));
    }
    // consistent nodal areas, 2x2 Gauss on the bilinear quad
    let mut node_area = vec![0.0; nodes.len()];
    let g = 1.0 / 3f64.sqrt();
    let corners = [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]];
    for f in &facets {
        let p: [[f64; 3]; 4] = std::array::from_fn(|i| mesh.nodes[nodes[f[i] as usize] as usize]);
        for gp in corners.iter() {
            let (s, t) = (gp[0] * g, gp[1] * g);
            let mut xs = [0.0; 3];
            let mut xt = [0.0; 3];
            let mut n = [0.0; 4];
            for (a, c) in corners.iter().enumerate() {
                n[a] = 0.25 * (1.0 + c[0] * s) * (1.0 + c[1] * t);
                for i in 0..3 {
                    xs[i] += 0.25 * c[0] * (1.0 + c[1] * t) * p[a][i];
                    xt[i] += 0.25 * c[1] * (1.0 + c[0] * s) * p[a][i];
                }
            }
            let cr = [
                xs[1] * xt[2] - xs[2] * xt[1],
                xs[2] * xt[0] - xs[0] * xt[2],
                xs[0] * xt[1] - xs[1] * xt[0],
            ];
            let da = (cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]).sqrt();
            for a in 0..4 {
                node_area[f[a] as usize] += n[a] * da;
            }
        }
    }
    let area = node_area.iter().sum();
    Ok(Face {
        nodes,
        facets,
        node_area,
        area,
    })
}
