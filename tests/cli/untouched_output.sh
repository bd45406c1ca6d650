#!/usr/bin/env bash
# untouched_output.sh MPIEXEC... -- MLSLS: a good run, then failing runs into the same
# output directory; the files already written must be byte for byte unchanged and no
# temporary file may be left.
set -u
launcher=()
while [ "$1" != "--" ]; do launcher+=("$1"); shift; done
shift
mlsls=$1
dir=$(mktemp -d)/run
"${launcher[@]}" "$mlsls" -grid_cells 32 -output_dir "$dir" -prescribed_velocity single_vortex \
  -end_time 0.2 >/dev/null || { echo "FAIL: the good run failed"; exit 1; }
before=$(cd "$dir" && find . -type f | sort | xargs md5sum)
for bad in "-dim 4" "-grid_cells 32 -scene primitives -scene_spheres 0.9,0.5,0.3" \
           "-grid_cells 32 -restart $dir/nothing.h5" "-grid_cells 32 -no_such_option 1"; do
  if "${launcher[@]}" "$mlsls" -output_dir "$dir" $bad >/dev/null 2>&1; then
    echo "FAIL: '$bad' succeeded"; exit 1
  fi
done
after=$(cd "$dir" && find . -type f | sort | xargs md5sum)
if [ "$before" != "$after" ]; then
  echo "FAIL: a failed run changed the output directory"; diff <(echo "$before") <(echo "$after"); exit 1
fi
if find "$dir" -name '*.tmp' | grep -q .; then echo "FAIL: temporary files left"; exit 1; fi
echo "ok: $(wc -l <<<"$after") files unchanged after 4 failed runs"
rm -rf "$(dirname "$dir")"
