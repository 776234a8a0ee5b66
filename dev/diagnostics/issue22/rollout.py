"""Our game continued from the server's states: python rollout.py EPISODES H R [EVERY] [select]

For start states taken from the server's fullstate game log (every EVERY-th cycle of each
episode, or select=spell: the first cycle of each taker spell), our task (noise on) and team
play on for up to H cycles, R times each.  Compared: the share of starts whose episode ends
within H cycles (server: once; ours: mean over R), and the mean remaining cycles capped at H.
"""
import sys, time, collections, os
import numpy as np
from keepaway_mj.experiments import server_replay as sr
from keepaway_mj.records import kwy
from keepaway_mj.tasks import keepaway as kt
from keepaway_mj.decisions import policies
from keepaway_mj.decisions.policy_space import Team

D = os.environ.get('D', '/tmp/srv/full-hand')
n, H, R = int(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3])
every = int(sys.argv[4]) if len(sys.argv) > 4 else 10
select = sys.argv[5] if len(sys.argv) > 5 else 'every'
force = [int(x) for x in sys.argv[6].split(',')] if len(sys.argv) > 6 and sys.argv[6] else []
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..', 'scripts')); import step_server_log as ssl
import os
SRC = os.environ.get('SRC')
if SRC:
  z = np.load(SRC); data = {k: z[k] for k in z.files}
  keep = data['episode'] < n
  for k in ('ball', 'players', 'cycle', 'episode'): data[k] = data[k][keep]
  spans = [tuple(x) for x in data['spans'][:n]]; reasons = list(data['reasons'][:n]); cmds = {}
else:
  data = sr.read_game_log(D + '/keepaway.rcg', D + '/keepaway.kwy', n)
  spans = sr._episodes(D + '/keepaway.kwy', n)
  reasons = [r[4] for r in list(kwy.rows(D + '/keepaway.kwy'))[1:n + 1]]
  cmds = ssl.read_commands(D + '/keepaway.rcl', int(data['cycle'][-1]))
cycle, episode = data['cycle'], data['episode']
env = kt.load(seed=int(time.time()) % 10000, vision='full', noise=True); task, physics = env.task, env.physics
env.reset()
team = Team(3, 2, 20.0, policies.make('hand-2005', 3, 2, seed=1), fullstate=True)
R2 = 1.085 ** 2


def near(i):
  b = data['ball'][i, :2]; p = data['players'][i, :, :2]
  d = ((p - b) ** 2).sum(1)
  return (d[:3] < R2).any(), (d[3:] < R2).any()


tlo, thi = [float(x) for x in os.environ.get('TD', '0,99').split(',')]
def tdist(i):
  b = data['ball'][i, :2]; p = data['players'][i, 3:, :2]
  return np.sqrt(((p - b) ** 2).sum(1)).min()
def fast_within(i, H):
  # (cycles to the first ball faster than 1 m/cycle, capped H+1; a taker kickable before it)
  for j in range(i + 1, min(i + H + 1, len(cycle))):
    if episode[j] != episode[i]: break
    if near(j)[1]: return (j - i, True)
    if np.hypot(*data['ball'][j, 2:]) > 1.0: return (j - i, False)
  return (H + 1, False)
def holder(i):
  b = data['ball'][i, :2]; p = data['players'][i, :3, :2]
  d = ((p - b) ** 2).sum(1); j = int(np.argmin(d))
  return j if d[j] < R2 else -1
def reception_within(i, H):
  h0 = holder(i)
  for j in range(i + 1, min(i + H + 1, len(cycle))):
    if episode[j] != episode[i]: break
    h = holder(j)
    if h >= 0 and h != h0: return j - i
  return H + 1
def first_outcome(i, H):
  h0 = holder(i)
  for j in range(i + 1, min(i + H + 1, len(cycle))):
    if episode[j] != episode[i]: return 'end'
    if near(j)[1]:
      spd = np.hypot(*data['ball'][j, 2:])
      return 'taker-' + ('early' if j - i <= 2 else ('fast' if spd > 1.0 else 'slow'))
    h = holder(j)
    if h >= 0 and h != h0: return 'recv'
  return 'end' if spans[episode[i]][1] - int(cycle[i]) <= H else 'none'
def taker_kickable_within(i, H):
  for j in range(i + 1, min(i + H + 1, len(cycle))):
    if episode[j] != episode[i]: return False
    if near(j)[1]: return True
  return False
starts = []
counter = 0
for i in range(len(cycle)):
  if i == 0 or episode[i] != episode[i - 1]:
    counter, prev_t, prev_k = 0, False, False
  k, t = near(i)
  ep = episode[i]; end = spans[ep][1]
  left = end - int(cycle[i])
  ok = left > 0 and int(cycle[i]) - spans[ep][0] > 5
  if ok and ((select == 'every' and (int(cycle[i]) - spans[ep][0]) % every == 0) or
             (select == 'spell' and t and not prev_t) or
             (select == 'pass' and not k and not t and np.hypot(*data['ball'][i, 2:]) > 1.2 and prev_k) or
             (select == 'fresh' and i > 0 and episode[i - 1] == episode[i] and holder(i) >= 0 and holder(i - 1) != holder(i) and not t and tlo <= tdist(i) < thi) or
             (select == 'hold' and k and not t and counter == 0 and tlo <= tdist(i) < thi and np.hypot(*data['ball'][i, 2:]) < 0.5)):
    starts.append((i, counter, left, reasons[ep], taker_kickable_within(i, H), fast_within(i, H), reception_within(i, H), holder(i), first_outcome(i, H)))
  # the referee's counter after judging state i
  if t: counter += 1
  elif k: counter = 0
  prev_t = t; prev_k = k
