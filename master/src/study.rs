//! `hail study STUDY.toml --out DIR`: a one-at-a-time parametric study
//! (the reference document's section 5: E, sigma0, p_max and the rate
//! factor, each set to a low and a high value with the others at base).
//!
//! ```text
//! STUDY.toml: base = "reference.toml", set = [...], [[parameter]] key, label, low/high
//!             (or low_factor/high_factor × the base value)
//!   DIR/plan.json (plan::write_plan), then the runs DIR/base, DIR/<label>-low,
//!   DIR/<label>-high (plan::run_local, or `hail sweep --run-case`, hail-dask),
//!   then plan::collect:
//!   DIR/sensitivity.csv   parameter, values, peak force, time of peak, impulse,
//!                         post-peak mean force at low/base/high, % changes
//!   DIR/tornado.png       % change of the peak contact force
//!   DIR/tornado_post_peak.png  % change of the post-peak mean force
//!   DIR/tornado_gauge.png      % change of the peak gauge force (the bar
//!                              reading, as the lab measures the force)
//!   DIR/forces.png        the contact force of every run
//! ```
//!
//! The post-peak mean force is the mean contact force from the time of
//! the peak to the end of the run (the "post-peak force shape" the
//! reference document compares).

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::error::{Error, Result};
use crate::figures::Csv;
use crate::fmu::FmiVersion;
use crate::plan::{self, Finished, LocalOptions, PlanKind, PlannedPoint, StudyParameter, Written};
use crate::plot::{self, Series};
use crate::scenario::{find_file, Override, Scenario};
use crate::sweep::{self, BatchOptions, Outcome, Point};

/// One varied parameter of a study file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Parameter {
    /// Scenario field (dotted), e.g. `ice.E_Pa`.
    pub key: String,
    /// Name in the table and the plot (default: the key).
    pub label: Option<String>,
    pub low: Option<f64>,
    pub high: Option<f64>,
    /// Low value as a multiple of the base value.
    pub low_factor: Option<f64>,
    pub high_factor: Option<f64>,
}

/// A study file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyFile {
    /// Base scenario (relative to the study file or the repository).
    pub base: String,
    /// Overrides of every run, like `--set`.
    #[serde(default)]
    pub set: Vec<String>,
    pub parameter: Vec<Parameter>,
}

/// A parameter with its resolved values.
#[derive(Debug, Clone, PartialEq)]
pub struct Resolved {
    pub key: String,
    pub label: String,
    pub low: f64,
    pub base: f64,
    pub high: f64,
}

/// A loaded study: the base scenario path, the common overrides, the
/// parameters with their values.
#[derive(Debug, Clone)]
pub struct Study {
    pub base: PathBuf,
    pub set: Vec<Override>,
    pub parameters: Vec<Resolved>,
}

fn study_err(path: &Path, field: &str, message: String) -> Error {
    Error::Scenario {
        origin: path.display().to_string(),
        field: field.to_string(),
        message,
    }
}

