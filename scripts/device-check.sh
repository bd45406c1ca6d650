#!/usr/bin/env bash
# On the GPU machine (see ../shared/device/README.md): the GPU tests and the MLS throughput
# benchmark, CPU and GPU, results under $OUT. Packed beforehand with
#   ../shared/device/pack-runtime.sh .device build/bin/mlsls build/bin/mlsls-bench \
#     build/bin/test_mls build/bin/test_grid build/bin/test_scene -- inputs
set -uo pipefail
out=${OUT:-/tmp/out}
mkdir -p "$out"
tar xf .device/runtime.tar.xz -C /tmp && source /tmp/runtime/env.sh
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader | tee "$out/card.txt"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
test_mls 2>&1 | tee "$out/test_mls.txt" | grep -E "Gpu|PASSED|FAILED|SKIPPED"
for n in 1 4; do
  mpirun --oversubscribe -n $n test_grid > "$out/test_grid_np$n.txt" 2>&1 && echo "test_grid np$n ok" || echo "test_grid np$n FAILED"
  mpirun --oversubscribe -n $n test_scene > "$out/test_scene_np$n.txt" 2>&1 && echo "test_scene np$n ok" || echo "test_scene np$n FAILED"
done
mpirun --oversubscribe -n 16 mlsls -output_dir /tmp/default16 > "$out/mlsls_default_np16.txt" 2>&1 && echo "mlsls default scene np16 ok" || echo "mlsls default np16 FAILED"
for backend in cpu gpu; do
  mlsls-bench curvature -dims 2,3 -d_over_h_2d 12.8,25.6,51.2,102.4 -d_over_h_3d 12.8,25.6,51.2 \
    -normal_noise 0 -samples_2d 200 -samples_3d 20 -backend $backend > "$out/curvature_$backend.txt" 2>&1
  grep "^#" "$out/curvature_$backend.txt" | sed "s/^/$backend /"
done
