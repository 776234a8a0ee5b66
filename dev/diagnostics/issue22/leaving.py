"""How the ball leaves the holder, server log against ours: speed, aim at the best-aimed
teammate, and what follows (mate, self, taker, end).  POLICY=hand-2005 python leaving.py DIR VISION N"""
import os, sys, collections
import numpy as np
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..', 'scripts'))
import gap_stats
from keepaway_mj.experiments import server_replay as sr
D, vision, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
R2 = 1.085 ** 2

def events(data):
  ball, pl, ep = data['ball'], data['players'], data['episode']
  d2 = ((pl[:, :, :2] - ball[:, None, :2]) ** 2).sum(2)
  kk = d2[:, :3] < R2; tk = (d2[:, 3:] < R2).any(1)
  holder = np.where(kk.any(1), np.argmin(np.where(kk, d2[:, :3], 99), 1), -1)
  N = len(ep); rows = []
  for i in range(1, N - 1):
    h = holder[i - 1]
    if h < 0 or ep[i] != ep[i - 1] or holder[i] >= 0 or tk[i] or tk[i - 1]:
      continue
    v = ball[i, 2:]; s = np.hypot(*v)
    best, dist = 180.0, 0.0
    for m in range(3):
      if m == h: continue
      to = pl[i, m, :2] - ball[i, :2]
      a = abs(np.degrees(np.arctan2(v[1], v[0]) - np.arctan2(to[1], to[0])))
      a = min(a, 360 - a)
      if a < best: best, dist = a, np.hypot(*to)
    who = 'long'
    for s2 in range(1, 40):
      j = i + s2
      if j >= N or ep[j] != ep[i]: who = 'end'; break
      if tk[j]: who = 'taker'; break
      if holder[j] >= 0: who = 'mate' if holder[j] != h else 'self'; break
    rows.append((s, best, dist, who))
  return rows

def report(rows, label):
  r = np.array([(x[0], x[1], x[2]) for x in rows]); who = np.array([x[3] for x in rows])
  fast = r[:, 0] > 1.2
  print(label, 'leavings', len(rows), 'passes(>1.2 m/cyc)', fast.sum(),
        {k: round(float(np.mean(who == k)), 4) for k in ('mate', 'self', 'taker', 'end', 'long')})
  print('   pass speed q10/50/90 %.2f %.2f %.2f' % tuple(np.quantile(r[fast, 0], [.1, .5, .9])),
        ' aim err q50/90/97 %.1f %.1f %.1f' % tuple(np.quantile(r[fast, 1], [.5, .9, .97])))
  for lo, hi in ((0, 5), (5, 15), (15, 180)):
    m = fast & (r[:, 1] >= lo) & (r[:, 1] < hi)
    print('   passes aimed %3d-%3d deg: %5.3f of passes;' % (lo, hi, m.sum() / fast.sum()),
          {k: round(float(np.mean(who[m] == k)), 3) for k in ('mate', 'taker', 'end')})
  slow = ~fast
  print('   slow leavings', slow.sum(), {k: round(float(np.mean(who[slow] == k)), 3) for k in ('mate', 'self', 'taker', 'end')})

report(events(sr.read_game_log(D + '/keepaway.rcg', D + '/keepaway.kwy', n)), 'server')
report(events(gap_stats.ours(os.environ.get('POLICY', 'hand-2005'), vision, n, 0)), 'ours  ')
