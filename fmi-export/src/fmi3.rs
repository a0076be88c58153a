//! FMI 3.0 co-simulation entry points, generic over the model. The
//! [`crate::export_fmu!`] macro generates one `#[no_mangle] extern "C"`
//! function per FMI 3.0 function (FMI 3.0 sections 2.3 and 4.2; every
//! function of `fmi3Functions.h`, as bound by fmpy) that forwards here.
//!
//! Value references: vr 0 = `time`, variable `i` has vr `i + 1`; an array
//! variable transfers all its elements (FMI 3.0 section 2.2.6.2: `nValues`
//! is the total number of elements).
//!
//! Model Exchange, Scheduled Execution, event mode, clocks, configuration
//! mode and derivatives are not supported: those functions log
//! `"<function>: not supported by this FMU"` and return `fmi3Error`;
//! the instantiate functions for ME / SE return NULL.
#![allow(clippy::missing_safety_doc)] // every function: the FMI 3.0 contract

use std::os::raw::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};

use crate::description::FmiVersion;
use crate::ffi::{
    fmi3Binary, fmi3Boolean, fmi3Byte, fmi3Clock, fmi3DependencyKind, fmi3FMUState, fmi3Float32,
    fmi3Float64, fmi3Instance, fmi3InstanceEnvironment, fmi3Int16, fmi3Int32, fmi3Int64, fmi3Int8,
    fmi3IntervalQualifier, fmi3LogMessageCallback, fmi3Status, fmi3String, fmi3UInt16, fmi3UInt32,
    fmi3UInt64, fmi3UInt8, fmi3ValueReference,
};
use crate::glue::{self, opt_str, out, req_str, slice, slice_mut, Target};
use crate::instance::{
    resources_from, FmiError, Instance, InstantiateArgs, Logger, Status, ALIVE, ERROR, INIT,
    INSTANTIATED, STEP, TERMINATED,
};
use crate::layout::TIME_VR;
use crate::model::{FmuModel, Io, VarType};

const V: FmiVersion = FmiVersion::Fmi3;

// State masks (FMI 3.0 section 4.2, co-simulation state machine; as in
// the Reference FMUs' fmi3Functions.c, restricted to CS without event mode).
pub const MASK_SET_DEBUG_LOGGING: u32 = ALIVE;
pub const MASK_ENTER_INIT: u32 = INSTANTIATED;
pub const MASK_EXIT_INIT: u32 = INIT;
pub const MASK_TERMINATE: u32 = STEP;
pub const MASK_RESET: u32 = ALIVE;
pub const MASK_GET: u32 = INIT | STEP | TERMINATED | ERROR;
pub const MASK_SET: u32 = INSTANTIATED | INIT | STEP;
pub const MASK_FMU_STATE: u32 = ALIVE;
pub const MASK_DO_STEP: u32 = STEP;

unsafe fn with<M: FmuModel>(
    c: fmi3Instance,
    fname: &str,
    mask: u32,
    f: impl FnOnce(&mut Instance<M>) -> Result<Status, FmiError>,
) -> fmi3Status {
    // SAFETY: forwarded.
    unsafe { glue::with::<M>(V, c, fname, mask, f) }.fmi3()
}

unsafe fn unsupported<M: FmuModel>(c: fmi3Instance, fname: &str) -> fmi3Status {
    // SAFETY: forwarded.
    unsafe { glue::unsupported::<M>(V, c, fname) }.fmi3()
}

/// Typed access without variables of that type: OK for `nvr == 0`, else
/// `Error "no variable of type <ty>"`.
pub unsafe fn no_such_type<M: FmuModel>(
    c: fmi3Instance,
    fname: &str,
    mask: u32,
    ty: &'static str,
    vr: *const fmi3ValueReference,
    nvr: usize,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, fname, mask, |_| {
            slice(vr, nvr, "valueReferences")?;
            if nvr == 0 {
                Ok(Status::Ok)
            } else {
                Err(FmiError::NoSuchType(ty))
            }
        })
    }
}

pub fn get_version() -> *const c_char {
    crate::ffi::fmi3Version.as_ptr()
}

