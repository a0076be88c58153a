//! Helpers shared by the FMI 2 and FMI 3 entry points: argument checks,
//! the guarded call wrapper, FMU state handling, model description export.

use std::ffi::{CStr, CString};
use std::os::raw::{c_char, c_int, c_void};
use std::panic::{catch_unwind, AssertUnwindSafe};

use crate::description::{try_model_description, FmiVersion};
use crate::instance::{parse_config, FmiError, Instance, StateBox, Status};
use crate::model::FmuModel;

/// A C array argument as a slice (`n == 0` → empty, whatever the pointer).
///
/// # Safety
/// `p` is null or points to `n` valid, aligned values.
pub unsafe fn slice<'a, T>(p: *const T, n: usize, name: &'static str) -> Result<&'a [T], FmiError> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(FmiError::Null(name));
    }
    if !p.is_aligned() {
        return Err(FmiError::Invalid(format!("argument {name} is misaligned")));
    }
    // SAFETY: non-null, aligned, caller guarantees `n` values.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// A mutable C array argument as a slice.
///
/// # Safety
/// `p` is null or points to `n` valid, aligned, writable values.
pub unsafe fn slice_mut<'a, T>(
    p: *mut T,
    n: usize,
    name: &'static str,
) -> Result<&'a mut [T], FmiError> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err(FmiError::Null(name));
    }
    if !p.is_aligned() {
        return Err(FmiError::Invalid(format!("argument {name} is misaligned")));
    }
    // SAFETY: non-null, aligned, caller guarantees `n` writable values.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// A C string argument (`None` if null).
///
/// # Safety
/// `p` is null or NUL-terminated.
pub unsafe fn opt_str<'a>(p: *const c_char) -> Option<std::borrow::Cow<'a, str>> {
    if p.is_null() {
        None
    } else {
        // SAFETY: caller guarantees a NUL-terminated string.
        Some(unsafe { CStr::from_ptr(p) }.to_string_lossy())
    }
}

/// A required C string argument.
///
/// # Safety
/// `p` is null or NUL-terminated.
pub unsafe fn req_str<'a>(
    p: *const c_char,
    name: &'static str,
) -> Result<std::borrow::Cow<'a, str>, FmiError> {
    // SAFETY: forwarded.
    unsafe { opt_str(p) }.ok_or(FmiError::Null(name))
}

/// Write through a required out-pointer.
///
/// # Safety
/// `p` is null or valid for writes.
pub unsafe fn out<T>(p: *mut T, name: &'static str, v: T) -> Result<(), FmiError> {
    if p.is_null() {
        return Err(FmiError::Null(name));
    }
    // SAFETY: non-null; caller guarantees validity.
    unsafe { p.write(v) };
    Ok(())
}

/// Run an FMI call on the instance behind `c`: state check against
/// `mask`, panic catching, error logging (see [`Instance::guarded`]). An
/// invalid handle (null or not an instance of this FMU) gives `Error`
/// without a log message: there is no logger to use.
///
/// # Safety
/// `c` is null or a handle returned by this FMU's instantiate function.
pub unsafe fn with<M: FmuModel>(
    version: FmiVersion,
    c: *mut c_void,
    fname: &str,
    mask: u32,
    f: impl FnOnce(&mut Instance<M>) -> Result<Status, FmiError>,
) -> Status {
    let r = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: forwarded from the caller.
        let inst = unsafe { Instance::<M>::from_ptr(c, version) }?;
        Some(match inst.guarded(fname, mask, f) {
            Ok(s) => s,
            Err(s) => s,
        })
    }));
    match r {
        Ok(Some(s)) => s,
        _ => Status::Error,
    }
}

/// An unsupported function: logs `"<fname>: not supported by this FMU"`.
///
/// # Safety
/// As for [`with`].
pub unsafe fn unsupported<M: FmuModel>(version: FmiVersion, c: *mut c_void, fname: &str) -> Status {
    // SAFETY: forwarded.
    unsafe {
        with::<M>(version, c, fname, crate::instance::ANY, |_| {
            Err(FmiError::Unsupported)
        })
    }
}

/// `fmi2GetFMUstate` / `fmi3GetFMUState` (FMI 2.0 section 2.1.8).
///
/// # Safety
/// `state` is null or valid for reads and writes; `*state` is null or a
/// state of this FMU.
pub unsafe fn get_state<M: FmuModel>(
    inst: &mut Instance<M>,
    state: *mut *mut c_void,
) -> Result<Status, FmiError> {
    if state.is_null() {
        return Err(FmiError::Null("FMUstate"));
    }
    let snap = inst.snapshot()?;
    // SAFETY: non-null; caller guarantees validity.
    let cur = unsafe { *state };
    if cur.is_null() {
        let b = StateBox::new::<M>(snap);
        // SAFETY: non-null out-pointer.
        unsafe { *state = Box::into_raw(b) as *mut c_void };
    } else {
        // SAFETY: a previously returned state (checked by magic).
        let b = unsafe { StateBox::from_ptr::<M>(cur) }
            .ok_or_else(|| FmiError::Invalid("*FMUstate is not an FMU state of this FMU".into()))?;
        b.snapshot = snap;
    }
    Ok(Status::Ok)
}

