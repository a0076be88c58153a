//! The SPH pair loops, gather form: every particle sums over its own
//! neighbour row in a fixed order, so the result does not depend on the
//! number of threads, and the pair term is computed symmetrically so linear
//! momentum is conserved to round-off.
//!
//! Equations (Libersky & Petschek 1991; Liu & Liu 2003 ch. 4 and 8), with
//! `x_ij = x_i - x_j`, `v_ij = v_i - v_j`, `grad_i W_ij = F(r_ij) x_ij`:
//! - continuity: `drho_i/dt = sum_j m_j v_ij . grad_i W_ij`
//! - velocity gradient: `L_i = -(1/rho_i) sum_j m_j v_ij (x) grad_i W_ij`
//!   (the form whose stress power is exactly the work of the momentum
//!   equation's forces, so the semi-discrete energy balance is exact);
//!   optionally times `B_i^-1`, `B_i = sum_j V_j (x_j - x_i) (x) grad_i W_ij`
//!   (kernel-gradient correction, Randles & Libersky 1996)
//! - momentum: `dv_i/dt = sum_j m_j (sigma_i/rho_i^2 + sigma_j/rho_j^2
//!   + (R_i + R_j) f_ij^n - Pi_ij I) . grad_i W_ij`, with Monaghan's (1992)
//!   viscosity `Pi_ij` and the artificial stress `R` of Gray, Monaghan &
//!   Swift (2001), `f_ij = W(r_ij)/W(dx)`.
//! - optional density diffusion in the continuity equation (delta-SPH,
//!   Molteni & Colagrossi 2009, Comput. Phys. Commun. 180, 861):
//!   `drho_i/dt += delta h c0 sum_j psi_ij . grad_i W_ij V_j`, `psi_ij =
//!   2 (rho_j - rho_i) (x_j - x_i) / |x_ij|^2`, `V_j = m_j / rho_j`; with
//!   `grad_i W_ij = F x_ij` the pair term is `-2 delta h c0 F m_j (rho_j -
//!   rho_i) / rho_j`. Antuono et al.'s (2010) renormalised-gradient
//!   correction of `psi` is not added: it removes the first form's defect
//!   in a hydrostatic (gravity) density gradient, and there is no gravity
//!   here.

use crate::kernel::Kernel;
use crate::neighbours::NeighbourList;
use crate::particles::{Sym, V3};
use crate::simd::{prefetch, Lanes, F4};
use rayon::prelude::*;
use std::ops::{Add, Mul};

/// Switches and coefficients of the pair loops.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PairParams {
    /// Smoothing length (m).
    pub h: f64,
    /// Initial particle spacing (m).
    pub dx: f64,
    /// Kernel-gradient correction of the velocity gradient.
    pub corrected_gradient: bool,
    /// Monaghan viscosity alpha (0 = off).
    pub av_alpha: f64,
    /// Monaghan viscosity beta (0 = off).
    pub av_beta: f64,
    /// Artificial-stress coefficient epsilon (0 = off; 0.3 typical).
    pub art_eps: f64,
    /// Artificial-stress exponent n (4 typical).
    pub art_n: f64,
    /// Sound speed for the viscosity and the density diffusion (m/s).
    pub c0: f64,
    /// Density-diffusion coefficient delta (0 = off, the reference; 0.1
    /// Molteni & Colagrossi's / Antuono et al.'s value).
    #[serde(default)]
    pub density_diffusion: f64,
}

/// The pairs within the kernel support of the current step, with
/// `m_j F(r_ij)` (the neighbour's mass times the gradient factor): filled
/// by [`rates`], reused by
/// [`accelerations`] (positions do not change between the two passes).
/// Same fixed-stride layout as the [`NeighbourList`]; no per-step allocation.
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub struct PairCache {
    pub stride: usize,
    pub count: Vec<u32>,
    pub j: Vec<u32>,
    /// `m_j F(r_ij)` per pair (kg/m^5).
    pub f: Vec<f64>,
    /// The particles' fields pass A reads, packed (refreshed by every
    /// [`rates`]; scratch, not part of the state).
    #[serde(skip)]
    pub rec: Vec<PairRecord>,
}

/// One particle's fields as pass A ([`rates`]) reads them from a
/// neighbour, packed in one 64-byte cache line: `xm = [x, y, z, m]`, `vr =
/// [vx, vy, vz, rho]`. Four neighbours' halves go into lanes with one
/// 4 x 4 transpose each ([`Lanes::transpose4`]): a neighbour costs one
/// cache line instead of one in each of the position, velocity, mass and
/// density arrays, and no stores into block buffers. A flat array of
/// plain records (GPU-friendly).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[repr(C, align(64))]
pub struct PairRecord {
    /// Position (m) and mass (kg).
    pub xm: [f64; 4],
    /// Velocity (m/s) and density (kg/m^3).
    pub vr: [f64; 4],
}

impl PairRecord {
    /// The record of a particle.
    #[inline(always)]
    pub fn new(x: V3, v: V3, m: f64, rho: f64) -> Self {
        PairRecord {
            xm: [x[0], x[1], x[2], m],
            vr: [v[0], v[1], v[2], rho],
        }
    }
    /// Position.
    #[inline(always)]
    pub fn x(&self) -> V3 {
        [self.xm[0], self.xm[1], self.xm[2]]
    }
    /// Velocity.
    #[inline(always)]
    pub fn v(&self) -> V3 {
        [self.vr[0], self.vr[1], self.vr[2]]
    }
}

/// Pack the records of all particles (`x.len()` of them, ghosts included)
/// into `rec` (resized: grows once, then no allocation).
pub fn pack_records(x: &[V3], v: &[V3], mass: &[f64], rho: &[f64], rec: &mut Vec<PairRecord>) {
    let n = x.len();
    rec.resize(n, PairRecord::default());
    rec.par_iter_mut()
        .zip(x.par_iter().zip(v.par_iter()))
        .zip(mass.par_iter().zip(rho.par_iter()))
        .for_each(|((r, (x, v)), (&m, &rho))| *r = PairRecord::new(*x, *v, m, rho));
}