impl Study {
    /// Read a study file; `extra`: command-line overrides (after the file's).
    pub fn load(path: &Path, extra: &[Override]) -> Result<Study> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| study_err(path, "(file)", format!("cannot read: {e}")))?;
        let f: StudyFile = toml::from_str(&text)
            .map_err(|e| study_err(path, "(study)", e.message().to_string()))?;
        let base = find_file(&f.base, path.parent()).ok_or_else(|| {
            study_err(
                path,
                "base",
                format!("base scenario \"{}\" not found", f.base),
            )
        })?;
        let mut set = f
            .set
            .iter()
            .map(|s| Override::parse(s))
            .collect::<Result<Vec<_>>>()?;
        set.extend(extra.iter().cloned());
        let sc = Scenario::load(&base, &set)?;
        let mut parameters = Vec::new();
        for p in &f.parameter {
            let label = p.label.clone().unwrap_or_else(|| p.key.clone());
            let base_v = sc
                .value_of(&p.key)
                .and_then(|v| v.as_float().or(v.as_integer().map(|i| i as f64)))
                .ok_or_else(|| {
                    study_err(
                        path,
                        &p.key,
                        "has no numeric base value in the scenario or its model files".into(),
                    )
                })?;
            let pick = |abs: Option<f64>, factor: Option<f64>, which: &str| match (abs, factor) {
                (Some(v), None) => Ok(v),
                (None, Some(k)) => Ok(k * base_v),
                _ => Err(study_err(
                    path,
                    &p.key,
                    format!("give exactly one of {which} and {which}_factor"),
                )),
            };
            let low = pick(p.low, p.low_factor, "low")?;
            let high = pick(p.high, p.high_factor, "high")?;
            parameters.push(Resolved {
                key: p.key.clone(),
                label,
                low,
                base: base_v,
                high,
            });
        }
        if parameters.is_empty() {
            return Err(study_err(path, "parameter", "no [[parameter]]".into()));
        }
        // Every run's scenario must load before any runs.
        for p in &parameters {
            for v in [p.low, p.high] {
                let mut o = set.clone();
                o.push(Override::parse(&format!("{}={v:e}", p.key))?);
                Scenario::load(&base, &o).map_err(|e| match e {
                    Error::Scenario { field, message, .. } => Error::Scenario {
                        origin: format!("{} [[parameter]] {}", path.display(), p.label),
                        field,
                        message,
                    },
                    e => e,
                })?;
            }
        }
        Ok(Study {
            base,
            set,
            parameters,
        })
    }

    /// The runs: `base`, then `<label>-low`, `<label>-high` per parameter.
    pub fn points(&self, out: &Path) -> Vec<Point> {
        let mut pts = vec![Point {
            name: "base".into(),
            dir: out.join("base"),
            values: Vec::new(),
        }];
        for p in &self.parameters {
            let stem = sweep::key_file_name(&p.label);
            for (side, v) in [("low", p.low), ("high", p.high)] {
                let name = format!("{stem}-{side}");
                pts.push(Point {
                    dir: out.join(&name),
                    name,
                    values: vec![(p.key.clone(), format!("{v:e}"))],
                });
            }
        }
        pts
    }
}

/// Mean contact force from the time of the peak to the end of the run.
pub fn post_peak_mean(forces_csv: &Path) -> Option<f64> {
    let c = Csv::read(forces_csv).ok()?;
    let f = c.column("contact_force_N")?;
    let k = f
        .iter()
        .enumerate()
        .filter(|(_, v)| v.is_finite())
        .max_by(|a, b| a.1.total_cmp(b.1))?
        .0;
    let tail: Vec<f64> = f[k..].iter().copied().filter(|v| v.is_finite()).collect();
    (!tail.is_empty()).then(|| tail.iter().sum::<f64>() / tail.len() as f64)
}

/// One row of `sensitivity.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct Sensitivity {
    pub param: Resolved,
    /// Peak of the 50 us average of the contact force at low, base, high (N).
    pub peak: [f64; 3],
    pub time_of_peak: [f64; 3],
    pub impulse: [f64; 3],
    pub post_peak: [f64; 3],
    /// Peak of the 50 us average of the gauge force (the bar reading the lab
    /// measures) at low, base, high (N).
    pub peak_gauge: [f64; 3],
    /// "completed" when the three runs completed.
    pub status: String,
}

/// Percent change of `x` from `base`.
pub fn pct(x: f64, base: f64) -> f64 {
    100.0 * (x - base) / base
}

impl Sensitivity {
    /// % change of the peak force at low and high.
    pub fn peak_change(&self) -> (f64, f64) {
        (
            pct(self.peak[0], self.peak[1]),
            pct(self.peak[2], self.peak[1]),
        )
    }
    pub fn gauge_change(&self) -> (f64, f64) {
        (
            pct(self.peak_gauge[0], self.peak_gauge[1]),
            pct(self.peak_gauge[2], self.peak_gauge[1]),
        )
    }
    pub fn post_peak_change(&self) -> (f64, f64) {
        (
            pct(self.post_peak[0], self.post_peak[1]),
            pct(self.post_peak[2], self.post_peak[1]),
        )
    }
}

