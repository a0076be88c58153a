//! What an FMI 2.0 and an FMI 3.0 instance of the importer share: the
//! instance name, the log sink, the life-cycle flags, the table of FMU
//! states and the status check that turns a non-OK status into an
//! [`Error::FmiCall`] with the FMU's log. `v2.rs` / `v3.rs` keep only the
//! calls, whose C signatures differ.

use std::os::raw::c_void;

use fmi_export::host::LogSink;

use super::{status_name, StateHandle};
use crate::error::{Error, Result};

pub(crate) struct InstanceCore {
    /// `"fmi2"` or `"fmi3"`: prefix of the status names in errors.
    prefix: &'static str,
    pub name: String,
    /// Must outlive the instance (the FMU keeps a pointer to it).
    sink: Box<LogSink>,
    pub initialised: bool,
    pub stepped: bool,
    terminated: bool,
    /// FMU states by handle; freed ones are null.
    states: Vec<*mut c_void>,
}

impl InstanceCore {
    pub fn new(prefix: &'static str, name: &str, sink: Box<LogSink>) -> Self {
        InstanceCore {
            prefix,
            name: name.to_string(),
            sink,
            initialised: false,
            stepped: false,
            terminated: false,
            states: Vec::new(),
        }
    }

    /// The error of an instantiate function that returned NULL.
    pub fn instantiate_failed(name: &str, call: &str, sink: &LogSink) -> Error {
        Error::FmiCall {
            instance: name.to_string(),
            call: call.into(),
            status: "NULL".into(),
            log: sink.take().iter().map(|r| r.to_string()).collect(),
            before_stepping: true,
        }
    }

    pub fn take_log(&self) -> Vec<String> {
        self.sink.take().iter().map(|r| r.to_string()).collect()
    }

    /// OK and Warning pass; any other status is an error of `call`.
    pub fn check(&self, call: &str, st: i32) -> Result<()> {
        match st {
            0 | 1 => Ok(()),
            s => Err(Error::FmiCall {
                instance: self.name.clone(),
                call: call.to_string(),
                status: format!("{}{}", self.prefix, status_name(s)),
                log: self.take_log(),
                before_stepping: !self.stepped,
            }),
        }
    }

    /// Should `terminate` be called now? (Once, and only after
    /// initialisation.)
    pub fn terminate_due(&mut self) -> bool {
        if self.terminated || !self.initialised {
            return false;
        }
        self.terminated = true;
        true
    }

    /// Keep a new FMU state; its handle.
    pub fn push_state(&mut self, s: *mut c_void) -> StateHandle {
        self.states.push(s);
        StateHandle(self.states.len() - 1)
    }

    /// The live state of handle `h`.
    pub fn state(&self, h: StateHandle) -> Result<*mut c_void> {
        match self.states.get(h.0) {
            Some(s) if !s.is_null() => Ok(*s),
            _ => Err(Error::FmiCall {
                instance: self.name.clone(),
                call: "FMU state".into(),
                status: "invalid or freed state handle".into(),
                log: Vec::new(),
                before_stepping: false,
            }),
        }
    }

    /// Forget a freed state.
    pub fn forget_state(&mut self, h: StateHandle) {
        self.states[h.0] = std::ptr::null_mut();
    }

    /// The states still live (to free them before the instance).
    pub fn take_live_states(&mut self) -> Vec<*mut c_void> {
        std::mem::take(&mut self.states)
            .into_iter()
            .filter(|s| !s.is_null())
            .collect()
    }
}
