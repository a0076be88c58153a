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
import tomllib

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
    """ok: True / False, or None for a statement this page cannot check."""
    verdicts.append((topic, ok, text))


def missing_verdict(key, topic):
    """A step with no result: not checked when it was not run in this
    regeneration (no NAME.cmd), a failure when it ran and did not finish."""
    if step_info(key)[0] is None:
        verdict(topic, None, "not run in this regeneration (step not in STEPS)")
    else:
        verdict(topic, False, "ran but did not finish")


# ---------------------------------------------------------------------------
# Band-limited force histories (moving means), as master/src/figures.rs
# `band_limited_peak` computes the summary.json *_50us_* peaks: a window of
# round(W / dt) samples, its time the centre of the window.

BANDS = (10e-6, 20e-6, 50e-6)


def moving_mean(t, y, width):
    """(centre times, means) of the moving mean of y over `width` seconds."""
    if len(t) < 2:
        return [], []
    dt = t[1] - t[0]
    w = max(1, int(round(width / dt)))
    if w > len(y):
        return [], []
    tc, m = [], []
    acc = sum(y[:w])
    for j in range(len(y) - w + 1):
        if j > 0:
            acc += y[j + w - 1] - y[j - 1]
        tc.append(t[j] + 0.5 * (w - 1) * dt)
        m.append(acc / w)
    return tc, m


def band_max(t, y, width):
    tc, m = moving_mean(t, y, width)
    if not m:
        return float("nan"), float("nan")
    k = max(range(len(m)), key=lambda i: (m[i], -i))
    return m[k], tc[k]


def interp(xs, ys, x):
    if not xs or x < xs[0] or x > xs[-1]:
        return float("nan")
    lo, hi = 0, len(xs) - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if xs[mid] <= x:
            lo = mid
        else:
            hi = mid
    if xs[hi] == xs[lo]:
        return ys[lo]
    a = (x - xs[lo]) / (xs[hi] - xs[lo])
    return ys[lo] + a * (ys[hi] - ys[lo])


def decay_ratio(t, y, width=20e-6, later=50e-6):
    """The band's value `later` after its maximum, over the maximum (the
    post-peak decay; docs/solid-phase-fe.md reports 0.40 for the converged FE)."""
    tc, m = moving_mean(t, y, width)
    if not m:
        return float("nan")
    fmax, tmax = band_max(t, y, width)
    return interp(tc, m, tmax + later) / fmax if fmax > 0 else float("nan")


def first_contact_s(run_dir):
    """gap / v of the run's scenario (0 for the FE stone, whose clock starts at contact)."""
    try:
        with open(os.path.join(run_dir, "scenario.toml"), "rb") as f:
            sc = tomllib.load(f)
        pr = sc.get("projectile", {})
        return float(pr.get("gap_m", 0.0)) / float(pr["velocity_mps"])
    except (OSError, KeyError, ValueError, ZeroDivisionError, tomllib.TOMLDecodeError):
        return 0.0


class History:
    """A contact force history and failed fraction, times after first contact."""

    def __init__(self, label, run_dir, kind):
        self.label, self.dir, self.kind = label, run_dir, kind
        self.ok = False
        if kind == "fe":
            f = read_csv(os.path.join(run_dir, "forces.csv"))
            g = read_csv(os.path.join(run_dir, "failure.csv"))
            s = load_json(os.path.join(run_dir, "summary.json"))
            if not f or not g or not s:
                return
            self.t0 = 0.0
            # the FE record starts at dt_out: prepend t = 0 (no contact yet)
            self.t = [0.0] + f["time_s"]
            self.f = [0.0] + f["contact_force_N"]
            self.ft = [0.0] + g["time_s"]
            self.ff = [0.0] + g["failed_volume_fraction"]
            self.size = f"{s['elements']:,} elements ({s['symmetry']}, n = {s['divisions']})"
            self.impulse_ratio = s.get("impulse_ratio")
            self.status = s.get("status")
        else:
            f = read_csv(os.path.join(run_dir, "forces.csv"))
            s = load_json(os.path.join(run_dir, "summary.json"))
            if not f or not s:
                return
            self.t0 = first_contact_s(run_dir)
            self.t = [x - self.t0 for x in f["time_s"]]
            self.f = f["contact_force_N"]
            self.ft = self.t
            self.ff = f.get("failed_fraction") or []
            self.size = f"{s['particles']:,} particles"
            self.impulse_ratio = s.get("impulse_ratio")
            self.status = s.get("status")
        self.end = self.t[-1]
        self.ok = self.status == "completed"

    def failed_at(self, x):
        return interp(self.ft, self.ff, x) if self.ff else float("nan")


# ---------------------------------------------------------------------------
# Figures as SVG (standard library only: no plotting package is assumed).

COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf", "#7f7f7f"]


def nice_ticks(lo, hi, n=6):
    span = hi - lo
    if span <= 0:
        return [lo]
    raw = span / n
    mag = 10 ** math.floor(math.log10(raw))
    step = min((m * mag for m in (1, 2, 2.5, 5, 10) if m * mag >= raw), default=10 * mag)
    k0 = math.ceil(lo / step - 1e-9)
    out = []
    k = k0
    while k * step <= hi + 1e-9 * step:
        out.append(k * step)
        k += 1
    return out


