"""The game: the task's settings and the takers' strategy, one value that builds the task and the team."""

import dataclasses

from keepaway_mj import tasks
from keepaway_mj.decisions.policy_space import Team
from keepaway_mj.skills import taker


@dataclasses.dataclass(frozen=True)
class Game:
  """What both sides play: `keepaway_mj.tasks.load`'s settings (its defaults are these) and the
  takers' strategy (a name in `keepaway_mj.skills.taker.TAKERS`)."""

  keepers: int = tasks.DEFAULTS["keepers"]
  takers: int = tasks.DEFAULTS["takers"]
  region: float = tasks.DEFAULTS["region"]
  vision: str = tasks.DEFAULTS["vision"]
  noise: bool = tasks.DEFAULTS["noise"]
  time_limit: float = tasks.DEFAULTS["time_limit"]
  takers_strategy: str = taker.DEFAULT

  def settings(self) -> dict:
    """The task's settings: the overrides of `tasks.load`."""
    return dict(keepers=self.keepers, takers=self.takers, region=self.region,
                vision=self.vision, noise=self.noise, time_limit=self.time_limit)

  def task(self, seed=None) -> tasks.Environment:
    """The task of this game, its coach's random stream seeded with `seed`."""
    return tasks.load(seed=seed, **self.settings())

  def team(self, policy) -> Team:
    """Both sides: the forwards with the decision `policy` (None: the caller decides), the
    defenders with the takers' strategy; under full vision the keepers play as the
    framework's do under fullstate (`Team`'s `fullstate`)."""
    return Team(self.keepers, self.takers, float(self.region), policy, self.takers_strategy,
                fullstate=self.vision == "full")
