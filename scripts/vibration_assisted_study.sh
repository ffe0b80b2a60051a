#!/usr/bin/env bash
# The vibration-assisted drilling study (docs/studies/vibration-assisted-drilling.md): builds
# drillbond, runs both cases (with and without the shock sub: CSV, metrics, the figures declared in
# the model), the static state and axial force profile, the sweeps over shock-sub stiffness and rotary speed, the mode / critical-speed table,
# and the convergence runs (drill-pipe segments, lateral modes). `--update-docs` copies the figures
# to docs/img/vibration-assisted/.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/configure.sh
start=$(date +%s)
configure_build build -DDRILLBOND_BUILD_TESTS=OFF -DDRILLBOND_BUILD_BENCH=OFF
cmake --build build -j"$(nproc)" --target drillbond
built=$(date +%s)

B=./build/app/drillbond
M=models/vibration_assisted_drilling.xml
R=results/vibration_assisted_drilling
SWEEP=(--metric "F_bit_rms=rms(F_bit)" --metric "F_bit_max=max(F_bit)" --metric "F_bit_min=min(F_bit)"
       --metric "F_above_sub=max_abs(F_above_sub)" --metric "u_above_sub=rms(u_above_sub)"
       --metric "u_rig=rms(u_rig)" --metric "r2_max=max(r2)" --metric "r3_max=max(r3)" --metric "Fc3_max=max(Fc3)")

# 1. Both cases, 10 s: results, metrics (t >= 5 s), the figures.
$B simulate $M -o $R -q
# 2. Sensitivity to the shock-sub stiffness (10^6 .. 10^9.5 N/m) and to rotary speed (40 .. 200 rpm).
$B sweep $M --analysis simulate --range log_K_sub=6:9.5:8 --set t_run=6 --from 3 "${SWEEP[@]}" -o $R/sweep_k_sub -q
$B sweep $M --analysis simulate --range RPM=40:200:9 --set t_run=6 --from 3 "${SWEEP[@]}" -o $R/sweep_rpm -q
# 3. Modes of the whole string about the static state and critical rotary speeds (1x, 3x).
$B modes $M --orders 1,3 --csv $R/modes_with_sub.csv --critical $R/critical_with_sub.csv --tool-frequency 16 \
    > $R/modes_with_sub.txt
$B modes $M --set K_SUB=K_rigid --orders 1,3 --csv $R/modes_without_sub.csv \
    --critical $R/critical_without_sub.csv --tool-frequency 16 > $R/modes_without_sub.txt
# 3b. The static state: hook load, neutral point, stroke, and the axial force profile of the whole string.
$B static $M --csv $R/static_reactions.csv --profile $R/static_profile.csv --plot $R/static_axial_force \
    > $R/static.txt
# 4. Convergence: drill-pipe segments and lateral modes per plane.
$B sweep $M --analysis simulate --range N_dp=35:140:4 --set t_run=6 --from 3 "${SWEEP[@]}" --no-plots \
    -o $R/convergence_segments -q
$B sweep $M --analysis simulate --range NM=4:16:7 --set t_run=6 --from 3 "${SWEEP[@]}" --no-plots \
    -o $R/convergence_modes -q

if [[ "${1:-}" == "--update-docs" ]]; then
  D=docs/img/vibration-assisted
  mkdir -p $D
  cp $R/*.png $D/
  cp $R/with_sub/*.png $D/ 2>/dev/null || true
  cp $R/sweep_k_sub/sweep_metrics.png $D/sweep_k_sub.png
  cp $R/sweep_rpm/sweep_metrics.png $D/sweep_rpm.png
fi
echo "Results in $R/; built in $(( built - start )) s, study run in $(( $(date +%s) - built )) s"
