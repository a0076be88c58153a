//! THE table from scenario fields to FMU parameter and configuration
//! names — the one place to edit if a unit renames a variable.
//!
//! * [`PROJECTILE_PARAMS`], [`SENSOR_PARAMS`]: scenario field → FMI
//!   parameter (set by name through the model description after
//!   instantiation; a name the FMU lacks is a clear error).
//! * [`ICE_FILE_KEYS`]: ice model file key ← `[ice]` override.
//! * [`BAR_FILE_KEYS`]: bar model file key → `[target]` field.
//! * [`projectile_config`], [`sensor_config`]: the structural
//!   `resources/config.toml` of each FMU.

use toml::{Table, Value};

use crate::cosim::ParamValue;
use crate::scenario::Scenario;

/// How a scenario value becomes an FMU parameter value.
#[derive(Debug, Clone, Copy)]
pub enum Conv {
    Real,
    Int,
    Bool,
    /// A choice mapped to an integer code.
    Code(&'static [(&'static str, i64)]),
}

/// SPH kernel codes of the projectile FMU (`sph.kernel`).
pub const KERNEL_CODES: &[(&str, i64)] = &[("quintic", 0), ("cubic", 1), ("wendland", 2)];
/// Lattice orientation codes of the projectile FMU (`sph.lattice`).
pub const LATTICE_CODES: &[(&str, i64)] =
    &[("oblique", 0), ("diagonal", 1), ("axes", 2), ("relaxed", 3)];
/// Tensile failure model codes of the projectile FMU (`ice.failure_model`).
pub const FAILURE_MODEL_CODES: &[(&str, i64)] =
    &[("tippmann", 0), ("rate-tension", 1), ("crack-time", 2)];
/// Failed-phase codes of the projectile FMU (`ice.failed_phase`).
pub const FAILED_PHASE_CODES: &[(&str, i64)] = &[("fluid", 0), ("drucker-prager", 1)];
/// Failed-point pressure / shear codes of the projectile FMU
/// (`ice.tensile_pressure`, `ice.tensile_shear`).
pub const TENSILE_BEHAVIOUR_CODES: &[(&str, i64)] = &[("brittle", 0), ("ductile", 1)];
/// Symmetry codes of the projectile FMU (`model.symmetry`).
pub const SYMMETRY_CODES: &[(&str, i64)] = &[("none", 0), ("quarter", 1)];
/// Contact footprint codes of the projectile FMU (`contact.footprint`).
pub const FOOTPRINT_CODES: &[(&str, i64)] = &[("point", 0), ("area", 1)];
/// Rigid-wall model codes of the projectile FMU (`contact.wall`).
pub const WALL_CODES: &[(&str, i64)] = &[("penalty", 0), ("mirror", 1)];
/// Far-end codes of the sensor FMU (`bar.far_end`).
pub const FAR_END_CODES: &[(&str, i64)] = &[("free", 0), ("fixed", 1), ("non-reflecting", 2)];

