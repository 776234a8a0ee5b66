"""The body commands of an episode's first cycles, server against ours: in each of the cycles
0..3 after the referee's reset, how many player-cycles of keepers and of takers dash, turn,
kick or send nothing.  The server's from its .rcl (`server/run.py --text-log`), ours from our
own games.  POLICY=random python start_commands.py DIR VISION N"""
import collections, os, re, sys
sys.path.append(os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..'))  # after PYTHONPATH: another tree may be tried
from keepaway_mj import seeding, tasks
from keepaway_mj.decisions import policies
from keepaway_mj.decisions.policy_space import Team
from keepaway_mj.play.runner import Runner
from keepaway_mj.server import DASH, KICK, TURN
D, vision, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
policy = os.environ.get('POLICY', 'random')
CYCLES = 4


def server(path):
  resets, cmds = [], collections.defaultdict(dict)
  for line in open(path, errors='replace'):
    t, _, rest = line.partition('\t')
    c = t.split(',')
    if len(c) != 2 or c[1] != '0':
      continue
    cyc = int(c[0])
    if rest.startswith('(referee training'):
      resets.append(cyc)
      continue
    m = re.match(r'Recv (keepers|takers)_(\d): \((\w+)', rest)
    if m and m.group(3) in ('dash', 'turn', 'kick'):
      cmds[cyc][(m.group(1), int(m.group(2)))] = m.group(3)
  count = collections.Counter()
  for r in resets[:n]:
    for off in range(CYCLES):
      for side, players in (('keepers', 3), ('takers', 2)):
        for u in range(1, players + 1):
          count[(off, side, cmds.get(r + off, {}).get((side, u), 'none'))] += 1
  return count


def ours():
  env = tasks.load(seed=0, vision=vision)
  t = env.task
  team = Team(t.keepers, t.takers, t.config['region'],
              policies.make(policy, t.keepers, t.takers, seed=seeding.derive(0, 'policy')),
              fullstate=vision == 'full')
  cyc, count = [0], collections.Counter()
  names = {KICK: 'kick', DASH: 'dash', TURN: 'turn'}
  reset, send = env.reset, team.send

  def on_reset():
    cyc[0] = 0
    return reset()

  def on_send():
    act = send()
    if cyc[0] < CYCLES:
      for k in range(5):
        count[(cyc[0], 'keepers' if k < 3 else 'takers', names.get(int(act['command'][k]), 'none'))] += 1
    cyc[0] += 1
    return act

  env.reset, team.send = on_reset, on_send
  Runner(env, team).run(n)
  return count


for label, count in (('server', server(D + '/keepaway.rcl')), ('ours  ', ours())):
  for off in range(CYCLES):
    print(label, 'cycle', off, '  '.join(
        '%s %s' % (side, ' '.join('%s %.3f' % (kind, count[(off, side, kind)] / max(1, sum(
            v for k, v in count.items() if k[:2] == (off, side)))) for kind in ('dash', 'turn', 'kick', 'none')))
        for side in ('keepers', 'takers')))
