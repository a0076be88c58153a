//! The contact-pressure map of the target face over time: the reference
//! document's "temporal-space force sensor" (section 7), computed from the
//! co-simulation interface.
//!
//! ```text
//! target surface.x (t = 0) + surface.facets ──> nodal areas (quad area / 4 per node)
//!                                           └─> ring of each node by radius from the axis
//! projectile surface.f (every CSV row)     ──> p(ring, t) = sum over the ring of -f_z
//!                                                           / sum of its nodal areas
//! ```
//!
//! The ring area is the sum of the nodal areas of its nodes, so a uniform
//! pressure `p` (nodal forces `p · A_node`) maps to exactly `p` in every
//! ring, and `sum_rings p · A_ring` is the total compressive force.
//! Output: `DIR/pressure_map.csv` (`time_s`, then one column per ring,
//! `p_r<centre radius>m_Pa`), compressive positive.

use std::path::{Path, PathBuf};

use crate::cosim::observers::CsvSink;
use crate::cosim::{Execution, Observer, Values, VarRef};
use crate::error::{Error, Result};

/// Rings of surface nodes by radius from the impact axis (x = y = 0).
#[derive(Debug, Clone, PartialEq)]
pub struct Rings {
    /// Ring of each node (index into `centres`).
    pub ring_of_node: Vec<usize>,
    /// Centre radius of each ring, m.
    pub centres: Vec<f64>,
    /// Inner and outer radius of each ring, m.
    pub edges: Vec<(f64, f64)>,
    /// Area of each ring (sum of its nodal areas), m².
    pub areas: Vec<f64>,
}

/// Area of a planar or warped quadrilateral (half the cross product of
/// its diagonals); a triangle repeats its last node.
fn quad_area(p: [[f64; 3]; 4]) -> f64 {
    let d1 = [p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]];
    let d2 = [p[3][0] - p[1][0], p[3][1] - p[1][1], p[3][2] - p[1][2]];
    let c = [
        d1[1] * d2[2] - d1[2] * d2[1],
        d1[2] * d2[0] - d1[0] * d2[2],
        d1[0] * d2[1] - d1[1] * d2[0],
    ];
    0.5 * (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt()
}

/// Nodal areas: each facet gives a quarter of its area to each of its
/// four corners (a triangle, last node repeated, gives its repeated node
/// two quarters). `x`: 3·Nn coordinates, `facets`: 4·Nf node indices.
pub fn nodal_areas(x: &[f64], facets: &[i32]) -> std::result::Result<Vec<f64>, String> {
    let nn = x.len() / 3;
    let mut a = vec![0.0; nn];
    for (k, f) in facets.chunks_exact(4).enumerate() {
        let mut p = [[0.0; 3]; 4];
        for (c, &n) in f.iter().enumerate() {
            let n = usize::try_from(n)
                .ok()
                .filter(|&n| n < nn)
                .ok_or_else(|| format!("facet {k} names node {n}; the surface has {nn} nodes"))?;
            p[c] = [x[3 * n], x[3 * n + 1], x[3 * n + 2]];
        }
        let q = quad_area(p) / 4.0;
        for &n in f {
            a[n as usize] += q;
        }
    }
    Ok(a)
}

/// Default ring count for `nn` surface nodes: about `sqrt(nn / pi)` (the
/// number of node layers from the centre to the rim of a circular mesh).
pub fn default_rings(nn: usize) -> usize {
    ((nn as f64 / std::f64::consts::PI).sqrt().round() as usize).max(1)
}

impl Rings {
    /// Bin nodes into `n` rings of equal width from the axis to the
    /// outermost node. Rings without node area are dropped.
    pub fn new(x: &[f64], facets: &[i32], n: usize) -> std::result::Result<Self, String> {
        let areas_n = nodal_areas(x, facets)?;
        let nn = areas_n.len();
        if nn == 0 {
            return Err("the surface has no nodes".into());
        }
        let r: Vec<f64> = (0..nn).map(|i| x[3 * i].hypot(x[3 * i + 1])).collect();
        let rmax = r.iter().copied().fold(0.0_f64, f64::max);
        let n = n.max(1);
        let w = if rmax > 0.0 { rmax / n as f64 } else { 1.0 };
        let bin = |ri: f64| ((ri / w) as usize).min(n - 1);
        let mut area = vec![0.0; n];
        for i in 0..nn {
            area[bin(r[i])] += areas_n[i];
        }
        // Keep rings with area; renumber.
        let mut new_index = vec![usize::MAX; n];
        let (mut centres, mut edges, mut areas) = (Vec::new(), Vec::new(), Vec::new());
        for k in 0..n {
            if area[k] > 0.0 {
                new_index[k] = centres.len();
                centres.push((k as f64 + 0.5) * w);
                edges.push((k as f64 * w, (k + 1) as f64 * w));
                areas.push(area[k]);
            }
        }
        if centres.is_empty() {
            return Err("the surface facets have no area".into());
        }
        // A node with no area of its own (on no facet) joins the nearest kept ring.
        let ring_of_node = r
            .iter()
            .map(|&ri| {
                let k = new_index[bin(ri)];
                if k != usize::MAX {
                    k
                } else {
                    centres
                        .iter()
                        .enumerate()
                        .min_by(|a, b| (a.1 - ri).abs().total_cmp(&(b.1 - ri).abs()))
                        .map(|(j, _)| j)
                        .unwrap_or(0)
                }
            })
            .collect();
        Ok(Rings {
            ring_of_node,
            centres,
            edges,
            areas,
        })
    }

