//! The composite plate through the master (issue 12): a coarse 50 mm
//! hailstone at 70 m/s on a small clamped [0/90]s IM7/8552 plate, with
//! damage on, for 0.3 ms, with the point and the area contact footprint.
//!
//! - momentum: the impulse of the contact force equals the plate's momentum
//!   plus the impulse the supports exerted on it, within 2 %;
//! - energy: the balance of the coupled system (projectile energies + plate
//!   kinetic, strain, hourglass, damage dissipation - external work) holds
//!   within 2 % of the impact energy over the whole run.
//!
//! - the same with cohesive interfaces on a 2.5 mm mesh: they damage and
//!   open, and both balances hold.
//!
//! About 20 s per case on 2 cores (the cohesive case longer).

use hail_tests::{hail, num, run, scratch};

/// The small coupled case (80 mm [0/90]s plate, 5 mm stone, 0.3 ms) with
/// the given contact footprint: its summary and output directory, after
/// checking the momentum and energy balances (issue 12: contact impulse =
/// plate momentum + support reaction impulse within 2 %, energy within 2 %).
fn small_coupled_case(footprint: &str) -> (serde_json::Value, std::path::PathBuf) {
    coupled_case(footprint, &[], "")
}

/// The small coupled case with extra `--set`s, in a scratch folder named
/// with `tag`.
fn coupled_case(
    footprint: &str,
    extra: &[&str],
    tag: &str,
) -> (serde_json::Value, std::path::PathBuf) {
    let out = scratch(&format!("plate-coupled-{footprint}{tag}"));
    let fp = format!("contact.footprint=\"{footprint}\"");
    let mut sets = vec![
        "projectile.spacing_m=0.005",
        "target.plate.length_x_m=0.08",
        "target.plate.length_y_m=0.08",
        "target.plate.elements_x=16",
        "target.plate.elements_y=16",
        "target.plate.layup_deg=\"0,90,90,0\"",
        "run.end_time_s=3e-4",
        "output.figures=false",
        fp.as_str(),
    ];
    sets.extend_from_slice(extra);
    let s = run("models/scenarios/plate-reference.toml", &out, &sets);
    assert_eq!(s["status"], "completed", "{s}");
    let t = &s["target_outputs"];
    let impulse = num(&s, "impulse_contact_Ns");
    let p = num(t, "plate.momentum_Ns");
    let r = num(t, "plate.support_impulse_Ns");
    let e = num(&s, "energy_balance_error");
    println!(
        "{footprint} footprint: contact impulse {impulse:.5} N s, plate momentum {p:.5} + support \
         impulse {r:.5} = {:.5}; energy balance error {e:.2e}; damaged area {} m2, first damage \
         at {} s, largest nodal force {} N",
        p + r,
        t["plate.damaged_area_m2"],
        t["plate.first_damage_time_s"],
        t["plate.max_nodal_force_N"]
    );
    assert!(
        impulse > 0.1 * num(&s, "momentum_Ns"),
        "little impulse: {s}"
    );
    assert!(
        ((p + r) / impulse - 1.0).abs() < 0.02,
        "{impulse} vs {p} + {r}"
    );
    assert!(e < 0.02, "energy balance error {e}");
    (s, out)
}

#[test]
fn coupled_impulse_and_energy_balance() {
    let (s, out) = small_coupled_case("point");
    let t = &s["target_outputs"];

    // the plate's damage as VTK cells: 16 x 16 cells x 4 plies, values in
    // [0, 1]; the projected damaged area from its cells is the plate's
    // own plate.damaged_area_m2 (two independent read-outs)
    let vtr = std::fs::read_to_string(out.join("plate_damage.vtr")).expect("plate_damage.vtr");
    let start = vtr.find("Name=\"damage\" format=\"ascii\">").unwrap();
    let body = &vtr[start..];
    let body = &body[body.find('>').unwrap() + 1..body.find("</DataArray>").unwrap()];
    let d: Vec<f64> = body
        .split_whitespace()
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(d.len(), 16 * 16 * 4);
    assert!(d.iter().all(|&x| (0.0..=1.0).contains(&x)));
    let cell = 0.08 * 0.08 / 256.0;
    let projected = (0..256)
        .filter(|&c| (0..4).any(|k| d[k * 256 + c] > 0.0))
        .count() as f64
        * cell;
    let area = num(t, "plate.damaged_area_m2");
    assert!(
        (projected - area).abs() < 1e-3 * cell,
        "VTK {projected} vs {area}"
    );
    // first-damage site: a ply of the laminate and a Hashin mode
    if area > 0.0 {
        let ply = num(t, "plate.first_damage_ply");
        let mode = num(t, "plate.first_damage_mode");
        assert!(
            (0.0..4.0).contains(&ply) && (0.0..4.0).contains(&mode),
            "{ply} {mode}"
        );
    }
}

