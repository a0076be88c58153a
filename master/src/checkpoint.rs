//! Checkpoint and resume: `hail run --checkpoint-every S`, Ctrl-C, and
//! `hail resume DIR`.
//!
//! ```text
//! DIR/checkpoint/            written as DIR/checkpoint.tmp/, then renamed:
//!   meta.json                tick, FMI version, CSV marks, statistics,
//!                            the master's execution state (reals as bits)
//!   scenario.toml            the resolved scenario (every --set applied)
//!   <unit>.state             each unit's serializeFMUstate bytes
//! ```
//!
//! A checkpoint is complete or absent: a new one replaces the old by
//! rename (the old one is kept as `checkpoint.old/` for the moment in
//! between, and [`load`] falls back to it). `hail resume DIR` loads the
//! FMUs already in `DIR/fmus/`, instantiates them, sets the same
//! parameters, initialises, then sets each unit's deserialized state,
//! restores the value buffers and connection state, cuts `forces.csv`,
//! `energy.csv` and `pressure_map.csv` back to their length at the
//! checkpoint and appends. The resumed run's `forces.csv`, `energy.csv`
//! and `summary.json` (but the timings `wall_time_s`,
//! `particle_steps_per_s_per_core`) are bit for bit those of an
//! uninterrupted run (tests/checkpoint.rs).
//!
//! `meta.json` also keeps the wall time spent so far (so the resumed
//! run's `summary.json` gives `wall_time_total_s`) and the directory of
//! reused FMUs, if the run had one. Resuming is `run::resume`.
//!
//! A completed run removes its checkpoint; a new `hail run` into the same
//! directory removes any old one first.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::{Deserialize, Serialize};

use crate::cosim::observers::{CsvMark, CsvObserver, Stats, SummaryObserver};
use crate::cosim::snapshot::ExecutionSnapshot;
use crate::cosim::{Clock, Execution};
use crate::error::{Error, Result};
use crate::fmu::FmiVersion;
use crate::interrupt;
use crate::pressure::PressureMapObserver;
use crate::scenario::Scenario;

/// The checkpoint directory in a run directory.
pub const DIR_NAME: &str = "checkpoint";
/// Version of the checkpoint layout.
pub const FORMAT: u32 = 1;
/// Output files a resumed run continues (not removed at its start).
pub const KEEP_ON_RESUME: &[&str] = &["forces.csv", "energy.csv", "pressure_map.csv"];

/// What a run does besides running: checkpoints, interrupts, resuming.
#[derive(Debug, Default)]
pub struct RunControl {
    /// Write a checkpoint every this much simulated time (s).
    pub checkpoint_every_s: Option<f64>,
    /// Stop cleanly (checkpoint, summary "interrupted") when
    /// [`interrupt::requested`] (the CLI installs the signal handler).
    pub watch_interrupt: bool,
    /// Continue from this checkpoint (`hail resume`).
    pub resume: Option<Checkpoint>,
}

/// Why a checkpoint is written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reason {
    Periodic,
    Interrupt,
}

impl Reason {
    fn as_str(self) -> &'static str {
        match self {
            Reason::Periodic => "periodic",
            Reason::Interrupt => "interrupted",
        }
    }
}

/// The statistics observer's state, reals as bits.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SummaryState {
    /// [`Stats`] as JSON with every real replaced by `{"f64": bits}`.
    pub stats: serde_json::Value,
    pub last_gauge: Option<u64>,
    pub started: bool,
}

