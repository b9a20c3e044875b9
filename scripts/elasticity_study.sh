#!/usr/bin/env bash
# The two tables of docs/elasticity.md, from real runs:
#   1. the elastic scan: a UCS of examples/granite.toml with bonds that
#      cannot break, to 0.05 % strain, at 2 000, 4 000 and 10 000 spheres and
#      kn/ks 1 ... 1000: the gauge's E and nu against the affine ones of the
#      specimen's bonds (summary.json's specimen.affine_*);
#   2. what a higher nu costs: tension and UCS at gamma_int 1.5 (N's
#      ceiling) on 4 000 spheres, seeds 1-3, kn/ks 2.5, 5, 10, 20.
#   bash scripts/elasticity_study.sh [OUT]
# OUT defaults to runs/elasticity; finished runs are reused. Two runs at a
# time, one thread each: about 3 minutes on two cores. The tables are
# printed and written to OUT/tables.md.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-runs/elasticity}
bin=${ROCKDEM:-build/rockdem}
[ -x "$bin" ] || { echo "no $bin: build first (README)" >&2; exit 1; }
mkdir -p "$out"
# N's ceiling: the granite with gamma_int = 1.5 in place of its N.
sed 's/^coordination = .*/gamma_int = 1.5/' examples/granite.toml >"$out/granite-gamma1.5.toml"

run_one() {  # name config args...
  local name=$1 config=$2
  shift 2
  [ -f "$out/$name/summary.json" ] && return 0
  "$bin" run "$config" "$@" --threads 1 --quiet --force --out "$out/$name" >"$out/$name.log" 2>&1
}
export -f run_one
export bin out

jobs=()
for n in 2000 4000 10000; do
  for k in 1 2.5 5 10 20 100 1000; do
    jobs+=("scan-n$n-k$k examples/granite.toml --set specimen.count=$n --set test.type=ucs \
--set material.tensile_strength=1e12 --set material.cohesion=1e13 --set test.max_strain=0.0005 \
--set material.kn_over_ks=$k")
  done
done
for s in 1 2 3; do
  for k in 2.5 5 10 20; do
    for t in tension ucs; do
      jobs+=("ceiling-$t-k$k-s$s $out/granite-gamma1.5.toml --set specimen.count=4000 \
--set specimen.seed=$s --set material.kn_over_ks=$k --set test.type=$t")
    done
  done
done
printf '%s\n' "${jobs[@]}" | xargs -P 2 -I{} bash -c 'run_one {}'

/usr/bin/env python3 - "$out" <<'EOF' | tee "$out/tables.md"
import json, sys
out = sys.argv[1]
def summary(name):
    return json.load(open(f"{out}/{name}/summary.json"))
print("| spheres | kn/ks | ν, gauge | ν, affine | difference | (1 − ks/kn)/(4 + ks/kn) "
      "| E, gauge [GPa] | E, affine [GPa] | E gauge / affine |")
print("|---|---|---|---|---|---|---|---|---|")
for n in (2000, 4000, 10000):
    for k in (1, 2.5, 5, 10, 20, 100, 1000):
        s = summary(f"scan-n{n}-k{k:g}")
        r, sp = s["results"], s["specimen"]
        assert r["tensile_cracks"] + r["shear_cracks"] == 0, "a bond broke in the elastic scan"
        nu, nu_a = r["gauge_poisson_ratio"], sp["affine_poisson_ratio"]
        e, e_a = r["gauge_young_modulus"], sp["affine_young_modulus"]
        print(f"| {n:,} | {k:g} | {nu:.4f} | {nu_a:.4f} | {nu - nu_a:+.4f} "
              f"| {(1 - 1 / k) / (4 + 1 / k):.4f} | {e / 1e9:.1f} | {e_a / 1e9:.1f} | {e / e_a:.3f} |"
              .replace(",", " "))
print()
print("| kn/ks | ν, affine | ν, UCS gauge before the first crack | ν, tension gauge "
      "| σt [MPa] | σc [MPa] | σc/σt |")
print("|---|---|---|---|---|---|---|")
span = lambda v: f"{min(v):.3f}–{max(v):.3f}"
for k in (2.5, 5, 10, 20):
    u = [summary(f"ceiling-ucs-k{k:g}-s{s}") for s in (1, 2, 3)]
    t = [summary(f"ceiling-tension-k{k:g}-s{s}") for s in (1, 2, 3)]
    nu_a = [x["specimen"]["affine_poisson_ratio"] for x in u]
    nu_u = [(x["results"].get("before_first_crack") or {}).get("gauge_poisson_ratio",
            float("nan")) for x in u]
    nu_t = [x["results"]["gauge_poisson_ratio"] for x in t]
    st = [x["results"]["peak_stress"] / 1e6 for x in t]
    sc = [x["results"]["peak_stress"] / 1e6 for x in u]
    print(f"| {k:g} | {span(nu_a)} | {span(nu_u)} | {span(nu_t)} "
          f"| {', '.join(f'{v:.2f}' for v in st)} | {', '.join(f'{v:.1f}' for v in sc)} "
          f"| {', '.join(f'{c / s:.1f}' for c, s in zip(sc, st))} |")
EOF
