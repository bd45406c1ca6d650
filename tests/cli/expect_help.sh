#!/usr/bin/env bash
# expect_help.sh COMMAND...: COMMAND (mlsls -help) exits 0 and lists each option the issue
# names, with its unit where it has one.
set -u
output=$("$@" 2>&1)
status=$?
[ "$status" -eq 0 ] || { echo "FAIL: -help exited $status"; echo "$output"; exit 1; }
missing=0
for pattern in "-dim " "-grid_cells " "-domain_lower .*\(m\)" "-domain_upper .*\(m\)" \
               "-end_time .*\(s\)" "-max_steps " "-cfl " "-gravity .*\(m/s\^2\)" \
               "-liquid_density .*\(kg/m\^3\)" "-gas_density .*\(kg/m\^3\)" \
               "-surface_tension .*\(N/m\)" "-output_dir " "-output_every " \
               "-checkpoint_every " "-restart " "-scene " "-scene_sphere_file " \
               "-tracking_monitor"; do
  if ! grep -Eq -- "$pattern" <<<"$output"; then
    echo "FAIL: -help does not list '$pattern'"
    missing=1
  fi
done
[ "$missing" -eq 0 ] && echo "ok: -help lists every option with its unit"
exit "$missing"
