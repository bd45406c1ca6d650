#!/usr/bin/env bash
# The 3D scene files of inputs/ with their flow (on by default), a few steps each on the GPU
# machine's CPU ranks: do they set up and step? One line per scene in $OUT/scenes.txt with
# the exit status, the wall time and the run's last line; each run's log beside it.
#   bash scripts/device-scenes.sh [RANKS] [STEPS] [SECONDS_EACH]
# (pack first: ../shared/device/pack-runtime.sh .device build/bin/mlsls build/bin/mlsls-bench -- inputs)
source "$(dirname "$0")/device-common.sh"
ranks=${1:-16}
steps=${2:-3}
each=${3:-60}
for file in inputs/*_3d.opts; do
  name=$(basename "$file" .opts)
  extra=()
  # rising_bubbles_3d is 256^3; at 128^3 it sets up in the time given to each scene.
  [ "$name" = rising_bubbles_3d ] && extra=(-grid_cells 128)
  start=$(date +%s)
  timeout "$each" mpirun --oversubscribe -n "$ranks" mlsls -options_file "$file" \
    -max_steps "$steps" -output_every 0 -output_dir "/tmp/scenes/$name" "${extra[@]}" \
    >"$out/$name.log" 2>&1
  status=$?
  echo "$name ranks $ranks rc $status $(( $(date +%s) - start )) s: $(tail -1 "$out/$name.log" | cut -c1-220)" |
    tee -a "$out/scenes.txt"
done
