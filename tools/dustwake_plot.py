#!/usr/bin/env python3
"""Figures and an HTML report from a dustwake run directory.

    dustwake_plot.py plot RUN_DIR [--out DIR]
    dustwake_plot.py report RUN_DIR [RUN_DIR ...] [--out FILE]
    dustwake_plot.py check

`dustwake plot` and `dustwake report` run this script (the C++ library does not depend on
it). `plot` writes PNG figures into RUN_DIR/figures (or DIR) from the files of the run
(summary.json, groundwash.csv, radial_velocity.csv, wake.vtp, dust_*.csv, dust*.vtp,
trajectories.csv, pilot_view_t*.csv, dust_population.csv); a figure whose input file is
absent is skipped, and the skipped ones are listed. `report` writes one self-contained HTML
page (figures embedded as base64 PNG) with the case, the summary numbers and, for the paper's
reference cases, the SPEC 8.2 statements with this run's values. `check` exits 0 when
matplotlib can be imported.

Every figure is FIGURE_SIZE_PX (800 x 600 pixels) except the pilot's views, PILOT_SIZE_PX
(1000 x 500). Beside the figures `plot` writes figures.json (SIDECAR): for each figure and each
of its plots the x and y range of the data actually drawn, read back from the plot's artists
(reference lines such as the ground, the disk edge or Eq. 1 left out), so that a test can
compare what was plotted with the run's own files. Needs Python 3 with matplotlib and numpy
(Debian: apt-get install python3-matplotlib).

Exit status: 0 success, 1 failure while plotting, 2 bad input (a missing run directory, an
unreadable or malformed file), 3 matplotlib missing.
"""

import argparse
import base64
import csv
import glob
import html
import json
import math
import os
import re
import sys

EXIT_FAILURE, EXIT_INPUT, EXIT_NO_MATPLOTLIB = 1, 2, 3
INSTALL_HINT = "apt-get install python3-matplotlib"

DPI = 100
FIGURE_SIZE_PX = (800, 600)
PILOT_SIZE_PX = (1000, 500)
SIDECAR, SIDECAR_FORMAT = "figures.json", "dustwake figures 1"
# gid of the artists that are not the run's data (the ground line, the rotor disk edge, the
# horizon, Eq. 1, a zero line): left out of the data extents in figures.json.
REFERENCE = "reference"

# ClusterStore's enums (include/dustwake/cluster_store.hpp).
STATE_BOUNDARY_LAYER, STATE_AIRBORNE = 1, 2
ORIGIN_NAMES = {0: "bed", 1: "entrained", 2: "rebound", 3: "ejected", 4: "merged", 5: "placed"}


class InputError(Exception):
    """A run directory or one of its files is missing, unreadable or malformed."""


def import_matplotlib():
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt  # noqa: F401
        import numpy  # noqa: F401
    except ImportError as e:
        sys.stderr.write("dustwake plot: error: matplotlib is not available to %s (%s); "
                         "install it with: %s\n" % (sys.executable, e, INSTALL_HINT))
        sys.exit(EXIT_NO_MATPLOTLIB)


# ----------------------------------------------------------------------------- reading

def read_csv(path):
    """Columns of a CSV file with a header line: {name: [float, ...]}."""
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except OSError as e:
        raise InputError("cannot read %s: %s" % (path, e.strerror or e))
    if not rows:
        raise InputError("%s is empty (no header line)" % path)
    header = rows[0]
    cols = {name: [] for name in header}
    for n, row in enumerate(rows[1:], start=2):
        if not row:
            continue
        if len(row) != len(header):
            raise InputError("%s:%d: %d values, the header has %d columns"
                             % (path, n, len(row), len(header)))
        for name, value in zip(header, row):
            try:
                cols[name].append(float(value))
            except ValueError:
                raise InputError("%s:%d: '%s' in column %s is not a number"
                                 % (path, n, value, name))
    return cols


def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except OSError as e:
        raise InputError("cannot read %s: %s" % (path, e.strerror or e))
    except ValueError as e:
        raise InputError("%s is not valid JSON: %s" % (path, e))


_DATA_ARRAY = re.compile(r'<DataArray([^>]*)>(.*?)</DataArray>', re.S)
_NAME = re.compile(r'Name="([^"]*)"')


def read_vtp(path):
    """The data arrays of an ASCII .vtp file (as dustwake writes it): {name: numpy array}.
    Points come as an (n, 3) array under "Points"; "connectivity" and "offsets" of the
    Verts or Lines cells as integer arrays."""
    import numpy as np
    try:
        with open(path) as f:
            text = f.read()
    except OSError as e:
        raise InputError("cannot read %s: %s" % (path, e.strerror or e))
    if "<VTKFile" not in text:
        raise InputError("%s is not a VTK XML file" % path)
    arrays = {}
    for attrs, body in _DATA_ARRAY.findall(text):
        m = _NAME.search(attrs)
        if not m:
            continue
        try:
            values = np.array(body.split(), dtype=float)
        except ValueError:
            raise InputError("%s: array %s holds something other than numbers"
                             % (path, m.group(1)))
        if m.group(1) == "Points":
            values = values.reshape(-1, 3)
        arrays[m.group(1)] = values
    if "Points" not in arrays:
        raise InputError("%s has no Points" % path)
    return arrays


def denull(value):
    """summary.json writes a non-finite number as null: back to nan, so that every number
    formats and compares (nan compares false) without a case of its own."""
    if value is None:
        return float("nan")
    if isinstance(value, dict):
        return {k: denull(v) for k, v in value.items()}
    if isinstance(value, list):
        return [denull(v) for v in value]
    return value


class Run:
    """A run directory: its summary and the paths of its files."""

    def __init__(self, path):
        if not os.path.exists(path):
            raise InputError("run directory %s does not exist" % path)
        if not os.path.isdir(path):
            raise InputError("%s is not a directory (expected a run directory)" % path)
        self.path = path
        summary = self.file("summary.json")
        if not os.path.exists(summary):
            raise InputError("%s has no summary.json: not a dustwake run directory "
                             "(or the run has not finished)" % path)
        self.summary = denull(read_json(summary))
        if not isinstance(self.summary, dict):
            raise InputError("%s: expected a JSON object" % summary)

    def file(self, name):
        return os.path.join(self.path, name)

    def has(self, name):
        return os.path.isfile(self.file(name))

    def dust(self):
        return self.summary.get("dust") or {}

    def class_label(self, k):
        classes = self.dust().get("classes") or []
        if k < len(classes):
            return "%g um" % round(classes[k]["diameter_um"], 6)
        return "class %d" % k

    def radius(self):
        """Rotor 0's radius from the ground grid (r_over_R beside x, y), or None."""
        if not self.has("groundwash.csv"):
            return None
        g = read_csv(self.file("groundwash.csv"))
        n = len(g.get("x_m", []))
        if n == 0:
            return None
        cx = (min(g["x_m"]) + max(g["x_m"])) / 2
        cy = (min(g["y_m"]) + max(g["y_m"])) / 2
        for x, y, r in zip(g["x_m"], g["y_m"], g["r_over_R"]):
            if r > 0.5:
                return math.hypot(x - cx, y - cy) / r
        return None


