"""Random (or another policy), quantised: the keepers (WHO=keepers) or takers (WHO=takers) idle in the
episode's first IDLE cycles; how much the start's timing moves the episode.  WHO=keepers IDLE=1 python start_idle.py random 2000 0,1"""
import os, sys
import numpy as np
from keepaway_mj import seeding, tasks
from keepaway_mj.decisions import policies
from keepaway_mj.decisions.policy_space import Team
from keepaway_mj.play.runner import Runner, Recorder
pol, n = sys.argv[1], int(sys.argv[2]); seeds = [int(s) for s in sys.argv[3].split(',')]
who = os.environ.get('WHO', 'keepers'); idle = int(os.environ.get('IDLE', '1'))
class Dur(Recorder):
  def __init__(self): self.d = []
  def on_episode_end(self, r, end): self.d.append(end.cycles / 10)
allv = []
for s in seeds:
  env = tasks.load(seed=s, vision='quantised'); t = env.task
  team = Team(t.keepers, t.takers, t.config['region'], policies.make(pol, t.keepers, t.takers, seed=seeding.derive(s, 'policy')))
  send = team.send
  def wrapped():
    a = send()
    if t.cycle < idle:
      sl = slice(0, 3) if who == 'keepers' else slice(3, 5)
      a['command'][sl] = 0; a['power'][sl] = 0; a['direction'][sl] = 0
    return a
  team.send = wrapped
  d = Dur(); Runner(env, team, [d]).run(n); d = np.array(d.d); allv.append(d)
  print(pol, who, idle, 'seed', s, '%.3f ± %.3f' % (d.mean(), 1.96 * d.std() / np.sqrt(len(d))), flush=True)
d = np.concatenate(allv); print(pol, who, idle, 'pooled %.3f ± %.3f' % (d.mean(), 1.96 * d.std() / np.sqrt(len(d))))
