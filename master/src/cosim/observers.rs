//! Observers: time series to CSV and run statistics for `summary.json`.
//!
//! Files are written to `NAME.tmp` next to the target and renamed into
//! place by [`CsvObserver::finish`], so a reader never sees a half-written
//! file under the final name. The CSV itself is written by the `csv`
//! crate ([`CsvSink`]): numbers as `{:e}` (shortest round-trip, so the
//! file reads back bit for bit), `\n` line ends, fields quoted only where
//! CSV needs it.

use std::fmt::Write as _;
use std::io::Write;
use std::path::{Path, PathBuf};

use super::{Execution, Observer, VarRef};
use crate::error::{Error, Result};

/// The file under a [`CsvSink`], counting the bytes that reach it.
#[derive(Debug)]
struct Counted {
    file: std::fs::File,
    bytes: u64,
}

impl Write for Counted {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.file.write(buf)?;
        self.bytes += n as u64;
        Ok(n)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.file.flush()
    }
}

/// A numeric CSV file being written (forces.csv, energy.csv,
/// pressure_map.csv): the csv crate's buffered writer over the file,
/// counting the bytes written (a checkpoint's [`CsvMark`]). A row
/// allocates nothing once the field buffer has grown.
pub struct CsvSink {
    w: csv::Writer<Counted>,
    path: PathBuf,
    field: String,
}

impl std::fmt::Debug for CsvSink {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CsvSink").field("path", &self.path).finish()
    }
}

impl CsvSink {
    fn over(file: std::fs::File, bytes: u64, path: &Path) -> Self {
        CsvSink {
            w: csv::WriterBuilder::new()
                .terminator(csv::Terminator::Any(b'\n'))
                .from_writer(Counted { file, bytes }),
            path: path.to_path_buf(),
            field: String::new(),
        }
    }

    /// Create `path` with a header row.
    pub fn create<I, S>(path: &Path, header: I) -> Result<Self>
    where
        I: IntoIterator<Item = S>,
        S: AsRef<[u8]>,
    {
        let f = std::fs::File::create(path).map_err(|e| Error::io(path, e))?;
        let mut s = Self::over(f, 0, path);
        s.w.write_record(header).map_err(|e| s.err(e))?;
        Ok(s)
    }

    /// Continue `path` from a checkpoint's mark: cut it to `mark.bytes` and
    /// append (see [`reopen_for_append`]).
    pub(crate) fn append(path: &Path, tmp: &Path, mark: CsvMark) -> Result<Self> {
        let f = reopen_for_append(path, tmp, mark)?;
        Ok(Self::over(f, mark.bytes, tmp))
    }

    /// One row: `time` then `values`, each as `{:e}`.
    pub fn row(&mut self, time: f64, values: impl IntoIterator<Item = f64>) -> Result<()> {
        for x in std::iter::once(time).chain(values) {
            self.field.clear();
            let _ = write!(self.field, "{x:e}");
            self.w
                .write_field(self.field.as_bytes())
                .map_err(|e| Error::io(&self.path, e.into()))?;
        }
        self.w
            .write_record(None::<&[u8]>)
            .map_err(|e| Error::io(&self.path, e.into()))
    }

    /// Flush to the file; the bytes written so far.
    pub fn flush(&mut self) -> Result<u64> {
        self.w.flush().map_err(|e| Error::io(&self.path, e))?;
        Ok(self.w.get_ref().bytes)
    }

    fn err(&self, e: csv::Error) -> Error {
        Error::io(&self.path, e.into())
    }
}

/// Where a CSV column takes its value from.
#[derive(Debug, Clone)]
pub enum Column {
    /// A scalar variable `slave`.`var` (first element).
    Var { slave: String, var: String },
    /// The weighted sum of several scalar variables (slave, var, weight).
    Sum(Vec<(String, String, f64)>),
}

/// Writes one CSV file: `time_s` and the given columns, every
/// `interval_ticks` base steps (and at the initial time).
pub struct CsvObserver {
    path: PathBuf,
    tmp: PathBuf,
    headers: Vec<String>,
    columns: Vec<Column>,
    resolved: Vec<Vec<(VarRef, f64)>>,
    interval_ticks: u64,
    out: Option<CsvSink>,
    rows: u64,
}

/// Where a CSV file stood at a checkpoint.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct CsvMark {
    /// File length (header and rows).
    pub bytes: u64,
    pub rows: u64,
}

