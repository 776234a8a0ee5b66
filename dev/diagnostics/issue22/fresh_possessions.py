"""From fresh possession states: how the ball leaves the holder, server vs ours (paired)."""
import os, sys, math, collections
import numpy as np
R = 4
sys.argv = ['x', '400', '15', '4', '10', 'fresh']
exec(open(os.path.join(os.path.dirname(os.path.abspath(__file__)), 'rollout.py')).read().split("srv_end, our_end, srv_left")[0])
def leave_srv(i, h0):
  for j in range(i + 1, min(i + 16, len(cycle))):
    if episode[j] != episode[i]: return None
    b = data['ball'][j]; p = data['players'][j]
    if near(j)[1]: return ('taker', j - i, None, None)
    if np.hypot(*(p[h0, :2] - b[:2])) > 1.085:
      return ('left', j - i, float(np.hypot(*b[2:])), math.degrees(math.atan2(b[3], b[2])))
  return ('kept', 15, None, None)
rows = []
for st in starts:
  i, h0 = st[0], st[7]
  s = leave_srv(i, h0)
  if s is None: continue
  ball, pl = data['ball'][i], data['players'][i]
  pos = np.vstack([ball[:2], pl[:, :2]]); vel = np.vstack([ball[2:], pl[:, 2:4]])
  heading, neck = np.radians(pl[:, 4]), np.radians(pl[:, 5])
  ours = []
  for r in range(R):
    physics.set_positions(pos); physics.set_velocities(vel)
    physics.set_headings(heading); physics.set_necks(neck); physics.after_reset()
    task.referee.counter[0] = 0; task.cycle, task.end_reason = 0, None
    obs = task._vision.observe(0, pos, vel, heading, neck); env._reset_next_step = False
    team.reset(); res = ('kept', 15, None, None)
    for steps in range(1, 16):
      for f in team.plan(obs):
        team.carry_out(f, team.policy.decide(team.states[f].copy(), f, 0))
      ts = env.step(team.send()); obs = ts.observation
      pp = physics.positions(); vv = physics.velocities()
      if (((pp[4:] - pp[0]) ** 2).sum(1) < 1.085 ** 2).any(): res = ('taker', steps, None, None); break
      if np.hypot(*(pp[h0 + 1] - pp[0])) > 1.085:
        res = ('left', steps, float(np.hypot(*vv[0])), math.degrees(math.atan2(vv[0, 1], vv[0, 0]))); break
      if ts.last(): res = ('end', steps, None, None); break
    ours.append(res)
  rows.append((s, ours))
kinds = collections.Counter(s[0] for s, o in rows); ko = collections.Counter(x[0] for s, o in rows for x in o)
print('server', {k: round(v / len(rows), 4) for k, v in kinds.items()}, 'ours', {k: round(v / len(rows) / R, 4) for k, v in ko.items()})
# paired on left/left
dt, dv, da, sv, ov, st_, ot = [], [], [], [], [], [], []
for s, o in rows:
  if s[0] != 'left': continue
  for x in o:
    if x[0] != 'left': continue
    dt.append(x[1] - s[1]); dv.append(x[2] - s[2]); a = (x[3] - s[3] + 180) % 360 - 180; da.append(a)
    sv.append(s[2]); ov.append(x[2]); st_.append(s[1]); ot.append(x[1])
da = np.array(da)
print('pairs', len(dt), 'leave cycles server %.3f ours %.3f' % (np.mean(st_), np.mean(ot)), 'speed server %.3f ours %.3f' % (np.mean(sv), np.mean(ov)),
      'angle diff: |d|<5: %.3f, 5-30: %.3f, >30: %.3f' % ((abs(da) < 5).mean(), ((abs(da) >= 5) & (abs(da) < 30)).mean(), (abs(da) >= 30).mean()))
print('leave-cycle histogram server', np.bincount(st_, minlength=10)[:10] / len(st_), 'ours', np.bincount(ot, minlength=10)[:10] / len(ot))
np.savez('leave.npz', dt=dt, dv=dv, da=da, sv=sv, ov=ov, st=st_, ot=ot)
