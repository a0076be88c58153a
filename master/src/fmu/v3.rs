//! FMI 3.0 co-simulation import.

use std::ffi::CStr;
use std::os::raw::{c_char, c_int, c_void};
use std::path::Path;
use std::sync::Arc;

use fmi_export::ffi::{fmi3IntermediateUpdateCallback, fmi3LogMessageCallback};
use fmi_export::host::{fmi3_log_message, LogSink};

use super::core::InstanceCore;
use super::v2::cstring;
use super::{check_len, sym, ModelDescription, ModelVariable, StateHandle};
use crate::error::{Error, Result};

type Inst = *mut c_void;
type Vr = u32;
type St = c_int;

/// The FMI 3.0 functions the master calls, resolved from the library.
pub(crate) struct Api3 {
    get_version: unsafe extern "C" fn() -> *const c_char,
    instantiate: unsafe extern "C" fn(
        *const c_char,
        *const c_char,
        *const c_char,
        bool,
        bool,
        bool,
        bool,
        *const Vr,
        usize,
        *mut c_void,
        fmi3LogMessageCallback,
        fmi3IntermediateUpdateCallback,
    ) -> Inst,
    free_instance: unsafe extern "C" fn(Inst),
    enter_init: unsafe extern "C" fn(Inst, bool, f64, f64, bool, f64) -> St,
    exit_init: unsafe extern "C" fn(Inst) -> St,
    terminate: unsafe extern "C" fn(Inst) -> St,
    get_f64: unsafe extern "C" fn(Inst, *const Vr, usize, *mut f64, usize) -> St,
    get_i32: unsafe extern "C" fn(Inst, *const Vr, usize, *mut i32, usize) -> St,
    get_bool: unsafe extern "C" fn(Inst, *const Vr, usize, *mut bool, usize) -> St,
    set_f64: unsafe extern "C" fn(Inst, *const Vr, usize, *const f64, usize) -> St,
    set_i32: unsafe extern "C" fn(Inst, *const Vr, usize, *const i32, usize) -> St,
    set_bool: unsafe extern "C" fn(Inst, *const Vr, usize, *const bool, usize) -> St,
    get_state: unsafe extern "C" fn(Inst, *mut *mut c_void) -> St,
    set_state: unsafe extern "C" fn(Inst, *mut c_void) -> St,
    free_state: unsafe extern "C" fn(Inst, *mut *mut c_void) -> St,
    serialized_size: unsafe extern "C" fn(Inst, *mut c_void, *mut usize) -> St,
    serialize: unsafe extern "C" fn(Inst, *mut c_void, *mut u8, usize) -> St,
    deserialize: unsafe extern "C" fn(Inst, *const u8, usize, *mut *mut c_void) -> St,
    #[allow(clippy::type_complexity)]
    do_step:
        unsafe extern "C" fn(Inst, f64, f64, bool, *mut bool, *mut bool, *mut bool, *mut f64) -> St,
    _lib: libloading::Library,
}

impl Api3 {
    pub(crate) fn load(lib: libloading::Library) -> Result<Self, String> {
        let api = Api3 {
            get_version: sym(&lib, "fmi3GetVersion")?,
            instantiate: sym(&lib, "fmi3InstantiateCoSimulation")?,
            free_instance: sym(&lib, "fmi3FreeInstance")?,
            enter_init: sym(&lib, "fmi3EnterInitializationMode")?,
            exit_init: sym(&lib, "fmi3ExitInitializationMode")?,
            terminate: sym(&lib, "fmi3Terminate")?,
            get_f64: sym(&lib, "fmi3GetFloat64")?,
            get_i32: sym(&lib, "fmi3GetInt32")?,
            get_bool: sym(&lib, "fmi3GetBoolean")?,
            set_f64: sym(&lib, "fmi3SetFloat64")?,
            set_i32: sym(&lib, "fmi3SetInt32")?,
            set_bool: sym(&lib, "fmi3SetBoolean")?,
            get_state: sym(&lib, "fmi3GetFMUState")?,
            set_state: sym(&lib, "fmi3SetFMUState")?,
            free_state: sym(&lib, "fmi3FreeFMUState")?,
            serialized_size: sym(&lib, "fmi3SerializedFMUStateSize")?,
            serialize: sym(&lib, "fmi3SerializeFMUState")?,
            deserialize: sym(&lib, "fmi3DeserializeFMUState")?,
            do_step: sym(&lib, "fmi3DoStep")?,
            _lib: lib,
        };
        // SAFETY: no arguments, returns a static string.
        let v = unsafe { (api.get_version)() };
        let v = if v.is_null() {
            String::new()
        } else {
            // SAFETY: non-null, NUL-terminated.
            unsafe { CStr::from_ptr(v) }.to_string_lossy().into_owned()
        };
        if !v.starts_with("3.") {
            return Err(format!(
                "fmi3GetVersion returned \"{v}\", expected \"3.x\" (binary does not match the model description)"
            ));
        }
        Ok(api)
    }
}

