"""Our world model on the real soccer server's own sees, state by state.

`tests/data/server_quantised_hand2005_sees.npz` is an extract of a game of rcssserver 19 with
the keepaway framework's players under its 360° quantised vision (the reference settings,
hand-coded 2005 keepers; `server/run.py --game-log --player-log`, 2026-12-24): 10 episodes,
each cycle's true state from the game log and each player's see as the server sent it (its
message log), whether it reached the player after its think (so the framework used it a
cycle later), and the framework's own ball velocity after each see (its log level 458).
The bounds are a little outside what this extract gives (in the comments).
"""

import pathlib

import numpy as np
import pytest

from keepaway_mj.experiments import see_replay

ROOT = pathlib.Path(__file__).resolve().parents[1]
EXTRACT = ROOT / "tests" / "data" / "server_quantised_hand2005_sees.npz"


@pytest.fixture(scope="module")
def data():
  return see_replay.load(EXTRACT)


@pytest.fixture(scope="module")
def replayed(data):
  return see_replay.replay(data)


def _median(result, stream, side, quantity):
  v = result[stream]["errors"][side][quantity]
  assert len(v) > 500, (stream, side, quantity, len(v))
  return float(np.median(v)), float(np.percentile(v, 90))


def test_the_server_sees_put_the_ball_and_players_where_they_were(replayed):
  # Extract: keepers' ball 0.209 m median, 1.013 m 90% (half their sees come a cycle late,
  # so a pass is believed still until a teammate's word or a see shows it); takers' 0.165, 0.496; the keepers'
  # teammates 0.400 m and opponents 0.446 m (players move unseen between sees, opponents by
  # the framework's heuristic).
  median, p90 = _median(replayed, "server", "keeper", "ball")
  assert 0.12 < median < 0.25 and p90 < 1.3, (median, p90)
  assert _median(replayed, "server", "taker", "ball")[0] < 0.25
  assert _median(replayed, "server", "keeper", "teammates")[0] < 0.5
  assert _median(replayed, "server", "keeper", "opponents")[0] < 0.5


def test_our_reading_of_the_velocity_is_the_frameworks(replayed):
  # After a see the framework believes the ball's velocity within 0.039 m/cycle (median) and
  # ours, from the same sees, within 0.038 (extract): the same reading of the distance and direction
  # changes, averaged alike with the prediction (0.042 without the averaging).
  ours = _median(replayed, "server", "keeper", "ball_vel_see")[0]
  framework = _median(replayed, "framework", "keeper", "ball_vel_see")[0]
  assert 0.02 < framework < 0.06 and abs(ours - framework) < 0.3 * framework, (ours, framework)


def test_our_vision_reports_velocities_as_the_server_does(replayed):
  # Our quantised vision's sees of the same true states, read by our world model, err on the
  # ball's velocity as the server's own sees do: 0.038 against 0.038 m/cycle (median) after
  # a see, 0.102 against 0.103 (90%; extract).  Before 0.3.0 our vision scaled the true velocity by
  # d_q/d: 0.008 against 0.042 (median, without the averaging).
  for quantity in ("ball_vel_see", "ball_vel"):
    ours = _median(replayed, "ours", "keeper", quantity)
    server = _median(replayed, "server", "keeper", quantity)
    for a, b in zip(ours, server):
      assert abs(a - b) < 0.03 * b, (quantity, ours, server)


def test_a_wrong_parse_shows(data):
  # Directions read with the wrong sign: 6.6 m, not 0.17 m, for the ball in 3 episodes.
  wrong = see_replay.replay(see_replay.first(data, 3), wrong_parse=True)
  assert _median(wrong, "server", "keeper", "ball")[0] > 1.0


@pytest.mark.parametrize("skill,floor", [("keeper HoldBall", 0.95), ("keeper GetOpen", 0.91),
                                         ("keeper GoToBall", 0.89), ("keeper PassBall", 0.95),
                                         ("taker GoToBall", 0.95)])
def test_our_commands_on_the_server_sees(replayed, skill, floor):
  # Extract: 98.1%, 94.8%, 92.0%, 98.2%, 97.6% (under fullstate the replay gives 99.7–100%:
  # here each side's beliefs are its own).
  cycles, share = replayed["server"]["agreement"][skill]
  assert cycles >= 100 and share >= floor, (skill, cycles, share)


def test_the_late_sees_are_why_the_keepers_agree(data, replayed):
  # The sees that reached a keeper after its think, used a cycle later as the framework
  # does: keeper GoToBall agrees 92.0% and PassBall 98.2% (extract, 0.6.0); with every see
  # taken in its own cycle, 88.6% and 92.2% (0.5.0).
  on_time = see_replay.replay(dict(data, see_late=np.zeros_like(data["see_late"])))
  assert data["see_late"][:, :3].mean() > 0.1 and not data["see_late"][:, 3:].any()
  for skill in ("keeper GoToBall", "keeper PassBall"):
    late, now = replayed["server"]["agreement"][skill][1], on_time["server"]["agreement"][skill][1]
    assert late > now + 0.03, (skill, late, now)


def test_a_bad_extract_is_a_clear_error(tmp_path):
  with pytest.raises(ValueError, match="holds no sees"):
    see_replay.load(ROOT / "tests" / "data" / "server_fullstate_hand2005.npz")
  bad = tmp_path / "cut.npz"
  bad.write_bytes(EXTRACT.read_bytes()[:1000])
  with pytest.raises(ValueError):
    see_replay.load(bad)


def test_see_clocks_name_a_player_whose_clock_breaks():
  """`see_clocks` reads one schedule a player all game, and says whose broke: one taker's see
  dropped in a single cycle is enough, unless `agree` allows for it (as a missed cycle needs);
  too few cycles are refused too."""
  data = see_replay.load(EXTRACT)      # a copy: this test changes it
  clocks = see_replay.see_clocks(data, min_cycles=100)
  assert {tuple(r) for r in clocks[:, 3:].T} != {tuple(r) for r in clocks[:, :3].T}
  seen = np.nonzero(~np.isnan(data["see"][:, 4, :, 0]).all(axis=1) & ~data["see_late"][:, 4])[0]
  i = seen[len(seen) // 2]
  data["see"][i, 4] = np.nan
  with pytest.raises(ValueError, match="taker2's sees in cycles %d mod 3" % (data["cycle"][i] % 3)):
    see_replay.see_clocks(data)
  np.testing.assert_array_equal(see_replay.see_clocks(data, agree=0.95), clocks)
  with pytest.raises(ValueError, match="only"):
    see_replay.see_clocks(see_replay.first(data, 1), min_cycles=1000)
