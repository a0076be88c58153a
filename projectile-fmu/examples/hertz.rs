//! Elastic stone on the rigid wall against Hertz (McLaskey & Glaser 2012
//! eq. 7, data.md section 4): the default configuration with the yield
//! strength and the tensile failure pressure out of reach (1e10 Pa), so the
//! contact law is the default's (critically damped unless `DAMP`).
//!
//! `cargo run --release -p projectile-fmu --example hertz -- [spacing_m] [velocity_mps]`
//! with `ROT` (0 oblique, 1 diagonal, 2 axes, 3 relaxed), `SEED`, `DAMP`, `PS` (penalty stiffness scale).

use projectile_fmu::particles::LatticeOrientation;
use projectile_fmu::{SimConfig, Simulation};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mut cfg = SimConfig::default();
    cfg.spacing = args
        .get(1)
        .map_or(cfg.spacing, |s| s.parse().expect("spacing_m"));
    cfg.velocity = args
        .get(2)
        .map_or(20.0, |s| s.parse().expect("velocity_mps"));
    let env = |k: &str| std::env::var(k).ok().map(|v| v.parse::<f64>().expect(k));
    if let Some(v) = env("ROT") {
        cfg.lattice = LatticeOrientation::from_code(v as i32).expect("ROT: 0..3");
    }
    if let Some(v) = env("SEED") {
        cfg.packing_seed = v as u64;
    }
    if let Some(v) = env("DAMP") {
        cfg.contact_damping = v;
    }
    if let Some(v) = env("PS") {
        cfg.penalty_scale = v;
    }
    cfg.ice.sigma0 = 1e10;
    cfg.ice.p_max = 1e10;
    let h = projectile_fmu::contact::hertz(&cfg);
    let mut sim = Simulation::new(cfg.clone()).expect("configuration");
    let t0 = cfg.gap / cfg.velocity;
    let mut hist = Vec::new();
    let dt_out = 0.5e-6;
    let mut k = 0;
    while sim.time < t0 + 1.5 * h.contact_time {
        k += 1;
        sim.begin_window(None);
        sim.advance_to(k as f64 * dt_out).expect("run");
        hist.push((sim.time - 0.5 * dt_out, sim.window_mean_force()[2]));
    }
    let m = projectile_fmu::contact::measure_pulse(&hist).expect("a force pulse");
    println!(
        "{} particles dx {:.3} mm v {} m/s: peak {:.2} kN vs Hertz {:.2} ({:+.1}%), t_c(FWHM/0.566) {:.1} us vs {:.1} ({:+.1}%), first-to-last contact {:.1} us ({:+.1}%), rebound v/v0 {:.3}",
        sim.particles.len(),
        cfg.spacing * 1e3,
        cfg.velocity,
        m.peak / 1e3,
        h.peak / 1e3,
        100.0 * (m.peak / h.peak - 1.0),
        m.contact_time_fwhm * 1e6,
        h.contact_time * 1e6,
        100.0 * (m.contact_time_fwhm / h.contact_time - 1.0),
        m.duration * 1e6,
        100.0 * (m.duration / h.contact_time - 1.0),
        sim.diagnostics().momentum[2] / (sim.mass() * cfg.velocity)
    );
}