def svg_plot(name, title, xlabel, ylabel, series, xlim, ylim=None):
    """series: (label, xs, ys, colour, stroke width, dash). Writes FIG_DIR/name."""
    W, H, L, R, T, B = 900, 440, 70, 270, 40, 50
    pw, ph = W - L - R, H - T - B
    x0, x1 = xlim
    if ylim is None:
        ys = [y for _, xs, yv, *_ in series for x, y in zip(xs, yv) if x0 <= x <= x1 and not math.isnan(y)]
        ylim = (min(0.0, min(ys, default=0.0)), max(ys, default=1.0) * 1.05 or 1.0)
    y0, y1 = ylim
    X = lambda x: L + (x - x0) / (x1 - x0) * pw
    Y = lambda y: T + ph - (y - y0) / (y1 - y0) * ph
    o = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" viewBox="0 0 {W} {H}" font-family="sans-serif" font-size="12">',
         f'<rect width="{W}" height="{H}" fill="white"/>',
         f'<text x="{L + pw / 2}" y="22" text-anchor="middle" font-size="14">{title}</text>']
    for xt in nice_ticks(x0, x1):
        o.append(f'<line x1="{X(xt):.1f}" y1="{T}" x2="{X(xt):.1f}" y2="{T + ph}" stroke="#e6e6e6"/>')
        o.append(f'<text x="{X(xt):.1f}" y="{T + ph + 16}" text-anchor="middle">{xt:g}</text>')
    for yt in nice_ticks(y0, y1):
        o.append(f'<line x1="{L}" y1="{Y(yt):.1f}" x2="{L + pw}" y2="{Y(yt):.1f}" stroke="#e6e6e6"/>')
        o.append(f'<text x="{L - 6}" y="{Y(yt) + 4:.1f}" text-anchor="end">{yt:g}</text>')
    o.append(f'<rect x="{L}" y="{T}" width="{pw}" height="{ph}" fill="none" stroke="black"/>')
    o.append(f'<text x="{L + pw / 2}" y="{H - 12}" text-anchor="middle">{xlabel}</text>')
    o.append(f'<text transform="translate(18,{T + ph / 2}) rotate(-90)" text-anchor="middle">{ylabel}</text>')
    o.append(f'<clipPath id="c"><rect x="{L}" y="{T}" width="{pw}" height="{ph}"/></clipPath>')
    for i, (label, xs, yv, col, sw, dash) in enumerate(series):
        pts = " ".join(f"{X(x):.1f},{Y(y):.1f}" for x, y in zip(xs, yv) if x0 <= x <= x1 and not math.isnan(y))
        da = f' stroke-dasharray="{dash}"' if dash else ""
        o.append(f'<polyline clip-path="url(#c)" fill="none" stroke="{col}" stroke-width="{sw}"{da} points="{pts}"/>')
        ly = T + 14 + 18 * i
        o.append(f'<line x1="{L + pw + 10}" y1="{ly - 4}" x2="{L + pw + 34}" y2="{ly - 4}" stroke="{col}" stroke-width="{max(sw, 1.5)}"{da}/>')
        o.append(f'<text x="{L + pw + 38}" y="{ly}">{label}</text>')
    o.append("</svg>")
    with open(os.path.join(FIG_DIR, name), "w") as f:
        f.write("\n".join(o) + "\n")
    rel = os.path.relpath(os.path.join(FIG_DIR, name), os.path.dirname(PAGE))
    w(f"![{title}]({rel})")
    w()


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
        missing_verdict(key, title)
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
      f"Time of peak scales as {var.split('.')[-1]}^{f3(m, 1, 2)} (tests: 'grows only slightly', data.md 4).")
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
            missing_verdict(key, f"discretisation: {key}")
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
            shape = []
            for v, dd in sweep_cases("spacing"):
                h = History(v, dd, "sph")
                if h.ok:
                    q, u = band_max(h.t, h.f, 20e-6)
                    shape.append(f"{float(v) * 1e3:.2f} mm: {q / 1e3:.2f} kN at {u * 1e6:.0f} us, failed {h.failed_at(20e-6):.2f} at 20 us")
            if shape:
                w("The shape at each spacing: the 20 us-band maximum and the failed fraction "
                  "20 us after contact (" + "; ".join(shape) + "). See the band section above.")
                w()
            tp = {x: tt for x, tt in zip(t[var], t["time_of_peak_50us_s"]) if isinstance(tt, float)}
            verdict("discretisation: peak force, spacing dx to dx/2 (rigid wall)", abs(ch) < 10.0 and abs(dx1 / dx0 - 0.5) < 0.01,
                    f"{p0 / 1e3:.2f} kN at {dx0 * 1e3:.2f} mm, {p1 / 1e3:.2f} kN at {dx1 * 1e3:.2f} mm: {ch:+.1f} % (limit 10 %); "
                    "the peak's time " + ("moves by more than 10 %" if abs(tp.get(dx1, 0) / tp.get(dx0, 1) - 1) > 0.1 else "moves by less than 10 %") +
                    f": {tp.get(dx0, float('nan')) * 1e6:.0f} -> {tp.get(dx1, float('nan')) * 1e6:.0f} us (the band section)")
        if key == "lattice" and len(rows) >= 2:
            base = dict(rows).get("oblique")
            if base:
                spread = ", ".join(f"{x} {100.0 * (p / base - 1.0):+.1f} %" for x, p in rows if x != "oblique")
                others = [p for x, p in rows if x != "oblique"]
                trend = ("The lattices with a plane parallel to the bar's face give higher peaks at this spacing"
                         if others and all(p > base for p in others) else
                         "The lattices do not all move the peak the same way at this spacing")
                w(f"Against the default oblique lattice ({base / 1e3:.2f} kN): {spread}. {trend}; the difference is a "
                  "discretisation error, not ice physics.")
                w()


