#!/usr/bin/env bash
# Data-parallel training of ssli on a Slurm cluster (docs/cluster.md): one MPI rank per node with all its cores as shard threads, the
# global batch split over ranks x threads. Submit from the repository root:
#
#   sbatch --nodes=32 tools/cluster/train.slurm
#   sbatch --nodes=32 --export=ALL,STEPS=100000,WIDTH=128,BATCH=32 tools/cluster/train.slurm
#
# The run directory is on a shared file system; rank 0 writes it. A job
# that ends early (time limit, a failed node) is continued by submitting
# the same script with RESUME=1, with any node count.
#SBATCH --job-name=ssli-train
#SBATCH --ntasks-per-node=1
#SBATCH --exclusive
#SBATCH --time=24:00:00
#SBATCH --output=ssli-train-%j.out
set -euo pipefail
TRAIN=${TRAIN:-out/study/train_int/dataset.cache}
VAL=${VAL:-out/study/val_int/dataset.cache}
OUT=${OUT:-runs/cluster}
STEPS=${STEPS:-100000}       # the paper: 100k steps of 32 scenes
DECAY=${DECAY:-93000}        # learning-rate decay step (paper)
WIDTH=${WIDTH:-128}
BATCH=${BATCH:-32}
PRETEXT=${PRETEXT:-none}
SEED=${SEED:-1}
THREADS=${SLURM_CPUS_ON_NODE:-2}
NODES=${SLURM_NNODES:-1}
# One shard per thread, but never more shards than scenes per rank: with 32
# nodes and batches of 32 every rank holds one scene (its threads then run
# the kernels of that one shard).
per_rank=$(( BATCH / NODES > 0 ? BATCH / NODES : 1 ))
SHARDS=$(( per_rank < THREADS ? per_rank : THREADS ))
resume=()
[ "${RESUME:-0}" = 1 ] && resume=(--resume)
# A build made on the oldest node type runs on all of them (the kernels are
# compiled for the build machine's CPU).
srun --mpi=pmix build/bin/ssli train --train="$TRAIN" --val="$VAL" --out="$OUT" \
  --variant=baseline --pretext="$PRETEXT" --net_width="$WIDTH" --batch_size="$BATCH" \
  --epochs=1000 --max_steps="$STEPS" --lr_decay_step="$DECAY" --seed="$SEED" \
  --threads="$THREADS" --shards="$SHARDS" --checkpoint_every=500 --check_replicas_every=1000 "${resume[@]}"