/// `checkpoint/meta.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Meta {
    pub format: u32,
    pub hail_version: String,
    /// "2.0" or "3.0".
    pub fmi_version: String,
    /// The scenario file of the run, as given (summary.json names it).
    pub scenario_path: Option<PathBuf>,
    /// The same, absolute (relative model paths resolve from it).
    pub scenario_abs: Option<PathBuf>,
    /// Base steps done.
    pub ticks: u64,
    /// Simulated time reached, s (for people; `ticks` is what counts).
    pub time_s: f64,
    pub end_time_s: f64,
    /// "periodic" or "interrupted".
    pub reason: String,
    pub checkpoint_every_s: Option<f64>,
    /// Units, in execution order; their states are `<unit>.state`.
    pub units: Vec<String>,
    /// forces.csv, energy.csv.
    pub csv: BTreeMap<String, CsvMark>,
    pub pressure_map: Option<CsvMark>,
    pub summary: SummaryState,
    pub execution: ExecutionSnapshot,
    /// The directory of reused FMUs (`RunOptions::fmus_from`), if any.
    #[serde(default)]
    pub fmus_from: Option<PathBuf>,
    /// Wall time the run took to get here, s (all its parts so far).
    #[serde(default)]
    pub wall_time_s: f64,
}

/// A loaded checkpoint.
#[derive(Debug, Clone)]
pub struct Checkpoint {
    pub dir: PathBuf,
    pub meta: Meta,
    /// The resolved scenario (TOML).
    pub scenario_toml: String,
    /// Unit states, in `meta.units` order.
    pub states: Vec<Vec<u8>>,
}

/// The observers a checkpoint saves and restores.
pub struct Observers<'a> {
    pub forces: &'a mut CsvObserver,
    pub energy: &'a mut CsvObserver,
    pub pressure: Option<&'a mut PressureMapObserver>,
    pub summary: &'a mut SummaryObserver,
}

/// The checkpoint plan of one run (made before anything is built, so a
/// bad `--checkpoint-every` is an input error).
#[derive(Debug, Clone)]
pub struct Plan {
    out: PathBuf,
    every_s: Option<f64>,
    every_ticks: Option<u64>,
    watch_interrupt: bool,
    stop_at: Option<u64>,
    abort_at: Option<u64>,
    scenario_toml: String,
    scenario_path: Option<PathBuf>,
    scenario_abs: Option<PathBuf>,
    fmi_version: FmiVersion,
    end_time_s: f64,
    fmus_from: Option<PathBuf>,
    /// Wall time of the earlier parts of a resumed run, s.
    wall_before_s: f64,
    started: Instant,
}

impl Plan {
    pub fn new(
        out: &Path,
        clock: &Clock,
        ctl: &RunControl,
        scenario: &Scenario,
        fmi_version: FmiVersion,
        fmus_from: Option<&Path>,
    ) -> Result<Self> {
        let every_ticks = match ctl.checkpoint_every_s {
            Some(s) if !(s.is_finite() && s > 0.0) => {
                return Err(bad_every(format!("{s} s must be a positive time")))
            }
            Some(s) => Some(clock.ticks_for(s).map_err(bad_every)?.max(1)),
            None => None,
        };
        Ok(Plan {
            out: out.to_path_buf(),
            every_s: ctl.checkpoint_every_s,
            every_ticks,
            watch_interrupt: ctl.watch_interrupt,
            stop_at: interrupt::stop_at_tick(),
            abort_at: interrupt::abort_at_tick(),
            scenario_toml: scenario.resolved_toml(),
            scenario_path: scenario.path.clone(),
            scenario_abs: scenario
                .path
                .as_ref()
                .and_then(|p| std::fs::canonicalize(p).ok()),
            fmi_version,
            end_time_s: scenario.file.run.end_time_s,
            fmus_from: fmus_from.map(Path::to_path_buf),
            wall_before_s: ctl.resume.as_ref().map_or(0.0, |c| c.meta.wall_time_s),
            started: Instant::now(),
        })
    }

    /// Wall time of the earlier parts of a resumed run (0 for a new run), s.
    pub fn wall_before_s(&self) -> f64 {
        self.wall_before_s
    }

