"""Fresh possessions: per-step taker-reach hazard, server vs ours, and min taker-ball distance profile."""
import os, sys, math, collections
import numpy as np
sys.argv = ['x', '400', '15', '4', '10', 'fresh']
exec(open(os.path.join(os.path.dirname(os.path.abspath(__file__)), 'rollout.py')).read().split("srv_end, our_end, srv_left")[0])
HH = 12
def traj_srv(i, h0):
  out = []
  for j in range(i, min(i + HH + 1, len(cycle))):
    if episode[j] != episode[i]: break
    b = data['ball'][j]; p = data['players'][j]
    out.append((float(np.hypot(*(p[3:, :2] - b[:2]).T).min()), float(np.hypot(*(p[h0, :2] - b[:2])))))
  return out
S = np.full((len(starts), HH + 1, 2), np.nan); O = np.full((len(starts), R, HH + 1, 2), np.nan)
for n, st in enumerate(starts):
  i, h0 = st[0], st[7]
  tr = traj_srv(i, h0); S[n, :len(tr)] = tr
  ball, pl = data['ball'][i], data['players'][i]
  pos = np.vstack([ball[:2], pl[:, :2]]); vel = np.vstack([ball[2:], pl[:, 2:4]])
  heading, neck = np.radians(pl[:, 4]), np.radians(pl[:, 5])
  for r in range(R):
    physics.set_positions(pos); physics.set_velocities(vel)
    physics.set_headings(heading); physics.set_necks(neck); physics.after_reset()
    task.referee.counter[0] = 0; task.cycle, task.end_reason = 0, None
    obs = task._vision.observe(0, pos, vel, heading, neck); env._reset_next_step = False
    team.reset(); O[n, r, 0] = S[n, 0]
    for s in range(1, HH + 1):
      for f in team.plan(obs):
        team.carry_out(f, team.policy.decide(team.states[f].copy(), f, 0))
      ts = env.step(team.send()); obs = ts.observation
      pp = physics.positions()
      O[n, r, s] = (float(np.hypot(*(pp[4:] - pp[0]).T).min()), float(np.hypot(*(pp[h0 + 1] - pp[0]))))
      if ts.last(): break
np.savez('hazard.npz', S=S, O=O)
def hz(T):   # T (..., HH+1, 2): first step with taker<1.085 while holder still has it in all previous steps
  res = np.zeros(HH + 1); at = np.zeros(HH + 1)
  T = T.reshape(-1, HH + 1, 2)
  for tr in T:
    for s in range(1, HH + 1):
      if np.isnan(tr[s, 0]): break
      if tr[s - 1, 1] > 1.085 and s > 1: break    # left the holder
      at[s] += 1
      if tr[s, 0] < 1.085: res[s] += 1; break
  return res, at
rs, as_ = hz(S); ro, ao = hz(O)
for s in range(1, HH + 1):
  print(s, 'server %.4f (%d)' % (rs[s] / max(as_[s], 1), as_[s]), 'ours %.4f (%d)' % (ro[s] / max(ao[s], 1), ao[s] / R))
print('mean min taker dist step 1..8 server', np.round(np.nanmean(S[:, 1:9, 0], 0), 3)); print('ours', np.round(np.nanmean(O[:, :, 1:9, 0], (0, 1)), 3))
