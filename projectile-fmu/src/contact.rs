//! Penalty contact between the particles and the target: the built-in rigid
//! plane `z = 0` (outward normal `+z`), or the target's quadrilateral facets
//! (docs/interface.md).
//!
//! A particle is in contact when its centre is closer than the contact
//! distance `d0` (default `dx/2`, the particle's half-width) to the surface,
//! measured along the surface's outward normal: gap `g < d0`. The penalty
//! force on the particle is `k (d0 - g) n`, with `k = penalty_scale * m
//! (c / dx)^2`: the spring's natural frequency `sqrt(k/m) = c/dx` is that of
//! the SPH lattice, so the CFL time step that is stable for the solid is
//! stable for the contact (`omega dt = cfl h / dx <= 0.3`), and penetration
//! at 70 m/s stays below 2% of `dx` (`v dx / c`). The stored energy is
//! `k (d0 - g)^2 / 2`. On the facets the opposite force goes to the facet's
//! nodes with the bilinear shape functions at the projection point, so the
//! nodal forces sum to minus the particle forces (to round-off).

use crate::particles::V3;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Which surface the particles contact.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub enum Target {
    /// The rigid plane `z = 0`.
    RigidWall,
    /// The target's facets.
    Surface(Box<FacetSurface>),
}

/// The target's contact surface: quads with moving nodes.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FacetSurface {
    /// Connectivity, 0-based, counter-clockwise seen from outside.
    pub facets: Vec<[u32; 4]>,
    /// Node positions at the start of the current communication window (m).
    pub x0: Vec<V3>,
    /// Node velocities over the window (m/s).
    pub vel: Vec<V3>,
    /// Start time of the window (s).
    pub t0: f64,
    /// Current node positions (m).
    pub x: Vec<V3>,
    /// Nodal forces of the last evaluation (N), acting on the target.
    pub f: Vec<V3>,
    // 2-D bin grid over the facets' (x, y) bounding boxes
    bin_lo: [f64; 2],
    bin_size: f64,
    bin_dims: [usize; 2],
    bin_start: Vec<u32>,
    bin_fill: Vec<u32>,
    bin_items: Vec<u32>,
    /// Per particle: facet in contact (`u32::MAX` none) and shape weights.
    hit: Vec<u32>,
    weights: Vec<[f64; 4]>,
}

impl FacetSurface {
    /// A surface from connectivity and node positions/velocities; checks indices.
    pub fn new(
        facets: Vec<[u32; 4]>,
        x: Vec<V3>,
        vel: Vec<V3>,
        n_particles: usize,
    ) -> Result<Self, String> {
        let nn = x.len();
        if vel.len() != nn {
            return Err(format!(
                "surface.v has {} nodes, surface.x has {nn}",
                vel.len()
            ));
        }
        for (k, f) in facets.iter().enumerate() {
            if f.iter().any(|&n| n as usize >= nn) {
                return Err(format!(
                    "facet {k} = {f:?}: node indices must be in 0..{nn}"
                ));
            }
        }
        let s = FacetSurface {
            facets,
            x0: x.clone(),
            vel,
            t0: 0.0,
            f: vec![[0.0; 3]; nn],
            x,
            bin_lo: [0.0; 2],
            bin_size: 1.0,
            bin_dims: [1, 1],
            bin_start: Vec::new(),
            bin_fill: Vec::new(),
            bin_items: Vec::new(),
            hit: vec![u32::MAX; n_particles],
            weights: vec![[0.0; 4]; n_particles],
        };
        for k in 0..s.facets.len() {
            let a = s.facet_area(k);
            if a.is_nan() || a <= 0.0 {
                return Err(format!(
                    "facet {k} = {:?} is degenerate (area {a:e} m^2)",
                    s.facets[k]
                ));
            }
        }
        Ok(s)
    }

    fn facet_area(&self, k: usize) -> f64 {
        let f = self.facets[k];
        let p: Vec<V3> = f.iter().map(|&n| self.x[n as usize]).collect();
        let d1 = sub(p[2], p[0]);
        let d2 = sub(p[3], p[1]);
        0.5 * norm(cross(d1, d2))
    }

    /// Start a communication window at `t0` with node positions and velocities.
    pub fn set_window(&mut self, t0: f64, x: &[f64], v: &[f64]) {
        for (n, p) in self.x0.iter_mut().enumerate() {
            *p = [x[3 * n], x[3 * n + 1], x[3 * n + 2]];
        }
        for (n, p) in self.vel.iter_mut().enumerate() {
            *p = [v[3 * n], v[3 * n + 1], v[3 * n + 2]];
        }
        self.t0 = t0;
        self.x.copy_from_slice(&self.x0);
    }

