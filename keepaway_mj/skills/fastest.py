"""Who of the team gets to the ball first, and from where a pass will come, as the framework's
keepers judge it under fullstate.

`KeepawayPlayer::keeper` intercepts if `getFastestInSetTo(TEAMMATES, BALL)` names the agent
itself, else gets open for a pass from `predictPosAfterNrCycles(BALL,
predictNrCyclesToObject(fastest, BALL))` (`keeperSupport`).  Both rest on
`predictNrCyclesToPoint` (WorldModelPredict.cc), which simulates the agent's own
`predictCommandToMoveToPos` commands to the end, but for anyone else simulates only the
first turns and then counts straight full dashes (`predictNrCyclesForDistance`), from the
body angle and velocity its world model holds "as last seen".  Under fullstate the
framework never sets those (`processSeeGlobalInfo` sets a player's position, velocity and
body, not their "last see" copies), so every other player is judged standing still
(VecPosition's (0, 0)) and facing global 0°: the uninitialised angle, read as 0 (a replay of
a fullstate server game agrees best with 0: its GetOpen commands agree 99.6%).  The
fastest teammate is the one `createInterceptFeatures` logs: for the ball's position after
k = 0, 1, ... cycles, the first teammate that can be there within k cycles, or, if an
opponent can be there first, the teammate fastest to that point.
"""

import math

from keepaway_mj.kernels import kernel
from keepaway_mj.server import TURN, wrap_angle
from keepaway_mj.skills.motion import advance_along, ball_after
from keepaway_mj.skills.movement import move_choice

# predictNrCyclesForDistance: at most this many cycles of speeding up are simulated (the
# rest at the reached speed); predictNrCyclesToPoint: a turn with a backward dash is
# simulated while the body is this far off the point.
SPEED_UP_CYCLES, BACK_DASH_ANGLE = 40, math.radians(20.0)
# The framework's EPSILON (Geometry.h): "no change" for speeds and positions.
EPSILON = 0.0001
# Cycles the framework's cycle counts give when nobody gets there (createInterceptFeatures,
# getFastestInSetTo) or the player is more than FAR_AWAY m from the ball.
NOBODY, FAR_AWAY, TOO_FAR = 100, 40.0, 101
# The agent's own simulation has no bound in the framework; this one only guards the loop.
OWN_LIMIT = 200


@kernel
def cycles_for_distance(distance, speed, c):
  """predictNrCyclesForDistance: full dashes along the body from `speed` until it no longer
  changes (and is at least 0.3 m/cycle), then that speed, until `distance` is within the
  kickable radius."""
  previous, n = -1.0, 0
  while distance > c.kickable_radius and (abs(speed - previous) > EPSILON or speed < 0.3) and (
      n < SPEED_UP_CYCLES):
    previous = speed
    speed = min(speed + c.dash_accel_full, c.player_speed_max)
    distance = max(0.0, distance - speed)
    speed *= c.player_decay
    n += 1
  speed /= c.player_decay
  if distance > c.kickable_radius:
    n += int(math.ceil((distance - c.kickable_radius) / speed))
  return max(0, n)


@kernel
def cycles_to_point(x, y, vx, vy, heading, tx, ty, own, c):
  """predictNrCyclesToPoint: cycles a player at (x, y) moving (vx, vy), its body at `heading`,
  needs to bring (tx, ty) within the kickable radius.  `own`: the agent itself, whose
  commands are simulated to the end; anyone else's only through its first turns."""
  if math.sqrt((tx - x) ** 2 + (ty - y) ** 2) < c.kickable_radius:
    return 0
  aim = math.atan2(ty - y, tx - x)
  ux, uy = math.cos(heading), math.sin(heading)
  n = 0
  kind, value = move_choice(x, y, vx, vy, ux, uy, tx, ty, 1, c)
  off = abs(wrap_angle(math.atan2(uy, ux) - aim))
  while kind == TURN or (off > BACK_DASH_ANGLE and value < 0.0):
    n += 1
    x, y, vx, vy, ux, uy = advance_along(x, y, vx, vy, ux, uy, kind, value, c)
    if math.sqrt((tx - x) ** 2 + (ty - y) ** 2) < c.kickable_radius:
      return n
    kind, value = move_choice(x, y, vx, vy, ux, uy, tx, ty, 1, c)
    off = abs(wrap_angle(math.atan2(uy, ux) - aim))
  if not own:
    along = vx * ux + vy * uy
    return n + cycles_for_distance(math.sqrt((tx - x) ** 2 + (ty - y) ** 2), along, c)
  while math.sqrt((tx - x) ** 2 + (ty - y) ** 2) > c.kickable_radius and n < OWN_LIMIT:
    kind, value = move_choice(x, y, vx, vy, ux, uy, tx, ty, 1, c)
    x, y, vx, vy, ux, uy = advance_along(x, y, vx, vy, ux, uy, kind, value, c)
    n += 1
  return n


