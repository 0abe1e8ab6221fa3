#!/bin/bash
# LeRobot's lerobot-train and idagc-train-act on ACT's CPU-size flags, side by side (one thread each), 100
# steps on the same recording; prints each run's last logged updt_s and data_s.
#   bash act_step_speed.sh DATASET_ROOT OUT
set -euo pipefail
root=$1 out=$2
flags=(--policy.type=act --policy.pretrained_backbone_weights=null --policy.chunk_size=10 --policy.n_action_steps=1
       --policy.temporal_ensemble_coeff=0.01 --policy.dim_model=128 --policy.n_heads=4 --policy.dim_feedforward=512
       --policy.n_encoder_layers=4 --policy.n_vae_encoder_layers=2 --policy.optimizer_lr=3e-4
       --policy.optimizer_lr_backbone=3e-4 --dataset.repo_id=local/ur5hrc_report --dataset.root="$root"
       --dataset.use_imagenet_stats=false --steps=100 --batch_size=24 --num_workers=0 --save_freq=100 --log_freq=50
       --policy.push_to_hub=false --policy.device=cpu --wandb.enable=false --seed=1000)
mkdir -p "$out"
for command in lerobot-train idagc-train-act; do
  OMP_NUM_THREADS=1 "$command" "${flags[@]}" --output_dir="$out/$command" > "$out/$command.log" 2>&1 &
done
wait
for command in lerobot-train idagc-train-act; do
  echo "$command $(grep -o 'step:100 .*' "$out/$command.log" | grep -o 'updt_s:[^ ]* data_s:[^ ]*')"
done
