#!/usr/bin/env bash
# On the GPU machine's 16 CPU cores (../shared/device/README.md): the Enright deformation of
# issue 4 (T = 3, the whole period) at ENRIGHT_CELLS^3 (64), in legs of ENRIGHT_SECONDS
# (540) that fit one device call: each leg continues from the newest checkpoint under
# .device-run/enright (kept on the machine between calls while it stays warm) and copies
# the log, regions.csv and the newest checkpoint to $OUT. PETSc's -log_view gives the time
# of each stage. Packing: see device-common.sh.
source "$(dirname "$0")/device-common.sh"
cells=${ENRIGHT_CELLS:-64}
run_dir=$PWD/.device-run/enright_$cells
mkdir -p "$run_dir"
last=$(ls "$run_dir"/checkpoint_*.h5 2>/dev/null | sort | tail -1)
restart=()
[ -n "$last" ] && restart=(-restart "$last") && echo "continuing from $last"
leg=$(ls "$run_dir"/log_*.txt 2>/dev/null | wc -l)
cd /tmp/runtime/extras && timeout "${ENRIGHT_SECONDS:-540}" mpirun --oversubscribe -n 16 \
  mlsls -options_file inputs/validation/enright_3d.opts -grid_cells "$cells" \
  -output_every 100 -checkpoint_every 25 -output_dir "$run_dir" -tracking_monitor \
  -log_view "${restart[@]}" > "$run_dir/log_$leg.txt" 2>&1
echo "enright exit $?"
cp "$run_dir/log_$leg.txt" "$run_dir/regions.csv" "$out/"
grep "^step" "$run_dir/log_$leg.txt" | tail -2
newest=$(ls "$run_dir"/checkpoint_*.h5 2>/dev/null | sort | tail -1)
[ -n "$newest" ] && cp "$newest" "$out/" && ls -la "$newest"