/// `fmi2SetFMUstate` / `fmi3SetFMUState`.
///
/// # Safety
/// `state` is null or a state of this FMU.
pub unsafe fn set_state<M: FmuModel>(
    inst: &mut Instance<M>,
    state: *mut c_void,
) -> Result<Status, FmiError> {
    if state.is_null() {
        return Err(FmiError::Null("FMUstate"));
    }
    // SAFETY: checked by magic.
    let b = unsafe { StateBox::from_ptr::<M>(state) }
        .ok_or_else(|| FmiError::Invalid("FMUstate is not an FMU state of this FMU".into()))?;
    let snap = b.snapshot.clone();
    inst.restore(&snap)?;
    Ok(Status::Ok)
}

/// `fmi2FreeFMUstate` / `fmi3FreeFMUState`: null or `*state == NULL` is
/// ignored; `*state` is set to NULL.
///
/// # Safety
/// `state` is null or valid; `*state` is null or a state of this FMU.
pub unsafe fn free_state<M: FmuModel>(state: *mut *mut c_void) -> Result<Status, FmiError> {
    if state.is_null() {
        return Ok(Status::Ok);
    }
    // SAFETY: non-null.
    let cur = unsafe { *state };
    if cur.is_null() {
        return Ok(Status::Ok);
    }
    // SAFETY: checked by magic.
    if unsafe { StateBox::free::<M>(cur) } {
        // SAFETY: non-null.
        unsafe { *state = std::ptr::null_mut() };
        Ok(Status::Ok)
    } else {
        Err(FmiError::Invalid(
            "*FMUstate is not an FMU state of this FMU".into(),
        ))
    }
}

/// # Safety
/// `state` is null or a state of this FMU.
unsafe fn state_bytes<M: FmuModel>(state: *mut c_void) -> Result<Vec<u8>, FmiError> {
    if state.is_null() {
        return Err(FmiError::Null("FMUstate"));
    }
    // SAFETY: checked by magic.
    let b = unsafe { StateBox::from_ptr::<M>(state) }
        .ok_or_else(|| FmiError::Invalid("FMUstate is not an FMU state of this FMU".into()))?;
    Instance::<M>::serialize(&b.snapshot)
}

/// `fmi2SerializedFMUstateSize` / `fmi3SerializedFMUStateSize`.
///
/// # Safety
/// `state` as in [`set_state`]; `size` null or writable.
pub unsafe fn serialized_size<M: FmuModel>(
    state: *mut c_void,
    size: *mut usize,
) -> Result<Status, FmiError> {
    // SAFETY: forwarded.
    let n = unsafe { state_bytes::<M>(state) }?.len();
    // SAFETY: forwarded.
    unsafe { out(size, "size", n) }?;
    Ok(Status::Ok)
}

/// `fmi2SerializeFMUstate` / `fmi3SerializeFMUState`.
///
/// # Safety
/// `state` as in [`set_state`]; `bytes` null or `size` writable bytes.
pub unsafe fn serialize<M: FmuModel>(
    state: *mut c_void,
    bytes: *mut u8,
    size: usize,
) -> Result<Status, FmiError> {
    // SAFETY: forwarded.
    let data = unsafe { state_bytes::<M>(state) }?;
    if size < data.len() {
        return Err(FmiError::Invalid(format!(
            "size = {size} but the serialised FMU state needs {} bytes",
            data.len()
        )));
    }
    // SAFETY: forwarded.
    let buf = unsafe { slice_mut(bytes, size, "serializedState") }?;
    buf[..data.len()].copy_from_slice(&data);
    Ok(Status::Ok)
}

/// `fmi2DeSerializeFMUstate` / `fmi3DeserializeFMUState`.
///
/// # Safety
/// `bytes` null or `size` readable bytes; `state` as in [`get_state`].
pub unsafe fn deserialize<M: FmuModel>(
    inst: &mut Instance<M>,
    bytes: *const u8,
    size: usize,
    state: *mut *mut c_void,
) -> Result<Status, FmiError> {
    if state.is_null() {
        return Err(FmiError::Null("FMUstate"));
    }
    // SAFETY: forwarded.
    let data = unsafe { slice(bytes, size, "serializedState") }?;
    let snap = inst.deserialize(data)?;
    // SAFETY: non-null.
    let cur = unsafe { *state };
    // SAFETY: checked by magic.
    match unsafe { StateBox::from_ptr::<M>(cur) } {
        Some(b) => b.snapshot = snap,
        // SAFETY: non-null out-pointer.
        None => unsafe { *state = Box::into_raw(StateBox::new::<M>(snap)) as *mut c_void },
    }
    Ok(Status::Ok)
}

