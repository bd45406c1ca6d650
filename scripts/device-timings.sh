#!/usr/bin/env bash
# On the GPU machine's 16 CPU cores (../shared/device/README.md): the per-step costs that
# issues 4 and 5 ask for at sizes this 2-core machine cannot run, 10 steps each:
#  1. the 3D four bubbles (inputs/four_bubbles_3d.opts, 128^3) with -flow, -log_view stages;
#  2. Enright's deformation at 100^3 (the benchmark's size) and 128^3 (mlsls-bench tracking).
# Packing: see device-common.sh.
source "$(dirname "$0")/device-common.sh"
inputs=/tmp/runtime/extras/inputs
timeout 240 mpirun --oversubscribe -n 16 mlsls -options_file $inputs/four_bubbles_3d.opts -flow \
  -max_steps 10 -output_every 0 -output_dir /tmp/fb128 -log_view > "$out/four_bubbles_128_np16.log" 2>&1
echo "four bubbles exit $?"; grep -E "^step" "$out/four_bubbles_128_np16.log" | tail -2
cd /tmp/runtime/extras && timeout 240 mpirun --oversubscribe -n 16 mlsls-bench tracking \
  -cases enright -grid_cells 100,128 -max_steps 10 -output_every 0 -output_dir /tmp/bt \
  > "$out/enright_steps_np16.txt" 2>&1
echo "enright exit $?"; grep -E "^#" "$out/enright_steps_np16.txt"
