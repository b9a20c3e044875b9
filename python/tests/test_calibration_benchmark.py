"""The calibration benchmark's tables (scripts/calibration_benchmark.py) read
what the searches wrote: made-up results directories in, the numbers out."""
import json
import os
import sys

import pytest


ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import calibration_benchmark as bench  # noqa: E402


def write_search(d, converged, achieved, check, walls, **more):
    """A search's results directory: calibration.json (with `more` in it) and
    each point's tests' wall times, walls[k] = {test: seconds}."""
    os.makedirs(d)
    targets = {"young_modulus": 50e9, "poisson_ratio": 0.25, "tensile_strength": 5e6,
               "compressive_strength": 100e6}
    walls = [w if isinstance(w, dict) else {"tension": w[0], "ucs": w[1]} for w in walls]
    with open(os.path.join(d, "calibration.json"), "w") as f:
        json.dump({"converged": converged, "simulations": sum(len(w) for w in walls),
                   "points": len(walls), "best_point": 1, "targets": targets,
                   "achieved": achieved, "check": check, **more}, f)
    for k, tests in enumerate(walls, start=1):
        for test, wall in tests.items():
            os.makedirs(os.path.join(d, f"point-{k:02d}-{test}"))
            with open(os.path.join(d, f"point-{k:02d}-{test}", "summary.json"), "w") as f:
                json.dump({"run": {"wall_seconds": wall}}, f)


def test_tables_give_each_rocks_errors_cost_and_check(tmp_path):
    achieved = {"young_modulus": 51e9, "poisson_ratio": 0.2, "tensile_strength": 4.9e6,
                "compressive_strength": 104e6}
    check = {"young_modulus": 52e9, "poisson_ratio": 0.21, "tensile_strength": 5e6,
             "compressive_strength": 78e6}
    write_search(str(tmp_path / "rock"), False, achieved, check, [(30, 90), (30, 150)])
    search = bench.search_table(str(tmp_path), ["rock"]).splitlines()
    assert len(search) == 3
    cells = [c.strip() for c in search[2].strip("|").split("|")]
    assert cells[2] == "**no**"
    assert cells[3].startswith("4 (2)")
    assert cells[4] == "5 min"  # 300 s of tests
    assert cells[5:] == ["+2.0 %", "-20.0 %", "-2.0 %", "+4.0 %"]
    row = [c.strip() for c in bench.check_table(str(tmp_path), ["rock"]).splitlines()[2]
           .strip("|").split("|")]
    assert row[4] == "-22.0 %"  # sigma_c against the target
    assert row[8] == "-25.0 %"  # and against the 4 000-sphere result


def test_a_missing_value_is_a_dash_not_a_number():
    assert bench.diff(float("nan"), 1.0) == "–"
    assert bench.diff(None, 1.0) == "–"
    assert bench.diff(1.1, 1.0) == "+10.0 %"


ACHIEVED = {"young_modulus": 50e9, "poisson_ratio": 0.2, "tensile_strength": 5e6,
            "compressive_strength": 100e6}


def test_a_points_cost_counts_every_specimen_of_it(tmp_path):
    # compression_specimens = 3: a point's UCS on three packings.
    walls = [{"tension": 6, "ucs": 18, "ucs-seed-2": 18, "ucs-seed-3": 18}]
    write_search(str(tmp_path / "rock"), True, ACHIEVED, {}, walls)
    assert bench.simulation_minutes(str(tmp_path / "rock"), 1) == pytest.approx(1.0)


def test_a_check_on_several_packings_gives_the_means_and_each_ones_strength(tmp_path):
    by_seed = [dict(ACHIEVED, compressive_strength=s) for s in (90e6, 100e6, 110e6)]
    write_search(str(tmp_path / "rock"), True, ACHIEVED, dict(ACHIEVED, compressive_strength=100e6),
                 [(30, 90)], check_seeds=[1, 2, 3], check_by_seed=by_seed)
    lines = bench.check_table(str(tmp_path), ["rock"]).splitlines()
    assert lines[0].endswith("σc of seeds 1, 2, 3 [MPa] |")
    cells = [c.strip() for c in lines[2].strip("|").split("|")]
    assert cells[4] == "+0.0 %"
    assert cells[-1] == "90.0 / 100.0 / 110.0"
    assert "the means over 3 packings" in "\n".join(bench.tables(str(tmp_path), ["rock"], "###"))


PAGE = """# Calibration benchmark

Prose before.

<!-- tables: all -->

old tables of all

<!-- end of tables: all -->

Prose between.

<!-- tables: interior -->

old tables of interior

<!-- end of tables: interior -->

<!-- tables: interior-3 -->
<!-- end of tables: interior-3 -->

Prose after.

<!-- rocks -->
<!-- end of rocks -->

<!-- searches -->
<!-- end of searches -->
"""


def test_the_page_gets_the_tables_of_the_variants_run_and_keeps_the_rest(tmp_path):
    out = str(tmp_path / "bench")
    write_search(os.path.join(out + "-interior-3", "sandstone"), True, ACHIEVED, ACHIEVED,
                 [(30, 90)])
    page, written = bench.update_page(PAGE, out, ["sandstone"])
    assert written == [("interior-3", out + "-interior-3")]
    assert "old tables of all" in page and "old tables of interior" in page
    for prose in ("Prose before.", "Prose between.", "Prose after."):
        assert page.count(prose) == 1
    block = page.split("<!-- tables: interior-3 -->")[1].split("<!-- end of tables: interior-3 -->")[0]
    assert "### The search, 4 000 spheres" in block and "| sandstone |" in block
    rocks = page.split("<!-- rocks -->")[1].split("<!-- end of rocks -->")[0]
    assert rocks.strip().startswith("- **sandstone** (examples/rocks/sandstone.toml): Sandstone")
    searches = page.split("<!-- searches -->")[1].split("<!-- end of searches -->")[0]
    assert "(N over the interior, each point's UCS on three packings)" in searches
    assert "![the sandstone search](figures/calibration-benchmark-sandstone.png)" in searches
    # Run again: the same page (a block is replaced, not added to).
    assert bench.update_page(page, out, ["sandstone"])[0] == page


def test_a_page_without_the_markers_of_a_variant_run_is_refused_by_name(tmp_path):
    out = str(tmp_path / "bench")
    write_search(os.path.join(out + "-interior-3", "sandstone"), True, ACHIEVED, ACHIEVED,
                 [(30, 90)])
    page = PAGE.replace("<!-- tables: interior-3 -->\n<!-- end of tables: interior-3 -->\n", "")
    with pytest.raises(SystemExit, match="no '<!-- tables: interior-3 -->'"):
        bench.update_page(page, out, ["sandstone"])
    with pytest.raises(SystemExit, match="no variant of"):
        bench.update_page(PAGE, str(tmp_path / "nothing"), ["sandstone"])
