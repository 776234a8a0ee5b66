"""Where an episode's time goes, server log against ours: the start (to the first keeper
possession), the holds (a keeper has the ball kickable), the flights (between a keeper's last
kickable cycle and the next one's first) and the end (the last possession to the episode's end).
POLICY=random python timeparts.py DIR VISION N"""
import os, sys
import numpy as np
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..', 'scripts'))
import gap_stats
from reset_rows import drop_reset
from keepaway_mj.experiments import server_replay as sr
D, vision, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
R2 = 1.085 ** 2

def parts(data, label):
  ball, pl, ep = data['ball'], data['players'], data['episode']
  d2 = ((pl[:, :, :2] - ball[:, None, :2]) ** 2).sum(2)
  kk = d2[:, :3] < R2
  out = {'cycles': [], 'start': [], 'hold': [], 'flight': [], 'end': [], 'npos': [], 'flight_len': [], 'pass_dist': []}
  for e in np.unique(ep):
    idx = np.flatnonzero(ep == e); k = kk[idx].any(1)
    out['cycles'].append(len(idx) - 1)
    if not k.any():
      continue
    first = np.argmax(k); last = len(k) - 1 - np.argmax(k[::-1])
    out['start'].append(first); out['end'].append(len(idx) - 1 - last)
    out['hold'].append(k[first:last + 1].sum()); out['flight'].append((~k[first:last + 1]).sum())
    # runs of kickable cycles: possessions; the flights between them
    runs = np.flatnonzero(np.diff(np.r_[0, k.astype(int), 0]) == 1)
    out['npos'].append(len(runs))
    ends = np.flatnonzero(np.diff(np.r_[0, k.astype(int), 0]) == -1) - 1
    for a, b in zip(ends[:-1], runs[1:]):
      out['flight_len'].append(b - a - 1)
      out['pass_dist'].append(np.hypot(*(ball[idx[b], :2] - ball[idx[a], :2])))
  c = lambda k: np.mean(out[k]) / 10
  print(label, 'episodes %d: %.3f s = start %.3f + hold %.3f + flight %.3f + end %.3f;' % (
        len(out['cycles']), c('cycles'), c('start'), c('hold'), c('flight'), c('end')),
        'possessions %.2f, flight %.2f cycles, %.2f m' % (np.mean(out['npos']), np.mean(out['flight_len']),
                                                          np.mean(out['pass_dist'])))

parts(drop_reset(sr.read_game_log(D + '/keepaway.rcg', D + '/keepaway.kwy', n)), 'server')
parts(gap_stats.ours(os.environ.get('POLICY', 'hand-2005'), vision, n, 0), 'ours  ')