/// (FMU parameter, where the value comes from, conversion) for the projectile.
/// Values named `ice.*` are taken from the *effective* ice model (file +
/// overrides), keyed by the file key in the middle column.
pub const PROJECTILE_PARAMS: &[(&str, Source, Conv)] = &[
    (
        "projectile.diameter_m",
        Source::Scenario("projectile.diameter_m"),
        Conv::Real,
    ),
    (
        "projectile.velocity_mps",
        Source::Scenario("projectile.velocity_mps"),
        Conv::Real,
    ),
    (
        "projectile.impact_angle_deg",
        Source::Scenario("projectile.impact_angle_deg"),
        Conv::Real,
    ),
    (
        "projectile.spacing_m",
        Source::Scenario("projectile.spacing_m"),
        Conv::Real,
    ),
    (
        "projectile.gap_m",
        Source::Scenario("projectile.gap_m"),
        Conv::Real,
    ),
    (
        "sph.kernel",
        Source::Scenario("projectile.kernel"),
        Conv::Code(KERNEL_CODES),
    ),
    (
        "sph.lattice",
        Source::Scenario("projectile.lattice"),
        Conv::Code(LATTICE_CODES),
    ),
    (
        "sph.packing_seed",
        Source::Scenario("projectile.packing_seed"),
        Conv::Int,
    ),
    (
        "sph.av_alpha",
        Source::Scenario("projectile.artificial_viscosity_alpha"),
        Conv::Real,
    ),
    (
        "sph.av_beta",
        Source::Scenario("projectile.artificial_viscosity_beta"),
        Conv::Real,
    ),
    (
        "sph.bulk_viscosity_linear",
        Source::Scenario("projectile.bulk_viscosity_linear"),
        Conv::Real,
    ),
    (
        "sph.bulk_viscosity_quadratic",
        Source::Scenario("projectile.bulk_viscosity_quadratic"),
        Conv::Real,
    ),
    (
        "sph.density_diffusion",
        Source::Scenario("projectile.density_diffusion"),
        Conv::Real,
    ),
    (
        "model.symmetry",
        Source::Scenario("model.symmetry"),
        Conv::Code(SYMMETRY_CODES),
    ),
    (
        "sph.mirror_packing",
        Source::Scenario("model.mirror_packing"),
        Conv::Bool,
    ),
    (
        "contact.footprint",
        Source::Scenario("contact.footprint"),
        Conv::Code(FOOTPRINT_CODES),
    ),
    (
        "contact.wall",
        Source::Scenario("contact.wall"),
        Conv::Code(WALL_CODES),
    ),
    ("ice.E_Pa", Source::IceFile("E"), Conv::Real),
    ("ice.nu", Source::IceFile("nu"), Conv::Real),
    ("ice.rho_kgpm3", Source::IceFile("rho"), Conv::Real),
    ("ice.sigma0_Pa", Source::IceFile("sigma0"), Conv::Real),
    ("ice.p_max_Pa", Source::IceFile("p_max"), Conv::Real),
    (
        "ice.rate_factor_scale",
        Source::IceFile("rate_factor_scale"),
        Conv::Real,
    ),
    ("ice.failure", Source::IceFile("failure"), Conv::Bool),
    ("ice.plasticity", Source::IceFile("plasticity"), Conv::Bool),
    (
        "ice.failure_model",
        Source::IceFile("failure_model"),
        Conv::Code(FAILURE_MODEL_CODES),
    ),
    (
        "ice.fracture_toughness_Pa_sqrt_m",
        Source::IceFile("fracture_toughness"),
        Conv::Real,
    ),
    (
        "ice.crack_speed_mps",
        Source::IceFile("crack_speed"),
        Conv::Real,
    ),
    (
        "ice.crack_length_m",
        Source::IceFile("crack_length"),
        Conv::Real,
    ),
    (
        "ice.failed_phase",
        Source::IceFile("failed_phase"),
        Conv::Code(FAILED_PHASE_CODES),
    ),
    (
        "ice.failed_friction",
        Source::IceFile("failed_friction"),
        Conv::Real,
    ),
    (
        "ice.tensile_pressure",
        Source::IceFile("tensile_pressure"),
        Conv::Code(TENSILE_BEHAVIOUR_CODES),
    ),
    (
        "ice.tensile_shear",
        Source::IceFile("tensile_shear"),
        Conv::Code(TENSILE_BEHAVIOUR_CODES),
    ),
];

/// Projectile parameter switching to the built-in rigid wall.
pub const PROJECTILE_RIGID_WALL: &str = "contact.rigid_wall";
/// Keys of the projectile's `config.toml` for VTK snapshots (structural:
/// written at FMU build time when `output.vtk_interval_s > 0`).
pub const PROJECTILE_CONFIG_VTK_DIR: &str = "vtk_dir";
pub const PROJECTILE_CONFIG_VTK_INTERVAL: &str = "vtk_interval_s";

/// (FMU parameter, scenario `[target]` field, conversion) for the sensor.
/// Unset fields (neither in the scenario nor in the bar model file) keep
/// the FMU's start value.
pub const SENSOR_PARAMS: &[(&str, &str, Conv)] = &[
    ("bar.diameter_m", "diameter_m", Conv::Real),
    ("bar.length_m", "length_m", Conv::Real),
    ("bar.elements_along", "elements_along", Conv::Int),
    ("bar.E_Pa", "E_Pa", Conv::Real),
    ("bar.nu", "nu", Conv::Real),
    ("bar.rho_kgpm3", "rho_kgpm3", Conv::Real),
    ("bar.far_end", "far_end", Conv::Code(FAR_END_CODES)),
    ("gauge.distance_m", "gauge_distance_m", Conv::Real),
    (
        "bar.hourglass_coefficient",
        "hourglass_coefficient",
        Conv::Real,
    ),
    ("bar.dt_safety", "dt_safety", Conv::Real),
];

