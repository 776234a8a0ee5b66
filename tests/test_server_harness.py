"""The real soccer server beside the project (server/): a short game of Always Hold.

Needs the binaries of `bash server/build.sh` (rcssserver 19.0.0 and the keepaway framework's
player, built from their tarballs outside the clone, about 7 minutes on 2 cores).  Skipped,
with the reason, when they are not built; `KEEPAWAY_MJ_BUILD_SERVER=1` makes the test build
them first.  Run only these with `pytest -m server`.
"""

import json
import os
import subprocess
import sys

import pytest

from keepaway_mj.experiments import reference

pytestmark = pytest.mark.server

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD = os.path.join(REPO, "server", "build.sh")
RUN = os.path.join(REPO, "server", "run.py")


def _bin_dir():
  if os.environ.get("KEEPAWAY_MJ_RCSS_BIN"):
    return os.environ["KEEPAWAY_MJ_RCSS_BIN"]
  where = subprocess.run(["bash", BUILD, "--where"], capture_output=True, text=True)
  if where.returncode == 0:
    return where.stdout.strip().splitlines()[-1]
  if os.environ.get("KEEPAWAY_MJ_BUILD_SERVER") == "1":
    build = subprocess.run(["bash", BUILD], capture_output=True, text=True)
    if build.returncode == 0:
      return build.stdout.strip().splitlines()[-1]
    pytest.skip(f"server/build.sh failed: {(build.stderr or build.stdout)[-500:]}")
  pytest.skip(f"the soccer server is not built ({where.stderr.strip()}); "
              "build it with `bash server/build.sh` or set KEEPAWAY_MJ_BUILD_SERVER=1")


@pytest.fixture(scope="module")
def hold_game(tmp_path_factory):
  """20 episodes of Always Hold with quantised vision in the server."""
  bindir = _bin_dir()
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
  durations, reasons = reference.read_kwy(out / "keepaway.kwy")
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
