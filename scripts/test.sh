#!/usr/bin/env bash
# Sets up (packages, Release build) and runs the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
(cd build && ctest --output-on-failure --timeout 900 "$@")
# The Python module (docs/python.md) and what a user opens (report.html in
# Chromium, the VTK files with VTK's reader), with Debian's python3.
PYTHONPATH=build/python /usr/bin/python3 -m pytest -q python/tests
# A short fuzzing run of the packing reader and the config parser
# (scripts/fuzz.sh 60 or longer for a real search).
bash scripts/fuzz.sh 10
