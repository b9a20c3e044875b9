#!/usr/bin/env bash
# Regenerates the README's figures (docs/figures/*.png) from real runs: the
# granite runs of `rockdem validate` (10 000 spheres; several hours the
# first time, then it reuses the finished runs in runs/validation/):
#   - the granite's uniaxial compression test (Table 3; stress-strain with
#     lateral and volumetric strain, crack history with sigma_ci / sigma_cd,
#     crack map);
#   - the granite envelope with its fits and the laboratory Hoek-Brown.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
./build/rockdem validate
mkdir -p docs/figures
./build/rockdem plot runs/validation/granite-ucs
./build/rockdem plot runs/validation/granite-envelope
for f in stress_strain cracks crack_map; do
  cp "runs/validation/granite-ucs/$f.png" "docs/figures/granite-ucs-$f.png"
done
cp runs/validation/granite-envelope/envelope.png docs/figures/granite-envelope.png
ls -l docs/figures
