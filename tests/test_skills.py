"""Skills in constructed situations, played through the real task (noise off unless noted).

Each skill is asked for a command from the true state, the command goes through
`env.step`, and the outcome is checked against the server's rules: what the skill
claims its command does is what the physics then does.
"""

import math

import numpy as np
import pytest

from conftest import DASH, KICK, TURN, command, idle, place
from keepaway_mj import constants, params, tasks
from keepaway_mj.decisions import policies
from keepaway_mj.decisions.policy_space import Team
from keepaway_mj.play.runner import Recorder, Runner
from keepaway_mj.skills import FACE_BALL, GOTOBALL, HOLD, taker
from keepaway_mj.skills.getopen import congestion, get_open, get_open_command, pass_blocked
from keepaway_mj.skills.gotoball import (KEEPERS_FORWARD, TAKERS_FORWARD, ball_after, go_to_ball,
                                         intercept, intercept_ball, intercept_close)
from keepaway_mj.skills.holdball import hold_ball
from keepaway_mj.skills.kicking import freeze_ball, kick_to_spot
from keepaway_mj.skills.look import neck_toward
from keepaway_mj.skills.movement import move_to
from keepaway_mj.skills.passball import pass_ball, pass_speed

C = constants.make(20.0)[0]
KICKABLE = params.KICKABLE_RADIUS


def fresh_chase():
  """A player's interception memory with no point remembered (`intercept_ball`)."""
  return np.array([math.nan, math.nan, math.inf])
FAR = [[-19.0, 19.0], [-14.0, 19.0], [14.0, 19.0], [19.0, 19.0]]   # bystanders, region 40


def field(ball, me, ball_v=(0.0, 0.0), me_v=(0.0, 0.0), heading=0.0, noise=False, seed=0,
          others=FAR):
  """A 40 m task (room to run) with keeper 0 and the ball placed; everyone else far away."""
  env = tasks.load(noise=noise, seed=seed, region=40.0)
  env.reset()
  positions = np.vstack([ball, me, others])
  velocities = np.zeros_like(positions)
  velocities[0], velocities[1] = ball_v, me_v
  place(env, positions, velocities, np.r_[heading, np.zeros(4)], np.zeros(5))
  return env


def true_state(env):
  return env.physics.positions().copy(), env.physics.velocities().copy(), env.physics.headings()


def send(env, player, row):
  """Steps the env with `row` = [command, power, direction, neck] for `player`, others idle."""
  step = env.step(command(env, player, int(row[0]), row[1], row[2], row[3]))
  assert not step.last(), "the constructed situation ended the episode"
  return step


def test_ball_prediction_matches_the_simulated_ball():
  env = field([-5.0, 2.0], [0.0, -9.0], ball_v=[1.8, -0.6])
  for t in range(1, 8):
    env.step(idle(env))
    np.testing.assert_allclose(env.physics.positions()[0], ball_after(-5.0, 2.0, 1.8, -0.6, t, C),
                               atol=1e-9)


@pytest.mark.parametrize("ball,target", [((0.6, 0.3), (2.0, -1.0)), ((0.2, -0.9), (-0.9, 0.2)),
                                         ((-0.8, 0.1), (0.0, 0.9))])
def test_a_kick_to_a_spot_lands_there_next_cycle(ball, target):
  env = field(ball, [0.0, 0.0], heading=0.4)
  out = np.zeros(4)
  need = kick_to_spot(0.0, 0.0, 0.4, ball[0], ball[1], 0.0, 0.0, target[0], target[1], C, out)
  assert 0.0 < need <= 1.0 and out[0] == KICK
  send(env, 0, out)
  np.testing.assert_allclose(env.physics.positions()[0], target, atol=1e-9)


