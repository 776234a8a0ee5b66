"""Possession statistics from logs: server (rcg) vs ours (gap_stats.ours). POLICY=hold python possession_stats.py DIR VISION N (default policy hand-2005)"""
import os, sys, collections
import numpy as np
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..', 'scripts'))
import gap_stats
from reset_rows import drop_reset
from keepaway_mj.experiments import server_replay as sr
D, vision, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
R2 = 1.085 ** 2
def stats(data, label):
  ball, pl, ep = data['ball'], data['players'], data['episode']
  d2 = ((pl[:, :, :2] - ball[:, None, :2]) ** 2).sum(2)
  kk = d2[:, :3] < R2; tk = (d2[:, 3:] < R2).any(1)
  holder = np.where(kk.any(1), np.argmin(np.where(kk, d2[:, :3], 99), 1), -1)
  N = len(ep); out = collections.Counter(); leave = []; haz = collections.Counter(); atrisk = collections.Counter()
  after = collections.Counter()
  for i in range(1, N):
    if ep[i] != ep[i - 1] or holder[i] < 0 or holder[i - 1] == holder[i] or tk[i]: continue
    h = holder[i]; res = None
    for s in range(1, 40):
      j = i + s
      if j >= N or ep[j] != ep[i]: res = ('end', s); break
      atrisk[s] += 1
      if tk[j]: res = ('taker', s); haz[s] += 1; break
      if d2[j, h] > R2: res = ('left', s); break
    if res is None: res = ('long', 40)
    out[res[0]] += 1
    if res[0] == 'left':
      leave.append(res[1])
      # who next has the ball kickable (after leaving), within 30 cycles
      who = 'none'
      for s in range(res[1], res[1] + 30):
        j = i + s
        if j >= N or ep[j] != ep[i]: who = 'end'; break
        if tk[j]: who = 'taker'; break
        if holder[j] >= 0 and holder[j] != h: who = 'mate'; break
        if holder[j] == h and s > res[1] + 2: who = 'self'; break
      after[who] += 1
  tot = sum(out.values()); la = sum(after.values())
  print(label, 'episodes', len(set(ep.tolist())), 'possessions', tot, {k: round(v / tot, 4) for k, v in sorted(out.items())},
        'leave mean %.2f' % np.mean(leave), 'after leaving', {k: round(v / la, 4) for k, v in sorted(after.items())})
  print('   hazard', ' '.join('%d:%.3f' % (s, haz[s] / max(atrisk[s], 1)) for s in range(1, 13)))
srv = drop_reset(sr.read_game_log(D + '/keepaway.rcg', D + '/keepaway.kwy', n))
stats(srv, 'server')
ours = gap_stats.ours(os.environ.get('POLICY', 'hand-2005'), vision, n, 0)
stats(ours, 'ours  ')
