//! FMI 2.0 co-simulation entry points, generic over the model. The
//! [`crate::export_fmu!`] macro generates one `#[no_mangle] extern "C"`
//! function per FMI 2.0 function (FMI 2.0 sections 2.1 and 4.2) that
//! forwards here.
//!
//! Value references: vr 0 = `time`, then one flat index space over all
//! slots (see [`crate::layout`]).
#![allow(clippy::missing_safety_doc)] // every function: the FMI 2.0 contract

use std::os::raw::{c_char, c_int};
use std::panic::{catch_unwind, AssertUnwindSafe};

use crate::description::FmiVersion;
use crate::ffi::{
    fmi2Boolean, fmi2Byte, fmi2CallbackFunctions, fmi2Component, fmi2FMUstate, fmi2Integer,
    fmi2Real, fmi2Status, fmi2String, fmi2ValueReference,
};
use crate::glue::{self, opt_str, out, req_str, slice, slice_mut, Target};
use crate::instance::{
    resources_from, FmiError, Instance, InstantiateArgs, Logger, Status, ALIVE, ANY, ERROR, INIT,
    INSTANTIATED, STEP, TERMINATED,
};
use crate::layout::TIME_VR;
use crate::model::{FmuModel, VarType};

const V: FmiVersion = FmiVersion::Fmi2;

// State masks (FMI 2.0 section 4.2.4, table of allowed calls; as in the
// Reference FMUs' fmi2Functions.c, restricted to synchronous CS).
pub const MASK_SET_DEBUG_LOGGING: u32 = ALIVE;
pub const MASK_SETUP_EXPERIMENT: u32 = INSTANTIATED;
pub const MASK_ENTER_INIT: u32 = INSTANTIATED;
pub const MASK_EXIT_INIT: u32 = INIT;
pub const MASK_TERMINATE: u32 = STEP;
pub const MASK_RESET: u32 = ALIVE;
pub const MASK_GET: u32 = INIT | STEP | TERMINATED | ERROR;
pub const MASK_SET: u32 = INSTANTIATED | INIT | STEP;
pub const MASK_FMU_STATE: u32 = ALIVE;
pub const MASK_DO_STEP: u32 = STEP;
pub const MASK_GET_STATUS: u32 = STEP | TERMINATED | ERROR;

fn b(x: fmi2Boolean) -> bool {
    x != 0
}

unsafe fn with<M: FmuModel>(
    c: fmi2Component,
    fname: &str,
    mask: u32,
    f: impl FnOnce(&mut Instance<M>) -> Result<Status, FmiError>,
) -> fmi2Status {
    // SAFETY: forwarded.
    unsafe { glue::with::<M>(V, c, fname, mask, f) }.fmi2()
}

pub fn get_types_platform() -> *const c_char {
    crate::ffi::fmi2TypesPlatform.as_ptr()
}

pub fn get_version() -> *const c_char {
    crate::ffi::fmi2Version.as_ptr()
}

pub unsafe fn set_debug_logging<M: FmuModel>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n_categories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi2SetDebugLogging", MASK_SET_DEBUG_LOGGING, |inst| {
            let cats = slice(categories, n_categories, "categories")?;
            let mut names = Vec::with_capacity(cats.len());
            for &p in cats {
                names.push(req_str(p, "categories[i]")?.into_owned());
            }
            inst.set_debug_logging(b(logging_on), &names)?;
            Ok(Status::Ok)
        })
    }
}

/// The logger of an `fmi2CallbackFunctions` (none if null).
///
/// # Safety
/// `functions` is null or valid.
unsafe fn fmi2_logger(functions: *const fmi2CallbackFunctions) -> Logger {
    if functions.is_null() {
        Logger::Fmi2 {
            logger: None,
            env: std::ptr::null_mut(),
        }
    } else {
        // SAFETY: non-null, valid by the caller's contract.
        unsafe {
            Logger::Fmi2 {
                logger: (*functions).logger,
                env: (*functions).componentEnvironment,
            }
        }
    }
}

