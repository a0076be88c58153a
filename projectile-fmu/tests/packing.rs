//! The relaxed, body-fitted packing (`projectile_fmu::packing`): the same
//! seed gives the same particles for any thread count, another seed other
//! particles; every particle lies at least dx/2 inside the sphere; the
//! count is round(pi/6 (D/dx)^3) and the total mass exactly rho pi D^3 / 6;
//! the nearest-neighbour spacing is that of an amorphous (glass-like)
//! packing at the number density 1/dx^3, not of a crystal (1.0 dx) nor of
//! uniform random points (mean 0.55 dx, minimum near 0).

use projectile_fmu::kernel::KernelKind;
use projectile_fmu::packing::{nearest_neighbour_stats, relaxed_sphere, sphere_count};
use projectile_fmu::particles::LatticeOrientation;
use projectile_fmu::{SimConfig, Simulation};

mod common;

const D: f64 = 0.05;
const DX: f64 = 2.78e-3;

fn pack(seed: u64, threads: usize) -> Vec<[f64; 3]> {
    common::on_threads(threads, || {
        relaxed_sphere(D, DX, seed, KernelKind::Quintic, 1.0)
            .unwrap()
            .0
    })
}

#[test]
fn same_seed_same_particles_for_any_thread_count() {
    let a = pack(7, 1);
    let b = pack(7, 2);
    assert_eq!(a.len(), b.len());
    let bits = |x: &[[f64; 3]]| -> Vec<u64> { x.iter().flatten().map(|v| v.to_bits()).collect() };
    assert_eq!(bits(&a), bits(&b), "1 vs 2 threads");
    let other = pack(8, 2);
    assert_ne!(bits(&a), bits(&other), "another seed, other particles");
}

