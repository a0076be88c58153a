//! Probe: where, when and in which mode the cohesive interfaces of a
//! coupled run begin to damage and open (docs/validation/plate.md,
//! "Delamination threshold at the converged coupling step"). Replays a
//! record of the plate FMU's inputs (`HAIL_PLATE_RECORD=FILE hail run ...`
//! with `target.plate.cohesive = true`; [`plate_fmu::replay`]: the coupled
//! run's plate bit for bit) up to `t_end_us`.
//!
//! `events.csv` in `out_dir`: every interface element's first damage
//! (`onset`, any of its points at `d > 0`), its first point at `d = 1`
//! (`corner`: that node pair has separated) and its opening (`open`, every
//! point at `d = 1`, what `plate.delaminated_area_m2` counts), in time
//! order: interface (0 = below the top ply),
//! cell, distance from the centre, the element's largest `d`, the local
//! gap of that point (`|shear|`, normal; `mixity` = shear^2 / (shear^2 +
//! max(normal, 0)^2), 1 = pure mode II), the largest Hashin damage of the
//! plies above and below in that cell (did ply damage precede it?), the
//! contact force on the plate and the centre deflection.
//! `history.csv`: every `every_us`, the force, the deflection, the
//! ply-damaged area and per interface the largest `d`, the onset area,
//! the area of elements with a point at `d = 1` and the opened area.
//!
//! With `full-strength` as a fifth argument the replayed plate has
//! `strength_reduction = false` (onset at the ply's full strengths, no
//! Bazant-Oh reduction): the same recorded load on plies that are not
//! weakened below the interfaces' strength (an open-loop diagnostic: the
//! load does not respond to the changed plate).
//!
//! Args: record t_end_us out_dir [every_us] [full-strength]
use std::io::Write;
use std::path::Path;

