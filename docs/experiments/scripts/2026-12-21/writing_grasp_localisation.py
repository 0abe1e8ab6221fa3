"""Where IDAGC closes the gripper on WritingAssist, against where the marker stands: per side of the table, the
slope of the TCP's x and y on the marker's, the mean xy distance and the step of the close.

    python writing_grasp_localisation.py CHECKPOINT EPISODES
"""
import sys, numpy as np, gymnasium as gym, torch
torch.set_num_threads(1)
import lerobot_env_ur5hrc
from lerobot_env_ur5hrc.sim import MARKER
from idagc_bench.policy_runner import PolicyRunner
r = PolicyRunner(sys.argv[1]); n=int(sys.argv[2])
rows=[]
for s in range(n):
    env = gym.make("lerobot_env_ur5hrc/WritingAssist-v0", image_size=r.image_size)
    obs,_ = env.reset(seed=100000+s); u=env.unwrapped; r.reset()
    m = u.sim.object_pos(MARKER).copy()
    for t in range(60):
        a = r(obs, u.task)
        if a[6] > 0.5: break
        obs,*_ = env.step(a)
    rows.append((m[0], m[1], u.sim.ee_pos[0], u.sim.ee_pos[1], t))
rows=np.array(rows)
for side in (1,-1):
    k=np.sign(rows[:,1])==side
    if k.sum()>2:
        sx=np.polyfit(rows[k,0],rows[k,2],1)[0]; sy=np.polyfit(rows[k,1],rows[k,3],1)[0]
        print(f"side {side:+d}: n={k.sum()} slope tcp_x/marker_x {sx:.2f} tcp_y/marker_y {sy:.2f} |err| xy {np.mean(np.hypot(rows[k,0]-rows[k,2],rows[k,1]-rows[k,3]))*100:.1f} cm, close step {rows[k,4].mean():.0f}+-{rows[k,4].std():.0f}")
