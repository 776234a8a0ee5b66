"""The episode's start, server log against ours: the cycle (after the referee's reset) at
which a keeper first has the ball within reach, and the nearest keeper's distance to the
ball by cycle.  POLICY=random python start_kickable.py DIR VISION N"""
import os, sys
import numpy as np
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..', 'scripts'))
import gap_stats
from reset_rows import drop_reset
from keepaway_mj.experiments import server_replay as sr
D, vision, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
R = 1.085

def show(data, label, offset):
  """`offset`: the cycle after the reset of each episode's first row (the server's first row
  is the cycle after it: its reset row closes the episode before)."""
  ep, b, p = data['episode'], data['ball'], data['players']
  dist = np.hypot(*(p[:, :3, :2] - b[:, None, :2]).transpose(2, 0, 1)).min(1)
  firsts, table = [], np.full((len(np.unique(ep)), 10), np.nan)
  for k, e in enumerate(np.unique(ep)):
    dd = dist[ep == e]
    m = min(10 - offset, len(dd)); table[k, offset:offset + m] = dd[:m]
    kk = np.flatnonzero(dd < R)
    if len(kk):
      firsts.append(kk[0] + offset)
  print(label, 'first kickable cycle mean %.2f, q10/50/90 %s' % (np.mean(firsts), np.quantile(firsts, [.1, .5, .9])),
        'counts by cycle', np.bincount(firsts)[:12])
  print('   nearest keeper to the ball by cycle', ' '.join('%.2f' % x for x in np.nanmean(table[:, offset:], 0)))
  # The takers' approach: the nearest taker's distance to the ball at cycles 0, 5, .. 30
  # (episodes still running), and the first cycle a taker is within 2 m of it.
  td = np.hypot(*(p[:, 3:, :2] - b[:, None, :2]).transpose(2, 0, 1)).min(1)
  at, near = {k: [] for k in range(0, 31, 5)}, []
  for e in np.unique(ep):
    dd = td[ep == e]
    for k in at:
      if 0 <= k - offset < len(dd):
        at[k].append(dd[k - offset])
    kk = np.flatnonzero(dd < 2.0)
    near.append(kk[0] + offset if len(kk) else np.nan)
  print('   nearest taker to the ball at cycle', ' '.join('%d: %.2f' % (k, np.mean(v)) for k, v in at.items() if v),
        '; first within 2 m: cycle %.2f (q10/50/90 %s)' % (np.nanmean(near), np.nanquantile(near, [.1, .5, .9])))

show(drop_reset(sr.read_game_log(D + '/keepaway.rcg', D + '/keepaway.kwy', n)), 'server', 1)
show(gap_stats.ours(os.environ.get('POLICY', 'hand-2005'), vision, n, 0), 'ours  ', 0)
