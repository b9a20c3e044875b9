"""What a user opens: report.html in a real browser (Debian's chromium, headless) and the
ParaView files read back by VTK's own reader (Debian's python3-vtk9). Run by scripts/test.sh.
"""

import csv
import json
import os
import re
import shutil
import subprocess
import xml.etree.ElementTree as ET

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BINARY = os.environ.get("ROCKDEM_BINARY", os.path.join(ROOT, "build", "rockdem"))
REPORT = os.path.join(ROOT, "scripts", "rockdem_plot.py")

# 300 spheres: a second a test. coordination (not gamma_int) so that calibrate may set it.
TINY = """
[specimen]
count = 300
width = 0.0155
height = 0.031
coordination = 9
[material]
tensile_strength = 6e6
cohesion = 60e6
friction_angle_deg = 25
[test]
type = "ucs"
"""


def rockdem(*args):
    return subprocess.run([BINARY, *args], capture_output=True, text=True, check=True)


def chromium():
    for name in ("chromium", "chromium-browser"):
        path = shutil.which(name)
        if path:
            return path
    pytest.fail("chromium is not installed (scripts/setup.sh installs Debian's chromium)")


def rendered_figures(root, pages):
    """{page: (figures decoded, figures on the page)} as headless Chromium shows them: one
    browser run for all, each page in a frame of an index page that reads the count each
    page's own script leaves on its body."""
    index = root / "rendered.html"
    frames = "".join(f'<iframe src="{p}/report.html"></iframe>' for p in pages)
    index.write_text("<html><body>" + frames + """<script>
window.addEventListener('load', function () {
  var out = [];
  document.querySelectorAll('iframe').forEach(function (f) {
    var b = f.contentDocument && f.contentDocument.body;
    out.push(f.getAttribute('src') + '=' + (b && b.getAttribute('data-figures')));
  });
  document.body.setAttribute('data-pages', out.join(' '));
});
</script></body></html>""")
    dom = subprocess.run([chromium(), "--headless", "--no-sandbox", "--disable-gpu",
                          "--allow-file-access-from-files", "--dump-dom", "file://" + str(index)],
                         capture_output=True, text=True, timeout=300).stdout
    m = re.search(r'data-pages="([^"]*)"', dom)
    assert m, "the index page's script did not run in the browser"
    shown = {}
    for item in m.group(1).split():
        src, _, count = item.partition("=")
        page = src[: -len("/report.html")]
        c = re.fullmatch(r"(\d+)/(\d+)", count)
        assert c, f"{page}: the page's script did not run in the browser ({count})"
        shown[page] = (int(c.group(1)), int(c.group(2)))
    return shown


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    """One of each results directory the commands write (figures drawn: the default)."""
    d = tmp_path_factory.mktemp("outputs")
    cfg = d / "tiny.toml"
    cfg.write_text(TINY)
    rockdem("run", str(cfg), "--tests", "tension,ucs", "--out", str(d / "tests"), "--quiet")
    rockdem("envelope", str(cfg), "--confining", "0,4", "--out", str(d / "envelope"), "--quiet",
            "--reference-hb", "50,10,1")
    (d / "targets.toml").write_text('[calibrate]\nbase = "tiny.toml"\nyoung_modulus = 40e9\n'
                                    "poisson_ratio = 0.15\ntensile_strength = 4.5e6\n"
                                    "compressive_strength = 45e6\nmax_simulations = 4\n")
    subprocess.run([BINARY, "calibrate", str(d / "targets.toml"), "--out", str(d / "calibration"),
                    "--check-spheres", "400"],
                   capture_output=True, text=True)  # 4 simulations: not converged, exit 4
    rockdem("study", "resolution", str(cfg), "--counts", "300,400", "--seeds", "1,2", "--out",
            str(d / "study"), "--quiet")
    # The same grain size in a 12.4 mm and a 15.5 mm prism: 154 and 300 spheres.
    rockdem("study", "size", str(cfg), "--widths", "0.0124,0.0155", "--seeds", "1,2", "--out",
            str(d / "size"), "--quiet")
    # validate's page from no finished run at all (the runs take hours): the
    # report lists what is missing.
    subprocess.run([BINARY, "validate", "--quick", "--report-only", "--out", str(d / "validation"),
                    "--report", str(d / "VALIDATION.md")], check=True, capture_output=True,
                   env=dict(os.environ, ROCKDEM_CACHE=str(d / "cache")))
    return d


# Each kind of page, with the figures it must show; the last has a figure
# damaged on purpose, which the browser must count as not shown.
PAGES = {"tests/ucs": 3, "tests": 4, "envelope": 2, "envelope/sigma3_4MPa": 3, "calibration": 1,
         "validation": 0, "study": 1, "size": 1, "damaged": 3}


@pytest.fixture(scope="module")
def rendered(results):
    """What headless Chromium shows of each page."""
    damaged = results / "damaged"
    shutil.copytree(results / "tests" / "ucs", damaged)
    (damaged / "cracks.png").write_bytes(b"\x89PNG\r\n\x1a\n not an image")
    subprocess.run(["/usr/bin/python3", REPORT, "--report-only", str(damaged)], check=True,
                   capture_output=True)
    return rendered_figures(results, PAGES)


@pytest.mark.parametrize("where", [w for w in PAGES if w != "damaged"])
def test_every_report_renders_in_a_browser_with_its_figures(results, rendered, where):
    page = results / where / "report.html"
    text = page.read_text()
    assert text.count("<img ") == PAGES[where]
    # Self-contained: every image is inside the page.
    assert text.count('src="data:image/png;base64,') == PAGES[where]
    assert rendered[where] == (PAGES[where], PAGES[where])


def test_a_figure_the_browser_cannot_decode_is_counted_as_missing(rendered):
    assert rendered["damaged"] == (2, 3)


def test_the_run_report_gives_the_numbers_warnings_and_config(results):
    d = results / "tests" / "ucs"
    s = json.loads((d / "summary.json").read_text())
    page = (d / "report.html").read_text()
    assert f"{s['results']['peak_stress'] * 1e-6:.1f} MPa" in page
    assert f"{s['results']['young_modulus'] * 1e-9:.2f} GPa" in page
    assert f"<td>{s['specimen']['bonds']:,}</td>" in page
    for w in s["specimen"]["warnings"]:
        assert w.replace('"', "&quot;").replace("'", "&#x27;") in page
    assert "[material]" in page and "cohesion = 60000000" in page  # the resolved config
    lab = (results / "tests" / "report.html").read_text()
    both = json.loads((results / "tests" / "lab_report.json").read_text())["properties"]
    assert f"{both['strength_ratio']:.1f}" in lab
    # Cracks inside the E, nu window: the page gives E and nu before the first.
    r = s["results"]
    before = r["before_first_crack"]
    if r["cracks_in_fit_window"] == 0:
        assert before is None
    else:
        window = before["modulus_fit_range"]
        assert window[1] < r["first_crack_stress"] / r["peak_stress"] < r["modulus_fit_range"][1]
        assert "E, &nu; before the first crack" in page
        assert f"{before['young_modulus'] * 1e-9:.2f} GPa, &nu; {before['poisson_ratio']:.3f}" in page


