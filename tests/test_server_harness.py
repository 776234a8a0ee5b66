"""The real soccer server beside the project (server/): a short game of Always Hold.

Needs the binaries of `bash server/build.sh` (rcssserver 19.0.0 and the keepaway framework's
player, built from their tarballs outside the clone): the `server_bin` fixture builds them on
first use where the tarballs are (`../shared/rcss`), and skips with the reason elsewhere.
Run only these with `pytest -m server`.
"""

import json
import os
import subprocess
import sys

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
