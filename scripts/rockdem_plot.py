#!/usr/bin/env python3
"""Figures and report page of a rockdem results directory (what `rockdem plot DIR` runs).

A run directory (series.csv, summary.json, cracks.csv) gives
  stress_strain.png  stress against axial, lateral and volumetric strain, near the peak and
                     over the whole test (Fig. 14 style)
  cracks.png         cracks by type, as a percentage of the bonds, against axial strain, with the
                     stress and sigma_ci, sigma_cd marked (Fig. 17)
  crack_map.png      cracks in a central slab of stated thickness, side view (Figs. 5, 8, 20)
  deformation.png    with ParaView frames (output.vtk_strain): the section y = depth / 2 of the
                     last frame, the spheres it cuts coloured by their displacement beyond the
                     specimen's homogeneous deformation, by their local shear strain (a band
                     of it is a shear fault) and by their broken bonds: where it localised
                     (Fig. 20)
An envelope directory (envelope.csv, fit.json) gives
  envelope.png       peak sigma1 against sigma3 with the Hoek-Brown and Mohr-Coulomb fits (Fig. 12)
  mohr.png           the peak Mohr circles in the tau-sigma plane with the Mohr-Coulomb line
A calibration directory (calibration.json, history.csv) gives
  calibration.png    the error on each target against the point of the search
A resolution study (resolution.csv) gives
  resolution.png     E, nu, sigma_t, sigma_c against the particles across the specimen
A size study (size.csv) gives
  size.png           E, sigma_t, sigma_c against the specimen width, with the size effect of rock
Every directory then gets report.html (scripts/rockdem_report.py); with --report-only no figure
is drawn (and matplotlib is not needed), the page shows the figures already there.
"""
import csv
import json
import os
import sys

import rockdem_report


def end_this_script_first_when_memory_runs_out():
    """Where a job's memory runs out (a cgroup: Slurm's --mem, a container), the kernel ends the
    process it scores highest. That was the simulation that called this script, with the results
    of the tests still to come; the figures can be drawn again (rockdem plot). So this process,
    and the child that draws, are scored highest."""
    try:
        with open("/proc/self/oom_score_adj", "w") as f:
            f.write("1000")
    except OSError:  # not Linux, or no /proc
        pass


if __name__ == "__main__":  # run as the script, not imported (by the tests)
    end_this_script_first_when_memory_runs_out()  # before NumPy takes its memory

try:
    import numpy as np
except (ImportError, MemoryError) as e:  # under a tight ulimit -v; report.html needs none
    # (With OpenBLAS its libraries do not map, an ImportError; with the reference BLAS the
    # import gets further and runs out of memory in a regular expression of its own.)
    np = None
    NUMPY_ERROR = (str(e).strip().splitlines() or [type(e).__name__])[-1]

MPA = 1e-6
# The exit code when report.html is written but not all the figures were drawn (app/plot_command.cpp).
FIGURES_NOT_DRAWN = 3


def pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def read_csv(path, text_columns=(), only=None):
    """The columns of a CSV file by name: NumPy arrays of floats (a crack's type as 0 tensile,
    1 shear), or lists of strings for a column that is not numeric (envelope.csv's dir). Read
    row by row into the columns: a large UCS's cracks.csv has millions of rows, and held as a
    dict per row, as it was, a crack took about 1 KB (163 MB for 100 000 cracks). `only`: the
    names of the columns to keep (the crack map needs half of cracks.csv's)."""
    import array

    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader, None)
        if not header:
            return {}
        kept = [only is None or k in only for k in header]
        text = [k in text_columns for k in header]
        columns = [([] if t else array.array("d")) if keep else None for t, keep in zip(text, kept)]
        try:
            for row in reader:
                for k, value in enumerate(row[: len(header)]):
                    if not kept[k]:
                        continue
                    if text[k]:
                        columns[k].append(value)
                    elif header[k] == "type":  # crack type: 0 tensile, 1 shear
                        columns[k].append(0.0 if value == "tensile" else 1.0)
                    else:
                        columns[k].append(float(value))
        except ValueError:  # column k is not numeric: read again with it as text
            return read_csv(path, tuple(text_columns) + (header[k],), only)
    columns = [(k, c, t) for k, c, t in zip(header, columns, text) if c is not None]
    if not columns or not len(columns[0][1]):
        return {}
    return {k: c if t else np.frombuffer(c, dtype=float) for k, c, t in columns}


def save(fig, path, plt):
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def stress_label(test):
    return "tensile stress" if test == "tension" else r"$\sigma_1-\sigma_3$"


