//! Property test of the FMI C ABI of the real FMUs: random call sequences.
//!
//! The shared libraries (`libsensor_fmu.so`, `libprojectile_fmu.so`) are
//! loaded directly with libloading from `$HAIL_FMU_LIB_DIR`, else from the
//! directory above this test executable (`target/<profile>/`). For each FMU
//! and each FMI version (2.0 and 3.0) a seeded xorshift PRNG generates
//! sequences of 5-40 calls among: instantiate (valid and invalid
//! arguments) / free, setupExperiment, enter / exit initialization mode,
//! get / set of Real (Float64), Integer (Int32) and Boolean values with
//! valid, unknown, wrongly typed and out-of-range value references and null
//! arrays, doStep with right / wrong / negative / zero / NaN steps, a wrong
//! communication point or a step beyond the stop time, terminate, reset,
//! get / set / free / serialize / deserialize FMU state (valid, random and
//! truncated byte buffers, foreign pointers), the fmi2Get*Status functions,
//! setDebugLogging, unsupported functions and calls on a null or foreign
//! instance handle.
//!
//! The test keeps its own model of the instance (the FMI 2.0 section 4.2.4 /
//! FMI 3.0 section 4.2 co-simulation state machines as implemented by the
//! Reference FMUs, restricted to synchronous co-simulation, see
//! `fmi-export/src/lib.rs`) and asserts for every call:
//! * the call returns (no crash, abort or hang: a watchdog aborts with the
//!   seed after 60 s without progress) with a status in {OK, Warning,
//!   Discard, Error};
//! * a call that is illegal in the current state returns Error and logs
//!   "illegal call sequence", and leaves the state unchanged;
//! * bad arguments return Error with the matching log message and leave the
//!   state unchanged;
//! * legal calls with valid arguments return OK (Discard for the status
//!   kinds that do not apply) and move the state as the standard says;
//!   values read back (time, status values, lastSuccessfulTime) agree;
//! * a model error (a parameter that passes the modelDescription range but
//!   that the model rejects at setup) returns Error and puts the instance
//!   into the Error state, where only get, FMU state, reset and free work;
//! * the instance can always be freed, also after errors.
//!
//! Physics stays cheap: after every instantiate and reset the test sets
//! `bar.elements_along = 10` (sensor) and `projectile.spacing_m = 0.008`,
//! `contact.rigid_wall = true` (projectile, about 130 particles), steps are
//! 5e-8..2e-7 s, start time 0. The model error is provoked with
//! `gauge.distance_m = 5` (> bar length) and `projectile.spacing_m = 0.02`
//! (> diameter / 5). About 10 s for both FMUs, both versions, in release.
//!
//! Build the libraries first:
//! `cargo build --release -p sensor-fmu -p projectile-fmu`, then
//! `cargo test --release -p hail-tests --test fmi_call_sequences`.
//!
//! Environment: `HAIL_SEQ_COUNT` (sequences per FMU and version, default
//! 1000), `HAIL_SEQ_SEED` (base seed, hex; with `HAIL_SEQ_COUNT=1` it is
//! the one sequence seed to replay, as printed by a failure),
//! `HAIL_SEQ_TRACE=1` (print every call to stderr, to locate a crash),
//! `HAIL_FMU_LIB_DIR`.
//!
//! `nonzero_start_time` and `communication_point_within_glue_tolerance`
//! are the regression tests of two findings of this test (the models'
//! clocks started at 0 whatever the startTime; the sensor's own
//! communication-point check was tighter than the glue's).
//!
//! An FMU whose library does not (yet) export the FMI functions is skipped
//! with a message by the sequence tests; `all_fmus_export_fmi` fails for it.
#![allow(non_snake_case, clippy::type_complexity)]

use std::ffi::{CStr, CString};
use std::os::raw::{c_char, c_int, c_void};
use std::path::{Path, PathBuf};
use std::ptr::{null, null_mut};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use fmi_export::ffi::{
    fmi2CallbackFunctions, fmi3IntermediateUpdateCallback, fmi3LogMessageCallback,
};
use fmi_export::host::{fmi2_callbacks, fmi3_log_message, LogRecord, LogSink};
use libloading::Library;

// ---------------------------------------------------------------- PRNG

/// xorshift64* (deterministic, no crates).
struct Rng(u64);

impl Rng {
    fn new(seed: u64) -> Self {
        // splitmix64 to spread small seeds
        let mut z = seed.wrapping_add(0x9e37_79b9_7f4a_7c15);
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        Rng((z ^ (z >> 31)) | 1)
    }
    fn next(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn range(&mut self, lo: usize, hi_incl: usize) -> usize {
        lo + self.below(hi_incl - lo + 1)
    }
    fn chance(&mut self, p: f64) -> bool {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64 <= p
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn pick<'a, T>(&mut self, xs: &'a [T]) -> &'a T {
        &xs[self.below(xs.len())]
    }
}

// ---------------------------------------------------------------- C API

type H = *mut c_void;
type St = c_int;

macro_rules! api {
    ($name:ident { $($f:ident : $t:ty),* $(,)? }) => {
        #[allow(dead_code)]
        struct $name {
            _lib: Arc<Library>,
            $($f: $t,)*
        }
        impl $name {
            fn load(lib: Arc<Library>) -> Result<Self, String> {
                // SAFETY: the symbols are the FMI functions with these C
                // signatures (fmi2Functions.h / fmi3Functions.h); the
                // library stays loaded as long as `_lib`.
                unsafe {
                    Ok($name {
                        $($f: *lib
                            .get::<$t>(concat!(stringify!($f), "\0").as_bytes())
                            .map_err(|e| format!("{}: {e}", stringify!($f)))?,)*
                        _lib: lib,
                    })
                }
            }
        }
    };
}

api!(Fmi2 {
    fmi2GetTypesPlatform: unsafe extern "C" fn() -> *const c_char,
    fmi2GetVersion: unsafe extern "C" fn() -> *const c_char,
    fmi2Instantiate: unsafe extern "C" fn(*const c_char, c_int, *const c_char, *const c_char, *const fmi2CallbackFunctions, c_int, c_int) -> H,
    fmi2FreeInstance: unsafe extern "C" fn(H),
    fmi2SetDebugLogging: unsafe extern "C" fn(H, c_int, usize, *const *const c_char) -> St,
    fmi2SetupExperiment: unsafe extern "C" fn(H, c_int, f64, f64, c_int, f64) -> St,
    fmi2EnterInitializationMode: unsafe extern "C" fn(H) -> St,
    fmi2ExitInitializationMode: unsafe extern "C" fn(H) -> St,
    fmi2Terminate: unsafe extern "C" fn(H) -> St,
    fmi2Reset: unsafe extern "C" fn(H) -> St,
    fmi2CancelStep: unsafe extern "C" fn(H) -> St,
    fmi2GetReal: unsafe extern "C" fn(H, *const u32, usize, *mut f64) -> St,
    fmi2GetInteger: unsafe extern "C" fn(H, *const u32, usize, *mut c_int) -> St,
    fmi2GetBoolean: unsafe extern "C" fn(H, *const u32, usize, *mut c_int) -> St,
    fmi2GetString: unsafe extern "C" fn(H, *const u32, usize, *mut *const c_char) -> St,
    fmi2SetReal: unsafe extern "C" fn(H, *const u32, usize, *const f64) -> St,
    fmi2SetInteger: unsafe extern "C" fn(H, *const u32, usize, *const c_int) -> St,
    fmi2SetBoolean: unsafe extern "C" fn(H, *const u32, usize, *const c_int) -> St,
    fmi2GetFMUstate: unsafe extern "C" fn(H, *mut H) -> St,
    fmi2SetFMUstate: unsafe extern "C" fn(H, H) -> St,
    fmi2FreeFMUstate: unsafe extern "C" fn(H, *mut H) -> St,
    fmi2SerializedFMUstateSize: unsafe extern "C" fn(H, H, *mut usize) -> St,
    fmi2SerializeFMUstate: unsafe extern "C" fn(H, H, *mut c_char, usize) -> St,
    fmi2DeSerializeFMUstate: unsafe extern "C" fn(H, *const c_char, usize, *mut H) -> St,
    fmi2DoStep: unsafe extern "C" fn(H, f64, f64, c_int) -> St,
    fmi2GetStatus: unsafe extern "C" fn(H, c_int, *mut c_int) -> St,
    fmi2GetRealStatus: unsafe extern "C" fn(H, c_int, *mut f64) -> St,
    fmi2GetIntegerStatus: unsafe extern "C" fn(H, c_int, *mut c_int) -> St,
    fmi2GetBooleanStatus: unsafe extern "C" fn(H, c_int, *mut c_int) -> St,
    fmi2GetStringStatus: unsafe extern "C" fn(H, c_int, *mut *const c_char) -> St,
    fmi2GetDirectionalDerivative: unsafe extern "C" fn(H, *const u32, usize, *const u32, usize, *const f64, *mut f64) -> St,
});

api!(Fmi3 {
    fmi3GetVersion: unsafe extern "C" fn() -> *const c_char,
    fmi3InstantiateCoSimulation: unsafe extern "C" fn(*const c_char, *const c_char, *const c_char, bool, bool, bool, bool, *const u32, usize, *mut c_void, fmi3LogMessageCallback, fmi3IntermediateUpdateCallback) -> H,
    fmi3InstantiateModelExchange: unsafe extern "C" fn(*const c_char, *const c_char, *const c_char, bool, bool, *mut c_void, fmi3LogMessageCallback) -> H,
    fmi3FreeInstance: unsafe extern "C" fn(H),
    fmi3SetDebugLogging: unsafe extern "C" fn(H, bool, usize, *const *const c_char) -> St,
    fmi3EnterInitializationMode: unsafe extern "C" fn(H, bool, f64, f64, bool, f64) -> St,
    fmi3ExitInitializationMode: unsafe extern "C" fn(H) -> St,
    fmi3EnterEventMode: unsafe extern "C" fn(H) -> St,
    fmi3Terminate: unsafe extern "C" fn(H) -> St,
    fmi3Reset: unsafe extern "C" fn(H) -> St,
    fmi3GetFloat64: unsafe extern "C" fn(H, *const u32, usize, *mut f64, usize) -> St,
    fmi3GetInt32: unsafe extern "C" fn(H, *const u32, usize, *mut i32, usize) -> St,
    fmi3GetBoolean: unsafe extern "C" fn(H, *const u32, usize, *mut bool, usize) -> St,
    fmi3GetFloat32: unsafe extern "C" fn(H, *const u32, usize, *mut f32, usize) -> St,
    fmi3SetFloat64: unsafe extern "C" fn(H, *const u32, usize, *const f64, usize) -> St,
    fmi3SetInt32: unsafe extern "C" fn(H, *const u32, usize, *const i32, usize) -> St,
    fmi3SetBoolean: unsafe extern "C" fn(H, *const u32, usize, *const bool, usize) -> St,
    fmi3GetFMUState: unsafe extern "C" fn(H, *mut H) -> St,
    fmi3SetFMUState: unsafe extern "C" fn(H, H) -> St,
    fmi3FreeFMUState: unsafe extern "C" fn(H, *mut H) -> St,
    fmi3SerializedFMUStateSize: unsafe extern "C" fn(H, H, *mut usize) -> St,
    fmi3SerializeFMUState: unsafe extern "C" fn(H, H, *mut u8, usize) -> St,
    fmi3DeserializeFMUState: unsafe extern "C" fn(H, *const u8, usize, *mut H) -> St,
    fmi3DoStep: unsafe extern "C" fn(H, f64, f64, bool, *mut bool, *mut bool, *mut bool, *mut f64) -> St,
    fmi3GetNumberOfVariableDependencies: unsafe extern "C" fn(H, u32, *mut usize) -> St,
});

type ModelDescriptionFn = unsafe extern "C" fn(c_int, *const c_char) -> *mut c_char;
type FreeStringFn = unsafe extern "C" fn(*mut c_char);

// ---------------------------------------------------------------- FMUs

fn lib_dir() -> PathBuf {
    if let Some(d) = std::env::var_os("HAIL_FMU_LIB_DIR") {
        return PathBuf::from(d);
    }
    let exe = std::env::current_exe().expect("current_exe");
    // target/<profile>/deps/<test> -> target/<profile>
    exe.parent()
        .and_then(Path::parent)
        .expect("test binary in target/<profile>/deps")
        .to_path_buf()
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Ty {
    Real,
    Int,
    Bool,
    Other,
}

#[derive(Debug, Clone)]
struct Var {
    name: String,
    vr: u32,
    ty: Ty,
    causality: String,
    variability: String,
    start: Option<String>,
    min: Option<f64>,
    max: Option<f64>,
    /// FMI 3 array length (1 for scalars and for all FMI 2 variables).
    len: usize,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Val {
    R(f64),
    I(i32),
    B(bool),
}

struct Md {
    token: String,
    vars: Vec<Var>,
    categories: Vec<String>,
}

fn attrs(e: &quick_xml::events::BytesStart<'_>) -> Vec<(String, String)> {
    e.attributes()
        .filter_map(|a| a.ok())
        .map(|a| {
            (
                String::from_utf8_lossy(a.key.as_ref()).into_owned(),
                a.unescape_value()
                    .map(|v| v.into_owned())
                    .unwrap_or_default(),
            )
        })
        .collect()
}

fn get<'a>(a: &'a [(String, String)], k: &str) -> Option<&'a str> {
    a.iter().find(|(n, _)| n == k).map(|(_, v)| v.as_str())
}

