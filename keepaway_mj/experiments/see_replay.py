"""Our world model on the soccer server's own sees, state by state against the game log.

Under the framework's 360° quantised vision each player's beliefs are its own.  The
players of `server/run.py --player-log DIR` log every message the server sends them
(`keeper1.msg` ..); with the game log (`--game-log`, exact states) `read` collects, for
each cycle of whole episodes, the true state and each player's see of that cycle as the
server sent it (distance, direction, distance change, direction change, body and head
direction of the ball and the four other players).  `replay` then plays two copies of our
team through the log, each player knowing its own state exactly (from the game log, as
sense_body gives it): one fed the server's sees, turned into our observation the way the
framework reads a see, the other fed our own quantised vision's sees of the same true
states at the same cycles.  It reports each world model's errors against the truth (ball
position and velocity, teammates, opponents) and which body command each team would send,
against the framework's (`server_replay`'s comparison, per skill).

  python scripts/replay_server_sees.py GAME.rcg KA.kwy MSGDIR --episodes 50
"""

import collections
import math
import os
import re

import numpy as np

from keepaway_mj import atomic, constants
from keepaway_mj.decisions import policies
from keepaway_mj.decisions.policy_space import Team
from keepaway_mj.experiments import server_replay
from keepaway_mj.skills import SKILL_NAMES
from keepaway_mj.tasks import vision

KEEPERS, TAKERS = server_replay.KEEPERS, server_replay.TAKERS
PLAYERS, OBJECTS = KEEPERS + TAKERS, KEEPERS + TAKERS + 1
NAMES = tuple(f"keeper{k + 1}" for k in range(KEEPERS)) + tuple(
    f"taker{k + 1}" for k in range(TAKERS))
# A see's columns per object: distance (m), direction, distance change (m/cycle), direction
# change (°/cycle), body and head direction (°, all relative to the seer's head); NaN: absent.
COLUMNS = ("dist", "dir", "dist_chg", "dir_chg", "body", "head")
FIELDS = server_replay.FIELDS + ("see", "see_late", "framework_ball_vel")
# The world models compared: ours on the server's sees, ours on our own sees, and the
# framework's own ball velocity after each see (its log level 458).
STREAMS = ("server", "ours", "framework")
QUANTITIES = ("ball", "ball_vel", "ball_vel_moving", "ball_vel_see", "ball_vel_see_moving",
              "teammates", "opponents")
_SEE = re.compile(r"\(see (\d+) ")
_OBJ = re.compile(r"\(\((b|p \"(keepers|takers)\" (\d+)(?: goalie)?)\) ([^()]*)\)")
_INIT = re.compile(r"\(init ([lr]) (\d+) ")
_BELIEF = re.compile(r"^ (\d+): final ball vel: \(([-\d.e]+),([-\d.e]+)\)")
_THINK = re.compile(r"^ (\d+): \(think\)")
_FAR = re.compile(r"\(\(p(?: \"(?:keepers|takers)\")?\) ")


def read_sees(path, cycles) -> tuple:
  """One player's logged sees of the given cycles: {cycle: (6, 6) array}, which player it
  is (0..4, keepers first, from the server's init message: the processes connect in any
  order), and how many of their players came without a team or a number (left out: the
  framework guesses who they are)."""
  wanted, sees, far, player = set(int(c) for c in cycles), {}, 0, None
  beliefs, thought, late = {}, set(), {}
  with open(path, errors="replace") as f:
    for line in f:
      init = _INIT.search(line) if player is None else None
      if init:
        player = int(init.group(2)) - 1 + (0 if init.group(1) == "l" else KEEPERS)
      th = _THINK.match(line)
      if th:
        thought.add(int(th.group(1)) + 1)   # logged at the time before the cycle it decides
        continue
      b = _BELIEF.match(line)
      if b:
        beliefs[int(b.group(1))] = (float(b.group(2)), float(b.group(3)))
        continue
      m = _SEE.search(line)
      if m is None or int(m.group(1)) not in wanted or int(m.group(1)) in sees:
        continue          # a second see in one cycle adds nothing (SenseHandler.cc:300)
      row = np.full((OBJECTS, len(COLUMNS)), np.nan, np.float32)
      for o in _OBJ.finditer(line, m.end()):
        j = 0 if o.group(1) == "b" else int(o.group(3)) + (0 if o.group(2) == "keepers"
                                                            else KEEPERS)
        values = [float(v) for v in o.group(4).split()[:len(COLUMNS)]]
        row[j, :len(values)] = values
      far += len(_FAR.findall(line, m.end()))
      sees[int(m.group(1))] = row
      late[int(m.group(1))] = int(m.group(1)) in thought
  if player is None:
    raise ValueError(f"{path}: no init message (not a player's message log?)")
  return sees, player, far, beliefs, late


