"""At the framework's hold kicks (player logs at level 101: kickBallCloseToBody's "(kick ..),
vecDesired (..) ang posDes(..)"), its believed ball and its predicted own next position
against ours (the see replay's, on the server's sees) and the truth, by whether a see came
that cycle.  Run the server with `--player-log DIR/msg --player-log-levels 1,101,458
--game-log --text-log --out DIR`.  python hold_belief.py DIR N POLICY"""
import sys, math, re, collections
import numpy as np
from keepaway_mj.experiments import see_replay as sr
from keepaway_mj.skills import SKILL_NAMES
D, n, policy = sys.argv[1], int(sys.argv[2]), sys.argv[3]
data = sr.read(D + '/keepaway.rcg', D + '/keepaway.kwy', D + '/msg', n)
names = ['keeper1', 'keeper2', 'keeper3', 'taker1', 'taker2']
pat = re.compile(r'^\s*(\d+): \(kick ([-\d.]+) ([-\d.]+)\), vecDesired \(([-\d.]+),([-\d.]+)\) ([-\d.]+) posDes\(([-\d.]+),([-\d.]+)\)')
fw = {}
for nm in names:
  with open(f'{D}/msg/{nm}.msg', errors='replace') as f:
    k = None
    for line in f:
      if k is None:
        mi = re.search(r'\(init ([lr]) (\d+) ', line)
        if mi: k = int(mi[2]) - 1 + (3 if mi[1] == 'r' else 0)
        continue
      m = pat.match(line)
      if m:
        t = int(m[1]); v = [float(x) for x in m.groups()[1:]]
        s = 1.0 if k < 3 else -1.0
        fw[(t, k)] = dict(power=v[0], dir=v[1], ball=s * (np.array(v[5:7]) - np.array(v[2:4])), des=s * np.array(v[5:7]), ang=v[4])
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
      see = data['see'][i]; seen_now = not np.isnan(see[k, :, 0]).all() and not data['see_late'][i][k]
      prevkick = (t - 1, k) in fw
      key = ('keeper' if k < 3 else 'taker', 'see' if seen_now else 'none', 'prevkick' if prevkick else '-')
      tb = data['ball'][i, :2]; tp = data['players'][i, k, :2]; tv = data['players'][i, k, 2:4]
      ob = w.position[k, 0]; op = w.position[k, k + 1]
      rel_t = tb - tp; rel_o = ob - op
      # framework's own position: posDes minus the hold offset along body+ang
      h = math.radians(data['players'][i, k, 4]) + (0 if k < 3 else 0)
      dd = 0.3 + 0.085 + 0.7 * (0.3 if k >= 3 else 0.6)
      g = h + math.radians(f['ang'])
      fpn = f['des'] - dd * np.array([math.cos(g), math.sin(g)])   # its predicted next own position
      rel_f = f['ball'] - (fpn - tv)      # ball relative to its believed own position now (next − true velocity)
      rows[key].append((np.hypot(*(f['ball'] - tb)), np.hypot(*(ob - tb)), np.hypot(*(rel_f - rel_t)), np.hypot(*(rel_o - rel_t)),
                        np.hypot(*(f['ball'] - ob)), int(act['command'][k]) == 3 and abs(100 * act['power'][k] - f['power']) > 5))
    return act
made = []
def factory(*a, **kw):
  t = Spy(*a, **kw); t.tag = 'server' if not made else 'ours'; made.append(t)
  if len(made) == 2: made.clear()
  return t
sr.Team = factory
sr.replay(data, policy)
print('framework hold kicks found', len(fw))
for key, v in sorted(rows.items()):
  v = np.array(v, float)
  print(key, len(v), 'ball err fw med %.3f p90 %.3f | ours med %.3f p90 %.3f || rel-to-self err fw %.3f/%.3f ours %.3f/%.3f || fw-ours ball %.3f p90 %.3f; power differs %.2f' % (
      np.median(v[:, 0]), np.percentile(v[:, 0], 90), np.median(v[:, 1]), np.percentile(v[:, 1], 90),
      np.median(v[:, 2]), np.percentile(v[:, 2], 90), np.median(v[:, 3]), np.percentile(v[:, 3], 90),
      np.median(v[:, 4]), np.percentile(v[:, 4], 90), v[:, 5].mean()))