print(len(starts), 'starts')
srv_end, our_end, srv_left, our_left = [], [], [], []
t0 = time.time()
srv_tk, our_tk = [], []
srv_fast, our_fast = [], []
srv_rec, our_rec, speeds_srv, speeds_our = [], [], [], []
srv_out, our_out = collections.Counter(), collections.Counter()
for i, cnt, left, reason, tk, fast, rec, h0, fo in starts:
  srv_out[fo] += 1
  srv_rec.append(rec)
  srv_tk.append(tk); srv_fast.append(fast)
  ball, pl = data['ball'][i], data['players'][i]
  pos = np.vstack([ball[:2], pl[:, :2]]); vel = np.vstack([ball[2:], pl[:, 2:4]])
  heading, neck = np.radians(pl[:, 4]), np.radians(pl[:, 5])
  srv_end.append(left <= H); srv_left.append(min(left, H))
  e, l, tkl, fl, rl = [], [], [], [], []
  for r in range(R):
    physics.set_positions(pos); physics.set_velocities(vel)
    physics.set_headings(heading); physics.set_necks(neck); physics.after_reset()
    task.referee.counter[0] = cnt
    task.cycle, task.end_reason = 0, None
    obs = task._vision.observe(0, pos, vel, heading, neck)
    env._reset_next_step = False
    team.reset()
    steps = 0; tk_ours = False; fast_ours = None; rec_ours = H + 1; fo_ours = None
    while steps < H:
      for f in team.plan(obs):
        team.carry_out(f, team.policy.decide(team.states[f].copy(), f, 0))
      act = team.send()
      t = int(cycle[i]) + steps
      if force and t in cmds:
        cc, pw, dr, nk = cmds[t]
        for k in force:
          act['command'][k], act['power'][k], act['direction'][k], act['neck'][k] = cc[k], np.clip(pw[k], -1, 1), np.clip(dr[k], -1, 1), np.clip(nk[k], -1, 1)
      ts = env.step(act); steps += 1; obs = ts.observation
      pp = physics.positions(); dd = ((pp[4:] - pp[0]) ** 2).sum(1)
      if fo_ours is None and (dd < R2).any():
        spd = np.hypot(*physics.velocities()[0]); fo_ours = 'taker-' + ('early' if steps <= 2 else ('fast' if spd > 1.0 else 'slow'))
      if (dd < R2).any():
        tk_ours = True
        if fast_ours is None: fast_ours = (steps, True)
      if fast_ours is None and np.hypot(*physics.velocities()[0]) > 1.0: fast_ours = (steps, False)
      dk = ((pp[1:4] - pp[0]) ** 2).sum(1); jj = int(np.argmin(dk))
      if rec_ours > H and h0 >= 0 and dk[jj] < R2 and jj != h0: rec_ours = steps
      if fo_ours is None and h0 >= 0 and dk[jj] < R2 and jj != h0: fo_ours = 'recv'
      if ts.last():
        break
    ended = task.end_reason in ('taken', 'out')
    if fo_ours is None: fo_ours = 'end' if ended else 'none'
    our_out[fo_ours] += 1.0 / R
    e.append(ended); l.append(steps); rl.append(rec_ours); tkl.append(tk_ours); fl.append(fast_ours if fast_ours is not None else (H + 1, False))
  our_end.append(np.mean(e)); our_left.append(np.mean(l)); our_tk.append(np.mean(tkl)); our_fast.extend(fl); our_rec.extend(rl)
srv_end, our_end = np.array(srv_end), np.array(our_end)
print('first outcome: server', {k: round(v / len(starts), 3) for k, v in sorted(srv_out.items())}, 'ours', {k: round(v / len(starts), 3) for k, v in sorted(our_out.items())})
print(f"force={force} {select} every={every} H={H} R={R}: {len(starts)} starts; ended within H: server {srv_end.mean():.3f} ours {our_end.mean():.3f}; "
      f"mean cycles (cap H): server {np.mean(srv_left):.1f} ours {np.mean(our_left):.1f}; taker kickable within H: server {np.mean(srv_tk):.3f} ours {np.mean(our_tk):.3f}; first event (pass | taker) cycles: server {np.mean([f[0] for f in srv_fast]):.2f} ours {np.mean([x[0] for x in our_fast]):.2f}; taker first: server {np.mean([f[1] for f in srv_fast]):.3f} ours {np.mean([x[1] for x in our_fast]):.3f}; reception by another keeper within H: server {np.mean(np.array(srv_rec) <= H):.3f} ours {np.mean(np.array(our_rec) <= H):.3f}, mean cycles (of those) server {np.mean([r for r in srv_rec if r <= H]):.2f} ours {np.mean([r for r in our_rec if r <= H]):.2f}; wall {time.time() - t0:.0f}s")
