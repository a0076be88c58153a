//! `hail run`: scenario → FMUs → system → algorithm → observers → outputs.
//!
//! ```text
//! Scenario ──package::build──> DIR/fmus/{projectile,sensor}.fmu + system.ssd
//!          ──Fmu::open + FmuSlave::new + set parameters (mapping.rs)──> slaves
//! system.ssd ──check_against(model descriptions)──> Execution::connect
//! Execution::initialize ── loop { step; observers } ── terminate
//! DIR/forces.csv, DIR/energy.csv (renamed into place), DIR/summary.json (last)
//! ```
//!
//! Everything that can be wrong with the input (scenario, FMUs, system,
//! parameters, initialisation) fails before the first step with an
//! [`ErrorKind::Input`] error and writes no outputs. A failure while
//! stepping (an FMU error, a non-finite output) ends the run: the partial
//! CSV files are kept, `summary.json` has `status = "failed"`, the error,
//! the time, the unit and the quantity, and `incomplete = true`; the file
//! `DIR/INCOMPLETE` marks the directory.
//!
//! Rigid wall (`target.kind = "rigid-wall"`): only the projectile FMU runs
//! (`contact.rigid_wall = true`); the wall is an ideal load cell, so the
//! `gauge_force_N` column repeats the contact force.
//!
//! Same input → same output: the execution order is fixed and times are
//! integer ticks; every file except `summary.json`'s `wall_time_s` is
//! bit-for-bit reproducible when the units are.

use std::collections::{BTreeMap, HashMap};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

use fmi_export::{Causality, VarType};
use serde::{Deserialize, Serialize};

use crate::checkpoint;
use crate::cosim::observers::{Column, CsvObserver, Stats, SummaryObserver};
use crate::cosim::{Clock, Execution, FixedStepGaussSeidel, FixedStepJacobi, FmuSlave, Observer};
use crate::error::{Error, ErrorKind, Result};
use crate::figures;
use crate::fmu::{FmiVersion, Fmu, ModelDescription};
use crate::mapping::{self, vars};
use crate::package;
use crate::pressure::PressureMapObserver;
use crate::scenario::Scenario;
use crate::ssp::{self, SystemStructure};

/// Files of a run directory that a new run removes first (outputs of an
/// earlier run must not pass for this one's).
pub const OUTPUT_FILES: &[&str] = &[
    "summary.json",
    "forces.csv",
    "energy.csv",
    "pressure_map.csv",
    "scenario.toml",
    "force.png",
    "energy.png",
    "pressure_map.png",
    "report.md",
    "report.html",
    "INCOMPLETE",
];

/// Options of a run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    pub out: PathBuf,
    /// Show a progress bar on stderr (only if stderr is a terminal).
    pub progress: bool,
    /// FMI version of the FMUs built for the run.
    pub fmi_version: FmiVersion,
}

/// Where a failed run stopped.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Failure {
    pub time_s: f64,
    pub unit: String,
    pub message: String,
}