    /// Move the nodes rigidly with the window velocities to time `t`.
    pub fn move_to(&mut self, t: f64) {
        let dt = t - self.t0;
        for n in 0..self.x.len() {
            for d in 0..3 {
                self.x[n][d] = self.x0[n][d] + self.vel[n][d] * dt;
            }
        }
    }

    fn rebuild_bins(&mut self, reach: f64) {
        let nf = self.facets.len();
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        let mut size: f64 = 0.0;
        for f in &self.facets {
            let (flo, fhi) = bbox(f, &self.x);
            for d in 0..2 {
                lo[d] = lo[d].min(flo[d] - reach);
                hi[d] = hi[d].max(fhi[d] + reach);
            }
            size = size.max(fhi[0] - flo[0]).max(fhi[1] - flo[1]);
        }
        let size = (size + 2.0 * reach).max(1e-9);
        let dims = [
            (((hi[0] - lo[0]) / size) as usize + 1).min(4096),
            (((hi[1] - lo[1]) / size) as usize + 1).min(4096),
        ];
        let size = size
            .max((hi[0] - lo[0]) / dims[0] as f64)
            .max((hi[1] - lo[1]) / dims[1] as f64);
        self.bin_lo = lo;
        self.bin_size = size;
        self.bin_dims = dims;
        let nb = dims[0] * dims[1];
        self.bin_start.clear();
        self.bin_start.resize(nb + 1, 0);
        self.bin_fill.clear();
        self.bin_fill.resize(nb, 0);
        let cell = |v: f64, d: usize| -> usize {
            (((v - lo[d]) / size).max(0.0) as usize).min(dims[d] - 1)
        };
        for pass in 0..2 {
            for k in 0..nf {
                let (flo, fhi) = bbox(&self.facets[k], &self.x);
                for cy in cell(flo[1] - reach, 1)..=cell(fhi[1] + reach, 1) {
                    for cx in cell(flo[0] - reach, 0)..=cell(fhi[0] + reach, 0) {
                        let b = cy * dims[0] + cx;
                        if pass == 0 {
                            self.bin_start[b + 1] += 1;
                        } else {
                            let s = (self.bin_start[b] + self.bin_fill[b]) as usize;
                            self.bin_items[s] = k as u32;
                            self.bin_fill[b] += 1;
                        }
                    }
                }
            }
            if pass == 0 {
                for b in 0..nb {
                    self.bin_start[b + 1] += self.bin_start[b];
                }
                let total = self.bin_start[nb] as usize;
                if self.bin_items.len() < total {
                    self.bin_items.resize(total, 0);
                }
            }
        }
    }
}

/// Contact parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContactParams {
    /// Contact distance `d0` (m).
    pub distance: f64,
    /// Penalty stiffness per unit particle mass, `k/m` (1/s^2).
    pub stiffness_per_mass: f64,
    /// Normal viscous damping as a fraction of critical, `c = 2 zeta sqrt(k m)`
    /// (0 = perfectly elastic contact). The force never pulls (`F >= 0`).
    pub damping_ratio: f64,
}

/// Result of one contact evaluation.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct ContactEval {
    /// Sum of the contact forces on the particles (N).
    pub force: V3,
    /// Stored penalty energy (J).
    pub energy: f64,
    /// Power dissipated by the contact damper (W).
    pub damping_power: f64,
    /// Particles in contact.
    pub n_contact: usize,
    /// Smallest gap of a particle in contact (m; +inf if none; negative =
    /// the centre crossed the surface), and the particle.
    pub worst_gap: f64,
    pub worst_particle: usize,
}

