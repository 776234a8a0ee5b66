"""The field model: the MJCF of K keepers vs T takers on a square region, written from `params`.

`build` writes the whole model; `assets/field.xml` is its 3v2, 20 m output, written by
`python -m keepaway_mj.field` (tests/test_field.py checks the committed file is what
this writes).  The XML holds no number of its own: every physics number comes from
`params`.

Motion is exact server motion in one MuJoCo step a cycle: slide joints with damping
b = m·(1 − decay)/Δt under the `Euler` integrator with `eulerdamp` disabled, Δt = one
cycle.  The task writes each object's velocity for the cycle into qvel (divided by
the decay the step applies), so the step moves it by exactly the server's amount.
Contacts are disabled: the task applies the server's collision rule itself, and the
geoms are for display and `mujoco.viewer`.
"""

import numbers
import pathlib

from keepaway_mj import params

FIELD_XML = pathlib.Path(__file__).resolve().parent / "assets" / "field.xml"
MIN_REGION = 2 * params.COACH.ball_inset   # the ball must start inside the region
MAX_REGION = 200.0
MAX_KEEPERS = 11                          # a soccer side: beyond it the start geometry crowds
MAX_TAKERS = 11
PLAYER_HEIGHT = 1.2                       # m, for display only
HEAD_HEIGHT = 1.3
HEAD_MASS = 0.5                           # kg; the rest of the player's mass is the body


def _is_count(x) -> bool:
  return not isinstance(x, bool) and hasattr(x, "__index__")


def check_size(keepers, takers, region) -> None:
  """Raises ValueError naming the first out-of-range size."""
  if not _is_count(keepers) or not 2 <= keepers <= MAX_KEEPERS:
    raise ValueError(f"keepers must be an integer in [2, {MAX_KEEPERS}], got {keepers!r}")
  if not _is_count(takers) or not 1 <= takers <= MAX_TAKERS:
    raise ValueError(f"takers must be an integer in [1, {MAX_TAKERS}], got {takers!r}")
  # A number, not text that float() would read ("20", b"20"): keepers="3" is refused too.
  if (isinstance(region, bool) or not isinstance(region, numbers.Real)
      or not MIN_REGION <= region <= MAX_REGION):
    raise ValueError(f"region must be a side length in metres in [{MIN_REGION:g}, "
                     f"{MAX_REGION:g}], got {region!r}")


def display_positions(keepers: int, takers: int, region: float):
  """Where the model shows the players at qpos0: keepers in three corners, takers in the fourth."""
  half = region / 2 - 1.5
  corners = [(-half, -half), (half, -half), (half, half), (-half, half)]
  spots = {f"keeper_{i}": corners[i] if i < 3 else (0.0, 1.5 * (i - 3)) for i in range(keepers)}
  for j in range(takers):
    spots[f"taker_{j}"] = (corners[3][0] + 0.8 * j, corners[3][1])
  return spots


def _f(*values: float) -> str:
  return " ".join(f"{float(v):.10g}" for v in values)


def _player(name: str, team: str, x: float, y: float) -> str:
  r = params.PLAYER.radius
  # ref = body position makes qpos the world coordinate.
  return f"""
    <body name="{name}" pos="{_f(x, y, 0)}" childclass="player">
      <joint name="{name}_x" axis="1 0 0" ref="{_f(x)}"/>
      <joint name="{name}_y" axis="0 1 0" ref="{_f(y)}"/>
      <joint name="{name}_heading" class="angle"/>
      <inertial pos="0 0 0" mass="{_f(params.PLAYER.mass - HEAD_MASS)}" diaginertia="1 1 1"/>
      <geom name="{name}_body" type="cylinder" size="{_f(r, PLAYER_HEIGHT / 2)}" pos="{_f(0, 0, PLAYER_HEIGHT / 2)}" material="{team}"/>
      <geom name="{name}_nose" type="box" size="0.12 0.05 0.05" pos="{_f(r, 0, PLAYER_HEIGHT - 0.2)}" material="nose"/>
      <body name="{name}_head" pos="{_f(0, 0, HEAD_HEIGHT)}">
        <joint name="{name}_neck" class="angle"/>
        <inertial pos="0 0 0" mass="{_f(HEAD_MASS)}" diaginertia="0.01 0.01 0.01"/>
        <geom name="{name}_eyes" type="box" size="0.1 0.18 0.04" pos="0.12 0 0" material="eyes"/>
      </body>
    </body>"""


