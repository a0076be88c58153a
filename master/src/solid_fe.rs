//! `hail solid-fe SCENARIO --out DIR`: the scenario's hailstone (diameter,
//! velocity, ice model with its `[ice]` overrides) as an updated-Lagrangian
//! explicit finite-element solid (the `fe` crate: one-point hexahedra on a
//! cube-sphere mesh, the same `materials::Tippmann` code and model file as
//! the SPH) on the rigid wall `z = 0`, until the end time or until an
//! element inverts. An independent solution of the continuum model for the
//! solid phase of the impact (issue 14); it runs in process, no FMU.
//!
//! Writes into DIR: `forces.csv` (`time_s,contact_force_N`, each row the
//! mean wall force over the output interval ending at `time_s`),
//! `failure.csv` (`time_s,failed_volume_fraction`), `energy.csv`,
//! `failure_map.csv` (per element: initial centroid radius / R and polar
//! angle from the impact axis, failure time), and `summary.json` (last).
//!
//! The scenario's `model.symmetry = "quarter"` runs the quarter stone
//! (`x, y >= 0`, mirror planes `x = 0` and `y = 0`: a quarter of the
//! elements, about a quarter of the cost); forces, impulse, mass and
//! energies are the whole stone's, `failure_map.csv` and the first failure
//! list the quarter's elements.

use crate::error::{Error, Result};
use crate::scenario::Scenario;
use fe::impact::{run_impact, ImpactConfig, ImpactRun, Symmetry, UlConfig};
use fe::ul::BulkViscosity;
use fe::FeError;
use materials::{IceModel, Tippmann};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;

/// Options of the FE solid that are not in the scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct SolidFeOptions {
    /// Core divisions of the cube-sphere mesh (even, 2..=200; about
    /// `4 n^3` elements).
    pub divisions: usize,
    /// End time (s).
    pub end_time_s: f64,
    /// Output interval (s).
    pub dt_out_s: f64,
    /// Hourglass coefficient.
    pub hourglass: f64,
    /// Hourglass coefficient of failed elements (`None`: `hourglass`, the
    /// default; docs/solid-phase.md section 13).
    pub hourglass_failed: Option<f64>,
    /// Coefficient `kappa_v` of the viscous hourglass form in failed
    /// elements (`None`: none, the default; docs/solid-phase.md section 14).
    pub hourglass_failed_viscous: Option<f64>,
    /// Bulk viscosity `b1, b2`.
    pub bulk_viscosity: (f64, f64),
}

impl Default for SolidFeOptions {
    fn default() -> Self {
        let u = UlConfig::default();
        SolidFeOptions {
            divisions: 16,
            end_time_s: 5e-5,
            dt_out_s: 1e-6,
            hourglass: u.hourglass,
            hourglass_failed: u.hourglass_failed,
            hourglass_failed_viscous: u.hourglass_failed_viscous,
            bulk_viscosity: (u.bulk_viscosity.linear, u.bulk_viscosity.quadratic),
        }
    }
}

/// `summary.json` of a solid-fe run.
#[allow(non_snake_case)]
#[derive(Debug, Clone, Serialize)]
pub struct SolidFeSummary {
    /// `completed` (end time reached) or `ended-by-distortion`.
    pub status: String,
    /// Time reached (s).
    pub time_reached_s: f64,
    /// Why the run ended before the end time, if it did.
    pub ended_early: Option<String>,
    pub diameter_m: f64,
    pub impact_velocity_mps: f64,
    pub mass_kg: f64,
    pub divisions: usize,
    /// `"none"` (the whole ball) or `"quarter"` (the scenario's
    /// `model.symmetry`).
    pub symmetry: String,
    /// Elements and nodes modelled (a quarter of the ball's with
    /// `symmetry = "quarter"`).
    pub elements: usize,
    pub nodes: usize,
    pub steps: u64,
    pub initial_dt_s: f64,
    pub impulse_Ns: f64,
    /// impulse / (m v) up to the time reached.
    pub impulse_ratio: f64,
    /// Peak of the 10 us moving mean of the wall force, and its centre.
    pub peak_force_10us_N: Option<f64>,
    pub time_of_peak_10us_s: Option<f64>,
    /// Failed volume fraction at the end.
    pub failed_volume_fraction: f64,
    /// Failed fraction and 10 us mean force at 10, 20, ... us.
    pub solid_phase: Vec<SolidPhasePoint>,
    /// When and where the first elements failed.
    pub first_failure: Option<FirstFailureSummary>,
    /// Worst |energy balance error| over the samples.
    pub energy_balance_error: f64,
    pub hourglass_energy_fraction: f64,
    pub ice: IceModel,
    pub solver: UlConfig,
    pub wall_time_s: f64,
}

