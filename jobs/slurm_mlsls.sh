#!/bin/bash
# Slurm job for an mlsls scene. Usage: sbatch jobs/slurm_mlsls.sh inputs/four_bubbles_3d.opts run1
#SBATCH --job-name=mlsls
#SBATCH --nodes=1
#SBATCH --ntasks-per-node=16
#SBATCH --time=04:00:00
#SBATCH --output=mlsls-%j.log
set -euo pipefail
options=${1:?options file}
output=${2:-run-$SLURM_JOB_ID}
srun build/bin/mlsls -options_file "$options" -output_dir "$output" -checkpoint_every 100 -log_view
