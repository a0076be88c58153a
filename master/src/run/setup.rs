//! Stage 3 of a run: instantiate the units and set their parameters
//! ([`instantiate`]), then build the execution and its observers and
//! initialise ([`initialise`]; a resumed run restores its checkpoint here).
//! Every error of this stage is an input error.

use std::collections::{BTreeMap, HashMap};

use fmi_export::{Causality, VarType};

use super::files::{write_json, CouplingRecord, RunRecord, RunTimeRecord};
use super::fmus::Fmus;
use super::input;
use super::plan::Case;
use crate::checkpoint::{self, RunControl};
use crate::cosim::observers::{Column, CsvObserver, SummaryObserver};
use crate::cosim::{
    Execution, FixedStepGaussSeidel, FixedStepJacobi, FmuSlave, Observer, ParamValue, VarRef,
};
use crate::error::{Error, Result};
use crate::fmu::ModelDescription;
use crate::mapping::{self, vars};
use crate::pressure::PressureMapObserver;
use crate::scenario::Scenario;
use crate::ssp::SystemStructure;

/// The instantiated units, their parameters set.
pub(super) struct Units {
    system: SystemStructure,
    target: Option<&'static str>,
    /// (unit, slave, step multiple), in the system's order.
    slaves: Vec<(String, FmuSlave, u64)>,
    /// Every scalar `energy.*` variable (energy.csv columns).
    energy_cols: Vec<(String, String)>,
    /// The signed terms of the energy balance.
    energy_balance: Vec<(String, String, f64)>,
    particles_var: Option<(String, String)>,
    elements_var: Option<(String, String)>,
    /// The projectile's `sph.steps`, `sph.threads`, `sph.neighbours_mean`.
    sph_vars: [Option<(String, String)>; 3],
    /// The target's scalar Real outputs (energies aside: energy.csv has
    /// them), recorded at the end in summary.json `target_outputs`.
    target_scalars: Vec<String>,
}

/// The projectile's throughput outputs (`sph.steps`, `sph.threads`,
/// `sph.neighbours_mean`), for the run's own throughput in summary.json.
#[derive(Debug, Default, Clone, Copy)]
pub(super) struct SphRefs {
    pub steps: Option<VarRef>,
    pub threads: Option<VarRef>,
    pub neighbours: Option<VarRef>,
    /// The projectile's `momentum.x_Ns` (tangential impulse of an oblique
    /// impact).
    pub momentum_x: Option<VarRef>,
}

/// `x` of a watched count-like output, when finite and >= 0.
pub(super) fn count(r: Option<VarRef>, exec: &Execution) -> Option<u64> {
    r.map(|r| exec.value(r).scalar())
        .filter(|x| x.is_finite() && *x >= 0.0)
        .map(|x| x as u64)
}

/// What is read from the target at the end of a run: its scalar outputs,
/// and a plate's damage map and size (any target offering them).
#[derive(Debug, Default)]
pub(super) struct TargetRefs {
    pub scalars: Vec<(String, VarRef)>,
    pub damage_map: Option<VarRef>,
    pub plate_size: Vec<VarRef>,
}

/// The observers of a run.
pub(super) struct Observers {
    pub forces: CsvObserver,
    pub energy: CsvObserver,
    pub pressure: Option<PressureMapObserver>,
    pub summary: SummaryObserver,
}

impl Observers {
    pub fn observe(&mut self, exec: &mut Execution) -> Result<()> {
        self.forces.observe(exec)?;
        self.energy.observe(exec)?;
        if let Some(p) = &mut self.pressure {
            p.observe(exec)?;
        }
        self.summary.observe(exec)
    }

    /// The observers a checkpoint saves and restores.
    pub fn for_checkpoint(&mut self) -> checkpoint::Observers<'_> {
        checkpoint::Observers {
            forces: &mut self.forces,
            energy: &mut self.energy,
            pressure: self.pressure.as_mut(),
            summary: &mut self.summary,
        }
    }
}

/// Sizes of the models, for the summary.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Counts {
    pub particles: Option<u64>,
    pub elements: Option<u64>,
    pub surface_nodes: Option<u64>,
}

/// An initialised execution and its observers.
pub(super) struct Running {
    pub exec: Execution,
    pub observers: Observers,
    pub counts: Counts,
    pub target_refs: TargetRefs,
    pub sph: SphRefs,
}

