#!/usr/bin/env bash
# Fresh machine -> environment -> record -> train -> evaluate -> report/index.md (CPU-sized).
# Extra arguments go to idagc-report, e.g. `--fresh`, or `--size full --device cuda` for the GPU-sized run.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
export MUJOCO_GL="${MUJOCO_GL:-egl}" OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}" HF_HUB_OFFLINE=1
# --quick first: a later --size in "$@" overrides it.
.venv/bin/idagc-report --quick "$@"
