"""A small parameter study over the interaction range gamma_int (the paper's
Table 2, examples/table2-gamma1.25.toml's parameters): tension and UCS on one
specimen at each gamma, sigma_c/sigma_t against the coordination number N,
as a matplotlib figure.

    PYTHONPATH=build/python python3 examples/python/gamma_study.py [--count 2000]
Writes gamma_study.png beside where it is run.
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import rockdem  # noqa: E402

here = os.path.dirname(os.path.abspath(__file__))
count = int(sys.argv[sys.argv.index("--count") + 1]) if "--count" in sys.argv else 2000
config = os.path.join(here, "..", "table2-gamma1.25.toml")

rows = []
for gamma in (1.0, 1.2, 1.4, 1.5):
    common = [f"specimen.count={count}", f"specimen.gamma_int={gamma}"]
    t = rockdem.run(config, test="tension", set=common)["summary"]
    c = rockdem.run(config, test="ucs", set=common)["summary"]
    st, sc = t["results"]["peak_stress"], c["results"]["peak_stress"]
    n = c["specimen"]["coordination_number"]
    rows.append((gamma, n, st, sc))
    print(f"gamma {gamma:.2f}  N {n:5.2f}  sigma_t {st / 1e6:6.2f} MPa  "
          f"sigma_c {sc / 1e6:7.1f} MPa  ratio {sc / st:5.1f}")

fig, ax = plt.subplots(figsize=(5.5, 4))
ax.plot([r[1] for r in rows], [r[3] / r[2] for r in rows], "o-")
for g, n, st, sc in rows:
    ax.annotate(f"γ {g:g}", (n, sc / st), textcoords="offset points", xytext=(5, -10))
ax.set_xlabel("coordination number N")
ax.set_ylabel("σc / σt")
ax.set_title(f"Table 2 parameters, {count} spheres")
fig.tight_layout()
fig.savefig("gamma_study.png", dpi=120)
print("figure gamma_study.png")
