//! The longest communication step the plate publishes
//! (`target.max_communication_step_s`, docs/interface.md): a fifth of one
//! element layer's through-thickness period `T = pi t sqrt(rho / C33)`
//! (two lumped half masses on the layer's spring, `omega = 2 c / t`).
//! Checked against `C33` in closed form for a transversely isotropic ply
//! (fibre axis 1, isotropic 2-3 plane; Jones, *Mechanics of Composite
//! Materials*, eq. 2.64 inverted):
//! `C33 = E2 (1 - nu12 nu21) / ((1 + nu23) (1 - nu23 - 2 nu12 nu21))`,
//! `nu21 = nu12 E2 / E1`, `nu23 = E2 / (2 G23) - 1`; and the 0.57 us that
//! docs/validation/plate.md measured the ringing at for 0.5 mm plies.

mod common;

use plate_fmu::{Plate, PlateParams, PlyMaterial, STEPS_PER_THROUGH_THICKNESS_PERIOD};

fn c33_closed_form(m: &PlyMaterial) -> f64 {
    let nu21 = m.nu12 * m.E2_Pa / m.E1_Pa;
    let nu23 = m.E2_Pa / (2.0 * m.G23_Pa) - 1.0;
    m.E2_Pa * (1.0 - m.nu12 * nu21) / ((1.0 + nu23) * (1.0 - nu23 - 2.0 * m.nu12 * nu21))
}

fn plate(t_ply: f64, elements_per_ply: usize) -> Plate {
    Plate::new(PlateParams {
        ply_thickness_m: t_ply,
        elements_per_ply,
        damage: false,
        ..common::cross_ply_params(common::A, 4)
    })
    .unwrap()
}

#[test]
fn period_is_the_lumped_layer_mode_with_the_closed_form_c33() {
    let m = PlyMaterial::im7_8552();
    let c33 = c33_closed_form(&m);
    for (t_ply, epp) in [(0.5e-3, 1), (0.25e-3, 1), (0.5e-3, 2)] {
        let p = plate(t_ply, epp);
        let t = t_ply / epp as f64;
        let expected = std::f64::consts::PI * t * (m.rho_kgpm3 / c33).sqrt();
        let got = p.through_thickness_period();
        assert!(
            ((got - expected) / expected).abs() < 1e-12,
            "t_ply {t_ply}, {epp} layers per ply: period {got:e} s, closed form {expected:e} s"
        );
        let max = p.max_communication_step();
        assert!(
            ((max * STEPS_PER_THROUGH_THICKNESS_PERIOD - expected) / expected).abs() < 1e-12,
            "max step {max:e} s is not the period / {STEPS_PER_THROUGH_THICKNESS_PERIOD}"
        );
    }
    // the 0.5 mm IM7/8552 ply: 0.57 us (docs/validation/plate.md), so the
    // 0.1 us of plate-reference.toml passes and the 0.2 us bar step does not
    let p = plate(0.5e-3, 1);
    assert!((p.through_thickness_period() - 0.57e-6).abs() < 0.01e-6);
    assert!(p.max_communication_step() > 1e-7 && p.max_communication_step() < 2e-7);
}
