//! The reference hailstone (50 mm, 70 m/s, Tippmann ice of
//! models/ice/tippmann.toml) in explicit FE on the rigid wall, first 20 us,
//! at two meshes (n = 12 and 16: 6,912 and 16,384 hexahedra; at n = 8 the
//! one-point elements' numerical precursor, one element per step, already
//! fails elements 5-10 mm from the contact before a P wave could arrive,
//! p_max being 0.2 % of the contact pressure): where failure starts and when the rear of the stone
//! fails, checked against what a reader can recompute:
//! - causality: no element fails before a P wave (`c_p = sqrt((K + 4G/3) /
//!   rho)`, 3.93 km/s) from the loaded contact patch (radius at most the
//!   geometric overlap `a = sqrt(2 R v t)`) can have reached its nearest
//!   node, allowing the one element a disturbance crosses per explicit
//!   step;
//! - failure starts at the contact (the first failed elements within 30
//!   degrees of the contact pole, in the outer 15 % of the radius, in the
//!   first microsecond);
//! - the rear cap (polar angle > 150 degrees, r > 0.8 R) is failed for at
//!   least half of its volume by 17 us: the compressive wave reaches the
//!   rear face at D / c_p = 12.7 us and returns as tension (data.md
//!   section 4), far above p_max = 0.517 MPa;
//! - both meshes agree on the rear cap's half-failure time within 2.5 us
//!   (the mesh-converged quarter stone, n = 32 / 40: 14.6 / 14.6 us by
//!   element count,
//!   docs/solid-phase-fe.md). The failed fraction at 20 us of these coarse
//!   meshes (0.80 / 0.76) is not the converged one (0.28-0.29 at n = 32 /
//!   40) and is not checked.

use fe::impact::{run_impact, ImpactConfig, ImpactRun};
use materials::{ConstitutiveModel, IceModel, Tippmann};

fn run(n: usize) -> ImpactRun {
    let cfg = ImpactConfig {
        divisions: n,
        t_end: 2e-5,
        dt_out: 1e-6,
        ..ImpactConfig::default()
    };
    let r = run_impact(&cfg, Tippmann::new(&IceModel::default())).unwrap();
    assert!(r.ended_early.is_none(), "{:?}", r.ended_early);
    r
}

/// Time by which half of the rear cap's volume has failed (s).
fn rear_half_time(r: &ImpactRun) -> Option<f64> {
    let rad = 0.5 * r.config.diameter;
    let mut cap: Vec<(f64, f64)> = r
        .element_map
        .iter()
        .filter(|e| {
            let c = e.centroid0;
            let d = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
            d > 0.8 * rad && (-c[2] / d).acos().to_degrees() > 150.0
        })
        .map(|e| (e.failed_at.unwrap_or(f64::INFINITY), e.volume0))
        .collect();
    cap.sort_by(|a, b| a.0.total_cmp(&b.0));
    let total: f64 = cap.iter().map(|c| c.1).sum();
    let mut acc = 0.0;
    for (t, v) in cap {
        acc += v;
        if acc >= 0.5 * total {
            return t.is_finite().then_some(t);
        }
    }
    None
}