/// Contact forces on every particle, written to `fc` (N); for a facet
/// surface also the nodal forces `surf.f`.
pub fn evaluate(
    target: &mut Target,
    cp: &ContactParams,
    x: &[V3],
    v: &[V3],
    mass: &[f64],
    fc: &mut [V3],
    e_part: &mut [f64],
) -> ContactEval {
    let d0 = cp.distance;
    let kpm = cp.stiffness_per_mass;
    // c / m = 2 zeta sqrt(k/m)
    let cpm = 2.0 * cp.damping_ratio * kpm.sqrt();
    match target {
        Target::RigidWall => {
            fc.par_iter_mut()
                .zip(e_part.par_iter_mut())
                .enumerate()
                .for_each(|(i, (f, e))| {
                    let g = x[i][2];
                    if g < d0 {
                        let pen = d0 - g;
                        let k = kpm * mass[i];
                        let fd = -cpm * mass[i] * v[i][2];
                        let fz = (k * pen + fd).max(0.0);
                        *f = [0.0, 0.0, fz];
                        *e = 0.5 * k * pen * pen;
                    } else {
                        *f = [0.0; 3];
                        *e = 0.0;
                    }
                });
        }
        Target::Surface(s) => {
            s.rebuild_bins(d0);
            let s: &mut FacetSurface = s;
            let facets = &s.facets;
            let nodes = &s.x;
            let vel = &s.vel;
            let (lo, size, dims) = (s.bin_lo, s.bin_size, s.bin_dims);
            let (bs, bi) = (&s.bin_start, &s.bin_items);
            fc.par_iter_mut()
                .zip(e_part.par_iter_mut())
                .zip(s.hit.par_iter_mut().zip(s.weights.par_iter_mut()))
                .enumerate()
                .for_each(|(i, ((f, e), (hit, wts)))| {
                    *f = [0.0; 3];
                    *e = 0.0;
                    *hit = u32::MAX;
                    let p = x[i];
                    let cx = (p[0] - lo[0]) / size;
                    let cy = (p[1] - lo[1]) / size;
                    if cx < 0.0 || cy < 0.0 {
                        return;
                    }
                    let (cx, cy) = (cx as usize, cy as usize);
                    if cx >= dims[0] || cy >= dims[1] {
                        return;
                    }
                    let b = cy * dims[0] + cx;
                    let mut best: Option<(f64, u32, [f64; 4], V3)> = None;
                    for &k in &bi[bs[b] as usize..bs[b + 1] as usize] {
                        if let Some((g, w, n)) = project(&facets[k as usize], nodes, p) {
                            if g < d0 && g > -4.0 * d0 {
                                let better = match best {
                                    None => true,
                                    Some((gb, ..)) => g.abs() < gb.abs(),
                                };
                                if better {
                                    best = Some((g, k, w, n));
                                }
                            }
                        }
                    }
                    if let Some((g, k, w, n)) = best {
                        let pen = d0 - g;
                        let kk = kpm * mass[i];
                        let fac = &facets[k as usize];
                        let mut vs = [0.0; 3];
                        for a in 0..4 {
                            for d in 0..3 {
                                vs[d] += w[a] * vel[fac[a] as usize][d];
                            }
                        }
                        let vn = (v[i][0] - vs[0]) * n[0]
                            + (v[i][1] - vs[1]) * n[1]
                            + (v[i][2] - vs[2]) * n[2];
                        let mag = (kk * pen - cpm * mass[i] * vn).max(0.0);
                        *f = [mag * n[0], mag * n[1], mag * n[2]];
                        *e = 0.5 * kk * pen * pen;
                        *hit = k;
                        *wts = w;
                    }
                });
            // nodal forces: serial, in particle order (deterministic)
            for nf in s.f.iter_mut() {
                *nf = [0.0; 3];
            }
            for i in 0..x.len() {
                let k = s.hit[i];
                if k == u32::MAX {
                    continue;
                }
                let fac = s.facets[k as usize];
                let w = s.weights[i];
                for a in 0..4 {
                    let n = fac[a] as usize;
                    for d in 0..3 {
                        s.f[n][d] -= fc[i][d] * w[a];
                    }
                }
            }
        }
    }
    // serial reductions (deterministic)
    let mut ev = ContactEval {
        worst_particle: usize::MAX,
        worst_gap: f64::INFINITY,
        ..Default::default()
    };
    for i in 0..x.len() {
        let f = fc[i];
        if f[0] != 0.0 || f[1] != 0.0 || f[2] != 0.0 {
            ev.n_contact += 1;
            for d in 0..3 {
                ev.force[d] += f[d];
            }
            ev.energy += e_part[i];
            let k = kpm * mass[i];
            let pen = (2.0 * e_part[i] / k).sqrt();
            let g = d0 - pen;
            if cpm > 0.0 {
                // damper force (|f| - k pen) along n, against the approach speed
                let fm = norm(f);
                let n = [f[0] / fm, f[1] / fm, f[2] / fm];
                let vrel = match target {
                    Target::RigidWall => v[i],
                    Target::Surface(s) => {
                        let fac = s.facets[s.hit[i] as usize];
                        let w = s.weights[i];
                        let mut vr = v[i];
                        for a in 0..4 {
                            for d in 0..3 {
                                vr[d] -= w[a] * s.vel[fac[a] as usize][d];
                            }
                        }
                        vr
                    }
                };
                ev.damping_power -= (fm - k * pen) * dot(n, vrel);
            }
            if g < ev.worst_gap {
                ev.worst_gap = g;
                ev.worst_particle = i;
            }
        }
    }
    ev
}

