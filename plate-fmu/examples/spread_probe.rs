//! Probe: why does ply damage spread over the 4 mm panel at 25 m/s
//! (docs/validation/plate.md, "Why ply damage spreads")? The plate of
//! `models/scenarios/plate-reference.toml` (150 x 100 mm, clamped, IM7/8552
//! [45/0/-45/90]s, 2.5 mm elements, bonded plies) alone, loaded by a
//! contact-force history read from a `hail run` directory's `forces.csv`
//! (`time_s,contact_force_N,...`, 1 us rows), spread as a parabolic
//! pressure patch of fixed radius (default 9.6 mm: the coupled run's
//! `pressure_map.csv` is loaded within r < 9.6 mm up to 100 us) or, with
//! radius 0, `sqrt(D v (t - t0))` (the chord of a sphere of diameter D =
//! 50 mm that has advanced `v (t - t0)`, at least 2.5 mm),
//! either as recorded (`raw`, the particle layers' pulse train) or as its
//! centred 50 us running mean (`smooth`, the same impulse without the
//! pulses). Prints every 10 us the damaged area (d > 0 and d > 0.1) per
//! ply, per mode of the top, a middle and the bottom ply, where it is
//! (edge band / centre disc / between) and the energies; first the
//! closed-form CLT ply stresses of the clamped panel under a force `P`.
//!
//! Args: forces.csv t_end_us raw|smooth [damaged_hourglass 0|1]
//!       [ply_thickness_m] [v_mps] [patch_radius_m]
use plate_fmu::clt::{reduced_stiffness, transformed_reduced_stiffness};
use plate_fmu::{Abd, Edges, HashinPly, Layup, Mode, Plate, PlateParams, PlyMaterial};

const LAYUP: &str = "45,0,-45,90,90,-45,0,45";

