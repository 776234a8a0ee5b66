"""Always Hold contests: in the cycles where only a taker is within reach of the ball and a
taker's kick is counted, what follows one cycle on: the ball's distance from that taker, the
ball's speed, whether the taker or the ball moved other than its velocity said (a collision),
and the taker's speed before.  POLICY=hold python taker_kick_next.py DIR VISION N"""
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
  for i in range(1, len(ep) - 2):
    if ep[i + 1] != ep[i] or ep[i + 2] != ep[i]: continue
    if (d[i, :3] < R).any() or not (d[i, 3:] < R).any(): continue
    k = 3 + int(np.argmin(d[i, 3:]))
    if cnt[i + 1, k, 0] - cnt[i, k, 0] <= 0: continue
    # the state after this cycle's kick is i+1
    tmove = np.hypot(*(pl[i + 1, k, :2] - pl[i, k, :2] - pl[i + 1, k, 2:4] / 0.4))
    bmove = np.hypot(*(ball[i + 1, :2] - ball[i, :2] - ball[i + 1, 2:] / 0.94))
    rows.append((d[i + 1, k], np.hypot(*ball[i + 1, 2:]), tmove > 0.02, bmove > 0.02, np.hypot(*pl[i, k, 2:4]), d[i, k],
                 (d[i + 1] < R).any()))
  a = np.array(rows, float)
  print(label, 'taker kicks alone in reach', len(a), '| next: ball from taker med %.2f, out of its reach %.2f, nobody in reach %.2f; ball speed med %.2f; taker collided %.2f, ball collided %.2f; taker speed before med %.2f; ball dist before med %.2f'
        % (np.median(a[:, 0]), (a[:, 0] > R).mean(), 1 - a[:, 6].mean(), np.median(a[:, 1]), a[:, 2].mean(), a[:, 3].mean(), np.median(a[:, 4]), np.median(a[:, 5])))
  h, e = np.histogram(a[:, 0], bins=[0, 0.4, 0.6, 0.8, 1.0, 1.085, 1.3, 1.6, 2.5, 9])
  print('   next ball-taker distance histogram:', ' '.join('%.2f-%.2f:%.2f' % (e[j], e[j + 1], h[j] / len(a)) for j in range(len(h))))
look(drop_reset(sr.read_game_log(D + '/keepaway.rcg', D + '/keepaway.kwy', n)), 'server')
look(gap_stats.ours(os.environ.get('POLICY', 'hand-2005'), vision, n, 0), 'ours  ')
