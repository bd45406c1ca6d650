#!/usr/bin/env bash
# On the GPU machine's 16 CPU cores (../shared/device/README.md): the pressure solver table
# of issue 5 (set-up and solve at 64^3 and 128^3, density ratio 1000, each preconditioner)
# and the tracking cost per stage of the Enright deformation at 100^3 (first 20 steps).
# Packing: see device-common.sh.
source "$(dirname "$0")/device-common.sh"
timeout 300 mpirun --oversubscribe -n 16 mlsls-bench pressure -grid_cells 64,128 -dim 3 \
  > "$out/pressure_np16.txt" 2>&1
echo "pressure exit $?"; grep -v "^{" "$out/pressure_np16.txt" | tail -12
cd /tmp/runtime/extras && timeout 240 mpirun --oversubscribe -n 16 mlsls-bench tracking \
  -cases enright -grid_cells 100 -max_steps 20 -output_every 0 -output_dir /tmp/bt \
  > "$out/enright100_np16.txt" 2>&1
echo "tracking exit $?"; grep "^#" "$out/enright100_np16.txt"
