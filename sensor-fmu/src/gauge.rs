//! The strain gauge: `F = E A <eps_zz>` at a station `x` below the impact
//! face, `<eps_zz>` the mean axial strain over the cross-section there, as a
//! full bridge of gauges around the bar reads it (data.md section 2).

use serde::{Deserialize, Serialize};

use crate::mesh::Mesh;
use fe::hex8::HexGeometry;

/// A gauge station: the elements around the plane `z = -x` with their weights.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Gauge {
    /// Distance from the impact face (m).
    pub distance: f64,
    /// `(element, weight)`: weight `w_e = hat_e V_e / h_e` with
    /// `hat_e = max(0, 1 - |z_e - z_g| / h_e)` (`z_e` centroid, `h_e` axial
    /// extent): the area-weighted mean over the section, linearly
    /// interpolated between the two element layers that bracket the station.
    pub elements: Vec<(u32, f64)>,
    /// Sum of the weights.
    pub weight: f64,
    /// `E A`: Young's modulus times the section area of the bar (N).
    pub ea: f64,
}

impl Gauge {
    /// Gauge at `distance` below the face of a prismatic bar of section `area`.
    pub fn new(mesh: &Mesh, geo: &[HexGeometry], distance: f64, youngs: f64, area: f64) -> Gauge {
        let zg = -distance;
        let mut elements = Vec::new();
        let mut weight = 0.0;
        for (e, c) in mesh.elements.iter().enumerate() {
            let (mut lo, mut hi, mut zc) = (f64::INFINITY, f64::NEG_INFINITY, 0.0);
            for &n in c {
                let z = mesh.nodes[n as usize][2];
                lo = lo.min(z);
                hi = hi.max(z);
                zc += 0.125 * z;
            }
            let h = hi - lo;
            if h <= 0.0 {
                continue;
            }
            let hat = 1.0 - (zc - zg).abs() / h;
            if hat > 0.0 {
                let w = hat * geo[mesh.class[e] as usize].volume / h;
                elements.push((e as u32, w));
                weight += w;
            }
        }
        Gauge {
            distance,
            elements,
            weight,
            ea: youngs * area,
        }
    }

    /// Gauge force (N, compressive positive) from the nodal displacements `u` (3 per node).
    pub fn read(&self, mesh: &Mesh, geo: &[HexGeometry], u: &[f64]) -> f64 {
        if self.weight <= 0.0 {
            return 0.0;
        }
        let mut s = 0.0;
        for &(e, w) in &self.elements {
            let g = &geo[mesh.class[e as usize] as usize];
            let c = &mesh.elements[e as usize];
            let mut ezz = 0.0;
            for a in 0..8 {
                ezz += u[3 * c[a] as usize + 2] * g.b[2][a];
            }
            s += w * ezz;
        }
        -self.ea * s / self.weight
    }
}
