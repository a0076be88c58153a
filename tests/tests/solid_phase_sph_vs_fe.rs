//! The solid phase of the reference impact (50 mm, 70 m/s, rigid wall,
//! Tippmann ice of models/ice/tippmann.toml), solved twice: by the SPH
//! hailstone (projectile-fmu) and by the explicit-FE hailstone (the `fe`
//! crate: updated-Lagrangian hexahedra on a cube-sphere mesh, the same
//! `materials::Tippmann` code). Issue 14, item 2: at 10, 20, 30 and 40 us
//! the failed volume fraction must agree within 0.05 (absolute) and the
//! mean contact force over the preceding 10 us within 10 %.
//!
//! Both stones' spheres touch the wall at t = 0 of the comparison. The FE
//! mesh's pole node is on the sphere and on the wall at the start. The SPH
//! starts with gap 0 (the lowest particle's contact skin on the wall), when
//! the sphere its particles fill ([`Simulation::sphere_centre`]) is still
//! `s0` above the wall (0.465 dx = 1.29 mm for the oblique lattice at
//! 2.78 mm: a particle near the pole sits almost on the sphere and its skin
//! reaches dx/2 beyond it), so its times are counted from `s0 / v` (18.45 us
//! at 2.78 mm). Measured (docs/solid-phase.md section 12): from the first
//! particle's contact the SPH's force history is the FE's delayed, by 2.8 us
//! at 0.555 mm quarter where `s0 / v` = 2.68 us, and its 0-10 us force is
//! 21-75 % under the FE's; from the sphere's contact it is within 5 % at
//! 0.926 mm quarter (6.07 against 5.80 kN), as is the relaxed packing's
//! (`s0` = 0) without a shift. At 2.78 mm two protruding particles carry
//! the contact for the first 8 us and the shift over-corrects (below).
//! The SPH failed volume fraction is the failed particle count over the
//! particle count (equal-mass particles); the FE one is the failed share of
//! the reference volume.
//!
//! Ignored with its measured numbers (from the sphere's contact: failed
//! fraction SPH / FE 0.847 / 0.040, 0.916 / 0.292, 0.968 / 0.519, 0.983 /
//! 0.630 at 10 / 20 / 30 / 40 us; 10 us force 6.94 / 5.50, 6.00 / 11.92,
//! 6.98 / 15.40, 5.68 / 17.41 kN, +26 / -50 / -55 / -67 %; from the first
//! particle's, as measured before: 0.112 / 0.694 / 0.862 / 0.928 failed,
//! 2.91 / 6.41 / 5.38 / 6.87 kN). The FE agrees with itself to the
//! issue's tolerances between quarter meshes n = 32 and 40 (failed fraction
//! within 0.043, 10 us force within 5.5 %, default bulk viscosity) but not
//! with n = 48 (failed fraction -0.060 at 20 us, force +13-15 % at 20-50
//! us: docs/solid-phase-fe.md, "Mesh convergence"), so it is not converged
//! either. The SPH is further from it than n = 32 is from n = 48: at
//! 2.78 mm it fails 0.4 more of the stone by 20 us
//! and its force is 40-55 % of the FE's at 20-40 us; refining the SPH
//! (1.85 mm, 1.39 mm quarter) does not move it toward the FE monotonically
//! (docs/solid-phase-fe.md, "SPH against the converged FE"). The FE
//! reference here is the quarter n = 32 (about 6 min on the shared 2-core
//! machine, 1.5 CPU-min). Run with `--ignored` to measure.
//!
//! With the FE's own bulk viscosity in the SPH too
//! (`SimConfig::bulk_viscosity_linear / _quadratic` = 0.06 / 1.2, the same
//! form; docs/solid-phase.md section 7) they still disagree: SPH failed
//! fraction at 20 us 0.651 / 0.319 / 0.617 / 0.528 (2.78 / 1.85 / 1.39
//! quarter / 0.926 quarter mm) against the converged FE's 0.279, 10 us
//! force at 20 us 6.4-7.9 kN against 12.1 kN; the zero-viscosity pair
//! (SPH 0.627 at 0.926 mm quarter, FE 0.509 / 0.445 at n = 32 / 40) does
//! not agree either. So the test stays ignored.
//!
//! After 20 us the inviscid FE reference depends on its hourglass
//! control and on its mesh (docs/solid-phase.md section 13): with `kappa =
//! 0.02` instead of 0.1 the quarter n = 32 stone fails 0.973 / 0.994 at 30
//! / 40 us with 5.7-5.8 kN (default 0.814 / 0.905, 10.9-11.3 kN), as the
//! SPH at 0.926 mm quarter does (0.937 / 0.987, 5.2-5.9 kN), but at n = 48
//! the same `kappa` gives 0.872 / 0.968 with 12.2 / 9.6 kN: the FE's
//! one-point hexahedra keep an elastic hourglass resistance in failed and
//! yielding elements that the reference's ice does not have, and the FE
//! is converged in neither after 20 us.
//!
//! On the mirror rigid wall (`contact.wall = "mirror"`, ghost images across
//! z = 0 with a backstop at dx/4; docs/solid-phase.md section 8, measured
//! with `tests/examples/wall_compare.rs`) the SPH's force rises toward the
//! FE's but the stone fails more: failed fraction at 20 us 0.728 / 0.517 /
//! 0.832 / 0.837 (b = 0; 2.78 / 1.85 / 1.39 quarter / 0.926 quarter mm)
//! against the FE's 0.445 (n = 40, b = 0), 0.691 / 0.468 / 0.769 / 0.714
//! with b = 0.06 / 1.2 against 0.279; 10 us force at 20 us 9.6-11.1 kN
//! against 10.3 / 12.1 kN, at 10 us 3.5-7.8 kN against 5.5 / 5.8 kN. Not
//! within 0.05 / 10 % either: still ignored.

