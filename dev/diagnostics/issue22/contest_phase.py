"""Episode phases, server log against ours: cycles until a taker first reaches the ball, and
after it (the contest), with who was in range.  POLICY=hold python contest_phase.py DIR VISION N"""
import os, sys
import numpy as np
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..', 'scripts'))
import gap_stats
from reset_rows import drop_reset
from keepaway_mj.experiments import server_replay as sr
D, vision, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
R2 = 1.085 ** 2
def phases(data, label):
  ball, pl, ep = data['ball'], data['players'], data['episode']
  d2 = ((pl[:, :, :2] - ball[:, None, :2]) ** 2).sum(2)
  kk = (d2[:, :3] < R2).any(1); tk = (d2[:, 3:] < R2).any(1)
  rows = []
  for e in np.unique(ep):
    idx = np.flatnonzero(ep == e); k, t = kk[idx], tk[idx]
    L = len(idx); first = np.flatnonzero(t)
    f = first[0] if len(first) else L
    after = slice(f, L)
    rows.append((L, f, L - f, t[after].sum(), (k[after] & ~t[after]).sum(), (~k[after] & ~t[after]).sum(),
                 (k[after] & t[after]).sum()))
  a = np.array(rows, float)
  print(label, 'episodes', len(a), 'length %.2f  to first taker %.2f  after %.2f  | after: taker in %.2f, keeper only %.2f, none %.2f, both %.2f'
        % tuple(a.mean(0)))
  reached = a[:, 1] < a[:, 0]
  print('   reached in %.3f of episodes; among them length %.2f, first %.2f, after %.2f' % (reached.mean(), a[reached, 0].mean(), a[reached, 1].mean(), a[reached, 2].mean()))
  print('   not reached: length %.2f' % a[~reached, 0].mean())
phases(drop_reset(sr.read_game_log(D + '/keepaway.rcg', D + '/keepaway.kwy', n)), 'server')
phases(gap_stats.ours(os.environ.get('POLICY', 'hand-2005'), vision, n, 0), 'ours  ')
