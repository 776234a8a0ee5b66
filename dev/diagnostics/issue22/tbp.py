"""Hold starts where the server's taker reached the ball before the pass: the commands, server vs ours."""
import sys, collections, numpy as np
sys.path.insert(0, '/work/wt-gap/scripts'); import step_server_log as ssl
from keepaway_mj.experiments import server_replay as sr
from keepaway_mj.tasks import keepaway as kt
from keepaway_mj.decisions import policies
from keepaway_mj.decisions.policy_space import Team
from keepaway_mj.skills import SKILL_NAMES
D = '/tmp/srv/full-hand'; n = int(sys.argv[1]); H = 8; show = int(sys.argv[2])
data = sr.read_game_log(D + '/keepaway.rcg', D + '/keepaway.kwy', n)
spans = sr._episodes(D + '/keepaway.kwy', n)
cycle, episode = data['cycle'], data['episode']
cmds = ssl.read_commands(D + '/keepaway.rcl', int(cycle[-1]))
env = kt.load(seed=7, vision='full', noise=False); task, physics = env.task, env.physics; env.reset()
team = Team(3, 2, 20.0, policies.make('hand-2005', 3, 2, seed=1), fullstate=True)
R2 = 1.085 ** 2
K = {0: '-', 1: 'D', 2: 'T', 3: 'K'}
shown = 0
for i in range(1, len(cycle) - H):
  if int(cycle[i]) - spans[episode[i]][0] <= 5: continue
  b = data['ball'][i]; p = data['players'][i]
  d = ((p[:, :2] - b[:2]) ** 2).sum(1)
  if not ((d[:3] < R2).any() and not (d[3:] < R2).any() and np.hypot(*b[2:]) < 0.5): continue
  if not (3 <= np.sqrt(d[3:].min()) < 5): continue
  h0 = int(np.argmin(d[:3]))
  # server: taker kickable before the ball leaves at > 1.2
  ev = None
  for j in range(i + 1, i + H):
    if episode[j] != episode[i] or int(cycle[j]) >= spans[episode[i]][1]: break
    dj = ((data['players'][j, :, :2] - data['ball'][j, :2]) ** 2).sum(1)
    if (dj[3:] < R2).any(): ev = j; break
    if np.hypot(*data['ball'][j, 2:]) > 1.2 and dj[h0] >= R2: break
  if ev is None: continue
  shown += 1
  if shown > show: break
  print(f"--- start i{i} cycle {int(cycle[i])} holder K{h0}, taker touch at +{ev - i}")
  team.reset()
  for j in range(i, ev + 1):
    bj = data['ball'][j]; pj = data['players'][j]
    pos = np.vstack([bj[None, :2], pj[:, :2]]); vel = np.vstack([bj[None, 2:], pj[:, 2:4]])
    obs = task._vision.observe(0, pos, vel, np.radians(pj[:, 4]), np.radians(pj[:, 5]))
    for f in team.plan(obs):
      team.carry_out(f, team.policy.decide(team.states[f].copy(), f, 0))
    a = team.send(); t = int(cycle[j]); c = cmds.get(t)
    dj = np.sqrt(((pj[:, :2] - bj[:2]) ** 2).sum(1))
    srvc = f"{K[int(c[0][h0])]} p{c[1][h0]*100:.0f} d{c[2][h0]*180:.0f}" if c else "?"
    print(f"  +{j - i}: ball d_holder {dj[h0]:.2f} v {np.hypot(*bj[2:]):.2f} takers {dj[3]:.2f} {dj[4]:.2f} | holder srv {srvc} ours {SKILL_NAMES[team.modes[h0]]} {K[int(a['command'][h0])]} p{a['power'][h0]*100:.0f} d{a['direction'][h0]*180:.0f} | state k1t1 {team.states[h0][3]:.2f}")