@kernel
def judged_cycles(j, me, pos, vel, heading, tx, ty, c):
  """`cycles_to_point` for object j as agent object `me` judges it under fullstate: its own
  true state, anyone else standing at its position, still, facing 0°."""
  if j == me:
    return cycles_to_point(pos[j, 0], pos[j, 1], vel[j, 0], vel[j, 1], heading, tx, ty, True, c)
  return cycles_to_point(pos[j, 0], pos[j, 1], 0.0, 0.0, 0.0, tx, ty, False, c)


@kernel
def fastest_to_point(me, pos, vel, heading, conf, first, last, tx, ty, c):
  """getFastestInSetTo(set, point): (object of [first, last), cycles) fastest to (tx, ty)."""
  best, who = NOBODY, -1
  for j in range(first, last):
    if conf[j] < c.known_confidence:
      continue
    if math.sqrt((pos[j, 0] - tx) ** 2 + (pos[j, 1] - ty) ** 2) / c.player_speed_max < best:
      n = judged_cycles(j, me, pos, vel, heading, tx, ty, c)
      if n < best:
        best, who = n, j
  return who, best


@kernel
def fastest_teammate(me, pos, vel, heading, conf, keepers, c):
  """(object, cycles): FEATURE_FASTEST_TEAMMATE_TO_BALL for keeper object `me` (teammates are
  objects 1..keepers, opponents the rest); `heading` is its own body direction."""
  who = -1
  for k in range(c.intercept_horizon + 1):
    bx, by = ball_after(pos[0, 0], pos[0, 1], vel[0, 0], vel[0, 1], k, c)
    team, opp = NOBODY, NOBODY
    for j in range(1, pos.shape[0]):
      if conf[j] < c.known_confidence:
        continue
      if math.sqrt((pos[j, 0] - bx) ** 2 + (pos[j, 1] - by) ** 2) / c.player_speed_max < k + 1:
        n = judged_cycles(j, me, pos, vel, heading, bx, by, c)
        if j > keepers:
          opp = min(opp, n)
        elif n < team:
          team, who = n, j
    if team <= k:
      return who, k
    if opp <= k:
      return fastest_to_point(me, pos, vel, heading, conf, 1, keepers + 1, bx, by, c)
  return who, NOBODY


@kernel
def pass_origin(who, me, pos, vel, heading, c):
  """(x, y): keeperSupport's posPassFrom, the ball's position after
  predictNrCyclesToObject(who, BALL) cycles, for teammate object `who` (not `me`)."""
  ball_x, ball_y, ball_vx, ball_vy = pos[0, 0], pos[0, 1], vel[0, 0], vel[0, 1]
  x, y = pos[who, 0], pos[who, 1]
  if math.sqrt((x - ball_x) ** 2 + (y - ball_y) ** 2) > FAR_AWAY:
    n = TOO_FAR
  elif math.sqrt(ball_vx * ball_vx + ball_vy * ball_vy) < 0.01:
    n = judged_cycles(who, me, pos, vel, heading, ball_x, ball_y, c)
  else:
    k, n = 0, NOBODY
    prev_x, prev_y, bx, by = -1000.0, -1000.0, 0.0, 0.0    # UnknownDoubleValue, then (0, 0)
    while k <= n and k < c.intercept_horizon and (
        math.sqrt((bx - prev_x) ** 2 + (by - prev_y) ** 2) > EPSILON):
      k += 1
      prev_x, prev_y = bx, by
      bx, by = ball_after(ball_x, ball_y, ball_vx, ball_vy, k, c)
      if math.sqrt((x - bx) ** 2 + (y - by) ** 2) / c.player_speed_max < k + 1:
        n = judged_cycles(who, me, pos, vel, heading, bx, by, c)
  return ball_after(ball_x, ball_y, ball_vx, ball_vy, n, c)