/// Closed-form ply stresses of the clamped 150 x 100 mm panel under a
/// central force `p` (N) spread over a circle of radius `c` (m):
/// moments per unit length from isotropic plate theory with the
/// laminate's `nu = D12 / sqrt(D11 D22)`, then CLT curvatures
/// `kappa = D^-1 M` and each ply's stress at its face farthest from the
/// mid-plane, rotated to the ply axes.
/// - centre: the clamped circular plate of radius `R = 50 mm` (the
///   inscribed circle), load over radius `c`: `M_r = M_t = P (1 + nu) /
///   (4 pi) ln(R / c)` (Timoshenko & Woinowsky-Krieger, *Theory of plates
///   and shells*, 1959, Art. 19: the simply supported value minus the
///   clamping moment `P / (4 pi)`; `c << R`);
/// - middle of the long edges (y = +-50 mm): `M_y = -0.163 P` (ibid.,
///   Table 57, clamped rectangular plate under a central load, b/a = 1.5
///   interpolated between -0.1604 at 1.4 and -0.1651 at 1.6), `M_x = nu
///   M_y` (no curvature along a clamped edge).
fn closed_form(ply: &PlyMaterial, t_ply: f64, p: f64, c: f64) {
    let layup = Layup::parse(LAYUP).unwrap();
    let abd = Abd::new(ply, &layup, t_ply).unwrap();
    let d = abd.d;
    let h = abd.thickness;
    let nu = d[0][1] / (d[0][0] * d[1][1]).sqrt();
    println!(
        "CLT: h {:.1} mm, D11 {:.1} D22 {:.1} D12 {:.1} D66 {:.1} D16 {:.1} N m, mean D {:.1} N m, nu {:.3}",
        h * 1e3,
        d[0][0],
        d[1][1],
        d[0][1],
        d[2][2],
        d[0][2],
        abd.mean_bending_stiffness(),
        nu
    );
    let inv = inv3(&d);
    let q = reduced_stiffness(ply);
    let hp = HashinPly::new(ply, 2.5e-3).unwrap();
    let kappa_s = hp.strength_factors();
    println!(
        "Bazant-Oh strength factors of a 2.5 mm element [ft, fc, mt, mc]: {:.3?}",
        kappa_s
    );
    let m_c = p * (1.0 + nu) / (4.0 * std::f64::consts::PI) * (0.05 / c).ln();
    let m_e = -0.163 * p;
    for (site, m) in [
        ("centre", [m_c, m_c, 0.0]),
        ("long-edge middle", [nu * m_e, m_e, 0.0]),
    ] {
        let k: Vec<f64> = (0..3)
            .map(|i| (0..3).map(|j| inv[i][j] * m[j]).sum())
            .collect();
        println!(
            "{site}: P {p:.0} N, c {:.1} mm: M = [{:.1}, {:.1}, 0] N m/m, curvature [{:.3}, {:.3}, {:.3}] 1/m",
            c * 1e3,
            m[0],
            m[1],
            k[0],
            k[1],
            k[2]
        );
        for (i, &th) in layup.angles_deg.iter().enumerate() {
            let z_top = 0.5 * h - i as f64 * t_ply;
            let z_bot = z_top - t_ply;
            // plate z up, plies from the top; the face farther from z = 0
            let z = if z_top.abs() > z_bot.abs() {
                z_top
            } else {
                z_bot
            };
            // strain = -z kappa (w positive up, load down: kappa > 0 sags)
            let e = [-z * k[0], -z * k[1], -z * k[2]];
            let qb = transformed_reduced_stiffness(&q, th);
            let s: Vec<f64> = (0..3)
                .map(|a| (0..3).map(|b| qb[a][b] * e[b]).sum())
                .collect();
            let t = th.to_radians();
            let (cs, sn) = (t.cos(), t.sin());
            let s11 = cs * cs * s[0] + sn * sn * s[1] + 2.0 * sn * cs * s[2];
            let s22 = sn * sn * s[0] + cs * cs * s[1] - 2.0 * sn * cs * s[2];
            let s12 = -sn * cs * s[0] + sn * cs * s[1] + (cs * cs - sn * sn) * s[2];
            let r = hp.failure_indices(&[s11, s22, 0.0, s12, 0.0, 0.0]);
            let rr: Vec<f64> = (0..4).map(|m| r[m] / kappa_s[m]).collect();
            println!(
                "  ply {i} ({th:>3} deg) z {:+.2} mm: s11 {:+7.1} s22 {:+6.1} s12 {:+6.1} MPa; index/strength factor [ft fc mt mc] {:.3?}",
                z * 1e3,
                s11 * 1e-6,
                s22 * 1e-6,
                s12 * 1e-6,
                rr
            );
        }
    }
}

