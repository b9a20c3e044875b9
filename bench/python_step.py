"""Per-step cost of stepping from Python against the command line, on the
same 10 000-sphere granite UCS, alternating in one run (bench/RESULTS.md):

    PYTHONPATH=build/python /usr/bin/python3 bench/python_step.py [--pairs 5] [--steps 1500]

Command line: `rockdem run examples/granite.toml --set test.max_steps=STEPS`,
its run.wall_seconds / run.steps from summary.json (the lab loop: steps,
control, records). Python: Simulation(...).start_test(), then the wall time
of sim.step(STEPS). One thread each. Prints each pair's ratio and the median.
"""
import json
import os
import subprocess
import sys
import tempfile
import time

import rockdem

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BINARY = os.path.join(ROOT, "build", "rockdem")
CONFIG = os.path.join(ROOT, "examples", "granite.toml")


def arg(name, default):
    return int(sys.argv[sys.argv.index(name) + 1]) if name in sys.argv else default


pairs, steps = arg("--pairs", 5), arg("--steps", 1500)
rockdem.set_threads(1)
spec = rockdem.Specimen.from_config(CONFIG)
ratios = []
for k in range(pairs):
    with tempfile.TemporaryDirectory() as out:
        subprocess.run([BINARY, "run", CONFIG, "--out", out, "--force", "--quiet", "--threads",
                        "1", "--set", f"test.max_steps={steps}"], check=True,
                       stdout=subprocess.DEVNULL)
        with open(os.path.join(out, "summary.json")) as f:
            r = json.load(f)["run"]
        cli = r["wall_seconds"] / r["steps"]
    sim = rockdem.Simulation(spec, CONFIG)
    sim.start_test()
    t0 = time.perf_counter()
    sim.step(steps)
    py = (time.perf_counter() - t0) / steps
    ratios.append(py / cli)
    print(f"pair {k + 1}: command line {1e3 * cli:.3f} ms/step, Python {1e3 * py:.3f} ms/step, "
          f"ratio {py / cli:.3f}", flush=True)
ratios.sort()
print(f"median ratio Python / command line: {ratios[len(ratios) // 2]:.3f} "
      f"(range {ratios[0]:.3f}-{ratios[-1]:.3f}, {pairs} pairs, {steps} steps, 1 thread)")
