#!/usr/bin/env python3
"""The side-by-side table of scripts/yade_parity.sh from its results.jsonl."""
import json
import sys

rows = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
print("| run | spheres | bonds rockdem / YADE (N) | peak rockdem / YADE [MPa] | difference "
      "| strain at peak rockdem / YADE [%] | curve to 90 % of the peak | ms/step rockdem / YADE "
      "| parity |")
print("|---|---|---|---|---|---|---|---|---|")
for r in rows:
    print(f"| {r['label']} | {r['particles']} | {r['bonds_rockdem']} / {r['bonds_yade']} "
          f"({r['N_rockdem']:.2f}) | {r['peak_rockdem'] / 1e6:.2f} / {r['peak_yade'] / 1e6:.2f} "
          f"| {100 * r['peak_difference']:+.1f} % "
          f"| {100 * r['peak_strain_rockdem']:.4f} / {100 * r['peak_strain_yade']:.4f} "
          f"| {100 * r['curve_difference']:.1f} % of the peak "
          f"| {r['ms_per_step_rockdem']:.2f} ({r['threads_rockdem']} thr) / "
          f"{r['ms_per_step_yade']:.1f} (1 thr) | {'yes' if r['pass'] else 'NO'} |")
print()
print("Parity: the same bonds, the peak within 7 % and the curve within 3 % of the peak up to "
      "90 % of YADE's peak (issue 15; the tension rows also within 3 % at the peak).")