use plate_fmu::replay::Record;
use plate_fmu::Plate;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a: Vec<String> = std::env::args().collect();
    if a.len() < 4 {
        return Err("args: record t_end_us out_dir [every_us] [full-strength]".into());
    }
    let rec_path = Path::new(&a[1]);
    let t_end = a[2].parse::<f64>()? * 1e-6;
    let out = Path::new(&a[3]);
    let every = a
        .get(4)
        .map(|s| s.parse::<f64>())
        .transpose()?
        .unwrap_or(10.0)
        * 1e-6;
    std::fs::create_dir_all(out)?;

    let mut rec = Record::open(rec_path)?;
    let mut params = rec.params().clone();
    match a.get(5).map(String::as_str) {
        None => {}
        Some("full-strength") => {
            params.strength_reduction = false;
            println!("replayed with strength_reduction = false");
        }
        Some(o) => {
            return Err(format!("fifth argument: \"full-strength\" or none, not {o:?}").into())
        }
    }
    let mut plate = Plate::new(params.clone())?;
    if plate.cohesive().is_none() {
        return Err("the record's plate has no cohesive interfaces (target.plate.cohesive)".into());
    }
    let (nx, ny) = plate.cells();
    let per = nx * ny;
    let ni = plate.layup().len() - 1;
    let dx = params.length_x_m / nx as f64;
    let dy = params.length_y_m / ny as f64;
    let cell_xy = |c: usize| {
        let (i, j) = (c % nx, c / nx);
        (
            -0.5 * params.length_x_m + (i as f64 + 0.5) * dx,
            -0.5 * params.length_y_m + (j as f64 + 0.5) * dy,
        )
    };
    let cell_area = dx * dy;

    let mut ev = std::fs::File::create(out.join("events.csv"))?;
    writeln!(
        ev,
        "time_us,event,interface,ix,iy,x_mm,y_mm,r_mm,d,shear_gap_um,normal_gap_um,mixity,ply_above_d,ply_below_d,force_N,deflection_mm"
    )?;
    let mut hist = std::fs::File::create(out.join("history.csv"))?;
    let mut head = String::from("time_us,force_N,deflection_mm,ply_damaged_mm2");
    for i in 0..ni {
        head.push_str(&format!(
            ",i{i}_dmax,i{i}_onset_mm2,i{i}_corner_mm2,i{i}_open_mm2"
        ));
    }
    writeln!(hist, "{head}")?;

    let mut onset_seen = vec![false; ni * per];
    let mut open_seen = vec![false; ni * per];
    let mut corner_seen = vec![false; ni * per];
    let corner = |p: &[fe::cohesive::CohesivePoint; 4]| p.iter().any(|q| q.d >= 1.0);
    let (mut n_onset, mut n_open) = (0usize, 0usize);
    let mut next_hist = every;
    while let Some(step) = rec.next_step()? {
        if step.t0 >= t_end {
            break;
        }
        step.apply(&mut plate)?;
        let t = plate.time();
        let ci = plate.cohesive().expect("checked above");
        let st = ci.state();
        let mut new: Vec<(usize, &'static str)> = Vec::new();
        for e in 0..ni * per {
            if !onset_seen[e] && ci.onset(e) {
                onset_seen[e] = true;
                new.push((e, "onset"));
            }
            if !corner_seen[e] && corner(&st[e]) {
                corner_seen[e] = true;
                new.push((e, "corner"));
            }
            if !open_seen[e] && ci.opened(e) {
                open_seen[e] = true;
                new.push((e, "open"));
            }
        }
        if !new.is_empty() {
            let force = plate.interface_force();
            let defl = plate.center_deflection();
            for (e, kind) in new {
                let (i, c) = (e / per, e % per);
                let (x, y) = cell_xy(c);
                let q = st[e]
                    .iter()
                    .max_by(|a, b| a.d.total_cmp(&b.d))
                    .expect("4 points");
                let g = q.gap_prev;
                let s = (g[0] * g[0] + g[1] * g[1]).sqrt();
                let n = g[2].max(0.0);
                let mix = if s + n > 0.0 {
                    s * s / (s * s + n * n)
                } else {
                    0.0
                };
                let above = plate.damage_map(i)[c];
                let below = plate.damage_map(i + 1)[c];
                if kind == "onset" {
                    n_onset += 1;
                } else if kind == "open" {
                    n_open += 1;
                }
                writeln!(
                    ev,
                    "{:.2},{kind},{i},{},{},{:.2},{:.2},{:.2},{:.3},{:.3},{:.3},{:.3},{:.3},{:.3},{:.1},{:.4}",
                    t * 1e6,
                    c % nx,
                    c / nx,
                    x * 1e3,
                    y * 1e3,
                    (x * x + y * y).sqrt() * 1e3,
                    q.d,
                    s * 1e6,
                    g[2] * 1e6,
                    mix,
                    above,
                    below,
                    force,
                    defl * 1e3
                )?;
            }
        }
        if t >= next_hist - 1e-12 {
            next_hist += every;
            let ci = plate.cohesive().expect("checked above");
            let st = ci.state();
            let mut line = format!(
                "{:.1},{:.1},{:.4},{:.2}",
                t * 1e6,
                plate.interface_force(),
                plate.center_deflection() * 1e3,
                plate.damaged_area() * 1e6
            );
            for i in 0..ni {
                let r = i * per..(i + 1) * per;
                let dmax = st[r.clone()]
                    .iter()
                    .flat_map(|p| p.iter().map(|q| q.d))
                    .fold(0.0_f64, f64::max);
                let on = r.clone().filter(|&e| ci.onset(e)).count() as f64 * cell_area;
                let co = r.clone().filter(|&e| corner(&st[e])).count() as f64 * cell_area;
                let op = r.filter(|&e| ci.opened(e)).count() as f64 * cell_area;
                line.push_str(&format!(
                    ",{dmax:.4},{:.2},{:.2},{:.2}",
                    on * 1e6,
                    co * 1e6,
                    op * 1e6
                ));
            }
            writeln!(hist, "{line}")?;
        }
    }
    println!(
        "replayed to {:.1} us: {n_onset} interface elements damaged, {n_open} opened; onset area {:.2} mm^2, opened {:.2} mm^2, ply-damaged {:.2} mm^2, centre deflection {:.6} mm (compare the run's summary.json)",
        plate.time() * 1e6,
        plate.delamination_onset_area() * 1e6,
        plate.delaminated_area() * 1e6,
        plate.damaged_area() * 1e6,
        plate.center_deflection() * 1e3
    );
    for (k, ev) in [
        ("first interface damage", plate.first_interface_damage()),
        ("first opening", plate.first_opening()),
    ] {
        match ev {
            Some(e) => println!(
                "{k}: {:.2} us, interface {}, at ({:.2}, {:.2}) mm, force {:.1} N",
                e.time * 1e6,
                e.interface,
                e.x * 1e3,
                e.y * 1e3,
                e.force
            ),
            None => println!("{k}: none"),
        }
    }
    for (i, a) in plate.interface_areas().iter().enumerate() {
        let m = plate
            .interface_damage_map(i)
            .expect("cohesive")
            .into_iter()
            .fold(0.0_f64, f64::max);
        println!(
            "interface {i}: largest d {m:.4}, onset {:.2} mm^2, opened {:.2} mm^2",
            a[1] * 1e6,
            a[0] * 1e6
        );
    }
    Ok(())
}
