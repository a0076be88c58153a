//! The co-simulation core, in libcosim's roles:
//!
//! ```text
//!            set parameters          enter init   propagate backward      exit init
//! Execution ─────────────────> Slave ──────────> connections ──────────> ──────────┐
//!    │                                                                             │
//!    │  every base tick n:  Algorithm::step(n)                                      │
//!    │     due slaves (n % multiple == 0): set inputs from the connection buffers,  │
//!    │     do_step(n·h, multiple·h), read their outputs into the buffers             │
//!    │  Observers::observe(execution)  (values at t = (n+1)·h)                       │
//!    └──────────────────────────────────────────────────────────────────────────────┘
//! ```
//!
//! * A [`Slave`] is one unit (an FMU through [`FmuSlave`], or an in-process
//!   mock in the tests) exposing logical variables by index.
//! * [`Execution`] owns the slaves, the resolved connections and the value
//!   buffers, and the integer [`Clock`]: time is `ticks · base_step`, computed
//!   afresh each step, never accumulated, so 10⁶ steps do not drift.
//! * [`Algorithm`]: [`FixedStepJacobi`] (all due slaves step from the same
//!   values, then exchange) or [`FixedStepGaussSeidel`] (due slaves step one
//!   after another in a given order; each sees the outputs the earlier ones
//!   just produced). Per-slave step multiples: a slave with multiple `m`
//!   steps at ticks `0, m, 2m, …` with step `m·h`; its outputs are held in
//!   between. A Real connection into a *slower* slave carries the impulse
//!   of the source's outputs over the destination's step (their
//!   time-integral divided by the destination step), so forces stay
//!   impulse-conserving when the bar takes larger steps than the SPH.
//! * [`Observer`]s read the buffers after each base step (see
//!   [`observers`]).
//!
//! Initialisation: after all slaves have entered initialisation mode the
//! execution propagates the connections that run *backwards* in the
//! Gauss–Seidel order (from a slave to one earlier in the order: the
//! target's `surface.facets/x/v` to the projectile, docs/interface.md step
//! 2). Forward connections (the projectile's `surface.f`) carry step results
//! and are exchanged after the first step. Integer and Boolean connections
//! are set only when their value changed (the constant facet list is set
//! once, in initialisation mode).

pub mod algorithm;
pub mod fmu_slave;
pub mod observers;
pub mod snapshot;

pub use algorithm::{Algorithm, FixedStepGaussSeidel, FixedStepJacobi};
pub use fmu_slave::{FmuSlave, ParamValue};

use fmi_export::{Causality, VarType};

use crate::error::{Error, Result};

/// A variable as a slave presents it.
#[derive(Debug, Clone, PartialEq)]
pub struct VarInfo {
    pub name: String,
    pub ty: VarType,
    pub len: usize,
    pub causality: Causality,
    pub unit: Option<String>,
}

/// A value buffer for one logical variable.
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    Real(Vec<f64>),
    Int(Vec<i32>),
    Bool(Vec<bool>),
}

impl Values {
    /// A zero buffer for a variable.
    pub fn zeros(ty: VarType, len: usize) -> Self {
        match ty {
            VarType::Real => Values::Real(vec![0.0; len]),
            VarType::Integer => Values::Int(vec![0; len]),
            VarType::Boolean => Values::Bool(vec![false; len]),
        }
    }
    /// First element as `f64` (scalars).
    pub fn scalar(&self) -> f64 {
        match self {
            Values::Real(v) => v.first().copied().unwrap_or(f64::NAN),
            Values::Int(v) => v.first().map(|&x| x as f64).unwrap_or(f64::NAN),
            Values::Bool(v) => v.first().map(|&x| x as u8 as f64).unwrap_or(f64::NAN),
        }
    }
    /// The first non-finite element, if any (Real buffers only).
    pub fn first_non_finite(&self) -> Option<(usize, f64)> {
        match self {
            Values::Real(v) => v.iter().position(|x| !x.is_finite()).map(|i| (i, v[i])),
            _ => None,
        }
    }
}