/// Closest point of a bilinear quad to `p` (Gauss-Newton on the natural
/// coordinates). Returns the signed gap along the outward normal, the four
/// shape-function weights and the unit normal, when the projection falls
/// on the facet.
pub fn project(f: &[u32; 4], nodes: &[V3], p: V3) -> Option<(f64, [f64; 4], V3)> {
    let xa = [
        nodes[f[0] as usize],
        nodes[f[1] as usize],
        nodes[f[2] as usize],
        nodes[f[3] as usize],
    ];
    let (mut xi, mut eta) = (0.0f64, 0.0f64);
    const S: [[f64; 2]; 4] = [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]];
    let mut n = [0.0; 3];
    let mut w = [0.0; 4];
    let mut pos = [0.0; 3];
    for it in 0..6 {
        let mut dxi = [0.0; 3];
        let mut deta = [0.0; 3];
        pos = [0.0; 3];
        for a in 0..4 {
            let na = 0.25 * (1.0 + S[a][0] * xi) * (1.0 + S[a][1] * eta);
            w[a] = na;
            let dna_dxi = 0.25 * S[a][0] * (1.0 + S[a][1] * eta);
            let dna_deta = 0.25 * S[a][1] * (1.0 + S[a][0] * xi);
            for d in 0..3 {
                pos[d] += na * xa[a][d];
                dxi[d] += dna_dxi * xa[a][d];
                deta[d] += dna_deta * xa[a][d];
            }
        }
        n = cross(dxi, deta);
        if it == 5 {
            break;
        }
        let r = sub(p, pos);
        let a11 = dot(dxi, dxi);
        let a12 = dot(dxi, deta);
        let a22 = dot(deta, deta);
        let b1 = dot(r, dxi);
        let b2 = dot(r, deta);
        let det = a11 * a22 - a12 * a12;
        if det.is_nan() || det == 0.0 {
            return None;
        }
        let dx1 = (a22 * b1 - a12 * b2) / det;
        let dx2 = (a11 * b2 - a12 * b1) / det;
        xi = (xi + dx1).clamp(-2.0, 2.0);
        eta = (eta + dx2).clamp(-2.0, 2.0);
        if dx1.abs() + dx2.abs() < 1e-12 {
            // recompute shape values at the converged point
            let mut pos2 = [0.0; 3];
            for a in 0..4 {
                w[a] = 0.25 * (1.0 + S[a][0] * xi) * (1.0 + S[a][1] * eta);
                for d in 0..3 {
                    pos2[d] += w[a] * xa[a][d];
                }
            }
            pos = pos2;
            break;
        }
    }
    let tol = 1e-9;
    if xi.abs() > 1.0 + tol || eta.abs() > 1.0 + tol {
        return None;
    }
    let nn = norm(n);
    if nn.is_nan() || nn <= 0.0 {
        return None;
    }
    let n = [n[0] / nn, n[1] / nn, n[2] / nn];
    let g = dot(sub(p, pos), n);
    Some((g, w, n))
}

fn bbox(f: &[u32; 4], x: &[V3]) -> ([f64; 3], [f64; 3]) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for &n in f {
        for d in 0..3 {
            lo[d] = lo[d].min(x[n as usize][d]);
            hi[d] = hi[d].max(x[n as usize][d]);
        }
    }
    (lo, hi)
}

#[inline]
fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
#[inline]
fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
#[inline]
fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
#[inline]
fn norm(a: V3) -> f64 {
    dot(a, a).sqrt()
}

/// Hertz impact of an elastic sphere on a rigid half-space (McLaskey &
/// Glaser 2012 eq. 7; data.md section 4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hertz {
    /// `F_max = 1.917 rho^0.6 d^-0.4 R^2 v^1.2` (N).
    pub peak: f64,
    /// `t_c = 4.53 (4 pi rho d / 3)^0.4 R v^-0.2` (s), `d = (1 - nu^2) / (pi E)`.
    pub contact_time: f64,
}

/// Hertz's peak force and contact time for the stone of `cfg` on the rigid wall.
pub fn hertz(cfg: &crate::SimConfig) -> Hertz {
    use std::f64::consts::PI;
    let r = 0.5 * cfg.diameter;
    let rho = cfg.ice.rho;
    let d = (1.0 - cfg.ice.nu * cfg.ice.nu) / (PI * cfg.ice.e);
    let v = cfg.velocity;
    Hertz {
        peak: 1.917 * rho.powf(0.6) * d.powf(-0.4) * r * r * v.powf(1.2),
        contact_time: 4.53 * (4.0 * PI * rho * d / 3.0).powf(0.4) * r * v.powf(-0.2),
    }
}

