//! Where and when the SPH stone and the FE stone fail after 20 us, and in
//! what state (issue 14; docs/solid-phase.md section 13): the 50 mm
//! reference stone at 70 m/s on the rigid wall, Tippmann ice of
//! models/ice/tippmann.toml, no artificial or bulk viscosity in either
//! (the reference's setting), both quarter stones, times counted from the
//! contact of the stone's sphere (docs/solid-phase.md section 12).
//!
//! ```sh
//! cargo run --release -p hail-tests --example late_failure -- SPH_DX FE_N T_END_US
//! # e.g. SPH 0.926 mm quarter, FE n = 32 quarter, to 32 us:
//! cargo run --release -p hail-tests --example late_failure -- 0.926e-3 32 32
//! ```
//! `SPH_DX = 0` skips the SPH, `FE_N = 0` the FE. Environment: `AS=EPS`
//! the SPH's Monaghan artificial stress (`SimConfig::artificial_stress`),
//! `CORR=1` its corrected kernel gradient, `HG=KAPPA` the FE's hourglass
//! stiffness (default 0.1), `HGF=KAPPA` the FE's hourglass stiffness of
//! failed elements (`UlConfig::hourglass_failed`; default: `HG`'s),
//! `HGV=KAPPA_V` the FE's viscous hourglass coefficient of failed elements
//! (`UlConfig::hourglass_failed_viscous`; default none; docs/solid-phase.md
//! section 14), `B1=.. B2=..` the FE's bulk viscosity (default 0, 0).
//!
//! Each material point (SPH particle, followed by id; FE element) is
//! binned by its initial place: polar angle from the first-contact pole
//! (0-30, 30-60, 60-90, 90-120, 120-180 deg) and distance from the
//! sphere's centre (r/R 0-0.5, 0.5-0.8, 0.8-1). Every 0.2 us the failed
//! flag is read; for a point that failed since the last sample, the state
//! of that last sample is kept: the share of its neighbours already failed
//! (SPH: particles within the kernel support; FE: elements sharing a
//! node), its pressure `p`, the pressure its density means `p_rho = K
//! ln(rho / rho0)` and its von Mises stress. Printed per solver: failed
//! share by bin at 10-40 us; for the points failing between 20 and 30 us
//! the mean of those states; and, at 15, 20, 25 and 30 us, the state of
//! the failed and the intact material per bin (failed: mean `p`, mean
//! `p_rho`, mean `rho / rho0`; intact: mean `p`, von Mises; all: mean
//! velocity away from the axis and along it). Weights: particle count
//! (equal masses), element reference volume. Plus the contact force's
//! 10 us means at 10, 20, 30, 40 us.

use fe::ball::{ball, retain};
use fe::impact::{Advance, UlConfig, UlSolid};
use fe::ul::{BulkViscosity, Gradient};
use materials::ConstitutiveModel;
use materials::{IceModel, Tippmann};
use projectile_fmu::kernel::{Kernel, QuinticSpline};
use projectile_fmu::symmetry::Symmetry;
use projectile_fmu::{SimConfig, Simulation};

const D: f64 = 0.05;
const V: f64 = 70.0;
const DT: f64 = 0.2e-6;
const POLAR: [f64; 6] = [0.0, 30.0, 60.0, 90.0, 120.0, 180.01];
const RADIAL: [f64; 4] = [0.0, 0.5, 0.8, 1.2];
const SNAP_US: [f64; 4] = [15.0, 20.0, 25.0, 30.0];

/// One material point's state at a sample.
#[derive(Clone, Copy, Default)]
struct State {
    failed: bool,
    p: f64,
    p_rho: f64,
    rho_ratio: f64,
    vm: f64,
    v_out: f64,
    v_z: f64,
    /// Share of the neighbours failed, and the neighbourhood's mean
    /// `p_rho` (SPH: Shepard mean over the kernel support; FE: volume mean
    /// over the elements sharing a node), the point itself included.
    nb_failed: f64,
    nb_p_rho: f64,
}

/// What a solver hands the analysis.
struct Record {
    /// Bin of each point (polar index * 3 + radial index) and its weight.
    bin: Vec<usize>,
    w: Vec<f64>,
    /// Failure time (s from the sphere's contact; infinite: not failed).
    t_fail: Vec<f64>,
    /// At the last sample before failure and at the first after it.
    before: Vec<State>,
    after: Vec<State>,
    /// States at SNAP_US.
    snaps: Vec<Vec<State>>,
    /// Contact force every DT (N, whole stone).
    force: Vec<f64>,
    /// Further lines to print.
    notes: Vec<String>,
}