def read(rcg_path, kwy_path, msg_dir, episodes: int) -> dict:
  """`server_replay.read_game_log`'s arrays and `see` (cycles, 5, 6, 6): player k's see of
  each cycle (NaN where it got none), and `see_late` (cycles, 5): whether it reached the
  player after its think of that cycle (the `(think)` line, logged with the cycle before,
  came first), so the framework used it a cycle later.  A see stamped t describes the
  state of show t."""
  data = server_replay.read_game_log(rcg_path, kwy_path, episodes)
  see = np.full((len(data["cycle"]), PLAYERS, OBJECTS, len(COLUMNS)), np.nan, np.float32)
  framework = np.full((len(data["cycle"]), PLAYERS, 2), np.nan, np.float32)
  see_late = np.zeros((len(data["cycle"]), PLAYERS), bool)
  index = {int(c): i for i, c in enumerate(data["cycle"])}
  data["far_players"] = 0
  found = set()
  for name in NAMES:
    path = os.path.join(msg_dir, name + ".msg")
    if not os.path.exists(path):
      raise ValueError(f"{path}: no such message log (server/run.py --player-log)")
    sees, k, far, beliefs, late = read_sees(path, data["cycle"])
    found.add(k)
    data["far_players"] += far
    for c, row in sees.items():
      see[index[c], k] = row
      see_late[index[c], k] = late[c]
    for c, v in beliefs.items():
      if c in index:
        framework[index[c], k] = v
  if found != set(range(PLAYERS)):
    raise ValueError(f"{msg_dir}: the logs are of players {sorted(found)}, not 0..4")
  data["see"], data["framework_ball_vel"] = see, framework
  data["see_late"] = see_late
  return data


def save(path, data: dict) -> None:
  """`read`'s arrays as an `.npz` (atomically, no pickle), in 32 bits: the game log's
  states have 4 decimals, the sees 3 or fewer."""
  small = {k: data[k].astype(np.float32 if data[k].dtype.kind == "f" else
                            bool if data[k].dtype.kind == "b" else np.int32) for k in FIELDS}
  with atomic.replacing(path, "wb") as f:
    np.savez_compressed(f, **small)


def load(path) -> dict:
  """`save`'s arrays back, checked."""
  data = server_replay.load(path)
  with np.load(path, allow_pickle=False) as z:
    if "see" not in z or "framework_ball_vel" not in z:
      raise ValueError(f"{path} holds no sees (made by server_replay, not see_replay?)")
    if "see_late" not in z:
      raise ValueError(f"{path} says not which sees came after the think (made before 0.5.0?)")
    data["see"], data["framework_ball_vel"] = z["see"], z["framework_ball_vel"]
    data["see_late"] = z["see_late"].astype(bool)
  n = len(data["cycle"])
  for k, shape in (("see", (n, PLAYERS, OBJECTS, len(COLUMNS))), ("see_late", (n, PLAYERS)),
                   ("framework_ball_vel", (n, PLAYERS, 2))):
    if data[k].shape != shape:
      raise ValueError(f"{path}: {k} has shape {data[k].shape}, not {shape}")
  return data


def see_clocks(data: dict, min_cycles: int = 1, agree: float = 1.0) -> np.ndarray:
  """(3, players) codes of what each player got in cycles 0, 1 and 2 mod 3 of `read`'s game:
  0 no see, 1 a see of that cycle before its think, 2 the last cycle's see after it (the
  keepers' late sees, counted in the cycle whose think reads them).  The server keeps each
  player's see clock all game, so a player's code is the same in every such cycle but where a
  player missed a cycle (the server's "Someone missed a cycle": it waits for the player, and a
  see can then come before the think instead of after).  Returns each code that holds in at
  least `agree` of its cycles; a ValueError says which player and cycle class fell short, or
  had fewer than `min_cycles` cycles."""
  see = ~np.isnan(data["see"][:, :, :, 0]).all(axis=2)
  late = data["see_late"]
  follows = np.r_[False, (np.diff(data["cycle"]) == 1) & (np.diff(data["episode"]) == 0)]
  codes = np.where(see & ~late, 1, 0)
  codes[1:][see[:-1] & late[:-1] & follows[1:, None]] = 2
  clocks = np.zeros((3, codes.shape[1]), int)
  for r in range(3):
    rows = codes[follows & (data["cycle"] % 3 == r)]
    if len(rows) < min_cycles:
      raise ValueError(f"only {len(rows)} following cycles {r} mod 3 (want {min_cycles})")
    for k in range(codes.shape[1]):
      counts = np.bincount(rows[:, k], minlength=3)
      clocks[r, k] = counts.argmax()
      if counts.max() < agree * len(rows):
        raise ValueError(f"{NAMES[k]}'s sees in cycles {r} mod 3 change within the game "
                         f"({counts.max()} of {len(rows)} alike, want {agree:.0%})")
  return clocks


