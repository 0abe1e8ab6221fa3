"""Closed loop on WritingAssist: per 10 steps of the fetch phase, the TCP, the policy's and a shadow expert's
set-points, the gripper command and the predicted mode; per episode the closest approach to the grasp point.

    python writing_fetch_trace.py CHECKPOINT [EPISODES]
"""
import sys, numpy as np, gymnasium as gym, torch
torch.set_num_threads(1)
import lerobot_env_ur5hrc
from lerobot_env_ur5hrc.experts import WritingAssistExpert, make_expert
from lerobot_env_ur5hrc.sim import MARKER, MARKER_HALF_LENGTH
from idagc_bench.policy_runner import PolicyRunner
ck = sys.argv[1]; n = int(sys.argv[2]) if len(sys.argv)>2 else 6
r = PolicyRunner(ck)
for s in range(n):
    env = gym.make("lerobot_env_ur5hrc/WritingAssist-v0", image_size=r.image_size)
    obs,_ = env.reset(seed=100000+s); u=env.unwrapped; r.reset()
    ex = make_expert(env); ex.reset()
    mind=9; modes=[]; errs=[]; log=[]
    for t in range(90):
        ea = ex(obs)
        a, m = r.act(obs, u.task, with_mode=True)
        modes.append(m)
        grasp = u.sim.object_pos(MARKER)+np.array([0,0,MARKER_HALF_LENGTH-WritingAssistExpert.GRASP_BELOW_TOP])
        d = np.linalg.norm(u.sim.ee_pos-grasp); mind=min(mind,d)
        errs.append(np.linalg.norm(a[:3]-ea[:3]))
        if t%10==0: log.append(f"t{t} d={d:.3f} tcp={np.round(u.sim.ee_pos,3)} pa={np.round(a[:3],3)} ea={np.round(ea[:3],3)} g={a[6]:.2f}/{ea[6]:.0f} m={m}")
        obs,_,term,trunc,info = env.step(a)
        if u.task_rules.phase!="fetch" or term or trunc: break
    print(f"seed {s}: marker {np.round(grasp,3)} sheet {np.round(u.task_rules.sheet,3)} min d {mind:.3f} phase {u.task_rules.phase} held {u.sim.held_object} modes {np.bincount([x for x in modes if x is not None],minlength=3)} mean|pa-ea| {np.mean(errs):.3f}")
    print("  "+"\n  ".join(log))
