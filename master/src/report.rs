//! `hail report DIR`: a short report of a run, `DIR/report.md` (and with
//! `--html`, `DIR/report.html`): the summary table, the figures, the
//! scenario (`scenario.toml`) and the FMU parameters (`parameters.json`).
//! A failed or unfinished run (status not "completed", `INCOMPLETE`
//! present, or no `summary.json`) gets a prominent INCOMPLETE note first.

use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::error::{Error, Result};

/// A piece of the report, rendered as Markdown or HTML.
#[derive(Debug, Clone, PartialEq)]
enum Block {
    Heading(String),
    Para(String),
    Warning(String),
    Table(Vec<(String, String)>),
    Image(String, String),
    Code(&'static str, String),
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

fn markdown(title: &str, blocks: &[Block]) -> String {
    let mut s = format!("# {title}\n\n");
    for b in blocks {
        match b {
            Block::Heading(h) => s.push_str(&format!("## {h}\n\n")),
            Block::Para(p) => s.push_str(&format!("{p}\n\n")),
            Block::Warning(w) => s.push_str(&format!("> **INCOMPLETE** — {w}\n\n")),
            Block::Table(rows) => {
                s.push_str("| quantity | value |\n|---|---|\n");
                for (k, v) in rows {
                    s.push_str(&format!("| {k} | {} |\n", v.replace('|', "\\|")));
                }
                s.push('\n');
            }
            Block::Image(alt, file) => s.push_str(&format!("![{alt}]({file})\n\n")),
            Block::Code(lang, text) => {
                s.push_str(&format!("```{lang}\n{}\n```\n\n", text.trim_end()))
            }
        }
    }
    s
}

fn html(title: &str, blocks: &[Block]) -> String {
    let mut s = format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{t}</title>\n<style>body{{font-family:sans-serif;max-width:1050px;margin:2em auto}}table{{border-collapse:collapse}}td,th{{border:1px solid #999;padding:2px 8px}}.incomplete{{background:#fdd;border:2px solid #a00;padding:8px;font-weight:bold}}pre{{background:#f4f4f4;padding:8px;overflow:auto}}img{{max-width:100%}}</style></head><body>\n<h1>{t}</h1>\n",
        t = esc(title)
    );
    for b in blocks {
        match b {
            Block::Heading(h) => s.push_str(&format!("<h2>{}</h2>\n", esc(h))),
            Block::Para(p) => s.push_str(&format!("<p>{}</p>\n", esc(p))),
            Block::Warning(w) => s.push_str(&format!(
                "<p class=\"incomplete\">INCOMPLETE — {}</p>\n",
                esc(w)
            )),
            Block::Table(rows) => {
                s.push_str("<table><tr><th>quantity</th><th>value</th></tr>\n");
                for (k, v) in rows {
                    s.push_str(&format!(
                        "<tr><td>{}</td><td>{}</td></tr>\n",
                        esc(k),
                        esc(v)
                    ));
                }
                s.push_str("</table>\n");
            }
            Block::Image(alt, file) => s.push_str(&format!(
                "<p><img src=\"{}\" alt=\"{}\"></p>\n",
                esc(file),
                esc(alt)
            )),
            Block::Code(_, text) => s.push_str(&format!("<pre>{}</pre>\n", esc(text.trim_end()))),
        }
    }
    s.push_str("</body></html>\n");
    s
}

fn num(v: &Value, k: &str) -> Option<f64> {
    v.get(k).and_then(Value::as_f64)
}

fn fmt(v: &Value, k: &str, scale: f64, digits: usize, unit: &str) -> String {
    match num(v, k) {
        Some(x) => format!("{:.*} {unit}", digits, x * scale)
            .trim_end()
            .to_string(),
        None => "—".into(),
    }
}

/// What [`write_report`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportFiles {
    pub markdown: PathBuf,
    pub html: Option<PathBuf>,
    /// The run is incomplete (failed, unfinished, or no summary).
    pub incomplete: bool,
}

/// Write `DIR/report.md` (and `DIR/report.html` when `with_html`).
pub fn write_report(dir: &Path, with_html: bool) -> Result<ReportFiles> {
    if !dir.is_dir() {
        return Err(Error::Scenario {
            origin: "hail report".into(),
            field: dir.display().to_string(),
            message: "not a directory".into(),
        });
    }
    let summary_path = dir.join("summary.json");
    let summary: Option<Value> = std::fs::read_to_string(&summary_path)
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok());
    let status = summary
        .as_ref()
        .and_then(|s| s.get("status"))
        .and_then(Value::as_str)
        .unwrap_or("unknown")
        .to_string();
    let incomplete = summary.is_none()
        || status != "completed"
        || dir.join("INCOMPLETE").exists()
        || summary
            .as_ref()
            .and_then(|s| s.get("incomplete"))
            .and_then(Value::as_bool)
            .unwrap_or(false);
    let mut blocks = Vec::new();
    if incomplete {
        let why = match &summary {
            None => "there is no readable summary.json: the run did not finish (or this is not a run directory). Whatever files are here stop where it stopped.".to_string(),
            Some(s) => {
                let err = s.get("error").and_then(Value::as_str).unwrap_or("no error recorded");
                let t = s
                    .get("failure")
                    .and_then(|f| f.get("time_s"))
                    .and_then(Value::as_f64)
                    .or_else(|| num(s, "time_reached_s"));
                format!(
                    "status \"{status}\"{}: {err}. The curves and numbers below stop there and are not the result of the full scenario.",
                    t.map(|t| format!(", stopped at t = {t:.4e} s")).unwrap_or_default()
                )
            }
        };
        blocks.push(Block::Warning(why));
    }
    let s = summary.clone().unwrap_or(Value::Null);
    let scenario = s
        .get("scenario")
        .and_then(Value::as_str)
        .unwrap_or("(unknown scenario)");
    blocks.push(Block::Heading("Summary".into()));
    // "Peak force" is the 50 us band-limited peak everywhere (hail run,
    // the sweep, the docs): what a pressure bar transmits. The raw contact
    // peak (few-microsecond SPH spikes) comes after it, named as such.
    let ratio = match (
        num(&s, "peak_contact_force_50us_N"),
        num(&s, "mass_flow_peak_N"),
    ) {
        (Some(a), Some(b)) if b > 0.0 => format!("{:.3}", a / b),
        _ => "—".into(),
    };
    let count = |k: &str| {
        s.get(k)
            .and_then(Value::as_u64)
            .map(|n| n.to_string())
            .unwrap_or("—".into())
    };
    let mut wall = vec![("wall time".to_string(), fmt(&s, "wall_time_s", 1.0, 1, "s"))];
    if num(&s, "wall_time_total_s").is_some_and(|t| Some(t) != num(&s, "wall_time_s")) {
        wall[0].0 = "wall time (this part, after hail resume)".into();
        wall.push((
            "wall time (total)".into(),
            fmt(&s, "wall_time_total_s", 1.0, 1, "s"),
        ));
    }
    blocks.push(Block::Para(format!(
        "Peak force: the peak of the {} us moving average of the contact force (summary.json peak_contact_force_50us_N), the peak a pressure bar can transmit; the raw contact peak below carries few-microsecond particle spikes.",
        crate::figures::PEAK_WINDOW_S * 1e6
    )));
    blocks.push(Block::Table(
        [
            vec![
                ("status".into(), status.clone()),
                ("scenario".into(), scenario.to_string()),
                (
                    "target".into(),
                    s.get("target")
                        .and_then(Value::as_str)
                        .unwrap_or("—")
                        .to_string(),
                ),
                (
                    "simulated time reached".into(),
                    fmt(&s, "time_reached_s", 1e6, 1, "us"),
                ),
                (
                    "peak force (50 us)".into(),
                    fmt(&s, "peak_contact_force_50us_N", 1e-3, 3, "kN"),
                ),
                (
                    "time of peak force (50 us)".into(),
                    fmt(&s, "time_of_peak_50us_s", 1e6, 1, "us"),
                ),
                (
                    "peak gauge force (50 us)".into(),
                    fmt(&s, "peak_gauge_force_50us_N", 1e-3, 3, "kN"),
                ),
                (
                    "mass-flow peak rho v² pi R² (data.md)".into(),
                    fmt(&s, "mass_flow_peak_N", 1e-3, 3, "kN"),
                ),
                ("peak force (50 us) / mass-flow peak".into(), ratio),
                (
                    "raw contact peak".into(),
                    fmt(&s, "peak_contact_force_N", 1e-3, 3, "kN"),
                ),
                (
                    "time of raw contact peak".into(),
                    fmt(&s, "time_of_peak_s", 1e6, 1, "us"),
                ),
                (
                    "raw gauge peak".into(),
                    fmt(&s, "peak_gauge_force_N", 1e-3, 3, "kN"),
                ),
                (
                    "time of raw gauge peak".into(),
                    fmt(&s, "time_of_peak_gauge_s", 1e6, 1, "us"),
                ),
                (
                    "impulse of the contact force".into(),
                    fmt(&s, "impulse_contact_Ns", 1.0, 4, "N s"),
                ),
                (
                    "impulse / (m v)".into(),
                    fmt(&s, "impulse_ratio", 1.0, 4, ""),
                ),
                (
                    "energy balance error".into(),
                    fmt(&s, "energy_balance_error", 100.0, 3, "%"),
                ),
                ("particles".into(), count("particles")),
                ("bar elements".into(), count("elements")),
                ("steps".into(), count("steps")),
            ],
            wall,
        ]
        .concat(),
    ));
    blocks.push(Block::Heading("Figures".into()));
    let mut any = false;
    for (file, alt) in [
        (
            "force.png",
            "Contact and gauge force against time, with the mass-flow curve",
        ),
        ("energy.png", "Energies against time"),
        (
            "pressure_map.png",
            "Contact pressure on the target face (radius × time)",
        ),
    ] {
        if dir.join(file).is_file() {
            blocks.push(Block::Image(alt.into(), file.into()));
            any = true;
        }
    }
    if !any {
        blocks.push(Block::Para("No figures in this directory.".into()));
    }
    if let Some(errs) = s.get("figure_errors").and_then(Value::as_array) {
        for e in errs.iter().filter_map(Value::as_str) {
            blocks.push(Block::Para(format!("Figure not drawn: {e}")));
        }
    }
    if let Some(v) = s.get("vtk_series").and_then(Value::as_str) {
        blocks.push(Block::Para(format!(
            "Particle snapshots: {v} ({} snapshots; open the .pvd in ParaView).",
            count("vtk_snapshots")
        )));
    }
    if dir.join("pressure_map.csv").is_file() {
        blocks.push(Block::Para("Contact-pressure map data: pressure_map.csv (Pa, compressive positive; one column per ring of the target face).".into()));
    }
    if let Ok(t) = std::fs::read_to_string(dir.join("scenario.toml")) {
        blocks.push(Block::Heading("Scenario (every default filled in)".into()));
        blocks.push(Block::Code("toml", t));
    }
    if let Ok(t) = std::fs::read_to_string(dir.join("parameters.json")) {
        blocks.push(Block::Heading("FMU parameters (parameters.json)".into()));
        blocks.push(Block::Code("json", t));
    }
    let title = format!(
        "hail run report{}: {scenario}",
        if incomplete { " (INCOMPLETE)" } else { "" }
    );
    let md = dir.join("report.md");
    std::fs::write(&md, markdown(&title, &blocks)).map_err(|e| Error::io(&md, e))?;
    let html_path = if with_html {
        let p = dir.join("report.html");
        std::fs::write(&p, html(&title, &blocks)).map_err(|e| Error::io(&p, e))?;
        Some(p)
    } else {
        None
    };
    Ok(ReportFiles {
        markdown: md,
        html: html_path,
        incomplete,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(name: &str) -> PathBuf {
        let d =
            std::env::temp_dir().join(format!("hail-report-test-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn report_of_a_synthetic_completed_run() {
        let d = dir("ok");
        let s = crate::sweep::tests::synthetic_summary(7000.0);
        std::fs::write(d.join("summary.json"), serde_json::to_string(&s).unwrap()).unwrap();
        std::fs::write(
            d.join("scenario.toml"),
            "[projectile]\nvelocity_mps = 70.0\n",
        )
        .unwrap();
        std::fs::write(d.join("parameters.json"), "{\"projectile\": {}}\n").unwrap();
        std::fs::write(d.join("force.png"), b"\x89PNG").unwrap();
        let r = write_report(&d, true).unwrap();
        assert!(!r.incomplete);
        let md = std::fs::read_to_string(&r.markdown).unwrap();
        assert!(md.starts_with("# hail run report: s.toml"), "{md}");
        assert!(!md.contains("INCOMPLETE"));
        // The 50 us peak first (3.5 kN; 3500 / 8659 = 0.404), the raw spike after it.
        let band = md.find("| peak force (50 us) | 3.500 kN |").expect(&md);
        let raw = md.find("| raw contact peak | 7.000 kN |").expect(&md);
        assert!(band < raw, "{md}");
        assert!(!md[..band].contains("7.000 kN"), "{md}");
        assert!(
            md.contains("| peak force (50 us) / mass-flow peak | 0.404 |"),
            "{md}"
        );
        assert!(
            md.contains("| peak gauge force (50 us) | 3.150 kN |"),
            "{md}"
        );
        assert!(md.contains("| wall time | 12.5 s |"), "{md}");
        assert!(!md.contains("wall time (total)"), "{md}");
        assert!(md.contains("| energy balance error | 0.700 % |"), "{md}");
        assert!(md.contains("![Contact and gauge force"));
        assert!(!md.contains("energy.png"));
        assert!(md.contains("```toml\n[projectile]\nvelocity_mps = 70.0\n```"));
        let h = std::fs::read_to_string(r.html.unwrap()).unwrap();
        assert!(h.contains("<img src=\"force.png\""));
        std::fs::remove_dir_all(&d).ok();
    }

    #[test]
    fn failed_or_missing_summary_is_marked_incomplete() {
        let d = dir("failed");
        let mut s = crate::sweep::tests::synthetic_summary(3000.0);
        s["status"] = "failed".into();
        s["incomplete"] = true.into();
        s["error"] = "run failed at t = 1e-5 s in projectile: unstable".into();
        s["failure"] =
            serde_json::json!({"time_s": 1e-5, "unit": "projectile", "message": "unstable"});
        std::fs::write(d.join("summary.json"), serde_json::to_string(&s).unwrap()).unwrap();
        let r = write_report(&d, false).unwrap();
        assert!(r.incomplete && r.html.is_none());
        let md = std::fs::read_to_string(&r.markdown).unwrap();
        assert!(md.starts_with("# hail run report (INCOMPLETE)"), "{md}");
        assert!(
            md.contains(
                "> **INCOMPLETE** — status \"failed\", stopped at t = 1.0000e-5 s: run failed"
            ),
            "{md}"
        );
        // After hail resume: the part and the total.
        s["wall_time_total_s"] = 20.0.into();
        std::fs::write(d.join("summary.json"), serde_json::to_string(&s).unwrap()).unwrap();
        let md = std::fs::read_to_string(write_report(&d, false).unwrap().markdown).unwrap();
        assert!(
            md.contains("| wall time (this part, after hail resume) | 12.5 s |"),
            "{md}"
        );
        assert!(md.contains("| wall time (total) | 20.0 s |"), "{md}");
        std::fs::remove_file(d.join("summary.json")).unwrap();
        let r = write_report(&d, false).unwrap();
        assert!(r.incomplete);
        assert!(std::fs::read_to_string(&r.markdown)
            .unwrap()
            .contains("no readable summary.json"));
        assert!(write_report(&d.join("nope"), false).is_err());
        std::fs::remove_dir_all(&d).ok();
    }
}
