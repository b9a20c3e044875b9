"""Steps per second of the granite UCS (examples/granite.toml, its cached
10 000-sphere specimen) stepped from Python, and the steps the thread
governor took with fewer threads than asked for (bench/RESULTS.md, "The
thread governor"):

    PYTHONPATH=build/python python3 bench/python_step_rate.py THREADS STEPS
"""
import os
import sys
import time

import rockdem

config = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "examples", "granite.toml")
threads, steps = int(sys.argv[1]), int(sys.argv[2])
rockdem.set_threads(threads)
sim = rockdem.Simulation(rockdem.Specimen.from_config(config), config)
sim.start_test("ucs")
start = time.perf_counter()
sim.step(steps, every=500, callback=lambda: None)
rate = steps / (time.perf_counter() - start)
print(f"{rate:.0f} steps/s, {getattr(sim, 'steps_with_fewer_threads', 'n/a')} with fewer threads")