@pytest.mark.parametrize("distance", [6.0, 10.0, 15.0, -10.0])
def test_a_pass_leaves_at_pass_speed_and_arrives_at_1_2_m_per_cycle(distance):
  # v0 = 1.2 + D·0.06: a ball at stored speed v has covered (v0 − v)/0.06 m, so it is
  # at 1.2 m/cycle just as it has covered D.  -10: a pass straight back through the body.
  env = field([0.7, 0.0], [0.0, 0.0])
  out = np.zeros(4)
  assert pass_ball(0.0, 0.0, 0.0, 0.0, 0.0, 0.7, 0.0, 0.0, 0.0, distance, 0.0, False, C, out)
  v0 = pass_speed(abs(distance - 0.7), C)
  assert v0 == pytest.approx(1.2 + abs(distance - 0.7) * 0.06)
  send(env, 0, out)
  start = np.array([0.7, 0.0])
  covered, speed = [], []
  for _ in range(12):                     # the ball passes the teammate before it leaves
    pos, vel, _ = true_state(env)
    assert pos[0, 1] == pytest.approx(0.0, abs=1e-9)          # straight at the teammate
    covered.append(np.hypot(*(pos[0] - start)))
    speed.append(np.hypot(*vel[0]))
    send(env, 0, np.zeros(4))
  covered, speed = np.array(covered), np.array(speed)
  assert covered[0] == pytest.approx(v0, abs=1e-9)             # one kick sent it at v0
  np.testing.assert_allclose(speed, v0 - 0.06 * covered, atol=1e-9)
  arrived = np.argmax(covered >= abs(distance - 0.7))
  assert covered[arrived] >= abs(distance - 0.7)
  assert 1.2 - 0.06 * speed[arrived] / 0.94 <= speed[arrived] <= 1.2 + 1e-9


def test_a_pass_from_a_weak_spot_first_brings_the_ball_in_front_then_arrives():
  # The ball 1 m behind the body: a kick there has f ≈ 0.53, too weak for a 15 m pass
  # (it would need more than 105% of full power), so the first kick only repositions it.
  env = field([-1.0, 0.0], [0.0, 0.0])
  target = np.array([15.0, 0.0])
  out = np.zeros(4)
  sent, kicks = [], 0
  for _ in range(6):
    pos, vel, head = true_state(env)
    if np.hypot(*(pos[0] - pos[1])) > KICKABLE:
      break
    sent.append(pass_ball(pos[1, 0], pos[1, 1], vel[1, 0], vel[1, 1], head[0], pos[0, 0],
                          pos[0, 1], vel[0, 0], vel[0, 1], target[0], target[1], False, C, out))
    kicks += out[0] == KICK
    send(env, 0, out)
  assert sent[0] is False and sent[-1] is True and kicks >= 2
  speeds, closest = [], math.inf
  for _ in range(40):
    pos, vel, _ = true_state(env)
    d = np.hypot(*(pos[0] - target))
    if d < closest:
      closest, at = d, np.hypot(*vel[0])
    env.step(idle(env))
  assert closest < 1.0 and at == pytest.approx(1.2, abs=0.1)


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
  t, x, y = intercept(me[0], me[1], me_v[0], me_v[1], heading, ball[0], ball[1], ball_v[0],
                      ball_v[1], C)
  assert t <= C["intercept_horizon"]
  np.testing.assert_allclose((x, y), ball_after(*ball, *ball_v, t, C), atol=1e-12)
  # GoToBall's own choice (`intercept_ball`) is reached when it says, following its commands.
  n, x, y = intercept_ball(me[0], me[1], me_v[0], me_v[1], heading, ball[0], ball[1], ball_v[0],
                           ball_v[1], fresh_chase(), C)
  assert n <= C["intercept_horizon"] and abs(n - t) <= 2, (n, t)
  np.testing.assert_allclose((x, y), ball_after(*ball, *ball_v, n, C), atol=1e-12)
  env = field(ball, me, ball_v, me_v, heading)
  out, chase = np.zeros(4), fresh_chase()
  for cycles in range(2 * C["intercept_horizon"]):
    pos, vel, head = true_state(env)
    if np.hypot(*(pos[0] - pos[1])) < KICKABLE:
      break
    chase[2] += 1.0
    go_to_ball(pos[1, 0], pos[1, 1], vel[1, 0], vel[1, 1], head[0], pos[0, 0], pos[0, 1],
               vel[0, 0], vel[0, 1], KEEPERS_FORWARD, math.inf, chase, C, out)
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
  n = go_to_ball(pos[1, 0], pos[1, 1], vel[1, 0], vel[1, 1], head[0], *pos[0], *vel[0],
                 KEEPERS_FORWARD, math.inf, chase, C, out)
  old = chase[:2].copy()
  np.testing.assert_allclose(old, ball_after(*ball, *ball_v, n, C))
  assert chase[2] == 0.0
  send(env, 0, out)
  pos, vel, head = true_state(env)
  chase[2] = 1.0
  n2, x2, y2 = intercept_ball(pos[1, 0], pos[1, 1], vel[1, 0], vel[1, 1], head[0], *pos[0],
                              *vel[0], chase, C)
  assert math.hypot(x2 - old[0], y2 - old[1]) < 1.0
  assert n2 == n - 1
  chase[:2], chase[2] = (50.0, 50.0), 3.0      # a stale point: it must not count
  intercept_ball(pos[1, 0], pos[1, 1], vel[1, 0], vel[1, 1], head[0], *pos[0], *vel[0], chase, C)
  assert chase[2] == 0.0 and chase[0] != 50.0


