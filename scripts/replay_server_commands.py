"""Our team's commands, arguments included, against the framework's in the server's states.

  python scripts/replay_server_commands.py GAME.rcg GAME.rcl KA.kwy 150

Like scripts/replay_server_log.py (server_replay.replay), but the framework's commands come
from the message log (`server/run.py --text-log`), so the arguments are compared too: per
player and skill (ours), the share of cycles with the same command kind and, where the kinds
agree, the share whose power and direction are within 1 (the framework sends whole numbers),
with the median and 95th percentile of the differences.  Issue 22, part 5.
"""
import collections, sys, numpy as np, math
sys.path.insert(0,'scripts'); import step_server_log as s
from keepaway_mj.experiments import server_replay as sr
from keepaway_mj.decisions import policies
from keepaway_mj.decisions.policy_space import Team
from keepaway_mj.server import DASH, TURN
from keepaway_mj.skills import SKILL_NAMES
from keepaway_mj.tasks import keepaway as kt
rcg, rcl, kwy, n = sys.argv[1:5]; n = int(n)
data = sr.read_game_log(rcg,kwy,n); spans=sr._episodes(kwy,n)
cmds=s.read_commands(rcl,int(data["cycle"][-1]))
env = kt.load(seed=0, vision="full", noise=False); task=env.task
team = Team(3, 2, 20.0, policies.make("hand-2005", 3, 2, seed=1), fullstate=True)
kind=collections.defaultdict(lambda:[0,0]); args=collections.defaultdict(list)
cycle, episode = data["cycle"], data["episode"]
for i in range(len(cycle) - 1):
    if i == 0 or episode[i] != episode[i - 1]: team.reset()
    t=int(cycle[i])
    if episode[i + 1] != episode[i] or cycle[i + 1] != t + 1 or t not in cmds: continue
    ball, players = data["ball"][i], data["players"][i]
    pos = np.vstack([ball[:2], players[:, :2]]); vel = np.vstack([ball[2:], players[:, 2:4]])
    heading, neck = np.radians(players[:, 4]), np.radians(players[:, 5])
    task._vision.kicks[:] = i      # always rising: no silent cycle after a kick (see see_replay)
    obs = task._vision.observe(0, pos, vel, heading, neck)
    for f in team.plan(obs):
        team.carry_out(f, team.policy.decide(team.states[f].copy(), f, 0))
    act = team.send()
    c,pw,dr,nk=cmds[t]
    for k in range(5):
        key = f"{'keeper' if k < 3 else 'taker'} {SKILL_NAMES[team.modes[k]]}"
        ok = int(act['command'][k])==c[k]
        kind[key][0]+=1; kind[key][1]+=ok
        if ok and c[k]:
            dp=100*(act['power'][k]-pw[k]); dd=180*math.remainder(2*math.pi*(act['direction'][k]-dr[k])/2, 2*math.pi)/math.pi
            if c[k]==TURN: dp=0
            if c[k]==DASH: dd=0
            args[key+" "+sr.COMMANDS[c[k]]].append((abs(dp),abs(dd)))
for key,(a,b) in sorted(kind.items()): print(f"{key}: {a} cycles, same kind {b/a:.4f}")
for key,v in sorted(args.items()):
    v=np.array(v); same=((v[:,0]<=1.0)&(v[:,1]<=1.0)).mean()
    print(f"  {key}: {len(v)}; args within 1 (power) and 1 deg: {same:.4f}; |dpower| p50/p95 {np.percentile(v[:,0],50):.2f}/{np.percentile(v[:,0],95):.2f}; |ddir| p50/p95 {np.percentile(v[:,1],50):.2f}/{np.percentile(v[:,1],95):.2f}")
