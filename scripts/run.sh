#!/usr/bin/env bash
# Sets up (packages, Release build) and runs the default job.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
./build/rockdem demo "$@"
