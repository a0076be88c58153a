//! A run that goes unstable stops with status "failed", the time, the unit
//! and the quantity; what was written stays readable and is marked
//! incomplete; the exit code is 1.
//!
//! The case is a real one: the bar's one-point hexahedra without hourglass
//! control (coefficient 0) under a 150 m/s stone; the impact face deforms in
//! zero-energy modes and sweeps through SPH particles at about 22 us. The
//! projectile detects the particle centre crossing the surface. (With the
//! diagonal particle lattice this already happened at the coefficient 0.1,
//! at 31 us; the oblique default lattice loads the face more evenly.)

use hail_tests::{column, hail, scratch, summary};

#[test]
fn an_unstable_run_fails_cleanly_with_time_unit_and_quantity() {
    let out = scratch("unstable");
    let o = hail(&[
        "run",
        "models/scenarios/reference.toml",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--set",
        "target.hourglass_coefficient=0",
        "--set",
        "projectile.velocity_mps=150",
        "--set",
        "projectile.spacing_m=0.004",
        "--set",
        "run.end_time_s=6e-5",
    ]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("run failed"), "{stderr}");
    let s = summary(&out);
    assert_eq!(s["status"], "failed");
    assert_eq!(s["incomplete"], true);
    let error = s["error"].as_str().expect("error text");
    assert!(error.contains("projectile"), "names the unit: {error}");
    assert!(error.contains("failed at t = "), "names the time: {error}");
    assert!(
        error.contains("gap to the contact surface"),
        "names the quantity: {error}"
    );
    let failed_at = s["failure"]["time_s"].as_f64().expect("failure.time_s");
    assert!(failed_at > 0.0 && failed_at < 6e-5, "{failed_at}");
    assert!(out.join("INCOMPLETE").is_file());
    // what was written up to the failure is readable and stops there
    let t = column(&out.join("forces.csv"), "time_s");
    assert!(!t.is_empty());
    assert!(
        *t.last().unwrap() <= failed_at + 1e-12,
        "rows end at the failure"
    );
}