    /// Is a checkpoint due now that `done` of `n_steps` base steps are
    /// done? (`HAIL_TEST_ABORT_AT_TICK` ends the process here.)
    pub fn due(&self, done: u64, n_steps: u64) -> Option<Reason> {
        if self.abort_at == Some(done) {
            eprintln!("HAIL_TEST_ABORT_AT_TICK={done}: exiting without cleanup");
            std::process::exit(137);
        }
        if done >= n_steps {
            return None;
        }
        if self.watch_interrupt && (interrupt::requested() || self.stop_at == Some(done)) {
            return Some(Reason::Interrupt);
        }
        self.every_ticks
            .filter(|&c| done.is_multiple_of(c))
            .map(|_| Reason::Periodic)
    }

    /// Write `DIR/checkpoint/` (temp dir, then rename).
    pub fn save(&self, reason: Reason, exec: &mut Execution, obs: Observers) -> Result<PathBuf> {
        let (execution, states) = exec.snapshot()?;
        let mut csv = BTreeMap::new();
        csv.insert("forces.csv".to_string(), obs.forces.checkpoint()?);
        csv.insert("energy.csv".to_string(), obs.energy.checkpoint()?);
        let pressure_map = match obs.pressure {
            Some(p) => p.checkpoint()?,
            None => None,
        };
        let (last_gauge, started) = obs.summary.internals();
        let meta = Meta {
            format: FORMAT,
            hail_version: env!("CARGO_PKG_VERSION").to_string(),
            fmi_version: self.fmi_version.to_string(),
            scenario_path: self.scenario_path.clone(),
            scenario_abs: self.scenario_abs.clone(),
            ticks: exec.ticks(),
            time_s: exec.time(),
            end_time_s: self.end_time_s,
            reason: reason.as_str().to_string(),
            checkpoint_every_s: self.every_s,
            units: exec.slave_names(),
            csv,
            pressure_map,
            summary: SummaryState {
                stats: stats_to_bits(&obs.summary.stats)?,
                last_gauge: last_gauge.map(f64::to_bits),
                started,
            },
            execution,
            fmus_from: self.fmus_from.clone(),
            wall_time_s: self.wall_before_s + self.started.elapsed().as_secs_f64(),
        };
        write_dir(&self.out, &meta, &self.scenario_toml, &states)
    }
}

fn bad_every(m: String) -> Error {
    Error::Scenario {
        origin: "--checkpoint-every".into(),
        field: "checkpoint_every_s".into(),
        message: m,
    }
}

fn ck_err(path: &Path, m: impl std::fmt::Display) -> Error {
    Error::Io {
        path: path.to_path_buf(),
        error: std::io::Error::new(std::io::ErrorKind::InvalidData, m.to_string()),
    }
}

fn write_file(path: &Path, bytes: &[u8]) -> Result<()> {
    use std::io::Write;
    let mut f = std::fs::File::create(path).map_err(|e| Error::io(path, e))?;
    f.write_all(bytes).map_err(|e| Error::io(path, e))?;
    f.sync_all().map_err(|e| Error::io(path, e))
}

fn write_dir(out: &Path, meta: &Meta, scenario_toml: &str, states: &[Vec<u8>]) -> Result<PathBuf> {
    let dir = out.join(DIR_NAME);
    let tmp = out.join(format!("{DIR_NAME}.tmp"));
    let old = out.join(format!("{DIR_NAME}.old"));
    let _ = std::fs::remove_dir_all(&tmp);
    std::fs::create_dir_all(&tmp).map_err(|e| Error::io(&tmp, e))?;
    for (name, bytes) in meta.units.iter().zip(states) {
        write_file(&tmp.join(format!("{name}.state")), bytes)?;
    }
    write_file(&tmp.join("scenario.toml"), scenario_toml.as_bytes())?;
    let mut json = serde_json::to_string(meta).map_err(|e| ck_err(&tmp, e))?;
    json.push('\n');
    // meta.json last: a directory without it is not a checkpoint.
    write_file(&tmp.join("meta.json"), json.as_bytes())?;
    if dir.exists() {
        let _ = std::fs::remove_dir_all(&old);
        std::fs::rename(&dir, &old).map_err(|e| Error::io(&old, e))?;
    }
    std::fs::rename(&tmp, &dir).map_err(|e| Error::io(&dir, e))?;
    let _ = std::fs::remove_dir_all(&old);
    Ok(dir)
}

