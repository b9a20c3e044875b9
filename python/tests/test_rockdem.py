"""The Python module: the same engine as the command line, bit for bit, and a
Simulation one can step, read and drive. Run by scripts/test.sh:
    PYTHONPATH=build/python python3 -m pytest python/tests
"""

import os
import re
import signal
import subprocess
import sys
import threading

import numpy as np
import pytest

import rockdem

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BINARY = os.environ.get("ROCKDEM_BINARY", os.path.join(ROOT, "build", "rockdem"))

SMALL = """
[specimen]
count = 300
width = 0.0155
height = 0.031
gamma_int = 1.3
[material]
tensile_strength = 6e6
cohesion_over_tensile = 10
friction_angle_deg = 25
[test]
type = "ucs"
"""


@pytest.fixture
def config(tmp_path):
    path = tmp_path / "small.toml"
    path.write_text(SMALL)
    return str(path)


def test_version_is_the_command_lines():
    """The version and the digest of the sources it was built from (what a run's
    config.toml names on its made-by line)."""
    out = subprocess.run([BINARY, "--version"], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "rockdem " + rockdem.__build__
    assert re.fullmatch(re.escape(rockdem.__version__) + r", sources [0-9a-f]{12}", rockdem.__build__)


def test_run_is_bit_identical_to_the_command_line(config, tmp_path):
    cli_dir, py_dir = tmp_path / "cli", tmp_path / "py"
    subprocess.run([BINARY, "run", config, "--out", str(cli_dir), "--quiet"], check=True,
                   capture_output=True)
    result = rockdem.run(config, out=str(py_dir))
    for name in ("series.csv", "cracks.csv", "packing.txt", "config.toml"):
        assert (py_dir / name).read_bytes() == (cli_dir / name).read_bytes(), name
    # What is returned is summary.json and series.csv, read back.
    r, series = result["summary"]["results"], result["series"]
    assert result["summary"]["test"] == "ucs"
    q = series["axial_stress"] - series["lateral_stress"]
    assert len(q) == result["summary"]["run"]["records"]
    assert abs(q.max() - r["peak_stress"]) <= 1e-8 * r["peak_stress"]
    assert len(result["cracks"]["step"]) == r["tensile_cracks"] + r["shear_cracks"]
    assert set(result["cracks"]["type"]) <= {"tensile", "shear"}


def test_analyse_reads_a_finished_run_as_the_run_did_and_in_another_window(config, tmp_path):
    result = rockdem.run(config, out=str(tmp_path / "ucs"))
    ran = result["summary"]["results"]
    again = rockdem.analyse(result)  # its series.csv (9 digits), its config.toml and test
    assert set(ran) - set(again) == {"tensile_cracks", "shear_cracks"}  # the run's totals
    def same(value, expected, key):
        if isinstance(value, dict):
            assert set(value) == set(expected), key
            for k in value:
                same(value[k], expected[k], key + "." + k)
        elif isinstance(value, float) and expected is not None:
            digits = 1e-5 if key.startswith("max_unbalanced") else 1e-6  # 6 digits in series.csv
            assert value == pytest.approx(expected, rel=digits, abs=1e-12), key
        else:
            assert value == expected, key

    for key, value in again.items():
        same(value, ran[key], key)
    # The window before the first crack: no crack inside it, E and nu those
    # the run gave for it, and only they move.
    before = ran["before_first_crack"]
    assert ran["cracks_in_fit_window"] > 0 and before is not None
    elastic = rockdem.analyse(result, modulus_fit=before["modulus_fit_range"])
    assert elastic["cracks_in_fit_window"] == 0 and elastic["before_first_crack"] is None
    assert elastic["modulus_fit_range"] == pytest.approx(before["modulus_fit_range"])
    for key in ("young_modulus", "poisson_ratio", "gauge_young_modulus", "gauge_poisson_ratio"):
        assert elastic[key] == pytest.approx(before[key], rel=1e-6), key
    assert elastic["poisson_ratio"] < ran["poisson_ratio"]
    for same in ("peak_stress", "crack_initiation_stress", "crack_damage_stress",
                 "initial_poisson_ratio"):
        assert elastic[same] == again[same], same
    # A tension reading has no sigma_ci, sigma_cd.
    assert "crack_initiation_stress" not in rockdem.analyse(result["series"], test="tension")
    os.remove(os.path.join(result["dir"], "series.csv"))
    with pytest.raises(rockdem.Error, match="has no series.csv to analyse"):
        rockdem.analyse(rockdem.read_results(result["dir"]))


def test_analyse_reads_a_record_made_by_hand_exactly_and_names_what_is_wrong():
    e1 = np.linspace(0.0, 2e-3, 201)
    q = np.minimum(50e9 * e1, 80e6)  # E 50 GPa, then a plateau: the peak at 80 MPa
    q[-20:] = 0.5 * 80e6             # and a drop: a peak passed
    record = {"axial_strain": e1, "lateral_strain": -0.2 * e1, "axial_stress": q}
    a = rockdem.analyse(record)
    assert a["young_modulus"] == pytest.approx(50e9, rel=1e-9)
    assert a["poisson_ratio"] == pytest.approx(0.2, rel=1e-9)
    assert a["peak_stress"] == pytest.approx(80e6) and a["peak_passed"]
    assert a["crack_initiation_stress"] is None  # an elastic record has none
    assert a["first_crack_stress"] is None and a["before_first_crack"] is None
    # Columns that are strided views of one array, and lists, read the same.
    grid = np.column_stack([e1, -0.2 * e1, q])
    assert rockdem.analyse({"axial_strain": grid[:, 0], "lateral_strain": grid[:, 1],
                            "axial_stress": list(grid[:, 2])}) == a
    # Too few records in the window: E and nu are not measured (None, not 0).
    few = rockdem.analyse({"axial_strain": [0, 1e-3, 2e-3, 3e-3], "lateral_strain": [0, 0, 0, 0],
                           "axial_stress": [0, 5e7, 1e8, 9e7]})
    assert few["modulus_fit_points"] == 1 and few["young_modulus"] is None
    assert few["poisson_ratio_is_elastic"] is None and few["crack_initiation_stress"] is None
    for bad, words in [
        ({"axial_strain": e1, "lateral_strain": e1}, "no 'axial_stress' column"),
        (dict(record, axial_stress=q[:-1]), "has 201 values where axial_stress has 200"),
        (dict(record, axial_stres=q), "no column 'axial_stres'"),
        (dict(record, tensile_cracks=np.full(201, 0.5)), "is not a count of cracks"),
    ]:
        with pytest.raises(rockdem.Error, match=words):
            rockdem.analyse(bad)
    with pytest.raises(rockdem.Error, match=r"0 < from < to <= 1"):
        rockdem.analyse(record, modulus_fit=(0.5, 0.2))
    with pytest.raises(TypeError, match="modulus_fit= takes"):
        rockdem.analyse(record, modulus_fit=0.3)
    with pytest.raises(rockdem.Error, match="none of tension, ucs, triaxial"):
        rockdem.analyse(record, test="shear")
    with pytest.raises(TypeError, match="a dict of columns"):
        rockdem.analyse([1, 2, 3])


def test_errors_are_python_exceptions_with_the_command_lines_message(tmp_path, capfd):
    bad = tmp_path / "bad.toml"
    bad.write_text("[material]\nyoung_eq = -1\n")
    with pytest.raises(rockdem.Error) as e:
        rockdem.Simulation(rockdem.Specimen.read(_tiny_packing(tmp_path)), str(bad))
    assert "young_eq" in str(e.value) and str(bad) in str(e.value)
    with pytest.raises(rockdem.Error):
        rockdem.run(str(bad), out=str(tmp_path / "out"))
    assert "young_eq" in capfd.readouterr().err  # the command line's message, on stderr


def test_a_simulation_warns_as_the_command_line_of_a_value_in_another_unit(config):
    spec = rockdem.Specimen.from_config(config)
    assert not any("Pa is below" in w for w in rockdem.Simulation(spec, config).warnings)
    slip = rockdem.Simulation(spec, config, ["material.tensile_strength=6"])  # MPa, meant
    assert any(w.startswith("material.tensile_strength = 6 Pa is below") for w in slip.warnings), \
        slip.warnings


def _tiny_packing(tmp_path):
    path = tmp_path / "grid.txt"
    lines = []
    for i in range(3):
        for j in range(3):
            for k in range(6):
                lines.append(f"{2e-3 * i} {2e-3 * j} {2e-3 * k} 1e-3")
    path.write_text("\n".join(lines) + "\n")
    return str(path)


def test_stepping_from_python_equals_the_run_loop(config):
    """A UCS stepped by hand from Python reaches the same state, bit for bit,
    as the same steps in one call."""
    spec = rockdem.Specimen.from_config(config)
    a = rockdem.Simulation(spec, config)
    b = rockdem.Simulation(spec, config)
    a.start_test()
    b.start_test()
    a.step(600)
    seen = []
    b.step(600, every=50, callback=lambda: seen.append(b.step_count))
    assert seen == list(range(50, 601, 50))
    assert np.array_equal(a.positions, b.positions)
    assert np.array_equal(a.forces, b.forces)
    assert a.axial_stress == b.axial_stress and a.axial_stress > 0


def test_arrays_are_read_only_views_of_the_live_model(config):
    spec = rockdem.Specimen.from_config(config)
    sim = rockdem.Simulation(spec, config)
    pos = sim.positions
    assert pos.shape == (len(spec), 3) and not pos.flags.writeable
    assert np.array_equal(sim.radii, spec.radii)
    sim.set_velocity([0], [0.0, 0.0, 1.0])
    z0 = pos[0, 2]
    sim.step(10)
    assert pos[0, 2] > z0  # the view follows the model without a copy
    assert abs(pos[0, 2] - z0 - 10 * sim.time_step * 1.0) < 1e-12
    with pytest.raises(ValueError):
        pos[0, 0] = 1.0
    bonds = sim.bonds()
    assert len(bonds["i"]) == sim.bond_count and np.all(bonds["kind"] == 1)
    assert np.all(bonds["i"] < bonds["j"])


def test_walls_can_be_driven_and_fixed_particles_stay(config):
    spec = rockdem.Specimen.from_config(config)
    sim = rockdem.Simulation(spec, config)
    sim.start_test("ucs")
    walls = sim.walls
    assert len(walls) == 2 and walls[0].axis == 2
    v = walls[1].velocity
    assert v < 0  # the top platen comes down
    sim.fix([5, 6])
    x5 = np.array(sim.positions[5])
    sim.step(300)
    assert np.array_equal(sim.positions[5], x5)
    loaded = sim.axial_stress
    walls[0].velocity, walls[1].velocity = -walls[0].velocity, -walls[1].velocity  # unload
    sim.step(300)
    assert sim.axial_stress < loaded


def test_ctrl_c_raises_keyboardinterrupt_between_steps_with_the_model_intact(config):
    spec = rockdem.Specimen.from_config(config)
    sim = rockdem.Simulation(spec, config)
    sim.start_test()
    # Python's own Ctrl-C handler, whatever the launcher did (a background job
    # of a shell without job control starts with SIGINT ignored, and Python
    # then installs none).
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            sim.step(10_000_000)
    finally:
        timer.cancel()
        signal.signal(signal.SIGINT, previous)
    done = sim.step_count
    assert 0 < done < 10_000_000
    sim.step(10)  # still usable
    assert sim.step_count == done + 10
    assert np.all(np.isfinite(sim.positions))


def test_the_crack_log_of_a_stepped_simulation(config):
    spec = rockdem.Specimen.from_config(config)
    sim = rockdem.Simulation(spec, config)
    sim.start_test()
    while sim.tensile_cracks + sim.shear_cracks < 20:
        sim.step(500)
    c = sim.cracks()
    n = sim.tensile_cracks + sim.shear_cracks
    assert len(c["step"]) == n and c["position"].shape == (n, 3)
    assert np.all(np.diff(c["step"].astype(np.int64)) >= 0)  # in the order they broke
    assert np.allclose(np.linalg.norm(c["normal"], axis=1), 1.0)
    assert np.count_nonzero(c["type"] == 0) == sim.tensile_cracks
    bonds = sim.bonds()
    assert np.count_nonzero(bonds["kind"] == 1) == sim.bond_count - n


def test_bad_arguments_are_refused_by_name(config):
    sim = rockdem.Simulation(rockdem.Specimen.from_config(config), config)
    with pytest.raises(rockdem.Error, match="particle 100000 does not exist"):
        sim.fix([100000])
    with pytest.raises(rockdem.Error, match="no test set up"):
        sim.axial_stress
    with pytest.raises(rockdem.Error, match="unknown test 'shear'"):
        sim.start_test("shear")


def test_values_that_would_blow_the_model_up_are_refused_where_they_come_in(config):
    """A NaN velocity or wall position was taken and surfaced steps later as
    "the simulation blew up ... a smaller engine.time_step may help"; now each
    is refused when set, and the model steps on unharmed."""
    sim = rockdem.Simulation(rockdem.Specimen.from_config(config), config)
    sim.start_test()
    sim.step(10)
    before = sim.positions.copy()
    wall = sim.walls[0]
    with pytest.raises(rockdem.Error, match="finite components"):
        sim.set_velocity([1, 2], [float("nan"), 0.0, 0.0])
    with pytest.raises(rockdem.Error, match="position must be finite"):
        wall.position = float("nan")
    with pytest.raises(rockdem.Error, match="velocity must be finite"):
        wall.velocity = float("inf")
    with pytest.raises(rockdem.Error, match="friction must be 0 or more"):
        wall.friction = -0.5
    with pytest.raises(rockdem.Error, match="callback needs every > 0"):
        sim.step(10, callback=lambda: None)
    assert np.array_equal(sim.positions, before)  # nothing was stepped or moved
    sim.step(10)
    assert np.isfinite(sim.positions).all() and sim.axial_stress > 0
    wall.friction = 0.0  # a frictionless wall is fine
    assert wall.friction == 0.0


def test_stepping_adapts_the_thread_count_as_a_run_does_and_gives_it_back(config):
    """Simulation.step() has the command line's thread governor
    (engine.adapt_threads): one governor across the calls, so that even one
    step a call times one thread against two and steps on it for a while,
    with the results of adapt_threads = false bit for bit. Between calls the
    process has the count it asked for, which rockdem.run() would take up.
    (Stepped from Python, two threads collapsed on a busy machine.)"""
    start = rockdem.threads()
    rockdem.set_threads(2)
    try:
        spec = rockdem.Specimen.from_config(config)
        a = rockdem.Simulation(spec, config)
        b = rockdem.Simulation(spec, config, ["engine.adapt_threads=false"])
        a.start_test()
        b.start_test()
        steps = 6000
        for _ in range(steps):
            a.step(1)
            assert rockdem.threads() == 2
        b.step(steps)
        assert a.steps_with_fewer_threads > 0  # the first round's look at one thread
        assert b.steps_with_fewer_threads == 0
        assert np.array_equal(a.positions, b.positions)
        assert np.array_equal(a.forces, b.forces)
    finally:
        rockdem.set_threads(start)


def test_set_threads_holds_in_every_python_thread(config):
    """OpenMP's thread count is per thread: set_threads(1) left a thread
    Python starts on the process's default (2 on this machine), and a
    simulation made and stepped there ran on that. Now every call takes up
    the count set_threads() gave last, on whatever thread it comes."""
    start = rockdem.threads()
    seen = []

    def step_here():
        seen.append(rockdem.threads())
        sim = rockdem.Simulation(rockdem.Specimen.from_config(config), config)
        sim.start_test()
        sim.step(10, every=5, callback=lambda: seen.append(rockdem.threads()))

    try:
        for count in (1, 7):
            rockdem.set_threads(count)
            seen.clear()
            worker = threading.Thread(target=step_here)
            worker.start()
            worker.join()
            assert seen == [count] * 3
            assert rockdem.threads() == count
    finally:
        rockdem.set_threads(start)


def test_the_thread_count_is_checked_and_zero_restores_the_default():
    """set_threads(0) is the command line's --threads 0: OMP_NUM_THREADS, or
    the cores this process may run on. (-3 was taken and did nothing.)"""
    omp = os.environ.get("OMP_NUM_THREADS", "").split(",")[0]
    default = int(omp) if omp.isdigit() else len(os.sched_getaffinity(0))
    start = rockdem.threads()
    for bad in (-3, 1025):
        with pytest.raises(rockdem.Error, match=r"threads must be in \[0, 1024\]"):
            rockdem.set_threads(bad)
    assert rockdem.threads() == start
    rockdem.set_threads(1)
    assert rockdem.threads() == 1
    rockdem.set_threads(0)
    assert rockdem.threads() == default
    rockdem.set_threads(start)


def test_overrides_and_stresses_of_the_wrong_kind_are_refused_before_anything_runs(config,
                                                                                    tmp_path):
    """set= is a list of 'section.key=value' strings. A single string would
    have been passed letter by letter and a dict by its keys alone (--set
    specimen.count, without its value); both are refused by name, as are
    confining stresses that are not numbers, and no directory is made."""
    out = tmp_path / "never"
    with pytest.raises(TypeError, match="got the dict"):
        rockdem.run(config, out=str(out), set={"specimen.count": 300})
    with pytest.raises(TypeError, match="list of strings"):
        rockdem.run(config, out=str(out), set="specimen.count=300")
    with pytest.raises(TypeError, match="list of strings"):
        rockdem.run(config, out=str(out), set=[("specimen.count", 300)])
    with pytest.raises(TypeError, match="confining= takes"):
        rockdem.envelope(config, "0,5", out=str(out))
    with pytest.raises(TypeError, match="confining= takes"):
        rockdem.envelope(config, [0, True], out=str(out))
    with pytest.raises(TypeError, match="seeds= takes"):
        rockdem.envelope(config, [0, 5], out=str(out), seeds="1,2")
    with pytest.raises(TypeError, match="seeds= takes"):
        rockdem.envelope(config, [0, 5], out=str(out), seeds=[1, -2])
    with pytest.raises(TypeError, match="seeds= takes"):
        rockdem.envelope(config, [0, 5], out=str(out), seeds=[])
    with pytest.raises(TypeError, match="extra= takes"):
        rockdem.calibrate(config, out=str(out), extra="--check-spheres 10000")
    # resume= continues a run on its own config: a config beside it is refused, and set=
    # is checked there too (it used to be dropped without a word).
    with pytest.raises(rockdem.Error, match="give no config"):
        rockdem.run(config, resume=str(out))
    with pytest.raises(TypeError, match="got the dict"):
        rockdem.run(resume=str(out), set={"material.tensile_strength": 7e6})
    assert not out.exists()
    # What is accepted: a tuple of strings, settings(), and one number or a
    # NumPy array of them as the confining stresses, written in full.
    assert rockdem._overrides(("a.b=1",)) == ["a.b=1"]
    assert rockdem._overrides(rockdem.settings(test={"type": "ucs"})) == ['test.type="ucs"']
    assert rockdem._seeds(3) == [3] and rockdem._seeds(np.array([1, 2])) == [1, 2]
    assert rockdem._stresses(5) == [5.0]
    assert rockdem._stresses(np.array([0, 2.5])) == [0.0, 2.5]
    assert repr(rockdem._stresses([12.3456789])[0]) == "12.3456789"


def test_the_affine_elasticity_of_a_simulation_is_the_one_a_run_reports(tmp_path):
    # docs/elasticity.md: nu of the interior's bonds under a uniform strain,
    # the same from Python as in the run's summary.json, and near the
    # isotropic formula of its beta; a specimen without an interior has none.
    cfg = tmp_path / "elastic.toml"
    cfg.write_text("""
[specimen]
count = 2000
width = 0.0292
height = 0.0585
gamma_int = 1.45
[material]
kn_over_ks = 5.0
tensile_strength = 1e12
cohesion = 1e13
[test]
type = "ucs"
max_strain = 2e-5
""")
    sim = rockdem.Simulation(rockdem.Specimen.from_config(str(cfg)), str(cfg))
    e = sim.affine_elasticity()
    assert e is not None and e["bonds"] > 1000
    run = rockdem.run(str(cfg), out=str(tmp_path / "run"))
    assert e["poisson_ratio"] == run["summary"]["specimen"]["affine_poisson_ratio"]
    assert e["young_modulus"] == run["summary"]["specimen"]["affine_young_modulus"]
    x = e["beta"] / 5.0
    assert abs(e["poisson_ratio"] - (1 - x) / (4 + x)) < 0.003
    assert 0.18 < e["poisson_ratio"] < 0.22  # 0.198 at kn/ks 5 (docs/elasticity.md)
    small = tmp_path / "small.toml"
    small.write_text(SMALL)
    tiny = rockdem.Simulation(rockdem.Specimen.from_config(str(small)), str(small))
    assert tiny.affine_elasticity() is None


def test_under_ulimit_v_the_threads_share_one_heap(config, tmp_path):
    # glibc gives each thread a heap of its own, 64 MB of address space
    # reserved: a 2-thread run grew the process's address space by 143 MB
    # (its 8 MB resident), which ulimit -v counts.
    script = f"""
import sys
import rockdem
def peak():
    for line in open("/proc/self/status"):
        if line.startswith("VmPeak"):
            return 1024 * int(line.split()[1])
before = peak()
rockdem.set_threads(2)
rockdem.run({config!r}, out={str(tmp_path / "run")!r}, quiet=True, set=["test.type=tension"])
print(peak() - before)
"""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    out = subprocess.run(["bash", "-c", 'ulimit -v 1000000 && exec "$0" -c "$1"', sys.executable,
                          script], capture_output=True, text=True, env=env)
    assert out.returncode == 0, out.stderr
    grown = int(out.stdout.split()[-1])
    assert 0 < grown < 64e6, f"the address space grew by {grown / 1e6:.0f} MB: a second heap"


def test_an_envelope_on_several_specimens_gives_each_ones_peaks_and_their_spread(config, tmp_path):
    """seeds= is --seeds: every confinement on the specimen of each packing
    seed, the seed in envelope.csv, and fit.json's spread between them."""
    e = rockdem.envelope(config, [0, 5], out=str(tmp_path / "env"), seeds=(1, 2),
                         set=["output.plots=false"])
    assert list(e["points"]["seed"]) == [1, 1, 2, 2]
    assert list(e["points"]["dir"]) == ["sigma3_0MPa", "sigma3_5MPa", "sigma3_0MPa_seed2",
                                         "sigma3_5MPa_seed2"]
    spread = e["fit"]["specimens"]
    assert spread["count"] == 2 and [s["seed"] for s in spread["each"]] == [1, 2]
    ucs = e["points"]["peak_axial_stress"][[0, 2]]
    assert spread["peaks"][0]["sigma1"]["mean"] == pytest.approx(ucs.mean(), rel=1e-8)  # csv: 9 digits
    assert spread["peaks"][0]["sigma1"]["sd"] == pytest.approx(ucs.std(ddof=1), rel=1e-5)
    # report.html says it, and the figure draws every peak and their mean +- s.d.
    report = (tmp_path / "env" / "report.html").read_text()
    assert "Hoek-Brown of each of the 2 specimens alone" in report, report
    assert "packing seed" in report
    assert rockdem.cli(["plot", str(tmp_path / "env")]) == 0
    assert (tmp_path / "env" / "envelope.png").stat().st_size > 5000
