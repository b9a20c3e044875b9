"""The granite UCS of examples/granite.toml from Python, in ~30 lines.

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
# The same curve read again near the tangent at 50 % (no simulation), and
# E and nu before its first crack (when that came inside 10-50 %).
t = rockdem.analyse(result, modulus_fit=(0.4, 0.6))
print(f"E {t['young_modulus'] / 1e9:.1f} GPa over 40-60 % of the peak", end="")
if r["before_first_crack"]:
    b = r["before_first_crack"]
    print(f"; before the first crack E {b['young_modulus'] / 1e9:.1f} GPa, nu {b['poisson_ratio']:.3f}",
          end="")
print()
print("series:", ", ".join(result["series"]), "in", result["dir"])
