"""The real soccer server beside the project (server/): a short game of Always Hold.

Needs the binaries of `bash server/build.sh` (rcssserver 19.0.0 and the keepaway framework's
player, built from their tarballs outside the clone): the `server_bin` fixture builds them on
first use where the tarballs are (`../shared/rcss`), and skips with the reason elsewhere.
Run only these with `pytest -m server`.
"""

import json
import math
import os
import re
import subprocess
import sys

import numpy as np
import pytest

from keepaway_mj.records import kwy

pytestmark = pytest.mark.server

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RUN = os.path.join(REPO, "server", "run.py")


@pytest.fixture(scope="module")
def hold_game(tmp_path_factory, server_bin):
  """20 episodes of Always Hold with quantised vision in the server."""
  bindir = server_bin
  out = tmp_path_factory.mktemp("server_hold")
  r = subprocess.run([sys.executable, RUN, "--policy", "hold", "--vision", "quantised",
                      "--episodes", "20", "--out", str(out), "--bin", bindir, "--timeout", "300"],
                     capture_output=True, text=True)
  assert r.returncode == 0, r.stdout + r.stderr
  with open(out / "run.json") as f:
    return out, json.load(f)


def test_kwy_parses_and_is_always_hold(hold_game):
  """The .kwy reads with the project's reader, holds exactly 20 episodes, and their mean lies
  in a broad range around the server's Always Hold (2.89 s over 2,000 episodes)."""
  out, run = hold_game
  durations, reasons = kwy.read(out / "keepaway.kwy")
  assert len(durations) == 20
  assert set(reasons) <= {"taken", "out"}
  mean = sum(durations) / len(durations)
  assert 1.5 < mean < 6.0, mean
  assert run["summary"]["mean_s"] == pytest.approx(mean)
  assert run["kwy_header"] == {"keepers": 3, "takers": 2}


def test_no_command_rejected_and_loopback_only(hold_game):
  """With the say-buffer patch the server rejects no command, and every socket of the game's
  processes is on 127.0.0.1."""
  _, run = hold_game
  assert run["rejected_commands"] == 0, run["rejected_by_player"]
  if run["loopback"]["ok"] is not None:
    assert run["loopback"]["ok"], run["loopback"]["sockets"]
    assert len(run["loopback"]["sockets"]) >= 6      # the server's 3 + 5 clients' at least


def test_the_cone_is_the_servers_own_90_degrees(tmp_path, server_bin):
  """`--vision limited` plays the server's 90° cone (visible_angle=90, quantised sees) to its
  end; the reference's 360° stays for the other visions."""
  r = subprocess.run([sys.executable, RUN, "--policy", "hold", "--vision", "limited",
                      "--episodes", "5", "--out", str(tmp_path), "--bin", server_bin,
                      "--timeout", "300"], capture_output=True, text=True)
  assert r.returncode == 0, r.stdout + r.stderr
  with open(tmp_path / "run.json") as f:
    run = json.load(f)
  options = [a for a in run["server_command"] if a.startswith("server::")]
  assert "server::visible_angle=90" in options and "server::visible_angle=360" not in options
  assert not any(a.startswith("server::fullstate") for a in options)
  assert len(kwy.read(tmp_path / "keepaway.kwy")[0]) == 5


@pytest.fixture(scope="module")
def logged_game(tmp_path_factory, server_bin):
  """5 episodes of Always Hold with quantised vision, with the game log and every player's
  log of the server's messages and of its hold kicks (`--player-log`, level 101 added)."""
  out = tmp_path_factory.mktemp("server_logged")
  r = subprocess.run([sys.executable, RUN, "--policy", "hold", "--vision", "quantised",
                      "--episodes", "5", "--out", str(out), "--bin", server_bin, "--timeout",
                      "300", "--game-log", "--player-log", str(out / "msg"),
                      "--player-log-levels", "1,101,458"],
                     capture_output=True, text=True)
  assert r.returncode == 0, r.stdout + r.stderr
  with open(out / "run.json") as f:
    return out, json.load(f)