def build(keepers: int = 3, takers: int = 2, region: float = params.COACH.region) -> str:
  """Returns the MJCF text of a K vs T field with a square region of side `region` metres.

  Bodies are named `ball`, `keeper_0`..`keeper_{K-1}`, `taker_0`..`taker_{T-1}` (each
  with a child `<name>_head`), in that order, so qpos is [ball x, y, then x, y, heading,
  neck per player].
  """
  check_size(keepers, takers, region)
  region = float(region)
  half, ball, player = region / 2, params.BALL, params.PLAYER
  spots = display_positions(keepers, takers, region)
  bodies = "".join(_player(f"keeper_{i}", "keeper", *spots[f"keeper_{i}"]) for i in range(keepers))
  bodies += "".join(_player(f"taker_{j}", "taker", *spots[f"taker_{j}"]) for j in range(takers))
  w = 0.05
  lines = {"north": (0, half, half + w, w), "south": (0, -half, half + w, w),
           "east": (half, 0, w, half + w), "west": (-half, 0, w, half + w)}
  line_geoms = "".join(
      f'\n    <geom name="line_{side}" class="line" pos="{_f(x, y, 0.002)}" size="{_f(sx, sy, 0.002)}"/>'
      for side, (x, y, sx, sy) in lines.items())
  return f"""<!--
  The {keepers} vs. {takers} keepaway field: a {region:g} m x {region:g} m region, {keepers} keepers,
  {takers} takers and a ball.  Written by keepaway_mj/field.py from keepaway_mj/params.py;
  do not edit by hand (python -m keepaway_mj.field rewrites assets/field.xml).

  Players have slide x, slide y, hinge z (heading) and a head with hinge z (neck,
  relative to the body); the ball has slide x and slide y.  Every mass sits on its
  body's vertical axis, so turning and sliding never push each other.  One Euler step of one
  cycle with eulerdamp disabled, and slide damping m(1 - decay)/dt, give the server's
  motion exactly.  Contacts are off: the task splits overlapping objects apart as the
  server does.  Each slide joint's ref equals its body's x or y, so qpos is the world
  position and the model opens with the players at their corners.
-->
<mujoco model="keepaway_{keepers}v{takers}">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{_f(params.TIMING.cycle_s)}" integrator="Euler" gravity="0 0 0">
    <flag contact="disable" eulerdamp="disable"/>
  </option>

  <visual>
    <global offwidth="1280" offheight="720" elevation="-60" azimuth="90"/>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.6 0.6 0.6"/>
  </visual>

  <asset>
    <texture name="grass" type="2d" builtin="checker" rgb1="0.20 0.45 0.20"
             rgb2="0.18 0.40 0.18" width="512" height="512"/>
    <material name="grass" texture="grass" texrepeat="10 10"/>
    <material name="line" rgba="1 1 1 1"/>
    <material name="keeper" rgba="0.15 0.35 0.85 1"/>
    <material name="taker" rgba="0.85 0.15 0.15 1"/>
    <material name="ball" rgba="0.95 0.95 0.95 1"/>
    <material name="nose" rgba="1 0.85 0.1 1"/>
    <material name="eyes" rgba="0.1 0.1 0.1 1"/>
  </asset>

  <default>
    <geom contype="0" conaffinity="0"/>
    <default class="line">
      <geom type="box" material="line" density="0"/>
    </default>
    <default class="player">
      <joint type="slide" damping="{_f(params.damping(player))}"/>
      <default class="angle">
        <joint type="hinge" axis="0 0 1" damping="0"/>
      </default>
    </default>
  </default>

  <worldbody>
    <light name="sun" pos="0 0 30" dir="0 0 -1" directional="true"/>
    <camera name="overhead" pos="{_f(0, 0, 1.6 * region)}" xyaxes="1 0 0 0 1 0"/>
    <camera name="stand" pos="{_f(0, -1.2 * region, 0.9 * region)}" xyaxes="1 0 0 0 0.6 0.8"/>
    <geom name="floor" type="plane" size="{_f(half + 5, half + 5, 0.1)}" material="grass"/>{line_geoms}

    <body name="ball" pos="{_f(0, 0, ball.radius)}">
      <joint name="ball_x" type="slide" axis="1 0 0" damping="{_f(params.damping(ball))}"/>
      <joint name="ball_y" type="slide" axis="0 1 0" damping="{_f(params.damping(ball))}"/>
      <geom name="ball" type="sphere" size="{_f(ball.radius)}" mass="{_f(ball.mass)}" material="ball"/>
    </body>
{bodies}
  </worldbody>
</mujoco>
"""


if __name__ == "__main__":
  FIELD_XML.write_text(build())
  print(f"wrote {FIELD_XML}")
