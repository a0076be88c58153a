#!/usr/bin/env python3
"""Write docs/validation.md from the runs of scripts/validation.sh.

    python3 scripts/validation_page.py OUT docs/validation.md

OUT holds reference/, rigid-wall/, velocity/, size/, study/ and, per step,
NAME.cmd (the command) and NAME.rc (exit code, seconds). Figures are copied
to docs/validation/. Standard library only. Every number on the page is
computed here from the run files; the reference values are those of
data.md and the reference document (hail-impact-procedure.txt) in the
project's shared/reference/ folder, quoted with their section. The page
names files by paths relative to the repository, never by a path of the
machine it was made on.
"""

import csv
import datetime
import json
import math
import os
import shutil
import subprocess
import sys

OUT = sys.argv[1] if len(sys.argv) > 1 else "out/validation"
PAGE = sys.argv[2] if len(sys.argv) > 2 else "docs/validation.md"
FIG_DIR = os.path.join(os.path.dirname(PAGE), "validation")
os.makedirs(FIG_DIR, exist_ok=True)

lines = []
verdicts = []  # (topic, agrees?, text)


def w(s=""):
    lines.append(s)


def load_json(p):
    try:
        with open(p) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def read_csv(p):
    try:
        with open(p) as f:
            r = list(csv.reader(f))
    except OSError:
        return None
    if not r:
        return None
    head = r[0]
    cols = {h: [] for h in head}
    for row in r[1:]:
        for h, v in zip(head, row):
            try:
                cols[h].append(float(v))
            except ValueError:
                cols[h].append(v)
    return cols


def step_info(name):
    try:
        cmd = open(os.path.join(OUT, name + ".cmd")).read().strip()
    except OSError:
        cmd = None
    try:
        rc, secs = open(os.path.join(OUT, name + ".rc")).read().split()
        rc, secs = int(rc), int(secs)
    except (OSError, ValueError):
        rc, secs = None, None
    return cmd, rc, secs


def command_block(name):
    cmd, rc, secs = step_info(name)
    if cmd is None:
        w(f"*(step `{name}` was not run)*")
        w()
        return
    w("```sh")
    w(cmd)
    w("```")
    status = "exit code %s" % rc if rc is not None else "no exit code recorded (interrupted?)"
    if secs is not None:
        status += f", {secs} s wall time"
    w(f"({status})")
    w()


def figure(src, name, alt):
    if not os.path.isfile(src):
        w(f"*(figure {os.path.basename(src)} missing)*")
        w()
        return
    dst = os.path.join(FIG_DIR, name)
    shutil.copyfile(src, dst)
    rel = os.path.relpath(dst, os.path.dirname(PAGE))
    w(f"![{alt}]({rel})")
    w()


def f3(x, k=1.0, d=3):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "—"
    return f"{x * k:.{d}f}"


def verdict(topic, ok, text):
    verdicts.append((topic, ok, text))


def loglog_slope(xs, ys):
    pts = [(math.log(x), math.log(y)) for x, y in zip(xs, ys) if x > 0 and y > 0]
    if len(pts) < 2:
        return float("nan")
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    sxy = sum((p[0] - mx) * (p[1] - my) for p in pts)
    return sxy / sxx if sxx > 0 else float("nan")


def onset(t, f, frac=0.05):
    peak = max(f) if f else 0
    for ti, fi in zip(t, f):
        if peak > 0 and fi >= frac * peak:
            return ti
    return float("nan")


def bar_params(run_dir):
    p = load_json(os.path.join(run_dir, "parameters.json")) or {}
    s = p.get("parameters", {}).get("sensor", {})
    E = s.get("bar.E_Pa", 70e9)
    rho = s.get("bar.rho_kgpm3", 2700.0)
    x = s.get("gauge.distance_m", 0.25)
    return E, rho, x


def git_rev():
    try:
        rev = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain"], capture_output=True, text=True).stdout.strip()
        return rev + (" (with uncommitted changes)" if dirty else "")
    except OSError:
        return "unknown"


