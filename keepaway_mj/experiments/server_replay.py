"""Our team, replayed on the soccer server's own game, cycle by cycle.

A game log of the real server (`server::game_logging=1`, text version 5) with the
framework's players under `fullstate` gives every object's exact state each cycle and,
through each player's command counts, which body command (dash, turn, kick or none) it
sent.  `replay` puts our team in each of those states and compares its commands with
the framework's: the command kind per skill, and for the kinds that agree the dash
power, the turn and the ball the kicks send (our kick played by our physics, noise off,
against the server's next cycle).  Where our skills and the framework's agree, the
two games can differ only by their physics, which the motion tests pin down.

  python scripts/replay_server_log.py GAME.rcg KA.kwy --episodes 400
"""

import collections
import math
import os
import re

import numpy as np

from keepaway_mj import atomic
from keepaway_mj.decisions import policies
from keepaway_mj.play.game import Game
from keepaway_mj.records import kwy
from keepaway_mj.skills import SKILL_NAMES

KEEPERS, TAKERS = 3, 2
COMMANDS = ("none", "dash", "turn", "kick")
_PLAYER = re.compile(r"\(\((l|r) (\d+)\) \S+ \S+ (\S+) (\S+) (\S+) (\S+) (\S+) (\S+) "
                     r"\(v [^)]*\) \(s [^)]*\) \(c ([^)]*)\)\)")
_BALL = re.compile(r"\(\(b\) (\S+) (\S+) (\S+) (\S+)\)")
FIELDS = ("cycle", "episode", "ball", "players", "counts")


def _episodes(kwy_path, episodes):
  """(start, end) cycles of the log's first `episodes` whole episodes (the first, begun before
  the players were ready, is skipped)."""
  rows = [(start, end) for _, start, end, *_ in kwy.rows(kwy_path)]
  rows = rows[1:episodes + 1]
  if not rows:
    raise ValueError(f"{kwy_path} holds no whole episode")
  return rows


def read_game_log(rcg_path, kwy_path, episodes: int) -> dict:
  """The states and command counts of 3v2 episodes from a server game log and its `.kwy`.

  Returns arrays over cycles: `cycle`, `episode`, `ball` (x, y, vx, vy), `players` (5, 6:
  x, y, vx, vy, body°, neck°; keepers l1–l3, then takers r1–r2) and `counts` (5, 3: kicks,
  dashes, turns so far).
  """
  spans = _episodes(kwy_path, episodes)
  wanted = {}
  for n, (start, end) in enumerate(spans):
    for c in range(start, end + 1):
      wanted.setdefault(c, n)
  last = spans[-1][1]
  rows = {}
  with open(rcg_path) as f:
    for line in f:
      if not line.startswith("(show "):
        continue
      t = int(line[6:line.index(" ", 6)])
      if t > last:
        break
      if t not in wanted or t in rows:
        continue
      ball = _BALL.search(line)
      players = {}
      for m in _PLAYER.finditer(line):
        side, number = m.group(1), int(m.group(2))
        if (side == "l" and number <= KEEPERS) or (side == "r" and number <= TAKERS):
          players[(0 if side == "l" else KEEPERS) + number - 1] = (
              [float(x) for x in m.group(3, 4, 5, 6, 7, 8)],
              [int(x) for x in m.group(9).split()[:3]])
      if ball is None or len(players) != KEEPERS + TAKERS:
        raise ValueError(f"{rcg_path}: cycle {t} is not a 3v2 show line of version 5")
      rows[t] = ([float(x) for x in ball.groups()],
                 [players[k][0] for k in range(KEEPERS + TAKERS)],
                 [players[k][1] for k in range(KEEPERS + TAKERS)])
  cycles = sorted(rows)
  if not cycles:
    raise ValueError(f"{rcg_path} holds none of the episodes' cycles")
  return {"cycle": np.array(cycles), "episode": np.array([wanted[c] for c in cycles]),
          "ball": np.array([rows[c][0] for c in cycles]),
          "players": np.array([rows[c][1] for c in cycles]),
          "counts": np.array([rows[c][2] for c in cycles])}


def save(path, data: dict) -> None:
  """Writes `read_game_log`'s arrays as an `.npz` (atomically, no pickle)."""
  with atomic.replacing(path, "wb") as f:
    np.savez_compressed(f, **{k: data[k] for k in FIELDS})


def load(path) -> dict:
  """`save`'s arrays back, checked."""
  if not os.path.exists(path):
    raise ValueError(f"{path}: no such file")
  try:
    with np.load(path, allow_pickle=False) as z:
      data = {k: z[k] for k in FIELDS}
  except Exception as e:    # zipfile, zlib and numpy raise many kinds for a damaged file
    raise ValueError(f"{path} is not a replay extract, or is truncated ({e})") from None
  n = len(data["cycle"])
  shapes = {"episode": (n,), "ball": (n, 4), "players": (n, 5, 6), "counts": (n, 5, 3)}
  for k, shape in shapes.items():
    if data[k].shape != shape:
      raise ValueError(f"{path}: {k} has shape {data[k].shape}, not {shape}")
  return data


