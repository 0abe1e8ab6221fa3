"""LIBERO through LeRobot's own `libero` env: a privileged-state scripted controller, a recorder that writes a
LeRobotDataset with the features LeRobot's libero env gives a policy, and a screen of the tasks it solves.

Needs the optional install (`bash scripts/setup.sh --libero`, venv `.venv-libero`); nothing here is imported by
the rest of the bench, so `idagc-report` works without LIBERO. Entry: `python -m idagc_bench.libero --help`.
"""

INSTALL_HINT = ("LIBERO is not installed in this Python: run `bash scripts/setup.sh --libero` and use "
                ".venv-libero/bin/python (its own venv: LeRobot's libero extra pins an older MuJoCo).")
