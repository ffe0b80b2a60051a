#!/usr/bin/env bash
# The main job: builds drillbond and runs the single-span contact study: both WOB cases (CSV,
# steady-state metrics, plots), the modes and the steady-state contact against WOB (0..1.6 P_cr),
# and the convergence runs (number of modes, integrator accuracy) that
# docs/studies/single-span-contact.md reports. `--update-docs` also copies the figures to
# docs/img/single-span/.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/configure.sh
start=$(date +%s)
configure_build build -DDRILLBOND_BUILD_TESTS=OFF -DDRILLBOND_BUILD_BENCH=OFF
cmake --build build -j"$(nproc)" --target drillbond
built=$(date +%s)
stamp=$(mktemp)  # plots older than this are left over from earlier runs: not copied to the docs
trap 'rm -f "$stamp"' EXIT

B=./build/app/drillbond
M=models/single_span_contact.xml
R=results/single_span_contact
STEADY=(--metric "impacts_per_second=rate_rising(in_contact)" --metric "peak_force=max_abs(F_c)"
        --metric "rms_force=rms(F_c)" --metric "contact_fraction=fraction_positive(in_contact)")

# 1. Both cases: results, metrics.csv (steady state from T_ss = 30 s), plots.
$B simulate $M -o $R -q
# 2. Natural frequencies and, past P_cr, the growth rate of the buckled mode.
$B sweep $M --analysis modes --range WOB=0:400e3:41 --vline P_cr -o $R/modes_vs_wob -q
# 3. The transition at buckling: steady-state contact (t >= 20 s of a 40 s run) over 0..1.6 P_cr.
$B sweep $M --analysis simulate --range WOB=0:400e3:33 --set t_run=40 --from 20 "${STEADY[@]}" \
    --vline P_cr -o $R/contact_vs_wob -q
# 4. Convergence: number of modes (1, 3, 5, 7, 9) at both loads, and a looser/tighter accuracy.
for W in 150e3 350e3; do
  $B sweep $M --analysis simulate --range N_modes=1:9:5 --set WOB=$W --from 30 "${STEADY[@]}" \
      --no-plots -o $R/convergence_modes_$W -q
done
for A in 1e-6 1e-9; do $B simulate $M --accuracy $A --no-plots -o $R/accuracy_$A -q; done

if [[ "${1:-}" == "--update-docs" ]]; then
  D=docs/img/single-span
  for c in wob150 wob350; do
    find "$R/$c" -maxdepth 1 -name '*.png' -newer "$stamp" | while read -r f; do cp "$f" "$D/${c}_$(basename "$f")"; done
  done
  cp $R/phase_planes.png $R/steady_phase_planes.png $R/poincare_sections.png $D/
  cp $R/modes_vs_wob/sweep_frequencies.png $D/frequency_vs_wob.png
  cp $R/contact_vs_wob/sweep_metrics.png $D/contact_vs_wob.png
fi
echo "Results in $R/: one folder per case, metrics.csv (steady state, both cases), overlays, modes_vs_wob/," \
     "contact_vs_wob/, convergence_*/, accuracy_*/; built in $(( built - start )) s, study run in $(( $(date +%s) - built )) s"
