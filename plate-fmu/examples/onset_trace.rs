//! Probe: which stress triggers the ply damage of a coupled run, element
//! by element (docs/validation/plate.md, "What triggers the scattered ply
//! damage")? Replays a record of the plate FMU's inputs
//! (`HAIL_PLATE_RECORD=FILE hail run ...`, [`plate_fmu::replay`]: the
//! coupled run's plate bit for bit) up to `t_end_us`.
//!
//! Pass 1 prints every onset (an element's first damaged mode, in time
//! order): time, ply, cell, distance from the centre, the mode, the
//! effective ply-frame stress the criterion saw (`PlyState::sig_onset`),
//! the share of each term of the mode's Hashin index (matrix tension:
//! `(s22+s33)^2/YT^2`, `(s23^2 - s22 s33)/ST^2`, `(s12^2+s13^2)/SL^2`),
//! whether the cell is isolated (no damaged in-plane neighbour in its
//! ply) and the element's stress against the mean of its 8 in-plane
//! neighbours in the same ply (the smooth field an element-scale
//! oscillation departs from); then counts per ply and mode.
//!
//! Pass 2 replays again and writes, every communication step, for up to
//! `n_trace` isolated onsets per ply of interest (the top and the bottom
//! ply, and the first onset of all), the element's ply-frame stress, its
//! 8-neighbour mean, the matrix-tension index over the Bazant-Oh
//! factor, the element's hourglass and strain energy, and the contact
//! force on its four top nodes (`trace.csv` in `out_dir`).
//!
//! With `smooth_steps` k > 1 every node's force is first replaced by its
//! centred k-step running mean (the coupled run's load without its
//! high-frequency content: contact chatter, particle-layer pulses).
//!
//! Args: record t_end_us out_dir [n_trace] [smooth_steps]
use std::io::Write;
use std::path::Path;

