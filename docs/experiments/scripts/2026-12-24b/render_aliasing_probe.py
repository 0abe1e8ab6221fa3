"""How much of the marker holder's position the 64 px front view keeps, rendered without antialiasing
(main's offsamples=0), with 4x / 8x MSAA, or 4x4 supersampled and averaged down:

1. the holder moved in x by 1 mm or 2 mm steps: how many of 8 neighbouring images are identical;
2. a ridge regression from the pixels around the holder to its (x, y), fit on N random placements (x in
   0.40-0.48 m, |y| in 0.04-0.10 m, WritingAssist's ranges), scored on 200 others: mean |error| in mm.

    python render_aliasing_probe.py [N ...]      (default: 40 80 300)
"""
import sys

import gymnasium as gym
import mujoco
import numpy as np

import lerobot_env_ur5hrc  # noqa: F401
from lerobot_env_ur5hrc.rendering import CameraRenderer

SIZE = 64
RENDERS = {"no AA (offsamples 0)": (0, 1), "MSAA 4": (4, 1), "MSAA 8": (8, 1), "supersampled 4x4": (0, 4)}

env = gym.make("lerobot_env_ur5hrc/WritingAssist-v0", render_cameras=False, image_size=SIZE).unwrapped
env.reset(seed=0)
m, d = env.sim.model, env.sim.data
holder = m.body_mocapid[m.body("marker_holder").id]
marker = m.jnt_qposadr[m.body("marker").jntadr[0]]
d.qpos[marker:marker + 3] = [3.0, 0.6, 0.0605]  # the marker parked out of view: the holder alone
side = 1.0 if d.mocap_pos[holder][1] > 0 else -1.0
base = d.mocap_pos[holder].copy()


def render(places, samples, supersample):
    m.vis.quality.offsamples = samples
    renderer = CameraRenderer(m, SIZE * supersample, SIZE * supersample)
    images = []
    for place in places:
        d.mocap_pos[holder] = place
        mujoco.mj_forward(m, d)
        image = renderer.render(d, "front").astype(np.float32)
        images.append(image.reshape(SIZE, supersample, SIZE, supersample, 3).mean((1, 3)))
    renderer.close()
    return np.stack(images)


rng = np.random.default_rng(0)
xy = np.stack([rng.uniform(0.40, 0.48, 500), side * rng.uniform(0.04, 0.10, 500)], 1)
places = np.c_[xy, np.zeros(len(xy))]
train_sizes = [int(a) for a in sys.argv[1:]] or [40, 80, 300]
for name, (samples, supersample) in RENDERS.items():
    identical = []
    for step in (0.001, 0.002):
        steps = render([base + [k * step, 0.0, 0.0] for k in range(9)], samples, supersample)
        identical.append(sum(np.array_equal(steps[k], steps[k + 1]) for k in range(8)))
    images = render(places, samples, supersample)
    moving = np.abs(images - images.mean(0)).sum((0, 3))
    rows, cols = np.nonzero(moving > 0.05 * moving.max())
    crop = images[:, rows.min():rows.max() + 1, cols.min():cols.max() + 1].reshape(len(images), -1) / 255.0
    features = np.c_[crop, np.ones(len(crop))]
    errors = []
    for n in train_sizes:
        fits = []
        for ridge in (1e-3, 1e-2, 1e-1, 1.0):
            a = features[:n]
            w = np.linalg.solve(a.T @ a + ridge * np.eye(a.shape[1]), a.T @ xy[:n])
            fits.append(np.abs(features[300:] @ w - xy[300:]).mean(0) * 1000)
        best = min(fits, key=lambda e: e.sum())
        errors.append(f"N={n}: x {best[0]:.1f}, y {best[1]:.1f}")
    print(f"{name:22s} identical of 8 (1 mm, 2 mm steps): {identical[0]}, {identical[1]};  "
          f"mean |error| mm: {'; '.join(errors)}", flush=True)