def plot_stress_strain(d, summary, s, plt):
    test, res = summary["test"], summary["results"]
    tension = test == "tension"
    q = (s["axial_stress"] - s["lateral_stress"]) * MPA
    e1, e3, ev = 100 * s["axial_strain"], 100 * s["lateral_strain"], 100 * s["volumetric_strain"]
    ip = int(np.argmax(q))
    fig, axes = plt.subplots(1, 1 if tension else 2, figsize=(7 if tension else 12, 5), squeeze=False)
    for k, ax in enumerate(axes[0]):
        ax.plot(e1, q, "k-", label=stress_label(test) + r" vs $\varepsilon_1$")
        if not tension:
            ax.plot(e3, q, "b-", label=r"vs $\varepsilon_3$ (lateral)")
            ax.plot(ev, q, "r-", label=r"vs $\varepsilon_v$ (volumetric)")
            ax.axvline(0, color="0.7", lw=0.5)
            ax.axhline(q[ip], color="0.8", lw=0.5, ls=":")
        if k == 0 and not tension:
            # To a little after the peak: the pre-peak dilatancy and the moduli.
            near = e1 <= 1.3 * e1[ip] if e1[ip] > 0 else np.ones_like(e1, dtype=bool)
            lo = 1.5 * min(e3[: ip + 1].min(), ev[: ip + 1].min(), 0.0)
            hi = max(e1[near].max(), ev[: ip + 1].max())
            pad = 0.05 * (hi - lo)
            ax.set_xlim(lo - pad, hi + pad)
            ax.set_title("to the peak")
        elif not tension:
            ax.set_title("whole test (post-peak: the gauges follow the fragments)")
        ax.set_ylim(min(0.0, q.min()), 1.08 * q.max())
        ax.set_xlabel("strain [%] (compression positive)")
        ax.set_ylabel(stress_label(test) + " [MPa]")
        ax.legend(loc="best", fontsize=8)
        ax.grid(alpha=0.3)
    if test == "triaxial":
        conf = summary["config"].get("test", {}).get("confining_stress", 0) * MPA
        head = (rf"triaxial, $\sigma_3$ = {conf:g} MPa: peak $\sigma_1-\sigma_3$ = "
                rf"{res['peak_stress'] * MPA:.1f} MPa ($\sigma_1$ = {res['peak_axial_stress'] * MPA:.1f} MPa)")
    elif test == "ucs":
        head = rf"UCS: $\sigma_c$ = {res['peak_stress'] * MPA:.1f} MPa"
    else:
        head = rf"direct tension: $\sigma_t$ = {res['peak_stress'] * MPA:.2f} MPa"
    nu = res.get("poisson_ratio")
    nu_text = rf"$\nu$ {nu:.2f}" if nu is not None else r"$\nu$ ?"
    if nu is not None and not rockdem_report.is_elastic_nu(nu):
        nu_text += " (not elastic)"
    e = res.get("young_modulus")
    fig.suptitle(head + (f", E {e / 1e9:.1f} GPa, " if e else ", ") + nu_text, fontsize=11)
    return save(fig, os.path.join(d, "stress_strain.png"), plt)


