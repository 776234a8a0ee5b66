"""The framework's logged ball beliefs ((b) lines, the last of each cycle) against the server's
true ball, by cycles since the see behind them (the framework logs them with the ball believed
within 3 m; ours are taken so too), for keepers or takers (the takers' lines are in
their own frame, the field turned round), beside our own players' beliefs in our own game.
python fwbelief_side.py DIR N keepers|takers   (DIR from server/run.py --game-log --player-log
DIR/msg --player-log-levels 1,100,101,458)"""
import os, re, sys, collections
import numpy as np
from keepaway_mj import seeding, tasks
from keepaway_mj.decisions import policies
from keepaway_mj.decisions.policy_space import Team
from keepaway_mj.experiments import server_replay as sr
from keepaway_mj.play.runner import Runner
D, n, side = sys.argv[1], int(sys.argv[2]), sys.argv[3]
data = sr.read_game_log(D + '/keepaway.rcg', D + '/keepaway.kwy', n)
truth = {int(c): b for c, b in zip(data['cycle'], data['ball'])}
R = re.compile(r'^\(b\)r: ([-\d.e]+) .*global: \( ([-\d.e]+), ([-\d.e]+) \), \((\d+),0\).*last seen:\((-?\d+),0\)')
sign = -1.0 if side == 'takers' else 1.0
files = ('taker1', 'taker2') if side == 'takers' else ('keeper1', 'keeper2', 'keeper3')
err = collections.defaultdict(list)
for f in files:
  last = {}
  for line in open(f'{D}/msg/{f}.msg', errors='replace'):
    m = R.match(line)
    if m:
      last[int(m.group(4))] = (sign * float(m.group(2)), sign * float(m.group(3)), int(m.group(5)))
  for t, (x, y, s) in last.items():
    if t in truth and s >= 0:
      b = truth[t]
      err[min(t - s, 3)].append(np.hypot(x - b[0], y - b[1]))

def show(err, label):
  for a in sorted(err):
    e = np.array(err[a])
    print(label, side, 'cycles since the see', a, 'n', len(e),
          'ball position error median %.3f mean %.3f q90 %.3f' % (np.median(e), e.mean(), np.percentile(e, 90)))

show(err, 'framework')

env = tasks.load(seed=0, vision='quantised'); t = env.task
team = Team(t.keepers, t.takers, t.config['region'], policies.make('hand-2005', t.keepers, t.takers,
            seed=seeding.derive(0, 'policy')))
ours = collections.defaultdict(list)
plan = team.plan
rows = range(3) if side == 'keepers' else range(3, 5)
def on_plan(observation):
  out = plan(observation)
  pos = env.physics.positions(); ball = pos[0]
  for i in rows:
    age = observation['age'][i, 0]
    # The framework logs its (b) line only with the ball believed within 3 m.
    if np.isfinite(age) and np.hypot(*(team.world.position[i, 0] - team.world.position[i, i + 1])) < 3.0:
      ours[min(int(age), 3)].append(np.hypot(*(team.world.position[i, 0] - ball)))
  return out
team.plan = on_plan
Runner(env, team).run(n)
show(ours, 'ours     ')