use plate_fmu::replay::Record;
use plate_fmu::{HashinPly, Plate, PlyState};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a: Vec<String> = std::env::args().collect();
    if a.len() < 4 {
        return Err("args: record t_end_us out_dir [n_trace] [smooth_steps]".into());
    }
    let rec_path = Path::new(&a[1]);
    let t_end = a[2].parse::<f64>()? * 1e-6;
    let out = Path::new(&a[3]);
    let n_trace: usize = a.get(4).map(|s| s.parse()).transpose()?.unwrap_or(4);
    let smooth: usize = a.get(5).map(|s| s.parse()).transpose()?.unwrap_or(1);
    std::fs::create_dir_all(out)?;

    // ---- the record's steps up to t_end, optionally smoothed in time
    let mut rec = Record::open(rec_path)?;
    let params = rec.params().clone();
    let mut steps = Vec::new();
    while let Some(step) = rec.next_step()? {
        if step.t0 >= t_end {
            break;
        }
        steps.push(step);
    }
    if smooth > 1 {
        steps = smoothed(&steps, smooth);
        println!("surface forces replaced by their centred {smooth}-step running mean (each node)");
    }

    // ---- pass 1: onsets
    let mut plate = Plate::new(params.clone())?;
    let (nx, ny) = plate.cells();
    let per = nx * ny;
    let epp = params.elements_per_ply;
    let nplies = plate.layup().len();
    let dx = params.length_x_m / nx as f64;
    let dy = params.length_y_m / ny as f64;
    let cell_xy = |c: usize| {
        let (i, j) = (c % nx, c / nx);
        (
            -0.5 * params.length_x_m + (i as f64 + 0.5) * dx,
            -0.5 * params.length_y_m + (j as f64 + 0.5) * dy,
        )
    };
    let hp: Vec<HashinPly> = (0..nplies)
        .map(|p| plate.solid().materials()[p].hashin().clone())
        .collect();
    let kappa = hp[0].strength_factors();
    let m = &params.ply;
    println!(
        "plate {} x {} cells, {} plies, Bazant-Oh factors [ft fc mt mc] {:.3?}; YT {:.0} YC {:.0} SL {:.0} ST {:.0} MPa",
        nx,
        ny,
        nplies,
        kappa,
        m.YT_Pa / 1e6,
        m.YC_Pa / 1e6,
        m.SL_Pa / 1e6,
        m.ST_Pa / 1e6
    );
    let mut init: Vec<[bool; 4]> = vec![[false; 4]; plate.solid().element_count()];
    let mut onsets: Vec<Onset> = Vec::new();
    let mut f1 = std::fs::File::create(out.join("onsets.csv"))?;
    writeln!(
        f1,
        "time_us,ply,ix,iy,x_mm,y_mm,r_mm,mode,first_mode_of_element,s11,s22,s33,s12,s23,s31,term_normal,term_transverse,term_longitudinal_shear,isolated,s22_nbr,s33_nbr,s12_nbr,s31_nbr,s23_nbr,peak_nodal_force_N"
    )?;
    for step in &steps {
        step.apply(&mut plate)?;
        let t = plate.time();
        let st = plate.solid().state().material.clone();
        for (e, s) in st.iter().enumerate() {
            for k in 0..4 {
                if s.eps0[k] > 0.0 && !init[e][k] {
                    let first = !init[e].iter().any(|&b| b);
                    init[e][k] = true;
                    let l = e / per;
                    let p = l / epp;
                    let c = e % per;
                    let (x, y) = cell_xy(c);
                    let nbr = neighbours(c, nx, ny);
                    let isolated = nbr.iter().all(|&n| !st[l * per + n].damaged());
                    // the element's and its neighbours' current stress
                    let sn = mean_stress(&plate, l, &nbr, per);
                    let sig = if first {
                        s.sig_onset
                    } else {
                        ply_stress(&plate, e)
                    };
                    let terms = mt_terms(&sig, m);
                    let o = Onset {
                        t,
                        e,
                        p,
                        c,
                        k,
                        isolated,
                    };
                    writeln!(
                        f1,
                        "{:.2},{},{},{},{:.2},{:.2},{:.2},{},{},{:.2},{:.2},{:.2},{:.2},{:.2},{:.2},{:.3},{:.3},{:.3},{},{:.2},{:.2},{:.2},{:.2},{:.2},{:.1}",
                        t * 1e6,
                        p,
                        c % nx,
                        c / nx,
                        x * 1e3,
                        y * 1e3,
                        (x * x + y * y).sqrt() * 1e3,
                        ["ft", "fc", "mt", "mc"][k],
                        first,
                        sig[0] / 1e6,
                        sig[1] / 1e6,
                        sig[2] / 1e6,
                        sig[3] / 1e6,
                        sig[4] / 1e6,
                        sig[5] / 1e6,
                        terms[0],
                        terms[1],
                        terms[2],
                        isolated,
                        sn[1] / 1e6,
                        sn[2] / 1e6,
                        sn[3] / 1e6,
                        sn[5] / 1e6,
                        sn[4] / 1e6,
                        step.peak_nodal_force().0
                    )?;
                    onsets.push(o);
                }
            }
        }
    }
    println!(
        "pass 1 to {:.1} us: {} onsets; damaged area {:.1} mm^2, centre deflection {:.6} mm, max nodal force {:.3} N (compare the run's summary.json)",
        plate.time() * 1e6,
        onsets.len(),
        plate.damaged_area() * 1e6,
        plate.center_deflection() * 1e3,
        plate.max_nodal_force()
    );
    // counts per ply and mode; isolated and r > 10 mm
    for p in 0..nplies {
        let of: Vec<&Onset> = onsets.iter().filter(|o| o.p == p).collect();
        if of.is_empty() {
            continue;
        }
        let cnt = |k: usize| of.iter().filter(|o| o.k == k).count();
        let far = of
            .iter()
            .filter(|o| {
                let (x, y) = cell_xy(o.c);
                (x * x + y * y).sqrt() > 0.010
            })
            .count();
        let iso = of.iter().filter(|o| o.isolated).count();
        println!(
            "ply {p}: onsets ft {} fc {} mt {} mc {}; {} beyond r = 10 mm, {} isolated; first at {:.2} us",
            cnt(0),
            cnt(1),
            cnt(2),
            cnt(3),
            far,
            iso,
            of[0].t * 1e6
        );
    }

    // ---- pass 2: traces of chosen elements
    let mut chosen: Vec<usize> = Vec::new();
    if let Some(o) = onsets.first() {
        chosen.push(o.e);
    }
    for p in [0, nplies - 1] {
        for o in onsets
            .iter()
            .filter(|o| o.p == p && o.isolated && o.k == 2)
            .take(n_trace)
        {
            if !chosen.contains(&o.e) {
                chosen.push(o.e);
            }
        }
    }
    println!("tracing elements {chosen:?}");
    let mut plate = Plate::new(params.clone())?;
    let mut f2 = std::fs::File::create(out.join("trace.csv"))?;
    writeln!(
        f2,
        "time_us,element,ply,ix,iy,s11,s22,s33,s12,s23,s31,s11_nbr,s22_nbr,s33_nbr,s12_nbr,s23_nbr,s31_nbr,r_mt_over_kappa,d_mt,strain_energy_uJ,hourglass_energy_uJ,top_node_force_z_N,peak_nodal_force_N"
    )?;
    let sx = nx + 1;
    for step in &steps {
        step.apply(&mut plate)?;
        let t = plate.time();
        for &e in &chosen {
            let l = e / per;
            let c = e % per;
            let (i, j) = (c % nx, c / nx);
            let s = ply_stress(&plate, e);
            let sn = mean_stress(&plate, l, &neighbours(c, nx, ny), per);
            let r = hp[l / epp].failure_indices(&s)[2] / kappa[2];
            let st: &PlyState = &plate.solid().state().material[e];
            let en = plate.solid().element_energies()[e];
            let fz: f64 = [
                i + sx * j,
                i + 1 + sx * j,
                i + sx * (j + 1),
                i + 1 + sx * (j + 1),
            ]
            .iter()
            .map(|&k| step.surface_f[3 * k + 2])
            .sum();
            writeln!(
                f2,
                "{:.2},{},{},{},{},{:.3},{:.3},{:.3},{:.3},{:.3},{:.3},{:.3},{:.3},{:.3},{:.3},{:.3},{:.3},{:.4},{:.4},{:.4},{:.4},{:.2},{:.1}",
                t * 1e6,
                e,
                l / epp,
                i,
                j,
                s[0] / 1e6,
                s[1] / 1e6,
                s[2] / 1e6,
                s[3] / 1e6,
                s[4] / 1e6,
                s[5] / 1e6,
                sn[0] / 1e6,
                sn[1] / 1e6,
                sn[2] / 1e6,
                sn[3] / 1e6,
                sn[4] / 1e6,
                sn[5] / 1e6,
                r,
                st.d[2],
                en[0] * 1e6,
                en[1] * 1e6,
                -fz,
                step.peak_nodal_force().0
            )?;
        }
    }
    println!(
        "wrote {} and {}",
        out.join("onsets.csv").display(),
        out.join("trace.csv").display()
    );
    Ok(())
}