/// Open `path.tmp` (or, after a clean stop, `path`) to continue it from
/// `mark`: cut to `mark.bytes`, move to `tmp`, open for appending.
fn reopen_for_append(path: &Path, tmp: &Path, mark: CsvMark) -> Result<std::fs::File> {
    let src = if tmp.is_file() { tmp } else { path };
    let f = std::fs::OpenOptions::new()
        .write(true)
        .open(src)
        .map_err(|e| Error::io(src, e))?;
    let len = f.metadata().map_err(|e| Error::io(src, e))?.len();
    if len < mark.bytes {
        return Err(Error::io(
            src,
            std::io::Error::new(
                std::io::ErrorKind::UnexpectedEof,
                format!(
                    "is {len} bytes, shorter than the {} bytes of the checkpoint",
                    mark.bytes
                ),
            ),
        ));
    }
    f.set_len(mark.bytes).map_err(|e| Error::io(src, e))?;
    drop(f);
    if src != tmp {
        std::fs::rename(src, tmp).map_err(|e| Error::io(tmp, e))?;
    }
    std::fs::OpenOptions::new()
        .append(true)
        .open(tmp)
        .map_err(|e| Error::io(tmp, e))
}

impl CsvObserver {
    pub fn new(
        path: &Path,
        headers: Vec<String>,
        columns: Vec<Column>,
        interval_ticks: u64,
    ) -> Self {
        let mut tmp = path.as_os_str().to_owned();
        tmp.push(".tmp");
        CsvObserver {
            path: path.to_path_buf(),
            tmp: PathBuf::from(tmp),
            headers,
            columns,
            resolved: Vec::new(),
            interval_ticks: interval_ticks.max(1),
            out: None,
            rows: 0,
        }
    }

    /// Flush and say where the file stands (for a checkpoint).
    pub fn checkpoint(&mut self) -> Result<CsvMark> {
        let bytes = match &mut self.out {
            Some(w) => w.flush()?,
            None => 0,
        };
        Ok(CsvMark {
            bytes,
            rows: self.rows,
        })
    }

    /// Continue the file of an interrupted run from a checkpoint's mark
    /// (instead of the first observation creating it).
    pub fn resume(&mut self, mark: CsvMark) -> Result<()> {
        self.out = Some(CsvSink::append(&self.path, &self.tmp, mark)?);
        self.rows = mark.rows;
        Ok(())
    }

    /// Create the file (at the first observation, so a run that fails
    /// before its first step leaves no file behind).
    fn open(&mut self) -> Result<()> {
        let header = std::iter::once("time_s").chain(self.headers.iter().map(String::as_str));
        self.out = Some(CsvSink::create(&self.tmp, header)?);
        Ok(())
    }

    /// Flush and move the file into place.
    pub fn finish(&mut self) -> Result<()> {
        if let Some(mut w) = self.out.take() {
            w.flush()?;
            drop(w);
            std::fs::rename(&self.tmp, &self.path).map_err(|e| Error::io(&self.path, e))?;
        }
        Ok(())
    }

    /// Rows written so far.
    pub fn rows(&self) -> u64 {
        self.rows
    }
}

impl Observer for CsvObserver {
    fn start(&mut self, exec: &mut Execution) -> Result<()> {
        self.resolved.clear();
        for c in &self.columns {
            let refs = match c {
                Column::Var { slave, var } => vec![(exec.var_ref(slave, var)?, 1.0)],
                Column::Sum(list) => list
                    .iter()
                    .map(|(s, v, w)| exec.var_ref(s, v).map(|r| (r, *w)))
                    .collect::<Result<Vec<_>>>()?,
            };
            for &(r, _) in &refs {
                exec.watch(r);
            }
            self.resolved.push(refs);
        }
        Ok(())
    }

    fn observe(&mut self, exec: &Execution) -> Result<()> {
        if !exec.ticks().is_multiple_of(self.interval_ticks) {
            return Ok(());
        }
        if self.out.is_none() {
            self.open()?;
        }
        let values = self
            .resolved
            .iter()
            .map(|refs| refs.iter().map(|&(r, w)| w * exec.value(r).scalar()).sum())
            // No negative zero in the files.
            .map(|x: f64| if x == 0.0 { 0.0 } else { x });
        if let Some(w) = &mut self.out {
            w.row(exec.time(), values)?;
        }
        self.rows += 1;
        Ok(())
    }
}

