"""The field model: `assets/field.xml` rebuilt for K keepers vs T takers on any region.

The shipped file is the 3v2, 20 m template.  `build` clones its `keeper_0` and
`taker_0` bodies, moves the boundary lines, and writes every physics number from
`params`, so the XML never holds a constant of its own.
"""

import copy
import pathlib
import xml.etree.ElementTree as ET

from keepaway_mj import params

FIELD_XML = pathlib.Path(__file__).resolve().parent / "assets" / "field.xml"
MIN_REGION = 2 * params.COACH.ball_inset   # the ball must start inside the region
MAX_REGION = 200.0


def check_size(keepers: int, takers: int, region: float) -> None:
  """Raises ValueError naming the first out-of-range size."""
  if isinstance(keepers, bool) or not isinstance(keepers, int) or keepers < 2:
    raise ValueError(f"keepers must be an integer >= 2, got {keepers!r}")
  if isinstance(takers, bool) or not isinstance(takers, int) or takers < 1:
    raise ValueError(f"takers must be an integer >= 1, got {takers!r}")
  if (isinstance(region, bool) or not isinstance(region, (int, float))
      or not MIN_REGION <= region <= MAX_REGION):
    raise ValueError(
        f"region must be a side length in metres in [{MIN_REGION:g}, {MAX_REGION:g}], "
        f"got {region!r}")


def display_positions(keepers: int, takers: int, region: float):
  """Where the model shows the players at qpos0: keepers in three corners, takers in the fourth."""
  half = region / 2 - 1.5
  corners = [(-half, -half), (half, -half), (half, half), (-half, half)]
  spots = {f"keeper_{i}": corners[i] if i < 3 else (0.0, 1.5 * (i - 3)) for i in range(keepers)}
  for j in range(takers):
    spots[f"taker_{j}"] = (corners[3][0] + 0.8 * j, corners[3][1])
  return spots


def _rename(body: ET.Element, old: str, new: str) -> None:
  for element in body.iter():
    name = element.get("name")
    if name is not None and name.startswith(old):
      element.set("name", new + name[len(old):])


def _place(body: ET.Element, name: str, x: float, y: float) -> None:
  body.set("pos", f"{x:g} {y:g} 0")
  # ref = body position makes qpos the world coordinate.
  body.find(f"joint[@name='{name}_x']").set("ref", f"{x:g}")
  body.find(f"joint[@name='{name}_y']").set("ref", f"{y:g}")


def _fmt(*values: float) -> str:
  return " ".join(repr(float(v)) for v in values)


def _write_physics(root: ET.Element, region: float) -> None:
  """Writes the params-derived numbers into the template."""
  ball, player = params.BALL, params.PLAYER
  root.find("option").set("timestep", repr(params.TIMING.timestep_s))
  player_default = root.find("default/default[@class='player']")
  player_default.find("joint").set("damping", repr(params.damping(player)))
  collision = player_default.find("geom")
  collision.set("size", repr(player.radius))
  collision.set("mass", repr(player.mass))
  # The capsule's axis starts at the ball's height so contacts act in the plane.
  collision.set("fromto", _fmt(0, 0, ball.radius, 0, 0, 1.5))
  world = root.find("worldbody")
  ball_body = world.find("body[@name='ball']")
  ball_body.set("pos", _fmt(0, 0, ball.radius))
  for joint in ball_body.findall("joint"):
    joint.set("damping", repr(params.damping(ball)))
  ball_geom = ball_body.find("geom")
  ball_geom.set("size", repr(ball.radius))
  ball_geom.set("mass", repr(ball.mass))
  half = region / 2
  width = 0.05
  lines = {"north": (0, half, half + width, width), "south": (0, -half, half + width, width),
           "east": (half, 0, width, half + width), "west": (-half, 0, width, half + width)}
  for side, (x, y, sx, sy) in lines.items():
    line = world.find(f"geom[@name='line_{side}']")
    line.set("pos", _fmt(x, y, 0.002))
    line.set("size", _fmt(sx, sy, 0.002))
  world.find("geom[@name='floor']").set("size", _fmt(half + 5, half + 5, 0.1))
  world.find("camera[@name='overhead']").set("pos", _fmt(0, 0, 1.6 * region))
  world.find("camera[@name='stand']").set("pos", _fmt(0, -1.2 * region, 0.9 * region))


def build(keepers: int = 3, takers: int = 2, region: float = params.COACH.region) -> str:
  """Returns the MJCF text of a K vs T field with a square region of side `region` metres.

  Bodies are named `ball`, `keeper_0`..`keeper_{K-1}`, `taker_0`..`taker_{T-1}`, and
  appear in that order, so qpos is [ball x, y, then x, y, heading per player].
  """
  check_size(keepers, takers, region)
  root = ET.parse(FIELD_XML).getroot()
  world = root.find("worldbody")
  templates = {team: world.find(f"body[@name='{team}_0']") for team in ("keeper", "taker")}
  for body in world.findall("body"):
    if body.get("name") != "ball":
      world.remove(body)
  spots = display_positions(keepers, takers, region)
  for team, count in (("keeper", keepers), ("taker", takers)):
    for i in range(count):
      body = copy.deepcopy(templates[team])
      _rename(body, f"{team}_0", f"{team}_{i}")
      _place(body, f"{team}_{i}", *spots[f"{team}_{i}"])
      world.append(body)
  root.set("model", f"keepaway_{keepers}v{takers}")
  _write_physics(root, float(region))
  return ET.tostring(root, encoding="unicode")
