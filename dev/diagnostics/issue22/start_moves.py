"""The episode's start, server log against ours: the first cycle (after the referee's reset)
in which each player moves (a dash: its speed above 0.05 m/cycle the cycle after), for the
keeper nearest the ball, the other keepers and the takers.
POLICY=random python start_moves.py DIR VISION N"""
import os, sys
import numpy as np
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..', 'scripts'))
import gap_stats
from reset_rows import drop_reset
from keepaway_mj.experiments import server_replay as sr
D, vision, n = sys.argv[1], sys.argv[2], int(sys.argv[3])

def hist(groups, label):
  """The share of each group's first dashes in cycles 0..5."""
  for k, v in groups.items():
    v = np.asarray(v, float); v = v[~np.isnan(v)]
    print(label, k, ' '.join('%d:%.3f' % (c, np.mean(v == c)) for c in range(6)))


def show(data, label, offset):
  """`offset`: the cycle after the reset of each episode's first row."""
  ep, b, p = data['episode'], data['ball'], data['players']
  groups = {'nearest keeper': [], 'other keepers': [], 'takers': []}
  for e in np.unique(ep):
    idx = np.flatnonzero(ep == e)
    if len(idx) < 12:
      continue
    pe = p[idx]; speed = np.hypot(pe[:, :, 2], pe[:, :, 3])
    # the row whose velocity shows the first dash: that dash was sent a cycle before it
    first = [offset + np.argmax(speed[:, k] > 0.05) - 1 if (speed[:, k] > 0.05).any() else np.nan
             for k in range(5)]
    start = pe[0]
    near = int(np.argmin(np.hypot(*(start[:3, :2] - b[idx[0], :2]).T)))
    groups['nearest keeper'].append(first[near])
    groups['other keepers'] += [first[k] for k in range(3) if k != near]
    groups['takers'] += first[3:]
  hist(groups, label)
  print(label, '  '.join('%s: first dash in cycle %.2f (q10/50/90 %s)' % (
        k, np.nanmean(v), np.nanquantile(v, [.1, .5, .9])) for k, v in groups.items()))

show(drop_reset(sr.read_game_log(D + '/keepaway.rcg', D + '/keepaway.kwy', n)), 'server', 1)
show(gap_stats.ours(os.environ.get('POLICY', 'hand-2005'), vision, n, 0), 'ours  ', 0)
