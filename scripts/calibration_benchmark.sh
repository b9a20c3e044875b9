#!/usr/bin/env bash
# The calibration benchmark (issue 17): `rockdem calibrate` on each rock of
# examples/rocks/ at 4 000 spheres, within 25 simulations, and the best
# parameters found rerun on the default 10 000-sphere specimen of the same
# size (--check-spheres); the tables go to docs/calibration_benchmark.md.
# Three times: with N counted over all particles (the paper's, the default;
# in OUT); over the interior (specimen.coordination_of = "interior"; in
# OUT-interior), whose N is the same at every resolution; and over the
# interior with each point's UCS on three packings (compression_specimens
# = 3) and the result checked on three 10 000-sphere packings (in
# OUT-interior-3).
#   bash scripts/calibration_benchmark.sh [OUT] [ROCK ...]
# OUT defaults to runs/calibration-benchmark; rerunning resumes (finished
# simulations are reused); BENCH_VARIANTS="all" (or "interior", or
# "interior-3") runs one.
# Two rocks run at a time, one thread each (about 20 to 30 minutes a
# variant on two cores; each search's test time is in the table).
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
  local rock=$1 dir=$2
  shift 2
  local start end
  start=$(date +%s)
  # Exit 4 (not converged) is a result, not a failure of the benchmark.
  "$bin" calibrate "examples/rocks/$rock.toml" --out "$dir/$rock" --threads 1 \
    --set specimen.count=4000 "$@" --check-spheres 10000 >"$dir/$rock.log" 2>&1 || [ $? -eq 4 ]
  end=$(date +%s)
  echo "$rock done in $dir ($((end - start)) s)"
}
export -f calibrate_one
export bin
for variant in ${BENCH_VARIANTS:-all interior interior-3}; do
  case $variant in
    all) dir=$out; extra="" ;;  # the default: no --set, so earlier searches are reused
    interior) dir=$out-interior; extra="--set specimen.coordination_of=interior" ;;
    interior-3)
      dir=$out-interior-3
      extra="--set specimen.coordination_of=interior --set calibrate.compression_specimens=3"
      extra+=" --check-seeds 1,2,3"
      ;;
    *) echo "BENCH_VARIANTS: '$variant' is not all, interior or interior-3" >&2; exit 2 ;;
  esac
  mkdir -p "$dir"
  printf '%s\n' "${rocks[@]}" | xargs -P 2 -I{} bash -c "calibrate_one {} '$dir' $extra"
done
/usr/bin/python3 scripts/calibration_benchmark.py "$out" "${rocks[@]}"
