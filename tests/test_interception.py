"""Interception and moving by the player's own commands, played through the real task (noise
off): `interception`, `close_interception`, `gotoball` and `movement`."""

import math

import numpy as np
import pytest

from conftest import DASH, TURN
from keepaway_mj import params
from keepaway_mj.skills.close_interception import intercept_close
from keepaway_mj.skills.gotoball import KEEPERS_FORWARD, TAKERS_FORWARD, go_to_ball
from keepaway_mj.skills.interception import intercept, intercept_ball
from keepaway_mj.skills.motion import ball_after
from keepaway_mj.skills.movement import move_command, move_to
from test_skills import C, KICKABLE, ME, beliefs, field, fresh_chase, send, true_state

INTERCEPTIONS = [  # me, heading, ball, ball velocity, my velocity
    ((6.0, 4.0), 0.0, (0.0, 0.0), (1.5, 0.0), (0.0, 0.0)),
    ((6.0, 4.0), math.pi, (0.0, 0.0), (1.5, 0.0), (0.0, 0.0)),     # facing away: turn first
    ((-3.0, -6.0), 1.0, (0.0, -8.0), (0.5, 1.5), (0.0, 0.0)),
    ((8.0, -1.0), -2.0, (5.0, 0.0), (-1.5, 0.3), (0.0, 0.0)),      # a chase from behind
    ((3.0, 0.0), math.pi / 2, (0.0, 0.0), (0.0, 0.0), (0.0, 0.0)),
    ((2.0, -2.0), 2.5, (-2.0, 0.0), (1.2, -0.9), (0.0, 0.0)),
    ((0.0, -7.0), 0.0, (-8.0, 0.0), (2.0, -0.8), (0.5, 0.0)),      # already running
]


@pytest.mark.parametrize("me,heading,ball,ball_v,me_v", INTERCEPTIONS)
def test_interception_time_is_what_the_players_own_commands_take(me, heading, ball, ball_v, me_v):
  # "Who gets there first" (`intercept`): the time is the ball's, within the reach radius.
  pos, vel = beliefs(ball, me, ball_v, me_v)
  t, x, y = intercept(ME, pos, vel, heading, C)
  assert t <= C["intercept_horizon"]
  np.testing.assert_allclose((x, y), ball_after(*ball, *ball_v, t, C), atol=1e-12)
  # GoToBall's own choice (`intercept_ball`) is reached when it says, following its commands.
  n, x, y = intercept_ball(ME, pos, vel, heading, fresh_chase(), C)
  assert n <= C["intercept_horizon"] and abs(n - t) <= 2, (n, t)
  np.testing.assert_allclose((x, y), ball_after(*ball, *ball_v, n, C), atol=1e-12)
  env = field(ball, me, ball_v, me_v, heading)
  out, chase = np.zeros(4), fresh_chase()
  for cycles in range(2 * C["intercept_horizon"]):
    pos, vel, head = true_state(env)
    if np.hypot(*(pos[0] - pos[1])) < KICKABLE:
      break
    chase[2] += 1.0
    go_to_ball(ME, pos, vel, head[0], KEEPERS_FORWARD, math.inf, chase, C, out)
    assert out[0] in (DASH, TURN)
    send(env, 0, out)
  assert abs(cycles - n) <= 1, (cycles, n)


def test_interception_keeps_last_cycles_point():
  # A pass rolling across at 1.6 m/cycle to a keeper 4 m off its line.  Next cycle, having
  # carried out its command, the keeper keeps last cycle's point (a ball position within 1 m
  # of it, reached with a margin, the ball still fast) as the framework does; after more
  # than 2 cycles without a search that point is forgotten.
  ball, me, ball_v = (-8.0, 0.0), (0.0, 4.0), (1.6, 0.0)
  env = field(ball, me, ball_v, heading=-math.pi / 2)
  chase, out = fresh_chase(), np.zeros(4)
  pos, vel, head = true_state(env)
  n = go_to_ball(ME, pos, vel, head[0], KEEPERS_FORWARD, math.inf, chase, C, out)
  old = chase[:2].copy()
  np.testing.assert_allclose(old, ball_after(*ball, *ball_v, n, C))
  assert chase[2] == 0.0
  send(env, 0, out)
  pos, vel, head = true_state(env)
  chase[2] = 1.0
  n2, x2, y2 = intercept_ball(ME, pos, vel, head[0], chase, C)
  assert math.hypot(x2 - old[0], y2 - old[1]) < 1.0
  assert n2 == n - 1
  chase[:2], chase[2] = (50.0, 50.0), 3.0      # a stale point: it must not count
  intercept_ball(ME, pos, vel, head[0], chase, C)
  assert chase[2] == 0.0 and chase[0] != 50.0


