//! Tippmann model against hand calculations (data.md section 1).

use materials::{von_mises, ConstitutiveModel, IceModel, MatState, Tippmann};

fn ice() -> IceModel {
    IceModel::default()
}

#[test]
fn moduli_from_e_and_nu() {
    let m = Tippmann::new(&ice());
    // K = E / (3(1-2nu)) = 9380e6 / 1.02, G = E / (2 (1+nu)) = 9380e6 / 2.66
    assert!((m.k - 9.38e9 / 1.02).abs() < 1.0);
    assert!((m.g - 9.38e9 / 2.66).abs() < 1.0);
}

#[test]
fn rate_table_interpolates_in_log_rate_with_ends_held() {
    let m = Tippmann::new(&ice());
    let r = |x: f64| m.rate_factor(x).0;
    assert_eq!(r(0.0), 1.0);
    assert_eq!(r(1e-3), 1.0);
    assert!((r(1.0) - 1.71).abs() < 1e-12);
    assert!((r(100.0) - 3.41).abs() < 1e-12);
    // halfway in log10 between 10 (2.42) and 100 (3.41): sqrt(10)*10
    assert!((r(10f64.powf(1.5)) - 0.5 * (2.42 + 3.41)).abs() < 1e-12);
    // a quarter of the way between 1 and 10
    assert!((r(10f64.powf(0.25)) - (1.71 + 0.25 * (2.42 - 1.71))).abs() < 1e-12);
    assert_eq!(r(1e7), 6.81);
    // rate_factor_scale: R_eff = 1 + s (R - 1)
    let mut i = ice();
    i.rate_factor_scale = 0.5;
    let m2 = Tippmann::new(&i);
    assert!((m2.rate_factor(100.0).0 - (1.0 + 0.5 * 2.41)).abs() < 1e-12);
    i.rate_factor_scale = 0.0;
    let m0 = Tippmann::new(&i);
    assert_eq!(m0.rate_factor(1e4).0, 1.0);
}