#[test]
fn packing_fills_the_sphere_with_the_right_count_and_spacing() {
    let (x, rep) = relaxed_sphere(D, DX, 0, KernelKind::Quintic, 1.0).unwrap();
    let n = sphere_count(D, DX);
    assert_eq!(
        n,
        (std::f64::consts::PI / 6.0 * (D / DX).powi(3)).round() as usize
    );
    assert_eq!(x.len(), n);
    assert!(rep.converged, "{rep:?}");
    assert!(rep.residual_end < 0.05 * rep.residual_start, "{rep:?}");
    let r_in = 0.5 * D - 0.5 * DX;
    let rmax = x
        .iter()
        .map(|p| (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt())
        .fold(0.0, f64::max);
    assert!(
        rmax <= r_in * (1.0 + 1e-12),
        "a particle at {rmax} > R - dx/2 = {r_in}"
    );
    // body-fitted: the outer layer sits on the sphere R - dx/2
    let on_bound = x
        .iter()
        .filter(|p| (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt() > r_in - 0.05 * DX)
        .count();
    let area_share =
        4.0 * std::f64::consts::PI * r_in * r_in * DX / (std::f64::consts::PI / 6.0 * D * D * D);
    println!(
        "relaxed: {rep:?}; {on_bound} of {n} on the bound (a layer of dx holds {:.0})",
        area_share * n as f64
    );
    assert!(
        on_bound as f64 > 0.5 * area_share * n as f64,
        "{on_bound} particles on the bound"
    );
    let (min, mean, sd) = nearest_neighbour_stats(&x);
    println!(
        "nearest neighbour / dx: min {:.3} mean {:.3} sd {:.3}",
        min / DX,
        mean / DX,
        sd / DX
    );
    assert!(min > 0.45 * DX, "closest pair {:.3} dx", min / DX);
    assert!(
        (0.8 * DX..0.95 * DX).contains(&mean),
        "mean {:.3} dx",
        mean / DX
    );
    assert!(sd < 0.1 * DX, "sd {:.3} dx", sd / DX);
}

#[test]
fn relaxed_stone_has_the_exact_mass() {
    let cfg = SimConfig {
        lattice: LatticeOrientation::Relaxed,
        packing_seed: 3,
        ..SimConfig::default()
    };
    let sim = Simulation::new(cfg.clone()).unwrap();
    let m = cfg.ice.rho * std::f64::consts::PI * D * D * D / 6.0;
    assert_eq!(sim.particles.len(), sphere_count(D, DX));
    assert!(
        (sim.mass() / m - 1.0).abs() < 1e-12,
        "mass {} vs {m}",
        sim.mass()
    );
    // the lowest particle's contact skin touches the plane at the gap
    let zmin = sim
        .particles
        .x
        .iter()
        .map(|p| p[2])
        .fold(f64::INFINITY, f64::min);
    assert!((zmin - (cfg.gap + 0.5 * DX)).abs() < 1e-12);
}

/// `Simulation::sphere_centre` is the centre of the sphere the particles
/// fill (docs/solid-phase.md section 12): every particle within `R` of it
/// (the relaxed packing's within `R - dx/2`), their volume `N dx^3` that of
/// the sphere within 3 %; the lowest particle's skin at the gap. The relaxed
/// stone's sphere then touches the plane at the gap too (its outer layer
/// is `dx/2` inside the sphere, within 0.05 dx), while a lattice stone's
/// sphere starts above it: its particles near the pole sit almost on the
/// sphere, so their skin reaches beyond it (0.26-0.47 dx for the oblique
/// lattice at 0.555-2.78 mm).
#[test]
fn sphere_centre_is_the_centre_of_the_filled_sphere() {
    let r = 0.5 * D;
    for (lattice, quarter) in [
        (LatticeOrientation::Oblique, false),
        (LatticeOrientation::Oblique, true),
        (LatticeOrientation::Axes, false),
        (LatticeOrientation::Relaxed, false),
    ] {
        let cfg = SimConfig {
            lattice,
            gap: 1e-4,
            symmetry: if quarter {
                projectile_fmu::symmetry::Symmetry::Quarter
            } else {
                projectile_fmu::symmetry::Symmetry::None
            },
            ..SimConfig::default()
        };
        let sim = Simulation::new(cfg.clone()).unwrap();
        let c = sim.sphere_centre().unwrap();
        assert_eq!((c[0], c[1]), (0.0, 0.0));
        let n = sim.n_owned();
        let x = &sim.particles.x[..n];
        let bound = if lattice == LatticeOrientation::Relaxed {
            r - 0.5 * DX
        } else {
            r
        };
        let rmax = x
            .iter()
            .map(|p| ((p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2) + (p[2] - c[2]).powi(2)).sqrt())
            .fold(0.0, f64::max);
        assert!(
            rmax <= bound * (1.0 + 1e-12),
            "{lattice:?} quarter {quarter}: a particle {rmax} from the centre, bound {bound}"
        );
        let volume =
            sim.copies() * n as f64 * DX.powi(3) / (4.0 / 3.0 * std::f64::consts::PI * r.powi(3));
        assert!(
            (volume - 1.0).abs() < 0.03,
            "{lattice:?} quarter {quarter}: N dx^3 / V = {volume}"
        );
        let zmin = x.iter().map(|p| p[2]).fold(f64::INFINITY, f64::min);
        assert!((zmin - (cfg.gap + 0.5 * DX)).abs() < 1e-12);
        let s0 = c[2] - r - cfg.gap;
        println!(
            "{lattice:?} quarter {quarter}: sphere {:.3} dx above the gap, N dx^3 / V {volume:.4}",
            s0 / DX
        );
        if lattice == LatticeOrientation::Relaxed {
            assert!(s0.abs() < 0.05 * DX, "relaxed: sphere {s0} above the gap");
        }
    }
}

/// The sphere's contact time is the distance of its lowest point from the
/// target plane over the normal speed, whatever the impact angle: at gap 1
/// mm and 30 degrees, `(z_c - R) / (v cos 30)`, later than the lowest
/// skin's `gap / (v cos 30)` for a lattice; 0 for a sphere that starts on
/// the plane.
#[test]
fn sphere_contact_time_is_the_lowest_point_over_the_normal_speed() {
    let r = 0.5 * D;
    let cfg = SimConfig {
        gap: 1e-3,
        impact_angle_deg: 30.0,
        ..SimConfig::default()
    };
    let sim = Simulation::new(cfg.clone()).unwrap();
    let c = sim.sphere_centre().unwrap();
    let vn = cfg.velocity * 30f64.to_radians().cos();
    let t = sim.sphere_contact_time().unwrap();
    assert!((t - (c[2] - r) / vn).abs() < 1e-15, "{t} s");
    assert!(
        t > cfg.gap / vn,
        "{t} s: the lattice's sphere starts above the skin"
    );
    let touching = Simulation::new(SimConfig {
        gap: 0.0,
        lattice: LatticeOrientation::Relaxed,
        ..SimConfig::default()
    })
    .unwrap();
    let s0 = touching.sphere_centre().unwrap()[2] - r;
    let t0 = touching.sphere_contact_time().unwrap();
    assert_eq!(t0, s0.max(0.0) / SimConfig::default().velocity);
    assert!(t0 < 0.05 * DX / SimConfig::default().velocity);
}