/// One co-simulation unit.
pub trait Slave {
    /// Instance name (unique in the execution).
    fn name(&self) -> &str;
    /// The slave's logical variables; indices into this list name them.
    fn variables(&self) -> &[VarInfo];
    /// Enter initialisation mode (parameters must be set before).
    fn enter_initialization(&mut self, start: f64, stop: Option<f64>) -> Result<()>;
    /// Leave initialisation mode.
    fn exit_initialization(&mut self) -> Result<()>;
    /// Read variable `var` into `out` (same type and length).
    fn get(&mut self, var: usize, out: &mut Values) -> Result<()>;
    /// Write `vals` into variable `var`.
    fn set(&mut self, var: usize, vals: &Values) -> Result<()>;
    /// Advance from `t` to `t + h`.
    fn do_step(&mut self, t: f64, h: f64) -> Result<()>;
    /// End the run.
    fn terminate(&mut self) -> Result<()>;
    /// Save the complete state; returns a handle for [`Slave::restore_state`].
    fn save_state(&mut self) -> Result<usize>;
    /// Restore a state saved by [`Slave::save_state`].
    fn restore_state(&mut self, state: usize) -> Result<()>;
    /// The complete state as bytes (FMI `serializeFMUstate`), for checkpoints.
    fn serialize_state(&mut self) -> Result<Vec<u8>> {
        Err(Error::ssp(format!(
            "slave \"{}\" cannot serialize its state",
            self.name()
        )))
    }
    /// Set the state from bytes written by [`Slave::serialize_state`].
    fn deserialize_state(&mut self, _bytes: &[u8]) -> Result<()> {
        Err(Error::ssp(format!(
            "slave \"{}\" cannot deserialize a state",
            self.name()
        )))
    }

    /// Index of the variable called `name`.
    fn index_of(&self, name: &str) -> Option<usize> {
        self.variables().iter().position(|v| v.name == name)
    }
}

/// Integer ticks per second: time is kept as an integer number of
/// picoseconds, so every time is `ticks / 10¹²` rounded once (a decimal
/// step such as 1e-7 s gives exactly the decimal times 0.1, 0.2, ...).
pub const TICKS_PER_SECOND: u64 = 1_000_000_000_000;

/// Integer simulation time: base step `n` starts at `n · base_ticks` ps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clock {
    /// Base step in ticks (ps).
    pub base_ticks: u64,
    /// Base step in seconds (`base_ticks / 10¹²`).
    pub base_step_s: f64,
}

impl Clock {
    /// A clock with base step `step_s`, which must be a positive whole
    /// number of picoseconds.
    pub fn new(step_s: f64) -> std::result::Result<Self, String> {
        let t = (step_s * TICKS_PER_SECOND as f64).round();
        if !(step_s.is_finite() && (1.0..1e18).contains(&t)) {
            return Err(format!(
                "base step {step_s} s must be between 1e-12 s and 1e6 s"
            ));
        }
        if (t / TICKS_PER_SECOND as f64 - step_s).abs() > 1e-9 * step_s {
            return Err(format!(
                "base step {step_s} s is not a whole number of picoseconds"
            ));
        }
        let base_ticks = t as u64;
        Ok(Clock {
            base_ticks,
            base_step_s: base_ticks as f64 / TICKS_PER_SECOND as f64,
        })
    }
    /// Time at the start of base step `n`, computed afresh (no accumulation).
    pub fn time(&self, n: u64) -> f64 {
        (n as u128 * self.base_ticks as u128) as f64 / TICKS_PER_SECOND as f64
    }
    /// Duration of `m` base steps, s.
    pub fn duration(&self, m: u64) -> f64 {
        self.time(m)
    }
    /// Number of base steps that make `duration_s`; the duration must be a
    /// whole number of base steps (to 1e-9 relative).
    pub fn ticks_for(&self, duration_s: f64) -> std::result::Result<u64, String> {
        let n = (duration_s / self.base_step_s).round();
        if !(n.is_finite() && n >= 0.0) {
            return Err(format!("duration {duration_s} s is not a valid time"));
        }
        let back = self.time(n as u64);
        if (back - duration_s).abs() > 1e-9 * duration_s.abs().max(self.base_step_s) {
            return Err(format!(
                "{duration_s} s is not a whole number of base steps of {} s (nearest: {} steps = {back} s)",
                self.base_step_s, n
            ));
        }
        Ok(n as u64)
    }
    /// Number of base steps that cover `duration_s`: [`Clock::ticks_for`]
    /// when it is a whole number of base steps, else the next whole number
    /// up (an end time between two steps runs to the later one).
    pub fn ticks_covering(&self, duration_s: f64) -> std::result::Result<u64, String> {
        self.ticks_for(duration_s).or_else(|e| {
            let n = (duration_s / self.base_step_s).ceil();
            if n.is_finite() && n >= 0.0 && n < u64::MAX as f64 {
                Ok(n as u64)
            } else {
                Err(e)
            }
        })
    }
}