fn inv3(m: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            let (a, b) = ((j + 1) % 3, (j + 2) % 3);
            let (c, d) = ((i + 1) % 3, (i + 2) % 3);
            r[i][j] = (m[a][c] * m[b][d] - m[a][d] * m[b][c]) / det;
        }
    }
    r
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let path = a.get(1).expect("forces.csv");
    let t_end = a.get(2).map(|s| s.parse::<f64>().unwrap()).unwrap_or(100.0) * 1e-6;
    let smooth = a.get(3).map(|s| s == "smooth").unwrap_or(false);
    let damaged_hourglass = a.get(4).map(|s| s == "1").unwrap_or(false);
    let t_ply: f64 = a.get(5).map(|s| s.parse().unwrap()).unwrap_or(0.5e-3);
    let v: f64 = a.get(6).map(|s| s.parse().unwrap()).unwrap_or(25.0);
    // fixed patch radius (m); 0: the sphere's chord
    let patch_radius: f64 = a.get(7).map(|s| s.parse().unwrap()).unwrap_or(9.6e-3);
    let ply = PlyMaterial::im7_8552();
    for (pf, c) in [(1472.8, 0.0125), (4725.0, 0.0125)] {
        closed_form(&ply, t_ply, pf, c);
    }
    // force history, 1 us rows
    let text = std::fs::read_to_string(path).unwrap();
    let mut hist: Vec<(f64, f64)> = text
        .lines()
        .skip(1)
        .map(|l| {
            let mut it = l.split(',');
            let t: f64 = it.next().unwrap().parse().unwrap();
            let f: f64 = it.next().unwrap().parse().unwrap();
            (t, f)
        })
        .collect();
    let dt_row = hist[1].0 - hist[0].0;
    let t0 = hist.iter().find(|r| r.1 > 0.0).map(|r| r.0).unwrap_or(0.0);
    if smooth {
        let half = (25e-6 / dt_row).round() as isize;
        let raw: Vec<f64> = hist.iter().map(|r| r.1).collect();
        for (k, r) in hist.iter_mut().enumerate() {
            let (lo, hi) = (
                (k as isize - half).max(0),
                (k as isize + half).min(raw.len() as isize - 1),
            );
            let s: f64 = (lo..=hi).map(|j| raw[j as usize]).sum();
            r.1 = s / (2 * half + 1) as f64;
        }
    }
    let impulse: f64 = hist.iter().map(|r| r.1).sum::<f64>() * dt_row;
    println!(
        "force history {path}: {} rows of {:.1} us, first contact {:.1} us, impulse of the rows {:.4} N s, {}",
        hist.len(),
        dt_row * 1e6,
        t0 * 1e6,
        impulse,
        if smooth { "50 us running mean" } else { "raw" }
    );
    let (nx, ny) = (60, 40);
    let mut p = Plate::new(PlateParams {
        length_x_m: 0.15,
        length_y_m: 0.10,
        ply_thickness_m: t_ply,
        layup_deg: LAYUP.into(),
        edges: Edges::Clamped,
        ply,
        elements_x: nx,
        elements_y: ny,
        damaged_hourglass,
        ..PlateParams::default()
    })
    .unwrap();
    let nn = p.surface_node_count();
    let mut x = vec![0.0; 3 * nn];
    p.surface_positions(&mut x);
    let mut f = vec![0.0; 3 * nn];
    let cell = 2.5e-3;
    let cell_area = cell * cell;
    let nplies = 8;
    let per_layer = nx * ny;
    // cell centre coordinates, and its class: 0 edge band (within 5 mm of
    // an edge), 1 centre disc (r < 30 mm), 2 between
    let class = |c: usize| {
        let (i, j) = (c % nx, c / nx);
        let xc = -0.075 + (i as f64 + 0.5) * cell;
        let yc = -0.05 + (j as f64 + 0.5) * cell;
        if 0.075 - xc.abs() < 5e-3 || 0.05 - yc.abs() < 5e-3 {
            0
        } else if (xc * xc + yc * yc).sqrt() < 0.03 {
            1
        } else {
            2
        }
    };
    let mut next_print = 10e-6;
    for (k, &(t, force)) in hist.iter().enumerate() {
        if k == 0 {
            continue;
        }
        if t > t_end + 1e-12 {
            break;
        }
        // the row's force held over (t - dt_row, t]
        let radius = if patch_radius > 0.0 {
            patch_radius
        } else {
            (0.05 * v * (t - t0).max(0.0)).sqrt().max(2.5e-3)
        };
        let w: Vec<f64> = (0..nn)
            .map(|k| {
                let r2 = x[3 * k] * x[3 * k] + x[3 * k + 1] * x[3 * k + 1];
                (1.0 - r2 / (radius * radius)).max(0.0)
            })
            .collect();
        let wsum: f64 = w.iter().sum();
        for k in 0..nn {
            f[3 * k + 2] = -force * w[k] / wsum;
        }
        p.set_surface_forces(&f).unwrap();
        p.advance(t).unwrap();
        if t + 1e-12 >= next_print {
            next_print += 10e-6;
            let e = p.energies();
            let st = &p.solid().state().material;
            let mut per_ply = Vec::new();
            let mut by_class = [0usize; 3];
            let mut any = vec![false; per_layer];
            for pl in 0..nplies {
                let (mut n0, mut n1) = (0, 0);
                for c in 0..per_layer {
                    let dm = st[pl * per_layer + c]
                        .d
                        .iter()
                        .fold(0.0_f64, |m, &d| m.max(d));
                    if dm > 0.0 {
                        n0 += 1;
                        any[c] = true;
                    }
                    if dm > 0.1 {
                        n1 += 1;
                    }
                }
                per_ply.push(format!(
                    "{:.0}/{:.0}",
                    n0 as f64 * cell_area * 1e6,
                    n1 as f64 * cell_area * 1e6
                ));
            }
            for c in 0..per_layer {
                if any[c] {
                    by_class[class(c)] += 1;
                }
            }
            let modes = |pl: usize| {
                let mut m = [0usize; 4];
                for c in 0..per_layer {
                    for md in Mode::ALL {
                        if st[pl * per_layer + c].d[md as usize] > 0.0 {
                            m[md as usize] += 1;
                        }
                    }
                }
                m.map(|n| (n as f64 * cell_area * 1e6).round() as i64)
            };
            println!(
                "t {:5.0} us F {:6.0} N r {:4.1} mm | damaged {:6.0} mm2 (edge band {:.0}, centre disc {:.0}, between {:.0}) | per ply d>0/d>0.1 mm2 {:?} | modes [ft fc mt mc] ply0 {:?} ply3 {:?} ply7 {:?} | w {:.3} mm | E_kin {:.4} E_strain {:.4} E_hg {:.4} E_dmg {:.4} W {:.4} J",
                t * 1e6,
                force,
                radius * 1e3,
                p.damaged_area() * 1e6,
                by_class[0] as f64 * cell_area * 1e6,
                by_class[1] as f64 * cell_area * 1e6,
                by_class[2] as f64 * cell_area * 1e6,
                per_ply,
                modes(0),
                modes(3),
                modes(7),
                p.center_deflection() * 1e3,
                e.kinetic,
                e.strain,
                e.hourglass,
                e.dissipated,
                e.external_work
            );
        }
    }
    // damage maps of the top (0) and bottom (7) plies: '.' 0, '1' < 0.1,
    // '5' < 0.5, '9' < 0.9, '#' >= 0.9 (rows from y = +50 mm down)
    for pl in [0, 7] {
        println!("damage map, ply {pl}:");
        let m = p.damage_map(pl);
        for j in (0..ny).rev() {
            let row: String = (0..nx)
                .map(|i| match m[j * nx + i] {
                    d if d <= 0.0 => '.',
                    d if d < 0.1 => '1',
                    d if d < 0.5 => '5',
                    d if d < 0.9 => '9',
                    _ => '#',
                })
                .collect();
            println!("{row}");
        }
    }
    // onset stresses of the damaged points, by ply: the mean effective
    // stress at onset over the damaged elements
    let st = &p.solid().state().material;
    for pl in 0..nplies {
        let mut n = 0;
        let mut sum = [0.0; 6];
        let mut first_mode = [0usize; 4];
        for c in 0..per_layer {
            let s = &st[pl * per_layer + c];
            if s.d.iter().any(|&d| d > 0.0) {
                n += 1;
                for q in 0..6 {
                    sum[q] += s.sig_onset[q].abs();
                }
                // the mode with the smallest onset strain ratio is not
                // stored; count the modes initiated
                for m in 0..4 {
                    if s.eps0[m] > 0.0 {
                        first_mode[m] += 1;
                    }
                }
            }
        }
        if n > 0 {
            println!(
                "ply {pl}: {n} damaged elements; mean |effective stress at onset| [11 22 33 12 23 31] MPa {:.1?}; elements with mode initiated [ft fc mt mc] {:?}",
                sum.map(|s| s / n as f64 * 1e-6),
                first_mode
            );
        }
    }
}
