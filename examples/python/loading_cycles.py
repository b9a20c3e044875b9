"""Loading-unloading-reloading uniaxial cycles (not possible from the command
line): the platens of a UCS are reversed by hand every 50 MPa up to the
peak, and at 80 and 60 % of it on the softening branch; the unloading
modulus falls as the bonds break (damage).

    PYTHONPATH=build/python python3 examples/python/loading_cycles.py [--count 1000]
Writes loading_cycles.png where it is run; about 5 minutes with 1000 spheres.
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import rockdem  # noqa: E402

here = os.path.dirname(os.path.abspath(__file__))
count = int(sys.argv[sys.argv.index("--count") + 1]) if "--count" in sys.argv else 1000
config = os.path.join(here, "..", "granite.toml")
overrides = [f"specimen.count={count}"]

sim = rockdem.Simulation(rockdem.Specimen.from_config(config, overrides), config, overrides)
sim.start_test("ucs")
bottom, top = sim.walls
speed = top.velocity  # < 0: coming down
strain, stress = [], []


def record():
    strain.append(sim.axial_strain)
    stress.append(sim.axial_stress)


def move(direction, stop):
    """Platens at the test's speed, loading (+1) or unloading (-1), until
    stop(stress, highest stress of this branch) holds or the axial strain
    reaches 1.5 %; returns the branch's highest stress."""
    bottom.velocity, top.velocity = -direction * speed, direction * speed
    highest = -np.inf
    while True:
        sim.step(100)
        record()
        highest = max(highest, sim.axial_stress)
        if stop(sim.axial_stress, highest) or sim.axial_strain >= 0.015:
            print(f"{'loading' if direction > 0 else 'unloading'} to {sim.axial_stress / 1e6:6.1f}"
                  f" MPa (branch top {highest / 1e6:6.1f} MPa), strain "
                  f"{100 * sim.axial_strain:.4f} %, {sim.tensile_cracks + sim.shear_cracks} "
                  "cracks", flush=True)
            return highest


# Before the peak: unload at every 50 MPa. The peak shows as the stress
# falling 10 % below the branch's highest; past it, unload at 80 % and 60 %
# of the peak, each time back down to 5 MPa.
peak, level = None, 50e6
while peak is None and sim.axial_strain < 0.015:
    top_of_branch = move(+1, lambda s, hi: s >= level or s < 0.9 * hi)
    if sim.axial_stress < 0.9 * top_of_branch:
        peak = top_of_branch
    move(-1, lambda s, hi: s <= 5e6)
    level += 50e6
for fraction in (0.80, 0.60):
    if sim.axial_strain >= 0.015 or sim.axial_stress < 0.1 * peak:
        break  # the specimen has given way
    # Reload onto the softening branch, then down it to the fraction.
    move(+1, lambda s, hi: hi > 0.5 * peak and s < fraction * peak and s < 0.95 * hi)
    move(-1, lambda s, hi: s <= 5e6)

strain, stress = np.array(strain), np.array(stress)
# Unloading moduli: the secant of each unloading branch's upper half.
moduli = []
down = np.flatnonzero(np.diff(strain) < 0) + 1
for branch in np.split(down, np.flatnonzero(np.diff(down) > 1) + 1):
    e, s = strain[branch], stress[branch]
    # A branch on which the specimen gave way (stress lost at a fixed
    # strain) is a collapse, not an elastic unloading.
    if len(branch) > 5 and e.max() - e.min() > 2e-4:
        upper = s >= 0.5 * s.max()
        moduli.append((s.max(), np.polyfit(e[upper], s[upper], 1)[0]))

fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
a.plot(100 * strain, stress / 1e6)
a.set_xlabel("axial strain [%]")
a.set_ylabel("axial stress [MPa]")
a.set_title(f"granite, {count} spheres: loading-unloading cycles")
if moduli:
    lv, em = zip(*moduli)
    b.plot(np.array(lv) / 1e6, np.array(em) / 1e9, "o-")
b.set_xlabel("stress at the start of unloading [MPa]")
b.set_ylabel("unloading modulus [GPa]")
b.set_title(f"damage: {sim.tensile_cracks} tensile, {sim.shear_cracks} shear cracks")
fig.tight_layout()
fig.savefig("loading_cycles.png", dpi=120)
for lv, em in moduli:
    print(f"unloading from {lv / 1e6:6.1f} MPa: modulus {em / 1e9:.2f} GPa")
print(f"peak {stress.max() / 1e6:.1f} MPa; figure loading_cycles.png")
