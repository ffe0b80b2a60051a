#!/usr/bin/env bash
# Regenerates every table of docs/performance.md in one run, for an idle machine (~30 min on two
# cores). Each program's load average is logged before it starts: compare it with the core count
# (nproc) before trusting wall times and thread scaling; the tables quote CPU time either way.
#   bash bench/scripts/idle_tables.sh [BUILD_DIR] [OUT_DIR]
# BUILD_DIR (default build) must be configured with -DDRILLBOND_BUILD_BENCH=ON (Release). OUT_DIR
# (default BUILD_DIR/idle_tables) receives the raw outputs and tables.md, the Markdown to paste.
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD=${1:-build}
OUT=${2:-$BUILD/idle_tables}
mkdir -p "$OUT"
: > "$OUT/load.txt"
note() { echo "== $1: load average $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) cores, $(date -u +%FT%TZ)" | tee -a "$OUT/load.txt"; }

cmake --build "$BUILD" -j"$(nproc)" --target drillbond drillbond_bench drillbond_bench_scaling drillbond_bench_sweep \
  drillbond_bench_whole_string drillbond_bench_study
B="$BUILD/bench"

# Sections 1-5 and 8: every Google Benchmark once (RHS, allocations, whole runs, catalog, codegen).
note "drillbond_bench, all"
"$B/drillbond_bench" --benchmark_out="$OUT/bench.json" --benchmark_out_format=json > "$OUT/bench.txt"
# Section 10: the issue-16 rows, median of 3 repetitions.
note "drillbond_bench, issue 16 rows x3"
"$B/drillbond_bench" \
  --benchmark_filter='^(Rhs/(contact5|modal50x3|chain)/(hand|codegen|framework)(/1000)?$|Run/dopri5/|AllocStep/|Ensemble/)' \
  --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
  --benchmark_out="$OUT/issue16.json" --benchmark_out_format=json > "$OUT/issue16.txt"
# Section 4: chains up to 100,000 elements.
note "drillbond_bench_scaling"
"$B/drillbond_bench_scaling" "$OUT/scaling.csv" "$OUT/scaling" 100000 > "$OUT/scaling.txt"
# Section 10, scale: the whole-string model at 150-600 segments and 8-32 modes per plane.
note "drillbond_bench_whole_string"
"$B/drillbond_bench_whole_string" --t-sim 0.2 --csv "$OUT/whole_string.csv" > "$OUT/whole_string.txt"
# Sections 9 and 10, sweeps: case / simulation (CPU) and 1 vs 2 threads (wall and CPU).
note "drillbond_bench_sweep"
"$B/drillbond_bench_sweep" > "$OUT/sweep.txt"
note "drillbond_bench_study"
"$B/drillbond_bench_study" --benchmark_out="$OUT/study.json" --benchmark_out_format=json > "$OUT/study.txt"
# Section 3: SciPy's RK45 on the same contact model (needs python3-scipy; skipped without it).
scipy=()
if /usr/bin/python3 -c 'import scipy' 2> /dev/null; then
  note "contact_scipy.py"
  /usr/bin/python3 bench/scripts/contact_scipy.py --t-end 100 --json "$OUT/scipy_contact.json" > "$OUT/scipy.txt"
  scipy=("$OUT/scipy_contact.json")
else
  echo "python3-scipy missing: no SciPy row" | tee -a "$OUT/load.txt"
fi
note "done"

{
  echo "# drillbond benchmark tables, $(date -u +%F), $(nproc) cores"
  echo
  echo '```'
  cat "$OUT/load.txt"
  echo '```'
  echo
  /usr/bin/python3 bench/scripts/summarize.py "$OUT/bench.json" "${scipy[@]}"
  echo
  echo "## Issue 16 rows (median of 3)"
  echo
  echo '```'
  grep -E 'median|^Benchmark' "$OUT/issue16.txt" || true
  echo '```'
  for f in scaling whole_string sweep study; do
    echo
    echo "## $f"
    echo
    echo '```'
    cat "$OUT/$f.txt"
    echo '```'
  done
} > "$OUT/tables.md"
echo "tables: $OUT/tables.md"
