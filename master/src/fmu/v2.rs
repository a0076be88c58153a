//! FMI 2.0 co-simulation import.

use std::ffi::{CStr, CString};
use std::os::raw::{c_char, c_int, c_uint, c_void};
use std::path::Path;
use std::sync::Arc;

use fmi_export::ffi::{fmi2CallbackFunctions, fmi2Type};
use fmi_export::host::{fmi2_callbacks, LogSink};

use super::core::InstanceCore;
use super::{check_len, file_uri, sym, ModelDescription, ModelVariable, StateHandle};
use crate::error::{Error, Result};

type Comp = *mut c_void;
type Vr = c_uint;
type St = c_int;

/// The FMI 2.0 functions the master calls, resolved from the library.
pub(crate) struct Api2 {
    get_version: unsafe extern "C" fn() -> *const c_char,
    instantiate: unsafe extern "C" fn(
        *const c_char,
        fmi2Type,
        *const c_char,
        *const c_char,
        *const fmi2CallbackFunctions,
        c_int,
        c_int,
    ) -> Comp,
    free_instance: unsafe extern "C" fn(Comp),
    setup_experiment: unsafe extern "C" fn(Comp, c_int, f64, f64, c_int, f64) -> St,
    enter_init: unsafe extern "C" fn(Comp) -> St,
    exit_init: unsafe extern "C" fn(Comp) -> St,
    terminate: unsafe extern "C" fn(Comp) -> St,
    get_real: unsafe extern "C" fn(Comp, *const Vr, usize, *mut f64) -> St,
    get_integer: unsafe extern "C" fn(Comp, *const Vr, usize, *mut c_int) -> St,
    get_boolean: unsafe extern "C" fn(Comp, *const Vr, usize, *mut c_int) -> St,
    set_real: unsafe extern "C" fn(Comp, *const Vr, usize, *const f64) -> St,
    set_integer: unsafe extern "C" fn(Comp, *const Vr, usize, *const c_int) -> St,
    set_boolean: unsafe extern "C" fn(Comp, *const Vr, usize, *const c_int) -> St,
    get_state: unsafe extern "C" fn(Comp, *mut *mut c_void) -> St,
    set_state: unsafe extern "C" fn(Comp, *mut c_void) -> St,
    free_state: unsafe extern "C" fn(Comp, *mut *mut c_void) -> St,
    serialized_size: unsafe extern "C" fn(Comp, *mut c_void, *mut usize) -> St,
    serialize: unsafe extern "C" fn(Comp, *mut c_void, *mut c_char, usize) -> St,
    deserialize: unsafe extern "C" fn(Comp, *const c_char, usize, *mut *mut c_void) -> St,
    do_step: unsafe extern "C" fn(Comp, f64, f64, c_int) -> St,
    // Keeps the function pointers above valid.
    _lib: libloading::Library,
}

impl Api2 {
    pub(crate) fn load(lib: libloading::Library) -> Result<Self, String> {
        let api = Api2 {
            get_version: sym(&lib, "fmi2GetVersion")?,
            instantiate: sym(&lib, "fmi2Instantiate")?,
            free_instance: sym(&lib, "fmi2FreeInstance")?,
            setup_experiment: sym(&lib, "fmi2SetupExperiment")?,
            enter_init: sym(&lib, "fmi2EnterInitializationMode")?,
            exit_init: sym(&lib, "fmi2ExitInitializationMode")?,
            terminate: sym(&lib, "fmi2Terminate")?,
            get_real: sym(&lib, "fmi2GetReal")?,
            get_integer: sym(&lib, "fmi2GetInteger")?,
            get_boolean: sym(&lib, "fmi2GetBoolean")?,
            set_real: sym(&lib, "fmi2SetReal")?,
            set_integer: sym(&lib, "fmi2SetInteger")?,
            set_boolean: sym(&lib, "fmi2SetBoolean")?,
            get_state: sym(&lib, "fmi2GetFMUstate")?,
            set_state: sym(&lib, "fmi2SetFMUstate")?,
            free_state: sym(&lib, "fmi2FreeFMUstate")?,
            serialized_size: sym(&lib, "fmi2SerializedFMUstateSize")?,
            serialize: sym(&lib, "fmi2SerializeFMUstate")?,
            deserialize: sym(&lib, "fmi2DeSerializeFMUstate")?,
            do_step: sym(&lib, "fmi2DoStep")?,
            _lib: lib,
        };
        // SAFETY: fmi2GetVersion takes no arguments and returns a static string.
        let v = unsafe { (api.get_version)() };
        let v = if v.is_null() {
            String::new()
        } else {
            // SAFETY: non-null, NUL-terminated per the standard.
            unsafe { CStr::from_ptr(v) }.to_string_lossy().into_owned()
        };
        if v != "2.0" {
            return Err(format!(
                "fmi2GetVersion returned \"{v}\", expected \"2.0\" (binary does not match the model description)"
            ));
        }
        Ok(api)
    }
}

