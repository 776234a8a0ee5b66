"""How often a player's kick follows a cycle in which it collided (moved other than its
velocity says, by over 5 cm), server log against our game, by the ball's speed after the
kick (a pass or not).  python kick_collided.py DIR VISION N POLICY"""
import os, sys
import numpy as np
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..', 'scripts'))
import gap_stats
from reset_rows import drop_reset
from keepaway_mj.experiments import server_replay as sr
D, vision, n, policy = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
def look(data, label):
  ball, pl, ep, cnt = data['ball'], data['players'], data['episode'], data['counts']
  out = {}
  for side, ks in (('keeper', range(3)), ('taker', range(3, 5))):
    rows = []
    for i in range(1, len(ep) - 1):
      if ep[i - 1] != ep[i] or ep[i + 1] != ep[i]: continue
      for k in ks:
        if cnt[i + 1, k, 0] <= cnt[i, k, 0]: continue
        if np.hypot(*(ball[i, :2] - pl[i, k, :2])) > 1.085: continue      # a fault
        moved = np.hypot(*(pl[i, k, :2] - pl[i - 1, k, :2] - pl[i, k, 2:4] / 0.4))
        rows.append((moved > 0.05, np.hypot(*ball[i + 1, 2:]) / 0.94 > 1.5))
    a = np.array(rows, float)
    p = a[:, 1] > 0
    print(label, side, 'kicks', len(a), 'after a collision: all %.3f, pass-speed (%d) %.3f, others %.3f' % (a[:, 0].mean(), p.sum(), a[p, 0].mean(), a[~p, 0].mean()))
look(drop_reset(sr.read_game_log(D + '/keepaway.rcg', D + '/keepaway.kwy', n)), 'server')
look(gap_stats.ours(policy, vision, n, 0), 'ours  ')
