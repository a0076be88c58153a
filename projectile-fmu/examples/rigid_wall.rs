//! The reference hailstone (50 mm, 70 m/s) on the rigid wall: writes
//! `force.csv` and VTK snapshots (`particles.pvd`) into the output directory.
//!
//! `cargo run --release -p projectile-fmu --example rigid_wall -- [out_dir] [spacing_m] [t_end_s]`

use projectile_fmu::particles::LatticeOrientation;
use projectile_fmu::run::{run_rigid_wall, RunOptions};
use projectile_fmu::SimConfig;
use std::path::PathBuf;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let out = PathBuf::from(args.get(1).map(String::as_str).unwrap_or("out/rigid_wall"));
    let mut cfg = SimConfig::default();
    if let Some(s) = args.get(2) {
        cfg.spacing = s.parse().expect("spacing_m");
    }
    let env = |k: &str| std::env::var(k).ok().map(|v| v.parse::<f64>().expect(k));
    if let Some(v) = env("AV_ALPHA") {
        cfg.av_alpha = v;
    }
    if let Some(v) = env("AV_BETA") {
        cfg.av_beta = v;
    }
    if let Some(v) = env("DAMP") {
        cfg.contact_damping = v;
    }
    if let Some(v) = env("VEL") {
        cfg.velocity = v;
    }
    if let Some(v) = env("FAIL") {
        cfg.ice.failure = v != 0.0;
    }
    if let Some(v) = env("PLAST") {
        cfg.ice.plasticity = v != 0.0;
    }
    if let Some(v) = env("ROT") {
        cfg.lattice = LatticeOrientation::from_code(v as i32)
            .expect("ROT: 0 oblique, 1 diagonal, 2 axes, 3 relaxed (the codes of sph.lattice)");
    }
    if let Some(v) = env("SEED") {
        cfg.packing_seed = v as u64;
    }
    if let Some(v) = env("RS") {
        cfg.ice.rate_factor_scale = v;
    }
    if let Some(v) = env("ART") {
        cfg.artificial_stress = v;
    }
    if let Some(v) = env("PS") {
        cfg.penalty_scale = v;
    }
    if let Some(v) = env("CFL") {
        cfg.cfl = v;
    }
    if let Some(v) = env("CORR") {
        cfg.corrected_gradient = v != 0.0;
    }
    let mut opt = RunOptions::default();
    if env("NOVTK").is_some() {
        opt.snapshot_every = None;
    }
    if let Some(s) = args.get(3) {
        opt.t_end = s.parse().expect("t_end_s");
    }
    match run_rigid_wall(cfg, &opt, Some(&out)) {
        Ok(r) => {
            let e = r.diagnostics.energies;
            println!(
                "particles {}  steps {}  dt {:.3e} s  neighbours {:.1}  wall {:.1} s",
                r.particles, r.steps, r.dt, r.mean_neighbours, r.wall_seconds
            );
            let (t, f): (Vec<f64>, Vec<f64>) = r.force.iter().copied().unzip();
            if let Some(noise) = projectile_fmu::contact::force_noise(&t, &f, 50e-6) {
                println!(
                    "contact noise (rms of F - its 50 us mean, over the 50 us peak) {noise:.3}"
                );
            }
            println!(
                "peak {:.1} N at {:.1} us; impulse {:.4} N s; failed {}",
                r.peak_force,
                r.peak_time * 1e6,
                r.impulse,
                r.diagnostics.failed
            );
            println!(
                "energies: kinetic {:.3} elastic {:.3} plastic {:.3} contact {:.3} initial {:.3} loss {:.3} J ({:.2}%)",
                e.kinetic,
                e.elastic,
                e.plastic,
                e.contact,
                e.initial_kinetic,
                e.numerical_loss,
                100.0 * e.relative_loss()
            );
            println!(
                "phases (s): neighbours {:.2} rates {:.2} material {:.2} forces+contact {:.2} diagnostics {:.2}",
                r.phase_seconds[0], r.phase_seconds[1], r.phase_seconds[2], r.phase_seconds[3], r.phase_seconds[4]
            );
            println!("wrote {}", out.display());
        }
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}
