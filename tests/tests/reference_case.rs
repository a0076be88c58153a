//! The coupled reference case and the series, at test-suite resolution,
//! checked against references a reader can recompute (issue: the coupled
//! reference case):
//! - the gauge reads the contact force delayed by x / c0, c0 = sqrt(E / rho)
//!   (1D bar theory, data.md section 2), peak within 5 %;
//! - impulse of the contact force / (m v) in 0.9..1.1 (momentum);
//! - energy balance error under 2 %;
//! - the bar result and the rigid-wall result agree on peak force within 15 %;
//! - peak force grows with velocity and with size (data.md section 4).
//!
//! Forces are compared at the bandwidth of the bar. The raw SPH contact
//! force carries spikes of a few microseconds (single particles arriving);
//! the 80 mm bar does not carry them to the gauge unchanged: its
//! Pochhammer–Chree dispersion is measurable already for a 50 us half-sine
//! (gauge peak +6.3 % on this bar, sensor-fmu/README.md; the 1-D bar theory
//! holds for wavelengths of many diameters). So the gauge and the contact
//! force are both read through the 50 us moving average that defines the
//! project's "peak force" (summary.json `peak_contact_force_50us_N`), and
//! the times of the two peaks must agree within 20 us. (Through a 20 us
//! average, the earlier choice, the gauge peak read 0.892 of the contact
//! peak once the particle lattice was made oblique: the 20 us band still
//! holds a spike about 20 us wide at 256 us that the bar spreads out.)
//!
//! The size series runs on a 120 mm bar: on the default 80 mm bar the
//! crushed 60 mm stone spreads past the face's edge and part of its momentum
//! misses the bar (impulse / (m v) 0.899 on the 80 mm bar, 0.980 on a
//! 120 mm bar, 0.977 on the rigid wall, at the test resolution).

use std::path::Path;

use hail_tests::{column, filtered_peak, interp, moving_average, num, run, scratch};

/// Test-suite resolution: 12.5 particles across the 50 mm stone.
const SPACING: f64 = 0.004;
const E_BAR: f64 = 70e9;
const RHO_BAR: f64 = 2700.0;
const GAUGE_X: f64 = 0.25;
/// Largest allowed difference of the gauge and contact peak times (s).
const PEAK_TIME_TOLERANCE: f64 = 20e-6;
/// Bar diameter of the size series (m): wider than the crushed footprint of
/// the 60 mm stone.
const SIZE_SERIES_BAR: f64 = 0.12;
/// Averaging window of the "peak force" (s).
const PEAK_WINDOW: f64 = 50e-6;

fn bar_sets() -> Vec<String> {
    vec![
        format!("target.E_Pa={E_BAR}"),
        format!("target.rho_kgpm3={RHO_BAR}"),
        format!("target.gauge_distance_m={GAUGE_X}"),
        "target.far_end=non-reflecting".into(),
    ]
}

/// End time covering the crush of a stone of diameter d at speed v, 2R/v,
/// plus a margin, on a 10 us grid (a whole number of coupling steps).
fn end_time(d: f64, v: f64) -> String {
    let t = (1.3 * d / v / 1e-5).ceil() * 1e-5;
    format!("run.end_time_s={t:.5e}")
}

fn sets(owned: &[String]) -> Vec<&str> {
    owned.iter().map(|s| s.as_str()).collect()
}

fn peak(out: &Path) -> f64 {
    filtered_peak(&out.join("forces.csv"), "contact_force_N", PEAK_WINDOW).0
}

#[test]
fn gauge_reads_the_contact_force_delayed_by_x_over_c0() {
    let out = scratch("delay");
    let mut s = bar_sets();
    s.push(format!("projectile.spacing_m={SPACING}"));
    s.push("run.end_time_s=6e-4".into());
    let summary = run("models/scenarios/reference.toml", &out, &sets(&s));
    assert_eq!(summary["status"], "completed");
    let f = out.join("forces.csv");
    let t = column(&f, "time_s");
    let w = (PEAK_WINDOW / (t[1] - t[0])).round() as usize;
    let contact = moving_average(&column(&f, "contact_force_N"), w);
    let gauge = moving_average(&column(&f, "gauge_force_N"), w);
    let c0 = (E_BAR / RHO_BAR).sqrt();
    let delay = GAUGE_X / c0;
    // Compare while the delayed contact history is inside the record (the
    // far end is non-reflecting: no reflection arrives).
    let (mut pc, mut pg, mut tc, mut tg) = (0.0_f64, 0.0_f64, 0.0, 0.0);
    let (mut ic, mut ig) = (0.0_f64, 0.0_f64);
    let (mut misfit, mut norm) = (0.0_f64, 0.0_f64);
    for k in 0..t.len() {
        if t[k] + delay > *t.last().unwrap() {
            break;
        }
        let g = interp(&t, &gauge, t[k] + delay);
        if contact[k] > pc {
            (pc, tc) = (contact[k], t[k]);
        }
        if g > pg {
            (pg, tg) = (g, t[k]);
        }
        if k > 0 {
            let dt = t[k] - t[k - 1];
            ic += contact[k] * dt;
            ig += g * dt;
        }
        misfit += (g - contact[k]).powi(2);
        norm += contact[k].powi(2);
    }
    println!(
        "{:.0} us band: peak contact {pc:.1} N at {:.1} us; gauge, {:.1} us earlier: {pg:.1} N at {:.1} us; \
         ratio {:.4}; impulse ratio {:.4}; relative rms misfit {:.3}",
        PEAK_WINDOW * 1e6,
        tc * 1e6,
        delay * 1e6,
        tg * 1e6,
        pg / pc,
        ig / ic,
        (misfit / norm).sqrt()
    );
    assert!(pc > 1e3, "the stone hit the bar");
    assert!(
        (pg / pc - 1.0).abs() <= 0.05,
        "gauge / contact peak = {:.4}",
        pg / pc
    );
    assert!(
        (tg - tc).abs() <= PEAK_TIME_TOLERANCE,
        "peak times differ by {:.3e} s after removing x / c0",
        tg - tc
    );
    // not just the peak: the bar carries the face's impulse to the gauge
    // (1D momentum balance of the bar section between face and gauge)
    assert!(
        (ig / ic - 1.0).abs() <= 0.02,
        "gauge / contact impulse = {:.4}",
        ig / ic
    );
}

