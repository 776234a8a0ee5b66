"""Kicks the server did not carry out and the silent cycles after them, server against ours.
The server's from its players' logs (`server/run.py --player-log DIR/msg`: sense_body's kick
count) and its .rcl; ours from our own games.  POLICY=hand-2005 python failed_kicks.py DIR VISION N"""
import collections, glob, os, re, sys
import numpy as np
sys.path.append(os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..'))  # after PYTHONPATH: another tree may be tried
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..', 'tests'))
D, vision, n = sys.argv[1], sys.argv[2], int(sys.argv[3])

cmds = collections.defaultdict(dict)
for line in open(D + '/keepaway.rcl', errors='replace'):
  t, _, rest = line.partition('\t'); c = t.split(',')
  if len(c) != 2 or c[1] != '0':
    continue
  m = re.match(r'Recv (keepers|takers)_(\d): \((\w+)', rest)
  if m and m.group(3) in ('dash', 'turn', 'kick'):
    cmds[int(c[0])][(m.group(1), int(m.group(2)))] = m.group(3)
res = collections.Counter()
for f in glob.glob(D + '/msg/*.msg'):
  who, kc = None, {}
  for line in open(f, errors='replace'):
    if who is None:
      m = re.search(r'\(init ([lr]) (\d+) ', line)
      if m:
        who = ('keepers' if m.group(1) == 'l' else 'takers', int(m.group(2)))
      continue
    m = re.match(r' *(\d+): \(sense_body (\d+) .*?\(kick (\d+)\)', line)
    if m:
      kc[int(m.group(2))] = int(m.group(3))
  for t, c in kc.items():
    if cmds.get(t, {}).get(who) == 'kick' and (t + 1) in kc:
      res[(who[0], kc[t + 1] > c, (t + 1) not in cmds or who not in cmds[t + 1])] += 1
for side in ('keepers', 'takers'):
  failed = res[(side, False, True)] + res[(side, False, False)]
  print('server %s: %d kicks, %d not carried out, %d of them followed by a silent cycle' % (
      side, failed + res[(side, True, True)] + res[(side, True, False)], failed, res[(side, False, True)]))

from test_policy_space import FailedKicks
from keepaway_mj import tasks
from keepaway_mj.decisions import policies
from keepaway_mj.decisions.policy_space import Team
from keepaway_mj.play.runner import Runner
env = tasks.load(seed=4, vision=vision); t = env.task
team = Team(t.keepers, t.takers, t.config['region'],
            policies.make(os.environ.get('POLICY', 'hand-2005'), t.keepers, t.takers, seed=4),
            fullstate=vision == 'full')
f = FailedKicks(); Runner(env, team, [f]).run(n)
s = np.asarray(f.followed_by_silence, float)
print('ours: %d kicks not carried out in %d episodes, %.1f%% followed by a silent cycle' % (len(s), n, 100 * s.mean()))
