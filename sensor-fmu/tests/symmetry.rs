//! The quarter bar (`symmetry = quarter`) against the whole bar: for a load
//! symmetric about the planes x = 0 and y = 0 the symmetry conditions are
//! exact, so the whole-bar read-outs of the quarter model (gauge, face
//! force, energies, mass) must equal those of the full model to round-off.

use sensor_fmu::{Bar, BarParams, FarEnd, Symmetry};

fn bar(symmetry: Symmetry) -> Bar {
    Bar::new(BarParams {
        diameter_m: 0.08,
        length_m: 0.3,
        elements_along: 70,
        gauge_distance_m: 0.1,
        far_end: FarEnd::NonReflecting,
        symmetry,
        ..BarParams::default()
    })
    .unwrap()
}

/// A centred, non-uniform contact pressure: nodal force
/// `-A_I p0 (1 - r^2 / a^2)` inside radius `a`, plus a uniform load.
fn load(bar: &mut Bar, scale: f64) {
    let s = bar.surface();
    let (a, p0) = (0.025, 2e7 * scale);
    let f: Vec<f64> = (0..s.nodes.len())
        .flat_map(|k| {
            let (x, y) = (s.positions[3 * k], s.positions[3 * k + 1]);
            let r2 = (x * x + y * y) / (a * a);
            [0.0, 0.0, -s.node_area[k] * p0 * (1.0 - r2).max(0.0)]
        })
        .collect();
    bar.set_surface_forces(&f).unwrap();
    bar.set_load(2e3 * scale).unwrap();
}

#[test]
fn quarter_bar_equals_the_whole_bar() {
    let mut full = bar(Symmetry::None);
    let mut quarter = bar(Symmetry::Quarter);
    assert_eq!(quarter.element_count() * 4, full.element_count());
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs().max(1e-30);
    assert!(rel(quarter.total_mass(), full.total_mass()) < 1e-12);
    assert!(rel(quarter.section_area(), full.section_area()) < 1e-12);
    let (h, steps) = (1e-6, 60);
    let (mut peak, mut worst) = (0.0f64, 0.0f64);
    for k in 0..steps {
        let t = k as f64 * h;
        let scale = (std::f64::consts::PI * t / 40e-6).sin().max(0.0);
        load(&mut full, scale);
        load(&mut quarter, scale);
        full.advance(t + h).unwrap();
        quarter.advance(t + h).unwrap();
        let (gf, gq) = (full.gauge_force(), quarter.gauge_force());
        peak = peak.max(gf.abs());
        worst = worst.max((gf - gq).abs());
        assert!(
            rel(quarter.interface_force(), full.interface_force()) < 1e-9,
            "{} vs {}",
            quarter.interface_force(),
            full.interface_force()
        );
    }
    assert!(peak > 1e4, "the pulse reached the gauge: peak {peak} N");
    assert!(
        worst < 1e-9 * peak,
        "gauge differs by {worst} N of {peak} N"
    );
    let (ef, eq) = (full.energies(), quarter.energies());
    for (a, b) in [
        (eq.kinetic, ef.kinetic),
        (eq.strain, ef.strain),
        (eq.external_work, ef.external_work),
        (eq.boundary_loss, ef.boundary_loss),
    ] {
        assert!(rel(a, b) < 1e-8, "{eq:?} vs {ef:?}");
    }
}

#[test]
fn quarter_needs_an_even_core() {
    let mut p = BarParams {
        symmetry: Symmetry::Quarter,
        ..BarParams::default()
    };
    p.section.core = 3;
    let e = Bar::new(p).unwrap_err().to_string();
    assert!(e.contains("section.core") && e.contains("even"), "{e}");
}