impl PairCache {
    /// Size the cache like `nl` (grows only).
    pub fn fit(&mut self, nl: &NeighbourList) {
        let n = nl.count.len();
        if self.stride != nl.stride || self.count.len() != n {
            self.stride = nl.stride;
            self.count = vec![0; n];
            self.j = vec![0; n * nl.stride];
            self.f = vec![0.0; n * nl.stride];
        }
    }
    /// The cached pairs of row `i`: the neighbours `j` within the support
    /// and their `m_j F(r_ij)`, in the row's fixed order.
    #[inline(always)]
    pub fn row(&self, i: usize) -> (&[u32], &[f64]) {
        let o = i * self.stride;
        let n = self.count[i] as usize;
        (&self.j[o..o + n], &self.f[o..o + n])
    }
    /// Total pairs within the support (each counted from both sides).
    pub fn total(&self) -> usize {
        self.count.iter().map(|&c| c as usize).sum()
    }
}

/// Candidates of a row tested and compacted per block before the
/// vectorised arithmetic (into the pair cache's row: no allocation).
const BLOCK: usize = 64;
/// Lanes of the fixed-order partial sums: pair `k` of a block adds to lane
/// `k % LANES`, and the lanes are summed `(0 + 1) + (2 + 3)` at the end, so
/// the order of every sum is fixed by the row alone (bit-identical for any
/// thread count) while the arithmetic runs in SIMD lanes.
const LANES: usize = 4;
/// The pair loops prefetch the neighbour (pass A) or pair-cache (pass B)
/// row of the particle this many rows ahead.
const PREFETCH_ROWS: usize = 2;

/// Per-row body of [`rates`] (inlined into the SIMD-feature variants),
/// over the packed records `rec` (see [`PairRecord`]); `diffusion`: the
/// density diffusion's sum is wanted.
///
/// Per block of [`BLOCK`] neighbours: the support test of each (its `r^2`
/// from the record's position, [`LANES`] candidates at a time in lanes),
/// the indices of the pairs within the support compacted into `cj`
/// without branches (the only store per candidate); then [`LANES`]
/// compacted pairs at a time, their records transposed straight into
/// lanes, the kernel gradient and the sums, their `m_j F` stored straight
/// into `cf`. The
/// last group of a block is padded with a record of particle `i` itself of
/// zero mass: `x_ij = 0`, `v_ji = 0`, `m_j = 0`, `rho_j = rho_i`, so it adds
/// exactly zero (no 0/0).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn rates_row<K: Kernel, V: Lanes>(
    kern: K,
    h: f64,
    supp2: f64,
    corrected: bool,
    diffusion: bool,
    i: usize,
    rec: &[PairRecord],
    row: &[u32],
    cj: &mut [u32],
    cf: &mut [f64],
) -> (usize, f64, [f64; 9], [f64; 9], f64) {
    let xi = rec[i].x();
    let vi = rec[i].v();
    let zero = V::splat(0.0);
    // density diffusion: `sum_j m_j F (rho_j - rho_i) / rho_j`, which the
    // caller scales by `-2 delta h c0`
    let rho_i = if diffusion { rec[i].vr[3] } else { 1.0 };
    let pad = PairRecord::new(xi, vi, 0.0, rho_i);
    // (no `map` with lane operations here: a closure would not inherit
    // the AVX2 target feature of the caller, and its lanes would be calls)
    let xi4 = Own {
        x: [V::splat(xi[0]), V::splat(xi[1]), V::splat(xi[2])],
        v: [V::splat(vi[0]), V::splat(vi[1]), V::splat(vi[2])],
        rho: V::splat(rho_i),
    };
    let mut sums = RatesSums {
        rho: zero,
        g: [zero; 9],
        b: [zero; 9],
        dif: zero,
    };
    let mut k_out = 0usize;
    for chunk in row.chunks(BLOCK) {
        // support test + branchless compaction of the pairs' indices:
        // LANES candidates at a time in lanes (their records' positions
        // transposed in, `r^2` and the comparison per lane), the rest of
        // the block one by one; the same comparisons of the same `r^2`, so
        // the same pairs in the same order
        let mut n = 0usize;
        let mut quads = chunk.chunks_exact(LANES);
        for q in &mut quads {
            let [xj0, xj1, xj2, _] = V::transpose4([
                &rec[q[0] as usize].xm,
                &rec[q[1] as usize].xm,
                &rec[q[2] as usize].xm,
                &rec[q[3] as usize].xm,
            ]);
            let d = [xi4.x[0] - xj0, xi4.x[1] - xj1, xi4.x[2] - xj2];
            let inside = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).lt_mask(supp2);
            for (l, &j) in q.iter().enumerate() {
                cj[k_out + n] = j;
                n += ((inside >> l) & 1) as usize;
            }
        }
        for &j in quads.remainder() {
            let xj = &rec[j as usize].xm;
            let d = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
            let r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            cj[k_out + n] = j;
            n += (r2 < supp2) as usize;
        }
        // LANES pairs at a time, gathered straight into lanes; the last
        // group padded with `pad`
        let pairs = &cj[k_out..k_out + n];
        let mut groups = pairs.chunks_exact(LANES);
        let mut k = 0;
        for g in &mut groups {
            let r = [
                &rec[g[0] as usize],
                &rec[g[1] as usize],
                &rec[g[2] as usize],
                &rec[g[3] as usize],
            ];
            // straight into the pair cache's row (no block buffer to copy)
            sums.add(kern, h, corrected, diffusion, &xi4, r)
                .store(&mut cf[k_out + k..]);
            k += LANES;
        }
        let tail = groups.remainder();
        if !tail.is_empty() {
            let p = |l: usize| tail.get(l).map_or(&pad, |&j| &rec[j as usize]);
            let r = [p(0), p(1), p(2), p(3)];
            // the padded lanes are not stored: the row may end here
            let fm = sums.add(kern, h, corrected, diffusion, &xi4, r).to_array();
            for (l, &f) in fm.iter().enumerate().take(tail.len()) {
                cf[k_out + k + l] = f;
            }
        }
        k_out += n;
    }
    let mut g = [0.0f64; 9];
    let mut b = [0.0f64; 9];
    for c in 0..9 {
        g[c] = sums.g[c].sum();
        b[c] = sums.b[c].sum();
    }
    (k_out, sums.rho.sum(), g, b, sums.dif.sum())
}

/// The fixed-order lane sums of one row of [`rates`] (lane `l` takes pair
/// `l` of every group of [`LANES`]): `-sum m_j v_ji . grad W`, `G = sum m_j
/// v_ji (x) grad W`, `B = -sum m_j x_ij (x) grad W` (kernel-gradient
/// correction) and the density diffusion's `sum m_j F (rho_j - rho_i) /
/// rho_j`.
struct RatesSums<V> {
    rho: V,
    g: [V; 9],
    b: [V; 9],
    dif: V,
}