/// Reference to a variable of a slave in an execution.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct VarRef {
    pub slave: usize,
    pub var: usize,
}

/// A resolved connection.
#[derive(Debug, Clone)]
pub(crate) struct Link {
    pub from: VarRef,
    pub to: VarRef,
    /// The value last set on the input (for change detection of discrete values).
    pub last_set: Option<Values>,
    /// Impulse-conserving accumulation, for Real links into a slower slave.
    pub avg: Option<Accumulator>,
}

/// Sum of `value · h` over the source's steps since the destination last
/// stepped. Set on the destination as `sum / h_dest`: the destination,
/// holding its input over its own step, receives exactly the impulse
/// (force × time) the source produced — the multi-rate version of the
/// time-averaged force of docs/interface.md. One sample spanning the whole
/// destination step is passed through unchanged (bit for bit).
#[derive(Debug, Clone, Default)]
pub(crate) struct Accumulator {
    sum: Vec<f64>,
    weight_ticks: u64,
    samples: u32,
    last: Vec<f64>,
}

pub(crate) struct SlaveEntry {
    pub slave: Box<dyn Slave>,
    pub multiple: u64,
    /// Buffers of all variables (outputs read after each step, inputs as set).
    pub values: Vec<Values>,
    /// Variables read after each step of this slave (connected or watched outputs).
    pub read: Vec<usize>,
}

/// The simulation: slaves, connections, clock, algorithm.
pub struct Execution {
    pub(crate) slaves: Vec<SlaveEntry>,
    pub(crate) links: Vec<Link>,
    pub(crate) clock: Clock,
    ticks: u64,
    algorithm: Box<dyn Algorithm>,
    initialised: bool,
    /// Wall seconds spent inside the units' doStep calls (the rest of a
    /// run's stepping loop is the master: exchange, observers, outputs).
    unit_seconds: f64,
}

impl std::fmt::Debug for Execution {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Execution")
            .field("slaves", &self.slave_names())
            .field("ticks", &self.ticks)
            .finish()
    }
}

impl Execution {
    /// An empty execution with a clock and an algorithm.
    pub fn new(clock: Clock, algorithm: Box<dyn Algorithm>) -> Self {
        Execution {
            slaves: Vec::new(),
            links: Vec::new(),
            clock,
            ticks: 0,
            unit_seconds: 0.0,
            algorithm,
            initialised: false,
        }
    }

    /// Add a slave stepping every `multiple` base steps; returns its index.
    pub fn add_slave(&mut self, slave: Box<dyn Slave>, multiple: u64) -> Result<usize> {
        if multiple == 0 {
            return Err(Error::ssp(format!(
                "slave \"{}\": step multiple must be >= 1",
                slave.name()
            )));
        }
        if self.slaves.iter().any(|s| s.slave.name() == slave.name()) {
            return Err(Error::ssp(format!(
                "slave \"{}\" added twice",
                slave.name()
            )));
        }
        let values = slave
            .variables()
            .iter()
            .map(|v| Values::zeros(v.ty, v.len))
            .collect();
        self.slaves.push(SlaveEntry {
            slave,
            multiple,
            values,
            read: Vec::new(),
        });
        Ok(self.slaves.len() - 1)
    }

