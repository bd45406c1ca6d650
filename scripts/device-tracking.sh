#!/usr/bin/env bash
# On the GPU machine's 16 CPU cores (see ../shared/device/README.md): the 3D Enright
# deformation at 100^3 to T = 3 (VALIDATION.md "Geometry"), too long for a laptop. Packed with
#   ../shared/device/pack-runtime.sh .device build/bin/mlsls build/bin/mlsls-bench -- inputs
# Results (log with per-stage -log_view, regions.csv) under $OUT, even when cut short.
set -uo pipefail
out=${OUT:-/tmp/out}
ranks=${RANKS:-16}
cells=${CELLS:-100}
limit=${LIMIT:-540}
mkdir -p "$out"
tar xf .device/runtime.tar.xz -C /tmp && source /tmp/runtime/env.sh
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
lscpu | grep -E "Model name|^CPU\(s\)" | tee "$out/cpu.txt"
run_dir=/tmp/enright_$cells
timeout "$limit" mpirun --oversubscribe -n "$ranks" mlsls \
  -options_file /tmp/runtime/extras/inputs/validation/enright_3d.opts -grid_cells "$cells" \
  -output_dir "$run_dir" -output_every 50 -checkpoint_every 0 -tracking_monitor -log_view \
  > "$out/enright_${cells}_np$ranks.log" 2>&1
echo "exit $?" | tee -a "$out/enright_${cells}_np$ranks.log"
cp "$run_dir/regions.csv" "$out/enright_${cells}_np${ranks}_regions.csv" 2>/dev/null
grep -E "^step" "$out/enright_${cells}_np$ranks.log" | tail -3
awk -F, '$3 == 1 {print "volume", $1, $2, $5}' "$out/enright_${cells}_np${ranks}_regions.csv" | sed -n '1p;$p'