impl Record {
    /// The time reached (s from the sphere's contact).
    fn end(&self) -> f64 {
        self.force.len() as f64 * DT
    }

    /// Book sample `k` (time `k DT`), given the states at the sample before
    /// (`prev`) and now: each point that has failed since, with its state
    /// on either side, and the states at the next of [`SNAP_US`].
    fn sample(&mut self, k: usize, prev: &[State], now: &[State]) {
        let t = k as f64 * DT;
        for (p, st) in now.iter().enumerate() {
            if st.failed && self.t_fail[p].is_infinite() {
                self.t_fail[p] = t;
                self.before[p] = prev[p];
                self.after[p] = *st;
            }
        }
        let next = self.snaps.len();
        if next < SNAP_US.len() && (t * 1e6 - SNAP_US[next]).abs() < 1e-6 {
            self.snaps.push(now.to_vec());
        }
    }
}

fn bin_of(c: [f64; 3]) -> usize {
    let r = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
    let th = if r > 0.0 {
        (-c[2] / r).clamp(-1.0, 1.0).acos().to_degrees()
    } else {
        90.0
    };
    let rr = r / (0.5 * D);
    let ip = (0..5).find(|&k| th < POLAR[k + 1]).unwrap_or(4);
    let ir = (0..3).find(|&k| rr < RADIAL[k + 1]).unwrap_or(2);
    ip * 3 + ir
}

fn bin_name(b: usize) -> String {
    format!(
        "{:.0}-{:.0} deg, r/R {}-{}",
        POLAR[b / 3],
        POLAR[b / 3 + 1].floor(),
        RADIAL[b % 3],
        RADIAL[b % 3 + 1].min(1.0)
    )
}

fn von_mises(s: &[f64; 6]) -> f64 {
    (1.5 * (s[0] * s[0]
        + s[1] * s[1]
        + s[2] * s[2]
        + 2.0 * (s[3] * s[3] + s[4] * s[4] + s[5] * s[5])))
        .sqrt()
}

fn env_f64(k: &str) -> Option<f64> {
    std::env::var(k).ok().map(|v| {
        v.parse().unwrap_or_else(|_| {
            eprintln!("{k} must be a number, got {v:?}");
            std::process::exit(2)
        })
    })
}

fn sph(dx: f64, t_end: f64) -> Record {
    let cfg = SimConfig {
        spacing: dx,
        gap: 0.0,
        symmetry: Symmetry::Quarter,
        artificial_stress: env_f64("AS").unwrap_or(0.0),
        corrected_gradient: env_f64("CORR").unwrap_or(0.0) != 0.0,
        ..SimConfig::default()
    };
    assert!(cfg.av_alpha == 0.0 && cfg.bulk_viscosity_linear == 0.0);
    let supp = QuinticSpline.support(cfg.h());
    let mut sim = Simulation::new(cfg).unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(2)
    });
    let t0 = sim.sphere_contact_time().unwrap();
    let c = sim.sphere_centre().unwrap();
    let (k_bulk, rho0) = (sim.material.bulk_modulus(), sim.material.rho0());
    let n = sim.n_owned();
    let mut bin = vec![0; n];
    for i in 0..n {
        let x = sim.particles.x[i];
        bin[sim.particles.id[i] as usize] = bin_of([x[0] - c[0], x[1] - c[1], x[2] - c[2]]);
    }
    let mut rec = Record {
        bin,
        w: vec![1.0; n],
        t_fail: vec![f64::INFINITY; n],
        before: vec![State::default(); n],
        after: vec![State::default(); n],
        snaps: Vec::new(),
        force: Vec::new(),
        notes: Vec::new(),
    };
    let kern = QuinticSpline;
    let h = sim.cfg.h();
    let state = |sim: &Simulation, i: usize| {
        let p = &sim.particles;
        let x = p.x[i];
        let rxy = (x[0] * x[0] + x[1] * x[1]).sqrt().max(1e-12);
        let (mut ws, mut wr, mut nb, mut nf) = (0.0, 0.0, 0usize, 0usize);
        for j in std::iter::once(i).chain(sim.nl.of(i).iter().map(|&j| j as usize)) {
            let r = (0..3)
                .map(|a| (p.x[j][a] - x[a]).powi(2))
                .sum::<f64>()
                .sqrt();
            if r < supp {
                let w = kern.w(r, h) * p.mass[j] / p.rho[j];
                ws += w;
                wr += w * materials::pressure(k_bulk, rho0, p.rho[j]);
                if j != i {
                    nb += 1;
                    nf += p.failed[j] as usize;
                }
            }
        }
        State {
            failed: p.failed[i],
            p: p.p[i],
            p_rho: materials::pressure(k_bulk, rho0, p.rho[i]),
            rho_ratio: p.rho[i] / rho0,
            vm: von_mises(&p.s[i]),
            v_out: (p.v[i][0] * x[0] + p.v[i][1] * x[1]) / rxy,
            v_z: p.v[i][2],
            nb_failed: nf as f64 / nb.max(1) as f64,
            nb_p_rho: wr / ws,
        }
    };
    sim.advance_to(t0).unwrap();
    let steps = (t_end / DT).round() as usize;
    // the last sample's states, by id
    let mut prev: Vec<State> = vec![State::default(); n];
    for k in 0..=steps {
        if k > 0 {
            sim.begin_window(None);
            sim.advance_to(t0 + k as f64 * DT).unwrap();
            rec.force.push(sim.window_mean_force()[2]);
        }
        let mut now = vec![State::default(); n];
        for i in 0..n {
            now[sim.particles.id[i] as usize] = state(&sim, i);
        }
        rec.sample(k, &prev, &now);
        prev = now;
    }
    eprintln!(
        "SPH dx {:.3} mm quarter: {n} particles, sphere contact at {:.2} us",
        dx * 1e3,
        t0 * 1e6
    );
    rec
}

