"""The keepers as agents at the paper's decision level: a PettingZoo `ParallelEnv`.

Needs the optional extra: `pip install keepaway-mj[pettingzoo]`.  `aec_env(...)` gives
the same game as an `AECEnv`, through PettingZoo's `parallel_to_aec`.  Its environment card
is `docs/envs/pettingzoo.md`.

Agents: keeper_0 .. keeper_{K-1}, the forwards.  The skills play everything else, as in
the gymnasium env (`keepaway_mj.adapters.gym_env`): GetOpen, GoToBall, the pass under way
and the takers.  A step lasts from one cycle in which some keeper can kick the ball (a
decision step) to the next, or to the episode's end.

Action: Discrete(K) per keeper: 0 = HoldBall, k = PassBall to its k-th nearest teammate.
Every live agent sends one each step; only the deciding keepers' are carried out
(`infos[agent]["deciding"]`; usually one keeper, two when both can kick the ball).

Observation: the agent's own 4K + 2T − 3 state variables, from its own beliefs and with
itself as K1 (distances in metres, then angles in degrees), clipped to [0, 2·region] and
[0, 180] as in the gymnasium env.  At the end, each agent's view of the final state.

Reward: the simulated seconds the step lasted, for every keeper that has decided in this
episode (0 before its first decision).  A keeper's rewards from one of its decisions to
its next, or to the episode's end, add up to the SMDP time between them: the reward of
the paper's learners, who all see the episode's end.

Episode end: every keeper terminates when the ball is taken or goes out and truncates at
the time limit; they leave `agents` together.  An episode that ends before any keeper's
first decision (the ball out untouched) is played through by `reset`; its infos'
`skipped` lists those episodes' (cycles, reason).

Infos: `deciding` (bool), `cycles` (int, since the episode began), `end_reason` (str: ""
in play, then "taken", "out" or "time"); after `reset` also `skipped`.

Arguments: keepers, takers, region (m), vision ("full", "limited", "quantised"), noise,
time_limit (s; inf by default, as the paper's episodes), render_mode (None or
"rgb_array": the overhead camera, needs MUJOCO_GL=egl or osmesa), takers_strategy (a
name in `keepaway_mj.skills.taker.TAKERS`).

Version history: v6 (keepaway-mj 0.8.0), one see clock per team (docs/envs/pettingzoo.md);
v5 (keepaway-mj 0.7.0), the episode's start and the silent cycles as the
framework's players play them (docs/envs/pettingzoo.md); v4 (keepaway-mj 0.6.0), the framework's players' own place between sees and
their word of the ball (docs/envs/pettingzoo.md); v3 (keepaway-mj 0.5.0), the server's see
timing and the framework's world
model in its order (docs/envs/pettingzoo.md); v2 (keepaway-mj 0.4.0), a pass under way follows the teammate ranked k-th
each cycle, as the framework's; v1 (keepaway-mj 0.3.0), the server's noise, collisions and see velocities and
the framework's world model and skills where they differed (docs/envs/pettingzoo.md); v0, the first.
"""

import functools

import gymnasium
from pettingzoo import ParallelEnv
from pettingzoo.utils.conversions import parallel_to_aec

from keepaway_mj import params
from keepaway_mj.adapters.checks import check_agents, check_decision, check_render_mode, check_seed
from keepaway_mj.adapters.decision_game import DecisionGame
from keepaway_mj.play.game import Game
from keepaway_mj.views import frames


class KeepersParallelEnv(ParallelEnv):
  """The keepers of the keepaway task as PettingZoo agents at their decision steps."""

  metadata = {"name": "keepaway_keepers_v6", "render_modes": ["rgb_array"],
              "render_fps": frames.FPS}

  def __init__(self, keepers: int = Game.keepers, takers: int = Game.takers,
               region: float = Game.region, vision: str = Game.vision, noise: bool = Game.noise,
               time_limit: float = Game.time_limit, render_mode=None,
               takers_strategy: str = Game.takers_strategy):
    check_render_mode(render_mode, self.metadata)
    self.render_mode = render_mode
    self._game = DecisionGame(Game(keepers, takers, region, vision, noise, time_limit,
                                   takers_strategy))
    self.game = self._game.game
    self.possible_agents = [f"keeper_{i}" for i in range(self._game.keepers)]
    self.observation_names = self._game.names
    self.agents = []
    self._camera = frames.FieldCamera()

  @functools.lru_cache(maxsize=None)
  def observation_space(self, agent):
    return self._game.space

  @functools.lru_cache(maxsize=None)
  def action_space(self, agent):
    return gymnasium.spaces.Discrete(self._game.keepers)

  def reset(self, seed=None, options=None):
    seed = check_seed(seed)
    if seed is not None:
      self._game.reseed(seed)
    self.agents = list(self.possible_agents)
    self._decided = set()
    forward, state, cycle, skipped = self._game.start()
    observations, infos = self._observe(forward, state, cycle)
    for info in infos.values():
      info["skipped"] = skipped
    return observations, infos

  def _observe(self, forward, state, cycle):
    """Everyone's observation and info at the decision of `forward` (the cycle's first)."""
    self._cycle, self._deciding = cycle, self._game.deciding()
    assert self._deciding[0] == forward, (self._deciding, forward)
    observations = {a: state if i == forward else self._game.state_of(i)
                    for i, a in enumerate(self.possible_agents)}
    infos = {a: {"deciding": i in self._deciding, "cycles": cycle, "end_reason": ""}
             for i, a in enumerate(self.possible_agents)}
    return observations, infos

  def _check(self, actions) -> None:
    """ValueError naming what is wrong with `actions`, before any is carried out."""
    check_agents(actions, self.agents, "each step")
    for agent in self.agents:
      check_decision(actions[agent], self._game.keepers, f"{agent}: ")

  def step(self, actions):
    if not self.agents:
      raise RuntimeError("the episode is over: call reset()")
    self._check(actions)
    start = self._cycle
    for forward in self._deciding:
      self._decided.add(forward)
      after = self._game.send(int(actions[self.possible_agents[forward]]))
      if after is None or after[2] != start:
        break       # the episode's end, or the next decision cycle
    elapsed = ((after[2] if after else self._game.cycle) - start) * params.TIMING.cycle_s
    rewards = {a: elapsed if i in self._decided else 0.0
               for i, a in enumerate(self.possible_agents)}
    if after is None:
      reason = self._game.end.reason
      observations = {a: self._game.state_of(i) for i, a in enumerate(self.possible_agents)}
      infos = {a: {"deciding": False, "cycles": self._game.cycle, "end_reason": reason}
               for a in self.agents}
      terminations = {a: reason != "time" for a in self.agents}
      truncations = {a: reason == "time" for a in self.agents}
      self.agents = []
      return observations, rewards, terminations, truncations, infos
    observations, infos = self._observe(*after)
    nothing = {a: False for a in self.agents}
    return observations, rewards, nothing, dict(nothing), infos

  def render(self):
    """The field now, as an (H, W, 3) uint8 frame, for render_mode="rgb_array"."""
    if self.render_mode is None:
      gymnasium.logger.warn('render() without a render_mode: pass render_mode="rgb_array"')
      return None
    return self._camera(self._game.env.physics)

  def close(self):
    self._camera.close()


def parallel_env(**kwargs) -> KeepersParallelEnv:
  """The keepers at their decision steps as a `ParallelEnv` (arguments as the class's)."""
  return KeepersParallelEnv(**kwargs)


def aec_env(**kwargs):
  """The same game as an `AECEnv`: each keeper in turn sends its action for the step."""
  return parallel_to_aec(KeepersParallelEnv(**kwargs))
