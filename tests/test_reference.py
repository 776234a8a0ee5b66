"""The framework's winsum windows and .kwy logs, as our comparison with its run reads them."""

import math
import pathlib
import subprocess
import sys

import pytest

from keepaway_mj.experiments import reference
from keepaway_mj.records import kwy

SCRIPT = pathlib.Path(__file__).parents[1] / "scripts" / "framework_reference.py"


def test_winsum_windows_end_hours_after_the_first_window():
  # 1,000 episodes of 3.6 s fill the first hour; then 36 s episodes, 100 an hour.
  d = [3.6] * 1000 + [36.0] * 1000
  w = reference.winsum(d, hours=(0, 1, 3))
  assert w[0] == pytest.approx(3.6)
  # One hour after the first window: its last 100 episodes are the 36 s ones.
  assert w[1] == pytest.approx((900 * 3.6 + 100 * 36.0) / 1000)
  assert w[3] == pytest.approx((700 * 3.6 + 300 * 36.0) / 1000)
  assert 20 not in reference.winsum(d, hours=(20,))        # past the curve's end


def test_winsum_needs_a_whole_window():
  with pytest.raises(ValueError, match="shorter than the 1000-episode window"):
    reference.winsum([5.0] * 999)


def test_taken_share_reads_the_same_window():
  d = [3.6] * 1000 + [36.0] * 1000
  reasons = ["out"] * 1000 + ["taken"] * 1000
  assert reference.taken_share(reasons, d) == 0.0
  assert reference.taken_share(reasons, d, hours=1) == pytest.approx(0.1)
  assert math.isnan(reference.taken_share(reasons, d, hours=20))      # past the curve's end


def test_read_kwy_takes_the_server_log_and_ours(tmp_path):
  server = tmp_path / "server.kwy"
  server.write_text("# Keepers: 3\n1\t0\t2\t2\to\n2\t2\t28\t26\tt\n")
  assert kwy.read(server) == ([0.2, 2.6], ["out", "taken"])
  ours = tmp_path / "ours.kwy"
  ours.write_text("# episode start_cycle end_cycle duration_s end_reason\n0 0 31 3.1 taken\n")
  assert kwy.read(ours) == ([3.1], ["taken"])
  bad = tmp_path / "bad.kwy"
  bad.write_text("1 0 2 2 x\n")
  with pytest.raises(ValueError, match="bad.kwy:1 is not a .kwy episode line"):
    kwy.read(bad)


BAD_LOGS = {
    "nan": ("1 0 20 nan taken\n", "k.kwy:1 has a duration (nan) that is not a finite number"),
    "inf": ("1\t0\t20\tinf\tt\n", "k.kwy:1 has a duration (inf) that is not a finite number"),
    "negative": ("1 0 20 2.0 taken\n2 20 40 -2 out\n", "k.kwy:2 has a duration (-2) that is "
                 "not within its cycles 20 to 40"),
    "1e308": ("1 0 20 1e308 taken\n", "k.kwy:1 has a duration (1e308) that is not within"),
    "longer than its cycles": ("1\t0\t20\t21\tt\n", "k.kwy:1 has a duration (21)"),
    "cycles backwards": ("1 20 0 2.0 taken\n", "k.kwy:1 has its cycles out of order"),
    "ours after the server's": ("1\t0\t20\t20\tt\n2 20 40 2.0 taken\n",
                                "k.kwy:2 is a line of ours (duration in s) after the server's"),
    "the server's after ours": ("1 0 20 2.0 taken\n2\t20\t40\t20\to\n",
                                "k.kwy:2 is a server line (duration in cycles) after lines of"),
    "a 50 MB line": ("x" * 50_000_000 + "\n", "k.kwy:1 is not a .kwy episode line: '"
                     + "x" * 80 + "'... (50,000,000 characters)\n"),
    "binary": (b"PK\x03\x04\x14\x00\xff\xfe", "k.kwy is not a .kwy log: it is not text"),
    "nul bytes": (b"1 0 20 2.0 taken\n\x00\x00\x00\n", "k.kwy:2 holds binary data"),
}


