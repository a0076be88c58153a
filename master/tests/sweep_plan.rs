//! A sweep as a plan (docs/sweeps.md): `hail sweep --plan-only`, then
//! `--run-case K` for every K, then `--collect` gives the `sweep.csv` of
//! `hail sweep` (every column but the wall time; the runs are
//! deterministic); the FMUs are built once per plan and shared; a
//! completed case is not run again; a corrupt or missing case folder is
//! reported by collect (exit 1), and running those cases again completes
//! the plan. Cheap cases: the rigid wall at 6 mm spacing to 60 us (under a
//! second each). Skipped when the unit libraries are not built (fails
//! instead under HAIL_REQUIRE_FMUS=1, as tests/run-all.sh sets).

use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};
use std::process::Command;

use hail::fmu::FmiVersion;
use hail::package;

fn libs_ready() -> bool {
    for name in [package::SENSOR_LIB, package::PROJECTILE_LIB] {
        if let Err(e) = package::find_library(name)
            .and_then(|p| package::model_description_from_library(&p, FmiVersion::V2, ""))
        {
            assert!(
                std::env::var_os("HAIL_REQUIRE_FMUS").is_none(),
                "HAIL_REQUIRE_FMUS is set but: {e}"
            );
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

fn hail(args: &[&str]) -> (i32, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_hail"))
        .args(args)
        .current_dir(repo())
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned() + &String::from_utf8_lossy(&o.stdout),
    )
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hail-plan-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

const SWEEP: &[&str] = &[
    "--vary",
    "projectile.velocity_mps=40,70",
    "--vary",
    "projectile.diameter_m=0.04,0.05",
    "--set",
    "projectile.spacing_m=0.006",
    "--set",
    "run.end_time_s=6e-5",
];

/// sweep.csv without its wall_time_s column.
fn table_without_wall_time(dir: &Path) -> Vec<Vec<String>> {
    let t = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    let mut lines = t.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let wall = head.iter().position(|h| *h == "wall_time_s").unwrap();
    // Quoted fields (the point names contain commas) are kept whole.
    let split = |l: &str| -> Vec<String> {
        let mut out = vec![String::new()];
        let mut quoted = false;
        for ch in l.chars() {
            match ch {
                '"' => quoted = !quoted,
                ',' if !quoted => out.push(String::new()),
                c => out.last_mut().unwrap().push(c),
            }
        }
        out
    };
    std::iter::once(head.iter().map(|h| h.to_string()).collect())
        .chain(lines.map(split))
        .map(|mut r: Vec<String>| {
            assert!(r.len() > wall, "{r:?}");
            r.remove(wall);
            r
        })
        .collect()
}

fn plan_of(dir: &Path) -> hail::plan::Plan {
    hail::plan::Plan::read(dir).unwrap()
}

#[test]
fn plan_then_run_case_then_collect_equals_hail_sweep() {
    if !libs_ready() {
        return;
    }
    let sc = repo().join("models/scenarios/rigid-wall.toml");
    // The one-shot sweep.
    let a = tmp("oneshot");
    let mut args = vec!["sweep", s(&sc)];
    args.extend_from_slice(SWEEP);
    args.extend_from_slice(&["--jobs", "2", "--out", s(&a)]);
    let (code, err) = hail(&args);
    assert_eq!(code, 0, "{err}");
    let reference = table_without_wall_time(&a);
    assert_eq!(reference.len(), 5);
    assert!(
        reference[1..].iter().all(|r| r[4] == "completed"),
        "{reference:?}"
    );

    // The same as a plan, case by case.
    let b = tmp("cases");
    let mut args = vec!["sweep", s(&sc)];
    args.extend_from_slice(SWEEP);
    args.extend_from_slice(&["--plan-only", "--out", s(&b)]);
    let (code, err) = hail(&args);
    assert_eq!(code, 0, "{err}");
    let plan = plan_of(&b);
    assert_eq!(plan.cases.len(), 4);
    assert!(
        !b.join(&plan.cases[0].dir).exists(),
        "--plan-only ran something"
    );
    // One structural configuration: one FMU set for the four cases.
    assert!(plan.cases.iter().all(|c| c.fmus == "fmus/0"), "{plan:?}");
    assert_eq!(
        plan.cases[3].set,
        vec![
            "projectile.spacing_m=0.006",
            "run.end_time_s=0.00006",
            "projectile.velocity_mps=70",
            "projectile.diameter_m=0.05"
        ]
    );
    // Paths in the plan are relative to its folder.
    assert!(!plan.scenario.starts_with('/'), "{}", plan.scenario);
    let (code, out) = hail(&["sweep", "--collect", s(&b)]);
    assert_eq!(
        code, 1,
        "collect of a plan with nothing run must fail: {out}"
    );
    assert!(out.contains("not-run: 00-"), "{out}");
    for k in 0..4 {
        let (code, err) = hail(&["sweep", "--run-case", s(&b), &k.to_string(), "--quiet"]);
        assert_eq!(code, 0, "case {k}: {err}");
    }
    // The cases load the plan's FMUs, not a build of their own: a case
    // folder holds no FMU file but (hard links of) the plan's.
    let shared = std::fs::metadata(b.join("fmus/0/projectile.fmu"))
        .unwrap()
        .ino();
    for c in &plan.cases {
        if let Ok(m) = std::fs::metadata(b.join(&c.dir).join("fmus/projectile.fmu")) {
            assert_eq!(m.ino(), shared, "{} rebuilt its FMU", c.name);
        }
    }
    // A completed case is not run again.
    let s0 = b.join(&plan.cases[0].dir).join("summary.json");
    let before = std::fs::read(&s0).unwrap();
    let (code, err) = hail(&["sweep", "--run-case", s(&b), "0"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("already completed"), "{err}");
    assert_eq!(std::fs::read(&s0).unwrap(), before);
    let (code, err) = hail(&["sweep", "--collect", s(&b)]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(table_without_wall_time(&b), reference);
    let progress: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(b.join("progress.json")).unwrap()).unwrap();
    assert_eq!(progress["completed"], 4);
    assert_eq!(progress["finished"], true);
    assert!(b
        .join("peak_force_vs_projectile_velocity_mps.png")
        .is_file());

    // Damage: an unreadable summary, a case folder gone, a completed case
    // without its forces.csv. Collect reports each, exit 1.
    std::fs::write(
        b.join(&plan.cases[1].dir).join("summary.json"),
        "{ not json",
    )
    .unwrap();
    std::fs::remove_dir_all(b.join(&plan.cases[2].dir)).unwrap();
    std::fs::remove_file(b.join(&plan.cases[3].dir).join("forces.csv")).unwrap();
    let (code, err) = hail(&["sweep", "--collect", s(&b)]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("corrupt: 01-") && err.contains("summary.json unreadable"),
        "{err}"
    );
    assert!(err.contains("not-run: 02-"), "{err}");
    assert!(
        err.contains("corrupt: 03-") && err.contains("forces.csv is missing"),
        "{err}"
    );
    assert!(err.contains("3 of 4 cases not completed"), "{err}");
    let damaged = table_without_wall_time(&b);
    assert_eq!(damaged[1], reference[1], "the completed case keeps its row");
    assert_eq!(
        damaged[1..]
            .iter()
            .map(|r| r[4].as_str())
            .collect::<Vec<_>>(),
        vec!["completed", "corrupt", "not-run", "corrupt"]
    );
    let (_, status) = hail(&["sweep", "--status", s(&b), "--json"]);
    let st: serde_json::Value = serde_json::from_str(status.lines().last().unwrap()).unwrap();
    assert_eq!(st["cases"][2]["state"], "not-run");
    // Running the damaged cases again completes the plan.
    for k in 1..4 {
        let (code, err) = hail(&["sweep", "--run-case", s(&b), &k.to_string(), "--quiet"]);
        assert_eq!(code, 0, "case {k}: {err}");
    }
    let (code, err) = hail(&["sweep", "--collect", s(&b)]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(table_without_wall_time(&b), reference);

    // Another plan into the same folder is refused (exit 2), nothing run.
    let (code, err) = hail(&[
        "sweep",
        s(&sc),
        "--vary",
        "projectile.velocity_mps=40,70",
        "--set",
        "run.end_time_s=6e-5",
        "--out",
        s(&b),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("different plan"), "{err}");
    // The same plan again runs nothing.
    let mut args = vec!["sweep", s(&sc)];
    args.extend_from_slice(SWEEP);
    args.extend_from_slice(&["--out", s(&b)]);
    let (code, err) = hail(&args);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("4 cases already completed"), "{err}");
    assert_eq!(std::fs::read(&s0).unwrap(), before);
    let _ = std::fs::remove_dir_all(&a);
    let _ = std::fs::remove_dir_all(&b);
}

#[test]
fn study_plan_case_by_case_equals_hail_study() {
    if !libs_ready() {
        return;
    }
    let d = tmp("study");
    std::fs::create_dir_all(&d).unwrap();
    let file = d.join("study.toml");
    std::fs::write(
        &file,
        format!(
            "base = \"{}\"\nset = [\"projectile.spacing_m=0.006\", \"run.end_time_s=6e-5\"]\n\
             [[parameter]]\nkey = \"ice.E_Pa\"\nlabel = \"E\"\nlow_factor = 0.5\nhigh_factor = 1.5\n",
            repo().join("models/scenarios/rigid-wall.toml").display()
        ),
    )
    .unwrap();
    let a = d.join("oneshot");
    let (code, err) = hail(&["study", s(&file), "--jobs", "2", "--out", s(&a)]);
    assert_eq!(code, 0, "{err}");
    let b = d.join("cases");
    let (code, err) = hail(&["study", s(&file), "--plan-only", "--out", s(&b)]);
    assert_eq!(code, 0, "{err}");
    let plan = plan_of(&b);
    let names: Vec<&str> = plan.cases.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, vec!["base", "E-low", "E-high"]);
    for k in 0..3 {
        let (code, err) = hail(&["sweep", "--run-case", s(&b), &k.to_string(), "--quiet"]);
        assert_eq!(code, 0, "case {k}: {err}");
    }
    let (code, err) = hail(&["sweep", "--collect", s(&b)]);
    assert_eq!(code, 0, "{err}");
    let ta = std::fs::read_to_string(a.join("sensitivity.csv")).unwrap();
    let tb = std::fs::read_to_string(b.join("sensitivity.csv")).unwrap();
    assert_eq!(ta, tb);
    assert!(ta.lines().nth(1).unwrap().ends_with(",completed"), "{ta}");
    assert!(b.join("tornado.png").is_file());
    let _ = std::fs::remove_dir_all(&d);
}