/// Check the system against the model descriptions, instantiate every
/// unit, set its parameters (mapping.rs) and write `DIR/parameters.json`
/// and `DIR/scenario.toml`.
pub(super) fn instantiate(case: &Case, scenario: &Scenario, fmus: Fmus) -> Result<Units> {
    let f = &scenario.file;
    let Fmus {
        system,
        target,
        opened,
    } = fmus;
    let mds: HashMap<String, &ModelDescription> = opened
        .iter()
        .map(|(n, f)| (n.clone(), f.model_description()))
        .collect();
    system.check_against(&mds)?;
    drop(mds);
    let mut units = Units {
        system,
        target,
        slaves: Vec::new(),
        energy_cols: Vec::new(),
        energy_balance: Vec::new(),
        particles_var: None,
        elements_var: None,
        sph_vars: [None, None, None],
        target_scalars: Vec::new(),
    };
    for (n, fmu) in &opened {
        let md = fmu.model_description();
        for v in all_energy_vars(md) {
            units.energy_cols.push((n.clone(), v));
        }
        for (v, sign) in energy_terms(md) {
            units.energy_balance.push((n.clone(), v, sign));
        }
        if n == "projectile" {
            units.particles_var =
                first_var(md, vars::PARTICLES).map(|v| (n.clone(), v.to_string()));
            units.sph_vars = [vars::SPH_STEPS, vars::SPH_THREADS, vars::SPH_NEIGHBOURS]
                .map(|names| first_var(md, names).map(|v| (n.clone(), v.to_string())));
        } else {
            units.elements_var = first_var(md, vars::ELEMENTS).map(|v| (n.clone(), v.to_string()));
        }
        if Some(n.as_str()) == target {
            units.target_scalars = md
                .variables
                .iter()
                .filter(|v| {
                    v.ty == VarType::Real
                        && v.len == 1
                        && matches!(v.causality, Causality::Output)
                        && !v.name.starts_with(vars::ENERGY_PREFIX)
                })
                .map(|v| v.name.clone())
                .collect();
        }
    }
    let mut record = RunRecord {
        parameters: BTreeMap::new(),
        coupling: CouplingRecord {
            algorithm: f.coupling.algorithm.clone(),
            step_s: f.coupling.step_s,
            multiples: BTreeMap::new(),
        },
        run: RunTimeRecord {
            end_time_s: f.run.end_time_s,
        },
    };
    for (name, fmu) in opened {
        let mut slave = FmuSlave::new(fmu, &name).map_err(input)?;
        let params = match name.as_str() {
            "projectile" => mapping::projectile_params(scenario),
            "sensor" => mapping::sensor_params(scenario),
            "plate" => mapping::plate_params(scenario),
            _ => Ok(Vec::new()),
        }
        .map_err(|m| Error::fmu(slave.fmu().path(), m))?;
        for (p, v) in &params {
            slave.set_parameter(p, *v).map_err(input)?;
        }
        let multiple = if name == "projectile" {
            f.coupling.projectile_multiple as u64
        } else {
            f.coupling.target_multiple as u64
        };
        record.parameters.insert(
            name.clone(),
            params
                .iter()
                .map(|(k, v)| (k.clone(), param_json(*v)))
                .collect(),
        );
        record.coupling.multiples.insert(name.clone(), multiple);
        units.slaves.push((name, slave, multiple));
    }
    write_json(&case.out.join("parameters.json"), &record)?;
    let sc_path = case.out.join("scenario.toml");
    std::fs::write(
        &sc_path,
        format!(
            "# The scenario of this run with every default filled in (from {}).\n{}",
            scenario
                .path
                .as_ref()
                .map(|p| p.display().to_string())
                .unwrap_or_else(|| "defaults".into()),
            scenario.resolved_toml()
        ),
    )
    .map_err(|e| Error::io(&sc_path, e))?;
    Ok(units)
}