# ---------------------------------------------------------------------------
# The force history in bands, the continuum FE stone and the criteria.

SOLID_FE_DOC = "[docs/solid-phase-fe.md](solid-phase-fe.md)"
SOLID_SPH_DOC = "[docs/solid-phase.md](solid-phase.md)"


def sweep_cases(key):
    """(value string, case dir) of a sweep's cases, in plan order."""
    d = os.path.join(OUT, key)
    out = []
    try:
        names = sorted(os.listdir(d))
    except OSError:
        return out
    for n in names:
        if os.path.isdir(os.path.join(d, n)) and "=" in n and n[:2].isdigit():
            out.append((n.split("=", 1)[1], os.path.join(d, n)))
    return out


def all_histories():
    hs = [History("SPH, bar, 2.78 mm (README case)", os.path.join(OUT, "reference"), "sph"),
          History("SPH, wall, 2.78 mm", os.path.join(OUT, "rigid-wall"), "sph")]
    for v, d in sweep_cases("spacing"):
        if abs(float(v) - 0.00278) > 1e-6:
            hs.append(History(f"SPH, wall, {float(v) * 1e3:.2f} mm", d, "sph"))
    hs.append(History("SPH, wall, fine", os.path.join(OUT, "fine"), "sph"))
    if hs[-1].ok:
        sc = load_json(os.path.join(OUT, "fine", "summary.json")) or {}
        hs[-1].label = f"SPH, wall, {sc.get('particles', 0):,} particles"
        try:
            with open(os.path.join(OUT, "fine", "scenario.toml"), "rb") as f:
                hs[-1].label = f"SPH, wall, {tomllib.load(f)['projectile']['spacing_m'] * 1e3:.3f} mm"
        except (OSError, KeyError, tomllib.TOMLDecodeError):
            pass
    for key in ("solid-fe", "solid-fe-fine"):
        h = History("FE", os.path.join(OUT, key), "fe")
        if h.ok:
            s = load_json(os.path.join(OUT, key, "summary.json"))
            h.label = f"FE, wall, n = {s['divisions']} quarter"
        hs.append(h)
    return [h for h in hs if h.ok]


def finest_sph(hs):
    wall = [h for h in hs if h.kind == "sph" and "wall" in h.label]
    return max(wall, key=lambda h: int(h.size.split()[0].replace(",", ""))) if wall else None


def finest_fe(hs):
    fe = [h for h in hs if h.kind == "fe"]
    return max(fe, key=lambda h: int(h.size.split()[0].replace(",", ""))) if fe else None


