#!/usr/bin/env bash
# README's test command: set up the environment if needed, then run the CPU test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
export MUJOCO_GL="${MUJOCO_GL:-egl}" OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}" HF_HUB_OFFLINE=1
set +e
# --durations: the slowest tests in every log, since the suite has a 15-minute budget on 2 cores.
.venv/bin/python -m pytest -q --durations=15 "$@"
rc=$?
set -e
# pytest exits 5 when it collected nothing: that is a failure here.
[ "$rc" -eq 5 ] && echo "no tests were collected" >&2
exit "$rc"
