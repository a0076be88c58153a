//! The updated-Lagrangian explicit solid against analytic solutions and
//! invariants: the 1-D-strain wave in a column hitting the rigid wall
//! (wave speed and force `rho c v A`), momentum and energy of a ball on the
//! wall, Hertz (McLaskey & Glaser 2012 eq. 7, data.md section 4), and
//! bit-identical results for 1 and 2 threads.

use fe::ball::{ball, retain};
use fe::impact::{UlConfig, UlSolid};
use fe::ul::BulkViscosity;
use fe::Mesh;
use materials::{ConstitutiveModel, Elastic};

const E: f64 = 9.38e9;
const NU: f64 = 0.33;
const RHO: f64 = 900.0;

/// A column `a x a x len` standing on z = 0 with `nz` elements along z.
fn column(a: f64, len: f64, nz: usize) -> Mesh {
    let mut nodes = Vec::new();
    for k in 0..=nz {
        let z = len * k as f64 / nz as f64;
        for (x, y) in [(0.0, 0.0), (a, 0.0), (a, a), (0.0, a)] {
            nodes.push([x, y, z]);
        }
    }
    let elements = (0..nz)
        .map(|k| {
            let b = 4 * k as u32;
            [b, b + 1, b + 2, b + 3, b + 4, b + 5, b + 6, b + 7]
        })
        .collect();
    Mesh {
        nodes,
        class: vec![0; nz],
        elements,
        layers: None,
    }
}

/// 1-D strain (lateral motion fixed): a column falling at `v` onto the
/// wall carries the force `rho c v A` for `2 L / c` with
/// `c = sqrt((K + 4G/3) / rho)`, then leaves the wall.
#[test]
fn column_wave_speed_and_force_in_1d_strain() {
    let mat = Elastic::new(E, NU, RHO);
    let c = mat.wave_speed();
    let (a, len, nz, v) = (1e-3, 0.1, 100, 0.5);
    let cfg = UlConfig {
        bulk_viscosity: BulkViscosity::NONE,
        ..UlConfig::default()
    };
    let mut s = UlSolid::new(&column(a, len, nz), mat, cfg, [0.0, 0.0, -v], 1.0).unwrap();
    for n in 0..s.x.len() {
        s.fix(n, 0).unwrap();
        s.fix(n, 1).unwrap();
    }
    let t_c = 2.0 * len / c;
    let h = 0.25e-6;
    let mut f = Vec::new();
    let mut t = 0.0;
    while t < 1.3 * t_c {
        let j0 = s.wall_impulse;
        t += h;
        s.advance_to(t).unwrap();
        f.push((t, (s.wall_impulse - j0) / h));
    }
    let f_exact = RHO * c * v * a * a;
    // plateau: mean over the middle half of the contact
    let mid: Vec<f64> = f
        .iter()
        .filter(|(t, _)| *t > 0.25 * t_c && *t < 0.75 * t_c)
        .map(|p| p.1)
        .collect();
    let plateau = mid.iter().sum::<f64>() / mid.len() as f64;
    // end of contact: the last interval with a force above half the plateau
    let t_end = f
        .iter()
        .filter(|p| p.1 > 0.5 * plateau)
        .map(|p| p.0)
        .fold(0.0, f64::max);
    println!(
        "column: c = {c:.1} m/s, plateau {plateau:.4} N vs rho c v A = {f_exact:.4} N ({:+.2}%); \
         contact {:.2} us vs 2L/c = {:.2} us ({:+.2}%); wave speed from the contact {:.1} m/s",
        100.0 * (plateau / f_exact - 1.0),
        t_end * 1e6,
        t_c * 1e6,
        100.0 * (t_end / t_c - 1.0),
        2.0 * len / t_end
    );
    assert!(
        (plateau / f_exact - 1.0).abs() < 0.02,
        "plateau {plateau} vs {f_exact}"
    );
    assert!((t_end / t_c - 1.0).abs() < 0.02, "contact {t_end} vs {t_c}");
    // after the contact the column moves up at (almost) v: momentum reversed
    let p = s.momentum()[2];
    let mv = s.total_mass() * v;
    assert!((p / mv - 1.0).abs() < 0.05, "rebound momentum {p} vs {mv}");
}

/// The quarter ball (symmetry planes x = 0 and y = 0) of `n` divisions.
fn quarter_ball<M: ConstitutiveModel>(
    d: f64,
    n: usize,
    mat: M,
    v: f64,
    cfg: UlConfig,
) -> UlSolid<M> {
    let full = ball(d, n, [0.0, 0.0, 0.5 * d]).unwrap();
    let q = retain(&full, |c| c[0] > 0.0 && c[1] > 0.0);
    let mut s = UlSolid::new(&q, mat, cfg, [0.0, 0.0, -v], 0.5 * d).unwrap();
    let tol = 1e-9 * d;
    for i in 0..q.nodes.len() {
        if q.nodes[i][0].abs() < tol {
            s.fix(i, 0).unwrap();
        }
        if q.nodes[i][1].abs() < tol {
            s.fix(i, 1).unwrap();
        }
    }
    s
}

