#!/usr/bin/env bash
# Sets up (packages, Release build) and runs the default job: the Lac du
# Bonnet granite model (10 000 spheres, examples/granite.toml), direct
# tension then uniaxial compression, with E, nu, sigma_t, sigma_c and
# sigma_c/sigma_t printed at the end. Results in runs/granite-<date>/ (or
# the --out DIR given; other arguments go to rockdem run too).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
# A new dated directory, unless the arguments name one (--out DIR).
out=(--out "runs/granite-$(date +%Y%m%d-%H%M%S)")
for arg in "$@"; do
  if [ "$arg" = "--out" ] || [[ "$arg" == --out=* ]]; then out=(); fi
done
./build/rockdem run examples/granite.toml --tests tension,ucs "${out[@]}" --plot "$@"
