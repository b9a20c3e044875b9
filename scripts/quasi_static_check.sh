#!/usr/bin/env bash
# Is the adaptive loading rate quasi-static? Each case runs on the same
# specimen with the default (adaptive) loading and with a constant loading at
# half the test's base rate (the slow reference of issue 16), each at the
# automatic time step and at a few fractions of it: one specimen's peak in
# compression is one of several failure modes, and a slightly different
# sequence of steps picks another, so the two loadings are compared by their
# means over those perturbations (docs/loading_rate.md). One row per case.
#   bash scripts/quasi_static_check.sh [CONFIG=examples/table2-gamma1.00.toml] \
#       [COUNTS="800 2000 5000"] [TESTS="tension ucs"] [DTS="1.00 0.98 0.96 0.94"]
# Extra `--set` options for every run: SET="--set test.platen_friction=0";
# for the adaptive runs only: SET_ADAPTIVE="--set test.transit_strain_fraction=0"
# (the rate law before the bound by the strain reached). BIN=path/to/rockdem
# runs another build, THREADS (2) its thread count.
set -euo pipefail
cd "$(dirname "$0")/.."
config=${1:-examples/table2-gamma1.00.toml}
counts=${2:-800 2000 5000}
tests=${3:-tension ucs}
dts=${4:-1.00 0.98 0.96 0.94}
bin=${BIN:-build/rockdem}
threads=${THREADS:-2}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
read -r -a extra <<<"${SET:-}"
read -r -a extra_adaptive <<<"${SET_ADAPTIVE:-}"

field() {  # a number of summary.json: field DIR results.peak_stress
  /usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1]))
for k in sys.argv[2].split('.'): d=d[k]
print(d)" "$1/summary.json" "$2"
}

printf '| test | spheres | time step × | adaptive peaks [MPa] | constant ½ × peaks [MPa] | means, adaptive / ½ × [MPa] | difference (s.e.) | rate at the adaptive peaks | steps adaptive / ½ × (median) |\n'
printf '|---|---|---|---|---|---|---|---|---|\n'
for n in $counts; do
  for t in $tests; do
    base=2e-6
    [[ $t != tension ]] && base=4e-6
    half=$(/usr/bin/python3 -c "print($base / 2)")
    common=(run "$config" --set specimen.count="$n" --set test.type="$t" --threads "$threads"
      --quiet --force --set output.plots=false "${extra[@]}")
    "$bin" "${common[@]}" --set test.max_steps=1 --out "$tmp/dt" >/dev/null 2>&1
    dt=$(field "$tmp/dt" run.time_step)
    pa=() ph=() fa=() sa=() sh=()
    for k in $dts; do
      step=$(/usr/bin/python3 -c "print(repr($dt * $k))")
      "$bin" "${common[@]}" --set engine.time_step="$step" "${extra_adaptive[@]}" \
        --out "$tmp/a" >/dev/null 2>&1
      "$bin" "${common[@]}" --set engine.time_step="$step" --set test.loading=constant \
        --set test.strain_per_transit="$half" --out "$tmp/h" >/dev/null 2>&1
      pa+=("$(field "$tmp/a" results.peak_stress)") ph+=("$(field "$tmp/h" results.peak_stress)")
      fa+=("$(printf '%.2f' "$(field "$tmp/a" run.rate_at_peak_over_quasi_static)")")
      sa+=("$(field "$tmp/a" run.steps)") sh+=("$(field "$tmp/h" run.steps)")
    done
    /usr/bin/python3 - "$t" "$n" "${#pa[@]}" $dts "${pa[@]}" "${ph[@]}" "${fa[@]}" "${sa[@]}" \
      "${sh[@]}" <<'EOF'
import statistics as s, sys
test, count, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
v = sys.argv[4:]
dts, v = v[:n], v[n:]
a = [float(x) / 1e6 for x in v[:n]]
h = [float(x) / 1e6 for x in v[n:2 * n]]
fa, sa, sh = v[2 * n:3 * n], [int(x) for x in v[3 * n:4 * n]], [int(x) for x in v[4 * n:]]
sd = lambda x: s.stdev(x) if len(x) > 1 else 0.0
se = ((sd(a) ** 2 + sd(h) ** 2) / n) ** 0.5 / s.mean(h) * 100
j = lambda x: " / ".join(x)
print(f"| {test} | {count} | {j(dts)} | {j(f'{x:.2f}' for x in a)} | {j(f'{x:.2f}' for x in h)} | "
      f"{s.mean(a):.2f} / {s.mean(h):.2f} | {(s.mean(a) / s.mean(h) - 1) * 100:+.1f} % ({se:.1f} %) | "
      f"{j(fa)} × | {int(s.median(sa))} / {int(s.median(sh))} |")
EOF
  done
done