def test_the_lab_report_judges_nu_and_the_peaks_as_the_tests_own_summaries(results, tmp_path):
    lab = json.loads((results / "tests" / "lab_report.json").read_text())["properties"]
    ucs = json.loads((results / "tests" / "ucs" / "summary.json").read_text())["results"]
    tension = json.loads((results / "tests" / "tension" / "summary.json").read_text())["results"]
    for key in ("poisson_ratio", "poisson_ratio_is_elastic", "gauge_young_modulus", "gauge_poisson_ratio",
                "gauge_poisson_ratio_is_elastic", "before_first_crack"):
        assert lab[key] == ucs[key], key
    if lab["before_first_crack"]:
        page = (results / "tests" / "report.html").read_text()
        assert "E, &nu; before the first crack (UCS)" in page
    assert lab["compressive_peak_passed"] == ucs["peak_passed"]
    assert lab["tensile_peak_passed"] == tension["peak_passed"]
    # A tension test has no initial window: not measured (null), not the 0.000 the report printed.
    assert tension["initial_poisson_ratio"] is None and tension["initial_young_modulus"] is None
    assert "initial &nu;" not in (results / "tests" / "tension" / "report.html").read_text()
    assert lab["fit_window"] == "10-50 % of the peak"
    assert lab["cracks_in_fit_window"] == ucs["cracks_in_fit_window"]
    assert f"10-50 % of the peak, {ucs['cracks_in_fit_window']:,} cracks inside it" in \
        (results / "tests" / "report.html").read_text()
    # A nu of cracking and a strength that is a lower bound are said on the lab report's page.
    d = tmp_path / "tests"
    shutil.copytree(results / "tests", d)
    edited = json.loads((d / "lab_report.json").read_text())
    edited["properties"].update(gauge_poisson_ratio=0.722, gauge_poisson_ratio_is_elastic=False,
                                compressive_peak_passed=False)
    edited["triaxial"] = [{"dir": "triaxial", "confining_stress": 5e6, "peak_axial_stress": 61.5e6,
                           "peak_passed": False}]
    (d / "lab_report.json").write_text(json.dumps(edited))
    subprocess.run(["/usr/bin/python3", REPORT, "--report-only", str(d)], check=True, capture_output=True)
    page = (d / "report.html").read_text()
    assert "0.722 (not elastic: cracking in the fit window)" in page
    assert f"{lab['compressive_strength'] * 1e-6:.1f} MPa <span class=\"warn\">not a peak" in page
    assert "of a lower bound" in page
    assert "61.5 MPa <span class=\"warn\">not a peak" in page


def test_e_and_nu_without_a_fit_are_said_not_measured(results, tmp_path):
    d = tmp_path / "ucs"
    shutil.copytree(results / "tests" / "ucs", d)
    s = json.loads((d / "summary.json").read_text())
    assert s["results"]["modulus_fit_points"] >= 2
    s["results"].update(modulus_fit_points=0, young_modulus=0.0, poisson_ratio=0.0)
    (d / "summary.json").write_text(json.dumps(s))
    subprocess.run(["/usr/bin/python3", REPORT, "--report-only", str(d)], check=True, capture_output=True)
    page = (d / "report.html").read_text()
    assert "not measured: 0 record(s) in the fit window" in page
    assert "0.00 GPa" not in page


def test_a_poisson_ratio_outside_the_elastic_range_is_flagged_not_reported(results, tmp_path):
    d = tmp_path / "ucs"
    shutil.copytree(results / "tests" / "ucs", d)
    s = json.loads((d / "summary.json").read_text())
    assert "not an elastic value" not in (d / "report.html").read_text() or not -1 < s["results"]["poisson_ratio"] < 0.5
    s["results"]["poisson_ratio"] = 0.8
    s["results"]["gauge_poisson_ratio"] = 0.6
    (d / "summary.json").write_text(json.dumps(s))
    subprocess.run(["/usr/bin/python3", REPORT, "--report-only", str(d)], check=True, capture_output=True)
    page = (d / "report.html").read_text()
    assert "0.800 <span class=\"warn\">not an elastic value" in page
    assert "&nu; 0.600 <span class=\"warn\">not an elastic value" in page  # the gauge's, alike
    # The cause, as the record shows it: it said "cracking inside the fit
    # window" when all the bonds broke before it (a bond strength in MPa
    # typed as Pa).
    causes = {(5, 0): "cracking inside the fit window",
              (0, 1950): "cracking before the fit window (1,950 cracks)",
              (0, 0): "outside (&minus;1, 0.5) though no bond broke before or in the fit window"}
    for (inside, before), says in causes.items():
        s["results"].update(cracks_in_fit_window=inside, cracks_before_fit_window=before)
        (d / "summary.json").write_text(json.dumps(s))
        subprocess.run(["/usr/bin/python3", REPORT, "--report-only", str(d)], check=True, capture_output=True)
        page = (d / "report.html").read_text()
        assert f"0.800 <span class=\"warn\">not an elastic value: {says}" in page, says


def test_the_gauge_flag_in_summary_json_follows_the_gauges_nu(results):
    for test in ("tension", "ucs"):
        r = json.loads((results / "tests" / test / "summary.json").read_text())["results"]
        assert r["gauge_poisson_ratio_is_elastic"] == (-1 < r["gauge_poisson_ratio"] < 0.5)


def test_the_envelope_report_names_the_reference_and_the_points(results):
    page = (results / "envelope" / "report.html").read_text()
    assert "reference Hoek-Brown</td><td>&sigma;<sub>c</sub> 50 MPa, m 10.00, s 1.00" in page
    with open(results / "envelope" / "envelope.csv") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        assert f"<td>{float(r['peak_axial_stress']) * 1e-6:.1f}</td>" in page
    # Which loading gave sigma3 = 0 and which the others: the intercept is the platen test's.
    assert "σ3 = 0 is the uniaxial test between the config's platens" in page
    assert "frictionless servo-controlled walls" in page
    # The point's own summary records the test it ran (not the envelope config's).
    s = json.loads((results / "envelope" / "sigma3_4MPa" / "summary.json").read_text())
    assert s["test"] == "triaxial" and s["config"]["test"]["confining_stress"] == 4e6


def test_the_validation_page_is_the_validation_report(results):
    page = (results / "validation" / "report.html").read_text()
    md = (results / "VALIDATION.md").read_text()
    beside = (results / "validation" / "report.md").read_text()
    # The same text; its figures are the runs' own files beside the runs and
    # copies under figures/ beside VALIDATION.md (docs/ stands without runs/).
    links = re.findall(r"\]\(([^)]*\.png)\)", md)
    names = r"((cracks|crack_map|deformation)\.png)"
    assert links and all(re.fullmatch(r"figures/validation-granite-triaxial-(5|300)-" + names, x)
                         for x in links)
    assert {x.rsplit("-", 1)[1] for x in links} == {"cracks.png", "crack_map.png", "deformation.png"}
    assert re.sub(r"\]\(figures/validation-(granite-triaxial-\d+)-" + names + r"\)", r"](\1/\2)", md) == beside
    assert "<h2>rockdem against the paper</h2>" in page
    assert page.count("<table>") >= md.count("\n|---") > 0  # its tables are tables