/// Composite plate (`target.kind = "composite-plate"`): FMI parameter of
/// plate.fmu ← field of `[target.plate]` / `[target.ply]`.
pub const PLATE_PARAMS: &[(&str, &str, Conv)] = &[
    ("plate.length_x_m", "plate.length_x_m", Conv::Real),
    ("plate.length_y_m", "plate.length_y_m", Conv::Real),
    ("plate.ply_thickness_m", "plate.ply_thickness_m", Conv::Real),
    ("plate.dt_safety", "plate.dt_safety", Conv::Real),
    (
        "plate.cohesive_viscosity_s",
        "plate.cohesive_viscosity_s",
        Conv::Real,
    ),
    ("ply.E1_Pa", "ply.E1_Pa", Conv::Real),
    ("ply.E2_Pa", "ply.E2_Pa", Conv::Real),
    ("ply.G12_Pa", "ply.G12_Pa", Conv::Real),
    ("ply.G23_Pa", "ply.G23_Pa", Conv::Real),
    ("ply.nu12", "ply.nu12", Conv::Real),
    ("ply.rho_kgpm3", "ply.rho_kgpm3", Conv::Real),
];

/// Structural `[target.plate]` keys copied into plate.fmu's
/// `resources/config.toml` (the String settings: fmi-export has no String
/// variables, so they are build-time configuration, like the sensor's
/// section divisions).
pub const PLATE_CONFIG_KEYS: &[&str] = &[
    "layup_deg",
    "edges",
    "elements_x",
    "elements_y",
    "elements_per_ply",
    "damage",
    "damaged_hourglass",
    "crack_closure",
    "fibre_shear_alpha",
    "in_situ_strengths",
    "strength_reduction",
    "cohesive",
    "cohesive_strength_reduction",
];

/// Default ply material file of the plate.
pub const PLATE_DEFAULT_MATERIAL: &str = "models/plate/im7-8552.toml";