/// Build the execution (algorithm, slaves, connections) and its
/// observers, initialise, and restore the checkpoint of a resumed run.
pub(super) fn initialise(
    case: &Case,
    scenario: &Scenario,
    units: Units,
    ctl: &RunControl,
) -> Result<Running> {
    let f = &scenario.file;
    let alg: Box<dyn crate::cosim::Algorithm> = match f.coupling.algorithm.as_str() {
        "jacobi" => Box::new(FixedStepJacobi),
        _ => Box::new(FixedStepGaussSeidel::new(Vec::new())),
    };
    let mut exec = Execution::new(case.clock, alg);
    for (_, slave, multiple) in units.slaves {
        exec.add_slave(Box::new(slave), multiple)?;
    }
    for c in &units.system.connections {
        exec.connect(
            (&c.start_element, &c.start_connector),
            (&c.end_element, &c.end_connector),
        )?;
    }
    let mut observers = observers(
        case,
        scenario,
        &exec,
        units.target,
        &units.energy_cols,
        units.energy_balance,
    );
    if let Some(p) = &mut observers.pressure {
        p.start(&mut exec)?;
    }
    observers.forces.start(&mut exec)?;
    observers.energy.start(&mut exec)?;
    observers.summary.start(&mut exec)?;
    let particles_ref = units
        .particles_var
        .and_then(|(s, v)| exec.var_ref(&s, &v).ok());
    let elements_ref = units
        .elements_var
        .and_then(|(s, v)| exec.var_ref(&s, &v).ok());
    let [steps, threads, neighbours] = units
        .sph_vars
        .map(|v| v.and_then(|(s, v)| exec.var_ref(&s, &v).ok()));
    let momentum_x = exec.var_ref("projectile", "momentum.x_Ns").ok();
    let sph = SphRefs {
        steps,
        threads,
        neighbours,
        momentum_x,
    };
    for r in [
        particles_ref,
        elements_ref,
        steps,
        threads,
        neighbours,
        momentum_x,
    ]
    .into_iter()
    .flatten()
    {
        exec.watch(r);
    }
    let mut target_refs = TargetRefs::default();
    if let Some(t) = units.target {
        target_refs.scalars = units
            .target_scalars
            .iter()
            .filter_map(|n| exec.var_ref(t, n).ok().map(|r| (n.clone(), r)))
            .collect();
        target_refs.damage_map = exec.var_ref(t, "plate.damage_map").ok();
        target_refs.plate_size = [
            "plate.length_x_m",
            "plate.length_y_m",
            "plate.ply_thickness_m",
        ]
        .iter()
        .filter_map(|n| exec.var_ref(t, n).ok())
        .collect();
    }
    let watched = target_refs.scalars.iter().map(|(_, r)| *r);
    for r in watched
        .chain(target_refs.damage_map)
        .chain(target_refs.plate_size.iter().copied())
        .collect::<Vec<_>>()
    {
        exec.watch(r);
    }

    exec.initialize(0, Some(f.run.end_time_s)).map_err(input)?;
    // a scalar output of the target, so watched above with the others
    if let Some((_, r)) = target_refs
        .scalars
        .iter()
        .find(|(n, _)| n == vars::MAX_COMMUNICATION_STEP)
    {
        check_coupling_step(case, scenario, exec.value(*r).scalar())?;
    }
    let counts = Counts {
        particles: count(particles_ref, &exec),
        // the modelled elements: a quarter bar models a quarter of them
        // (its section has an even core, so the quarter is exact)
        elements: count(elements_ref, &exec).or_else(|| {
            let copies = if f.model.symmetry == "quarter" { 4 } else { 1 };
            (f.target.kind == "pressure-bar")
                .then(|| mapping::estimate_elements(scenario).map(|e| e / copies))
                .flatten()
        }),
        surface_nodes: units
            .target
            .and_then(|t| exec.var_ref(t, vars::SURFACE_X).ok())
            .map(|r| exec.info(r).len as u64 / 3),
    };
    // Resuming: the units' states, buffers and observers of the checkpoint.
    if let Some(ck) = &ctl.resume {
        ck.restore(&mut exec, observers.for_checkpoint())
            .map_err(input)?;
    }
    Ok(Running {
        exec,
        observers,
        counts,
        target_refs,
        sph,
    })
}

/// Refuse a target communication step (`coupling.step_s` times
/// `coupling.target_multiple`) longer than the target's own
/// `target.max_communication_step_s` (docs/interface.md): a contact force
/// held over more of the target's fastest mode than that rings it
/// (docs/validation/plate.md, "The stone no coarser than the plate, and the
/// coupling step": at 0.2 us the 0.5 mm plies' 0.57 us mode damages
/// 80-230 times the area it damages at 0.1 us).
fn check_coupling_step(case: &Case, scenario: &Scenario, max_s: f64) -> Result<()> {
    let f = &scenario.file;
    let step = case.clock.base_step_s * f.coupling.target_multiple as f64;
    if !(max_s.is_finite() && max_s > 0.0) || step <= max_s * (1.0 + 1e-9) {
        return Ok(());
    }
    let given = if f.coupling.target_multiple > 1 {
        format!(
            "{:e} s x coupling.target_multiple {} = {step:e} s",
            f.coupling.step_s, f.coupling.target_multiple
        )
    } else {
        format!("{:e} s", f.coupling.step_s)
    };
    Err(Error::Scenario {
        origin: "scenario".into(),
        field: "coupling.step_s".into(),
        message: format!(
            "{given} is longer than the target's target.max_communication_step_s = {max_s:.4e} s \
             (plate: a fifth of a ply element's through-thickness period): a contact force held that long \
             rings the target and over-predicts its damage (docs/validation/plate.md, \"The stone no coarser \
             than the plate, and the coupling step\"); allowed: a target step of at most {max_s:.4e} s"
        ),
    })
}