def time_tag(t):
    return "t%.3f" % t


# ----------------------------------------------------------------------------- figures

def standard_error(point):
    """A ground-effect point's thrust_ratio_constant_power_standard_error, 0 where the run
    has none (older summaries) or could not estimate it (null: under 2 revolutions a batch)."""
    e = point.get("thrust_ratio_constant_power_standard_error")
    return float(e) if isinstance(e, (int, float)) and math.isfinite(e) else 0.0


def data_extent(ax):
    """The x and y range of the data drawn in one plot, from its artists' own data (not the
    axis limits, which carry margins and the padding some figures add), leaving out the
    artists marked REFERENCE: {"xlabel", "ylabel", "x": [lo, hi] or None, "y": ...,
    "points": finite points of the lines and scatters, "values": [lo, hi] of an image}."""
    import numpy as np
    from matplotlib.collections import Collection, LineCollection, PathCollection
    from matplotlib.image import AxesImage
    from matplotlib.lines import Line2D
    from matplotlib.patches import StepPatch
    from matplotlib.path import Path
    xy, points, values = [], 0, []
    for a in ax.get_children():
        if a.get_gid() == REFERENCE:
            continue
        if isinstance(a, Line2D):
            d = np.asarray(a.get_xydata(), dtype=float).reshape(-1, 2)
            d = d[np.isfinite(d).all(axis=1)]
            points += len(d)
            xy.append(d)
        elif isinstance(a, PathCollection) and a.get_transform() is not ax.transData:
            # A scatter: its marker path is in points, drawn at offsets in data coordinates.
            d = np.asarray(a.get_offsets(), dtype=float).reshape(-1, 2)
            d = d[np.isfinite(d).all(axis=1)]
            points += len(d)
            xy.append(d)
        elif isinstance(a, LineCollection):
            segs = [np.asarray(g, dtype=float).reshape(-1, 2) for g in a.get_segments()]
            xy.extend(segs)
        elif isinstance(a, Collection):
            # Filled contours (matplotlib < 3.8: one collection per level): the vertices of
            # their paths, in data coordinates.
            for path in a.get_paths():
                v = np.asarray(path.vertices, dtype=float).reshape(-1, 2)
                if path.codes is not None:  # a CLOSEPOLY vertex is not drawn (may be 0, 0)
                    v = v[np.asarray(path.codes) != Path.CLOSEPOLY]
                xy.append(v)
        elif isinstance(a, StepPatch):
            vals, edges, _ = a.get_data()
            e = np.asarray(edges, dtype=float)
            v = np.asarray(vals, dtype=float)
            xy.append(np.column_stack([e[:len(v)], v]))
            xy.append(np.column_stack([e[1:], v]))
        elif isinstance(a, AxesImage):
            x0, x1, y0, y1 = a.get_extent()
            xy.append(np.array([[x0, y0], [x1, y1]], dtype=float))
            arr = np.ma.masked_invalid(np.asarray(a.get_array(), dtype=float))
            if arr.count():
                values.append((float(arr.min()), float(arr.max())))
    d = np.vstack(xy) if xy else np.zeros((0, 2))
    d = d[np.isfinite(d).all(axis=1)]
    rng = lambda c: [float(d[:, c].min()), float(d[:, c].max())] if len(d) else None
    out = {"xlabel": ax.get_xlabel(), "ylabel": ax.get_ylabel(), "x": rng(0), "y": rng(1),
           "points": points}
    if values:
        out["values"] = [min(v[0] for v in values), max(v[1] for v in values)]
    return out


def write_sidecar(path, extents):
    """figures.json: what each figure of this plotting drew (data_extent), atomically."""
    tmp = path + ".tmp"
    try:
        with open(tmp, "w") as f:
            json.dump({"format": SIDECAR_FORMAT, "figures": extents}, f, indent=1)
            f.write("\n")
        os.replace(tmp, path)
    except OSError as e:
        raise InputError("cannot write %s: %s" % (path, e.strerror or e))