/// Remove every checkpoint of a run directory (a new run, or a completed one).
pub fn remove(out: &Path) {
    for d in ["", ".tmp", ".old"] {
        let _ = std::fs::remove_dir_all(out.join(format!("{DIR_NAME}{d}")));
    }
}

/// Load the checkpoint of a run directory (`DIR/checkpoint/`, or
/// `DIR/checkpoint.old/` if a replacement was cut short).
pub fn load(out: &Path) -> Result<Checkpoint> {
    let dir = [DIR_NAME.to_string(), format!("{DIR_NAME}.old")]
        .iter()
        .map(|d| out.join(d))
        .find(|d| d.join("meta.json").is_file())
        .ok_or_else(|| Error::Scenario {
            origin: out.display().to_string(),
            field: "checkpoint".into(),
            message: format!(
                "no checkpoint in {} (write one with `hail run --checkpoint-every S`, or stop a run with Ctrl-C)",
                out.join(DIR_NAME).display()
            ),
        })?;
    let read = |name: &str| -> Result<Vec<u8>> {
        let p = dir.join(name);
        std::fs::read(&p).map_err(|e| Error::io(&p, e))
    };
    let meta_path = dir.join("meta.json");
    let meta: Meta = serde_json::from_slice(&read("meta.json")?).map_err(|e| Error::Scenario {
        origin: meta_path.display().to_string(),
        field: "checkpoint".into(),
        message: format!("unreadable: {e}"),
    })?;
    if meta.format != FORMAT {
        return Err(Error::Scenario {
            origin: meta_path.display().to_string(),
            field: "format".into(),
            message: format!(
                "checkpoint format {} (this hail reads {FORMAT})",
                meta.format
            ),
        });
    }
    let scenario_toml = String::from_utf8(read("scenario.toml")?)
        .map_err(|e| ck_err(&dir.join("scenario.toml"), e))?;
    let states = meta
        .units
        .iter()
        .map(|u| read(&format!("{u}.state")))
        .collect::<Result<Vec<_>>>()?;
    Ok(Checkpoint {
        dir,
        meta,
        scenario_toml,
        states,
    })
}

impl Checkpoint {
    /// The run's scenario, as resolved when the checkpoint was written
    /// (relative model paths resolve from the original scenario file).
    pub fn scenario(&self) -> Result<Scenario> {
        let m = &self.meta;
        let anchor = m
            .scenario_abs
            .as_ref()
            .filter(|p| p.is_file())
            .or(m.scenario_path.as_ref());
        let mut sc = Scenario::from_text(&self.scenario_toml, anchor.map(PathBuf::as_path), &[])?;
        sc.path.clone_from(&m.scenario_path);
        if sc.resolved_toml() != self.scenario_toml {
            return Err(Error::Scenario {
                origin: self.dir.join("scenario.toml").display().to_string(),
                field: "(scenario)".into(),
                message: "does not read back to the same values".into(),
            });
        }
        Ok(sc)
    }

    /// The FMI version of the run.
    pub fn fmi_version(&self) -> Result<FmiVersion> {
        match self.meta.fmi_version.as_str() {
            "2.0" => Ok(FmiVersion::V2),
            "3.0" => Ok(FmiVersion::V3),
            v => Err(Error::Scenario {
                origin: self.dir.join("meta.json").display().to_string(),
                field: "fmi_version".into(),
                message: format!("unknown FMI version \"{v}\""),
            }),
        }
    }

