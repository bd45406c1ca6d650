#!/usr/bin/env bash
# On the GPU machine's 16 CPU cores (../shared/device/README.md), side by side (10 ranks for
# the drops, 6 for the scenes): the inviscid mode-2 drop over six periods in 2D at D/h 6.4,
# 12.8, 25.6 and in 3D at D/h 12.8 (the box [0.25, 0.75]^3 at 32^3), and the 2D liquid-gas
# scenes of inputs/ to their end or the time limit. Everything comes back as one
# $OUT/liquid-gas.tar.gz: each run's log, energy.csv and regions.csv (every 2 steps for the
# drops, first and last for the scenes). Analyse the drops with scripts/mode2_energy.py.
# All at once they load the 16 cores to 2-6 s a step for the scenes; WHAT picks: drops,
# scenes or all.
#   bash scripts/device-liquid-gas.sh [SECONDS] [WHAT]
# (pack first: ../shared/device/pack-runtime.sh .device build/bin/mlsls -- inputs)
source "$(dirname "$0")/device-common.sh"
limit=${1:-540}
what=${2:-all}
inputs=/tmp/runtime/extras/inputs
runs=/tmp/liquid-gas
mkdir -p $runs
run() {  # name ranks options...
  local name=$1 ranks=$2
  shift 2
  (start=$(date +%s)
   timeout "$limit" mpirun --oversubscribe -n "$ranks" mlsls "$@" -output_dir "$runs/$name" \
     > "$runs/$name.log" 2>&1
   status=$?
   echo "$name ranks $ranks rc $status $(( $(date +%s) - start )) s:" \
     "$(tail -1 "$runs/$name.log" | cut -c1-200)" \
     >> "$runs/summary.txt") &
}
if [ "$what" != scenes ]; then
  drop2d="-options_file $inputs/validation/oscillating_drop_2d.opts -end_time 0.5"
  drop2d="$drop2d -output_every 2"
  run drop2d_32 1 $drop2d -grid_cells 32
  run drop2d_64 1 $drop2d -grid_cells 64
  run drop2d_128 4 $drop2d -grid_cells 128
  run drop3d_32 4 -options_file $inputs/validation/oscillating_drop_3d.opts -grid_cells 32 \
    -domain_lower 0.25,0.25,0.25 -domain_upper 0.75,0.75,0.75 -output_every 2
fi
if [ "$what" != drops ]; then
  run life_cycle_2d 1 -options_file $inputs/life_cycle_of_a_bubble_2d.opts -output_every 0
  run droplet_and_bubbles_2d 2 -options_file $inputs/droplet_and_bubbles_2d.opts \
    -scene_sphere_file $inputs/droplet_and_bubbles_2d.csv -output_every 0
  run bubbles_on_tank_2d 1 -options_file $inputs/bubbles_on_tank_with_interfacial_flow_2d.opts \
    -output_every 0
  run merging_bubbles_2d 1 -options_file $inputs/merging_bubbles_2d.opts -output_every 0
  run jet_on_bubbles_2d 1 -options_file $inputs/jet_on_bubbles_2d.opts -output_every 0
fi
wait
cat $runs/summary.txt | tee "$out/summary.txt"
# Runs stopped before their first output have no csv files.
(cd $runs && tar czf "$out/liquid-gas.tar.gz" summary.txt *.log \
   $(ls */energy.csv */regions.csv 2>/dev/null))