pub unsafe fn set_debug_logging<M: FmuModel>(
    c: fmi3Instance,
    logging_on: fmi3Boolean,
    n_categories: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi3SetDebugLogging", MASK_SET_DEBUG_LOGGING, |inst| {
            let cats = slice(categories, n_categories, "categories")?;
            let mut names = Vec::with_capacity(cats.len());
            for &p in cats {
                names.push(req_str(p, "categories[i]")?.into_owned());
            }
            inst.set_debug_logging(logging_on, &names)?;
            Ok(Status::Ok)
        })
    }
}

fn log_without_instance(logger: &Logger, name: Option<&str>, msg: &str) {
    logger.log(name.unwrap_or(""), Status::Error, "logStatusError", msg);
}

/// `fmi3InstantiateCoSimulation` (FMI 3.0 section 4.3.1).
pub unsafe fn instantiate_co_simulation<M: FmuModel>(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    _early_return_allowed: fmi3Boolean,
    _required_intermediate_variables: *const fmi3ValueReference,
    _n_required_intermediate_variables: usize,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    _intermediate_update: crate::ffi::fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    let logger = Logger::Fmi3 {
        log: log_message,
        env: instance_environment,
    };
    let panic_logger = logger;
    let r = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: FMI contract: null or NUL-terminated strings.
        unsafe {
            let name = opt_str(instance_name).map(|s| s.into_owned());
            let fail = |msg: String| {
                log_without_instance(
                    &logger,
                    name.as_deref(),
                    &format!("fmi3InstantiateCoSimulation: {msg}"),
                );
                std::ptr::null_mut()
            };
            let Some(name) = name.clone() else {
                return fail("argument instanceName must not be NULL".into());
            };
            if name.is_empty() {
                return fail("argument instanceName must not be empty".into());
            }
            let Some(token) = opt_str(instantiation_token) else {
                return fail("argument instantiationToken must not be NULL".into());
            };
            let loc = opt_str(resource_path);
            let resources = match resources_from(loc.as_deref(), V) {
                Ok(r) => r,
                Err(e) => return fail(e),
            };
            match Instance::<M>::create(InstantiateArgs {
                version: V,
                name: &name,
                token: &token,
                resources,
                logger,
                logging_on,
            }) {
                Ok(inst) => {
                    if event_mode_used {
                        inst.log_warning(
                            "fmi3InstantiateCoSimulation: eventModeUsed = true ignored (hasEventMode = false)",
                        );
                    }
                    Box::into_raw(inst) as fmi3Instance
                }
                Err(e) => fail(e),
            }
        }
    }));
    r.unwrap_or_else(|p| {
        let msg = format!(
            "fmi3InstantiateCoSimulation: panic: {}",
            crate::instance::panic_message(&*p)
        );
        let _ = catch_unwind(AssertUnwindSafe(|| {
            panic_logger.log("", Status::Error, "logStatusError", &msg)
        }));
        std::ptr::null_mut()
    })
}

/// `fmi3InstantiateModelExchange`: not supported, returns NULL.
pub unsafe fn instantiate_model_exchange<M: FmuModel>(
    instance_name: fmi3String,
    _instantiation_token: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3Boolean,
    _logging_on: fmi3Boolean,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let logger = Logger::Fmi3 {
            log: log_message,
            env: instance_environment,
        };
        // SAFETY: FMI contract.
        let name = unsafe { opt_str(instance_name) };
        log_without_instance(
            &logger,
            name.as_deref(),
            "fmi3InstantiateModelExchange: this FMU supports only Co-Simulation",
        );
    }));
    std::ptr::null_mut()
}

/// `fmi3InstantiateScheduledExecution`: not supported, returns NULL.
pub unsafe fn instantiate_scheduled_execution<M: FmuModel>(
    instance_name: fmi3String,
    _instantiation_token: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3Boolean,
    _logging_on: fmi3Boolean,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    _clock_update: crate::ffi::fmi3ClockUpdateCallback,
    _lock_preemption: crate::ffi::fmi3LockPreemptionCallback,
    _unlock_preemption: crate::ffi::fmi3UnlockPreemptionCallback,
) -> fmi3Instance {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let logger = Logger::Fmi3 {
            log: log_message,
            env: instance_environment,
        };
        // SAFETY: FMI contract.
        let name = unsafe { opt_str(instance_name) };
        log_without_instance(
            &logger,
            name.as_deref(),
            "fmi3InstantiateScheduledExecution: this FMU supports only Co-Simulation",
        );
    }));
    std::ptr::null_mut()
}

