"""Sequential replay (our team's memory carried) over the server log; at contest states
(holder keeper has the ball, no taker in range, a taker within DMAX), the holder's command
ours vs server's, and the one-step P(taker in range) under each (others: server's commands)."""
import os, sys, math, collections
import numpy as np
sys.argv = ['x', '400', '15', '16', '10', 'every']
exec(open(os.path.join(os.path.dirname(os.path.abspath(__file__)), 'rollout.py')).read().split("starts = []")[0])
from keepaway_mj.skills import SKILL_NAMES
DMAX = float(os.environ.get('DMAX', '2.0'))
rep_env = kt.load(seed=1, vision='full', noise=False); rtask, rphys = rep_env.task, rep_env.physics
rteam = Team(3, 2, 20.0, policies.make('hand-2005', 3, 2, seed=1), fullstate=True)
rows = []
def p_hit(pos, vel, heading, neck, cc, pw, dr, nk):
  hits = 0
  for r in range(R):
    physics.set_positions(pos); physics.set_velocities(vel)
    physics.set_headings(heading); physics.set_necks(neck); physics.after_reset()
    task.referee.counter[0] = 0; task.cycle, task.end_reason = 0, None; env._reset_next_step = False
    act = {'command': cc.copy(), 'power': np.clip(pw, -1, 1), 'direction': np.clip(dr, -1, 1), 'neck': np.clip(nk, -1, 1)}
    env.step(act)
    pp = physics.positions(); hits += bool((((pp[4:] - pp[0]) ** 2).sum(1) < R2).any())
  return hits / R
for i in range(len(cycle) - 1):
  if i == 0 or episode[i] != episode[i - 1]: rteam.reset()
  if episode[i + 1] != episode[i] or cycle[i + 1] != cycle[i] + 1: continue
  ball, pl = data['ball'][i], data['players'][i]
  pos = np.vstack([ball[:2], pl[:, :2]]); vel = np.vstack([ball[2:], pl[:, 2:4]])
  heading, neck = np.radians(pl[:, 4]), np.radians(pl[:, 5])
  obs = rtask._vision.observe(0, pos, vel, heading, neck)
  for f in rteam.plan(obs):
    rteam.carry_out(f, rteam.policy.decide(rteam.states[f].copy(), f, 0))
  act = {k: v.copy() for k, v in rteam.send().items()}
  t = int(cycle[i])
  if t not in cmds or int(cycle[i + 1]) >= spans[episode[i]][1]: continue
  k, tk = near(i)
  if not k or tk or tdist(i) >= DMAX: continue
  h = holder(i)
  cc, pw, dr, nk = [x.copy() for x in cmds[t]]
  same = act['command'][h] == cc[h] and abs(act['power'][h] - pw[h]) < 0.015 and abs(act['direction'][h] - dr[h]) < 0.015
  ps = p_hit(pos, vel, heading, neck, cc, pw, dr, nk)
  if same: po = ps
  else:
    c2, p2, d2, n2 = cc.copy(), pw.copy(), dr.copy(), nk.copy()
    c2[h], p2[h], d2[h] = act['command'][h], act['power'][h], act['direction'][h]
    po = p_hit(pos, vel, heading, neck, c2, p2, d2, n2)
  rows.append((t, h, int(rteam.modes[h]), bool(same), near(i + 1)[1], ps, po, int(cc[h]), float(pw[h]), float(dr[h]), int(act['command'][h]), float(act['power'][h]), float(act['direction'][h])))
a = np.array([(r[3], r[4], r[5], r[6]) for r in rows], float)
print(len(rows), 'contest states; same cmd share %.3f; server outcome %.4f; P(hit|server cmd) %.4f; P(hit|our cmd) %.4f' % (a[:, 0].mean(), a[:, 1].mean(), a[:, 2].mean(), a[:, 3].mean()))
d = collections.defaultdict(lambda: [0, 0.0, 0.0])
for r in rows:
  if r[3]: continue
  key = (SKILL_NAMES[r[2]], r[7], r[10])
  d[key][0] += 1; d[key][1] += r[5]; d[key][2] += r[6]
for key, (n, s, o) in sorted(d.items(), key=lambda x: -x[1][0]):
  print(key, n, 'sum P srv %.2f ours %.2f' % (s, o))
