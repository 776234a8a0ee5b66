import sys, numpy as np, math
sys.path.insert(0, '/work/wt-gap/scripts'); import step_server_log as ssl
from keepaway_mj import constants, server
from keepaway_mj.decisions import policies
from keepaway_mj.decisions.policy_space import Team
from keepaway_mj.tasks import keepaway as kt
z=np.load('/tmp/gap/fs.npz'); r=z['rows']; idx=z['idx']; BALL=z['ball']; PL=z['players']; CY=z['cycle']
cmds = ssl.read_commands('/tmp/srv/full-hand/keepaway.rcl', int(CY[-1]))
c = constants.make(20.0)[0]
env = kt.load(seed=0, vision="full", noise=False); task=env.task
def kick_accel(i, k):
  cm = cmds[int(CY[i])]
  if cm[0][k] != 3: return None
  b = BALL[i]; p = PL[i][k]
  dx, dy = b[0]-p[0], b[1]-p[1]; dist = math.hypot(dx, dy)
  h = math.radians(p[4])
  f = server.kick_effectiveness(dist, server.wrap_angle(math.atan2(dy, dx) - h), c['touch'], c['kickable_margin'], c['kick_dir_weight'], c['kick_dist_weight'])
  power = int(cm[1][k]*100 + 1e-9*np.sign(cm[1][k]))/100.0; ang = h + math.radians(int(cm[2][k]*180 + 1e-9*np.sign(cm[2][k])))
  a = power * c['kick_accel_full'] * f
  return np.array([a*math.cos(ang), a*math.sin(ang)])
def ours(i, k, bvel, bpos=None):
  team = Team(3, 2, 20.0, policies.make("hand-2005", 3, 2, seed=1), fullstate=True)
  ball, players = BALL[i].copy(), PL[i]
  ball[2:] = bvel
  if bpos is not None: ball[:2] = bpos
  pos = np.vstack([ball[:2], players[:, :2]]); vel = np.vstack([ball[2:], players[:, 2:4]])
  obs = task._vision.observe(0, pos, vel, np.radians(players[:, 4]), np.radians(players[:, 5]))
  for f in team.plan(obs):
    team.carry_out(f, team.policy.decide(team.states[f].copy(), f, 0))
  a = team.send(); return f"p{a['power'][k]*100:.0f} d{a['direction'][k]*180:.0f}"
for ii, k in [(773,0),(1612,0),(1680,0),(2571,0),(5465,0),(1335,0),(2330,0),(14805,0),(3817,0),(4482,0)]:
  i = idx[ii]
  a = kick_accel(i - 1, k)
  if a is None: print(ii, 'no own kick at t-1'); continue
  vc = BALL[i-1][2:] + a
  print(ii, "fw", f"p{r[ii,4,k]*100:.0f} d{r[ii,5,k]*180:.0f}", "ours", ours(i,k,BALL[i][2:]), "v/.94", ours(i,k,BALL[i][2:]/0.94), "v_prev+a", ours(i,k,vc), "pos_prev+vc, vc", ours(i,k,vc,BALL[i-1][:2]+vc), "predpos, v_t", ours(i,k,BALL[i][2:],BALL[i-1][:2]+vc), "predpos, vc*.94", ours(i,k,vc*0.94,BALL[i-1][:2]+vc))