pub unsafe fn free_instance<M: FmuModel>(c: fmi3Instance) {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: FMI contract.
        unsafe { Instance::<M>::free(c, V) }
    }));
}

/// `fmi3EnterInitializationMode` (FMI 3.0 section 2.3.4).
pub unsafe fn enter_initialization_mode<M: FmuModel>(
    c: fmi3Instance,
    tolerance_defined: fmi3Boolean,
    tolerance: fmi3Float64,
    start_time: fmi3Float64,
    stop_time_defined: fmi3Boolean,
    stop_time: fmi3Float64,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi3EnterInitializationMode", MASK_ENTER_INIT, |inst| {
            inst.setup_experiment(
                tolerance_defined.then_some(tolerance),
                start_time,
                stop_time_defined.then_some(stop_time),
            )?;
            inst.enter_initialization_mode()?;
            Ok(Status::Ok)
        })
    }
}

pub unsafe fn exit_initialization_mode<M: FmuModel>(c: fmi3Instance) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi3ExitInitializationMode", MASK_EXIT_INIT, |inst| {
            inst.exit_initialization_mode()?;
            Ok(Status::Ok)
        })
    }
}

pub unsafe fn enter_event_mode<M: FmuModel>(c: fmi3Instance) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe { unsupported::<M>(c, "fmi3EnterEventMode") }
}

pub unsafe fn terminate<M: FmuModel>(c: fmi3Instance) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi3Terminate", MASK_TERMINATE, |inst| {
            inst.terminate()?;
            Ok(Status::Ok)
        })
    }
}

pub unsafe fn reset<M: FmuModel>(c: fmi3Instance) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi3Reset", MASK_RESET, |inst| {
            inst.reset()?;
            Ok(Status::Ok)
        })
    }
}

/// The store elements of FMI 3 vr `vr` (a whole variable) of type `ty`.
fn target<M: FmuModel>(inst: &Instance<M>, vr: u32, ty: VarType) -> Result<Target, FmiError> {
    if vr == TIME_VR {
        return if ty == VarType::Real {
            Ok(Target::Time)
        } else {
            Err(FmiError::WrongType {
                vr,
                name: "time".into(),
                expected: inst.type_name(ty),
            })
        };
    }
    let id = inst.layout.fmi3_lookup(vr).ok_or(FmiError::UnknownVr(vr))?;
    glue::check_type(inst, vr, id, ty)?;
    let o = inst.io.offset[id.0];
    Ok(Target::Slots(o..o + inst.io.len[id.0], id))
}

/// Resolve all vrs and check `nValues` (FMI 3.0 section 2.2.6.2).
fn resolve<M: FmuModel>(
    inst: &Instance<M>,
    vrs: &[u32],
    n_values: usize,
    ty: VarType,
) -> Result<Vec<Target>, FmiError> {
    let mut out = Vec::with_capacity(vrs.len());
    let mut total = 0usize;
    for &r in vrs {
        let t = target(inst, r, ty)?;
        total += match &t {
            Target::Time => 1,
            Target::Slots(r, _) => r.len(),
        };
        out.push(t);
    }
    if total != n_values {
        return Err(FmiError::Invalid(format!(
            "expected nValues = {total} but was {n_values}"
        )));
    }
    Ok(out)
}

/// `fmi3Get*`: every vr resolved and `nValues` checked first.
fn get_values<M: FmuModel, T: Copy>(
    inst: &mut Instance<M>,
    vrs: &[u32],
    vals: &mut [T],
    ty: VarType,
    time: impl Fn(f64) -> T,
    read: impl Fn(&Io, usize) -> T,
) -> Result<Status, FmiError> {
    if vrs.is_empty() {
        return Ok(Status::Ok);
    }
    let targets = resolve(inst, vrs, vals.len(), ty)?;
    inst.before_get()?;
    glue::read_values(inst, targets.into_iter().map(Ok), vals, time, read)
}