def clock_rotations(clocks) -> set:
  """`see_clocks`' rows as their three rotations: clocks that differ only by where the
  cycle count starts give the same set."""
  rows = [tuple(int(v) for v in r) for r in clocks]
  return {tuple(rows[(j + r) % 3] for j in range(3)) for r in range(3)}


def first(data: dict, episodes: int) -> dict:
  """The arrays of `data`'s first `episodes` episodes."""
  keep = data["episode"] < episodes
  return {k: (v[keep] if isinstance(v, np.ndarray) and len(v) == len(keep) else v)
          for k, v in data.items()}


def server_see(row, pos, vel, head, me, position, velocity, facing, believed, decay):
  """Fills one player's perceptions (objects, ..) in place from its see `row`, as the
  framework reads a see; returns which objects it saw.

  Position: the seer's exact position plus the distance along head + direction.
  Velocity: the relative one, the distance change along the line of sight and the
  direction change (°/cycle) times the distance across it, plus the seer's own velocity
  (WorldModelUpdate.cc, getGlobalVelocity's inverse of the server's calcVel).  A see
  without the changes (the ball beyond ball_vel_far_length) leaves the belief's dead
  reckoning (`believed` velocity, one decay on) for the velocity.
  """
  seen = np.zeros(OBJECTS, bool)
  for j in range(OBJECTS):
    d, direction, dist_chg, dir_chg, body, _ = (float(v) for v in row[j])
    if j == me or math.isnan(d):
      continue
    a = head + math.radians(direction)
    e, n = np.array([math.cos(a), math.sin(a)]), np.array([-math.sin(a), math.cos(a)])
    position[j] = pos[me] + d * e
    if math.isnan(dist_chg):
      velocity[j] = believed[j] * (decay[j])
    else:
      velocity[j] = vel[me] + dist_chg * e + math.radians(dir_chg) * d * n
    if j > 0 and not math.isnan(body):
      facing[j] = math.remainder(head + math.radians(body), 2 * math.pi)
    seen[j] = True
  return seen


class _Stream:
  """One team's perceptions between sees, as the task's vision keeps them."""

  def __init__(self):
    self.position = np.zeros((PLAYERS, OBJECTS, 2))
    self.velocity = np.zeros((PLAYERS, OBJECTS, 2))
    self.facing = np.zeros((PLAYERS, OBJECTS))
    self.last_seen = np.full((PLAYERS, OBJECTS), -np.inf)

  def observation(self, t, visible, pos, vel, heading, neck, kicks, now, then, prev_pos):
    """The observation of cycle t, the own slots as the task's vision fills them
    (`vision._own_slot`): `now`, `then` the players whose see of this cycle, or of last
    cycle's state (`prev_pos`), arrived."""
    vision._own_slot(t, now, then, pos, vel, heading,
                     pos if prev_pos is None else prev_pos, self.position, self.velocity,
                     self.facing, self.last_seen, visible)
    return {"position": self.position.copy(), "velocity": self.velocity.copy(),
            "heading": self.facing.copy(), "visible": visible, "age": t - self.last_seen,
            "self_position": pos[1:].copy(), "self_velocity": vel[1:].copy(),
            "self_heading": heading.copy(), "self_neck": neck.copy(),
            "self_kicks": np.asarray(kicks, float).copy()}


def _kicks(data, i, c):
  """(players, 2): the ball acceleration each player's kick of cycle i − 1 gave, read from
  the truth (it knows its kick; this includes the ball's noise, which it does not)."""
  kicked = np.zeros((PLAYERS, 2))
  if i == 0 or data["episode"][i] != data["episode"][i - 1] or (
      data["cycle"][i] != data["cycle"][i - 1] + 1):
    return kicked
  sent = server_replay._sent(data["counts"][i - 1], data["counts"][i])
  accel = data["ball"][i, 2:] / c["ball_decay"][0] - data["ball"][i - 1, 2:]
  kicked[sent == 3] = accel
  return kicked