#[test]
fn impulse_and_energy_hold_over_the_velocity_and_size_series() {
    let mut peaks_v = Vec::new();
    for v in [40.0, 70.0, 100.0, 150.0] {
        let out = scratch(&format!("v{v}"));
        let mut s = bar_sets();
        s.push(format!("projectile.spacing_m={SPACING}"));
        s.push(format!("projectile.velocity_mps={v}"));
        s.push(end_time(0.05, v));
        let summary = run("models/scenarios/reference.toml", &out, &sets(&s));
        let ratio = num(&summary, "impulse_contact_Ns") / (num(&summary, "projectile_mass_kg") * v);
        let energy = num(&summary, "energy_balance_error");
        let p = peak(&out);
        println!("v = {v} m/s: peak (50 us) {p:.1} N, impulse / (m v) = {ratio:.4}, energy error {energy:.3e}");
        assert!(
            (0.9..=1.1).contains(&ratio),
            "v = {v}: impulse / (m v) = {ratio}"
        );
        assert!(
            energy.abs() < 0.02,
            "v = {v}: energy balance error {energy}"
        );
        peaks_v.push(p);
    }
    assert!(
        peaks_v.windows(2).all(|w| w[1] > w[0]),
        "peak force grows with velocity: {peaks_v:?}"
    );

    let mut peaks_d = Vec::new();
    for d in [0.04, 0.05, 0.06] {
        let out = scratch(&format!("d{d}"));
        let mut s = bar_sets();
        s.push(format!("target.diameter_m={SIZE_SERIES_BAR}"));
        // the same number of particles across each stone
        s.push(format!("projectile.spacing_m={}", SPACING * d / 0.05));
        s.push(format!("projectile.diameter_m={d}"));
        s.push(end_time(d, 70.0));
        let summary = run("models/scenarios/reference.toml", &out, &sets(&s));
        let ratio =
            num(&summary, "impulse_contact_Ns") / (num(&summary, "projectile_mass_kg") * 70.0);
        let energy = num(&summary, "energy_balance_error");
        let p = peak(&out);
        println!("D = {d} m: peak (50 us) {p:.1} N, impulse / (m v) = {ratio:.4}, energy error {energy:.3e}");
        assert!(
            (0.9..=1.1).contains(&ratio),
            "D = {d}: impulse / (m v) = {ratio}"
        );
        assert!(
            energy.abs() < 0.02,
            "D = {d}: energy balance error {energy}"
        );
        peaks_d.push(p);
    }
    assert!(
        peaks_d.windows(2).all(|w| w[1] > w[0]),
        "peak force grows with size: {peaks_d:?}"
    );
}

/// The bar's face is stiff but not rigid: at 70 m/s it moves at about
/// 0.4 m/s, negligible against the stone's speed, so the bar and the rigid
/// wall should give the same peak within the resolution's noise. Measured at
/// the test resolution (4 mm, 57 mg particles): 9.28 kN on the bar, 8.54 kN
/// on the wall (ratio 1.087), the difference being particle-arrival noise
/// that the 50 us window does not remove at 12.5 particles across the stone.
#[test]
fn bar_and_rigid_wall_agree_on_the_peak_force() {
    let end = end_time(0.05, 70.0);
    let spacing = format!("projectile.spacing_m={SPACING}");
    let bar = scratch("bar");
    let mut s = bar_sets();
    s.push(spacing.clone());
    s.push(end.clone());
    run("models/scenarios/reference.toml", &bar, &sets(&s));
    let wall = scratch("wall");
    run("models/scenarios/rigid-wall.toml", &wall, &[&spacing, &end]);
    let (pb, pw) = (peak(&bar), peak(&wall));
    println!(
        "peak (50 us) on the bar {pb:.1} N, on the rigid wall {pw:.1} N, ratio {:.4}",
        pb / pw
    );
    assert!(
        (pb / pw - 1.0).abs() <= 0.15,
        "bar / wall peak = {}",
        pb / pw
    );
}