/// A measured force pulse (see [`measure_pulse`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pulse {
    /// Largest sample (N).
    pub peak: f64,
    /// Full width at half maximum over 0.566, the contact time of a
    /// `sin^1.5(pi t / t_c)` pulse with the same width (s): insensitive to
    /// the first-particle onset and to late rattling.
    pub contact_time_fwhm: f64,
    /// From the first to the last sample above 1% of the peak (s).
    pub duration: f64,
}

/// Peak, FWHM contact time and duration of a pulse `(t, F)`; `None` when
/// the record has no positive force or does not return below half the peak.
pub fn measure_pulse(hist: &[(f64, f64)]) -> Option<Pulse> {
    let peak = hist.iter().map(|h| h.1).fold(0.0, f64::max);
    if peak <= 0.0 {
        return None;
    }
    let half = 0.5 * peak;
    let up = hist.iter().position(|h| h.1 >= half)?;
    let down = hist.iter().rposition(|h| h.1 >= half)?;
    if up == 0 || down + 1 >= hist.len() {
        return None;
    }
    let cross = |k: usize| {
        let (a, b) = (hist[k - 1], hist[k]);
        a.0 + (b.0 - a.0) * (half - a.1) / (b.1 - a.1)
    };
    let fwhm = cross(down + 1) - cross(up);
    let on = hist.iter().position(|h| h.1 > 0.01 * peak)?;
    let off = hist.iter().rposition(|h| h.1 > 0.01 * peak)?;
    Some(Pulse {
        peak,
        contact_time_fwhm: fwhm / 0.566,
        duration: hist[off].0 - hist[on].0,
    })
}

/// Contact-force noise (issue 14 item 5): the rms over the record of the
/// force minus its centred moving mean over `window_s` (full windows only:
/// near the ends of the record the window is shifted inside it), divided
/// by the largest moving mean (the band-limited peak, as `hail`'s
/// `band_limited_peak`). `t` equally spaced. `None` when the record is
/// shorter than the window or carries no positive force.
pub fn force_noise(t: &[f64], f: &[f64], window_s: f64) -> Option<f64> {
    if t.len() < 2 || t.len() != f.len() {
        return None;
    }
    let dt = t[1] - t[0];
    if dt.is_nan() || dt <= 0.0 {
        return None;
    }
    let n = f.len();
    let w = ((window_s / dt).round() as usize).max(1);
    if w > n {
        return None;
    }
    // prefix sums: mean of f[a..a+w]
    let mut pre = vec![0.0; n + 1];
    for k in 0..n {
        pre[k + 1] = pre[k] + f[k];
    }
    let mean_from = |a: usize| (pre[a + w] - pre[a]) / w as f64;
    let peak = (0..=n - w).map(mean_from).fold(f64::NEG_INFINITY, f64::max);
    if peak.is_nan() || peak <= 0.0 {
        return None;
    }
    let mut ss = 0.0;
    for (k, fk) in f.iter().enumerate() {
        let a = k.saturating_sub(w / 2).min(n - w);
        let d = fk - mean_from(a);
        ss += d * d;
    }
    Some((ss / n as f64).sqrt() / peak)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn noise_of_a_sine_on_a_plateau_is_its_rms_over_the_mean() {
        // 10 kN plateau with a 2 kN sine of period 5 us (10 periods per
        // 50 us window: the moving mean is the plateau exactly)
        let dt = 0.1e-6;
        let t: Vec<f64> = (0..4000).map(|k| k as f64 * dt).collect();
        let f: Vec<f64> = t
            .iter()
            .map(|&t| 1e4 + 2e3 * (2.0 * std::f64::consts::PI * t / 5e-6).sin())
            .collect();
        let r = force_noise(&t, &f, 50e-6).unwrap();
        let expect = 2e3 / 2f64.sqrt() / 1e4;
        assert!((r - expect).abs() < 1e-3 * expect, "{r} vs {expect}");
        // a steady force has none
        let g = vec![7e3; t.len()];
        assert!(force_noise(&t, &g, 50e-6).unwrap() < 1e-12);
        assert!(force_noise(&t[..10], &g[..10], 50e-6).is_none());
    }

    #[test]
    fn hertz_of_the_reference_stone() {
        // data.md section 4: 50 mm, E 9.38 GPa, nu 0.33, rho 900, at 70 m/s
        let h = hertz(&crate::SimConfig::default());
        assert!((h.peak / 188.0e3 - 1.0).abs() < 0.01, "{}", h.peak);
        assert!(
            (h.contact_time / 80.7e-6 - 1.0).abs() < 0.01,
            "{}",
            h.contact_time
        );
    }
}