/// Rows of the sensitivity table from the runs (`rows[0]` the base, then
/// low/high per parameter, as [`Study::points`] orders them).
pub fn sensitivities(study: &Study, rows: &[Outcome]) -> Vec<Sensitivity> {
    let get = |o: &Outcome, f: &str| {
        if o.status == "completed" {
            sweep::field_value(o.summary.as_ref(), f)
        } else {
            f64::NAN
        }
    };
    let pp = |o: &Outcome| {
        if o.status == "completed" {
            post_peak_mean(&o.point.dir.join("forces.csv")).unwrap_or(f64::NAN)
        } else {
            f64::NAN
        }
    };
    let base = &rows[0];
    study
        .parameters
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let (lo, hi) = (&rows[1 + 2 * i], &rows[2 + 2 * i]);
            let trio = |f: &str| [get(lo, f), get(base, f), get(hi, f)];
            let ok = [lo, base, hi].iter().all(|o| o.status == "completed");
            Sensitivity {
                param: p.clone(),
                peak: trio("peak_contact_force_50us_N"),
                time_of_peak: trio("time_of_peak_50us_s"),
                impulse: trio("impulse_contact_Ns"),
                post_peak: [pp(lo), pp(base), pp(hi)],
                peak_gauge: trio("peak_gauge_force_50us_N"),
                status: if ok {
                    "completed".into()
                } else {
                    "failed".into()
                },
            }
        })
        .collect()
}

/// Write `sensitivity.csv`.
pub fn write_sensitivity(path: &Path, rows: &[Sensitivity]) -> Result<()> {
    let n = sweep::number_text;
    let mut t = String::from(
        "parameter,key,low,base,high,peak_low_N,peak_base_N,peak_high_N,peak_change_low_pct,peak_change_high_pct,\
time_of_peak_low_s,time_of_peak_base_s,time_of_peak_high_s,impulse_low_Ns,impulse_base_Ns,impulse_high_Ns,\
post_peak_mean_low_N,post_peak_mean_base_N,post_peak_mean_high_N,post_peak_change_low_pct,post_peak_change_high_pct,\
peak_gauge_low_N,peak_gauge_base_N,peak_gauge_high_N,gauge_change_low_pct,gauge_change_high_pct,status\n",
    );
    for r in rows {
        let (cl, ch) = r.peak_change();
        let (pl, ph) = r.post_peak_change();
        let p = &r.param;
        let mut cells = vec![
            sweep::csv_field(&p.label),
            sweep::csv_field(&p.key),
            n(p.low),
            n(p.base),
            n(p.high),
        ];
        cells.extend(r.peak.iter().map(|&x| n(x)));
        cells.push(format!("{cl:.2}"));
        cells.push(format!("{ch:.2}"));
        cells.extend(r.time_of_peak.iter().map(|&x| n(x)));
        cells.extend(r.impulse.iter().map(|&x| n(x)));
        cells.extend(r.post_peak.iter().map(|&x| n(x)));
        cells.push(format!("{pl:.2}"));
        cells.push(format!("{ph:.2}"));
        let (gl, gh) = r.gauge_change();
        cells.extend(r.peak_gauge.iter().map(|&x| n(x)));
        cells.push(format!("{gl:.2}"));
        cells.push(format!("{gh:.2}"));
        cells.push(r.status.clone());
        t.push_str(&cells.join(","));
        t.push('\n');
    }
    std::fs::write(path, t).map_err(|e| Error::io(path, e))
}

