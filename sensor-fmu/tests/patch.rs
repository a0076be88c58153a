//! Patch test (BLM section 8.4; FB81 section 3): a homogeneous strain state,
//! imposed as a linear displacement field on every node of a mesh of
//! distorted elements, is reproduced exactly by every element, excites no
//! hourglass mode, and leaves every interior node in equilibrium.

use sensor_fmu::element::{internal_forces, HexGeometry};
use sensor_fmu::material::{LinearElastic, Material};
use sensor_fmu::{Bar, BarParams, SectionDivisions};

/// Deterministic pseudo-random numbers in [-1, 1).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
}

const A: [[f64; 3]; 3] = [
    [1.0e-4, 3.0e-5, -2.0e-5],
    [-1.0e-5, -3.3e-5, 4.0e-5],
    [2.5e-5, 1.5e-5, -2.0e-4],
];

fn linear_field(x: [f64; 3]) -> [f64; 3] {
    let mut u = [1e-6, -2e-6, 3e-6];
    for i in 0..3 {
        for j in 0..3 {
            u[i] += A[i][j] * x[j];
        }
    }
    u
}

fn exact_strain() -> [f64; 6] {
    [
        A[0][0],
        A[1][1],
        A[2][2],
        0.5 * (A[0][1] + A[1][0]),
        0.5 * (A[1][2] + A[2][1]),
        0.5 * (A[2][0] + A[0][2]),
    ]
}

#[test]
fn single_distorted_element() {
    let mut rng = Lcg(7);
    let mut x = [[0.0; 3]; 8];
    for (a, c) in sensor_fmu::element::XI.iter().enumerate() {
        for i in 0..3 {
            x[a][i] = 0.01 * (0.5 * c[i] + 0.15 * rng.next());
        }
    }
    let g = HexGeometry::new(&x).unwrap();
    let u: [[f64; 3]; 8] = std::array::from_fn(|a| linear_field(x[a]));
    let e = g.strain(&u);
    let ex = exact_strain();
    let mut worst = 0.0f64;
    for k in 0..6 {
        worst = worst.max((e[k] - ex[k]).abs() / 2e-4);
    }
    let q = g.hourglass_modes(&u);
    let qmax = q.iter().flatten().map(|v| v.abs()).fold(0.0, f64::max);
    let mat = LinearElastic::ALUMINIUM;
    let mut f = [0.0; 24];
    let us: [[f64; 8]; 3] = std::array::from_fn(|i| std::array::from_fn(|a| u[a][i]));
    let r = internal_forces(
        &g,
        0.1 * mat.p_wave_modulus() * g.volume * g.bb,
        &mat,
        &mut (),
        &us,
        &mut f,
    );
    // the forces of a homogeneous stress are self-equilibrated
    let mut sum = [0.0; 3];
    for a in 0..8 {
        for i in 0..3 {
            sum[i] += f[8 * i + a];
        }
    }
    let fmax = f.iter().map(|v| v.abs()).fold(0.0, f64::max);
    println!(
        "single element: strain error {worst:.2e} (relative), hourglass |q| {qmax:.2e} m, hourglass energy {:.2e} J, force sum {:.2e} of max",
        r.hourglass_energy,
        sum.iter().map(|v| v.abs()).fold(0.0, f64::max) / fmax
    );
    assert!(worst < 1e-12);
    assert!(qmax < 1e-18);
    assert!(sum.iter().all(|v| v.abs() < 1e-12 * fmax));
}

#[test]
fn patch_of_distorted_elements() {
    // a short O-grid bar with every interior node moved at random
    let base = sensor_fmu::mesh::cylinder(0.02, 0.02, SectionDivisions { core: 2, radial: 2 }, 4);
    let face = sensor_fmu::boundary::end_face(&base, true).unwrap();
    let far = sensor_fmu::boundary::end_face(&base, false).unwrap();
    let mut boundary = vec![false; base.nodes.len()];
    for n in face.nodes.iter().chain(&far.nodes) {
        boundary[*n as usize] = true;
    }
    // nodes on the lateral surface: the outer ring
    for (i, p) in base.nodes.iter().enumerate() {
        if (p[0] * p[0] + p[1] * p[1]).sqrt() > 0.0099 {
            boundary[i] = true;
        }
    }
    let mut rng = Lcg(11);
    let mut mesh = base.clone();
    for (i, p) in mesh.nodes.iter_mut().enumerate() {
        if !boundary[i] {
            for c in p.iter_mut() {
                *c += 0.8e-3 * rng.next();
            }
        }
    }
    mesh.class = (0..mesh.elements.len() as u32).collect();
    let interior = boundary.iter().filter(|b| !**b).count();
    assert!(interior > 0);
    let params = BarParams {
        gauge_distance_m: 0.01,
        ..BarParams::default()
    };
    let mut bar = Bar::from_mesh(mesh.clone(), params).unwrap();
    let u: Vec<f64> = mesh.nodes.iter().flat_map(|&x| linear_field(x)).collect();
    bar.set_motion(&u, &vec![0.0; u.len()]).unwrap();
    let ex = exact_strain();
    let mut worst = 0.0f64;
    for (e, conn) in mesh.elements.iter().enumerate() {
        let g = &bar.geometry()[mesh.class[e] as usize];
        let ue: [[f64; 3]; 8] = std::array::from_fn(|a| linear_field(mesh.nodes[conn[a] as usize]));
        let s = g.strain(&ue);
        for k in 0..6 {
            worst = worst.max((s[k] - ex[k]).abs() / 2e-4);
        }
    }
    let f = bar.internal_forces();
    let fmax = f.iter().map(|v| v.abs()).fold(0.0, f64::max);
    let mut fint = 0.0f64;
    for (i, b) in boundary.iter().enumerate() {
        if !b {
            for c in 0..3 {
                fint = fint.max(f[3 * i + c].abs());
            }
        }
    }
    let e = bar.energies();
    // exact strain energy of the homogeneous state: V sigma:eps / 2
    let mat = LinearElastic::ALUMINIUM;
    let s = mat.stress(&ex, &mut ());
    let w = 0.5
        * (s[0] * ex[0]
            + s[1] * ex[1]
            + s[2] * ex[2]
            + 2.0 * (s[3] * ex[3] + s[4] * ex[4] + s[5] * ex[5]));
    let vol: f64 = (0..mesh.elements.len())
        .map(|e| bar.geometry()[e].volume)
        .sum();
    println!(
        "patch of {} distorted elements, {interior} interior nodes: strain error {worst:.2e}, interior force {:.2e} of max, \
         strain energy error {:.2e}, hourglass energy / strain {:.2e}",
        mesh.elements.len(),
        fint / fmax,
        (e.strain - w * vol).abs() / (w * vol),
        e.hourglass / e.strain
    );
    assert!(worst < 1e-11);
    assert!(fint < 1e-10 * fmax);
    assert!((e.strain - w * vol).abs() < 1e-12 * w * vol);
    assert!(e.hourglass < 1e-20 * e.strain);
}
