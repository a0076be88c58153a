//! Stage 1 of a run: plan the case. Nothing is built or stepped here; the
//! run directory is made ready and every time and size the run needs is
//! checked (an input error otherwise).

use std::path::{Path, PathBuf};

use super::{RunOptions, OUTPUT_FILES};
use crate::checkpoint::{self, RunControl};
use crate::cosim::Clock;
use crate::error::{Error, Result};
use crate::scenario::Scenario;

/// What the later stages need to know about the case.
pub(super) struct Case {
    /// The run directory.
    pub out: PathBuf,
    pub clock: Clock,
    /// Base steps to the end time.
    pub n_steps: u64,
    /// Base steps between CSV rows (at least 1).
    pub csv_ticks: u64,
    /// When to write checkpoints, and where.
    pub checkpoints: checkpoint::Plan,
    /// Continuing a checkpoint (the FMUs, CSV files and VTK series of the
    /// interrupted run are kept).
    pub resuming: bool,
}

/// Plan the case: clean the run directory of an earlier run's outputs,
/// set the thread count, count the base steps, plan the checkpoints and
/// check that the case fits in memory.
pub(super) fn plan_case(scenario: &Scenario, opts: &RunOptions, ctl: &RunControl) -> Result<Case> {
    let f = &scenario.file;
    let resuming = ctl.resume.is_some();
    prepare_dir(&opts.out, resuming)?;
    if let Some(n) = f.run.threads {
        // Only when it changes: `hail sweep` runs points on several threads
        // and sets the variable once before it starts them.
        let n = n.to_string();
        if std::env::var("RAYON_NUM_THREADS").ok().as_deref() != Some(n.as_str()) {
            std::env::set_var("RAYON_NUM_THREADS", n);
        }
    }
    let bad = |field: &str, message: String| Error::Scenario {
        origin: "scenario".into(),
        field: field.into(),
        message,
    };
    let clock = Clock::new(f.coupling.step_s).map_err(|m| bad("coupling.step_s", m))?;
    // The scenario has rounded the end time up to a whole base step.
    let n_steps = clock
        .ticks_for(f.run.end_time_s)
        .map_err(|m| bad("run.end_time_s", m))?;
    let csv_ticks = match f.output.csv_interval_s {
        Some(dt) => clock
            .ticks_for(dt)
            .map_err(|m| bad("output.csv_interval_s", m))?,
        None => 1,
    }
    .max(1);
    let checkpoints = checkpoint::Plan::new(
        &opts.out,
        &clock,
        ctl,
        scenario,
        opts.fmi_version,
        opts.fmus_from.as_deref(),
    )?;
    for note in &scenario.notes {
        eprintln!("note: {note}");
    }
    if let Some(note) = crate::memory::check(scenario)? {
        eprintln!("note: {note}");
    }
    Ok(Case {
        out: opts.out.clone(),
        clock,
        n_steps,
        csv_ticks,
        checkpoints,
        resuming,
    })
}

/// Create the run directory and remove an earlier run's outputs (a
/// resumed run keeps the files it continues, its FMUs and VTK series).
fn prepare_dir(out: &Path, resuming: bool) -> Result<()> {
    if out.exists() && !out.is_dir() {
        return Err(Error::Scenario {
            origin: "--out".into(),
            field: out.display().to_string(),
            message: "is an existing file; the run writes a directory of outputs: give a directory (new or existing)".into(),
        });
    }
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    for f in OUTPUT_FILES {
        if !(resuming && checkpoint::KEEP_ON_RESUME.contains(f)) {
            let _ = std::fs::remove_file(out.join(f));
        }
    }
    if !resuming {
        let _ = std::fs::remove_dir_all(out.join("vtk"));
        checkpoint::remove(out);
    }
    Ok(())
}