/// What [`write_outputs`] wrote.
#[derive(Debug, Clone)]
pub struct StudyOutputs {
    pub rows: Vec<Sensitivity>,
    pub table: PathBuf,
    pub plots: Vec<PathBuf>,
    pub notes: Vec<String>,
}

/// What [`run_study`] did.
#[derive(Debug, Clone)]
pub struct StudyReport {
    pub runs: Vec<Outcome>,
    pub rows: Vec<Sensitivity>,
    pub table: PathBuf,
    pub plots: Vec<PathBuf>,
    pub notes: Vec<String>,
    /// Runs not completed.
    pub failed: usize,
    /// Runs that had completed before (an identical plan in `out`) and were not run again.
    pub already_completed: usize,
}

fn tornado_label(p: &Resolved) -> String {
    format!(
        "{} ({} / {})",
        p.label,
        sweep::number_text(p.low),
        sweep::number_text(p.high)
    )
}

/// Write the plan of a study into `out` (`out/plan.json`, FMUs in
/// `out/fmus/`); nothing is run.
pub fn plan_study(study: &Study, fmi_version: FmiVersion, out: &Path) -> Result<Written> {
    let points: Vec<PlannedPoint> = study
        .points(out)
        .into_iter()
        .map(|p| PlannedPoint {
            name: p.name,
            values: p.values,
        })
        .collect();
    let keys: Vec<String> = study.parameters.iter().map(|p| p.key.clone()).collect();
    let parameters = study
        .parameters
        .iter()
        .map(|p| StudyParameter {
            key: p.key.clone(),
            label: p.label.clone(),
            low: p.low,
            base: p.base,
            high: p.high,
        })
        .collect();
    plan::write_plan(
        PlanKind::Study,
        &study.base,
        &study.set,
        &keys,
        parameters,
        &points,
        fmi_version,
        out,
    )
}

/// Run a study into `out`: the plan ([`plan_study`]), every run not yet
/// completed on this machine ([`plan::run_local`]), then the table and
/// the plots ([`plan::collect`], [`write_outputs`]).
pub fn run_study(
    study: &Study,
    out: &Path,
    opts: &BatchOptions,
    done: &(dyn Fn(&Finished) + Sync),
) -> Result<StudyReport> {
    let w = plan_study(study, opts.fmi_version, out)?;
    plan::run_local(
        out,
        &LocalOptions {
            jobs: opts.jobs,
            threads: opts.threads,
        },
        done,
    )?;
    let c = plan::collect(out)?;
    Ok(StudyReport {
        failed: c.missing.len(),
        runs: c.rows,
        rows: c.sensitivities,
        table: c.table,
        plots: c.plots,
        notes: c.notes,
        already_completed: w.completed,
    })
}

