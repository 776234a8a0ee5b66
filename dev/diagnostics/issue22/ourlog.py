"""Our own closed-loop game logged like the server's: python ourlog.py OUT.npz EPISODES SEED"""
import sys, numpy as np
from keepaway_mj.tasks import keepaway as kt
from keepaway_mj.decisions import policies
from keepaway_mj.decisions.policy_space import Team
out, n, seed = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
env = kt.load(seed=seed, vision='full', noise=True); task, physics = env.task, env.physics
team = Team(3, 2, 20.0, policies.make('hand-2005', 3, 2, seed=seed + 1), fullstate=True)
balls, players, cyc, eps, spans, reasons = [], [], [], [], [], []
t = 0
for e in range(n):
  ts = env.reset(); team.reset(); start = t
  while True:
    pos, vel, heading, neck = [a.copy() for a in physics.state()]
    balls.append(np.r_[pos[0], vel[0]]); players.append(np.c_[pos[1:], vel[1:], np.degrees(heading), np.degrees(neck)])
    cyc.append(t); eps.append(e)
    for f in team.plan(ts.observation):
      team.carry_out(f, team.policy.decide(team.states[f].copy(), f, 0))
    ts = env.step(team.send()); t += 1
    if ts.last():
      break
  spans.append((start, t)); reasons.append(task.end_reason)
np.savez(out, ball=np.array(balls), players=np.array(players), cycle=np.array(cyc), episode=np.array(eps), spans=np.array(spans), reasons=np.array(reasons))
print(out, t, 'cycles', np.mean([b - a for a, b in spans]) / 10, 's mean')