/// Particle `i`'s position, velocity and density in all lanes.
struct Own<V> {
    x: [V; 3],
    v: [V; 3],
    rho: V,
}

impl<V: Lanes> RatesSums<V> {
    /// Add [`LANES`] pairs of particle `i` (`me`) with the neighbours of
    /// records `r`; returns their `m_j F(r_ij)` (what pass B needs).
    #[inline(always)]
    fn add<K: Kernel>(
        &mut self,
        kern: K,
        h: f64,
        corrected: bool,
        diffusion: bool,
        me: &Own<V>,
        r: [&PairRecord; LANES],
    ) -> V {
        let [xj0, xj1, xj2, mj] = V::transpose4([&r[0].xm, &r[1].xm, &r[2].xm, &r[3].xm]);
        let [vj0, vj1, vj2, rj] = V::transpose4([&r[0].vr, &r[1].vr, &r[2].vr, &r[3].vr]);
        let d = [me.x[0] - xj0, me.x[1] - xj1, me.x[2] - xj2];
        let r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        let f = kern.grad_factor4(r2.sqrt(), h);
        // pass B needs m_j F(r_ij): the product, not F
        let fm = f * mj;
        if diffusion {
            self.dif += fm * (rj - me.rho) / rj;
        }
        let gw = [f * d[0], f * d[1], f * d[2]];
        let vji = [vj0 - me.v[0], vj1 - me.v[1], vj2 - me.v[2]];
        self.rho -= mj * (vji[0] * gw[0] + vji[1] * gw[1] + vji[2] * gw[2]);
        let w = [mj * vji[0], mj * vji[1], mj * vji[2]];
        for a in 0..3 {
            for c in 0..3 {
                self.g[a * 3 + c] += w[a] * gw[c];
            }
        }
        if corrected {
            let e = [-mj * d[0], -mj * d[1], -mj * d[2]];
            for a in 0..3 {
                for c in 0..3 {
                    self.b[a * 3 + c] += e[a] * gw[c];
                }
            }
        }
        fm
    }
}

/// One row's outputs of [`rates`]: `drho`, (`L`, `B^-1`), (pair count,
/// (pair neighbours, pair `m_j F`)).
type RatesOut<'a> = (
    &'a mut f64,
    (&'a mut [f64; 9], &'a mut [f64; 9]),
    (&'a mut u32, (&'a mut [u32], &'a mut [f64])),
);

/// Continuity and velocity gradient (pass A) of the owned particles
/// `0..n_owned` (their neighbours may be ghosts, `n_owned..x.len()`);
/// fills the pair cache. The particles' fields are first packed into one
/// record each ([`PairRecord`]); per row, in blocks of neighbours: the
/// pairs within the support compacted without branches (their indices
/// only), then the kernel gradient and the sums over the compacted pairs'
/// records, transposed into lanes, in [`LANES`]-wide fixed-order partial
/// sums (vectorised; on x86-64 with AVX2 when the CPU has it, same
/// results bit for bit). `dif_out`, when
/// given (at least `n_owned` long), receives the density diffusion's part
/// of `drho` (0 when `pp.density_diffusion` is 0), for its energy booking;
/// `None` (the simulation's default, the diffusion off) writes nothing.
#[allow(clippy::too_many_arguments)]
pub fn rates<K: Kernel>(
    kern: K,
    pp: &PairParams,
    x: &[V3],
    v: &[V3],
    mass: &[f64],
    rho: &[f64],
    nl: &NeighbourList,
    cache: &mut PairCache,
    drho: &mut [f64],
    dif_out: Option<&mut [f64]>,
    l: &mut [[f64; 9]],
    binv: &mut [[f64; 9]],
    n_owned: usize,
) {
    let h = pp.h;
    let supp2 = kern.support(h) * kern.support(h);
    let corrected = pp.corrected_gradient;
    // the density diffusion: skipped entirely at delta = 0 (the reference)
    let diffusion = pp.density_diffusion != 0.0;
    let dif_scale = -2.0 * pp.density_diffusion * h * pp.c0;
    cache.fit(nl);
    pack_records(x, v, mass, rho, &mut cache.rec);
    let rec = &cache.rec[..];
    let stride = cache.stride;
    let simd = simd_level();
    // one particle's row: its outputs, and its diffusion rate's slot when
    // the caller records it
    let row_body = |i: usize, row_out: RatesOut<'_>, dfo: Option<&mut f64>| {
        let (dr, (li, bi_out), (cnt, (cj, cf))) = row_out;
        if i + PREFETCH_ROWS < n_owned {
            prefetch(nl.of(i + PREFETCH_ROWS));
        }
        let row = nl.of(i);
        let (k, acc_rho, mut g, mut b, dif) = match simd {
            #[cfg(target_arch = "x86_64")]
            Simd::Avx2 => {
                // SAFETY: `simd_level` returned Avx2 only after
                // detecting the AVX2 feature on this CPU.
                unsafe { rates_row_avx2(kern, h, supp2, corrected, diffusion, i, rec, row, cj, cf) }
            }
            _ => rates_row::<K, F4>(kern, h, supp2, corrected, diffusion, i, rec, row, cj, cf),
        };
        *cnt = k as u32;
        *dr = acc_rho;
        // the diffusion's rate, added to either continuity form below
        let dif = if diffusion { dif_scale * dif } else { 0.0 };
        if let Some(dfo) = dfo {
            *dfo = dif;
        }
        let ir = 1.0 / rho[i];
        for c in g.iter_mut() {
            *c *= ir;
        }
        if corrected {
            for c in b.iter_mut() {
                *c *= ir;
            }
            if let Some(bi) = inv3(&b) {
                // L = G B^-1
                let mut out = [0.0; 9];
                for a in 0..3 {
                    for c in 0..3 {
                        out[a * 3 + c] =
                            g[a * 3] * bi[c] + g[a * 3 + 1] * bi[3 + c] + g[a * 3 + 2] * bi[6 + c];
                    }
                }
                *li = out;
                *bi_out = bi;
                // continuity consistent with the corrected gradient
                *dr = -rho[i] * (out[0] + out[4] + out[8]);
                if diffusion {
                    *dr += dif;
                }
                return;
            }
            *bi_out = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
        }
        if diffusion {
            *dr += dif;
        }
        *li = g;
    };
    let rows = drho[..n_owned]
        .par_iter_mut()
        .zip(
            l[..n_owned]
                .par_iter_mut()
                .zip(binv[..n_owned].par_iter_mut()),
        )
        .zip(
            cache.count[..n_owned].par_iter_mut().zip(
                cache
                    .j
                    .par_chunks_mut(stride)
                    .zip(cache.f.par_chunks_mut(stride)),
            ),
        )
        .map(|((dr, lb), c)| (dr, lb, c))
        .enumerate();
    match dif_out {
        Some(d) => rows
            .zip(d[..n_owned].par_iter_mut())
            .for_each(|((i, r), dfo)| row_body(i, r, Some(dfo))),
        None => rows.for_each(|(i, r)| row_body(i, r, None)),
    }
}

