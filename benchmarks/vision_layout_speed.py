"""The views' encoder on CPU: forward + backward in NCHW (torch's default) vs channels-last (NHWC) activations.

One FiLM ResNet encoder (the CPU size's: 128-wide tokens, 32 keypoints) on a batch of 2 x 24 views, the
CPU report's training batch, at each image size and torch thread count; the two layouts alternate step by
step so that they share the machine's noise. Median seconds per step and their ratio. Prints a JSON object,
then a table.

    python benchmarks/vision_layout_speed.py [--sizes 64 128] [--threads 1 2] [--steps 10] [--batch 48]
"""

import argparse
import json
import statistics
import time

import torch

from lerobot_policy_idagc.encoders.vision import FiLMResNetEncoder

LAYOUTS = {"nchw": torch.contiguous_format, "channels_last": torch.channels_last}


def step_s(encoder: FiLMResNetEncoder, images: torch.Tensor, condition: torch.Tensor, layout) -> float:
    """One forward + backward of the encoder; the convolutions keep the images' `layout` throughout."""
    start = time.perf_counter()
    encoder(images.contiguous(memory_format=layout), condition).sum().backward()
    return time.perf_counter() - start


def measure(size: int, threads: int, steps: int, batch: int) -> dict:
    torch.set_num_threads(threads)
    torch.manual_seed(0)
    encoder = FiLMResNetEncoder(128, 128, num_keypoints=32)
    images, condition = torch.rand(batch, 3, size, size), torch.randn(batch, 128)
    times = {name: [] for name in LAYOUTS}
    for i in range(steps + 2):
        for name, layout in LAYOUTS.items():
            t = step_s(encoder, images, condition, layout)
            if i >= 2:  # warm-up: oneDNN picks its kernels on the first calls
                times[name].append(t)
    median = {name: statistics.median(t) for name, t in times.items()}
    return {"image_size": size, "threads": threads, "batch": batch,
            **{f"{name}_s": round(m, 4) for name, m in median.items()},
            "channels_last_over_nchw": round(median["channels_last"] / median["nchw"], 3)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--sizes", type=int, nargs="+", default=[64, 128])
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--steps", type=int, default=10)
    parser.add_argument("--batch", type=int, default=48)
    args = parser.parse_args()
    if args.steps < 1 or args.batch < 1 or min(args.sizes) < 32 or min(args.threads) < 1:
        parser.error("--steps and --batch must be >= 1, --sizes >= 32 px, --threads >= 1")
    rows = [measure(size, threads, args.steps, args.batch) for size in args.sizes for threads in args.threads]
    print(json.dumps({"device": "cpu", "steps": args.steps, "rows": rows}, indent=2))
    print("\n| px | threads | NCHW s/step | channels-last s/step | channels-last / NCHW |\n|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['image_size']} | {r['threads']} | {r['nchw_s']:.3f} | {r['channels_last_s']:.3f} | "
              f"{r['channels_last_over_nchw']:.2f} |")


if __name__ == "__main__":
    main()