/// `fmi2Instantiate` (FMI 2.0 section 2.1.5).
pub unsafe fn instantiate<M: FmuModel>(
    instance_name: fmi2String,
    fmu_type: c_int,
    guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    // SAFETY: FMI contract: `functions` is null or valid.
    let panic_logger = unsafe { fmi2_logger(functions) };
    let r = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: FMI contract: null or valid pointers / strings.
        unsafe {
            let logger = fmi2_logger(functions);
            let name = opt_str(instance_name).map(|s| s.into_owned());
            let fail = |msg: String| {
                logger.log(
                    name.as_deref().unwrap_or(""),
                    Status::Error,
                    "logStatusError",
                    &format!("fmi2Instantiate: {msg}"),
                );
                std::ptr::null_mut()
            };
            if functions.is_null() {
                return fail("argument functions must not be NULL".into());
            }
            let Some(name) = name.clone() else {
                return fail("argument instanceName must not be NULL".into());
            };
            if name.is_empty() {
                return fail("argument instanceName must not be empty".into());
            }
            if fmu_type != 1 {
                return fail(format!(
                    "fmuType = {fmu_type}: this FMU supports only fmi2CoSimulation (1)"
                ));
            }
            let Some(guid) = opt_str(guid) else {
                return fail("argument fmuGUID must not be NULL".into());
            };
            let loc = opt_str(resource_location);
            let resources = match resources_from(loc.as_deref(), V) {
                Ok(r) => r,
                Err(e) => return fail(e),
            };
            match Instance::<M>::create(InstantiateArgs {
                version: V,
                name: &name,
                token: &guid,
                resources,
                logger,
                logging_on: b(logging_on),
            }) {
                Ok(inst) => Box::into_raw(inst) as fmi2Component,
                Err(e) => fail(e),
            }
        }
    }));
    r.unwrap_or_else(|p| {
        let msg = format!(
            "fmi2Instantiate: panic: {}",
            crate::instance::panic_message(&*p)
        );
        let _ = catch_unwind(AssertUnwindSafe(|| {
            panic_logger.log("", Status::Error, "logStatusError", &msg)
        }));
        std::ptr::null_mut()
    })
}

pub unsafe fn free_instance<M: FmuModel>(c: fmi2Component) {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: FMI contract.
        unsafe { Instance::<M>::free(c, V) }
    }));
}

pub unsafe fn setup_experiment<M: FmuModel>(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi2SetupExperiment", MASK_SETUP_EXPERIMENT, |inst| {
            inst.setup_experiment(
                b(tolerance_defined).then_some(tolerance),
                start_time,
                b(stop_time_defined).then_some(stop_time),
            )?;
            Ok(Status::Ok)
        })
    }
}

pub unsafe fn enter_initialization_mode<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi2EnterInitializationMode", MASK_ENTER_INIT, |inst| {
            inst.enter_initialization_mode()?;
            Ok(Status::Ok)
        })
    }
}

pub unsafe fn exit_initialization_mode<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi2ExitInitializationMode", MASK_EXIT_INIT, |inst| {
            inst.exit_initialization_mode()?;
            Ok(Status::Ok)
        })
    }
}

pub unsafe fn terminate<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi2Terminate", MASK_TERMINATE, |inst| {
            inst.terminate()?;
            Ok(Status::Ok)
        })
    }
}

pub unsafe fn reset<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi2Reset", MASK_RESET, |inst| {
            inst.reset()?;
            Ok(Status::Ok)
        })
    }
}

/// The store element of FMI 2 vr `vr` (one element per vr) of type `ty`;
/// `time` (vr 0) when `time_ok` (a Real get, or any set: setting it is
/// refused by [`glue::write_values`]).
fn target<M: FmuModel>(
    inst: &Instance<M>,
    vr: u32,
    ty: VarType,
    time_ok: bool,
) -> Result<Target, FmiError> {
    if vr == TIME_VR && time_ok {
        return Ok(Target::Time);
    }
    let (id, k) = inst.layout.fmi2_lookup(vr).ok_or(FmiError::UnknownVr(vr))?;
    glue::check_type(inst, vr, id, ty)?;
    let s = inst.io.offset[id.0] + k;
    Ok(Target::Slots(s..s + 1, id))
}