/// `fmi3Set*`: every vr resolved and `nValues` checked first, then as
/// [`glue::write_values`].
fn set_values<M: FmuModel, T: Copy>(
    inst: &mut Instance<M>,
    vrs: &[u32],
    vals: &[T],
    ty: VarType,
    as_f64: impl Fn(T) -> Option<f64>,
    write: impl Fn(&mut Io, usize, T),
) -> Result<Status, FmiError> {
    if vrs.is_empty() {
        return Ok(Status::Ok);
    }
    let targets = resolve(inst, vrs, vals.len(), ty)?;
    let at = |_: &Instance<M>, k: usize| Ok(targets[k].clone());
    glue::write_values(inst, vrs, at, vals, as_f64, write)
}

pub unsafe fn get_float64<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi3GetFloat64", MASK_GET, |inst| {
            let vrs = slice(vr, nvr, "valueReferences")?;
            let vals = slice_mut(values, n_values, "values")?;
            get_values(inst, vrs, vals, VarType::Real, |t| t, |io, s| io.reals[s])
        })
    }
}

pub unsafe fn get_int32<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Int32,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi3GetInt32", MASK_GET, |inst| {
            let vrs = slice(vr, nvr, "valueReferences")?;
            let vals = slice_mut(values, n_values, "values")?;
            get_values(inst, vrs, vals, VarType::Integer, |_| 0, |io, s| io.ints[s])
        })
    }
}

pub unsafe fn get_boolean<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Boolean,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi3GetBoolean", MASK_GET, |inst| {
            let vrs = slice(vr, nvr, "valueReferences")?;
            let vals = slice_mut(values, n_values, "values")?;
            get_values(
                inst,
                vrs,
                vals,
                VarType::Boolean,
                |_| false,
                |io, s| io.bools[s],
            )
        })
    }
}

pub unsafe fn set_float64<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi3SetFloat64", MASK_SET, |inst| {
            let vrs = slice(vr, nvr, "valueReferences")?;
            let vals = slice(values, n_values, "values")?;
            set_values(inst, vrs, vals, VarType::Real, Some, |io, s, x| {
                io.reals[s] = x
            })
        })
    }
}

pub unsafe fn set_int32<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Int32,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi3SetInt32", MASK_SET, |inst| {
            let vrs = slice(vr, nvr, "valueReferences")?;
            let vals = slice(values, n_values, "values")?;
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
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Boolean,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi3SetBoolean", MASK_SET, |inst| {
            let vrs = slice(vr, nvr, "valueReferences")?;
            // read as bytes: a C bool other than 0/1 must not be UB here
            let vals = slice(values as *const u8, n_values, "values")?;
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

/// Getters and setters of the types the model has no variables of.
macro_rules! no_type_fns {
    ($( $get:ident, $set:ident, $gname:literal, $sname:literal, $tyname:literal, $t:ty; )*) => {$(
        pub unsafe fn $get<M: FmuModel>(
            c: fmi3Instance,
            vr: *const fmi3ValueReference,
            nvr: usize,
            _values: *mut $t,
            _n_values: usize,
        ) -> fmi3Status {
            // SAFETY: FMI contract.
            unsafe { no_such_type::<M>(c, $gname, MASK_GET, $tyname, vr, nvr) }
        }
        pub unsafe fn $set<M: FmuModel>(
            c: fmi3Instance,
            vr: *const fmi3ValueReference,
            nvr: usize,
            _values: *const $t,
            _n_values: usize,
        ) -> fmi3Status {
            // SAFETY: FMI contract.
            unsafe { no_such_type::<M>(c, $sname, MASK_SET, $tyname, vr, nvr) }
        }
    )*};
}

no_type_fns! {
    get_float32, set_float32, "fmi3GetFloat32", "fmi3SetFloat32", "Float32", fmi3Float32;
    get_int8, set_int8, "fmi3GetInt8", "fmi3SetInt8", "Int8", fmi3Int8;
    get_uint8, set_uint8, "fmi3GetUInt8", "fmi3SetUInt8", "UInt8", fmi3UInt8;
    get_int16, set_int16, "fmi3GetInt16", "fmi3SetInt16", "Int16", fmi3Int16;
    get_uint16, set_uint16, "fmi3GetUInt16", "fmi3SetUInt16", "UInt16", fmi3UInt16;
    get_uint32, set_uint32, "fmi3GetUInt32", "fmi3SetUInt32", "UInt32", fmi3UInt32;
    get_int64, set_int64, "fmi3GetInt64", "fmi3SetInt64", "Int64", fmi3Int64;
    get_uint64, set_uint64, "fmi3GetUInt64", "fmi3SetUInt64", "UInt64", fmi3UInt64;
    get_string, set_string, "fmi3GetString", "fmi3SetString", "String", fmi3String;
}