/// Body of the exported `hail_fmu_model_description`: the
/// `modelDescription.xml` of model `M` for FMI version `fmi_version` (2 or
/// 3) and the TOML config text `config_toml` (null or empty → default).
/// Returns a string to free with [`free_string`], or null on error (the
/// error is printed to standard error).
///
/// # Safety
/// `config_toml` is null or NUL-terminated.
pub unsafe fn model_description_c<M: FmuModel>(
    fmi_version: c_int,
    config_toml: *const c_char,
) -> *mut c_char {
    let r = catch_unwind(AssertUnwindSafe(|| -> Result<String, String> {
        let version = FmiVersion::from_major(fmi_version)
            .ok_or_else(|| format!("unsupported FMI version {fmi_version} (2 or 3)"))?;
        // SAFETY: forwarded.
        let text = unsafe { opt_str(config_toml) }.unwrap_or_default();
        let config =
            parse_config::<M::Config>(&text).map_err(|e| format!("invalid config: {e}"))?;
        model_description_for::<M>(&config, version)
    }));
    let msg = match r {
        Ok(Ok(xml)) => match CString::new(xml) {
            Ok(c) => return c.into_raw(),
            Err(_) => "model description contains a NUL byte".to_string(),
        },
        Ok(Err(e)) => e,
        Err(p) => format!("panic: {}", crate::instance::panic_message(&*p)),
    };
    eprintln!("hail_fmu_model_description: {msg}");
    std::ptr::null_mut()
}

/// The `modelDescription.xml` of model `M` for a config.
pub fn model_description_for<M: FmuModel>(
    config: &M::Config,
    version: FmiVersion,
) -> Result<String, String> {
    let info = M::info(config);
    try_model_description(&info, version).map_err(|e| e.to_string())
}

/// Body of the exported `hail_fmu_free_string`.
///
/// # Safety
/// `s` is null or a string returned by [`model_description_c`] of the same
/// library, not yet freed.
pub unsafe fn free_string(s: *mut c_char) {
    if !s.is_null() {
        // SAFETY: from CString::into_raw in this library.
        drop(unsafe { CString::from_raw(s) });
    }
}

// ------------------------------------------------------------------
// Get / set: the part FMI 2 and FMI 3 share. Each version resolves its
// value references (FMI 2: one element per vr; FMI 3: a whole variable
// per vr, with the `nValues` check) into [`Target`]s, in its own error
// order; reading, checking and writing the values is the same.

/// Where the values of one value reference are.
#[derive(Debug, Clone)]
pub enum Target {
    /// `time` (vr 0).
    Time,
    /// Elements `slots` of the store of the variable's type.
    Slots(std::ops::Range<usize>, crate::VarId),
}

/// Variable `id`, reached by `vr`, must be of type `ty` (else `WrongType`).
pub fn check_type<M: FmuModel>(
    inst: &Instance<M>,
    vr: u32,
    id: crate::VarId,
    ty: crate::model::VarType,
) -> Result<(), FmiError> {
    let v = &inst.info.variables.vars[id.0];
    if v.ty != ty {
        return Err(FmiError::WrongType {
            vr,
            name: v.name.clone(),
            expected: inst.type_name(ty),
        });
    }
    Ok(())
}

/// Copy the values of `targets` (one per value reference, in order; an
/// error stops the copy) into `vals`; `time` gives the value of `time`.
/// The caller has checked that `vals` has room for every element.
pub fn read_values<M: FmuModel, T>(
    inst: &Instance<M>,
    targets: impl IntoIterator<Item = Result<Target, FmiError>>,
    vals: &mut [T],
    time: impl Fn(f64) -> T,
    read: impl Fn(&crate::model::Io, usize) -> T,
) -> Result<Status, FmiError> {
    let mut i = 0;
    for t in targets {
        match t? {
            Target::Time => {
                vals[i] = time(inst.time);
                i += 1;
            }
            Target::Slots(r, _) => {
                for s in r {
                    vals[i] = read(&inst.io, s);
                    i += 1;
                }
            }
        }
    }
    Ok(Status::Ok)
}

/// Set the values of the value references `vrs`: all or nothing. Every
/// vr is resolved by `target(inst, k)` (k its index in `vrs`), must not be
/// `time`, must be settable in the current state and each value within
/// the variable's range (`as_f64`: the value as a number to range-check,
/// `None` for none); only then are the values written with `write`.
pub fn write_values<M: FmuModel, T: Copy>(
    inst: &mut Instance<M>,
    vrs: &[u32],
    target: impl Fn(&Instance<M>, usize) -> Result<Target, FmiError>,
    vals: &[T],
    as_f64: impl Fn(T) -> Option<f64>,
    write: impl Fn(&mut crate::model::Io, usize, T),
) -> Result<Status, FmiError> {
    let mut slots = Vec::with_capacity(vals.len());
    for (k, &vr) in vrs.iter().enumerate() {
        let Target::Slots(r, id) = target(inst, k)? else {
            return Err(FmiError::Invalid(
                "value reference 0 (time) is the independent variable and cannot be set".into(),
            ));
        };
        inst.check_settable(id, vr)?;
        for s in r {
            if let Some(f) = as_f64(vals[slots.len()]) {
                inst.check_range(id, f)?;
            }
            slots.push(s);
        }
    }
    for (s, &x) in slots.into_iter().zip(vals) {
        write(&mut inst.io, s, x);
    }
    if !vrs.is_empty() {
        inst.mark_set();
    }
    Ok(Status::Ok)
}