def bands_section(hs):
    w("## The force history in bands, against the reference's statements")
    w()
    w("The contact force of the SPH runs above and of the spacing sweep (rigid wall, 2.78 mm to 1.39 mm = dx/2), "
      "and of the continuum model solved in explicit FE (`hail solid-fe`, next section), as moving means over 10, "
      "20 and 50 us (the band-limited force: the 50 us band is the project's \"peak force\", summary.json "
      "`*_50us_*`; a pressure bar does not transmit the few-microsecond spikes of the raw SPH force). "
      "**Times here are after first contact** (t - gap / v: the scenarios start the stone 0.2 mm from the target, "
      "2.9 us at 70 m/s; the tables above count from the start of the run). First contact is the lowest particle's "
      "contact skin reaching the target: with the particle lattices (the default oblique one) the sphere the particles "
      "fill reaches it 0.26-0.47 spacings later (18.5 us at 2.78 mm, 2.7 us at 0.555 mm at 70 m/s; "
      "[solid-phase.md](solid-phase.md) section 12), so the lattice runs' times here start that much before the FE "
      "stone's, whose pole node touches at its t = 0 (a shift that leaves every verdict below unchanged). Post-peak decay: the 20 us band "
      "50 us after its maximum, over the maximum. Failed fraction: forces.csv `failed_fraction` (SPH: failed "
      "particles / particles, equal masses) and failure.csv (FE: failed volume fraction).")
    w()
    fine = os.path.join(OUT, "fine", "summary.json")
    if not os.path.isfile(fine):
        w("The rigid wall at 0.926 mm (82,712 particles) is not run in this regeneration (`FINE_SPACING=0.000926` "
          "adds it: about 15 min of 2 idle cores, far more on the loaded machine above); its solid phase (quarter model, to 50 us) is in {SOLID_FE_DOC}, "
          "section \"SPH against the converged FE\".")
        w()
    if not hs:
        w("**No run finished: nothing to tabulate.**")
        w()
        return
    # The bands here must be master's (figures::band_limited_peak): the 50 us band maximum of every SPH run
    # against its summary.json, to round-off.
    bad = []
    for h in hs:
        sj = load_json(os.path.join(h.dir, "summary.json")) if h.kind == "sph" else None
        if sj and sj.get("peak_contact_force_50us_N") is not None:
            p50, t50 = band_max(h.t, h.f, 50e-6)
            if abs(p50 / sj["peak_contact_force_50us_N"] - 1) > 1e-9 or abs(t50 + h.t0 - sj["time_of_peak_50us_s"]) > 1e-9:
                bad.append(h.label)
    verdict("band computation of this page = summary.json's 50 us peak", not bad,
            "mismatch for " + ", ".join(bad) if bad else
            f"the 50 us band maximum and its time of every SPH run here equal summary.json's to 1e-9 ({sum(1 for h in hs if h.kind == 'sph')} runs)")
    w("| run | size | record | 50 us peak | 20 us max | 10 us max | decay (20 us band, +50 us / max) | failed at 10 / 20 / 30 / 40 / 50 us | failed at the 20 us max |")
    w("|---|---|---|---|---|---|---|---|---|")
    for h in hs:
        p50, t50 = band_max(h.t, h.f, 50e-6)
        p20, t20 = band_max(h.t, h.f, 20e-6)
        p10, t10 = band_max(h.t, h.f, 10e-6)
        dec = decay_ratio(h.t, h.f)
        ffs = " / ".join(f3(h.failed_at(x * 1e-6), 1, 2) for x in (10, 20, 30, 40, 50))
        w(f"| {h.label} | {h.size} | {f3(h.end, 1e6, 0)} us | {f3(p50, 1e-3, 2)} kN at {f3(t50, 1e6, 1)} us | "
          f"{f3(p20, 1e-3, 2)} kN at {f3(t20, 1e6, 1)} us | {f3(p10, 1e-3, 2)} kN at {f3(t10, 1e6, 1)} us | "
          f"{f3(dec, 1, 2)} | {ffs} | {f3(h.failed_at(t20), 1, 2)} |")
    w()
    # figures: the bands of the reference case, the finest SPH and the finest FE; then all 20 us bands
    picks = [hs[0]] + [h for h in (finest_sph(hs), finest_fe(hs)) if h is not None and h is not hs[0]]
    for h in picks:
        ser = [("raw", h.t, [x * 1e-3 for x in h.f], "#bbbbbb", 0.8, None)]
        for (wd, col) in zip(BANDS, ("#1f77b4", "#d62728", "#2ca02c")):
            tc, m = moving_mean(h.t, h.f, wd)
            ser.append((f"{wd * 1e6:.0f} us band", [x * 1e6 for x in tc], [x * 1e-3 for x in m], col, 1.8, None))
        ser[0] = ("raw", [x * 1e6 for x in h.t], ser[0][2], "#bbbbbb", 0.8, None)
        slug = "".join(c if c.isalnum() else "-" for c in h.label.lower()).strip("-")
        while "--" in slug:
            slug = slug.replace("--", "-")
        svg_plot(f"bands-{slug}.svg", f"{h.label}: contact force in bands", "time after first contact (us)",
                 "force (kN)", ser, (0, min(h.end * 1e6, 400)),
                 (0, max(band_max(h.t, h.f, 10e-6)[0] * 1.3e-3, 1.0)))
    ser = []
    for i, h in enumerate(hs):
        tc, m = moving_mean(h.t, h.f, 20e-6)
        ser.append((h.label, [x * 1e6 for x in tc], [x * 1e-3 for x in m], COLOURS[i % len(COLOURS)],
                    2.0 if h.kind == "fe" else 1.4, "6,3" if h.kind == "fe" else None))
    svg_plot("bands-20us-all.svg", "20 us band of the contact force", "time after first contact (us)", "force (kN)",
             ser, (0, 400))
    ser = [(h.label, [x * 1e6 for x in h.ft], h.ff, COLOURS[i % len(COLOURS)], 2.0 if h.kind == "fe" else 1.4,
            "6,3" if h.kind == "fe" else None) for i, h in enumerate(hs) if h.ff]
    svg_plot("failed-fraction.svg", "failed fraction of the stone", "time after first contact (us)",
             "failed fraction", ser, (0, 120), (0, 1.05))

    # against the reference's statements
    sph, fe = finest_sph(hs), finest_fe(hs)
    w("Against the reference document:")
    w()
    # every SPH run and the finest FE mesh (the coarse FE mesh is in the table above, not judged)
    cols = [h for h in hs if h.kind == "sph"] + ([fe] if fe else [])
    w("| statement (reference document) | criterion here | " + " | ".join(h.label for h in cols) + " |")
    w("|---|---|" + "---|" * len(cols))
    row_max = []
    row_dec = []
    row_crk = []
    for h in cols:
        p20, t20 = band_max(h.t, h.f, 20e-6)
        dec = decay_ratio(h.t, h.f)
        row_max.append(f"{f3(t20, 1e6, 1)} us ({f3(p20, 1e-3, 2)} kN)")
        row_dec.append(f3(dec, 1, 2))
        row_crk.append(f3(h.failed_at(t20), 1, 2))
        tag = h.label
        verdict(f"{tag}: maximum near 50 us (20 us band)", 30e-6 <= t20 <= 100e-6,
                f"20 us band maximum {p20 / 1e3:.2f} kN at {t20 * 1e6:.1f} us after contact (reference document 3.1: "
                "the force rises for about 50 us; criterion 30-100 us, issue 14)")
        verdict(f"{tag}: decay after the maximum", (not math.isnan(dec)) and dec < 0.8,
                f"20 us band 50 us after the maximum = {dec:.2f} of it (reference document 3.1 / Fig. 6: the force decays "
                "while the fragments flow; criterion < 0.8)" if not math.isnan(dec) else "record too short after the maximum")
    w(f"| \"During the first 50 us the impact force increases and reaches several kilo-Newtons\" (3.1) | 20 us band maximum within 30-100 us (issue 14) | " + " | ".join(row_max) + " |")
    w(f"| \"When the maximum impact force is reached, the hailstone is multi-cracked\" (3.1) | failed fraction at the 20 us maximum (not a pass/fail: 'multi-cracked' is not a number) | " + " | ".join(row_crk) + " |")
    w(f"| after the peak the numerical curve \"represents well\" the tests' decay (4, Fig. 6) | 20 us band 50 us after its maximum / maximum < 0.8 | " + " | ".join(row_dec) + " |")
    w("| impulse / (m v): 0.8-1.12 in 149 Hopkinson-bar tests (data.md 4) | over a record of at least 2 R / v = 0.71 ms, the mass-flow crush time (else partial, in brackets) | " + " | ".join(
        (f"{h.impulse_ratio:.3f}" if h.end >= 0.99 * 0.05 / 70 else f"({h.impulse_ratio:.3f} to {h.end * 1e6:.0f} us)")
        if h.impulse_ratio is not None else "—" for h in cols) + " |")
    w("| \"The peak force is underestimated by 18% to 30%\" (4) | not checkable: the tests' envelope (Fig. 6) is not available as data | " + " | ".join("—" for _ in cols) + " |")
    w()
    verdict("peak 18-30 % under the tests", None,
            "not checkable: the 15 tests of the reference document's Fig. 6 are not available as data (output.envelope_csv takes them)")
    if sph and fe:
        s20, f20 = sph.failed_at(20e-6), fe.failed_at(20e-6)
        s_t20 = band_max(sph.t, sph.f, 20e-6)[1]
        f_p20, f_t20 = band_max(fe.t, fe.f, 20e-6)
        sm = [interp(*moving_mean(sph.t, sph.f, 10e-6), x) for x in (20e-6, 40e-6)]
        fm = [interp(*moving_mean(fe.t, fe.f, 10e-6), x) for x in (20e-6, 40e-6)]
        f_dec = decay_ratio(fe.t, fe.f)
        fe_ok = 30e-6 <= f_t20 <= 100e-6 and f_dec < 0.8
        w(f"**Why the SPH disagrees, by measurement.** The continuum model itself, solved on the finest FE mesh here "
          f"({fe.label}), has its 20 us-band maximum at {f_t20 * 1e6:.0f} us and {f_dec:.2f} of it 50 us later: "
          + ("the reference's first observation holds for its own model. " if fe_ok else
             "the reference's first observation does not hold for this mesh either. ") + f"The SPH ({sph.label}) has failed {s20:.2f} of the stone 20 us after "
          f"contact where the FE has failed {f20:.2f}; its 10 us band at 20 / 40 us is {sm[0] / 1e3:.1f} / "
          f"{sm[1] / 1e3:.1f} kN against the FE's {fm[0] / 1e3:.1f} / {fm[1] / 1e3:.1f} kN, and its 20 us-band maximum "
          f"comes at {s_t20 * 1e6:.0f} us" + (", in the granular phase (the liquid-drop shape, data.md 4: an inviscid drop "
          "peaks at about 8.9 kN near 120 us). " if s_t20 > 100e-6 else ". ") +
          (f"Where the extra failure is: both fail first at the surface ring just outside the contact and the rear "
          f"cap at the reflection (13-17 us); the SPH fails the interior (the core r < 0.5 R: 0.89-0.94 by 20 us at "
          f"0.926 / 1.39 mm quarter, against 0.38 in the converged FE) and a failed interior carries no shear "
          f"({SOLID_FE_DOC}, \"SPH against the converged FE\" and \"Verdict\"). It is not the FE's bulk viscosity "
          f"(the inviscid FE converges toward the viscous one, not toward the SPH, same section), nor contact damping, "
          f"penalty stiffness, artificial stress, gradient correction, lattice or spacing, which move the SPH's "
          f"first failure by a few microseconds at most ({SOLID_SPH_DOC}, section 1). Why the SPH's interior fails "
          "more (the tension its core particles see against the FE elements at the same place) is not yet measured "
          f"({SOLID_FE_DOC}, \"What is not done\")." if s20 > f20 + 0.1 else
           "The SPH does not fail more of the stone than the FE here: the mechanism recorded in "
           f"{SOLID_FE_DOC} (\"SPH against the converged FE\") does not apply to these runs."))
        w()


