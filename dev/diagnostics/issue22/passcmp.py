"""Hold starts: the first pass in the server vs in our rollouts from the same state."""
import sys, os, collections, numpy as np
sys.path.insert(0, '/work/wt-gap/scripts')
from keepaway_mj.experiments import server_replay as sr
from keepaway_mj.tasks import keepaway as kt
from keepaway_mj.decisions import policies
from keepaway_mj.decisions.policy_space import Team
D = '/tmp/srv/full-hand'; n = int(sys.argv[1]); R = int(sys.argv[2]); H = 15
data = sr.read_game_log(D + '/keepaway.rcg', D + '/keepaway.kwy', n)
spans = sr._episodes(D + '/keepaway.kwy', n)
cycle, episode = data['cycle'], data['episode']
env = kt.load(seed=7, vision='full', noise=True); task, physics = env.task, env.physics; env.reset()
team = Team(3, 2, 20.0, policies.make('hand-2005', 3, 2, seed=1), fullstate=True)
R2 = 1.085 ** 2
def pass_of(seq):
  """seq: list of (pos(6,2), vel(6,2)); -> (step, target keeper, speed, angle err deg, outcome)"""
  pos0 = seq[0][0]; d0 = ((pos0[1:4] - pos0[0]) ** 2).sum(1); h0 = int(np.argmin(d0))
  for s, (p, v) in enumerate(seq[1:], 1):
    d = ((p[1:] - p[0]) ** 2).sum(1)
    if (d[3:] < R2).any(): return (s, -1, 0, 0, 'taker-before-pass')
    spd = np.hypot(*v[0])
    if spd > 1.2 and d[h0] >= R2:
      ang = np.arctan2(v[0, 1], v[0, 0])
      errs = []
      for k in range(3):
        if k == h0: errs.append(9); continue
        a = np.arctan2(p[1 + k, 1] - p[0, 1], p[1 + k, 0] - p[0, 0])
        errs.append(abs((ang - a + np.pi) % (2 * np.pi) - np.pi))
      t = int(np.argmin(errs))
      out = 'none'
      for p2, v2 in seq[s + 1:]:
        d2 = ((p2[1:] - p2[0]) ** 2).sum(1)
        if (d2[3:] < R2).any(): out = 'taker'; break
        if d2[t] < R2: out = 'recv'; break
      return (s, t, spd, np.degrees(errs[t]), out)
  return (None, -1, 0, 0, 'nopass')
rows = []
for i in range(1, len(cycle) - H):
  if int(cycle[i]) - spans[episode[i]][0] <= 5 or spans[episode[i]][1] - int(cycle[i]) <= 0: continue
  b = data['ball'][i]; p = data['players'][i]
  d = ((p[:, :2] - b[:2]) ** 2).sum(1)
  if not ((d[:3] < R2).any() and not (d[3:] < R2).any() and np.hypot(*b[2:]) < 0.5): continue
  td = np.sqrt(d[3:].min())
  if not (3 <= td < 5): continue
  if i % 3: continue
  srv = [(np.vstack([data['ball'][j, None, :2], data['players'][j, :, :2]]), np.vstack([data['ball'][j, None, 2:], data['players'][j, :, 2:4]])) for j in range(i, min(i + H + 1, len(cycle))) if episode[j] == episode[i] and int(cycle[j]) < spans[episode[i]][1]]
  sp = pass_of(srv)
  ours = []
  for r in range(R):
    pos, vel = srv[0]
    physics.set_positions(pos); physics.set_velocities(vel)
    physics.set_headings(np.radians(data['players'][i, :, 4])); physics.set_necks(np.radians(data['players'][i, :, 5])); physics.after_reset()
    task.referee.counter[0] = 0; task.cycle, task.end_reason = 0, None; env._reset_next_step = False
    obs = task._vision.observe(0, pos, vel, np.radians(data['players'][i, :, 4]), np.radians(data['players'][i, :, 5]))
    team.reset(); seq = [(pos, vel)]
    for s in range(H):
      for f in team.plan(obs):
        team.carry_out(f, team.policy.decide(team.states[f].copy(), f, 0))
      ts = env.step(team.send()); obs = ts.observation
      seq.append((physics.positions().copy(), physics.velocities().copy()))
      if ts.last(): break
    ours.append(pass_of(seq))
  rows.append((sp, ours))
srv_out = collections.Counter(r[0][4] for r in rows); our_out = collections.Counter(o[4] for r in rows for o in r[1])
N = len(rows)
print(N, 'starts')
print('server', {k: round(v / N, 3) for k, v in srv_out.items()}); print('ours  ', {k: round(v / N / R, 3) for k, v in our_out.items()})
same = [o[1] == r[0][1] for r in rows for o in r[1] if r[0][1] >= 0 and o[1] >= 0]
print('same target', np.mean(same))
sspd = [r[0][2] for r in rows if r[0][1] >= 0]; ospd = [o[2] for r in rows for o in r[1] if o[1] >= 0]
print('pass speed server', np.mean(sspd), 'ours', np.mean(ospd)); print('angle err server', np.mean([r[0][3] for r in rows if r[0][1] >= 0]), 'ours', np.mean([o[3] for r in rows for o in r[1] if o[1] >= 0]))
print('pass step server', np.mean([r[0][0] for r in rows if r[0][1] >= 0]), 'ours', np.mean([o[0] for r in rows for o in r[1] if o[1] >= 0]))
# outcome given same target
for lab in ('taker', 'recv'):
  a = [r[0][4] == lab for r in rows for o in r[1] if r[0][1] >= 0 and o[1] == r[0][1]]
  b = [o[4] == lab for r in rows for o in r[1] if r[0][1] >= 0 and o[1] == r[0][1]]
  print(f'same target: {lab} server {np.mean(a):.3f} ours {np.mean(b):.3f}')