def test_interception_past_the_horizon_says_so():
  # A fast ball running away from a player 15 m behind it.
  t, x, y = intercept(-15.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 2.5, 0.0, C)
  assert t == C["intercept_horizon"] + 1
  np.testing.assert_allclose((x, y), ball_after(0.0, 0.0, 2.5, 0.0, t - 1, C))


# interceptClose (BasicPlayer.cc): with the interception fewer than 3 cycles away it gives the
# command.  Its tests: one dash must end within 0.95 × 1.085 m of next cycle's ball, a turn
# within 0.8 × 1.085 m.
CLOSE_DASH, CLOSE_TURN = 0.95 * KICKABLE, 0.8 * KICKABLE


def close_command(ball, ball_v, me, me_v, heading, forward=KEEPERS_FORWARD, opp=math.inf):
  out = np.zeros(4)
  has = intercept_close(me[0], me[1], me_v[0], me_v[1], heading, ball[0], ball[1], ball_v[0],
                        ball_v[1], forward, opp, C, out)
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
  t = go_to_ball(*me, 0.0, 0.0, 0.0, *ball, *ball_v, KEEPERS_FORWARD, math.inf, fresh_chase(), C,
                 row)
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
  assert limit == pytest.approx(3 * params.PLAYER.speed_max + 1.94 * 2.7 + 1.085)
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


def test_holdball_keeps_the_ball_kickable_with_no_opponent_near():
  # The ball behind the body, no opponent within 5 m: it goes to the spot 0.875 m straight
  # ahead.  Then the framework's "already there" test (the ball within 0.3 m of the point
  # 0.7 m from the body, here ahead) holds, and the player only turns, toward the opponent
  # goal at (52.5, 0), which keeps the ball where it lies.
  env = field([-0.5, 0.3], [0.0, 0.0], noise=True, seed=3)
  out, commands = np.zeros(4), []
  for _ in range(100):
    pos, vel, head = true_state(env)
    assert np.hypot(*(pos[0] - pos[1])) <= KICKABLE
    hold_ball(pos[1, 0], pos[1, 1], vel[1, 0], vel[1, 1], head[0], pos[0, 0], pos[0, 1],
              vel[0, 0], vel[0, 1], pos[5, 0], pos[5, 1], C["hold_distance"], C["hold_ratio"],
              C["pitch_half_length"], C, out)
    commands.append(out[0])
    send(env, 0, out)
  pos = env.physics.positions()
  h = env.physics.headings()[0]
  point = pos[1] + C["hold_ratio"] * np.array([math.cos(h), math.sin(h)])
  assert np.hypot(*(pos[0] - point)) <= C["hold_turn_distance"]
  assert commands[0] == KICK and commands.count(KICK) <= 5 and set(commands) <= {KICK, TURN}
  goal = math.atan2(-pos[1, 1], C["pitch_half_length"] - pos[1, 0])
  assert abs(h - goal) < math.radians(2.0)