pub unsafe fn get_binary<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    _value_sizes: *mut usize,
    _values: *mut fmi3Binary,
    _n_values: usize,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe { no_such_type::<M>(c, "fmi3GetBinary", MASK_GET, "Binary", vr, nvr) }
}

pub unsafe fn set_binary<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    _value_sizes: *const usize,
    _values: *const fmi3Binary,
    _n_values: usize,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe { no_such_type::<M>(c, "fmi3SetBinary", MASK_SET, "Binary", vr, nvr) }
}

pub unsafe fn get_clock<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    _values: *mut fmi3Clock,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe { no_such_type::<M>(c, "fmi3GetClock", MASK_GET, "Clock", vr, nvr) }
}

pub unsafe fn set_clock<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    _values: *const fmi3Clock,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe { no_such_type::<M>(c, "fmi3SetClock", MASK_SET, "Clock", vr, nvr) }
}

pub unsafe fn get_number_of_variable_dependencies<M: FmuModel>(
    c: fmi3Instance,
    _vr: fmi3ValueReference,
    _n_dependencies: *mut usize,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe { unsupported::<M>(c, "fmi3GetNumberOfVariableDependencies") }
}

pub unsafe fn get_variable_dependencies<M: FmuModel>(
    c: fmi3Instance,
    _dependent: fmi3ValueReference,
    _element_indices_of_dependent: *mut usize,
    _independents: *mut fmi3ValueReference,
    _element_indices_of_independents: *mut usize,
    _dependency_kinds: *mut fmi3DependencyKind,
    _n_dependencies: usize,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe { unsupported::<M>(c, "fmi3GetVariableDependencies") }
}

pub unsafe fn get_fmu_state<M: FmuModel>(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi3GetFMUState", MASK_FMU_STATE, |inst| {
            glue::get_state(inst, state)
        })
    }
}

pub unsafe fn set_fmu_state<M: FmuModel>(c: fmi3Instance, state: fmi3FMUState) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi3SetFMUState", MASK_FMU_STATE, |inst| {
            glue::set_state(inst, state)
        })
    }
}

pub unsafe fn free_fmu_state<M: FmuModel>(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi3FreeFMUState", MASK_FMU_STATE, |_| {
            glue::free_state::<M>(state)
        })
    }
}

pub unsafe fn serialized_fmu_state_size<M: FmuModel>(
    c: fmi3Instance,
    state: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi3SerializedFMUStateSize", MASK_FMU_STATE, |_| {
            glue::serialized_size::<M>(state, size)
        })
    }
}

pub unsafe fn serialize_fmu_state<M: FmuModel>(
    c: fmi3Instance,
    state: fmi3FMUState,
    bytes: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi3SerializeFMUState", MASK_FMU_STATE, |_| {
            glue::serialize::<M>(state, bytes, size)
        })
    }
}

pub unsafe fn deserialize_fmu_state<M: FmuModel>(
    c: fmi3Instance,
    bytes: *const fmi3Byte,
    size: usize,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe {
        with::<M>(c, "fmi3DeserializeFMUState", MASK_FMU_STATE, |inst| {
            glue::deserialize(inst, bytes, size, state)
        })
    }
}

pub unsafe fn get_directional_derivative<M: FmuModel>(
    c: fmi3Instance,
    _unknowns: *const fmi3ValueReference,
    _n_unknowns: usize,
    _knowns: *const fmi3ValueReference,
    _n_knowns: usize,
    _seed: *const fmi3Float64,
    _n_seed: usize,
    _sensitivity: *mut fmi3Float64,
    _n_sensitivity: usize,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe { unsupported::<M>(c, "fmi3GetDirectionalDerivative") }
}

