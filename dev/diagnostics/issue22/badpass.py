"""Our keepers' kicks that send the ball off at pass speed, by the see behind the kicker's
belief that cycle (fresh, late, none) and the one before: how often the pass is aimed
15 degrees or more off every teammate, and the kicker's belief error.  python badpass.py N"""
import sys, collections
import numpy as np
from keepaway_mj import seeding, tasks, params
from keepaway_mj.decisions import policies
from keepaway_mj.decisions.policy_space import Team
from keepaway_mj.play.runner import Runner
from keepaway_mj.server import KICK

n = int(sys.argv[1]); vision = sys.argv[2] if len(sys.argv) > 2 else 'quantised'
env = tasks.load(seed=0, vision=vision); t = env.task
team = Team(t.keepers, t.takers, t.config["region"],
            policies.make('hand-2005', t.keepers, t.takers, seed=seeding.derive(0, "policy")),
            fullstate=False)
R = params.KICKABLE_RADIUS
pending, stat, hist = [], collections.defaultdict(list), {}
reset, send, step = env.reset, team.send, env.step

def status(i, cyc):
  v = t._vision
  if not v._schedule[cyc % 3][i]: return 'none'
  late = getattr(v, '_late', None)
  return 'late' if late is not None and late[cyc % 3][i] else 'fresh'

def on_send():
  act = send()
  p = env.physics; pos, vel = p.positions(), p.velocities()
  cyc = t.cycle
  for i in range(3):
    if int(act['command'][i]) == KICK and np.hypot(*(pos[0] - pos[i + 1])) <= R:
      w = team.world
      eb = np.hypot(*(w.position[i, 0] - pos[0])); ev = np.hypot(*(w.velocity[i, 0] - vel[0]))
      prev = hist.get(i, (-9, 'x'))
      pending.append((i, status(i, cyc), prev[1] if prev[0] == cyc - 1 else 'nokick', eb, ev))
      hist[i] = (cyc, status(i, cyc))
  return act

def on_step(action):
  ts = step(action)
  p = env.physics; pos, vel = p.positions(), p.velocities()
  for (i, st, pst, eb, ev) in pending:
    s = np.hypot(*vel[0])
    if s > 1.2 and np.hypot(*(pos[0] - pos[i + 1])) > R:
      best = 180
      for m in range(3):
        if m == i: continue
        to = pos[m + 1] - pos[0]
        a = abs(np.degrees(np.arctan2(vel[0, 1], vel[0, 0]) - np.arctan2(to[1], to[0]))); a = min(a, 360 - a)
        best = min(best, a)
      stat[(st, pst)].append((best, eb, ev))
  pending.clear()
  return ts

env.reset, team.send, env.step = reset, on_send, on_step
Runner(env, team).run(n)
tot = sum(len(v) for v in stat.values())
print('passes', tot)
for k in sorted(stat):
  a = np.array(stat[k])
  bad = a[:, 0] >= 15
  print('%-6s after %-7s n=%5d (%.3f)  bad %.3f  belief err ball median %.3f m, vel %.3f; in bad passes %.3f, %.3f' % (
      k[0], k[1], len(a), len(a) / tot, bad.mean(), np.median(a[:, 1]), np.median(a[:, 2]),
      np.median(a[bad, 1]) if bad.any() else np.nan, np.median(a[bad, 2]) if bad.any() else np.nan))