#[test]
fn tippmann_ball_failure_starts_at_the_contact_and_the_rear_fails_by_reflection() {
    let cp = Tippmann::new(&IceModel::default()).wave_speed();
    let mut halves = Vec::new();
    for n in [12usize, 16] {
        let r = run(n);
        let rad = 0.5 * r.config.diameter;
        let v = r.config.velocity;
        let ff = r.first_failure.as_ref().expect("the stone fails");
        let mesh = fe::ball::ball(r.config.diameter, n, [0.0, 0.0, 0.0]).unwrap();
        let worst_causal = r
            .element_map
            .iter()
            .enumerate()
            .filter_map(|(k, e)| {
                let t = e.failed_at?;
                // nearest node's distance from the contact pole (0, 0, -R),
                // minus the overlap radius and one element (a disturbance
                // crosses one element per explicit step: the numerical
                // precursor, whose small amplitude exceeds p_max next to a
                // contact pressure of ~250 MPa)
                let x = fe::ball::element_nodes(&mesh, k);
                let d = x
                    .iter()
                    .map(|x| (x[0] * x[0] + x[1] * x[1] + (x[2] + rad).powi(2)).sqrt())
                    .fold(f64::INFINITY, f64::min);
                let size = fe::hex8::FACES
                    .iter()
                    .flat_map(|f| (0..4).map(move |i| (f[i], f[(i + 1) % 4])))
                    .map(|(a, b)| {
                        ((x[a][0] - x[b][0]).powi(2)
                            + (x[a][1] - x[b][1]).powi(2)
                            + (x[a][2] - x[b][2]).powi(2))
                        .sqrt()
                    })
                    .fold(0.0, f64::max);
                let reach = d - (2.0 * rad * v * t).sqrt() - size;
                (reach > 1e-3).then_some((t / (reach / cp), k, t, reach))
            })
            .fold(
                (f64::INFINITY, 0, 0.0, 0.0),
                |m, x| if x.0 < m.0 { x } else { m },
            );
        let f20 = r.samples.last().unwrap().failed_fraction;
        let half = rear_half_time(&r);
        let f10: f64 = r.samples[..10].iter().map(|s| s.force).sum::<f64>() / 10.0;
        let f20m: f64 = r.samples[10..20].iter().map(|s| s.force).sum::<f64>() / 10.0;
        println!(
            "n = {n} ({} elements): first failure {:.2} us, {} elements at r/R {:.3}, polar {:.1} deg; \
             min t_fail / t_arrival {:.3}; rear cap half failed at {:?} us; failed {:.3} at 10 us, {f20:.3} at 20 us; \
             10 us mean force {:.2} / {:.2} kN (0-10 / 10-20 us)",
            r.elements,
            ff.time * 1e6,
            ff.points.len(),
            ff.points[0].r_over_radius,
            ff.points[0].polar_deg,
            worst_causal.0,
            half.map(|t| t * 1e6),
            r.samples[9].failed_fraction,
            f10 / 1e3,
            f20m / 1e3
        );
        assert!(ff.time < 1e-6, "first failure at {:.2} us", ff.time * 1e6);
        for p in &ff.points {
            assert!(
                p.polar_deg < 30.0 && p.r_over_radius > 0.85,
                "first failure at {p:?}"
            );
        }
        assert!(
            worst_causal.0 >= 0.9,
            "element {} failed at {:.2} us, before a P wave could cross the {:.2} mm from the contact patch",
            worst_causal.1,
            worst_causal.2 * 1e6,
            worst_causal.3 * 1e3
        );
        let half = half.expect("half of the rear cap fails within 20 us");
        assert!(half < 17e-6, "rear cap half failed at {:.2} us", half * 1e6);
        halves.push(half);
    }
    assert!(
        (halves[0] - halves[1]).abs() < 2.5e-6,
        "rear-cap failure time differs between the meshes: {halves:?}"
    );
}

/// Largest differences between the quarter's whole-stone totals and the
/// full ball's, over every sample: force / peak force, failed fraction
/// (absolute), every energy term / initial kinetic energy, and momentum /
/// initial momentum.
fn quarter_vs_full(full: &ImpactRun, quarter: &ImpactRun) -> (f64, f64, f64, f64) {
    assert_eq!(full.samples.len(), quarter.samples.len());
    assert_eq!(
        full.steps, quarter.steps,
        "the same steps (the same elements set dt)"
    );
    assert_eq!(4 * quarter.elements, full.elements);
    let peak = full
        .samples
        .iter()
        .map(|s| s.force.abs())
        .fold(0.0, f64::max);
    let e0 = full.samples[0].energies.initial;
    let p0 = full.mass * full.config.velocity;
    let (mut df, mut dphi, mut de, mut dp) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for (a, b) in full.samples.iter().zip(&quarter.samples) {
        assert_eq!(a.time, b.time);
        df = df.max((a.force - b.force).abs() / peak);
        dphi = dphi.max((a.failed_fraction - b.failed_fraction).abs());
        let (ea, eb) = (a.energies, b.energies);
        for (x, y) in [
            (ea.kinetic, eb.kinetic),
            (ea.elastic, eb.elastic),
            (ea.dissipated, eb.dissipated),
            (ea.hourglass, eb.hourglass),
            (ea.viscous, eb.viscous),
            (ea.contact, eb.contact),
            (ea.initial, eb.initial),
        ] {
            de = de.max((x - y).abs() / e0);
        }
        dp = dp.max((a.momentum_z - b.momentum_z).abs() / p0);
    }
    assert!((full.mass / quarter.mass - 1.0).abs() < 1e-12);
    (df, dphi, de, dp)
}