    /// Names of the slaves in the order they were added.
    pub fn slave_names(&self) -> Vec<String> {
        self.slaves
            .iter()
            .map(|s| s.slave.name().to_string())
            .collect()
    }

    /// Resolve `slave`.`var`.
    pub fn var_ref(&self, slave: &str, var: &str) -> Result<VarRef> {
        let s = self
            .slaves
            .iter()
            .position(|e| e.slave.name() == slave)
            .ok_or_else(|| Error::ssp(format!("unknown component \"{slave}\"")))?;
        let v = self.slaves[s].slave.index_of(var).ok_or_else(|| {
            Error::ssp(format!("component \"{slave}\" has no variable \"{var}\""))
        })?;
        Ok(VarRef { slave: s, var: v })
    }

    /// Variable info of a reference.
    pub fn info(&self, r: VarRef) -> &VarInfo {
        &self.slaves[r.slave].slave.variables()[r.var]
    }

    /// Name of the slave of a reference.
    pub fn slave_name(&self, slave: usize) -> &str {
        self.slaves[slave].slave.name()
    }

    /// Connect an output to an input (same type and length).
    pub fn connect(&mut self, from: (&str, &str), to: (&str, &str)) -> Result<()> {
        let a = self.var_ref(from.0, from.1)?;
        let b = self.var_ref(to.0, to.1)?;
        let (ia, ib) = (self.info(a).clone(), self.info(b).clone());
        let name = format!("{}.{} -> {}.{}", from.0, from.1, to.0, to.1);
        if ia.causality != Causality::Output {
            return Err(Error::ssp(format!(
                "connection {name}: {}.{} is not an output",
                from.0, from.1
            )));
        }
        if ib.causality != Causality::Input {
            return Err(Error::ssp(format!(
                "connection {name}: {}.{} is not an input",
                to.0, to.1
            )));
        }
        if ia.ty != ib.ty || ia.len != ib.len {
            return Err(Error::ssp(format!(
                "connection {name}: incompatible variables ({:?}[{}] and {:?}[{}])",
                ia.ty, ia.len, ib.ty, ib.len
            )));
        }
        if self.links.iter().any(|l| l.to == b) {
            return Err(Error::ssp(format!(
                "connection {name}: input already connected"
            )));
        }
        let slower = self.slaves[b.slave].multiple > self.slaves[a.slave].multiple;
        self.links.push(Link {
            from: a,
            to: b,
            last_set: None,
            avg: (slower && ia.ty == VarType::Real).then(|| Accumulator {
                sum: vec![0.0; ia.len],
                ..Default::default()
            }),
        });
        self.watch(a);
        Ok(())
    }

    /// Read this output after every step of its slave (for observers).
    pub fn watch(&mut self, r: VarRef) {
        let e = &mut self.slaves[r.slave];
        if !e.read.contains(&r.var) {
            e.read.push(r.var);
            e.read.sort_unstable();
        }
    }

    /// Set a variable directly (parameters, start values, or inputs nobody feeds).
    pub fn set(&mut self, r: VarRef, vals: Values) -> Result<()> {
        let e = &mut self.slaves[r.slave];
        e.slave.set(r.var, &vals)?;
        e.values[r.var] = vals;
        Ok(())
    }

    /// The buffered value of a variable (outputs: as read after the
    /// slave's last step; inputs: as last set).
    pub fn value(&self, r: VarRef) -> &Values {
        &self.slaves[r.slave].values[r.var]
    }

