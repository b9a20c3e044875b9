#!/usr/bin/env bash
# The style checks DESIGN.md asks for, kept out of the test suite because
# clang-tidy takes about 3 minutes on 2 cores:
#   - clang-format (.clang-format) on every tracked C++ file: prints the
#     files that differ from it (fix with `clang-format -i FILE`);
#   - clang-tidy (.clang-tidy: bugprone-* and performance-*) on src/,
#     app/, mpi/ and python/, with the compile commands of the build in ./build.
# Exit 0 only when both are clean. scripts/setup.sh installs both (with
# the rest of what rockdem needs) and makes the build whose compile
# commands clang-tidy reads.
#   bash scripts/lint.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh

status=0
unformatted=$(git ls-files '*.cpp' '*.hpp' | xargs clang-format --dry-run 2>&1 |
  grep -oE '^[^: ]+\.(cpp|hpp):[0-9]+:[0-9]+: (warning|error)' | cut -d: -f1 | sort -u || true)
if [ -n "$unformatted" ]; then
  echo "lint: not in .clang-format's style:"
  printf '  %s\n' $unformatted
  status=1
fi

log=$(mktemp)
trap 'rm -f "$log"' EXIT
ls src/*/*.cpp app/*.cpp mpi/*.cpp python/*.cpp | xargs -P "$(nproc)" -n 1 clang-tidy -p build --quiet >"$log" 2>/dev/null || true
if grep -q "warning:\|error:" "$log"; then
  echo "lint: clang-tidy:"
  grep -A 3 "warning:\|error:" "$log"
  status=1
fi
[ $status -eq 0 ] && echo "lint: clang-format and clang-tidy clean"
exit $status
