//! The Tippmann stone on the rigid wall with the FE solid:
//! `cargo run --release -p fe --example hail_wall -- N T_END_US [key=value ...]`
//! keys: v (m/s), pmax (Pa), sigma0 (Pa), hg, hgf (hourglass kappa of failed elements), hgv (viscous hourglass kappa_v of failed elements), b1, b2, failure (0/1), plasticity (0/1), elastic (1),
//! quarter (1: the quarter stone with two mirror planes), crack (1: `failure_model = "crack-time"`), wall, dtout (us).
//! Totals (force, energies) are the whole stone's.
use fe::impact::{run_impact, ImpactConfig};
use materials::{Elastic, IceModel, Material, Tippmann};

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let n: usize = a.get(1).map(|s| s.parse().unwrap()).unwrap_or(12);
    let t_end: f64 = a.get(2).map(|s| s.parse::<f64>().unwrap()).unwrap_or(40.0) * 1e-6;
    let mut ice = IceModel::default();
    let mut cfg = ImpactConfig {
        divisions: n,
        t_end,
        ..ImpactConfig::default()
    };
    let mut elastic = false;
    for kv in &a[3.min(a.len())..] {
        let (k, v) = kv.split_once('=').unwrap();
        let x: f64 = v.parse().unwrap();
        match k {
            "v" => cfg.velocity = x,
            "pmax" => ice.p_max = x,
            "sigma0" => ice.sigma0 = x,
            "hg" => cfg.solver.hourglass = x,
            "hgf" => cfg.solver.hourglass_failed = Some(x),
            "hgv" => cfg.solver.hourglass_failed_viscous = Some(x),
            "b1" => cfg.solver.bulk_viscosity.linear = x,
            "b2" => cfg.solver.bulk_viscosity.quadratic = x,
            "failure" => ice.failure = x != 0.0,
            "plasticity" => ice.plasticity = x != 0.0,
            "elastic" => elastic = x != 0.0,
            "wall" => {
                cfg.solver.wall = if x > 0.0 {
                    fe::impact::WallContact::Penalty(x)
                } else {
                    fe::impact::WallContact::Kinematic
                }
            }
            "dtout" => cfg.dt_out = x * 1e-6,
            "quarter" => {
                cfg.symmetry = if x != 0.0 {
                    fe::impact::Symmetry::Quarter
                } else {
                    fe::impact::Symmetry::Full
                }
            }
            "crack" => {
                ice.failure_model = if x != 0.0 {
                    materials::FailureModel::CrackTime
                } else {
                    materials::FailureModel::Tippmann
                }
            }
            _ => panic!("unknown key {k}"),
        }
    }
    let model = if elastic {
        Material::Elastic(Elastic::new(ice.e, ice.nu, ice.rho))
    } else {
        Material::Tippmann(Tippmann::new(&ice))
    };
    let t0 = std::time::Instant::now();
    let cpu0 = cpu_seconds();
    let r = run_impact(&cfg, model).unwrap();
    eprintln!(
        "n {n} {:?}: {} elements, {} nodes, {} steps, dt0 {:.3e}, wall {:.1} s, cpu {:.1} s; ended early {:?}; impulse/(mv) {:.4}",
        cfg.symmetry,
        r.elements,
        r.nodes,
        r.steps,
        r.dt0,
        t0.elapsed().as_secs_f64(),
        cpu_seconds() - cpu0,
        r.ended_early,
        r.wall_impulse / (r.mass * cfg.velocity)
    );
    if let Some(ff) = &r.first_failure {
        eprintln!(
            "first failure at {:.2} us: {} elements",
            ff.time * 1e6,
            ff.points.len()
        );
        for p in ff.points.iter().take(8) {
            eprintln!(
                "  r/R {:.3} polar {:.1} deg z {:.2} mm",
                p.r_over_radius,
                p.polar_deg,
                p.centroid[2] * 1e3
            );
        }
    }
    // failure time by region of the initial stone: polar-angle bins x radius bins
    if let Ok(path) = std::env::var("FAILMAP") {
        let mut out =
            String::from("r0_over_R,polar0_deg,volume0_mm3,failed_at_us,p_low_MPa,p_high_MPa\n");
        let rr = 0.5 * cfg.diameter;
        for e in &r.element_map {
            let c = e.centroid0;
            let d = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
            let th = if d > 0.0 {
                (-c[2] / d).acos().to_degrees()
            } else {
                0.0
            };
            out += &format!(
                "{:.4},{:.2},{:.5},{},{:.4},{:.3}\n",
                d / rr,
                th,
                e.volume0 * 1e9,
                e.failed_at
                    .map(|t| format!("{:.3}", t * 1e6))
                    .unwrap_or_default(),
                e.p_low / 1e6,
                e.p_high / 1e6
            );
        }
        std::fs::write(path, out).unwrap();
    }
    println!("t_us,force_kN,failed,kin,el,diss,hg,visc,contact,balance");
    for s in &r.samples {
        let e = s.energies;
        println!(
            "{:.2},{:.4},{:.4},{:.3},{:.3},{:.3},{:.3},{:.3},{:.3},{:.2e}",
            s.time * 1e6,
            s.force / 1e3,
            s.failed_fraction,
            e.kinetic,
            e.elastic,
            e.dissipated,
            e.hourglass,
            e.viscous,
            e.contact,
            e.balance_error()
        );
    }
}

/// CPU time of this process (user + system, s) from /proc/self/stat (0 where unavailable).
fn cpu_seconds() -> f64 {
    std::fs::read_to_string("/proc/self/stat")
        .ok()
        .and_then(|t| {
            let rest = t.rsplit_once(')')?.1.to_string();
            let f: Vec<&str> = rest.split_whitespace().collect();
            let u: f64 = f.get(11)?.parse().ok()?;
            let s: f64 = f.get(12)?.parse().ok()?;
            Some((u + s) / 100.0)
        })
        .unwrap_or(0.0)
}
