"""The takers' commands by their distance to the ball, server log against ours: for every
cycle, each taker's body command (from the command counts of this row and the next) binned by
its distance to the ball and its rank among the takers (0: the nearer).
SKIP=k leaves out each episode's first k cycles after the reset's.  POLICY=hold python contest_commands.py DIR VISION N"""
import collections, os, sys
import numpy as np
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..', 'scripts'))
import gap_stats
from reset_rows import drop_reset
from keepaway_mj.experiments import server_replay as sr
D, vision, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
BINS = (0.0, 1.085, 1.5, 2.0, 3.0, 5.0, 1e9)
NAMES = {3: 'kick', 1: 'dash', 2: 'turn', 0: 'none'}


def table(data, label, offset):
  """`offset`: the cycle after the reset of each episode's first row (the server's rows start a
  cycle after it, so its reset cycle's commands are not in its counts: ours are left out too)."""
  ball, pl, ep, counts = data['ball'], data['players'], data['episode'], data['counts']
  out = collections.Counter()
  skip, first = int(os.environ.get('SKIP', '0')), {}
  for i in range(len(ep) - 1):
    first.setdefault(ep[i], i)
    if ep[i + 1] != ep[i] or i - first[ep[i]] + offset < 1 + skip:
      continue
    sent = sr._sent(counts[i], counts[i + 1])
    d = np.hypot(*(pl[i, 3:, :2] - ball[i, :2]).T)
    order = np.argsort(d)
    for rank, t in enumerate(order):
      b = np.searchsorted(BINS, d[t], side='right') - 1
      out[(rank, b, NAMES[int(sent[3 + t])])] += 1
  for rank in (0, 1):
    for b in range(len(BINS) - 1):
      tot = sum(out[(rank, b, k)] for k in NAMES.values())
      if tot:
        print(label, 'taker rank %d, %.2f-%.2f m: %6d cycles  ' % (rank, BINS[b], min(BINS[b + 1], 99), tot)
              + '  '.join('%s %.3f' % (k, out[(rank, b, k)] / tot) for k in ('dash', 'turn', 'kick', 'none')))


table(drop_reset(sr.read_game_log(D + '/keepaway.rcg', D + '/keepaway.kwy', n)), 'server', 1)
table(gap_stats.ours(os.environ.get('POLICY', 'hand-2005'), vision, n, 0), 'ours  ', 0)
