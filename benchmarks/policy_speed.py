"""Speed, size and memory of IDAGC beside LeRobot's ACT, on the same data, in one run.

For each policy (default configs; ACT with `pretrained_backbone_weights=None`, there is no
offline ImageNet download), in its own subprocess so peak memory is its own:
  - train samples/s: forward + backward + AdamW step on preprocessed batches of equal size,
  - select_action latency (batch 1, two 128 px views, after preprocessing): p50/p99 over a
    run of calls (IDAGC ensembles, so every call runs the network; ACT pops its 100-action
    queue) and over chunk refreshes (the policy reset before each call, so each one runs it),
  - parameter count, FLOPs of one network call at batch 1 (matmuls and convolutions, as
    torch's FlopCounterMode counts them), peak resident memory (and its increase over the
    bare imports).

Data: a LeRobotDataset following docs/data_contract.md (--dataset-root, --repo-id), or, by
default, random tensors of the contract's shapes. Prints a JSON object, then a table.

    python benchmarks/policy_speed.py [--dataset-root DIR --repo-id ID] [--batch-size 8]
        [--train-steps 10] [--latency-calls 60] [--threads 1]
"""

import argparse
import json
import resource
import subprocess
import sys
import time

import numpy as np
import torch
from torch.utils.flop_counter import FlopCounterMode
from tqdm import tqdm

CONTRACT = {  # key -> shape, docs/data_contract.md
    "observation.images.front": (3, 128, 128),
    "observation.images.wrist": (3, 128, 128),
    "observation.state": (13,),
    "observation.force": (50, 6),
    "observation.motion": (50, 6),
    "observation.human": (50, 6),
}
ACTION_DIM, T_FUT = 7, 100
TASK = "place the plug in the slot the human shows"


def make_config(name: str):
    if name == "idagc":
        from lerobot_policy_idagc import IDAGCConfig

        return IDAGCConfig(device="cpu")
    from lerobot.policies.act.configuration_act import ACTConfig

    return ACTConfig(pretrained_backbone_weights=None, device="cpu")


def random_contract_data(batch_size: int, chunk: int) -> tuple[dict, dict, dict]:
    """(features, stats, raw batch) of the contract's shapes; images in [0, 1]."""
    from lerobot.configs.types import FeatureType, PolicyFeature

    gen = torch.Generator().manual_seed(0)
    batch = {}
    for key, shape in CONTRACT.items():
        batch[key] = torch.rand(batch_size, *shape, generator=gen) if "images" in key else \
            torch.randn(batch_size, *shape, generator=gen)
    batch["action"] = torch.randn(batch_size, chunk, ACTION_DIM, generator=gen)
    batch["action_is_pad"] = torch.zeros(batch_size, chunk, dtype=torch.bool)
    batch["intent.future"] = torch.randn(batch_size, T_FUT, 6, generator=gen)
    batch["intent.future_mask"] = torch.ones(batch_size, T_FUT)
    batch["intent.mode"] = torch.randint(0, 3, (batch_size,), generator=gen)
    batch["task"] = [TASK] * batch_size
    features = {k: PolicyFeature(FeatureType.VISUAL if "images" in k else FeatureType.STATE, s)
                for k, s in CONTRACT.items()}
    features["action"] = PolicyFeature(FeatureType.ACTION, (ACTION_DIM,))
    stats = {}
    for key in [*CONTRACT, "action", "intent.future"]:
        if "images" in key:
            stats[key] = {"mean": torch.full((3, 1, 1), 0.5), "std": torch.full((3, 1, 1), 0.25)}
        else:  # per last axis, as LeRobot computes them
            flat = batch[key].reshape(-1, batch[key].shape[-1])
            stats[key] = {"mean": flat.mean(0), "std": flat.std(0)}
    return features, stats, batch


def dataset_data(root: str, repo_id: str, batch_size: int, action_indices: list[int]) -> tuple[dict, dict, dict]:
    from lerobot.datasets.lerobot_dataset import LeRobotDataset, LeRobotDatasetMetadata
    from lerobot.utils.feature_utils import dataset_to_policy_features

    fps = LeRobotDatasetMetadata(repo_id, root=root).fps
    dataset = LeRobotDataset(repo_id, root=root, delta_timestamps={"action": [i / fps for i in action_indices]})
    loader = torch.utils.data.DataLoader(dataset, batch_size=batch_size, shuffle=True,
                                         generator=torch.Generator().manual_seed(0))
    batch = next(iter(loader))
    for key in dataset.meta.camera_keys:
        batch[key] = batch[key].float() / 255.0 if batch[key].dtype == torch.uint8 else batch[key]
    return dataset_to_policy_features(dataset.meta.features), dataset.meta.stats, batch


def select_action_ms(policy, obs: dict, calls: int, refresh: bool, desc: str) -> list[float]:
    """Per-call select_action times; refresh=True resets first (untimed), so every call runs the network."""
    policy.eval()
    policy.reset()
    times = []
    for call in tqdm(range(calls + 5), desc=desc, unit="call", file=sys.stderr):
        if refresh:
            policy.reset()
        start = time.perf_counter()
        policy.select_action(obs)
        if call >= 5:  # warm-up calls excluded
            times.append(1000 * (time.perf_counter() - start))
    return times