/// `summary.json`.
#[allow(non_snake_case)]
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// "completed" or "failed".
    pub status: String,
    /// The error of a failed run.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failure: Option<Failure>,
    /// `true` when the outputs stop before `end_time_s`.
    pub incomplete: bool,
    pub scenario: Option<String>,
    pub target: String,
    pub algorithm: String,
    pub fmi_version: String,
    pub step_s: f64,
    pub end_time_s: f64,
    pub time_reached_s: f64,
    pub peak_contact_force_N: f64,
    pub time_of_peak_s: f64,
    pub peak_gauge_force_N: f64,
    pub time_of_peak_gauge_s: f64,
    pub impulse_contact_Ns: f64,
    pub impulse_gauge_Ns: f64,
    pub projectile_mass_kg: f64,
    pub impact_velocity_mps: f64,
    pub momentum_Ns: f64,
    /// impulse_contact_Ns / momentum_Ns.
    pub impulse_ratio: f64,
    pub energy_initial_J: f64,
    pub energy_final_J: f64,
    /// Relative: max over t of |E(t) - E(0)| / E(0) (E: sum of the units'
    /// stored and dissipated energies; see energy.csv).
    pub energy_balance_error: f64,
    pub particles: Option<u64>,
    pub elements: Option<u64>,
    pub surface_nodes: Option<u64>,
    pub steps: u64,
    pub wall_time_s: f64,
    /// SPH steps the projectile took since t = 0 (its `sph.steps` output).
    pub projectile_steps: Option<u64>,
    /// particles x SPH steps of this process / wall time of the stepping
    /// loop / the projectile's threads: the run's own SPH throughput.
    pub particle_steps_per_s_per_core: Option<f64>,
    /// Mean neighbours within the kernel support per particle and SPH step.
    pub neighbours_mean: Option<f64>,
    /// Fraction of the stepping loop's wall time spent outside the units'
    /// doStep calls (exchange, observers, CSV): the master's overhead.
    pub master_overhead_fraction: Option<f64>,
    /// Peak resident memory of the run's process (VmHWM, Linux), bytes.
    pub peak_memory_bytes: Option<u64>,
    /// Peak of the 50 us moving average of the contact force (N) and its
    /// time: the peak a pressure bar can transmit (the raw peak above
    /// carries few-microsecond SPH spikes). `None` for runs shorter than
    /// 50 us.
    pub peak_contact_force_50us_N: Option<f64>,
    pub time_of_peak_50us_s: Option<f64>,
    /// Peak of the 50 us moving average of the gauge force (N).
    pub peak_gauge_force_50us_N: Option<f64>,
    /// Peak of the mass-flow model `rho v² pi R²` (data.md section 4), N.
    pub mass_flow_peak_N: f64,
    /// Its time, `gap / v + R / v` (from the start of the run), s.
    pub mass_flow_time_of_peak_s: f64,
    /// Figures written (file names in the run directory).
    pub figures: Vec<String>,
    /// Figures that could not be drawn, and why (the run itself is not
    /// failed by them).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub figure_errors: Vec<String>,
    /// `pressure_map.csv` when the target has a surface.
    pub pressure_map: Option<String>,
    /// `vtk/particles.pvd` and the number of snapshots, when written.
    pub vtk_series: Option<String>,
    pub vtk_snapshots: u64,
}

/// The result of a run that got past its input checks.
#[derive(Debug)]
pub struct RunReport {
    pub summary: Summary,
    pub summary_path: PathBuf,
    /// The error that stopped a failed run.
    pub failure: Option<Error>,
    /// Stopped by Ctrl-C (or SIGTERM) at a communication step, after
    /// writing a checkpoint: exit code 130.
    pub interrupted: bool,
}

fn input(e: Error) -> Error {
    match e {
        Error::FmiCall {
            instance,
            call,
            status,
            log,
            ..
        } => Error::FmiCall {
            instance,
            call,
            status,
            log,
            before_stepping: true,
        },
        e => e,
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
            (
                n.to_string(),
                if n.contains(vars::ENERGY_WORK_MARK) {
                    -1.0
                } else {
                    1.0
                },
            )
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

struct Unit {
    name: String,
    slave: FmuSlave,
    multiple: u64,
}

fn set_params(slave: &mut FmuSlave, params: &[(String, crate::cosim::ParamValue)]) -> Result<()> {
    for (name, v) in params {
        slave.set_parameter(name, *v).map_err(input)?;
    }
    Ok(())
}

fn first_var<'a>(md: &ModelDescription, names: &[&'a str]) -> Option<&'a str> {
    names.iter().copied().find(|n| md.variable(n).is_some())
}

/// Run a scenario. `Err` means the input is wrong (nothing was stepped,
/// no outputs written); `Ok` with `failure` set means the run failed
/// while stepping (outputs written, marked incomplete).
pub fn run(scenario: &Scenario, opts: &RunOptions) -> Result<RunReport> {
    run_with(scenario, opts, &checkpoint::RunControl::default())
}

