#!/usr/bin/env python3
"""The calibration benchmark's table (scripts/calibration_benchmark.sh):
reads OUT/ROCK/calibration.json and wall_seconds.txt for each rock and
writes docs/calibration_benchmark.md.

  python3 scripts/calibration_benchmark.py OUT ROCK [ROCK ...]
"""
import json
import os
import shutil
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TARGETS = (("young_modulus", "E", 1e-9, "GPa", "{:.1f}"), ("poisson_ratio", "ν", 1.0, "", "{:.2f}"),
           ("tensile_strength", "σt", 1e-6, "MPa", "{:.1f}"),
           ("compressive_strength", "σc", 1e-6, "MPa", "{:.0f}"))


def source(rock):
    """The leading comment of the rock's targets file: what it is and where from."""
    words = []
    with open(os.path.join(ROOT, "examples", "rocks", rock + ".toml")) as f:
        for line in f:
            if not line.startswith("#"):
                break
            words.append(line.lstrip("# ").strip())
    return " ".join(words)


NOTES = """What the benchmark shows (2026-12-17, this machine; since that day a point weaker
than the target reads its E and ν windows on its own σc, and N stays at or below the
specimen's N at the paper's largest interaction range, see below):

- **E, σt and σc are met within 5 % for every rock** (at most 4.5 %), in 6 to 24
  simulations (3 to 12 points) and 1 to 8 minutes of test time, from the paper's first
  guess (N from σc/σt). (2026-12-16, with neither rule: 6 to 18 simulations.)
- **N never exceeds the specimen's N at γint = 1.5** (Section 2.2: 1 + Rmin/Rmax; 13.21 on
  these 4 000-sphere specimens, printed as "N at most"), and four of the five rocks end
  there (the limestone at 11.7). Without that ceiling the same searches took N to the
  search's bound of 16 (γint 1.59) for the granite and the basalt. The granite's 24
  simulations are the scatter of one specimen at the ceiling: σc 219 and 183 MPa at
  nearly the same parameters (points 7 and 6, kn/ks 2.55 and 2.56), so the model keeps
  probing around its best point.
- **ν is not**: read below crack initiation, the elastic ν of rockdem's bonded spheres
  rises with kn/ks from 0.13 (kn/ks 2.5) to 0.15 (3.5–4) and levels off at 0.16–0.17
  from kn/ks ≈ 4.5 on, while σc keeps falling as (kn/ks)^−0.8 (bonded spheres: ν < 0.25
  for any kn/ks). Every rock here has ν ≥ 0.20, so the search says so up front, aims ν
  at 0.17 as a secondary target and stops once the other three are met; the best points
  reach ν 0.13–0.16. That is the model's limit (spheres joined by normal and shear
  springs only), not the search's. `poisson_fit_to = 0.5` reads ν as a lab's tangent at
  50 % of σc (first cracks included) instead.
- **A weak point's ν is elastic too.** The windows are fractions of the target σc; a
  point far below it (2026-12-16's granite point 2: kn/ks 4.0, σc 105 MPa against 200)
  read them inside its own cracking and gave ν 0.27, a false lead towards high kn/ks.
  Scaled to the point's own σc it reads 0.15 (this run's point 2: kn/ks 3.4, σc 129 MPa,
  ν 0.144).
- **On 10 000 spheres the same parameters keep σt (−2.0 to −1.6 %) and ν (+1 to +7 %)**,
  but E rises by 3 to 14 % and σc falls by 5.5 to 26 % (sandstone and limestone 5.5 and
  6.8 %, marble, granite and basalt 21 to 26 %): the resolution dependence of this model
  (docs/resolution.md, docs/size.md), not of the search. Each test's E is read over
  10–50 % of its own σc when that is below the target's, so a weaker 10 000-sphere test
  reads E lower on its curve, where it is stiffer (2026-12-16, with the target's window
  everywhere: E +0.8 to +2.6 %). Calibrate on the specimen that will be used (the report
  names it and warns below 10 000 spheres); a 4 000-sphere calibration is a fast start,
  not the answer for a finer specimen.
- The next three were measured on 2026-12-16, with neither rule (the target's windows on
  every point, N up to 16).
- **With ν read like the lab's** (`poisson_fit_to = 0.5`: 10–50 % of the target σc, first
  cracks included) the granite converges on all four targets in 12 simulations (6 points,
  4 min of tests, 2 threads): E +0.6 %, ν 0.265 (+1.8 %), σt +2.8 %, σc +3.7 %, with
  N 11.61, E_eq 79.8 GPa, kn/ks 2.10, t 8.61 MPa, c 188 MPa. That ν is the dilatancy of the
  first cracks as much as elasticity (it ran from 0.085 to 0.54 along the search).
- **Calibrated on 10 000 spheres instead** (`rockdem calibrate examples/rocks/granite.toml
  --threads 1`, the default specimen), the granite is met in 14 simulations (7 points,
  20 min of tests): E −0.5 %, σt −0.1 %, σc +1.4 % (ν 0.138) with N 14.07, E_eq 69.1 GPa,
  kn/ks 2.59, t 6.98 MPa, c 168 MPa; the paper's first guess alone already gave E −3.7 %,
  σt +2.9 %, σc −2.0 % there.
- **With the envelope target** (`rockdem calibrate examples/calibrate-granite.toml
  --threads 1 --set specimen.count=4000`: Hoek–Brown m = 28 over σ3 = 0, 10, 30 MPa, four
  tests a point), the granite is met in 28 simulations (7 points, 19 min of tests): E
  −4.4 %, σt +0.6 %, σc −2.1 %, m 27.1 (−3.1 %), with φb lowered from 10° to 4.5° and N
  raised to 14.2 — three simulations over the 25 of issue 17 (point 6, at 24, was not
  there yet: σc −15 %, m +37 %).
- c hardly moves σc here (2026-12-16's granite points 4 and 5: c 179 → 215 MPa at nearly
  the same other parameters, σc 186.8 → 184.3 MPa): the bonds fail in tension, Fig. 11's
  saturated branch; σc/σt is set by N and kn/ks, and the search moves N only when the other levers
  cannot reach the targets. The result is always the best point, by the largest error in
  units of its tolerance.
"""