def policy_and_batch(config, features: dict, stats: dict, raw: dict):
    """The policy of `config` for these features (action out, the rest in), its preprocessor, and `raw`
    through it."""
    from lerobot.configs.types import FeatureType
    from lerobot.policies.factory import get_policy_class, make_pre_post_processors

    config.output_features = {k: f for k, f in features.items() if f.type is FeatureType.ACTION}
    config.input_features = {k: f for k, f in features.items() if k not in config.output_features}
    policy = get_policy_class(config.type)(config, dataset_stats=stats)
    pre, _ = make_pre_post_processors(config, dataset_stats=stats)
    return policy, pre, pre(dict(raw))


def worker(args) -> dict:
    import lerobot_policy_idagc  # noqa: F401  (registers idagc)

    torch.set_num_threads(args.threads)
    torch.manual_seed(0)
    baseline_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    config = make_config(args.worker)
    if args.dataset_root:
        features, stats, raw = dataset_data(args.dataset_root, args.repo_id, args.batch_size,
                                            config.action_delta_indices)
    else:
        features, stats, raw = random_contract_data(args.batch_size, config.chunk_size)
    policy, pre, batch = policy_and_batch(config, features, stats, raw)

    optimizer = torch.optim.AdamW(policy.get_optim_params(), lr=1e-4)
    policy.train()
    timings = []
    for step in tqdm(range(args.train_steps + 2), desc=f"{args.worker} train", unit="step", file=sys.stderr):
        start = time.perf_counter()
        loss, _ = policy.forward(batch)
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
        if step >= 2:  # the first steps pay for allocator warm-up
            timings.append(time.perf_counter() - start)
    samples_per_s = args.batch_size * len(timings) / sum(timings)

    obs = pre({**{k: v[:1] for k, v in raw.items() if k.startswith("observation.")}, "task": [TASK]})
    with torch.inference_mode(), FlopCounterMode(display=False) as flops:
        policy.predict_action_chunk(obs)
    every = select_action_ms(policy, obs, args.latency_calls, False, f"{args.worker} select_action")
    refresh = select_action_ms(policy, obs, args.latency_calls, True, f"{args.worker} chunk refresh")

    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    return {
        "policy": args.worker,
        "chunk_size": config.chunk_size,
        "n_action_steps": config.n_action_steps,
        "params_m": sum(p.numel() for p in policy.parameters()) / 1e6,
        "gflops_per_chunk": flops.get_total_flops() / 1e9,
        "train_samples_per_s": samples_per_s,
        "temporal_ensembling": getattr(config, "temporal_ensemble_coeff", None) is not None,
        "select_action_p50_ms": float(np.percentile(every, 50)),
        "select_action_p99_ms": float(np.percentile(every, 99)),
        "refresh_p50_ms": float(np.percentile(refresh, 50)),
        "refresh_p99_ms": float(np.percentile(refresh, 99)),
        "peak_rss_mb": peak_mb,
        "peak_rss_over_imports_mb": peak_mb - baseline_mb,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--dataset-root", default=None)
    parser.add_argument("--repo-id", default="local/bench")
    parser.add_argument("--batch-size", type=int, default=8)
    parser.add_argument("--train-steps", type=int, default=10)
    parser.add_argument("--latency-calls", type=int, default=60)
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--worker", choices=["idagc", "act"], default=None, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.batch_size < 1 or args.train_steps < 1 or args.latency_calls < 1:
        parser.error("--batch-size, --train-steps and --latency-calls must be >= 1")
    if args.worker:
        print(json.dumps(worker(args)))
        return

    results = {}
    for name in ("idagc", "act"):
        cmd = [sys.executable, __file__, "--worker", name, *sys.argv[1:]]
        out = subprocess.run(cmd, capture_output=True, text=True, check=False)
        if out.returncode != 0:
            sys.exit(f"{name} worker failed:\n{out.stderr[-3000:]}")
        results[name] = json.loads(out.stdout.strip().splitlines()[-1])
    report = {
        "device": "cpu", "threads": args.threads, "batch_size": args.batch_size,
        "data": args.dataset_root or "random tensors of the data contract's shapes",
        "results": results,
        "idagc_over_act_train_speed": results["idagc"]["train_samples_per_s"] / results["act"]["train_samples_per_s"],
    }
    print(json.dumps(report, indent=2))
    rows = [
        ("train samples/s", "train_samples_per_s", "{:.1f}"),
        ("select_action p50 ms", "select_action_p50_ms", "{:.1f}"),
        ("select_action p99 ms", "select_action_p99_ms", "{:.1f}"),
        ("refresh p50 ms", "refresh_p50_ms", "{:.1f}"),
        ("refresh p99 ms", "refresh_p99_ms", "{:.1f}"),
        ("params (M)", "params_m", "{:.2f}"),
        ("GFLOPs per chunk (batch 1)", "gflops_per_chunk", "{:.2f}"),
        ("peak RSS MB", "peak_rss_mb", "{:.0f}"),
        ("peak RSS over imports MB", "peak_rss_over_imports_mb", "{:.0f}"),
    ]
    print("\n| metric | IDAGC | ACT |\n|---|---|---|")
    for label, key, fmt in rows:
        print(f"| {label} | {fmt.format(results['idagc'][key])} | {fmt.format(results['act'][key])} |")
    print(f"\nIDAGC / ACT train speed: {report['idagc_over_act_train_speed']:.2f}x (goal >= 1.5x); "
          f"IDAGC refresh p99 {results['idagc']['refresh_p99_ms']:.1f} ms (goal <= 20 ms)")


if __name__ == "__main__":
    main()
