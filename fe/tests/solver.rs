//! The explicit solid against hand calculations: lumped mass, stable step
//! of a two-material block, rigid translation, constraints, and the 1-D
//! strain wave speed of a laterally constrained column.

use fe::material::LinearElastic;
use fe::{ExplicitSolid, Mesh, SolidParams};

const PARAMS: SolidParams = SolidParams {
    hourglass_coefficient: 0.1,
    dt_safety: 0.9,
};

fn steel() -> LinearElastic {
    LinearElastic {
        E_Pa: 210e9,
        nu: 0.3,
        rho_kgpm3: 7850.0,
    }
}

#[test]
fn two_material_block_mass_and_stable_step() {
    let mesh = Mesh::block([0.0, 0.0, -0.02], [0.01, 0.01, 0.02], [2, 2, 4]);
    // top two element layers aluminium, bottom two steel
    let mat_of: Vec<u16> = (0..16).map(|e| if e < 8 { 0 } else { 1 }).collect();
    let al = LinearElastic::ALUMINIUM;
    let s = ExplicitSolid::new(mesh, vec![al, steel()], mat_of, PARAMS).unwrap();
    let m = 0.01 * 0.01 * 0.01 * (al.rho_kgpm3 + 7850.0);
    assert!((s.total_mass() - m).abs() < 1e-12 * m);
    // elements are 5 x 5 x 5 mm cubes: l = V / A_max = 5 mm
    let cd = |m: &LinearElastic| ((m.lambda() + 2.0 * m.shear_modulus()) / m.rho_kgpm3).sqrt();
    let dt = 0.9 * 0.005 / cd(&al).max(cd(&steel()));
    assert!((s.dt_stable() - dt).abs() < 1e-12 * dt);
}

#[test]
fn rigid_translation_keeps_momentum_and_stores_no_energy() {
    let mesh = Mesh::block([0.0, 0.0, -0.01], [0.01, 0.02, 0.01], [2, 3, 2]);
    let mut s =
        ExplicitSolid::new(mesh, vec![LinearElastic::ALUMINIUM], Vec::new(), PARAMS).unwrap();
    let n = s.mesh().nodes.len();
    let v: Vec<f64> = (0..3 * n).map(|j| [1.0, -2.0, 3.0][j % 3]).collect();
    s.set_motion(&vec![0.0; 3 * n], &v).unwrap();
    s.advance(2e-5).unwrap();
    let e = s.energies();
    assert!(e.strain.abs() < 1e-20 && e.hourglass.abs() < 1e-20, "{e:?}");
    for (j, vj) in s.velocities().iter().enumerate() {
        assert!((vj - v[j]).abs() < 1e-12, "dof {j}: {vj}");
    }
    let ke = 0.5 * s.total_mass() * 14.0;
    assert!((e.kinetic - ke).abs() < 1e-12 * ke);
}

/// A column `L` long, every lateral degree of freedom fixed (uniaxial
/// strain), pushed at its top by a step pressure: the front travels at the
/// P-wave speed `c = sqrt((lambda + 2G) / rho)`, and behind it the particle
/// velocity is `p / (rho c)` (1-D wave theory).
#[test]
fn uniaxial_strain_column_wave_speed_and_particle_velocity() {
    let (l, h, nz) = (0.2, 0.005, 200);
    let mesh = Mesh::block([0.0, 0.0, -l], [h, h, l], [1, 1, nz]);
    let al = LinearElastic::ALUMINIUM;
    let mut s = ExplicitSolid::new(mesh, vec![al], Vec::new(), PARAMS).unwrap();
    let nodes = s.mesh().nodes.len();
    for n in 0..nodes as u32 {
        s.fix(n, 0);
        s.fix(n, 1);
    }
    let p = 1e6;
    for n in 0..4 {
        s.f_ext_mut()[3 * n + 2] = -p * h * h / 4.0;
    }
    let c = ((al.lambda() + 2.0 * al.shear_modulus()) / al.rho_kgpm3).sqrt();
    // after t the front is at c t; sample the node layer at depth c t / 2
    let t = 0.6 * l / c;
    s.advance(t).unwrap();
    let vz = |k: usize| s.velocities()[3 * 4 * k + 2];
    let up = p / (al.rho_kgpm3 * c);
    let mid = vz(nz * 3 / 10);
    assert!(
        (mid + up).abs() < 0.02 * up,
        "particle velocity {mid} vs {}",
        -up
    );
    // the front: the first layer (from the top) where |v| falls below up / 2
    let k = (0..=nz).find(|&k| vz(k).abs() < 0.5 * up).unwrap();
    let depth = k as f64 * l / nz as f64;
    assert!(
        (depth - c * t).abs() < 0.02 * c * t,
        "front at {depth} m, expected {}",
        c * t
    );
    let e = s.energies();
    assert!(e.relative_error() < 1e-3, "energy balance {e:?}");
}