class Plotter:
    def __init__(self, run, out_dir):
        import matplotlib.pyplot as plt
        import numpy as np
        self.plt, self.np = plt, np
        self.run, self.out = run, out_dir
        self.made, self.skipped = [], []
        self.extents = []  # figures.json's entries, in the order the figures are made
        self.plots = {}    # figure -> its plots (not its colorbars), for the extents

    def figure(self, size=FIGURE_SIZE_PX, rows=1, cols=1):
        fig, ax = self.plt.subplots(rows, cols, figsize=(size[0] / DPI, size[1] / DPI), dpi=DPI)
        self.plots[fig] = list(self.np.atleast_1d(ax).flat)
        return fig, ax

    def save(self, fig, name, title):
        fig.suptitle(title)
        # A fixed canvas (no bbox_inches="tight"): every figure has its stated pixel size.
        fig.tight_layout()
        path = os.path.join(self.out, name)
        fig.savefig(path, dpi=DPI)
        w, h = fig.canvas.get_width_height()
        self.extents.append({"file": name, "title": title, "size_px": [w, h],
                             "plots": [data_extent(ax) for ax in self.plots.pop(fig)]})
        self.plt.close(fig)
        self.made.append((name, title))

    def skip(self, name, why):
        self.skipped.append((name, why))

    def need(self, name, *files):
        missing = [f for f in files if not self.run.has(f)]
        if missing:
            self.skip(name, "no " + ", ".join(missing))
            return False
        return True

    # -- wake geometry (wake.vtp, the paper's Fig. 5)
    def wake(self):
        if not self.need("wake_top.png, wake_side.png", "wake.vtp"):
            return
        from matplotlib.collections import LineCollection
        np = self.np
        v = read_vtp(self.run.file("wake.vtp"))
        pts = v["Points"]
        conn = v.get("connectivity", np.array([])).astype(int)
        offs = v.get("offsets", np.array([])).astype(int)
        segs, start = [], 0
        for end in offs:
            idx = conn[start:end]
            segs.extend((idx[i], idx[i + 1]) for i in range(len(idx) - 1))
            start = end
        if not segs:
            self.skip("wake_top.png, wake_side.png", "wake.vtp has no filaments")
            return
        gamma = np.abs(v.get("gamma", np.zeros(len(segs))))[:len(segs)]
        for name, (a, b), labels, view in (
                ("wake_top.png", (0, 1), ("x (m)", "y (m)"), "top view"),
                ("wake_side.png", (0, 2), ("x (m)", "z (m)"), "side view")):
            fig, ax = self.figure()
            lines = [((pts[i][a], pts[i][b]), (pts[j][a], pts[j][b])) for i, j in segs]
            lc = LineCollection(lines, array=gamma, cmap="viridis", linewidths=0.8)
            ax.add_collection(lc)
            if len(pts):
                ax.set_xlim(pts[:, a].min() - 0.5, pts[:, a].max() + 0.5)
                ax.set_ylim(min(pts[:, b].min(), 0.0) - 0.5, pts[:, b].max() + 0.5)
            if b == 2:
                # Not to scale: a wake spread along the ground is far wider than high.
                ax.axhline(0.0, color="saddlebrown", lw=1.5, label="ground z = 0",
                           gid=REFERENCE)
                ax.legend(loc="upper right")
            else:
                ax.set_aspect("equal", adjustable="datalim")
            ax.set_xlabel(labels[0])
            ax.set_ylabel(labels[1])
            fig.colorbar(lc, ax=ax, label="|circulation| (m^2/s)")
            self.save(fig, name, "Wake geometry at the end, %s (%d segments)" % (view, len(segs)))

    # -- groundwash (groundwash.csv, the paper's Figs. 10, 11)
    def groundwash(self):
        if not self.need("groundwash_contour.png, groundwash_profiles.png", "groundwash.csv"):
            return
        np = self.np
        g = read_csv(self.run.file("groundwash.csv"))
        count = len(g["x_m"])
        n = int(round(math.sqrt(count)))
        if count == 0:
            self.skip("groundwash_contour.png, groundwash_profiles.png",
                      "groundwash.csv has no grid points (a case without rotors)")
            return
        if n < 2 or n * n != count:
            self.skip("groundwash_contour.png", "groundwash.csv is not a square grid")
            return
        x = np.array(g["x_m"]).reshape(n, n)
        y = np.array(g["y_m"]).reshape(n, n)
        speed = np.array(g["mean_vector_mps"]).reshape(n, n)
        delta = (self.run.summary.get("groundwash") or {}).get("bl_thickness_m")
        at = " at z = delta = %.3g m" % delta if isinstance(delta, (int, float)) else ""
        fig, ax = self.figure()
        finite = np.where(np.isfinite(speed), speed, 0.0)
        cs = ax.contourf(x, y, finite, levels=20, cmap="inferno")
        radius = self.run.radius()
        if radius:
            cx, cy = x.mean(), y.mean()
            t = np.linspace(0, 2 * np.pi, 200)
            ax.plot(cx + radius * np.cos(t), cy + radius * np.sin(t), "w--", lw=1,
                    label="rotor disk edge", gid=REFERENCE)
            ax.legend(loc="upper right")
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        fig.colorbar(cs, ax=ax, label="time-mean horizontal speed |<u>| (m/s)")
        self.save(fig, "groundwash_contour.png", "Time-averaged groundwash" + at)

        fig, ax = self.figure()
        mid = n // 2
        scale, unit = (radius, "/R") if radius else (1.0, " (m)")
        cx, cy = x[mid, :].mean(), y[:, mid].mean()
        ax.plot((x[mid, :] - cx) / scale, speed[mid, :], "o-", ms=3,
                label="along x (y = %.2f m)" % y[mid, 0])
        ax.plot((y[:, mid] - cy) / scale, speed[:, mid], "s-", ms=3,
                label="along y (x = %.2f m)" % x[0, mid])
        ax.set_xlabel("distance from the hub axis, x" + unit + " or y" + unit)
        ax.set_ylabel("time-mean horizontal speed (m/s)")
        ax.grid(True, alpha=0.3)
        ax.legend()
        self.save(fig, "groundwash_profiles.png", "Groundwash profiles through the hub" + at)

    # -- ground effect (summary.json ground_effect, the paper's Fig. 3)
    def ground_effect(self):
        points = self.run.summary.get("ground_effect")
        if not points:
            self.skip("ground_effect.png", "no ground_effect in summary.json")
            return
        np = self.np
        z = [p["z_over_R"] for p in points]
        fig, ax = self.figure()
        ratio = [p["thrust_ratio_constant_power"] for p in points]
        se = [standard_error(p) for p in points]
        if any(e > 0 for e in se):  # batch-means standard error of each ratio (summary.json)
            ax.errorbar(z, ratio, yerr=se, fmt="o-", capsize=3,
                        label="dustwake, constant power (+- 1 standard error)")
        else:
            ax.plot(z, ratio, "o-", label="dustwake, constant power")
        ax.plot(z, [p["thrust_ratio_constant_collective"] for p in points], "s--",
                label="dustwake, constant collective")
        zz = np.linspace(max(0.3, min(z + [0.5]) * 0.9), max(z + [2.0]) * 1.05, 200)
        ax.plot(zz, 1.0 / (1.0 - (1.0 / (4.0 * zz)) ** 2), "k-", lw=1, gid=REFERENCE,
                label="Cheeseman & Bennett, 1/(1 - (R/4z)^2)")  # paper Eq. 1
        ax.set_xlabel("hub height z/R (-)")
        ax.set_ylabel("thrust ratio T_IGE / T_OGE (-)")
        ax.grid(True, alpha=0.3)
        ax.legend()
        self.save(fig, "ground_effect.png", "Thrust in ground effect")

    # -- radial velocity (radial_velocity.csv, the paper's Fig. 7)
    def radial(self):
        if not self.need("radial_velocity.png", "radial_velocity.csv"):
            return
        r = read_csv(self.run.file("radial_velocity.csv"))
        z = r.get("z_over_R", [])
        if not z or not any(name.startswith("Vr_over_vh_r") for name in r):
            self.skip("radial_velocity.png", "radial_velocity.csv has no profiles")
            return
        fig, ax = self.figure()
        for name, values in r.items():
            if name.startswith("Vr_over_vh_r"):
                ax.plot(values, z, label="r/R = " + name[len("Vr_over_vh_r"):])
        ax.axvline(0.0, color="gray", lw=0.8, gid=REFERENCE)
        ax.set_xlabel("time- and azimuth-mean radial velocity V_r / v_h (-)")
        ax.set_ylabel("height z/R (-)")
        ax.grid(True, alpha=0.3)
        ax.legend()
        self.save(fig, "radial_velocity.png", "Radial-velocity profiles")

    # -- dust cloud (dust_t*.vtp, dust.vtp; the paper's Figs. 14, 15, 18, 28)
    def snapshots(self):
        """(time label, time in s or None, file) of the cloud snapshots, in time order."""
        out = []
        for path in glob.glob(self.run.file("dust_t*.vtp")):
            m = re.match(r"dust_t([0-9.]+)\.vtp$", os.path.basename(path))
            if m:
                out.append(("t" + m.group(1), float(m.group(1)), os.path.basename(path)))
        out.sort(key=lambda s: s[1])
        if self.run.has("dust.vtp"):
            out.append(("end", self.run.summary.get("sim_time_s"), "dust.vtp"))
        return out

    def cloud(self):
        snaps = self.snapshots()
        if not snaps:
            self.skip("cloud_top_*.png, cloud_side_*.png", "no dust_t*.vtp or dust.vtp")
            return
        np = self.np
        for label, t, name in snaps:
            v = read_vtp(self.run.file(name))
            pts = v["Points"]
            state = v.get("state", np.zeros(len(pts)))
            moving = (state == STATE_BOUNDARY_LAYER) | (state == STATE_AIRBORNE)
            if "weight" in v:
                moving &= v["weight"] > 0  # tracers carry no grains
            p = pts[moving]
            when = "t = %.3f s" % t if isinstance(t, (int, float)) else "the end"
            n = int(moving.sum())
            for view, (a, b), labels in (("top", (0, 1), ("x (m)", "y (m)")),
                                         ("side", (0, 2), ("x (m)", "z (m)"))):
                fig, ax = self.figure()
                sc = ax.scatter(p[:, a], p[:, b], c=p[:, 2], s=2, cmap="viridis",
                                rasterized=True, vmin=0.0,
                                vmax=max(float(p[:, 2].max()) if n else 1.0, 1e-3))
                fig.colorbar(sc, ax=ax, label="height z (m)")
                if n == 0:
                    ax.text(0.5, 0.5, "no mobilised clusters", transform=ax.transAxes,
                            ha="center", va="center")
                if b == 2:
                    ax.axhline(0.0, color="saddlebrown", lw=1, gid=REFERENCE)
                else:
                    ax.set_aspect("equal", adjustable="datalim")
                ax.set_xlabel(labels[0])
                ax.set_ylabel(labels[1])
                self.save(fig, "cloud_%s_%s.png" % (view, label),
                          "Dust cloud, %s view, at %s (%d mobilised clusters)" % (view, when, n))
            origin = v.get("origin")
            if origin is None:
                continue
            kinds = sorted(set(int(o) for o in origin[moving]))
            if len(kinds) < 2:
                continue  # one origin only: the height colouring says it all
            fig, ax = self.figure()
            for k in kinds:
                sel = origin[moving] == k
                ax.scatter(p[sel, 0], p[sel, 2], s=2, label=ORIGIN_NAMES.get(k, str(k)),
                           rasterized=True)
            ax.axhline(0.0, color="saddlebrown", lw=1, gid=REFERENCE)
            ax.set_xlabel("x (m)")
            ax.set_ylabel("z (m)")
            ax.legend(title="origin", markerscale=4)
            self.save(fig, "cloud_origin_%s.png" % label,
                      "Dust cloud by origin, side view, at %s" % when)

    # -- histograms (dust_height_histogram.csv, dust_speed_histogram.csv; Figs. 17, 19)
    def stairs_by_class(self, ax, h, t):
        """One step line per size class of histogram table `h` at time t; the classes drawn."""
        classes = sorted(set(int(c) for c, tt in zip(h["size_class"], h["time_s"]) if tt == t))
        for k in classes:
            rows = [i for i in range(len(h["time_s"]))
                    if h["time_s"][i] == t and int(h["size_class"][i]) == k]
            if not rows:
                continue
            lo = [h["bin_low"][i] for i in rows]
            hi = [h["bin_high"][i] for i in rows]
            fr = [100.0 * h["fraction"][i] for i in rows]
            ax.stairs(fr, [lo[0]] + hi, label=self.run.class_label(k), lw=1.5)
        return classes

    def histograms(self):
        for kind, file, xlabel in (("height", "dust_height_histogram.csv", "height z (m)"),
                                   ("speed", "dust_speed_histogram.csv", "speed (m/s)")):
            if not self.need("dust_%s_histogram_*.png" % kind, file):
                continue
            h = read_csv(self.run.file(file))
            times = sorted(set(h.get("time_s", [])))
            if not times:
                self.skip("dust_%s_histogram_*.png" % kind, file + " has no rows")
                continue
            for t in times:
                fig, ax = self.figure()
                classes = self.stairs_by_class(ax, h, t)
                ax.set_xlabel(xlabel)
                ax.set_ylabel("share of the class's mobilised grains (%)")
                ax.grid(True, alpha=0.3)
                if classes:
                    ax.legend(title="diameter")
                self.save(fig, "dust_%s_histogram_%s.png" % (kind, time_tag(t)),
                          "Mobilised grains by %s at t = %.3f s" % (kind, t))

    # -- time-averaged against instantaneous speeds (dust_mean_speed_histogram.csv beside
    #    dust_speed_histogram.csv; Fig. 19's "average velocities reached")
    def speed_measures(self):
        name = "dust_mean_speed_histogram_*.png"
        if not self.need(name, "dust_speed_histogram.csv", "dust_mean_speed_histogram.csv"):
            return
        now = read_csv(self.run.file("dust_speed_histogram.csv"))
        avg = read_csv(self.run.file("dust_mean_speed_histogram.csv"))
        times = sorted(set(avg.get("time_s", [])))
        if not times:
            self.skip(name, "dust_mean_speed_histogram.csv has no rows")
            return
        for t in times:
            fig, (left, right) = self.figure(cols=2)
            right.sharex(left)
            right.sharey(left)
            for ax, h, what in ((left, now, "instantaneous speed |V| (m/s)"),
                                (right, avg, "time-averaged speed, flight distance / time (m/s)")):
                classes = self.stairs_by_class(ax, h, t)
                ax.set_xlabel(what, fontsize=9)
                ax.grid(True, alpha=0.3)
                if classes:
                    ax.legend(title="diameter", fontsize=8)
            left.set_ylabel("share of the class's mobilised grains (%)")
            left.set_title("instantaneous", fontsize=10)
            right.set_title("time-averaged over each grain's flights", fontsize=10)
            self.save(fig, "dust_mean_speed_histogram_%s.png" % time_tag(t),
                      "Mobilised grains by speed at t = %.3f s: now and time-averaged" % t)

    # -- histories (dust_history.csv; Fig. 20)
    def histories(self):
        if not self.need("dust_mean_height.png, dust_mean_speed.png", "dust_history.csv"):
            return
        d = read_csv(self.run.file("dust_history.csv"))
        t = d.get("t_s", [])
        for name, column, ylabel, title, scale in (
                ("dust_mean_height.png", "mean_height_m", "mean height of the mobilised (m)",
                 "Mean height of the mobilised grains", 1.0),
                ("dust_mean_speed.png", "mean_speed_mps", "mean speed of the mobilised (m/s)",
                 "Mean speed of the mobilised grains", 1.0),
                ("dust_mobilised_history.png", "mobilised_fraction",
                 "mobilised grains, share of the class (%)",
                 "Mobilised fraction against time", 100.0)):
            fig, ax = self.figure()
            k = 0
            while "class%d_%s" % (k, column) in d:
                ax.plot(t, [scale * v for v in d["class%d_%s" % (k, column)]],
                        label=self.run.class_label(k))
                k += 1
            ax.set_xlabel("time t (s)")
            ax.set_ylabel(ylabel)
            ax.grid(True, alpha=0.3)
            if k:
                ax.legend(title="diameter")
            self.save(fig, name, title)

    # -- trajectories (trajectories.csv; Fig. 21)
    def trajectories(self):
        if not self.need("trajectories.png", "trajectories.csv"):
            return
        d = read_csv(self.run.file("trajectories.csv"))
        tracers = sorted(set(int(v) for v in d.get("tracer", [])))
        if not tracers:
            self.skip("trajectories.png", "trajectories.csv has no tracers")
            return
        fig, ax = self.figure()
        for tr in tracers:
            rows = [i for i, v in enumerate(d["tracer"]) if int(v) == tr]
            r = [math.hypot(d["x_m"][i], d["y_m"][i]) for i in rows]
            z = [d["z_m"][i] for i in rows]
            ax.plot(r, z, lw=1, label="%g um from r = %.1f m" % (d["diameter_um"][rows[0]], r[0]))
        ax.set_xlabel("distance from the origin's vertical r (m)")
        ax.set_ylabel("height z (m)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, ncol=2)
        self.save(fig, "trajectories.png", "Tracked grains (%d tracers)" % len(tracers))

    # -- population by origin (dust_population.csv, written by the bombardment work; Fig. 27)
    def population(self):
        if not self.need("dust_population.png", "dust_population.csv"):
            return
        d = read_csv(self.run.file("dust_population.csv"))
        t = d.get("t_s")
        if t is None:
            raise InputError(self.run.file("dust_population.csv") + " has no t_s column")
        fig, (top, bottom) = self.figure(rows=2)
        for name, values in d.items():
            if name == "t_s":
                continue
            ax = bottom if "cluster" in name else top
            ax.plot(t, values, label=name)
        top.set_ylabel("represented grains (-)")
        bottom.set_ylabel("live clusters (-)")
        for ax in (top, bottom):
            ax.set_xlabel("time t (s)")
            ax.grid(True, alpha=0.3)
            if ax.lines:
                ax.legend(fontsize=7)
                if all(min(l.get_ydata()) > 0 for l in ax.lines):
                    ax.set_yscale("log")
        self.save(fig, "dust_population.png", "Represented grains and live clusters by origin")

    # -- mobilised fraction against diameter (summary.json dust.classes; Fig. 16)
    def mobilised(self):
        classes = self.run.dust().get("classes")
        if not classes:
            self.skip("mobilised_fraction.png", "no dust.classes in summary.json")
            return
        d = [c["diameter_um"] for c in classes]
        fig, ax = self.figure()
        ax.plot(d, [100 * c.get("mobilised_fraction", float("nan")) for c in classes], "o-",
                label="moving at the end")
        ax.plot(d, [100 * c.get("ever_mobilised_fraction", float("nan")) for c in classes],
                "s--", label="lifted at least once")
        times = self.run.dust().get("output_times_s") or []
        for i, t in enumerate(times):
            vals = [c.get("mobilised_fraction_at_output", [])[i]
                    if i < len(c.get("mobilised_fraction_at_output", [])) else None
                    for c in classes]
            vals = [100 * v if isinstance(v, (int, float)) else float("nan") for v in vals]
            ax.plot(d, vals, ".:", label="moving at t = %g s" % t)
        if len(d) > 1 and min(d) > 0:
            ax.set_xscale("log")
        ax.set_xlabel("grain diameter d (um)")
        ax.set_ylabel("mobilised grains, share of the class (%)")
        ax.grid(True, alpha=0.3)
        ax.legend()
        self.save(fig, "mobilised_fraction.png", "Mobilised fraction against diameter")

    # -- pilot's view (pilot_view_t*.csv, summary.json visibility; SPEC 6a)
    def pilot(self):
        vis = self.run.summary.get("visibility")
        views = (vis or {}).get("views") or []
        if not views:
            self.skip("pilot_view_*.png", "no visibility.views in summary.json")
            return
        np = self.np
        for view in views:
            name = view.get("file", "")
            if not self.need(name.replace(".csv", ".png"), name):
                continue
            d = read_csv(self.run.file(name))
            rows, cols = vis["rows"], vis["columns"]
            if len(d["transmittance"]) != rows * cols:
                raise InputError("%s: %d rays, summary.json says %d x %d"
                                 % (self.run.file(name), len(d["transmittance"]), rows, cols))
            T = np.array(d["transmittance"]).reshape(rows, cols)
            fh, fv = vis["fov_horizontal_deg"], vis["fov_vertical_deg"]
            fig, ax = self.figure(PILOT_SIZE_PX)
            # x: bearing to the right of the view axis (the camera's azimuth is positive left).
            im = ax.imshow(T, extent=(-fh / 2, fh / 2, -fv / 2, fv / 2), origin="upper",
                           cmap="gray", vmin=0.0, vmax=1.0, aspect="auto")
            fig.colorbar(im, ax=ax, label="transmittance T = exp(-tau) (-)")
            pitch = math.radians(vis["pitch_deg"])
            heading = math.radians(vis["heading_deg"])
            az = np.linspace(-math.radians(fh) / 2, math.radians(fh) / 2, 400)
            # Horizon: the rays with no vertical component, tan e = -cos a tan(pitch).
            horizon = np.degrees(np.arctan(-np.cos(az) * math.tan(pitch)))
            ax.plot(-np.degrees(az), horizon, color="deepskyblue", lw=1.2, label="horizon",
                    gid=REFERENCE)
            if "disk_center_m" in vis and "disk_radius_m" in vis:
                t = view.get("time_s", 0.0)
                c = np.array(vis["disk_center_m"]) + np.array(
                    vis.get("disk_velocity_mps", [0, 0, 0])) * t
                phi = np.linspace(0, 2 * np.pi, 721)
                p = np.stack([c[0] + vis["disk_radius_m"] * np.cos(phi),
                              c[1] + vis["disk_radius_m"] * np.sin(phi),
                              np.full_like(phi, c[2])], axis=1) - np.array(view["eye_m"])
                # World to camera: undo the heading, then the pitch.
                x1 = p[:, 0] * math.cos(heading) + p[:, 1] * math.sin(heading)
                y1 = -p[:, 0] * math.sin(heading) + p[:, 1] * math.cos(heading)
                xc = x1 * math.cos(pitch) + p[:, 2] * math.sin(pitch)
                zc = -x1 * math.sin(pitch) + p[:, 2] * math.cos(pitch)
                a = np.degrees(np.arctan2(y1, xc))
                e = np.degrees(np.arctan2(zc, np.hypot(xc, y1)))
                inside = (np.abs(a) <= fh / 2) & (np.abs(e) <= fv / 2)
                bx, by = np.where(inside, -a, np.nan), np.where(inside, e, np.nan)
                # No line across a jump in bearing (the circle passing behind the eye).
                jump = np.abs(np.diff(bx, prepend=bx[0])) > 30
                bx[jump] = np.nan
                ax.plot(bx, by, "--", color="orange", lw=1.2, label="rotor disk edge",
                        gid=REFERENCE)
            ax.set_xlim(-fh / 2, fh / 2)
            ax.set_ylim(-fv / 2, fv / 2)
            ax.set_xlabel("bearing right of the view axis (deg)")
            ax.set_ylabel("elevation above the view axis (deg)")
            ax.legend(loc="lower left", fontsize=8)
            ax.text(0.99, 0.97, "obscured (T < %.2g): %.1f %%"
                    % (vis.get("obscured_below_transmittance", 0.5),
                       100 * view.get("obscured_fraction", float("nan"))),
                    transform=ax.transAxes, ha="right", va="top", color="black",
                    bbox=dict(facecolor="white", alpha=0.8, edgecolor="none"))
            self.save(fig, "pilot_view_%s.png" % time_tag(view.get("time_s", 0.0)),
                      "Pilot's view at t = %.3f s (heading %g deg, pitch %g deg)"
                      % (view.get("time_s", 0.0), vis["heading_deg"], vis["pitch_deg"]))

    def all(self):
        for step in (self.wake, self.groundwash, self.ground_effect, self.radial, self.cloud,
                     self.histograms, self.speed_measures, self.histories, self.trajectories,
                     self.population, self.mobilised, self.pilot):
            step()


def make_figures(run, out_dir, quiet=False):
    try:
        os.makedirs(out_dir, exist_ok=True)
    except OSError as e:
        raise InputError("cannot create %s: %s" % (out_dir, e.strerror or e))
    p = Plotter(run, out_dir)
    p.all()
    write_sidecar(os.path.join(out_dir, SIDECAR), p.extents)
    if not quiet:
        for name, title in p.made:
            print("wrote %s  (%s)" % (os.path.join(out_dir, name), title))
        for name, why in p.skipped:
            print("skipped %s: %s" % (name, why))
        print("%d figures in %s, %d skipped" % (len(p.made), out_dir, len(p.skipped)))
    return p


# ----------------------------------------------------------------------------- SPEC 8.2

PAPER_DIAMETERS = (1, 10, 50, 100, 500, 1000)


def pct(f):
    return "%.2f%%" % (100.0 * f) if isinstance(f, (int, float)) and math.isfinite(f) else "n/a"


def verdict(ok):
    return "pass" if ok else "miss"


def na(section, statement, paper, why="not in this run"):
    return (section, statement, paper, why, "n/a")


def spec_md_rows(path):
    """The rows of a spec_8_2.md table: (statement, paper, dustwake, verdict)."""
    try:
        with open(path) as f:
            lines = f.read().splitlines()
    except OSError as e:
        raise InputError("cannot read %s: %s" % (path, e.strerror or e))
    rows = []
    for line in lines:
        if not line.startswith("|") or line.startswith("|---"):
            continue
        cells = [c.strip() for c in line.strip().strip("|").split(" | ")]
        if len(cells) == 4 and cells[0] != "statement":
            rows.append(tuple(cells))
    return rows


def direct_entrainment_section(statement):
    if statement.startswith(("10 um between 10", "100 um between 10", "1000 um mostly")):
        return "Speeds at 3 s (Fig. 19)"
    if " m at 3 s" in statement or statement.startswith("Larger particles") or \
            "within 0.25 m" in statement:
        return "Heights at 3 s (Figs. 17, 18)"
    return "Mobilisation (Figs. 14, 16, 20)"


def cheeseman_bennett(z_over_R):
    return 1.0 / (1.0 - (1.0 / (4.0 * z_over_R)) ** 2)  # paper Eq. 1


def is_reference_case(run):
    """The paper's reference cases: the Bo105 (SPEC 8.1) hover, its ground-effect sweep, its
    dust runs with the paper's diameters."""
    s = run.summary
    if run.has("spec_8_2.md") or s.get("ground_effect"):
        return True
    if any("bo105" in str(r.get("name", "")).lower() for r in s.get("rotors") or []):
        return True
    return any(round(c.get("diameter_um", 0), 6) in PAPER_DIAMETERS
               for c in run.dust().get("classes") or []) and bool(s.get("rotors"))


def spec_statements(run):
    """Every statement of SPEC 8.2 as (section, statement, paper, dustwake, verdict)."""
    s = run.summary
    rows = []
    G = "Ground effect (Eq. 1, Cheeseman-Bennett)"
    sweep = {round(p["z_over_R"], 6): p for p in s.get("ground_effect") or []}
    ratios = []
    for z, paper in ((0.5, 1.3333), (0.75, 1.1250), (1.0, 1.0667), (1.5, 1.0286), (2.0, 1.0159)):
        what = "T_IGE/T_OGE = 1/(1 - (R/4z)^2) at constant power, z/R = %g (pass within 5%%)" % z
        p = sweep.get(round(z, 6))
        if p is None:
            rows.append(na(G, what, "%.4f" % paper))
            continue
        ours = p["thrust_ratio_constant_power"]
        ratios.append((z, ours))
        se = standard_error(p)
        rows.append((G, what, "%.4f" % paper, "%.4f%s (constant collective %.4f)"
                     % (ours, " +- %.4f" % se if se > 0 else "",
                        p.get("thrust_ratio_constant_collective", float("nan"))),
                     verdict(abs(ours - paper) <= 0.05 * paper)))
    what = "T_IGE/T_OGE falls as the hub rises"
    if len(ratios) >= 2:
        falls = all(ratios[i][1] > ratios[i + 1][1] for i in range(len(ratios) - 1))
        rows.append((G, what, "falls", ", ".join("%.4f" % r for _, r in ratios), verdict(falls)))
    else:
        rows.append(na(G, what, "falls"))

    W = "Groundwash at z = delta (Figs. 7, 10, 11)"
    g = s.get("groundwash") or {}
    peak, under, r_out = (g.get("max_mean_speed_mps"), g.get("under_hub_max_mps"),
                          g.get("r_of_azimuthal_max_over_R"))
    finite = lambda v: isinstance(v, (int, float)) and math.isfinite(v)
    what = "Very small under the disk (pass: under the hub below a third of the peak)"
    rows.append((W, what, "very small", "%.3g m/s under the hub, peak %.3g m/s" % (under, peak),
                 verdict(under < peak / 3)) if finite(peak) and finite(under)
                else na(W, what, "very small"))
    what = ("Rising outward, largest (about 32 m/s, time-averaged) where the wake rolls up "
            "(pass within 25%)")
    rows.append((W, what, "about 32 m/s", "%.3g m/s at r/R = %.3g" % (peak, g.get(
        "r_of_max_over_R", float("nan"))), verdict(abs(peak - 32.0) <= 8.0))
                if finite(peak) else na(W, what, "about 32 m/s"))
    what = "Radial outwash peaks near r/R = 1.5 (azimuthal mean; pass within 0.3)"
    rows.append((W, what, "r/R near 1.5", "r/R = %.3g (%.3g m/s)" % (
        r_out, g.get("azimuthal_max_radial_mps", float("nan"))), verdict(abs(r_out - 1.5) <= 0.3))
                if finite(r_out) else na(W, what, "r/R near 1.5"))

    # Mobilisation, heights, speeds: judged once, by `dustwake run` (src/cli/spec_table.cpp)
    # into spec_8_2.md; a run without it says so.
    if run.has("spec_8_2.md"):
        for statement, paper, ours, v in spec_md_rows(run.file("spec_8_2.md")):
            rows.append((direct_entrainment_section(statement), statement, paper, ours, v))
    else:
        rows.append(na("Mobilisation, heights, speeds (Figs. 14-20)",
                       "The direct-entrainment statements at 2 s and 3 s", "see SPEC 8.2",
                       "no spec_8_2.md in this run (output.spec_table = true writes it)"))

    B = "Bombardment, 100 um, 2.2 s (section 5.3)"
    # The bombardment statements judge only a run with bombardment: one that rebounded or
    # ejected anything (summary.json events), or whose case has [dust.bombardment].
    events = run.summary.get("events") or {}
    case_text = open(run.file("case.toml")).read() if run.has("case.toml") else ""
    bombarded = (events.get("rebound", 0) or 0) + (events.get("ejection", 0) or 0) > 0 or \
        "[dust.bombardment]" in case_text
    population = read_csv(run.file("dust_population.csv")) \
        if run.has("dust_population.csv") and bombarded else None
    classes = run.dust().get("classes") or []
    c100 = next((c for c in classes if abs(c["diameter_um"] - 100) < 1e-4), None)
    what = "Direct entrainment from about 0.38 s (pass within 0.1 s)"
    t0 = c100.get("first_mobilised_s", -1) if c100 else None
    rows.append((B, what, "0.38 s", "%.3g s" % t0 if t0 >= 0 else "never",
                 verdict(t0 >= 0 and abs(t0 - 0.38) <= 0.1)) if c100
                else na(B, what, "0.38 s"))
    splash_cols = [k for k in (population or {}) if k != "t_s" and "cluster" not in k
                   and ("rebound" in k or "eject" in k)]  # grains_rebound, grains_ejected
    what = "Bombardment about 0.10 s after direct entrainment"
    if population and splash_cols and c100 and t0 is not None and t0 >= 0:
        first = next((t for i, t in enumerate(population["t_s"])
                      if any(population[k][i] > 0 for k in splash_cols)), None)
        rows.append((B, what, "0.10 s later", "%.3g s later" % (first - t0) if first is not None
                     else "no bombardment", verdict(first is not None and
                                                    abs(first - t0 - 0.10) <= 0.1)))
    else:
        rows.append(na(B, what, "0.10 s later", "needs dust_population.csv (bombardment)"))
    # dustwake's dust_population.csv: represented_grains and grains_<origin>; other files:
    # every column that is not a time or a cluster count.
    grain_cols = [k for k in (population or {}) if k.startswith("grains_")] or \
        [k for k in (population or {}) if k != "t_s" and "cluster" not in k]
    what = "Exponential growth after about 1 s"
    rows.append(na(B, what, "from about 1 s", "needs dust_population.csv (bombardment)")
                if not grain_cols else (B, what, "from about 1 s", "see dust_population.png",
                                        "n/a"))
    what = "About 1.7e7 particles at 2.2 s (pass within a factor 3)"
    if grain_cols and population["t_s"] and population["t_s"][-1] >= 2.2 - 1e-3:
        i = min(range(len(population["t_s"])), key=lambda j: abs(population["t_s"][j] - 2.2))
        total = population["represented_grains"][i] if "represented_grains" in population \
            else sum(population[k][i] for k in grain_cols)
        rows.append((B, what, "1.7e7", "%.3g" % total, verdict(1.7e7 / 3 < total < 3 * 1.7e7)))
    else:
        rows.append(na(B, what, "1.7e7", "needs dust_population.csv reaching 2.2 s"))
    what = "Speeds up to 34 m/s"
    vmax = run.dust().get("max_speed_mps")
    rows.append((B, what, "34 m/s", "%.3g m/s (largest at the end)" % vmax, "n/a")
                if finite(vmax) else na(B, what, "34 m/s"))
    rows.append(na(B, "Cloud shape unchanged by bombardment; concentration near the ground higher",
                   "unchanged; higher", "needs runs with and without bombardment"))
    if not bombarded:  # the direct-entrainment rows above judge such a run; these need one
        rows.extend(na(B, r[1], r[2], "needs a run with [dust.bombardment]")
                    for r in [r for r in rows if r[0] == B])
        rows[:] = [r for r in rows if r[0] != B or r[4] == "n/a" and r[3].startswith("needs a run")]
    c1 = next((c for c in classes if abs(c["diameter_um"] - 1) < 1e-6), None)
    what = "No mobilisation at 1 um (with bombardment)"
    if c1 and population and bombarded:
        f = c1.get("ever_mobilised_fraction", float("nan"))
        rows.append((B, what, "0", pct(f), verdict(f == 0)))
    else:
        rows.append(na(B, what, "0", "needs a 1 um class with bombardment"))

    M = "Multi-rotor (section 6, 100 um)"
    rows.append(na(M, "Coaxial counter-rotating (2 + 2 blades, 0.1 R apart, mean height R) "
                   "differs little from the 4-blade rotor", "little difference",
                   "needs the coaxial and the single-rotor runs"))
    rows.append(na(M, "Side-by-side (2 blades each, hubs 1.2 diameters apart, height R, co- and "
                   "counter-rotating) leaves a region of reduced uplift between the rotors",
                   "reduced uplift between", "needs the side-by-side runs"))
    return rows


# ----------------------------------------------------------------------------- report

def flatten(prefix, value, out):
    if isinstance(value, dict):
        for k, v in value.items():
            flatten(prefix + "." + k if prefix else k, v, out)
    elif isinstance(value, list):
        if value and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value) \
                and len(value) <= 8:
            out.append((prefix, "[" + ", ".join("%.6g" % v for v in value) + "]"))
        elif prefix.endswith(("histograms", "views", "radial_profiles")):
            out.append((prefix, "%d entries" % len(value)))
        else:
            for i, v in enumerate(value):
                flatten("%s[%d]" % (prefix, i), v, out)
    elif isinstance(value, float):
        out.append((prefix, "%.6g" % value))
    else:
        out.append((prefix, str(value)))