def fe_section():
    w("## The continuum model, from the FE stone")
    w()
    w("The same Tippmann ice file solved by explicit FE (hexahedra; `fe::impact`, the quarter stone with two mirror "
      f"planes; what the model is and how it is verified: {SOLID_FE_DOC}) on the rigid wall, to 120 us. The numbers "
      "below are the runs' `summary.json` (`solid_phase`: failed volume fraction and the mean force over the "
      "preceding 10 us, every 10 us). n = 16 is the coarse mesh (CI-sized); the finest here is the mesh that "
      f"{SOLID_FE_DOC} (section \"Mesh convergence\") shows converged against n = 40 (failed fraction within 0.05, "
      "10 us force within 10 % at 10-50 us); n = 40 itself (about 17 min) is not rerun here.")
    w()
    runs = []
    for key in ("solid-fe", "solid-fe-fine"):
        command_block(key)
        s = load_json(os.path.join(OUT, key, "summary.json"))
        if s is None:
            w(f"**No {key}/summary.json: the run did not finish.**")
            w()
            continue
        if s.get("status") != "completed":
            w(f"> **INCOMPLETE** — status `{s.get('status')}`; numbers stop at {s.get('time_reached_s')} s.")
            w()
        runs.append((key, s))
    if not runs:
        return
    w("| time after contact | " + " | ".join(f"n = {s['divisions']} {s['symmetry']}: failed, 10 us mean force" for _, s in runs) + " |")
    w("|---|" + "---|" * len(runs))
    times = sorted({round(p["time_s"] * 1e6) for _, s in runs for p in s.get("solid_phase", [])})
    for tt in times:
        cells = []
        for _, s in runs:
            p = [q for q in s.get("solid_phase", []) if round(q["time_s"] * 1e6) == tt]
            cells.append(f"{p[0]['failed_volume_fraction']:.3f}, {p[0]['mean_force_10us_N'] / 1e3:.2f} kN" if p else "—")
        w(f"| {tt} us | " + " | ".join(cells) + " |")
    w()
    w("| quantity | " + " | ".join(f"n = {s['divisions']}" for _, s in runs) + " |")
    w("|---|" + "---|" * len(runs))
    w("| elements (quarter) | " + " | ".join(f"{s['elements']:,}" for _, s in runs) + " |")
    w("| 10 us peak | " + " | ".join(f"{s['peak_force_10us_N'] / 1e3:.2f} kN at {s['time_of_peak_10us_s'] * 1e6:.0f} us" for _, s in runs) + " |")
    w("| impulse / (m v) to 120 us | " + " | ".join(f"{s['impulse_ratio']:.3f}" for _, s in runs) + " |")
    ff = lambda s: s.get("first_failure") or {}
    w("| first failure | " + " | ".join(
        f"{ff(s).get('time_s', float('nan')) * 1e6:.2f} us, r/R {min(ff(s).get('r_over_radius') or [float('nan')]):.2f}, "
        f"polar {min(ff(s).get('polar_deg') or [float('nan')]):.0f} deg" for _, s in runs) + " |")
    w("| energy balance error | " + " | ".join(f"{s['energy_balance_error']:.1e}" for _, s in runs) + " |")
    w("| hourglass energy / initial kinetic | " + " | ".join(f"{s['hourglass_energy_fraction'] * 100:.1f} %" for _, s in runs) + " |")
    w()
    if len(runs) == 2:
        a, b = runs[0][1], runs[1][1]
        pa = {round(q["time_s"] * 1e6): q for q in a["solid_phase"]}
        pb = {round(q["time_s"] * 1e6): q for q in b["solid_phase"]}
        d20 = pb[20]["failed_volume_fraction"] - pa[20]["failed_volume_fraction"] if 20 in pa and 20 in pb else float("nan")
        w(f"From n = {a['divisions']} to n = {b['divisions']} the failed fraction at 20 us changes by {d20:+.3f}" +
          (": the coarse mesh fails far more of the interior before the rear reflection, the finer mesh "
           "much less" if b["divisions"] > a["divisions"] and d20 < -0.1 else "") +
          f" ({SOLID_FE_DOC}, \"Mesh convergence\", has the whole series to n = 48: n = 48 fails 0.06 less at 20 us and pushes 13-15 % harder than n = 40, "
          "so no mesh here is converged to 0.05 / 10 %). With the reference's zero bulk viscosity the n = 32 "
          "answer fails more (not converged at n = 32 / 40 / 48, moving the same way; same page, \"What the "
          "converged answer depends on\").")
        w()


