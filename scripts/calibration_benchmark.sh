#!/usr/bin/env bash
# The calibration benchmark (issue 17): `rockdem calibrate` on each rock of
# examples/rocks/ at 4 000 spheres, within 25 simulations, and the best
# parameters found rerun on the default 10 000-sphere specimen of the same
# size (--check-spheres); the table goes to docs/calibration_benchmark.md.
#   bash scripts/calibration_benchmark.sh [OUT] [ROCK ...]
# OUT defaults to runs/calibration-benchmark; rerunning resumes (finished
# simulations are reused). Two rocks run at a time, one thread each (about
# 11 to 25 minutes in all on two cores; each search's test time is in the table).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-runs/calibration-benchmark}
shift || true
rocks=("$@")
[ ${#rocks[@]} -gt 0 ] || rocks=(sandstone limestone marble granite basalt)
bin=${ROCKDEM:-build/rockdem}
[ -x "$bin" ] || { echo "no $bin: build first (README)" >&2; exit 1; }
mkdir -p "$out"

calibrate_one() {
  local rock=$1
  local start end
  start=$(date +%s)
  # Exit 4 (not converged) is a result, not a failure of the benchmark.
  "$bin" calibrate "examples/rocks/$rock.toml" --out "$out/$rock" --threads 1 \
    --set specimen.count=4000 --check-spheres 10000 >"$out/$rock.log" 2>&1 || [ $? -eq 4 ]
  end=$(date +%s)
  echo "$rock done ($((end - start)) s)"
}
export -f calibrate_one
export bin out
printf '%s\n' "${rocks[@]}" | xargs -P 2 -I{} bash -c 'calibrate_one {}'
/usr/bin/python3 scripts/calibration_benchmark.py "$out" "${rocks[@]}"
