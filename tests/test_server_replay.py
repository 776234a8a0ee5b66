"""Our team against the real soccer server's players, state by state.

`tests/data/server_fullstate_hand2005.npz` is an extract of a game log of rcssserver 19 with
the keepaway framework's players (3v2 on 20 m, `fullstate` for both sides with the
framework's "opp has it" rule added, the 2005 hand-coded keepers, the era's settings:
no kick noise, ball speed 2.7, player speed 1.0, full-power backward dashes): 20 episodes,
every object's state and every player's command counts each cycle (see README, "Beside
the real soccer server").  Put in each of those states, our players must send the
command the framework's sent, and the kicks and turns must match.  The thresholds are a
little below what the replay of 400 such episodes measures (README).
"""

import json
import pathlib
import subprocess
import sys

import numpy as np
import pytest

from keepaway_mj.decisions import pass_evaluation
from keepaway_mj.experiments import server_replay

ROOT = pathlib.Path(__file__).resolve().parents[1]
EXTRACT = ROOT / "tests" / "data" / "server_fullstate_hand2005.npz"
# The physics in `params` under which the thresholds were measured: the server's, as shipped.
PHYSICS = ROOT / "tests" / "data" / "server_fullstate_hand2005.physics.json"


@pytest.fixture(scope="module")
def replayed():
  # The server played the extract by its physics: with other physics in `params` our players
  # foresee another game than its players did, and there is nothing to compare.
  changes = pass_evaluation.physics_changes(json.loads(PHYSICS.read_text()))
  if changes:
    pytest.skip("params are not the physics the server's game was played by: " + "; ".join(changes))
  return server_replay.replay(server_replay.load(EXTRACT), "hand-2005")


# The extract gives 99.7% for the keepers' GoToBall and 100.0% for the rest (0.3.0); 0.2.0's
# skills gave 96.5% for GetOpen and 99.1–99.4% for the two GoToBalls.
AGREEMENT_FLOORS = [("keeper HoldBall", 0.995), ("keeper PassBall", 0.995),
                    ("keeper GoToBall", 0.99), ("keeper GetOpen", 0.995), ("taker GoToBall", 0.995)]


@pytest.mark.parametrize("skill,floor", AGREEMENT_FLOORS)
def test_our_players_send_the_framework_players_commands(replayed, skill, floor):
  cycles, share = replayed["agreement"][skill]
  assert cycles >= 200 and share >= floor, (skill, cycles, share)


def test_turns_dashes_and_kicks_match_the_servers(replayed):
  # The turn noise is uniform ±10%: the server's turn over ours has median 1 and 5–95% within
  # it.  Dashes: the median difference within 2 power units (the movement noise spreads the
  # estimate).  Kicks: the ball leaves as ours would send it, to the ball noise.
  lo, mid, hi = replayed["turn_ratio"][0]
  assert abs(mid - 1.0) < 0.01 and lo > 0.88 and hi < 1.12
  assert abs(replayed["dash_power"][0][1]) < 2.0
  assert replayed["kick_error"][0][1] < 0.02


def test_a_bad_extract_is_a_clear_error(tmp_path):
  bad = tmp_path / "bad.npz"
  bad.write_bytes(b"not an npz")
  with pytest.raises(ValueError, match="bad.npz"):
    server_replay.load(bad)
  with pytest.raises(ValueError, match="no such file"):
    server_replay.load(tmp_path / "missing.npz")
  wrong = tmp_path / "wrong.npz"
  np.savez(wrong, cycle=np.arange(3), episode=np.zeros(3), ball=np.zeros((3, 4)),
           players=np.zeros((3, 4, 6)), counts=np.zeros((3, 5, 3)))
  with pytest.raises(ValueError, match="players has shape"):
    server_replay.load(wrong)


def show_line(t):
  """A version-5 show line of cycle t: ball, three keepers, two takers; counts t, t+1, t+2."""
  players = [("l", 1, -5, -5, 10), ("l", 2, 5, -5, 20), ("l", 3, 5, 5, 30), ("r", 1, -5, 5, 40),
             ("r", 2, -6, 6, 50)]
  return (f"(show {t} ((b) 1.5 -2 0.5 0.25) " + " ".join(
      f"(({side} {n}) 0 0x1 {x} {y} 0.1 -0.2 {body} 30 (v h 360) (s 8000 1 1 -1) "
      f"(c {t} {t + 1} {t + 2} 0 0 0 0 0 0 0 0))" for side, n, x, y, body in players) + ")\n")


def test_the_game_log_reader_reads_show_lines_of_the_episodes(tmp_path):
  rcg, kwy = tmp_path / "game.rcg", tmp_path / "ka.kwy"
  rcg.write_text("ULG5\n" + "".join(show_line(t) for t in range(1, 12)))
  kwy.write_text("# header\n1\t1\t3\t2\to\n2\t3\t8\t5\tt\n3\t8\t30\t22\to\n")
  data = server_replay.read_game_log(rcg, kwy, 2)
  # The first episode is skipped; the next two run over cycles 3–8 and 8–30 (the log ends at 11).
  np.testing.assert_array_equal(data["cycle"], np.arange(3, 12))
  np.testing.assert_array_equal(data["episode"], [0] * 6 + [1] * 3)
  np.testing.assert_allclose(data["ball"][0], [1.5, -2.0, 0.5, 0.25])
  np.testing.assert_allclose(data["players"][0, 3], [-5, 5, 0.1, -0.2, 40, 30])
  np.testing.assert_array_equal(data["counts"][0, 0], [3, 4, 5])
  out = tmp_path / "extract.npz"
  server_replay.save(out, data)
  back = server_replay.load(out)
  np.testing.assert_array_equal(back["players"], data["players"])


def test_the_script_reports_a_bad_file_without_a_traceback(tmp_path):
  bad = tmp_path / "bad.npz"
  bad.write_bytes(b"x")
  r = subprocess.run([sys.executable, str(ROOT / "scripts" / "replay_server_log.py"), "--extract",
                      str(bad)], capture_output=True, text=True, cwd=ROOT)
  assert r.returncode != 0 and r.stderr.startswith("error:") and "Traceback" not in r.stderr


@pytest.mark.parametrize("cut", [100, 30_000, 400_000])
def test_the_script_reports_a_truncated_extract_without_a_traceback(tmp_path, cut):
  whole = (ROOT / "tests" / "data" / "server_fullstate_hand2005.npz").read_bytes()
  bad = tmp_path / "cut.npz"
  bad.write_bytes(whole[:cut])
  r = subprocess.run([sys.executable, str(ROOT / "scripts" / "replay_server_log.py"), "--extract",
                      str(bad)], capture_output=True, text=True, cwd=ROOT)
  assert r.returncode == 2 and "Traceback" not in r.stderr, r.stderr
  assert r.stderr == f"error: {bad} is not a replay extract, or is truncated (File is not a zip " \
      "file)\n"
