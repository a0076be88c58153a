//! `hail run`: one case, from a scenario to `summary.json`, as a pipeline
//! of five named stages.
//!
//! ```text
//! run_with(scenario, opts, ctl)
//!  1. plan::plan_case        out dir cleaned, clock, steps (end time rounded up
//!                            to a whole base step), CSV interval, checkpoint
//!                            plan, memory check                      -> Case
//!  2. fmus::build_or_reuse   package::build into DIR/fmus/ (or, with
//!                            RunOptions::fmus_from, the FMUs already built in
//!                            that directory, checked against the case) -> Fmus
//!  3. setup::instantiate     Fmu::open, system.ssd checked against the model
//!                            descriptions, FmuSlave per unit, parameters
//!                            (mapping.rs), DIR/parameters.json, DIR/scenario.toml
//!     setup::initialise      Execution (algorithm, connections), observers,
//!                            initialisation, checkpoint restored   -> Running
//!  4. step::step_to_end      loop { step; observers; checkpoint if due }
//!                            until the end, a failure or Ctrl-C; terminate;
//!                            CSV files renamed into place         -> Stepped
//!  5. summary::summarise     figures, the 50 us peaks, DIR/summary.json last
//!                                                                  -> RunReport
//! ```
//!
//! Every way to run a case goes through [`run_with`]: `hail run`,
//! `hail resume` ([`resume`]), and each case of `hail sweep` / `hail study`
//! (through [`run`]).
//!
//! # Reusing built FMUs
//!
//! [`RunOptions::fmus_from`] `= Some(DIR)` skips packaging: the run puts
//! `DIR/projectile.fmu`, `DIR/sensor.fmu` (pressure bar) or `DIR/target.fmu`
//! (`target.kind = "fmu"`) and `DIR/system.ssd` (not for the rigid wall)
//! into its own `fmus/` as hard links ([`crate::package::link_fmus`]; a copy
//! where the file system cannot link), loads them from there, and writes
//! nothing into `DIR`. This is how a sweep builds
//! its FMUs once per plan (`hail fmu build --scenario S --out DIR`, or the
//! `fmus/` folder of a first run). An FMU carries the structural
//! configuration it was built for (`resources/config.toml`: ice model, bar
//! section mesh, interface sizes, VTK directory), so the run first checks
//! that each FMU's configuration is the one this case would build, and its
//! FMI version the run's: a case that varies a structural field (or writes
//! VTK snapshots, whose directory is per case) is refused with an input
//! error naming the FMU and the differing key, never run with the wrong
//! model. A checkpoint remembers the directory, so `hail resume` loads the
//! same FMUs.
//!
//! # Errors and outputs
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
//! integer ticks; every file except `summary.json`'s wall times is
//! bit-for-bit reproducible when the units are.

mod files;
mod fmus;
mod plan;
mod setup;
mod step;
mod summary;

use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::checkpoint::{self, RunControl};
use crate::error::{Error, ErrorKind, Result};
use crate::fmu::FmiVersion;
use crate::scenario::Scenario;

pub use files::{CouplingRecord, RunRecord, RunTimeRecord};
pub use summary::{write_summary, Failure, Summary};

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
    /// The run directory (created; must not be an existing file).
    pub out: PathBuf,
    /// Show a progress bar on stderr (only if stderr is a terminal).
    pub progress: bool,
    /// FMI version of the FMUs built for the run.
    pub fmi_version: FmiVersion,
    /// Load the FMUs already built in this directory instead of building
    /// them into `out/fmus/` (see the module docs: checked against the case).
    pub fmus_from: Option<PathBuf>,
}

impl RunOptions {
    /// Options for a run into `out`: no progress bar, FMI 2.0, FMUs built
    /// for the run.
    pub fn new(out: impl Into<PathBuf>) -> Self {
        RunOptions {
            out: out.into(),
            progress: false,
            fmi_version: FmiVersion::V2,
            fmus_from: None,
        }
    }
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

/// Run a scenario. `Err` means the input is wrong (nothing was stepped,
/// no outputs written); `Ok` with `failure` set means the run failed
/// while stepping (outputs written, marked incomplete).
pub fn run(scenario: &Scenario, opts: &RunOptions) -> Result<RunReport> {
    run_with(scenario, opts, &RunControl::default())
}

/// [`run`] with checkpoints, Ctrl-C handling or resuming
/// ([`RunControl`]; `hail resume` is [`resume`]). An interrupted run has
/// `summary.status = "interrupted"` and [`RunReport::interrupted`] set.
pub fn run_with(scenario: &Scenario, opts: &RunOptions, ctl: &RunControl) -> Result<RunReport> {
    let wall = Instant::now();
    let case = plan::plan_case(scenario, opts, ctl)?;
    let fmus = fmus::build_or_reuse(&case, scenario, opts)?;
    let units = setup::instantiate(&case, scenario, fmus)?;
    let mut running = setup::initialise(&case, scenario, units, ctl)?;
    let stepped = step::step_to_end(&case, &mut running, opts.progress)?;
    summary::summarise(&case, scenario, opts, running, stepped, wall)
}

/// `hail resume DIR`: continue the run of `DIR` from its checkpoint to
/// the end time (checkpointing as the run did; Ctrl-C stops it again).
/// The FMUs are those of the interrupted run (`DIR/fmus/`, or the
/// directory it reused).
pub fn resume(out: &Path, progress: bool, watch_interrupt: bool) -> Result<RunReport> {
    let ck = checkpoint::load(out)?;
    let sc = ck.scenario()?;
    let opts = RunOptions {
        out: out.to_path_buf(),
        progress,
        fmi_version: ck.fmi_version()?,
        fmus_from: ck.meta.fmus_from.clone(),
    };
    let ctl = RunControl {
        checkpoint_every_s: ck.meta.checkpoint_every_s,
        watch_interrupt,
        resume: Some(ck),
    };
    run_with(&sc, &opts, &ctl)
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

/// An FMI error before the first step is an input error.
fn input(e: Error) -> Error {
    before_stepping(e, true)
}

/// An FMI error with `before_stepping` set as given (before the first
/// step: an input error; while stepping: a run failure).
fn before_stepping(e: Error, before: bool) -> Error {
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
            before_stepping: before,
        },
        e => e,
    }
}