def test_holdball_moves_a_resting_ball_that_one_kick_cannot_place():
  # The ball 1 m behind the body: a kick there has f ≈ 0.53 (1.43 m/cycle), short of the
  # 1.875 m to the spot ahead.  kickBallCloseToBody kicks at full power toward the spot
  # (stopping a resting ball would be a zero kick, forever) and finishes next cycle.
  env = field([-1.0, 0.0], [0.0, 0.0])
  out = np.zeros(4)
  for t in range(3):
    pos, vel, head = true_state(env)
    assert np.hypot(*(pos[0] - pos[1])) <= KICKABLE
    hold_ball(pos[1, 0], pos[1, 1], vel[1, 0], vel[1, 1], head[0], pos[0, 0], pos[0, 1],
              vel[0, 0], vel[0, 1], pos[5, 0], pos[5, 1], C["hold_distance"], C["hold_ratio"], C["pitch_half_length"], C, out)
    if t == 0:
      assert out[0] == KICK and out[1] == 1.0
    send(env, 0, out)
  pos = env.physics.positions()
  assert np.hypot(*(pos[0] - [C["hold_distance"], 0.0])) <= C["hold_turn_distance"]


def test_a_freeze_that_would_leave_the_ball_behind_kicks_it_toward_the_body():
  # The player coasts away at 0.4 m/cycle: a ball stopped where it is would lie 1.2 m from
  # the body next cycle, out of reach.  freezeBall instead kicks it to 0.7 × 1.085 m from
  # where the body will be.
  env = field([0.8, 0.0], [0.0, 0.0], ball_v=[0.3, 0.0], me_v=[-0.4, 0.0])
  out = np.zeros(4)
  freeze_ball(0.0, 0.0, -0.4, 0.0, 0.0, 0.8, 0.0, 0.3, 0.0, C, out)
  assert out[0] == KICK
  send(env, 0, out)
  pos = env.physics.positions()
  np.testing.assert_allclose(pos[1], [-0.4, 0.0], atol=1e-9)
  np.testing.assert_allclose(pos[0], [-0.4 + 0.7 * KICKABLE, 0.0], atol=1e-9)


def test_holdball_puts_the_ball_on_the_far_side_of_the_opponent_in_one_kick():
  others = [[3.0, 0.0], [-14.0, 19.0], [14.0, 19.0], [19.0, 19.0]]   # keeper 1 plays the opponent
  env = field([0.6, 0.3], [0.0, 0.0], others=others)
  out = np.zeros(4)
  hold_ball(0.0, 0.0, 0.0, 0.0, 0.0, 0.6, 0.3, 0.0, 0.0, 3.0, 0.0, C["hold_distance"], C["hold_ratio"], C["pitch_half_length"], C, out)
  assert out[0] == KICK
  send(env, 0, out)
  np.testing.assert_allclose(env.physics.positions()[0], [-C["hold_distance"], 0.0], atol=1e-9)
  # On the spot but still rolling: a second kick stops it there; then, with the ball
  # resting on the spot, the body turns away from the opponent.
  commands = []
  for _ in range(2):
    pos, vel, head = true_state(env)
    hold_ball(pos[1, 0], pos[1, 1], vel[1, 0], vel[1, 1], head[0], pos[0, 0], pos[0, 1],
              vel[0, 0], vel[0, 1], 3.0, 0.0, C["hold_distance"], C["hold_ratio"], C["pitch_half_length"], C, out)
    commands.append(out[0])
    send(env, 0, out)
    np.testing.assert_allclose(env.physics.positions()[0], [-C["hold_distance"], 0.0],
                               atol=1e-9)
  # The framework's test: the ball rests within 0.3 m of the point 0.7 m from the body in
  # the spot's body-relative angle (180°), so the player turns, toward the opponent goal
  # (52.5, 0), which it already faces: a turn of 0°.
  assert commands == [KICK, TURN]
  assert env.physics.headings()[0] == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("opp_heading,side", [(math.pi / 2, 1), (-math.pi / 2, -1),
                                              (math.pi, 1), (-3.0, -1),
                                              (0.0, -1), (1e-12, -1), (-1e-12, -1)])
