"""GetOpen commands: ours vs the framework's origin (transcription, vel0/body0), against the logged commands."""
import sys, math, collections, numpy as np
sys.path.insert(0, '/tmp/gap'); import fw
from keepaway_mj import constants
from keepaway_mj.skills.getopen import get_open_command
from keepaway_mj.skills.gotoball import go_to_ball, KEEPERS_FORWARD, nearest_known_distance
from keepaway_mj.server import DASH, TURN
z = np.load(sys.argv[1]); body0 = float(sys.argv[2]) if len(sys.argv) > 2 else 0.0
rows, idx, BALL, PL = z['rows'], z['idx'], z['ball'], z['players']
c = constants.make(20.0)[0]
def match(cmd, fwc):
  kind, pw, dr = cmd
  if kind != fwc[0]: return False
  if kind == DASH: return abs(pw - fwc[1]) * 100 <= 1.0
  if kind == TURN: return abs(((dr - fwc[2]) * 180 + 180) % 360 - 180) <= 1.0
  return True
def sent(v, s): return float(int(v * s + (1e-9 if v >= 0 else -1e-9))) / s
tab = collections.Counter(); out = np.zeros(4)
for r, i in zip(rows, idx):
  ball, p = BALL[i], PL[i]
  pos = np.vstack([ball[:2], p[:, :2]]); vel = np.vstack([ball[2:], p[:, 2:4]])
  heading = np.radians(p[:, 4]); conf = np.ones(6)
  for k in range(3):
    if int(r[6, k]) != 0: continue   # our GetOpen cycles only
    me = k + 1
    fwc = (int(r[3, k]), r[4, k], r[5, k])
    held = any(np.hypot(*(pos[j] - pos[0])) < fw.KICK for j in range(1, 4))
    states = [(tuple(p[j, :2]), tuple(p[j, 2:4]), p[j, 4]) if j == k else (tuple(p[j, :2]), (0.0, 0.0), body0) for j in range(5)]
    who, n = fw.fastest_teammate_features(tuple(ball), states, k)
    if who == k:
      tab[(held, 'fw says intercept')] += 1
      continue
    m = fw.cycles_to_object(tuple(ball), states[who], False) if who is not None else 0
    ox, oy = fw.ball_after(tuple(ball), m)
    get_open_command(me, pos, vel, heading[k], ox, oy, 4, c, out)
    op = (int(out[0]), sent(out[1], 100), sent(out[2], 180))
    tab[(held, 'fw-origin', match(op, fwc))] += 1
    tab[(held, 'ours', match((int(r[0, k]), r[1, k], r[2, k]), fwc))] += 1
for key in sorted(tab, key=str): print(key, tab[key])
