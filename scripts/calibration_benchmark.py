#!/usr/bin/env python3
"""The calibration benchmark's tables (scripts/calibration_benchmark.sh):
reads OUT/ROCK/calibration.json for each rock (and OUT-interior/ROCK, the
same searches with N counted over the interior, when they are there) and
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


NOTES = """What the benchmark shows (2026-12-22, this machine; E and ν read on the middle
half of the UCS specimen, `strain = "gauge"`, the default since 2026-12-17; both before
each specimen's first crack, since 2026-12-22 for E and 2026-12-21 for ν):

- **E, σt and σc are met within 5 % for every rock** (at most 4.8 %) in both tables, in 6
  to 20 simulations (3 to 10 points) and 2 to 7 minutes of test time (11 for the
  interior basalt, which shared the machine with a lint run), from the paper's
  first guess (N from σc/σt), and N never above the specimen's N at γint = 1.5 (Section
  2.2: 1 + Rmin/Rmax; 13.21 on these 4 000-sphere specimens, printed as "N at most").
- **The sandstone converges on all four targets** (16 simulations: E −0.1 %, ν 0.186
  −6.9 %, σt +1.9 %, σc −3.2 %; over the interior 12 simulations, ν 0.191 −4.7 %), and
  over the interior **it holds on 10 000 spheres on all four** (E +1.5 %, ν −3.8 %, σt
  +0.3 %, σc +2.6 % against the targets), as the limestone does on E, σt and σc (+2.2,
  +2.2, +1.8 %). Its ν of 0.20 ± 10 % reaches down to the model's 0.18 exactly; until
  2026-12-22 the rounding of 0.20 × 0.9 in doubles (0.18000000000000002) made it "out of
  reach", aimed at 0.18 ± 20 %, and the search stopped at ν 0.179 (−10.6 %) once the
  other three were met; the tables of 2026-12-21 had it converge by the luck of 0.182.
- **E is read before the first crack too.** Over the lab's 10–50 % of σc the best points'
  specimens had 1 175–10 554 bonds broken (5 to 40 % of their 23 400–26 400), and E there is 1.4 %
  (limestone) to 25 % (granite, interior) below the crack-free E of the same specimen
  (over all: sandstone 19.7 against 20.0 GPa, limestone 29.0 / 29.4, marble 47.3 / 51.9,
  granite 56.2 / 69.2, basalt 63.1 / 75.0; that crack-free E is the tension test's: the
  marble's point of 2026-12-22, 58.6 before the first crack, 58.9 in tension). How many
  bonds break there depends on the resolution, so that E read over 10–50 % moves by −1.6
  to +20 % from 4 000 to 10 000 spheres with the same parameters (the basalt over the
  interior: 58.6 → 70.4 GPa; the tables of 2026-12-21: −1.7 to +17.6 %); before the first
  crack it moves by −3.3 to +2.2 % (the "E vs 4 000" columns: the same N over all
  particles makes the coarser specimen's interior more bonded, so E falls 1.9–3.3 % on
  10 000 spheres; over the interior it rises 2.1–2.2 %, as the elastic scan of
  docs/resolution.md has it). Every E on 10 000 spheres is within −3.9 to +5.4 % of its
  target (the tables of 2026-12-21: −3.2 to +11.8 %).
- **ν is read before the first crack.** The first bonds of the 60 UCS specimens of the
  searches break at 12–25 % of the target σc (0.08–0.33 of their own peak), inside the
  10–25 % window in 54 of them; every point's window ended before
  its specimen's first crack where that fell inside (each point's line in report.md says
  where: `[E and nu over 10-16 % of sigma_c, before the first crack]`), so no E or ν
  here was read on a cracked specimen. That ν is a property of the bonded rock: on
  10 000 spheres the same parameters give it within +0.2 to +1.5 % of the 4 000-sphere
  value in all ten searches (read over 10–25 % with the first cracks, the tables of
  2026-12-17 had −4.9 to +1.1 %).