/// forces.csv, energy.csv, the pressure map (targets with a surface) and
/// the statistics of summary.json.
fn observers(
    case: &Case,
    scenario: &Scenario,
    exec: &Execution,
    target: Option<&str>,
    energy_cols: &[(String, String)],
    energy_balance: Vec<(String, String, f64)>,
) -> Observers {
    let out = &case.out;
    let contact = ("projectile", vars::CONTACT_FORCE);
    let gauge = match target {
        Some(t) if exec.var_ref(t, vars::GAUGE_FORCE).is_ok() => (t, vars::GAUGE_FORCE),
        Some(t) => (t, vars::INTERFACE_FORCE),
        None => contact,
    };
    let var = |(slave, var): (&str, &str)| Column::Var {
        slave: slave.into(),
        var: var.into(),
    };
    let mut force_headers = vec!["contact_force_N".to_string(), "gauge_force_N".to_string()];
    let mut force_cols = vec![var(contact), var(gauge)];
    // the stone's failed mass fraction, where the projectile reports it
    // (every projectile.fmu of this repository does)
    if exec.var_ref("projectile", vars::FAILED_FRACTION).is_ok() {
        force_headers.push("failed_fraction".into());
        force_cols.push(var(("projectile", vars::FAILED_FRACTION)));
    }
    let forces = CsvObserver::new(
        &out.join("forces.csv"),
        force_headers,
        force_cols,
        case.csv_ticks,
    );
    let mut headers: Vec<String> = energy_cols
        .iter()
        .map(|(s, v)| format!("{s}.{v}"))
        .collect();
    headers.push("total_J".into());
    let mut cols: Vec<Column> = energy_cols.iter().map(|(s, v)| var((s, v))).collect();
    cols.push(Column::Sum(energy_balance.clone()));
    let energy = CsvObserver::new(&out.join("energy.csv"), headers, cols, case.csv_ticks);
    let pressure = target
        .filter(|t| {
            exec.var_ref(t, vars::SURFACE_X).is_ok()
                && exec.var_ref(t, vars::SURFACE_FACETS).is_ok()
                && exec.var_ref("projectile", vars::SURFACE_F).is_ok()
        })
        .map(|t| {
            PressureMapObserver::new(
                &out.join("pressure_map.csv"),
                t,
                scenario.file.output.pressure_rings.map(|n| n as usize),
                case.csv_ticks,
            )
        });
    Observers {
        forces,
        energy,
        pressure,
        summary: SummaryObserver::new(contact, gauge, energy_balance),
    }
}

/// Energy balance terms of a unit with their signs: `energy.total_J`
/// alone if present; else every Real scalar `energy.*` output, external
/// work counted negative, derived values (initial, residuals) left out.
/// The sum over all units is constant for an exact method: the work one
/// unit does on another appears in both with opposite signs.
fn energy_terms(md: &ModelDescription) -> Vec<(String, f64)> {
    let energy: Vec<&str> = md
        .variables
        .iter()
        .filter(|v| {
            v.name.starts_with(vars::ENERGY_PREFIX)
                && v.ty == VarType::Real
                && v.len == 1
                && matches!(v.causality, Causality::Output | Causality::Local)
        })
        .map(|v| v.name.as_str())
        .collect();
    if energy.contains(&vars::ENERGY_TOTAL) {
        return vec![(vars::ENERGY_TOTAL.to_string(), 1.0)];
    }
    energy
        .into_iter()
        .filter(|n| !vars::ENERGY_DERIVED_MARKS.iter().any(|m| n.contains(m)))
        .map(|n| {
            let sign = if n.contains(vars::ENERGY_WORK_MARK) {
                -1.0
            } else {
                1.0
            };
            (n.to_string(), sign)
        })
        .collect()
}

fn all_energy_vars(md: &ModelDescription) -> Vec<String> {
    md.variables
        .iter()
        .filter(|v| v.name.starts_with(vars::ENERGY_PREFIX) && v.ty == VarType::Real && v.len == 1)
        .map(|v| v.name.clone())
        .collect()
}

fn first_var<'a>(md: &ModelDescription, names: &[&'a str]) -> Option<&'a str> {
    names.iter().copied().find(|n| md.variable(n).is_some())
}

fn param_json(v: ParamValue) -> serde_json::Value {
    match v {
        ParamValue::Real(x) => serde_json::json!(x),
        ParamValue::Int(x) => serde_json::json!(x),
        ParamValue::Bool(x) => serde_json::json!(x),
    }
}
