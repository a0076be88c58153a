//! The run pipeline seen from outside: FMUs reused from a directory
//! (`RunOptions::fmus_from`, `hail run --fmus-from`), the end time rounded
//! up to a whole base step, and a resumed run's total wall time. Against
//! the real unit libraries (skipped when they are not built, unless
//! HAIL_REQUIRE_FMUS=1).

use std::path::{Path, PathBuf};
use std::process::Command;

use hail::fmu::FmiVersion;
use hail::package;
use hail::run::{self, RunOptions};
use hail::scenario::{Override, Scenario};

fn libs_ready() -> bool {
    for name in [package::SENSOR_LIB, package::PROJECTILE_LIB] {
        if let Err(e) = package::find_library(name)
            .and_then(|p| package::model_description_from_library(&p, FmiVersion::V2, ""))
        {
            if std::env::var("HAIL_REQUIRE_FMUS").is_ok_and(|v| v == "1") {
                panic!("HAIL_REQUIRE_FMUS=1 but the unit libraries are not usable: {e}");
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

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hail-pipe-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn hail(args: &[&str], env: &[(&str, &str)]) -> (i32, String) {
    let mut c = Command::new(env!("CARGO_BIN_EXE_hail"));
    c.args(args).current_dir(repo());
    for (k, v) in env {
        c.env(k, v);
    }
    let o = c.output().unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// A few hundred particles, 150 steps of 0.2 us.
const FAST: &[&str] = &["projectile.spacing_m=0.006", "run.end_time_s=3e-5"];

fn scenario(file: &str, sets: &[&str]) -> Scenario {
    let ov: Vec<Override> = FAST
        .iter()
        .chain(sets)
        .map(|s| Override::parse(s).unwrap())
        .collect();
    Scenario::load(&repo().join("models/scenarios").join(file), &ov).unwrap()
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_slice(&read(&dir.join("summary.json"))).unwrap()
}

fn strs(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

fn same_csv(a: &Path, b: &Path) {
    for f in ["forces.csv", "energy.csv"] {
        assert!(read(&a.join(f)) == read(&b.join(f)), "{f} differs");
    }
}

#[test]
fn reused_fmus_give_the_outputs_of_built_ones() {
    if !libs_ready() {
        return;
    }
    for file in ["rigid-wall.toml", "reference.toml"] {
        let (a, b, c, d) = (tmp("a"), tmp("b"), tmp("c"), tmp("d"));
        let built = run::run(&scenario(file, &[]), &RunOptions::new(&a)).unwrap();
        assert_eq!(built.summary.status, "completed");
        let reuse = RunOptions {
            fmus_from: Some(a.join("fmus")),
            ..RunOptions::new(&b)
        };
        let r = run::run(&scenario(file, &[]), &reuse).unwrap();
        assert_eq!(r.summary.status, "completed");
        same_csv(&a, &b);
        // nothing is built: the case's FMUs are links of the reused ones
        for f in ["projectile.fmu", "system.ssd"] {
            let (fa, fb) = (a.join("fmus").join(f), b.join("fmus").join(f));
            if fa.exists() {
                use std::os::unix::fs::MetadataExt;
                let ino = |p: &Path| std::fs::metadata(p).unwrap().ino();
                assert_eq!(ino(&fa), ino(&fb), "{f} was built again");
            }
        }
        // A parameter (set at instantiation) may differ from the case the
        // FMUs were built for: the same as FMUs built for it.
        let fast = ["projectile.velocity_mps=90"];
        run::run(&scenario(file, &fast), &RunOptions::new(&c)).unwrap();
        let reuse = RunOptions {
            fmus_from: Some(a.join("fmus")),
            ..RunOptions::new(&d)
        };
        run::run(&scenario(file, &fast), &reuse).unwrap();
        same_csv(&c, &d);
        assert_ne!(read(&a.join("forces.csv")), read(&c.join("forces.csv")));
        for x in [a, b, c, d] {
            let _ = std::fs::remove_dir_all(x);
        }
    }
}

#[test]
fn fmus_built_for_another_case_are_refused() {
    if !libs_ready() {
        return;
    }
    let a = tmp("other-a");
    run::run(&scenario("reference.toml", &[]), &RunOptions::new(&a)).unwrap();
    let fmus = a.join("fmus");
    let refused = |sets: &[&str], fmi: FmiVersion, from: &Path| {
        let out = tmp("other-b");
        let opts = RunOptions {
            fmus_from: Some(from.to_path_buf()),
            fmi_version: fmi,
            ..RunOptions::new(&out)
        };
        let e = run::run(&scenario("reference.toml", sets), &opts).unwrap_err();
        assert_eq!(e.kind(), hail::ErrorKind::Input, "{e}");
        assert!(!out.join("forces.csv").exists());
        let _ = std::fs::remove_dir_all(&out);
        e.to_string()
    };
    // The ice model is baked into projectile.fmu.
    let e = refused(&["ice.E_Pa=8e9"], FmiVersion::V2, &fmus);
    assert!(
        e.contains("projectile.fmu") && e.contains("built for another case"),
        "{e}"
    );
    // The bar's section mesh into sensor.fmu.
    let e = refused(
        &[
            "target.section_divisions.core=2",
            "target.section_divisions.radial=2",
        ],
        FmiVersion::V2,
        &fmus,
    );
    assert!(
        e.contains("sensor.fmu") && e.contains("section_divisions"),
        "{e}"
    );
    let e = refused(&[], FmiVersion::V3, &fmus);
    assert!(e.contains("is an FMI 2.0 FMU, the run is FMI 3.0"), "{e}");
    let e = refused(&[], FmiVersion::V2, &a.join("no-such-dir"));
    assert!(
        e.contains("no-such-dir: is not a directory of built FMUs"),
        "{e}"
    );
    // A directory without the system's FMUs.
    let e = refused(&[], FmiVersion::V2, &a);
    assert!(e.contains("no projectile.fmu to reuse"), "{e}");
    let _ = std::fs::remove_dir_all(&a);
}

#[test]
fn end_time_between_two_steps_runs_to_the_next_step() {
    if !libs_ready() {
        return;
    }
    let d = tmp("end");
    let sc = repo().join("models/scenarios/rigid-wall.toml");
    // 3.01e-5 s = 150.5 steps of 0.2 us.
    let (code, err) = hail(
        &[
            "run",
            sc.to_str().unwrap(),
            "--out",
            d.to_str().unwrap(),
            "--set",
            "projectile.spacing_m=0.006",
            "--set",
            "run.end_time_s=3.01e-5",
            "--quiet",
        ],
        &[],
    );
    assert_eq!(code, 0, "{err}");
    let notes: Vec<&str> = err
        .lines()
        .filter(|l| l.contains("run.end_time_s"))
        .collect();
    assert_eq!(notes.len(), 1, "{err}");
    assert!(
        notes[0].starts_with("note: run.end_time_s = 3.01e-5 s is not a whole number of base steps of 2e-7 s: rounded up to 3.02e-5 s (151 steps)"),
        "{err}"
    );
    let s = summary(&d);
    assert_eq!(s["end_time_s"].as_f64(), Some(3.02e-5), "{s}");
    assert_eq!(s["steps"], 151, "{s}");
    assert_eq!(s["time_reached_s"].as_f64(), Some(3.02e-5), "{s}");
    assert!(
        s["notes"][0].as_str().unwrap().contains("rounded up"),
        "{s}"
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// A run stopped (as by Ctrl-C) with reused FMUs resumes with the same FMUs.
#[test]
fn resume_loads_the_reused_fmus_again() {
    if !libs_ready() {
        return;
    }
    let (a, b) = (tmp("res-a"), tmp("res-b"));
    let sc = repo().join("models/scenarios/reference.toml");
    let args = |out: &Path, from: Option<&Path>| -> Vec<String> {
        let mut v: Vec<String> = vec!["run".into(), sc.display().to_string()];
        v.extend(["--out".into(), out.display().to_string(), "--quiet".into()]);
        for s in FAST {
            v.extend(["--set".into(), s.to_string()]);
        }
        if let Some(f) = from {
            v.extend(["--fmus-from".into(), f.display().to_string()]);
        }
        v
    };
    let va = args(&a, None);
    assert_eq!(hail(&strs(&va), &[]).0, 0);
    let vb = args(&b, Some(&a.join("fmus")));
    let (code, err) = hail(&strs(&vb), &[("HAIL_TEST_STOP_AT_TICK", "61")]);
    assert_eq!(code, 130, "{err}");
    let (code, err) = hail(&["resume", b.to_str().unwrap(), "--quiet"], &[]);
    assert_eq!(code, 0, "{err}");
    // the resumed run loaded the links of the reused FMUs, built nothing
    use std::os::unix::fs::MetadataExt;
    let ino = |p: &Path| std::fs::metadata(p).unwrap().ino();
    assert_eq!(
        ino(&a.join("fmus/projectile.fmu")),
        ino(&b.join("fmus/projectile.fmu"))
    );
    same_csv(&a, &b);
    for x in [a, b] {
        let _ = std::fs::remove_dir_all(x);
    }
}
