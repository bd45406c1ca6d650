#!/usr/bin/env bash
# On the GPU machine (../shared/device/README.md): the tracking's MLS fits on the GPU
# (-mls_backend gpu) against the CPU. The GPU tests (test_mls Gpu.*, test_tracking
# Tracking.GpuFitsGiveTheCpusLevelSets), then the 3D four bubbles
# (inputs/four_bubbles_3d.opts) for a few steps at 64^3 and 128^3, CPU and GPU, on 1 and 16
# ranks (also 4 with ALL=1; the ranks share the one card), the 2D default scene and the 2D
# mode-2 drop (liquid-gas: the settle's kappa_ss fits) for 200 steps on 1 rank, with
# -log_view's stage and event times, and the curvature benchmark on both backends. Everything comes back as
# $OUT/gpu-tracking.tar.gz; summary.txt lists each run's time per stage. Packed beforehand with
#   ../shared/device/pack-runtime.sh .device build/bin/mlsls build/bin/mlsls-bench \
#     build/bin/test_mls build/bin/test_tracking -- inputs
#   [ONLY_2D=1] [ALL=1] bash scripts/device-gpu-tracking.sh [SECONDS_PER_RUN]
source "$(dirname "$0")/device-common.sh"
limit=${1:-150}
final=$out  # everything comes back as one $OUT/gpu-tracking.tar.gz
out=/tmp/gpu-tracking
mkdir -p $out
cp "$final/cpu.txt" $out/
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader | tee "$out/card.txt"
test_mls --gtest_filter='Gpu.*' > "$out/test_mls_gpu.txt" 2>&1; echo "test_mls Gpu.* rc $?" | tee -a "$out/summary.txt"
test_tracking --gtest_filter='*Gpu*' > "$out/test_tracking_gpu.txt" 2>&1
echo "test_tracking Gpu rc $?" | tee -a "$out/summary.txt"
grep -E "GPU against CPU|OK|FAILED|SKIPPED" "$out/test_tracking_gpu.txt" | tee -a "$out/summary.txt"
inputs=/tmp/runtime/extras/inputs
bench() {  # name ranks cells steps backend [input]
  local name=$1 ranks=$2 cells=$3 steps=$4 backend=$5 input=${6:-four_bubbles_3d.opts} start
  start=$(date +%s)
  timeout "$limit" mpirun --oversubscribe -n "$ranks" mlsls -options_file "$inputs/$input" \
    -grid_cells "$cells" -max_steps "$steps" -output_every 0 -output_dir "/tmp/$name" \
    -mls_backend "$backend" -log_view > "$out/$name.txt" 2>&1
  local status=$?
  {
    echo "== $name: $ranks ranks, ${cells}^3, $steps steps, $backend, rc $status, $(( $(date +%s) - start )) s"
    grep -E "^step" "$out/$name.txt" | tail -2 | cut -c1-160
    grep -E "^ *[0-9]+: *(setup|particles_to_grid|grid_to_particles|advect_velocity|projection|advect_particles):" \
      "$out/$name.txt" | awk '{print "   ", $2, $3}'
    grep -E "^(MLSFitBatch|MLSGpuUpload|SettlePass|Reseed|RemoveCrowded) " "$out/$name.txt" |
      awk '{print "     event", $1, $4}'
  } | tee -a "$out/summary.txt"
}
bench default2d_np1_cpu 1 128 200 cpu four_bubbles_2d.opts
bench default2d_np1_gpu 1 128 200 gpu four_bubbles_2d.opts
bench drop2d_np1_cpu 1 128 200 cpu validation/oscillating_drop_2d.opts
bench drop2d_np1_gpu 1 128 200 gpu validation/oscillating_drop_2d.opts
for backend in cpu gpu; do  # fit_and_project_batch(_gpu): the same digits on both
  timeout "$limit" mlsls-bench curvature -dims 2,3 -d_over_h_2d 12.8,25.6 -d_over_h_3d 12.8,25.6 \
    -samples_2d 100 -samples_3d 10 -backend $backend > "$out/curvature_$backend.txt" 2>&1
  echo "curvature bench $backend rc $?" | tee -a "$out/summary.txt"
done
figures() { grep -o '"rms_rel_err":.*"failed":[0-9]*' "$1"; }
cmp <(figures "$out/curvature_cpu.txt") <(figures "$out/curvature_gpu.txt") >> "$out/summary.txt" 2>&1 &&
  echo "curvature bench: cpu and gpu print the same figures" | tee -a "$out/summary.txt"
if [ "${ONLY_2D:-0}" != 1 ]; then  # ONLY_2D=1: the 2D runs and the benchmark only
  bench fb64_np1_cpu 1 64 4 cpu
  bench fb64_np1_gpu 1 64 4 gpu
  bench fb64_np16_cpu 16 64 4 cpu
  bench fb64_np16_gpu 16 64 4 gpu
  bench fb128_np16_cpu 16 128 3 cpu
  bench fb128_np16_gpu 16 128 3 gpu
  [ "${ALL:-0}" = 1 ] && bench fb128_np4_gpu 4 128 3 gpu
fi
tar czf "$final/gpu-tracking.tar.gz" -C /tmp gpu-tracking