/// [`run`] with checkpoints, Ctrl-C handling or resuming
/// ([`checkpoint::RunControl`]; `hail resume` is [`checkpoint::resume`]).
/// An interrupted run has `summary.status = "interrupted"` and
/// [`RunReport::interrupted`] set.
pub fn run_with(
    scenario: &Scenario,
    opts: &RunOptions,
    ctl: &checkpoint::RunControl,
) -> Result<RunReport> {
    let wall = Instant::now();
    let resuming = ctl.resume.is_some();
    let f = &scenario.file;
    let out = &opts.out;
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    // Outputs of an earlier run in the same directory must not pass for this one's.
    // (A resumed run continues its CSV files and VTK series.)
    for f in OUTPUT_FILES {
        if !(resuming && checkpoint::KEEP_ON_RESUME.contains(f)) {
            let _ = std::fs::remove_file(out.join(f));
        }
    }
    if !resuming {
        let _ = std::fs::remove_dir_all(out.join("vtk"));
        checkpoint::remove(out);
    }
    if let Some(n) = f.run.threads {
        // Only when it changes: `hail sweep` runs points on several threads
        // and sets the variable once before it starts them.
        let n = n.to_string();
        if std::env::var("RAYON_NUM_THREADS").ok().as_deref() != Some(n.as_str()) {
            std::env::set_var("RAYON_NUM_THREADS", n);
        }
    }
    let clock = Clock::new(f.coupling.step_s).map_err(|m| Error::Scenario {
        origin: "scenario".into(),
        field: "coupling.step_s".into(),
        message: m,
    })?;
    let n_steps = clock
        .ticks_for(f.run.end_time_s)
        .map_err(|m| Error::Scenario {
            origin: "scenario".into(),
            field: "run.end_time_s".into(),
            message: m,
        })?;
    let csv_ticks = match f.output.csv_interval_s {
        Some(dt) => clock.ticks_for(dt).map_err(|m| Error::Scenario {
            origin: "scenario".into(),
            field: "output.csv_interval_s".into(),
            message: m,
        })?,
        None => 1,
    }
    .max(1);
    let ckpt = checkpoint::Plan::new(out, &clock, ctl, scenario, opts.fmi_version)?;
    if let Some(note) = crate::memory::check(scenario)? {
        eprintln!("note: {note}");
    }

    // 1. Build the FMUs for this scenario, then load them like any FMU.
    let fmus = out.join("fmus");
    let vtk_dir = std::fs::canonicalize(out)
        .unwrap_or_else(|_| out.clone())
        .join("vtk");
    let kind = f.target.kind.as_str();
    let target_name = match kind {
        "pressure-bar" => Some("sensor"),
        "fmu" => Some("target"),
        _ => None,
    };
    let sys: SystemStructure = match kind {
        "pressure-bar" => {
            if !resuming {
                package::build(&fmus, opts.fmi_version, Some(scenario), Some(&vtk_dir))?;
            }
            SystemStructure::read(&fmus.join("system.ssd"))?
        }
        "fmu" => {
            let user = scenario
                .target_fmu
                .as_ref()
                .expect("checked by the scenario");
            let fmu = Fmu::open(user)?;
            let (nn, nf) = package::interface_size(fmu.model_description())
                .map_err(|m| Error::fmu(user, m))?;
            let gauge = fmu
                .model_description()
                .variable(vars::GAUGE_FORCE)
                .is_some();
            drop(fmu);
            std::fs::create_dir_all(&fmus).map_err(|e| Error::io(&fmus, e))?;
            let dest = fmus.join("target.fmu");
            let sys = ssp::target_system("target", "target.fmu", "projectile.fmu", gauge);
            if !resuming {
                std::fs::copy(user, &dest).map_err(|e| Error::io(&dest, e))?;
                package::build_projectile(
                    &fmus,
                    opts.fmi_version,
                    Some(scenario),
                    nn,
                    nf,
                    Some(&vtk_dir),
                )?;
                package::write_ssd(&fmus, &sys)?;
            }
            sys
        }
        _ => {
            // Rigid wall: the projectile alone; interface arrays unused.
            if !resuming {
                package::build_projectile(
                    &fmus,
                    opts.fmi_version,
                    Some(scenario),
                    4,
                    1,
                    Some(&vtk_dir),
                )?;
            }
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
    };

    // 2. Open, check the system against the model descriptions, instantiate,
    //    set parameters.
    let mut opened = Vec::new();
    for c in &sys.components {
        opened.push((c.name.clone(), Fmu::open(fmus.join(&c.source))?));
    }
    let mds: HashMap<String, &ModelDescription> = opened
        .iter()
        .map(|(n, f)| (n.clone(), f.model_description()))
        .collect();
    sys.check_against(&mds)?;
    let mut energy_cols: Vec<(String, String)> = Vec::new();
    let mut energy_balance: Vec<(String, String, f64)> = Vec::new();
    let mut particles_var = None;
    let (mut sph_steps_var, mut sph_threads_var, mut sph_nbr_var) = (None, None, None);
    let mut elements_var = None;
    for (n, fmu) in &opened {
        let md = fmu.model_description();
        for v in all_energy_vars(md) {
            energy_cols.push((n.clone(), v));
        }
        for (v, sign) in energy_terms(md) {
            energy_balance.push((n.clone(), v, sign));
        }
        if n == "projectile" {
            particles_var = first_var(md, vars::PARTICLES).map(|v| (n.clone(), v.to_string()));
            sph_steps_var = first_var(md, vars::SPH_STEPS).map(|v| (n.clone(), v.to_string()));
            sph_threads_var = first_var(md, vars::SPH_THREADS).map(|v| (n.clone(), v.to_string()));
            sph_nbr_var = first_var(md, vars::SPH_NEIGHBOURS).map(|v| (n.clone(), v.to_string()));
        } else {
            elements_var = first_var(md, vars::ELEMENTS).map(|v| (n.clone(), v.to_string()));
        }
    }
    drop(mds);
    let mut units = Vec::new();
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
        let mut params = Vec::new();
        let multiple = if name == "projectile" {
            params = mapping::projectile_params(scenario)
                .map_err(|m| Error::fmu(slave.fmu().path(), m))?;
            set_params(&mut slave, &params)?;
            f.coupling.projectile_multiple as u64
        } else {
            if name == "sensor" {
                params = mapping::sensor_params(scenario)
                    .map_err(|m| Error::fmu(slave.fmu().path(), m))?;
                set_params(&mut slave, &params)?;
            }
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
        units.push(Unit {
            name,
            slave,
            multiple,
        });
    }

    write_json(&out.join("parameters.json"), &record)?;
    let sc_path = out.join("scenario.toml");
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

    // 3. The execution.
    let alg: Box<dyn crate::cosim::Algorithm> = match f.coupling.algorithm.as_str() {
        "jacobi" => Box::new(FixedStepJacobi),
        _ => Box::new(FixedStepGaussSeidel::new(Vec::new())),
    };
    let mut exec = Execution::new(clock, alg);
    for u in units {
        let _ = &u.name;
        exec.add_slave(Box::new(u.slave), u.multiple)?;
    }
    for c in &sys.connections {
        exec.connect(
            (&c.start_element, &c.start_connector),
            (&c.end_element, &c.end_connector),
        )?;
    }
    let contact = ("projectile", vars::CONTACT_FORCE);
    let gauge = match target_name {
        Some(t) if exec.var_ref(t, vars::GAUGE_FORCE).is_ok() => (t, vars::GAUGE_FORCE),
        Some(t) => (t, vars::INTERFACE_FORCE),
        None => contact,
    };
    let mut forces = CsvObserver::new(
        &out.join("forces.csv"),
        vec!["contact_force_N".into(), "gauge_force_N".into()],
        vec![
            Column::Var {
                slave: contact.0.into(),
                var: contact.1.into(),
            },
            Column::Var {
                slave: gauge.0.into(),
                var: gauge.1.into(),
            },
        ],
        csv_ticks,
    );
    let mut headers: Vec<String> = energy_cols
        .iter()
        .map(|(s, v)| format!("{s}.{v}"))
        .collect();
    headers.push("total_J".into());
    let mut cols: Vec<Column> = energy_cols
        .iter()
        .map(|(s, v)| Column::Var {
            slave: s.clone(),
            var: v.clone(),
        })
        .collect();
    cols.push(Column::Sum(energy_balance.clone()));
    let mut energy = CsvObserver::new(&out.join("energy.csv"), headers, cols, csv_ticks);
    let mut summary_obs = SummaryObserver::new(contact, gauge, energy_balance);
    // The contact-pressure map, for targets with a surface.
    let mut pressure = target_name
        .filter(|t| {
            exec.var_ref(t, vars::SURFACE_X).is_ok()
                && exec.var_ref(t, vars::SURFACE_FACETS).is_ok()
                && exec.var_ref("projectile", vars::SURFACE_F).is_ok()
        })
        .map(|t| {
            PressureMapObserver::new(
                &out.join("pressure_map.csv"),
                t,
                f.output.pressure_rings.map(|n| n as usize),
                csv_ticks,
            )
        });
    if let Some(p) = &mut pressure {
        p.start(&mut exec)?;
    }
    forces.start(&mut exec)?;
    energy.start(&mut exec)?;
    summary_obs.start(&mut exec)?;
    let particles_ref = particles_var.and_then(|(s, v)| exec.var_ref(&s, &v).ok());
    let elements_ref = elements_var.and_then(|(s, v)| exec.var_ref(&s, &v).ok());
    let sph_steps_ref = sph_steps_var.and_then(|(s, v)| exec.var_ref(&s, &v).ok());
    let sph_threads_ref = sph_threads_var.and_then(|(s, v)| exec.var_ref(&s, &v).ok());
    let sph_nbr_ref = sph_nbr_var.and_then(|(s, v)| exec.var_ref(&s, &v).ok());
    for r in [
        particles_ref,
        elements_ref,
        sph_steps_ref,
        sph_threads_ref,
        sph_nbr_ref,
    ]
    .into_iter()
    .flatten()
    {
        exec.watch(r);
    }

    // 4. Initialise (input errors still), then step.
    exec.initialize(0, Some(f.run.end_time_s)).map_err(input)?;
    let count = |r: Option<crate::cosim::VarRef>, exec: &Execution| {
        r.map(|r| exec.value(r).scalar())
            .filter(|x| x.is_finite() && *x >= 0.0)
            .map(|x| x as u64)
    };
    let particles = count(particles_ref, &exec);
    let elements = count(elements_ref, &exec).or_else(|| {
        (kind == "pressure-bar")
            .then(|| estimate_elements(scenario))
            .flatten()
    });
    let surface_nodes = target_name
        .and_then(|t| exec.var_ref(t, vars::SURFACE_X).ok())
        .map(|r| exec.info(r).len as u64 / 3);
    // Resuming: the units' states, buffers and observers of the checkpoint.
    if let Some(ck) = &ctl.resume {
        ck.restore(
            &mut exec,
            checkpoint::Observers {
                forces: &mut forces,
                energy: &mut energy,
                pressure: pressure.as_mut(),
                summary: &mut summary_obs,
            },
        )
        .map_err(input)?;
    }
    let start_tick = exec.ticks();
    // Observe; then write a checkpoint if one is due (a failed checkpoint
    // is reported, not fatal).
    let mut observe = |exec: &mut Execution, ck: Option<checkpoint::Reason>| -> Result<()> {
        forces.observe(exec)?;
        energy.observe(exec)?;
        if let Some(p) = &mut pressure {
            p.observe(exec)?;
        }
        summary_obs.observe(exec)?;
        if let Some(reason) = ck {
            let obs = checkpoint::Observers {
                forces: &mut forces,
                energy: &mut energy,
                pressure: pressure.as_mut(),
                summary: &mut summary_obs,
            };
            if let Err(e) = ckpt.save(reason, exec, obs) {
                eprintln!(
                    "warning: checkpoint at t = {:.6e} s failed: {e}",
                    exec.time()
                );
            }
        }
        Ok(())
    };
    if !resuming {
        observe(&mut exec, None)?;
    }
    let bar = (opts.progress && std::io::stderr().is_terminal()).then(|| {
        let b = indicatif::ProgressBar::new(n_steps);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{elapsed_precise} [{bar:40}] {pos}/{len} steps, t = {msg} (eta {eta})",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        b
    });
    let mut failure: Option<Error> = None;
    let loop_start = (
        std::time::Instant::now(),
        count(sph_steps_ref, &exec),
        exec.unit_seconds(),
    );
    let tick_every = (n_steps / 500).max(1);
    let mut interrupted = false;
    for k in start_tick..n_steps {
        let stepped = exec.step().and_then(|_| {
            let ck = ckpt.due(exec.ticks(), n_steps);
            observe(&mut exec, ck).map(|_| ck == Some(checkpoint::Reason::Interrupt))
        });
        interrupted = matches!(stepped, Ok(true));
        if let Err(e) = stepped {
            failure = Some(match e {
                Error::FmiCall {
                    before_stepping: true,
                    instance,
                    call,
                    status,
                    log,
                } => Error::FmiCall {
                    instance,
                    call,
                    status,
                    log,
                    before_stepping: false,
                },
                e => e,
            });
            break;
        }
        if interrupted {
            break;
        }
        if let Some(b) = &bar {
            if k % tick_every == 0 {
                b.set_position(k + 1);
                b.set_message(format!("{:.3e} s", exec.time()));
            }
        }
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let loop_wall = loop_start.0.elapsed().as_secs_f64();
    let projectile_steps = count(sph_steps_ref, &exec);
    let particle_steps_per_s_per_core = match (particles, projectile_steps, loop_start.1) {
        (Some(n), Some(s1), Some(s0)) if s1 > s0 && loop_wall > 0.0 => {
            let threads = count(sph_threads_ref, &exec).unwrap_or(1).max(1);
            Some((n * (s1 - s0)) as f64 / loop_wall / threads as f64)
        }
        _ => None,
    };
    let neighbours_mean = sph_nbr_ref
        .map(|r| exec.value(r).scalar())
        .filter(|x| x.is_finite() && *x > 0.0);
    let master_overhead_fraction = (loop_wall > 0.0)
        .then(|| (1.0 - (exec.unit_seconds() - loop_start.2) / loop_wall).clamp(0.0, 1.0));
    let term = exec.terminate();
    if failure.is_none() {
        if let Err(e) = term {
            failure = Some(e);
        }
    }
    forces.finish()?;
    energy.finish()?;
    let mut figure_errors = Vec::new();
    let pressure_map = match &mut pressure {
        Some(p) => {
            p.finish()?;
            if let Some(e) = &p.error {
                figure_errors.push(format!("pressure_map.csv: {e}"));
            }
            (p.rows > 0).then(|| "pressure_map.csv".to_string())
        }
        None => None,
    };
    let stats: Stats = summary_obs.stats.clone();

    // 5. summary.json, last.
    let failure_info = failure.as_ref().map(|e| match e {
        Error::RunFailed {
            time_s,
            unit,
            message,
        } => Failure {
            time_s: *time_s,
            unit: unit.clone(),
            message: message.clone(),
        },
        Error::FmiCall { instance, .. } => Failure {
            time_s: exec.time(),
            unit: instance.clone(),
            message: e.to_string(),
        },
        e => Failure {
            time_s: exec.time(),
            unit: String::new(),
            message: e.to_string(),
        },
    });
    let mass = scenario.projectile_mass_kg();
    let v = f.projectile.velocity_mps;
    let rho = scenario.ice_density_kgpm3();
    let radius = f.projectile.diameter_m / 2.0;
    let (mf_peak, mf_time) = figures::mass_flow_peak(rho, radius, v);
    let fig_inputs = figures::FigureInputs {
        rho_kgpm3: rho,
        diameter_m: f.projectile.diameter_m,
        velocity_mps: v,
        gap_m: f.projectile.gap_m,
        envelope_csv: scenario.envelope_csv.clone(),
        incomplete: failure_info
            .as_ref()
            .map(|fi| format!("run failed at t = {:.3e} s", fi.time_s))
            .or_else(|| {
                interrupted.then(|| format!("interrupted at t = {:.3e} s", stats.time_reached_s))
            }),
    };
    let drawn = if f.output.figures != Some(false) {
        figures::draw_run_figures(out, &fig_inputs, Some(stats.energy_balance_error))
    } else {
        figures::FiguresOutcome::default()
    };
    figure_errors.extend(drawn.errors);
    let band = figures::Csv::read(&out.join("forces.csv"))
        .ok()
        .and_then(|c| {
            let t = c.column("time_s")?;
            let contact = c.column("contact_force_N")?;
            let gauge = c.column("gauge_force_N")?;
            Some((
                figures::band_limited_peak(&t, &contact, figures::PEAK_WINDOW_S),
                figures::band_limited_peak(&t, &gauge, figures::PEAK_WINDOW_S),
            ))
        });
    let (band_contact, band_gauge) = band.unwrap_or((None, None));
    let pvd = out.join("vtk").join("particles.pvd");
    let vtk_snapshots = std::fs::read_dir(out.join("vtk"))
        .map(|d| {
            d.filter_map(|e| e.ok())
                .filter(|e| e.path().extension().is_some_and(|x| x == "vtu"))
                .count() as u64
        })
        .unwrap_or(0);
    let summary = Summary {
        status: if failure.is_some() {
            "failed"
        } else if interrupted {
            "interrupted"
        } else {
            "completed"
        }
        .into(),
        error: failure.as_ref().map(|e| e.to_string()),
        failure: failure_info,
        incomplete: failure.is_some() || interrupted,
        scenario: scenario.path.as_ref().map(|p| p.display().to_string()),
        target: kind.into(),
        algorithm: f.coupling.algorithm.clone(),
        fmi_version: opts.fmi_version.to_string(),
        step_s: clock.base_step_s,
        end_time_s: f.run.end_time_s,
        time_reached_s: stats.time_reached_s,
        peak_contact_force_N: stats.peak_contact_force_N,
        time_of_peak_s: stats.time_of_peak_s,
        peak_gauge_force_N: stats.peak_gauge_force_N,
        time_of_peak_gauge_s: stats.time_of_peak_gauge_s,
        impulse_contact_Ns: stats.impulse_contact_Ns,
        impulse_gauge_Ns: stats.impulse_gauge_Ns,
        projectile_mass_kg: mass,
        impact_velocity_mps: v,
        momentum_Ns: mass * v,
        impulse_ratio: if mass * v > 0.0 {
            stats.impulse_contact_Ns / (mass * v)
        } else {
            0.0
        },
        energy_initial_J: stats.energy_initial_J,
        energy_final_J: stats.energy_final_J,
        energy_balance_error: stats.energy_balance_error,
        particles,
        elements,
        surface_nodes,
        steps: stats.steps,
        wall_time_s: wall.elapsed().as_secs_f64(),
        projectile_steps,
        particle_steps_per_s_per_core,
        neighbours_mean,
        master_overhead_fraction,
        peak_memory_bytes: crate::memory::peak_resident_bytes(),
        peak_contact_force_50us_N: band_contact.map(|p| p.0),
        time_of_peak_50us_s: band_contact.map(|p| p.1),
        peak_gauge_force_50us_N: band_gauge.map(|p| p.0),
        mass_flow_peak_N: mf_peak,
        mass_flow_time_of_peak_s: f.projectile.gap_m / v + mf_time,
        figures: drawn.written,
        figure_errors,
        pressure_map,
        vtk_series: pvd.is_file().then(|| "vtk/particles.pvd".to_string()),
        vtk_snapshots,
    };
    if summary.incomplete {
        let marker = out.join("INCOMPLETE");
        std::fs::write(
            &marker,
            if interrupted {
                format!(
                    "run interrupted at t = {:e} s: continue with `hail resume DIR`\n",
                    summary.time_reached_s
                )
            } else {
                format!("run failed: {}\n", summary.error.as_deref().unwrap_or(""))
            },
        )
        .map_err(|e| Error::io(&marker, e))?;
    }
    let summary_path = write_summary(out, &summary)?;
    if summary.status == "completed" {
        checkpoint::remove(out);
    }
    Ok(RunReport {
        summary,
        summary_path,
        failure,
        interrupted,
    })
}

/// Elements of the bar from its mesh fields (when the FMU does not report it).
pub(crate) fn estimate_elements(s: &Scenario) -> Option<u64> {
    let t = mapping::target_values(s).ok()?;
    let along = t
        .get("elements_along")
        .and_then(|v| v.as_integer())
        .unwrap_or(232);
    let (core, radial) = match t.get("section_divisions") {
        Some(toml::Value::Table(sd)) => (
            sd.get("core").and_then(|v| v.as_integer()).unwrap_or(4),
            sd.get("radial").and_then(|v| v.as_integer()).unwrap_or(4),
        ),
        _ => (4, 4),
    };
    Some((along * (core * core + 4 * core * radial)) as u64)
}

/// What `hail run` set on each unit and how it coupled them
/// (`DIR/parameters.json`): enough to repeat the run with another master,
/// e.g. fmpy (tests/python/fmu_tools.py).
#[derive(Debug, Clone, Serialize)]
pub struct RunRecord {
    /// unit name -> FMU parameter name -> value
    pub parameters: BTreeMap<String, BTreeMap<String, serde_json::Value>>,
    pub coupling: CouplingRecord,
    pub run: RunTimeRecord,
}

#[derive(Debug, Clone, Serialize)]
pub struct CouplingRecord {
    pub algorithm: String,
    pub step_s: f64,
    /// unit name -> step multiple of the base step
    pub multiples: BTreeMap<String, u64>,
}

#[derive(Debug, Clone, Serialize)]
pub struct RunTimeRecord {
    pub end_time_s: f64,
}

fn param_json(v: crate::cosim::ParamValue) -> serde_json::Value {
    match v {
        crate::cosim::ParamValue::Real(x) => serde_json::json!(x),
        crate::cosim::ParamValue::Int(x) => serde_json::json!(x),
        crate::cosim::ParamValue::Bool(x) => serde_json::json!(x),
    }
}

/// Write a JSON file (temp file, then rename).
fn write_json(path: &Path, value: &impl Serialize) -> Result<()> {
    let tmp = package::tmp_name(path);
    let mut text = serde_json::to_string_pretty(value).unwrap_or_default();
    text.push('\n');
    std::fs::write(&tmp, text).map_err(|e| Error::io(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| Error::io(path, e))
}

/// Write `DIR/summary.json` (temp file, then rename).
pub fn write_summary(out: &Path, s: &Summary) -> Result<PathBuf> {
    let path = out.join("summary.json");
    write_json(&path, s)?;
    Ok(path)
}

/// The exit code for a finished run: 0 completed, 1 failed, 130
/// interrupted (Ctrl-C; checkpoint written).
pub fn exit_code(report: &RunReport) -> i32 {
    match &report.failure {
        None if report.interrupted => crate::interrupt::EXIT_CODE as i32,
        None => 0,
        Some(e) => match e.kind() {
            ErrorKind::Input => 2,
            _ => 1,
        },
    }
}