def sweep_pair(key, var):
    """(base history, variant history, base summary, variant summary) of a 2-point sweep."""
    cs = sweep_cases(key)
    if len(cs) != 2:
        return None
    out = []
    for _, d in cs:
        h = History(key, d, "sph")
        s = load_json(os.path.join(d, "summary.json"))
        if not h.ok or s is None:
            return None
        out.append((h, s))
    return out


def fe_pair(key):
    b = History("FE base", os.path.join(OUT, "solid-fe-fine"), "fe")
    v = History("FE variant", os.path.join(OUT, key), "fe")
    if not b.ok or not v.ok:
        return None
    # the base over the variant's record (100 us), as docs/solid-phase-fe.md compares them
    n = sum(1 for x in b.t if x <= v.end + 1e-9)
    b.t, b.f = b.t[:n], b.f[:n]
    return b, v


def criteria_section():
    w("## Issue 14's three observations (\"Done when\")")
    w()
    w("The reference document's observations as issue 14 states them: the maximum near 50 us (20 us band within "
      "30-100 us) followed by decay; p_max x 10 changes the 50 us peak by less than 5 % (section 5: \"A variation of "
      "p_max has almost no effect on the model response\"); sigma0 x 2 by more than 10 % (\"The three others "
      "parameters have major effects\"). SPH: the reference case (bar) at the study's spacing, to the study's end "
      "time; FE: the finest quarter mesh of the previous section, to 100 us (the base over the same 100 us).")
    w()
    for key in ("pmax10", "sigma02", "solid-fe-pmax10", "solid-fe-sigma02"):
        command_block(key)
    w("| change | SPH: 50 us peak base -> variant | SPH: 20 us max base -> variant | FE: 50 us peak base -> variant | FE: 20 us max base -> variant | criterion |")
    w("|---|---|---|---|---|---|")
    for name, sk, fk, crit, test in [
            ("p_max x 10", "pmax10", "solid-fe-pmax10", "50 us peak change < 5 %", lambda c: abs(c) < 5),
            ("sigma0 x 2", "sigma02", "solid-fe-sigma02", "50 us peak change > 10 %", lambda c: abs(c) > 10)]:
        cells = []
        sp = sweep_pair(sk, None)
        for pair, who in ((sp and (sp[0][0], sp[1][0]), "SPH"), (fe_pair(fk), "FE")):
            if not pair:
                where = (f"not run here; the FE's at n = 32 quarter: {SOLID_FE_DOC}, \"The force history against the "
                         "reference's observations\"") if who == "FE" else "not run"
                cells += [where, "—"]
                verdict(f"{name} ({crit}), {who}", None, where)
                continue
            b, v = pair
            (pb, tb), (pv, tv) = band_max(b.t, b.f, 50e-6), band_max(v.t, v.f, 50e-6)
            (qb, ub), (qv, uv) = band_max(b.t, b.f, 20e-6), band_max(v.t, v.f, 20e-6)
            c50, c20 = 100 * (pv / pb - 1), 100 * (qv / qb - 1)
            cells.append(f"{pb / 1e3:.2f} kN ({tb * 1e6:.0f} us) -> {pv / 1e3:.2f} kN ({tv * 1e6:.0f} us): {c50:+.1f} %")
            cells.append(f"{qb / 1e3:.2f} kN ({ub * 1e6:.0f} us) -> {qv / 1e3:.2f} kN ({uv * 1e6:.0f} us): {c20:+.1f} %")
            label = "SPH, bar, study spacing" if who == "SPH" else "FE, finest quarter mesh"
            verdict(f"{name} ({crit}), {label}", test(c50),
                    f"50 us peak {c50:+.1f} %, 20 us max {c20:+.1f} % (time {ub * 1e6:.0f} -> {uv * 1e6:.0f} us)")
        w(f"| {name} | " + " | ".join(cells) + f" | {crit} |")
    w()
    # the failed fraction behind these changes, base -> variant, at 20 and 50 us after contact
    parts = []
    for name, sk, fk in (("p_max x 10", "pmax10", "solid-fe-pmax10"), ("sigma0 x 2", "sigma02", "solid-fe-sigma02")):
        sp = sweep_pair(sk, None)
        fp = fe_pair(fk)
        for who, pair in (("SPH", sp and (sp[0][0], sp[1][0])), ("FE", fp)):
            if pair:
                b, v = pair
                parts.append(f"{name}, {who}: {b.failed_at(20e-6):.2f} -> {v.failed_at(20e-6):.2f} at 20 us, "
                             f"{b.failed_at(50e-6):.2f} -> {v.failed_at(50e-6):.2f} at 50 us")
    if parts:
        w("Failed fraction, base -> variant: " + "; ".join(parts) + ".")
        w()
    w(f"In the FE stone p_max decides how much of the interior fails before the rear reflection: with p_max x 10 the "
      f"interior holds and the stone pushes harder for longer, which is why the model as written does not give the "
      f"reference's insensitivity to p_max ({SOLID_FE_DOC}, \"The force history against the reference's "
      "observations\").")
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
        missing_verdict("study", "parametric study")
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
    # the 20 us band maximum and its time, from every run's forces.csv
    def case_dir(label, side):
        for stem in (label, label.replace(" ", "_"), "".join(c if c.isalnum() or c in "._-" else "_" for c in label)):
            dd = os.path.join(d, f"{stem}-{side}")
            if os.path.isdir(dd):
                return dd
        return None

    base = History("base", os.path.join(d, "base"), "sph")
    if base.ok:
        qb, ub = band_max(base.t, base.f, 20e-6)
        w(f"The 20 us band (times after first contact; base: {qb / 1e3:.2f} kN at {ub * 1e6:.1f} us):")
        w()
        w("| parameter | 20 us max low / high (kN, at us) | change low / high | time of the 20 us max: shift low / high | reference document | ours (20 us max) |")
        w("|---|---|---|---|---|---|")
        for i in range(len(t["parameter"])):
            p = t["parameter"][i]
            hl = [History(side, case_dir(p, side) or "", "sph") for side in ("low", "high")]
            if not all(h.ok for h in hl):
                w(f"| {p} | not run | | | | |")
                continue
            mx = [band_max(h.t, h.f, 20e-6) for h in hl]
            ch = [100 * (q / qb - 1) for q, _ in mx]
            big = max(abs(c) for c in ch)
            ref = "almost no effect" if p == "p_max" else "major effect"
            ours = "almost no effect" if big < 5 else ("major effect" if big >= 10 else "moderate effect")
            w(f"| {p} | {mx[0][0] / 1e3:.2f} ({mx[0][1] * 1e6:.0f}) / {mx[1][0] / 1e3:.2f} ({mx[1][1] * 1e6:.0f}) | "
              f"{ch[0]:+.1f} % / {ch[1]:+.1f} % | {(mx[0][1] - ub) * 1e6:+.0f} / {(mx[1][1] - ub) * 1e6:+.0f} us | {ref} | {ours} |")
            verdict(f"study (20 us band max): {p}", ours == ref, f"largest change {big:.1f} % -> {ours} (reference document: {ref})")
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