/// `out/sensitivity.csv`, the tornado plots and `out/forces.png` from the
/// runs (`runs[0]` the base, then low/high per parameter, as
/// [`Study::points`] orders them; runs not completed give NaN cells).
pub fn write_outputs(study: &Study, out: &Path, runs: &[Outcome]) -> Result<StudyOutputs> {
    let rows = sensitivities(study, runs);
    let table = out.join("sensitivity.csv");
    write_sensitivity(&table, &rows)?;
    let mut notes = Vec::new();
    let mut plots = Vec::new();
    let t_rows: Vec<(String, f64, f64)> = rows
        .iter()
        .map(|r| {
            let (l, h) = r.peak_change();
            (tornado_label(&r.param), l, h)
        })
        .collect();
    let mut draw = |name: &str, r: Result<()>| match r {
        Ok(()) => plots.push(out.join(name)),
        Err(e) => notes.push(format!("{name}: {e}")),
    };
    draw(
        "tornado.png",
        plot::tornado(
            &out.join("tornado.png"),
            "Peak contact force (50 us average): change from the base case (blue: low, orange: high)",
            "change of the peak force (%)",
            &t_rows,
        ),
    );
    let pp_rows: Vec<(String, f64, f64)> = rows
        .iter()
        .map(|r| {
            let (l, h) = r.post_peak_change();
            (tornado_label(&r.param), l, h)
        })
        .collect();
    draw(
        "tornado_post_peak.png",
        plot::tornado(
            &out.join("tornado_post_peak.png"),
            "Post-peak mean force: change from the base case (blue: low, orange: high)",
            "change of the post-peak mean force (%)",
            &pp_rows,
        ),
    );
    let g_rows: Vec<(String, f64, f64)> = rows
        .iter()
        .map(|r| {
            let (l, h) = r.gauge_change();
            (tornado_label(&r.param), l, h)
        })
        .collect();
    draw(
        "tornado_gauge.png",
        plot::tornado(
            &out.join("tornado_gauge.png"),
            "Peak gauge force (50 us average): change from the base case (blue: low, orange: high)",
            "change of the peak gauge force (%)",
            &g_rows,
        ),
    );
    let series: Vec<Series> = runs
        .iter()
        .filter(|o| o.status == "completed")
        .filter_map(|o| {
            let c = Csv::read(&o.point.dir.join("forces.csv")).ok()?;
            let t = c.column("time_s")?.iter().map(|x| x * 1e3).collect();
            let f = c
                .column("contact_force_N")?
                .iter()
                .map(|x| x * 1e-3)
                .collect();
            let s = Series::new(o.point.name.clone(), t, f);
            Some(if o.point.name.ends_with("-high") {
                s.dashed()
            } else {
                s
            })
        })
        .collect();
    draw(
        "forces.png",
        plot::line_chart(
            &out.join("forces.png"),
            "Contact force of every run of the study",
            "time (ms)",
            "force (kN)",
            &series,
        ),
    );
    Ok(StudyOutputs {
        rows,
        table,
        plots,
        notes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percent_changes_and_post_peak_mean() {
        assert_eq!(pct(110.0, 100.0), 10.0);
        let dir = std::env::temp_dir().join(format!("hail-study-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("forces.csv");
        std::fs::write(
            &p,
            "time_s,contact_force_N,gauge_force_N\n0,0,0\n1,4,0\n2,2,0\n3,0,0\n",
        )
        .unwrap();
        assert_eq!(post_peak_mean(&p), Some(2.0));
        let s = Sensitivity {
            param: Resolved {
                key: "ice.E_Pa".into(),
                label: "E".into(),
                low: 1.0,
                base: 2.0,
                high: 3.0,
            },
            peak: [90.0, 100.0, 120.0],
            time_of_peak: [1.0; 3],
            impulse: [1.0; 3],
            post_peak: [50.0, 50.0, 50.0],
            peak_gauge: [40.0, 50.0, 55.0],
            status: "completed".into(),
        };
        assert_eq!(s.peak_change(), (-10.0, 20.0));
        let t = dir.join("s.csv");
        write_sensitivity(&t, &[s]).unwrap();
        let text = std::fs::read_to_string(&t).unwrap();
        assert!(
            text.lines()
                .nth(1)
                .unwrap()
                .starts_with("E,ice.E_Pa,1,2,3,90,100,120,-10.00,20.00,"),
            "{text}"
        );
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn the_repository_study_file_loads_with_factors() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let s = Study::load(&root.join("models/scenarios/parametric-study.toml"), &[]).unwrap();
        let labels: Vec<&str> = s.parameters.iter().map(|p| p.label.as_str()).collect();
        assert_eq!(labels, vec!["E", "sigma0", "p_max", "rate factor"]);
        let e = &s.parameters[0];
        assert_eq!(e.base, 9.38e9);
        assert!((e.low - 0.5 * 9.38e9).abs() < 1.0 && (e.high - 1.5 * 9.38e9).abs() < 1.0);
        assert_eq!(s.points(Path::new("o")).len(), 9);
        assert_eq!(s.points(Path::new("o"))[8].name, "rate_factor-high");
    }
}