/// The vector instructions the pair loops use on this CPU.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Simd {
    /// The target's baseline (SSE2 on x86-64).
    Baseline,
    /// AVX2 (256-bit lanes), detected at run time.
    Avx2,
}

/// Detected once per pass (the detection is cached by std). `HAIL_SIMD=0`
/// forces the baseline (to compare; the results are the same bit for bit:
/// no fused multiply-add is enabled, and IEEE add/mul/div/sqrt are exact in
/// every lane width).
pub fn simd_level() -> Simd {
    #[cfg(target_arch = "x86_64")]
    {
        static LEVEL: std::sync::OnceLock<Simd> = std::sync::OnceLock::new();
        *LEVEL.get_or_init(|| {
            if std::env::var("HAIL_SIMD").is_ok_and(|v| v == "0") {
                Simd::Baseline
            } else if std::arch::is_x86_feature_detected!("avx2") {
                Simd::Avx2
            } else {
                Simd::Baseline
            }
        })
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        Simd::Baseline
    }
}

/// [`rates_row`] compiled for AVX2.
///
/// # Safety
/// The CPU must support AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[allow(clippy::too_many_arguments)]
unsafe fn rates_row_avx2<K: Kernel>(
    kern: K,
    h: f64,
    supp2: f64,
    corrected: bool,
    diffusion: bool,
    i: usize,
    rec: &[PairRecord],
    row: &[u32],
    cj: &mut [u32],
    cf: &mut [f64],
) -> (usize, f64, [f64; 9], [f64; 9], f64) {
    rates_row::<K, crate::simd::avx::A4>(kern, h, supp2, corrected, diffusion, i, rec, row, cj, cf)
}

/// Inverse of a 3x3 matrix (row major); `None` when nearly singular.
pub fn inv3(m: &[f64; 9]) -> Option<[f64; 9]> {
    let c00 = m[4] * m[8] - m[5] * m[7];
    let c01 = m[5] * m[6] - m[3] * m[8];
    let c02 = m[3] * m[7] - m[4] * m[6];
    let det = m[0] * c00 + m[1] * c01 + m[2] * c02;
    let scale = m.iter().map(|v| v.abs()).fold(0.0, f64::max);
    if det.is_nan() || det.abs() <= 1e-3 * scale * scale * scale {
        return None;
    }
    let id = 1.0 / det;
    Some([
        c00 * id,
        (m[2] * m[7] - m[1] * m[8]) * id,
        (m[1] * m[5] - m[2] * m[4]) * id,
        c01 * id,
        (m[0] * m[8] - m[2] * m[6]) * id,
        (m[2] * m[3] - m[0] * m[5]) * id,
        c02 * id,
        (m[1] * m[6] - m[0] * m[7]) * id,
        (m[0] * m[4] - m[1] * m[3]) * id,
    ])
}

/// Momentum equation (pass B): internal accelerations. `sr2[i] = sigma_i /
/// rho_i^2` (full Cauchy stress, tension positive), `r_art` the artificial
/// stress tensors (ignored when `art_eps == 0`).
#[allow(clippy::too_many_arguments)]
pub fn accelerations<K: Kernel>(
    kern: K,
    pp: &PairParams,
    x: &[V3],
    v: &[V3],
    rho: &[f64],
    sr2: &[Sym],
    r_art: &[Sym],
    cache: &PairCache,
    acc: &mut [V3],
    n_owned: usize,
) {
    let h = pp.h;
    let av = pp.av_alpha != 0.0 || pp.av_beta != 0.0;
    let art = pp.art_eps != 0.0;
    let w_dx = kern.w(pp.dx, h);
    if !av && !art {
        // the default (and the reference model's) momentum equation:
        // stress terms only, LANES pairs at a time
        let simd = simd_level();
        acc[..n_owned]
            .par_iter_mut()
            .enumerate()
            .for_each(|(i, ai)| {
                if i + PREFETCH_ROWS < n_owned {
                    let (js, fs) = cache.row(i + PREFETCH_ROWS);
                    prefetch(js);
                    prefetch(fs);
                }
                let (js, fs) = cache.row(i);
                *ai = match simd {
                    #[cfg(target_arch = "x86_64")]
                    // SAFETY: `simd_level` returned Avx2 only after detecting
                    // the AVX2 feature on this CPU.
                    Simd::Avx2 => unsafe { momentum_row_avx2(i, x, sr2, js, fs) },
                    _ => momentum_row::<F4>(i, x, sr2, js, fs),
                };
            });
        return;
    }
    acc[..n_owned]
        .par_iter_mut()
        .enumerate()
        .for_each(|(i, ai)| {
            let xi = x[i];
            let si = sr2[i];
            let mut a = [0.0f64; 3];
            let (js, fs) = cache.row(i);
            for (&j, &fk) in js.iter().zip(fs) {
                let j = j as usize;
                let xj = x[j];
                let d = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
                let f = fk;
                let sj = sr2[j];
                let mut t = [
                    si[0] + sj[0],
                    si[1] + sj[1],
                    si[2] + sj[2],
                    si[3] + sj[3],
                    si[4] + sj[4],
                    si[5] + sj[5],
                ];
                add_viscosity_and_artificial_stress(
                    &mut t,
                    (av, art),
                    &kern,
                    pp,
                    w_dx,
                    d,
                    (i, j),
                    v,
                    rho,
                    r_art,
                );
                let tg = sym_times(&t, [f * d[0], f * d[1], f * d[2]]);
                for c in 0..3 {
                    a[c] += tg[c];
                }
            }
            *ai = a;
        });
}