def replay(data: dict, policy: str = "hand-2005", wrong_parse: bool = False) -> dict:
  """Both world models through the log; see the module.  `wrong_parse` reads the server's
  directions with the wrong sign (a check that the errors can tell).

  Returns {stream: {"errors": {"keeper"/"taker": {quantity: array of errors}}, "agreement":
  {skill: (cycles, share)}, "pairs": {skill: (4, 4) counts of (ours, the framework's) command,
  `server_replay.COMMANDS`}}} for the streams "server", "ours" and "framework" (errors only);
  quantities `ball` (m), `ball_vel` (m/cycle), `ball_vel_moving` (true ball speed over
  0.5 m/cycle), `ball_vel_see` and `ball_vel_see_moving` (only the cycles of a see for which
  the framework logged its belief), `teammates`, `opponents` (m).
  """
  c = constants.make(20.0)
  settings = vision._see_settings(math.pi)
  teams = {s: Team(KEEPERS, TAKERS, 20.0, policies.make(policy, KEEPERS, TAKERS, seed=1))
           for s in ("server", "ours")}
  errors = {s: collections.defaultdict(lambda: collections.defaultdict(list))
            for s in STREAMS}
  framework = data.get("framework_ball_vel", np.full(data["see"].shape[:2] + (2,), np.nan))
  same = {s: collections.defaultdict(lambda: [0, 0]) for s in STREAMS}
  pairs = {s: collections.defaultdict(lambda: np.zeros((4, 4), int)) for s in STREAMS}
  decay = np.array([c["ball_decay"][0]] + [c["player_decay"][0]] * PLAYERS)[:, None]
  streams = {}
  sign = -1.0 if wrong_parse else 1.0
  cycle, episode = data["cycle"], data["episode"]
  for i in range(len(cycle)):
    if i == 0 or episode[i] != episode[i - 1]:
      for team in teams.values():
        team.reset()
      streams = {s: _Stream() for s in teams}
      prev = prev_ours = None
    ball, players = data["ball"][i].astype(float), data["players"][i].astype(float)
    pos = np.vstack([ball[:2], players[:, :2]])
    vel = np.vstack([ball[2:], players[:, 2:4]])
    heading, neck = np.radians(players[:, 4]), np.radians(players[:, 5])
    see = data["see"][i]
    sees = ~np.isnan(see[:, :, 0]).all(axis=1)
    kicked = _kicks(data, i, c)
    obs = {}
    st = streams["server"]
    visible = np.zeros((PLAYERS, OBJECTS), bool)
    late_now = data["see_late"][i]
    for k in np.flatnonzero(sees & ~late_now):
      row = see[k].copy()
      row[:, 1] *= sign
      seen = server_see(row, pos, vel, heading[k] + neck[k], k + 1, st.position[k],
                        st.velocity[k], st.facing[k], teams["server"].world.velocity[k], decay)
      visible[k], st.last_seen[k, seen] = seen, i
    late_in, prev_pos = np.zeros(PLAYERS, bool), pos
    if prev is not None:
      ppos, pvel, phead, pneck, psee, plate = prev
      late_in, prev_pos = plate, ppos
      for k in np.flatnonzero(plate):
        row = psee[k].copy()
        row[:, 1] *= sign
        seen = server_see(row, ppos, pvel, phead[k] + pneck[k], k + 1, st.position[k],
                          st.velocity[k], st.facing[k], teams["server"].world.velocity[k], decay)
        visible[k] |= seen
        st.last_seen[k, seen] = i - 1
    prev = (pos, vel, heading, neck, see, sees & late_now)
    # A count that always rises: the replay does not play the framework's silent cycle after
    # a kick the server did not carry out (its team's last command is ours, not the
    # framework's), so those cycles show as "→ none" where they differ.
    kicks = np.full(PLAYERS, float(i))
    obs["server"] = st.observation(i, visible, pos, vel, heading, neck, kicks, sees & ~late_now,
                                   late_in, prev_pos)
    st, visible = streams["ours"], np.zeros((PLAYERS, OBJECTS), bool)
    vision._see_kernel(i, sees & ~late_now, pos, vel, heading, neck, st.position, st.velocity,
                       st.facing, st.last_seen, visible, settings)
    if prev_ours is not None:                  # our vision's late sees, as the server's came
      vision._see_kernel(i - 1, prev_ours[5], *prev_ours[:4], st.position, st.velocity,
                         st.facing, st.last_seen, visible, settings)
    obs["ours"] = st.observation(i, visible, pos, vel, heading, neck, kicks, sees & ~late_now,
                                 late_in, prev_pos)
    prev_ours = (pos, vel, heading, neck, None, sees & late_now)
    last = i + 1 == len(cycle) or episode[i + 1] != episode[i] or cycle[i + 1] != cycle[i] + 1
    sent = None if last else server_replay._sent(data["counts"][i], data["counts"][i + 1])
    for s, team in teams.items():
      # The framework's kick of last cycle, not ours (a late see does not work it out
      # again); our own last command's dash and kind are kept for the felt collision.
      team.world.kicked[:, :5] = 0.0
      team.world.kicked[:, :2] = kicked
      for f in team.plan(obs[s]):
        team.carry_out(f, team.policy.decide(team.states[f].copy(), f, 0))
      act = team.send()
      w = team.world
      for k in range(PLAYERS):
        if math.isinf(streams[s].last_seen[k, 0]):
          continue                        # no see yet this episode: nothing believed
        side = "keeper" if k < KEEPERS else "taker"
        e = errors[s][side]
        e["ball"].append(np.hypot(*(w.position[k, 0] - pos[0])))
        dv = np.hypot(*(w.velocity[k, 0] - vel[0]))
        e["ball_vel"].append(dv)
        moving = np.hypot(*vel[0]) > 0.5
        if moving:
          e["ball_vel_moving"].append(dv)
        if sees[k] and not np.isnan(framework[i, k, 0]):
          # The cycles where the framework's own belief after a see is known; the takers'
          # is in their own frame, the field turned round.
          e["ball_vel_see"].append(dv)
          if s == "server":
            fv = framework[i, k].astype(float) * (1.0 if k < KEEPERS else -1.0)
            errors["framework"][side]["ball_vel_see"].append(np.hypot(*(fv - vel[0])))
          if moving:
            e["ball_vel_see_moving"].append(dv)
            if s == "server":
              errors["framework"][side]["ball_vel_see_moving"].append(np.hypot(*(fv - vel[0])))
        mates = range(1, KEEPERS + 1) if k < KEEPERS else range(KEEPERS + 1, OBJECTS)
        for j in range(1, OBJECTS):
          if j != k + 1:
            e["teammates" if j in mates else "opponents"].append(
                np.hypot(*(w.position[k, j] - pos[j])))
        if sent is not None:
          key = f"{side} {SKILL_NAMES[team.modes[k]]}"
          same[s][key][0] += 1
          same[s][key][1] += int(act["command"][k]) == sent[k]
          pairs[s][key][int(act["command"][k]), sent[k]] += 1
  return {s: {"errors": {side: {q: np.array(v) for q, v in e.items()}
                         for side, e in errors[s].items()},
              "agreement": {k: (n, m / n) for k, (n, m) in sorted(same[s].items())},
              "pairs": dict(pairs[s])}
          for s in STREAMS}


