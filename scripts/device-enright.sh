#!/usr/bin/env bash
# On the GPU machine's 16 CPU cores (../shared/device/README.md): the Enright deformation of
# issue 4 (T = 3, the whole period) at 64^3, volume change and cost per stage. Packing: see
# device-common.sh.
source "$(dirname "$0")/device-common.sh"
cd /tmp/runtime/extras && timeout "${ENRIGHT_SECONDS:-540}" mpirun --oversubscribe -n 16 \
  mlsls-bench tracking -cases enright -grid_cells "${ENRIGHT_CELLS:-64}" -output_every 0 \
  -output_dir /tmp/bt > "$out/enright_np16.txt" 2>&1
echo "tracking exit $?"; grep -E "^#|^\{" "$out/enright_np16.txt" | tail -5
