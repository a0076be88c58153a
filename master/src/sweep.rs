//! `hail sweep SCENARIO --vary key=v1,v2 [--vary ...] --out DIR`: the
//! cartesian product of the varied values, each point a full `hail run`.
//!
//! ```text
//! --vary a=1,2 --vary b=x,y ──> (a=1,b=x) (a=1,b=y) (a=2,b=x) (a=2,b=y)   (first key slowest)
//!      ──> DIR/plan.json (plan::write_plan: every case's scenario and --set, FMUs built once)
//!      ──> each case: DIR/<k>-<a=..,b=..>/ by plan::run_case (jobs at a time, or
//!          elsewhere: `hail sweep --run-case DIR K`, hail-dask)
//!      ──> plan::collect:
//! DIR/sweep.csv            one row per point: varied values, status, summary fields
//! DIR/<quantity>_vs_<key>.png   peak contact force, time of peak, impulse against
//!                          each numeric key (one series per value of the other keys)
//! ```
//!
//! A point that fails (input error, failed run, panic) gets `status`
//! `failed` and its error in the row; the others still run. A point not
//! run, killed or unreadable gets its state (`not-run`, `incomplete`,
//! `corrupt`) and why.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::fmu::FmiVersion;
use crate::plan::{self, Finished, LocalOptions, PlanKind, PlannedPoint, Written};
use crate::plot::{self, Series};
use crate::run::Summary;
use crate::scenario::Override;

/// One `--vary key=v1,v2,...`.
#[derive(Debug, Clone, PartialEq)]
pub struct Vary {
    pub key: String,
    /// The values as written (TOML, like `--set`).
    pub values: Vec<String>,
}

impl Vary {
    /// Parse `key=v1,v2,...`.
    pub fn parse(s: &str) -> Result<Vary> {
        let err = |m: &str| Error::Scenario {
            origin: format!("--vary {s}"),
            field: s.split('=').next().unwrap_or(s).trim().to_string(),
            message: m.to_string(),
        };
        let (key, vals) = s.split_once('=').ok_or_else(|| {
            err("expected --vary key=v1,v2,..., e.g. --vary projectile.velocity_mps=40,70,100")
        })?;
        let key = key.trim();
        if key.is_empty() || key.split('.').any(str::is_empty) {
            return Err(err("empty key"));
        }
        let values: Vec<String> = vals.split(',').map(|v| v.trim().to_string()).collect();
        if values.iter().any(String::is_empty) {
            return Err(err("empty value in the list"));
        }
        Ok(Vary {
            key: key.to_string(),
            values,
        })
    }
}

/// The cartesian product of the varied values, first key slowest. A key
/// given twice is an error.
pub fn combinations(varies: &[Vary]) -> Result<Vec<Vec<(String, String)>>> {
    for (i, v) in varies.iter().enumerate() {
        if varies[..i].iter().any(|w| w.key == v.key) {
            return Err(Error::Scenario {
                origin: format!("--vary {}", v.key),
                field: v.key.clone(),
                message: "varied twice".into(),
            });
        }
    }
    let mut out: Vec<Vec<(String, String)>> = vec![Vec::new()];
    for v in varies {
        out = out
            .into_iter()
            .flat_map(|c| {
                v.values.iter().map(move |x| {
                    let mut c = c.clone();
                    c.push((v.key.clone(), x.clone()));
                    c
                })
            })
            .collect();
    }
    Ok(out)
}

/// Directory name of point `k`: `03-a=1,b=x` (characters outside
/// `[A-Za-z0-9._=,+-]` become `_`).
pub fn point_dir_name(k: usize, combo: &[(String, String)], width: usize) -> String {
    let body: String = combo
        .iter()
        .map(|(a, b)| format!("{a}={b}"))
        .collect::<Vec<_>>()
        .join(",");
    let body: String = body
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "._=,+-".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect();
    format!("{k:0width$}-{body}")
}

