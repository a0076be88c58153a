//! A record of the plate FMU's inputs, to drive a plate alone through the
//! very steps of a coupled run (a diagnostic: what triggers the damage of
//! a given element, docs/validation/plate.md).
//!
//! With the environment variable [`crate::fmu::RECORD_ENV`] set to a
//! path, `plate.fmu` writes there its [`PlateParams`] at setup and, before
//! every communication step, the step's start time, length, `load.force_N`
//! and `surface.f` (the nodal contact forces the master set). The FMU's
//! step is `set_surface_forces`, `set_load`, `advance(time + h)`; so is
//! [`Step::apply`], so a plate built from the recorded parameters and
//! driven by the recorded steps reproduces the coupled run's plate bit for
//! bit.
//!
//! Format (little-endian): the 8 bytes `HAILPRC1`, a `u64` length and that
//! many bytes of `bincode(PlateParams)`; then per step `t0, h, load` (`f64`),
//! `n` (`u64`) and `n` `f64` of `surface.f`.

use std::fs::File;
use std::io::{BufReader, Read, Write};
use std::path::Path;

use crate::error::{PlateError, Result};
use crate::plate::{Plate, PlateParams};

const MAGIC: &[u8; 8] = b"HAILPRC1";

/// Create the record file and write its header.
pub fn create(path: &Path, params: &PlateParams) -> std::io::Result<File> {
    let mut f = File::create(path)?;
    let p = bincode::serialize(params).map_err(std::io::Error::other)?;
    let mut b = Vec::with_capacity(16 + p.len());
    b.extend_from_slice(MAGIC);
    b.extend_from_slice(&(p.len() as u64).to_le_bytes());
    b.extend_from_slice(&p);
    f.write_all(&b)?;
    Ok(f)
}

/// Append one communication step's inputs.
pub fn append(f: &mut File, t0: f64, h: f64, load: f64, surface_f: &[f64]) -> std::io::Result<()> {
    let mut b = Vec::with_capacity(32 + 8 * surface_f.len());
    for x in [t0, h, load] {
        b.extend_from_slice(&x.to_le_bytes());
    }
    b.extend_from_slice(&(surface_f.len() as u64).to_le_bytes());
    for x in surface_f {
        b.extend_from_slice(&x.to_le_bytes());
    }
    f.write_all(&b)
}

/// One recorded communication step.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// Start time (s).
    pub t0: f64,
    /// Length (s).
    pub h: f64,
    /// `load.force_N` (N).
    pub load: f64,
    /// `surface.f` (N, 3 per surface node).
    pub surface_f: Vec<f64>,
}

impl Step {
    /// Drive `plate` through this step as the FMU does.
    pub fn apply(&self, plate: &mut Plate) -> Result<()> {
        plate.set_surface_forces(&self.surface_f)?;
        plate.set_load(self.load)?;
        let t = plate.time();
        plate.advance(t + self.h)
    }

    /// Largest nodal force magnitude of the step (N) and the surface node
    /// carrying it.
    pub fn peak_nodal_force(&self) -> (f64, usize) {
        self.surface_f
            .chunks_exact(3)
            .enumerate()
            .map(|(k, v)| ((v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt(), k))
            .fold((0.0, 0), |b, x| if x.0 > b.0 { x } else { b })
    }
}

/// Reader of a record: the parameters, then the steps in order.
pub struct Record {
    params: PlateParams,
    r: BufReader<File>,
}

fn bad(path: &Path, what: &str) -> PlateError {
    PlateError::Input(format!("plate record {}: {what}", path.display()))
}

impl Record {
    /// Open a record written by [`create`] / [`append`].
    pub fn open(path: &Path) -> Result<Record> {
        let f = File::open(path).map_err(|e| bad(path, &e.to_string()))?;
        let mut r = BufReader::with_capacity(1 << 20, f);
        let mut head = [0u8; 16];
        r.read_exact(&mut head)
            .map_err(|_| bad(path, "shorter than its header"))?;
        if &head[..8] != MAGIC {
            return Err(bad(path, "not a plate record (magic HAILPRC1)"));
        }
        let n = u64::from_le_bytes(head[8..].try_into().expect("8 bytes"));
        if n > 1 << 24 {
            return Err(bad(path, "parameter block longer than 16 MiB"));
        }
        let mut p = vec![0u8; n as usize];
        r.read_exact(&mut p)
            .map_err(|_| bad(path, "truncated parameter block"))?;
        let params = bincode::deserialize(&p).map_err(|e| bad(path, &e.to_string()))?;
        Ok(Record { params, r })
    }