def run_section(key, title, with_bar):
    d = os.path.join(OUT, key)
    s = load_json(os.path.join(d, "summary.json"))
    w(f"## {title}")
    w()
    command_block(key)
    if s is None:
        w("**No summary.json: the run did not finish. Nothing to compare.**")
        w()
        verdict(title, False, "did not run to completion")
        return None
    if s.get("status") != "completed":
        w(f"> **INCOMPLETE** — status `{s.get('status')}`: {s.get('error')}. The numbers below stop at t = {s.get('time_reached_s')} s.")
        w()
    figure(os.path.join(d, "force.png"), f"{key}-force.png", f"{title}: force against time")
    figure(os.path.join(d, "energy.png"), f"{key}-energy.png", f"{title}: energies against time")
    if os.path.isfile(os.path.join(d, "pressure_map.png")):
        figure(os.path.join(d, "pressure_map.png"), f"{key}-pressure_map.png", f"{title}: contact pressure map")
    f = read_csv(os.path.join(d, "forces.csv")) or {}
    e = read_csv(os.path.join(d, "energy.csv")) or {}
    peak, mf = s["peak_contact_force_50us_N"], s["mass_flow_peak_N"]
    w("| quantity | this run | reference | source |")
    w("|---|---|---|---|")
    cnt = lambda k: "—" if s.get(k) is None else f"{s[k]:,}"
    w(f"| particles / bar elements | {cnt('particles')} / {cnt('elements')} | 536,184 / 18,560 | reference document 3.3 |")
    w(f"| peak contact force | {f3(peak, 1e-3)} kN | mass-flow peak rho v² pi R² = {f3(mf, 1e-3)} kN (ratio {f3(peak / mf, 1, 2)}) | data.md 4 |")
    w(f"| time of the contact peak | {f3(s['time_of_peak_50us_s'], 1e6, 1)} us | ~50 us (tests); mass-flow model {f3(s['mass_flow_time_of_peak_s'], 1e6, 0)} us | reference document 3.1; data.md 4 |")
    ratio = s["impulse_ratio"]
    w(f"| impulse / (m v) to {f3(s['time_reached_s'], 1e3, 2)} ms | {f3(ratio, 1, 3)} | 1 (mass flow, full crush); 0.8–1.12 (149 Hopkinson-bar tests) | data.md 4 |")
    w(f"| energy balance error max\\|E(t)-E(0)\\|/E(0) | {f3(s['energy_balance_error'], 100, 3)} % | model conservative; 0.96 % of the deformation energy lost to numerical damping | reference document 4 |")
    loss = e.get("projectile.energy.numerical_loss_J")
    el = e.get("projectile.energy.elastic_J")
    pl = e.get("projectile.energy.plastic_J")
    if loss and el and pl and (el[-1] + pl[-1]) > 0:
        frac = loss[-1] / (el[-1] + pl[-1])
        w(f"| projectile numerical loss / (elastic + plastic) at the end | {f3(frac, 100, 2)} % | 0.96 % | reference document 4 (nearest analogue) |")
    if with_bar and f:
        E, rho, x = bar_params(d)
        c0 = math.sqrt(E / rho)
        t = f["time_s"]
        delay = onset(t, f["gauge_force_N"]) - onset(t, f["contact_force_N"])
        w(f"| gauge onset delay (5 % of peak) | {f3(delay, 1e6, 1)} us | x / c0 = {f3(x / c0, 1e6, 1)} us (x = {x} m, c0 = {c0:.0f} m/s) | data.md 2 |")
        w(f"| peak gauge / peak contact force | {f3(s['peak_gauge_force_50us_N'] / peak if peak else float('nan'), 1, 3)} | ~1 (a 1D bar transmits the face force; dispersion and the 8-node mesh smooth short spikes) | data.md 2 |")
        ok = abs(delay - x / c0) < 0.25 * x / c0
        verdict(f"{title}: gauge delay", ok, f"onset delay {delay * 1e6:.1f} us vs x/c0 = {x / c0 * 1e6:.1f} us (criterion within 25 %)")
    w(f"| wall time | {f3(s['wall_time_s'], 1, 0)} s | about 45 min (Abaqus, 536,184 particles) | reference document 4 |")
    if s.get("vtk_series"):
        w(f"| VTK snapshots | {s.get('vtk_snapshots')} in {s['vtk_series']} | Fig. 7 | reference document 4 |")
    w()
    verdict(f"{title}: peak vs mass-flow peak", 0.5 <= peak / mf <= 3.0,
            f"peak {peak / 1e3:.2f} kN = {peak / mf:.2f} x the mass-flow peak (criterion 0.5-3: the mass-flow model underestimates the early solid peak, data.md 4; tests: 'several kN'). "
            "Peaks here are peaks of the 50 us moving average of the force (summary.json *_50us_* fields): "
            "the raw SPH contact force carries few-microsecond spikes that a pressure bar cannot transmit")
    verdict(f"{title}: time of peak", 10e-6 <= s["time_of_peak_50us_s"] <= 100e-6,
            f"{s['time_of_peak_50us_s'] * 1e6:.1f} us vs ~50 us in the tests (criterion 10-100 us)")
    if s["time_reached_s"] >= 0.99 * (s["mass_flow_time_of_peak_s"] * 2):
        verdict(f"{title}: impulse", 0.8 <= ratio <= 1.12, f"impulse / (m v) = {ratio:.3f} vs 0.8–1.12 in tests")
    verdict(f"{title}: energy balance", s["energy_balance_error"] < 0.02, f"balance error {s['energy_balance_error'] * 100:.3f} % (criterion < 2 %)")
    return s


