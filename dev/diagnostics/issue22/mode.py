"""Which keeper mode (intercept or support) the framework's commands show, against hypotheses
of what its world model holds for the other players' body angle and velocity."""
import sys, math, collections, numpy as np
sys.path.insert(0, '/tmp/gap'); import fw
from keepaway_mj import constants
from keepaway_mj.skills.getopen import get_open_command
from keepaway_mj.skills.gotoball import go_to_ball, KEEPERS_FORWARD, nearest_known_distance
from keepaway_mj.server import DASH, TURN
z = np.load(sys.argv[1]); limit = int(sys.argv[2]) if len(sys.argv) > 2 else 10**9
rows, idx, BALL, PL = z['rows'], z['idx'], z['ball'], z['players']
c = constants.make(20.0)[0]
def match(cmd, fwc):
  kind, pw, dr = cmd
  if kind != fwc[0]: return False
  if kind == DASH: return abs(pw - fwc[1]) * 100 <= 1.0
  if kind == TURN: return abs(((dr - fwc[2]) * 180 + 180) % 360 - 180) <= 1.0
  return True
def sent(v, s): return float(int(v * s + (1e-9 if v >= 0 else -1e-9))) / s
HYP = {"true": lambda p, j: (tuple(p[j, :2]), tuple(p[j, 2:4]), p[j, 4]),
       "vel0": lambda p, j: (tuple(p[j, :2]), (0.0, 0.0), p[j, 4]),
       "vel0body0": lambda p, j: (tuple(p[j, :2]), (0.0, 0.0), 0.0)}
tab = collections.Counter(); out = np.zeros(4)
for r, i in list(zip(rows, idx))[:limit]:
  ball, p = BALL[i], PL[i]
  pos = np.vstack([ball[:2], p[:, :2]]); vel = np.vstack([ball[2:], p[:, 2:4]])
  heading = np.radians(p[:, 4]); conf = np.ones(6)
  for k in range(3):
    me = k + 1
    if np.hypot(*(pos[me] - pos[0])) < fw.KICK: continue
    if any(np.hypot(*(pos[j] - pos[0])) < fw.KICK for j in range(1, 4)): continue   # a keeper has it
    fwc = (int(r[3, k]), r[4, k], r[5, k])
    chase = np.array([np.nan, np.nan, np.inf])
    od = nearest_known_distance(pos, conf, pos[me, 0], pos[me, 1], 4, 6, c)
    go_to_ball(me, pos, vel, heading[k], KEEPERS_FORWARD, od, chase, c, out)
    go = (int(out[0]), sent(out[1], 100), sent(out[2], 180))
    res = {}
    for h, f in HYP.items():
      states = [(tuple(p[j, :2]), tuple(p[j, 2:4]), p[j, 4]) if j == k else f(p, j) for j in range(5)]
      who, n = fw.fastest_teammate_features(tuple(ball), states, k)
      if who == k:
        res[h] = ("go", match(go, fwc))
      else:
        m = fw.cycles_to_object(tuple(ball), states[who], False) if who is not None else 0
        ox, oy = fw.ball_after(tuple(ball), m)
        get_open_command(me, pos, vel, heading[k], ox, oy, 4, c, out)
        op = (int(out[0]), sent(out[1], 100), sent(out[2], 180))
        res[h] = ("open", match(op, fwc))
    tab[("ours", int(r[6, k]), match((int(r[0,k]), r[1,k], r[2,k]), fwc))] += 1
    for h, (m, ok) in res.items():
      tab[(h, m, ok)] += 1
    tab[("n",)] += 1
for key in sorted(tab, key=str): print(key, tab[key])