STYLE = """
body { font-family: sans-serif; margin: 2em; max-width: 1100px; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.9em; }
td, th { border: 1px solid #ccc; padding: 0.25em 0.5em; text-align: left; vertical-align: top; }
th { background: #eee; }
td.pass { background: #d6f5d6; } td.miss { background: #f8d0d0; } td.na { color: #777; }
pre { background: #f6f6f6; padding: 0.5em; overflow-x: auto; font-size: 0.85em; }
figure { display: inline-block; margin: 0.5em; } figure img { max-width: 520px; }
figcaption { font-size: 0.85em; }
"""


def run_section(run, figure_dir):
    e = html.escape
    s = run.summary
    out = ["<h2>%s</h2>" % e(os.path.abspath(run.path))]
    out.append("<p>Case <code>%s</code>, dustwake %s: %.4g s simulated in %s steps, wall time "
               "%.4g s%s.</p>" % (e(str(s.get("case", "?"))), e(str(s.get("version", "?"))),
                                  s.get("sim_time_s", float("nan")), s.get("steps", "?"),
                                  s.get("wall_time_s", float("nan")),
                                  ", interrupted" if s.get("interrupted") else ""))
    out.append("<h3>Case</h3>")
    if run.has("case.toml"):
        with open(run.file("case.toml"), errors="replace") as f:
            out.append("<pre>%s</pre>" % e(f.read()))
    else:
        out.append("<p>No copy of the case in the run directory (case.toml); the summary names "
                   "it: <code>%s</code>.</p>" % e(str(s.get("case", "?"))))
    out.append("<h3>Summary numbers</h3><table><tr><th>summary.json key</th><th>value</th></tr>")
    items = []
    flatten("", s, items)
    for k, v in items:
        out.append("<tr><td><code>%s</code></td><td>%s</td></tr>" % (e(k), e(v)))
    out.append("</table>")
    if is_reference_case(run):
        rows = spec_statements(run)
        counts = {v: sum(1 for r in rows if r[4] == v) for v in ("pass", "miss", "n/a")}
        source = "spec_8_2.md and summary.json" if run.has("spec_8_2.md") else "summary.json"
        out.append("<h3>SPEC 8.2: what the paper reports</h3><p>%d statements: %d pass, %d miss, "
                   "%d not judged (n/a) on this run. Values from %s.</p>"
                   % (len(rows), counts["pass"], counts["miss"], counts["n/a"], source))
        out.append("<table><tr><th>topic</th><th>statement</th><th>paper</th><th>dustwake</th>"
                   "<th>verdict</th></tr>")
        for section, statement, paper, ours, v in rows:
            cls = {"pass": "pass", "miss": "miss"}.get(v, "na")
            mark = {"pass": "&#10004; pass", "miss": "&#10008; miss"}.get(v, e(v))
            out.append("<tr><td>%s</td><td>%s</td><td>%s</td><td>%s</td><td class=\"%s\">%s</td>"
                       "</tr>" % (e(section), e(statement), e(paper), e(ours), cls, mark))
        out.append("</table>")
    else:
        out.append("<p>Not one of the paper's reference cases: no SPEC 8.2 table.</p>")
    pngs = sorted(glob.glob(os.path.join(figure_dir, "*.png")))
    if pngs:
        out.append("<h3>Figures</h3>")
        for png in pngs:
            with open(png, "rb") as f:
                data = base64.b64encode(f.read()).decode("ascii")
            out.append("<figure><img alt=\"%s\" src=\"data:image/png;base64,%s\">"
                       "<figcaption>%s</figcaption></figure>"
                       % (e(os.path.basename(png)), data, e(os.path.basename(png))))
    return "\n".join(out)


