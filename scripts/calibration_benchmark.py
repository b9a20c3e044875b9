#!/usr/bin/env python3
"""The calibration benchmark's tables (scripts/calibration_benchmark.sh).

Reads OUT/ROCK/calibration.json for each rock (the variant "all"), and
OUT-interior/ROCK and OUT-interior-3/ROCK (the variants "interior" and
"interior-3") where every rock of one has run, and writes each variant's
tables into docs/calibration_benchmark.md between its two markers

  <!-- tables: VARIANT -->  ...  <!-- end of tables: VARIANT -->

the rocks' sources (the leading comments of examples/rocks/ROCK.toml)
between "<!-- rocks -->" and "<!-- end of rocks -->", and the links to the
searches' figures (of the first variant written, copied to docs/figures)
between "<!-- searches -->" and "<!-- end of searches -->".

The page's prose is written by hand around them: what the tables show
changes with what was measured, and the tables of a variant not run again
stay as they were (with the date the prose gives them).

  python3 scripts/calibration_benchmark.py OUT ROCK [ROCK ...]
"""
import glob
import json
import os
import re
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




def simulation_minutes(d, points):
    """The search's cost: the wall times of its tests (one thread each, every
    specimen of every point), from their summary.json, so that a resumed
    benchmark counts what it reused."""
    seconds = 0.0
    for k in range(1, points + 1):
        for test in glob.glob(os.path.join(d, f"point-{k:02d}-*", "summary.json")):
            with open(test) as f:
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
    and against what the same parameters gave on 4 000. Checked on several
    packings (--check-seeds), the means, and each packing's σc."""
    seeds = load(out, rocks[0]).get("check_seeds", [])
    several = len(seeds) > 1
    head = ["rock"] + [f"{name} vs target" for _, name, *_ in TARGETS] + \
        [f"{name} vs 4 000" for _, name, *_ in TARGETS]
    if several:
        head.append("σc of seeds " + ", ".join(str(s) for s in seeds) + " [MPa]")
    lines = [row(head), row(["---"] * len(head))]
    for rock in rocks:
        cal = load(out, rock)
        t, a, c = cal["targets"], cal["achieved"], cal.get("check", {})
        cells = [rock] + [diff(c.get(k), t[k]) for k, *_ in TARGETS] + \
            [diff(c.get(k), a.get(k)) for k, *_ in TARGETS]
        if several:
            cells.append(" / ".join(f"{r['compressive_strength'] * 1e-6:.1f}"
                                    for r in cal.get("check_by_seed", [])))
        lines.append(row(cells))
    return "\n".join(lines)


def tables(out, rocks, level):
    """The search's table and the 10 000-sphere check's, under headings of this level."""
    seeds = load(out, rocks[0]).get("check_seeds", [])
    on = (f"the means over {len(seeds)} packings" if len(seeds) > 1 else "one packing")
    return [f"{level} The search, 4 000 spheres", "", search_table(out, rocks), "",
            f"{level} The result on 10 000 spheres ({on})", "", check_table(out, rocks), ""]


# Each variant: its name, its directory's suffix, the level of its headings
# and what it is.
VARIANTS = (("all", "", "##", "N over all particles"),
            ("interior", "-interior", "###", "N over the interior"),
            ("interior-3", "-interior-3", "###",
             "N over the interior, each point's UCS on three packings"))


def replace_block(page, name, lines):
    """The page with the block between the markers of that name replaced."""
    begin, end = f"<!-- {name} -->", f"<!-- end of {name} -->"
    pattern = re.compile(re.escape(begin) + ".*?" + re.escape(end), re.S)
    if not pattern.search(page):
        sys.exit(f"docs/calibration_benchmark.md has no '{begin}' ... '{end}' block: "
                 "add the two markers where it goes")
    return pattern.sub(lambda _: "\n".join([begin, ""] + lines + [end]), page, count=1)


def update_page(page, out, rocks):
    """The page with the tables of every variant of OUT that has all the rocks,
    and the rocks' sources; and the (variant, directory) pairs written."""
    written, figures_of = [], None
    for variant, suffix, level, described in VARIANTS:
        d = out + suffix
        if all(os.path.exists(os.path.join(d, r, "calibration.json")) for r in rocks):
            page = replace_block(page, f"tables: {variant}", tables(d, rocks, level))
            written.append((variant, d))
            figures_of = figures_of or described
    if not written:
        sys.exit(f"no variant of {out} has every rock's calibration.json: run "
                 "scripts/calibration_benchmark.sh first")
    page = replace_block(page, "rocks", [f"- **{r}** (examples/rocks/{r}.toml): {source(r)}"
                                         for r in rocks] + [""])
    # The figures beside the page (main copies them) are the first variant's.
    links = ", ".join(f"[{r}](figures/calibration-benchmark-{r}.png)" for r in rocks)
    shown = "granite" if "granite" in rocks else rocks[-1]  # the paper's rock
    page = replace_block(page, "searches", [
        f"The error on each target along the points of each search ({figures_of}): "
        + links + ".", "", f"![the {shown} search](figures/calibration-benchmark-{shown}.png)", ""])
    return page, written


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    out, rocks = sys.argv[1].rstrip("/"), sys.argv[2:]
    path = os.path.join(ROOT, "docs", "calibration_benchmark.md")
    with open(path) as f:
        page, written = update_page(f.read(), out, rocks)
    # Each search's figure (the error on each target along its points) beside
    # the page: those of the first variant written.
    for rock in rocks:
        png = os.path.join(written[0][1], rock, "calibration.png")
        if os.path.exists(png):
            shutil.copyfile(png, os.path.join(ROOT, "docs", "figures",
                                              f"calibration-benchmark-{rock}.png"))
    with open(path, "w") as f:
        f.write(page)
    print("wrote", path, "with the tables of", ", ".join(v for v, _ in written))


if __name__ == "__main__":
    main()
