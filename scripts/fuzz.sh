#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (fuzz/) and runs each for the
# given number of seconds (default 60). Used by scripts/test.sh for a short
# run; run it with a longer time for a real search.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
cxx=$(command -v clang++ || command -v clang++-14 || true)
if [ -z "$cxx" ]; then echo "fuzz: clang++ not found (install clang and libclang-rt-14-dev)"; exit 1; fi
mkdir -p build-fuzz
flags="-std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -Isrc"
# toml++ as rockdem ships it: the Debian shared library (release build).
defs="-DROCKDEM_VERSION=\"fuzz\" -DROCKDEM_SOURCE_DIR=\"$(pwd)\" -DTOML_HEADER_ONLY=0 -DTOML_SHARED_LIB=1"
libs="$(pkg-config --libs fmt tomlplusplus 2>/dev/null || echo -lfmt -ltomlplusplus)"
$cxx $flags $defs fuzz/fuzz_packing.cpp src/io/packing_file.cpp src/geometry/specimen_shape.cpp \
  $libs -o build-fuzz/fuzz_packing
$cxx $flags $defs fuzz/fuzz_config.cpp src/io/config.cpp src/io/job_config.cpp $libs \
  -o build-fuzz/fuzz_config
for t in packing config; do
  mkdir -p "build-fuzz/corpus-$t"
  echo "fuzz: $t for ${seconds}s"
  ./build-fuzz/fuzz_$t -max_total_time="$seconds" -max_len=4096 -print_final_stats=1 \
    "build-fuzz/corpus-$t" "fuzz/corpus/$t" 2>&1 | tail -n 4
done
