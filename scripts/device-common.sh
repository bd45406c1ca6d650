# Sourced by the scripts/device-*.sh runs on the GPU machine (../shared/device/README.md):
# unpacks the runtime packed with
#   ../shared/device/pack-runtime.sh .device build/bin/mlsls build/bin/mlsls-bench -- inputs
# puts mlsls on the PATH, lets Open MPI run as root, records the CPU, and sets $out.
set -uo pipefail
out=${OUT:-/tmp/out}
mkdir -p "$out"
tar xf .device/runtime.tar.xz -C /tmp && source /tmp/runtime/env.sh
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
lscpu | grep -E "Model name|^CPU\(s\)" | tee "$out/cpu.txt"
