#!/usr/bin/env bash
# On the GPU machine's 16 CPU cores (../shared/device/README.md): the soap-film equilibria
# of `mlsls-bench foam` at 256^2, the resolution 2 cores here cannot afford (about 6300
# steps each, 0.11 s a step on 2 ranks here), side by side: by default the unequal and equal
# double bubbles on 5 ranks each and the four bubbles on 6; or the CASE:RANKS given, e.g.
#   device-foam.sh plateau:16
# Packing: see device-common.sh.
source "$(dirname "$0")/device-common.sh"
cd /tmp/runtime/extras
runs=("$@")
[ ${#runs[@]} -gt 0 ] || runs=(double_unequal:5 double_equal:5 plateau:6)
for run in "${runs[@]}"; do
  c=${run%:*} n=${run#*:}
  timeout 570 mpirun --oversubscribe -n $n mlsls-bench foam -cases $c -resolutions 256 \
    -output_dir /tmp/bf > "$out/foam_${c}_256_np$n.txt" 2> "$out/foam_${c}_256_np$n.err" &
done
wait
grep -h "" "$out"/foam_*.txt
for f in "$out"/foam_*.err; do echo "== $f"; grep -v "^step" "$f" | tail -5; done
