#!/usr/bin/env python3
"""CTest tests of `dustwake plot`, `dustwake report` and `dustwake run --plot`.

    test_plots.py DUSTWAKE_BINARY WORK_DIR TEST

TEST is one of:
  run_plot   runs tests/plot/small_case.toml with `dustwake run --plot` into WORK_DIR/run
             (the fixture of the others) and checks that the figures were written
  figures    every figure of the run is a PNG of its stated size and not blank, and the data
             it drew (figures.json) spans what the run's own files hold
  skipped    figures whose inputs are absent are skipped and named; dust_population.csv and
             a summary with ground_effect, when present, give their figures
  report     the report of the run lists every SPEC 8.2 statement (the direct-entrainment
             ones from spec_8_2.md, one n/a row without it) and embeds the figures
  no_rotor   a run without a rotor plots and reports, skipping the rotor's figures
  errors     a missing run directory, a directory without summary.json, a malformed file and
             a Python without matplotlib give clear errors and their exit statuses
"""

import csv
import json
import math
import os
import re
import shutil
import struct
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
FIGURE_SIZE = (800, 600)   # tools/dustwake_plot.py FIGURE_SIZE_PX
PILOT_SIZE = (1000, 500)   # tools/dustwake_plot.py PILOT_SIZE_PX
PIXEL_VARIANCE_FLOOR = 1e-3  # of the grey level in [0, 1]; a blank canvas has 0
# The plotted extents (figures.json) against those computed here from the run's files: both
# read the same numbers, so they agree to rounding, 1e-6 of the range's magnitude. The time
# axes against summary.json's sim_time_s: within 1e-6 s (the CSV files keep 9 digits).
EXTENT_RTOL = 1e-6
TIME_TOL_S = 1e-6
BO105_RADIUS_M = 4.912     # SPEC 8.1, the rotor's default radius_m (small_case.toml sets none)
PILOT_FOV_DEG = (120.0, 60.0)  # SPEC 6a: the pilot's field of view, the default of the case

# The figures the small run must give: its output time is 0.15 s (snapshot at 0.153 s), it
# ends at 0.301 s, and two origins (entrained, placed) are in the air.
EXPECTED = [
    "wake_top.png", "wake_side.png", "groundwash_contour.png", "groundwash_profiles.png",
    "radial_velocity.png", "cloud_top_t0.153.png", "cloud_side_t0.153.png",
    "cloud_origin_t0.153.png", "cloud_top_end.png", "cloud_side_end.png",
    "cloud_origin_end.png", "dust_height_histogram_t0.153.png",
    "dust_speed_histogram_t0.153.png", "dust_mean_speed_histogram_t0.153.png",
    "dust_mean_height.png", "dust_mean_speed.png",
    "dust_mobilised_history.png", "trajectories.png", "mobilised_fraction.png",
    "pilot_view_t0.153.png", "pilot_view_t0.301.png",
]

# One phrase of every statement of SPEC 8.2, written from SPEC.md itself.
SPEC_8_2_PHRASES = [
    # Ground effect, Eq. 1, at the five heights
    "1.3333", "1.1250", "1.0667", "1.0286", "1.0159", "z/R = 0.5", "z/R = 2",
    # Groundwash
    "Very small under the disk", "about 32 m/s", "r/R = 1.5",
]
# The direct-entrainment statements: in the report only from the run's spec_8_2.md.
SPEC_8_2_DIRECT_PHRASES = [
    # Mobilisation
    "1 um: nothing mobilised at 2 s and 3 s", "10 um: lifted and suspended, except under the hub",
    "100 um: the largest mobilised fraction", "First mobilised in the order 100, 50, 500, 1000, 10",
    # Heights at 3 s
    "Larger particles stay lower", "10 um between 3 and 4 m", "10 um between 4.5 and 5 m",
    "100 um concentrated within 0.5 m", "1000 um within 0.25 m",
    # Speeds at 3 s
    "10 um between 10 and 14 m/s", "100 um between 10 and 14 m/s",
    "1000 um mostly between 2 and 4 m/s",
]
SPEC_8_2_PHRASES += [
    # Bombardment
    "Direct entrainment from about 0.38 s", "Bombardment about 0.10 s after",
    "Exponential growth after about 1 s", "About 1.7e7 particles at 2.2 s", "Speeds up to 34 m/s",
    "Cloud shape unchanged by bombardment", "No mobilisation at 1 um",
    # Multi-rotor
    "Coaxial counter-rotating", "Side-by-side",
]


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def check(cond, msg):
    if not cond:
        fail(msg)