/// One row of [`SolidFeSummary::solid_phase`].
#[allow(non_snake_case)]
#[derive(Debug, Clone, Serialize)]
pub struct SolidPhasePoint {
    pub time_s: f64,
    pub failed_volume_fraction: f64,
    /// Mean wall force over the 10 us ending at `time_s` (N).
    pub mean_force_10us_N: Option<f64>,
}

/// First failure, for the summary.
#[derive(Debug, Clone, Serialize)]
pub struct FirstFailureSummary {
    pub time_s: f64,
    pub elements: usize,
    /// Of the first failed elements: r / R and polar angle from the impact
    /// axis (0 = contact pole), and the centroid height above the wall.
    pub r_over_radius: Vec<f64>,
    pub polar_deg: Vec<f64>,
    pub height_m: Vec<f64>,
    /// Centroids of the first failed elements (m; the stone's axis is x = y = 0).
    pub centroid_m: Vec<[f64; 3]>,
}

/// The `hail solid-fe` flag that sets a field of `fe::impact::UlConfig`
/// (the fe crate's range check names the field; the error names the flag
/// as the user typed it).
fn flag_of(field: &str) -> Option<&'static str> {
    match field {
        "hourglass" => Some("--hourglass"),
        "hourglass_failed" => Some("--hourglass-failed"),
        "hourglass_failed_viscous" => Some("--hourglass-failed-viscous"),
        f if f.starts_with("bulk_viscosity.") => Some("--bulk-viscosity"),
        _ => None,
    }
}

fn fe_error(e: FeError) -> Error {
    match e {
        FeError::OutOfRange { .. } | FeError::Mesh(_) | FeError::Input(_) => Error::Scenario {
            origin: "hail solid-fe".into(),
            field: match &e {
                FeError::OutOfRange { name, .. } => flag_of(name).unwrap_or("(fe)"),
                _ => "(fe)",
            }
            .into(),
            message: e.to_string(),
        },
        e => Error::RunFailed {
            time_s: match &e {
                FeError::Unstable { time, .. } => *time,
                _ => 0.0,
            },
            unit: "fe solid".into(),
            message: e.to_string(),
        },
    }
}

/// The scenario's ice model as the materials crate reads it.
pub fn ice_model(sc: &Scenario) -> Result<IceModel> {
    let text = toml::to_string(&sc.ice_model).map_err(|e| Error::Scenario {
        origin: "ice".into(),
        field: "ice.model".into(),
        message: e.to_string(),
    })?;
    IceModel::from_toml(&text).map_err(|e| Error::Scenario {
        origin: sc
            .ice_model_path
            .as_ref()
            .map(|p| p.display().to_string())
            .unwrap_or_else(|| "ice".into()),
        field: "ice".into(),
        message: e.to_string(),
    })
}

/// The configuration of the FE run of `sc`.
pub fn impact_config(sc: &Scenario, opt: &SolidFeOptions) -> ImpactConfig {
    // the scenario validates model.symmetry ("none" | "quarter", quarter
    // only for a normal impact)
    let symmetry = if sc.file.model.symmetry == "quarter" {
        Symmetry::Quarter
    } else {
        Symmetry::Full
    };
    ImpactConfig {
        symmetry,
        diameter: sc.file.projectile.diameter_m,
        velocity: sc.file.projectile.velocity_mps,
        divisions: opt.divisions,
        t_end: opt.end_time_s,
        dt_out: opt.dt_out_s,
        solver: UlConfig {
            hourglass: opt.hourglass,
            hourglass_failed: opt.hourglass_failed,
            hourglass_failed_viscous: opt.hourglass_failed_viscous,
            bulk_viscosity: BulkViscosity {
                linear: opt.bulk_viscosity.0,
                quadratic: opt.bulk_viscosity.1,
            },
            ..UlConfig::default()
        },
    }
}