    /// Continue `exec` (set up and initialised like the interrupted run)
    /// and the observers from this checkpoint.
    pub fn restore(&self, exec: &mut Execution, obs: Observers) -> Result<()> {
        let m = &self.meta;
        if let Some(p) = obs.pressure {
            // Before the state is set: the rings come from the reference surface.
            p.resume(exec, m.pressure_map)?;
        }
        exec.restore_snapshot(&m.execution, &self.states)?;
        let mark = |name: &str| {
            m.csv
                .get(name)
                .copied()
                .ok_or_else(|| ck_err(&self.dir.join("meta.json"), format!("no mark of {name}")))
        };
        obs.forces.resume(mark("forces.csv")?)?;
        obs.energy.resume(mark("energy.csv")?)?;
        let stats = stats_from_bits(&m.summary.stats)
            .map_err(|e| ck_err(&self.dir.join("meta.json"), e))?;
        obs.summary.restore(
            stats,
            m.summary.last_gauge.map(f64::from_bits),
            m.summary.started,
        );
        Ok(())
    }
}

/// [`Stats`] as JSON with each real as `{"f64": bits}` (exact).
pub fn stats_to_bits(s: &Stats) -> Result<serde_json::Value> {
    let v = serde_json::to_value(s).map_err(|e| ck_err(Path::new("stats"), e))?;
    Ok(map_numbers(v, &|n| match n.as_f64() {
        Some(x) if n.is_f64() => serde_json::json!({ "f64": x.to_bits() }),
        _ => serde_json::Value::Number(n.clone()),
    }))
}

/// Inverse of [`stats_to_bits`].
pub fn stats_from_bits(v: &serde_json::Value) -> std::result::Result<Stats, String> {
    let serde_json::Value::Object(m) = v else {
        return Err("statistics are not an object".into());
    };
    let mut out = serde_json::Map::new();
    for (k, x) in m {
        let y = match x.get("f64").and_then(|b| b.as_u64()) {
            Some(b) => serde_json::Number::from_f64(f64::from_bits(b))
                .map(serde_json::Value::Number)
                .ok_or_else(|| format!("{k}: not a finite number"))?,
            None => x.clone(),
        };
        out.insert(k.clone(), y);
    }
    serde_json::from_value(serde_json::Value::Object(out)).map_err(|e| e.to_string())
}

fn map_numbers(
    v: serde_json::Value,
    f: &dyn Fn(&serde_json::Number) -> serde_json::Value,
) -> serde_json::Value {
    match v {
        serde_json::Value::Object(m) => {
            serde_json::Value::Object(m.into_iter().map(|(k, x)| (k, map_numbers(x, f))).collect())
        }
        serde_json::Value::Number(n) => f(&n),
        x => x,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stats_round_trip_bit_for_bit() {
        let s = Stats {
            peak_contact_force_N: 0.1 + 0.2,
            time_of_peak_s: 1.234_567_890_123_456_7e-5,
            impulse_contact_Ns: 1e-310,
            energy_balance_error: -0.0,
            steps: 12345,
            time_reached_s: 3.0e-5,
            ..Default::default()
        };
        let j = serde_json::to_string(&stats_to_bits(&s).unwrap()).unwrap();
        let back = stats_from_bits(&serde_json::from_str(&j).unwrap()).unwrap();
        let a = serde_json::to_value(&s).unwrap();
        let b = serde_json::to_value(&back).unwrap();
        assert_eq!(a, b);
        assert_eq!(
            back.impulse_contact_Ns.to_bits(),
            s.impulse_contact_Ns.to_bits()
        );
        assert_eq!(
            back.energy_balance_error.to_bits(),
            s.energy_balance_error.to_bits()
        );
        assert_eq!(back.steps, 12345);
    }

    #[test]
    fn missing_checkpoint_is_an_input_error() {
        let d = std::env::temp_dir().join(format!("hail-ck-none-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let e = load(&d).unwrap_err();
        assert_eq!(e.kind(), crate::ErrorKind::Input);
        assert!(e.to_string().contains("no checkpoint"), "{e}");
        let _ = std::fs::remove_dir_all(&d);
    }
}
