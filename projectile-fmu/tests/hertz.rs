//! Hertz impact of an elastic sphere (failure and plasticity off, elastic
//! contact) on the rigid wall, against McLaskey & Glaser (2012) eq. 7
//! (data.md section 4):
//! `F_max = 1.917 rho^0.6 d^-0.4 R^2 v^1.2`,
//! `t_c = 4.53 (4 pi rho d / 3)^0.4 R v^-0.2`, `d = (1 - nu^2) / (pi E)`.
//!
//! Resolution: Hertz is self-similar in `rho v^2 / E*`; at 60 m/s the
//! approach is `delta/R = 0.068` and the contact radius `a/R = 0.26`, so
//! with 24 particles across the diameter the contact patch spans about
//! 6 particles across and the approach is 0.8 dx. The lattice is oriented
//! with its body diagonal along the impact axis (first-contact cap of 3
//! particles instead of a flat disc of 32). `v/c = 0.015`: quasi-static.
//!
//! The contact time is measured from the full width at half maximum of the
//! force pulse, `t_c = FWHM / 0.566` (for `sin^1.5(pi t / t_c)`), which is
//! insensitive to the first-particle onset and to late rattling contacts.

use projectile_fmu::particles::LatticeOrientation;
use projectile_fmu::{SimConfig, Simulation};
use std::f64::consts::PI;

#[test]
fn hertz_peak_force_and_contact_time_within_10_percent() {
    let mut cfg = SimConfig::default();
    let n = 24.0;
    cfg.diameter = 0.05;
    cfg.spacing = cfg.diameter / n;
    cfg.velocity = 60.0;
    cfg.ice.failure = false;
    cfg.ice.plasticity = false;
    cfg.contact_damping = 0.0;
    cfg.lattice = LatticeOrientation::Diagonal;
    cfg.gap = 0.0;
    let mut sim = Simulation::new(cfg.clone()).unwrap();
    let r = cfg.diameter / 2.0;
    let rho = cfg.ice.rho;
    let d = (1.0 - cfg.ice.nu * cfg.ice.nu) / (PI * cfg.ice.e);
    let v = cfg.velocity;
    let fmax = 1.917 * rho.powf(0.6) * d.powf(-0.4) * r * r * v.powf(1.2);
    let tc = 4.53 * (4.0 * PI * rho * d / 3.0).powf(0.4) * r * v.powf(-0.2);
    let dt = sim.stable_dt();
    let mut hist = Vec::new();
    while sim.time < 1.6 * tc {
        sim.step(dt).unwrap();
        hist.push((sim.time, sim.diagnostics().contact_force[2]));
    }
    let peak = hist.iter().map(|h| h.1).fold(0.0, f64::max);
    let half = 0.5 * peak;
    let up = hist.iter().position(|h| h.1 >= half).unwrap();
    let down = hist.iter().rposition(|h| h.1 >= half).unwrap();
    let cross = |k: usize| {
        let (a, b) = (hist[k - 1], hist[k]);
        a.0 + (b.0 - a.0) * (half - a.1) / (b.1 - a.1)
    };
    let t_up = cross(up);
    let t_down = cross(down + 1);
    let tc_sim = (t_down - t_up) / 0.566;
    let on = hist.iter().position(|h| h.1 > 0.0).unwrap();
    let off = hist.iter().rposition(|h| h.1 > 0.0).unwrap();
    let e_f = peak / fmax - 1.0;
    let e_t = tc_sim / tc - 1.0;
    println!(
        "Hertz: {} particles, peak {:.1} kN vs {:.1} kN ({:+.1}%), t_c {:.1} us vs {:.1} us ({:+.1}%) [first-to-last contact {:.1} us]",
        sim.particles.len(),
        peak / 1e3,
        fmax / 1e3,
        100.0 * e_f,
        tc_sim * 1e6,
        tc * 1e6,
        100.0 * e_t,
        (hist[off].0 - hist[on].0) * 1e6
    );
    assert!(e_f.abs() < 0.10, "peak force error {:.1}%", 100.0 * e_f);
    assert!(e_t.abs() < 0.10, "contact time error {:.1}%", 100.0 * e_t);
}