/// Run and write the outputs.
pub fn run_solid_fe(sc: &Scenario, opt: &SolidFeOptions, out: &Path) -> Result<SolidFeSummary> {
    let angle = sc.file.projectile.impact_angle_deg;
    if angle != 0.0 {
        return Err(Error::Scenario {
            origin: sc
                .path
                .as_ref()
                .map(|p| p.display().to_string())
                .unwrap_or_else(|| "scenario".into()),
            field: "projectile.impact_angle_deg".into(),
            message: format!(
                "{angle} deg: the solid-FE hailstone (hail solid-fe) strikes the wall normally; allowed: 0"
            ),
        });
    }
    let ice = ice_model(sc)?;
    let cfg = impact_config(sc, opt);
    let start = std::time::Instant::now();
    let run = run_impact(&cfg, Tippmann::new(&ice)).map_err(fe_error)?;
    let wall = start.elapsed().as_secs_f64();
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    write_outputs(&run, out)?;
    let s = summarize(&run, &ice, wall);
    let tmp = out.join("summary.json.tmp");
    let path = out.join("summary.json");
    let text = serde_json::to_string_pretty(&s).map_err(|e| Error::Package(e.to_string()))?;
    std::fs::write(&tmp, text).map_err(|e| Error::io(&tmp, e))?;
    std::fs::rename(&tmp, &path).map_err(|e| Error::io(&path, e))?;
    Ok(s)
}

fn write(path: &Path, text: &str) -> Result<()> {
    std::fs::write(path, text).map_err(|e| Error::io(path, e))
}

fn write_outputs(run: &ImpactRun, out: &Path) -> Result<()> {
    let mut f = String::from("time_s,contact_force_N\n");
    let mut fail = String::from("time_s,failed_volume_fraction\n");
    let mut en = String::from(
        "time_s,kinetic_J,elastic_J,dissipated_J,hourglass_J,viscous_J,contact_J,total_J,balance_error\n",
    );
    for s in &run.samples {
        let _ = writeln!(f, "{:.9e},{:.9e}", s.time, s.force);
        let _ = writeln!(fail, "{:.9e},{:.6}", s.time, s.failed_fraction);
        let e = s.energies;
        let _ = writeln!(
            en,
            "{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.3e}",
            s.time,
            e.kinetic,
            e.elastic,
            e.dissipated,
            e.hourglass,
            e.viscous,
            e.contact,
            e.total(),
            e.balance_error()
        );
    }
    let r = 0.5 * run.config.diameter;
    let mut map = String::from("r0_over_R,polar0_deg,volume0_m3,failed_at_s\n");
    for e in &run.element_map {
        let c = e.centroid0;
        let d = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
        let th = if d > 0.0 {
            (-c[2] / d).clamp(-1.0, 1.0).acos().to_degrees()
        } else {
            0.0
        };
        let _ = writeln!(
            map,
            "{:.5},{:.3},{:.6e},{}",
            d / r,
            th,
            e.volume0,
            e.failed_at.map(|t| format!("{t:.6e}")).unwrap_or_default()
        );
    }
    write(&out.join("forces.csv"), &f)?;
    write(&out.join("failure.csv"), &fail)?;
    write(&out.join("energy.csv"), &en)?;
    write(&out.join("failure_map.csv"), &map)
}

/// Mean of the interval forces over the `w` intervals ending at sample `k`.
fn window_mean(run: &ImpactRun, k: usize, w: usize) -> Option<f64> {
    (k + 1 >= w).then(|| {
        run.samples[k + 1 - w..=k]
            .iter()
            .map(|s| s.force)
            .sum::<f64>()
            / w as f64
    })
}