/// Parse what the test needs from a modelDescription.xml (FMI 2 or 3).
fn parse_md(xml: &str, version: u8) -> Md {
    use quick_xml::events::Event;
    let mut r = quick_xml::Reader::from_str(xml);
    r.config_mut().trim_text(true);
    let mut md = Md {
        token: String::new(),
        vars: vec![],
        categories: vec![],
    };
    let mut cur: Option<Var> = None;
    let mut in_vars = false;
    let new_var = |a: &[(String, String)], ty: Ty| Var {
        name: get(a, "name").unwrap_or("").to_string(),
        vr: get(a, "valueReference")
            .and_then(|v| v.parse().ok())
            .unwrap_or(u32::MAX),
        ty,
        causality: get(a, "causality").unwrap_or("local").to_string(),
        variability: get(a, "variability").unwrap_or("continuous").to_string(),
        start: get(a, "start").map(str::to_string),
        min: get(a, "min").and_then(|v| v.parse().ok()),
        max: get(a, "max").and_then(|v| v.parse().ok()),
        len: 1,
    };
    let ty_of = |n: &[u8]| match n {
        b"Real" | b"Float64" => Some(Ty::Real),
        b"Integer" | b"Int32" => Some(Ty::Int),
        b"Boolean" => Some(Ty::Bool),
        b"String" | b"Enumeration" | b"Float32" | b"Int8" | b"UInt8" | b"Int16" | b"UInt16"
        | b"UInt32" | b"Int64" | b"UInt64" | b"Binary" | b"Clock" => Some(Ty::Other),
        _ => None,
    };
    loop {
        let ev = r.read_event().expect("modelDescription.xml parses");
        let (e, empty) = match &ev {
            Event::Start(e) => (e.clone(), false),
            Event::Empty(e) => (e.clone(), true),
            Event::End(e) => {
                let n = e.name();
                if n.as_ref() == b"ModelVariables" {
                    in_vars = false;
                } else if in_vars
                    && ((version == 2 && n.as_ref() == b"ScalarVariable")
                        || (version == 3 && ty_of(n.as_ref()).is_some()))
                {
                    if let Some(v) = cur.take() {
                        md.vars.push(v);
                    }
                }
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        let a = attrs(&e);
        match e.name().as_ref() {
            b"fmiModelDescription" => {
                md.token = get(
                    &a,
                    if version == 2 {
                        "guid"
                    } else {
                        "instantiationToken"
                    },
                )
                .expect("token attribute")
                .to_string();
            }
            b"Category" => md.categories.push(get(&a, "name").unwrap_or("").into()),
            b"ModelVariables" => in_vars = !empty,
            b"ScalarVariable" if in_vars => {
                cur = Some(new_var(&a, Ty::Other));
            }
            b"Dimension" if in_vars => {
                if let Some(v) = cur.as_mut() {
                    v.len *= get(&a, "start").and_then(|s| s.parse().ok()).unwrap_or(1);
                }
            }
            n if in_vars && ty_of(n).is_some() => {
                let ty = ty_of(n).unwrap();
                if version == 2 {
                    // the type element of a ScalarVariable
                    if let Some(v) = cur.as_mut() {
                        v.ty = ty;
                        v.start = get(&a, "start").map(str::to_string);
                        v.min = get(&a, "min").and_then(|v| v.parse().ok());
                        v.max = get(&a, "max").and_then(|v| v.parse().ok());
                    }
                } else {
                    let v = new_var(&a, ty);
                    if empty {
                        md.vars.push(v);
                    } else {
                        cur = Some(v);
                    }
                }
            }
            _ => {}
        }
    }
    md
}

/// One FMU library with what the test needs to drive it.
struct Fmu {
    name: &'static str,
    lib: Arc<Library>,
    md2: Md,
    md3: Md,
    /// Resource dir with an empty config.toml (default config).
    res: PathBuf,
    /// Resource dir with an invalid config.toml.
    bad_res: PathBuf,
    /// Parameters set after every instantiate / reset to keep steps cheap.
    cheap: Vec<(&'static str, Val)>,
    /// A parameter value inside the modelDescription range that the model
    /// rejects at setup (a model error).
    poison: (&'static str, Val, &'static str),
}

fn model_description(lib: &Library, version: c_int) -> String {
    // SAFETY: the exported hail functions, see fmi-export/src/glue.rs.
    unsafe {
        let md: libloading::Symbol<ModelDescriptionFn> = lib
            .get(b"hail_fmu_model_description\0")
            .expect("hail_fmu_model_description");
        let free: libloading::Symbol<FreeStringFn> = lib
            .get(b"hail_fmu_free_string\0")
            .expect("hail_fmu_free_string");
        let p = md(version, c"".as_ptr());
        assert!(
            !p.is_null(),
            "hail_fmu_model_description({version}) returned NULL"
        );
        let s = CStr::from_ptr(p).to_string_lossy().into_owned();
        free(p);
        s
    }
}

fn fmu_defs() -> [(
    &'static str,
    Vec<(&'static str, Val)>,
    (&'static str, Val, &'static str),
); 2] {
    [
        (
            "sensor",
            // 10 element layers instead of 232: cheap setup and steps
            vec![("bar.elements_along", Val::I(10))],
            // inside [0, 20] m but beyond the 1 m bar
            ("gauge.distance_m", Val::R(5.0), "gauge"),
        ),
        (
            "projectile",
            vec![
                ("projectile.spacing_m", Val::R(0.008)),
                ("contact.rigid_wall", Val::B(true)),
            ],
            // > diameter / 5: fewer than 5 particles across
            ("projectile.spacing_m", Val::R(0.02), "spacing"),
        ),
    ]
}

fn lib_path(name: &str) -> PathBuf {
    lib_dir().join(format!("lib{name}_fmu.so"))
}

/// `Ok(None)` if the library exists but does not export the FMI functions.
fn load_fmu(
    name: &'static str,
    cheap: Vec<(&'static str, Val)>,
    poison: (&'static str, Val, &'static str),
) -> Result<Option<Fmu>, String> {
    let path = lib_path(name);
    // SAFETY: our own FMU library; its initialisers are plain Rust.
    let lib = unsafe { Library::new(&path) }.map_err(|e| {
        format!(
            "cannot load {}: {e} (build it: cargo build --release -p {name}-fmu)",
            path.display()
        )
    })?;
    // SAFETY: only a symbol lookup.
    let has_fmi = unsafe {
        lib.get::<unsafe extern "C" fn()>(b"fmi2DoStep\0").is_ok()
            && lib.get::<unsafe extern "C" fn()>(b"fmi3DoStep\0").is_ok()
            && lib
                .get::<unsafe extern "C" fn()>(b"hail_fmu_model_description\0")
                .is_ok()
    };
    if !has_fmi {
        return Ok(None);
    }
    let md2 = parse_md(&model_description(&lib, 2), 2);
    let md3 = parse_md(&model_description(&lib, 3), 3);
    let base = std::env::temp_dir().join(format!("hail-fmi-seq-{}-{name}", std::process::id()));
    let res = base.join("resources");
    let bad_res = base.join("bad-resources");
    std::fs::create_dir_all(&res).unwrap();
    std::fs::create_dir_all(&bad_res).unwrap();
    std::fs::write(res.join("config.toml"), "").unwrap();
    std::fs::write(bad_res.join("config.toml"), "this is = = not toml [").unwrap();
    for md in [&md2, &md3] {
        for (n, _) in &cheap {
            assert!(
                md.vars.iter().any(|v| v.name == *n),
                "{name}: no variable {n}"
            );
        }
        assert!(
            md.vars.iter().any(|v| v.name == poison.0),
            "{name}: no variable {}",
            poison.0
        );
    }
    Ok(Some(Fmu {
        name,
        lib: Arc::new(lib),
        md2,
        md3,
        res,
        bad_res,
        cheap,
        poison,
    }))
}

fn load_available() -> Vec<Fmu> {
    let mut out = vec![];
    for (name, cheap, poison) in fmu_defs() {
        match load_fmu(name, cheap, poison) {
            Ok(Some(f)) => out.push(f),
            Ok(None) => eprintln!(
                "NOTE: {} does not export the FMI functions yet: skipped",
                lib_path(name).display()
            ),
            Err(e) => panic!("{e}"),
        }
    }
    out
}

// ---------------------------------------------------------------- model of the instance

#[derive(Debug, Clone, Copy, PartialEq)]
enum Mode {
    Instantiated,
    Init,
    Step,
    Terminated,
    Error,
}

const INST: u32 = 1;
const INIT: u32 = 2;
const STEP: u32 = 4;
const TERM: u32 = 8;
const ERR: u32 = 16;
const ALIVE: u32 = INST | INIT | STEP | TERM | ERR;
const M_GET: u32 = INIT | STEP | TERM | ERR;
const M_SET: u32 = INST | INIT | STEP;
const M_STATUS: u32 = STEP | TERM | ERR;

impl Mode {
    fn bit(self) -> u32 {
        match self {
            Mode::Instantiated => INST,
            Mode::Init => INIT,
            Mode::Step => STEP,
            Mode::Terminated => TERM,
            Mode::Error => ERR,
        }
    }
}

/// What the test believes the instance's state is.
#[derive(Debug, Clone, PartialEq)]
struct Shadow {
    mode: Mode,
    time: f64,
    stop: Option<f64>,
    /// A value was set since the last setup.
    dirty: bool,
    set_up: bool,
    /// The poison parameter value is in the store.
    poisoned: bool,
}

impl Shadow {
    fn fresh() -> Self {
        Shadow {
            mode: Mode::Instantiated,
            time: 0.0,
            stop: None,
            dirty: true,
            set_up: false,
            poisoned: false,
        }
    }
}

struct Inst {
    c: H,
    sink: Box<LogSink>,
    _cb: Option<Box<fmi2CallbackFunctions>>,
    sh: Shadow,
    /// FMU states of this instance with the shadow they captured.
    states: Vec<(H, Shadow)>,
    had_error: bool,
}

#[derive(Debug, Default, Clone)]
struct Stats {
    sequences: u64,
    calls: u64,
    ok_asserted: u64,
    discard_asserted: u64,
    illegal_state_errors: u64,
    bad_argument_errors: u64,
    model_errors: u64,
    null_handle_errors: u64,
    other_errors: u64,
    instantiate_refused: u64,
    ambiguous: u64,
    frees: u64,
    frees_after_error: u64,
    frees_in_error_state: u64,
    error_state_entered: u64,
    /// Per function: how often it returned OK, Warning, Discard, Error.
    per_fn: std::collections::BTreeMap<String, [u64; 4]>,
}

impl Stats {
    fn add(&mut self, o: &Stats) {
        self.sequences += o.sequences;
        self.calls += o.calls;
        self.ok_asserted += o.ok_asserted;
        self.discard_asserted += o.discard_asserted;
        self.illegal_state_errors += o.illegal_state_errors;
        self.bad_argument_errors += o.bad_argument_errors;
        self.model_errors += o.model_errors;
        self.null_handle_errors += o.null_handle_errors;
        self.other_errors += o.other_errors;
        self.instantiate_refused += o.instantiate_refused;
        self.ambiguous += o.ambiguous;
        self.frees += o.frees;
        self.frees_after_error += o.frees_after_error;
        self.frees_in_error_state += o.frees_in_error_state;
        self.error_state_entered += o.error_state_entered;
        for (k, v) in &o.per_fn {
            let e = self.per_fn.entry(k.clone()).or_default();
            for i in 0..4 {
                e[i] += v[i];
            }
        }
    }
    fn errors_asserted(&self) -> u64 {
        self.illegal_state_errors
            + self.bad_argument_errors
            + self.model_errors
            + self.null_handle_errors
            + self.other_errors
            + self.instantiate_refused
    }
}

/// Expected outcome of a call.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Exp {
    Ok,
    Discard,
    /// Illegal in the current state.
    Illegal,
    /// Bad argument: Error, state unchanged, log contains the text.
    BadArg(&'static str),
    /// Model error: Error, the instance goes to the Error state.
    Model(&'static str),
    /// Unsupported function: Error with this text.
    Other(&'static str),
    /// Null / foreign handle: Error, nothing can be logged.
    NoInstance,
    /// Legality unclear: only a valid status.
    Any,
}

const WATCHDOG_LIMIT: Duration = Duration::from_secs(60);
static PROGRESS: AtomicU64 = AtomicU64::new(0);
static CURRENT_SEED: AtomicU64 = AtomicU64::new(0);

fn start_watchdog() {
    static STARTED: std::sync::Once = std::sync::Once::new();
    STARTED.call_once(|| {
        std::thread::spawn(|| {
            let mut last = u64::MAX;
            let mut since = Instant::now();
            loop {
                std::thread::sleep(Duration::from_millis(500));
                let p = PROGRESS.load(Ordering::Relaxed);
                if p != last {
                    last = p;
                    since = Instant::now();
                } else if since.elapsed() > WATCHDOG_LIMIT {
                    eprintln!(
                        "HANG: no FMI call returned for {WATCHDOG_LIMIT:?} (sequence seed {:#x}); aborting",
                        CURRENT_SEED.load(Ordering::Relaxed)
                    );
                    std::process::abort();
                }
            }
        });
    });
}

struct Harness<'a> {
    fmu: &'a Fmu,
    v: u8,
    f2: Option<Fmi2>,
    f3: Option<Fmi3>,
    md: &'a Md,
    rng: Rng,
    seed: u64,
    inst: Option<Inst>,
    /// Serialised states (kept across instances of the sequence).
    bytes: Vec<(Vec<u8>, Shadow)>,
    stats: Stats,
    trace: Vec<String>,
    trace_on: bool,
    force_valid_step: bool,
    /// Zeroed, aligned memory passed as a foreign instance / state pointer.
    junk: Box<[u64; 64]>,
    name_c: CString,
    token_c: CString,
    res_c: CString,
    bad_res_c: CString,
    missing_res_c: CString,
}

fn cstr_vec(xs: &[&str]) -> Vec<CString> {
    xs.iter().map(|s| CString::new(*s).unwrap()).collect()
}

impl<'a> Harness<'a> {
    fn new(fmu: &'a Fmu, v: u8, seed: u64) -> Self {
        let md = if v == 2 { &fmu.md2 } else { &fmu.md3 };
        let res = if v == 2 {
            format!("file://{}/", fmu.res.display())
        } else {
            format!("{}/", fmu.res.display())
        };
        let bad = if v == 2 {
            format!("file://{}/", fmu.bad_res.display())
        } else {
            format!("{}/", fmu.bad_res.display())
        };
        Harness {
            fmu,
            v,
            f2: (v == 2).then(|| Fmi2::load(fmu.lib.clone()).expect("FMI 2 symbols")),
            f3: (v == 3).then(|| Fmi3::load(fmu.lib.clone()).expect("FMI 3 symbols")),
            md,
            rng: Rng::new(seed),
            seed,
            inst: None,
            bytes: vec![],
            stats: Stats::default(),
            trace: vec![],
            trace_on: std::env::var_os("HAIL_SEQ_TRACE").is_some(),
            force_valid_step: false,
            junk: Box::new([0u64; 64]),
            name_c: CString::new(format!("{}{}", fmu.name, v)).unwrap(),
            token_c: CString::new(md.token.clone()).unwrap(),
            res_c: CString::new(res).unwrap(),
            bad_res_c: CString::new(bad).unwrap(),
            missing_res_c: CString::new(if v == 2 {
                "file:///nonexistent/hail/resources/".to_string()
            } else {
                "/nonexistent/hail/resources/".to_string()
            })
            .unwrap(),
        }
    }
    fn f2(&self) -> &Fmi2 {
        self.f2.as_ref().unwrap()
    }
    fn f3(&self) -> &Fmi3 {
        self.f3.as_ref().unwrap()
    }
    fn handle(&self) -> H {
        self.inst.as_ref().map_or(null_mut(), |i| i.c)
    }
    fn fail(&self, msg: &str) -> ! {
        let logs = self
            .inst
            .as_ref()
            .map(|i| i.sink.records())
            .unwrap_or_default();
        let tail: Vec<_> = self.trace.iter().rev().take(40).rev().collect();
        panic!(
            "{} FMI {}: {msg}\n  sequence seed {:#x} (HAIL_SEQ_SEED / rerun with HAIL_SEQ_TRACE=1)\n  calls:\n    {}\n  log: {:#?}",
            self.fmu.name,
            self.v,
            self.seed,
            tail.iter().map(|s| s.as_str()).collect::<Vec<_>>().join("\n    "),
            logs
        );
    }
    fn mode(&self) -> Option<Mode> {
        self.inst.as_ref().map(|i| i.sh.mode)
    }
    /// `Illegal` / `NoInstance` if the call is not allowed now, else `None`.
    fn gate(&self, mask: u32) -> Option<Exp> {
        match self.mode() {
            None => Some(Exp::NoInstance),
            Some(m) if m.bit() & mask == 0 => Some(Exp::Illegal),
            _ => None,
        }
    }

    /// Check the status of a call against the expectation and the log.
    fn check(&mut self, fname: &str, desc: String, got: St, exp: Exp) {
        PROGRESS.fetch_add(1, Ordering::Relaxed);
        self.stats.calls += 1;
        let line = format!("{fname}{desc} -> {got} (expected {exp:?})");
        if self.trace_on {
            eprintln!("[{:#x}] {line}", self.seed);
        }
        self.trace.push(line);
        if !(0..=3).contains(&got) {
            self.fail(&format!(
                "{fname}: status {got} not in {{OK, Warning, Discard, Error}}"
            ));
        }
        self.stats.per_fn.entry(fname.to_string()).or_default()[got as usize] += 1;
        let recs: Vec<LogRecord> = self
            .inst
            .as_ref()
            .map(|i| i.sink.take())
            .unwrap_or_default();
        let errs: Vec<&LogRecord> = recs.iter().filter(|r| r.status.is_error()).collect();
        let want_err = |this: &Self, text: &str| {
            if got != 3 {
                this.fail(&format!(
                    "{fname}: expected Error ({text:?}), got status {got}"
                ));
            }
            let found = errs
                .iter()
                .any(|r| r.message.starts_with(fname) && r.message.contains(text));
            if !found {
                this.fail(&format!(
                    "{fname}: Error without a log message \"{fname}: ...{text}...\": {recs:?}"
                ));
            }
        };
        match exp {
            Exp::Ok => {
                if got != 0 || !errs.is_empty() {
                    self.fail(&format!("{fname}: expected OK, got {got}, errors {errs:?}"));
                }
                self.stats.ok_asserted += 1;
            }
            Exp::Discard => {
                if got != 2 {
                    self.fail(&format!("{fname}: expected Discard, got {got}"));
                }
                self.stats.discard_asserted += 1;
            }
            Exp::Illegal => {
                want_err(self, "illegal call sequence");
                self.stats.illegal_state_errors += 1;
            }
            Exp::BadArg(t) => {
                want_err(self, t);
                self.stats.bad_argument_errors += 1;
            }
            Exp::Model(t) => {
                want_err(self, t);
                self.stats.model_errors += 1;
            }
            Exp::Other(t) => {
                want_err(self, t);
                self.stats.other_errors += 1;
            }
            Exp::NoInstance => {
                if got != 3 {
                    self.fail(&format!(
                        "{fname}: expected Error for a null/foreign handle, got {got}"
                    ));
                }
                self.stats.null_handle_errors += 1;
            }
            Exp::Any => self.stats.ambiguous += 1,
        }
        if got == 3 {
            if let Some(i) = self.inst.as_mut() {
                i.had_error = true;
            }
        }
        if let Exp::Model(_) = exp {
            let i = self.inst.as_mut().unwrap();
            i.sh.mode = Mode::Error;
            self.stats.error_state_entered += 1;
        }
    }

    // ------------------------------------------------------------ variables

    fn vars(&self, ty: Ty) -> Vec<&'a Var> {
        self.md
            .vars
            .iter()
            .filter(|v| v.ty == ty && v.vr != 0)
            .collect()
    }
    fn var_by_vr(&self, vr: u32) -> Option<&'a Var> {
        self.md.vars.iter().find(|v| v.vr == vr)
    }
    fn max_vr(&self) -> u32 {
        self.md.vars.iter().map(|v| v.vr).max().unwrap_or(0)
    }
    fn cheap_value(&self, name: &str) -> Option<Val> {
        self.fmu
            .cheap
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| *v)
    }
    fn start_val(v: &Var) -> Val {
        let s = v.start.as_deref().unwrap_or("");
        let first = s.split_whitespace().next().unwrap_or("");
        match v.ty {
            Ty::Real => Val::R(first.parse().unwrap_or(0.0)),
            Ty::Int => Val::I(first.parse().unwrap_or(0)),
            _ => Val::B(first == "true" || first == "1"),
        }
    }
    /// A value the model accepts for `v` (keeps the physics cheap).
    fn good_value(&mut self, v: &Var) -> Val {
        if let Some(x) = self.cheap_value(&v.name) {
            return x;
        }
        if v.causality == "input" && v.ty == Ty::Real {
            return Val::R(self.rng.unit() * 2.0 - 1.0);
        }
        Self::start_val(v)
    }
    fn settable(v: &Var, mode: Mode) -> bool {
        match v.causality.as_str() {
            "parameter" => match mode {
                Mode::Instantiated | Mode::Init => true,
                Mode::Step => v.variability == "tunable",
                _ => false,
            },
            "input" => matches!(mode, Mode::Instantiated | Mode::Init | Mode::Step),
            _ => false,
        }
    }
    fn in_range(v: &Var, x: f64) -> bool {
        if v.min.is_none() && v.max.is_none() {
            return true;
        }
        x >= v.min.unwrap_or(f64::NEG_INFINITY) && x <= v.max.unwrap_or(f64::INFINITY)
    }

    // ------------------------------------------------------------ instance life cycle

    fn instantiate_raw(
        &mut self,
        name: *const c_char,
        token: *const c_char,
        res: *const c_char,
        with_cb: bool,
        fmu_type: c_int,
    ) -> (H, Box<LogSink>, Option<Box<fmi2CallbackFunctions>>) {
        let sink = Box::new(LogSink::collecting().named("x"));
        if self.v == 2 {
            let cb = Box::new(fmi2_callbacks(sink.env()));
            let cbp: *const fmi2CallbackFunctions = if with_cb { &*cb } else { null() };
            // SAFETY: valid or null C strings; callbacks alive with the instance.
            let c = unsafe { (self.f2().fmi2Instantiate)(name, fmu_type, token, res, cbp, 0, 0) };
            (c, sink, Some(cb))
        } else {
            let log = if with_cb { fmi3_log_message() } else { None };
            let event_mode = self.rng.chance(0.1);
            // SAFETY: as above; the sink outlives the instance.
            let c = unsafe {
                (self.f3().fmi3InstantiateCoSimulation)(
                    name,
                    token,
                    res,
                    false,
                    false,
                    event_mode,
                    false,
                    null(),
                    0,
                    sink.env(),
                    log,
                    None,
                )
            };
            (c, sink, None)
        }
    }

    fn fname_inst(&self) -> &'static str {
        if self.v == 2 {
            "fmi2Instantiate"
        } else {
            "fmi3InstantiateCoSimulation"
        }
    }

    /// Valid instantiate into the slot, then the cheap parameter values.
    fn instantiate_slot(&mut self) {
        let (n, t, r) = (
            self.name_c.as_ptr(),
            self.token_c.as_ptr(),
            self.res_c.as_ptr(),
        );
        let (c, sink, cb) = self.instantiate_raw(n, t, r, true, 1);
        PROGRESS.fetch_add(1, Ordering::Relaxed);
        self.stats.calls += 1;
        self.trace
            .push(format!("{}(valid) -> {c:?}", self.fname_inst()));
        if c.is_null() {
            self.fail(&format!(
                "valid instantiate returned NULL: {:?}",
                sink.records()
            ));
        }
        let errs: Vec<_> = sink
            .take()
            .into_iter()
            .filter(|r| r.status.is_error())
            .collect();
        if !errs.is_empty() {
            self.fail(&format!("valid instantiate logged errors: {errs:?}"));
        }
        self.stats.ok_asserted += 1;
        self.inst = Some(Inst {
            c,
            sink,
            _cb: cb,
            sh: Shadow::fresh(),
            states: vec![],
            had_error: false,
        });
        self.apply_cheap();
    }

    fn apply_cheap(&mut self) {
        for (name, val) in self.fmu.cheap.clone() {
            let v = self.md.vars.iter().find(|v| v.name == name).unwrap();
            self.do_set(v.ty, &[v.vr], &[val], "cheap", None);
        }
    }

    fn act_instantiate(&mut self) {
        if self.inst.is_none() && self.rng.chance(0.7) {
            self.instantiate_slot();
            return;
        }
        // a further instance: valid (freed again at once) or invalid
        let (n, t, r) = (
            self.name_c.as_ptr(),
            self.token_c.as_ptr(),
            self.res_c.as_ptr(),
        );
        let wrong = c"{00000000-0000-0000-0000-000000000000}".as_ptr();
        let empty = c"".as_ptr();
        let bad_uri = if self.v == 2 {
            c"http://example.com/res/".as_ptr()
        } else {
            c"file://server/share/".as_ptr()
        };
        let variant = self.rng.below(10);
        let (desc, name, token, res, cb, ty, expect_ok): (
            &str,
            _,
            _,
            _,
            bool,
            c_int,
            Option<bool>,
        ) = match variant {
            0 => ("valid second instance", n, t, r, true, 1, Some(true)),
            1 => ("wrong token", n, wrong, r, true, 1, Some(false)),
            2 => ("null token", n, null(), r, true, 1, Some(false)),
            3 => ("null name", null(), t, r, true, 1, Some(false)),
            4 => ("empty name", empty, t, r, true, 1, Some(false)),
            5 => (
                "invalid config.toml",
                n,
                t,
                self.bad_res_c.as_ptr(),
                true,
                1,
                Some(false),
            ),
            6 => (
                "unsupported resource URI",
                n,
                t,
                bad_uri,
                true,
                1,
                Some(false),
            ),
            7 if self.v == 2 => ("fmuType = ModelExchange", n, t, r, true, 0, Some(false)),
            7 => (
                "no logger callback, wrong token",
                n,
                wrong,
                r,
                false,
                1,
                Some(false),
            ),
            8 if self.v == 2 => ("null callback functions", n, t, r, false, 1, Some(false)),
            8 => ("no logger callback, valid", n, t, r, false, 1, Some(true)),
            // no config.toml there: default config (legality unclear)
            _ => (
                "nonexistent resource dir",
                n,
                t,
                self.missing_res_c.as_ptr(),
                true,
                1,
                None,
            ),
        };
        let (c, sink, _cb) = self.instantiate_raw(name, token, res, cb, ty);
        PROGRESS.fetch_add(1, Ordering::Relaxed);
        self.stats.calls += 1;
        self.trace
            .push(format!("{}({desc}) -> {c:?}", self.fname_inst()));
        match expect_ok {
            Some(true) if c.is_null() => self.fail(&format!(
                "{desc}: instantiate returned NULL: {:?}",
                sink.records()
            )),
            Some(false) if !c.is_null() => self.fail(&format!(
                "{desc}: instantiate must fail but returned an instance"
            )),
            Some(false) => {
                self.stats.instantiate_refused += 1;
                if cb
                    && !name.is_null()
                    && variant != 4
                    && !sink.records().iter().any(|r| r.status.is_error())
                {
                    self.fail(&format!("{desc}: refused without an error message"));
                }
            }
            Some(true) => self.stats.ok_asserted += 1,
            None => self.stats.ambiguous += 1,
        }
        if !c.is_null() {
            // SAFETY: a live instance of ours, freed once.
            unsafe {
                if self.v == 2 {
                    (self.f2().fmi2FreeInstance)(c)
                } else {
                    (self.f3().fmi3FreeInstance)(c)
                }
            }
        }
        if self.v == 3 && self.rng.chance(0.2) {
            // SAFETY: valid strings; not supported: must return NULL.
            let c = unsafe {
                (self.f3().fmi3InstantiateModelExchange)(
                    n,
                    t,
                    r,
                    false,
                    false,
                    sink.env(),
                    fmi3_log_message(),
                )
            };
            self.stats.calls += 1;
            if !c.is_null() {
                self.fail("fmi3InstantiateModelExchange returned an instance");
            }
            self.stats.instantiate_refused += 1;
        }
    }

    fn free_slot(&mut self) {
        let Some(mut i) = self.inst.take() else {
            // freeing NULL must be harmless
            // SAFETY: NULL is allowed.
            unsafe {
                if self.v == 2 {
                    (self.f2().fmi2FreeInstance)(null_mut())
                } else {
                    (self.f3().fmi3FreeInstance)(null_mut())
                }
            }
            return;
        };
        let keep_states = self.rng.chance(0.2);
        if !keep_states {
            for (s, _) in std::mem::take(&mut i.states) {
                let mut s = s;
                // SAFETY: a state of this instance.
                let st = unsafe {
                    if self.v == 2 {
                        (self.f2().fmi2FreeFMUstate)(i.c, &mut s)
                    } else {
                        (self.f3().fmi3FreeFMUState)(i.c, &mut s)
                    }
                };
                self.stats.calls += 1;
                if st != 0 || !s.is_null() {
                    self.inst = Some(i);
                    self.fail(&format!("freeing a valid FMU state: status {st}"));
                }
            }
        }
        self.stats.frees += 1;
        if i.had_error {
            self.stats.frees_after_error += 1;
        }
        if i.sh.mode == Mode::Error {
            self.stats.frees_in_error_state += 1;
        }
        self.trace.push("freeInstance".into());
        // SAFETY: our live instance, freed once; FMU states are not tied to
        // the instance's memory (leaked ones stay valid allocations).
        unsafe {
            if self.v == 2 {
                (self.f2().fmi2FreeInstance)(i.c)
            } else {
                (self.f3().fmi3FreeInstance)(i.c)
            }
        }
        PROGRESS.fetch_add(1, Ordering::Relaxed);
        self.stats.calls += 1;
        // FMI 2 callbacks and the sink are dropped only now, after the free
        drop(i);
    }

    // ------------------------------------------------------------ init / step / terminate / reset

    fn act_setup_or_enter(&mut self) {
        let h = self.handle();
        let tol_def = self.rng.chance(0.5);
        let tol = *self.rng.pick(&[1e-6, 0.0, -1.0, f64::NAN]);
        // start time 0 (see `nonzero_start_time` for other start times)
        let (start, stop, fault): (f64, Option<f64>, Option<&'static str>) =
            match self.rng.below(10) {
                0 => (f64::NAN, None, Some("startTime")),
                1 => (f64::INFINITY, None, Some("startTime")),
                2 => (0.0, Some(-1e-3), Some("stopTime")),
                3 => (0.0, Some(f64::NAN), Some("stopTime")),
                4 | 5 => (0.0, None, None),
                _ => (0.0, Some(*self.rng.pick(&[3e-7, 1e-6, 2e-6, 1.0])), None),
            };
        let stop_def = stop.is_some();
        let stop_v = stop.unwrap_or(if self.rng.chance(0.5) { -5.0 } else { 0.0 });
        let mask = INST;
        let exp = self.gate(mask).unwrap_or(match fault {
            Some(t) => Exp::BadArg(t),
            None => Exp::Ok,
        });
        let desc = format!("(tol {tol_def}/{tol}, start {start}, stop {stop:?})");
        if self.v == 2 {
            // SAFETY: our handle or null.
            let st = unsafe {
                (self.f2().fmi2SetupExperiment)(
                    h,
                    tol_def as c_int,
                    tol,
                    start,
                    stop_def as c_int,
                    stop_v,
                )
            };
            self.check("fmi2SetupExperiment", desc, st, exp);
            if exp == Exp::Ok {
                let sh = &mut self.inst.as_mut().unwrap().sh;
                sh.time = start;
                sh.stop = stop;
            }
        } else {
            // SAFETY: as above.
            let st = unsafe {
                (self.f3().fmi3EnterInitializationMode)(h, tol_def, tol, start, stop_def, stop_v)
            };
            self.check("fmi3EnterInitializationMode", desc, st, exp);
            if exp == Exp::Ok {
                let sh = &mut self.inst.as_mut().unwrap().sh;
                sh.time = start;
                sh.stop = stop;
                sh.mode = Mode::Init;
            }
        }
    }

    fn act_enter_init2(&mut self) {
        let h = self.handle();
        let exp = self.gate(INST).unwrap_or(Exp::Ok);
        // SAFETY: our handle or null.
        let st = unsafe { (self.f2().fmi2EnterInitializationMode)(h) };
        self.check("fmi2EnterInitializationMode", String::new(), st, exp);
        if exp == Exp::Ok {
            self.inst.as_mut().unwrap().sh.mode = Mode::Init;
        }
    }

    /// Setup runs (at exitInitializationMode or the first get in
    /// Initialization Mode) if values were set or it never ran; it fails
    /// with a model error iff the poison value is set.
    fn setup_outcome(&self) -> Option<Exp> {
        let sh = &self.inst.as_ref()?.sh;
        if (sh.dirty || !sh.set_up) && sh.poisoned {
            return Some(Exp::Model(self.fmu.poison.2));
        }
        None
    }
    fn setup_done(&mut self) {
        let sh = &mut self.inst.as_mut().unwrap().sh;
        sh.dirty = false;
        sh.set_up = true;
    }

    fn act_exit_init(&mut self) {
        let h = self.handle();
        let exp = self.gate(INIT).or(self.setup_outcome()).unwrap_or(Exp::Ok);
        let fname = if self.v == 2 {
            "fmi2ExitInitializationMode"
        } else {
            "fmi3ExitInitializationMode"
        };
        // SAFETY: our handle or null.
        let st = unsafe {
            if self.v == 2 {
                (self.f2().fmi2ExitInitializationMode)(h)
            } else {
                (self.f3().fmi3ExitInitializationMode)(h)
            }
        };
        self.check(fname, String::new(), st, exp);
        if exp == Exp::Ok {
            self.setup_done();
            self.inst.as_mut().unwrap().sh.mode = Mode::Step;
        }
    }

    fn act_terminate(&mut self) {
        let h = self.handle();
        let exp = self.gate(STEP).unwrap_or(Exp::Ok);
        let fname = if self.v == 2 {
            "fmi2Terminate"
        } else {
            "fmi3Terminate"
        };
        // SAFETY: our handle or null.
        let st = unsafe {
            if self.v == 2 {
                (self.f2().fmi2Terminate)(h)
            } else {
                (self.f3().fmi3Terminate)(h)
            }
        };
        self.check(fname, String::new(), st, exp);
        if exp == Exp::Ok {
            self.inst.as_mut().unwrap().sh.mode = Mode::Terminated;
        }
    }

    fn act_reset(&mut self) {
        let h = self.handle();
        let exp = self.gate(ALIVE).unwrap_or(Exp::Ok);
        let fname = if self.v == 2 {
            "fmi2Reset"
        } else {
            "fmi3Reset"
        };
        // SAFETY: our handle or null.
        let st = unsafe {
            if self.v == 2 {
                (self.f2().fmi2Reset)(h)
            } else {
                (self.f3().fmi3Reset)(h)
            }
        };
        self.check(fname, String::new(), st, exp);
        if exp == Exp::Ok {
            self.inst.as_mut().unwrap().sh = Shadow::fresh();
            self.apply_cheap();
        }
    }

    /// doStep with a valid step most of the time.
    fn act_do_step_valid(&mut self) {
        self.force_valid_step = self.rng.chance(0.8);
        self.act_do_step();
        self.force_valid_step = false;
    }

    fn act_do_step(&mut self) {
        let h = self.handle();
        let (t0, stop) = self
            .inst
            .as_ref()
            .map_or((0.0, None), |i| (i.sh.time, i.sh.stop));
        let good_h = *self.rng.pick(&[1e-7, 5e-8, 2e-7]);
        let case = if self.force_valid_step {
            11
        } else {
            self.rng.below(12)
        };
        let (t, step, fault): (f64, f64, Option<&'static str>) = match case {
            0 => (t0, 0.0, Some("communicationStepSize")),
            1 => (t0, -good_h, Some("communicationStepSize")),
            2 => (t0, f64::NAN, Some("communicationStepSize")),
            3 => (t0, f64::INFINITY, Some("communicationStepSize")),
            4 => (t0 + 1e-6, good_h, Some("currentCommunicationPoint")),
            5 => (t0 - 1e-6, good_h, Some("currentCommunicationPoint")),
            6 => (f64::NAN, good_h, Some("currentCommunicationPoint")),
            7 => match stop {
                // a step that ends beyond the stop time
                Some(s) => (t0, (s - t0) + 1e-6, Some("beyond stopTime")),
                None => (t0, good_h, None),
            },
            _ => (t0, good_h, None),
        };
        let fault = match fault {
            None => stop
                .filter(|&s| t + step > s + 1e-9 * s.abs().max(1.0))
                .map(|_| "beyond stopTime"),
            Some("beyond stopTime") if step <= 0.0 => Some("communicationStepSize"),
            f => f,
        };
        let desc = format!("(t {t:e}, h {step:e})");
        if self.v == 2 {
            let exp = self.gate(STEP).unwrap_or(match fault {
                Some(f) => Exp::BadArg(f),
                None => Exp::Ok,
            });
            // SAFETY: our handle or null.
            let st = unsafe { (self.f2().fmi2DoStep)(h, t, step, 1) };
            self.check("fmi2DoStep", desc, st, exp);
            if exp == Exp::Ok {
                self.inst.as_mut().unwrap().sh.time = t + step;
            }
        } else {
            let null_out = if self.force_valid_step {
                11
            } else {
                self.rng.below(12)
            };
            let (mut ev, mut term, mut early, mut last) = (true, true, true, -1.0f64);
            let p_ev: *mut bool = if null_out == 0 { null_mut() } else { &mut ev };
            let p_term: *mut bool = if null_out == 1 { null_mut() } else { &mut term };
            let p_early: *mut bool = if null_out == 2 {
                null_mut()
            } else {
                &mut early
            };
            let p_last: *mut f64 = if null_out == 3 { null_mut() } else { &mut last };
            let exp = self.gate(STEP).unwrap_or(if null_out <= 3 {
                Exp::BadArg("must not be NULL")
            } else {
                match fault {
                    Some(f) => Exp::BadArg(f),
                    None => Exp::Ok,
                }
            });
            // SAFETY: our handle or null; out-pointers valid or null.
            let st =
                unsafe { (self.f3().fmi3DoStep)(h, t, step, true, p_ev, p_term, p_early, p_last) };
            self.check("fmi3DoStep", desc, st, exp);
            if null_out > 0 && ev || null_out != 1 && term || null_out != 2 && early {
                self.fail("fmi3DoStep: eventHandlingNeeded / terminateSimulation / earlyReturn not set to false");
            }
            match exp {
                Exp::Ok => {
                    if last != t + step {
                        self.fail(&format!(
                            "fmi3DoStep: lastSuccessfulTime {last:e} != {:e}",
                            t + step
                        ));
                    }
                    self.inst.as_mut().unwrap().sh.time = t + step;
                }
                Exp::BadArg(f) if f != "must not be NULL" && last != t0 => {
                    self.fail(&format!("fmi3DoStep: lastSuccessfulTime {last:e} after a refused step, FMU at {t0:e}"));
                }
                _ => {}
            }
        }
    }

    // ------------------------------------------------------------ get / set

    /// Choose value references of type `ty`: mostly valid ones, sometimes
    /// one unknown or of another type. Returns (vrs, first bad vr's fault).
    fn choose_vrs(&mut self, ty: Ty) -> Vec<u32> {
        let pool = self.vars(ty);
        let n = self.rng.range(1, 4.min(pool.len().max(1)));
        let mut vrs: Vec<u32> = (0..n)
            .filter(|_| !pool.is_empty())
            .map(|_| self.rng.pick(&pool).vr)
            .collect();
        if self.rng.chance(0.25) || vrs.is_empty() {
            let bad = match self.rng.below(5) {
                0 => self.max_vr() + 1 + self.rng.below(1000) as u32,
                1 => u32::MAX,
                2 => 0, // time
                _ => {
                    let others: Vec<u32> = self
                        .md
                        .vars
                        .iter()
                        .filter(|v| v.ty != ty && v.vr != 0)
                        .map(|v| v.vr)
                        .collect();
                    if others.is_empty() {
                        u32::MAX - 1
                    } else {
                        *self.rng.pick(&others)
                    }
                }
            };
            let at = self.rng.below(vrs.len() + 1);
            vrs.insert(at, bad);
        }
        vrs
    }

    /// The fault of value reference `vr` read/written as `ty` (resolution only).
    fn resolve_fault(&self, vr: u32, ty: Ty) -> Option<&'static str> {
        if vr == 0 {
            // time: Real in both versions (FMI 2: only via GetReal)
            return if ty == Ty::Real {
                None
            } else if self.v == 3 {
                Some("is not of type")
            } else {
                Some("")
            };
        }
        match self.var_by_vr(vr) {
            None => Some("unknown value reference"),
            Some(v) if v.ty != ty => Some("is not of type"),
            _ => None,
        }
    }

    fn n_values(&self, vrs: &[u32]) -> usize {
        vrs.iter()
            .map(|&r| {
                if self.v == 3 {
                    self.var_by_vr(r).map_or(1, |v| v.len)
                } else {
                    1
                }
            })
            .sum()
    }

    fn act_get(&mut self, ty: Ty) {
        let h = self.handle();
        let vrs = self.choose_vrs(ty);
        let null_case = self.rng.below(10);
        let mut nvr = vrs.len();
        let mut n_values = self.n_values(&vrs);
        if null_case == 2 {
            // nothing to get: OK with null arrays in a legal state
            nvr = 0;
            n_values = 0;
        }
        let wrong_count = self.v == 3 && null_case == 3;
        if wrong_count {
            n_values = n_values + 1 + self.rng.below(3);
        }
        let vr_ptr = if null_case == 0 || nvr == 0 {
            null()
        } else {
            vrs.as_ptr()
        };
        let null_vals = null_case == 1 || nvr == 0;
        // expectation
        let mut exp = self.gate(M_GET);
        if exp.is_none() {
            if nvr > 0 && (null_case == 0 || null_case == 1) {
                exp = Some(Exp::BadArg("must not be NULL"));
            } else if nvr == 0 {
                exp = Some(Exp::Ok);
            }
        }
        let in_init = self.mode() == Some(Mode::Init);
        let resolve = || -> Option<Exp> {
            vrs.iter()
                .find_map(|&r| self.resolve_fault(r, ty))
                .map(Exp::BadArg)
        };
        let mut runs_setup = false;
        if exp.is_none() {
            if self.v == 2 {
                // FMI 2: setup before the value references are looked at
                if in_init {
                    exp = self.setup_outcome();
                    runs_setup = exp.is_none();
                }
                if exp.is_none() {
                    exp = resolve();
                }
            } else {
                exp = resolve();
                if exp.is_none() && wrong_count {
                    exp = Some(Exp::BadArg("expected nValues"));
                }
                if exp.is_none() && in_init {
                    exp = self.setup_outcome();
                    runs_setup = exp.is_none();
                }
            }
        }
        let exp = exp.unwrap_or(Exp::Ok);
        let desc = format!("({vrs:?}, nvr {nvr}, nValues {n_values}, case {null_case})");
        let fname;
        let mut time_read: Option<f64> = None;
        let st = match (self.v, ty) {
            (2, Ty::Real) => {
                fname = "fmi2GetReal";
                let mut buf = vec![f64::NAN; n_values];
                let p = if null_vals {
                    null_mut()
                } else {
                    buf.as_mut_ptr()
                };
                // SAFETY: handle ours or null; arrays of nvr elements or null.
                let st = unsafe { (self.f2().fmi2GetReal)(h, vr_ptr, nvr, p) };
                if let Some(k) = vrs.iter().position(|&r| r == 0).filter(|_| !null_vals) {
                    time_read = Some(buf[k]);
                }
                st
            }
            (2, Ty::Int) => {
                fname = "fmi2GetInteger";
                let mut buf = vec![0 as c_int; n_values];
                let p = if null_vals {
                    null_mut()
                } else {
                    buf.as_mut_ptr()
                };
                // SAFETY: as above.
                unsafe { (self.f2().fmi2GetInteger)(h, vr_ptr, nvr, p) }
            }
            (2, _) => {
                fname = "fmi2GetBoolean";
                let mut buf = vec![0 as c_int; n_values];
                let p = if null_vals {
                    null_mut()
                } else {
                    buf.as_mut_ptr()
                };
                // SAFETY: as above.
                unsafe { (self.f2().fmi2GetBoolean)(h, vr_ptr, nvr, p) }
            }
            (_, Ty::Real) => {
                fname = "fmi3GetFloat64";
                let mut buf = vec![f64::NAN; n_values + 4];
                let p = if null_vals {
                    null_mut()
                } else {
                    buf.as_mut_ptr()
                };
                // SAFETY: as above; buffer has at least n_values elements.
                let st = unsafe { (self.f3().fmi3GetFloat64)(h, vr_ptr, nvr, p, n_values) };
                if let Some(k) = vrs.iter().position(|&r| r == 0).filter(|_| !null_vals) {
                    let off: usize = vrs[..k]
                        .iter()
                        .map(|&r| self.var_by_vr(r).map_or(1, |v| v.len))
                        .sum();
                    time_read = Some(buf[off]);
                }
                st
            }
            (_, Ty::Int) => {
                fname = "fmi3GetInt32";
                let mut buf = vec![0i32; n_values + 4];
                let p = if null_vals {
                    null_mut()
                } else {
                    buf.as_mut_ptr()
                };
                // SAFETY: as above.
                unsafe { (self.f3().fmi3GetInt32)(h, vr_ptr, nvr, p, n_values) }
            }
            _ => {
                fname = "fmi3GetBoolean";
                let mut buf = vec![false; n_values + 4];
                let p = if null_vals {
                    null_mut()
                } else {
                    buf.as_mut_ptr()
                };
                // SAFETY: as above.
                unsafe { (self.f3().fmi3GetBoolean)(h, vr_ptr, nvr, p, n_values) }
            }
        };
        self.check(fname, desc, st, exp);
        if runs_setup {
            self.setup_done();
        }
        if exp == Exp::Ok {
            if let Some(tr) = time_read {
                let t = self.inst.as_ref().unwrap().sh.time;
                if tr != t {
                    self.fail(&format!("{fname}: time = {tr:e} but expected {t:e}"));
                }
            }
        }
    }

    /// Set `vals` at `vrs` (type `ty`); computes the expectation, checks and
    /// updates the shadow. `override_exp` forces the expectation.
    fn do_set(&mut self, ty: Ty, vrs: &[u32], vals: &[Val], desc: &str, null_case: Option<usize>) {
        let h = self.handle();
        let nc = null_case.unwrap_or(99);
        let nvr = if nc == 2 { 0 } else { vrs.len() };
        // FMI 3: one value per array element
        let mut flat: Vec<Val> = vec![];
        for (&r, &x) in vrs.iter().zip(vals) {
            let n = if self.v == 3 {
                self.var_by_vr(r).map_or(1, |v| v.len)
            } else {
                1
            };
            for _ in 0..n {
                flat.push(x);
            }
        }
        let mut n_values = if nc == 2 {
            0
        } else if self.v == 3 {
            flat.len()
        } else {
            vrs.len()
        };
        let wrong_count = self.v == 3 && nc == 3;
        if wrong_count {
            n_values = n_values.saturating_sub(1);
        }
        let mode = self.mode();
        let mut exp = self.gate(M_SET);
        if exp.is_none() {
            if nvr > 0 && (nc == 0 || nc == 1) {
                exp = Some(Exp::BadArg("must not be NULL"));
            } else if nvr == 0 {
                exp = Some(Exp::Ok);
            }
        }
        let mode = mode.unwrap_or(Mode::Instantiated);
        let elem_fault = |this: &Self, r: u32, x: Val| -> Option<&'static str> {
            if r == 0 {
                return Some(if this.v == 2 || ty == Ty::Real {
                    "cannot be set"
                } else {
                    "is not of type"
                });
            }
            let v = match this.var_by_vr(r) {
                None => return Some("unknown value reference"),
                Some(v) if v.ty != ty => return Some("is not of type"),
                Some(v) => v,
            };
            if !Self::settable(v, mode) {
                return Some("cannot be set");
            }
            let f = match x {
                Val::R(f) => Some(f),
                Val::I(i) => Some(i as f64),
                Val::B(_) => None,
            };
            if let Some(f) = f {
                if !Self::in_range(v, f) {
                    return Some("is outside");
                }
            }
            None
        };
        if exp.is_none() {
            if self.v == 2 {
                exp = vrs
                    .iter()
                    .zip(vals)
                    .find_map(|(&r, &x)| elem_fault(self, r, x))
                    .map(Exp::BadArg);
            } else {
                // resolution of all vrs first, then nValues, then per element
                exp = vrs
                    .iter()
                    .find_map(|&r| {
                        if r == 0 {
                            (ty != Ty::Real).then_some("is not of type")
                        } else {
                            self.resolve_fault(r, ty)
                        }
                    })
                    .map(Exp::BadArg);
                if exp.is_none() && wrong_count {
                    exp = Some(Exp::BadArg("expected nValues"));
                }
                if exp.is_none() {
                    exp = vrs
                        .iter()
                        .zip(vals)
                        .find_map(|(&r, &x)| elem_fault(self, r, x))
                        .map(Exp::BadArg);
                }
            }
        }
        let exp = exp.unwrap_or(Exp::Ok);
        let vr_ptr = if nc == 0 || nvr == 0 {
            null()
        } else {
            vrs.as_ptr()
        };
        let null_vals = nc == 1 || nvr == 0;
        let src: Vec<Val> = if self.v == 3 { flat } else { vals.to_vec() };
        let fname;
        let st = match (self.v, ty) {
            (2, Ty::Real) => {
                fname = "fmi2SetReal";
                let b: Vec<f64> = src
                    .iter()
                    .map(|x| if let Val::R(f) = x { *f } else { 0.0 })
                    .collect();
                // SAFETY: handle ours or null; arrays of nvr elements or null.
                unsafe {
                    (self.f2().fmi2SetReal)(
                        h,
                        vr_ptr,
                        nvr,
                        if null_vals { null() } else { b.as_ptr() },
                    )
                }
            }
            (2, Ty::Int) | (2, Ty::Bool) => {
                let b: Vec<c_int> = src
                    .iter()
                    .map(|x| match x {
                        Val::I(i) => *i,
                        Val::B(b) => *b as c_int,
                        Val::R(f) => *f as c_int,
                    })
                    .collect();
                let p = if null_vals { null() } else { b.as_ptr() };
                // SAFETY: as above.
                unsafe {
                    if ty == Ty::Int {
                        fname = "fmi2SetInteger";
                        (self.f2().fmi2SetInteger)(h, vr_ptr, nvr, p)
                    } else {
                        fname = "fmi2SetBoolean";
                        (self.f2().fmi2SetBoolean)(h, vr_ptr, nvr, p)
                    }
                }
            }
            (_, Ty::Real) => {
                fname = "fmi3SetFloat64";
                let b: Vec<f64> = src
                    .iter()
                    .map(|x| if let Val::R(f) = x { *f } else { 0.0 })
                    .collect();
                // SAFETY: as above; at least n_values elements.
                unsafe {
                    (self.f3().fmi3SetFloat64)(
                        h,
                        vr_ptr,
                        nvr,
                        if null_vals { null() } else { b.as_ptr() },
                        n_values,
                    )
                }
            }
            (_, Ty::Int) => {
                fname = "fmi3SetInt32";
                let b: Vec<i32> = src
                    .iter()
                    .map(|x| match x {
                        Val::I(i) => *i,
                        Val::B(b) => *b as i32,
                        Val::R(f) => *f as i32,
                    })
                    .collect();
                // SAFETY: as above.
                unsafe {
                    (self.f3().fmi3SetInt32)(
                        h,
                        vr_ptr,
                        nvr,
                        if null_vals { null() } else { b.as_ptr() },
                        n_values,
                    )
                }
            }
            _ => {
                fname = "fmi3SetBoolean";
                let b: Vec<bool> = src
                    .iter()
                    .map(|x| match x {
                        Val::B(b) => *b,
                        Val::I(i) => *i != 0,
                        Val::R(f) => *f != 0.0,
                    })
                    .collect();
                // SAFETY: as above.
                unsafe {
                    (self.f3().fmi3SetBoolean)(
                        h,
                        vr_ptr,
                        nvr,
                        if null_vals { null() } else { b.as_ptr() },
                        n_values,
                    )
                }
            }
        };
        if desc == "cheap" && exp != Exp::Ok {
            self.fail(&format!(
                "cannot set the cheap parameters: expected {exp:?}"
            ));
        }
        self.check(
            fname,
            format!("({desc}: {vrs:?} = {vals:?}, nvr {nvr}, nValues {n_values})"),
            st,
            exp,
        );
        if exp == Exp::Ok && nvr > 0 {
            let poison_vr = self
                .md
                .vars
                .iter()
                .find(|v| v.name == self.fmu.poison.0)
                .map(|v| v.vr);
            let poison_val = self.fmu.poison.1;
            let sh = &mut self.inst.as_mut().unwrap().sh;
            if matches!(sh.mode, Mode::Instantiated | Mode::Init) {
                sh.dirty = true;
            }
            for (&r, &x) in vrs.iter().zip(vals) {
                if Some(r) == poison_vr {
                    sh.poisoned = x == poison_val;
                }
            }
        }
    }

    fn act_set(&mut self, ty: Ty) {
        let vrs = self.choose_vrs(ty);
        let mut vals = vec![];
        for &r in &vrs {
            let x = match self.var_by_vr(r) {
                Some(v) if v.ty == ty => {
                    if (v.min.is_some() || v.max.is_some())
                        && ty != Ty::Bool
                        && self.rng.chance(0.15)
                    {
                        // outside the declared range
                        match (ty, v.min, v.max) {
                            (Ty::Real, _, Some(hi)) if self.rng.chance(0.5) => {
                                Val::R(hi * 2.0 + 1.0)
                            }
                            (Ty::Real, Some(lo), _) => Val::R(lo - 1.0 - lo.abs()),
                            (Ty::Real, _, _) => Val::R(f64::NAN),
                            (_, _, Some(hi)) => Val::I((hi as i64 + 1).min(i32::MAX as i64) as i32),
                            (_, Some(lo), _) => Val::I((lo as i64 - 1).max(i32::MIN as i64) as i32),
                            _ => Val::I(0),
                        }
                    } else {
                        let v = v.clone();
                        self.good_value(&v)
                    }
                }
                _ => match ty {
                    Ty::Real => Val::R(1.0),
                    Ty::Int => Val::I(1),
                    _ => Val::B(true),
                },
            };
            vals.push(x);
        }
        let nc = self.rng.below(10);
        self.do_set(ty, &vrs, &vals, "random", Some(nc));
    }

    /// Set the poison parameter (or back to its good value).
    fn act_poison(&mut self) {
        let (name, val, _) = self.fmu.poison;
        let v = self
            .md
            .vars
            .iter()
            .find(|v| v.name == name)
            .unwrap()
            .clone();
        let x = if self.rng.chance(0.7) {
            val
        } else {
            self.good_value(&v)
        };
        self.do_set(v.ty, &[v.vr], &[x], "poison", None);
    }

    // ------------------------------------------------------------ FMU state

    fn state_fn_names(&self) -> [&'static str; 6] {
        if self.v == 2 {
            [
                "fmi2GetFMUstate",
                "fmi2SetFMUstate",
                "fmi2FreeFMUstate",
                "fmi2SerializedFMUstateSize",
                "fmi2SerializeFMUstate",
                "fmi2DeSerializeFMUstate",
            ]
        } else {
            [
                "fmi3GetFMUState",
                "fmi3SetFMUState",
                "fmi3FreeFMUState",
                "fmi3SerializedFMUStateSize",
                "fmi3SerializeFMUState",
                "fmi3DeserializeFMUState",
            ]
        }
    }

    fn raw_get_state(&self, h: H, p: *mut H) -> St {
        // SAFETY: handle ours/null; p null or valid.
        unsafe {
            if self.v == 2 {
                (self.f2().fmi2GetFMUstate)(h, p)
            } else {
                (self.f3().fmi3GetFMUState)(h, p)
            }
        }
    }
    fn raw_set_state(&self, h: H, s: H) -> St {
        // SAFETY: as above; s null, junk or a live state.
        unsafe {
            if self.v == 2 {
                (self.f2().fmi2SetFMUstate)(h, s)
            } else {
                (self.f3().fmi3SetFMUState)(h, s)
            }
        }
    }
    fn raw_free_state(&self, h: H, p: *mut H) -> St {
        // SAFETY: as above.
        unsafe {
            if self.v == 2 {
                (self.f2().fmi2FreeFMUstate)(h, p)
            } else {
                (self.f3().fmi3FreeFMUState)(h, p)
            }
        }
    }
    fn raw_size(&self, h: H, s: H, n: *mut usize) -> St {
        // SAFETY: as above.
        unsafe {
            if self.v == 2 {
                (self.f2().fmi2SerializedFMUstateSize)(h, s, n)
            } else {
                (self.f3().fmi3SerializedFMUStateSize)(h, s, n)
            }
        }
    }
    fn raw_serialize(&self, h: H, s: H, buf: *mut u8, n: usize) -> St {
        // SAFETY: as above; buf null or n writable bytes.
        unsafe {
            if self.v == 2 {
                (self.f2().fmi2SerializeFMUstate)(h, s, buf as *mut c_char, n)
            } else {
                (self.f3().fmi3SerializeFMUState)(h, s, buf, n)
            }
        }
    }
    fn raw_deserialize(&self, h: H, buf: *const u8, n: usize, p: *mut H) -> St {
        // SAFETY: as above; buf null or n readable bytes.
        unsafe {
            if self.v == 2 {
                (self.f2().fmi2DeSerializeFMUstate)(h, buf as *const c_char, n, p)
            } else {
                (self.f3().fmi3DeserializeFMUState)(h, buf, n, p)
            }
        }
    }
    fn junk_ptr(&mut self) -> H {
        self.junk.as_mut_ptr() as H
    }

    fn act_get_state(&mut self) {
        let h = self.handle();
        let names = self.state_fn_names();
        let gate = self.gate(ALIVE);
        let n_states = self.inst.as_ref().map_or(0, |i| i.states.len());
        match self.rng.below(6) {
            0 => {
                let st = self.raw_get_state(h, null_mut());
                self.check(
                    names[0],
                    "(NULL)".into(),
                    st,
                    gate.unwrap_or(Exp::BadArg("must not be NULL")),
                );
            }
            1 => {
                let mut p = self.junk_ptr();
                let st = self.raw_get_state(h, &mut p);
                self.check(
                    names[0],
                    "(*state = foreign pointer)".into(),
                    st,
                    gate.unwrap_or(Exp::BadArg("not an FMU state")),
                );
            }
            2 | 3 if n_states > 0 => {
                // overwrite an existing state
                let k = self.rng.below(n_states);
                let mut p = self.inst.as_ref().unwrap().states[k].0;
                let st = self.raw_get_state(h, &mut p);
                self.check(
                    names[0],
                    format!("(overwrite state {k})"),
                    st,
                    gate.unwrap_or(Exp::Ok),
                );
                if gate.is_none() {
                    let i = self.inst.as_mut().unwrap();
                    if p != i.states[k].0 {
                        self.fail("getFMUstate into an existing state changed the pointer");
                    }
                    i.states[k].1 = i.sh.clone();
                }
            }
            _ => {
                let mut p: H = null_mut();
                let st = self.raw_get_state(h, &mut p);
                self.check(names[0], "(new)".into(), st, gate.unwrap_or(Exp::Ok));
                if gate.is_none() {
                    if p.is_null() {
                        self.fail("getFMUstate returned OK but no state");
                    }
                    let i = self.inst.as_mut().unwrap();
                    let sh = i.sh.clone();
                    i.states.push((p, sh));
                }
            }
        }
    }

    fn act_set_state(&mut self) {
        let h = self.handle();
        let names = self.state_fn_names();
        let gate = self.gate(ALIVE);
        let n_states = self.inst.as_ref().map_or(0, |i| i.states.len());
        match self.rng.below(5) {
            0 => {
                let st = self.raw_set_state(h, null_mut());
                self.check(
                    names[1],
                    "(NULL)".into(),
                    st,
                    gate.unwrap_or(Exp::BadArg("must not be NULL")),
                );
            }
            1 => {
                let j = self.junk_ptr();
                let st = self.raw_set_state(h, j);
                self.check(
                    names[1],
                    "(foreign pointer)".into(),
                    st,
                    gate.unwrap_or(Exp::BadArg("not an FMU state")),
                );
            }
            _ if n_states > 0 => {
                let k = self.rng.below(n_states);
                let (p, snap) = self.inst.as_ref().unwrap().states[k].clone();
                let st = self.raw_set_state(h, p);
                self.check(
                    names[1],
                    format!("(state {k}, {:?} t {:e})", snap.mode, snap.time),
                    st,
                    gate.unwrap_or(Exp::Ok),
                );
                if gate.is_none() {
                    self.inst.as_mut().unwrap().sh = snap;
                }
            }
            _ => {}
        }
    }

    fn act_free_state(&mut self) {
        let h = self.handle();
        let names = self.state_fn_names();
        let gate = self.gate(ALIVE);
        let n_states = self.inst.as_ref().map_or(0, |i| i.states.len());
        match self.rng.below(5) {
            0 => {
                let st = self.raw_free_state(h, null_mut());
                self.check(names[2], "(NULL)".into(), st, gate.unwrap_or(Exp::Ok));
            }
            1 => {
                let mut p: H = null_mut();
                let st = self.raw_free_state(h, &mut p);
                self.check(
                    names[2],
                    "(*state = NULL)".into(),
                    st,
                    gate.unwrap_or(Exp::Ok),
                );
            }
            2 => {
                let mut p = self.junk_ptr();
                let st = self.raw_free_state(h, &mut p);
                self.check(
                    names[2],
                    "(foreign pointer)".into(),
                    st,
                    gate.unwrap_or(Exp::BadArg("not an FMU state")),
                );
            }
            _ if n_states > 0 => {
                let k = self.rng.below(n_states);
                let mut p = self.inst.as_ref().unwrap().states[k].0;
                let st = self.raw_free_state(h, &mut p);
                self.check(
                    names[2],
                    format!("(state {k})"),
                    st,
                    gate.unwrap_or(Exp::Ok),
                );
                if gate.is_none() {
                    if !p.is_null() {
                        self.fail("freeFMUstate did not set *state = NULL");
                    }
                    self.inst.as_mut().unwrap().states.remove(k);
                }
            }
            _ => {}
        }
    }

    fn act_serialize(&mut self) {
        let h = self.handle();
        let names = self.state_fn_names();
        let gate = self.gate(ALIVE);
        let n_states = self.inst.as_ref().map_or(0, |i| i.states.len());
        let case = self.rng.below(8);
        if n_states == 0 || case == 0 {
            let mut n = 0usize;
            let j = if self.rng.chance(0.5) {
                null_mut()
            } else {
                self.junk_ptr()
            };
            let st = self.raw_size(h, j, &mut n);
            let e = if j.is_null() {
                "must not be NULL"
            } else {
                "not an FMU state"
            };
            self.check(
                names[3],
                "(NULL/foreign state)".into(),
                st,
                gate.unwrap_or(Exp::BadArg(e)),
            );
            let st = self.raw_serialize(h, j, null_mut(), 0);
            self.check(
                names[4],
                "(NULL/foreign state)".into(),
                st,
                gate.unwrap_or(Exp::BadArg(e)),
            );
            return;
        }
        let k = self.rng.below(n_states);
        let (p, snap) = self.inst.as_ref().unwrap().states[k].clone();
        if case == 1 {
            let st = self.raw_size(h, p, null_mut());
            self.check(
                names[3],
                "(size = NULL)".into(),
                st,
                gate.unwrap_or(Exp::BadArg("must not be NULL")),
            );
            return;
        }
        let mut n = usize::MAX;
        let st = self.raw_size(h, p, &mut n);
        self.check(
            names[3],
            format!("(state {k})"),
            st,
            gate.unwrap_or(Exp::Ok),
        );
        if let Some(g) = gate {
            let mut buf = vec![0u8; 64];
            let st = self.raw_serialize(h, p, buf.as_mut_ptr(), buf.len());
            self.check(names[4], "(no instance)".into(), st, g);
            return;
        }
        if n == 0 || n == usize::MAX || n > (1 << 30) {
            self.fail(&format!("implausible serialized state size {n}"));
        }
        match case {
            2 => {
                let mut buf = vec![0u8; n - 1];
                let st = self.raw_serialize(h, p, buf.as_mut_ptr(), n - 1);
                self.check(
                    names[4],
                    format!("(size {} < {n})", n - 1),
                    st,
                    Exp::BadArg("size ="),
                );
            }
            3 => {
                let st = self.raw_serialize(h, p, null_mut(), n);
                self.check(
                    names[4],
                    "(bytes = NULL)".into(),
                    st,
                    Exp::BadArg("must not be NULL"),
                );
            }
            _ => {
                let extra = if case == 4 { 16 } else { 0 };
                let mut buf = vec![0xa5u8; n + extra];
                let st = self.raw_serialize(h, p, buf.as_mut_ptr(), n + extra);
                self.check(names[4], format!("(size {})", n + extra), st, Exp::Ok);
                buf.truncate(n);
                if self.bytes.len() >= 6 {
                    let drop_at = self.rng.below(self.bytes.len());
                    self.bytes.remove(drop_at);
                }
                self.bytes.push((buf, snap));
            }
        }
    }

    fn act_deserialize(&mut self) {
        let h = self.handle();
        let names = self.state_fn_names();
        let gate = self.gate(ALIVE);
        let case = self.rng.below(9);
        let have = !self.bytes.is_empty();
        let (buf, exp_ok, snap, desc): (Vec<u8>, Option<bool>, Option<Shadow>, String) = match case
        {
            0..=3 if have => {
                let k = self.rng.below(self.bytes.len());
                let (b, s) = self.bytes[k].clone();
                (b, Some(true), Some(s), format!("(valid bytes {k})"))
            }
            4 if have => {
                // truncated
                let (b, _) = self.bytes[self.rng.below(self.bytes.len())].clone();
                let cut = self.rng.below(b.len());
                (
                    b[..cut].to_vec(),
                    Some(false),
                    None,
                    format!("(truncated to {cut})"),
                )
            }
            5 if have => {
                // one byte flipped: may or may not be detected; never set
                let (mut b, _) = self.bytes[self.rng.below(self.bytes.len())].clone();
                let at = self.rng.below(b.len());
                b[at] ^= 1 << self.rng.below(8);
                (b, None, None, format!("(byte {at} flipped)"))
            }
            6 => {
                let n = self.rng.range(0, 300);
                let mut b: Vec<u8> = (0..n).map(|_| self.rng.next() as u8).collect();
                if b.len() >= 4 {
                    // the format tag is not 1
                    b[0] |= 0x80;
                }
                (b, Some(false), None, format!("(random {n} bytes)"))
            }
            7 => (vec![], Some(false), None, "(empty)".into()),
            _ => (vec![0u8; 64], Some(false), None, "(64 zero bytes)".into()),
        };
        if case == 8 && self.rng.chance(0.5) {
            // null bytes / null state
            let mut p: H = null_mut();
            let st = self.raw_deserialize(h, null(), 10, &mut p);
            self.check(
                names[5],
                "(bytes = NULL)".into(),
                st,
                gate.unwrap_or(Exp::BadArg("must not be NULL")),
            );
            let st = self.raw_deserialize(h, buf.as_ptr(), buf.len(), null_mut());
            self.check(
                names[5],
                "(state = NULL)".into(),
                st,
                gate.unwrap_or(Exp::BadArg("must not be NULL")),
            );
            return;
        }
        let mut p: H = null_mut();
        let exp = gate.unwrap_or(match exp_ok {
            Some(true) => Exp::Ok,
            Some(false) => Exp::BadArg(""),
            None => Exp::Any,
        });
        let st = self.raw_deserialize(h, buf.as_ptr(), buf.len(), &mut p);
        self.check(names[5], desc, st, exp);
        if st != 0 && !p.is_null() {
            self.fail("deserialize failed but returned a state");
        }
        if st == 0 && gate.is_none() {
            if p.is_null() {
                self.fail("deserialize returned OK but no state");
            }
            match snap {
                Some(s) => self.inst.as_mut().unwrap().states.push((p, s)),
                None => {
                    // accepted corrupted bytes: free it, never set it
                    let mut q = p;
                    let st = self.raw_free_state(h, &mut q);
                    self.check(names[2], "(accepted corrupt state)".into(), st, Exp::Ok);
                }
            }
        }
    }

    // ------------------------------------------------------------ misc

    fn act_status(&mut self) {
        let h = self.handle();
        if self.v == 3 {
            self.act_unsupported();
            return;
        }
        let gate = self.gate(M_STATUS);
        let kind = *self.rng.pick(&[0, 1, 2, 3, 99, -1]);
        let null_val = self.rng.chance(0.15);
        let t = self.inst.as_ref().map_or(0.0, |i| i.sh.time);
        // the status kind each getter answers; any other kind is discarded
        let exp_for = |answered: c_int| {
            gate.unwrap_or(if kind != answered {
                Exp::Discard
            } else if null_val {
                Exp::BadArg("must not be NULL")
            } else {
                Exp::Ok
            })
        };
        match self.rng.below(5) {
            0 => {
                let mut v: c_int = -7;
                let p = if null_val {
                    null_mut()
                } else {
                    &mut v as *mut c_int
                };
                // SAFETY: handle ours/null; p null or valid.
                let st = unsafe { (self.f2().fmi2GetStatus)(h, kind, p) };
                let exp = exp_for(0);
                self.check("fmi2GetStatus", format!("(kind {kind})"), st, exp);
                if exp == Exp::Ok && v != 0 {
                    self.fail(&format!(
                        "fmi2GetStatus(fmi2DoStepStatus) = {v}, expected fmi2OK"
                    ));
                }
            }
            1 => {
                let mut v = f64::NAN;
                let p = if null_val {
                    null_mut()
                } else {
                    &mut v as *mut f64
                };
                // SAFETY: as above.
                let st = unsafe { (self.f2().fmi2GetRealStatus)(h, kind, p) };
                let exp = exp_for(2);
                self.check("fmi2GetRealStatus", format!("(kind {kind})"), st, exp);
                if exp == Exp::Ok && v != t {
                    self.fail(&format!(
                        "fmi2GetRealStatus(fmi2LastSuccessfulTime) = {v:e}, expected {t:e}"
                    ));
                }
            }
            2 => {
                let mut v: c_int = -7;
                let p = if null_val {
                    null_mut()
                } else {
                    &mut v as *mut c_int
                };
                // SAFETY: as above.
                let st = unsafe { (self.f2().fmi2GetBooleanStatus)(h, kind, p) };
                let exp = exp_for(3);
                self.check("fmi2GetBooleanStatus", format!("(kind {kind})"), st, exp);
                if exp == Exp::Ok && v != 0 {
                    self.fail(&format!(
                        "fmi2GetBooleanStatus(fmi2Terminated) = {v}, expected fmi2False"
                    ));
                }
            }
            3 => {
                let mut v: c_int = 0;
                let p = if null_val {
                    null_mut()
                } else {
                    &mut v as *mut c_int
                };
                // SAFETY: as above.
                let st = unsafe { (self.f2().fmi2GetIntegerStatus)(h, kind, p) };
                self.check(
                    "fmi2GetIntegerStatus",
                    format!("(kind {kind})"),
                    st,
                    gate.unwrap_or(Exp::Discard),
                );
            }
            _ => {
                let mut v: *const c_char = null();
                let p = if null_val {
                    null_mut()
                } else {
                    &mut v as *mut *const c_char
                };
                // SAFETY: as above.
                let st = unsafe { (self.f2().fmi2GetStringStatus)(h, kind, p) };
                self.check(
                    "fmi2GetStringStatus",
                    format!("(kind {kind})"),
                    st,
                    gate.unwrap_or(Exp::Discard),
                );
            }
        }
    }

    fn act_unsupported(&mut self) {
        let h = self.handle();
        let no_inst = self.inst.is_none();
        let nvr_one = self.rng.chance(0.7);
        let vr = [1u32];
        if self.v == 2 {
            match self.rng.below(3) {
                0 => {
                    let (mut a, b) = ([0.0f64; 1], [1.0f64; 1]);
                    // SAFETY: arrays of 1 element.
                    let st = unsafe {
                        (self.f2().fmi2GetDirectionalDerivative)(
                            h,
                            vr.as_ptr(),
                            1,
                            vr.as_ptr(),
                            1,
                            b.as_ptr(),
                            a.as_mut_ptr(),
                        )
                    };
                    self.check(
                        "fmi2GetDirectionalDerivative",
                        String::new(),
                        st,
                        if no_inst {
                            Exp::NoInstance
                        } else {
                            Exp::Other("not supported")
                        },
                    );
                }
                1 => {
                    // SAFETY: handle ours/null.
                    let st = unsafe { (self.f2().fmi2CancelStep)(h) };
                    self.check(
                        "fmi2CancelStep",
                        String::new(),
                        st,
                        if no_inst {
                            Exp::NoInstance
                        } else {
                            Exp::Other("no asynchronous step")
                        },
                    );
                }
                _ => {
                    let mut s: [*const c_char; 1] = [null()];
                    let n = nvr_one as usize;
                    // SAFETY: arrays of n elements.
                    let st =
                        unsafe { (self.f2().fmi2GetString)(h, vr.as_ptr(), n, s.as_mut_ptr()) };
                    let exp = self.gate(M_GET).unwrap_or(if n == 1 {
                        Exp::BadArg("no variable of type")
                    } else {
                        Exp::Ok
                    });
                    self.check("fmi2GetString", format!("(nvr {n})"), st, exp);
                }
            }
        } else {
            match self.rng.below(3) {
                0 => {
                    // SAFETY: handle ours/null.
                    let st = unsafe { (self.f3().fmi3EnterEventMode)(h) };
                    self.check(
                        "fmi3EnterEventMode",
                        String::new(),
                        st,
                        if no_inst {
                            Exp::NoInstance
                        } else {
                            Exp::Other("not supported")
                        },
                    );
                }
                1 => {
                    let mut n = 0usize;
                    // SAFETY: as above.
                    let st =
                        unsafe { (self.f3().fmi3GetNumberOfVariableDependencies)(h, 1, &mut n) };
                    self.check(
                        "fmi3GetNumberOfVariableDependencies",
                        String::new(),
                        st,
                        if no_inst {
                            Exp::NoInstance
                        } else {
                            Exp::Other("not supported")
                        },
                    );
                }
                _ => {
                    let mut x = [0f32; 1];
                    let n = nvr_one as usize;
                    // SAFETY: arrays of n elements.
                    let st =
                        unsafe { (self.f3().fmi3GetFloat32)(h, vr.as_ptr(), n, x.as_mut_ptr(), n) };
                    let exp = self.gate(M_GET).unwrap_or(if n == 1 {
                        Exp::BadArg("no variable of type")
                    } else {
                        Exp::Ok
                    });
                    self.check("fmi3GetFloat32", format!("(nvr {n})"), st, exp);
                }
            }
        }
    }

    fn act_debug_logging(&mut self) {
        let h = self.handle();
        let gate = self.gate(ALIVE);
        let on = self.rng.chance(0.5);
        let cats = self.md.categories.clone();
        let (names, null_arr, exp): (Vec<CString>, bool, Exp) = match self.rng.below(5) {
            0 => (vec![], false, Exp::Ok),
            1 if !cats.is_empty() => (
                cstr_vec(&[cats[self.rng.below(cats.len())].as_str()]),
                false,
                Exp::Ok,
            ),
            2 => (
                cstr_vec(&["noSuchCategory"]),
                false,
                Exp::BadArg("unknown log category"),
            ),
            3 => (
                vec![CString::new("x").unwrap()],
                true,
                Exp::BadArg("must not be NULL"),
            ),
            _ => (
                cstr_vec(&cats.iter().map(|s| s.as_str()).collect::<Vec<_>>()),
                false,
                Exp::Ok,
            ),
        };
        let ptrs: Vec<*const c_char> = names.iter().map(|c| c.as_ptr()).collect();
        let p = if null_arr { null() } else { ptrs.as_ptr() };
        let exp = gate.unwrap_or(exp);
        let fname = if self.v == 2 {
            "fmi2SetDebugLogging"
        } else {
            "fmi3SetDebugLogging"
        };
        // SAFETY: handle ours/null; categories array of n C strings or null.
        let st = unsafe {
            if self.v == 2 {
                (self.f2().fmi2SetDebugLogging)(h, on as c_int, ptrs.len(), p)
            } else {
                (self.f3().fmi3SetDebugLogging)(h, on, ptrs.len(), p)
            }
        };
        self.check(
            fname,
            format!("({on}, {names:?}, null {null_arr})"),
            st,
            exp,
        );
    }

    /// Calls on a null or a foreign (zeroed memory) handle.
    fn act_bad_handle(&mut self) {
        let h = if self.rng.chance(0.5) {
            null_mut()
        } else {
            self.junk_ptr()
        };
        let recs_before = self
            .inst
            .as_ref()
            .map(|i| i.sink.records().len())
            .unwrap_or(0);
        let vr = [1u32];
        let mut x = [0.0f64; 4];
        // SAFETY: a null or foreign handle must be refused without a crash.
        let (fname, st) = unsafe {
            match (self.v, self.rng.below(5)) {
                (2, 0) => ("fmi2DoStep", (self.f2().fmi2DoStep)(h, 0.0, 1e-7, 1)),
                (2, 1) => (
                    "fmi2GetReal",
                    (self.f2().fmi2GetReal)(h, vr.as_ptr(), 1, x.as_mut_ptr()),
                ),
                (2, 2) => (
                    "fmi2EnterInitializationMode",
                    (self.f2().fmi2EnterInitializationMode)(h),
                ),
                (2, 3) => ("fmi2Reset", (self.f2().fmi2Reset)(h)),
                (2, _) => (
                    "fmi2SetReal",
                    (self.f2().fmi2SetReal)(h, vr.as_ptr(), 1, x.as_ptr()),
                ),
                (_, 0) => {
                    let (mut a, mut b, mut c, mut d) = (false, false, false, 0.0);
                    (
                        "fmi3DoStep",
                        (self.f3().fmi3DoStep)(h, 0.0, 1e-7, true, &mut a, &mut b, &mut c, &mut d),
                    )
                }
                (_, 1) => (
                    "fmi3GetFloat64",
                    (self.f3().fmi3GetFloat64)(h, vr.as_ptr(), 1, x.as_mut_ptr(), 1),
                ),
                (_, 2) => (
                    "fmi3EnterInitializationMode",
                    (self.f3().fmi3EnterInitializationMode)(h, false, 0.0, 0.0, false, 0.0),
                ),
                (_, 3) => ("fmi3Reset", (self.f3().fmi3Reset)(h)),
                _ => (
                    "fmi3SetFloat64",
                    (self.f3().fmi3SetFloat64)(h, vr.as_ptr(), 1, x.as_ptr(), 1),
                ),
            }
        };
        PROGRESS.fetch_add(1, Ordering::Relaxed);
        self.stats.calls += 1;
        self.trace
            .push(format!("{fname}(bad handle {h:?}) -> {st}"));
        if st != 3 {
            self.fail(&format!(
                "{fname} on a null/foreign handle returned {st}, expected Error"
            ));
        }
        let recs_after = self
            .inst
            .as_ref()
            .map(|i| i.sink.records().len())
            .unwrap_or(0);
        if recs_after != recs_before {
            self.fail("a call on a foreign handle logged into our instance");
        }
        self.stats.null_handle_errors += 1;
        // freeing a foreign handle must be ignored
        // SAFETY: as above.
        unsafe {
            if self.v == 2 {
                (self.f2().fmi2FreeInstance)(h)
            } else {
                (self.f3().fmi3FreeInstance)(h)
            }
        }
    }

    // ------------------------------------------------------------ driver

    fn random_call(&mut self) {
        if self.inst.is_none() && self.rng.chance(0.5) {
            self.instantiate_slot();
        }
        // half of the calls: the natural next call of the current state, so
        // that sequences get deep (stepping, states of stepped instances)
        if self.rng.chance(0.5) {
            match self.mode() {
                Some(Mode::Instantiated) => match self.rng.below(3) {
                    0 if self.v == 2 => return self.act_enter_init2(),
                    _ => return self.act_setup_or_enter(),
                },
                Some(Mode::Init) => match self.rng.below(4) {
                    0 => return self.act_get(Ty::Real),
                    1 => return self.act_set(Ty::Real),
                    _ => return self.act_exit_init(),
                },
                Some(Mode::Step) => match self.rng.below(10) {
                    0 => return self.act_get(Ty::Real),
                    1 => return self.act_set(Ty::Real),
                    2 => return self.act_get_state(),
                    3 => return self.act_serialize(),
                    4 => return self.act_deserialize(),
                    5 => return self.act_set_state(),
                    _ => return self.act_do_step_valid(),
                },
                _ => {}
            }
        }
        // weights: the life cycle calls are frequent so that every state is reached
        let k = self.rng.below(100);
        match k {
            0..=3 => self.act_instantiate(),
            4..=5 => self.free_slot(),
            6..=13 => self.act_setup_or_enter(),
            14..=19 => {
                if self.v == 2 {
                    self.act_enter_init2()
                } else {
                    self.act_setup_or_enter()
                }
            }
            20..=27 => self.act_exit_init(),
            28..=39 => self.act_do_step(),
            40..=42 => self.act_terminate(),
            43..=45 => self.act_reset(),
            46..=50 => self.act_get(Ty::Real),
            51..=53 => self.act_get(Ty::Int),
            54..=55 => self.act_get(Ty::Bool),
            56..=60 => self.act_set(Ty::Real),
            61..=62 => self.act_set(Ty::Int),
            63..=64 => self.act_set(Ty::Bool),
            65..=67 => self.act_poison(),
            68..=72 => self.act_get_state(),
            73..=77 => self.act_set_state(),
            78..=79 => self.act_free_state(),
            80..=83 => self.act_serialize(),
            84..=87 => self.act_deserialize(),
            88..=91 => self.act_status(),
            92..=93 => self.act_unsupported(),
            94..=96 => self.act_debug_logging(),
            _ => self.act_bad_handle(),
        }
    }

    fn run_sequence(&mut self) {
        CURRENT_SEED.store(self.seed, Ordering::Relaxed);
        self.stats.sequences += 1;
        self.instantiate_slot();
        let n = self.rng.range(5, 40);
        for _ in 0..n {
            self.random_call();
        }
        // the instance can always be freed, whatever happened
        self.free_slot();
    }
}

fn n_sequences() -> u64 {
    std::env::var("HAIL_SEQ_COUNT")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1000)
}