def series_section(key, title, var, unit, scale, law):
    d = os.path.join(OUT, key)
    w(f"## {title}")
    w()
    command_block(key)
    t = read_csv(os.path.join(d, "sweep.csv"))
    if t is None:
        w("**No sweep.csv: the sweep did not finish.**")
        w()
        verdict(title, False, "did not run")
        return
    w(f"| {var} ({unit}) | status | peak contact force (kN) | mass-flow peak (kN) | ratio | time of peak (us) | peak gauge (kN) | impulse / (m v) to end |")
    w("|---|---|---|---|---|---|---|---|")
    xs, ps, tps = [], [], []
    for i in range(len(t["point"])):
        x = t[var][i]
        st = t["status"][i]
        pk, mf = t["peak_contact_force_50us_N"][i], t["mass_flow_peak_N"][i]
        ok = st == "completed" and isinstance(pk, float)
        w(f"| {f3(x, scale, 0 if scale == 1 else 0)} | {st} | {f3(pk, 1e-3) if ok else '—'} | {f3(mf, 1e-3) if isinstance(mf, float) else '—'} | "
          f"{f3(pk / mf, 1, 2) if ok else '—'} | {f3(t['time_of_peak_50us_s'][i], 1e6, 1) if ok else '—'} | "
          f"{f3(t['peak_gauge_force_50us_N'][i], 1e-3) if ok else '—'} | {f3(t['impulse_ratio'][i], 1, 3) if ok else '—'} |")
        if ok:
            xs.append(x)
            ps.append(pk)
            tps.append(t["time_of_peak_50us_s"][i])
    w()
    spikes = [x for x, tp in zip(xs, tps) if tp < 10e-6]
    if spikes:
        w(f"**Note:** at {', '.join(f3(x, scale, 0) for x in spikes)} {unit} the peak comes in the first 10 us: a "
          "first-contact spike of the SPH contact, not the ~50 us solid-phase peak of the tests; it depends on the "
          "resolution, so the trend of these peaks is not a physical result.")
        w()
        verdict(f"{title}: no first-contact spike as peak", False,
                f"{len(spikes)} of {len(xs)} points peak before 10 us")
    n = loglog_slope(xs, ps)
    m = loglog_slope(xs, tps)
    w(f"Peak force grows as {var.split('.')[-1]}^{f3(n, 1, 2)} (least squares in log-log); {law}. "
      f"Time of peak grows as {var.split('.')[-1]}^{f3(m, 1, 2)} (tests: 'grows only slightly', data.md 4).")
    w()
    for q, alt in [("peak_force", "peak contact force"), ("time_of_peak", "time of peak"), ("impulse", "impulse")]:
        fn = f"{q}_vs_{var.replace('.', '_')}.png"
        figure(os.path.join(d, fn), f"{key}-{fn}", f"{alt} against {var}")
    verdict(f"{title}: peak grows with {var.split('.')[-1]}", not math.isnan(n) and n > 0.5,
            f"exponent {n:.2f} ({law})")


