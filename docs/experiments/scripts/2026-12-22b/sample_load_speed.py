"""Milliseconds per LeRobotDataset sample with IDAGC's delta timestamps (the quick size's config), with
whichever plugin PYTHONPATH names; 280 random frames after 20 of warm-up, 1 thread.

    PYTHONPATH=W:W/envs:W/bench python sample_load_speed.py DATASET_ROOT
"""
import sys
import time

import numpy as np
import torch
from lerobot.configs.types import FeatureType
from lerobot.datasets.factory import resolve_delta_timestamps
from lerobot.datasets.lerobot_dataset import LeRobotDataset, LeRobotDatasetMetadata
from lerobot.utils.feature_utils import dataset_to_policy_features

import lerobot_policy_idagc
from idagc_bench.sizes import QUICK
from lerobot_policy_idagc import IDAGCConfig

torch.set_num_threads(1)
root = sys.argv[1]
meta = LeRobotDatasetMetadata("local/ur5hrc_report", root=root)
config = IDAGCConfig(device="cpu", **QUICK.overrides["idagc"])
features = dataset_to_policy_features(meta.features)
config.output_features = {k: f for k, f in features.items() if f.type is FeatureType.ACTION}
config.input_features = {k: f for k, f in features.items() if k not in config.output_features and k.startswith("observation.")}
dataset = LeRobotDataset("local/ur5hrc_report", root=root, delta_timestamps=resolve_delta_timestamps(config, meta))
frames = np.random.default_rng(0).integers(0, len(dataset), 300)
for i in frames[:20]:
    dataset[int(i)]
start = time.perf_counter()
for i in frames[20:]:
    dataset[int(i)]
print(lerobot_policy_idagc.__file__, f"{1000 * (time.perf_counter() - start) / 280:.1f} ms/sample")
