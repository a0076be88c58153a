//! Stage 2 of a run: build the case's FMUs into `DIR/fmus/` (or reuse
//! those of [`RunOptions::fmus_from`], checked against the case), then
//! open every unit of the system.

use std::path::{Path, PathBuf};

use toml::Table;

use super::plan::Case;
use super::RunOptions;
use crate::error::{Error, Result};
use crate::fmu::Fmu;
use crate::mapping::{self, vars};
use crate::package;
use crate::scenario::Scenario;
use crate::ssp::{self, SystemStructure};

/// The opened units of the case and how they connect.
pub(super) struct Fmus {
    pub system: SystemStructure,
    /// The target unit's name (`sensor`, `target`), `None` for the rigid wall.
    pub target: Option<&'static str>,
    /// Every component of `system`, opened, in the system's order.
    pub opened: Vec<(String, Fmu)>,
}

/// Build (or reuse) and open the FMUs of the case.
pub(super) fn build_or_reuse(case: &Case, scenario: &Scenario, opts: &RunOptions) -> Result<Fmus> {
    let (dir, build) = match &opts.fmus_from {
        Some(d) if !d.is_dir() => {
            return Err(Error::Scenario {
                origin: "--fmus-from".into(),
                field: d.display().to_string(),
                message: "is not a directory of built FMUs (projectile.fmu, sensor.fmu or target.fmu, system.ssd)".into(),
            })
        }
        Some(d) => (d.clone(), false),
        // A resumed run loads the FMUs of the interrupted one.
        None => (case.out.join("fmus"), !case.resuming),
    };
    // The projectile writes its VTK snapshots here (baked into its config).
    let vtk_dir = std::fs::canonicalize(&case.out)
        .unwrap_or_else(|_| case.out.clone())
        .join("vtk");
    let (system, target) = match scenario.file.target.kind.as_str() {
        "pressure-bar" => {
            if build {
                package::build(&dir, opts.fmi_version, Some(scenario), Some(&vtk_dir))?;
            }
            (
                SystemStructure::read(&dir.join("system.ssd"))?,
                Some("sensor"),
            )
        }
        "fmu" => (
            user_target(&dir, build, scenario, opts, &vtk_dir)?,
            Some("target"),
        ),
        _ => {
            // Rigid wall: the projectile alone; interface arrays unused.
            if build {
                package::build_projectile(
                    &dir,
                    opts.fmi_version,
                    Some(scenario),
                    4,
                    1,
                    Some(&vtk_dir),
                )?;
            }
            (rigid_wall_system(), None)
        }
    };
    let mut opened = Vec::new();
    for c in &system.components {
        opened.push((c.name.clone(), Fmu::open(dir.join(&c.source))?));
    }
    if opts.fmus_from.is_some() {
        check_reused(&opened, target, scenario, opts, &vtk_dir)?;
    }
    Ok(Fmus {
        system,
        target,
        opened,
    })
}

/// `target.kind = "fmu"`: the user's target FMU (copied into `dir`) and a
/// projectile built for its interface size.
fn user_target(
    dir: &Path,
    build: bool,
    scenario: &Scenario,
    opts: &RunOptions,
    vtk_dir: &Path,
) -> Result<SystemStructure> {
    let user = scenario
        .target_fmu
        .as_ref()
        .expect("checked by the scenario");
    let fmu = Fmu::open(user)?;
    let (nn, nf) =
        package::interface_size(fmu.model_description()).map_err(|m| Error::fmu(user, m))?;
    let gauge = fmu
        .model_description()
        .variable(vars::GAUGE_FORCE)
        .is_some();
    drop(fmu);
    let sys = ssp::target_system("target", "target.fmu", "projectile.fmu", gauge);
    let dest = dir.join("target.fmu");
    if build {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
        std::fs::copy(user, &dest).map_err(|e| Error::io(&dest, e))?;
        package::build_projectile(dir, opts.fmi_version, Some(scenario), nn, nf, Some(vtk_dir))?;
        package::write_ssd(dir, &sys)?;
    } else if opts.fmus_from.is_some() {
        let same = std::fs::read(user).ok().zip(std::fs::read(&dest).ok());
        if !same.is_some_and(|(a, b)| a == b) {
            return Err(Error::fmu(
                &dest,
                format!(
                    "is not the scenario's target FMU {} (reused FMUs must be built for this case)",
                    user.display()
                ),
            ));
        }
    }
    Ok(sys)
}

fn rigid_wall_system() -> SystemStructure {
    SystemStructure {
        name: "hail".into(),
        system_name: "rigid-wall".into(),
        components: vec![ssp::Component {
            name: "projectile".into(),
            source: "projectile.fmu".into(),
            connectors: Vec::new(),
        }],
        connections: Vec::new(),
    }
}

/// Reused FMUs must be those this case would build: same FMI version, same
/// structural configuration (`resources/config.toml`, `resources/ice.toml`).
fn check_reused(
    opened: &[(String, Fmu)],
    target: Option<&str>,
    scenario: &Scenario,
    opts: &RunOptions,
    vtk_dir: &Path,
) -> Result<()> {
    let fmu_of = |name: &str| opened.iter().find(|(n, _)| n == name).map(|(_, f)| f);
    for (_, fmu) in opened {
        let v = fmu.model_description().fmi_version;
        if v != opts.fmi_version {
            return Err(Error::fmu(
                fmu.path(),
                format!(
                    "is an FMI {v} FMU, the run is FMI {} (build the FMUs with the same --fmi)",
                    opts.fmi_version
                ),
            ));
        }
    }
    let (nn, nf) = match target.and_then(fmu_of) {
        Some(t) => {
            package::interface_size(t.model_description()).map_err(|m| Error::fmu(t.path(), m))?
        }
        None => (4, 1),
    };
    if let Some(p) = fmu_of("projectile") {
        let cfg = mapping::projectile_config(Some(scenario), nn, nf, Some(vtk_dir));
        same_resource(p, "config.toml", &cfg)?;
        same_resource(p, "ice.toml", &scenario.ice_model)?;
    }
    if let Some(s) = fmu_of("sensor") {
        let cfg = mapping::sensor_config(Some(scenario)).map_err(|m| Error::fmu(s.path(), m))?;
        same_resource(s, "config.toml", &cfg)?;
    }
    Ok(())
}

fn same_resource(fmu: &Fmu, name: &str, expected: &Table) -> Result<()> {
    let path: PathBuf = fmu.resources_dir().join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_default();
    let found: Table = toml::from_str(&text).unwrap_or_default();
    if &found == expected {
        return Ok(());
    }
    let key = expected
        .iter()
        .find(|(k, v)| found.get(*k) != Some(*v))
        .map(|(k, _)| k.clone())
        .or_else(|| found.keys().find(|k| !expected.contains_key(*k)).cloned())
        .unwrap_or_default();
    Err(Error::fmu(
        fmu.path(),
        format!(
            "was built for another case: resources/{name} differs at \"{key}\" (a structural field or the VTK output differs; reuse FMUs only across cases that share them, or build them for this case)"
        ),
    ))
}