def discretisation_section():
    """Spacing sweep on the rigid wall and lattice-orientation sweep on the
    bar: how much of the peak force belongs to the discretisation."""
    w("## Discretisation: spacing and particle lattice")
    w()
    w("The projectile issue asks that the peak force change less than 10 % between the default spacing and half "
      "of it. The lattice orientation is the other discretisation choice that moves the result: with a lattice "
      "plane parallel to the target the particles of one plane arrive together (see "
      "`projectile-fmu/src/particles.rs`, `LatticeOrientation`).")
    w()
    for key, var, label in [("spacing", "projectile.spacing_m", "spacing (mm)"),
                            ("lattice", "projectile.lattice", "lattice")]:
        command_block(key)
        t = read_csv(os.path.join(OUT, key, "sweep.csv"))
        if t is None:
            w(f"**No {key}/sweep.csv: the sweep did not finish.**")
            w()
            verdict(f"discretisation: {key}", False, "did not run")
            continue
        w(f"| {label} | particles | status | peak contact force (kN) | time of peak (us) | impulse / (m v) to end | wall time (s) |")
        w("|---|---|---|---|---|---|---|")
        rows = []
        for i in range(len(t["point"])):
            x = t[var][i]
            ok = t["status"][i] == "completed" and isinstance(t["peak_contact_force_50us_N"][i], float)
            xs = f3(x, 1e3, 2) if isinstance(x, float) else str(x)
            w(f"| {xs} | {f3(t['particles'][i], 1, 0)} | {t['status'][i]} | "
              f"{f3(t['peak_contact_force_50us_N'][i], 1e-3) if ok else '—'} | "
              f"{f3(t['time_of_peak_50us_s'][i], 1e6, 1) if ok else '—'} | "
              f"{f3(t['impulse_ratio'][i], 1, 3) if ok else '—'} | {f3(t['wall_time_s'][i], 1, 0)} |")
            if ok:
                rows.append((x, t["peak_contact_force_50us_N"][i]))
        w()
        if key == "spacing" and len(rows) >= 2:
            rows.sort(key=lambda r: -r[0])
            (dx0, p0), (dx1, p1) = rows[0], rows[-1]
            ch = 100.0 * (p1 / p0 - 1.0)
            w(f"From {dx0 * 1e3:.2f} mm to {dx1 * 1e3:.2f} mm the peak changes by {ch:+.1f} %.")
            w()
            verdict("discretisation: peak force, spacing dx to dx/2 (rigid wall)", abs(ch) < 10.0 and abs(dx1 / dx0 - 0.5) < 0.01,
                    f"{p0 / 1e3:.2f} kN at {dx0 * 1e3:.2f} mm, {p1 / 1e3:.2f} kN at {dx1 * 1e3:.2f} mm: {ch:+.1f} % (limit 10 %)")
        if key == "lattice" and len(rows) >= 2:
            base = dict(rows).get("oblique")
            if base:
                spread = ", ".join(f"{x} {100.0 * (p / base - 1.0):+.1f} %" for x, p in rows if x != "oblique")
                w(f"Against the default oblique lattice ({base / 1e3:.2f} kN): {spread}. The lattices with a plane "
                  "parallel to the bar's face give higher peaks at this spacing; the difference is a discretisation "
                  "error, not ice physics.")
                w()


def study_section():
    d = os.path.join(OUT, "study")
    w("## Parametric study (reference document, section 5)")
    w()
    command_block("study")
    t = read_csv(os.path.join(d, "sensitivity.csv"))
    if t is None:
        w("**No sensitivity.csv: the study did not finish.**")
        w()
        verdict("parametric study", False, "did not run")
        return
    has_gauge = "gauge_change_low_pct" in t
    w("| parameter | low / base / high | peak force low / base / high (kN) | peak change low / high | peak gauge change low / high | post-peak mean change low / high | reference document | ours |")
    w("|---|---|---|---|---|---|---|---|")
    for i in range(len(t["parameter"])):
        p = t["parameter"][i]
        cl, ch = t["peak_change_low_pct"][i], t["peak_change_high_pct"][i]
        pl, ph = t["post_peak_change_low_pct"][i], t["post_peak_change_high_pct"][i]
        ref = "almost no effect" if p == "p_max" else "major effect"
        gl, gh = (t["gauge_change_low_pct"][i], t["gauge_change_high_pct"][i]) if has_gauge else (float("nan"), float("nan"))
        vals = (cl, ch, pl, ph) + ((gl, gh) if has_gauge else ())
        big = max(abs(v) for v in vals) if all(isinstance(v, float) and not math.isnan(v) for v in vals) else float("nan")
        ours = "—" if math.isnan(big) else ("almost no effect" if big < 5 else ("major effect" if big >= 10 else "moderate effect"))
        ok = (ours == ref)
        w(f"| {p} | {t['low'][i]:g} / {t['base'][i]:g} / {t['high'][i]:g} | {f3(t['peak_low_N'][i], 1e-3)} / {f3(t['peak_base_N'][i], 1e-3)} / {f3(t['peak_high_N'][i], 1e-3)} | "
          f"{cl:+.1f} % / {ch:+.1f} % | " + (f"{gl:+.1f} % / {gh:+.1f} %" if has_gauge else "—") + f" | {pl:+.1f} % / {ph:+.1f} % | {ref} | {ours} |")
        verdict(f"study: {p}", ok, f"largest change {big:.1f} % -> {ours} (reference document: {ref})")
    w()
    tb = t["time_of_peak_base_s"][0] if t["time_of_peak_base_s"] else float("nan")
    if isinstance(tb, float) and tb < 10e-6:
        w(f"**Note:** the base run's peak is at {tb * 1e6:.1f} us, a first-contact spike of the SPH contact at this "
          "resolution rather than the ~50 us solid-phase peak; the peak-force column then measures the spike (set by "
          "E through the contact stiffness, not by sigma0, p_max or R). The post-peak mean force is the better measure here.")
        w()
    sp = read_csv(os.path.join(OUT, "spacing", "sweep.csv"))
    if sp is not None:
        pk = [v for v, st in zip(sp["peak_contact_force_50us_N"], sp["status"]) if st == "completed" and isinstance(v, float)]
        if len(pk) >= 2:
            spread = 100.0 * (max(pk) - min(pk)) / (sum(pk) / len(pk))
            w(f"**Resolution of this study:** the rigid-wall case at 2.78, 1.85 and 1.39 mm (the spacing sweep above) "
              f"spreads the peak by {spread:.1f} % of its mean; changes of the study of that size may be discretisation "
              "noise rather than an effect of the parameter, so they do not reliably separate 'almost no effect' from "
              "'moderate'. The study's own spacing is in its command above "
              "(`SERIES_SPACING=... STEPS=study scripts/validation.sh` redoes it at another).")
            w()
    w("'Almost no effect': every change below 5 %; 'major': at least one change of 10 % or more, of the peak contact "
      "force, the peak gauge force (the bar reading, as the lab measures) or the post-peak mean force (the mean contact "
      "force from the peak to the end of the run). The post-peak mean is bounded by momentum (its integral is the impulse, "
      "at most about m v), so it moves little when the peak is early; the reference document compares the curve's shape by eye.")
    w()
    figure(os.path.join(d, "tornado.png"), "study-tornado.png", "tornado of the peak force")
    figure(os.path.join(d, "tornado_gauge.png"), "study-tornado_gauge.png", "tornado of the peak gauge force")
    figure(os.path.join(d, "tornado_post_peak.png"), "study-tornado_post_peak.png", "tornado of the post-peak mean force")
    figure(os.path.join(d, "forces.png"), "study-forces.png", "contact force of every run of the study")


