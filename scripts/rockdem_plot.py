#!/usr/bin/env python3
"""Figures of a rockdem results directory (what `rockdem plot DIR` runs).

A run directory (series.csv, summary.json, cracks.csv) gives
  stress_strain.png  deviator against axial, lateral and volumetric strain (Fig. 14 style)
  cracks.png         cumulative cracks by type against axial strain, sigma_ci and sigma_cd marked (Fig. 17)
  crack_map.png      cracks in the central slab of the specimen, side view (Figs. 5, 8, 20)
An envelope directory (envelope.csv, fit.json) gives
  envelope.png       peak sigma1 against sigma3 with the Hoek-Brown and Mohr-Coulomb fits (Fig. 12)
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return {}
    out = {}
    for k in rows[0]:
        if k == "type":  # crack type: 0 tensile, 1 shear
            out[k] = np.array([0.0 if r[k] == "tensile" else 1.0 for r in rows])
        else:
            try:
                out[k] = np.array([float(r[k]) for r in rows])
            except ValueError:  # a text column such as envelope.csv's dir
                out[k] = [r[k] for r in rows]
    return out


def plot_run(d, summary):
    s = read_csv(os.path.join(d, "series.csv"))
    test = summary["test"]
    res = summary["results"]
    tension = test == "tension"
    mpa = 1e-6
    q = (s["axial_stress"] - s["lateral_stress"]) * mpa
    e1, e3, ev = 100 * s["axial_strain"], 100 * s["lateral_strain"], 100 * s["volumetric_strain"]
    out = []

    fig, ax = plt.subplots(figsize=(7, 5))
    label = "tensile stress" if tension else r"$\sigma_1-\sigma_3$"
    ax.plot(e1, q, "k-", label=label + r" vs $\varepsilon_1$")
    if not tension:
        ax.plot(e3, q, "b-", label=r"vs $\varepsilon_3$")
        ax.plot(ev, q, "r-", label=r"vs $\varepsilon_v$")
        ax.axvline(0, color="0.7", lw=0.5)
        # Frame the test up to a little after the peak: once the specimen has
        # split, the lateral gauge follows flying fragments and would squash
        # the curves that matter into a corner.
        ip = int(np.argmax(q))
        near = e1 <= 1.3 * e1[ip] if e1[ip] > 0 else np.ones_like(e1, dtype=bool)
        lo = 1.5 * min(e3[: ip + 1].min(), ev[: ip + 1].min(), 0.0)
        hi = max(e1[near].max(), ev[: ip + 1].max())
        pad = 0.05 * (hi - lo)
        ax.set_xlim(lo - pad, hi + pad)
        ax.set_ylim(min(0.0, q.min()), 1.08 * q.max())
    ax.set_xlabel("strain [%]")
    ax.set_ylabel("stress [MPa]")
    conf = summary["config"].get("test", {}).get("confining_stress", 0) if test == "triaxial" else 0
    title = f"{test}"
    if test == "triaxial":
        title += rf" $\sigma_3$ = {conf * mpa:g} MPa"
    ax.set_title(title + f": peak {res['peak_stress'] * mpa:.1f} MPa, E {res['young_modulus'] / 1e9:.1f} GPa,"
                 rf" $\nu$ {res['poisson_ratio']:.2f}")
    ax.legend(loc="best", fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    out.append(os.path.join(d, "stress_strain.png"))
    fig.savefig(out[-1], dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(7, 5))
    ax.plot(e1, s["tensile_cracks"], "b-", label="tensile cracks")
    ax.plot(e1, s["shear_cracks"], "r-", label="shear cracks")
    ax.plot(e1, s["tensile_cracks"] + s["shear_cracks"], "k--", lw=0.8, label="all")
    ax.set_xlabel(r"axial strain $\varepsilon_1$ [%]")
    ax.set_ylabel("cumulative cracks")
    ax2 = ax.twinx()
    ax2.plot(e1, q, color="0.6", lw=1)
    ax2.set_ylabel("stress [MPa]", color="0.4")
    if not tension:
        for key, name, c in (("crack_initiation", r"$\sigma_{ci}$", "g"), ("crack_damage", r"$\sigma_{cd}$", "m")):
            eps = 100 * res[key + "_strain"]
            ax.axvline(eps, color=c, ls=":", lw=1)
            ax2.annotate(f"{name} = {res[key + '_stress'] * mpa:.0f} MPa", (eps, res[key + "_stress"] * mpa),
                         color=c, fontsize=8, xytext=(4, 4), textcoords="offset points")
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title("crack history")
    fig.tight_layout()
    out.append(os.path.join(d, "cracks.png"))
    fig.savefig(out[-1], dpi=120)
    plt.close(fig)

    c = read_csv(os.path.join(d, "cracks.csv"))
    fig, ax = plt.subplots(figsize=(4, 7))
    if c:
        yc = np.median(c["y"])
        width = np.ptp(c["x"]) if len(c["x"]) > 1 else 1.0
        sel = np.abs(c["y"] - yc) < width / 6
        for t, colour, name in ((0.0, "b", "tensile"), (1.0, "r", "shear")):
            m = sel & (c["type"] == t)
            ax.scatter(1e3 * c["x"][m], 1e3 * c["z"][m], s=2, c=colour, label=f"{name} ({m.sum()})")
        ax.legend(loc="upper right", fontsize=7, markerscale=4)
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("z [mm]")
    ax.set_title("cracks, central slab")
    fig.tight_layout()
    out.append(os.path.join(d, "crack_map.png"))
    fig.savefig(out[-1], dpi=120)
    plt.close(fig)
    return out


def plot_envelope(d):
    e = read_csv(os.path.join(d, "envelope.csv"))
    with open(os.path.join(d, "fit.json")) as f:
        fit = json.load(f)
    mpa = 1e-6
    s3 = e["confining_stress"] * mpa
    s1 = e["peak_axial_stress"] * mpa
    x = np.linspace(0, max(s3.max(), 1) * 1.1, 200)
    fig, ax = plt.subplots(figsize=(6, 5))
    ax.plot(s3, s1, "ko", label="rockdem peaks")
    hb = fit.get("hoek_brown")
    if hb:
        sc, m, s = hb["sigma_c"] * mpa, hb["m"], hb["s"]
        ax.plot(x, x + sc * np.sqrt(np.maximum(m * x / sc + s, 0)), "b-",
                label=rf"Hoek-Brown $\sigma_c$={sc:.0f} MPa, m={m:.1f}, s={s:.2f}")
    mc = fit.get("mohr_coulomb")
    if mc:
        ax.plot(x, mc["intercept"] * mpa + mc["slope"] * x, "r--",
                label=rf"Mohr-Coulomb c={mc['cohesion'] * mpa:.1f} MPa, $\phi$={mc['friction_angle_deg']:.1f}$^\circ$")
    ref = fit.get("reference_hoek_brown")
    if ref:
        sc, m, s = ref["sigma_c"] * mpa, ref["m"], ref["s"]
        ax.plot(x, x + sc * np.sqrt(np.maximum(m * x / sc + s, 0)), color="0.5", ls=":",
                label=f"reference: {ref.get('name', 'Hoek-Brown')}")
    ax.set_xlabel(r"$\sigma_3$ [MPa]")
    ax.set_ylabel(r"$\sigma_1$ at peak [MPa]")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    path = os.path.join(d, "envelope.png")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return [path]


def main(argv):
    if len(argv) != 2:
        print("usage: rockdem_plot.py RESULTS_DIR", file=sys.stderr)
        return 2
    d = argv[1]
    if os.path.isfile(os.path.join(d, "fit.json")) and os.path.isfile(os.path.join(d, "envelope.csv")):
        out = plot_envelope(d)
    elif os.path.isfile(os.path.join(d, "summary.json")) and os.path.isfile(os.path.join(d, "series.csv")):
        with open(os.path.join(d, "summary.json")) as f:
            out = plot_run(d, json.load(f))
    else:
        print(f"rockdem plot: '{d}' is not a rockdem results directory "
              "(no summary.json + series.csv, nor fit.json + envelope.csv)", file=sys.stderr)
        return 1
    for p in out:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