def _sent(counts_now, counts_next):
  """The body command each player sent, from its counts: 3 kick, 1 dash, 2 turn, 0 none."""
  d = counts_next - counts_now
  return np.where(d[:, 0] > 0, 3, np.where(d[:, 1] > 0, 1, np.where(d[:, 2] > 0, 2, 0)))


def replay(data: dict, policy: str = "hand-2005") -> dict:
  """Our team's commands in every state of the log against the framework's; see the module.

  Returns `agreement`: {"keeper GetOpen": (cycles, share same command), ...}, and the medians
  and 5–95% ranges of `dash_power` (server − ours, ×100, both dashing, no collision, below
  the speed cap), `turn_ratio` (server's turn / ours, both turning) and `kick_error` (m/cycle
  between the balls our kick and the server's send, both kicking).
  """
  game = Game(keepers=KEEPERS, takers=TAKERS, region=20.0, vision="full", noise=False)
  env = game.task(0)
  task, physics = env.task, env.physics
  team = game.team(policies.make(policy, KEEPERS, TAKERS, seed=1))
  same = collections.defaultdict(lambda: [0, 0])
  samples = collections.defaultdict(list)
  cycle, episode = data["cycle"], data["episode"]
  for i in range(len(cycle) - 1):
    if i == 0 or episode[i] != episode[i - 1]:
      team.reset()
    if episode[i + 1] != episode[i] or cycle[i + 1] != cycle[i] + 1:
      continue          # the episode's last cycle: the next show is the coach's reset
    ball, players = data["ball"][i], data["players"][i]
    pos = np.vstack([ball[:2], players[:, :2]])
    vel = np.vstack([ball[2:], players[:, 2:4]])
    heading, neck = np.radians(players[:, 4]), np.radians(players[:, 5])
    task._vision.kicks[:] = i      # always rising: no silent cycle after a kick (see see_replay)
    obs = task._vision.observe(0, pos, vel, heading, neck)
    for f in team.plan(obs):
      team.carry_out(f, team.policy.decide(team.states[f].copy(), f, 0))
    act = {k: v.copy() for k, v in team.send().items()}
    sent = _sent(data["counts"][i], data["counts"][i + 1])
    ball1, players1 = data["ball"][i + 1], data["players"][i + 1]
    physics.set_positions(pos)
    physics.set_velocities(vel)
    physics.set_headings(heading)
    physics.set_necks(neck)
    physics.apply_commands(act["command"], act["power"], act["direction"], act["neck"],
                           np.empty(0))
    physics.step()
    ours_ball_v = physics.velocities()[0].copy()
    for k in range(KEEPERS + TAKERS):
      key = f"{'keeper' if k < KEEPERS else 'taker'} {SKILL_NAMES[team.modes[k]]}"
      ours = int(act["command"][k])
      same[key][0] += 1
      same[key][1] += ours == sent[k]
      if ours != sent[k]:
        continue
      if ours == 1:
        v1 = players1[k, 2:4]
        crowded = min(np.hypot(*(players1[j, :2] - players1[k, :2]))
                      for j in range(KEEPERS + TAKERS) if j != k) < 0.7
        if not crowded and np.hypot(*(ball1[:2] - players1[k, :2])) > 0.45 and (
            np.hypot(*v1) < 0.39):
          accel = v1 / 0.4 - players[k, 2:4]
          server = (accel[0] * math.cos(heading[k]) + accel[1] * math.sin(heading[k])) / 0.006
          samples["dash_power"].append(server - 100.0 * act["power"][k])
      elif ours == 2 and abs(act["direction"][k]) > 0.02:
        turned = math.remainder(math.radians(players1[k, 4]) - heading[k], 2 * math.pi)
        intended = math.pi * act["direction"][k] / (1.0 + 5.0 * np.hypot(*players[k, 2:4]))
        samples["turn_ratio"].append(turned / intended)
      elif ours == 3:
        samples["kick_error"].append(float(np.hypot(*(ours_ball_v - ball1[2:]))))
  result = {"agreement": {k: (n, s / n) for k, (n, s) in sorted(same.items())}}
  for k in ("dash_power", "turn_ratio", "kick_error"):
    v = np.array(samples[k])
    result[k] = (tuple(np.percentile(v, [5, 50, 95])) if len(v) else (math.nan,) * 3, len(v))
  return result


def format_report(result: dict) -> str:
  """`replay`'s result as markdown."""
  lines = ["| player, skill (ours) | cycles | same command |", "|---|---|---|"]
  for key, (n, share) in result["agreement"].items():
    lines.append(f"| {key} | {n:,} | {100 * share:.1f}% |")
  lines.append("")
  for key, label in (("dash_power", "dash power, server − ours"),
                     ("turn_ratio", "turn, server / ours"),
                     ("kick_error", "kicked ball, |server − ours| m/cycle")):
    (lo, mid, hi), n = result[key]
    lines.append(f"- {label}: median {mid:.3f} (5–95%: {lo:.3f} to {hi:.3f}), {n:,} commands")
  return "\n".join(lines)