/// Statistics of a run for `summary.json`.
#[allow(non_snake_case)]
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Stats {
    pub peak_contact_force_N: f64,
    pub time_of_peak_s: f64,
    pub peak_gauge_force_N: f64,
    pub time_of_peak_gauge_s: f64,
    /// Impulse of the contact force. The projectile reports the
    /// *time-averaged* force over each of its steps (docs/interface.md), so
    /// the sum of value × step is the exact impulse of the held force.
    pub impulse_contact_Ns: f64,
    /// Impulse of the gauge force (trapezoid rule over base steps).
    pub impulse_gauge_Ns: f64,
    /// Total energy at the start (sum over units), J.
    pub energy_initial_J: f64,
    /// Total energy at the end, J.
    pub energy_final_J: f64,
    /// `max_t |E(t) - E(0)| / E(0)`, E the sum of the units' total energies.
    pub energy_balance_error: f64,
    /// Base steps taken.
    pub steps: u64,
    /// Simulated time reached, s.
    pub time_reached_s: f64,
}

/// Weighted variables whose sum is a quantity.
type Weighted = Vec<(VarRef, f64)>;

/// Computes [`Stats`] from the contact force, gauge force and energy
/// variables.
pub struct SummaryObserver {
    contact: (String, String),
    gauge: (String, String),
    energy: Vec<(String, String, f64)>,
    refs: Option<(VarRef, VarRef, Weighted)>,
    last_gauge: Option<f64>,
    pub stats: Stats,
    started: bool,
}

impl SummaryObserver {
    /// `contact`, `gauge`: (slave, variable) of the two forces; `energy`:
    /// the variables (with weights) whose sum is the system's total energy.
    pub fn new(
        contact: (&str, &str),
        gauge: (&str, &str),
        energy: Vec<(String, String, f64)>,
    ) -> Self {
        SummaryObserver {
            contact: (contact.0.into(), contact.1.into()),
            gauge: (gauge.0.into(), gauge.1.into()),
            energy,
            refs: None,
            last_gauge: None,
            stats: Stats::default(),
            started: false,
        }
    }

    /// The running state besides `stats` (for a checkpoint): the last
    /// gauge force and whether the initial values were seen.
    pub fn internals(&self) -> (Option<f64>, bool) {
        (self.last_gauge, self.started)
    }

    /// Continue from a checkpoint's statistics and [`Self::internals`].
    pub fn restore(&mut self, stats: Stats, last_gauge: Option<f64>, started: bool) {
        self.stats = stats;
        self.last_gauge = last_gauge;
        self.started = started;
    }
}

impl Observer for SummaryObserver {
    fn start(&mut self, exec: &mut Execution) -> Result<()> {
        let c = exec.var_ref(&self.contact.0, &self.contact.1)?;
        let g = exec.var_ref(&self.gauge.0, &self.gauge.1)?;
        let e = self
            .energy
            .iter()
            .map(|(s, v, w)| exec.var_ref(s, v).map(|r| (r, *w)))
            .collect::<Result<Vec<_>>>()?;
        exec.watch(c);
        exec.watch(g);
        for &(r, _) in &e {
            exec.watch(r);
        }
        self.refs = Some((c, g, e));
        Ok(())
    }

    fn observe(&mut self, exec: &Execution) -> Result<()> {
        let Some((c, g, e)) = &self.refs else {
            return Ok(());
        };
        let t = exec.time();
        let fc = exec.value(*c).scalar();
        let fg = exec.value(*g).scalar();
        let en: f64 = e.iter().map(|&(r, w)| w * exec.value(r).scalar()).sum();
        let s = &mut self.stats;
        let h = exec.clock().base_step_s;
        if !self.started {
            self.started = true;
            s.energy_initial_J = en;
            s.peak_contact_force_N = fc;
            s.peak_gauge_force_N = fg;
        } else {
            s.steps += 1;
            s.impulse_contact_Ns += fc * h;
            if let Some(prev) = self.last_gauge {
                s.impulse_gauge_Ns += 0.5 * (prev + fg) * h;
            }
        }
        self.last_gauge = Some(fg);
        if fc > s.peak_contact_force_N {
            s.peak_contact_force_N = fc;
            s.time_of_peak_s = t;
        }
        if fg > s.peak_gauge_force_N {
            s.peak_gauge_force_N = fg;
            s.time_of_peak_gauge_s = t;
        }
        s.energy_final_J = en;
        if s.energy_initial_J.abs() > 0.0 {
            let err = ((en - s.energy_initial_J) / s.energy_initial_J).abs();
            if err > s.energy_balance_error {
                s.energy_balance_error = err;
            }
        }
        s.time_reached_s = t;
        Ok(())
    }
}
