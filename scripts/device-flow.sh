#!/usr/bin/env bash
# On the GPU machine's 16 CPU cores (../shared/device/README.md): issue 5's flow figures.
#  1. The 3D four bubbles (inputs/four_bubbles_3d.opts, 128^3) with -flow, 10 steps on 16
#     ranks, per-stage times from -log_view.
#  2. The inviscid mode-2 drop (inputs/validation/oscillating_drop_2d.opts) at D/h 25.6 and
#     51.2 (128^2, 256^2), three periods, 8 ranks each side by side: energy.csv per run.
# Packing: see device-common.sh.
source "$(dirname "$0")/device-common.sh"
inputs=/tmp/runtime/extras/inputs
timeout 200 mpirun --oversubscribe -n 16 mlsls -options_file $inputs/four_bubbles_3d.opts -flow \
  -max_steps 10 -output_every 0 -output_dir /tmp/fb128 -log_view > "$out/four_bubbles_128_np16.log" 2>&1
echo "four bubbles exit $?"; grep -E "^step" "$out/four_bubbles_128_np16.log" | tail -2
for cells in 128 256; do
  timeout 330 mpirun --oversubscribe -n 8 mlsls -options_file $inputs/validation/oscillating_drop_2d.opts \
    -grid_cells $cells -end_time 0.2435 -output_every 2 -output_dir /tmp/drop_$cells \
    > "$out/drop_${cells}_np8.log" 2>&1 &
done
wait
for cells in 128 256; do
  cp /tmp/drop_$cells/energy.csv "$out/drop_${cells}_energy.csv"
  cp /tmp/drop_$cells/regions.csv "$out/drop_${cells}_regions.csv"
  tail -1 "$out/drop_${cells}_np8.log"
done
