#!/bin/bash
# WritingAssist success of an arm's curve checkpoints (the report's lerobot-eval command, 50 episodes from
# env seed 100000), one evaluation at a time.   usage: wa_curve.sh ARM_OUT OUT STEP [STEP ...]
arm=$1; dest=$2; shift 2
for step in "$@"; do for run in idagc idagc_seed_1001 idagc_seed_1002; do
  out=$dest/eval/${run}_${step}
  [ -f $out/eval_info.json ] && continue
  rm -rf $out
  MUJOCO_GL=egl OMP_NUM_THREADS=1 HF_HUB_OFFLINE=1 lerobot-eval --policy.path=$arm/train/$run/checkpoints/$step/pretrained_model \
    --env.type=ur5_hrc --env.task=WritingAssist-v0 --env.image_size=64 --eval.n_episodes=50 --eval.batch_size=10 \
    --eval.use_async_envs=false --policy.device=cpu --seed=100000 --output_dir=$out > $dest/${run}_${step}.log 2>&1
  echo "$run $step rc=$?"
done; done