/// One FMI 3.0 co-simulation instance. Terminated and freed on drop.
pub struct Fmu3Instance {
    api: Arc<Api3>,
    inst: Inst,
    core: InstanceCore,
}

// SAFETY: see Fmu2Instance.
unsafe impl Send for Fmu3Instance {}

impl Fmu3Instance {
    pub(crate) fn new(
        api: Arc<Api3>,
        md: &ModelDescription,
        name: &str,
        resources: &Path,
    ) -> Result<Self> {
        let sink = Box::new(LogSink::collecting().named(name));
        let cname = cstring(name)?;
        let token = cstring(&md.token)?;
        let mut res = resources.to_string_lossy().into_owned();
        if !res.ends_with('/') {
            res.push('/');
        }
        let res = cstring(&res)?;
        // SAFETY: valid C strings; the sink outlives the instance.
        let inst = unsafe {
            (api.instantiate)(
                cname.as_ptr(),
                token.as_ptr(),
                res.as_ptr(),
                false,
                false,
                false,
                false,
                std::ptr::null(),
                0,
                sink.env(),
                fmi3_log_message(),
                None,
            )
        };
        if inst.is_null() {
            return Err(InstanceCore::instantiate_failed(
                name,
                "fmi3InstantiateCoSimulation",
                &sink,
            ));
        }
        Ok(Fmu3Instance {
            api,
            inst,
            core: InstanceCore::new("fmi3", name, sink),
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
        // SAFETY: live instance.
        let st = unsafe {
            (self.api.enter_init)(
                self.inst,
                false,
                0.0,
                start,
                stop.is_some(),
                stop.unwrap_or(0.0),
            )
        };
        self.check("fmi3EnterInitializationMode", st)?;
        self.core.initialised = true;
        Ok(())
    }

    pub fn exit_initialization_mode(&mut self) -> Result<()> {
        // SAFETY: live instance.
        let st = unsafe { (self.api.exit_init)(self.inst) };
        self.check("fmi3ExitInitializationMode", st)
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Result<()> {
        self.core.stepped = true;
        let (mut ev, mut term, mut early) = (false, false, false);
        let mut last = t;
        // SAFETY: live instance, valid out pointers.
        let st = unsafe {
            (self.api.do_step)(
                self.inst, t, h, true, &mut ev, &mut term, &mut early, &mut last,
            )
        };
        self.check("fmi3DoStep", st)?;
        if term {
            return Err(Error::FmiCall {
                instance: self.core.name.clone(),
                call: "fmi3DoStep".into(),
                status: format!("terminateSimulation requested at t = {last:e} s"),
                log: self.take_log(),
                before_stepping: false,
            });
        }
        Ok(())
    }

    pub fn terminate(&mut self) -> Result<()> {
        if !self.core.terminate_due() {
            return Ok(());
        }
        // SAFETY: live instance.
        let st = unsafe { (self.api.terminate)(self.inst) };
        self.check("fmi3Terminate", st)
    }

    pub fn get_real(&mut self, v: &ModelVariable, out: &mut [f64]) -> Result<()> {
        check_len(&self.core.name, v, out.len())?;
        // SAFETY: out has v.len values for the vrs.
        let st = unsafe {
            (self.api.get_f64)(
                self.inst,
                v.vrs.as_ptr(),
                v.vrs.len(),
                out.as_mut_ptr(),
                out.len(),
            )
        };
        self.check(&format!("fmi3GetFloat64({})", v.name), st)
    }

    pub fn set_real(&mut self, v: &ModelVariable, vals: &[f64]) -> Result<()> {
        check_len(&self.core.name, v, vals.len())?;
        // SAFETY: as get_real.
        let st = unsafe {
            (self.api.set_f64)(
                self.inst,
                v.vrs.as_ptr(),
                v.vrs.len(),
                vals.as_ptr(),
                vals.len(),
            )
        };
        self.check(&format!("fmi3SetFloat64({})", v.name), st)
    }

    pub fn get_int(&mut self, v: &ModelVariable, out: &mut [i32]) -> Result<()> {
        check_len(&self.core.name, v, out.len())?;
        // SAFETY: as get_real.
        let st = unsafe {
            (self.api.get_i32)(
                self.inst,
                v.vrs.as_ptr(),
                v.vrs.len(),
                out.as_mut_ptr(),
                out.len(),
            )
        };
        self.check(&format!("fmi3GetInt32({})", v.name), st)
    }

    pub fn set_int(&mut self, v: &ModelVariable, vals: &[i32]) -> Result<()> {
        check_len(&self.core.name, v, vals.len())?;
        // SAFETY: as get_real.
        let st = unsafe {
            (self.api.set_i32)(
                self.inst,
                v.vrs.as_ptr(),
                v.vrs.len(),
                vals.as_ptr(),
                vals.len(),
            )
        };
        self.check(&format!("fmi3SetInt32({})", v.name), st)
    }

    pub fn get_bool(&mut self, v: &ModelVariable, out: &mut [bool]) -> Result<()> {
        check_len(&self.core.name, v, out.len())?;
        // SAFETY: as get_real.
        let st = unsafe {
            (self.api.get_bool)(
                self.inst,
                v.vrs.as_ptr(),
                v.vrs.len(),
                out.as_mut_ptr(),
                out.len(),
            )
        };
        self.check(&format!("fmi3GetBoolean({})", v.name), st)
    }

    pub fn set_bool(&mut self, v: &ModelVariable, vals: &[bool]) -> Result<()> {
        check_len(&self.core.name, v, vals.len())?;
        // SAFETY: as get_real.
        let st = unsafe {
            (self.api.set_bool)(
                self.inst,
                v.vrs.as_ptr(),
                v.vrs.len(),
                vals.as_ptr(),
                vals.len(),
            )
        };
        self.check(&format!("fmi3SetBoolean({})", v.name), st)
    }

    pub fn get_state(&mut self) -> Result<StateHandle> {
        let mut s: *mut c_void = std::ptr::null_mut();
        // SAFETY: live instance.
        let st = unsafe { (self.api.get_state)(self.inst, &mut s) };
        self.check("fmi3GetFMUState", st)?;
        Ok(self.core.push_state(s))
    }

    fn state(&self, h: StateHandle) -> Result<*mut c_void> {
        self.core.state(h)
    }

    pub fn set_state(&mut self, h: StateHandle) -> Result<()> {
        let s = self.state(h)?;
        // SAFETY: live state.
        let st = unsafe { (self.api.set_state)(self.inst, s) };
        self.check("fmi3SetFMUState", st)
    }

    pub fn free_state(&mut self, h: StateHandle) -> Result<()> {
        let mut s = self.state(h)?;
        // SAFETY: live state.
        let st = unsafe { (self.api.free_state)(self.inst, &mut s) };
        self.core.forget_state(h);
        self.check("fmi3FreeFMUState", st)
    }

    pub fn serialize_state(&mut self, h: StateHandle) -> Result<Vec<u8>> {
        let s = self.state(h)?;
        let mut n = 0usize;
        // SAFETY: live state.
        let st = unsafe { (self.api.serialized_size)(self.inst, s, &mut n) };
        self.check("fmi3SerializedFMUStateSize", st)?;
        let mut buf = vec![0u8; n];
        // SAFETY: buf holds n bytes.
        let st = unsafe { (self.api.serialize)(self.inst, s, buf.as_mut_ptr(), n) };
        self.check("fmi3SerializeFMUState", st)?;
        Ok(buf)
    }

    pub fn deserialize_state(&mut self, bytes: &[u8]) -> Result<StateHandle> {
        let mut s: *mut c_void = std::ptr::null_mut();
        // SAFETY: valid buffer.
        let st = unsafe { (self.api.deserialize)(self.inst, bytes.as_ptr(), bytes.len(), &mut s) };
        self.check("fmi3DeserializeFMUState", st)?;
        Ok(self.core.push_state(s))
    }
}

impl Drop for Fmu3Instance {
    fn drop(&mut self) {
        let _ = self.terminate();
        for mut s in self.core.take_live_states() {
            // SAFETY: live state of this instance.
            unsafe { (self.api.free_state)(self.inst, &mut s) };
        }
        // SAFETY: live instance, never used again.
        unsafe { (self.api.free_instance)(self.inst) };
    }
}
