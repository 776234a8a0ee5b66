"""Per-episode statistics of 3v2 keepaway, from a server game log or from our own episodes.

  python scripts/gap_stats.py --server GAME.rcg KA.kwy --episodes 300
  python scripts/gap_stats.py --ours --policy hand-2005 --vision full --episodes 300

Both are read into the same arrays (`server_replay.read_game_log`'s: ball x, y, vx, vy;
players x, y, vx, vy, body°, neck°; command counts), one state per cycle from each
episode's start up to its last cycle before the end (the server's game log shows the
coach's reset in the end cycle, so ours drops its terminal state too).  Then the same
statistics are taken of both: passes, flight times, kick speeds, possession spells,
when a taker first reaches the ball, who is closest when it ends.  Issue 22, part 5.
"""

import argparse
import collections
import json
import math
import sys

import numpy as np

from keepaway_mj import params
from keepaway_mj.server import DASH, KICK, TURN

KEEPERS, TAKERS = 3, 2
KICKABLE = params.KICKABLE_RADIUS


def ours(policy: str, vision: str, episodes: int, seed: int) -> dict:
  """Our episodes' states, as `read_game_log` returns the server's."""
  from keepaway_mj import seeding, tasks
  from keepaway_mj.decisions import policies
  from keepaway_mj.decisions.policy_space import Team
  from keepaway_mj.play.runner import Runner

  env = tasks.load(seed=seed, vision=vision)
  t = env.task
  team = Team(t.keepers, t.takers, t.config["region"],
              policies.make(policy, t.keepers, t.takers, seed=seeding.derive(seed, "policy")),
              fullstate=vision == "full")
  rows, counts, episode = [], np.zeros((5, 3), int), [0]
  reasons = []

  def record():
    p = env.physics
    pos, vel = p.positions(), p.velocities()
    players = np.column_stack([pos[1:], vel[1:], np.degrees(p.headings()),
                               np.degrees(p.necks())])
    rows.append((episode[0], np.concatenate([pos[0], vel[0]]), players, counts.copy()))

  reset, send, step = env.reset, team.send, env.step

  def on_reset():
    ts = reset()
    record()
    return ts

  def on_send():
    act = send()
    for k in range(5):
      kind = int(act["command"][k])
      if kind == KICK:
        counts[k, 0] += 1
      elif kind in (DASH, TURN):
        counts[k, kind] += 1
    return act

  def on_step(action):
    ts = step(action)
    if ts.last():
      reasons.append(t.end_reason)
      episode[0] += 1
    else:
      record()
    return ts

  env.reset, team.send, env.step = on_reset, on_send, on_step
  Runner(env, team).run(episodes)
  return {"episode": np.array([r[0] for r in rows]),
          "ball": np.array([r[1] for r in rows]),
          "players": np.array([r[2] for r in rows]),
          "counts": np.array([r[3] for r in rows]),
          "reasons": reasons}


def server(rcg: str, kwy: str, episodes: int) -> dict:
  """The server's episodes' states, its end cycle (the coach's reset) dropped."""
  from keepaway_mj.experiments import server_replay
  from keepaway_mj.records import kwy as kwy_log
  data = server_replay.read_game_log(rcg, kwy, episodes)
  spans = server_replay._episodes(kwy, episodes)
  keep = np.array([c < spans[e][1] for c, e in zip(data["cycle"], data["episode"])])
  data = {k: v[keep] for k, v in data.items()}
  rows = list(kwy_log.rows(kwy))[1:episodes + 1]
  data["reasons"] = ["taken" if r[-1] == "t" else "out" for r in rows]
  return data