pub unsafe fn get_adjoint_derivative<M: FmuModel>(
    c: fmi3Instance,
    _unknowns: *const fmi3ValueReference,
    _n_unknowns: usize,
    _knowns: *const fmi3ValueReference,
    _n_knowns: usize,
    _seed: *const fmi3Float64,
    _n_seed: usize,
    _sensitivity: *mut fmi3Float64,
    _n_sensitivity: usize,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe { unsupported::<M>(c, "fmi3GetAdjointDerivative") }
}

pub unsafe fn enter_configuration_mode<M: FmuModel>(c: fmi3Instance) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe { unsupported::<M>(c, "fmi3EnterConfigurationMode") }
}

pub unsafe fn exit_configuration_mode<M: FmuModel>(c: fmi3Instance) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe { unsupported::<M>(c, "fmi3ExitConfigurationMode") }
}

pub unsafe fn get_interval_decimal<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    _intervals: *mut fmi3Float64,
    _qualifiers: *mut fmi3IntervalQualifier,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe { no_such_type::<M>(c, "fmi3GetIntervalDecimal", MASK_GET, "Clock", vr, nvr) }
}

pub unsafe fn get_interval_fraction<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    _counters: *mut fmi3UInt64,
    _resolutions: *mut fmi3UInt64,
    _qualifiers: *mut fmi3IntervalQualifier,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe { no_such_type::<M>(c, "fmi3GetIntervalFraction", MASK_GET, "Clock", vr, nvr) }
}

pub unsafe fn get_shift_decimal<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    _shifts: *mut fmi3Float64,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe { no_such_type::<M>(c, "fmi3GetShiftDecimal", MASK_GET, "Clock", vr, nvr) }
}

pub unsafe fn get_shift_fraction<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    _counters: *mut fmi3UInt64,
    _resolutions: *mut fmi3UInt64,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe { no_such_type::<M>(c, "fmi3GetShiftFraction", MASK_GET, "Clock", vr, nvr) }
}

pub unsafe fn set_interval_decimal<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    _intervals: *const fmi3Float64,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe { no_such_type::<M>(c, "fmi3SetIntervalDecimal", MASK_SET, "Clock", vr, nvr) }
}

pub unsafe fn set_interval_fraction<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    _counters: *const fmi3UInt64,
    _resolutions: *const fmi3UInt64,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe { no_such_type::<M>(c, "fmi3SetIntervalFraction", MASK_SET, "Clock", vr, nvr) }
}

pub unsafe fn set_shift_decimal<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    _shifts: *const fmi3Float64,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe { no_such_type::<M>(c, "fmi3SetShiftDecimal", MASK_SET, "Clock", vr, nvr) }
}

pub unsafe fn set_shift_fraction<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    _counters: *const fmi3UInt64,
    _resolutions: *const fmi3UInt64,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe { no_such_type::<M>(c, "fmi3SetShiftFraction", MASK_SET, "Clock", vr, nvr) }
}

pub unsafe fn evaluate_discrete_states<M: FmuModel>(c: fmi3Instance) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe { unsupported::<M>(c, "fmi3EvaluateDiscreteStates") }
}

pub unsafe fn update_discrete_states<M: FmuModel>(
    c: fmi3Instance,
    _discrete_states_need_update: *mut fmi3Boolean,
    _terminate_simulation: *mut fmi3Boolean,
    _nominals_changed: *mut fmi3Boolean,
    _values_changed: *mut fmi3Boolean,
    _next_event_time_defined: *mut fmi3Boolean,
    _next_event_time: *mut fmi3Float64,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe { unsupported::<M>(c, "fmi3UpdateDiscreteStates") }
}

// ---- Model Exchange (not supported) ----

pub unsafe fn enter_continuous_time_mode<M: FmuModel>(c: fmi3Instance) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe { unsupported::<M>(c, "fmi3EnterContinuousTimeMode") }
}

pub unsafe fn completed_integrator_step<M: FmuModel>(
    c: fmi3Instance,
    _no_set_fmu_state_prior: fmi3Boolean,
    _enter_event_mode: *mut fmi3Boolean,
    _terminate_simulation: *mut fmi3Boolean,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe { unsupported::<M>(c, "fmi3CompletedIntegratorStep") }
}