fn base_seed() -> u64 {
    std::env::var("HAIL_SEQ_SEED")
        .ok()
        .and_then(|s| u64::from_str_radix(s.trim_start_matches("0x"), 16).ok())
        .unwrap_or(0x4a11_5eed)
}

fn run_version(v: u8) {
    start_watchdog();
    let fmus = load_available();
    assert!(!fmus.is_empty(), "no FMU library exports the FMI functions");
    for fmu in &fmus {
        let t0 = Instant::now();
        let mut total = Stats::default();
        // a single sequence seed reproduces one failing sequence
        let single = std::env::var("HAIL_SEQ_SEED").is_ok()
            && std::env::var("HAIL_SEQ_COUNT").as_deref() == Ok("1");
        for k in 0..n_sequences() {
            let seed = if single {
                base_seed()
            } else {
                base_seed()
                    ^ ((v as u64) << 56)
                    ^ (fmu.name.len() as u64) << 48
                    ^ k.wrapping_mul(0x9e37_79b9)
            };
            let mut h = Harness::new(fmu, v, seed);
            h.run_sequence();
            total.add(&h.stats);
        }
        eprintln!(
            "{} FMI {v}: {} sequences, {} calls in {:.1} s; asserted: {} OK, {} Discard, {} Error \
             ({} illegal-state, {} bad-argument, {} model, {} null/foreign-handle, {} unsupported, \
             {} refused instantiations), {} ambiguous; {} frees ({} after an error, {} in the Error state), \
             Error state entered {} times",
            fmu.name,
            total.sequences,
            total.calls,
            t0.elapsed().as_secs_f64(),
            total.ok_asserted,
            total.discard_asserted,
            total.errors_asserted(),
            total.illegal_state_errors,
            total.bad_argument_errors,
            total.model_errors,
            total.null_handle_errors,
            total.other_errors,
            total.instantiate_refused,
            total.ambiguous,
            total.frees,
            total.frees_after_error,
            total.frees_in_error_state,
            total.error_state_entered,
        );
        let per_fn: Vec<String> = total
            .per_fn
            .iter()
            .map(|(k, v)| format!("{k} {}/{}/{}/{}", v[0], v[1], v[2], v[3]))
            .collect();
        eprintln!(
            "  per function (OK/Warning/Discard/Error): {}",
            per_fn.join(", ")
        );
        if n_sequences() >= 100 {
            assert!(
                total.illegal_state_errors > 0
                    && total.bad_argument_errors > 0
                    && total.ok_asserted > 0
            );
            assert!(
                total.error_state_entered > 0,
                "the Error state was never reached"
            );
            assert!(
                total.frees_in_error_state > 0,
                "never freed in the Error state"
            );
        }
    }
}

