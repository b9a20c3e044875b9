#!/usr/bin/env bash
# Sets up (packages, Release build) and runs the default job: the Lac du
# Bonnet granite model (10 000 spheres, examples/granite.toml), direct
# tension then uniaxial compression, with E, nu, sigma_t, sigma_c and
# sigma_c/sigma_t printed at the end. Results in runs/granite-<date>/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
./build/rockdem run examples/granite.toml --tests tension,ucs \
  --out "runs/granite-$(date +%Y%m%d-%H%M%S)" --plot "$@"