def plot_crack_history(d, summary, s, plt):
    test, res = summary["test"], summary["results"]
    bonds = summary.get("specimen", {}).get("bonds") or 0
    scale, unit = (100.0 / bonds, "% of the {:,} bonds".format(bonds)) if bonds else (1.0, "count")
    e1 = 100 * s["axial_strain"]
    q = (s["axial_stress"] - s["lateral_stress"]) * MPA
    t, sh = scale * s["tensile_cracks"], scale * s["shear_cracks"]
    fig, ax = plt.subplots(figsize=(8, 5))
    ax.plot(e1, t + sh, color="k", lw=2.5, alpha=0.35, label="all cracks")
    ax.plot(e1, t, "b-", lw=1, label="tensile")
    ax.plot(e1, sh, "r-", lw=1, label="shear")
    ax.set_xlabel(r"axial strain $\varepsilon_1$ [%]")
    ax.set_ylabel(f"cumulative cracks [{unit}]")
    ax2 = ax.twinx()
    ax2.plot(e1, q, color="0.5", lw=1, ls="--", label=stress_label(test))
    ax2.set_ylabel(stress_label(test) + " [MPa] (dashed)", color="0.35")
    ax2.set_ylim(bottom=min(0.0, q.min()))
    if test != "tension":
        # The phases of the paper's Fig. 17 (after Martin and Chandler): II linear
        # elastic to sigma_ci, III stable crack growth to sigma_cd, IV unstable
        # growth to the peak. Phase I (closure of pre-existing cracks) has no
        # counterpart in a specimen whose bonds are all intact at the start.
        ci, cd = res.get("crack_initiation_strain"), res.get("crack_damage_strain")
        pk = res.get("peak_strain")
        if ci is not None and cd is not None and pk is not None and 0 < ci < cd < pk:
            bounds = (0.0, 100 * ci, 100 * cd, 100 * pk)
            for k, (a, b, shade) in enumerate(zip(bounds, bounds[1:], ("0.95", "0.89", "0.82"))):
                ax.axvspan(a, b, color=shade, zorder=0)
                ax.text((a + b) / 2, 0.97, ("II", "III", "IV")[k], transform=ax.get_xaxis_transform(),
                        ha="center", va="top", fontsize=9, color="0.3")
        for key, name, c in (("crack_initiation", r"$\sigma_{ci}$", "g"), ("crack_damage", r"$\sigma_{cd}$", "m")):
            stress, strain = res.get(key + "_stress"), res.get(key + "_strain")
            if stress is None or strain is None:
                continue
            # In the legend, not beside the line: sigma_ci and sigma_cd often lie close.
            ax.axvline(100 * strain, color=c, ls=":", lw=1.2,
                       label=f"{name} = {stress * MPA:.0f} MPa ({stress / res['peak_stress']:.2f} of the peak)")
    lines = ax.get_legend_handles_labels()
    lines2 = ax2.get_legend_handles_labels()
    ax.legend(lines[0] + lines2[0], lines[1] + lines2[1], loc="upper left", fontsize=8)
    ax.set_title("crack history")
    return save(fig, os.path.join(d, "cracks.png"), plt)


def plot_crack_map(d, summary, plt):
    """The cracks of the central slab, side view: all of them, and beside them those that
    formed after the peak (where a fault or splitting plane localises; Fig. 20), or, when the
    test stopped at or just after its peak, those of the last quarter of its strain."""
    c = read_csv(os.path.join(d, "cracks.csv"), only=("axial_strain", "x", "y", "z", "type"))
    spec = summary.get("config", {}).get("specimen", {})
    width = spec.get("width") or 0.05
    depth = spec.get("depth") or width
    thickness = depth / 3
    fig, axes = plt.subplots(1, 2, figsize=(8, 7), sharey=True)
    late_title = "after the peak"
    if c:
        # The specimen spans 0..depth in y: the slab is its middle third.
        sel = np.abs(c["y"] - depth / 2) < thickness / 2
        e = c["axial_strain"]
        peak = summary.get("results", {}).get("peak_strain") or 0.0
        late = e > peak
        # A test stopped at (or just after) its peak has no post-peak to speak of.
        if len(e) and e.max() - peak < 0.1 * e.max():
            cut = 0.75 * e.max()
            late = e > cut
            late_title = f"in the last quarter of the test\n(strain > {100 * cut:.2f} %; the peak is at its end)"
        for ax, which in zip(axes, (np.ones_like(sel), late)):
            for t, colour, name in ((0.0, "b", "tensile"), (1.0, "r", "shear")):
                m = sel & which & (c["type"] == t)
                ax.scatter(1e3 * c["x"][m], 1e3 * c["z"][m], s=2, c=colour, label=f"{name} ({m.sum()})")
            ax.legend(loc="upper right", fontsize=7, markerscale=4)
    axes[0].set_title("all cracks", fontsize=10)
    axes[1].set_title("cracks formed " + late_title, fontsize=10)
    for ax in axes:
        ax.set_xlim(0, 1e3 * width)
        ax.set_aspect("equal")
        ax.set_xlabel("x [mm]")
    axes[0].set_ylabel("z [mm] (loading axis)")
    fig.suptitle(f"cracks in the central slab, {1e3 * thickness:.1f} mm thick "
                 f"(middle third of {1e3 * depth:.0f} mm in y)", fontsize=10)
    return save(fig, os.path.join(d, "crack_map.png"), plt)


