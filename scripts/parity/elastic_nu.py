#!/usr/bin/env python3
"""The elastic E and nu of one specimen in both codes, read the same way.

  elastic_nu.py ROCKDEM_RUN_DIR YADE_PREFIX

Both ran a UCS with bonds that cannot break to a small strain, YADE with
yade_lab.py's `gauge` (rockdem's gauge on the middle half). E and nu are the
least-squares slopes of the stress and of -(exx + eyy)/2 against the
gauge's ezz over 10-50 % of the last stress, as rockdem's curve analysis
reads its gauge. Prints one Markdown table row: kn/ks, N, nu and E of
rockdem's gauge, of YADE's, and the affine nu and E of rockdem's summary.
"""
import csv
import json
import os
import sys


def slope(x, y):
    n = len(x)
    mx, my = sum(x) / n, sum(y) / n
    return sum((a - mx) * (b - my) for a, b in zip(x, y)) / sum((a - mx) ** 2 for a in x)


run_dir, prefix = sys.argv[1], sys.argv[2]
summary = json.load(open(os.path.join(run_dir, "summary.json")))
cfg = summary["config"]
rows = [r for r in csv.DictReader(l for l in open(prefix + ".csv") if not l.startswith("#"))]
top = max(float(r["axial_stress"]) for r in rows)
window = [r for r in rows if 0.1 * top <= float(r["axial_stress"]) <= 0.5 * top]
assert len(window) >= 5, "too few YADE records in the window"
assert all(int(r["tensile_cracks"]) + int(r["shear_cracks"]) == 0 for r in rows), "a bond broke"
ezz = [-float(r["gauge_ezz"]) for r in window]  # compression positive
lateral = [0.5 * (float(r["gauge_exx"]) + float(r["gauge_eyy"])) for r in window]
stress = [float(r["axial_stress"]) for r in window]
yade_nu, yade_e = slope(ezz, lateral), slope(ezz, stress)
res, spec = summary["results"], summary["specimen"]
print("| %g | %.2f | %.4f | %.4f | %.4f | %.1f | %.1f | %.1f |" % (
    cfg["material"]["kn_over_ks"], spec["coordination_number"], res["gauge_poisson_ratio"],
    yade_nu, spec["affine_poisson_ratio"], res["gauge_young_modulus"] / 1e9, yade_e / 1e9,
    spec["affine_young_modulus"] / 1e9))
