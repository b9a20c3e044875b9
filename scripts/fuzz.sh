#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (fuzz/: the packing reader, the
# config parser, specimen building) and runs each for the
# given number of seconds (default 60). Used by scripts/test.sh for a short
# run; run it with a longer time for a real search.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
cxx=$(command -v clang++ || command -v clang++-14 || true)
if [ -z "$cxx" ]; then echo "fuzz: clang++ not found (install clang and libclang-rt-14-dev)"; exit 1; fi
mkdir -p build-fuzz
flags="-std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -Wno-unknown-warning-option -Isrc"
# toml++ as rockdem ships it: the Debian shared library (release build).
defs="-DROCKDEM_VERSION=\"fuzz\" -DROCKDEM_SOURCE_DIR=\"$(pwd)\" -DTOML_HEADER_ONLY=0 -DTOML_SHARED_LIB=1"
libs="$(pkg-config --libs fmt tomlplusplus 2>/dev/null || echo -lfmt -ltomlplusplus)"
$cxx $flags $defs fuzz/fuzz_packing.cpp src/io/packing_file.cpp src/geometry/specimen_shape.cpp \
  $libs -o build-fuzz/fuzz_packing
$cxx $flags $defs fuzz/fuzz_config.cpp src/io/config.cpp src/io/job_config.cpp $libs \
  -o build-fuzz/fuzz_config
# The specimen target reaches past the reader: bonding, the lab tests' set-up
# and a few steps, so it links the whole engine (objects rebuilt each time, two at a time).
mkdir -p build-fuzz/obj
objs=()
# Only what a specimen and a lab test need (no fits, no result files).
for src in src/{core,engine,geometry}/*.cpp src/io/packing_file.cpp \
  src/lab/{lab_job,lab_run,loading_rate,specimen,strain_gauge,tension_test,triaxial_test,ucs_test}.cpp; do
  o="build-fuzz/obj/$(echo "$src" | tr / _).o"
  objs+=("$o")
  rm -f "$o"
  $cxx $flags $defs -c "$src" -o "$o" &
  while [ "$(jobs -rp | wc -l)" -ge 2 ]; do wait -n; done
done
wait
for o in "${objs[@]}"; do [ -f "$o" ] || { echo "fuzz: $o did not build"; exit 1; }; done
$cxx $flags $defs fuzz/fuzz_specimen.cpp "${objs[@]}" $libs -o build-fuzz/fuzz_specimen
for t in packing config specimen; do
  mkdir -p "build-fuzz/corpus-$t"
  echo "fuzz: $t for ${seconds}s"
  ./build-fuzz/fuzz_$t -max_total_time="$seconds" -max_len=4096 -print_final_stats=1 \
    -artifact_prefix=build-fuzz/ -timeout=10 \
    "build-fuzz/corpus-$t" "fuzz/corpus/$t" 2>&1 | tail -n 4
done