def make_report(runs, out_file):
    parts = ["<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>dustwake report</title>"
             "<style>%s</style></head><body><h1>dustwake report</h1>" % STYLE]
    for run in runs:
        figure_dir = run.file("figures")
        make_figures(run, figure_dir, quiet=True)
        parts.append(run_section(run, figure_dir))
    parts.append("</body></html>\n")
    tmp = out_file + ".tmp"
    try:
        with open(tmp, "w") as f:
            f.write("\n".join(parts))
        os.replace(tmp, out_file)
    except OSError as e:
        raise InputError("cannot write %s: %s" % (out_file, e.strerror or e))
    print("wrote %s (%d run%s)" % (out_file, len(runs), "" if len(runs) == 1 else "s"))


# ----------------------------------------------------------------------------- main

def main(argv):
    parser = argparse.ArgumentParser(prog="dustwake_plot.py", description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("plot", help="write PNG figures of a run")
    p.add_argument("run_dir")
    p.add_argument("--out", help="figure directory (default RUN_DIR/figures)")
    r = sub.add_parser("report", help="write one HTML page for one or more runs")
    r.add_argument("run_dirs", nargs="+")
    r.add_argument("--out", help="HTML file (default RUN_DIR/report.html of the first run)")
    sub.add_parser("check", help="exit 0 when matplotlib can be imported")
    args = parser.parse_args(argv)
    import_matplotlib()
    if args.command == "check":
        return 0
    try:
        if args.command == "plot":
            run = Run(args.run_dir)
            make_figures(run, args.out or run.file("figures"))
        else:
            runs = [Run(d) for d in args.run_dirs]
            make_report(runs, args.out or runs[0].file("report.html"))
    except InputError as e:
        sys.stderr.write("dustwake %s: error: %s\n" % (args.command, e))
        return EXIT_INPUT
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