def included_markdown(path, start, stop=None):
    """The lines of the hand-written page `path` (relative to the
    repository) from the first line starting with `start` up to the first
    later line starting with `stop` (or the end), with its relative links
    rewritten for this page's folder: the measured evidence is written once,
    in its own page, and quoted here, not copied by hand."""
    with open(path) as f:
        text = f.read().splitlines()
    try:
        i = next(k for k, x in enumerate(text) if x.startswith(start))
    except StopIteration:
        raise SystemExit(f"validation_page.py: {path} has no line starting with {start!r}")
    j = len(text)
    if stop is not None:
        j = next((k for k in range(i + 1, len(text)) if text[k].startswith(stop)), len(text))
    src = os.path.dirname(path)
    here = os.path.dirname(PAGE)

    def relink(line):
        out, k = [], 0
        while True:
            a = line.find("](", k)
            if a < 0:
                out.append(line[k:])
                return "".join(out)
            b = line.find(")", a + 2)
            if b < 0:
                out.append(line[k:])
                return "".join(out)
            target = line[a + 2:b]
            if "://" not in target and not target.startswith("#"):
                file, _, frag = target.partition("#")
                file = os.path.relpath(os.path.join(src, file), here)
                target = file + ("#" + frag if frag else "")
            out.append(line[k:a + 2] + target + ")")
            k = b + 1

    return [relink(x) for x in text[i:j]]


