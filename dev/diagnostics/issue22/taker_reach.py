"""The takers' commands in the server's own states with the ball truly in reach, by rank (the
nearer, the second): the framework's (carried out, from the game log's counts), ours on the
server's sees and ours on our own vision's sees of the same states (`see_replay`).  Session 17:
all three kick in 85% of the nearer taker's cycles, so the contest gap was not a belief on a
given see but which sees come when.
python taker_reach.py EXTRACT.npz [POLICY]   (scripts/replay_server_sees.py --save EXTRACT.npz)"""
import collections, sys
import numpy as np
from keepaway_mj.decisions import policy_space
from keepaway_mj.experiments import see_replay, server_replay

sent_by = collections.defaultdict(list)
_send = policy_space.Team.send


def send(self):
  action = _send(self)
  sent_by[id(self)].append(np.array(action["command"]).copy())
  return action


policy_space.Team.send = send
data = see_replay.load(sys.argv[1])
see_replay.replay(data, sys.argv[2] if len(sys.argv) > 2 else "hold")
server_sees, our_sees = (np.array(v) for v in sent_by.values())   # teams made in that order
n = len(data["cycle"])
d = np.hypot(*(data["players"][:, :, :2] - data["ball"][:, None, :2]).transpose(2, 0, 1))
reach = 1.085                      # player_size + ball_size + kickable_margin
names = server_replay.COMMANDS
for label, rank in (("nearer", 0), ("second", 1)):
  counts = collections.Counter()
  for i in range(n - 1):
    if data["episode"][i + 1] != data["episode"][i] or data["cycle"][i + 1] != data["cycle"][i] + 1:
      continue
    k = np.argsort(d[i, 3:])[rank] + 3
    if d[i, k] <= reach:
      fw = server_replay._sent(data["counts"][i], data["counts"][i + 1])[k]
      counts[("framework", names[fw])] += 1
      counts[("ours, server's sees", names[server_sees[i, k]])] += 1
      counts[("ours, our sees", names[our_sees[i, k]])] += 1
  total = sum(v for (who, _), v in counts.items() if who == "framework")
  print(f"{label} taker, ball in reach: {total} cycles")
  for who in ("framework", "ours, server's sees", "ours, our sees"):
    print(f"  {who:22s}" + "  ".join(f"{c} {counts[(who, c)] / total:.3f}"
                                      for c in ("kick", "dash", "turn", "none")))
