"""One module per task; TASKS maps the gym id's task name to its class."""

import inspect

from .base import MODE_AUTONOMOUS, MODE_PHYSICAL, MODE_REMOTE, Task
from .guided_place import GuidedPlace
from .phri_obstacle import PHRIObstacle
from .remote_handover import RemoteHandover
from .writing_assist import WritingAssist

TASKS: dict[str, type[Task]] = {cls.name: cls for cls in (PHRIObstacle, RemoteHandover, GuidedPlace, WritingAssist)}


def make_task(name: str, options: dict | None = None) -> Task:
    """The task `name`, built with its `options` (keyword arguments of its class, e.g. WritingAssist's letters)."""
    if name not in TASKS:
        raise ValueError(f"unknown task {name!r}; valid tasks: {sorted(TASKS)}")
    cls, options = TASKS[name], dict(options or {})
    try:
        inspect.signature(cls).bind(**options)
    except TypeError as err:
        accepted = list(inspect.signature(cls).parameters)
        raise ValueError(
            f"task {name!r} takes the options {accepted or 'none'}, got {sorted(options)} ({err})"
        ) from None
    return cls(**options)


__all__ = ["MODE_AUTONOMOUS", "MODE_PHYSICAL", "MODE_REMOTE", "TASKS", "Task", "WritingAssist", "make_task"]
