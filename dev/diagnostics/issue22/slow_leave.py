"""Slow leavings (the ball leaves the holder under 1.2 m/cycle, no taker in reach): what the
holder did in its last cycle with the ball (kicked or not) and whether it had collided the
cycle before that.  python slow_leave.py DIR VISION N"""
import os, sys, collections
import numpy as np
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..', 'scripts'))
import gap_stats
from reset_rows import drop_reset
from keepaway_mj.experiments import server_replay as sr
D, vision, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
R2 = 1.085 ** 2
def look(data, label):
  ball, pl, ep, cnt = data['ball'], data['players'], data['episode'], data['counts']
  d2 = ((pl[:, :, :2] - ball[:, None, :2]) ** 2).sum(2)
  kk = d2[:, :3] < R2; tk = (d2[:, 3:] < R2).any(1)
  holder = np.where(kk.any(1), np.argmin(np.where(kk, d2[:, :3], 99), 1), -1)
  c = collections.Counter(); holds = collections.Counter()
  for i in range(2, len(ep) - 1):
    h = holder[i - 1]
    if h < 0 or ep[i] != ep[i - 2]: continue
    kicked = cnt[i, h, 0] > cnt[i - 1, h, 0]
    coll = np.hypot(*(pl[i - 1, h, :2] - pl[i - 2, h, :2] - pl[i - 1, h, 2:4] / 0.4)) > 0.05
    if kicked and not tk[i - 1]:
      holds[coll] += 1
    if holder[i] >= 0 or tk[i] or tk[i - 1]: continue
    if np.hypot(*ball[i, 2:]) > 1.2: continue
    c[(kicked, coll)] += 1
  tot = sum(c.values())
  print(label, 'slow leavings', tot, {('kick' if k else 'nokick') + ('+collided' if cl else ''): v for (k, cl), v in sorted(c.items())},
        '| holder kicks with no taker in reach: after a collision %d of %d' % (holds[True], holds[True] + holds[False]))
look(drop_reset(sr.read_game_log(D + '/keepaway.rcg', D + '/keepaway.kwy', n)), 'server')
look(gap_stats.ours('hand-2005', vision, n, 0), 'ours  ')
