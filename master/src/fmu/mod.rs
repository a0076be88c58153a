//! The FMU importer: open an `.fmu` archive, read its model description,
//! load its shared library, and drive instances through the FMI C API.
//!
//! ```text
//! Fmu::open(path) ── unzip to a private temp dir (removed on drop)
//!                 ── parse modelDescription.xml           (md::ModelDescription)
//!                 ── dlopen binaries/<platform>/<id>.so   (libloading)
//!                 ── resolve every fmi2*/fmi3* symbol the master calls
//! Fmu::instantiate(name) ── Instance::V2(Fmu2Instance) | Instance::V3(Fmu3Instance)
//! ```
//!
//! Every non-OK status becomes [`Error::FmiCall`] naming the call, the
//! instance and the messages the FMU logged (collected by an
//! [`fmi_export::host::LogSink`], one per instance). Status values are read
//! as plain C `int`s, so an FMU returning garbage cannot cause undefined
//! behaviour here.

mod core;
pub mod md;
mod v2;
mod v3;

use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

pub use md::{FmiVersion, ModelDescription, ModelVariable};
pub use v2::Fmu2Instance;
pub use v3::Fmu3Instance;

use crate::error::{Error, Result};

/// Platform folder of FMI 2 binaries on this machine.
pub const FMI2_PLATFORM: &str = "linux64";
/// Platform folder of FMI 3 binaries on this machine.
pub const FMI3_PLATFORM: &str = "x86_64-linux";
/// Shared-library suffix.
pub const LIB_SUFFIX: &str = ".so";

/// A private directory, removed with its contents on drop.
#[derive(Debug)]
pub struct TempDir(PathBuf);

impl TempDir {
    /// Create `std::env::temp_dir()/hail-<tag>-<pid>-<n>`.
    pub fn new(tag: &str) -> std::io::Result<Self> {
        static N: AtomicU64 = AtomicU64::new(0);
        let tag: String = tag
            .chars()
            .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
            .collect();
        loop {
            let n = N.fetch_add(1, Ordering::Relaxed);
            let p = std::env::temp_dir().join(format!("hail-{tag}-{}-{n}", std::process::id()));
            match std::fs::create_dir(&p) {
                Ok(()) => return Ok(TempDir(p)),
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
                Err(e) => return Err(e),
            }
        }
    }
    pub fn path(&self) -> &Path {
        &self.0
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The loaded library with its symbols, for one FMI version.
pub(crate) enum Api {
    V2(Arc<v2::Api2>),
    V3(Arc<v3::Api3>),
}

/// An opened FMU: the unpacked archive, its model description and its
/// loaded shared library. Instances keep the library alive.
pub struct Fmu {
    path: PathBuf,
    md: ModelDescription,
    api: Api,
    // Dropped last: the library is unloaded (api) before the files go.
    dir: TempDir,
}

impl std::fmt::Debug for Fmu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Fmu")
            .field("path", &self.path)
            .field("model", &self.md.model_name)
            .field("fmi", &self.md.fmi_version)
            .finish()
    }
}

/// Extract a zip archive into `dest`, refusing entries that escape it.
pub fn unzip(path: &Path, dest: &Path) -> Result<()> {
    let file =
        std::fs::File::open(path).map_err(|e| Error::fmu(path, format!("cannot open: {e}")))?;
    let mut zip = zip::ZipArchive::new(file)
        .map_err(|e| Error::fmu(path, format!("not a valid FMU (zip) archive: {e}")))?;
    let mut extracted: u64 = 0;
    for i in 0..zip.len() {
        let mut entry = zip
            .by_index(i)
            .map_err(|e| Error::fmu(path, format!("corrupt zip entry #{i}: {e}")))?;
        let Some(rel) = entry.enclosed_name() else {
            return Err(Error::fmu(
                path,
                format!("zip entry \"{}\" points outside the archive", entry.name()),
            ));
        };
        let out = dest.join(rel);
        if entry.is_dir() {
            std::fs::create_dir_all(&out).map_err(|e| Error::io(&out, e))?;
            continue;
        }
        if let Some(parent) = out.parent() {
            std::fs::create_dir_all(parent).map_err(|e| Error::io(parent, e))?;
        }
        // Never trust the sizes the archive declares (fuzz/findings: a
        // 154-byte zip64 file declaring 2^62 bytes aborted the process):
        // stream the entry to disk, counting what was really extracted.
        let name = entry.name().to_string();
        let mut file = std::fs::File::create(&out).map_err(|e| Error::io(&out, e))?;
        let room = MAX_EXTRACTED_BYTES - extracted;
        let n = std::io::copy(&mut (&mut entry).take(room + 1), &mut file)
            .map_err(|e| Error::fmu(path, format!("corrupt zip entry \"{name}\": {e}")))?;
        extracted += n;
        if extracted > MAX_EXTRACTED_BYTES {
            return Err(Error::fmu(
                path,
                format!(
                    "the archive unpacks to more than {} MiB (at entry \"{name}\"): not an FMU of this tool",
                    MAX_EXTRACTED_BYTES >> 20
                ),
            ));
        }
    }
    Ok(())
}

