"""A short demo: a few episodes of the hand-coded keepers against the takers, with their durations."""

import time

from keepaway_mj.experiments import benchmarks


def main(episodes: int, seed: int, policy: str = "hand", **task_overrides) -> None:
  """Plays `episodes` episodes and prints one line per episode."""
  start = time.perf_counter()
  ends = benchmarks.evaluate(policy, episodes, seed, **task_overrides)
  wall = time.perf_counter() - start
  for e in ends:
    print(f"episode {e.episode:3d}  {e.duration_s:6.1f} s  ({e.reason})")
  simulated = sum(e.duration_s for e in ends)
  print(f"{len(ends)} episodes of {policy!r}, {simulated:.1f} simulated s in {wall:.2f} wall s")