- **Why the gauge.** The platens' approach includes the compliance of the platen
  contacts: on 4 000 spheres at N 13 it reads E and ν both 14–19 % below the middle half
  (kn/ks 2.5–15; docs/resolution.md measures the same at every resolution, and the
  gauge's E is the tension test's). A lab's E and ν (the rocks below) come from strain
  gauges or extensometers on the specimen's middle, so that is what is calibrated;
  `strain = "platens"` reads them from the platens instead (the benchmark's table before
  that day: ν best 0.13–0.16 against 0.16–0.19 on the gauge that day, and E on 10 000
  spheres +3 to +14 % against −3 to +10 %). Read on the platens before the first crack
  (2026-12-21, the granite and the sandstone alone), ν is 0.127 and 0.155–0.160, so an
  out-of-reach ν is aimed there at 0.15: the granite then meets E, σt and σc at point 4
  (8 simulations: −2.7, +0.2, +1.0 %); aimed at 0.17 it never entered that band and ran
  its 25.
- **ν above about 0.18 is not reached**: the gauge's elastic ν rises with kn/ks, 0.150 at
  2.5, 0.198 at 5, 0.224 at 10, 0.233 at 15 (N 13, below any crack): it is the ν of the
  bonds under a uniform strain, which tends to 0.25 as kn/ks grows (docs/elasticity.md:
  within 0.005 of the gauge from kn/ks 1 to 1 000). But σc/σt falls with kn/ks while N
  is held below its ceiling (docs/elasticity.md, at γint 1.5 on these 4 000-sphere
  specimens: about 24 at kn/ks 2.5, 9.7 at 5, 6.8 at 10, 5.2 at 20), so the higher a
  rock's σc/σt the lower the ν it can have: the best points here reach 0.186–0.191 at σc/σt 10, 0.164–0.177 at
  12, 0.166–0.177 at 14.3, 0.159–0.165 at 18.7 and 0.153–0.163 at 21.5. A target whose
  tolerance band lies wholly above 0.18 (the four ν of 0.25–0.27 here) is aimed at 0.18
  as a secondary target (twice its tolerance, 0.144–0.216), said so up front, and the
  search stops once the other three are met. The limit was 0.20 before (from the scan
  above, for σc/σt ≈ 10); with ν read before the first crack the granite and the
  basalt then never entered its band (0.157–0.159 against its lower edge 0.16) and ran
  the whole budget (24 simulations each, measured 2026-12-21) for nothing the model
  can give. That is the model's limit (spheres joined by normal and shear springs
  only, with σc/σt set by N and kn/ks), not the search's. `poisson_fit_to = 0.5` reads ν
  as a lab's tangent at 50 % of σc (first cracks included) instead.
