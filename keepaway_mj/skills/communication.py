"""Say and hear: the ball, as the framework's players tell it to their teammates.

Each cycle a player that sends a command also says (`KeepawayPlayer::makeSayMessage`) where
the ball is, if it knows it well (seen this cycle within 20 m, or within visible_distance, or
about to kick it out of its reach): its position and velocity now (cycle count 1), or, after
its own kick sends the ball beyond kickable + 0.2 m, where it will be next cycle (count 0);
a ball it keeps in reach is said to be still.  The say library writes each number as one of
73 characters over a fixed range, truncated (x over ±53 m: 1.45 m a step; y over ±34 m:
0.93 m; a velocity over ±2.7 m/cycle: 0.074), in the player's own frame (the takers' turned
round).  The server lets each player hear one teammate a cycle (hear_max 1); in the
framework's logs each keeper heard each of the other two about half the time, so ours take
them in turn.  A teammate's word is heard the next cycle, after the sees
(`WMBallInfo::process`): carried on its cycle count, and believed only if the ball is over
3 m off and either unseen for more than 3 cycles or its velocity, not seen since, is more than
0.3 m/cycle from the one heard.  Its other parts (its own position, the nearest opponent) are
not modelled: the framework believes them only of players unseen for 2 cycles or more, which
360° vision never leaves.
"""

import math

from keepaway_mj.kernels import kernel
from keepaway_mj.server import DASH, KICK

STEPS = 73                     # the say library's characters (SayMsgDataTypes.h)
X_RANGE, Y_RANGE, V_RANGE = 53.0, 34.0, 2.7
GOOD_DISTANCE = 20.0           # a ball seen this cycle within this is told
HEARD_FAR = 3.0                # a heard ball is believed only beyond this
UNSEEN_CYCLES = 3
VELOCITY_GAP = 0.3
SAID = 6                       # a message: [0] said, [1:3] position, [3:5] velocity, [5] cycles


@kernel
def coded(value, half):
  """`value` as the say library writes and reads it over ±`half`: truncated to its step,
  clamped to the 73 characters."""
  index = int((value + half) / (2.0 * half) * STEPS)     # C's cast: toward zero
  index = min(max(index, 0), STEPS - 1)
  return index / STEPS * 2.0 * half - half


@kernel
def say(me, pos, vel, confidence, row, kicked, sent, flip, c, out):
  """Fills `out` (`SAID`) with what object `me` says of the ball after last cycle, from its
  beliefs then (`pos`, `vel`, `confidence`), its command `row` and its own kick as it
  predicted it (`kicked`, `worldmodel.own_kick`); `sent` False (a silent cycle) says nothing;
  `flip` −1 for the takers' frame."""
  out[:] = 0.0
  if not sent:
    return
  bx, by, bvx, bvy = pos[0, 0], pos[0, 1], vel[0, 0], vel[0, 1]
  mx, my, mvx, mvy = pos[me, 0], pos[me, 1], vel[me, 0], vel[me, 1]
  d = math.sqrt((bx - mx) ** 2 + (by - my) ** 2)
  seen_now = confidence[0] >= 1.0
  # Where the ball and the player would be after the command (`predictBallInfoAfterCommand`,
  # `predictAgentPosAfterCommand`).
  kick = row[0] == KICK and d <= c.kickable_radius
  nvx, nvy = bvx, bvy
  if kick:
    nvx, nvy = bvx + kicked[0], bvy + kicked[1]
    speed = math.sqrt(nvx * nvx + nvy * nvy)
    if speed > c.ball_speed_max:
      nvx, nvy = nvx * c.ball_speed_max / speed, nvy * c.ball_speed_max / speed
  nbx, nby = bx + nvx, by + nvy
  ax, ay = mvx, mvy
  if row[0] == DASH:
    ax, ay = mvx + kicked[5], mvy + kicked[6]
  npx, npy = mx + ax, my + ay
  leaving = (nbx - npx) ** 2 + (nby - npy) ** 2 > c.kickable_radius ** 2
  good = (seen_now and d < GOOD_DISTANCE) or (d <= c.kickable_radius and leaving)
  if not good:
    return
  cycles = 1.0
  if d <= c.kickable_radius:
    passed = kick and (nbx - mx - mvx) ** 2 + (nby - my - mvy) ** 2 > (
        c.kickable_radius + 0.2) ** 2
    if passed:
      bx, by, bvx, bvy, cycles = nbx, nby, nvx * c.ball_decay, nvy * c.ball_decay, 0.0
    else:
      bvx, bvy = 0.0, 0.0
  out[0] = 1.0
  out[1] = flip * coded(flip * bx, X_RANGE)
  out[2] = flip * coded(flip * by, Y_RANGE)
  out[3] = flip * coded(flip * bvx, V_RANGE)
  out[4] = flip * coded(flip * bvy, V_RANGE)
  out[5] = cycles


@kernel
def hear(message, me, ball_age, c, pos, vel):
  """Object `me`'s ball belief (`pos`, `vel`, after this cycle's sees) given a teammate's
  `message` of last cycle (`say`), as `WMBallInfo::process` takes it; `ball_age` is the
  cycles since the ball was last seen.  Returns whether it was believed."""
  if message[0] == 0.0:
    return False
  x, y, vx, vy = message[1], message[2], message[3], message[4]
  for _ in range(int(message[5])):
    x, y = x + vx, y + vy
    vx, vy = vx * c.ball_decay, vy * c.ball_decay
  far = (pos[0, 0] - pos[me, 0]) ** 2 + (pos[0, 1] - pos[me, 1]) ** 2 > HEARD_FAR ** 2
  other = (vx - vel[0, 0]) ** 2 + (vy - vel[0, 1]) ** 2 > VELOCITY_GAP ** 2
  if not (math.isinf(ball_age) or (far and (ball_age > UNSEEN_CYCLES or (
      ball_age > message[5] and other)))):
    return False
  pos[0, 0], pos[0, 1], vel[0, 0], vel[0, 1] = x, y, vx, vy
  return True