def read_vtu(path):
    """The point arrays and points of a VTU file as rockdem writes it (src/io/vtk_writer.cpp:
    raw appended data, a UInt64 byte count before each array)."""
    import re

    with open(path, "rb") as f:
        raw = f.read()
    start = raw.index(b'<AppendedData encoding="raw">')
    base = raw.index(b"_", start) + 1
    head = raw[:start].decode()
    types = {"Float64": np.float64, "Int32": np.int32, "Int64": np.int64, "UInt8": np.uint8}
    out = {}
    for m in re.finditer(r'<DataArray type="(\w+)"(?: Name="(\w+)")? NumberOfComponents="(\d+)"'
                         r' format="appended" offset="(\d+)"', head):
        kind, name, comps, offset = m.group(1), m.group(2) or "points", int(m.group(3)), int(m.group(4))
        at = base + offset
        size = int(np.frombuffer(raw, np.uint64, 1, at)[0])
        values = np.frombuffer(raw, types[kind], size // np.dtype(types[kind]).itemsize, at + 8)
        out[name] = values.reshape(-1, comps) if comps > 1 else values
    return out


def local_shear_strain(x0, x1, reach):
    """Each sphere's von Mises shear strain, sqrt(e':e' / 2) of the Green-Lagrange strain e of the
    deformation gradient F that carries the separations d0 of its neighbours (centres within
    `reach` of its own in x0) to theirs in x1 best in least squares: F = W V^-1 with
    V = sum d0 d0^T, W = sum d1 d0^T (Falk and Langer's local strain, 1998; OVITO's "atomic
    strain"). Zero for any rigid motion; a band of high values is a shear band. NaN for a sphere
    with fewer than four neighbours. None without scipy (its k-d tree finds the neighbours)."""
    try:
        from scipy.spatial import cKDTree
    except ImportError:
        return None
    pairs = cKDTree(x0).query_pairs(reach, output_type="ndarray")
    i = np.concatenate([pairs[:, 0], pairs[:, 1]])
    j = np.concatenate([pairs[:, 1], pairs[:, 0]])
    d0, d1 = x0[j] - x0[i], x1[j] - x1[i]
    n = len(x0)
    v = np.zeros((n, 3, 3))
    w = np.zeros((n, 3, 3))
    np.add.at(v, i, d0[:, :, None] * d0[:, None, :])
    np.add.at(w, i, d1[:, :, None] * d0[:, None, :])
    ok = np.bincount(i, minlength=n) >= 4
    ok[ok] = np.abs(np.linalg.det(v[ok])) > 0  # neighbours not all in one plane
    eta = np.full(n, np.nan)
    f = w[ok] @ np.linalg.inv(v[ok])
    e = 0.5 * (np.transpose(f, (0, 2, 1)) @ f - np.eye(3))
    dev = e - np.trace(e, axis1=1, axis2=2)[:, None, None] / 3 * np.eye(3)
    eta[ok] = np.sqrt(0.5 * np.sum(dev * dev, axis=(1, 2)))
    return eta


def plot_deformation(d, summary, plt):
    """The section y = depth / 2 of the last ParaView frame: each sphere it cuts, at its place,
    coloured by its displacement beyond the homogeneous deformation that fits the whole specimen
    best (a vertical seam is a splitting plane), by its local shear strain since the start (an
    inclined band is a shear fault: the blocks on either side of one move as rigid bodies, which
    the displacement shows less clearly) and by its share of broken bonds. None without frames."""
    import glob

    frames = sorted(glob.glob(os.path.join(d, "vtk", "particles_*.vtu")))
    if not frames:
        return None
    v = read_vtu(frames[-1])
    x, u = v["points"], v["displacement"]
    x0 = x - u
    # u = A x0 + b by least squares over every sphere: what is left is not homogeneous.
    design = np.hstack([x0, np.ones((len(x0), 1))])
    coef, *_ = np.linalg.lstsq(design, u, rcond=None)
    rest = np.linalg.norm(u - design @ coef, axis=1)
    # Neighbours within three of the largest radii: some 30 spheres, two grains around.
    eta = local_shear_strain(x0, x, 3.0 * v["radius"].max())
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Circle

    spec = summary.get("config", {}).get("specimen", {})
    depth = spec.get("depth") or spec.get("width") or 0.05
    # The section y = depth / 2: each sphere it cuts, as the circle it cuts.
    dy = x[:, 1] - depth / 2
    r = v["radius"]
    sel = np.abs(dy) < r
    cut = np.sqrt(r[sel] ** 2 - dy[sel] ** 2)
    series = read_csv(os.path.join(d, "series.csv"))
    strain = series["axial_strain"][-1] if series else None
    panels = [(1e6 * rest, "viridis", 1e6 * np.percentile(rest, 99) if len(rest) else 1.0,
               r"displacement beyond homogeneous [$\mu$m]", "non-homogeneous displacement")]
    if eta is not None:
        panels.append((eta, "inferno", np.nanpercentile(eta, 98) if np.isfinite(eta).any() else 1.0,
                       "von Mises shear strain since the start", "local shear strain"))
    panels.append((v["damage"], "magma_r", 1.0, "broken share of the sphere's bonds", "damage"))
    fig, axes = plt.subplots(1, len(panels), figsize=(4 * len(panels), 7), sharey=True)
    for ax, (values, cmap, vmax, label, title) in zip(axes, panels):
        values = values[sel]
        discs = PatchCollection([Circle((1e3 * a, 1e3 * b), 1e3 * c)
                                 for a, b, c in zip(x[sel, 0], x[sel, 2], cut)], cmap=cmap)
        discs.set_array(values)
        discs.set_clim(0, vmax)
        ax.add_collection(discs)
        ax.autoscale_view()
        fig.colorbar(discs, ax=ax, shrink=0.6, label=label)
        ax.set_aspect("equal")
        ax.set_xlabel("x [mm]")
        ax.set_title(title, fontsize=10)
    axes[0].set_ylabel("z [mm] (loading axis)")
    when = f" at {100 * strain:.2f} % axial strain" if strain is not None else ""
    fig.suptitle(f"section y = {1e3 * depth / 2:.1f} mm of the last frame{when} "
                 f"({os.path.basename(frames[-1])})", fontsize=10)
    return save(fig, os.path.join(d, "deformation.png"), plt)


def plot_run(d, summary, plt):
    s = read_csv(os.path.join(d, "series.csv"))
    if not s:
        return []
    out = [plot_stress_strain(d, summary, s, plt), plot_crack_history(d, summary, s, plt),
           plot_crack_map(d, summary, plt)]
    deformation = plot_deformation(d, summary, plt)
    return out + ([deformation] if deformation else [])


def hoek_brown(x, sc, m, s):
    return x + sc * np.sqrt(np.maximum(m * x / sc + s, 0))


def plot_envelope(d, plt):
    e = read_csv(os.path.join(d, "envelope.csv"))
    with open(os.path.join(d, "fit.json")) as f:
        fit = json.load(f)
    s3 = e["confining_stress"] * MPA
    s1 = e["peak_axial_stress"] * MPA
    x = np.linspace(0, max(s3.max(), 1) * 1.1, 200)
    fig, ax = plt.subplots(figsize=(6.5, 5))
    seeds = np.unique(e["seed"]) if "seed" in e else np.array([])
    if len(seeds) > 1:  # --seeds: every specimen's peak, and their mean +- s.d. at each sigma3
        ax.plot(s3, s1, "o", color="0.55", ms=4, label=f"rockdem peaks, {len(seeds)} specimens")
        levels = np.unique(s3)
        means = np.array([s1[s3 == v].mean() for v in levels])
        sds = np.array([s1[s3 == v].std(ddof=1) if (s3 == v).sum() > 1 else 0.0 for v in levels])
        ax.errorbar(levels, means, yerr=sds, fmt="ks", ms=5, capsize=4, label="mean ± s.d.")
    else:
        ax.plot(s3, s1, "ko", label="rockdem peaks")
    # A fit that is no failure envelope (fit.json's "valid": the peaks rise
    # less than sigma3, or fall) is not drawn; the title says so.
    hb = fit.get("hoek_brown")
    mc = fit.get("mohr_coulomb")
    none = [name for name, f in (("Hoek-Brown", hb), ("Mohr-Coulomb", mc)) if f and f.get("valid") is False]
    if hb and hb.get("sigma_c") and hb.get("valid", True):
        ax.plot(x, hoek_brown(x, hb["sigma_c"] * MPA, hb["m"], hb["s"]), "b-",
                label=rf"Hoek-Brown $\sigma_c$={hb['sigma_c'] * MPA:.0f} MPa, m={hb['m']:.1f}, s={hb['s']:.2f}")
    if mc and mc.get("slope") and mc.get("valid", True):
        ax.plot(x, mc["intercept"] * MPA + mc["slope"] * x, "r--",
                label=rf"Mohr-Coulomb c={mc['cohesion'] * MPA:.1f} MPa, $\phi$={mc['friction_angle_deg']:.1f}$^\circ$")
    ref = fit.get("reference_hoek_brown")
    if ref:
        ax.plot(x, hoek_brown(x, ref["sigma_c"] * MPA, ref["m"], ref["s"]), color="0.5", ls=":",
                label=rf"{ref.get('name', 'reference')}: $\sigma_c$={ref['sigma_c'] * MPA:.0f} MPa, "
                      rf"m={ref['m']:.1f}, s={ref['s']:.2f}")
    ax.set_xlabel(r"$\sigma_3$ [MPa]")
    ax.set_ylabel(r"$\sigma_1$ at peak [MPa]")
    # Too few peaks to fit is said as such (fit.json's problem), not as peaks that rise too little.
    too_few = next((f["problem"] for f in (hb, mc) if f and str(f.get("problem", "")).startswith("no fit")), None)
    ax.set_title(r"failure envelope, $\sigma_1$-$\sigma_3$" +
                 (f"\n{too_few}" if too_few else
                  f"\nno {' or '.join(none)} envelope: the peak $\\sigma_1$ rises less than $\\sigma_3$" if none else ""),
                 fontsize=10 if none else None)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    out = [save(fig, os.path.join(d, "envelope.png"), plt)]

    fig, ax = plt.subplots(figsize=(8, 4.8))
    a = np.linspace(0, np.pi, 181)
    for lo, hi in zip(s3, s1):
        c, r = (hi + lo) / 2, (hi - lo) / 2
        ax.plot(c + r * np.cos(a), r * np.sin(a), "k-", lw=0.8)
    smax = s1.max() * 1.05
    if mc and mc.get("slope") and mc.get("valid", True):
        sig = np.linspace(0, smax, 100)
        ax.plot(sig, mc["cohesion"] * MPA + np.tan(np.radians(mc["friction_angle_deg"])) * sig, "r--",
                label=rf"Mohr-Coulomb $\tau$ = {mc['cohesion'] * MPA:.1f} MPa + $\sigma$ tan {mc['friction_angle_deg']:.1f}$^\circ$")
        ax.legend(fontsize=8, loc="upper left")
    ax.set_xlim(min(0.0, s3.min()), smax)
    ax.set_ylim(0, 0.6 * smax)
    ax.set_aspect("equal")
    ax.set_xlabel(r"normal stress $\sigma$ [MPa]")
    ax.set_ylabel(r"shear stress $\tau$ [MPa]")
    ax.set_title(f"Mohr circles at the peak ({len(s3)} tests)")
    ax.grid(alpha=0.3)
    out.append(save(fig, os.path.join(d, "mohr.png"), plt))
    return out


def point_tests(h, cal):
    """What each point of a search ran: a tension test, its UCS specimens
    (calibrate.compression_specimens) and the envelope's triaxial tests (the
    rest of the tests a point, history.csv's first count of simulations)."""
    ucs = int(cal.get("compression_specimens") or 1)
    triaxial = max(0, int(h["simulations"][0]) - 1 - ucs)
    parts = ["a tension test", f"{ucs} UCS tests" if ucs > 1 else "a UCS test"]
    if triaxial:
        parts.append(f"{triaxial} triaxial tests" if triaxial > 1 else "a triaxial test")
    return ", ".join(parts[:-1]) + " and " + parts[-1]


def plot_calibration(d, plt):
    h = read_csv(os.path.join(d, "history.csv"))
    with open(os.path.join(d, "calibration.json")) as f:
        cal = json.load(f)
    if not h:
        return []
    fig, ax = plt.subplots(figsize=(8, 5))
    sims = h["point"]
    for key, name, style in (("young_modulus", "E", "b"), ("poisson_ratio", r"$\nu$", "g"),
                             ("tensile_strength", r"$\sigma_t$", "c"), ("compressive_strength", r"$\sigma_c$", "r"),
                             ("friction_angle_deg", r"envelope $\phi$", "m"), ("hoek_brown_m", "Hoek-Brown m", "y")):
        target = cal["targets"].get(key)
        if not target or key not in h:
            continue
        v = h[key]
        ok = np.isfinite(v)
        if ok.any():
            ax.plot(sims[ok], 100 * (v[ok] / target - 1), style + "o-", ms=4, lw=1, label=name)
    tol = 100 * cal.get("tolerance", 0.05)
    ax.axhspan(-tol, tol, color="0.9", label=f"within {tol:g} % (E, " + r"$\sigma_t$, $\sigma_c$)")
    best = cal.get("best_point")
    if best:
        ax.axvline(best, color="k", ls=":", lw=1, label=f"best: point {best} (the result)")
    ax.axhline(0, color="0.5", lw=0.5)
    ax.set_xlabel(f"point of the search ({point_tests(h, cal)} each)")
    ax.set_ylabel("difference to the target [%]")
    ax.set_title("calibration: " + ("converged" if cal.get("converged") else "not converged"))
    ax.legend(fontsize=8, ncol=2)
    ax.grid(alpha=0.3)
    return [save(fig, os.path.join(d, "calibration.png"), plt)]


LOWER_BOUND = "a lower bound (stopped before its peak)"
NOT_ELASTIC = "not elastic (cracking in the fit window)"


def not_peaks(values):
    """The runs whose peak_passed is 0 (a strength that is a lower bound); False for a 1 and
    for a study of a build before peak_passed (no column or empty cells)."""
    return np.array([v in (0.0, "0") for v in values], dtype=bool)


def plot_resolution(d, plt):
    r = read_csv(os.path.join(d, "resolution.csv"))
    if not r:
        return []
    tests = np.array(r["test"])
    lower = not_peaks(r.get("peak_passed", [None] * len(tests)))
    # Only the panels of the tests the study ran (a tension-only study: σt
    # alone, not an empty grid with one panel in its corner).
    panels = [p for p in rockdem_report.STUDY_PROPERTIES
              if p[2] in r and ((tests == p[1]) & np.isfinite(r[p[2]])).any()]
    if not panels:
        return []
    rows = 1 if len(panels) <= 3 else 2
    columns = -(-len(panels) // rows)
    fig, axes = plt.subplots(rows, columns, figsize=(5 * columns, 3.75 * rows + 0.5), squeeze=False)
    for ax in axes.flat[len(panels):]:
        ax.set_visible(False)
    for ax, (name, test, col, scale, unit) in zip(axes.flat, panels):
        m = (tests == test) & np.isfinite(r[col])
        x, y, n = r["particles_across"][m], r[col][m] * scale, r["spheres"][m]
        ax.plot(x, y, "o", color="0.4", ms=4, label="one seed")
        flagged = []  # marks that only this panel has, with their own legend
        if col == "peak_stress" and lower[m].any():  # a strength that is only a bound
            flagged += ax.plot(x[lower[m]], y[lower[m]], "^", mfc="none", color="C3", ms=9, label=LOWER_BOUND)
        if col == "poisson_ratio":  # outside (-1, 0.5): flagged as in the table
            bad = ~np.array([rockdem_report.is_elastic_nu(v) for v in y])
            if bad.any():
                flagged += ax.plot(x[bad], y[bad], "s", mfc="none", color="C3", ms=9, label=NOT_ELASTIC)
        if flagged and ax is not axes.flat[0]:
            ax.legend(handles=flagged, fontsize=7)
        counts = np.unique(n)
        means = np.array([y[n == c].mean() for c in counts])
        across = np.array([x[n == c].mean() for c in counts])
        ax.plot(across, means, "k-", lw=1.5, label="mean over seeds")
        ax.axhspan(0.95 * means[-1], 1.05 * means[-1], color="0.9", label="finest ± 5 %")
        ax.set_xscale("log")
        # Ticks at the resolutions run: particles across, and the sphere count.
        ax.set_xticks(across, [f"{a:.1f}\n({c:,.0f})" for a, c in zip(across, counts)])
        ax.xaxis.set_minor_formatter(plt.NullFormatter())
        ax.set_xlabel("particles across the specimen (spheres)")
        ax.set_ylabel(f"{name} [{unit}]" if unit else name)
        ax.set_title(f"{name} ({test})")
        ax.grid(alpha=0.3, which="both")
    axes.flat[0].legend(fontsize=8)
    fig.suptitle("resolution study:" + ("\n" if columns < 2 else " ") +
                 "the same rock and specimen, more and smaller spheres")
    return [save(fig, os.path.join(d, "resolution.png"), plt)]


def plot_size(d, plt):
    rows = rockdem_report.read_size_rows(d)
    if not rows:
        return []
    panels = [p for p in rockdem_report.STUDY_PROPERTIES if p[0] != "ν"]
    panels = [p for p in panels if rockdem_report.size_means(rows, p[1], p[2])]
    if not panels:
        return []
    fig, axes = plt.subplots(1, len(panels), figsize=(4.2 * len(panels), 4.2), squeeze=False)
    for ax, (name, test, col, scale, unit) in zip(axes.flat, panels):
        means = rockdem_report.size_means(rows, test, col)
        w = np.array(list(means))
        for x, v in means.items():
            ax.plot([x] * len(v), np.array(v) * scale, "o", color="0.4", ms=4,
                    label="one seed" if x == w[0] else None)
        m = np.array([np.mean(v) for v in means.values()]) * scale
        ax.plot(w, m, "k-", lw=1.5, label="mean over seeds")
        bound = [(1e3 * float(r["width"]), float(r[col]) * scale) for r in rows
                 if col == "peak_stress" and r["test"] == test and r.get("peak_passed") == "0"]
        if bound:  # a strength that is only a bound
            ax.plot(*zip(*bound), "^", mfc="none", color="C3", ms=9, label=LOWER_BOUND)
        if name in ("σc", "σt"):
            ref = rockdem_report.size_reference_width(means)
            x = np.geomspace(w.min() * 0.9, w.max() * 1.1, 50)
            ax.plot(x, m[list(w).index(ref)] * (ref / x) ** rockdem_report.SIZE_EFFECT_EXPONENT, "b--",
                    label=f"rock: (50/d)^0.18, at {ref:g} mm")
        ax.set_xscale("log")
        ax.set_xticks(w, [f"{x:g}" for x in w])
        ax.xaxis.set_minor_formatter(plt.NullFormatter())
        ax.set_xlabel("specimen width d [mm] (log scale)")
        ax.set_ylabel(f"{name} [{unit}]" if unit else name)
        ax.set_title(f"{name} ({test})")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7)
    fig.suptitle("size study: the same rock and grain size, larger specimens")
    return [save(fig, os.path.join(d, "size.png"), plt)]


# NumPy's BLAS (OpenBLAS) maps a buffer of 128 MB at its first call, which matplotlib's transforms
# make, and where ulimit -v leaves no room for it, it tries again for ever: the script hung, and
# the run that had called it never returned. So the buffer is taken first, where the room is
# checked; anything else that does not fit is a MemoryError.
BLAS_BUFFER = 128 * 2**20


def address_space_left():
    """Bytes of address space this process may still map under ulimit -v; None without a limit."""
    import resource

    soft, _ = resource.getrlimit(resource.RLIMIT_AS)
    if soft == resource.RLIM_INFINITY:
        return None
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmSize:"):
                return soft - 1024 * int(line.split()[1])
    return None


class CannotDrawFigures(Exception):
    pass


def take_blas_buffer():
    if np is None:
        raise CannotDrawFigures(f"NumPy could not be loaded ({NUMPY_ERROR})")
    left = address_space_left()
    if left is not None and left < BLAS_BUFFER + 16 * 2**20:
        raise CannotDrawFigures(
            f"ulimit -v leaves this process {left / 1e6:.0f} MB of address space and NumPy's BLAS "
            f"alone maps {BLAS_BUFFER / 1e6:.0f} MB (where it cannot, it tries again for ever)")
    np.linalg.inv(np.eye(2))


def draw_figures(d):
    take_blas_buffer()
    plt = pyplot()
    kind = rockdem_report.kind_of(d)
    if kind == "envelope":
        return plot_envelope(d, plt)
    if kind == "calibration":
        return plot_calibration(d, plt)
    if kind == "study":
        return plot_resolution(d, plt)
    if kind == "size":
        return plot_size(d, plt)
    if kind == "run":
        with open(os.path.join(d, "summary.json")) as f:
            return plot_run(d, json.load(f), plt)
    return []


def draw_figures_apart(d):
    """draw_figures in a child process, which prints their paths: what matplotlib took goes back
    when it ends, so that report.html is written even where the figures ran out of memory (or
    failed otherwise). Whether they were all drawn; if not, the child has said why."""
    sys.stdout.flush()
    pid = os.fork()
    if pid == 0:
        code = 1  # a failure of any kind, said here; the parent writes the report still
        try:
            for p in draw_figures(d):
                print(p)
            code = 0
        except (CannotDrawFigures, MemoryError) as e:
            print(f"rockdem plot: not all the figures were drawn: {str(e) or 'out of memory'}",
                  file=sys.stderr)
        except BaseException:  # a failure of its own
            import traceback

            traceback.print_exc()
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)
    _, status = os.waitpid(pid, 0)
    if os.WIFSIGNALED(status):
        signal = os.WTERMSIG(status)
        print(f"rockdem plot: not all the figures were drawn: their process ended on signal "
              f"{signal}" + (" (SIGKILL: likely the kernel's, where memory ran out; it ends this "
                             "script before the run)" if signal == 9 else ""), file=sys.stderr)
    return os.WIFEXITED(status) and os.WEXITSTATUS(status) == 0


def main(argv):
    args = [a for a in argv[1:] if not a.startswith("--")]
    report_only = "--report-only" in argv[1:]
    if len(args) != 1:
        print("usage: rockdem_plot.py [--report-only] RESULTS_DIR", file=sys.stderr)
        return 2
    d = args[0]
    if rockdem_report.kind_of(d) is None:
        print(f"rockdem plot: '{d}' is not a rockdem results directory (no summary.json + series.csv, "
              "fit.json + envelope.csv, lab_report.json, calibration.json or report.md)", file=sys.stderr)
        return 2
    drawn = report_only or draw_figures_apart(d)
    print(rockdem_report.write_report(d))
    return 0 if drawn else FIGURES_NOT_DRAWN


if __name__ == "__main__":
    sys.exit(main(sys.argv))