/// One run of a batch.
#[derive(Debug, Clone)]
pub struct Point {
    pub name: String,
    pub dir: PathBuf,
    /// The overrides that make this point (on top of the common ones).
    pub values: Vec<(String, String)>,
}

/// The result of one point.
#[derive(Debug, Clone)]
pub struct Outcome {
    pub point: Point,
    /// "completed" or "failed".
    pub status: String,
    /// The run's summary (None when the input was rejected or it panicked).
    pub summary: Option<Summary>,
    pub error: Option<String>,
}

/// Options of a batch run on this machine.
#[derive(Debug, Clone)]
pub struct BatchOptions {
    /// Points run at the same time.
    pub jobs: usize,
    /// Worker threads of each point's units (None: cores / jobs when
    /// jobs > 1, else the scenario's own setting).
    pub threads: Option<usize>,
    pub fmi_version: FmiVersion,
}

/// The summary fields of a sweep row, in order.
pub const ROW_FIELDS: &[&str] = &[
    "peak_contact_force_50us_N",
    "time_of_peak_50us_s",
    "peak_gauge_force_50us_N",
    "peak_contact_force_N",
    "time_of_peak_s",
    "peak_gauge_force_N",
    "time_of_peak_gauge_s",
    "impulse_contact_Ns",
    "impulse_ratio",
    "mass_flow_peak_N",
    "energy_balance_error",
    "projectile_mass_kg",
    "particles",
    "elements",
    "steps",
    "time_reached_s",
    "wall_time_s",
];

/// A summary field as text (empty when absent).
pub fn field_text(s: Option<&Summary>, name: &str) -> String {
    let Some(s) = s else {
        return String::new();
    };
    let v = serde_json::to_value(s).unwrap_or_default();
    match v.get(name) {
        Some(serde_json::Value::Number(n)) => match (n.as_u64(), n.as_i64(), n.as_f64()) {
            (Some(u), _, _) => u.to_string(),
            (_, Some(i), _) => i.to_string(),
            (_, _, Some(x)) => number_text(x),
            _ => n.to_string(),
        },
        Some(serde_json::Value::String(t)) => t.clone(),
        Some(serde_json::Value::Bool(b)) => b.to_string(),
        _ => String::new(),
    }
}

/// A number for a table: plain decimals for moderate magnitudes, else
/// scientific notation.
pub fn number_text(x: f64) -> String {
    if x == 0.0 || (1e-3..1e7).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// A summary field as a number (NaN when absent).
pub fn field_value(s: Option<&Summary>, name: &str) -> f64 {
    field_text(s, name).parse().unwrap_or(f64::NAN)
}

/// Quote a CSV field when needed.
pub fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\"").replace('\n', " "))
    } else {
        s.to_string()
    }
}

/// Write `sweep.csv`: `point,dir,<keys>,status,<ROW_FIELDS>,error`.
pub fn write_table(path: &Path, keys: &[String], rows: &[Outcome]) -> Result<()> {
    let mut t = String::from("point,dir");
    for k in keys {
        t.push(',');
        t.push_str(&csv_field(k));
    }
    t.push_str(",status");
    for f in ROW_FIELDS {
        t.push(',');
        t.push_str(f);
    }
    t.push_str(",error\n");
    for (i, o) in rows.iter().enumerate() {
        t.push_str(&format!("{i},{}", csv_field(&o.point.name)));
        for k in keys {
            let v = o
                .point
                .values
                .iter()
                .find(|(a, _)| a == k)
                .map(|(_, b)| b.as_str())
                .unwrap_or("");
            t.push(',');
            t.push_str(&csv_field(v));
        }
        t.push(',');
        t.push_str(&o.status);
        for f in ROW_FIELDS {
            t.push(',');
            t.push_str(&field_text(o.summary.as_ref(), f));
        }
        t.push(',');
        t.push_str(&csv_field(o.error.as_deref().unwrap_or("")));
        t.push('\n');
    }
    std::fs::write(path, t).map_err(|e| Error::io(path, e))
}

