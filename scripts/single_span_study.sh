#!/usr/bin/env bash
# The main job: builds drillbond and runs the single-span contact study (both WOB cases, plots).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/configure.sh
start=$(date +%s)
configure_build build -DDRILLBOND_BUILD_TESTS=OFF -DDRILLBOND_BUILD_BENCH=OFF
cmake --build build -j"$(nproc)" --target drillbond
./build/app/drillbond simulate models/single_span_contact.xml -o results/single_span_contact
echo "CSV and plots are in results/single_span_contact/ (one folder per case, overlays at the top);" \
     "built and run in $(( $(date +%s) - start )) s"