/// Largest total size an FMU may unpack to (bytes): far above our FMUs
/// (a few MiB), far below what could exhaust memory or disk.
pub const MAX_EXTRACTED_BYTES: u64 = 1 << 30;

impl Fmu {
    /// Open an FMU: unzip, parse, load the binary and resolve its symbols.
    /// Every problem (missing file, bad zip, bad XML, wrong FMI version,
    /// missing binary or symbol) is reported here, before any instance exists.
    pub fn open(path: impl AsRef<Path>) -> Result<Fmu> {
        let path = path.as_ref().to_path_buf();
        if !path.is_file() {
            return Err(Error::fmu(&path, "file not found"));
        }
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let dir = TempDir::new(&stem).map_err(|e| Error::io(std::env::temp_dir(), e))?;
        unzip(&path, dir.path())?;
        let md_path = dir.path().join("modelDescription.xml");
        let xml = std::fs::read_to_string(&md_path)
            .map_err(|e| Error::fmu(&path, format!("cannot read modelDescription.xml: {e}")))?;
        let md = ModelDescription::parse(&xml).map_err(|m| Error::fmu(&path, m))?;
        let platform = match md.fmi_version {
            FmiVersion::V2 => FMI2_PLATFORM,
            FmiVersion::V3 => FMI3_PLATFORM,
        };
        let rel = format!("binaries/{platform}/{}{LIB_SUFFIX}", md.model_identifier);
        let lib_path = dir.path().join(&rel);
        if !lib_path.is_file() {
            let present = list_binaries(dir.path());
            return Err(Error::fmu(
                &path,
                format!(
                    "missing binary {rel} for FMI {} (binaries in the archive: {})",
                    md.fmi_version,
                    if present.is_empty() {
                        "none".to_string()
                    } else {
                        present.join(", ")
                    }
                ),
            ));
        }
        // SAFETY: loading a shared library runs its initialisers; an FMU's
        // binary is trusted code by the nature of co-simulation.
        let lib = unsafe { libloading::Library::new(&lib_path) }
            .map_err(|e| Error::fmu(&path, format!("cannot load {rel}: {e}")))?;
        let api = match md.fmi_version {
            FmiVersion::V2 => Api::V2(Arc::new(
                v2::Api2::load(lib).map_err(|m| Error::fmu(&path, m))?,
            )),
            FmiVersion::V3 => Api::V3(Arc::new(
                v3::Api3::load(lib).map_err(|m| Error::fmu(&path, m))?,
            )),
        };
        Ok(Fmu { path, md, api, dir })
    }

    /// The model description.
    pub fn model_description(&self) -> &ModelDescription {
        &self.md
    }

    /// Path of the `.fmu` file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The unpacked `resources/` directory (may not exist).
    pub fn resources_dir(&self) -> PathBuf {
        self.dir.path().join("resources")
    }

    /// Create a co-simulation instance called `name`.
    pub fn instantiate(&self, name: &str) -> Result<Instance> {
        let resources = self.resources_dir();
        Ok(match &self.api {
            Api::V2(api) => {
                Instance::V2(Fmu2Instance::new(api.clone(), &self.md, name, &resources)?)
            }
            Api::V3(api) => {
                Instance::V3(Fmu3Instance::new(api.clone(), &self.md, name, &resources)?)
            }
        })
    }
}

fn list_binaries(root: &Path) -> Vec<String> {
    let mut out = Vec::new();
    if let Ok(rd) = std::fs::read_dir(root.join("binaries")) {
        for plat in rd.flatten() {
            if let Ok(files) = std::fs::read_dir(plat.path()) {
                for f in files.flatten() {
                    out.push(format!(
                        "binaries/{}/{}",
                        plat.file_name().to_string_lossy(),
                        f.file_name().to_string_lossy()
                    ));
                }
            }
        }
    }
    out.sort();
    out
}