def test_player_log_holds_each_players_messages(logged_game):
  """Each player's file holds the server's init (its side and number: keepers on the left,
  takers on the right), a sense_body and a see every cycle or two."""
  out, run = logged_game
  assert run["player_log"] == str(out / "msg")
  players = set()
  for name in ("keeper1", "keeper2", "keeper3", "taker1", "taker2"):
    with open(out / "msg" / f"{name}.msg", errors="replace") as f:
      text = f.read()
    init = re.search(r"\(init ([lr]) (\d+) ", text)
    assert init and init.group(1) == ("l" if name.startswith("keeper") else "r"), name
    players.add((init.group(1), int(init.group(2))))
    senses, sees = text.count("(sense_body "), text.count("(see ")
    assert senses > 100 and 0.5 * senses < sees < 0.8 * senses, (name, senses, sees)
  assert players == {("l", 1), ("l", 2), ("l", 3), ("r", 1), ("r", 2)}


def test_player_log_levels_add_the_hold_kicks(logged_game, tmp_path):
  """Level 101: every hold kick with the ball it believed, `(kick P A), vecDesired (X,Y) ANG
  posDes(X,Y)`; Always Hold's keepers make them.  Levels without 1 and 458 are refused."""
  out, _ = logged_game
  kicks = sum(len(re.findall(r"^ *\d+: \(kick [-\d.]+ [-\d.]+\), vecDesired",
                             (out / "msg" / f"keeper{k}.msg").read_text(errors="replace"), re.M))
              for k in (1, 2, 3))
  assert kicks > 20, kicks
  r = subprocess.run([sys.executable, RUN, "--policy", "hold", "--episodes", "1", "--out",
                      str(tmp_path), "--player-log", str(tmp_path / "m"),
                      "--player-log-levels", "101"], capture_output=True, text=True)
  assert r.returncode == 2 and "1 and 458" in r.stderr, r.stderr
  assert not (tmp_path / "m").exists()


def test_player_log_sees_match_the_game_log(logged_game):
  """The logged sees, read as our world model reads them, put the ball where the game log
  has it (a see stamped t is the state of show t; a cycle off gives about 1.3 m)."""
  from keepaway_mj.experiments import see_replay
  out, _ = logged_game
  data = see_replay.read(out / "keepaway.rcg", out / "keepaway.kwy", out / "msg", 4)
  errors = []
  for i, k in zip(*np.nonzero(~np.isnan(data["see"][:, :, 0, 0]))):
    me = data["players"][i, k]
    a = math.radians(me[4] + me[5] + data["see"][i, k, 0, 1])
    d = data["see"][i, k, 0, 0]
    errors.append(math.hypot(me[0] + d * math.cos(a) - data["ball"][i, 0],
                             me[1] + d * math.sin(a) - data["ball"][i, 1]))
  assert len(errors) > 200 and np.median(errors) < 0.6, (len(errors), np.median(errors))


def test_each_team_sees_on_its_own_clock_as_in_the_reference(logged_game):
  """A fresh game's see timing is the reference's: the three keepers' sees come in the same
  cycles, the two takers' in the same cycles, the teams interleaved as in the shipped
  see-replay extract, whose pattern our quantised vision is tested to give (test_vision).
  rcssserver-see-clock-per-team.patch pins it: unpatched, a taker that connected a cycle
  late (5 of 12 runs with four busy loops here) saw on the keepers' clock."""
  from keepaway_mj.experiments import see_replay
  out, run = logged_game
  # Episodes 2-4 of 5: the first began before the players were ready, and the players'
  # logs of the last may be cut where the run froze them.
  data = see_replay.read(out / "keepaway.rcg", out / "keepaway.kwy", out / "msg", 3)
  # A player that misses a cycle (a few in 10,000 here) can get that cycle's see before its
  # think: allow for one such cycle in each cycle class.
  clocks = see_replay.see_clocks(data, min_cycles=15, agree=0.9)
  reference = see_replay.see_clocks(
      see_replay.load(os.path.join(REPO, "tests", "data", "server_quantised_hand2005_sees.npz")),
      min_cycles=100)
  assert (see_replay.clock_rotations(clocks) == see_replay.clock_rotations(reference)), (
      clocks.T.tolist(), reference.T.tolist(), run["connected_s"])
