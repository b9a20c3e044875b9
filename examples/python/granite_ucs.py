"""The granite UCS of examples/granite.toml from Python, in ~25 lines.

    PYTHONPATH=build/python python3 examples/python/granite_ucs.py [--count 2000]
"""
import argparse
import os

import rockdem

here = os.path.dirname(os.path.abspath(__file__))
args = argparse.ArgumentParser(description=__doc__).parse_known_args()[1]
count = int(args[args.index("--count") + 1]) if "--count" in args else 10000

result = rockdem.run(os.path.join(here, "..", "granite.toml"), test="ucs",
                     set=[f"specimen.count={count}"], quiet=False)
r = result["summary"]["results"]
print(f"UCS {r['peak_stress'] / 1e6:.1f} MPa at {100 * r['peak_strain']:.3f} % strain, "
      f"E {r['young_modulus'] / 1e9:.1f} GPa, nu {r['poisson_ratio']:.3f} (10-50 % of the peak; "
      f"{r['initial_poisson_ratio']:.3f} below crack initiation)")
print(f"crack initiation {r['crack_initiation_stress'] / 1e6:.1f} MPa, "
      f"crack damage {r['crack_damage_stress'] / 1e6:.1f} MPa, "
      f"{r['tensile_cracks']} tensile and {r['shear_cracks']} shear cracks")
# E and nu again, from the same curve, before its first crack (no simulation).
before = r["window_before_first_crack"]
if before:
    e = rockdem.analyse(result, modulus_fit=before)
    print(f"before the first crack ({100 * before[0]:.0f}-{100 * before[1]:.0f} % of the peak): "
          f"E {e['young_modulus'] / 1e9:.1f} GPa, nu {e['poisson_ratio']:.3f}")
print("series:", ", ".join(result["series"]), "in", result["dir"])
