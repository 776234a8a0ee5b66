"""A short demo: a few episodes of a benchmark policy against the takers, with their durations."""

import dataclasses
import time

from keepaway_mj.configs import TaskConfig, option, policy_option
from keepaway_mj.experiments import benchmarks


@dataclasses.dataclass(frozen=True)
class DemoConfig(TaskConfig):
  """A few episodes of one benchmark policy."""

  episodes: int = option(5, "episodes to play", positive=True)
  policy: str = policy_option()


def run(config: DemoConfig) -> None:
  """Plays the episodes and prints one line per episode."""
  config.check()
  start = time.perf_counter()
  ends = benchmarks.evaluate(config.policy, config.episodes, config.seed, config.game())
  wall = time.perf_counter() - start
  for e in ends:
    print(f"episode {e.episode:3d}  {e.duration_s:6.1f} s  ({e.reason})")
  simulated = sum(e.duration_s for e in ends)
  print(f"{len(ends)} episodes of {config.policy!r}, {simulated:.1f} simulated s in {wall:.2f} wall s")
