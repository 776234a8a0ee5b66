"""The takers' strategies, registered in `TAKERS` by name.

"framework-2005" (the default), after the keepaway framework: the taker nearest the
ball goes to it and, with the ball kickable, holds it with holdBall(taker_hold_ratio) (the
ball taker_hold_distance from the body).  The second, seeing its teammate nearest the ball of all players
and within kicking range, only turns its body to the ball; otherwise (a keeper nearer the
ball included) it goes to the ball too.  A third or later taker marks a
keeper: it stands between the ball and the keeper it is nearest to.

"paper-2001", the 2001 paper's rule: every taker calls GoToBall and, on reaching the
ball, holds it (with the same holdBall as the framework's takers).

In both, a taker that has lost the ball searches for it (`play` sees to that).  A
strategy is a numba function with `framework_2005`'s signature.  To add one, register
it in `TAKERS` and give it its branch in `play`, both here; `Team(...,
takers_strategy=name)` and the command line's `--takers-strategy` then offer it.
"""

import math

from keepaway_mj.kernels import kernel
from keepaway_mj.registry import Registry
from keepaway_mj.skills import FACE_BALL, FIND_BALL, GOTOBALL, HOLD, MARK
from keepaway_mj.skills.gotoball import TAKERS_FORWARD, go_to_ball, nearest_known_distance
from keepaway_mj.skills.holdball import hold_ball
from keepaway_mj.skills.look import align_neck, neck_toward, search_ball
from keepaway_mj.skills.movement import move_to, turn_toward


TAKERS = Registry("taker strategy")
DEFAULT = "framework-2005"


@kernel
def nearest(pos, x, y, first, last, skip):
  """Object index in [first, last), other than `skip`, nearest to (x, y)."""
  best, best_d = first, math.inf
  for j in range(first, last):
    d = (pos[j, 0] - x) ** 2 + (pos[j, 1] - y) ** 2
    if j != skip and d < best_d:
      best, best_d = j, d
  return best


@kernel
def rank_to_ball(pos, me, first, last):
  """How many objects in [first, last) are nearer the ball than `me` (ties by index)."""
  my_d = (pos[me, 0] - pos[0, 0]) ** 2 + (pos[me, 1] - pos[0, 1]) ** 2
  rank = 0
  for j in range(first, last):
    d = (pos[j, 0] - pos[0, 0]) ** 2 + (pos[j, 1] - pos[0, 1]) ** 2
    if j != me and (d < my_d or (d == my_d and j < me)):
      rank += 1
  return rank


@kernel
def _hold_or_go(me, pos, vel, facing, conf, heading, keepers, chase, c, out):
  """Holds a kickable ball away from the keeper nearest it (holdBall(taker_hold_ratio)), or
  goes to the ball; returns the skill."""
  bx, by = pos[0, 0], pos[0, 1]
  if (bx - pos[me, 0]) ** 2 + (by - pos[me, 1]) ** 2 <= c.kickable_radius ** 2:
    opp = nearest(pos, bx, by, 1, keepers + 1, -1)
    hold_ball(me, pos, vel, heading, opp, facing[opp], c.taker_hold_distance, c.taker_hold_ratio,
              -c.pitch_half_length, c, out)
    return HOLD
  _go(me, pos, vel, conf, heading, keepers, chase, c, out)
  return GOTOBALL


@kernel
def _go(me, pos, vel, conf, heading, keepers, chase, c, out):
  """GoToBall for taker object `me`, whose opponents are the keepers (objects 1..keepers)."""
  opp_distance = nearest_known_distance(pos, conf, pos[me, 0], pos[me, 1], 1, keepers + 1, c)
  go_to_ball(me, pos, vel, heading, TAKERS_FORWARD, opp_distance, chase, c, out)


@TAKERS.add("paper-2001", label="every taker goes to the ball (2001 paper)")
@kernel
def paper_2001(me, pos, vel, facing, conf, heading, neck, keepers, speed, chase, c, out):
  """Fills `out` with taker object `me`'s command from its beliefs; returns its skill."""
  mx, my = pos[me, 0], pos[me, 1]
  skill = _hold_or_go(me, pos, vel, facing, conf, heading, keepers, chase, c, out)
  neck_toward(heading, neck, speed, math.atan2(pos[0, 1] - my, pos[0, 0] - mx), c, out)
  return skill


@TAKERS.add("framework-2005", label="nearest holds, second faces the ball, others mark (2005)")
@kernel
def framework_2005(me, pos, vel, facing, conf, heading, neck, keepers, speed, chase, c, out):
  """Fills `out` with taker object `me`'s command from its beliefs; returns its skill."""
  mx, my, mvx, mvy = pos[me, 0], pos[me, 1], vel[me, 0], vel[me, 1]
  bx, by = pos[0, 0], pos[0, 1]
  takers_from = keepers + 1
  rank = rank_to_ball(pos, me, takers_from, pos.shape[0])
  ball_angle = math.atan2(by - my, bx - mx)
  if rank == 0:
    skill = _hold_or_go(me, pos, vel, facing, conf, heading, keepers, chase, c, out)
  elif rank == 1:
    # The framework's test: the player nearest the ball, of either side (me included), is
    # another taker, within kicking range; with a keeper nearer it goes for the ball too.
    first = nearest(pos, bx, by, 1, pos.shape[0], -1)
    if first >= takers_from and first != me and (
        (pos[first, 0] - bx) ** 2 + (pos[first, 1] - by) ** 2 < c.kickable_radius ** 2):
      # turnBodyToObject(ball): the ball's next position, seen from the player's own next.
      face = math.atan2(by + vel[0, 1] - my - mvy, bx + vel[0, 0] - mx - mvx)
      turn_toward(heading, face, speed, c, out)
      skill = FACE_BALL
    else:
      _go(me, pos, vel, conf, heading, keepers, chase, c, out)
      skill = GOTOBALL
  else:
    holder = nearest(pos, bx, by, 1, takers_from, -1)
    mark = nearest(pos, mx, my, 1, takers_from, holder)
    x = pos[mark, 0] + c.mark_fraction * (bx - pos[mark, 0])
    y = pos[mark, 1] + c.mark_fraction * (by - pos[mark, 1])
    move_to(mx, my, mvx, mvy, heading, x, y, False, c, out)
    skill = MARK
  neck_toward(heading, neck, speed, ball_angle, c, out)
  return skill


def number(name: str) -> int:
  """The number `play` knows strategy `name` by: its place in `TAKERS`."""
  TAKERS.entry(name)      # a ValueError naming the known strategies
  return list(TAKERS).index(name)


@kernel
def play(strategy, me, pos, vel, facing, conf, heading, neck, keepers, chase, c, out):
  """Taker `me`'s command by strategy number `strategy`, which plays only while the
  taker believes it knows where the ball is; else it searches for the ball.  `conf` holds
  the taker's confidence in every object, `chase` its interception memory
  (`interception.intercept_ball`).

  A branch per strategy, not a function argument: numba would spend about 4 µs a
  call resolving one, and caches no closure over one across processes.
  """
  mvx, mvy = vel[me, 0], vel[me, 1]
  speed = math.sqrt(mvx * mvx + mvy * mvy)
  if conf[0] < c.lost_confidence:
    search_ball(heading, speed, c, out)
    align_neck(neck, c, out)
    return FIND_BALL
  if strategy == 0:
    return paper_2001(me, pos, vel, facing, conf, heading, neck, keepers, speed, chase, c, out)
  return framework_2005(me, pos, vel, facing, conf, heading, neck, keepers, speed, chase, c, out)
