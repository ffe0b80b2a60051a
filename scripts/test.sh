#!/usr/bin/env bash
# Builds drillbond with its tests and benchmarks (Release) and runs the whole suite through ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/configure.sh
configure_build build -DDRILLBOND_BUILD_TESTS=ON
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure -j"$(nproc)" --timeout 600