/// Momentum (impulse = change of momentum, to round-off) and energy
/// (kinetic + elastic + dissipated + hourglass + viscous + contact loss =
/// initial kinetic) of an elastic ball bouncing on the wall.
#[test]
fn ball_on_wall_conserves_momentum_and_energy() {
    let d = 0.05;
    let v = 20.0;
    let cfg = UlConfig {
        bulk_viscosity: BulkViscosity::NONE,
        ..UlConfig::default()
    };
    let mut s = quarter_ball(d, 8, Elastic::new(E, NU, RHO), v, cfg);
    let p0 = s.momentum()[2];
    let mv = s.total_mass() * v;
    let mut worst = 0.0f64;
    let mut t = 0.0;
    while t < 1.3e-4 {
        t += 5e-6;
        s.advance_to(t).unwrap();
        let e = s.energies();
        worst = worst.max(e.balance_error().abs());
        let dp = s.momentum()[2] - p0;
        assert!(
            (dp - s.wall_impulse).abs() < 1e-11 * mv,
            "t {t:.2e}: momentum change {dp} vs impulse {}",
            s.wall_impulse
        );
    }
    let e = s.energies();
    println!(
        "elastic quarter ball n = 8, 20 m/s: impulse/(m v) {:.4}; energies at {:.0} us: kinetic {:.4} elastic {:.4} \
         hourglass {:.4} contact loss {:.4} of {:.4} J; worst balance error {:.2e}",
        s.wall_impulse / mv,
        t * 1e6,
        e.kinetic,
        e.elastic,
        e.hourglass,
        e.contact,
        e.initial,
        worst
    );
    assert!(worst < 2e-3, "energy balance error {worst:e}");
    // it has bounced: impulse between m v and 2 m v
    assert!(s.wall_impulse > mv && s.wall_impulse < 2.0 * mv);
}

/// Hertz (McLaskey & Glaser 2012, eq. 7; data.md section 4): elastic sphere
/// on a rigid half-space, `F_max = 1.917 rho^0.6 d1^-0.4 R^2 v^1.2`,
/// `t_c = 4.53 (4 pi rho d1 / 3)^0.4 R v^-0.2`, `d1 = (1 - nu^2) / (pi E)`.
#[test]
fn hertz_peak_and_duration() {
    let d = 0.05;
    let r = 0.5 * d;
    let v: f64 = 20.0;
    let d1 = (1.0 - NU * NU) / (std::f64::consts::PI * E);
    let f_max = 1.917 * RHO.powf(0.6) * d1.powf(-0.4) * r * r * v.powf(1.2);
    let t_c = 4.53 * (4.0 * std::f64::consts::PI * RHO * d1 / 3.0).powf(0.4) * r * v.powf(-0.2);
    let n: usize = std::env::var("HERTZ_N")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(16);
    let cfg = UlConfig {
        bulk_viscosity: BulkViscosity::NONE,
        ..UlConfig::default()
    };
    let mut s = quarter_ball(d, n, Elastic::new(E, NU, RHO), v, cfg);
    let h = 0.5e-6;
    let mut f = Vec::new();
    let mut t = 0.0;
    while t < 1.4 * t_c {
        let j0 = s.wall_impulse;
        t += h;
        s.advance_to(t).unwrap();
        f.push((t, 4.0 * (s.wall_impulse - j0) / h));
    }
    let (peak, t_peak) = f
        .iter()
        .fold((0.0f64, 0.0), |m, p| if p.1 > m.0 { (p.1, p.0) } else { m });
    let t_end = f
        .iter()
        .filter(|p| p.1 > 0.0)
        .map(|p| p.0)
        .fold(0.0, f64::max);
    println!(
        "Hertz, quarter ball n = {n} ({} elements, full ball {}), 20 m/s: peak {:.2} kN at {:.1} us vs {:.2} kN ({:+.1}%); \
         contact {:.1} us vs {:.1} us ({:+.1}%)",
        s.elements.len(),
        4 * s.elements.len(),
        peak / 1e3,
        t_peak * 1e6,
        f_max / 1e3,
        100.0 * (peak / f_max - 1.0),
        t_end * 1e6,
        t_c * 1e6,
        100.0 * (t_end / t_c - 1.0)
    );
    assert!((peak / f_max - 1.0).abs() < 0.05, "peak {peak} vs {f_max}");
    assert!(
        (t_end / t_c - 1.0).abs() < 0.05,
        "duration {t_end} vs {t_c}"
    );
}

/// Bit-identical state for 1 and 2 threads (fixed-order gather, sequential
/// reductions).
#[test]
fn bit_for_bit_with_1_and_2_threads() {
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let ice = materials::Tippmann::new(&materials::IceModel::default());
            let mesh = ball(0.05, 6, [0.0, 0.0, 0.025]).unwrap();
            let mut s =
                UlSolid::new(&mesh, ice, UlConfig::default(), [0.0, 0.0, -70.0], 0.025).unwrap();
            s.advance_to(5e-6).unwrap();
            (
                s.x.clone(),
                s.v.clone(),
                s.wall_impulse,
                s.failed_fraction(),
                s.steps,
            )
        })
    };
    let a = run(1);
    let b = run(2);
    assert!(a.4 > 20 && a.3 > 0.0, "steps {} failed {}", a.4, a.3);
    for i in 0..a.0.len() {
        for c in 0..3 {
            assert_eq!(a.0[i][c].to_bits(), b.0[i][c].to_bits());
            assert_eq!(a.1[i][c].to_bits(), b.1[i][c].to_bits());
        }
    }
    assert_eq!(a.2.to_bits(), b.2.to_bits());
    assert_eq!(a.3.to_bits(), b.3.to_bits());
}
