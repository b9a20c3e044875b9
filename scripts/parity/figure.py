#!/usr/bin/env python3
"""Stress-strain curves of rockdem and YADE side by side (docs/PARITY.md).

  figure.py OUT.png NAME:ROCKDEM_RUN_DIR:YADE_PREFIX [...]
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def rockdem(run_dir):
    rows = list(csv.DictReader(open(run_dir + "/series.csv")))
    return ([100 * float(r["axial_strain"]) for r in rows],
            [(float(r["axial_stress"]) - float(r["lateral_stress"])) / 1e6 for r in rows])


def yade(prefix):
    rows = list(csv.DictReader(l for l in open(prefix + ".csv") if not l.startswith("#")))
    return ([100 * float(r["axial_strain"]) for r in rows],
            [float(r["axial_stress"]) / 1e6 for r in rows])


runs = [a.split(":") for a in sys.argv[2:]]
fig, axes = plt.subplots(1, len(runs), figsize=(4.2 * len(runs), 3.6), squeeze=False)
for ax, (name, rd, yd) in zip(axes[0], runs):
    e, s = yade(yd)
    ax.plot(e, s, "k-", lw=2.5, alpha=0.35, label="YADE JCFpm 2023.02a")
    e, s = rockdem(rd)
    ax.plot(e, s, "C0-", lw=1.2, label="rockdem")
    ax.set_title(name)
    ax.set_xlabel("axial strain [%]")
    ax.set_ylabel("axial stress [MPa]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
fig.suptitle("Same 10 518 spheres (made by YADE), same micro-parameters, same time step")
fig.tight_layout()
fig.savefig(sys.argv[1], dpi=110)