    /// The recorded plate parameters.
    pub fn params(&self) -> &PlateParams {
        &self.params
    }

    /// The next step; `Ok(None)` at the end of the record (a step cut off
    /// by the end of the file counts as the end).
    pub fn next_step(&mut self) -> Result<Option<Step>> {
        let mut head = [0u8; 32];
        if self.r.read_exact(&mut head).is_err() {
            return Ok(None);
        }
        let f = |k: usize| f64::from_le_bytes(head[8 * k..8 * k + 8].try_into().expect("8 bytes"));
        let n = u64::from_le_bytes(head[24..].try_into().expect("8 bytes"));
        if n > 1 << 28 {
            return Err(PlateError::Input(format!(
                "plate record: a step with {n} surface forces"
            )));
        }
        let mut b = vec![0u8; 8 * n as usize];
        if self.r.read_exact(&mut b).is_err() {
            return Ok(None);
        }
        let surface_f = b
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
            .collect();
        Ok(Some(Step {
            t0: f(0),
            h: f(1),
            load: f(2),
            surface_f,
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_replayed_record_reproduces_the_driven_plate_bit_for_bit() {
        let params = PlateParams {
            elements_x: 6,
            elements_y: 4,
            cohesive: true,
            ..PlateParams::default()
        };
        let dir = std::env::temp_dir().join(format!("plate-replay-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("rec.bin");
        let mut f = create(&path, &params).unwrap();
        let mut driven = Plate::new(params.clone()).unwrap();
        let nf = 3 * driven.surface_node_count();
        let h = 2e-7;
        for k in 0..20 {
            // a pulse on the centre region, varying in time
            let mut sf = vec![0.0; nf];
            for (j, v) in sf.iter_mut().enumerate().filter(|(j, _)| j % 3 == 2) {
                *v = -(1.0 + (k * 7 + j) as f64 % 5.0) * 100.0;
            }
            let load = 10.0 * k as f64;
            let t0 = driven.time();
            append(&mut f, t0, h, load, &sf).unwrap();
            Step {
                t0,
                h,
                load,
                surface_f: sf,
            }
            .apply(&mut driven)
            .unwrap();
        }
        drop(f);
        let mut rec = Record::open(&path).unwrap();
        assert_eq!(rec.params(), &params);
        let mut replayed = Plate::new(rec.params().clone()).unwrap();
        let mut n = 0;
        while let Some(s) = rec.next_step().unwrap() {
            assert_eq!(s.t0, replayed.time());
            s.apply(&mut replayed).unwrap();
            n += 1;
        }
        assert_eq!(n, 20);
        assert!(driven.solid().displacements().iter().any(|&u| u != 0.0));
        assert_eq!(
            driven.solid().displacements(),
            replayed.solid().displacements()
        );
        assert_eq!(driven.state(), replayed.state());
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn a_file_that_is_not_a_record_is_refused_by_name() {
        let dir = std::env::temp_dir().join(format!("plate-replay-bad-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("x.bin");
        std::fs::write(&path, b"0123456789abcdefgh").unwrap();
        let e = Record::open(&path).err().expect("refused").to_string();
        assert!(e.contains("not a plate record"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
