#!/usr/bin/env bash
# On the GPU machine's 16 CPU cores (../shared/device/README.md): the inviscid mode-2 drop
# in 3D at D/h 12.8 (inputs/validation/oscillating_drop_3d.opts, 64^3, three periods) on 12
# ranks, and in 2D at D/h 51.2 (oscillating_drop_2d.opts at 256^2, three periods) on 4 ranks
# beside it. energy.csv and regions.csv of each run come back. Packing: see device-common.sh.
source "$(dirname "$0")/device-common.sh"
inputs=/tmp/runtime/extras/inputs/validation
timeout 540 mpirun --oversubscribe -n 12 mlsls -options_file $inputs/oscillating_drop_3d.opts \
  -output_dir /tmp/drop3d_64 > "$out/drop3d_64_np12.log" 2>&1 &
timeout 540 mpirun --oversubscribe -n 4 mlsls -options_file $inputs/oscillating_drop_2d.opts \
  -grid_cells 256 -end_time 0.2435 -output_every 4 -output_dir /tmp/drop2d_256 \
  > "$out/drop2d_256_np4.log" 2>&1 &
wait
for run in drop3d_64:np12 drop2d_256:np4; do
  name=${run%%:*}
  cp /tmp/$name/energy.csv "$out/${name}_energy.csv"
  cp /tmp/$name/regions.csv "$out/${name}_regions.csv"
  tail -2 "$out/${name}_${run##*:}.log"
done