def test_holdball_turns_the_spot_45_degrees_to_the_side_the_opponent_does_not_face(
    opp_heading, side):
  """The framework's holdBall: with the opponent at (3, 0) the spot lies straight away, at
  180°, turned +45° when the opponent's body is turned clockwise of (or along) the line from
  it to the player, else −45°: facing north (+90°) the ball goes south-west.  Facing straight
  away (0°, or within rounding of it) is +180° in the framework's (−180°, 180°]: −45°."""
  others = [[3.0, 0.0], [-14.0, 19.0], [14.0, 19.0], [19.0, 19.0]]   # keeper 1 plays the opponent
  env = field([0.6, 0.3], [0.0, 0.0], others=others)
  out = np.zeros(4)
  hold_ball(0.0, 0.0, 0.0, 0.0, 0.0, 0.6, 0.3, 0.0, 0.0, 3.0, 0.0, C["hold_distance"], C["hold_ratio"], C["pitch_half_length"], C, out,
            opp_heading)
  assert out[0] == KICK
  send(env, 0, out)
  angle = math.pi + side * math.pi / 4
  np.testing.assert_allclose(env.physics.positions()[0],
                             C["hold_distance"] * np.array([math.cos(angle), math.sin(angle)]),
                             atol=1e-9)


def taker_situation():
  """Taker 0 at the origin with the ball kickable on its left, taker 1 3 m off facing away,
  keeper 0 2.5 m off, the other keepers far."""
  env = tasks.load(noise=False, seed=0)
  env.reset()
  positions = np.array([[-0.2, 0.6], [-2.5, 0.5], [-8.0, 8.0], [8.0, -8.0], [0.0, 0.0],
                        [0.0, 3.0]])
  place(env, positions, np.zeros((6, 2)), [0.0, 0.0, 0.0, 0.0, math.pi / 2], np.zeros(5))
  return env


def takers_rows(env, strategy="framework-2005", direct=False):
  """Both takers' rows and skills by `strategy`, through `taker.play` (or called `direct`ly)."""
  pos, vel, head = true_state(env)
  necks = env.physics.necks()
  facing = np.concatenate([[0.0], head])      # every body direction, as exact vision sees it
  conf = np.ones(len(pos))                    # everything seen this cycle
  rows, skills = np.zeros((2, 4)), []
  chases = np.array([fresh_chase(), fresh_chase()])
  for j in range(2):
    me = 4 + j
    if direct:
      speed = math.hypot(*vel[me])
      skills.append(taker.TAKERS[strategy](me, pos, vel, facing, conf, head[me - 1],
                                           necks[me - 1], 3, speed, chases[j], C, rows[j]))
    else:
      skills.append(taker.play(taker.number(strategy), me, pos, vel, facing, conf, head[me - 1],
                               necks[me - 1], 3, chases[j], C, rows[j]))
  return rows, skills


def test_the_2001_takers_both_go_to_the_ball():
  env = taker_situation()
  rows, skills = takers_rows(env, "paper-2001")
  # The second taker does not wait for its teammate, where the 2005 rule only faces
  # the ball: 2.4 m off with the ball behind it, it dashes backward to it.
  assert skills == [HOLD, GOTOBALL]
  assert rows[0, 0] == KICK and rows[1, 0] == DASH and rows[1, 1] < 0
  before = np.hypot(*(env.physics.positions()[5] - env.physics.positions()[0]))
  action = idle(env)
  for k, key in enumerate(("command", "power", "direction", "neck")):
    action[key][4] = rows[1, k]
  env.step(action)
  assert np.hypot(*(env.physics.positions()[5] - env.physics.positions()[0])) < before - 0.2