/// `file://` URI of a directory (FMI 2 `fmuResourceLocation`), with
/// percent-encoding of characters outside the unreserved set.
pub fn file_uri(dir: &Path) -> String {
    let s = dir.to_string_lossy();
    let mut out = String::from("file://");
    for b in s.bytes() {
        if b.is_ascii_alphanumeric() || b"/-._~".contains(&b) {
            out.push(b as char);
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    if !out.ends_with('/') {
        out.push('/');
    }
    out
}

/// A saved FMU state (FMI `getFMUstate`), freed with its instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StateHandle(pub(crate) usize);

/// An FMU instance of either FMI version, with the same logical API.
pub enum Instance {
    V2(Fmu2Instance),
    V3(Fmu3Instance),
}

macro_rules! both {
    ($self:ident, $i:ident => $e:expr) => {
        match $self {
            Instance::V2($i) => $e,
            Instance::V3($i) => $e,
        }
    };
}

impl Instance {
    pub fn name(&self) -> &str {
        both!(self, i => i.name())
    }
    /// `setupExperiment` + `enterInitializationMode` (FMI 3: one call).
    pub fn enter_initialization_mode(&mut self, start: f64, stop: Option<f64>) -> Result<()> {
        both!(self, i => i.enter_initialization_mode(start, stop))
    }
    pub fn exit_initialization_mode(&mut self) -> Result<()> {
        both!(self, i => i.exit_initialization_mode())
    }
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<()> {
        both!(self, i => i.do_step(t, h))
    }
    pub fn terminate(&mut self) -> Result<()> {
        both!(self, i => i.terminate())
    }
    pub fn get_real(&mut self, v: &ModelVariable, out: &mut [f64]) -> Result<()> {
        both!(self, i => i.get_real(v, out))
    }
    pub fn set_real(&mut self, v: &ModelVariable, vals: &[f64]) -> Result<()> {
        both!(self, i => i.set_real(v, vals))
    }
    pub fn get_int(&mut self, v: &ModelVariable, out: &mut [i32]) -> Result<()> {
        both!(self, i => i.get_int(v, out))
    }
    pub fn set_int(&mut self, v: &ModelVariable, vals: &[i32]) -> Result<()> {
        both!(self, i => i.set_int(v, vals))
    }
    pub fn get_bool(&mut self, v: &ModelVariable, out: &mut [bool]) -> Result<()> {
        both!(self, i => i.get_bool(v, out))
    }
    pub fn set_bool(&mut self, v: &ModelVariable, vals: &[bool]) -> Result<()> {
        both!(self, i => i.set_bool(v, vals))
    }
    pub fn get_state(&mut self) -> Result<StateHandle> {
        both!(self, i => i.get_state())
    }
    pub fn set_state(&mut self, s: StateHandle) -> Result<()> {
        both!(self, i => i.set_state(s))
    }
    pub fn free_state(&mut self, s: StateHandle) -> Result<()> {
        both!(self, i => i.free_state(s))
    }
    pub fn serialize_state(&mut self, s: StateHandle) -> Result<Vec<u8>> {
        both!(self, i => i.serialize_state(s))
    }
    pub fn deserialize_state(&mut self, bytes: &[u8]) -> Result<StateHandle> {
        both!(self, i => i.deserialize_state(bytes))
    }
    /// Log messages collected since the last call.
    pub fn take_log(&self) -> Vec<String> {
        both!(self, i => i.take_log())
    }
}

/// Check a value slice against a variable's length.
pub(crate) fn check_len(inst: &str, v: &ModelVariable, n: usize) -> Result<()> {
    if v.len != n {
        return Err(Error::FmiCall {
            instance: inst.to_string(),
            call: format!("access to \"{}\"", v.name),
            status: format!(
                "length mismatch: variable has {} elements, {} given",
                v.len, n
            ),
            log: Vec::new(),
            before_stepping: true,
        });
    }
    Ok(())
}

/// Name of an FMI status value.
pub(crate) fn status_name(s: i32) -> String {
    fmi_export::host::LogStatus::from_raw(s).to_string()
}

/// Load one symbol as a raw function pointer.
pub(crate) fn sym<T: Copy>(lib: &libloading::Library, name: &str) -> Result<T, String> {
    // SAFETY: the caller names the C signature `T` of the FMI function `name`
    // as the FMI standard's header declares it.
    unsafe {
        lib.get::<T>(name.as_bytes())
            .map(|s| *s)
            .map_err(|_| format!("missing symbol {name} in the FMU binary"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    /// The fuzzing findings (fuzz/findings/): archives whose headers declare
    /// absurd sizes (2^62 bytes, u64::MAX, 4 GiB) are clean errors, not an
    /// abort or a panic.
    #[test]
    fn archives_declaring_absurd_sizes_are_clean_errors() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../fuzz/findings");
        for name in ["zip64_2p62.fmu", "zip64_max.fmu", "cd_4g.fmu"] {
            let Err(e) = Fmu::open(dir.join(name)) else {
                panic!("{name} opened as an FMU");
            };
            let e = e.to_string();
            assert!(e.contains(name), "{name}: {e}");
        }
    }

    fn write_zip(path: &Path, files: &[(&str, &[u8])]) {
        let f = std::fs::File::create(path).unwrap();
        let mut z = zip::ZipWriter::new(f);
        for (name, data) in files {
            z.start_file(*name, zip::write::SimpleFileOptions::default())
                .unwrap();
            z.write_all(data).unwrap();
        }
        z.finish().unwrap();
    }

    const MD2: &str = r#"<fmiModelDescription fmiVersion="2.0" modelName="m" guid="g">
<CoSimulation modelIdentifier="m"/><ModelVariables/></fmiModelDescription>"#;

    fn err(path: &Path) -> String {
        Fmu::open(path).unwrap_err().to_string()
    }

    #[test]
    fn open_errors_are_clear() {
        let dir = TempDir::new("test-open").unwrap();
        let p = dir.path().join("missing.fmu");
        assert!(err(&p).contains("file not found"));

        let p = dir.path().join("garbage.fmu");
        std::fs::write(&p, b"this is not a zip").unwrap();
        let e = err(&p);
        assert!(e.contains("not a valid FMU (zip) archive"), "{e}");
        assert!(e.contains("garbage.fmu"), "{e}");

        let p = dir.path().join("nomd.fmu");
        write_zip(&p, &[("foo.txt", b"x")]);
        assert!(err(&p).contains("cannot read modelDescription.xml"));

        let p = dir.path().join("badxml.fmu");
        write_zip(
            &p,
            &[("modelDescription.xml", b"<fmiModelDescription fmiVersion=")],
        );
        assert!(err(&p).contains("invalid modelDescription.xml"));

        let p = dir.path().join("nobin.fmu");
        write_zip(
            &p,
            &[
                ("modelDescription.xml", MD2.as_bytes()),
                ("binaries/win64/m.dll", b""),
            ],
        );
        let e = err(&p);
        assert!(e.contains("missing binary binaries/linux64/m.so"), "{e}");
        assert!(e.contains("binaries/win64/m.dll"), "{e}");

        let p = dir.path().join("badbin.fmu");
        write_zip(
            &p,
            &[
                ("modelDescription.xml", MD2.as_bytes()),
                ("binaries/linux64/m.so", b"not elf"),
            ],
        );
        let e = err(&p);
        assert!(e.contains("cannot load binaries/linux64/m.so"), "{e}");

        let p = dir.path().join("v1.fmu");
        write_zip(
            &p,
            &[("modelDescription.xml", MD2.replace("2.0", "1.0").as_bytes())],
        );
        assert!(err(&p).contains("unsupported fmiVersion"));

        // Truncated archive: a valid zip cut in half.
        let good = dir.path().join("good.fmu");
        write_zip(&good, &[("modelDescription.xml", MD2.as_bytes())]);
        let bytes = std::fs::read(&good).unwrap();
        let p = dir.path().join("truncated.fmu");
        std::fs::write(&p, &bytes[..bytes.len() / 2]).unwrap();
        assert!(err(&p).contains("not a valid FMU (zip) archive"));
    }

    #[test]
    fn missing_symbol_is_named() {
        // A real shared library that is not an FMU: libc has no fmi2 symbols.
        let lib = [
            "/lib/x86_64-linux-gnu/libm.so.6",
            "/usr/lib/x86_64-linux-gnu/libm.so.6",
        ]
        .iter()
        .find(|p| Path::new(p).exists());
        let Some(lib) = lib else { return };
        let dir = TempDir::new("test-sym").unwrap();
        let p = dir.path().join("nosym.fmu");
        let so = std::fs::read(lib).unwrap();
        write_zip(
            &p,
            &[
                ("modelDescription.xml", MD2.as_bytes()),
                ("binaries/linux64/m.so", &so),
            ],
        );
        let e = err(&p);
        assert!(e.contains("missing symbol fmi2"), "{e}");
    }

    #[test]
    fn file_uri_encodes() {
        assert_eq!(
            file_uri(Path::new("/tmp/a b/res")),
            "file:///tmp/a%20b/res/"
        );
    }

    #[test]
    fn temp_dir_is_removed() {
        let p = {
            let d = TempDir::new("x").unwrap();
            std::fs::write(d.path().join("f"), b"1").unwrap();
            d.path().to_path_buf()
        };
        assert!(!p.exists());
    }
}