use fe::impact::{run_impact, ImpactConfig};
use materials::{IceModel, Tippmann};
use projectile_fmu::{SimConfig, Simulation};

const TIMES_US: [usize; 4] = [10, 20, 30, 40];

/// A region of the stone by initial (r / R, polar angle in degrees).
type Region = (&'static str, fn(f64, f64) -> bool);

/// `(failed fraction, 10 us mean force)` at 10, 20, 30, 40 us of the SPH,
/// the times counted from the contact of the stone's sphere (`t0 = s0 / v`,
/// `s0` the height of the lowest point of the sphere the particles fill,
/// [`Simulation::sphere_centre`], above the wall when the lowest particle's
/// contact skin touches it at t = 0); also returns `t0` and the particle
/// count.
fn sph(spacing: f64) -> (Vec<(f64, f64)>, f64, usize) {
    let cfg = SimConfig {
        spacing,
        gap: 0.0,
        ..SimConfig::default()
    };
    let mut sim = Simulation::new(cfg).unwrap();
    let n = sim.particles.len();
    let t0 = sim.sphere_contact_time().unwrap();
    let mut out = Vec::new();
    let h = 0.1e-6;
    let mut f = Vec::new();
    // windows of 0.1 us from t0 on (the ones before it are not compared)
    sim.advance_to(t0).unwrap();
    for k in 1..=400 {
        sim.begin_window(None);
        sim.advance_to(t0 + k as f64 * h).unwrap();
        f.push(sim.window_mean_force()[2]);
        if k % 100 == 0 && TIMES_US.contains(&(k / 10)) {
            let mean = f[k - 100..k].iter().sum::<f64>() / 100.0;
            out.push((sim.diagnostics().failed as f64 / n as f64, mean));
        }
    }
    (out, t0, n)
}

/// The same quantities of the FE solution with `n` core divisions (the
/// quarter stone: whole-stone totals, docs/solid-phase-fe.md).
fn fe(n: usize) -> (Vec<(f64, f64)>, usize) {
    let cfg = ImpactConfig {
        divisions: n,
        t_end: 4e-5,
        dt_out: 1e-6,
        symmetry: fe::impact::Symmetry::Quarter,
        ..ImpactConfig::default()
    };
    let run = run_impact(&cfg, Tippmann::new(&IceModel::default())).unwrap();
    assert!(
        run.ended_early.is_none(),
        "FE ended early: {:?}",
        run.ended_early
    );
    let out = TIMES_US
        .iter()
        .map(|&k| {
            let s = &run.samples[k - 1];
            let mean = run.samples[k - 10..k].iter().map(|s| s.force).sum::<f64>() / 10.0;
            (s.failed_fraction, mean)
        })
        .collect();
    (out, run.elements)
}

#[test]
#[ignore = "known disagreement (measured): SPH dx 2.78 mm, times from its sphere's contact (18.45 us after its first particle's), vs the mesh-converged FE (quarter n = 32; n = 40 within 0.05 / 10 %), failed fraction 0.847/0.040, 0.916/0.292, 0.968/0.519, 0.983/0.630 at 10/20/30/40 us (SPH fails MORE), 10 us mean force 6.94/5.50, 6.00/11.92, 6.98/15.40, 5.68/17.41 kN (+26/-50/-55/-67 %); docs/solid-phase-fe.md, docs/solid-phase.md section 12"]
fn sph_and_fe_agree_on_the_solid_phase() {
    let spacing = 2.78e-3;
    let (s, t0, np) = sph(spacing);
    let (f, ne) = fe(32);
    println!(
        "solid phase, SPH dx = {:.2} mm ({np} particles; times from its sphere's contact, {:.2} us after its first particle's) vs FE quarter n = 32 ({ne} hexahedra):",
        spacing * 1e3,
        t0 * 1e6
    );
    let mut bad = Vec::new();
    for (i, &t) in TIMES_US.iter().enumerate() {
        let (fs, ms) = s[i];
        let (ff, mf) = f[i];
        println!(
            "  {t} us: failed {fs:.3} (SPH) vs {ff:.3} (FE), diff {:+.3}; 10 us mean force {:.2} vs {:.2} kN ({:+.1}%)",
            fs - ff,
            ms / 1e3,
            mf / 1e3,
            100.0 * (ms / mf - 1.0)
        );
        if (fs - ff).abs() > 0.05 {
            bad.push(format!("{t} us: failed fraction {fs:.3} vs {ff:.3}"));
        }
        if (ms / mf - 1.0).abs() > 0.10 {
            bad.push(format!(
                "{t} us: 10 us force {:.2} vs {:.2} kN",
                ms / 1e3,
                mf / 1e3
            ));
        }
    }
    assert!(bad.is_empty(), "SPH and FE disagree: {}", bad.join("; "));
}

/// Measurement, not a check: the SPH solid phase at the spacing
/// `SPH_SPACING_MM` (default 2.78), `SPH_QUARTER=1` for the quarter stone
/// (`Symmetry::Quarter`: a quarter of the particles, whole-stone force),
/// `SPH_LATTICE=relaxed` for the relaxed packing, to `SPH_END_US` (default
/// 50): failed fraction and 10 us mean force every 10 us from the first
/// particle's contact, for docs/solid-phase-fe.md, and at 10-40 us from the
/// sphere's contact (docs/solid-phase.md section 12). `cargo test --release -p tests --test
/// solid_phase_sph_vs_fe measure_sph -- --ignored --nocapture`.
#[test]
#[ignore = "a measurement (minutes at fine spacings), not a check"]
fn measure_sph() {
    let env = |k: &str, d: f64| {
        std::env::var(k)
            .ok()
            .and_then(|v| v.parse::<f64>().ok())
            .unwrap_or(d)
    };
    let spacing = env("SPH_SPACING_MM", 2.78) * 1e-3;
    let quarter = env("SPH_QUARTER", 0.0) != 0.0;
    let end = env("SPH_END_US", 50.0).round() as usize;
    let lattice = match std::env::var("SPH_LATTICE").as_deref() {
        Err(_) | Ok("oblique") => projectile_fmu::particles::LatticeOrientation::Oblique,
        Ok("relaxed") => projectile_fmu::particles::LatticeOrientation::Relaxed,
        Ok(o) => panic!("SPH_LATTICE must be oblique or relaxed, got {o}"),
    };
    let cfg = SimConfig {
        spacing,
        gap: 0.0,
        lattice,
        symmetry: if quarter {
            projectile_fmu::symmetry::Symmetry::Quarter
        } else {
            projectile_fmu::symmetry::Symmetry::None
        },
        ..SimConfig::default()
    };
    let t0 = std::time::Instant::now();
    let mut sim = Simulation::new(cfg).unwrap();
    // the sphere's contact: its lowest point reaches the wall s0 / v after
    // the lowest particle's skin (docs/solid-phase.md section 12)
    let t_sphere = sim.sphere_contact_time().unwrap();
    let mut failed_t = Vec::new();
    // owned particles (the quarter's Particles::len counts its mirror ghosts)
    let n = sim.n_owned();
    // initial position by particle identity, relative to the stone's centre
    // (on the axis; height the owned particles' mean)
    let zc = sim.particles.x[..n].iter().map(|x| x[2]).sum::<f64>() / n as f64;
    let mut x0 = vec![[0.0; 3]; n];
    for i in 0..n {
        let x = sim.particles.x[i];
        x0[sim.particles.id[i] as usize] = [x[0], x[1], x[2] - zc];
    }
    let rad = 0.5 * SimConfig::default().diameter;
    let mut tf = vec![f64::NAN; n];
    let mut f = Vec::new();
    let w = 0.2e-6;
    let per_us = 5;
    let mut first: Option<(f64, Vec<(f64, f64)>)> = None;
    for k in 1..=end * per_us {
        let t = k as f64 * w;
        sim.begin_window(None);
        sim.advance_to(t).unwrap();
        f.push(sim.window_mean_force()[2]);
        failed_t.push(sim.diagnostics().failed as f64 / n as f64);
        let mut new = Vec::new();
        for i in 0..n {
            let id = sim.particles.id[i] as usize;
            if sim.particles.failed[i] && tf[id].is_nan() {
                tf[id] = t;
                let c = x0[id];
                let r = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
                new.push((r / rad, (-c[2] / r).clamp(-1.0, 1.0).acos().to_degrees()));
            }
        }
        if first.is_none() && !new.is_empty() {
            first = Some((t, new));
        }
        if k % (10 * per_us) == 0 {
            let ku = k / per_us;
            let mean = f[k - 10 * per_us..k].iter().sum::<f64>() / (10 * per_us) as f64;
            println!(
                "SPH dx {:.3} mm{} ({n} particles): {ku} us failed {:.4} 10 us force {:.3} kN ({:.0} s)",
                spacing * 1e3,
                if quarter { " quarter" } else { "" },
                sim.diagnostics().failed as f64 / n as f64,
                mean / 1e3,
                t0.elapsed().as_secs_f64()
            );
        }
    }
    // the same from the sphere's contact (to the window that ends nearest
    // t_sphere + T)
    let k0 = (t_sphere / w).round() as usize;
    let row: Vec<String> = TIMES_US
        .iter()
        .filter(|&&tt| k0 + tt * per_us <= f.len())
        .map(|&tt| {
            let k = k0 + tt * per_us;
            let mean = f[k - 10 * per_us..k].iter().sum::<f64>() / (10 * per_us) as f64;
            format!("{tt} us: {:.4}, {:.3} kN", failed_t[k - 1], mean / 1e3)
        })
        .collect();
    println!(
        "from the sphere's contact (t = {:.2} us): {}",
        t_sphere * 1e6,
        row.join(" | ")
    );
    if let Some((t, pts)) = &first {
        println!(
            "first failure at {:.1} us (window {:.1} us): {} particles, (r/R, polar deg) {:?}",
            t * 1e6,
            w * 1e6,
            pts.len(),
            &pts[..pts.len().min(6)]
        );
    }
    // the regions of docs/solid-phase-fe.md (initial positions)
    let polar = |c: [f64; 3]| {
        let r = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
        (r / rad, (-c[2] / r).clamp(-1.0, 1.0).acos().to_degrees())
    };
    let regions: [Region; 5] = [
        ("front th<60", |_, th| th < 60.0),
        ("equator 60-120", |_, th| (60.0..=120.0).contains(&th)),
        ("rear th>120", |_, th| th > 120.0),
        ("core r<0.5", |r, _| r < 0.5),
        ("surface r>0.8", |r, _| r > 0.8),
    ];
    for tt in [10.0, 20.0, 30.0] {
        let row: Vec<String> = regions
            .iter()
            .map(|(name, inside)| {
                let sel: Vec<usize> = (0..n)
                    .filter(|&i| {
                        let (r, th) = polar(x0[i]);
                        inside(r, th)
                    })
                    .collect();
                let nf = sel.iter().filter(|&&i| tf[i] <= tt * 1e-6 + 1e-12).count();
                format!("{name} {:.2}", nf as f64 / sel.len().max(1) as f64)
            })
            .collect();
        println!("failed at {tt} us: {}", row.join(", "));
    }
    let mut cap: Vec<f64> = (0..n)
        .filter(|&i| {
            let (r, th) = polar(x0[i]);
            r > 0.8 && th > 150.0
        })
        .map(|i| if tf[i].is_nan() { f64::INFINITY } else { tf[i] })
        .collect();
    cap.sort_by(f64::total_cmp);
    if !cap.is_empty() {
        println!(
            "rear cap (r > 0.8 R, polar > 150 deg, {} particles): first failure {:.1} us, half failed {:.1} us",
            cap.len(),
            cap[0] * 1e6,
            cap[cap.len() / 2] * 1e6
        );
    }
}