def format_report(result: dict) -> str:
  """`replay`'s result as markdown: medians and 90th percentiles, then the commands."""
  lines = ["| player | quantity | ours on the server's sees | ours on our sees | the "
           "framework's | n |", "|---|---|---|---|---|---|"]
  for side in ("keeper", "taker"):
    for q in QUANTITIES:
      cells = []
      for s in STREAMS:
        v = result[s]["errors"].get(side, {}).get(q, np.empty(0))
        cells.append(f"{np.median(v):.3f}, {np.percentile(v, 90):.3f}" if len(v) else "–")
      n = len(result["server"]["errors"].get(side, {}).get(q, ()))
      lines.append(f"| {side} | {q} | " + " | ".join(cells) + f" | {n:,} |")
  lines += ["", "| player, skill (ours) | cycles, server's sees | same command | "
            "cycles, our sees | same command |", "|---|---|---|---|---|"]
  keys = sorted(set(result["server"]["agreement"]) | set(result["ours"]["agreement"]))
  for key in keys:
    cells = []
    for s in ("server", "ours"):
      n, share = result[s]["agreement"].get(key, (0, math.nan))
      cells += [f"{n:,}", f"{100 * share:.1f}%"]
    lines.append(f"| {key} | " + " | ".join(cells) + " |")
  lines += ["", "Where they differ, on the server's sees (ours → the framework's: cycles):", ""]
  for key, m in sorted(result["server"]["pairs"].items()):
    off = [(m[a, b], a, b) for a in range(4) for b in range(4) if a != b and m[a, b]]
    names = server_replay.COMMANDS
    lines.append(f"- {key}: " + ", ".join(f"{names[a]} → {names[b]} {n:,}"
                                          for n, a, b in sorted(off, reverse=True)[:4]))
  return "\n".join(lines)