/// One FMI 2.0 co-simulation instance. Terminated and freed on drop.
pub struct Fmu2Instance {
    api: Arc<Api2>,
    comp: Comp,
    // Must outlive `comp` (the FMU may keep the pointer), as the core's sink.
    _callbacks: Box<fmi2CallbackFunctions>,
    core: InstanceCore,
}

// SAFETY: an instance is used from one thread at a time (&mut self for
// every call); FMI allows moving an instance between threads.
unsafe impl Send for Fmu2Instance {}

impl Fmu2Instance {
    pub(crate) fn new(
        api: Arc<Api2>,
        md: &ModelDescription,
        name: &str,
        resources: &Path,
    ) -> Result<Self> {
        let sink = Box::new(LogSink::collecting().named(name));
        let callbacks = Box::new(fmi2_callbacks(sink.env()));
        let cname = cstring(name)?;
        let guid = cstring(&md.token)?;
        let uri = cstring(&file_uri(resources))?;
        // SAFETY: valid C strings and a callbacks struct that lives as long
        // as the instance.
        let comp = unsafe {
            (api.instantiate)(
                cname.as_ptr(),
                fmi2Type::fmi2CoSimulation,
                guid.as_ptr(),
                uri.as_ptr(),
                &*callbacks,
                0,
                0,
            )
        };
        if comp.is_null() {
            return Err(InstanceCore::instantiate_failed(
                name,
                "fmi2Instantiate",
                &sink,
            ));
        }
        Ok(Fmu2Instance {
            api,
            comp,
            _callbacks: callbacks,
            core: InstanceCore::new("fmi2", name, sink),
        })
    }

    pub fn name(&self) -> &str {
        &self.core.name
    }

    pub fn take_log(&self) -> Vec<String> {
        self.core.take_log()
    }

    fn check(&self, call: &str, st: St) -> Result<()> {
        self.core.check(call, st)
    }

    pub fn enter_initialization_mode(&mut self, start: f64, stop: Option<f64>) -> Result<()> {
        // SAFETY: live component.
        let st = unsafe {
            (self.api.setup_experiment)(
                self.comp,
                0,
                0.0,
                start,
                stop.is_some() as c_int,
                stop.unwrap_or(0.0),
            )
        };
        self.check("fmi2SetupExperiment", st)?;
        // SAFETY: live component.
        let st = unsafe { (self.api.enter_init)(self.comp) };
        self.check("fmi2EnterInitializationMode", st)?;
        self.core.initialised = true;
        Ok(())
    }