#[test]
fn fmi2_random_call_sequences() {
    run_version(2);
}

#[test]
fn fmi3_random_call_sequences() {
    run_version(3);
}

/// Both FMU libraries export the FMI 2 and FMI 3 functions (so that the
/// sequence tests cover both).
#[test]
fn all_fmus_export_fmi() {
    let mut missing = vec![];
    for (name, cheap, poison) in fmu_defs() {
        if load_fmu(name, cheap, poison)
            .expect("library loads")
            .is_none()
        {
            missing.push(lib_path(name).display().to_string());
        }
    }
    assert!(
        missing.is_empty(),
        "no FMI functions exported by {missing:?}"
    );
}

/// A handle or FMU state of one FMU passed to the other FMU is refused.
#[test]
fn foreign_fmu_handles_and_states_are_refused() {
    let fmus = load_available();
    if fmus.len() < 2 {
        eprintln!("NOTE: needs both FMUs");
        return;
    }
    for v in [2u8, 3] {
        let mut a = Harness::new(&fmus[0], v, 1);
        let b = Harness::new(&fmus[1], v, 2);
        a.instantiate_slot();
        let c = a.handle();
        let mut s: H = null_mut();
        assert_eq!(a.raw_get_state(c, &mut s), 0);
        // the other FMU's functions with this FMU's instance and state
        assert_eq!(b.raw_get_state(c, &mut s), 3, "foreign instance accepted");
        assert_eq!(b.raw_set_state(c, s), 3, "foreign instance accepted");
        assert_eq!(
            b.raw_size(c, s, &mut 0usize),
            3,
            "foreign instance accepted"
        );
        let mut s2 = s;
        assert_eq!(b.raw_free_state(c, &mut s2), 3, "foreign instance accepted");
        // SAFETY: a foreign instance must be ignored by freeInstance.
        unsafe {
            if v == 2 {
                (b.f2().fmi2FreeInstance)(c)
            } else {
                (b.f3().fmi3FreeInstance)(c)
            }
        }
        // the instance is still alive and usable
        assert_eq!(a.raw_set_state(c, s), 0);
        let mut s3 = s;
        assert_eq!(a.raw_free_state(c, &mut s3), 0);
        a.free_slot();
    }
}