def test_taker_strategies_are_registered_and_chosen_by_name():
  assert list(taker.TAKERS) == ["paper-2001", "framework-2005"]
  assert taker.DEFAULT == "framework-2005"
  # `play` dispatches each number to the strategy registered in that place.
  env = taker_situation()
  for name in taker.TAKERS:
    direct, played = takers_rows(env, name, direct=True), takers_rows(env, name)
    assert direct[1] == played[1] and np.array_equal(direct[0], played[0])
  with pytest.raises(ValueError, match="unknown taker strategy 'zone'"):
    Team(3, 2, 20.0, policies.Hold(3, 2), takers_strategy="zone")


def test_the_nearest_taker_holds_the_ball_at_0_595_m_and_the_other_turns_to_it():
  env = taker_situation()
  rows, skills = takers_rows(env)
  assert skills == [HOLD, FACE_BALL]
  assert rows[0, 0] == KICK and rows[1, 0] == TURN
  action = idle(env)
  for j in range(2):
    for k, key in enumerate(("command", "power", "direction", "neck")):
      action[key][3 + j] = rows[j, k]
  env.step(action)
  pos, head = env.physics.positions(), env.physics.headings()
  # holdBall(0.3): the ball 0.595 m from the taker, away from the keeper nearest the ball and
  # turned 45° clockwise, since that keeper's body (facing +x) is turned anticlockwise of the
  # line from it to the taker.
  away = math.atan2(*(pos[4] - pos[1])[::-1])
  spot = pos[4] + C["taker_hold_distance"] * np.array([math.cos(away - math.pi / 4),
                                                        math.sin(away - math.pi / 4)])
  np.testing.assert_allclose(pos[0], spot, atol=1e-9)
  # The second taker now faces the ball as it was (a turn at rest reaches any angle).
  assert head[4] == pytest.approx(math.atan2(0.6 - 3.0, -0.2 - 0.0), abs=1e-9)
  assert pos[5] == pytest.approx([0.0, 3.0])


def test_the_second_taker_goes_for_the_ball_when_a_keeper_is_nearer_it_than_its_teammate():
  # KeepawayPlayer.cc `taker`: the second taker only turns to the ball when the player
  # nearest the ball, of either side, is the other taker within kicking range.  Here the
  # ball is kickable for taker 0 (0.63 m) but keeper 0 is nearer it (0.45 m): taker 1 goes
  # for the ball.
  env = taker_situation()
  positions = np.array([[-0.2, 0.6], [-0.2, 1.05], [-8.0, 8.0], [8.0, -8.0], [0.0, 0.0],
                        [0.0, 3.0]])
  place(env, positions, np.zeros((6, 2)), [0.0, 0.0, 0.0, 0.0, math.pi / 2], np.zeros(5))
  rows, skills = takers_rows(env)
  assert skills == [HOLD, GOTOBALL]
  # With the keeper farther from the ball than taker 0, taker 1 only faces the ball.
  positions[1] = [-0.2, 1.6]
  place(env, positions, np.zeros((6, 2)), [0.0, 0.0, 0.0, 0.0, math.pi / 2], np.zeros(5))
  rows, skills = takers_rows(env)
  assert skills == [HOLD, FACE_BALL]


def test_takers_never_both_hold_the_ball():
  class Count(Recorder):
    cycles = both_near = both_hold = 0

    def on_cycle(self, runner):
      pos = runner.env.physics.positions()
      self.cycles += 1
      self.both_near += np.all(np.hypot(*(pos[4:] - pos[0]).T) <= KICKABLE)
      self.both_hold += np.sum(runner.team.modes[3:] == HOLD) > 1

  count = Count()
  Runner(tasks.load(seed=8), Team(3, 2, 20.0, policies.make("hand", 3, 2, seed=0)),
         [count]).run(20)
  assert count.both_hold == 0
  # The second taker stands off: both on the ball in 1.1% of 1848 cycles (seed 8).
  assert count.both_near < 0.02 * count.cycles


@pytest.mark.parametrize("turn,target", [(60.0, 150.0), (60.0, -170.0), (-30.0, -100.0),
                                         (0.0, 45.0), (120.0, 100.0)])
