"""In our own game: at each keeper kick with the ball in reach, the keeper's believed own
position and ball against the truth, by whether it collided last cycle (moved other than its
velocity said) and how its see came (fresh, late, none).  Compare with pass_belief.py /
hold_belief.py on the framework's logs.  python own_belief_game.py VISION N"""
import sys, collections
import numpy as np
from keepaway_mj import seeding, tasks
from keepaway_mj.decisions import policies
from keepaway_mj.decisions.policy_space import Team
from keepaway_mj.play.runner import Runner
from keepaway_mj.server import KICK
vision, n = sys.argv[1], int(sys.argv[2])
env = tasks.load(seed=0, vision=vision)
t = env.task
team = Team(t.keepers, t.takers, t.config["region"],
            policies.make('hand-2005', t.keepers, t.takers, seed=seeding.derive(0, "policy")))
rows = collections.defaultdict(list)
last = {}
plan, send = team.plan, team.send
def on_plan(obs):
  last['obs'] = obs
  return plan(obs)
def on_send():
  act = send()
  p = env.physics
  pos, vel = p.positions(), p.velocities()
  prev = last.get('state')
  obs = last['obs']
  if prev is not None:
    for k in range(3):
      me = k + 1
      if int(act['command'][k]) != KICK or np.hypot(*(pos[0] - pos[me])) > 1.085: continue
      shift = np.hypot(*(pos[me] - prev[0][me] - vel[me] / 0.4))
      vis, age = obs['visible'][k, me], obs['age'][k, me]
      how = 'fresh' if vis and age < 1 else ('late' if vis else 'none')
      w = team.world
      rows[(how, 'collided' if shift > 0.05 else '-')].append(
          (np.hypot(*(w.position[k, me] - pos[me])), np.hypot(*(w.position[k, 0] - pos[0]))))
  last['state'] = (pos.copy(), vel.copy())
  return act
team.plan, team.send = on_plan, on_send
reset = env.reset
def on_reset():
  last.pop('state', None)
  return reset()
env.reset = on_reset
Runner(env, team).run(n)
for key, v in sorted(rows.items()):
  v = np.array(v)
  print(key, len(v), 'own pos err med %.3f p90 %.3f | ball err med %.3f p90 %.3f' % (
      np.median(v[:, 0]), np.percentile(v[:, 0], 90), np.median(v[:, 1]), np.percentile(v[:, 1], 90)))
