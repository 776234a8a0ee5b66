"""Passes that end the episode untouched (the ball out of the region), server log against ours:
where the ball was aimed, how near the receiver it came, and where it left.
POLICY=random python endpass.py DIR VISION N"""
import os, sys, collections
import numpy as np
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..', 'scripts'))
import gap_stats
from reset_rows import drop_reset
from keepaway_mj.experiments import server_replay as sr
D, vision, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
R2 = 1.085 ** 2

def passes(data):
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
    if s < 1.2: continue
    best, m_best = 180.0, -1
    for m in range(3):
      if m == h: continue
      to = pl[i, m, :2] - ball[i, :2]
      a = abs(np.degrees(np.arctan2(v[1], v[0]) - np.arctan2(to[1], to[0]))); a = min(a, 360 - a)
      if a < best: best, m_best = a, m
    who, closest, last = 'long', 99.0, i
    for s2 in range(1, 40):
      j = i + s2
      if j >= N or ep[j] != ep[i]: who = 'end'; break
      last = j
      closest = min(closest, np.sqrt(d2[j, m_best]))
      if tk[j]: who = 'taker'; break
      if holder[j] >= 0: who = 'mate' if holder[j] != h else 'self'; break
    dist0 = np.hypot(*(pl[i, m_best, :2] - ball[i, :2]))
    rows.append((who, best, s, dist0, closest, ball[last, 0], ball[last, 1], last - i))
  return rows

def report(rows, label):
  who = np.array([r[0] for r in rows]); x = np.array([r[1:] for r in rows], float)
  print(label, 'passes', len(rows), {k: round(float(np.mean(who == k)), 4) for k in ('mate', 'taker', 'end')})
  e = who == 'end'
  print('  end passes', e.sum(), ' aim err q25/50/75 %.1f %.1f %.1f' % tuple(np.quantile(x[e, 0], [.25, .5, .75])),
        ' closest to aimed mate q25/50/75 %.2f %.2f %.2f' % tuple(np.quantile(x[e, 3], [.25, .5, .75])),
        ' start dist q50 %.1f' % np.median(x[e, 2]), ' cycles q50 %.0f' % np.median(x[e, 6]))
  for lo, hi in ((0, 1.5), (1.5, 3), (3, 99)):
    m = e & (x[:, 3] >= lo) & (x[:, 3] < hi)
    print('   closest %.1f-%.1f m: %d' % (lo, hi, m.sum()))
  # receptions: the share that passed within 1.5 m of the aimed mate and still went out
  near = x[:, 3] < 1.5
  print('  of passes coming within 1.5 m of the aimed mate: %d, mate %.4f taker %.4f end %.4f' % (
        near.sum(), np.mean(who[near] == 'mate'), np.mean(who[near] == 'taker'), np.mean(who[near] == 'end')))

report(passes(drop_reset(sr.read_game_log(D + '/keepaway.rcg', D + '/keepaway.kwy', n))), 'server')
report(passes(gap_stats.ours(os.environ.get('POLICY', 'hand-2005'), vision, n, 0)), 'ours  ')
