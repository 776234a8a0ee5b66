"""The flights between keepers, server log against ours: for each pass (a keeper's last cycle
with the ball in reach, then another keeper's first), how many cycles after the kick the
receiver first moves toward the ball (its velocity toward the ball above 0.2 m/cycle), the
ball's speed as it leaves, and the flight's length.  POLICY=random python flight_receiver.py DIR VISION N"""
import os, sys
import numpy as np
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..', 'scripts'))
import gap_stats
from reset_rows import drop_reset
from keepaway_mj.experiments import server_replay as sr
D, vision, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
R2 = 1.085 ** 2


def flights(data, label):
  ball, pl, ep = data['ball'], data['players'], data['episode']
  d2 = ((pl[:, :, :2] - ball[:, None, :2]) ** 2).sum(2)
  kk = d2[:, :3] < R2
  react, speed, length, dist0 = [], [], [], []
  for e in np.unique(ep):
    idx = np.flatnonzero(ep == e)
    k = kk[idx]
    holder = np.where(k.any(1), np.argmax(k, 1), -1)
    t = 0
    while t < len(idx) - 1:
      if holder[t] >= 0 and holder[t + 1] < 0:
        a = t
        b = a + 1
        while b < len(idx) and holder[b] < 0:
          b += 1
        if b < len(idx) and holder[b] != holder[a]:
          r = holder[b]
          first = None
          for c in range(a + 1, b + 1):
            p = pl[idx[c], r]; bl = ball[idx[c]]
            to = bl[:2] - p[:2]; dn = np.hypot(*to)
            if dn > 0 and (p[2] * to[0] + p[3] * to[1]) / dn > 0.2:
              first = c - a
              break
          react.append(first if first is not None else b - a)
          speed.append(np.hypot(*ball[idx[a + 1], 2:4]))
          length.append(b - a - 1)
          dist0.append(np.sqrt(d2[idx[a + 1], r]))
        t = b
      else:
        t += 1
  react, length = np.array(react), np.array(length)
  print(label, 'flights %d: length %.2f cycles; ball speed after the kick %.3f m/cycle; receiver %.2f m off; '
        'receiver moves toward the ball after %.2f cycles (shares 1..5: %s)' % (
            len(length), length.mean(), np.mean(speed), np.mean(dist0), react.mean(),
            ' '.join('%.3f' % np.mean(react == c) for c in range(1, 6))))


flights(drop_reset(sr.read_game_log(D + '/keepaway.rcg', D + '/keepaway.kwy', n)), 'server')
flights(gap_stats.ours(os.environ.get('POLICY', 'hand-2005'), vision, n, 0), 'ours  ')