def stats(data: dict) -> dict:
  """Per-episode statistics, pooled over episodes (means, and a few distributions)."""
  out = collections.defaultdict(list)
  ep = data["episode"]
  bounds = np.flatnonzero(np.diff(ep)) + 1
  for e, (lo, hi) in enumerate(zip(np.r_[0, bounds], np.r_[bounds, len(ep)])):
    ball, players, counts = data["ball"][lo:hi], data["players"][lo:hi], data["counts"][lo:hi]
    n = hi - lo
    d = np.hypot(*(players[:, :, :2] - ball[:, None, :2]).transpose(2, 0, 1))   # (n, 5)
    out["cycles"].append(n)
    out["taken"].append(data["reasons"][e] == "taken")
    sent = counts[-1] - counts[0]
    out["keeper kicks"].append(sent[:KEEPERS, 0].sum())
    out["taker kicks"].append(sent[KEEPERS:, 0].sum())
    out["keeper dashes"].append(sent[:KEEPERS, 1].sum())
    out["keeper turns"].append(sent[:KEEPERS, 2].sum())
    out["taker dashes"].append(sent[KEEPERS:, 1].sum())
    out["taker turns"].append(sent[KEEPERS:, 2].sum())
    in_range = d < KICKABLE
    taker_there = in_range[:, KEEPERS:].any(1)
    first = np.flatnonzero(taker_there)
    out["first taker touch (cycle)"].append(first[0] if len(first) else np.nan)
    out["share of cycles a taker in range"].append(taker_there.mean())
    out["share of cycles a keeper in range"].append(in_range[:, :KEEPERS].any(1).mean())
    out["share of cycles nobody in range"].append((~in_range.any(1)).mean())
    # Who controls: the nearest player in range; a pass is control moving between keepers.
    owner = np.where(in_range.any(1), np.argmin(np.where(in_range, d, np.inf), 1), -1)
    last, left_at, passes, spell = None, None, 0, 0
    for c in range(n):
      o = owner[c]
      if o >= 0:
        if last is not None and o != last and left_at is not None:
          if o < KEEPERS and last < KEEPERS:
            passes += 1
            out["pass flight (cycles)"].append(c - left_at)
            out["pass speed leaving (m/cycle)"].append(left_speed)
            out["pass length (m)"].append(float(np.hypot(*(ball[c, :2] - ball[left_at, :2]))))
          elif last < KEEPERS <= o:
            out["keeper-to-taker flight (cycles)"].append(c - left_at)
        if o == last and left_at is None:
          spell += 1
        else:
          if last is not None and last < KEEPERS and spell:
            out["keeper spell (cycles)"].append(spell)
          spell = 1
        last, left_at = o, None
      elif last is not None and left_at is None:
        left_at = c
        left_speed = float(np.hypot(*ball[c, 2:]))
    if last is not None and last < KEEPERS and left_at is None:
      out["keeper spell (cycles)"].append(spell)
    out["passes"].append(passes)
    # Contests: maximal runs of cycles with a taker in range, and whether a keeper was too.
    runs = np.flatnonzero(np.diff(np.r_[0, taker_there.astype(int), 0]))
    starts, ends = runs[::2], runs[1::2]
    out["taker spells"].append(len(starts))
    for a, b in zip(starts, ends):
      out["taker spell (cycles)"].append(b - a)
      out["taker spell with a keeper in range too (share of its cycles)"].append(
          in_range[a:b, :KEEPERS].any(1).mean())
      if b < n:
        out["taker spell ends: a keeper alone has it next"].append(
            bool(in_range[b, :KEEPERS].any()))
    if data["reasons"][e] == "taken" and len(starts):
      out["taken: cycles of the last taker spell"].append(n - starts[-1])
      out["taken: its cycles with a keeper in range too"].append(
          in_range[starts[-1]:, :KEEPERS].any(1).sum())
    # The start: distance of each taker and keeper from its corner.
    out["start ball-nearest-taker (m)"].append(d[0, KEEPERS:].min())
    out["start ball-nearest-keeper (m)"].append(d[0, :KEEPERS].min())
    out["ending ball speed (m/cycle)"].append(float(np.hypot(*ball[-1, 2:])))
    if data["reasons"][e] == "out":
      out["out: cycles since a keeper last in range"].append(
          n - 1 - (np.flatnonzero(in_range[:, :KEEPERS].any(1))[-1]
                   if in_range[:, :KEEPERS].any() else 0))
  return dict(out)


def summary(s: dict) -> dict:
  """Mean ± 1.96·sd/√n of each statistic, and n."""
  r = {}
  for k, v in s.items():
    v = np.array(v, float)
    v = v[~np.isnan(v)]
    r[k] = (float(v.mean()), float(1.96 * v.std(ddof=1) / math.sqrt(len(v))) if len(v) > 1
            else math.nan, len(v))
  return r


def main(argv=None):
  p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
  p.add_argument("--server", nargs=2, metavar=("RCG", "KWY"))
  p.add_argument("--ours", action="store_true")
  p.add_argument("--policy", default="hand-2005")
  p.add_argument("--vision", default="full")
  p.add_argument("--episodes", type=int, default=300)
  p.add_argument("--seed", type=int, default=0)
  p.add_argument("--json")
  a = p.parse_args(argv)
  columns = {}
  if a.server:
    columns["server"] = summary(stats(server(*a.server, a.episodes)))
  if a.ours:
    columns["ours"] = summary(stats(ours(a.policy, a.vision, a.episodes, a.seed)))
  names = list(columns)
  keys = list(dict.fromkeys(k for c in columns.values() for k in c))
  print("| statistic | " + " | ".join(names) + " |")
  print("|---|" + "---|" * len(names))
  for k in keys:
    cells = [f"{c[k][0]:.3f} ± {c[k][1]:.3f} ({c[k][2]})" if k in c else "" for c in columns.values()]
    print(f"| {k} | " + " | ".join(cells) + " |")
  if a.json:
    with open(a.json, "w") as f:
      json.dump(columns, f, indent=1)


if __name__ == "__main__":
  sys.exit(main())