/// The quarter stone (mirror planes x = 0 and y = 0, `Symmetry::Quarter`)
/// is the full stone: the same cube-sphere mesh is mirror-symmetric to the
/// bit, so the full ball's solution is mirror-symmetric up to the
/// summation order of round-off, and the quarter's whole-stone totals
/// (force, failed fraction, energies, momentum: 4 x the quarter's) equal
/// the full ball's to round-off; for the elastic stone and for the
/// Tippmann stone, whose failures (a threshold, `-p >= p_max`) would show
/// any asymmetry as a discrete jump of the failed fraction. The quarter is
/// bit-identical with 1 and 2 threads.
#[test]
fn quarter_stone_is_the_full_stone_to_round_off() {
    use fe::impact::Symmetry;
    use materials::{Elastic, Material};
    let ice = IceModel::default();
    for (name, model) in [
        (
            "elastic",
            Material::Elastic(Elastic::new(ice.e, ice.nu, ice.rho)),
        ),
        ("tippmann", Material::Tippmann(Tippmann::new(&ice))),
    ] {
        let cfg = ImpactConfig {
            divisions: 10,
            t_end: 5e-6,
            dt_out: 2.5e-7,
            ..ImpactConfig::default()
        };
        let full = run_impact(&cfg, model.clone()).unwrap();
        let qcfg = ImpactConfig {
            symmetry: Symmetry::Quarter,
            ..cfg.clone()
        };
        let pool = |k| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(k)
                .build()
                .unwrap()
        };
        let quarter = pool(2).install(|| run_impact(&qcfg, model.clone()).unwrap());
        let quarter1 = pool(1).install(|| run_impact(&qcfg, model.clone()).unwrap());
        let (df, dphi, de, dp) = quarter_vs_full(&full, &quarter);
        let last = full.samples.last().unwrap();
        println!(
            "{name}, n = 10, 5 us: quarter vs full: force {df:.2e} of the peak, failed fraction {dphi:.2e} \
             (full: {:.4}), energies {de:.2e} of the initial kinetic energy, momentum {dp:.2e} of m v",
            last.failed_fraction
        );
        assert!(df < 1e-12, "{name}: force differs by {df:e} of the peak");
        assert!(dphi < 1e-12, "{name}: failed fraction differs by {dphi:e}");
        assert!(de < 1e-12, "{name}: energies differ by {de:e}");
        assert!(dp < 1e-12, "{name}: momentum differs by {dp:e}");
        if name == "tippmann" {
            assert!(
                last.failed_fraction > 0.01,
                "elements fail: the check bites"
            );
        }
        // bit-identical for 1 and 2 threads
        assert_eq!(quarter.steps, quarter1.steps);
        for (a, b) in quarter.samples.iter().zip(&quarter1.samples) {
            assert_eq!(a.force.to_bits(), b.force.to_bits(), "{name}: threads");
            assert_eq!(a.failed_fraction.to_bits(), b.failed_fraction.to_bits());
            assert_eq!(
                a.energies.total().to_bits(),
                b.energies.total().to_bits(),
                "{name}: threads"
            );
        }
    }
}

/// The viscous hourglass form in failed elements (`UlConfig::
/// hourglass_failed_viscous`, docs/solid-phase.md section 14) on the
/// inviscid Tippmann quarter stone (n = 12, to 30 us, most of it failed):
/// the energy balance closes (error under 1e-3 of the initial kinetic
/// energy and under 2 % of the viscous work booked in the hourglass
/// energy; measured 1.3e-4, the default's 3.9e-5), that hourglass energy only
/// grows (a dissipation, where the stiffness form stores and returns), and
/// the momentum change equals the wall impulse.
#[test]
fn viscous_hourglass_of_failed_elements_closes_the_energy_balance() {
    use fe::impact::{Symmetry, UlConfig};
    use fe::ul::BulkViscosity;
    let visc = {
        let cfg = ImpactConfig {
            divisions: 12,
            t_end: 3e-5,
            dt_out: 1e-6,
            symmetry: Symmetry::Quarter,
            solver: UlConfig {
                bulk_viscosity: BulkViscosity::NONE,
                hourglass_failed: Some(0.0),
                hourglass_failed_viscous: Some(1.0),
                ..UlConfig::default()
            },
            ..ImpactConfig::default()
        };
        run_impact(&cfg, Tippmann::new(&IceModel::default())).unwrap()
    };
    assert!(visc.ended_early.is_none(), "{:?}", visc.ended_early);
    let wv = visc
        .samples
        .iter()
        .map(|s| s.energies.balance_error().abs())
        .fold(0.0, f64::max);
    let last = visc.samples.last().unwrap();
    println!(
        "n = 12 quarter, inviscid, 30 us, viscous hourglass: balance error {wv:.2e}, \
         hourglass {:.3} J, failed {:.3}",
        last.energies.hourglass, last.failed_fraction
    );
    assert!(last.failed_fraction > 0.5, "{}", last.failed_fraction);
    // the booked viscous work is right to 2 % of itself (unbooked, the
    // balance error would be the whole hourglass energy, 3 % of E0)
    let booked = last.energies.hourglass;
    assert!(
        wv < 1e-3 && wv * last.energies.initial < 0.02 * booked,
        "balance {wv:e} of {} J against the hourglass energy {booked} J",
        last.energies.initial
    );
    for w in visc.samples.windows(2) {
        // the intact elements' stiffness form still stores and returns a
        // little; the failed elements' viscous work dominates the sum
        assert!(
            w[1].energies.hourglass >= w[0].energies.hourglass - 1e-4 * last.energies.initial,
            "hourglass energy fell from {} to {} J at {} us",
            w[0].energies.hourglass,
            w[1].energies.hourglass,
            w[1].time * 1e6
        );
    }
    let p0 = visc.mass * visc.config.velocity;
    let dp = last.momentum_z - (-p0);
    assert!(
        (dp - visc.wall_impulse).abs() < 1e-9 * p0,
        "momentum change {dp} against impulse {}",
        visc.wall_impulse
    );
}
