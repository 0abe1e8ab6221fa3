"""IDAGC policy plugin for LeRobot (`--policy.type=idagc`).

Importing the package registers the config (`idagc`) and the processor step (`idagc_task_embedding`),
which LeRobot needs before loading a saved policy. It changes nothing else in LeRobot: the LeRobot
workarounds (lerobot_compat.py) apply where an IDAGC config is built.
"""

from .configuration_idagc import ActingConfig, ExtrasConfig, IDAGCConfig
from .modeling_idagc import IDAGCPolicy
from .processor_idagc import TaskEmbeddingProcessorStep, make_idagc_pre_post_processors

__all__ = ["ActingConfig", "ExtrasConfig", "IDAGCConfig", "IDAGCPolicy", "TaskEmbeddingProcessorStep",
           "make_idagc_pre_post_processors"]
