"""Replay with arguments, dumping per-cycle rows: python replay_dump.py OUT.npz [EPISODES] [DIR]"""
import sys, numpy as np, math
sys.path.insert(0, '/work/wt-gap/scripts'); import step_server_log as s
from keepaway_mj.experiments import server_replay as sr
from keepaway_mj.decisions import policies
from keepaway_mj.decisions.policy_space import Team
from keepaway_mj.tasks import keepaway as kt
out = sys.argv[1]; n = int(sys.argv[2]) if len(sys.argv) > 2 else 100
d = sys.argv[3] if len(sys.argv) > 3 else '/tmp/srv/full-hand'
rcg, rcl, kwy = d + '/keepaway.rcg', d + '/keepaway.rcl', d + '/keepaway.kwy'
data = sr.read_game_log(rcg, kwy, n)
cmds = s.read_commands(rcl, int(data["cycle"][-1]))
env = kt.load(seed=0, vision="full", noise=False); task = env.task
team = Team(3, 2, 20.0, policies.make("hand-2005", 3, 2, seed=1), fullstate=True)
rows = []; idx = []
cycle, episode = data["cycle"], data["episode"]
for i in range(len(cycle) - 1):
  if i == 0 or episode[i] != episode[i - 1]: team.reset()
  t = int(cycle[i])
  if episode[i + 1] != episode[i] or cycle[i + 1] != t + 1 or t not in cmds: continue
  ball, players = data["ball"][i], data["players"][i]
  pos = np.vstack([ball[:2], players[:, :2]]); vel = np.vstack([ball[2:], players[:, 2:4]])
  heading, neck = np.radians(players[:, 4]), np.radians(players[:, 5])
  obs = task._vision.observe(0, pos, vel, heading, neck)
  for f in team.plan(obs):
    team.carry_out(f, team.policy.decide(team.states[f].copy(), f, 0))
  act = team.send()
  c, pw, dr, nk = cmds[t]
  rows.append(np.stack([act['command'], act['power'], act['direction'], c, pw, dr, team.modes.astype(float)]))
  idx.append(i)
np.savez(out, rows=np.array(rows), idx=np.array(idx), ball=data["ball"], players=data["players"], cycle=cycle, episode=episode)
print(out, len(idx))
