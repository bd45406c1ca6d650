#!/bin/bash
# Continue a run from its newest checkpoint. Usage: sbatch jobs/restart_mlsls.sh OPTIONS DIR
#SBATCH --job-name=mlsls-restart
#SBATCH --nodes=1
#SBATCH --ntasks-per-node=16
#SBATCH --time=04:00:00
set -euo pipefail
options=${1:?options file}
output=${2:?output directory of the run}
latest=$(ls "$output"/checkpoint_*.h5 | sort | tail -1)
srun build/bin/mlsls -options_file "$options" -output_dir "$output" -restart "$latest" \
  -checkpoint_every 100