def variants_section():
    """The model variants measured beyond the reference (issue 14 items
    2 and 6): the summary of docs/solid-phase.md, quoted."""
    w("## The model variants measured beyond the reference")
    w()
    w("What each discretisation and ice-model variant does to the solid phase and to the reference's observations, "
      "as measured in [solid-phase.md](solid-phase.md) (every variant is selectable in the scenario; the defaults "
      "above are the reference's model). The summary of that page, quoted:")
    w()
    for x in included_markdown("docs/solid-phase.md", "- The first particles to fail", "All runs:"):
        w(x)
    w()


def plate_section():
    """The composite plate (issue 12): the status of docs/validation/plate.md,
    quoted, and a pointer to its measurements."""
    w("## Composite plate (issue 12)")
    w()
    w("The hailstone on a composite panel (`plate.fmu`, `models/scenarios/plate-reference.toml`): force and damage "
      "against velocity, the failure threshold energy against thickness against the literature, with commands and "
      "numbers, are in [validation/plate.md](validation/plate.md) (written by hand from the runs it names; the plate's "
      "model and element checks in [targets.md](targets.md)). Its status, quoted:")
    w()
    for x in included_markdown("docs/validation/plate.md", "**Status:", "## "):
        w(x)
    w()


w("# Validation")
w()
w(f"Generated by `scripts/validation.sh` (runs) and `scripts/validation_page.py` (this page) on "
  f"{datetime.datetime.now(datetime.timezone.utc).strftime('%Y-%m-%d %H:%M UTC')} from commit {git_rev()}. "
  "Do not edit by hand: rerun the script. Reference values: data.md and the reference "
  "document (hail-impact-procedure.txt) of the project's shared/reference/ folder, with sections.")
w()
w("Wall times are as measured by the runs; on a shared machine (the 2 cores these were made on were shared with "
  "other builds and a long niced run) they overstate the cost.")
try:
    with open(os.path.join(OUT, "machine.txt")) as fm:
        ml = [x.strip() for x in fm if x.strip()]
except OSError:
    ml = []
if ml:
    w()
    w("Machine load while the runs ran (OUT/machine.txt, one block per invocation of the script; a load average above "
      "the core count means the runs had less than the whole machine):")
    w()
    for x in ml:
        w(f"- {x}")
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
HISTS = all_histories()
bands_section(HISTS)
fe_section()
series_section("velocity", "Velocity series: 50 mm at 40, 70, 100, 150 m/s", "projectile.velocity_mps", "m/s", 1,
               "the mass-flow model gives v^2, Hertz v^1.2 (data.md 4)")
series_section("size", "Size series: 40, 50, 60 mm at 70 m/s", "projectile.diameter_m", "mm", 1e3,
               "the mass-flow model and Hertz both give D^2 (data.md 4)")
discretisation_section()
study_section()
criteria_section()
variants_section()
plate_section()

summary = ["## What agrees and what does not", "",
           "| check | agrees | numbers |", "|---|---|---|"]
for topic, ok, text in verdicts:
    summary.append(f"| {topic} | {'not checked' if ok is None else ('yes' if ok else '**no**')} | {text} |")
summary.append("")
lines[body_start:body_start] = summary

with open(PAGE, "w") as f:
    f.write("\n".join(lines) + "\n")
print(f"wrote {PAGE} and {len(os.listdir(FIG_DIR))} figures in {FIG_DIR}")
