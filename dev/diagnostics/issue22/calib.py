"""One-step calibration in contest cycles: our noisy step (M draws) with the server's commands;
predicted event probabilities vs the server's next state."""
import sys, numpy as np, collections
sys.path.insert(0, '/work/wt-gap/scripts'); import step_server_log as ssl
from keepaway_mj.experiments import server_replay as sr
from keepaway_mj.tasks import keepaway as kt
D = '/tmp/srv/full-hand'; n = int(sys.argv[1]); M = int(sys.argv[2]); select = sys.argv[3]
data = sr.read_game_log(D + '/keepaway.rcg', D + '/keepaway.kwy', n)
cycle, episode = data['cycle'], data['episode']
spans = sr._episodes(D + '/keepaway.kwy', n)
cmds = ssl.read_commands(D + '/keepaway.rcl', int(cycle[-1]))
env = kt.load(seed=0, vision='full', noise=True); physics = env.physics; env.reset()
rng = np.random.default_rng(1)
R2 = 1.085 ** 2
def events(pos):
  d = ((pos[1:] - pos[0]) ** 2).sum(1)
  return np.array([(d[3:] < R2).any(), (d[:3] < R2).any(), (d[3:] < R2).any() and not (d[:3] < R2).any(),
                   np.sqrt(d[3:].min()), np.sqrt(d[:3].min())])
pred, act = [], []
for i in range(len(cycle) - 1):
  if episode[i + 1] != episode[i] or cycle[i + 1] != cycle[i] + 1: continue
  t = int(cycle[i])
  if t not in cmds or t + 1 >= spans[episode[i]][1]: continue
  pos = np.vstack([data['ball'][i, None, :2], data['players'][i, :, :2]]); vel = np.vstack([data['ball'][i, None, 2:], data['players'][i, :, 2:4]])
  d = ((pos[1:] - pos[0]) ** 2).sum(1)
  if select == 'contest' and not ((d[3:] < 2.0 ** 2).any() and (d[:3] < R2).any()): continue
  if select == 'takerkick' and not (d[3:] < R2).any(): continue
  c, pw, dr, nk = cmds[t]
  ev = []
  for m in range(M):
    physics.set_positions(pos); physics.set_velocities(vel)
    physics.set_headings(np.radians(data['players'][i, :, 4])); physics.set_necks(np.radians(data['players'][i, :, 5])); physics.after_reset()
    physics.apply_commands(c, np.clip(pw, -1, 1), np.clip(dr, -1, 1), np.clip(nk, -1, 1), rng.random(3 * 5 + 2))
    physics.step()
    ev.append(events(physics.positions()))
  pred.append(np.mean(ev, 0))
  srv = np.vstack([data['ball'][i + 1, None, :2], data['players'][i + 1, :, :2]])
  act.append(events(srv))
pred, act = np.array(pred), np.array(act)
names = ['taker kickable', 'keeper kickable', 'taker only']
print(select, len(pred), 'cycles')
for j, nm in enumerate(names):
  print(f"  {nm}: ours {pred[:, j].mean():.4f}  server {act[:, j].mean():.4f}  (se {np.sqrt(pred[:, j].mean()*(1-pred[:, j].mean())/len(pred)):.4f})")
print(f"  mean nearest taker dist: ours {pred[:,3].mean():.4f} server {act[:,3].mean():.4f}; keeper: ours {pred[:,4].mean():.4f} server {act[:,4].mean():.4f}")