/// `fmi2Get*`: resolved and copied vr by vr (FMI 2.0 section 2.1.7).
fn get_values<M: FmuModel, T>(
    inst: &mut Instance<M>,
    vrs: &[u32],
    vals: &mut [T],
    ty: VarType,
    time: impl Fn(f64) -> T,
    read: impl Fn(&crate::model::Io, usize) -> T,
) -> Result<Status, FmiError> {
    if vrs.is_empty() {
        return Ok(Status::Ok);
    }
    inst.before_get()?;
    let inst = &*inst;
    let targets = vrs
        .iter()
        .map(|&r| target(inst, r, ty, ty == VarType::Real));
    glue::read_values(inst, targets, vals, time, read)
}

/// `fmi2Set*`: all or nothing (see [`glue::write_values`]).
fn set_values<M: FmuModel, T: Copy>(
    inst: &mut Instance<M>,
    vrs: &[u32],
    vals: &[T],
    ty: VarType,
    as_f64: impl Fn(T) -> Option<f64>,
    write: impl Fn(&mut crate::model::Io, usize, T),
) -> Result<Status, FmiError> {
    let at = |inst: &Instance<M>, k: usize| target(inst, vrs[k], ty, true);
    glue::write_values(inst, vrs, at, vals, as_f64, write)
}

pub unsafe fn get_real<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi2GetReal", MASK_GET, |inst| {
            let vrs = slice(vr, nvr, "vr")?;
            let vals = slice_mut(value, nvr, "value")?;
            get_values(inst, vrs, vals, VarType::Real, |t| t, |io, s| io.reals[s])
        })
    }
}

pub unsafe fn get_integer<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi2GetInteger", MASK_GET, |inst| {
            let vrs = slice(vr, nvr, "vr")?;
            let vals = slice_mut(value, nvr, "value")?;
            get_values(inst, vrs, vals, VarType::Integer, |_| 0, |io, s| io.ints[s])
        })
    }
}

pub unsafe fn get_boolean<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi2GetBoolean", MASK_GET, |inst| {
            let vrs = slice(vr, nvr, "vr")?;
            let vals = slice_mut(value, nvr, "value")?;
            get_values(
                inst,
                vrs,
                vals,
                VarType::Boolean,
                |_| 0,
                |io, s| io.bools[s] as fmi2Boolean,
            )
        })
    }
}

pub unsafe fn get_string<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi2GetString", MASK_GET, |_| {
            slice(vr, nvr, "vr")?;
            slice_mut(value, nvr, "value")?;
            if nvr == 0 {
                Ok(Status::Ok)
            } else {
                Err(FmiError::NoSuchType("String"))
            }
        })
    }
}

pub unsafe fn set_real<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi2SetReal", MASK_SET, |inst| {
            let vrs = slice(vr, nvr, "vr")?;
            let vals = slice(value, nvr, "value")?;
            set_values(inst, vrs, vals, VarType::Real, Some, |io, s, x| {
                io.reals[s] = x
            })
        })
    }
}

pub unsafe fn set_integer<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi2SetInteger", MASK_SET, |inst| {
            let vrs = slice(vr, nvr, "vr")?;
            let vals = slice(value, nvr, "value")?;
            set_values(
                inst,
                vrs,
                vals,
                VarType::Integer,
                |x| Some(x as f64),
                |io, s, x| io.ints[s] = x,
            )
        })
    }
}

pub unsafe fn set_boolean<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi2SetBoolean", MASK_SET, |inst| {
            let vrs = slice(vr, nvr, "vr")?;
            let vals = slice(value, nvr, "value")?;
            set_values(
                inst,
                vrs,
                vals,
                VarType::Boolean,
                |_| None,
                |io, s, x| io.bools[s] = x != 0,
            )
        })
    }
}

pub unsafe fn set_string<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi2SetString", MASK_SET, |_| {
            slice(vr, nvr, "vr")?;
            slice(value, nvr, "value")?;
            if nvr == 0 {
                Ok(Status::Ok)
            } else {
                Err(FmiError::NoSuchType("String"))
            }
        })
    }
}

pub unsafe fn get_fmu_state<M: FmuModel>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi2GetFMUstate", MASK_FMU_STATE, |inst| {
            glue::get_state(inst, state)
        })
    }
}

pub unsafe fn set_fmu_state<M: FmuModel>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi2SetFMUstate", MASK_FMU_STATE, |inst| {
            glue::set_state(inst, state)
        })
    }
}