/// Uniaxial compression (uniaxial strain, `L = diag(-e, 0, 0)`): elastic
/// `q = 2 G e t` and `p = K ln(rho/rho0)`; then yield, with the plastic rate
/// equal to the equivalent deviatoric rate `2/3 e`, at `q = sigma0 R(2/3 e)`.
#[test]
fn uniaxial_compression_elastic_then_yield_at_sigma0_times_r() {
    let i = ice();
    let m = Tippmann::new(&i);
    let erate = 150.0; // 1/s -> plastic rate 100 1/s -> R = 3.41
    let dt = 1e-8;
    let l = [-erate, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let mut st = MatState::default();
    let mut rho = i.rho;
    let mut t = 0.0;
    // elastic stage: stop below the static yield sigma0 R(0) = sigma0 (flow
    // starts there; q then rises with the plastic rate to sigma0 R(2/3 e))
    let q_yield = i.sigma0 * 3.41;
    let t_el = 0.9 * i.sigma0 / (2.0 * m.g * erate);
    while t < t_el {
        rho *= 1.0 + erate * dt; // continuity: drho/dt = -rho div v
        m.update(rho, &l, dt, &mut st);
        t += dt;
    }
    let q = von_mises(&st.s);
    assert!(
        (q - 2.0 * m.g * erate * t).abs() / q < 1e-9,
        "elastic q {q} vs {}",
        2.0 * m.g * erate * t
    );
    let p_hand = m.k * (rho / i.rho).ln();
    assert!((st.p - p_hand).abs() <= 1e-9 * p_hand);
    assert!((st.s[0] - (-2.0 / 3.0) * 2.0 * m.g * erate * t).abs() < 1e-6 * q);
    assert_eq!(st.eps_pl, 0.0);
    // drive well into plastic flow
    let mut diss = 0.0;
    for _ in 0..20000 {
        rho *= 1.0 + erate * dt;
        diss += m.update(rho, &l, dt, &mut st) * dt;
    }
    let q = von_mises(&st.s);
    assert!(
        (q - q_yield).abs() / q_yield < 1e-6,
        "plastic q {q} vs sigma0 R = {q_yield}"
    );
    assert!((st.rate - 2.0 / 3.0 * erate).abs() < 1e-6 * erate);
    assert!(st.eps_pl > 0.0 && diss > 0.0);
}

/// Pure shear `D_xy = g/2`, no spin: elastic `tau = G g t`, `q = sqrt(3) tau`;
/// the radial return puts `q` on `sigma0 R(g / sqrt 3)` with `S` still pure shear.
#[test]
fn pure_shear_radial_return() {
    let i = ice();
    let m = Tippmann::new(&i);
    let g = 1000.0;
    let l = [0.0, 0.5 * g, 0.0, 0.5 * g, 0.0, 0.0, 0.0, 0.0, 0.0];
    let dt = 1e-9;
    let mut st = MatState::default();
    m.update(i.rho, &l, dt, &mut st);
    assert!((st.s[3] - m.g * g * dt).abs() < 1e-9 * st.s[3]);
    // a single large trial step beyond yield: the return is exact in one step
    let mut st = MatState::default();
    let big_dt = 1e-5; // trial tau = G g dt = 35 MPa
    m.update(i.rho, &l, big_dt, &mut st);
    let q = von_mises(&st.s);
    let rate = st.eps_pl / big_dt;
    let (y, _, _) = m.yield_stress(st.eps_pl, rate);
    assert!((q - y).abs() < 1e-9 * y, "q {q} vs yield {y}");
    // radial: direction of the trial stress kept
    assert!(st.s[0].abs() < 1e-9 && st.s[1].abs() < 1e-9 && st.s[4].abs() < 1e-9);
    // consistency: q_trial - 3 G d_eps = q
    let q_trial = 3f64.sqrt() * m.g * g * big_dt;
    assert!((q_trial - 3.0 * m.g * st.eps_pl - q).abs() < 1e-6 * q);
    // rate-independent check: sigma_y = sigma0 exactly
    let mut i0 = ice();
    i0.rate_factor_scale = 0.0;
    let m0 = Tippmann::new(&i0);
    let mut st = MatState::default();
    m0.update(i0.rho, &l, big_dt, &mut st);
    assert!((von_mises(&st.s) - i0.sigma0).abs() < 1e-6 * i0.sigma0);
    assert!((st.eps_pl - (q_trial - i0.sigma0) / (3.0 * m0.g)).abs() < 1e-12);
}

/// Tensile failure when -p >= p_max; afterwards compressive pressure only and
/// no deviatoric stress, for good.
#[test]
fn failure_switch_is_permanent() {
    let i = ice();
    let m = Tippmann::new(&i);
    let mut st = MatState {
        s: [1e5, -1e5, 0.0, 2e5, 0.0, 0.0],
        ..Default::default()
    };
    let l0 = [0.0; 9];
    // tension just below p_max: intact
    let x_ok = (-0.99 * i.p_max / m.k).exp();
    m.update(i.rho * x_ok, &l0, 1e-8, &mut st);
    assert!(!st.failed);
    assert!((st.p + 0.99 * i.p_max).abs() < 1e-6 * i.p_max);
    // tension at 1.01 p_max: fails, releases its elastic energy
    let x_bad = (-1.01 * i.p_max / m.k).exp();
    let e = m.update(i.rho * x_bad, &l0, 1e-8, &mut st);
    assert!(st.failed);
    assert!(e > 0.0);
    assert_eq!(st.s, [0.0; 6]);
    assert_eq!(st.p, 0.0);
    // compression afterwards: pressure only, no shear even under shear rate
    let l = [0.0, 1e3, 0.0, 1e3, 0.0, 0.0, 0.0, 0.0, 0.0];
    m.update(i.rho * 1.001, &l, 1e-6, &mut st);
    assert!(st.failed);
    assert!((st.p - m.k * 1.001f64.ln()).abs() < 1e-6 * st.p);
    assert_eq!(st.s, [0.0; 6]);
    // tension again: zero pressure (no tensile strength), still failed
    m.update(i.rho * 0.9, &l, 1e-6, &mut st);
    assert_eq!(st.p, 0.0);
    assert!(st.failed);
    // failure off: never fails
    let mut i2 = ice();
    i2.failure = false;
    let m2 = Tippmann::new(&i2);
    let mut st = MatState::default();
    m2.update(i.rho * 0.5, &l0, 1e-8, &mut st);
    assert!(!st.failed && st.p < -i.p_max);
}

#[test]
fn model_file_validation_names_the_field() {
    let good = materials::ice::DEFAULT_ICE_TOML;
    assert!(IceModel::from_toml(good).is_ok());
    let bad = good.replace("nu = 0.33", "nu = 0.6");
    let e = IceModel::from_toml(&bad).unwrap_err().to_string();
    assert!(e.contains("ice.nu") && e.contains("(-1, 0.5)"), "{e}");
    let bad = good.replace("rate_per_s = [0.028, 0.1,", "rate_per_s = [0.2, 0.1,");
    let e = IceModel::from_toml(&bad).unwrap_err().to_string();
    assert!(
        e.contains("ice.rate.rate_per_s") && e.contains("increasing"),
        "{e}"
    );
    let bad = good.replace("E = 9.38e9", "E = -1.0");
    let e = IceModel::from_toml(&bad).unwrap_err().to_string();
    assert!(e.contains("ice.E"), "{e}");
}
