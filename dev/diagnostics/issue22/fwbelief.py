"""The framework's logged ball belief (keepers' (b) lines) against the server's true ball, by cycles since the see."""
import re, sys, collections
import numpy as np
from keepaway_mj.experiments import server_replay as sr
D = sys.argv[1]
data = sr.read_game_log(D + '/keepaway.rcg', D + '/keepaway.kwy', int(sys.argv[2]))
truth = {int(c): (b, p) for c, b, p in zip(data['cycle'], data['ball'], data['players'])}
R = re.compile(r'^\(b\)r: ([-\d.e]+) .*global: \( ([-\d.e]+), ([-\d.e]+) \), \((\d+),0\).*last seen:\((-?\d+),0\)')
err = collections.defaultdict(list)
for k in (1, 2, 3):
  last = {}
  for line in open(f'{D}/msg/keeper{k}.msg', errors='replace'):
    m = R.match(line)
    if m:
      t, s = int(m.group(4)), int(m.group(5))
      last[t] = (float(m.group(2)), float(m.group(3)), s)
  for t, (x, y, s) in last.items():
    if t not in truth or s < 0: continue
    b, p = truth[t]
    # which keeper is this file? find by the closest keeper to... skip: use all
    err[min(t - s, 3)].append(np.hypot(x - b[0], y - b[1]))
for a in sorted(err):
  e = np.array(err[a]); print('age', a, 'n', len(e), 'median %.3f  mean %.3f  q90 %.3f' % (np.median(e), e.mean(), np.percentile(e, 90)))