/// Initialise (start time `t0`) and do one step from `t` of `h`: the
/// status and the log. Both FMUs, both versions.
fn init_and_step(t0: f64, t: f64, h: f64) -> Vec<String> {
    let fmus = load_available();
    let mut failures = vec![];
    for fmu in &fmus {
        for v in [2u8, 3] {
            let mut hs = Harness::new(fmu, v, 3);
            hs.instantiate_slot();
            let c = hs.handle();
            // SAFETY: our live instance.
            let st = unsafe {
                if v == 2 {
                    assert_eq!((hs.f2().fmi2SetupExperiment)(c, 0, 0.0, t0, 0, 0.0), 0);
                    assert_eq!((hs.f2().fmi2EnterInitializationMode)(c), 0);
                    assert_eq!((hs.f2().fmi2ExitInitializationMode)(c), 0);
                    (hs.f2().fmi2DoStep)(c, t, h, 1)
                } else {
                    assert_eq!(
                        (hs.f3().fmi3EnterInitializationMode)(c, false, 0.0, t0, false, 0.0),
                        0
                    );
                    assert_eq!((hs.f3().fmi3ExitInitializationMode)(c), 0);
                    let (mut a, mut b, mut e, mut l) = (false, false, false, 0.0);
                    (hs.f3().fmi3DoStep)(c, t, h, true, &mut a, &mut b, &mut e, &mut l)
                }
            };
            let log = hs.inst.as_ref().unwrap().sink.take();
            hs.free_slot();
            if st != 0 {
                let msgs: Vec<_> = log.iter().map(|r| r.message.clone()).collect();
                failures.push(format!("{} FMI {v}: status {st}: {msgs:?}", fmu.name));
            }
        }
    }
    failures
}

/// FMI 2.0 section 4.2.2 / FMI 3.0 section 4.2.1: stepping from a
/// startTime other than 0 must work (the models' clocks must start at
/// startTime). Found by this test and fixed: the models compared the
/// communication point with their own clock, which starts at 0; they now
/// advance by the step and leave the communication-point check to the glue.
#[test]
fn nonzero_start_time() {
    let f = init_and_step(0.5, 0.5, 1e-7);
    assert!(
        f.is_empty(),
        "doStep from startTime = 0.5 failed:\n{}",
        f.join("\n")
    );
}

/// fmi-export accepts a communication point within 1e-9 * max(1, |t|) of
/// the FMU's time (fmi-export/src/lib.rs); the models must accept every
/// point the glue accepts. Found by this test and fixed: the sensor checked
/// |t - bar time| <= 1e-3 h itself, so a point 5e-10 s off (accepted by the
/// glue) was a model error that poisoned the instance.
#[test]
fn communication_point_within_glue_tolerance() {
    let f = init_and_step(0.0, 5e-10, 1e-7);
    assert!(
        f.is_empty(),
        "doStep from t = 5e-10 (FMU at 0, glue tolerance 1e-9) failed:\n{}",
        f.join("\n")
    );
}