fn fe(n_div: usize, t_end: f64) -> Record {
    let r = 0.5 * D;
    let mesh = retain(&ball(D, n_div, [0.0, 0.0, r]).unwrap(), |c| {
        c[0] > 0.0 && c[1] > 0.0
    });
    let solver = UlConfig {
        bulk_viscosity: BulkViscosity {
            linear: env_f64("B1").unwrap_or(0.0),
            quadratic: env_f64("B2").unwrap_or(0.0),
        },
        hourglass: env_f64("HG").unwrap_or(UlConfig::default().hourglass),
        hourglass_failed: env_f64("HGF"),
        hourglass_failed_viscous: env_f64("HGV"),
        ..UlConfig::default()
    };
    let model = Tippmann::new(&IceModel::default());
    let (k_bulk, rho0) = (model.bulk_modulus(), model.rho0());
    let mut s = UlSolid::new(&mesh, model, solver, [0.0, 0.0, -V], r).unwrap();
    s.mirror(0).unwrap();
    s.mirror(1).unwrap();
    let ne = s.elements.len();
    let mut rec = Record {
        bin: (0..ne)
            .map(|e| {
                let c = s.centroid(e);
                bin_of([c[0], c[1], c[2] - r])
            })
            .collect(),
        w: s.elements.iter().map(|e| e.v0).collect(),
        t_fail: vec![f64::INFINITY; ne],
        before: vec![State::default(); ne],
        after: vec![State::default(); ne],
        snaps: Vec::new(),
        force: Vec::new(),
        notes: Vec::new(),
    };
    // elements sharing a node
    let mut of_node: Vec<Vec<usize>> = vec![Vec::new(); s.x.len()];
    for (e, el) in s.elements.iter().enumerate() {
        for &a in &el.nodes {
            of_node[a as usize].push(e);
        }
    }
    let nbrs: Vec<Vec<usize>> = (0..ne)
        .map(|e| {
            let mut v: Vec<usize> = s.elements[e]
                .nodes
                .iter()
                .flat_map(|&a| of_node[a as usize].iter().copied())
                .filter(|&f| f != e)
                .collect();
            v.sort_unstable();
            v.dedup();
            v
        })
        .collect();
    let state = |s: &UlSolid<Tippmann>, e: usize| {
        let st = &s.states[e].mat;
        let el = &s.elements[e];
        let x: [[f64; 3]; 8] = std::array::from_fn(|a| s.x[el.nodes[a] as usize]);
        let rho = rho0 * el.v0 / Gradient::new(&x).volume;
        let mut v = [0.0; 3];
        for a in 0..8 {
            for c in 0..3 {
                v[c] += 0.125 * s.v[el.nodes[a] as usize][c];
            }
        }
        let c = s.centroid(e);
        let rxy = (c[0] * c[0] + c[1] * c[1]).sqrt().max(1e-12);
        State {
            failed: st.failed,
            p: st.p,
            p_rho: materials::pressure(k_bulk, rho0, rho),
            rho_ratio: rho / rho0,
            vm: von_mises(&st.s),
            v_out: (v[0] * c[0] + v[1] * c[1]) / rxy,
            v_z: v[2],
            nb_failed: 0.0,
            nb_p_rho: 0.0,
        }
    };
    let w0 = rec.w.clone();
    let states = |s: &UlSolid<Tippmann>| {
        let mut st: Vec<State> = (0..ne).map(|e| state(s, e)).collect();
        for e in 0..ne {
            let (mut w, mut wf, mut wr) = (w0[e], 0.0, w0[e] * st[e].p_rho);
            for &f in &nbrs[e] {
                w += w0[f];
                wf += w0[f] * st[f].failed as u8 as f64;
                wr += w0[f] * st[f].p_rho;
            }
            st[e].nb_failed = wf / (w - w0[e]).max(1e-30);
            st[e].nb_p_rho = wr / w;
        }
        st
    };
    let steps = (t_end / DT).round() as usize;
    let mut prev: Vec<State> = states(&s);
    for k in 1..=steps {
        let imp0 = s.wall_impulse;
        if let Advance::Distorted { time, element } = s.advance_to(k as f64 * DT).unwrap() {
            eprintln!("FE: element {element} inverted at {time:e} s; ends there");
            break;
        }
        rec.force.push(4.0 * (s.wall_impulse - imp0) / DT);
        let now = states(&s);
        rec.sample(k, &prev, &now);
        prev = now;
        if k % 25 == 0 {
            // work done on the hourglass resistance (J, whole stone) by the
            // elements failed now and by the intact ones, against the
            // kinetic energy
            let (mut hf, mut hi) = (0.0, 0.0);
            for st in &s.states {
                if st.mat.failed {
                    hf += 4.0 * st.hourglass_work;
                } else {
                    hi += 4.0 * st.hourglass_work;
                }
            }
            let e = s.energies();
            rec.notes.push(format!(
                "{:.0} us: hourglass work {:.3} J in failed elements, {:.3} J in intact ones; kinetic {:.2} J, elastic {:.3} J, dissipated {:.3} J",
                k as f64 * DT * 1e6,
                hf,
                hi,
                4.0 * e.kinetic,
                4.0 * e.elastic,
                4.0 * e.dissipated
            ));
        }
    }
    eprintln!(
        "FE n = {n_div} quarter: {ne} elements, hourglass {}",
        solver.hourglass
    );
    rec
}