/// `t g`: the symmetric tensor `t` (storage order `[xx, yy, zz, xy, yz,
/// zx]`) times the vector `g`, each component summed left to right; for
/// `f64` and for [`Lanes`] (the same operations in every lane).
#[inline(always)]
fn sym_times<T: Copy + Add<Output = T> + Mul<Output = T>>(t: &[T; 6], g: [T; 3]) -> [T; 3] {
    [
        t[0] * g[0] + t[3] * g[1] + t[5] * g[2],
        t[3] * g[0] + t[1] * g[1] + t[4] * g[2],
        t[5] * g[0] + t[4] * g[1] + t[2] * g[2],
    ]
}

/// Per-row body of the stress-only momentum equation: `a_i = sum_j
/// (m_j F_ij) (sigma_i/rho_i^2 + sigma_j/rho_j^2) . x_ij` over the cached
/// pairs `js` with `fs = m_j F(r_ij)`: [`LANES`] pairs gathered straight
/// into lanes, fixed-order partial sums; the tail pair by pair.
#[inline(always)]
fn momentum_row<V: Lanes>(i: usize, x: &[V3], sr2: &[Sym], js: &[u32], fs: &[f64]) -> V3 {
    let xi = x[i];
    let si = sr2[i];
    let zero = V::splat(0.0);
    let mut a_l = [zero; 3];
    let xiv = [V::splat(xi[0]), V::splat(xi[1]), V::splat(xi[2])];
    let siv: [V; 6] = std::array::from_fn(|c| V::splat(si[c]));
    let mut jc = js.chunks_exact(LANES);
    let mut fc = fs.chunks_exact(LANES);
    for (j4, f4) in (&mut jc).zip(&mut fc) {
        let p: [usize; LANES] = std::array::from_fn(|l| j4[l] as usize);
        let xj = |d: usize| V::from_array(std::array::from_fn(|l| x[p[l]][d]));
        let sj = |c: usize| V::from_array(std::array::from_fn(|l| sr2[p[l]][c]));
        let f = V::load(f4);
        let gx = f * (xiv[0] - xj(0));
        let gy = f * (xiv[1] - xj(1));
        let gz = f * (xiv[2] - xj(2));
        let t: [V; 6] = std::array::from_fn(|c| siv[c] + sj(c));
        let tg = sym_times(&t, [gx, gy, gz]);
        for c in 0..3 {
            a_l[c] += tg[c];
        }
    }
    let mut a = [a_l[0].sum(), a_l[1].sum(), a_l[2].sum()];
    for (&j, &f) in jc.remainder().iter().zip(fc.remainder()) {
        let j = j as usize;
        let xj = x[j];
        let sj = sr2[j];
        let gx = f * (xi[0] - xj[0]);
        let gy = f * (xi[1] - xj[1]);
        let gz = f * (xi[2] - xj[2]);
        let t: [f64; 6] = std::array::from_fn(|c| si[c] + sj[c]);
        let tg = sym_times(&t, [gx, gy, gz]);
        for c in 0..3 {
            a[c] += tg[c];
        }
    }
    a
}

/// [`momentum_row`] compiled for AVX2.
///
/// # Safety
/// The CPU must support AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn momentum_row_avx2(i: usize, x: &[V3], sr2: &[Sym], js: &[u32], fs: &[f64]) -> V3 {
    momentum_row::<crate::simd::avx::A4>(i, x, sr2, js, fs)
}

/// Momentum equation with the kernel-gradient correction (Bonet & Lok
/// 1999 form): `dv_i/dt = sum_j m_j (M_i + M_j) grad_i W_ij` with
/// `M_i = (sigma_i / rho_i^2) B_i^-1` (the corrected gradient is
/// `B_i^-T grad_i W_ij`), still antisymmetric in the pair (linear momentum
/// exact) and energy-consistent with the corrected velocity gradient.
/// Viscosity and artificial stress use the plain gradient.
#[allow(clippy::too_many_arguments)]
pub fn accelerations_corrected<K: Kernel>(
    kern: K,
    pp: &PairParams,
    x: &[V3],
    v: &[V3],
    rho: &[f64],
    mfull: &[[f64; 9]],
    r_art: &[Sym],
    cache: &PairCache,
    acc: &mut [V3],
    n_owned: usize,
) {
    let h = pp.h;
    let av = pp.av_alpha != 0.0 || pp.av_beta != 0.0;
    let art = pp.art_eps != 0.0;
    let w_dx = kern.w(pp.dx, h);
    acc[..n_owned]
        .par_iter_mut()
        .enumerate()
        .for_each(|(i, ai)| {
            let xi = x[i];
            let mi = mfull[i];
            let mut a = [0.0f64; 3];
            let (js, fs) = cache.row(i);
            for (&j, &fk) in js.iter().zip(fs) {
                let j = j as usize;
                let xj = x[j];
                let d = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
                let f = fk;
                let g = [f * d[0], f * d[1], f * d[2]];
                let mj = mfull[j];
                for r in 0..3 {
                    a[r] += (mi[r * 3] + mj[r * 3]) * g[0]
                        + (mi[r * 3 + 1] + mj[r * 3 + 1]) * g[1]
                        + (mi[r * 3 + 2] + mj[r * 3 + 2]) * g[2];
                }
                let mut extra = [0.0f64; 6];
                let any = add_viscosity_and_artificial_stress(
                    &mut extra,
                    (av, art),
                    &kern,
                    pp,
                    w_dx,
                    d,
                    (i, j),
                    v,
                    rho,
                    r_art,
                );
                if any {
                    let tg = sym_times(&extra, g);
                    for c in 0..3 {
                        a[c] += tg[c];
                    }
                }
            }
            *ai = a;
        });
}