/// Where a projectile parameter's value comes from.
#[derive(Debug, Clone, Copy)]
pub enum Source {
    /// A scenario field (dotted path).
    Scenario(&'static str),
    /// A key of the effective ice model table.
    IceFile(&'static str),
}

/// Ice model file key ← `[ice]` override field. The scenario applies it
/// when it resolves the effective ice model, so the table lives there
/// (dependencies run one way: mapping → scenario).
pub use crate::scenario::ICE_FILE_KEYS;

/// Bar model file key (dotted) → `[target]` field. The flat scenario names
/// are accepted in the file too.
pub const BAR_FILE_KEYS: &[(&str, &str)] = &[
    ("diameter_m", "diameter_m"),
    ("length_m", "length_m"),
    ("elements_along", "elements_along"),
    ("gauge_distance_m", "gauge_distance_m"),
    ("far_end", "far_end"),
    ("hourglass_coefficient", "hourglass_coefficient"),
    ("dt_safety", "dt_safety"),
    ("material.E_Pa", "E_Pa"),
    ("material.nu", "nu"),
    ("material.rho_kgpm3", "rho_kgpm3"),
    ("E_Pa", "E_Pa"),
    ("nu", "nu"),
    ("rho_kgpm3", "rho_kgpm3"),
    ("section.core", "section_divisions.core"),
    ("section.radial", "section_divisions.radial"),
    ("section_divisions.core", "section_divisions.core"),
    ("section_divisions.radial", "section_divisions.radial"),
];

/// Keys of the projectile's `config.toml` holding the interface sizes.
pub const PROJECTILE_CONFIG_NODES: &str = "surface_nodes";
pub const PROJECTILE_CONFIG_FACETS: &str = "surface_facets";
/// Key of the projectile's `config.toml` holding the effective ice model
/// table (None: not written into the config; the scalar values still go
/// in as parameters).
pub const PROJECTILE_CONFIG_ICE: Option<&str> = Some("ice");

/// Variable names of the interface (docs/interface.md).
pub mod vars {
    pub const SURFACE_X: &str = "surface.x";
    pub const SURFACE_V: &str = "surface.v";
    pub const SURFACE_F: &str = "surface.f";
    pub const SURFACE_FACETS: &str = "surface.facets";
    pub const CONTACT_FORCE: &str = "contact.force_N";
    /// The projectile's failed mass fraction (forces.csv `failed_fraction`).
    pub const FAILED_FRACTION: &str = "particles.failed_fraction";
    pub const GAUGE_FORCE: &str = "gauge.force_N";
    pub const INTERFACE_FORCE: &str = "interface.force_N";
    /// Optional target output: the longest communication step the target
    /// can be coupled at (docs/interface.md); the run refuses a coarser
    /// `coupling.step_s`.
    pub const MAX_COMMUNICATION_STEP: &str = "target.max_communication_step_s";
    /// Optional projectile outputs recorded in summary.json when present.
    pub const PARTICLES: &[&str] = &["particles.count", "sph.particles", "particles"];
    /// Optional projectile output: SPH steps taken (summary.json `projectile_steps`).
    pub const SPH_STEPS: &[&str] = &["sph.steps"];
    /// Optional projectile output: mean neighbours in the kernel support.
    pub const SPH_NEIGHBOURS: &[&str] = &["sph.neighbours_mean"];
    /// Optional projectile output: its worker threads (for the per-core throughput).
    pub const SPH_THREADS: &[&str] = &["sph.threads"];
    /// Optional sensor outputs/parameters recorded as the element count.
    pub const ELEMENTS: &[&str] = &["elements", "bar.elements"];
    /// Prefix of energy outputs (`energy.*_J`).
    pub const ENERGY_PREFIX: &str = "energy.";
    /// A unit's total energy, used alone when present.
    pub const ENERGY_TOTAL: &str = "energy.total_J";
    /// Energy outputs that are work done on the unit (subtracted in the balance).
    pub const ENERGY_WORK_MARK: &str = "external_work";
    /// Energy outputs that are derived (reference values, residuals) and
    /// left out of the balance.
    pub const ENERGY_DERIVED_MARKS: &[&str] = &["initial", "numerical_loss", "error", "residual"];
}

fn num(v: &Value) -> Option<f64> {
    v.as_float().or_else(|| v.as_integer().map(|i| i as f64))
}

/// Value of a scenario field by dotted path from the resolved scenario.
fn scenario_value(s: &Scenario, path: &str) -> Option<Value> {
    let t = Value::try_from(&s.file).ok()?;
    let mut cur = &t;
    for p in path.split('.') {
        cur = cur.get(p)?;
    }
    Some(cur.clone())
}

fn convert(name: &str, v: &Value, conv: Conv) -> Result<ParamValue, String> {
    match conv {
        Conv::Real => num(v).map(ParamValue::Real),
        Conv::Int => v.as_integer().map(ParamValue::Int),
        Conv::Bool => v.as_bool().map(ParamValue::Bool),
        Conv::Code(codes) => v.as_str().and_then(|s| {
            let n = normalise(s);
            codes
                .iter()
                .find(|(k, _)| normalise(k) == n)
                .map(|&(_, c)| ParamValue::Int(c))
        }),
    }
    .ok_or_else(|| format!("cannot convert {v} for FMU parameter {name}"))
}

fn normalise(s: &str) -> String {
    s.chars()
        .filter(|c| c.is_ascii_alphanumeric())
        .collect::<String>()
        .to_ascii_lowercase()
}

/// The projectile's parameters for a scenario.
pub fn projectile_params(s: &Scenario) -> Result<Vec<(String, ParamValue)>, String> {
    let mut out = Vec::new();
    for &(name, src, conv) in PROJECTILE_PARAMS {
        let v = match src {
            Source::Scenario(p) => scenario_value(s, p),
            Source::IceFile(k) => s.ice_model.get(k).cloned(),
        };
        let Some(v) = v else {
            return Err(format!(
                "no value for FMU parameter {name} ({src:?}) in the scenario or the ice model file"
            ));
        };
        out.push((name.to_string(), convert(name, &v, conv)?));
    }
    out.push((
        PROJECTILE_RIGID_WALL.to_string(),
        ParamValue::Bool(s.file.target.kind == "rigid-wall"),
    ));
    Ok(out)
}

/// The effective `[target]` values: scenario field, else bar model file.
pub fn target_values(s: &Scenario) -> Result<Table, String> {
    let mut t = Table::new();
    if let Some(bar) = &s.bar_model {
        let mut flat = Vec::new();
        flatten(bar, "", &mut flat);
        for (k, v) in flat {
            let Some(&(_, field)) = BAR_FILE_KEYS.iter().find(|(fk, _)| *fk == k) else {
                return Err(format!(
                    "bar model file {}: unknown key \"{k}\" (known: {})",
                    s.bar_model_path
                        .as_ref()
                        .map(|p| p.display().to_string())
                        .unwrap_or_default(),
                    BAR_FILE_KEYS
                        .iter()
                        .map(|k| k.0)
                        .collect::<Vec<_>>()
                        .join(", ")
                ));
            };
            insert_dotted(&mut t, field, v);
        }
    }
    if let Ok(Value::Table(target)) = Value::try_from(&s.file.target) {
        let mut flat = Vec::new();
        flatten(&target, "", &mut flat);
        for (k, v) in flat {
            if k != "kind" && k != "model" && k != "fmu" {
                insert_dotted(&mut t, &k, v);
            }
        }
    }
    Ok(t)
}

fn flatten(t: &Table, prefix: &str, out: &mut Vec<(String, Value)>) {
    for (k, v) in t {
        let p = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            Value::Table(sub) => flatten(sub, &p, out),
            v => out.push((p, v.clone())),
        }
    }
}

fn insert_dotted(t: &mut Table, path: &str, v: Value) {
    match path.split_once('.') {
        None => {
            t.insert(path.to_string(), v);
        }
        Some((a, rest)) => {
            let e = t
                .entry(a.to_string())
                .or_insert_with(|| Value::Table(Table::new()));
            if let Value::Table(sub) = e {
                insert_dotted(sub, rest, v);
            }
        }
    }
}

/// The sensor's parameters (only those given by the scenario or bar file).
pub fn sensor_params(s: &Scenario) -> Result<Vec<(String, ParamValue)>, String> {
    let t = target_values(s)?;
    let mut out = Vec::new();
    for &(name, field, conv) in SENSOR_PARAMS {
        if let Some(v) = t.get(field) {
            out.push((name.to_string(), convert(name, v, conv)?));
        }
    }
    Ok(out)
}

/// The sensor's `resources/config.toml` (structural: the section mesh).
pub fn sensor_config(s: Option<&Scenario>) -> Result<Table, String> {
    let mut cfg = Table::new();
    if let Some(s) = s {
        let t = target_values(s)?;
        if let Some(Value::Table(sd)) = t.get("section_divisions") {
            let mut sec = Table::new();
            for k in ["core", "radial"] {
                if let Some(v) = sd.get(k) {
                    sec.insert(k.into(), v.clone());
                }
            }
            cfg.insert("section_divisions".into(), Value::Table(sec));
        }
        // the bar's quarter mesh with symmetry conditions
        if s.file.model.symmetry == "quarter" {
            cfg.insert("symmetry".into(), Value::String("quarter".into()));
        }
    }
    Ok(cfg)
}

/// The plate's parameters (only those given by the scenario).
pub fn plate_params(s: &Scenario) -> Result<Vec<(String, ParamValue)>, String> {
    let t = &s.file.target;
    let mut out = Vec::new();
    for &(name, field, conv) in PLATE_PARAMS {
        let (table, key) = field.split_once('.').expect("dotted");
        let src = if table == "plate" { &t.plate } else { &t.ply };
        if let Some(v) = src.as_ref().and_then(|x| x.get(key)) {
            out.push((name.to_string(), convert(name, v, conv)?));
        }
    }
    Ok(out)
}

/// The plate's `resources/config.toml`: the structural `[target.plate]`
/// keys and `[material]`, the ply material file (`target.plate.material`,
/// relative to the scenario file or the repository) as a table.
pub fn plate_config(s: Option<&Scenario>) -> Result<Table, String> {
    let mut cfg = Table::new();
    let plate = s
        .and_then(|s| s.file.target.plate.clone())
        .unwrap_or_default();
    for k in PLATE_CONFIG_KEYS {
        if let Some(v) = plate.get(*k) {
            cfg.insert((*k).into(), v.clone());
        }
    }
    let rel = plate
        .get("material")
        .and_then(|v| v.as_str())
        .unwrap_or(PLATE_DEFAULT_MATERIAL)
        .to_string();
    let base = s.and_then(|s| s.path.as_ref()).and_then(|p| p.parent());
    let path = crate::scenario::find_file(&rel, base).ok_or_else(|| {
        format!("target.plate.material: ply material file \"{rel}\" not found (looked relative to the scenario file and the repository)")
    })?;
    let text = std::fs::read_to_string(&path)
        .map_err(|e| format!("target.plate.material: {}: {e}", path.display()))?;
    let mat: Table = toml::from_str(&text)
        .map_err(|e| format!("target.plate.material: {}: {}", path.display(), e.message()))?;
    cfg.insert("material".into(), Value::Table(mat));
    Ok(cfg)
}

/// The projectile's `resources/config.toml`: interface sizes from the
/// target's model description, the effective ice model (if
/// [`PROJECTILE_CONFIG_ICE`] names a key) and, when the scenario's
/// `output.vtk_interval_s > 0`, the VTK snapshot directory `vtk_dir`.
pub fn projectile_config(
    s: Option<&Scenario>,
    nodes: usize,
    facets: usize,
    vtk_dir: Option<&std::path::Path>,
) -> Table {
    let mut cfg = Table::new();
    cfg.insert(PROJECTILE_CONFIG_NODES.into(), Value::Integer(nodes as i64));
    cfg.insert(
        PROJECTILE_CONFIG_FACETS.into(),
        Value::Integer(facets as i64),
    );
    if let (Some(key), Some(s)) = (PROJECTILE_CONFIG_ICE, s) {
        cfg.insert(key.into(), Value::Table(s.ice_model.clone()));
    }
    if let (Some(s), Some(dir)) = (s, vtk_dir) {
        if let Some(dt) = s.file.output.vtk_interval_s.filter(|&dt| dt > 0.0) {
            cfg.insert(
                PROJECTILE_CONFIG_VTK_DIR.into(),
                Value::String(dir.display().to_string()),
            );
            cfg.insert(PROJECTILE_CONFIG_VTK_INTERVAL.into(), Value::Float(dt));
        }
    }
    cfg
}

/// Elements of the bar from its mesh fields (when the FMU does not report
/// it; the memory estimate): `elements_along × (core² + 4 core radial)`,
/// the sensor FMU's section mesh (defaults 232, 4, 4).
pub fn estimate_elements(s: &Scenario) -> Option<u64> {
    let t = target_values(s).ok()?;
    let along = t
        .get("elements_along")
        .and_then(|v| v.as_integer())
        .unwrap_or(232);
    let (core, radial) = match t.get("section_divisions") {
        Some(Value::Table(sd)) => (
            sd.get("core").and_then(|v| v.as_integer()).unwrap_or(4),
            sd.get("radial").and_then(|v| v.as_integer()).unwrap_or(4),
        ),
        _ => (4, 4),
    };
    Some((along * (core * core + 4 * core * radial)) as u64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Override;

    fn lattice_param(overrides: &[&str]) -> ParamValue {
        projectile_param(overrides, "sph.lattice")
    }

    fn projectile_param(overrides: &[&str], name: &str) -> ParamValue {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let ov: Vec<Override> = overrides
            .iter()
            .map(|s| Override::parse(s).unwrap())
            .collect();
        let s = Scenario::load(&root.join("models/scenarios/rigid-wall.toml"), &ov).unwrap();
        projectile_params(&s)
            .unwrap()
            .into_iter()
            .find(|(n, _)| n == name)
            .unwrap_or_else(|| panic!("{name} is passed to the projectile"))
            .1
    }

    #[test]
    fn footprint_choice_reaches_the_projectile_as_its_code() {
        let f = |o: &[&str]| projectile_param(o, "contact.footprint");
        assert_eq!(f(&[]), ParamValue::Int(0));
        assert_eq!(f(&["contact.footprint=area"]), ParamValue::Int(1));
        assert_eq!(f(&["contact.footprint=point"]), ParamValue::Int(0));
    }

    #[test]
    fn wall_choice_reaches_the_projectile_as_its_code() {
        let f = |o: &[&str]| projectile_param(o, "contact.wall");
        assert_eq!(f(&[]), ParamValue::Int(0));
        assert_eq!(f(&["contact.wall=mirror"]), ParamValue::Int(1));
        assert_eq!(f(&["contact.wall=penalty"]), ParamValue::Int(0));
    }

    #[test]
    fn lattice_choice_reaches_the_projectile_as_its_code() {
        assert_eq!(lattice_param(&[]), ParamValue::Int(0));
        assert_eq!(
            lattice_param(&["projectile.lattice=diagonal"]),
            ParamValue::Int(1)
        );
        assert_eq!(
            lattice_param(&["projectile.lattice=axes"]),
            ParamValue::Int(2)
        );
        assert_eq!(
            lattice_param(&["projectile.lattice=relaxed"]),
            ParamValue::Int(3)
        );
    }

    #[test]
    fn packing_seed_reaches_the_projectile() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let seed = |ov: &[&str]| {
            let ov: Vec<Override> = ov.iter().map(|s| Override::parse(s).unwrap()).collect();
            let s = Scenario::load(&root.join("models/scenarios/rigid-wall.toml"), &ov).unwrap();
            projectile_params(&s)
                .unwrap()
                .into_iter()
                .find(|(n, _)| n == "sph.packing_seed")
                .expect("sph.packing_seed is passed to the projectile")
                .1
        };
        assert_eq!(seed(&[]), ParamValue::Int(0));
        assert_eq!(seed(&["projectile.packing_seed=42"]), ParamValue::Int(42));
    }

    #[test]
    fn artificial_viscosity_reaches_the_projectile_and_defaults_to_zero() {
        let f = |o: &[&str], name: &str| projectile_param(o, name);
        assert_eq!(f(&[], "sph.av_alpha"), ParamValue::Real(0.0));
        assert_eq!(f(&[], "sph.av_beta"), ParamValue::Real(0.0));
        let o = [
            "projectile.artificial_viscosity_alpha=1",
            "projectile.artificial_viscosity_beta=2",
        ];
        assert_eq!(f(&o, "sph.av_alpha"), ParamValue::Real(1.0));
        assert_eq!(f(&o, "sph.av_beta"), ParamValue::Real(2.0));
    }

    #[test]
    fn bulk_viscosity_reaches_the_projectile_and_defaults_to_zero() {
        let f = |o: &[&str], name: &str| projectile_param(o, name);
        assert_eq!(f(&[], "sph.bulk_viscosity_linear"), ParamValue::Real(0.0));
        assert_eq!(
            f(&[], "sph.bulk_viscosity_quadratic"),
            ParamValue::Real(0.0)
        );
        let o = [
            "projectile.bulk_viscosity_linear=0.06",
            "projectile.bulk_viscosity_quadratic=1.2",
        ];
        assert_eq!(f(&o, "sph.bulk_viscosity_linear"), ParamValue::Real(0.06));
        assert_eq!(f(&o, "sph.bulk_viscosity_quadratic"), ParamValue::Real(1.2));
        // out of range: a clear error naming the field
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let ov = [Override::parse("projectile.bulk_viscosity_linear=2").unwrap()];
        let e = Scenario::load(&root.join("models/scenarios/rigid-wall.toml"), &ov).unwrap_err();
        assert!(
            format!("{e:#}").contains("projectile.bulk_viscosity_linear"),
            "{e:#}"
        );
    }

    #[test]
    fn density_diffusion_reaches_the_projectile_and_defaults_to_zero() {
        let f = |o: &[&str], name: &str| projectile_param(o, name);
        assert_eq!(f(&[], "sph.density_diffusion"), ParamValue::Real(0.0));
        let o = ["projectile.density_diffusion=0.1"];
        assert_eq!(f(&o, "sph.density_diffusion"), ParamValue::Real(0.1));
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let ov = [Override::parse("projectile.density_diffusion=1.5").unwrap()];
        let e = Scenario::load(&root.join("models/scenarios/rigid-wall.toml"), &ov).unwrap_err();
        assert!(
            format!("{e:#}").contains("projectile.density_diffusion"),
            "{e:#}"
        );
    }
}