fn report(name: &str, r: &Record) {
    let nb = 15;
    let mut wsum = vec![0.0; nb];
    for (i, &b) in r.bin.iter().enumerate() {
        wsum[b] += r.w[i];
    }
    let wtot: f64 = wsum.iter().sum();
    println!("\n## {name}");
    let f10: Vec<String> = [10usize, 20, 30, 40]
        .iter()
        .filter(|&&t| t * 5 <= r.force.len())
        .map(|&t| {
            let k = t * 5;
            let m = r.force[k - 50..k].iter().sum::<f64>() / 50.0;
            let ff = (0..r.bin.len())
                .filter(|&i| r.t_fail[i] <= t as f64 * 1e-6 + 1e-12)
                .map(|i| r.w[i])
                .sum::<f64>()
                / wtot;
            format!("{t} us: failed {ff:.3}, {:.2} kN", m / 1e3)
        })
        .collect();
    println!(
        "whole stone (to {:.1} us): {}",
        r.end() * 1e6,
        f10.join(" | ")
    );
    for l in &r.notes {
        println!("- {l}");
    }
    println!("\nfailed share by initial place at 10 / 15 / 20 / 25 / 30 / 35 / 40 us:\n");
    println!("| bin | volume share | 10 | 15 | 20 | 25 | 30 | 35 | 40 |");
    println!("|---|---|---|---|---|---|---|---|---|");
    let members =
        |b: usize| -> Vec<usize> { (0..r.bin.len()).filter(|&i| r.bin[i] == b).collect() };
    for b in 0..nb {
        let idx = members(b);
        if idx.is_empty() {
            continue;
        }
        let cols: Vec<String> = [10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 40.0]
            .iter()
            .map(|&t: &f64| {
                if t * 1e-6 > r.end() + 1e-12 {
                    return "-".to_string();
                }
                let w: f64 = idx
                    .iter()
                    .filter(|&&i| r.t_fail[i] <= t * 1e-6 + 1e-12)
                    .map(|&i| r.w[i])
                    .sum();
                format!("{:.2}", w / wsum[b])
            })
            .collect();
        println!(
            "| {} | {:.3} | {} |",
            bin_name(b),
            wsum[b] / wtot,
            cols.join(" | ")
        );
    }
    for (ta, tb) in [(10.0, 20.0), (20.0, 30.0)] {
        println!(
            "\npoints failing in {ta}-{tb} us (share of the bin); at the last sample (0.2 us) before failure: failed-neighbour share, p, von Mises, share with p > 0, neighbourhood mean p_rho; at the first sample after: p_rho, neighbourhood mean p_rho (MPa):\n"
        );
        println!("| bin | failing | before: nbr failed | p | vM | p > 0 | nbr p_rho | after: p_rho | nbr p_rho |");
        println!("|---|---|---|---|---|---|---|---|---|");
        for b in 0..nb {
            let idx = members(b);
            let late: Vec<usize> = idx
                .iter()
                .copied()
                .filter(|&i| r.t_fail[i] > ta * 1e-6 + 1e-12 && r.t_fail[i] <= tb * 1e-6 + 1e-12)
                .collect();
            let wl: f64 = late.iter().map(|&i| r.w[i]).sum();
            if wl == 0.0 {
                continue;
            }
            let mean =
                |f: &dyn Fn(usize) -> f64| late.iter().map(|&i| r.w[i] * f(i)).sum::<f64>() / wl;
            println!(
                "| {} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} |",
                bin_name(b),
                wl / wsum[b],
                mean(&|i| r.before[i].nb_failed),
                mean(&|i| r.before[i].p * 1e-6),
                mean(&|i| r.before[i].vm * 1e-6),
                mean(&|i| (r.before[i].p > 0.0) as u8 as f64),
                mean(&|i| r.before[i].nb_p_rho * 1e-6),
                mean(&|i| r.after[i].p_rho * 1e-6),
                mean(&|i| r.after[i].nb_p_rho * 1e-6),
            );
        }
    }
    for (s, snap) in r.snaps.iter().enumerate() {
        println!(
            "\nstate at {} us: failed share; failed material: mean p, p_rho (MPa), rho/rho0; intact: mean p, von Mises (MPa); all: mean v away from the axis, v_z (m/s):\n",
            SNAP_US[s]
        );
        println!("| bin | failed | failed p | failed p_rho | failed rho/rho0 | intact p | intact vM | intact rms(p_rho - nbr p_rho) | v_out | v_z |");
        println!("|---|---|---|---|---|---|---|---|---|---|");
        for b in 0..nb {
            let idx: Vec<usize> = (0..r.bin.len()).filter(|&i| r.bin[i] == b).collect();
            if idx.is_empty() {
                continue;
            }
            let avg = |sel: &dyn Fn(&State) -> bool, f: &dyn Fn(&State) -> f64| {
                let (mut w, mut a) = (0.0, 0.0);
                for &i in &idx {
                    if sel(&snap[i]) {
                        w += r.w[i];
                        a += r.w[i] * f(&snap[i]);
                    }
                }
                (a / w.max(1e-30), w)
            };
            let (_, wf) = avg(&|s| s.failed, &|_| 0.0);
            let fp = avg(&|s| s.failed, &|s| s.p * 1e-6).0;
            let fr = avg(&|s| s.failed, &|s| s.p_rho * 1e-6).0;
            let fj = avg(&|s| s.failed, &|s| s.rho_ratio).0;
            let ip = avg(&|s| !s.failed, &|s| s.p * 1e-6).0;
            let iv = avg(&|s| !s.failed, &|s| s.vm * 1e-6).0;
            let noise = avg(&|s| !s.failed, &|s| ((s.p_rho - s.nb_p_rho) * 1e-6).powi(2))
                .0
                .sqrt();
            let vo = avg(&|_| true, &|s| s.v_out).0;
            let vz = avg(&|_| true, &|s| s.v_z).0;
            println!(
                "| {} | {:.2} | {fp:.2} | {fr:.2} | {fj:.4} | {ip:.2} | {iv:.2} | {noise:.2} | {vo:.1} | {vz:.1} |",
                bin_name(b),
                wf / wsum[b]
            );
        }
    }
}

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    if a.len() != 3 {
        eprintln!("usage: late_failure SPH_DX FE_N T_END_US");
        std::process::exit(2);
    }
    let num = |i: usize| -> f64 {
        a[i].parse().unwrap_or_else(|_| {
            eprintln!("argument {} = {:?} is not a number", i + 1, a[i]);
            std::process::exit(2)
        })
    };
    let (dx, n_div, t_end) = (num(0), num(1) as usize, num(2) * 1e-6);
    if dx > 0.0 {
        report(
            &format!("SPH dx {:.3} mm quarter", dx * 1e3),
            &sph(dx, t_end),
        );
    }
    if n_div > 0 {
        report(&format!("FE n = {n_div} quarter"), &fe(n_div, t_end));
    }
}
