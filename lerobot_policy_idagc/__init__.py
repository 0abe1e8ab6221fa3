"""IDAGC policy plugin for LeRobot (`--policy.type=idagc`).

Importing the package registers the config (`idagc`) and the processor step
(`idagc_task_embedding`), which LeRobot needs before loading a saved policy, and
makes LeRobot's action-chunk reads column-only (dataset_query.py).
"""

from . import dataset_query

from .configuration_idagc import IDAGCConfig
from .modeling_idagc import IDAGCPolicy
from .processor_idagc import TaskEmbeddingProcessorStep, make_idagc_pre_post_processors

dataset_query.install()

__all__ = ["IDAGCConfig", "IDAGCPolicy", "TaskEmbeddingProcessorStep", "make_idagc_pre_post_processors"]
