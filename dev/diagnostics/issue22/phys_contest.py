"""Our physics given the server's exact commands (NAME.rcl) in its own states: in each cycle
after a taker first reached the ball, who is within reach one cycle on (K keeper only, T
taker only, B both, N nobody), the server's against ours (R noise draws each).  A game from
`server/run.py --game-log --text-log`.  python phys_contest.py DIR N R"""
import sys, re, collections
import numpy as np
from keepaway_mj import tasks
from keepaway_mj.experiments import server_replay as sr
from keepaway_mj.server import DASH, KICK, TURN
D, n, R = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
data = sr.read_game_log(D + '/keepaway.rcg', D + '/keepaway.kwy', n)
pat = re.compile(r'^(\d+),0\tRecv (keepers|takers)_(\d): (.*)$')
cmds = collections.defaultdict(lambda: np.zeros((5, 4)))
for line in open(D + '/keepaway.rcl'):
  m = pat.match(line)
  if not m: continue
  t, k, body = int(m[1]), int(m[3]) - 1 + (3 if m[2] == 'takers' else 0), m[4]
  c = cmds[t]
  if (km := re.search(r'\(kick ([-\d.e]+) ([-\d.e]+)\)', body)):
    c[k, :3] = KICK, float(km[1]) / 100, float(km[2]) / 180
  elif (dm := re.search(r'\(dash ([-\d.e]+)', body)):
    c[k, :3] = DASH, float(dm[1]) / 100, 0
  elif (tm := re.search(r'\(turn ([-\d.e]+)\)', body)):
    c[k, :3] = TURN, 0, float(tm[1]) / 180
  if (nm := re.search(r'\(turn_neck ([-\d.e]+)\)', body)):
    c[k, 3] = float(nm[1]) / 180
env = tasks.load(seed=3, vision='full')
task, phys = env.task, env.physics
rng = np.random.default_rng(0)
R2 = 1.085 ** 2
def state(ball, pl):
  d2 = ((pl[:, :2] - ball[None, :2]) ** 2).sum(1)
  k, t = (d2[:3] < R2).any(), (d2[3:] < R2).any()
  return 'B' if k and t else 'K' if k else 'T' if t else 'N'
srv, ours = collections.Counter(), collections.Counter()
cyc, ep = data['cycle'], data['episode']
reached = None
for i in range(len(cyc) - 1):
  if i == 0 or ep[i] != ep[i - 1]: reached = False
  # A server episode's last row is the coach's reset (the end cycle's show): not a move.
  if i + 2 >= len(cyc) or ep[i + 2] != ep[i] or cyc[i + 1] != cyc[i] + 1: continue
  ball, pl = data['ball'][i], data['players'][i]
  s0 = state(ball, pl)
  if s0 in 'TB': reached = True
  if not reached or int(cyc[i]) not in cmds: continue
  c = cmds[int(cyc[i])]
  s1 = state(data['ball'][i + 1], data['players'][i + 1])
  srv[(s0, s1)] += 1
  pos = np.vstack([ball[:2], pl[:, :2]]); vel = np.vstack([ball[2:], pl[:, 2:4]])
  for r in range(R):
    phys.set_positions(pos); phys.set_velocities(vel)
    phys.set_headings(np.radians(pl[:, 4])); phys.set_necks(np.radians(pl[:, 5]))
    phys.apply_commands(c[:, 0].astype(int), c[:, 1].copy(), c[:, 2].copy(), c[:, 3].copy(), rng.random(17))
    phys.step()
    p1, v1 = phys.positions(), phys.velocities()
    ours[(s0, state(np.concatenate([p1[0], v1[0]]), np.column_stack([p1[1:], v1[1:]])))] += 1.0 / R
for s in 'KTBN':
  a = {t: srv[(s, t)] for t in 'KTBN'}; b = {t: ours[(s, t)] for t in 'KTBN'}
  na, nb = sum(a.values()), sum(b.values())
  if na: print('from %s (%d): server ' % (s, na) + ' '.join('%s %.3f' % (t, a[t] / na) for t in 'KTBN') + ' | our physics ' + ' '.join('%s %.3f' % (t, b[t] / nb) for t in 'KTBN'))
