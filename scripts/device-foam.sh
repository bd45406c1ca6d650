#!/usr/bin/env bash
# On the GPU machine's 16 CPU cores (../shared/device/README.md): the soap-film equilibria
# of `mlsls-bench foam` at the resolutions 2 cores here cannot afford, side by side: by
# default the 2D unequal and equal double bubbles at 256^2 on 5 ranks each and the four
# bubbles on 6; or the CASE:RANKS[:RESOLUTION] given (resolution 256 unless given), in 3D
# with DIM=3, e.g.
#   device-foam.sh plateau:16
#   DIM=3 device-foam.sh plateau:8:40 plateau:8:48
# Packing: see device-common.sh.
source "$(dirname "$0")/device-common.sh"
cd /tmp/runtime/extras
dim=${DIM:-2}
runs=("$@")
[ ${#runs[@]} -gt 0 ] || runs=(double_unequal:5 double_equal:5 plateau:6)
for run in "${runs[@]}"; do
  IFS=: read -r c n res <<< "$run"
  res=${res:-256}
  name=foam_${c}_${dim}d_${res}_np$n
  timeout 570 mpirun --oversubscribe -n $n mlsls-bench foam -dim $dim -cases $c -resolutions $res \
    -output_dir /tmp/bf_$name > "$out/$name.txt" 2> "$out/$name.err" &
done
wait
grep -h "" "$out"/foam_*.txt
for f in "$out"/foam_*.err; do echo "== $f"; grep -v "^step" "$f" | tail -5; done
