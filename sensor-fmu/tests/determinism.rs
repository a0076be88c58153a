//! Results are bit-identical whatever the thread count, and a saved state
//! continues bit for bit.

use sensor_fmu::{Bar, BarParams};

fn params() -> BarParams {
    BarParams {
        length_m: 0.3,
        elements_along: 70,
        gauge_distance_m: 0.1,
        ..BarParams::default()
    }
}

fn drive(bar: &mut Bar, from: usize, to: usize) {
    let h = 1e-6;
    let n = bar.surface_node_count();
    for k in from..to {
        let t = k as f64 * h;
        bar.set_load(5e3 * (t / 20e-6).min(1.0)).unwrap();
        // an off-centre, oblique contact force too
        let mut f = vec![0.0; 3 * n];
        f[3 * (n - 1)] = 100.0;
        f[3 * (n - 1) + 2] = -800.0;
        bar.set_surface_forces(&f).unwrap();
        bar.advance(t + h).unwrap();
    }
}

fn bits(bar: &Bar) -> Vec<u64> {
    let s = bar.state();
    s.solid
        .u
        .iter()
        .chain(&s.solid.v)
        .map(|x| x.to_bits())
        .chain([bar.gauge_force().to_bits(), bar.energies().strain.to_bits()])
        .collect()
}

#[test]
fn one_and_two_threads_agree_bit_for_bit() {
    let mut out = Vec::new();
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let b = pool.install(|| {
            let mut bar = Bar::new(params()).unwrap();
            drive(&mut bar, 0, 60);
            bits(&bar)
        });
        out.push(b);
    }
    assert!(out[0].iter().any(|&b| b != 0));
    assert_eq!(out[0], out[1]);
}

#[test]
fn save_and_restore_continue_bit_for_bit() {
    let mut a = Bar::new(params()).unwrap();
    drive(&mut a, 0, 30);
    let blob = a.save();
    drive(&mut a, 30, 50);
    let mut b = Bar::new(params()).unwrap();
    b.restore(&blob).unwrap();
    drive(&mut b, 30, 50);
    assert_eq!(bits(&a), bits(&b));
    // a state of another bar is refused
    let mut c = Bar::new(BarParams {
        gauge_distance_m: 0.2,
        ..params()
    })
    .unwrap();
    assert!(c.restore(&blob).is_err());
}
