"""At the framework's kicks toward a point (player logs at level 101: BasicPlayer.cc kickTo's
"ball (x,y), agent (x,y), to (x,y) ang BODY NECK"), its believed ball and own position against
ours (the see replay's, on the server's sees) and the truth, by whether a see came that cycle,
and whether the agent felt a collision.  Server run: `--player-log DIR/msg --player-log-levels
1,101,458 --game-log --out DIR`.  python pass_belief.py DIR N POLICY"""
import sys, math, re, collections
import numpy as np
from keepaway_mj.experiments import see_replay as sr
D, n, policy = sys.argv[1], int(sys.argv[2]), sys.argv[3]
data = sr.read(D + '/keepaway.rcg', D + '/keepaway.kwy', D + '/msg', n)
num = r'([-\d.]+)'
pat = re.compile(rf'^\s*(\d+): ball \({num},{num}\), agent \({num},{num}\), to \({num},{num}\) ang {num} {num}')
fw = {}
for nm in ('keeper1', 'keeper2', 'keeper3', 'taker1', 'taker2'):
  k = None
  for line in open(f'{D}/msg/{nm}.msg', errors='replace'):
    if k is None:
      mi = re.search(r'\(init ([lr]) (\d+) ', line)
      if mi: k = int(mi[2]) - 1 + (3 if mi[1] == 'r' else 0)
      continue
    m = pat.match(line)
    if m:
      v = [float(x) for x in m.groups()[1:]]; s = 1.0 if k < 3 else -1.0
      fw[(int(m[1]), k)] = (s * np.array(v[0:2]), s * np.array(v[2:4]), v[6])
cur = [0]
orig = sr._kicks
def spy(d, i, c):
  cur[0] = i
  return orig(d, i, c)
sr._kicks = spy
rows = collections.defaultdict(list)
class Spy(sr.Team):
  def send(self):
    act = super().send()
    if self.tag != 'server': return act
    i = cur[0]; t = int(data['cycle'][i])
    for k in range(5):
      f = fw.get((t, k))
      if f is None: continue
      w = self.world
      see = data['see'][i]; fresh = not np.isnan(see[k, :, 0]).all() and not data['see_late'][i][k]
      late = i > 0 and data['see_late'][i - 1][k] and not np.isnan(data['see'][i - 1][k, :, 0]).all()
      tp, tb = data['players'][i, k, :2], data['ball'][i, :2]
      moved = np.hypot(*(tp - data['players'][i - 1, k, :2] - data['players'][i - 1, k, 2:4])) if i > 0 else 0
      key = ('keeper' if k < 3 else 'taker', 'fresh' if fresh else ('late' if late else 'none'), 'collided' if moved > 0.05 else '-')
      rows[key].append((np.hypot(*(f[1] - tp)), np.hypot(*(w.position[k, k + 1] - tp)), np.hypot(*(f[1] - w.position[k, k + 1])),
                        np.hypot(*(f[0] - tb)), np.hypot(*(w.position[k, 0] - tb))))
    return act
made = []
def factory(*a, **kw):
  t = Spy(*a, **kw); t.tag = 'server' if not made else 'ours'; made.append(t)
  if len(made) == 2: made.clear()
  return t
sr.Team = factory
sr.replay(data, policy)
print('framework kickTo lines', len(fw))
for key, v in sorted(rows.items()):
  v = np.array(v)
  print(key, len(v), 'own pos err: fw med %.3f p90 %.3f | ours med %.3f p90 %.3f | fw-ours %.3f p90 %.3f || ball err fw %.3f ours %.3f' % (
    np.median(v[:, 0]), np.percentile(v[:, 0], 90), np.median(v[:, 1]), np.percentile(v[:, 1], 90), np.median(v[:, 2]), np.percentile(v[:, 2], 90),
    np.median(v[:, 3]), np.median(v[:, 4])))