fn summarize(run: &ImpactRun, ice: &IceModel, wall: f64) -> SolidFeSummary {
    let c = &run.config;
    let t_reached = run.samples.last().map(|s| s.time).unwrap_or(0.0);
    let w = (1e-5 / c.dt_out).round().max(1.0) as usize;
    let mut peak: Option<(f64, f64)> = None;
    for k in 0..run.samples.len() {
        if let Some(m) = window_mean(run, k, w) {
            if peak.is_none_or(|p| m > p.0) {
                peak = Some((m, run.samples[k].time - 0.5 * w as f64 * c.dt_out));
            }
        }
    }
    let mut solid_phase = Vec::new();
    let mut tk = 1e-5;
    while tk <= t_reached * (1.0 + 1e-9) {
        if let Some(k) = run
            .samples
            .iter()
            .position(|s| (s.time - tk).abs() < 0.5 * c.dt_out)
        {
            solid_phase.push(SolidPhasePoint {
                time_s: tk,
                failed_volume_fraction: run.samples[k].failed_fraction,
                mean_force_10us_N: window_mean(run, k, w),
            });
        }
        tk += 1e-5;
    }
    let worst = run
        .samples
        .iter()
        .map(|s| s.energies.balance_error().abs())
        .fold(0.0, f64::max);
    let hg = run
        .samples
        .last()
        .map(|s| s.energies.hourglass / s.energies.initial)
        .unwrap_or(0.0);
    SolidFeSummary {
        status: if run.ended_early.is_some() {
            "ended-by-distortion".into()
        } else {
            "completed".into()
        },
        time_reached_s: t_reached,
        ended_early: run
            .ended_early
            .as_ref()
            .map(|(t, why)| format!("{why} at t = {t:.4e} s")),
        diameter_m: c.diameter,
        impact_velocity_mps: c.velocity,
        mass_kg: run.mass,
        divisions: c.divisions,
        symmetry: match c.symmetry {
            Symmetry::Full => "none".into(),
            Symmetry::Quarter => "quarter".into(),
        },
        elements: run.elements,
        nodes: run.nodes,
        steps: run.steps,
        initial_dt_s: run.dt0,
        impulse_Ns: run.wall_impulse,
        impulse_ratio: run.wall_impulse / (run.mass * c.velocity),
        peak_force_10us_N: peak.map(|p| p.0),
        time_of_peak_10us_s: peak.map(|p| p.1),
        failed_volume_fraction: run.samples.last().map(|s| s.failed_fraction).unwrap_or(0.0),
        solid_phase,
        first_failure: run.first_failure.as_ref().map(|ff| FirstFailureSummary {
            time_s: ff.time,
            elements: ff.points.len(),
            r_over_radius: ff.points.iter().map(|p| p.r_over_radius).collect(),
            polar_deg: ff.points.iter().map(|p| p.polar_deg).collect(),
            height_m: ff.points.iter().map(|p| p.centroid[2]).collect(),
            centroid_m: ff.points.iter().map(|p| p.centroid).collect(),
        }),
        energy_balance_error: worst,
        hourglass_energy_fraction: hg,
        ice: ice.clone(),
        solver: c.solver,
        wall_time_s: wall,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The scenario's fields reach the FE run (diameter, velocity, an
    /// `[ice]` override), every output is written, and bad options are
    /// input errors naming the field.
    #[test]
    fn solid_fe_runs_a_scenario_and_writes_its_outputs() {
        let sc = Scenario::from_text(
            "[projectile]\ndiameter_m = 0.04\nvelocity_mps = 50.0\n[ice]\np_max_Pa = 1.0e6\n",
            None,
            &[],
        )
        .unwrap();
        let dir = std::env::temp_dir().join(format!("hail-solid-fe-{}", std::process::id()));
        let opt = SolidFeOptions {
            divisions: 4,
            end_time_s: 3e-6,
            ..SolidFeOptions::default()
        };
        let s = run_solid_fe(&sc, &opt, &dir).unwrap();
        assert_eq!(s.status, "completed");
        assert_eq!(s.diameter_m, 0.04);
        assert_eq!(s.impact_velocity_mps, 50.0);
        assert_eq!(s.ice.p_max, 1.0e6);
        assert_eq!(s.elements, 4 * 4 * 4 + 6 * 4 * 4 * 2);
        for f in [
            "forces.csv",
            "failure.csv",
            "energy.csv",
            "failure_map.csv",
            "summary.json",
        ] {
            let text = std::fs::read_to_string(dir.join(f)).unwrap();
            assert!(text.lines().count() > 1, "{f} is empty");
        }
        let forces = std::fs::read_to_string(dir.join("forces.csv")).unwrap();
        assert_eq!(forces.lines().count(), 1 + 3);
        let bad = SolidFeOptions {
            divisions: 5,
            ..opt.clone()
        };
        let e = run_solid_fe(&sc, &bad, &dir).unwrap_err();
        assert_eq!(e.kind(), crate::ErrorKind::Input, "{e}");
        assert!(e.to_string().contains("divisions"), "{e}");
        for (bad, flag) in [
            (
                SolidFeOptions {
                    hourglass_failed_viscous: Some(-1.0),
                    ..opt.clone()
                },
                "--hourglass-failed-viscous",
            ),
            (
                SolidFeOptions {
                    hourglass_failed_viscous: Some(f64::NAN),
                    ..opt.clone()
                },
                "--hourglass-failed-viscous",
            ),
            (
                SolidFeOptions {
                    hourglass_failed: Some(2.0),
                    ..opt.clone()
                },
                "--hourglass-failed",
            ),
        ] {
            let e = run_solid_fe(&sc, &bad, &dir).unwrap_err();
            assert_eq!(e.kind(), crate::ErrorKind::Input, "{e}");
            assert!(e.to_string().contains(flag), "{e}");
        }
        std::fs::remove_dir_all(&dir).ok();
    }

    /// `model.symmetry = "quarter"` reaches the FE solid: a quarter of the
    /// elements, whole-stone totals equal to the full ball's (to round-off:
    /// fe/tests/tippmann_ball.rs), and an oblique quarter is refused naming
    /// the field.
    #[test]
    fn solid_fe_honours_the_scenarios_quarter_symmetry() {
        let opt = SolidFeOptions {
            divisions: 6,
            end_time_s: 3e-6,
            ..SolidFeOptions::default()
        };
        let mut s = Vec::new();
        for (k, sym) in ["none", "quarter"].iter().enumerate() {
            let o = [crate::scenario::Override::parse(&format!("model.symmetry={sym}")).unwrap()];
            let sc = Scenario::from_text("", None, &o).unwrap();
            let dir =
                std::env::temp_dir().join(format!("hail-solid-fe-s{k}-{}", std::process::id()));
            s.push(run_solid_fe(&sc, &opt, &dir).unwrap());
            std::fs::remove_dir_all(&dir).ok();
        }
        assert_eq!(s[0].symmetry, "none");
        assert_eq!(s[1].symmetry, "quarter");
        assert_eq!(4 * s[1].elements, s[0].elements);
        assert!((s[1].mass_kg / s[0].mass_kg - 1.0).abs() < 1e-12);
        assert!((s[1].impulse_Ns / s[0].impulse_Ns - 1.0).abs() < 1e-9);
        assert!((s[1].failed_volume_fraction - s[0].failed_volume_fraction).abs() < 1e-12);
        let o: Vec<_> = ["model.symmetry=quarter", "projectile.impact_angle_deg=30"]
            .iter()
            .map(|s| crate::scenario::Override::parse(s).unwrap())
            .collect();
        let e = Scenario::from_text("", None, &o).unwrap_err().to_string();
        assert!(e.contains("model.symmetry"), "{e}");
    }

    /// The scenario's variant of the ice model reaches the FE solid (the
    /// same `materials::Tippmann` the SPH runs): with `crack-time` no
    /// element can fail before `t_c = (K_IC / p_max)^2 / (pi v_c)` = 13.5 us
    /// of tension, while the reference fails elements within 1 us (the
    /// ring outside the contact, docs/solid-phase-fe.md).
    #[test]
    fn solid_fe_runs_the_scenarios_ice_variant() {
        let opt = SolidFeOptions {
            divisions: 8,
            end_time_s: 4e-6,
            ..SolidFeOptions::default()
        };
        let mut fractions = Vec::new();
        for (k, extra) in [
            "",
            "failure_model = \"crack-time\"\nfailed_phase = \"drucker-prager\"\n",
        ]
        .iter()
        .enumerate()
        {
            let sc = Scenario::from_text(&format!("[ice]\n{extra}"), None, &[]).unwrap();
            let dir =
                std::env::temp_dir().join(format!("hail-solid-fe-v{k}-{}", std::process::id()));
            let s = run_solid_fe(&sc, &opt, &dir).unwrap();
            std::fs::remove_dir_all(&dir).ok();
            if k == 1 {
                assert_eq!(s.ice.failure_model, materials::FailureModel::CrackTime);
                assert_eq!(s.ice.failed_phase, materials::FailedPhase::DruckerPrager);
            }
            fractions.push(s.failed_volume_fraction);
        }
        assert!(fractions[0] > 0.0, "reference: elements fail by 4 us");
        assert_eq!(fractions[1], 0.0, "crack-time: none before 13.5 us");
    }
}
