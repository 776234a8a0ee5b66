"""The paper's decision problem (the SMDP of decision steps) as a gymnasium environment.

The runner's episode loop does the playing: this adapter only answers its decision
requests.  `KeepawayEnv`'s docstring is the env card (docs/envs/gymnasium.md is made from it
by scripts/env_cards.py).
"""

import gymnasium

from keepaway_mj import params
from keepaway_mj.adapters.checks import check_decision, check_render_mode, check_seed
from keepaway_mj.adapters.decision_game import DecisionGame
from keepaway_mj.play.game import Game
from keepaway_mj.views import frames


class KeepawayEnv(gymnasium.Env):
  """Keepaway at the paper's decision level: `gymnasium.make("keepaway_mj/Keepaway-v6")`.

  ## Description

  K keepers keep the ball from T takers in a square region, under the soccer server's rules
  (Stone, Sutton & Singh 2001). Each `step` is one decision of the keeper with the ball (the
  paper's decision step): hold it or pass it. The framework's skills play everyone else, and
  that keeper's moves, until the next decision step of any keeper or the episode's end.
  `import keepaway_mj` registers the id; `gymnasium.make("keepaway_mj:keepaway_mj/Keepaway-v6")`
  works without the import.

  ## Action space

  `Discrete(K)`: 0 = HoldBall, k = PassBall to the k-th nearest teammate (1 ≤ k < K). Anything
  else (a float, a bool, a string, an array, a number out of range) raises `ValueError`.

  ## Observation space

  `Box(4K + 2T − 3,)` of float64: the deciding keeper's state variables from its own beliefs,
  distances in [0, 2·region] m, then angles in [0, 180]°. `env.unwrapped.observation_names`
  names them in order. For 3v2 (K1 the keeper with the ball, K2, K3 its teammates and T1, T2
  the takers by distance to K1, C the region's centre):

  | index | variable | | index | variable |
  |---|---|---|---|---|
  | 0 | dist(K1,C) | | 7 | dist(T1,C) |
  | 1 | dist(K1,K2) | | 8 | dist(T2,C) |
  | 2 | dist(K1,K3) | | 9 | min_dist(K2,T) |
  | 3 | dist(K1,T1) | | 10 | min_dist(K3,T) |
  | 4 | dist(K1,T2) | | 11 | min_ang(K2,K1,T) |
  | 5 | dist(K2,C) | | 12 | min_ang(K3,K1,T) |
  | 6 | dist(K3,C) | | | |

  The last step's observation is the last deciding keeper's view of the final state.

  ## Rewards

  The simulated seconds until the next decision (or the end), so an episode's rewards add up
  to its duration from the first decision on: the SMDP reward of the paper's learners.

  ## Episode end

  - `terminated` when the ball is taken (the referee's count of cycles with a taker within
    kicking range of the ball, and no keeper, reaches 4) or leaves the region;
  - `truncated` at `time_limit` (none by default, as in the paper).

  `info` has `forward` (int: the deciding keeper; at the end, the last one that decided),
  `cycles` (int, since the episode began) and `end_reason` (str: `""` during play, then
  `"taken"`, `"out"` or `"time"`); each key keeps its type, as vector envs need.
  `reset(seed=...)` reproduces an episode exactly. A game in which no keeper ever reaches the
  ball (a time limit of one cycle, say) makes `reset` raise `ValueError` after 100 such
  episodes in a row rather than loop forever.

  ## Arguments

  | argument | default | meaning |
  |---|---|---|
  | `keepers`, `takers` | 3, 2 | K (2–11) and T (1–11) |
  | `region` | 20 | the square's side in metres (8–200) |
  | `vision` | `"full"` | `"full"` (exact, every cycle), `"quantised"` (the framework's 360° server sees, every 150 ms) or `"limited"` (the server's 90° cone) |
  | `noise` | True | the server's movement and turn noise |
  | `time_limit` | inf | seconds; the end is a truncation |
  | `takers_strategy` | `"framework-2005"` | a name in `keepaway_mj.skills.taker.TAKERS` (`"paper-2001"`: both takers go to the ball) |
  | `render_mode` | None | `"rgb_array"`: `render()` gives the field through the overhead camera, 480×480 RGB |

  Making the env never needs OpenGL. Rendering needs the backend `import keepaway_mj` picks
  on a headless machine (EGL, else OSMesa) or the `MUJOCO_GL` you set; without one, `render()`
  raises `RuntimeError` saying what to set. `gymnasium.utils.env_checker.check_env` passes on
  3v2, 2v1 on 8 m, 4v3, 5v4 and 11v11 on 8 m, and with its render check on a headless machine
  (tested).

  ## Version history

  - v6 (keepaway-mj 0.8.0): one see clock per team, as the harness's server runs give them
    (each team's players see in the same cycles, the takers' clock 50 ms after the
    keepers'): the same spaces; with quantised or limited vision the play differs (see
    CHANGELOG.md, 0.8.0), with full vision it is unchanged.
  - v5 (keepaway-mj 0.7.0): the episode's start as the framework's players get it (the
    referee's reset wipes their beliefs; only a see on the reset's boundary shows the new
    field, a late one the old) and their silent cycles (only after a kick not carried out
    with a felt collision): the same spaces; with quantised or limited vision the play
    differs (see CHANGELOG.md, 0.7.0), with full vision it is unchanged.
  - v4 (keepaway-mj 0.6.0): the framework's players' own place between sees (dead-reckoned,
    wrong after a collision until the next see) and their word of the ball (a pass heard by
    teammates a cycle later): the same spaces; with quantised or limited vision the play
    differs (see CHANGELOG.md, 0.6.0), with full vision it is unchanged.
  - v3 (keepaway-mj 0.5.0): the server's see timing (half the keepers' sees reach them a
    cycle late, as the framework's keepers get them) and the framework's world model in its
    order, with its dead reckoning of opponents and its felt collision: the same spaces; with
    quantised or limited vision the play differs (see CHANGELOG.md, 0.5.0), with full vision
    it is unchanged.
  - v2 (keepaway-mj 0.4.0): a pass under way follows the teammate ranked k-th each cycle, as
    the framework's keepers follow a pass through (`Pass(k)` is a rank, not a player): the
    same spaces, shorter episodes for passing policies (see CHANGELOG.md, 0.4.0).
  - v1 (keepaway-mj 0.3.0): the server's movement noise (a polar draw, half the old variance),
    its collision split (EPS and widening), its see's quantised velocity report, the framework's
    averaging of a seen ball velocity and the framework's skills where a replay of the real
    server's game showed ours differed (PassBall's pass speed and full-power kicks, the second
    taker's turn, dashes toward a point, the takers' HoldBall, the interception's tolerance,
    and, with full vision, who is fastest to the ball): the same spaces, longer episodes (see
    CHANGELOG.md, 0.3.0).
  - v0: the first release (keepaway-mj 0.1.0); unchanged in 0.2.0.
  """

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
