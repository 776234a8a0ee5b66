"""Say and hear: the ball as the framework's players tell it (`KeepawayPlayer::makeSayMessage`,
the say library's coding, `WMBallInfo::process`), against numbers worked from its source."""

import numpy as np
import pytest

from keepaway_mj import constants
from keepaway_mj.server import DASH, KICK, NONE
from keepaway_mj.skills import communication, worldmodel

C = constants.make(20.0)[0]
OBJECTS = 6


def test_numbers_go_out_as_one_of_73_characters_truncated():
  # SayMsgDataTypes.h: x over ±53 m, y over ±34 m, a velocity over ±2.7 m/cycle.
  step_x, step_y, step_v = 106 / 73, 68 / 73, 5.4 / 73
  assert communication.coded(0.0, 53.0) == pytest.approx(36 * step_x - 53)     # int(36.5)
  assert communication.coded(0.0, 34.0) == pytest.approx(36 * step_y - 34)
  for half, step in ((53.0, step_x), (34.0, step_y), (2.7, step_v)):
    for value in np.linspace(-0.99 * half, 0.99 * half, 37):
      got = communication.coded(value, half)
      assert value - step < got <= value + 1e-12
  assert communication.coded(99.0, 53.0) == pytest.approx(72 * step_x - 53)    # the last one
  assert communication.coded(-99.0, 53.0) == -53.0


def beliefs(ball, ball_v, me=(0.0, 0.0), me_v=(0.0, 0.0)):
  pos, vel = np.zeros((OBJECTS, 2)), np.zeros((OBJECTS, 2))
  pos[0], vel[0], pos[1], vel[1] = ball, ball_v, me, me_v
  pos[2:] = [[9.0, 9.0], [-9.0, 9.0], [9.0, -9.0], [-9.0, -9.0]]
  return pos, vel


def said(pos, vel, row, seen=True, sent=True, flip=1.0):
  confidence = np.full(OBJECTS, 1.0 if seen else 0.99)
  kicked = np.zeros(worldmodel.WorldModel(5).kicked.shape[1])
  worldmodel.own_kick(1, pos, 0.0, np.asarray(row, float), C, kicked)
  out = np.zeros(communication.SAID)
  communication.say(1, pos, vel, confidence, np.asarray(row, float), kicked, sent, flip, C, out)
  return out


def test_a_pass_is_said_as_the_ball_next_cycle():
  # A full-power kick straight ahead of a ball 0.5 m in front: out of reach next cycle, so
  # the kicker says where it will be then (count 0), velocity after the decay.
  pos, vel = beliefs((0.5, 0.0), (0.0, 0.0))
  out = said(pos, vel, [KICK, 1.0, 0.0, 0.0])
  accel = 2.7 * (1 - 0.25 * (0.5 - 0.385) / 0.7)        # kick_power_rate × 100, at 0°
  assert out[0] == 1.0 and out[5] == 0.0
  assert out[1] == pytest.approx(communication.coded(0.5 + accel, 53.0))
  assert out[3] == pytest.approx(communication.coded(accel * 0.94, 2.7))
  assert out[4] == pytest.approx(communication.coded(0.0, 2.7))


def test_a_ball_kept_in_reach_is_said_still_and_a_far_one_unseen_not_at_all():
  pos, vel = beliefs((0.5, 0.2), (0.3, 0.1))
  out = said(pos, vel, [KICK, 0.1, 0.5, 0.0])              # a small hold kick
  assert out[0] == 1.0 and out[5] == 1.0
  assert out[1] == pytest.approx(communication.coded(0.5, 53.0))
  assert out[3] == out[4] == pytest.approx(communication.coded(0.0, 2.7))
  pos, vel = beliefs((6.0, 2.0), (1.0, 0.0))
  assert said(pos, vel, [DASH, 1.0, 0.0, 0.0])[0] == 1.0                 # seen this cycle
  assert said(pos, vel, [DASH, 1.0, 0.0, 0.0], seen=False)[0] == 0.0     # not seen now
  far, _ = beliefs((25.0, 0.0), (0.0, 0.0))
  assert said(far, vel, [NONE, 0.0, 0.0, 0.0])[0] == 0.0                 # beyond 20 m
  assert said(pos, vel, [DASH, 1.0, 0.0, 0.0], sent=False)[0] == 0.0     # a silent cycle


def test_the_takers_say_it_in_their_own_frame():
  pos, vel = beliefs((6.3, -2.2), (0.4, 0.0))
  out = said(pos, vel, [DASH, 1.0, 0.0, 0.0], flip=-1.0)
  assert out[1] == pytest.approx(-communication.coded(-6.3, 53.0))
  assert out[2] == pytest.approx(-communication.coded(2.2, 34.0))
  assert out[3] == pytest.approx(-communication.coded(-0.4, 2.7))


def message(x, y, vx, vy, cycles):
  return np.array([1.0, x, y, vx, vy, cycles])


@pytest.mark.parametrize("age,ball,heard_v,believed", [
    (1.0, (6.0, 0.0), (1.5, 0.0), True),      # a pass not seen yet, ball 6 m off
    (0.0, (6.0, 0.0), (1.5, 0.0), False),     # seen this cycle: its own see is newer
    (1.0, (2.0, 0.0), (1.5, 0.0), False),     # within 3 m
    (1.0, (6.0, 0.0), (0.2, 0.0), False),     # velocity within 0.3 of its own
    (5.0, (6.0, 0.0), (0.2, 0.0), True),      # unseen for more than 3 cycles
])
def test_a_heard_ball_is_believed_as_the_framework_rules(age, ball, heard_v, believed):
  pos, vel = beliefs(ball, (0.0, 0.0))
  got = communication.hear(message(ball[0] + 0.5, ball[1], heard_v[0], heard_v[1], 0.0), 1,
                           age, C, pos, vel)
  assert got == believed
  if believed:
    np.testing.assert_allclose(pos[0], (ball[0] + 0.5, ball[1]))
    np.testing.assert_allclose(vel[0], heard_v)
  else:
    np.testing.assert_allclose(pos[0], ball)


def test_a_heard_ball_of_last_cycle_is_carried_on_by_its_count():
  pos, vel = beliefs((6.0, 0.0), (0.0, 0.0))
  assert communication.hear(message(6.0, 1.0, 1.0, 0.0, 1.0), 1, 5.0, C, pos, vel)
  np.testing.assert_allclose(pos[0], (7.0, 1.0))
  np.testing.assert_allclose(vel[0], (0.94, 0.0))                 # ball_decay
  # A count of 1 needs the ball's velocity older than that: a see last cycle is not.
  pos, vel = beliefs((6.0, 0.0), (0.0, 0.0))
  assert not communication.hear(message(6.0, 1.0, 1.0, 0.0, 1.0), 1, 1.0, C, pos, vel)
