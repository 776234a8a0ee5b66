"""The paper's decision problem (the SMDP of decision steps) as a gymnasium environment.

Each `step` carries out one decision of the forward with the ball; the other players,
and the other forwards' moves, are played by the skills until the next decision step of
any forward or the episode's end.  The runner's episode loop does the playing: this
adapter only answers its decision requests.

Observation: the deciding forward's 4K + 2T − 3 state variables (distances in metres,
then angles in degrees), clipped to [0, 2·region] for distances and [0, 180] for angles;
`observation_names` names them in order ("dist(K1,C)", "dist(K1,K2)", ...).  At the
episode's end it is the last deciding forward's, from its view of the final state.
Action: Discrete(K): 0 = HoldBall, k = PassBall to the k-th nearest teammate.
Reward: the simulated seconds until the next decision or the end, so an episode's
rewards add up to its duration after the first decision.
Ending: terminated when the ball is taken or out, truncated at the time limit.
Info: `forward` (int: the deciding forward, at the end the last one that decided),
`cycles` (int, since the episode began) and `end_reason` (str: "" during play, then
"taken", "out" or "time").  Each key keeps its type, as vector envs need.
The takers play `takers_strategy` (a name in `keepaway_mj.skills.taker.TAKERS`).
Rendering: render_mode="rgb_array" gives the field through the overhead camera
(needs MUJOCO_GL=egl or osmesa; see `keepaway_mj.views.frames`).
"""

import gymnasium

from keepaway_mj import params
from keepaway_mj.adapters.checks import check_decision, check_render_mode, check_seed
from keepaway_mj.adapters.decision_game import DecisionGame
from keepaway_mj.play.game import Game
from keepaway_mj.views import frames


class KeepawayEnv(gymnasium.Env):
  """Keepaway at the paper's decision level."""

  metadata = {"render_modes": ["rgb_array"], "render_fps": frames.FPS}

  def __init__(self, keepers: int = Game.keepers, takers: int = Game.takers,
               region: float = Game.region, vision: str = Game.vision, noise: bool = Game.noise,
               time_limit: float = Game.time_limit, render_mode: str | None = None,
               takers_strategy: str = Game.takers_strategy) -> None:
    check_render_mode(render_mode, self.metadata, " (for a recording of many episodes "
                      "see `python train.py replay`)")
    self.render_mode = render_mode
    self._play = DecisionGame(Game(keepers, takers, region, vision, noise, time_limit,
                                   takers_strategy))
    self.game, self.team, self.keepers = self._play.game, self._play.team, self._play.keepers
    self.observation_names = self._play.names
    self.observation_space = self._play.space
    self.action_space = gymnasium.spaces.Discrete(self.keepers)
    self._camera = frames.FieldCamera()

  @property
  def runner(self):
    """The runner playing the episodes (its `env` is the dm_control task)."""
    return self._play.runner

  def reset(self, *, seed=None, options=None):
    seed = check_seed(seed)
    if seed is not None:
      self._play.reseed(seed)
    super().reset(seed=seed)
    forward, state, cycle, _ = self._play.start()
    self._forward, self._cycle = forward, cycle
    return state, {"forward": forward, "cycles": cycle, "end_reason": ""}

  def step(self, action):
    if not self._play.playing:
      raise RuntimeError("call reset() before step()")
    action = check_decision(action, self.keepers)
    after = self._play.send(action)
    if after is None:
      reason, cycle = self._play.end.reason, self._play.cycle
      reward = (cycle - self._cycle) * params.TIMING.cycle_s
      info = {"forward": self._forward, "cycles": cycle, "end_reason": reason}
      # The last deciding forward's view of the final state.
      return self._play.state_of(self._forward), reward, reason != "time", reason == "time", info
    forward, state, cycle = after
    reward = (cycle - self._cycle) * params.TIMING.cycle_s
    self._forward, self._cycle = forward, cycle
    return state, reward, False, False, {"forward": forward, "cycles": cycle, "end_reason": ""}

  def render(self):
    """The field now, as an (H, W, 3) uint8 frame, for render_mode="rgb_array"."""
    if self.render_mode is None:
      gymnasium.logger.warn("render() without a render_mode: make the env with "
                            "render_mode=\"rgb_array\"")
      return None
    return self._camera(self._play.env.physics)

  def close(self):
    self._camera.close()
