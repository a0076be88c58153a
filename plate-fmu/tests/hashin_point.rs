//! Single material-point tests of the Hashin ply damage model (issue 12):
//! a ply point driven in uniaxial stress (the lateral stresses iterated to
//! zero) to each of the four modes fails at the criterion's strength
//! within 1 %, and the energy it dissipates per unit area of the crack
//! band, `W_d L_c`, equals the mode's fracture energy within 5 %. The
//! dissipated energy is measured twice: the model's own account, and the
//! area under the stress-strain curve minus the energy still stored.

use plate_fmu::{hashin::D_MAX, HashinPly, PlyMaterial, PlyState};

struct Path {
    peak: f64,
    work: f64,
    stored_end: f64,
    dissipated: f64,
    final_d: [f64; 4],
}

/// Drive component `k` (0 = 11, 1 = 22) of the ply strain monotonically in
/// direction `sign`, uniaxial stress, until the mode is fully damaged.
fn drive(model: &HashinPly, k: usize, sign: f64, eps_f: f64) -> Path {
    let mut st = PlyState::default();
    let mut eps = [0.0_f64; 6];
    let mut sig_prev = [0.0_f64; 6];
    let mut eps_prev = eps;
    let steps = 40_000usize;
    let de = 1.3 * eps_f / steps as f64;
    let (mut peak, mut work) = (0.0_f64, 0.0_f64);
    for i in 1..=steps {
        eps[k] = sign * de * i as f64;
        // lateral stresses to zero
        let mut trial;
        let mut sig;
        let mut it = 0;
        loop {
            trial = st;
            sig = model.stress_ply(&eps, &mut trial);
            let lat: f64 = (0..3).filter(|&j| j != k).map(|j| sig[j].abs()).sum();
            if lat < 1e-9 * sig[k].abs().max(1.0) || it > 200 {
                break;
            }
            // Newton on the lateral strains with the secant stiffness of the
            // current damage (the mode's sign is known: tension if sign > 0)
            let d = trial.d;
            let ds = 1.0 - (1.0 - d[0]) * (1.0 - d[1]) * (1.0 - d[2]) * (1.0 - d[3]);
            let df = if sign > 0.0 { d[0] } else { d[1] };
            let dm = if k == 1 && sign < 0.0 { d[3] } else { d[2] };
            let c = model.damaged_stiffness(df, dm, ds);
            let lat: Vec<usize> = (0..3).filter(|&j| j != k).collect();
            let (a, b) = (lat[0], lat[1]);
            let det = c[a][a] * c[b][b] - c[a][b] * c[b][a];
            let da = (c[b][b] * sig[a] - c[a][b] * sig[b]) / det;
            let db = (c[a][a] * sig[b] - c[b][a] * sig[a]) / det;
            eps[a] -= da;
            eps[b] -= db;
            it += 1;
        }
        assert!(
            it <= 200,
            "lateral stress iteration did not converge at step {i}"
        );
        st = trial;
        peak = peak.max(sign * sig[k]);
        for c in 0..3 {
            work += 0.5 * (sig[c] + sig_prev[c]) * (eps[c] - eps_prev[c]);
        }
        sig_prev = sig;
        eps_prev = eps;
    }
    let stored_end = 0.5 * (0..3).map(|c| sig_prev[c] * eps_prev[c]).sum::<f64>();
    Path {
        peak,
        work,
        stored_end,
        dissipated: st.dissipated,
        final_d: st.d,
    }
}

fn check_mode(
    ply: &PlyMaterial,
    lc: f64,
    k: usize,
    sign: f64,
    mode: usize,
    x: f64,
    e: f64,
    g: f64,
) {
    let model = HashinPly::new(ply, lc).unwrap();
    let kappa = model.strength_factors()[mode];
    let x_eff = kappa * x;
    let eps_f = (2.0 * g / (x_eff * lc)).max(x_eff / e);
    let p = drive(&model, k, sign, eps_f);
    let onset = p.peak / x_eff - 1.0;
    let g_point = p.dissipated * lc / g - 1.0;
    let g_curve = (p.work - p.stored_end) * lc / g - 1.0;
    println!(
        "mode {mode}: L_c = {lc:e} m, kappa = {kappa:.4}, peak/X_eff - 1 = {onset:+.2e}, \
         W_d L_c / G - 1 = {g_point:+.2e} (model), {g_curve:+.2e} (curve), d = {:?}",
        p.final_d
    );
    assert!(
        onset.abs() < 0.01,
        "mode {mode}: peak {} vs strength {x_eff}",
        p.peak
    );
    assert!(
        g_point.abs() < 0.05,
        "mode {mode}: dissipated {} J/m^3 vs G/L_c = {}",
        p.dissipated,
        g / lc
    );
    assert!(
        g_curve.abs() < 0.05,
        "mode {mode}: curve energy {} vs G/L_c {}",
        p.work - p.stored_end,
        g / lc
    );
    assert!(
        p.final_d[mode] >= D_MAX * (1.0 - 1e-12),
        "mode {mode} not fully damaged: {:?}",
        p.final_d
    );
    for other in 0..4 {
        if other != mode {
            assert_eq!(
                p.final_d[other], 0.0,
                "mode {mode} also damaged mode {other}: {:?}",
                p.final_d
            );
        }
    }
}

#[test]
fn each_mode_fails_at_its_strength_and_dissipates_its_fracture_energy() {
    let p = PlyMaterial::im7_8552();
    let lc = 0.5e-3;
    check_mode(&p, lc, 0, 1.0, 0, p.XT_Pa, p.E1_Pa, p.G_ft_Jpm2);
    check_mode(&p, lc, 0, -1.0, 1, p.XC_Pa, p.E1_Pa, p.G_fc_Jpm2);
    check_mode(&p, lc, 1, 1.0, 2, p.YT_Pa, p.E2_Pa, p.G_mt_Jpm2);
    check_mode(&p, lc, 1, -1.0, 3, p.YC_Pa, p.E2_Pa, p.G_mc_Jpm2);
}

#[test]
fn energy_is_independent_of_the_element_size() {
    // the same fracture energy per unit crack area at two band widths,
    // including one larger than 2 G E / YT^2 = 1.30 mm (Bazant-Oh strength)
    let p = PlyMaterial::im7_8552();
    for lc in [0.25e-3, 1.0e-3, 2.0e-3] {
        check_mode(&p, lc, 1, 1.0, 2, p.YT_Pa, p.E2_Pa, p.G_mt_Jpm2);
    }
}
