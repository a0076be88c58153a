//! Relaxed packing of the 50 mm sphere ([`projectile_fmu::packing`]):
//! count, iterations, residual, nearest-neighbour spacing statistics and
//! wall time.
//!
//! `cargo run --release -p projectile-fmu --example packing -- [spacing_m] [seed]`

use projectile_fmu::kernel::KernelKind;
use projectile_fmu::packing::{nearest_neighbour_stats, relaxed_sphere};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let dx: f64 = args
        .get(1)
        .map_or(2.78e-3, |s| s.parse().expect("spacing_m"));
    let seed: u64 = args.get(2).map_or(0, |s| s.parse().expect("seed"));
    let d = 0.05;
    let t = std::time::Instant::now();
    let (x, rep) = relaxed_sphere(d, dx, seed, KernelKind::Quintic, 1.0).expect("packing");
    let secs = t.elapsed().as_secs_f64();
    let nn = nearest_neighbour_stats(&x);
    let rmax = x
        .iter()
        .map(|p| (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt())
        .fold(0.0, f64::max);
    println!(
        "dx {:.3} mm seed {seed}: {} particles, {} iterations (converged {}), residual {:.3e} -> {:.3e}, {:.2} s; nearest neighbour / dx: min {:.3} mean {:.3} sd {:.3}; max |x| = R - {:.3} dx",
        dx * 1e3,
        rep.count,
        rep.iterations,
        rep.converged,
        rep.residual_start,
        rep.residual_end,
        secs,
        nn.0 / dx,
        nn.1 / dx,
        nn.2 / dx,
        (0.5 * d - rmax) / dx
    );
}
