#!/usr/bin/env python3
"""The start of a UCS in rockdem and YADE on the same spheres: stress and cracks side by side.

  crack_burst.py ROCKDEM_RUN_DIR YADE_PREFIX [--strains 0.0004,0.0006,...]

Prints a Markdown table: at each axial strain, both codes' axial stress and
tensile and shear cracks (YADE's run may stop early: yade_lab.py MAX_STRAIN).
"""
import argparse
import csv
import os


def read(path, skip_comments=False):
    with open(path) as f:
        lines = [l for l in f if not (skip_comments and l.startswith("#"))]
    return list(csv.DictReader(lines))


def at(rows, strain, key):
    """The value of key at the first record at or past this strain (None past the end)."""
    for r in rows:
        if float(r["axial_strain"]) >= strain:
            return float(r[key])
    return None


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("run_dir")
    ap.add_argument("yade_prefix")
    ap.add_argument("--strains", default="0.0004,0.0006,0.0008,0.0009,0.001,0.0011,0.0012,0.0013")
    a = ap.parse_args()
    rd = read(os.path.join(a.run_dir, "series.csv"))
    yd = read(a.yade_prefix + ".csv", skip_comments=True)
    print("| axial strain | σ rockdem [MPa] | σ YADE [MPa] | cracks rockdem (tensile + shear) "
          "| cracks YADE (tensile + shear) |")
    print("|---|---|---|---|---|")
    for e in (float(x) for x in a.strains.split(",")):
        ys = at(yd, e, "axial_stress")
        if ys is None:
            break
        print(f"| {100 * e:.3f} % | {at(rd, e, 'axial_stress') / 1e6:.1f} | {ys / 1e6:.1f} "
              f"| {at(rd, e, 'tensile_cracks'):.0f} + {at(rd, e, 'shear_cracks'):.0f} "
              f"| {at(yd, e, 'tensile_cracks'):.0f} + {at(yd, e, 'shear_cracks'):.0f} |")
