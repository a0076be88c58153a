//! Checkpoint, interrupt (Ctrl-C) and resume against the real unit
//! libraries: a resumed run's forces.csv, energy.csv, pressure_map.csv and
//! summary.json (but the timings wall_time_s and
//! particle_steps_per_s_per_core) are byte for byte those of an
//! uninterrupted run.
//!
//! Needs libsensor_fmu.so and libprojectile_fmu.so (HAIL_FMU_LIB_DIR, or
//! next to the executable; `cargo build --release --workspace`). Skipped
//! when they are missing, unless HAIL_REQUIRE_FMUS=1: then it fails.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use hail::fmu::FmiVersion;
use hail::package;

fn libs_ready() -> bool {
    for name in [package::SENSOR_LIB, package::PROJECTILE_LIB] {
        if let Err(e) = package::find_library(name)
            .and_then(|p| package::model_description_from_library(&p, FmiVersion::V2, ""))
        {
            if std::env::var("HAIL_REQUIRE_FMUS").is_ok_and(|v| v == "1") {
                panic!("HAIL_REQUIRE_FMUS=1 but the unit libraries are not usable: {e} (build them with `cargo build --release --workspace` and set HAIL_FMU_LIB_DIR)");
            }
            eprintln!("skipped: {e}");
            return false;
        }
    }
    true
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

fn hail_cmd(args: &[&str], env: &[(&str, &str)]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_hail"));
    c.args(args).current_dir(repo());
    for (k, v) in env {
        c.env(k, v);
    }
    c
}

fn hail(args: &[&str], env: &[(&str, &str)]) -> (i32, String) {
    let o = hail_cmd(args, env).output().unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hail-ckpt-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// 200 base steps of 0.2 us, CSV rows every 5.
const FAST: &[&str] = &[
    "--set",
    "projectile.spacing_m=0.006",
    "--set",
    "run.end_time_s=4e-5",
    "--quiet",
];

fn run_args<'a>(out: &'a Path, extra: &[&'a str]) -> Vec<&'a str> {
    let mut a = vec![
        "run",
        "models/scenarios/reference.toml",
        "--out",
        out.to_str().unwrap(),
    ];
    a.extend_from_slice(FAST);
    a.extend_from_slice(extra);
    a
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// summary.json without its timing and memory lines (wall_time_s, the
/// throughput, the master's overhead, the peak memory).
fn summary_text(dir: &Path) -> String {
    String::from_utf8(read(&dir.join("summary.json")))
        .unwrap()
        .lines()
        .filter(|l| {
            let l = l.trim_start();
            ![
                "\"wall_time_s\"",
                "\"wall_time_total_s\"",
                "\"particle_steps_per_s_per_core\"",
                "\"master_overhead_fraction\"",
                "\"peak_memory_bytes\"",
            ]
            .iter()
            .any(|k| l.starts_with(k))
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_slice(&read(&dir.join("summary.json"))).unwrap()
}

/// The outputs of `b` are byte for byte those of `a`.
fn assert_same_outputs(a: &Path, b: &Path) {
    for f in ["forces.csv", "energy.csv", "pressure_map.csv"] {
        let (x, y) = (read(&a.join(f)), read(&b.join(f)));
        assert!(
            x == y,
            "{f} differs: {} bytes vs {} bytes ({} vs {})",
            x.len(),
            y.len(),
            a.display(),
            b.display()
        );
    }
    assert_eq!(summary_text(a), summary_text(b), "summary.json differs");
    assert!(!b.join("INCOMPLETE").exists());
    assert!(!b.join("forces.csv.tmp").exists());
}

fn assert_interrupted(dir: &Path) {
    let s = summary(dir);
    assert_eq!(s["status"], "interrupted", "{s}");
    assert_eq!(s["incomplete"], true);
    assert!(dir.join("INCOMPLETE").is_file());
    assert!(dir.join("checkpoint/meta.json").is_file());
    assert!(dir.join("forces.csv").is_file(), "CSV files closed");
    assert!(!dir.join("checkpoint.tmp").exists());
}

#[test]
fn stop_at_a_tick_then_resume_is_bit_for_bit() {
    if !libs_ready() {
        return;
    }
    let a = tmp("stop-a");
    let (code, err) = hail(&run_args(&a, &["--checkpoint-every", "1e-5"]), &[]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(summary(&a)["status"], "completed");
    assert!(
        !a.join("checkpoint").exists(),
        "a completed run removes its checkpoint"
    );

    // Stopped (as by Ctrl-C) after 73 steps: between two CSV rows and two
    // periodic checkpoints.
    let b = tmp("stop-b");
    let (code, err) = hail(
        &run_args(&b, &["--checkpoint-every", "1e-5"]),
        &[("HAIL_TEST_STOP_AT_TICK", "73")],
    );
    assert_eq!(code, 130, "{err}");
    assert_interrupted(&b);
    let meta: serde_json::Value =
        serde_json::from_slice(&read(&b.join("checkpoint/meta.json"))).unwrap();
    assert_eq!(meta["ticks"], 73);
    assert_eq!(meta["reason"], "interrupted");
    assert_eq!(meta["fmi_version"], "2.0");
    assert_eq!(summary(&b)["steps"], 73);
    let sc = std::fs::read_to_string(b.join("checkpoint/scenario.toml")).unwrap();
    assert!(sc.contains("spacing_m = 0.006"), "resolved scenario: {sc}");

    // A run in one go: the total is its wall time.
    let sa = summary(&a);
    assert_eq!(sa["wall_time_total_s"], sa["wall_time_s"]);
    let before = meta["wall_time_s"].as_f64().unwrap();
    assert!(before > 0.0, "the checkpoint keeps the wall time so far");

    let (code, err) = hail(&["resume", b.to_str().unwrap(), "--quiet"], &[]);
    assert_eq!(code, 0, "{err}");
    assert_same_outputs(&a, &b);
    assert!(!b.join("checkpoint").exists());
    // After resume: wall_time_s is the resumed part, the total adds the
    // wall time of the interrupted run up to its checkpoint.
    let sb = summary(&b);
    let (part, total) = (
        sb["wall_time_s"].as_f64().unwrap(),
        sb["wall_time_total_s"].as_f64().unwrap(),
    );
    // (serde_json's default float parsing may be 1 ulp off: relative 1e-12.)
    assert!(
        (total - (before + part)).abs() <= 1e-12 * total,
        "{total} vs {before} + {part}: {sb}"
    );

    // Nothing left to resume.
    let (code, err) = hail(&["resume", b.to_str().unwrap(), "--quiet"], &[]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("no checkpoint"), "{err}");
    for d in [a, b] {
        let _ = std::fs::remove_dir_all(d);
    }
}

/// A crash (no cleanup at all) after the periodic checkpoint at step 100:
/// the CSV files on disk are longer than at the checkpoint and are cut
/// back. FMI 3.0 and a bar stepping every second base step (the impulse
/// accumulator of the force connection is part of the state).
#[test]
fn crash_then_resume_from_periodic_checkpoint_is_bit_for_bit() {
    if !libs_ready() {
        return;
    }
    let extra = [
        "--fmi",
        "3",
        "--set",
        "coupling.target_multiple=2",
        "--checkpoint-every",
        "2e-5",
    ];
    let a = tmp("crash-a");
    let (code, err) = hail(&run_args(&a, &extra), &[]);
    assert_eq!(code, 0, "{err}");

    let b = tmp("crash-b");
    let (code, err) = hail(&run_args(&b, &extra), &[("HAIL_TEST_ABORT_AT_TICK", "131")]);
    assert_eq!(code, 137, "{err}");
    assert!(b.join("forces.csv.tmp").is_file());
    assert!(!b.join("summary.json").exists());
    let meta: serde_json::Value =
        serde_json::from_slice(&read(&b.join("checkpoint/meta.json"))).unwrap();
    assert_eq!(meta["ticks"], 100);
    assert_eq!(meta["reason"], "periodic");
    assert_eq!(meta["fmi_version"], "3.0");

    let (code, err) = hail(&["resume", b.to_str().unwrap(), "--quiet"], &[]);
    assert_eq!(code, 0, "{err}");
    assert_same_outputs(&a, &b);
    for d in [a, b] {
        let _ = std::fs::remove_dir_all(d);
    }
}

/// SIGINT to a running `hail run`: exit 130, summary "interrupted", a
/// checkpoint; `hail resume` then matches an uninterrupted run.
#[test]
fn sigint_stops_cleanly_and_resume_matches() {
    if !libs_ready() {
        return;
    }
    // Long enough (2000 steps) for the signal to arrive while stepping.
    let long = ["--set", "run.end_time_s=4e-4"];
    let b = tmp("sigint-b");
    let mut child = hail_cmd(&run_args(&b, &long), &[]).spawn().unwrap();
    let start = Instant::now();
    // Wait until it steps (the CSV files appear after initialisation).
    while !b.join("energy.csv.tmp").is_file() {
        assert!(
            start.elapsed() < Duration::from_secs(300),
            "run did not start"
        );
        if let Some(st) = child.try_wait().unwrap() {
            panic!("run ended before the signal: {st}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(200));
    let k = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(k.success());
    let st = child.wait().unwrap();
    if st.code() == Some(0) {
        eprintln!("the run completed before SIGINT arrived: nothing to check");
        let _ = std::fs::remove_dir_all(&b);
        return;
    }
    assert_eq!(st.code(), Some(130), "exit status {st}");
    assert_interrupted(&b);
    let s = summary(&b);
    let steps = s["steps"].as_u64().unwrap();
    assert!(steps > 0 && steps < 2000, "{s}");

    let (code, err) = hail(&["resume", b.to_str().unwrap(), "--quiet"], &[]);
    assert_eq!(code, 0, "{err}");

    let a = tmp("sigint-a");
    let (code, err) = hail(&run_args(&a, &long), &[]);
    assert_eq!(code, 0, "{err}");
    assert_same_outputs(&a, &b);
    for d in [a, b] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn bad_checkpoint_interval_is_an_input_error() {
    // Checked before anything is built: no unit libraries needed.
    let d = tmp("bad-every");
    let (code, err) = hail(&run_args(&d, &["--checkpoint-every", "3e-8"]), &[]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--checkpoint-every"), "{err}");
    assert!(!d.join("fmus").exists());
    let _ = std::fs::remove_dir_all(d);
}
