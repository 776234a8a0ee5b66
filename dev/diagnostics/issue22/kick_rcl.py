"""See replay of a quantised server log made with `server/run.py --game-log --text-log
--player-log`: where ours and the framework's player both kick, our kick's power and
direction against the one the server received (NAME.rcl).  Per side and skill; the largest
differences listed with the geometry.  python kick_rcl.py FOLDER N POLICY"""
import sys, math, re, collections
import numpy as np
from keepaway_mj.experiments import see_replay as sr
from keepaway_mj.skills import SKILL_NAMES
D, n, policy = sys.argv[1], int(sys.argv[2]), sys.argv[3]
data = sr.read(D + '/keepaway.rcg', D + '/keepaway.kwy', D + '/msg', n)
pat = re.compile(r'^(\d+),0\tRecv (keepers|takers)_(\d): (.*)$')
cmds = {}
with open(D + '/keepaway.rcl') as f:
  for line in f:
    m = pat.match(line)
    if not m: continue
    t, team, num, body = int(m[1]), m[2], int(m[3]), m[4]
    k = num - 1 + (3 if team == 'takers' else 0)
    km = re.search(r'\(kick ([-\d.e]+) ([-\d.e]+)\)', body)
    if km: cmds[(t, k)] = (float(km[1]), float(km[2]))
cur = [0]
orig = sr._kicks
def spy(d, i, c):
  cur[0] = i
  return orig(d, i, c)
sr._kicks = spy
rows = collections.defaultdict(list); big = []
class Spy(sr.Team):
  def send(self):
    act = super().send()
    if self.tag != 'server': return act
    i = cur[0]; t = int(data['cycle'][i])
    for k in range(5):
      if int(act['command'][k]) != 3 or (t, k) not in cmds: continue
      p, d = cmds[(t, k)]
      op, od = 100 * act['power'][k], 180 * act['direction'][k]
      dd = (od - d + 180) % 360 - 180
      key = ('keeper' if k < 3 else 'taker', SKILL_NAMES[self.modes[k]])
      rows[key].append((op - p, dd, p, op))
      if abs(dd) > 20 or abs(op - p) > 20:
        w = self.world; pl = data['players'][i]; ball = data['ball'][i]
        big.append((key, i, t, k, p, d, op, od, np.hypot(*(ball[:2] - pl[k, :2])),
                    np.hypot(*(w.position[k, 0] - w.position[k, k + 1]))))
    return act
made = []
def factory(*a, **kw):
  t = Spy(*a, **kw); t.tag = 'server' if not made else 'ours'; made.append(t)
  if len(made) == 2: made.clear()
  return t
sr.Team = factory
sr.replay(data, policy)
for key, v in sorted(rows.items()):
  v = np.array(v)
  print(key, len(v), 'power ours-fw median %.1f, |Δ|>5: %.3f; direction |Δ| median %.1f°, >20°: %.3f' % (
      np.median(v[:, 0]), (abs(v[:, 0]) > 5).mean(), np.median(abs(v[:, 1])), (abs(v[:, 1]) > 20).mean()))
for b in big[:40]:
  print(b[0], 'i %d t %d k %d fw (%.0f, %.0f) ours (%.0f, %.0f) ball true %.2f believed %.2f' % b[1:])