def test_interception_past_the_horizon_says_so():
  # A fast ball running away from a player 15 m behind it.
  pos, vel = beliefs([0.0, 0.0], [-15.0, 0.0], ball_v=[2.5, 0.0])
  t, x, y = intercept(ME, pos, vel, 0.0, C)
  assert t == C["intercept_horizon"] + 1
  np.testing.assert_allclose((x, y), ball_after(0.0, 0.0, 2.5, 0.0, t - 1, C))


# interceptClose (BasicPlayer.cc): with the interception fewer than 3 cycles away it gives the
# command.  Its tests: one dash must end within 0.95 × 1.085 m of next cycle's ball, a turn
# within 0.8 × 1.085 m.
CLOSE_DASH, CLOSE_TURN = 0.95 * KICKABLE, 0.8 * KICKABLE


def close_command(ball, ball_v, me, me_v, heading, forward=KEEPERS_FORWARD, opp=math.inf):
  out = np.zeros(4)
  pos, vel = beliefs(ball, me, ball_v, me_v)
  has = intercept_close(ME, pos, vel, heading, forward, opp, C, out)
  return has, out


def test_intercept_close_dashes_to_a_ball_one_dash_away():
  # At rest facing +x, the ball at rest at (1.2, 0.3): turning leaves it 1.24 m off, but the
  # body line meets the 0.502 m circle round it at x = 1.60 (taken first, the larger x) and
  # 0.80; the dash toward 1.60 is full power (0.6 m), which ends 0.67 m from the ball.
  # (Were the ball rolling in to within 0.8 × 1.085 m, it would wait: a turn of 0°.)
  ball, ball_v, me = (1.2, 0.3), (0.0, 0.0), (0.0, 0.0)
  has, out = close_command(ball, ball_v, me, (0.0, 0.0), 0.0)
  assert has and out[0] == DASH and out[1] == pytest.approx(1.0)
  # GoToBall sends it: the interception is fewer than 3 cycles away.
  row = np.zeros(4)
  pos, vel = beliefs(ball, me, ball_v)
  t = go_to_ball(ME, pos, vel, 0.0, KEEPERS_FORWARD, math.inf, fresh_chase(), C, row)
  assert t < 3
  np.testing.assert_array_equal(row, out)
  env = field(ball, me, ball_v)
  send(env, 0, out)
  pos = env.physics.positions()
  np.testing.assert_allclose(pos[1], [0.6, 0.0], atol=1e-9)
  assert np.hypot(*(pos[0] - pos[1])) < CLOSE_DASH


def test_intercept_close_turns_to_team_zero_unless_an_opponent_is_within_3_m():
  # Facing north at rest; next cycle's ball at (0.45, 0.7), 0.83 m away: a turn to 0° (all
  # at once at rest) leaves it within 0.8 × 1.085 m, so a keeper turns to face +x.  With an
  # opponent within 3 m (bOppClose) it takes the dash instead: along the body line toward
  # where it meets the circle round the ball (y = 0.92), full power.
  ball, ball_v, me = (0.45, 1.2), (0.0, -0.5), (0.0, 0.0)
  has, turn = close_command(ball, ball_v, me, (0.0, 0.0), math.pi / 2, opp=3.5)
  assert has and turn[0] == TURN
  env = field(ball, me, ball_v, heading=math.pi / 2)
  send(env, 0, turn)
  assert env.physics.headings()[0] == pytest.approx(0.0, abs=1e-9)
  assert np.hypot(*(env.physics.positions()[0] - env.physics.positions()[1])) < CLOSE_TURN
  has, dash = close_command(ball, ball_v, me, (0.0, 0.0), math.pi / 2, opp=2.9)
  assert has and dash[0] == DASH and dash[1] == pytest.approx(1.0)
  env = field(ball, me, ball_v, heading=math.pi / 2)
  send(env, 0, dash)
  pos = env.physics.positions()
  np.testing.assert_allclose(pos[1], [0.0, 0.6], atol=1e-9)
  assert np.hypot(*(pos[0] - pos[1])) < CLOSE_DASH
  # A taker's 0° is the server's 180°: it turns to face −x.
  has, turn = close_command(ball, ball_v, me, (0.0, 0.0), math.pi / 2, TAKERS_FORWARD)
  assert has and turn[0] == TURN
  env = field(ball, me, ball_v, heading=math.pi / 2)
  send(env, 0, turn)
  assert abs(env.physics.headings()[0]) == pytest.approx(math.pi, abs=1e-9)


