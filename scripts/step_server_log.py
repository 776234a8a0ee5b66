"""Our physics stepped from the server's logged states with the commands its players sent.

  python scripts/step_server_log.py GAME.rcg GAME.rcl KA.kwy --episodes 300

The game log (`--game-log`) gives every state (4 decimals), the message log
(`--text-log`) every command as the server received it.  For each cycle t of an
episode, our task's physics is put in the state of show t, given the body command
(the first dash, turn or kick of the message: the server executes only that one) and
turn_neck each player sent at t, stepped once with the noise off, and compared with
show t + 1.  Without a collision the difference is the server's movement noise alone:
a vector no longer than r·|v| (v the noise-free velocity), so |difference| / (r·|v|)
must stay within 1 (plus the log's rounding).  Turns: the server's turn over ours
must lie in [0.9, 1.1] (the turn noise).  Issue 22, part 5.
"""

import argparse
import collections
import math
import re
import sys

import numpy as np

from keepaway_mj import params
from keepaway_mj.experiments import server_replay
from keepaway_mj.server import DASH, KICK, TURN
from keepaway_mj.tasks import keepaway as keepaway_task

KEEPERS, TAKERS = 3, 2
_RECV = re.compile(r"^(\d+),(\d+)\tRecv (keepers|takers)_(\d+): (.*)$")
_CMD = re.compile(r"\((dash|turn|kick|turn_neck)((?: [-\d.e+]+)*)\)")
KIND = {"dash": DASH, "turn": TURN, "kick": KICK}


def read_commands(rcl_path, last_cycle):
  """{cycle: (command (5,), power (5,), direction (5,), neck (5,))} in the action's units."""
  out = {}
  with open(rcl_path) as f:
    for line in f:
      m = _RECV.match(line.rstrip("\n"))
      if not m or m.group(2) != "0":
        continue
      t = int(m.group(1))
      if t > last_cycle:
        break
      k = int(m.group(4)) - 1 + (0 if m.group(3) == "keepers" else KEEPERS)
      row = out.setdefault(t, [np.zeros(5, int), np.zeros(5), np.zeros(5), np.zeros(5)])
      body_done = row[0][k] != 0
      for name, args in _CMD.findall(m.group(5)):
        a = [float(x) for x in args.split()]
        if name == "turn_neck":
          row[3][k] = a[0] / 180.0
        elif not body_done:
          body_done = True
          row[0][k] = KIND[name]
          if name == "dash":
            row[1][k] = a[0] / 100.0
          elif name == "turn":
            row[2][k] = a[0] / 180.0
          else:
            row[1][k], row[2][k] = a[0] / 100.0, a[1] / 180.0
  return out


def main(argv=None):
  p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
  p.add_argument("rcg")
  p.add_argument("rcl")
  p.add_argument("kwy")
  p.add_argument("--episodes", type=int, default=300)
  a = p.parse_args(argv)
  data = server_replay.read_game_log(a.rcg, a.kwy, a.episodes)
  spans = server_replay._episodes(a.kwy, a.episodes)
  commands = read_commands(a.rcl, int(data["cycle"][-1]))
  env = keepaway_task.load(seed=0, vision="full", noise=False)
  physics = env.physics
  ratio = collections.defaultdict(list)
  turns = collections.defaultdict(list)
  cycle, episode = data["cycle"], data["episode"]
  for i in range(len(cycle) - 1):
    t = int(cycle[i])
    if episode[i + 1] != episode[i] or cycle[i + 1] != t + 1 or t + 1 >= spans[episode[i]][1]:
      continue                        # the next show is the coach's reset
    if t not in commands:
      continue
    command, power, direction, neck = commands[t]
    ball, players = data["ball"][i], data["players"][i]
    pos = np.vstack([ball[:2], players[:, :2]])
    vel = np.vstack([ball[2:], players[:, 2:4]])
    heading = np.radians(players[:, 4])
    physics.set_positions(pos)
    physics.set_velocities(vel)
    physics.set_headings(heading)
    physics.set_necks(np.radians(players[:, 5]))
    physics.apply_commands(command, np.clip(power, -1, 1), np.clip(direction, -1, 1),
                           np.clip(neck, -1, 1), np.empty(0))
    physics.step()
    ours = physics.positions()
    server = np.vstack([data["ball"][i + 1, None, :2], data["players"][i + 1, :, :2]])
    collided = physics.collisions > 0
    gaps = np.hypot(*(server[:, None] - server[None]).transpose(2, 0, 1))
    reach = np.full((6, 6), 2 * params.PLAYER.radius)
    reach[0, :] = reach[:, 0] = params.TOUCH
    np.fill_diagonal(gaps, np.inf)
    near = (gaps < reach + 0.15).any(1)       # the server's noise may have made or missed one
    kicked = any(command[k] == KICK and np.hypot(*(pos[0] - pos[k + 1])) <= params.KICKABLE_RADIUS
                 for k in range(5))
    for o in range(6):
      moved = np.hypot(*(ours[o] - pos[o]))
      r = params.BALL.rand if o == 0 else params.PLAYER.rand
      if moved < 0.05:
        continue
      if collided or near[o]:
        kind = "collision or near one"
      elif o == 0:
        kind = "ball, kicked" if kicked else "ball, rolling"
      else:
        kind = {0: "player, no command", DASH: "player, dash", TURN: "player, turn",
                KICK: "player, kick"}[int(command[o - 1])]
      ratio[kind].append(np.hypot(*(server[o] - ours[o])) / (r * moved))
    for k in range(5):
      if command[k] == TURN and abs(direction[k]) > 0.05:
        speed = np.hypot(*players[k, 2:4])
        want = math.pi * direction[k] / (1 + params.TURN.inertia_moment * speed)
        got = math.remainder(math.radians(data["players"][i + 1, k, 4]) - heading[k], 2 * math.pi)
        turns["keeper" if k < KEEPERS else "taker"].append(got / want)
  print("| what | cycles | mean | 99th pct | share > 1.02 | max |")
  print("|---|---|---|---|---|---|")
  for kind, v in sorted(ratio.items()):
    v = np.array(v)
    print(f"| {kind}: \\|server − ours\\| / (r·\\|v\\|) | {len(v):,} | {v.mean():.3f} | "
          f"{np.percentile(v, 99):.3f} | {(v > 1.02).mean():.4f} | {v.max():.2f} |")
  for who, v in turns.items():
    v = np.array(v)
    v = v[np.abs(v) < 5]
    print(f"| {who} turn, server / ours | {len(v):,} | {v.mean():.3f} | "
          f"{np.percentile(v, 99):.3f} | {((v < 0.895) | (v > 1.105)).mean():.4f} (outside 0.9–1.1) | "
          f"{v.max():.2f} |")


if __name__ == "__main__":
  sys.exit(main())
