#!/usr/bin/env bash
# Data-parallel training on a Slurm cluster (README "Scaling"): one zoo
# rank per task, two per 2-core node. Submit from the repository root
# (built, on a shared file system):
#   sbatch --nodes=8 scripts/slurm-train.sh configs/models/rhino.toml configs/datasets/highd.toml
# Extra arguments go to zoo train (--out DIR, --set ..., --profile P).
#SBATCH --job-name=zoo-train
#SBATCH --ntasks-per-node=2
#SBATCH --cpus-per-task=1
set -euo pipefail
model=${1:?usage: sbatch scripts/slurm-train.sh MODEL.toml DATASET.toml [zoo train options]}
data=${2:?usage: sbatch scripts/slurm-train.sh MODEL.toml DATASET.toml [zoo train options]}
shift 2
MASTER_ADDR=$(scontrol show hostnames "$SLURM_JOB_NODELIST" | head -n 1)
export MASTER_ADDR MASTER_PORT=${MASTER_PORT:-29500} WORLD_SIZE=$SLURM_NTASKS
# Each task learns its rank from Slurm; rank 0 writes the outputs.
srun bash -c 'RANK=$SLURM_PROCID LOCAL_RANK=$SLURM_LOCALID exec build/bin/zoo train "$@" --threads 1 --quiet' \
  zoo "$model" --data "$data" "$@"