def test_validate_reuses_a_finished_run_whose_threshold_was_not_found(tmp_path):
    """A finished run's result.txt with a "nan" (sigma_ci not found) is read in full: the
    values after it (the peak among them) reach the report."""
    run = tmp_path / "runs" / "t2-1.00-tension-paper"
    env = dict(os.environ, ROCKDEM_CACHE=str(tmp_path / "cache"))
    # The run validate --quick makes there (it reuses only a run of its own
    # config), then its result.txt replaced.
    subprocess.run([BINARY, "run", os.path.join(ROOT, "examples", "table2-gamma1.00.toml"), "--set",
                    "specimen.count=800", "--set", "specimen.width=0.0215", "--set", "specimen.height=0.043",
                    "--out", str(run), "--quiet"],
                   check=True, capture_output=True, env=env)
    (run / "result.txt").write_text("E 7.1e10\ncd nan\nci nan\npeak 8.2e6\nseconds 3\n")
    validate = [BINARY, "validate", "--quick", "--report-only", "--out", str(tmp_path / "runs"),
                "--report", str(tmp_path / "V.md")]
    subprocess.run(validate, check=True, capture_output=True, env=env)
    row = next(line for line in (tmp_path / "V.md").read_text().splitlines() if line.startswith("| 1.00 | 6.1 |"))
    assert "| 71.0 | 8.20 |" in row  # E and sigma_t with the paper's values


def test_validate_reuses_no_run_of_another_config_and_a_quick_trial_writes_beside_it(tmp_path):
    """A --quick trial's results were read as the validation's (and the other way
    round): any finished run was reused, whatever it ran; and --quick wrote its
    800-sphere report over docs/VALIDATION.md."""
    run = tmp_path / "runs" / "t2-1.00-tension-paper"
    env = dict(os.environ, ROCKDEM_CACHE=str(tmp_path / "cache"))
    subprocess.run([BINARY, "run", os.path.join(ROOT, "examples", "table2-gamma1.00.toml"), "--set",
                    "specimen.count=900", "--set", "specimen.width=0.0215", "--set", "specimen.height=0.043",
                    "--out", str(run), "--quiet"], check=True, capture_output=True, env=env)
    (run / "result.txt").write_text("E 7.1e10\ncd nan\nci nan\npeak 8.2e6\nseconds 3\n")
    validate = [BINARY, "validate", "--quick", "--out", str(tmp_path / "runs"), "--report", str(tmp_path / "V.md")]
    refused = subprocess.run(validate, capture_output=True, text=True, env=env)
    assert refused.returncode == 2, refused.stderr
    assert f"{run} holds a finished run of another configuration" in refused.stderr
    assert (run / "result.txt").read_text().startswith("E 7.1e10")  # untouched
    listed = subprocess.run(validate + ["--report-only"], capture_output=True, text=True, env=env, check=True)
    assert (f"{run} holds a run of another configuration (its config.toml differs from the one validate "
            "--quick runs there): not reported") in listed.stderr
    report = (tmp_path / "V.md").read_text()
    row = next(line for line in report.splitlines() if line.startswith("| 1.00 | 6.1 |"))
    assert "| 71.0 | 8.20 |" not in row
    # The report says so too, not only stderr: the run is missing because it ran another config.
    assert "Of them, `t2-1.00-tension-paper` holds a run of another configuration" in report
    docs = os.path.join(ROOT, "docs", "VALIDATION.md")
    before = open(docs, "rb").read()
    subprocess.run([BINARY, "validate", "--quick", "--report-only"], cwd=tmp_path, check=True,
                   capture_output=True, env=env)
    assert (tmp_path / "runs" / "validation-quick" / "VALIDATION.md").exists()
    assert open(docs, "rb").read() == before