def test_intercept_close_prefers_the_crossing_with_the_larger_team_frame_x():
  # With an opponent close it dashes.  Next cycle's ball at (0.6, 0.42): the body line (y = 0)
  # meets the circle round it at x = 0.87 and 0.33, and either dash keeps the ball in reach.
  # A keeper aims at 0.87 (full power, 0.6 m); for a taker, whose frame is turned 180°, the
  # larger x is 0.33: it dashes just that far.
  ball, ball_v, me = (1.2, 0.42), (-0.6, 0.0), (0.0, 0.0)
  radius = C["player_radius"] + C["ball_radius"] + C["kickable_margin"] / 6
  near = 0.6 - math.sqrt(radius ** 2 - 0.42 ** 2)
  for forward, end in ((KEEPERS_FORWARD, 0.6), (TAKERS_FORWARD, near)):
    has, out = close_command(ball, ball_v, me, (0.0, 0.0), 0.0, forward, opp=1.0)
    assert has and out[0] == DASH
    env = field(ball, me, ball_v)
    send(env, 0, out)
    pos = env.physics.positions()
    np.testing.assert_allclose(pos[1], [end, 0.0], atol=1e-9)
    assert np.hypot(*(pos[0] - pos[1])) < CLOSE_DASH


def test_intercept_close_gives_no_command_beyond_its_range():
  # 3 × the top player speed + (1 + 0.94) × 2.7 + 1.085 m: beyond it nothing can be in reach
  # within two cycles.  Only a believed ball faster than the server allows tests the cut:
  # next cycle's ball 0.5 m ahead, which a turn would otherwise take.
  limit = 3 * C["player_speed_max"] + (1 + C["ball_decay"]) * C["ball_speed_max"] + KICKABLE
  assert limit == pytest.approx(3 * params.PLAYER.speed_max + (1 + params.BALL.decay)
                                * params.BALL.speed_max + params.KICKABLE_RADIUS)
  for distance, expected in ((limit - 0.01, True), (limit + 0.01, False)):
    has, out = close_command((distance, 0.0), (0.5 - distance, 0.0), (0.0, 0.0), (0.0, 0.0),
                             math.pi / 2)
    assert has == expected
    if not has:
      np.testing.assert_array_equal(out, np.zeros(4))    # left as it was
  # Nor has it one for a ball at rest 3 m away: GoToBall then moves toward it.
  assert not close_command((3.0, 0.0), (0.0, 0.0), (0.0, 0.0), (0.0, 0.0), 0.0)[0]


def test_a_player_facing_away_turns_before_it_dashes():
  env = field([-15.0, -15.0], [0.0, 0.0], heading=math.pi)
  out, commands = np.zeros(4), []
  for _ in range(6):
    pos, vel, head = true_state(env)
    move_to(pos[1, 0], pos[1, 1], vel[1, 0], vel[1, 1], head[0], 8.0, 0.0, False, C, out)
    commands.append(out[0])
    before = pos[1].copy()
    send(env, 0, out)
    if out[0] == TURN:
      np.testing.assert_array_equal(env.physics.positions()[1], before)   # a turn does not move
  # At rest a player turns up to 180° in a cycle: one turn, then it runs along its body.
  assert commands == [TURN] + [DASH] * 5
  assert env.physics.headings()[0] == pytest.approx(0.0, abs=1e-9)
  assert env.physics.positions()[1, 1] == pytest.approx(0.0, abs=1e-9)
  assert env.physics.positions()[1, 0] > 3.0