@pytest.mark.parametrize("log", BAD_LOGS)
def test_kwy_summary_names_the_file_and_line_of_a_bad_duration_or_file(tmp_path, log):
  content, message = BAD_LOGS[log]
  path = tmp_path / "k.kwy"
  (path.write_bytes if isinstance(content, bytes) else path.write_text)(content)
  run = subprocess.run([sys.executable, str(SUMMARY), str(path)], capture_output=True, text=True)
  assert run.returncode == 2 and "Traceback" not in run.stderr, run.stderr[:1000]
  assert message in run.stderr and len(run.stderr) < 400, run.stderr[:1000]


def test_the_script_sets_a_run_beside_the_framework(tmp_path):
  # A run's curve.csv, as a learning run writes it: 2,000 episodes, the second 1,000 longer.
  run = tmp_path / "sweep" / "setting" / "seed_0"
  run.mkdir(parents=True)
  rows = [(e, 0.0, 3.6 if e < 1000 else 36.0, "taken" if e < 500 else "out") for e in range(2000)]
  run.joinpath("curve.csv").write_text(
      "episode,sim_hours,duration_s,end_reason\n" + "".join(f"{e},{h},{d},{r}\n" for e, h, d, r in rows))
  (run / "greedy").mkdir()
  out = subprocess.run([sys.executable, str(SCRIPT), str(tmp_path / "sweep")], capture_output=True,
                       text=True, check=True).stdout
  ours = next(line for line in out.splitlines() if line.startswith("| ours"))
  cells = [c.strip() for c in ours.strip("|").split("|")]
  assert cells[0] == "ours (1 run)"
  assert cells[1] == "3.60 s"                                   # the first window
  assert cells[2] == f"{(700 * 3.6 + 300 * 36.0) / 1000:.2f} s"  # 3 h after it
  assert cells[7] == "3.60 s" and cells[8] == "50%"             # first 500; taken in the first 1,000
  assert "| framework (tools/example.kwy) | 7.02 s |" in out


SUMMARY = pathlib.Path(__file__).parents[1] / "scripts" / "kwy_summary.py"


def test_kwy_summary_reads_server_and_our_logs_alike(tmp_path):
  # The server counts cycles: 20, 40 and 60 cycles are 2, 4 and 6 s; two of three taken.
  server = tmp_path / "server.kwy"
  server.write_text("# Keepers: 3\n1\t0\t20\t20\tt\n2\t20\t60\t40\to\n3\t60\t120\t60\tt\n")
  ours = tmp_path / "ours.kwy"
  ours.write_text("# episode start_cycle end_cycle duration_s end_reason\n"
                  "0 0 20 2.0 taken\n1 20 60 4.0 out\n2 60 120 6.0 taken\n")
  out = subprocess.run([sys.executable, str(SUMMARY), str(server), str(ours)], capture_output=True,
                       text=True, check=True).stdout
  half = 1.96 * 2.0 / math.sqrt(3)           # the benchmarks' interval: 1.96 · sd / √n, sd = 2 s
  for path in (server, ours):
    row = next(line for line in out.splitlines() if line.startswith(f"| {path} "))
    assert [c.strip() for c in row.strip("|").split("|")][1:] == [
        "3", f"4.00 ± {half:.2f} s", "4.00 s", "67%"]


def test_kwy_summary_refuses_a_broken_log(tmp_path):
  bad = tmp_path / "bad.kwy"
  bad.write_text("1 0 20 20 t\nnot an episode\n")
  empty = tmp_path / "empty.kwy"
  empty.write_text("# Keepers: 3\n")
  for path, message in ((bad, "bad.kwy:2 is not a .kwy episode line"), (empty, "holds no episodes"),
                        (tmp_path / "missing.kwy", "missing.kwy")):
    run = subprocess.run([sys.executable, str(SUMMARY), str(path)], capture_output=True, text=True)
    assert run.returncode != 0 and message in run.stderr and "Traceback" not in run.stderr