/// File-name form of a key: `projectile.velocity_mps` → `projectile_velocity_mps`.
pub fn key_file_name(key: &str) -> String {
    key.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// The quantities plotted against each key: (summary field, file stem,
/// axis label, scale).
pub const TREND_QUANTITIES: &[(&str, &str, &str, f64)] = &[
    (
        "peak_contact_force_50us_N",
        "peak_force",
        "peak contact force, 50 us average (kN)",
        1e-3,
    ),
    (
        "time_of_peak_50us_s",
        "time_of_peak",
        "time of peak, 50 us average (us)",
        1e6,
    ),
    (
        "impulse_contact_Ns",
        "impulse",
        "impulse of the contact force (N s)",
        1.0,
    ),
];

/// Trend plots of the completed points: for each numeric key and each
/// quantity, `DIR/<stem>_vs_<key>.png`, one series per combination of the
/// other keys' values. Returns the files written and the keys skipped
/// (with why).
pub fn trend_plots(
    dir: &Path,
    keys: &[String],
    rows: &[Outcome],
) -> Result<(Vec<PathBuf>, Vec<String>)> {
    let mut written = Vec::new();
    let mut skipped = Vec::new();
    let value_of = |o: &Outcome, k: &str| -> Option<String> {
        o.point
            .values
            .iter()
            .find(|(a, _)| a == k)
            .map(|(_, b)| b.clone())
    };
    for key in keys {
        let numeric = rows
            .iter()
            .all(|o| value_of(o, key).is_some_and(|v| v.parse::<f64>().is_ok()));
        if !numeric {
            skipped.push(format!("{key}: values are not numbers, no plot"));
            continue;
        }
        let others: Vec<&String> = keys.iter().filter(|k| *k != key).collect();
        // Groups: the other keys' values.
        let mut groups: Vec<(String, Vec<&Outcome>)> = Vec::new();
        for o in rows.iter().filter(|o| o.status == "completed") {
            let label = others
                .iter()
                .map(|k| format!("{k}={}", value_of(o, k).unwrap_or_default()))
                .collect::<Vec<_>>()
                .join(", ");
            match groups.iter_mut().find(|g| g.0 == label) {
                Some(g) => g.1.push(o),
                None => groups.push((label, vec![o])),
            }
        }
        if groups.is_empty() {
            skipped.push(format!("{key}: no completed point, no plot"));
            continue;
        }
        for &(field, stem, label, scale) in TREND_QUANTITIES {
            let series: Vec<Series> = groups
                .iter()
                .map(|(g, os)| {
                    let mut pts: Vec<(f64, f64)> = os
                        .iter()
                        .map(|o| {
                            (
                                value_of(o, key)
                                    .and_then(|v| v.parse().ok())
                                    .unwrap_or(f64::NAN),
                                field_value(o.summary.as_ref(), field) * scale,
                            )
                        })
                        .collect();
                    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                    let name = if g.is_empty() {
                        "sweep".to_string()
                    } else {
                        g.clone()
                    };
                    Series::new(
                        name,
                        pts.iter().map(|p| p.0).collect(),
                        pts.iter().map(|p| p.1).collect(),
                    )
                    .with_markers()
                })
                .collect();
            let path = dir.join(format!("{stem}_vs_{}.png", key_file_name(key)));
            plot::line_chart(
                &path,
                &format!("{label} against {key}"),
                key,
                label,
                &series,
            )?;
            written.push(path);
        }
    }
    Ok((written, skipped))
}

/// Write `dir/sweep.csv` and the trend plots of `rows`: the table, the
/// plots, notes (plots skipped or failed).
pub fn write_outputs(
    dir: &Path,
    keys: &[String],
    rows: &[Outcome],
) -> Result<(PathBuf, Vec<PathBuf>, Vec<String>)> {
    let table = dir.join("sweep.csv");
    write_table(&table, keys, rows)?;
    let (plots, notes) = match trend_plots(dir, keys, rows) {
        Ok(x) => x,
        Err(e) => (Vec::new(), vec![format!("plots: {e}")]),
    };
    Ok((table, plots, notes))
}

/// The points of a sweep: every combination, named `<k>-<values>`.
pub fn planned_points(varies: &[Vary]) -> Result<Vec<PlannedPoint>> {
    if varies.is_empty() {
        return Err(Error::Scenario {
            origin: "hail sweep".into(),
            field: "--vary".into(),
            message: "nothing to vary: give at least one --vary key=v1,v2".into(),
        });
    }
    let combos = combinations(varies)?;
    let width = (combos.len().saturating_sub(1)).to_string().len().max(2);
    Ok(combos
        .into_iter()
        .enumerate()
        .map(|(k, c)| PlannedPoint {
            name: point_dir_name(k, &c, width),
            values: c,
        })
        .collect())
}

/// Write the plan of a sweep into `out` (`out/plan.json`, FMUs in
/// `out/fmus/`); nothing is run. Every point's scenario is checked first.
pub fn plan_sweep(
    scenario: &Path,
    common: &[Override],
    varies: &[Vary],
    fmi_version: FmiVersion,
    out: &Path,
) -> Result<Written> {
    let points = planned_points(varies)?;
    let keys: Vec<String> = varies.iter().map(|v| v.key.clone()).collect();
    plan::write_plan(
        PlanKind::Sweep,
        scenario,
        common,
        &keys,
        Vec::new(),
        &points,
        fmi_version,
        out,
    )
}

/// What [`sweep`] did.
#[derive(Debug, Clone)]
pub struct SweepReport {
    pub rows: Vec<Outcome>,
    pub table: PathBuf,
    pub plots: Vec<PathBuf>,
    /// Notes (plots skipped, plot errors, points not completed).
    pub notes: Vec<String>,
    /// Points not completed.
    pub failed: usize,
    /// Points that had completed before (an identical plan in `out`) and were not run again.
    pub already_completed: usize,
}

/// Run a sweep: the plan ([`plan_sweep`]), every point not yet completed
/// on this machine ([`plan::run_local`]), then `out/sweep.csv` and the
/// trend plots ([`plan::collect`]).
pub fn sweep(
    scenario: &Path,
    common: &[Override],
    varies: &[Vary],
    out: &Path,
    opts: &BatchOptions,
    done: &(dyn Fn(&Finished) + Sync),
) -> Result<SweepReport> {
    let w = plan_sweep(scenario, common, varies, opts.fmi_version, out)?;
    plan::run_local(
        out,
        &LocalOptions {
            jobs: opts.jobs,
            threads: opts.threads,
        },
        done,
    )?;
    let c = plan::collect(out)?;
    Ok(SweepReport {
        failed: c.missing.len(),
        rows: c.rows,
        table: c.table,
        plots: c.plots,
        notes: c.notes,
        already_completed: w.completed,
    })
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    #[test]
    fn parses_vary_and_builds_the_product() {
        let a = Vary::parse("projectile.velocity_mps=40, 70,100").unwrap();
        assert_eq!(a.key, "projectile.velocity_mps");
        assert_eq!(a.values, vec!["40", "70", "100"]);
        let b = Vary::parse("projectile.kernel=cubic,quintic").unwrap();
        let c = combinations(&[a.clone(), b]).unwrap();
        assert_eq!(c.len(), 6);
        assert_eq!(
            c[1],
            vec![
                ("projectile.velocity_mps".to_string(), "40".to_string()),
                ("projectile.kernel".to_string(), "quintic".to_string())
            ]
        );
        assert_eq!(c[5][0].1, "100");
        assert_eq!(
            point_dir_name(3, &c[1], 2),
            "03-projectile.velocity_mps=40,projectile.kernel=quintic"
        );
        assert_eq!(
            point_dir_name(0, &[("a".into(), "\"x y\"".into())], 2),
            "00-a=_x_y_"
        );
        assert!(Vary::parse("novalues").is_err());
        assert!(Vary::parse("a=1,,2").is_err());
        assert!(Vary::parse("=1").is_err());
        assert!(combinations(&[a.clone(), a]).is_err());
        assert_eq!(
            combinations(&[]).unwrap(),
            vec![Vec::<(String, String)>::new()]
        );
    }

    #[test]
    fn table_and_plots_of_synthetic_outcomes() {
        let dir = std::env::temp_dir().join(format!("hail-sweep-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let keys = vec![
            "projectile.velocity_mps".to_string(),
            "projectile.diameter_m".to_string(),
        ];
        let mut rows = Vec::new();
        for (k, (v, d)) in [(40.0, 0.04), (70.0, 0.04), (40.0, 0.05), (70.0, 0.05)]
            .into_iter()
            .enumerate()
        {
            let s: Summary = serde_json::from_value(synthetic_summary(v * d * 1000.0)).unwrap();
            rows.push(Outcome {
                point: Point {
                    name: format!("{k:02}"),
                    dir: dir.join(format!("{k:02}")),
                    values: vec![
                        (keys[0].clone(), v.to_string()),
                        (keys[1].clone(), d.to_string()),
                    ],
                },
                status: if k == 3 {
                    "failed".into()
                } else {
                    "completed".into()
                },
                summary: Some(s),
                error: (k == 3)
                    .then(|| "run failed at t = 1e-5 s in projectile: boom, \"x\"".into()),
            });
        }
        let table = dir.join("sweep.csv");
        write_table(&table, &keys, &rows).unwrap();
        let text = std::fs::read_to_string(&table).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 5);
        assert!(lines[0].starts_with(
            "point,dir,projectile.velocity_mps,projectile.diameter_m,status,peak_contact_force_50us_N,"
        ));
        assert!(
            lines[1].starts_with("0,00,40,0.04,completed,800,5e-5,720,1600,"),
            "{}",
            lines[1]
        );
        assert!(
            lines[4].ends_with("\"run failed at t = 1e-5 s in projectile: boom, \"\"x\"\"\""),
            "{}",
            lines[4]
        );
        let (plots, skipped) = trend_plots(&dir, &keys, &rows).unwrap();
        assert_eq!(plots.len(), 6);
        assert!(skipped.is_empty());
        assert!(dir
            .join("peak_force_vs_projectile_velocity_mps.png")
            .is_file());
        std::fs::remove_dir_all(&dir).ok();
    }

    /// A summary.json value with a given peak force.
    pub(crate) fn synthetic_summary(peak: f64) -> serde_json::Value {
        serde_json::json!({
            "status": "completed", "incomplete": false, "scenario": "s.toml", "target": "pressure-bar",
            "algorithm": "gauss-seidel", "fmi_version": "2.0", "step_s": 2e-7, "end_time_s": 2e-4,
            "time_reached_s": 2e-4, "peak_contact_force_N": peak, "time_of_peak_s": 5e-5,
            "peak_contact_force_50us_N": 0.5 * peak, "time_of_peak_50us_s": 5e-5,
            "peak_gauge_force_50us_N": 0.45 * peak,
            "peak_gauge_force_N": 0.9 * peak, "time_of_peak_gauge_s": 1e-4, "impulse_contact_Ns": 4.0,
            "impulse_gauge_Ns": 3.9, "projectile_mass_kg": 0.0589, "impact_velocity_mps": 70.0,
            "momentum_Ns": 4.12, "impulse_ratio": 0.97, "energy_initial_J": 144.0, "energy_final_J": 143.0,
            "energy_balance_error": 0.007, "particles": 7200, "elements": 18560, "surface_nodes": 89,
            "steps": 1000, "wall_time_s": 12.5, "mass_flow_peak_N": 8659.0,
            "mass_flow_time_of_peak_s": 3.6e-4, "figures": ["force.png"], "pressure_map": null,
            "vtk_series": null, "vtk_snapshots": 0
        })
    }
}