def run(cmd, env=None):
    full_env = dict(os.environ)
    full_env.update(env or {})
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                       env=full_env)
    return p.returncode, p.stdout


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    check(head[:8] == b"\x89PNG\r\n\x1a\n", "%s is not a PNG (signature)" % path)
    check(head[12:16] == b"IHDR", "%s: first chunk is not IHDR" % path)
    return struct.unpack(">II", head[16:24])


def pixel_variance(path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.image as mpimg
    img = mpimg.imread(path)
    grey = img[..., :3].mean(axis=2) if img.ndim == 3 else img
    return float(grey.var())


# ----------------------------------------------------------------------------- extents
# Read independently of tools/dustwake_plot.py: the csv module, a regular expression for the
# .vtp arrays, tomllib for the case.

def columns(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return {name: [float(r[i]) for r in rows[1:] if r] for i, name in enumerate(rows[0])}


def vtp_array(path, name):
    with open(path) as f:
        text = f.read()
    m = re.search(r'<DataArray[^>]*Name="%s"[^>]*>(.*?)</DataArray>' % name, text, re.S)
    check(m is not None, "%s has no array %s" % (path, name))
    return [float(v) for v in m.group(1).split()]


def span(values):
    values = [v for v in values if math.isfinite(v)]
    return [min(values), max(values)] if values else None


def load_case(run_dir):
    import tomllib
    with open(os.path.join(run_dir, "case.toml"), "rb") as f:
        return tomllib.load(f)


def nearest_row(t_s, t):
    """Index of the row of time t (the rows are every step; half a step apart at most)."""
    i = min(range(len(t_s)), key=lambda j: abs(t_s[j] - t))
    step = t_s[1] - t_s[0]
    check(abs(t_s[i] - t) <= step / 2 + 1e-9, "no row at t = %g s" % t)
    return i


def moving_points(vtp):
    """Points of the clusters that carry grains in the boundary layer (state 1) or airborne
    (2): the mobilised clusters the cloud figures draw."""
    p = vtp_array(vtp, "Points")
    state, weight = vtp_array(vtp, "state"), vtp_array(vtp, "weight")
    return [(p[3 * i], p[3 * i + 1], p[3 * i + 2]) for i in range(len(state))
            if state[i] in (1.0, 2.0) and weight[i] > 0]


def mobilised_count(run_dir, t):
    """Mobilised clusters at t by other files than the snapshot: dust_population.csv's
    mobilised_clusters less the tracers (no grains, not drawn) mobilised then."""
    pop = columns(os.path.join(run_dir, "dust_population.csv"))
    i = nearest_row(pop["t_s"], t)
    traj = columns(os.path.join(run_dir, "trajectories.csv"))
    tracers = sum(1 for tt, st in zip(traj.get("t_s", []), traj.get("state", []))
                  if abs(tt - pop["t_s"][i]) < 1e-7 and st in (1.0, 2.0))
    return int(pop["mobilised_clusters"][i]) - tracers


def expected_plots(run_dir, name):
    """What each plot of figure `name` must span, from the run's files: a list (one per plot)
    of {"x": [lo, hi], "y": [lo, hi], and "points" or "values" where known}. Fails for a figure
    it has no rule for, so that a new figure cannot go unchecked."""
    f = lambda n: os.path.join(run_dir, n)
    summary = json.load(open(f("summary.json")))
    end = summary["sim_time_s"]
    m = re.match(r"(?:cloud_(top|side|origin)|dust_(height|speed|mean_speed)_histogram|"
                 r"pilot_view)_"
                 r"(t[0-9.]+|end)\.png$", name)
    if name in ("wake_top.png", "wake_side.png"):
        p = vtp_array(f("wake.vtp"), "Points")
        b = 1 if name == "wake_top.png" else 2
        return [{"x": span(p[0::3]), "y": span(p[b::3])}]
    if name == "groundwash_contour.png":
        g = columns(f("groundwash.csv"))
        return [{"x": span(g["x_m"]), "y": span(g["y_m"])}]
    if name == "groundwash_profiles.png":
        # Along x and y through the hub at (0, 0), in R.
        g = columns(f("groundwash.csv"))
        on_x = [i for i, y in enumerate(g["y_m"]) if abs(y) < 1e-6]
        on_y = [i for i, x in enumerate(g["x_m"]) if abs(x) < 1e-6]
        check(on_x and on_y, "groundwash.csv has no grid line through the hub")
        return [{"x": span([g["x_m"][i] / BO105_RADIUS_M for i in on_x] +
                           [g["y_m"][i] / BO105_RADIUS_M for i in on_y]),
                 "y": span([g["mean_vector_mps"][i] for i in on_x + on_y]),
                 "points": len(on_x) + len(on_y)}]
    if name == "radial_velocity.png":
        r = columns(f("radial_velocity.csv"))
        vr = [v for k, vs in r.items() if k.startswith("Vr_over_vh_r") for v in vs]
        return [{"x": span(vr), "y": span(r["z_over_R"])}]
    if name in ("dust_mean_height.png", "dust_mean_speed.png", "dust_mobilised_history.png"):
        d = columns(f("dust_history.csv"))
        col, scale = {"dust_mean_height.png": ("_mean_height_m", 1.0),
                      "dust_mean_speed.png": ("_mean_speed_mps", 1.0),
                      "dust_mobilised_history.png": ("_mobilised_fraction", 100.0)}[name]
        ys = [scale * v for k, vs in d.items() if re.match(r"class\d+%s$" % col, k) for v in vs]
        return [{"x": [0.0, end], "y": span(ys), "time": True}]
    if name == "dust_population.png":
        d = columns(f("dust_population.csv"))
        grains = [v for k, vs in d.items() if k != "t_s" and "cluster" not in k for v in vs]
        clusters = [v for k, vs in d.items() if "cluster" in k for v in vs]
        return [{"x": [0.0, end], "y": span(grains), "time": True},
                {"x": [0.0, end], "y": span(clusters), "time": True}]
    if name == "trajectories.png":
        d = columns(f("trajectories.csv"))
        return [{"x": span([math.hypot(x, y) for x, y in zip(d["x_m"], d["y_m"])]),
                 "y": span(d["z_m"]), "points": len(d["z_m"])}]
    if name == "mobilised_fraction.png":
        # Diameters from the case; fractions from dust_history.csv at the end and at each
        # output time (the figure reads summary.json).
        case = load_case(run_dir)["dust"]
        diameters = [case.get("diameter_um")] + \
            [b["diameter_um"] for b in case.get("size_bin", [])] + \
            [c["diameter_um"] for c in case.get("cluster", []) if "diameter_um" in c]
        d = columns(f("dust_history.csv"))
        n = sum(1 for k in d if re.match(r"class\d+_mobilised_fraction$", k))
        ys = [d["class%d_%s" % (k, c)][-1] for k in range(n)
              for c in ("mobilised_fraction", "ever_mobilised_fraction")]
        for t in case.get("output_times_s", []):
            i = nearest_row(d["t_s"], t)
            ys += [d["class%d_mobilised_fraction" % k][i] for k in range(n)]
        return [{"x": span([v for v in diameters if v is not None]),
                 "y": span([100 * v for v in ys]), "points": len(ys)}]
    if name == "ground_effect.png":
        ge = summary["ground_effect"]
        ys = [p["thrust_ratio_constant_collective"] for p in ge]
        for p in ge:  # the constant-power ratio with its error bar, +- 1 standard error
            e = p.get("thrust_ratio_constant_power_standard_error")
            e = e if isinstance(e, (int, float)) and math.isfinite(e) else 0.0
            ys += [p["thrust_ratio_constant_power"] - e, p["thrust_ratio_constant_power"] + e]
        return [{"x": span([p["z_over_R"] for p in ge]), "y": span(ys)}]
    if m and m.group(1):  # cloud_<view>_<t>.png
        vtp = f("dust.vtp" if m.group(3) == "end" else "dust_%s.vtp" % m.group(3))
        pts = moving_points(vtp)
        t = end if m.group(3) == "end" else float(m.group(3)[1:])
        count = mobilised_count(run_dir, t)
        check(len(pts) == count, "%s: %d mobilised clusters drawn from the snapshot, %d by "
              "dust_population.csv and trajectories.csv" % (name, len(pts), count))
        b = 1 if m.group(1) == "top" else 2
        return [{"x": span([p[0] for p in pts]), "y": span([p[b] for p in pts]),
                 "points": count}]
    if m and m.group(2):  # dust_<kind>_histogram_<t>.png
        # dust_mean_speed_histogram_<t>.png: two plots, the instantaneous speeds of
        # dust_speed_histogram.csv, then the time-averaged ones of its own CSV.
        kinds = ["speed", "mean_speed"] if m.group(2) == "mean_speed" else [m.group(2)]
        plots = []
        for kind in kinds:
            h = columns(f("dust_%s_histogram.csv" % kind))
            rows = [i for i, t in enumerate(h["time_s"]) if "t%.3f" % t == m.group(3)]
            check(rows, "%s: no rows of its time in dust_%s_histogram.csv" % (name, kind))
            plots.append({"x": span([h["bin_low"][i] for i in rows] +
                                    [h["bin_high"][i] for i in rows]),
                          "y": span([100 * h["fraction"][i] for i in rows])})
        return plots
    if m:  # pilot_view_<t>.png: the field of view (SPEC 6a) and the rays' transmittance
        vis = summary["visibility"]
        check((vis["fov_horizontal_deg"], vis["fov_vertical_deg"]) == PILOT_FOV_DEG,
              "summary.json's field of view is not SPEC 6a's 120 x 60 deg")
        view = [v for v in vis["views"] if v["file"] == name.replace(".png", ".csv")]
        check(len(view) == 1, "%s: no view of its name in summary.json" % name)
        tr = columns(f(view[0]["file"]))["transmittance"]
        check(len(tr) == vis["rows"] * vis["columns"], "%s: not rows x columns rays" % name)
        return [{"x": [-PILOT_FOV_DEG[0] / 2, PILOT_FOV_DEG[0] / 2],
                 "y": [-PILOT_FOV_DEG[1] / 2, PILOT_FOV_DEG[1] / 2], "values": span(tr)}]
    fail("no extent rule for figure %s: add one to expected_plots()" % name)


def close(got, want, tol):
    if want is None or got is None:
        return got is None and want is None
    return all(abs(g - w) <= tol for g, w in zip(got, want))


def check_extents(fig_dir, run_dir, names=None):
    """figures.json against the PNGs of fig_dir and, for each figure (or those of `names`),
    its plotted ranges against expected_plots(). Returns the number of plots checked."""
    with open(os.path.join(fig_dir, "figures.json")) as f:
        side = json.load(f)
    check(side.get("format") == "dustwake figures 1", "figures.json: format %r"
          % side.get("format"))
    entries = {e["file"]: e for e in side["figures"]}
    check(len(entries) == len(side["figures"]), "figures.json lists a figure twice")
    pngs = sorted(n for n in os.listdir(fig_dir) if n.endswith(".png"))
    check(sorted(entries) == pngs, "figures.json lists %s, the directory holds %s"
          % (sorted(entries), pngs))
    checked = 0
    for name in names or pngs:
        e = entries[name]
        check(tuple(e["size_px"]) == png_size(os.path.join(fig_dir, name)),
              "%s: figures.json says %r pixels" % (name, e["size_px"]))
        want = expected_plots(run_dir, name)
        check(len(e["plots"]) == len(want), "%s: %d plots, expected %d"
              % (name, len(e["plots"]), len(want)))
        for got, exp in zip(e["plots"], want):
            for key in ("x", "y", "values"):
                if key not in exp:
                    continue
                w = exp[key]
                mag = max(abs(w[0]), abs(w[1]), w[1] - w[0]) if w else 0.0
                tol = TIME_TOL_S if key == "x" and exp.get("time") else \
                    EXTENT_RTOL * mag + 1e-12
                check(close(got.get(key), w, tol), "%s (%s against %s): %s plotted %s, the "
                      "run's files give %s (tolerance %.2g)" % (name, got["xlabel"], got["ylabel"],
                                                               key, got.get(key), w, tol))
            if "points" in exp:
                check(got["points"] == exp["points"], "%s: %d points plotted, the run has %d"
                      % (name, got["points"], exp["points"]))
            print("extent ok %-34s x %s y %s%s" % (
                name, fmt(got["x"]), fmt(got["y"]),
                " T %s" % fmt(got["values"]) if "values" in got else
                " n %d" % got["points"] if "points" in exp else ""))
            checked += 1
    return checked


def fmt(r):
    return "[%.4g, %.4g]" % tuple(r) if r else "none"


def test_run_plot(binary, work):
    out = os.path.join(work, "run")
    shutil.rmtree(out, ignore_errors=True)
    rc, text = run([binary, "run", os.path.join(HERE, "small_case.toml"), "--out", out, "--plot"])
    print(text[-3000:])
    check(rc == 0, "dustwake run --plot exited %d" % rc)
    for name in ("summary.json", "wake.vtp", "case.toml", "pilot_view_t0.301.csv"):
        check(os.path.isfile(os.path.join(out, name)), "the run wrote no " + name)
    # Every dust run writes dust_population.csv (Fig. 27), so its figure is made.
    check(os.path.isfile(os.path.join(out, "figures", "dust_population.png")),
          "a dust run's dust_population.csv gave no dust_population.png")
    for name in EXPECTED:
        check(os.path.isfile(os.path.join(out, "figures", name)), "--plot wrote no " + name)


def test_figures(binary, work):
    fig_dir = os.path.join(work, "run", "figures")
    check(os.path.isdir(fig_dir), "no figures: the run_plot test must run first")
    made = sorted(f for f in os.listdir(fig_dir) if f.endswith(".png"))
    for name in EXPECTED:
        check(name in made, "figure %s missing (made: %s)" % (name, ", ".join(made)))
    for name in made:
        path = os.path.join(fig_dir, name)
        size = png_size(path)
        want = PILOT_SIZE if name.startswith("pilot_view_") else FIGURE_SIZE
        check(size == want, "%s is %dx%d pixels, expected %dx%d" % ((name,) + size + want))
        var = pixel_variance(path)
        check(var > PIXEL_VARIANCE_FLOOR, "%s looks blank (pixel variance %.2g)" % (name, var))
        print("ok %-36s %dx%d variance %.4f" % ((name,) + size + (var,)))
    print("%d figures checked" % len(made))
    plots = check_extents(fig_dir, os.path.join(work, "run"))
    print("%d plots' extents match the run's files" % plots)


def copy_run(work, name):
    dst = os.path.join(work, name)
    shutil.rmtree(dst, ignore_errors=True)
    shutil.copytree(os.path.join(work, "run"), dst, ignore=shutil.ignore_patterns("figures"))
    return dst


def test_skipped(binary, work):
    d = copy_run(work, "skipped")
    for name in ("wake.vtp", "groundwash.csv", "trajectories.csv"):
        os.remove(os.path.join(d, name))
    # The bombardment work's population file: t_s and per-origin grains and live clusters.
    with open(os.path.join(d, "dust_population.csv"), "w") as f:
        f.write("t_s,entrained_grains,rebound_grains,entrained_clusters,rebound_clusters\n")
        for i in range(20):
            t = 0.05 * i
            f.write("%g,%g,%g,%d,%d\n" % (t, 1e3 * (1 + i) ** 2, 10.0 * (1 + i) ** 3,
                                          100 + 10 * i, 5 + i))
    # A ground-effect sweep's results, as a run with [ground_effect] writes them.
    with open(os.path.join(d, "summary.json")) as f:
        summary = json.load(f)
    summary["ground_effect"] = [
        {"z_over_R": z, "thrust_ratio_constant_power": 1 + 0.07 / z,
         "thrust_ratio_constant_power_standard_error": 0.01 if z < 1.9 else None,
         "thrust_ratio_constant_collective": 1 + 0.05 / z, "cheeseman_bennett": 1.0,
         "relative_difference_constant_power": 0.0} for z in (0.75, 1.0, 1.5, 2.0)]
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump(summary, f)
    rc, text = run([binary, "plot", d])
    print(text)
    check(rc == 0, "dustwake plot exited %d" % rc)
    for name, why in (("wake_top.png, wake_side.png", "no wake.vtp"),
                      ("groundwash_contour.png, groundwash_profiles.png", "no groundwash.csv"),
                      ("trajectories.png", "no trajectories.csv")):
        check("skipped %s: %s" % (name, why) in text, "not reported as skipped: " + name)
    figs = os.path.join(d, "figures")
    for name in ("wake_top.png", "groundwash_contour.png", "trajectories.png"):
        check(not os.path.exists(os.path.join(figs, name)), name + " made without its input")
    for name in ("dust_population.png", "ground_effect.png"):
        path = os.path.join(figs, name)
        check(os.path.isfile(path), "no " + name)
        check(png_size(path) == FIGURE_SIZE, name + " has the wrong size")
        check(pixel_variance(path) > PIXEL_VARIANCE_FLOOR, name + " looks blank")
    # The synthetic inputs' extents in closed form: the sweep z/R 0.75 to 2, ratios from
    # 1 + 0.05/2 to 1 + 0.07/0.75 and its error bar 0.01 above (z/R = 2 has none, null as a
    # run writes a standard error it could not estimate); the population over t 0 to 0.95 s,
    # grains from 10 (rebound, first row) to 1e3 * 20^2, clusters from 5 to 100 + 10 * 19.
    with open(os.path.join(figs, "figures.json")) as f:
        drawn = {e["file"]: e["plots"] for e in json.load(f)["figures"]}
    for name, want in (("ground_effect.png", [((0.75, 2.0), (1.025, 1.01 + 0.07 / 0.75))]),
                       ("dust_population.png", [((0.0, 0.95), (10.0, 4e5)),
                                                ((0.0, 0.95), (5.0, 290.0))])):
        check(len(drawn[name]) == len(want), name + ": wrong number of plots")
        for got, (x, y) in zip(drawn[name], want):
            for key, w in (("x", x), ("y", y)):
                check(close(got[key], w, EXTENT_RTOL * max(map(abs, w))),
                      "%s: %s plotted %s, the synthetic input spans %s" % (name, key, got[key], w))
    check_extents(figs, d, ["ground_effect.png"])
    # --out puts the figures elsewhere
    other = os.path.join(work, "other_figures")
    shutil.rmtree(other, ignore_errors=True)
    rc, _ = run([binary, "plot", d, "--out", other])
    check(rc == 0 and os.path.isfile(os.path.join(other, "dust_population.png")),
          "plot --out did not write into the given directory")


def check_report(path, with_spec_md):
    with open(path) as f:
        page = f.read()
    check(page.startswith("<!DOCTYPE html>"), path + " is not an HTML page")
    check("SPEC 8.2" in page, "the report has no SPEC 8.2 table")
    phrases = SPEC_8_2_PHRASES + (SPEC_8_2_DIRECT_PHRASES if with_spec_md else
                                  ["no spec_8_2.md in this run"])
    missing = [p for p in phrases if p not in page]
    check(not missing, "the report lacks SPEC 8.2 statements: " + "; ".join(missing))
    check(page.count("data:image/png;base64,") >= len(EXPECTED),
          "the report embeds %d figures" % page.count("data:image/png;base64,"))
    check("src=\"figures/" not in page and "src=\"/" not in page,
          "the report links files instead of embedding them")
    check("bo105_main" in page and "obscured_fraction" in page, "summary numbers missing")
    check("# The case of this run" in page, "the case (case.toml) is not in the report")
    check(("spec_8_2.md and summary.json" in page) == with_spec_md, "wrong source of the table")
    for mark in ("pass", "miss", "n/a"):
        check(mark in page, "no '%s' verdict in the table" % mark)


def table_rows(path):
    """(statement, dustwake, verdict) of every row of the report's SPEC 8.2 table."""
    import html
    import re
    with open(path) as f:
        page = f.read()
    rows = re.findall(r"<tr><td>[^<]*</td><td>([^<]*)</td><td>[^<]*</td><td>([^<]*)</td>"
                      r"<td class=\"(pass|miss|na)\">", page)
    return [(html.unescape(a), html.unescape(b), v) for a, b, v in rows]


def test_report(binary, work):
    d = copy_run(work, "report")
    rc, text = run([binary, "report", d])
    print(text)
    check(rc == 0, "dustwake report exited %d" % rc)
    check_report(os.path.join(d, "report.html"), True)
    from_cpp = table_rows(os.path.join(d, "report.html"))
    # Without spec_8_2.md the direct-entrainment statements are not judged again: one n/a row.
    os.remove(os.path.join(d, "spec_8_2.md"))
    out = os.path.join(work, "two_runs.html")
    rc, text = run([binary, "report", d, os.path.join(work, "run"), "--out", out])
    check(rc == 0, "dustwake report of two runs exited %d" % rc)
    check_report(out, True)  # the second run still has its spec_8_2.md
    rc, _ = run([binary, "report", d, "--out", out])
    check(rc == 0, "dustwake report exited %d" % rc)
    check_report(out, False)
    # The 0.3 s run is shorter than the 2 s and 3 s the direct-entrainment statements are
    # about: spec_8_2.md says so, n/a with "run shorter than ...", never a nan or a miss.
    short = [r for r in from_cpp if r[1].startswith("run shorter than")]
    # 100 um largest at 2 s and 3 s (two definitions each), larger particles stay lower
    check(len(short) == 5 and all(r[2] == "na" for r in short),
          "rows of a run shorter than their time: %r" % short)
    for statement, ours, v in from_cpp:
        check("nan" not in ours, "a nan in the table: %s | %s" % (statement, ours))


def test_no_rotor(binary, work):
    out = os.path.join(work, "no_rotor")
    shutil.rmtree(out, ignore_errors=True)
    rc, text = run([binary, "run", os.path.join(HERE, "no_rotor_case.toml"), "--out", out,
                    "--plot"])
    print(text[-2500:])
    check(rc == 0 and "Traceback" not in text, "run --plot without a rotor: rc %d" % rc)
    for line in ("skipped wake_top.png, wake_side.png: wake.vtp has no filaments",
                 "skipped radial_velocity.png: radial_velocity.csv has no profiles",
                 "skipped trajectories.png: trajectories.csv has no tracers"):
        check(line in text, "not reported: " + line)
    figs = os.path.join(out, "figures")
    for name in ("cloud_top_end.png", "pilot_view_t0.050.png", "dust_mean_height.png"):
        check(os.path.isfile(os.path.join(figs, name)), "no " + name)
    check_extents(figs, out)
    rc, text = run([binary, "report", out])
    check(rc == 0, "report without a rotor: rc %d, %s" % (rc, text))
    with open(os.path.join(out, "report.html")) as f:
        page = f.read()
    check("Not one of the paper's reference cases" in page, "a SPEC 8.2 table for a rotorless run")


def test_errors(binary, work):
    missing = os.path.join(work, "no_such_run")
    for verb in ("plot", "report"):
        rc, text = run([binary, verb, missing])
        check(rc == 2 and missing in text, "%s of a missing directory: rc %d, %r" % (verb, rc, text))
    empty = os.path.join(work, "empty_dir")
    os.makedirs(empty, exist_ok=True)
    rc, text = run([binary, "plot", empty])
    check(rc == 2 and "summary.json" in text, "plot of a directory without summary.json: %r" % text)
    broken = copy_run(work, "broken")
    with open(os.path.join(broken, "groundwash.csv"), "w") as f:
        f.write("x_m,y_m\n1,oops\n")
    rc, text = run([binary, "plot", broken])
    check(rc == 2 and "groundwash.csv" in text and "Traceback" not in text,
          "a malformed CSV: rc %d, %r" % (rc, text[-500:]))
    rc, text = run([binary, "plot", os.path.join(work, "run")],
                   env={"DUSTWAKE_PYTHON": os.path.join(work, "no_python3")})
    check(rc == 3 and "apt-get install python3-matplotlib" in text,
          "without python3: rc %d, %r" % (rc, text))
    rc, text = run([binary, "plot"])
    check(rc == 2 and "run directory" in text, "plot without a directory: %r" % text)


def main():
    if len(sys.argv) != 4:
        print(__doc__)
        return 2
    binary, work, test = sys.argv[1], sys.argv[2], sys.argv[3]
    os.makedirs(work, exist_ok=True)
    tests = {"run_plot": test_run_plot, "figures": test_figures, "skipped": test_skipped,
             "report": test_report, "no_rotor": test_no_rotor, "errors": test_errors}
    tests[test](binary, work)
    print("PASS " + test)
    return 0


if __name__ == "__main__":
    sys.exit(main())