/// Each node's surface force (and the load) replaced by its centred
/// running mean over `k` steps (the window cut at the record's ends):
/// the same load without its content above about `1 / (k h)`.
fn smoothed(steps: &[plate_fmu::replay::Step], k: usize) -> Vec<plate_fmu::replay::Step> {
    let n = steps.len();
    let half = k / 2;
    (0..n)
        .map(|i| {
            let (lo, hi) = (i.saturating_sub(half), (i + k - half).min(n));
            let w = (hi - lo) as f64;
            let mut f = vec![0.0; steps[i].surface_f.len()];
            let mut load = 0.0;
            for s in &steps[lo..hi] {
                for (a, b) in f.iter_mut().zip(&s.surface_f) {
                    *a += b / w;
                }
                load += s.load / w;
            }
            plate_fmu::replay::Step {
                t0: steps[i].t0,
                h: steps[i].h,
                load,
                surface_f: f,
            }
        })
        .collect()
}

struct Onset {
    t: f64,
    e: usize,
    p: usize,
    c: usize,
    k: usize,
    isolated: bool,
}

/// In-plane neighbour cells (up to 8) of cell `c`.
fn neighbours(c: usize, nx: usize, ny: usize) -> Vec<usize> {
    let (i, j) = ((c % nx) as i64, (c / nx) as i64);
    let mut v = Vec::with_capacity(8);
    for dj in -1..=1 {
        for di in -1..=1 {
            let (a, b) = (i + di, j + dj);
            if (di, dj) != (0, 0) && a >= 0 && b >= 0 && a < nx as i64 && b < ny as i64 {
                v.push(a as usize + nx * b as usize);
            }
        }
    }
    v
}

/// Ply-frame stress of element `e` now (its material's stress at the
/// current strain, history untouched).
fn ply_stress(plate: &Plate, e: usize) -> [f64; 6] {
    let solid = plate.solid();
    let u = solid.displacements();
    let conn = &solid.mesh().elements[e];
    let ue: [[f64; 3]; 8] = std::array::from_fn(|a| {
        let n = 3 * conn[a] as usize;
        [u[n], u[n + 1], u[n + 2]]
    });
    let eps = solid.element_geometry(e).strain(&ue);
    let mat = solid.element_material(e);
    let s = mat.peek_stress(&eps, &solid.state().material[e]);
    mat.rotation().to_ply(&s)
}

/// Mean ply-frame stress of the cells `nbr` of element layer `l`.
fn mean_stress(plate: &Plate, l: usize, nbr: &[usize], per: usize) -> [f64; 6] {
    let mut m = [0.0; 6];
    for &n in nbr {
        let s = ply_stress(plate, l * per + n);
        for k in 0..6 {
            m[k] += s[k] / nbr.len() as f64;
        }
    }
    m
}

/// Shares of the matrix-tension index's three terms in its square
/// (Hashin 1980): normal `(s22+s33)^2/YT^2`, transverse shear `(s23^2 -
/// s22 s33)/ST^2`, longitudinal shear `(s12^2+s13^2)/SL^2`.
fn mt_terms(s: &[f64; 6], m: &plate_fmu::PlyMaterial) -> [f64; 3] {
    let a = ((s[1] + s[2]) / m.YT_Pa).powi(2);
    let b = (s[4] * s[4] - s[1] * s[2]) / (m.ST_Pa * m.ST_Pa);
    let c = (s[3] * s[3] + s[5] * s[5]) / (m.SL_Pa * m.SL_Pa);
    let sum = a + b + c;
    if sum > 0.0 {
        [a / sum, b / sum, c / sum]
    } else {
        [0.0; 3]
    }
}