pub unsafe fn set_time<M: FmuModel>(c: fmi3Instance, _time: fmi3Float64) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe { unsupported::<M>(c, "fmi3SetTime") }
}

pub unsafe fn set_continuous_states<M: FmuModel>(
    c: fmi3Instance,
    _x: *const fmi3Float64,
    _nx: usize,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe { unsupported::<M>(c, "fmi3SetContinuousStates") }
}

pub unsafe fn get_continuous_state_derivatives<M: FmuModel>(
    c: fmi3Instance,
    _derivatives: *mut fmi3Float64,
    _nx: usize,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe { unsupported::<M>(c, "fmi3GetContinuousStateDerivatives") }
}

pub unsafe fn get_event_indicators<M: FmuModel>(
    c: fmi3Instance,
    _indicators: *mut fmi3Float64,
    _n: usize,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe { unsupported::<M>(c, "fmi3GetEventIndicators") }
}

pub unsafe fn get_continuous_states<M: FmuModel>(
    c: fmi3Instance,
    _x: *mut fmi3Float64,
    _nx: usize,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe { unsupported::<M>(c, "fmi3GetContinuousStates") }
}

pub unsafe fn get_nominals_of_continuous_states<M: FmuModel>(
    c: fmi3Instance,
    _nominals: *mut fmi3Float64,
    _nx: usize,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe { unsupported::<M>(c, "fmi3GetNominalsOfContinuousStates") }
}

pub unsafe fn get_number_of_event_indicators<M: FmuModel>(
    c: fmi3Instance,
    _n: *mut usize,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe { unsupported::<M>(c, "fmi3GetNumberOfEventIndicators") }
}

pub unsafe fn get_number_of_continuous_states<M: FmuModel>(
    c: fmi3Instance,
    _n: *mut usize,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe { unsupported::<M>(c, "fmi3GetNumberOfContinuousStates") }
}

// ---- Co-Simulation ----

pub unsafe fn enter_step_mode<M: FmuModel>(c: fmi3Instance) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe { unsupported::<M>(c, "fmi3EnterStepMode") }
}

pub unsafe fn get_output_derivatives<M: FmuModel>(
    c: fmi3Instance,
    _vr: *const fmi3ValueReference,
    _nvr: usize,
    _orders: *const fmi3Int32,
    _values: *mut fmi3Float64,
    _n_values: usize,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe { unsupported::<M>(c, "fmi3GetOutputDerivatives") }
}

/// `fmi3DoStep` (FMI 3.0 section 4.2.1). All out-pointers are required.
pub unsafe fn do_step<M: FmuModel>(
    c: fmi3Instance,
    current_communication_point: fmi3Float64,
    communication_step_size: fmi3Float64,
    _no_set_fmu_state_prior_to_current_point: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3Status {
    // SAFETY: FMI contract: the out-pointers are null or writable.
    unsafe {
        // defined values even if the call fails
        for p in [event_handling_needed, terminate_simulation, early_return] {
            if !p.is_null() {
                p.write(false);
            }
        }
        with::<M>(c, "fmi3DoStep", MASK_DO_STEP, |inst| {
            for (p, name) in [
                (event_handling_needed, "eventHandlingNeeded"),
                (terminate_simulation, "terminateSimulation"),
                (early_return, "earlyReturn"),
            ] {
                if p.is_null() {
                    return Err(FmiError::Null(name));
                }
            }
            if last_successful_time.is_null() {
                return Err(FmiError::Null("lastSuccessfulTime"));
            }
            let r = inst.do_step(current_communication_point, communication_step_size);
            out(event_handling_needed, "eventHandlingNeeded", false)?;
            out(terminate_simulation, "terminateSimulation", false)?;
            out(early_return, "earlyReturn", false)?;
            out(last_successful_time, "lastSuccessfulTime", inst.time)?;
            r?;
            Ok(Status::Ok)
        })
    }
}

// ---- Scheduled Execution (not supported) ----

pub unsafe fn activate_model_partition<M: FmuModel>(
    c: fmi3Instance,
    _clock_reference: fmi3ValueReference,
    _activation_time: fmi3Float64,
) -> fmi3Status {
    // SAFETY: FMI contract.
    unsafe { unsupported::<M>(c, "fmi3ActivateModelPartition") }
}
