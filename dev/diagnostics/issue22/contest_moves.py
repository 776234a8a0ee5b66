"""After a taker first reaches the ball: who kicked in each cycle (counts), the state
transitions (K keeper only, T taker only, B both, N none in range) and the ball's speed.
POLICY=hold python contest_moves.py DIR VISION N"""
import os, sys, collections
import numpy as np
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..', 'scripts'))
import gap_stats
from reset_rows import drop_reset
from keepaway_mj.experiments import server_replay as sr
D, vision, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
R2 = 1.085 ** 2
def moves(data, label):
  ball, pl, ep, cnt = data['ball'], data['players'], data['episode'], data['counts']
  d2 = ((pl[:, :, :2] - ball[:, None, :2]) ** 2).sum(2)
  kk = (d2[:, :3] < R2).any(1); tk = (d2[:, 3:] < R2).any(1)
  st = np.where(kk & tk, 'B', np.where(kk, 'K', np.where(tk, 'T', 'N')))
  speed = np.hypot(ball[:, 2], ball[:, 3])
  trans = collections.Counter(); kicks = collections.Counter(); spd = collections.defaultdict(list)
  for e in np.unique(ep):
    idx = np.flatnonzero(ep == e); f = np.flatnonzero(tk[idx])
    if not len(f): continue
    for a in range(f[0], len(idx) - 1):
      i, j = idx[a], idx[a + 1]
      dk = cnt[j, :, 0] - cnt[i, :, 0]          # kicks counted between i and j
      who = ('k' if (dk[:3] > 0).any() else '-') + ('t' if (dk[3:] > 0).any() else '-')
      trans[(st[i], st[j])] += 1; kicks[(st[i], who)] += 1
      spd[(st[i], who)].append(speed[j])
  tot = sum(trans.values())
  print(label, 'transitions after first reach:', tot)
  for s in 'KTBN':
    row = {t: trans[(s, t)] for t in 'KTBN'}; m = sum(row.values())
    if m: print('  from %s (%d): ' % (s, m) + ' '.join('%s %.2f' % (t, row[t] / m) for t in 'KTBN'))
  for s in 'KTB':
    row = {w: kicks[(s, w)] for w in ('kt', 'k-', '-t', '--')}; m = sum(row.values())
    if m: print('  kicks in %s: ' % s + ' '.join('%s %.2f (speed after %.2f)' % (w, row[w] / m, np.mean(spd[(s, w)]) if spd[(s, w)] else 0) for w in row))
moves(drop_reset(sr.read_game_log(D + '/keepaway.rcg', D + '/keepaway.kwy', n)), 'server')
moves(gap_stats.ours(os.environ.get('POLICY', 'hand-2005'), vision, n, 0), 'ours  ')
