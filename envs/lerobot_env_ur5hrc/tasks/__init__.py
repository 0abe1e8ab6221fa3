"""One module per task; TASKS maps the gym id's task name to its class."""

from .base import MODE_AUTONOMOUS, MODE_PHYSICAL, MODE_REMOTE, Task
from .guided_place import GuidedPlace
from .phri_obstacle import PHRIObstacle
from .remote_handover import RemoteHandover

TASKS: dict[str, type[Task]] = {cls.name: cls for cls in (PHRIObstacle, RemoteHandover, GuidedPlace)}


def make_task(name: str) -> Task:
    if name not in TASKS:
        raise ValueError(f"unknown task {name!r}; valid tasks: {sorted(TASKS)}")
    return TASKS[name]()


__all__ = ["MODE_AUTONOMOUS", "MODE_PHYSICAL", "MODE_REMOTE", "TASKS", "Task", "make_task"]