def test_the_resolution_study_tabulates_the_seeds_and_reuses_its_runs(results):
    d = results / "study"
    with open(d / "resolution.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 2 * 2 * 2  # counts x seeds x tests
    assert {(int(r["spheres"]), int(r["seed"]), r["test"]) for r in rows} == {
        (n, s, t) for n in (300, 400) for s in (1, 2) for t in ("tension", "ucs")}
    across = {int(r["spheres"]): float(r["particles_across"]) for r in rows}
    assert across[300] < across[400]  # more spheres in the same specimen: smaller ones
    # The coarse row's sigma_c: the seeds' mean and its difference to the finest's.
    sc = {n: np.mean([float(r["peak_stress"]) for r in rows if int(r["spheres"]) == n and r["test"] == "ucs"])
          for n in (300, 400)}
    page = (d / "report.html").read_text()
    assert f"{sc[300] * 1e-6:.3g} ± " in page and f"({100 * (sc[300] / sc[400] - 1):+.1f} %)" in page
    again = rockdem("study", "resolution", str(results / "tiny.toml"), "--counts", "300,400", "--seeds",
                    "1,2", "--out", str(d), "--quiet")
    assert "8 runs, 8 reused" in again.stdout
    assert (d / "resolution.csv").read_text().count("\n") == 9
    # Every peak passed; one that had not would be counted as a lower bound.
    assert {r["peak_passed"] for r in rows} == {"1"} and "not a peak" not in page
    import sys
    sys.path.insert(0, os.path.join(ROOT, "scripts"))
    import rockdem_report
    rows[0]["peak_passed"] = "0"
    assert rockdem_report.lower_bound_note("peak_stress", rows[:2]) == " (1 of 2 not a peak: a lower bound)"
    assert rockdem_report.lower_bound_note("young_modulus", rows[:2]) == ""


def test_under_memory_pressure_the_kernel_ends_the_figure_script_not_the_run(tmp_path, monkeypatch,
                                                                           capfd):
    # In a memory cgroup (Slurm's --mem) the figures' Python took the room left beside an
    # envelope's simulations, and the kernel ended rockdem itself: the MPI job was lost. Run as
    # the script, it scores itself first for the kernel's killer; imported (here), it does not.
    probe = ("import runpy, sys\n"
             f"sys.argv = ['rockdem_plot.py', {str(tmp_path)!r}]\n"
             "try:\n"
             f"    runpy.run_path({REPORT!r}, run_name='__main__')\n"
             "except SystemExit:\n"
             "    pass\n"
             "print(open('/proc/self/oom_score_adj').read().strip())\n")
    ran = subprocess.run(["/usr/bin/python3", "-c", probe], capture_output=True, text=True,
                         check=True, cwd=os.path.join(ROOT, "scripts"))
    assert ran.stdout.split()[-1] == "1000", ran.stdout + ran.stderr
    import sys
    sys.path.insert(0, os.path.join(ROOT, "scripts"))
    import rockdem_plot
    assert open("/proc/self/oom_score_adj").read().strip() != "1000"
    # The child that draws ended by the killer (SIGKILL): the report is written, the figures are
    # said not all drawn, and why.
    monkeypatch.setattr(rockdem_plot, "draw_figures", lambda d: os.kill(os.getpid(), 9))
    assert rockdem_plot.draw_figures_apart(str(tmp_path)) is False
    assert "ended on signal 9 (SIGKILL: likely the kernel's, where memory ran out" in capfd.readouterr().err


def test_a_large_cracks_csv_is_read_in_columns_not_a_dict_a_row(tmp_path):
    # A crack map of 100 000 cracks (a 20 000-sphere UCS) took the figure script from 75 to 163
    # MB: each row was a dict of strings. A 10^6-sphere UCS has millions.
    import sys
    import tracemalloc
    sys.path.insert(0, os.path.join(ROOT, "scripts"))
    import rockdem_plot
    n = 200_000
    path = tmp_path / "cracks.csv"
    with open(path, "w") as f:
        f.write("step,axial_strain,x,y,z,nx,ny,nz,type,radius\n")
        for k in range(n):
            f.write(f"{k},{k * 1e-9:.9g},0.01,0.02,0.03,1,0,0,{'shear' if k % 3 == 0 else 'tensile'},"
                    "0.0008\n")
    tracemalloc.start()
    c = rockdem_plot.read_csv(str(path))
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert peak < 40e6, f"{peak / 1e6:.0f} MB to read {n} cracks"  # 10 columns of 8 B: 16 MB
    assert len(c["x"]) == n and c["step"][-1] == n - 1 and c["axial_strain"][10] == 1e-8
    assert c["type"].sum() == (n + 2) // 3  # shear is 1
    # The crack map's five columns alone: half the memory, the same values.
    tracemalloc.start()
    m = rockdem_plot.read_csv(str(path), only=("axial_strain", "x", "y", "z", "type"))
    part = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert sorted(m) == ["axial_strain", "type", "x", "y", "z"]
    assert part < 0.6 * peak, f"{part / 1e6:.0f} MB of {peak / 1e6:.0f} MB for 5 of 10 columns"
    assert all((m[k] == c[k]).all() for k in m)
    # A column that is not numeric is read as its text.
    table = tmp_path / "envelope.csv"
    table.write_text("confining_stress,dir\n0,sigma3_0MPa\n5000000,sigma3_5MPa\n")
    e = rockdem_plot.read_csv(str(table))
    assert list(e["confining_stress"]) == [0.0, 5e6] and e["dir"] == ["sigma3_0MPa", "sigma3_5MPa"]
    (tmp_path / "empty.csv").write_text("a,b\n")
    assert rockdem_plot.read_csv(str(tmp_path / "empty.csv")) == {}


def test_the_study_figures_mark_a_strength_that_is_a_lower_bound(results, tmp_path, monkeypatch):
    import sys
    sys.path.insert(0, os.path.join(ROOT, "scripts"))
    import rockdem_plot
    figures = []
    monkeypatch.setattr(rockdem_plot, "save", lambda fig, path, plt: figures.append(fig) or path)
    plt = rockdem_plot.pyplot()

    def marked(fig):  # per panel title: the values drawn as lower bounds
        out = {}
        for ax in fig.axes:
            for line in ax.get_lines():
                if line.get_label() == rockdem_plot.LOWER_BOUND:
                    out[ax.get_title()] = sorted(line.get_ydata())
        return out

    for name, csv_name, plot in (("study", "resolution.csv", rockdem_plot.plot_resolution),
                                 ("size", "size.csv", rockdem_plot.plot_size)):
        d = tmp_path / name
        shutil.copytree(results / name, d)
        plot(str(d), plt)
        assert marked(figures.pop()) == {}  # every peak passed
        with open(d / csv_name, newline="") as f:
            rows = list(csv.DictReader(f))
        ucs = next(k for k, r in enumerate(rows) if r["test"] == "ucs")
        rows[ucs]["peak_passed"] = "0"
        with open(d / csv_name, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)
        plot(str(d), plt)
        assert marked(figures.pop()) == {"σc (ucs)": [pytest.approx(float(rows[ucs]["peak_stress"]) * 1e-6)]}


def test_a_resolution_study_of_one_test_draws_its_panels_alone_with_a_legend(results, tmp_path, monkeypatch):
    """A tension-only study drew its panels in the grid of every property, the
    others hidden, and the legend on the first panel, a UCS one, which was hidden:
    no legend, and matplotlib's "No artists with labels found" on the terminal."""
    import sys
    sys.path.insert(0, os.path.join(ROOT, "scripts"))
    import rockdem_plot
    figures = []
    monkeypatch.setattr(rockdem_plot, "save", lambda fig, path, plt: figures.append(fig) or path)
    plt = rockdem_plot.pyplot()
    d = tmp_path / "study"
    shutil.copytree(results / "study", d)
    with open(d / "resolution.csv", newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["test"] == "tension"]
    with open(d / "resolution.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    rockdem_plot.plot_resolution(str(d), plt)
    fig = figures.pop()
    shown = [ax for ax in fig.axes if ax.get_visible()]
    assert shown and len(shown) == len(fig.axes)  # no hidden panel left in the grid
    assert all("(tension)" in ax.get_title() for ax in shown)
    assert shown[0].get_legend() is not None


def test_the_resolution_figure_marks_a_poisson_ratio_that_is_not_elastic(results, tmp_path, monkeypatch):
    """The table flags a nu outside (-1, 0.5); the figure drew it as a plain point."""
    import sys
    sys.path.insert(0, os.path.join(ROOT, "scripts"))
    import rockdem_plot
    figures = []
    monkeypatch.setattr(rockdem_plot, "save", lambda fig, path, plt: figures.append(fig) or path)
    d = tmp_path / "study"
    shutil.copytree(results / "study", d)
    with open(d / "resolution.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    ucs = [r for r in rows if r["test"] == "ucs"]
    ucs[0]["poisson_ratio"], ucs[1]["poisson_ratio"] = "0.8", "0.3"
    with open(d / "resolution.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    rockdem_plot.plot_resolution(str(d), rockdem_plot.pyplot())
    nu = next(ax for ax in figures[0].axes if ax.get_title() == "ν (ucs)")
    marked = [ln for ln in nu.get_lines() if ln.get_label() == rockdem_plot.NOT_ELASTIC]
    expected = sorted(float(r["poisson_ratio"]) for r in ucs if not -1 < float(r["poisson_ratio"]) < 0.5)
    assert len(marked) == 1 and sorted(marked[0].get_ydata()) == pytest.approx(expected)
    assert 0.8 in expected and 0.3 not in expected
    assert [t.get_text() for t in nu.get_legend().get_texts()] == [rockdem_plot.NOT_ELASTIC]


def test_an_envelope_of_one_point_is_titled_no_fit_not_as_peaks_that_rise_too_little(tmp_path, monkeypatch):
    import sys
    sys.path.insert(0, os.path.join(ROOT, "scripts"))
    import rockdem_plot
    figures = []
    monkeypatch.setattr(rockdem_plot, "save", lambda fig, path, plt: figures.append(fig) or path)
    (tmp_path / "envelope.csv").write_text("confining_stress,peak_axial_stress,dir\n5000000,343960000,sigma3_5MPa\n")
    problem = "no fit: 1 point(s) with a peak, at least 2 needed"
    (tmp_path / "fit.json").write_text(json.dumps({
        "hoek_brown": {"sigma_c": 0, "m": 0, "s": 1, "valid": False, "problem": problem},
        "mohr_coulomb": {"slope": 0, "intercept": 0, "valid": False, "problem": problem}}))
    rockdem_plot.plot_envelope(str(tmp_path), rockdem_plot.pyplot())
    title = figures[0].axes[0].get_title()
    assert problem in title and "rises less than" not in title


def test_a_study_run_again_with_other_seeds_keeps_the_runs_it_has(results, tmp_path):
    d = tmp_path / "study"
    shutil.copytree(results / "study", d)
    cfg = str(results / "tiny.toml")
    before = (d / "resolution.csv").read_text()
    more = rockdem("study", "resolution", cfg, "--counts", "400", "--seeds", "3", "--out", str(d), "--quiet")
    assert "2 runs, 0 reused, 8 from earlier runs of the study" in more.stdout
    with open(d / "resolution.csv") as f:
        rows = list(csv.DictReader(f))
    assert [(int(r["spheres"]), int(r["seed"]), r["test"]) for r in rows] == [
        (n, s, t) for n, seeds in ((300, (1, 2)), (400, (1, 2, 3))) for s in seeds for t in ("tension", "ucs")]
    for line in before.splitlines()[1:]:  # the earlier runs' rows, unchanged
        assert line in (d / "resolution.csv").read_text()
    page = (d / "report.html").read_text()
    sc400 = np.mean([float(r["peak_stress"]) for r in rows if r["spheres"] == "400" and r["test"] == "ucs"])
    assert f"{sc400 * 1e-6:.3g} ± " in page  # the finest's mean over its three seeds
    # A run of another config in the same place is not replaced, and not tabulated.
    result = (d / "n400-seed1-ucs" / "result.txt").read_text()
    other = subprocess.run([BINARY, "study", "resolution", cfg, "--counts", "400", "--seeds", "1", "--out", str(d),
                            "--quiet", "--set", "material.tensile_strength=5e6"], capture_output=True, text=True)
    assert other.returncode != 0
    assert "n400-seed1-tension holds a finished run of another configuration" in other.stderr
    assert (d / "n400-seed1-ucs" / "result.txt").read_text() == result
    assert len(list(csv.DictReader(open(d / "resolution.csv")))) == 10
    # --fresh tabulates its own grid only (and reruns it: the same bits).
    fresh = rockdem("study", "resolution", cfg, "--counts", "400", "--seeds", "3", "--out", str(d), "--quiet",
                    "--fresh")
    assert "2 runs, 0 reused)" in fresh.stdout
    rerun = list(csv.DictReader(open(d / "resolution.csv")))
    assert [(r["seed"], r["test"], r["peak_stress"]) for r in rerun] == [
        (r["seed"], r["test"], r["peak_stress"]) for r in rows if r["spheres"] == "400" and r["seed"] == "3"]


def test_the_size_study_scales_the_specimen_at_a_fixed_grain_size(results):
    d = results / "size"
    with open(d / "size.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 2 * 2  # widths x seeds, UCS only by default
    assert {r["test"] for r in rows} == {"ucs"}
    spheres = {round(1e3 * float(r["width"]), 1): int(r["spheres"]) for r in rows}
    assert spheres == {12.4: round(300 * 0.8 ** 3), 15.5: 300}  # the count follows the volume
    across = {round(1e3 * float(r["width"]), 1): float(r["particles_across"]) for r in rows}
    assert across[12.4] / across[15.5] == pytest.approx(0.8, rel=0.03)  # the same spheres
    for r in rows:  # each run's specimen is the scaled prism (1:1:2 kept)
        spec = json.loads((d / r["dir"] / "summary.json").read_text())["config"]["specimen"]
        assert spec["height"] == pytest.approx(2 * float(r["width"]))
        assert spec["depth"] == pytest.approx(float(r["width"]))
    # The strength ratio to the 15.5 mm specimen and the (50/d)^0.18 ratio beside it.
    sc = {w: np.mean([float(r["peak_stress"]) for r in rows if round(1e3 * float(r["width"]), 1) == w])
          for w in (12.4, 15.5)}
    page = (d / "report.html").read_text()
    assert f"<td>{sc[12.4] / sc[15.5]:.3f}</td>" in page
    assert f"<td>{(15.5 / 12.4) ** 0.18:.3f}</td>" in page


def test_the_size_study_names_a_width_in_millimetres_as_an_error(results):
    bad = subprocess.run([BINARY, "study", "size", str(results / "tiny.toml"), "--widths", "25,50"],
                         capture_output=True, text=True)
    assert bad.returncode != 0
    assert "widths are in metres" in bad.stderr
    # A config that reads its packing cannot be scaled: said before anything runs.
    (results / "with_file.toml").write_text(TINY.replace("[specimen]\n", '[specimen]\npacking = "p.txt"\n'))
    bad = subprocess.run([BINARY, "study", "size", str(results / "with_file.toml")], capture_output=True,
                         text=True)
    assert bad.returncode != 0
    assert "makes its own packings" in bad.stderr and "remove specimen.packing" in bad.stderr


def test_a_calibration_holding_the_interiors_n_caps_it_at_the_interiors_limit(results):
    # N counted over the interior (specimen.coordination_of): the ceiling is the
    # interior's N at gamma_int 1 + Rmin/Rmax, above the ceiling over all particles,
    # and every point's interior N stays under it.
    (results / "interior.toml").write_text(
        (results / "targets.toml").read_text().replace('base = "tiny.toml"', 'base = "tiny-interior.toml"'))
    (results / "tiny-interior.toml").write_text(
        TINY.replace("[specimen]\n", '[specimen]\ncoordination_of = "interior"\n'))
    out = results / "calibration-interior"
    subprocess.run([BINARY, "calibrate", str(results / "interior.toml"), "--out", str(out)],
                   capture_output=True, text=True)  # 4 simulations: not converged, exit 4
    ceiling = json.loads((out / "calibration.json").read_text())["max_coordination"]
    over_all = json.loads((results / "calibration" / "calibration.json").read_text())["max_coordination"]
    assert ceiling > over_all + 1.0
    runs = sorted(out.glob("point-*-ucs"))
    assert runs
    for run in runs:
        spec = json.loads((run / "summary.json").read_text())["specimen"]
        assert spec["interior_coordination_number"] <= ceiling + 1e-4
        assert spec["coordination_number"] < spec["interior_coordination_number"]


def test_an_envelope_calibration_run_again_reuses_every_test(results):
    # Every test of the search is read back, the triaxial ones too, so that an
    # interrupted envelope search resumes instead of running them again.
    (results / "envelope-targets.toml").write_text(
        (results / "targets.toml").read_text().replace("max_simulations = 4", "max_simulations = 3")
        + "hoek_brown_m = 20\nconfining = [4e6]\n")
    out = results / "calibration-envelope"
    cmd = [BINARY, "calibrate", str(results / "envelope-targets.toml"), "--out", str(out)]
    first = subprocess.run(cmd, capture_output=True, text=True)
    assert first.returncode == 4, first.stdout + first.stderr  # one point: not converged
    assert "(3 run, 0 reused)" in first.stdout
    # Each simulation says one line (what calibrate reads of it is the point's line), not
    # the run's lab report with its own E and nu over the run's window.
    ran = [l for l in first.stdout.splitlines() if l.startswith("  ran point-01-")]
    assert len(ran) == 3 and any("point-01-ucs: peak deviator" in l for l in ran), first.stdout
    assert "by a gauge on the middle half" not in first.stdout
    assert "at most" in first.stdout.split("best so far:")[1].splitlines()[0]
    # peak, E, nu, initial nu, the gauge's E and initial nu, the initial nu's window, the first
    # crack, the cracks in that window, and E over it (the platens' and the gauge's)
    assert len((out / "point-01-triaxial-4MPa" / "result.txt").read_text().split()) == 12
    # The overrides are the key a rerun finds a finished test by; written as earlier builds
    # wrote them, so that their searches are reused too, not silently run again.
    overrides = (out / "point-01-triaxial-4MPa" / "overrides.txt").read_text().splitlines()
    assert "test.confining_stress=4e+06" in overrides, overrides
    achieved = json.loads((out / "calibration.json").read_text())["achieved"]
    again = subprocess.run(cmd, capture_output=True, text=True)
    assert again.returncode == 4, again.stdout + again.stderr
    assert "(0 run, 3 reused)" in again.stdout
    # No time left can be told from reused simulations (they took none).
    assert "all reused so far" in again.stdout and "at most 0s more" not in again.stdout
    assert json.loads((out / "calibration.json").read_text())["achieved"] == achieved


def test_calibration_history_is_machine_readable(results):
    d = results / "calibration"
    with open(d / "history.csv") as f:
        rows = list(csv.DictReader(f))
    cal = json.loads((d / "calibration.json").read_text())
    # max_simulations = 4: two points of a tension and a compression test each.
    assert len(rows) == cal["points"] == 2 and cal["simulations"] == 4
    assert not cal["converged"]
    assert [int(r["point"]) for r in rows] == [1, 2]
    assert [int(r["simulations"]) for r in rows] == [2, 4]
    assert all(float(r["young_modulus"]) > 0 and float(r["tensile_strength"]) > 0 for r in rows)
    # The result is the best point by the stated norm, whichever came last.
    errors = [float(r["error_in_tolerances"]) for r in rows]
    assert cal["best_point"] == 1 + errors.index(min(errors))
    assert cal["best_error_in_tolerances"] == pytest.approx(min(errors), rel=1e-5)
    assert int(rows[-1]["best_point"]) == cal["best_point"]
    # N never above the specimen's N at the paper's largest interaction range (gamma_int 1.5).
    assert 6.5 < cal["max_coordination"] <= 16
    assert all(float(r["coordination"]) <= cal["max_coordination"] * (1 + 1e-5) for r in rows)
    # The run's E over 10-50 % and nu over 10-25 % of the target sigma_c (45 MPa), or of a
    # point's own sigma_c when that is lower: a weak point reads its windows below its own
    # cracking.
    for k in (1, 2):
        with open(d / f"point-{k:02d}-ucs" / "summary.json") as f:
            res = json.load(f)["results"]
        scale = 45e6 * min(1.0, res["peak_stress"] / 45e6)
        assert res["modulus_fit_range"] == pytest.approx([0.1 * scale, 0.5 * scale], rel=1e-9)
        # nu before the point's first crack when that falls inside its window: from the same
        # start while 2 % of the strength is left before it, else from 2 % while 4 % is.
        crack = res["first_crack_stress"]
        window = [0.1 * scale, 0.25 * scale]
        if crack is not None and crack <= window[1]:
            if crack >= window[0] + 0.02 * scale:
                window = [window[0], crack]
            elif crack >= 0.04 * scale:
                window = [0.02 * scale, crack]
        assert res["initial_poisson_fit_range"] == pytest.approx(window, rel=1e-9)
        if window[1] == crack:
            assert res["cracks_in_initial_poisson_window"] == 0
    # E and nu are the gauge's (the middle half's axial strain, the default strain = "gauge"),
    # both over nu's window (before the first crack), as the best point's summary.json gives
    # them, not the platens' nor E over 10-50 %.
    assert cal["strain"] == "gauge"
    with open(d / f"point-{cal['best_point']:02d}-ucs" / "summary.json") as f:
        best = json.load(f)["results"]
    assert cal["achieved"]["young_modulus"] == pytest.approx(best["initial_gauge_young_modulus"],
                                                             rel=1e-12)
    assert cal["achieved"]["poisson_ratio"] == pytest.approx(best["initial_gauge_poisson_ratio"],
                                                             rel=1e-12)
    assert best["initial_gauge_young_modulus"] != pytest.approx(best["initial_young_modulus"],
                                                                rel=1e-3)
    assert "middle half, 10-25 % of sigma_c, before the first crack" in (d / "report.md").read_text()
    # Each point says where its E and nu were read, in report.md and in history.csv (fractions
    # of the target sigma_c), as its UCS's summary.json gives the window, and its E is that
    # window's.
    assert "[E and nu over 10-" in (d / "report.md").read_text().split("## Search")[1]
    for r in rows:
        with open(d / f"point-{int(r['point']):02d}-ucs" / "summary.json") as f:
            res = json.load(f)["results"]
        assert float(r["young_modulus"]) == pytest.approx(res["initial_gauge_young_modulus"],
                                                          rel=1e-5)
        assert [float(r["poisson_from"]), float(r["poisson_to"])] == pytest.approx(
            [x / 45e6 for x in res["initial_poisson_fit_range"]], rel=1e-5)
        assert r["poisson_before_first_crack"] == ("1" if res["initial_poisson_fit_range"][1] ==
                                                   res["first_crack_stress"] else "0")
    # --check-spheres: the best point's tests again on 400 spheres, beside it in the report.
    assert cal["check_spheres"] == 400
    with open(d / "check-400-ucs" / "summary.json") as f:
        check_ucs = json.load(f)
    assert check_ucs["specimen"]["particles"] == 400
    # Without --check-seeds the check's runs are those of older searches (a rerun reuses them).
    assert "specimen.seed" not in (d / "check-400-ucs" / "overrides.txt").read_text()
    assert cal["check"]["compressive_strength"] == pytest.approx(
        check_ucs["results"]["peak_stress"], rel=1e-12)
    assert cal["check"]["compressive_strength"] != cal["achieved"]["compressive_strength"]
    assert "same parameters, 400 spheres" in (d / "report.md").read_text()
    # 300 spheres: below the resolution the resolution study found converged, said so.
    assert cal["specimen"].startswith("300 spheres in ")
    assert any(w.startswith("calibrated on 300 spheres: below 10000 spheres") for w in cal["warnings"])
    assert "calibrated on 300 spheres" in (d / "report.html").read_text()


def test_the_check_on_several_seeds_reports_each_and_their_mean(tmp_path):
    """--check-seeds: the result's tests again on other packings of the search's size; the
    check is their mean, and the search's own seed gives the search's own numbers."""
    (tmp_path / "tiny.toml").write_text(TINY)
    targets = tmp_path / "targets.toml"
    targets.write_text('[calibrate]\nbase = "tiny.toml"\nyoung_modulus = 40e9\n'
                       "poisson_ratio = 0.15\ntensile_strength = 4.5e6\n"
                       "compressive_strength = 45e6\nmax_simulations = 2\n")
    out = tmp_path / "calibration"
    subprocess.run([BINARY, "calibrate", str(targets), "--out", str(out), "--check-seeds", "1,2"],
                   capture_output=True, text=True)  # one point: not converged, exit 4
    with open(out / "calibration.json") as f:
        cal = json.load(f)
    assert cal["check_spheres"] == 300 and cal["check_seeds"] == [1, 2]
    peaks, strengths = [], []
    for seed in (1, 2):
        ucs, tension = (out / f"check-300-seed-{seed}-{test}" for test in ("ucs", "tension"))
        assert f"seed = {seed}\n" in (ucs / "config.toml").read_text()
        with open(ucs / "summary.json") as f:
            peaks.append(json.load(f)["results"]["peak_stress"])
        with open(tension / "summary.json") as f:
            strengths.append(json.load(f)["results"]["peak_stress"])
    by_seed = cal["check_by_seed"]
    assert [m["compressive_strength"] for m in by_seed] == pytest.approx(peaks, rel=1e-12)
    assert [m["tensile_strength"] for m in by_seed] == pytest.approx(strengths, rel=1e-12)
    # Seed 1 is the search's specimen: the same numbers as the point; seed 2 another packing.
    assert by_seed[0]["compressive_strength"] == cal["achieved"]["compressive_strength"]
    assert by_seed[0]["young_modulus"] == cal["achieved"]["young_modulus"]
    assert by_seed[1]["compressive_strength"] != by_seed[0]["compressive_strength"]
    assert cal["check"]["compressive_strength"] == pytest.approx(np.mean(peaks), rel=1e-12)
    assert cal["check_sd"]["compressive_strength"] == pytest.approx(np.std(peaks, ddof=1),
                                                                    rel=1e-9)
    assert cal["check"]["tensile_strength"] == pytest.approx(np.mean(strengths), rel=1e-12)
    report = (out / "report.md").read_text()
    assert "same parameters, 300 spheres (mean ± s.d. of packing seeds 1, 2)" in report
    assert "(1 point, 2 simulations: 2 run, 0 reused" in report  # the check's are not the search's
    # A seed given twice is named, and the finished search is not lost.
    bad = subprocess.run([BINARY, "calibrate", str(targets), "--out", str(out), "--check-seeds",
                          "1,2,1"], capture_output=True, text=True)
    assert bad.returncode != 0 and "seed 1 is given twice" in bad.stderr
    assert (out / "calibration.json").exists()


def test_a_point_on_several_compression_specimens_takes_their_means(tmp_path):
    """compression_specimens = 2: each point's UCS on the base packing and the next seed's;
    its sigma_c, E and nu are the two runs' means, and both count against the budget."""
    (tmp_path / "tiny.toml").write_text(TINY)
    targets = tmp_path / "targets.toml"
    targets.write_text('[calibrate]\nbase = "tiny.toml"\nyoung_modulus = 40e9\n'
                       "poisson_ratio = 0.15\ntensile_strength = 4.5e6\n"
                       "compressive_strength = 45e6\nmax_simulations = 3\n"
                       "compression_specimens = 2\n")
    out = tmp_path / "calibration"
    subprocess.run([BINARY, "calibrate", str(targets), "--out", str(out), "--check-seeds", "1"],
                   capture_output=True, text=True)  # one point of three tests: not converged, exit 4
    with open(out / "calibration.json") as f:
        cal = json.load(f)
    assert cal["simulations"] == 3 and cal["points"] == 1 and cal["compression_specimens"] == 2
    runs = []
    for name, seed in (("point-01-ucs", 1), ("point-01-ucs-seed-2", 2)):
        assert f"seed = {seed}\n" in (out / name / "config.toml").read_text()
        with open(out / name / "summary.json") as f:
            runs.append(json.load(f)["results"])
    assert runs[0]["peak_stress"] != runs[1]["peak_stress"]
    got = cal["achieved"]
    assert got["compressive_strength"] == pytest.approx(
        np.mean([r["peak_stress"] for r in runs]), rel=1e-12)
    assert got["young_modulus"] == pytest.approx(
        np.mean([r["initial_gauge_young_modulus"] for r in runs]), rel=1e-12)
    assert got["poisson_ratio"] == pytest.approx(
        np.mean([r["initial_gauge_poisson_ratio"] for r in runs]), rel=1e-12)
    assert "means of its 2 UCS specimens (packing seeds 1, 2)" in (out / "report.md").read_text()
    # The check's seeds are its specimens: seed 1 is one UCS, the point's first one.
    assert not list(out.glob("check-*-ucs-seed-*"))
    assert cal["check"]["compressive_strength"] == runs[0]["peak_stress"]
    # Fewer simulations than one point takes is named, before anything runs.
    targets.write_text(targets.read_text().replace("max_simulations = 3", "max_simulations = 2"))
    bad = subprocess.run([BINARY, "calibrate", str(targets), "--out", str(tmp_path / "b")],
                         capture_output=True, text=True)
    assert bad.returncode != 0 and "is below the 3 tests of one point" in bad.stderr


def test_a_studys_poisson_ratio_outside_the_elastic_range_is_flagged_in_its_tables(tmp_path):
    # Coarse UCS specimens read nu inside their cracking (docs/resolution.md: 0.67 at 2 500
    # spheres); the study and size tables say how many of a row's runs are not elastic.
    import sys
    sys.path.insert(0, os.path.join(ROOT, "scripts"))
    import rockdem_report
    head = "spheres,seed,test,width,particles_across,young_modulus,poisson_ratio,peak_stress\n"
    rows = ["2500,1,ucs,0.05,10,5.8e10,0.67,2.5e8", "2500,2,ucs,0.05,10,5.8e10,0.42,2.6e8",
            "2500,3,ucs,0.05,10,5.8e10,0.55,2.4e8", "10000,1,ucs,0.05,17,6.6e10,0.34,1.8e8",
            "10000,2,ucs,0.05,17,6.6e10,0.31,1.7e8"]
    (tmp_path / "resolution.csv").write_text(head + "\n".join(rows) + "\n")
    res = rockdem_report.study_table(str(tmp_path))
    assert "(2 of 3 not elastic: cracking in the fit window)" in res
    assert res.count("not elastic") == 1  # the 10 000-sphere row's nu are elastic
    (tmp_path / "size.csv").write_text(head + "\n".join(r.replace(",0.05,", ",0.025,", 1) if r.startswith("2500")
                                                         else r for r in rows) + "\n")
    size = rockdem_report.size_table(str(tmp_path))
    assert "(2 of 3 not elastic: cracking in the fit window)" in size and size.count("not elastic") == 1


def test_an_envelope_point_that_stopped_before_its_peak_is_called_a_lower_bound(tmp_path):
    # envelope.csv's peak_passed 0: a point that stopped on its strain or step limit while
    # its stress still rose (say at 300 MPa); its sigma1 is no peak. An envelope.csv made
    # before the column existed says nothing.
    import sys
    sys.path.insert(0, os.path.join(ROOT, "scripts"))
    import rockdem_report
    (tmp_path / "fit.json").write_text(json.dumps({"hoek_brown": {}, "mohr_coulomb": {}}))
    head = "confining_stress,peak_axial_stress,peak_strain,young_modulus,poisson_ratio,dir"
    rows = ["0,1.6e8,0.003,6.6e10,0.2,sigma3_0MPa", "5e6,3.0e8,0.004,6.7e10,0.2,sigma3_5MPa",
            "3e8,1.65e9,0.02,7.0e10,0.2,sigma3_300MPa"]
    (tmp_path / "envelope.csv").write_text(head + "\n" + "\n".join(rows) + "\n")
    assert "not a peak" not in rockdem_report.envelope_numbers(str(tmp_path))
    flags = ["1", "1", "0"]
    (tmp_path / "envelope.csv").write_text(
        head + ",peak_passed\n" + "\n".join(r + "," + f for r, f in zip(rows, flags)) + "\n")
    page = rockdem_report.envelope_numbers(str(tmp_path))
    assert page.count("not a peak") == 1
    assert re.search(r"1650\.0 <span class=\"warn\">not a peak", page), page


def test_markdown_tables_become_html_tables():
    import sys
    sys.path.insert(0, os.path.join(ROOT, "scripts"))
    import rockdem_report
    html = rockdem_report.markdown("# T\n\n| a | b |\n|---|---|\n| `x` | **y** |\n\n- one\n- two\n")
    assert "<h2>T</h2>" in html
    assert "<th>a</th><th>b</th>" in html and "<td><code>x</code></td><td><b>y</b></td>" in html
    assert "<li>one</li><li>two</li>" in html


def test_the_local_shear_strain_is_nil_for_a_rigid_motion_exact_for_a_shear_and_finds_a_fault():
    import sys
    sys.path.insert(0, os.path.join(ROOT, "scripts"))
    import rockdem_plot
    rng = np.random.default_rng(1)
    x0 = rng.uniform(0.0, 1.0, (2000, 3))
    reach = 0.15  # some 28 neighbours each
    # A rigid motion: a turn of 0.3 rad about (1, 2, 2) / 3 and a shift.
    a = np.array([1.0, 2.0, 2.0]) / 3.0
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    turn = np.eye(3) + np.sin(0.3) * k + (1 - np.cos(0.3)) * k @ k
    eta = rockdem_plot.local_shear_strain(x0, x0 @ turn.T + [0.1, -0.2, 0.3], reach)
    assert eta is not None  # scipy: installed by scripts/setup.sh
    fit = np.isfinite(eta)  # not a sphere with fewer than four neighbours (a corner or two)
    assert fit.mean() > 0.99 and eta[fit].max() < 1e-12
    # A simple shear gamma: e_xz = gamma / 2, e_zz = gamma^2 / 2, so eta^2 = gamma^2/4 + gamma^4/12.
    gamma = 0.02
    sheared = x0 + np.outer(gamma * x0[:, 2], [1.0, 0.0, 0.0])
    np.testing.assert_allclose(rockdem_plot.local_shear_strain(x0, sheared, reach)[fit],
                               np.sqrt(gamma ** 2 / 4 + gamma ** 4 / 12), rtol=1e-9)
    # A fault: a slip of 0.05 across a band 0.3 thick about z = 0.5, nothing outside it.
    h, slip = 0.3, 0.05
    ramp = np.clip((x0[:, 2] - 0.5) / h + 0.5, 0.0, 1.0)
    eta = rockdem_plot.local_shear_strain(x0, x0 + np.outer(slip * ramp, [1.0, 0.0, 0.0]), reach)
    off = np.abs(x0[:, 2] - 0.5)
    assert eta[fit & (off > h / 2 + reach)].max() < 1e-12
    g = slip / h
    np.testing.assert_allclose(eta[fit & (off < h / 2 - reach)], np.sqrt(g ** 2 / 4 + g ** 4 / 12),
                               rtol=1e-9)


def test_paraview_files_read_back_with_vtks_own_reader(tmp_path):
    import vtk  # python3-vtk9, installed by scripts/setup.sh
    from vtk.util.numpy_support import vtk_to_numpy

    cfg = tmp_path / "tiny.toml"
    cfg.write_text(TINY)
    out = tmp_path / "run"
    rockdem("run", str(cfg), "--out", str(out), "--quiet", "--set", "output.vtk_strain=0.0005",
            "--set", "output.plots=false")
    assert not (out / "deformation.png").exists()
    rockdem("plot", str(out))  # with ParaView frames, the deformation section is drawn
    assert (out / "deformation.png").stat().st_size > 10000
    summary = json.loads((out / "summary.json").read_text())
    packing = np.loadtxt(out / "packing.txt", comments="#")
    frames = {}
    for kind in ("particles", "cracks"):
        coll = ET.parse(out / "vtk" / f"{kind}.pvd").getroot()
        sets = coll.find("Collection").findall("DataSet")
        times = [float(s.get("timestep")) for s in sets]
        assert len(sets) >= 2 and times == sorted(times)
        frames[kind] = [out / "vtk" / s.get("file") for s in sets]

    def read(path):
        r = vtk.vtkXMLUnstructuredGridReader()
        r.SetFileName(str(path))
        r.Update()
        assert r.GetErrorCode() == 0, path
        return r.GetOutput()

    import sys
    sys.path.insert(0, os.path.join(ROOT, "scripts"))
    import rockdem_plot  # its own reader, for the deformation figure without VTK
    for path in frames["particles"]:
        g = read(path)
        assert g.GetNumberOfPoints() == summary["specimen"]["particles"]
        pd = g.GetPointData()
        x = vtk_to_numpy(g.GetPoints().GetData())
        u = vtk_to_numpy(pd.GetArray("displacement"))
        mine = rockdem_plot.read_vtu(path)
        assert np.array_equal(mine["points"], x) and np.array_equal(mine["displacement"], u)
        assert np.array_equal(mine["damage"], vtk_to_numpy(pd.GetArray("damage")))
        # Displacements count from the packing the run started from.
        np.testing.assert_allclose(x - u, packing[:, :3], rtol=0, atol=1e-12)
        np.testing.assert_allclose(vtk_to_numpy(pd.GetArray("radius")), packing[:, 3], rtol=1e-9)
        damage = vtk_to_numpy(pd.GetArray("damage"))
        assert damage.min() >= 0 and damage.max() <= 1
    # The last frame holds every crack of cracks.csv, each a 12-sided disc.
    g = read(frames["cracks"][-1])
    tensile, shear = summary["results"]["tensile_cracks"], summary["results"]["shear_cracks"]
    assert g.GetNumberOfCells() == tensile + shear > 0
    assert all(g.GetCell(k).GetNumberOfPoints() == 12 for k in range(min(50, g.GetNumberOfCells())))
    types = vtk_to_numpy(g.GetCellData().GetArray("type"))
    assert (types == 0).sum() == tensile and (types == 1).sum() == shear


def test_the_calibration_page_names_the_norm_its_best_point_was_chosen_on(tmp_path):
    # nu out of reach: the best point is chosen with nu aimed at the model's limit, so its
    # largest error against the targets (on nu) is not what made it the best; the page says both.
    import sys
    sys.path.insert(0, os.path.join(ROOT, "scripts"))
    import rockdem_report
    cal = {"converged": False, "simulations": 12, "points": 6, "best_point": 4, "config": "x.toml",
           "poisson_limit": 0.18, "best_error": 0.423, "best_error_on": "nu",
           "best_error_in_tolerances": 4.23, "best_aimed_error": 0.102,
           "best_aimed_error_on": "sigma_c", "best_aimed_error_in_tolerances": 2.04}
    (tmp_path / "calibration.json").write_text(json.dumps(cal))
    page = rockdem_report.calibration_numbers(str(tmp_path))
    assert "42.3 % on nu" in page and "aimed at 0.18" in page and "10.2 % on sigma_c, 2.04" in page
    # nu in reach: one norm, one row.
    cal.update(best_aimed_error=0.423, best_aimed_error_on="nu", best_aimed_error_in_tolerances=4.23)
    (tmp_path / "calibration.json").write_text(json.dumps(cal))
    assert "aimed at" not in rockdem_report.calibration_numbers(str(tmp_path))


def test_a_searchs_figure_says_what_each_point_ran():
    """The calibration figure's axis names a point's tests: with several UCS specimens
    (compression_specimens) and an envelope target's triaxial tests, not always 'a tension
    and a compression test'."""
    import sys
    sys.path.insert(0, os.path.join(ROOT, "scripts"))
    import rockdem_plot

    def tests(per_point, specimens=None):
        cal = {} if specimens is None else {"compression_specimens": specimens}
        return rockdem_plot.point_tests({"simulations": np.array([per_point, 2 * per_point])}, cal)

    assert tests(2) == "a tension test and a UCS test"
    assert tests(4, 3) == "a tension test and 3 UCS tests"
    assert tests(4, 1) == "a tension test, a UCS test and 2 triaxial tests"
    assert tests(6, 3) == "a tension test, 3 UCS tests and 2 triaxial tests"
    assert tests(3, 1) == "a tension test, a UCS test and a triaxial test"
