"""The chance that the m-th keeper possession of an episode is its last, server log against
ours (keepers lose the ball after it).  POLICY=random python possession_index.py DIR VISION N"""
import os, sys
import numpy as np
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..', 'scripts'))
import gap_stats
from reset_rows import drop_reset
from keepaway_mj.experiments import server_replay as sr
D, vision, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
R2 = 1.085 ** 2

def show(data, label):
  ball, pl, ep = data['ball'], data['players'], data['episode']
  kk = (((pl[:, :3, :2] - ball[:, None, :2]) ** 2).sum(2) < R2).any(1)
  npos = np.array([len(np.flatnonzero(np.diff(np.r_[0, kk[ep == e].astype(int), 0]) == 1))
                   for e in np.unique(ep)])
  print(label, 'possessions %.3f;' % npos.mean(), 'P(last | m-th):',
        ' '.join('%d:%.3f' % (m, np.mean(npos[npos >= m] == m)) for m in range(1, 11)))

show(drop_reset(sr.read_game_log(D + '/keepaway.rcg', D + '/keepaway.kwy', n)), 'server')
show(gap_stats.ours(os.environ.get('POLICY', 'hand-2005'), vision, n, 0), 'ours  ')