    pub fn exit_initialization_mode(&mut self) -> Result<()> {
        // SAFETY: live component.
        let st = unsafe { (self.api.exit_init)(self.comp) };
        self.check("fmi2ExitInitializationMode", st)
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Result<()> {
        self.core.stepped = true;
        // SAFETY: live component.
        let st = unsafe { (self.api.do_step)(self.comp, t, h, 1) };
        self.check("fmi2DoStep", st)
    }

    pub fn terminate(&mut self) -> Result<()> {
        if !self.core.terminate_due() {
            return Ok(());
        }
        // SAFETY: live component.
        let st = unsafe { (self.api.terminate)(self.comp) };
        self.check("fmi2Terminate", st)
    }

    pub fn get_real(&mut self, v: &ModelVariable, out: &mut [f64]) -> Result<()> {
        check_len(&self.core.name, v, out.len())?;
        // SAFETY: vrs and out have v.len elements.
        let st = unsafe {
            (self.api.get_real)(self.comp, v.vrs.as_ptr(), v.vrs.len(), out.as_mut_ptr())
        };
        self.check(&format!("fmi2GetReal({})", v.name), st)
    }

    pub fn set_real(&mut self, v: &ModelVariable, vals: &[f64]) -> Result<()> {
        check_len(&self.core.name, v, vals.len())?;
        // SAFETY: vrs and vals have v.len elements.
        let st =
            unsafe { (self.api.set_real)(self.comp, v.vrs.as_ptr(), v.vrs.len(), vals.as_ptr()) };
        self.check(&format!("fmi2SetReal({})", v.name), st)
    }

    pub fn get_int(&mut self, v: &ModelVariable, out: &mut [i32]) -> Result<()> {
        check_len(&self.core.name, v, out.len())?;
        // SAFETY: as get_real.
        let st = unsafe {
            (self.api.get_integer)(self.comp, v.vrs.as_ptr(), v.vrs.len(), out.as_mut_ptr())
        };
        self.check(&format!("fmi2GetInteger({})", v.name), st)
    }

    pub fn set_int(&mut self, v: &ModelVariable, vals: &[i32]) -> Result<()> {
        check_len(&self.core.name, v, vals.len())?;
        // SAFETY: as set_real.
        let st = unsafe {
            (self.api.set_integer)(self.comp, v.vrs.as_ptr(), v.vrs.len(), vals.as_ptr())
        };
        self.check(&format!("fmi2SetInteger({})", v.name), st)
    }

    pub fn get_bool(&mut self, v: &ModelVariable, out: &mut [bool]) -> Result<()> {
        check_len(&self.core.name, v, out.len())?;
        let mut raw = vec![0 as c_int; out.len()];
        // SAFETY: as get_real.
        let st = unsafe {
            (self.api.get_boolean)(self.comp, v.vrs.as_ptr(), v.vrs.len(), raw.as_mut_ptr())
        };
        self.check(&format!("fmi2GetBoolean({})", v.name), st)?;
        for (o, r) in out.iter_mut().zip(raw) {
            *o = r != 0;
        }
        Ok(())
    }

    pub fn set_bool(&mut self, v: &ModelVariable, vals: &[bool]) -> Result<()> {
        check_len(&self.core.name, v, vals.len())?;
        let raw: Vec<c_int> = vals.iter().map(|&b| b as c_int).collect();
        // SAFETY: as set_real.
        let st =
            unsafe { (self.api.set_boolean)(self.comp, v.vrs.as_ptr(), v.vrs.len(), raw.as_ptr()) };
        self.check(&format!("fmi2SetBoolean({})", v.name), st)
    }

    pub fn get_state(&mut self) -> Result<StateHandle> {
        let mut s: *mut c_void = std::ptr::null_mut();
        // SAFETY: live component; s receives a new state.
        let st = unsafe { (self.api.get_state)(self.comp, &mut s) };
        self.check("fmi2GetFMUstate", st)?;
        Ok(self.core.push_state(s))
    }

    fn state(&self, h: StateHandle) -> Result<*mut c_void> {
        self.core.state(h)
    }

    pub fn set_state(&mut self, h: StateHandle) -> Result<()> {
        let s = self.state(h)?;
        // SAFETY: s is a live state of this component.
        let st = unsafe { (self.api.set_state)(self.comp, s) };
        self.check("fmi2SetFMUstate", st)
    }

    pub fn free_state(&mut self, h: StateHandle) -> Result<()> {
        let mut s = self.state(h)?;
        // SAFETY: s is a live state of this component.
        let st = unsafe { (self.api.free_state)(self.comp, &mut s) };
        self.core.forget_state(h);
        self.check("fmi2FreeFMUstate", st)
    }

    pub fn serialize_state(&mut self, h: StateHandle) -> Result<Vec<u8>> {
        let s = self.state(h)?;
        let mut n = 0usize;
        // SAFETY: live state.
        let st = unsafe { (self.api.serialized_size)(self.comp, s, &mut n) };
        self.check("fmi2SerializedFMUstateSize", st)?;
        let mut buf = vec![0u8; n];
        // SAFETY: buf holds n bytes.
        let st = unsafe { (self.api.serialize)(self.comp, s, buf.as_mut_ptr() as *mut c_char, n) };
        self.check("fmi2SerializeFMUstate", st)?;
        Ok(buf)
    }

    pub fn deserialize_state(&mut self, bytes: &[u8]) -> Result<StateHandle> {
        let mut s: *mut c_void = std::ptr::null_mut();
        // SAFETY: bytes is a valid buffer.
        let st = unsafe {
            (self.api.deserialize)(
                self.comp,
                bytes.as_ptr() as *const c_char,
                bytes.len(),
                &mut s,
            )
        };
        self.check("fmi2DeSerializeFMUstate", st)?;
        Ok(self.core.push_state(s))
    }
}

impl Drop for Fmu2Instance {
    fn drop(&mut self) {
        let _ = self.terminate();
        for mut s in self.core.take_live_states() {
            // SAFETY: live state of this component.
            unsafe { (self.api.free_state)(self.comp, &mut s) };
        }
        // SAFETY: comp is live and never used again.
        unsafe { (self.api.free_instance)(self.comp) };
    }
}

pub(crate) fn cstring(s: &str) -> Result<CString> {
    CString::new(s).map_err(|_| Error::ssp(format!("string contains a NUL byte: {s:?}")))
}
