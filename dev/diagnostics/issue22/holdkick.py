"""Hold kicks (holder kicks, nearest taker > 5 m so no pass): holder–ball distance next cycle."""
import os, sys
import numpy as np
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..', 'scripts'))
import gap_stats
from keepaway_mj.experiments import server_replay as sr
D, vision, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
R = 1.085
def st(data, label):
  ball, pl, ep, cnt = data['ball'], data['players'], data['episode'], data['counts']
  out = []
  for i in range(len(ep) - 1):
    if ep[i + 1] != ep[i]: continue
    d = np.hypot(*(pl[i, :3, :2] - ball[i, None, :2]).T)
    h = int(np.argmin(d))
    if d[h] > R: continue
    if np.hypot(*(pl[i, 3:, :2] - ball[i, None, :2]).T).min() < 5.5: continue
    if cnt[i + 1, h, 0] - cnt[i, h, 0] <= 0: continue     # kicked
    out.append(np.hypot(*(pl[i + 1, h, :2] - ball[i + 1, :2])))
  out = np.array(out)
  print(label, len(out), 'next dist mean %.3f  q10/50/90 %s  share > 1.085: %.4f  > 0.9: %.4f' % (out.mean(), np.round(np.percentile(out, [10, 50, 90]), 3), (out > R).mean(), (out > 0.9).mean()))
st(sr.read_game_log(D + '/keepaway.rcg', D + '/keepaway.kwy', n), 'server')
st(gap_stats.ours('hand-2005', vision, n, 0), 'ours  ')