def test_a_running_player_brakes_before_turning_round():
  # Stored speed 0.4 m/cycle, the target behind: a turn is divided by 1 + 5·0.4, at most 60°
  # this cycle (then 97°, as the speed decays), so turning round would take 3 turns.  The
  # framework's directTowards then brakes first, a dash to where it stands (power −0.4/0.6),
  # and turns round from rest in one turn.
  env = field([-15.0, -15.0], [0.0, 0.0], me_v=(0.4, 0.0), heading=0.0)
  out, commands, powers, headings = np.zeros(4), [], [], []
  for _ in range(8):
    pos, vel, head = true_state(env)
    move_to(pos[1, 0], pos[1, 1], vel[1, 0], vel[1, 1], head[0], -8.0, 0.0, False, C, out)
    commands.append(out[0])
    powers.append(out[1])
    headings.append(head[0])
    send(env, 0, out)
  assert commands[0] == DASH and powers[0] == pytest.approx(-0.4 / 0.6)
  assert commands[1] == TURN
  assert abs(headings[2]) == pytest.approx(math.pi, abs=math.radians(7.0))
  assert commands[2] == DASH and powers[2] > 0.0


def test_a_slow_player_turns_round_in_one_or_two_turns():
  # Stored speed 0.1: 180° takes 180·1.5 = 270° of moment, more than one turn allows, but two
  # do it; the framework turns (aimed from two cycles' coasting), no brake.
  env = field([-15.0, -15.0], [0.0, 0.0], me_v=(0.1, 0.0), heading=0.0)
  out = np.zeros(4)
  pos, vel, head = true_state(env)
  move_to(pos[1, 0], pos[1, 1], vel[1, 0], vel[1, 1], head[0], -8.0, 0.0, False, C, out)
  assert out[0] == TURN and abs(out[2]) == pytest.approx(1.0)


@pytest.mark.parametrize("degrees,expected", [(6.0, DASH), (8.0, TURN), (-6.5, DASH), (-7.5, TURN)])
def test_move_to_dashes_only_within_7_degrees_of_the_body(degrees, expected):
  out = np.zeros(4)
  a = math.radians(degrees)
  move_to(0.0, 0.0, 0.0, 0.0, 0.0, 6.0 * math.cos(a), 6.0 * math.sin(a), False, C, out)
  assert out[0] == expected


def test_an_interception_dashes_to_a_point_near_the_body_line():
  out = np.zeros(4)
  # 3 m ahead, 0.8 m off the line: 15° off, but within 0.9 × 1.085 m of the body line.
  move_to(0.0, 0.0, 0.0, 0.0, 0.0, 3.0, 0.8, True, C, out)
  assert out[0] == DASH
  move_to(0.0, 0.0, 0.0, 0.0, 0.0, 3.0, 0.8, False, C, out)
  assert out[0] == TURN
  move_to(0.0, 0.0, 0.0, 0.0, 0.0, 3.0, 1.2, True, C, out)      # 1.2 m off: turn
  assert out[0] == TURN


@pytest.mark.parametrize("ahead,off,expected", [
    (25.0, 3.1, DASH), (25.0, 3.4, TURN),     # beyond 20 m: 3 × 1.085 = 3.255 m
    (15.0, 2.1, DASH), (15.0, 2.3, TURN),     # beyond 10 m: 2 × 1.085 = 2.17 m
    (6.0, 0.95, DASH), (6.0, 1.0, TURN)])     # within 10 m: 0.9 × 1.085 = 0.9765 m
def test_an_interception_far_away_tolerates_the_frameworks_body_line_distance(ahead, off, expected):
  # predictCommandTurnTowards turns while the point lies more than dRatioTurn × the maximal
  # kick distance off the body line: dRatioTurn 0.9, 2 beyond 10 m and 3 beyond 20 m
  # (not 2 × and 3 × 0.9, as we had: takers turned while the framework's dashed after
  # a long pass, 2% of their cycles then).
  n = 25
  out = np.zeros(4)
  move_command(0.0, 0.0, 0.0, 0.0, 0.0, ahead, off, n, C, out)
  assert out[0] == expected
