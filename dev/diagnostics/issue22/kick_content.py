"""See replay of a quantised server log (`server/run.py --game-log --player-log`), comparing
the content of kicks: where exactly one player kicked in the server and ours kicks too, our
kick's ball acceleration (the server's formula on the true state) against the server's (the
ball's velocity change; includes the ball noise).  Also where the kicked ball lies from the
kicker a cycle on.  python kick_content.py RCG KWY MSGDIR N POLICY"""
import sys, math, collections
import numpy as np
from keepaway_mj import constants, server
from keepaway_mj.experiments import see_replay as sr, server_replay
from keepaway_mj.skills import SKILL_NAMES
rcg, kwy, msg, n, policy = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4]), sys.argv[5]
data = sr.read(rcg, kwy, msg, n)
c = constants.make(20.0)
cur = [0]
orig_kicks = sr._kicks
def spy_kicks(d, i, cc):
  cur[0] = i
  return orig_kicks(d, i, cc)
sr._kicks = spy_kicks
rows = collections.defaultdict(list)
class Spy(sr.Team):
  def send(self):
    act = super().send()
    if getattr(self, 'tag', None) != 'server':
      return act
    i = cur[0]
    ep, cyc = data['episode'], data['cycle']
    if i + 1 >= len(cyc) or ep[i + 1] != ep[i] or cyc[i + 1] != cyc[i] + 1:
      return act
    sent = server_replay._sent(data['counts'][i], data['counts'][i + 1])
    if (sent == 3).sum() != 1:
      return act
    k = int(np.flatnonzero(sent == 3)[0])
    if int(act['command'][k]) != 3:
      rows[(k < 3, SKILL_NAMES[self.modes[k]], 'ours not kick')].append((0, 0, 0, 0))
      return act
    ball, pl = data['ball'][i], data['players'][i]
    h = math.radians(pl[k, 4])
    dx, dy = ball[0] - pl[k, 0], ball[1] - pl[k, 1]
    dist = math.hypot(dx, dy)
    f = server.kick_effectiveness(dist, math.remainder(math.atan2(dy, dx) - h, 2 * math.pi), float(c['touch'][0]),
                                  float(c['kickable_margin'][0]), 0.25, 0.25)
    a = act['power'][k] * 2.7 * f
    ang = h + act['direction'][k] * math.pi
    ours = np.array([a * math.cos(ang), a * math.sin(ang)])
    srv = data['ball'][i + 1, 2:] / 0.94 - ball[2:]
    # ball next cycle relative to the kicker's next position (server's), both kicks
    nb_s = data['ball'][i + 1, :2]
    v_o = ball[2:] + ours
    sp = np.hypot(*v_o)
    if sp > 2.7: v_o *= 2.7 / sp
    nb_o = ball[:2] + v_o
    pk = data['players'][i + 1, k, :2]
    rows[(k < 3, SKILL_NAMES[self.modes[k]], 'both kick')].append(
        (np.hypot(*(ours - srv)), np.hypot(*(nb_s - pk)), np.hypot(*(nb_o - pk)), np.hypot(*srv) - np.hypot(*ours)))
    return act
orig_team = sr.Team
made = []
def team_factory(*a, **kw):
  t = Spy(*a, **kw); t.tag = 'server' if not made else 'ours'; made.append(t)
  if len(made) == 2: made.clear()
  return t
sr.Team = team_factory
sr.replay(data, policy)
for key, v in sorted(rows.items()):
  v = np.array(v)
  if key[2] == 'both kick':
    print('keeper' if key[0] else 'taker ', key[1], len(v), '|accel ours-srv| median %.3f p90 %.3f; |srv|-|ours| median %.3f; ball from kicker next: srv %.3f ours %.3f; out of reach srv %.3f ours %.3f'
          % (np.median(v[:, 0]), np.percentile(v[:, 0], 90), np.median(v[:, 3]), np.median(v[:, 1]), np.median(v[:, 2]), (v[:, 1] > 1.085).mean(), (v[:, 2] > 1.085).mean()))
  else:
    print('keeper' if key[0] else 'taker ', key[1], len(v), key[2])