    /// Ring pressures (Pa, compressive positive) from nodal forces on the
    /// target `f` (3·Nn, N): `sum(-f_z) / ring area`.
    pub fn pressures(&self, f: &[f64]) -> Vec<f64> {
        let mut p = vec![0.0; self.centres.len()];
        for (i, &k) in self.ring_of_node.iter().enumerate() {
            if let Some(fz) = f.get(3 * i + 2) {
                p[k] -= fz;
            }
        }
        for (p, a) in p.iter_mut().zip(&self.areas) {
            *p /= a;
            if *p == 0.0 {
                *p = 0.0; // no negative zero in the file
            }
        }
        p
    }

    /// CSV header: `time_s,p_r0.0040m_Pa,...`.
    pub fn header(&self) -> String {
        self.header_fields().join(",")
    }

    /// The header's fields.
    pub fn header_fields(&self) -> Vec<String> {
        std::iter::once("time_s".to_string())
            .chain(self.centres.iter().map(|c| format!("p_r{c:.4}m_Pa")))
            .collect()
    }
}

/// Writes `pressure_map.csv` every `interval_ticks` base steps.
pub struct PressureMapObserver {
    path: PathBuf,
    tmp: PathBuf,
    target: String,
    rings_wanted: Option<usize>,
    interval_ticks: u64,
    refs: Option<(VarRef, VarRef, VarRef)>,
    rings: Option<Rings>,
    out: Option<CsvSink>,
    /// Rows written.
    pub rows: u64,
    /// Why no map is written (a bad surface must not stop the run).
    pub error: Option<String>,
}

impl PressureMapObserver {
    /// `target`: the component owning the surface; the forces are the
    /// projectile's `surface.f`.
    pub fn new(path: &Path, target: &str, rings: Option<usize>, interval_ticks: u64) -> Self {
        let mut tmp = path.as_os_str().to_owned();
        tmp.push(".tmp");
        PressureMapObserver {
            path: path.to_path_buf(),
            tmp: PathBuf::from(tmp),
            target: target.to_string(),
            rings_wanted: rings,
            interval_ticks: interval_ticks.max(1),
            refs: None,
            rings: None,
            out: None,
            rows: 0,
            error: None,
        }
    }

    /// The rings (after the first observation).
    pub fn rings(&self) -> Option<&Rings> {
        self.rings.as_ref()
    }

    /// Flush and move the file into place.
    pub fn finish(&mut self) -> Result<()> {
        if let Some(mut w) = self.out.take() {
            w.flush()?;
            drop(w);
            std::fs::rename(&self.tmp, &self.path).map_err(|e| Error::io(&self.path, e))?;
        }
        Ok(())
    }
}

/// Checkpoint and resume (`crate::checkpoint`).
impl PressureMapObserver {
    /// Flush and say where the file stands (`None`: no file).
    pub fn checkpoint(&mut self) -> Result<Option<crate::cosim::observers::CsvMark>> {
        let Some(w) = &mut self.out else {
            return Ok(None);
        };
        let bytes = w.flush()?;
        Ok(Some(crate::cosim::observers::CsvMark {
            bytes,
            rows: self.rows,
        }))
    }

    /// Continue the map of an interrupted run. `exec` must be initialised
    /// and not yet restored (its surface is the reference configuration
    /// the rings are built from, as at the first observation).
    pub fn resume(
        &mut self,
        exec: &Execution,
        mark: Option<crate::cosim::observers::CsvMark>,
    ) -> Result<()> {
        let mut aside = self.path.as_os_str().to_owned();
        aside.push(".resume");
        let aside = PathBuf::from(aside);
        let old = [&self.tmp, &self.path].into_iter().find(|p| p.is_file());
        if let Some(old) = old {
            std::fs::rename(old, &aside).map_err(|e| Error::io(&aside, e))?;
        }
        // The rings, as the first observation builds them (it also writes
        // the header and the t = 0 row to a new file, dropped here).
        self.observe(exec)?;
        if let Some(mut w) = self.out.take() {
            w.flush()?;
        }
        let _ = std::fs::remove_file(&self.tmp);
        self.rows = 0;
        if let (Some(mark), true) = (mark, aside.is_file()) {
            std::fs::rename(&aside, &self.tmp).map_err(|e| Error::io(&self.tmp, e))?;
            self.out = Some(CsvSink::append(&self.path, &self.tmp, mark)?);
            self.rows = mark.rows;
        }
        Ok(())
    }
}

