"""From hold states, K steps of our noisy physics with the server's logged commands (M draws);
where the server's actual state falls in our spread (PIT), per quantity."""
import sys, numpy as np
sys.path.insert(0, '/work/wt-gap/scripts'); import step_server_log as ssl
from keepaway_mj.experiments import server_replay as sr
from keepaway_mj.tasks import keepaway as kt
from keepaway_mj.decisions import policies
from keepaway_mj.decisions.policy_space import Team
team = Team(3, 2, 20.0, policies.make('hand-2005', 3, 2, seed=1), fullstate=True)
OURS = len(sys.argv) > 5 and sys.argv[5] == 'ours'
D = '/tmp/srv/full-hand'; n = int(sys.argv[1]); K = int(sys.argv[2]); M = int(sys.argv[3]); sel = sys.argv[4]
data = sr.read_game_log(D + '/keepaway.rcg', D + '/keepaway.kwy', n)
spans = sr._episodes(D + '/keepaway.kwy', n)
cycle, episode = data['cycle'], data['episode']
cmds = ssl.read_commands(D + '/keepaway.rcl', int(cycle[-1]))
env = kt.load(seed=0, vision='full', noise=True); physics = env.physics; env.reset()
rng = np.random.default_rng(3)
R2 = 1.085 ** 2
pits = {q: [] for q in ('taker-ball', 'holder-ball', 'taker-holder', 'ball speed', 'taker speed')}
def quants(pos, vel, h0):
  d = np.sqrt(((pos[1:] - pos[0]) ** 2).sum(1))
  t = 3 + int(np.argmin(d[3:]))
  return {'taker-ball': d[3:].min(), 'holder-ball': d[h0], 'taker-holder': np.hypot(*(pos[1 + t] - pos[1 + h0])),
          'ball speed': np.hypot(*vel[0]), 'taker speed': np.hypot(*vel[1 + t])}
for i in range(1, len(cycle) - K):
  if int(cycle[i]) - spans[episode[i]][0] <= 5 or int(cycle[i]) + K >= spans[episode[i]][1] or episode[i + K] != episode[i]: continue
  b = data['ball'][i]; p = data['players'][i]
  d = ((p[:, :2] - b[:2]) ** 2).sum(1)
  if sel == 'hold' and not ((d[:3] < R2).any() and not (d[3:] < R2).any() and np.hypot(*b[2:]) < 0.5 and 2 <= np.sqrt(d[3:].min()) < 5): continue
  if sel == 'approach' and not ((d[:3] < R2).any() and 2 <= np.sqrt(d[3:].min()) < 6): continue
  if any(int(cycle[i]) + k not in cmds for k in range(K)): continue
  h0 = int(np.argmin(d[:3]))
  pos0 = np.vstack([b[None, :2], p[:, :2]]); vel0 = np.vstack([b[None, 2:], p[:, 2:4]])
  samples = []
  for m in range(M):
    physics.set_positions(pos0); physics.set_velocities(vel0)
    physics.set_headings(np.radians(p[:, 4])); physics.set_necks(np.radians(p[:, 5])); physics.after_reset()
    team.reset()
    for k in range(K):
      if OURS:
        pp, vv, hh, nn = [a.copy() for a in physics.state()]
        obs = env.task._vision.observe(0, pp, vv, hh, nn)
        for f in team.plan(obs):
          team.carry_out(f, team.policy.decide(team.states[f].copy(), f, 0))
        a = team.send(); c, pw, dr, nk = a['command'], a['power'], a['direction'], a['neck']
      else:
        c, pw, dr, nk = cmds[int(cycle[i]) + k]
      physics.apply_commands(c, np.clip(pw, -1, 1), np.clip(dr, -1, 1), np.clip(nk, -1, 1), rng.random(17))
      physics.step()
    samples.append(quants(physics.positions(), physics.velocities(), h0))
  j = i + K
  srv = quants(np.vstack([data['ball'][j, None, :2], data['players'][j, :, :2]]), np.vstack([data['ball'][j, None, 2:], data['players'][j, :, 2:4]]), h0)
  for q in pits:
    s = np.array([x[q] for x in samples])
    pits[q].append(((s < srv[q]).sum() + 0.5 * (s == srv[q]).sum()) / M)
print(sel, 'K', K, 'starts', len(pits['taker-ball']))
for q, v in pits.items():
  v = np.array(v)
  h = np.histogram(v, bins=5, range=(0, 1))[0] / len(v)
  print(f"  {q:13s} mean PIT {v.mean():.3f} (0.5 = calibrated; <0.5: server smaller)  quintiles {np.round(h, 3)}")
