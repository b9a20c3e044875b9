#!/usr/bin/env bash
# The YADE parity suite (issue 15, docs/PARITY.md): the paper's own code,
# YADE's JCFpm (Debian package yade), and rockdem side by side on the same
# spheres with the same parameters.
#
#   bash scripts/yade_parity.sh            # few-sphere cases + 10 000-sphere tension (~15 min)
#   bash scripts/yade_parity.sh --ucs      # and the Table 3 granite UCS (YADE: under an hour)
#   bash scripts/yade_parity.sh --scatter  # and the UCS at +-5 % time step in both codes
#   bash scripts/yade_parity.sh --dense    # and the start of the granite UCS on rockdem's own
#                                          # dense packing, to 0.13 % strain (YADE: ~25 min)
#   bash scripts/yade_parity.sh --elastic  # and the elastic E and nu at kn/ks 2.5 and 10, bonds that
#                                          # cannot break, on both packings (YADE: ~20 min)
#
# 1. Few-sphere cases (tests/parity/cases.toml): YADE's forces and torques
#    step by step into tests/parity/<case>.csv, then rockdem's test of them.
# 2. A packing made by YADE (randomDensePack, ~10 500 spheres) into
#    tests/parity/yade-packing.txt.
# 3. Direct tension for the three rows of Table 2 (and the granite UCS) in
#    both codes on that packing; YADE's curves recorded in tests/parity/10k/
#    so that the CI suite checks rockdem against them without YADE.
# 4. The comparison table in runs/parity/report.md.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
ucs=0
scatter=0
dense=0
elastic=0
for a in "$@"; do
  case "$a" in
    --ucs) ucs=1 ;;
    --scatter) ucs=1; scatter=1 ;;
    --dense) dense=1 ;;
    --elastic) elastic=1 ;;
    *) echo "usage: $0 [--ucs] [--scatter] [--dense] [--elastic]" >&2; exit 2 ;;
  esac
done

if ! dpkg -s yade >/dev/null 2>&1; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get install -y yade || { $sudo apt-get update && $sudo apt-get install -y yade; }
fi
bash scripts/setup.sh
py=/usr/bin/python3  # Debian's, with numpy and matplotlib
yade_run() { ROCKDEM_ROOT="$root" yade -j1 -n -x "$@" 2>&1 | grep -v -E "^(Welcome|Using python|TCP python|XMLRPC|Running script)"; }

echo "== 1. few-sphere cases, step by step"
yade_run scripts/parity/yade_cases.py "$root/tests/parity"
build/rockdem_tests --gtest_filter='*YadeParity*Step*' --gtest_brief=1

echo "== 2. a packing made by YADE"
packing=tests/parity/yade-packing.txt
tmp=$(mktemp -d)
yade_run scripts/parity/yade_specimen.py "$tmp"
mv "$tmp/yade-packing.txt" "$packing"
rmdir "$tmp"

out=runs/parity
mkdir -p "$out" tests/parity/10k
: >"$out/results.jsonl"
# rockdem first (it fixes gamma_int, the time step and the strain rate),
# then YADE with the same, then the comparison.
side_by_side() {  # name config test [--set ...]
  local name=$1 config=$2 test=$3
  shift 3
  # YADE loads at a constant rate: so does rockdem here (test.loading).
  build/rockdem run "$config" --set test.type="$test" --set specimen.packing="$packing" \
    --set test.loading=constant "$@" \
    --out "$out/rockdem-$name" --force --quiet
  yade_run scripts/parity/yade_lab.py "$root/$out/rockdem-$name" "$root/$out/yade-$name"
  "$py" scripts/parity/compare.py "$out/rockdem-$name" "$out/yade-$name" --label "$name" \
    | tee -a "$out/results.jsonl"
}

echo "== 3. 10 000 spheres: direct tension, Table 2"
for g in 1.00 1.25 1.50; do
  side_by_side "tension-gamma$g" "examples/table2-gamma$g.toml" tension
  cp "$out/yade-tension-gamma$g.csv" "$out/yade-tension-gamma$g.json" tests/parity/10k/
done
if [ "$ucs" = 1 ]; then
  echo "== 3b. 10 000 spheres: UCS, Table 3 granite"
  # Twice rockdem's default loading rate, in both codes: YADE's run then
  # takes under an hour (~30 ms per step on this machine).
  ucs_rate=(--set test.strain_per_transit=8e-6)
  side_by_side ucs-granite examples/granite-table3.toml ucs "${ucs_rate[@]}"
  cp "$out/yade-ucs-granite.csv" "$out/yade-ucs-granite.json" tests/parity/10k/
  if [ "$scatter" = 1 ]; then
    dt=$("$py" -c "import json; print(json.load(open('$out/rockdem-ucs-granite/summary.json'))['run']['time_step'])")
    for f in 0.95 1.05; do
      side_by_side "ucs-granite-dt$f" examples/granite-table3.toml ucs "${ucs_rate[@]}" \
        --set engine.time_step="$("$py" -c "print($dt * $f)")"
    done
  fi
fi

if [ "$dense" = 1 ]; then
  echo "== 3c. rockdem's own 10 000-sphere granite (examples/granite.toml): the start of the UCS"
  # How many bonds break early, and when, on a dense packing: the same
  # spheres, bonds and constant rate in both codes, YADE to 0.13 % strain.
  build/rockdem run examples/granite.toml --set test.type=ucs --set test.loading=constant \
    --set test.strain_per_transit=8e-6 --out "$out/rockdem-dense-ucs" --force --quiet
  yade_run scripts/parity/yade_lab.py "$root/$out/rockdem-dense-ucs" "$root/$out/yade-dense-ucs" 0.0013
  "$py" scripts/parity/crack_burst.py "$out/rockdem-dense-ucs" "$out/yade-dense-ucs" \
    | tee "$out/dense-ucs.md"
fi

if [ "$elastic" = 1 ]; then
  echo "== 3d. elastic: E and nu on the gauge of the middle half (docs/elasticity.md)"
  # The same spheres and bonds, bonds that cannot break, a constant rate, to
  # 0.03 % strain; YADE records rockdem's gauge. On YADE's packing (recorded
  # in tests/parity/10k/ for the CI suite) and on rockdem's own granite.
  : >"$out/elastic.md"
  for k in 2.5 10; do
    for on in yade own; do
      where=()
      [ "$on" = yade ] && where=(--set specimen.packing="$packing")
      build/rockdem run examples/granite.toml --set test.type=ucs --set test.loading=constant \
        --set test.strain_per_transit=8e-6 --set material.tensile_strength=1e12 \
        --set material.cohesion=1e13 --set material.kn_over_ks=$k --set test.max_strain=3e-4 \
        "${where[@]}" --out "$out/rockdem-elastic-$on-k$k" --force --quiet
      yade_run scripts/parity/yade_lab.py "$root/$out/rockdem-elastic-$on-k$k" \
        "$root/$out/yade-elastic-$on-k$k" 3e-4 gauge
      echo "$on packing: $("$py" scripts/parity/elastic_nu.py "$out/rockdem-elastic-$on-k$k" \
        "$out/yade-elastic-$on-k$k")" | tee -a "$out/elastic.md"
    done
    cp "$out/yade-elastic-yade-k$k.csv" "tests/parity/10k/yade-elastic-k$k.csv"
    cp "$out/yade-elastic-yade-k$k.json" "tests/parity/10k/yade-elastic-k$k.json"
  done
fi

echo "== 4. report"
"$py" scripts/parity/report.py "$out/results.jsonl" >"$out/report.md"
cat "$out/report.md"