- **A weak point's ν is elastic too.** The windows are fractions of the target σc; a
  point far below it reads them on its own σc (scaled by its σc / the target's), so
  that its ν too comes from below its own cracking (2026-12-16's granite point 2, kn/ks
  4.0, σc 105 MPa against 200, read 0.27 inside its cracking on the target's windows).
- **On 10 000 spheres, N over all particles**, the same parameters keep E (−3.9 to −0.6 %
  against the targets), ν (+0.2 to +1.0 % of the 4 000-sphere value) and σt (−2.5 to
  +2.1 %), but σc falls by 6 to 19 %: the same N over all particles is a different
  rock at another resolution — a coarser specimen has more of its particles near the
  surface, where they have fewer bonds, so its interior has more (docs/resolution.md).
- **Counted over the interior** (the second tables) the sandstone and the limestone
  hold on 10 000 spheres (above); σt moves +1.6 to +2.3 % from 4 000 to 10 000 spheres
  (−1.4 to −0.1 % over all), E +2.1 to +2.2 %, ν +1.0 to +1.5 %, σc +4.3 to −28 %.
- **What is left of σc's change is mostly the failure mode of one specimen.** A UCS of
  this model fails either at its first macroscopic failure or that failure is arrested
  and it reloads to a second one, 10–30 % stronger and at a larger strain
  (docs/resolution.md, docs/loading_rate.md). In eight of the ten pairs here the
  10 000-sphere check peaks at 13–42 % less strain than the 4 000-sphere best point, and
  all eight are 8–28 % weaker (the basalt, interior: 263.1 MPa at 0.62 % against 189.5
  at 0.36 %); the two pairs that peak at the same strain (the sandstone and the
  limestone, interior: 2.3 and 2.4 % apart) agree to 0.0 and 4.3 % (2026-12-21's
  tables: nine of ten at 8–41 % less strain, the tenth to 3.1 %). A search on one specimen picks parameters whose
  specimen reached the target, in whichever mode, and a later failure is more often
  the one that reaches it; a result for other specimens needs σc over several seeds:
  `rockdem calibrate ... --check-seeds 1,2,3` (since 2026-12-21) reruns the result on
  the packings of those seeds and gives their mean: the granite's interior search with
  it (2026-12-22, the same ten simulations reused, `--check-seeds 1,2,3`, 6 min) gives σc
  150.9, 164.4 and 152.2 MPa on the three 10 000-sphere packings (peaks at 0.34–0.47 %
  strain against the search point's 0.54 %), mean 155.8 ± 7.5 MPa (−22.1 %), with E
  70.5 ± 0.5 GPa (+2.1 %) and σt 9.41 ± 0.03 MPa (+1.1 %): E and σt hold on every
  packing, σc of the rock these parameters make is about 156 MPa at 10 000 spheres, and
  the search's specimen reached 200 MPa in its reload mode. The same parameters on two more 4 000-sphere packings (2026-12-22, `rockdem run
  <the result's config> --set test.type=ucs --set specimen.seed=2`, and `=3`; 30 s each on
  one thread): 170.4 MPa at 0.46 % and 149.4 MPa at 0.34 % strain, against the search's
  200.4 at 0.54 % (seed 1). Over the three 4 000-sphere packings σc is 173.4 ± 25.6 MPa
  (s.d. 15 %), over the three 10 000-sphere ones 155.8 ± 7.5 (4.8 %): the means are 10 %
  apart with a standard error of the difference of 9 %. So the search's one specimen was
  the strongest of three, and what the 10 000-sphere check misses is mostly how one
  4 000-sphere specimen's σc scatters between packings (±15 %, three times the
  tolerance), not the resolution: for a result that holds within 5 % on other packings a
  4 000-sphere search would need the mean of some 36 specimens a point (a standard error of
  2.5 %), a 10 000-sphere one about 4. Measured with E over 10–50 % and ν over 10–25 % (before
  2026-12-21's evening, as the bullets below), the granite's interior search again with it (the same ten simulations, `--threads 1
  --set specimen.count=4000 --set specimen.coordination_of=interior --check-spheres
  10000 --check-seeds 1,2,3`, 8 min on the two cores): σc 169.5, 189.2 and 172.0 MPa on the three
  10 000-sphere packings (peaks at 0.29, 0.33 and 0.28 % strain), mean 176.9 ± 11 MPa
  (−11.6 %), E 73.0 ± 1.1 GPa (+5.8 %), σt 9.50 ± 0.04 MPa (+2.1 %): the search's
  point reached 200 MPa in the reload mode (209 MPa at 0.41 %), which the rock its
  parameters make reaches in one specimen of three.
- **Each point on two UCS specimens** (E over 10–50 %, ν over 10–25 %; `compression_specimens = 2` in the targets, the
  same command otherwise; 14 min): every point's σc, E and ν are the means of the base
  packing and the next seed's, three tests a point, eight points in 25 simulations. Not
  converged: the best, point 5, is E −3.5 %, σt +0.1 %, σc 189.9 MPa (−5.1 %; its two
  specimens 201.6 MPa at 0.48 % and 178.2 at 0.37 %). On the three 10 000-sphere
  packings: σc 166.7, 187.4, 194.9 MPa, mean 183.0 MPa (−8.5 % against the target,
  −3.6 % against the point's 189.9; the one-specimen search above: −15.5 %), E +0.8 %,
  σt +2.3 %. The two-specimen mean predicts the finer rock within 5 %; what stops the
  search is that it still scatters by more than the 5 % tolerance between nearby
  parameters (points 5 to 8, c 231–331 MPa at the same N: 166–217 MPa, not in the order
  of c). A search that meets σc within 5 % on the mean of more specimens needs more
  than 25 simulations.
- **With the envelope target, on the gauge** (E over 10–50 %, ν over 10–25 %, ν aimed at 0.20; `rockdem calibrate
  examples/calibrate-granite.toml --threads 1 --set specimen.count=4000`: Hoek–Brown m = 28
  over σ3 = 0, 10, 30 MPa, four tests a point, N over all), every target but ν is met at
  point 10, simulation 40 (20 min of tests): E −2.0 %, σt −0.7 %, σc +3.5 %, m 26.3
  (−6.0 %), ν 0.171, with N 13.21, φb 10°, c 127 MPa — over the 25 simulations of issue 17.
  Points 4 to 8 sat with σc 8–20 % low and m 15–33 % high on nearly the same parameters
  (N 12.1–13.1, kn/ks 2.45–2.65): the scatter of one specimen's σc (above) is as large as
  the steps the search takes there; point 9 (N 12.82, σc +5.4 %, m −7.4 %) was the first
  near every target.
- Measured on 2026-12-16 (the platens' E and ν, the target's windows on every point,
  N up to 16): **with ν read like the lab's** (`poisson_fit_to = 0.5`) the granite
  converged on all four targets in 12 simulations (E +0.6 %, ν 0.265, σt +2.8 %, σc
  +3.7 %; that ν is the dilatancy of the first cracks as much as elasticity);
  **calibrated on 10 000 spheres** it was met in 14 simulations (E −0.5 %, σt −0.1 %,
  σc +1.4 %); **with a Hoek–Brown m = 28 target** (σ3 = 0, 10, 30 MPa, four tests a
  point) in 28 simulations (m 27.1, φb lowered from 10° to 4.5°, N raised to 14.2).
- The result is always the best point, by the largest error in units of its
  tolerance; an interrupted search resumes with its finished simulations (since
  2026-12-17: before, a rerun reused none, see the git log).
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


def tables(out, rocks, level):
    """The search's table and the 10 000-sphere check's, under headings of this level."""
    return [f"{level} The search, 4 000 spheres", "", search_table(out, rocks), "",
            f"{level} The result on 10 000 spheres", "", check_table(out, rocks), ""]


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
          "Tolerances: 5 % on E, σt and σc, 10 % on ν. E and ν are read on the middle half of",
          "the UCS specimen (`strain = \"gauge\"`), both over 10–25 % of the target σc (or of",
          "a weaker test's own σc), below crack initiation and before the specimen's first",
          "crack when that falls inside. Differences are to the targets.", ""] + tables(out, rocks, "##")
    interior = out.rstrip("/") + "-interior"
    if all(os.path.exists(os.path.join(interior, r, "calibration.json")) for r in rocks):
        md += ["## N counted over the interior", "",
               "The same searches with `--set specimen.coordination_of=interior`: N is the",
               "coordination of the particles deeper than 2 (Rmax + Rmin), which is the same at",
               "every resolution (docs/resolution.md), so the 4 000-sphere result is the same",
               "rock on 10 000 spheres.", ""] + tables(interior, rocks, "###")
    md += [NOTES, "## The rocks", ""]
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
