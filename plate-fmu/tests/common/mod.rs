//! Helpers shared by the plate's integration tests (and, through
//! `#[path]`, by its probe examples).

// each test crate (and example) uses a subset of them
#![allow(dead_code)]

use plate_fmu::{Abd, Edges, Layup, Plate, PlateParams, PlyMaterial};

/// Side of the square test plate (m).
pub const A: f64 = 0.1;
/// Ply thickness (m): [0/90]s of 0.5 mm plies, a/h = 50.
pub const T_PLY: f64 = 0.5e-3;
/// Stacking sequence of the test plate.
pub const LAYUP: &str = "0,90,90,0";

/// The simply supported [0/90]s IM7/8552 plate of side `side` (m), `n x
/// n` elements on the quadrant (symmetry planes), one element layer per
/// ply of [`T_PLY`], physical hourglass control without the stiffness
/// term, ply damage on, bonded plies.
pub fn cross_ply_params(side: f64, n: usize) -> PlateParams {
    PlateParams {
        length_x_m: side,
        length_y_m: side,
        ply_thickness_m: T_PLY,
        layup_deg: LAYUP.into(),
        edges: Edges::SimplySupported,
        ply: PlyMaterial::im7_8552(),
        elements_x: n,
        elements_y: n,
        elements_per_ply: 1,
        physical_hourglass: true,
        hourglass_coefficient: 0.0,
        dt_safety: 0.9,
        damage: true,
        quarter: true,
        ..PlateParams::default()
    }
}

/// The [`cross_ply_params`] test plate of side [`A`] without ply damage;
/// `cohesive` puts interface elements between the plies.
pub fn cross_ply_plate(n: usize, cohesive: bool) -> Plate {
    Plate::new(PlateParams {
        damage: false,
        cohesive,
        ..cross_ply_params(A, n)
    })
    .unwrap()
}

/// The quasi-static patch load on the quadrant model `p` of a
/// [`cross_ply_params`] plate of side `side`: [`ramp_patch`] with a patch
/// of radius 8 mm ramped at 200 N of the quarter's force (800 N of the
/// whole plate's) per fundamental (CLT) period, read every period / 20
/// (10 N), until `done(p)` or `max_periods` periods. Returns the
/// quarter's force (N) when `done` first held, `None` if it never did.
pub fn ramp_patch_until(
    p: &mut Plate,
    side: f64,
    max_periods: f64,
    done: impl Fn(&Plate) -> bool,
) -> Option<f64> {
    let abd = Abd::new(
        &PlyMaterial::im7_8552(),
        &Layup::parse(LAYUP).unwrap(),
        T_PLY,
    )
    .unwrap();
    let f11 = abd.navier_frequency(side, side, 1, 1).unwrap();
    ramp_patch(p, f11, 8e-3, 800.0, 20, max_periods, |p, _| done(p)).map(|f| 0.25 * f)
}

/// Fundamental frequency (Hz) of a plate set in free vibration from its
/// (1,1) mode shape of side `a` (quadrant model, centre at the origin:
/// initial velocity `cos(pi x / a) cos(pi y / a)` along z), measured from
/// the centre deflection `u = U sin(omega t)`: its zero crossings at T/2
/// and T, found by linear interpolation over `n` samples to `t_end`.
/// Returns `(1 / T, 0.5 / (T/2))`.
pub fn free_vibration_frequency(p: &mut Plate, a: f64, t_end: f64, n: usize) -> (f64, f64) {
    let pi = std::f64::consts::PI;
    p.set_velocity_field(|x| [0.0, 0.0, (pi * x[0] / a).cos() * (pi * x[1] / a).cos()])
        .unwrap();
    let mut prev = (0.0, 0.0);
    let mut crossings = Vec::new();
    for k in 1..=n {
        let t = t_end * k as f64 / n as f64;
        p.advance(t).unwrap();
        let u = -p.center_deflection();
        if k > 1 && (prev.1 > 0.0) != (u > 0.0) {
            crossings.push(prev.0 + (t - prev.0) * prev.1 / (prev.1 - u));
        }
        prev = (t, u);
    }
    assert!(crossings.len() >= 2, "{crossings:?}");
    (1.0 / crossings[1], 0.5 / crossings[0])
}

/// A quasi-static patch load for any plate `p`
/// (full or quadrant model, centre at the origin): the mode of frequency
/// `f11` (Hz) critically damped (mass damping `4 pi f11`), a parabolic
/// pressure patch of radius `radius` (m) ramped at `rate` N of the
/// *whole plate's* force per period `1 / f11`, read `per_period` times a
/// period. After each read `observe(p, force)` (force in N, whole plate)
/// is called; the ramp stops when it returns `true` (then `Some(force)`)
/// or after `max_periods` (`None`).
pub fn ramp_patch(
    p: &mut Plate,
    f11: f64,
    radius: f64,
    rate: f64,
    per_period: usize,
    max_periods: f64,
    mut observe: impl FnMut(&Plate, f64) -> bool,
) -> Option<f64> {
    p.set_mass_damping(4.0 * std::f64::consts::PI * f11);
    let period = 1.0 / f11;
    let quarter = p.params().quarter;
    let nn = p.surface_node_count();
    let mut x = vec![0.0; 3 * nn];
    p.surface_positions(&mut x);
    let w: Vec<f64> = (0..nn)
        .map(|k| {
            let r2 = x[3 * k] * x[3 * k] + x[3 * k + 1] * x[3 * k + 1];
            // quadrant: nodes on the symmetry planes carry half
            let sym = if quarter {
                let hx = if x[3 * k] == 0.0 { 0.5 } else { 1.0 };
                let hy = if x[3 * k + 1] == 0.0 { 0.5 } else { 1.0 };
                hx * hy
            } else {
                1.0
            };
            (1.0 - r2 / (radius * radius)).max(0.0) * sym
        })
        .collect();
    let wsum: f64 = w.iter().sum();
    // the modelled part's share of the whole plate's force
    let share = if quarter { 0.25 } else { 1.0 };
    let dt = period / per_period as f64;
    let mut t = 0.0;
    let mut f = vec![0.0; 3 * nn];
    loop {
        if t >= max_periods * period {
            return None;
        }
        t += dt;
        let force = rate * t / period;
        for k in 0..nn {
            f[3 * k + 2] = -share * force * w[k] / wsum;
        }
        p.set_surface_forces(&f).unwrap();
        p.advance(t).unwrap();
        if observe(p, force) {
            return Some(force);
        }
    }
}

/// Quasi-isotropic stacking sequence of the plate's threshold panels,
/// [45/0/-45/90]s (`models/scenarios/plate-reference.toml`).
pub const QI_LAYUP: &str = "45,0,-45,90,90,-45,0,45";

/// The simply supported square IM7/8552 [`QI_LAYUP`] panel of side `side`
/// (m), plies of `t_ply` (m), `n x n` elements (the whole plate, or the
/// quadrant if `quarter`), one element layer per ply, cohesive interfaces
/// (Turon's strength reduction if `reduce`), ply damage if `damage`: the
/// [`cross_ply_params`] plate with this layup and these switches.
pub fn qi_cohesive_params(
    t_ply: f64,
    side: f64,
    n: usize,
    quarter: bool,
    reduce: bool,
    damage: bool,
) -> PlateParams {
    PlateParams {
        ply_thickness_m: t_ply,
        layup_deg: QI_LAYUP.into(),
        damage,
        quarter,
        cohesive: true,
        cohesive_strength_reduction: reduce,
        ..cross_ply_params(side, n)
    }
}
