#!/usr/bin/env bash
# run_paraview_check.sh PVPYTHON SCRIPT DIR LAUNCHER... MLSLS
set -eu
pvpython=$1 script=$2 dir=$3
shift 3
if [ -z "$pvpython" ] || [ ! -x "$pvpython" ]; then
  echo "pvpython not found (apt-get install paraview python3-paraview): skipped"
  exit 77
fi
rm -rf "$dir"
# Four bubbles on 48^2, 12 steps of the single vortex, output every 4 steps: 4 time steps.
"$@" -grid_cells 48 -prescribed_velocity single_vortex -max_steps 12 -output_every 4 \
  -output_dir "$dir"
# The script gets the output directory.
"$pvpython" --force-offscreen-rendering "$script" "$dir"
