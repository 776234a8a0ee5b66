"""Ours beside the real soccer server, run by `keepaway-mj conformance` and the server replay.

Skipped, with the reason, where the server cannot be built (`server_bin` in conftest.py).
The server is not seeded (it seeds itself from the clock), so its side differs from run to
run; the bounds below hold for any run within its interval.
"""

import json
import pathlib
import subprocess
import sys

import pytest

from keepaway_mj.experiments import conformance, server_replay
from test_server_replay import AGREEMENT_FLOORS

pytestmark = pytest.mark.server
ROOT = pathlib.Path(__file__).resolve().parents[1]
EPISODES = 300
# Ours costs seconds, the server minutes: more of ours, so that the interval of the row is the
# server's.  (At 300 a side, our seed-0 Always Hold happens to sit low, 2.80 s against 2.86 s
# over 2,000 episodes.)
OURS_EPISODES = 2000


@pytest.fixture(scope="module")
def quantised(server_bin, tmp_path_factory):
  config = conformance.ConformanceConfig(policy=("hold", "random"), vision="quantised",
                                         episodes=EPISODES, ours_episodes=OURS_EPISODES,
                                         out=str(tmp_path_factory.mktemp("c")),
                                         server_bin=server_bin, server_timeout=900.0)
  return config, conformance.run(config)


def test_always_hold_is_near_the_servers(quantised):
  # With quantised vision ours plays Always Hold in 2.98 ± 0.05 s over these 2,000 episodes
  # (0.8.0), the server 2.97 ± 0.04 s over its six runs of 2026-12-24 (3,300 episodes); but
  # its runs of 300–600 episodes range over 2.92–3.07 s, and a CI run of 300 gave 3.13 s, so
  # an interval test on 300 would fail now and then (`test_benchmarks` holds ours to the
  # pooled interval).  This bound catches a game that drifts from the server's.
  _, result = quantised
  row = result["rows"]["hold"]
  assert row["ours"]["episodes"] == OURS_EPISODES and row["server"]["episodes"] == EPISODES
  assert abs(row["ours_over_server"] - 1) < 0.08, row


def test_random_is_near_the_servers(quantised):
  # With quantised vision ours plays Random in 5.47 ± 0.08 s over these 2,000 episodes (0.8.0;
  # 5.34 s over 4 seeds), the server 5.35 ± 0.06 s pooled (3,200 episodes); a run of 300 of
  # the server's varies by about ±0.2 s.  This bound catches a game that drifts from it.
  _, result = quantised
  assert abs(result["rows"]["random"]["ours_over_server"] - 1) < 0.08, result["rows"]["random"]


def test_conformance_writes_its_table_and_conditions(quantised):
  config, result = quantised
  out = pathlib.Path(config.out)
  assert json.loads((out / "conformance.json").read_text())["rows"].keys() == {"hold", "random"}
  table = (out / "conformance.md").read_text()
  assert "Always Hold" in table and "Random" in table and "Welch p" in table
  assert (out / "histograms.png").stat().st_size > 10_000
  cond = result["conditions"]
  assert sum(cond["rejected_commands"].values()) == 0
  assert cond["server_build"]["key"] and cond["server_command"]


@pytest.fixture(scope="module")
def fresh_replay(server_bin, tmp_path_factory):
  """Our team in the states of a game log the server makes now (fullstate, 2005 hand-coded)."""
  out = tmp_path_factory.mktemp("log")
  run = subprocess.run([sys.executable, str(ROOT / "server" / "run.py"), "--policy", "hand",
                        "--vision", "full", "--episodes", "25", "--game-log", "--out", str(out),
                        "--bin", server_bin, "--timeout", "900"], capture_output=True, text=True)
  assert run.returncode == 0, run.stderr[-2000:]
  data = server_replay.read_game_log(out / "keepaway.rcg", out / "keepaway.kwy", 20)
  return server_replay.replay(data, "hand-2005")


@pytest.mark.parametrize("skill,floor", AGREEMENT_FLOORS)
def test_a_fresh_server_log_replays_as_the_shipped_extract(fresh_replay, skill, floor):
  # The shipped extract's floors, on a log made by this build of the server.
  cycles, share = fresh_replay["agreement"][skill]
  assert cycles >= 200 and share >= floor, (skill, cycles, share)