/// The pair terms beside the stresses, added to the pair's stress sum `t`
/// (both momentum loops): Monaghan's (1992) viscosity `-Pi_ij I` for an
/// approaching pair (`v_ij . x_ij < 0`), `Pi_ij = (-alpha c mu + beta
/// mu^2) / rho_ij`, `mu = h v_ij . x_ij / (r^2 + 0.01 h^2)`; and the
/// artificial stress `(R_i + R_j) f^n`, `f = W(r) / W(dx)` (Gray, Monaghan
/// & Swift 2001). `on` = (viscosity, artificial stress) switched on;
/// returns whether a term was added.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn add_viscosity_and_artificial_stress<K: Kernel>(
    t: &mut Sym,
    on: (bool, bool),
    kern: &K,
    pp: &PairParams,
    w_dx: f64,
    d: V3,
    (i, j): (usize, usize),
    v: &[V3],
    rho: &[f64],
    r_art: &[Sym],
) -> bool {
    let (av, art) = on;
    let h = pp.h;
    let mut any = false;
    if av {
        let vi = v[i];
        let vj = v[j];
        let vd = (vi[0] - vj[0]) * d[0] + (vi[1] - vj[1]) * d[1] + (vi[2] - vj[2]) * d[2];
        if vd < 0.0 {
            let pi = monaghan_pi(pp, d, vd, rho[i], rho[j]);
            t[0] -= pi;
            t[1] -= pi;
            t[2] -= pi;
            any = true;
        }
    }
    if art {
        let r = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let fr = kern.w(r, h) / w_dx;
        let fr2 = fr * fr;
        let fnn = if pp.art_n == 4.0 {
            fr2 * fr2
        } else {
            fr.powf(pp.art_n)
        };
        let ri = r_art[i];
        let rj = r_art[j];
        for c in 0..6 {
            t[c] += (ri[c] + rj[c]) * fnn;
        }
        any = true;
    }
    any
}

/// Monaghan's (1992) `Pi_ij` of an approaching pair (`vd = v_ij . x_ij <
/// 0`): `(-alpha c mu + beta mu^2) / rho_ij`, `mu = h vd / (r^2 + 0.01
/// h^2)`.
#[inline(always)]
fn monaghan_pi(pp: &PairParams, d: V3, vd: f64, rho_i: f64, rho_j: f64) -> f64 {
    let h = pp.h;
    let r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    let mu = h * vd / (r2 + 0.01 * h * h);
    let rho_bar = 0.5 * (rho_i + rho_j);
    (-pp.av_alpha * pp.c0 * mu + pp.av_beta * mu * mu) / rho_bar
}

/// The viscous part of the accelerations of the owned particles
/// (`out.len()` of them), for the energy booking of the viscosities
/// (`Simulation`'s `energies.viscous`): the Monaghan term `-sum_j m_j Pi_ij
/// grad_i W_ij` (plain gradient, as in both momentum loops) and the bulk
/// viscosity `q` (Pa, per particle incl. ghosts; empty = off), which the
/// momentum loops see as `-q I` in `sigma / rho^2`: `-sum_j m_j (q_i /
/// rho_i^2 + q_j / rho_j^2) grad_i W_ij`, with the kernel-gradient
/// correction `-sum_j m_j (q_i/rho_i^2 B_i^-1 + q_j/rho_j^2 B_j^-1) grad_i
/// W_ij` (`binv`). Same pairs and gradient factors as the momentum loops
/// (the pair cache); fixed order per row (bit-identical for any thread
/// count); no allocation.
#[allow(clippy::too_many_arguments)]
pub fn viscous_accelerations(
    pp: &PairParams,
    x: &[V3],
    v: &[V3],
    rho: &[f64],
    q: &[f64],
    binv: Option<&[[f64; 9]]>,
    cache: &PairCache,
    out: &mut [V3],
) {
    let av = pp.av_alpha != 0.0 || pp.av_beta != 0.0;
    let bulk = !q.is_empty();
    out.par_iter_mut().enumerate().for_each(|(i, ai)| {
        let xi = x[i];
        let vi = v[i];
        let qi = if bulk { q[i] / (rho[i] * rho[i]) } else { 0.0 };
        let mut a = [0.0f64; 3];
        let (js, fs) = cache.row(i);
        for (&j, &f) in js.iter().zip(fs) {
            let j = j as usize;
            let xj = x[j];
            let d = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
            let g = [f * d[0], f * d[1], f * d[2]];
            if av {
                let vj = v[j];
                let vd = (vi[0] - vj[0]) * d[0] + (vi[1] - vj[1]) * d[1] + (vi[2] - vj[2]) * d[2];
                if vd < 0.0 {
                    let pi = monaghan_pi(pp, d, vd, rho[i], rho[j]);
                    for c in 0..3 {
                        a[c] -= pi * g[c];
                    }
                }
            }
            if bulk {
                let qj = q[j] / (rho[j] * rho[j]);
                if qi != 0.0 || qj != 0.0 {
                    match binv {
                        Some(b) => {
                            let (bi, bj) = (&b[i], &b[j]);
                            for r in 0..3 {
                                a[r] -= qi
                                    * (bi[r * 3] * g[0]
                                        + bi[r * 3 + 1] * g[1]
                                        + bi[r * 3 + 2] * g[2])
                                    + qj * (bj[r * 3] * g[0]
                                        + bj[r * 3 + 1] * g[1]
                                        + bj[r * 3 + 2] * g[2]);
                            }
                        }
                        None => {
                            for c in 0..3 {
                                a[c] -= (qi + qj) * g[c];
                            }
                        }
                    }
                }
            }
        }
        *ai = a;
    });
}