    /// Wall seconds spent inside the units' doStep calls so far.
    pub fn unit_seconds(&self) -> f64 {
        self.unit_seconds
    }

    /// Current base tick.
    pub fn ticks(&self) -> u64 {
        self.ticks
    }

    /// Current time (s).
    pub fn time(&self) -> f64 {
        self.clock.time(self.ticks)
    }

    /// The clock.
    pub fn clock(&self) -> Clock {
        self.clock
    }

    /// Enter initialisation on all slaves, propagate the backward
    /// connections, exit initialisation, read all watched outputs.
    pub fn initialize(&mut self, start_ticks: u64, stop: Option<f64>) -> Result<()> {
        self.ticks = start_ticks;
        let t0 = self.time();
        for e in &mut self.slaves {
            e.slave.enter_initialization(t0, stop)?;
        }
        let order = self.algorithm.order(self);
        let pos = |s: usize| order.iter().position(|&o| o == s).unwrap_or(usize::MAX);
        for i in 0..self.links.len() {
            let l = &self.links[i];
            if pos(l.from.slave) > pos(l.to.slave) {
                self.read_var(l.from)?;
                self.transfer(i)?;
            }
        }
        for e in &mut self.slaves {
            e.slave.exit_initialization()?;
        }
        for s in 0..self.slaves.len() {
            self.read_outputs(s)?;
        }
        self.initialised = true;
        Ok(())
    }

    /// Advance one base step.
    pub fn step(&mut self) -> Result<()> {
        if !self.initialised {
            return Err(Error::ssp("step before initialize"));
        }
        let mut alg = std::mem::replace(&mut self.algorithm, Box::new(FixedStepJacobi));
        let r = alg.step(self, self.ticks);
        self.algorithm = alg;
        r?;
        self.ticks += 1;
        Ok(())
    }

    /// Terminate all slaves (errors of the first failing one returned,
    /// all are terminated).
    pub fn terminate(&mut self) -> Result<()> {
        let mut first = None;
        for e in &mut self.slaves {
            if let Err(err) = e.slave.terminate() {
                first.get_or_insert(err);
            }
        }
        first.map_or(Ok(()), Err)
    }

    /// Save the state of every slave.
    pub fn save_state(&mut self) -> Result<SavedState> {
        let mut handles = Vec::new();
        for e in &mut self.slaves {
            handles.push(e.slave.save_state()?);
        }
        Ok(SavedState {
            ticks: self.ticks,
            handles,
            values: self.slaves.iter().map(|e| e.values.clone()).collect(),
        })
    }

    /// Restore a state saved by [`Execution::save_state`].
    pub fn restore_state(&mut self, s: &SavedState) -> Result<()> {
        for (e, &h) in self.slaves.iter_mut().zip(&s.handles) {
            e.slave.restore_state(h)?;
        }
        for (e, v) in self.slaves.iter_mut().zip(&s.values) {
            e.values = v.clone();
        }
        for l in &mut self.links {
            l.last_set = None;
            if let Some(acc) = &mut l.avg {
                acc.sum.iter_mut().for_each(|x| *x = 0.0);
                acc.samples = 0;
                acc.weight_ticks = 0;
            }
        }
        self.ticks = s.ticks;
        Ok(())
    }

    // ---- used by the algorithms

    /// Is slave `s` due to step at tick `n`?
    pub(crate) fn due(&self, s: usize, n: u64) -> bool {
        n.is_multiple_of(self.slaves[s].multiple)
    }

    /// Set every connected input of slave `s` from the buffers.
    pub(crate) fn set_inputs(&mut self, s: usize) -> Result<()> {
        for i in 0..self.links.len() {
            if self.links[i].to.slave == s {
                self.transfer(i)?;
            }
        }
        Ok(())
    }

