#!/usr/bin/env python3
"""Compares a rockdem run with YADE's on the same packing and parameters.

  compare.py ROCKDEM_RUN_DIR YADE_PREFIX [--curve-to 0.9] [--peak-tol 0.07]
             [--curve-tol 0.03] [--label NAME]

Prints one JSON line: N of both, peaks, the largest difference of the
stress-strain curves up to --curve-to of YADE's peak (as a fraction of that
peak), and whether the parity checks of issue 15 hold. Exit 0 either way:
the caller decides (scripts/yade_parity.sh).
"""
import argparse
import csv
import json
import os


def read_rockdem(run_dir):
    rows = list(csv.DictReader(open(os.path.join(run_dir, "series.csv"))))
    strain = [float(r["axial_strain"]) for r in rows]
    stress = [float(r["axial_stress"]) - float(r["lateral_stress"]) for r in rows]
    summary = json.load(open(os.path.join(run_dir, "summary.json")))
    return strain, stress, summary


def read_yade(prefix):
    rows = [r for r in csv.DictReader(l for l in open(prefix + ".csv") if not l.startswith("#"))]
    strain = [float(r["axial_strain"]) for r in rows]
    stress = [float(r["axial_stress"]) for r in rows]
    return strain, stress, json.load(open(prefix + ".json"))


def interpolate(xs, ys, x):
    if x <= xs[0]:
        return ys[0] * x / xs[0] if xs[0] > 0 else ys[0]
    for k in range(1, len(xs)):
        if xs[k] >= x:
            t = (x - xs[k - 1]) / (xs[k] - xs[k - 1])
            return ys[k - 1] + t * (ys[k] - ys[k - 1])
    return None


def compare(run_dir, prefix, curve_to=0.9, peak_tol=0.07, curve_tol=0.03, label=""):
    re, rs, summary = read_rockdem(run_dir)
    ye, ys, yj = read_yade(prefix)
    ypk = max(ys)
    kpk = ys.index(ypk)
    rpk = max(rs)
    worst = 0.0
    for e, s in zip(ye[:kpk + 1], ys[:kpk + 1]):
        if s > curve_to * ypk:
            break
        r = interpolate(re, rs, e)
        if r is None:
            continue
        worst = max(worst, abs(r - s) / ypk)
    n_rd = summary["specimen"]["coordination_number"]
    bonds_rd = summary["specimen"]["bonds"]
    out = {
        "label": label or os.path.basename(run_dir),
        "test": summary["test"],
        "particles": summary["specimen"]["particles"],
        "bonds_rockdem": bonds_rd, "bonds_yade": yj["bonds"],
        "N_rockdem": n_rd, "N_yade": yj["coordination_number"],
        "peak_rockdem": rpk, "peak_yade": ypk,
        "peak_strain_rockdem": re[rs.index(rpk)], "peak_strain_yade": ye[kpk],
        "peak_difference": rpk / ypk - 1.0,
        "curve_difference": worst,
        "ms_per_step_yade": 1e3 * yj["seconds_per_step"],
        "ms_per_step_rockdem": 1e3 * summary["run"]["wall_seconds"] / summary["run"]["steps"],
        "threads_rockdem": summary["run"]["threads"],
    }
    out["pass"] = (bonds_rd == yj["bonds"] and abs(out["peak_difference"]) <= peak_tol
                   and worst <= curve_tol)
    return out


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("run_dir")
    ap.add_argument("yade_prefix")
    ap.add_argument("--curve-to", type=float, default=0.9)
    ap.add_argument("--peak-tol", type=float, default=0.07)
    ap.add_argument("--curve-tol", type=float, default=0.03)
    ap.add_argument("--label", default="")
    a = ap.parse_args()
    print(json.dumps(compare(a.run_dir, a.yade_prefix, a.curve_to, a.peak_tol, a.curve_tol,
                             a.label)))
