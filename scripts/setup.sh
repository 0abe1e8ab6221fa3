#!/usr/bin/env bash
# Creates .venv with Python 3.12 and installs the policy, the simulator and the bench (editable) with their pinned LeRobot.
# Idempotent: re-running only reinstalls when the project files changed.
# --libero: then also .venv-libero for LeRobot's LIBERO env, offline (scripts/setup_libero.sh says why a venv of its own).
set -euo pipefail
cd "$(dirname "$0")/.."

libero=false
for arg in "$@"; do
  case "$arg" in
    --libero) libero=true ;;
    *) echo "usage: $0 [--libero]" >&2; exit 2 ;;
  esac
done

find_python312() {
  if command -v python3.12 >/dev/null 2>&1 && python3.12 -c 'import sys; assert sys.version_info[:2] == (3, 12)' 2>/dev/null; then
    echo python3.12; return
  fi
  if command -v pyenv >/dev/null 2>&1; then
    local v
    v=$(pyenv versions --bare 2>/dev/null | grep -E '^3\.12(\.[0-9]+)?$' | sort -V | tail -n 1 || true)
    if [ -n "$v" ]; then echo "env PYENV_VERSION=$v python3.12"; return; fi
  fi
  return 1
}

if [ ! -x .venv/bin/python ]; then
  py=$(find_python312) || {
    echo "error: Python 3.12 is required (LeRobot 0.6.1 needs >= 3.12) and none was found." >&2
    echo "Install it, e.g. 'pyenv install 3.12' or your system's python3.12 package, then re-run $0." >&2
    exit 1
  }
  echo "creating .venv with: $py"
  $py -m venv .venv
fi

stamp=.venv/.installed-$(cat pyproject.toml envs/pyproject.toml bench/pyproject.toml | sha1sum | cut -c1-12)
if [ ! -f "$stamp" ]; then
  .venv/bin/python -m pip install -q --upgrade pip
  # One pip command for all three: a later separate install would move huggingface_hub past LeRobot's pin.
  .venv/bin/python -m pip install -q -e ./envs -e ./bench -e '.[test]'
  rm -f .venv/.installed-*
  touch "$stamp"
fi
echo "environment ready: $(.venv/bin/python --version), lerobot $(.venv/bin/python -c 'import importlib.metadata as m; print(m.version("lerobot"))')"
if [ "$libero" = true ]; then bash scripts/setup_libero.sh; fi
