#!/usr/bin/env bash
# Step rate of the granite UCS on rockdem's 10 000-sphere specimen while K
# other busy processes compete for the cores (issue 21): 2 threads with
# engine.adapt_threads (the default), 2 threads without it (every step on 2
# threads, as before), and 1 thread; run in turn, R rounds, medians.
#   bash bench/busy_machine.sh [K=1] [R=5] [STEPS=3000]
set -euo pipefail
cd "$(dirname "$0")/.."
busy=${1:-1} rounds=${2:-5} steps=${3:-3000}
bin=build/rockdem
export ROCKDEM_CACHE=${ROCKDEM_CACHE:-$HOME/.cache/rockdem}
tmp=$(mktemp -d)
pids=()
cleanup() { kill "${pids[@]}" 2>/dev/null || true; rm -rf "$tmp"; }
trap cleanup EXIT
# The packing first (cached), so that no round makes it.
$bin run examples/granite.toml --set test.max_steps=10 --out "$tmp/warm" --quiet \
    --set output.plots=false >/dev/null 2>&1
for _ in $(seq "$busy"); do (while :; do :; done) & pids+=($!); done
rate() {  # steps per second of the test's loop, from summary.json
  /usr/bin/python3 -c "import json,sys; r=json.load(open(sys.argv[1]))['run']; print(r['steps']/r['wall_seconds'])" "$1/summary.json"
}
declare -A rates
for r in $(seq "$rounds"); do
  for v in ${OLD:+old:2:true} adapt:2:true fixed:2:false one:1:false; do
    IFS=: read -r name threads adapt <<<"$v"
    out="$tmp/$name-$r"
    run_bin=$bin
    [[ $name == old ]] && run_bin=$OLD
    $run_bin run examples/granite.toml --threads "$threads" --set engine.adapt_threads="$adapt" \
        --set test.max_steps="$steps" --set output.plots=false --out "$out" --quiet >/dev/null 2>&1
    rates[$name]+="$(rate "$out") "
  done
done
/usr/bin/python3 - "$busy" "${rates[adapt]}" "${rates[fixed]}" "${rates[one]}" "${rates[old]:-}" <<'PY'
import statistics as st, sys
busy = sys.argv[1]
a, f, o, old = ([float(x) for x in s.split()] for s in sys.argv[2:6])
print(f"{busy} busy process(es), {len(a)} rounds, steps/s median (min-max):")
for name, v in (("2 threads, adapt_threads (default)", a), ("2 threads, adapt_threads = false", f), ("1 thread", o)):
    print(f"  {name:36s} {st.median(v):7.0f} ({min(v):.0f}-{max(v):.0f})")
print(f"  ratio to 1 thread, round by round (median): adapt {st.median(x / y for x, y in zip(a, o)):.2f}, "
      f"fixed {st.median(x / y for x, y in zip(f, o)):.2f}")
if old:
    print(f"  OLD's 2 threads, adapt_threads: {st.median(old):7.0f} ({min(old):.0f}-{max(old):.0f}); "
          f"to 1 thread {st.median(x / y for x, y in zip(old, o)):.3f}, "
          f"this build to OLD {st.median(x / y for x, y in zip(a, old)):.3f}")
PY
