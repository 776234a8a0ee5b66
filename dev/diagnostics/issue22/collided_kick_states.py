"""The states of a keeper's kick right after a collision (no taker in reach): the ball's
distance and speed, the keeper's speed, how far the collision moved it (true position against
last position + velocity), and whether the ball is out of its reach next cycle.
python collided_kick_states.py DIR VISION N"""
import os, sys
import numpy as np
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..', 'scripts'))
import gap_stats
from reset_rows import drop_reset
from keepaway_mj.experiments import server_replay as sr
D, vision, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
R = 1.085
def look(data, label):
  ball, pl, ep, cnt = data['ball'], data['players'], data['episode'], data['counts']
  d = np.sqrt(((pl[:, :, :2] - ball[:, None, :2]) ** 2).sum(2))
  rows = []
  for i in range(2, len(ep) - 1):
    if ep[i - 2] != ep[i] or ep[i + 1] != ep[i]: continue
    if (d[i, 3:] < R).any(): continue
    for h in range(3):
      if d[i, h] > R or cnt[i + 1, h, 0] <= cnt[i, h, 0]: continue
      shift = pl[i, h, :2] - pl[i - 1, h, :2] - pl[i, h, 2:4] / 0.4
      if np.hypot(*shift) <= 0.05: continue
      rows.append((d[i, h], np.hypot(*ball[i, 2:]), np.hypot(*pl[i, h, 2:4]), np.hypot(*shift), d[i + 1, h] > R,
                   d[i - 1, h], np.hypot(*ball[i - 1, 2:])))
  a = np.array(rows, float)
  q = lambda x: '%.2f/%.2f/%.2f' % tuple(np.percentile(x, [10, 50, 90]))
  print(label, 'collided kicks', len(a), '| ball dist', q(a[:, 0]), 'ball speed', q(a[:, 1]), 'own speed', q(a[:, 2]), 'shift', q(a[:, 3]),
        'lost next %.3f | cycle before: ball dist' % a[:, 4].mean(), q(a[:, 5]), 'ball speed', q(a[:, 6]))
look(drop_reset(sr.read_game_log(D + '/keepaway.rcg', D + '/keepaway.kwy', n)), 'server')
look(gap_stats.ours('hand-2005', vision, n, 0), 'ours  ')