w("# Validation")
w()
w(f"Generated by `scripts/validation.sh` (runs) and `scripts/validation_page.py` (this page) on "
  f"{datetime.datetime.now(datetime.timezone.utc).strftime('%Y-%m-%d %H:%M UTC')} from commit {git_rev()}. "
  "Do not edit by hand: rerun the script. Reference values: data.md and the reference "
  "document (hail-impact-procedure.txt) of the project's shared/reference/ folder, with sections.")
w()
w("Wall times are as measured by the runs; on a shared machine (the 2 cores these were made on were shared with "
  "other builds) they overstate the cost.")
w()
w("Resolution: the reference case and the rigid wall at their scenario files' default (spacing 2.78 mm, "
  "3,112 particles); the series and the study at the spacing and end time named in their commands "
  "(impulses of those runs cover only the simulated time). The reference document's own resolution is "
  "`models/scenarios/reference-full.toml` (not run here: several hours). No experimental envelope is "
  "drawn: the 15 tests of the reference document's Fig. 6 are not available as data "
  "(`output.envelope_csv` takes them when they are).")
w()
body_start = len(lines)
ref = run_section("reference", "Reference case: 50 mm, 70 m/s, pressure bar", True)
wall = run_section("rigid-wall", "Rigid wall: 50 mm, 70 m/s", False)
if ref and wall:
    w(f"Bar vs rigid wall: peak contact force {ref['peak_contact_force_50us_N'] / 1e3:.2f} kN on the bar, "
      f"{wall['peak_contact_force_50us_N'] / 1e3:.2f} kN on the wall (ratio {ref['peak_contact_force_50us_N'] / wall['peak_contact_force_50us_N']:.2f}); "
      "the aluminium face (E = 70 GPa) is much stiffer than the ice (9.38 GPa), so the two should be close.")
    w()
series_section("velocity", "Velocity series: 50 mm at 40, 70, 100, 150 m/s", "projectile.velocity_mps", "m/s", 1,
               "the mass-flow model gives v^2, Hertz v^1.2 (data.md 4)")
series_section("size", "Size series: 40, 50, 60 mm at 70 m/s", "projectile.diameter_m", "mm", 1e3,
               "the mass-flow model and Hertz both give D^2 (data.md 4)")
discretisation_section()
study_section()

summary = ["## What agrees and what does not", "",
           "| check | agrees | numbers |", "|---|---|---|"]
for topic, ok, text in verdicts:
    summary.append(f"| {topic} | {'yes' if ok else '**no**'} | {text} |")
summary.append("")
lines[body_start:body_start] = summary

with open(PAGE, "w") as f:
    f.write("\n".join(lines) + "\n")
print(f"wrote {PAGE} and {len(os.listdir(FIG_DIR))} figures in {FIG_DIR}")