def simulation_minutes(d, points):
    """The search's cost: the wall times of its tests (one thread each), from
    their summary.json, so that a resumed benchmark counts what it reused."""
    seconds = 0.0
    for k in range(1, points + 1):
        for test in ("tension", "ucs"):
            with open(os.path.join(d, f"point-{k:02d}-{test}", "summary.json")) as f:
                seconds += json.load(f)["run"]["wall_seconds"]
    return seconds / 60


def diff(got, want):
    if not isinstance(got, (int, float)) or got != got:
        return "–"
    return f"{100 * (got / want - 1):+.1f} %"


def load(out, rock):
    with open(os.path.join(out, rock, "calibration.json")) as f:
        return json.load(f)


def row(cells):
    return "| " + " | ".join(cells) + " |"


def search_table(out, rocks):
    """The search at 4 000 spheres: outcome, cost, the best point's errors."""
    head = ["rock", "targets E, ν, σt, σc", "converged", "simulations (points)",
            "test time (1 thread)"] + [name for _, name, *_ in TARGETS]
    lines = [row(head), row(["---"] * len(head))]
    for rock in rocks:
        cal = load(out, rock)
        t, a = cal["targets"], cal["achieved"]
        targets = ", ".join(fmt.format(t[k] * scale) + (" " + unit if unit else "")
                            for k, _, scale, unit, fmt in TARGETS)
        cells = [rock, targets, "yes" if cal["converged"] else "**no**",
                 f"{cal['simulations']} ({cal['points']}); best: point {cal['best_point']}",
                 f"{simulation_minutes(os.path.join(out, rock), cal['points']):.0f} min"]
        lines.append(row(cells + [diff(a.get(k), t[k]) for k, *_ in TARGETS]))
    return "\n".join(lines)


def check_table(out, rocks):
    """The best point's parameters on 10 000 spheres: against the targets,
    and against what the same parameters gave on 4 000."""
    head = ["rock"] + [f"{name} vs target" for _, name, *_ in TARGETS] + \
        [f"{name} vs 4 000" for _, name, *_ in TARGETS]
    lines = [row(head), row(["---"] * len(head))]
    for rock in rocks:
        cal = load(out, rock)
        t, a, c = cal["targets"], cal["achieved"], cal.get("check", {})
        lines.append(row([rock] + [diff(c.get(k), t[k]) for k, *_ in TARGETS] +
                         [diff(c.get(k), a.get(k)) for k, *_ in TARGETS]))
    return "\n".join(lines)


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    out, rocks = sys.argv[1], sys.argv[2:]
    md = ["# Calibration benchmark", "",
          "`rockdem calibrate` on five rocks, soft to hard, at 4 000 spheres (the 50 × 50 × 100 mm",
          "prism of examples/granite.toml), at most 25 simulations each, then the best point's",
          "parameters rerun on 10 000 spheres in the same prism (`--check-spheres 10000`). Made by",
          "", "```sh", "bash scripts/calibration_benchmark.sh   # two rocks at a time, one thread each",
          "```", "",
          "Tolerances: 5 % on E, σt and σc, 10 % on ν (read over 10–25 % of the target σc, or of a",
          "weaker test's own σc, below crack initiation). Differences are to the targets.", "",
          "## The search, 4 000 spheres", "", search_table(out, rocks), "",
          "## The result on 10 000 spheres", "", check_table(out, rocks), "",
          NOTES, "## The rocks", ""]
    for rock in rocks:
        md.append(f"- **{rock}** (examples/rocks/{rock}.toml): {source(rock)}")
    md.append("")
    # Each search's figure (the error on each target along its points) beside the page.
    figures = []
    for rock in rocks:
        png = os.path.join(out, rock, "calibration.png")
        if os.path.exists(png):
            name = f"calibration-benchmark-{rock}.png"
            shutil.copyfile(png, os.path.join(ROOT, "docs", "figures", name))
            figures.append(f"[{rock}](figures/{name})")
    if figures:
        md += ["## The searches", "",
               "The error on each target along the points of each search: " + ", ".join(figures) + ".",
               ""]
        shown = "granite" if "granite" in rocks else rocks[-1]  # the paper's rock
        md += [f"![the {shown} search](figures/calibration-benchmark-{shown}.png)", ""]
    path = os.path.join(ROOT, "docs", "calibration_benchmark.md")
    with open(path, "w") as f:
        f.write("\n".join(md))
    print("wrote", path)


if __name__ == "__main__":
    main()