fn reals(v: &Values) -> &[f64] {
    match v {
        Values::Real(x) => x,
        _ => &[],
    }
}

impl Observer for PressureMapObserver {
    fn start(&mut self, exec: &mut Execution) -> Result<()> {
        use crate::mapping::vars;
        let x = exec.var_ref(&self.target, vars::SURFACE_X)?;
        let facets = exec.var_ref(&self.target, vars::SURFACE_FACETS)?;
        let f = exec.var_ref("projectile", vars::SURFACE_F)?;
        for r in [x, facets, f] {
            exec.watch(r);
        }
        self.refs = Some((x, facets, f));
        Ok(())
    }

    fn observe(&mut self, exec: &Execution) -> Result<()> {
        let Some((x, facets, f)) = self.refs else {
            return Ok(());
        };
        if self.rings.is_none() {
            // First observation (t = 0): the reference configuration.
            let xs = reals(exec.value(x));
            let fs: Vec<i32> = match exec.value(facets) {
                Values::Int(v) => v.clone(),
                _ => Vec::new(),
            };
            let n = self
                .rings_wanted
                .unwrap_or_else(|| default_rings(xs.len() / 3));
            let rings = match Rings::new(xs, &fs, n) {
                Ok(r) => r,
                Err(m) => {
                    self.error = Some(format!("no pressure map: {m}"));
                    self.refs = None;
                    return Ok(());
                }
            };
            self.out = Some(CsvSink::create(&self.tmp, rings.header_fields())?);
            self.rings = Some(rings);
        }
        if !exec.ticks().is_multiple_of(self.interval_ticks) {
            return Ok(());
        }
        let rings = self.rings.as_ref().expect("set above");
        let p = rings.pressures(reals(exec.value(f)));
        if let Some(w) = &mut self.out {
            w.row(exec.time(), p)?;
        }
        self.rows += 1;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A square n × n grid of quads of side h, centred on the axis, z = 0.
    fn grid(n: usize, h: f64) -> (Vec<f64>, Vec<i32>) {
        let mut x = Vec::new();
        let off = n as f64 * h / 2.0;
        for j in 0..=n {
            for i in 0..=n {
                x.extend([i as f64 * h - off, j as f64 * h - off, 0.0]);
            }
        }
        let id = |i: usize, j: usize| (j * (n + 1) + i) as i32;
        let mut f = Vec::new();
        for j in 0..n {
            for i in 0..n {
                f.extend([id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
        (x, f)
    }

    #[test]
    fn nodal_areas_sum_to_the_surface_area() {
        let (x, f) = grid(6, 0.01);
        let a = nodal_areas(&x, &f).unwrap();
        let total: f64 = a.iter().sum();
        assert!((total - 36e-4).abs() < 1e-15, "{total}");
        // corner node: a quarter of one quad; interior: one full quad
        assert!((a[0] - 0.25e-4).abs() < 1e-18);
        assert!((a[8] - 1e-4).abs() < 1e-18);
        assert!(nodal_areas(&x, &[0, 1, 2, 999]).is_err());
    }

    #[test]
    fn uniform_load_gives_the_pressure_exactly_in_every_ring() {
        let (x, f) = grid(8, 0.005);
        let rings = Rings::new(&x, &f, 5).unwrap();
        let a = nodal_areas(&x, &f).unwrap();
        let p = 2.5e6;
        let force: Vec<f64> = a.iter().flat_map(|&ai| [0.0, 0.0, -p * ai]).collect();
        let ps = rings.pressures(&force);
        assert_eq!(ps.len(), rings.centres.len());
        for v in &ps {
            assert!((v - p).abs() <= 1e-9 * p, "{v}");
        }
        // total force = sum p A
        let total: f64 = ps.iter().zip(&rings.areas).map(|(p, a)| p * a).sum();
        let area: f64 = a.iter().sum();
        assert!((total - p * area).abs() < 1e-6 * p * area);
        assert!(rings.header().starts_with("time_s,p_r0.00"));
    }

    #[test]
    fn a_central_point_load_lands_in_the_first_ring() {
        let (x, f) = grid(4, 0.01);
        let rings = Rings::new(&x, &f, 3).unwrap();
        let a = nodal_areas(&x, &f).unwrap();
        let centre = 12; // node (2, 2) of a 5 x 5 grid
        assert!(x[3 * centre].abs() < 1e-15 && x[3 * centre + 1].abs() < 1e-15);
        let mut force = vec![0.0; x.len()];
        force[3 * centre + 2] = -100.0;
        let ps = rings.pressures(&force);
        assert_eq!(rings.ring_of_node[centre], 0);
        assert!((ps[0] - 100.0 / rings.areas[0]).abs() < 1e-9);
        assert!(ps[1..].iter().all(|&v| v == 0.0));
        assert!(rings.areas[0] >= a[centre]);
        assert_eq!(default_rings(89), 5);
    }
}
