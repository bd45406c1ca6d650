#!/usr/bin/env bash
# On the GPU machine's 16 CPU cores (../shared/device/README.md): the Enright deformation of
# issue 4 (T = 3, the whole period) at 64^3, volume change and cost per stage. Packed with
#   ../shared/device/pack-runtime.sh .device build/bin/mlsls build/bin/mlsls-bench -- inputs
set -uo pipefail
out=${OUT:-/tmp/out}
mkdir -p "$out"
tar xf .device/runtime.tar.xz -C /tmp && source /tmp/runtime/env.sh
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
lscpu | grep -E "Model name|^CPU\(s\)" | tee "$out/cpu.txt"
cd /tmp/runtime/extras && timeout "${ENRIGHT_SECONDS:-540}" mpirun --oversubscribe -n 16 \
  mlsls-bench tracking -cases enright -grid_cells "${ENRIGHT_CELLS:-64}" -output_every 0 \
  -output_dir /tmp/bt > "$out/enright_np16.txt" 2>&1
echo "tracking exit $?"; grep -E "^#|^\{" "$out/enright_np16.txt" | tail -5