/// Artificial stress of Gray, Monaghan & Swift (2001): in the principal
/// frame of `sigma/rho^2`, `R^a = -eps sigma^a / rho^2` where `sigma^a > 0`
/// (tension), else 0; rotated back.
pub fn artificial_stress(eps: f64, sr2: &Sym) -> Sym {
    let m = nalgebra::Matrix3::new(
        sr2[0], sr2[3], sr2[5], sr2[3], sr2[1], sr2[4], sr2[5], sr2[4], sr2[2],
    );
    let e = nalgebra::SymmetricEigen::new(m);
    let mut d = nalgebra::Matrix3::zeros();
    let mut any = false;
    for k in 0..3 {
        if e.eigenvalues[k] > 0.0 {
            d[(k, k)] = -eps * e.eigenvalues[k];
            any = true;
        }
    }
    if !any {
        return [0.0; 6];
    }
    let r = e.eigenvectors * d * e.eigenvectors.transpose();
    [
        r[(0, 0)],
        r[(1, 1)],
        r[(2, 2)],
        r[(0, 1)],
        r[(1, 2)],
        r[(2, 0)],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::QuinticSpline;

    /// The AVX2 build of the rates row gives the portable build's results
    /// bit for bit (same operations per lane, same fixed summation order),
    /// and both equal the plain pair-by-pair sums to round-off.
    #[test]
    fn rates_row_is_the_same_in_every_lane_width() {
        // a jittered 7^3 lattice with a velocity field
        let dx = 1.0e-3;
        let h = dx;
        let mut x = Vec::new();
        let mut v = Vec::new();
        for k in 0..7 {
            for j in 0..7 {
                for i in 0..7 {
                    let s = ((i * 31 + j * 17 + k * 7) % 11) as f64 / 11.0 - 0.5;
                    x.push([
                        i as f64 * dx + 0.1 * dx * s,
                        j as f64 * dx - 0.07 * dx * s,
                        k as f64 * dx + 0.05 * dx * s,
                    ]);
                    v.push([10.0 * s, -3.0 * (k as f64), 2.0 * s * (i as f64)]);
                }
            }
        }
        let n = x.len();
        let mass = vec![0.9e-6; n];
        let kern = QuinticSpline;
        let supp = kern.support(h);
        let mut nl = NeighbourList::new(n, supp, 0.1 * supp, 200);
        nl.build(&x, n);
        let i = n / 2; // the centre particle: a full row
        let row = nl.of(i);
        assert!(row.len() > 100, "row of {}", row.len());
        let mut cj = vec![0u32; nl.stride];
        let mut cf = vec![0.0f64; nl.stride];
        // a non-uniform density for the density diffusion
        let dens: Vec<f64> = (0..n)
            .map(|k| 900.0 * (1.0 + 0.01 * ((k * 13 % 7) as f64 - 3.0)))
            .collect();
        let mut rec = Vec::new();
        pack_records(&x, &v, &mass, &dens, &mut rec);
        let (k, rho, g, b, dif0) = rates_row::<_, F4>(
            kern,
            h,
            supp * supp,
            true,
            false,
            i,
            &rec,
            row,
            &mut cj,
            &mut cf,
        );
        assert_eq!(dif0, 0.0);
        let (mut cj_d, mut cf_d) = (vec![0u32; nl.stride], vec![0.0f64; nl.stride]);
        let (k_d, rho_d, g_d, b_d, dif) = rates_row::<_, F4>(
            kern,
            h,
            supp * supp,
            true,
            true,
            i,
            &rec,
            row,
            &mut cj_d,
            &mut cf_d,
        );
        // the diffusion changes nothing else, bit for bit
        assert_eq!((k_d, rho_d.to_bits()), (k, rho.to_bits()));
        for c in 0..9 {
            assert_eq!(g_d[c].to_bits(), g[c].to_bits());
            assert_eq!(b_d[c].to_bits(), b[c].to_bits());
        }
        // plain sums, pair by pair
        let (mut rho_p, mut g_p, mut kk, mut dif_p) = (0.0, [0.0; 9], 0, 0.0);
        for &j in row {
            let j = j as usize;
            let d = [x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]];
            let r = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            if r >= supp {
                continue;
            }
            let f = kern.grad_factor(r, h);
            assert_eq!(cj[kk] as usize, j);
            assert_eq!(cf[kk], f * mass[j]);
            kk += 1;
            dif_p += mass[j] * f * (dens[j] - dens[i]) / dens[j];
            let vji = [v[j][0] - v[i][0], v[j][1] - v[i][1], v[j][2] - v[i][2]];
            rho_p -= mass[j] * f * (vji[0] * d[0] + vji[1] * d[1] + vji[2] * d[2]);
            for a in 0..3 {
                for c in 0..3 {
                    g_p[a * 3 + c] += mass[j] * vji[a] * f * d[c];
                }
            }
        }
        assert_eq!(k, kk);
        assert!(dif_p != 0.0);
        assert!(
            (dif - dif_p).abs() <= 1e-12 * dif_p.abs().max(1e-300) * 10.0,
            "diffusion {dif} vs {dif_p}"
        );
        let scale = g_p.iter().map(|v| v.abs()).fold(0.0, f64::max);
        assert!(
            (rho - rho_p).abs() <= 1e-12 * scale.max(rho_p.abs()),
            "{rho} vs {rho_p}"
        );
        for c in 0..9 {
            assert!(
                (g[c] - g_p[c]).abs() <= 1e-12 * scale,
                "{c}: {} vs {}",
                g[c],
                g_p[c]
            );
        }
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            let mut cj2 = vec![0u32; nl.stride];
            let mut cf2 = vec![0.0f64; nl.stride];
            // SAFETY: AVX2 detected above
            let (k2, rho2, g2, b2, dif2) = unsafe {
                rates_row_avx2(
                    kern,
                    h,
                    supp * supp,
                    true,
                    true,
                    i,
                    &rec,
                    row,
                    &mut cj2,
                    &mut cf2,
                )
            };
            assert_eq!(dif2.to_bits(), dif.to_bits());
            assert_eq!(k2, k);
            assert_eq!(rho2.to_bits(), rho.to_bits());
            assert_eq!(&cj2[..k], &cj[..k]);
            for q in 0..k {
                assert_eq!(cf2[q].to_bits(), cf[q].to_bits());
            }
            for c in 0..9 {
                assert_eq!(g2[c].to_bits(), g[c].to_bits());
                assert_eq!(b2[c].to_bits(), b[c].to_bits());
            }
        }
    }

    /// The support test in lanes (four candidates at a time, the rest of a
    /// block one by one) keeps exactly the pairs of the scalar test `r^2 <
    /// support^2`, in the row's order, with the scalar `m_j F(r_ij)`, for
    /// rows of every length around the lane and block sizes (tails of 0-3
    /// candidates, a second block), candidates exactly at the support
    /// (excluded) and a NaN position (excluded); the AVX2 build the same.
    #[test]
    fn support_test_in_lanes_keeps_the_scalar_pairs_in_order() {
        let kern = QuinticSpline;
        let h = 1.0e-3;
        let supp = kern.support(h);
        // particle 0 at the origin, then candidates: a pseudo-random cloud
        // out to 1.3 supports, every 7th exactly at the support on an axis
        let mut x: Vec<V3> = vec![[0.0; 3]];
        let mut s = 12345u64;
        let mut u = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for k in 1..200 {
            x.push(match k % 7 {
                0 => [0.0, -supp, 0.0],
                3 => [supp, 0.0, 0.0],
                _ => [0.75 * supp * u(), 0.75 * supp * u(), 0.75 * supp * u()],
            });
        }
        x[50] = [f64::NAN, 0.0, 0.0];
        let n = x.len();
        let v: Vec<V3> = (0..n).map(|k| [k as f64, -1.0, 0.5]).collect();
        let mass: Vec<f64> = (0..n).map(|k| 1e-6 * (1.0 + 0.01 * k as f64)).collect();
        let rho = vec![917.0; n];
        let mut rec = Vec::new();
        pack_records(&x, &v, &mass, &rho, &mut rec);
        for len in (0..=9).chain([63, 64, 65, 66, 67, 68, 127, 128, 131, 199]) {
            // a row in a scrambled order (the test must not rely on sorting)
            let row: Vec<u32> = (0..len as u32).map(|k| 1 + (k * 37) % 199).collect();
            let want: Vec<u32> = row
                .iter()
                .copied()
                .filter(|&j| {
                    let d = x[j as usize];
                    d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < supp * supp
                })
                .collect();
            // the portable build, and the AVX2 one where the CPU has it
            type Row = unsafe fn(
                QuinticSpline,
                f64,
                f64,
                bool,
                bool,
                usize,
                &[PairRecord],
                &[u32],
                &mut [u32],
                &mut [f64],
            ) -> (usize, f64, [f64; 9], [f64; 9], f64);
            let mut builds: Vec<Row> = vec![rates_row::<QuinticSpline, F4>];
            #[cfg(target_arch = "x86_64")]
            if std::arch::is_x86_feature_detected!("avx2") {
                builds.push(rates_row_avx2::<QuinticSpline>);
            }
            let runs = builds.into_iter().map(|f| {
                let (mut cj, mut cf) = (vec![0u32; 200], vec![0.0f64; 200]);
                // SAFETY: the AVX2 build is listed only after AVX2 was detected
                let k = unsafe {
                    f(
                        kern,
                        h,
                        supp * supp,
                        false,
                        false,
                        0,
                        &rec,
                        &row,
                        &mut cj,
                        &mut cf,
                    )
                }
                .0;
                (k, cj, cf)
            });
            for (k, cj, cf) in runs {
                assert_eq!(&cj[..k], &want[..], "row of {len}");
                for (q, &j) in want.iter().enumerate() {
                    let d = [-x[j as usize][0], -x[j as usize][1], -x[j as usize][2]];
                    let r = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                    let f = kern.grad_factor(r, h) * mass[j as usize];
                    assert_eq!(cf[q].to_bits(), f.to_bits(), "row of {len}, pair {q}");
                }
            }
        }
    }

    /// The packed records hold each particle's fields unchanged, one
    /// 64-byte-aligned cache line each.
    #[test]
    fn records_pack_the_particle_fields() {
        assert_eq!(std::mem::size_of::<PairRecord>(), 64);
        assert_eq!(std::mem::align_of::<PairRecord>(), 64);
        let x: Vec<V3> = vec![[1.0, 2.0, 3.0], [-4.0, 5.5, -0.0], [1e-3, -2e-3, 7.0]];
        let v: Vec<V3> = vec![[0.5, -70.0, 1e-9], [0.0, -0.0, 3.0], [2.0, 2.0, 2.0]];
        let mass = vec![1e-6, 2e-6, 3e-6];
        let rho = vec![900.0, 917.5, 1000.25];
        // a longer scratch vector from an earlier step: resized
        let mut rec = vec![PairRecord::new([9.0; 3], [9.0; 3], 9.0, 9.0); 5];
        pack_records(&x, &v, &mass, &rho, &mut rec);
        assert_eq!(rec.len(), 3);
        assert_eq!(rec.as_ptr() as usize % 64, 0);
        for i in 0..3 {
            let (r, x, v) = (&rec[i], x[i], v[i]);
            let want_xm = [x[0], x[1], x[2], mass[i]];
            let want_vr = [v[0], v[1], v[2], rho[i]];
            for c in 0..4 {
                assert_eq!(r.xm[c].to_bits(), want_xm[c].to_bits());
                assert_eq!(r.vr[c].to_bits(), want_vr[c].to_bits());
            }
            assert_eq!(r.x(), x);
            assert_eq!(r.v(), v);
        }
    }

    /// The lane form of the stress-only momentum sum equals the plain
    /// pair-by-pair sum to round-off, and its AVX2 build the portable one
    /// bit for bit.
    #[test]
    fn momentum_row_is_the_same_in_every_lane_width() {
        let n = 40;
        let x: Vec<V3> = (0..n)
            .map(|k| {
                let s = k as f64;
                [(s * 0.37).sin() * 1e-3, (s * 0.61).cos() * 1e-3, s * 2e-5]
            })
            .collect();
        let sr2: Vec<Sym> = (0..n)
            .map(|k| {
                let s = k as f64;
                [s, -2.0 * s, 0.5, (s * 0.3).sin(), 1.5, -(s * 0.2).cos()].map(|v| v * 1e3)
            })
            .collect();
        let i = 3;
        let js: Vec<u32> = (0..n as u32).filter(|&j| j != i as u32).collect(); // 39: a tail of 3
        let fs: Vec<f64> = js.iter().map(|&j| -1e9 * (1.0 + j as f64 * 0.01)).collect();
        let a = momentum_row::<F4>(i, &x, &sr2, &js, &fs);
        let mut p = [0.0; 3];
        for (&j, &f) in js.iter().zip(&fs) {
            let j = j as usize;
            let g: [f64; 3] = std::array::from_fn(|d| f * (x[i][d] - x[j][d]));
            let t: [f64; 6] = std::array::from_fn(|c| sr2[i][c] + sr2[j][c]);
            p[0] += t[0] * g[0] + t[3] * g[1] + t[5] * g[2];
            p[1] += t[3] * g[0] + t[1] * g[1] + t[4] * g[2];
            p[2] += t[5] * g[0] + t[4] * g[1] + t[2] * g[2];
        }
        let scale = p.iter().map(|v| v.abs()).fold(0.0, f64::max);
        assert!(scale > 0.0);
        for d in 0..3 {
            assert!(
                (a[d] - p[d]).abs() <= 1e-12 * scale,
                "{d}: {} vs {}",
                a[d],
                p[d]
            );
        }
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: AVX2 detected above
            let b = unsafe { momentum_row_avx2(i, &x, &sr2, &js, &fs) };
            for d in 0..3 {
                assert_eq!(a[d].to_bits(), b[d].to_bits());
            }
        }
    }
}
