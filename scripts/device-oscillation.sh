#!/usr/bin/env bash
# On the GPU machine's 16 CPU cores (../shared/device/README.md): the inviscid mode-2 drop
# (inputs/validation/oscillating_drop_2d.opts, VALIDATION.md "Flow") at D/h 51.2 in 2D
# (256^2) and its 3D version at D/h 12.8 (64^3, r = R (1 + 0.05 P_2(cos theta))), three
# periods each, 8 ranks each side by side. energy.csv and regions.csv of each run come back.
# Packing: see device-common.sh.
source "$(dirname "$0")/device-common.sh"
opts=/tmp/runtime/extras/inputs/validation/oscillating_drop_2d.opts
timeout 500 mpirun --oversubscribe -n 8 mlsls -options_file $opts -grid_cells 256 -end_time 0.2435 \
  -output_every 4 -output_dir /tmp/drop2d_256 > "$out/drop2d_256_np8.log" 2>&1 &
# 3D: omega^2 = 24 gamma / (R^3 (3 rho_in + 2 rho_out)), period 0.0703 s.
timeout 500 mpirun --oversubscribe -n 8 mlsls -options_file $opts -dim 3 -grid_cells 64 \
  -scene_spheres 0.5,0.5,0.5,0.1 -end_time 0.211 -output_every 2 -output_dir /tmp/drop3d_64 \
  > "$out/drop3d_64_np8.log" 2>&1 &
wait
for run in drop2d_256 drop3d_64; do
  cp /tmp/$run/energy.csv "$out/${run}_energy.csv"
  cp /tmp/$run/regions.csv "$out/${run}_regions.csv"
  tail -1 "$out/${run}_np8.log"
done