    fn transfer(&mut self, i: usize) -> Result<()> {
        let (from, to) = (self.links[i].from, self.links[i].to);
        let dest_ticks = self.slaves[to.slave].multiple;
        let mut v = self.slaves[from.slave].values[from.var].clone();
        if let Some(acc) = &mut self.links[i].avg {
            if acc.samples > 0 {
                if acc.samples == 1 && acc.weight_ticks == dest_ticks {
                    v = Values::Real(acc.last.clone());
                } else {
                    let h_dest = self.clock.duration(dest_ticks);
                    v = Values::Real(acc.sum.iter().map(|x| x / h_dest).collect());
                }
                acc.sum.iter_mut().for_each(|x| *x = 0.0);
                acc.samples = 0;
                acc.weight_ticks = 0;
            }
        }
        let discrete = !matches!(v, Values::Real(_));
        if discrete && self.links[i].last_set.as_ref() == Some(&v) {
            return Ok(());
        }
        let e = &mut self.slaves[to.slave];
        e.slave.set(to.var, &v)?;
        e.values[to.var] = v.clone();
        self.links[i].last_set = Some(v);
        Ok(())
    }

    fn read_var(&mut self, r: VarRef) -> Result<()> {
        let e = &mut self.slaves[r.slave];
        let mut buf = std::mem::replace(&mut e.values[r.var], Values::Real(Vec::new()));
        let res = e.slave.get(r.var, &mut buf);
        e.values[r.var] = buf;
        res
    }

    /// Step slave `s` from tick `n` and read its outputs.
    pub(crate) fn step_slave(&mut self, s: usize, n: u64) -> Result<()> {
        let m = self.slaves[s].multiple;
        let t = self.clock.time(n);
        let h = self.clock.duration(m);
        let t0 = std::time::Instant::now();
        let stepped = self.slaves[s].slave.do_step(t, h);
        self.unit_seconds += t0.elapsed().as_secs_f64();
        stepped?;
        self.read_outputs(s)?;
        for l in &mut self.links {
            if let (true, Some(acc)) = (l.from.slave == s, &mut l.avg) {
                if let Values::Real(x) = &self.slaves[s].values[l.from.var] {
                    for (a, xi) in acc.sum.iter_mut().zip(x) {
                        *a += xi * h;
                    }
                    acc.samples += 1;
                    acc.weight_ticks += m;
                    acc.last.clone_from(x);
                }
            }
        }
        // Instability guard: a non-finite output stops the run.
        let e = &self.slaves[s];
        for &v in &e.read {
            if let Some((i, x)) = e.values[v].first_non_finite() {
                let info = &e.slave.variables()[v];
                return Err(Error::RunFailed {
                    time_s: self.clock.time(n + m),
                    unit: e.slave.name().to_string(),
                    message: format!(
                        "output {}{} became {x} (numerical instability)",
                        info.name,
                        if info.len > 1 {
                            format!("[{i}]")
                        } else {
                            String::new()
                        }
                    ),
                });
            }
        }
        Ok(())
    }

    fn read_outputs(&mut self, s: usize) -> Result<()> {
        let read = self.slaves[s].read.clone();
        for v in read {
            self.read_var(VarRef { slave: s, var: v })?;
        }
        Ok(())
    }

    /// The slaves' step multiples.
    pub fn multiple(&self, s: usize) -> u64 {
        self.slaves[s].multiple
    }

    /// Number of slaves.
    pub fn len(&self) -> usize {
        self.slaves.len()
    }

    /// No slaves?
    pub fn is_empty(&self) -> bool {
        self.slaves.is_empty()
    }
}

/// A saved execution state.
#[derive(Debug, Clone)]
pub struct SavedState {
    pub ticks: u64,
    handles: Vec<usize>,
    values: Vec<Vec<Values>>,
}

/// Receives the values after initialisation and after every base step.
pub trait Observer {
    /// Called once before initialisation: resolve and [`Execution::watch`]
    /// the variables to record.
    fn start(&mut self, exec: &mut Execution) -> Result<()>;
    /// Called after initialisation and after every base step.
    fn observe(&mut self, exec: &Execution) -> Result<()>;
}

#[cfg(test)]
mod tests;
