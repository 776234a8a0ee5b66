"""A short demo: a few episodes of simple scripted play, with their durations.

The chasing script stands in for the paper's skills until they exist: takers
and the keeper nearest the ball run at it, and a keeper with the ball kicks it
toward a random teammate, hard enough to roll a little past them.
"""

import time

import numpy as np

from keepaway_mj import params, tasks


ROLL_SPEED_FULL = params.KICK.power_max * params.KICK.power_rate   # m/cycle, f = 1


def chase(positions: np.ndarray, keepers: int, rng: np.random.Generator) -> np.ndarray:
  """Scripted commands for every player from the true (1 + players, 2) positions."""
  ball, players = positions[0], positions[1:]
  to_ball = ball - players
  distance = np.linalg.norm(to_ball, axis=1)
  action = np.zeros((len(players), 5))
  runners = np.zeros(len(players), bool)
  runners[np.argmin(distance[:keepers])] = True
  runners[keepers:] = True
  action[runners, :2] = to_ball[runners] / np.maximum(distance[runners, None], 1e-9)
  for k in np.flatnonzero(distance[:keepers] <= params.KICKABLE_RADIUS):
    mate = rng.choice([i for i in range(keepers) if i != k])
    aim = players[mate] - ball
    span = max(np.linalg.norm(aim), 1e-9)
    # A ball at speed v rolls v / (1 − decay) metres; aim 50% beyond the mate.
    power = min(1.0, 1.5 * span * (1 - params.BALL.decay) / ROLL_SPEED_FULL)
    action[k, 2:4] = power * aim / span
  return action


def run(episodes: int = 5, seed: int = 0, **task_overrides) -> list[dict]:
  """Plays `episodes` episodes; returns each one's duration (s) and end reason."""
  env = tasks.load(seed=seed, **task_overrides)
  rng = np.random.default_rng(seed)
  keepers = env.task.keepers
  results = []
  for episode in range(episodes):
    step = env.reset()
    while not step.last():
      step = env.step(chase(env.physics.positions(), keepers, rng))
    results.append({"episode": episode,
                    "duration_s": env.task.cycle * params.TIMING.cycle_s,
                    "end_reason": env.task.end_reason})
  return results


def main(episodes: int, seed: int, **task_overrides) -> None:
  """Runs the demo and prints one line per episode."""
  start = time.perf_counter()
  results = run(episodes, seed, **task_overrides)
  wall = time.perf_counter() - start
  for r in results:
    print(f"episode {r['episode']:3d}  {r['duration_s']:6.1f} s  ({r['end_reason']})")
  simulated = sum(r["duration_s"] for r in results)
  print(f"{len(results)} episodes, {simulated:.1f} simulated s in {wall:.2f} wall s")