/// The same coupled case with the area-distributed contact load
/// (`contact.footprint = "area"`, docs/interface.md): each particle's
/// reaction is spread over its dx x dx footprint, and the nodal forces
/// still sum to minus the particle forces, so the impulse delivered to the
/// plate and the coupled energy balance hold as with the point load.
#[test]
fn coupled_balance_with_the_area_footprint() {
    small_coupled_case("area");
}

/// The same coupled case with cohesive interfaces (`target.plate.cohesive
/// = true`) on a 2.5 mm mesh, where the impact damages and opens them: the
/// impulse and energy balances hold with the interface dissipation booked
/// in the plate's damage energy.
#[test]
fn coupled_balance_with_cohesive_interfaces() {
    let (s, out) = coupled_case(
        "area",
        &[
            "target.plate.cohesive=true",
            "target.plate.elements_x=32",
            "target.plate.elements_y=32",
        ],
        "-cohesive",
    );
    let t = &s["target_outputs"];
    let onset = num(t, "plate.delamination_onset_area_m2");
    let opened = num(t, "plate.delaminated_area_m2");
    // the interface dissipation at the end, from energy.csv
    let csv = std::fs::read_to_string(out.join("energy.csv")).unwrap();
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let last: Vec<&str> = lines.last().unwrap().split(',').collect();
    let col = |name: &str| -> f64 {
        let i = head.iter().position(|h| *h == name).unwrap();
        last[i].parse().unwrap()
    };
    let e_ifc = num(t, "plate.interface_dissipation_J");
    let e_frac = num(t, "plate.interface_fracture_J");
    let e_dmg = col("plate.energy.damage_J");
    println!(
        "cohesive: onset area {onset} m2, opened {opened} m2, first interface damage at {} s, \
         first opening at {} s (interface {}); interface dissipation {e_ifc:.4e} J (fracture {e_frac:.4e} J) of damage {e_dmg:.4e} J",
        t["plate.first_interface_damage_time_s"],
        t["plate.first_delamination_time_s"],
        t["plate.first_opening_interface"],
    );
    assert!(onset > 0.0 && e_frac > 0.0, "the interfaces did not damage");
    assert!(opened > 0.0, "no interface opened");
    assert!(onset >= opened);
    // (the plies' booked damage energy, e_dmg - e_ifc, is negative here,
    // measured -4.0 J; suspected, not measured: the Hashin complement
    // booking of damaged plies whose stiffness switches with the sign of
    // the fibre or matrix stress while the detached plies flap;
    // docs/validation/plate.md)
}

/// A coupling step longer than the plate's `target.max_communication_step_s`
/// (a fifth of a ply element's through-thickness period, 0.113 us for
/// 0.5 mm plies, 0.057 us for 0.25 mm) is refused before the first step,
/// naming the field and what is allowed; the scenario's 0.1 us passes for
/// the 0.5 mm plies, and is refused for 0.25 mm plies (a 2 mm panel of
/// the same layup), which need 0.05 us.
#[test]
fn a_coupling_step_that_rings_the_plies_is_refused() {
    let common = [
        "--set",
        "projectile.spacing_m=0.005",
        "--set",
        "run.end_time_s=2e-6",
        "--set",
        "output.figures=false",
        "--quiet",
    ];
    let case = |tag: &str, extra: &[&str]| {
        let out = scratch(&format!("plate-step-{tag}"));
        let out_s = out.to_str().unwrap().to_string();
        let mut args = vec![
            "run",
            "models/scenarios/plate-reference.toml",
            "--out",
            out_s.as_str(),
        ];
        args.extend_from_slice(&common);
        args.extend_from_slice(extra);
        (hail(&args), out)
    };
    for (tag, extra, allowed) in [
        ("bar-step", &["--set", "coupling.step_s=2e-7"][..], 1.13e-7),
        (
            "thin-plies",
            &["--set", "target.plate.ply_thickness_m=0.25e-3"][..],
            5.66e-8,
        ),
    ] {
        let (o, out) = case(tag, extra);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{tag}: accepted: {err}");
        assert!(
            err.contains("coupling.step_s") && err.contains("target.max_communication_step_s"),
            "{tag}: {err}"
        );
        let named: f64 = err
            .split("allowed: a target step of at most ")
            .nth(1)
            .and_then(|s| s.split_whitespace().next())
            .and_then(|s| s.parse().ok())
            .unwrap_or_else(|| panic!("{tag}: no allowed step in {err}"));
        assert!(
            (named / allowed - 1.0).abs() < 0.01,
            "{tag}: {named} vs {allowed}"
        );
        assert!(
            !out.join("summary.json").exists(),
            "{tag}: a refused run wrote a summary"
        );
    }
    let (o, out) = case(
        "thin-plies-fine",
        &[
            "--set",
            "target.plate.ply_thickness_m=0.25e-3",
            "--set",
            "coupling.step_s=5e-8",
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let max = num(&s["target_outputs"], "target.max_communication_step_s");
    assert!((max / 5.66e-8 - 1.0).abs() < 0.01, "{max}");
}