pub unsafe fn free_fmu_state<M: FmuModel>(
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi2FreeFMUstate", MASK_FMU_STATE, |_| {
            glue::free_state::<M>(state)
        })
    }
}

pub unsafe fn serialized_fmu_state_size<M: FmuModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi2SerializedFMUstateSize", MASK_FMU_STATE, |_| {
            glue::serialized_size::<M>(state, size)
        })
    }
}

pub unsafe fn serialize_fmu_state<M: FmuModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi2SerializeFMUstate", MASK_FMU_STATE, |_| {
            glue::serialize::<M>(state, bytes as *mut u8, size)
        })
    }
}

pub unsafe fn deserialize_fmu_state<M: FmuModel>(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi2DeSerializeFMUstate", MASK_FMU_STATE, |inst| {
            glue::deserialize(inst, bytes as *const u8, size, state)
        })
    }
}

pub unsafe fn get_directional_derivative<M: FmuModel>(
    c: fmi2Component,
    _unknown: *const fmi2ValueReference,
    _n_unknown: usize,
    _known: *const fmi2ValueReference,
    _n_known: usize,
    _dv_known: *const fmi2Real,
    _dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: FMI contract.
    unsafe { glue::unsupported::<M>(V, c, "fmi2GetDirectionalDerivative") }.fmi2()
}

pub unsafe fn set_real_input_derivatives<M: FmuModel>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: FMI contract.
    unsafe { glue::unsupported::<M>(V, c, "fmi2SetRealInputDerivatives") }.fmi2()
}

pub unsafe fn get_real_output_derivatives<M: FmuModel>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: FMI contract.
    unsafe { glue::unsupported::<M>(V, c, "fmi2GetRealOutputDerivatives") }.fmi2()
}

/// `fmi2DoStep` (FMI 2.0 section 4.2.2).
pub unsafe fn do_step<M: FmuModel>(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    communication_step_size: fmi2Real,
    _no_set_fmu_state_prior_to_current_point: fmi2Boolean,
) -> fmi2Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi2DoStep", MASK_DO_STEP, |inst| {
            inst.do_step(current_communication_point, communication_step_size)?;
            Ok(Status::Ok)
        })
    }
}

pub unsafe fn cancel_step<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi2CancelStep", ANY, |_| {
            Err(FmiError::Invalid(
                "no asynchronous step in progress (canRunAsynchronuously = false)".into(),
            ))
        })
    }
}

// fmi2StatusKind (FMI 2.0 section 4.2.3)
const DO_STEP_STATUS: c_int = 0;
const LAST_SUCCESSFUL_TIME: c_int = 2;
const TERMINATED_KIND: c_int = 3;

pub unsafe fn get_status<M: FmuModel>(
    c: fmi2Component,
    kind: c_int,
    value: *mut fmi2Status,
) -> fmi2Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi2GetStatus", MASK_GET_STATUS, |_| {
            if kind == DO_STEP_STATUS {
                out(value, "value", fmi2Status::fmi2OK)?;
                Ok(Status::Ok)
            } else {
                Ok(Status::Discard)
            }
        })
    }
}

pub unsafe fn get_real_status<M: FmuModel>(
    c: fmi2Component,
    kind: c_int,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi2GetRealStatus", MASK_GET_STATUS, |inst| {
            if kind == LAST_SUCCESSFUL_TIME {
                out(value, "value", inst.time)?;
                Ok(Status::Ok)
            } else {
                Ok(Status::Discard)
            }
        })
    }
}

pub unsafe fn get_integer_status<M: FmuModel>(
    c: fmi2Component,
    _kind: c_int,
    _value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi2GetIntegerStatus", MASK_GET_STATUS, |_| {
            Ok(Status::Discard)
        })
    }
}

pub unsafe fn get_boolean_status<M: FmuModel>(
    c: fmi2Component,
    kind: c_int,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi2GetBooleanStatus", MASK_GET_STATUS, |_| {
            if kind == TERMINATED_KIND {
                out(value, "value", 0)?;
                Ok(Status::Ok)
            } else {
                Ok(Status::Discard)
            }
        })
    }
}

pub unsafe fn get_string_status<M: FmuModel>(
    c: fmi2Component,
    _kind: c_int,
    _value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi2GetStringStatus", MASK_GET_STATUS, |_| {
            Ok(Status::Discard)
        })
    }
}