def test_neck_toward_points_body_plus_neck_at_the_target_within_90_degrees(turn, target):
  env = field([-15.0, -15.0], [0.0, 0.0])
  place(env, necks=[math.radians(-40.0), 0.0, 0.0, 0.0, 0.0])
  out = np.array([TURN, 0.0, turn / 180.0, 0.0])
  neck_toward(0.0, math.radians(-40.0), 0.0, math.radians(target), C, out)
  send(env, 0, out)
  body, neck = env.physics.headings()[0], env.physics.necks()[0]
  assert body == pytest.approx(math.radians(turn), abs=1e-9)
  assert abs(neck) <= math.pi / 2 + 1e-12
  off = math.degrees(math.remainder(math.radians(target - turn), 2 * math.pi))
  if abs(off) <= 90.0:
    assert math.remainder(body + neck - math.radians(target), 2 * math.pi) == pytest.approx(
        0.0, abs=1e-9)
  else:
    assert math.degrees(neck) == pytest.approx(math.copysign(90.0, off), abs=1e-9)


def test_getopen_never_picks_a_blocked_point_while_an_open_one_exists():
  rng = np.random.default_rng(4)
  half, n = C["getopen_half_span"], C["getopen_grid"]
  grid = [(-half + 2 * half * a / (n - 1), -half + 2 * half * b / (n - 1))
          for a in range(n) for b in range(n)]
  centre_fallbacks = 0
  for _ in range(300):
    pos = rng.uniform(-10, 10, (6, 2))
    origin = rng.uniform(-8, 8, 2)
    me = 2
    x, y = get_open(me, pos, origin[0], origin[1], 4, C)
    open_points = [p for p in grid if not pass_blocked(origin[0], origin[1], p[0], p[1], pos, 4, C)]
    if open_points:
      assert not pass_blocked(origin[0], origin[1], x, y, pos, 4, C)
      best = min(open_points, key=lambda p: congestion(p[0], p[1], pos, me))
      assert (x, y) == pytest.approx(best)
    else:
      assert (x, y) == (0.0, 0.0)
      centre_fallbacks += 1
  assert centre_fallbacks < 300


def test_pass_cone_geometry():
  pos = np.zeros((6, 2))
  pos[4:] = [[5.0, 1.0], [50.0, 50.0]]           # a taker 5 m along, 1 m off the line
  assert pass_blocked(0.0, 0.0, 10.0, 0.0, pos, 4, C)        # 1 < 0.3·5
  pos[4] = [5.0, 2.0]
  assert not pass_blocked(0.0, 0.0, 10.0, 0.0, pos, 4, C)    # 2 > 0.3·5
  pos[4] = [12.0, 0.0]
  assert not pass_blocked(0.0, 0.0, 10.0, 0.0, pos, 4, C)    # beyond the receiver


def test_getopen_runs_to_its_point_then_faces_the_ball():
  env = tasks.load(noise=False, seed=0)
  env.reset()
  # Keeper 1 (object 2) starts 4 m from its point, the ball with keeper 0 at (-6, -6).
  pos = np.array([[-5.5, -6.0], [-6.0, -6.0], [0.0, 0.0], [9.0, 9.0], [-9.0, 9.0], [9.0, -9.0]])
  place(env, pos, np.zeros((6, 2)), [0.0, math.pi, 0.0, 0.0, 0.0], np.zeros(5))
  point = get_open(2, pos, -5.5, -6.0, 4, C)
  out, commands = np.zeros(4), []
  for _ in range(25):
    p, v, h = true_state(env)
    get_open_command(2, p, v, h[1], -5.5, -6.0, 4, C, out)
    commands.append(out[0])
    send(env, 1, out)
  p, h = env.physics.positions(), env.physics.headings()
  assert np.hypot(*(p[2] - point)) <= C["getopen_face_range"]
  # There it turns to the ball every cycle (turnBodyToPoint), however small the angle.
  assert DASH in commands and commands[-3:] == [TURN] * 3
  face = math.atan2(p[0, 1] - p[2, 1], p[0, 0] - p[2, 0])
  assert abs(math.remainder(h[1] - face, 2 * math.pi)) <= 1e-6
