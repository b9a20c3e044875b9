"""Steps per second of the granite UCS (examples/granite.toml, its cached
10 000-sphere specimen) stepped from Python, and the steps the thread
governor took with fewer threads than asked for (bench/RESULTS.md, "The
thread governor"). With SIMS > 1, that many simulations of the specimen are
stepped at once, each in a Python thread of its own (each with its own
governor), and each one's rate is printed:

    PYTHONPATH=build/python python3 bench/python_step_rate.py THREADS STEPS [SIMS]
"""
import os
import sys
import threading
import time

import rockdem

config = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "examples", "granite.toml")
threads, steps = int(sys.argv[1]), int(sys.argv[2])
count = int(sys.argv[3]) if len(sys.argv) > 3 else 1
rockdem.set_threads(threads)
specimen = rockdem.Specimen.from_config(config)
sims = [rockdem.Simulation(specimen, config) for _ in range(count)]
for sim in sims:
    sim.start_test("ucs")
rates = [0.0] * count


def step(k):
    start = time.perf_counter()
    sims[k].step(steps, every=500, callback=lambda: None)
    rates[k] = steps / (time.perf_counter() - start)


workers = [threading.Thread(target=step, args=(k,)) for k in range(count)]
for w in workers:
    w.start()
for w in workers:
    w.join()
for rate, sim in zip(rates, sims):
    print(f"{rate:.0f} steps/s, {getattr(sim, 'steps_with_fewer_threads', 'n/a')} with fewer threads")
