"""Sweeps: statistics by hand, grids, a small sweep, skipping and resuming, lost workers, engines."""

import dataclasses
import json
import math
import os
import pathlib
import re
import shutil
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

from keepaway_mj import seeding
from keepaway_mj.experiments import engines, learning, statistics, sweep
from keepaway_mj.experiments.sweep import grid, jobs, report
from keepaway_mj.records import curve

SMALL = dict(grid=("alpha=0.125,0.25",), seeds=2, hours=0.03, bench_episodes=20,
             greedy_episodes=10)
# Student's t quantiles t(0.975, df) from the printed tables.
T975 = {1: 12.7062, 2: 4.3027, 4: 2.7764}


class Hours:
  """A progress bar that only adds up the hours it is given."""

  def __init__(self):
    self.n = 0.0

  def update(self, hours):
    self.n += hours


def test_mean_interval_is_students_t():
  mean, half = statistics.mean_interval([1, 2, 3, 4, 5])
  assert mean == 3
  assert half == pytest.approx(T975[4] * math.sqrt(2.5) / math.sqrt(5), rel=1e-4)
  assert statistics.mean_interval([7.0])[0] == 7.0 and math.isnan(statistics.mean_interval([7])[1])


def test_welch_matches_the_closed_form_with_two_degrees_of_freedom():
  # Two samples of two with equal spread: Welch's df is exactly 2, where Student's t has
  # the closed form P(T > t) = 1/2 − t / (2 √(2 + t²)).
  result = statistics.welch([0, 2], [4, 6])
  t = -4 / math.sqrt(2)
  assert result["t"] == pytest.approx(t) and result["df"] == pytest.approx(2)
  assert result["p"] == pytest.approx(2 * (0.5 - abs(t) / (2 * math.sqrt(2 + t * t))), rel=1e-9)


def test_welch_matches_a_hand_computation_with_unequal_variances():
  a, b = [12.1, 13.4, 12.9, 14.0], [8.8, 8.9, 9.1, 8.6, 9.0]
  va = sum((x - sum(a) / 4) ** 2 for x in a) / 3 / 4
  vb = sum((x - sum(b) / 5) ** 2 for x in b) / 4 / 5
  t = (sum(a) / 4 - sum(b) / 5) / math.sqrt(va + vb)
  df = (va + vb) ** 2 / (va ** 2 / 3 + vb ** 2 / 4)

  def density(x):     # Student's t density, from the gamma function alone
    return math.exp(math.lgamma((df + 1) / 2) - math.lgamma(df / 2)) / math.sqrt(df * math.pi) * \
        (1 + x * x / df) ** (-(df + 1) / 2)

  # P(|T| > t) by Simpson's rule on u = 1/x over (0, 1/t]: smooth and finite.
  n, top = 2000, 1 / t
  h = top / n
  f = [density(1 / u) / u ** 2 if u > 0 else 0.0 for u in (i * h for i in range(n + 1))]
  p = 2 * h / 3 * (f[0] + f[-1] + 4 * sum(f[1:-1:2]) + 2 * sum(f[2:-1:2]))
  result = statistics.welch(a, b)
  assert result["t"] == pytest.approx(t) and result["df"] == pytest.approx(df)
  assert result["p"] == pytest.approx(p, rel=1e-6) and 0.001 < result["p"] < 0.002


def test_band_is_the_pointwise_t_interval_and_nan_where_a_run_has_none():
  mean, half = statistics.band([[1.0, 2.0, math.nan], [3.0, 2.0, 1.0]], [0, 1, 2])
  assert list(mean[:2]) == [2.0, 2.0] and math.isnan(mean[2])
  assert half[0] == pytest.approx(T975[1] * math.sqrt(2) / math.sqrt(2), rel=1e-4)
  assert half[1] == 0
  assert statistics.format_p(0.0004) == "< 0.001" and statistics.format_p(0.0234) == "0.023"


def test_a_grid_is_every_combination_named_from_its_values():
  settings = grid.settings(["alpha=0.125,0.25", "learner=q,sarsa", "memory=4096"])
  assert list(settings) == ["alpha_0.125-learner_q-memory_4096", "alpha_0.125-learner_sarsa-memory_4096",
                            "alpha_0.25-learner_q-memory_4096", "alpha_0.25-learner_sarsa-memory_4096"]
  assert settings["alpha_0.25-learner_sarsa-memory_4096"] == {"alpha": 0.25, "learner": "sarsa",
                                                              "memory": 4096}
  assert grid.settings([]) == {"base": {}}
  games = grid.settings(["keepers+takers+region=4+3+25,5+4+30", "learner=q"])
  assert games == {"keepers_4-takers_3-region_25-learner_q": dict(keepers=4, takers=3, region=25.0,
                                                                  learner="q"),
                   "keepers_5-takers_4-region_30-learner_q": dict(keepers=5, takers=4, region=30.0,
                                                                  learner="q")}


@pytest.mark.parametrize("items,word", [
    (["bogus=1"], "unknown learn setting 'bogus'"), (["seed=1,2"], "--seeds"),
    (["hours=1"], "--hours"), (["alpha"], "SETTING=VALUE"), (["alpha="], "SETTING=VALUE"),
    (["memory=lots"], "int"), (["alpha=0.1,0.1"], "repeats"),
    (["alpha=0.1", "alpha=0.2"], "twice"), (["keepers+takers=4+3,5"], "2 values joined by +"),
    (["keepers+keepers=4+4"], "twice")])
def test_a_bad_grid_is_a_clear_error(items, word):
  with pytest.raises(ValueError, match=word):
    grid.settings(items)


def test_the_command_line_repeats_grid_and_takes_the_configs_defaults():
  from keepaway_mj import cli
  _, config = cli.parse(["sweep", "--grid", "alpha=0.125,0.25", "--grid", "learner=q,sarsa"])
  assert config.grid == ("alpha=0.125,0.25", "learner=q,sarsa")
  assert len(grid.settings(config.grid)) == 4
  _, config = cli.parse(["sweep"])
  assert config == sweep.SweepConfig() and config.grid == () and config.engine == "local"
  name, config = cli.parse([])
  assert name == "figure7" and config.seeds == 3 and config.hours == 15.0


@pytest.mark.parametrize("flags,word", [(["--grid", "bogus=1"], "bogus"),
                                        (["--grid", "alpha=3"], "alpha"),
                                        (["--grid", "alpha=1e-320"], "too small"),
                                        (["--grid", "lam=0.5"], "lam"),
                                        (["--address", "auto"], "ray"),
                                        (["--seeds", "0"], "seeds")])
def test_cli_errors_come_before_any_work(tmp_path, flags, word):
  run = subprocess.run([sys.executable, "train.py", "sweep", *flags, "--out", str(tmp_path / "o")],
                       capture_output=True, text=True, cwd=pathlib.Path(__file__).parent.parent)
  assert run.returncode == 2 and word in run.stderr, run.stderr
  assert not (tmp_path / "o").exists()


@pytest.fixture(scope="module")
def small(tmp_path_factory):
  """A sweep of two settings × two seeds, on two local workers."""
  out = tmp_path_factory.mktemp("sweep")
  config = sweep.SweepConfig(**SMALL, out=str(out), workers=2)
  hours = Hours()
  return config, sweep.run(config, progress=hours), hours


def curves(out) -> dict:
  out = pathlib.Path(out)
  return {p.relative_to(out).as_posix(): p.read_bytes() for p in sorted(out.glob("*/seed_*/curve.csv"))}


def test_a_small_sweep_writes_every_run_and_the_summaries(small):
  config, result, hours = small
  out = pathlib.Path(config.out)
  assert set(curves(out)) == {f"alpha_{a}/seed_{k}/curve.csv" for a in ("0.125", "0.25")
                              for k in (0, 1)}
  for k in (0, 1):     # common random numbers: seed k is the same in every setting
    seeds = {json.loads((out / s / f"seed_{k}" / "config.json").read_text())["seed"]
             for s in ("alpha_0.125", "alpha_0.25")}
    assert seeds == {seeding.derive(0, "sweep", k)}
    assert (out / f"benchmarks/3v2_20m_full/hand/seed_{k}/summary.json").exists()
  assert hours.n == pytest.approx(4 * 0.03)
  for name in ("summary.csv", "summary.md", "seeds.csv", "sweep.json"):
    assert (out / name).exists(), name
  assert (out / "curves.png").read_bytes()[:4] == b"\x89PNG"
  assert json.loads((out / "sweep.json").read_text()) == json.loads(json.dumps(result))
  assert len((out / "summary.csv").read_text().splitlines()) == 3
  assert "| α = 1/8 | 2 |" in (out / "summary.md").read_text()


def test_the_summary_is_the_statistics_of_the_runs_files(small):
  config, result, _ = small
  out = pathlib.Path(config.out)
  hand = [json.loads((out / f"benchmarks/3v2_20m_full/hand/seed_{k}/summary.json").read_text())
          ["mean_s"] for k in (0, 1)]
  for row in result["summary"]:
    final = [json.loads((out / row["setting"] / f"seed_{k}/summary.json").read_text())
             ["final_mean_s"] for k in (0, 1)]
    greedy = [json.loads((out / row["setting"] / f"seed_{k}/greedy/summary.json").read_text())
              ["mean_s"] for k in (0, 1)]
    assert row["final_mean"] == pytest.approx(sum(final) / 2)
    assert row["final_ci95"] == pytest.approx(T975[1] * abs(final[0] - final[1]) / 2, rel=1e-4)
    assert row["greedy_mean"] == pytest.approx(sum(greedy) / 2)
    ratios = [f / h for f, h in zip(final, hand)]
    assert row["final_over_hand_mean"] == pytest.approx(sum(ratios) / 2)
    assert row["final_over_hand_ci95"] == pytest.approx(T975[1] * abs(ratios[0] - ratios[1]) / 2,
                                                        rel=1e-4)
    assert row["p_value"] == pytest.approx(statistics.welch(final, hand)["p"])
    assert 0 <= row["p_value"] <= 1


def test_the_text_tables_stay_aligned_with_long_setting_labels(small):
  _, result, _ = small
  long = {**result, "summary": [dict(r, label=r["label"] + ", 2005 tilings, λ = 0.9, ε = 0.05")
                                for r in result["summary"]],
          "seeds": [dict(r, label=r["label"] * 5) for r in result["seeds"]]}
  for text in (report.table(long).splitlines()[:-1], report.seeds_table(long).splitlines()):
    # Cells are padded to their column's width: only one too wide makes its line longer.
    assert len({len(line) for line in text}) == 1, "\n".join(text)


def test_a_rerun_skips_every_finished_run(small):
  config, result, _ = small

  class NoEngine:
    def submit(self, key, job):
      raise AssertionError(f"{job.folder} ran again")

  stamps = {p: p.stat().st_mtime_ns for p in pathlib.Path(config.out).rglob("checkpoint.npz")}
  hours = Hours()
  again = sweep.run(config, progress=hours, engine=NoEngine())
  assert again["summary"] == result["summary"] and hours.n == pytest.approx(4 * 0.03)
  assert stamps == {p: p.stat().st_mtime_ns for p in stamps}


def test_an_interrupted_sweep_resumes_to_the_same_curves_on_one_worker(small, tmp_path):
  config, _, _ = small
  resumed = sweep.SweepConfig(**SMALL, out=str(tmp_path), workers=1)
  job = jobs.plan(resumed, grid.settings(resumed.grid))["alpha_0.25/seed_1"]
  with pytest.raises(KeyboardInterrupt):
    learning.run(job.config, tmp_path / job.folder, interrupt_after=7, checkpoint_every_episodes=5)
  assert len(curve.read(tmp_path / job.folder / "curve.csv")) == 5
  hours = Hours()
  sweep.run(resumed, progress=hours)
  assert curves(tmp_path) == curves(config.out)
  assert hours.n == pytest.approx(4 * 0.03)


def test_a_folder_with_another_runs_checkpoint_is_refused_before_any_work(small, tmp_path):
  config, _, _ = small
  shutil.copytree(pathlib.Path(config.out) / "alpha_0.125", tmp_path / "alpha_0.25")
  with pytest.raises(ValueError, match="other settings"):
    sweep.run(sweep.SweepConfig(**SMALL, out=str(tmp_path)))
  assert not (tmp_path / "alpha_0.125").exists()


def cut_to_one_row(text):
  return "".join(text.splitlines(keepends=True)[:2])


def with_value(key, value):
  return lambda text: json.dumps({**json.loads(text), key: value})


DAMAGED = {
    "garbage": ("alpha_0.125/seed_0/summary.json", lambda t: "\x00\x01 not json", "not JSON"),
    "empty": ("alpha_0.125/seed_1/summary.json", lambda t: "{}", "it lacks 'episodes'"),
    "a list": ("alpha_0.25/seed_0/greedy/summary.json", lambda t: "[1, 2]", "not a JSON object"),
    "text for a number": ("alpha_0.25/seed_1/greedy/summary.json", with_value("mean_s", "x"),
                          "'mean_s' is 'x', not a finite number"),
    "episodes as a float": ("alpha_0.25/seed_1/summary.json", with_value("episodes", 0.5),
                            "'episodes' is 0.5, not a count"),
    "hand-coded mean 0": ("benchmarks/3v2_20m_full/hand/seed_1/summary.json",
                          with_value("mean_s", 0), "'mean_s' is 0, not a positive number"),
    "a curve cut to one row": ("alpha_0.25/seed_0/curve.csv", cut_to_one_row,
                               "is damaged: it has 1 rows"),
}


def files(folder) -> dict:
  return {p: p.read_bytes() for p in pathlib.Path(folder).rglob("*")
          if p.is_file() and p.name != ".lock"}


@pytest.mark.parametrize("damage", DAMAGED)
def test_a_finished_sweeps_damaged_file_is_named_and_changes_nothing(small, tmp_path, damage):
  config, _, _ = small
  shutil.copytree(config.out, tmp_path / "sweep")
  name, change, word = DAMAGED[damage]
  path = tmp_path / "sweep" / name
  path.write_text(change(path.read_text()))
  before = files(tmp_path / "sweep")
  with pytest.raises(ValueError, match=re.escape(str(path)) + ".*" + re.escape(word)):
    sweep.run(dataclasses.replace(config, out=str(tmp_path / "sweep")))
  assert files(tmp_path / "sweep") == before


def test_an_interrupted_sweep_says_how_to_finish_and_exits_130(tmp_path):
  out = tmp_path / "sweep"
  p = subprocess.Popen([sys.executable, "train.py", "sweep", "--grid", "alpha=0.125,0.25",
                        "--seeds", "1", "--hours", "1", "--workers", "2", "--out", str(out)],
                       cwd=pathlib.Path(__file__).parent.parent, stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, text=True, start_new_session=True)
  deadline = time.monotonic() + 240
  while not (out / "alpha_0.125" / "seed_0" / "config.json").exists():
    assert p.poll() is None and time.monotonic() < deadline, p.communicate()
    time.sleep(0.05)
  time.sleep(1.0)
  os.killpg(p.pid, signal.SIGINT)      # as Ctrl-C does: to the workers too
  _, stderr = p.communicate(timeout=120)
  assert p.returncode == 130 and "Traceback" not in stderr, stderr
  assert stderr.strip().splitlines()[-1] == (
      f"interrupted: run the same command again to finish {out} (finished runs are kept, the "
      "others resume from their checkpoints)")


def kill_when_checkpointed(engine, folder):
  """Kills the worker of the job in `folder` once it has a checkpoint; returns the thread."""
  def kill():
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
      pid = next(iter(engine.pids.values()), None)
      if pid is not None and (folder / "checkpoint.npz").exists():
        os.kill(pid, signal.SIGKILL)
        return
      time.sleep(0.01)
  thread = threading.Thread(target=kill, daemon=True)
  thread.start()
  return thread


def lost_worker_run(tmp_path, engine_name):
  """One longer run whose worker is killed after its first checkpoint, and a reference run."""
  # The driver learns the worker's pid at its first poll (up to 0.5 s in): the run must last
  # well beyond that, or the kill can land on an idle worker after the job is done (0.4 h,
  # about a second on an idle machine, once did).
  config = learning.LearnConfig(hours=1.5, seed=11, checkpoint_minutes=0.002)
  job = jobs.LearnJob("run", config, greedy_episodes=5)
  engine = engines.ENGINES[engine_name](tmp_path / "sweep", 1)
  killer = kill_when_checkpointed(engine, tmp_path / "sweep" / "run")
  hours = Hours()
  lost = engines.execute([("run", job)], tmp_path / "sweep", engine, hours)
  killer.join()
  learning.run(config, tmp_path / "reference")
  assert len(lost) == 1 and lost[0]["folder"] == "run" and lost[0]["attempt"] == 1
  assert lost[0]["from_episode"] > 0          # resumed from the checkpoint, not from scratch
  assert (tmp_path / "sweep/run/curve.csv").read_bytes() == \
      (tmp_path / "reference/curve.csv").read_bytes()
  assert (tmp_path / "sweep/run/greedy/summary.json").exists()
  assert hours.n == pytest.approx(config.hours)


def test_a_local_worker_lost_mid_run_is_retried_from_its_checkpoint(tmp_path):
  lost_worker_run(tmp_path, "local")


class Sleeper(engines.Job):
  """A job that plays for `seconds`, its worker's pid in `pid` while it runs (a picklable job)."""

  def __init__(self, folder, seconds):
    self.folder, self.seconds = folder, seconds

  def __call__(self, folder, progress):
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "pid").write_text(str(os.getpid()))
    time.sleep(self.seconds)
    (folder / "pid").unlink()
    (folder / "runs").open("a").write("done\n")


def test_a_lost_local_worker_costs_an_attempt_only_to_the_job_it_ran(tmp_path):
  # Six jobs on two workers; four kills, each of a different running job.  Every kill breaks
  # the pool; if every job on it counted the loss, a job would pass RETRIES and fail the sweep.
  jobs = [(f"j{i}", Sleeper(f"j{i}", 2.0)) for i in range(6)]
  engine = engines.ENGINES["local"](tmp_path, 2)
  killed = []

  def kill():
    deadline = time.monotonic() + 240
    while len(killed) <= engines.RETRIES and time.monotonic() < deadline:
      for key, _ in jobs:
        pid_file = tmp_path / key / "pid"
        if key not in killed and pid_file.exists():
          try:
            pid = int(pid_file.read_text())
          except ValueError:      # caught mid-write
            continue
          try:
            os.kill(pid, signal.SIGKILL)
          except ProcessLookupError:     # a stale file: the pool had already stopped it
            (tmp_path / key / "pid").unlink(missing_ok=True)
            continue
          killed.append(key)
          for other, _ in jobs:        # the pool stops the other worker: its file is stale
            (tmp_path / other / "pid").unlink(missing_ok=True)
          break
      time.sleep(0.05)

  killer = threading.Thread(target=kill, daemon=True)
  killer.start()
  lost = engines.execute(jobs, tmp_path, engine)
  killer.join()
  assert len(killed) == engines.RETRIES + 1
  assert sorted(entry["folder"] for entry in lost) == sorted(killed)
  assert all(entry["attempt"] == 1 for entry in lost)
  for key, _ in jobs:
    assert (tmp_path / key / "runs").read_text() == "done\n", key


# Ray tests last: nothing forks after a Ray instance has started in this process.
@pytest.fixture
def ray():
  return pytest.importorskip("ray")


def test_the_ray_engine_gives_byte_identical_curves(small, tmp_path, ray):
  config, result, _ = small
  on_ray = sweep.run(sweep.SweepConfig(**SMALL, out=str(tmp_path), engine="ray", workers=2))
  assert curves(tmp_path) == curves(config.out)
  assert [r["greedy_mean"] for r in on_ray["summary"]] == [r["greedy_mean"] for r in result["summary"]]
  assert (tmp_path / "summary.csv").read_text() == (pathlib.Path(config.out) / "summary.csv").read_text()


def test_a_ray_worker_lost_mid_run_is_retried_from_its_shipped_checkpoint(tmp_path, ray):
  lost_worker_run(tmp_path, "ray")


def test_each_takers_strategy_gets_its_own_hand_coded_baseline():
  config = sweep.SweepConfig(grid=("takers_strategy=paper-2001,framework-2005",), seeds=1)
  planned = jobs.plan(config, grid.settings(config.grid))
  bench = {j.folder: j.game.takers_strategy for j in planned.values()
           if isinstance(j, jobs.BenchmarkJob)}
  # The default takers keep the folder name sweeps have always used.
  assert bench == {"benchmarks/3v2_20m_full_paper-2001/hand/seed_0": "paper-2001",
                   "benchmarks/3v2_20m_full/hand/seed_0": "framework-2005"}


def test_each_kind_of_job_is_rehearsed_once_here_before_any_worker_starts(tmp_path, monkeypatch):
  """numba's cache is not safe for workers that compile at once (`jobs.rehearse`): every
  kind of job, a setting or a benchmark policy on a task, plays a moment in the driver first,
  before the engine gets its first job."""
  events = []
  def rehearse(job, folder):
    events.append(("rehearse", job.folder))

  for kind in (jobs.LearnJob, jobs.BenchmarkJob):
    monkeypatch.setattr(kind, "rehearse", rehearse)

  class Engine:
    def submit(self, key, job):
      events.append(("submit", job.folder))
      raise RuntimeError("stop here")

  config = sweep.SweepConfig(grid=("keepers+takers+region=3+2+20,4+3+25",), seeds=3,
                             hours=0.03, out=str(tmp_path))
  with pytest.raises(RuntimeError, match="stop here"):
    sweep.run(config, engine=Engine())
  rehearsed = [folder for what, folder in events if what == "rehearse"]
  # Two settings and one benchmark policy on each of their two tasks: four kinds, each once,
  # and all of them before the first job is submitted.
  assert len(rehearsed) == 4 and len({f.split("/seed_")[0] for f in rehearsed}) == 4
  assert events[:4] == [("rehearse", f) for f in rehearsed] and events[4][0] == "submit"


def test_a_progress_bar_says_so_while_the_rehearsal_compiles(tmp_path, monkeypatch):
  """The rehearsal can take half a minute on a cold cache with the bar at 0%: the bar says
  why, and the note is gone when the workers start."""
  events = []
  monkeypatch.setattr(jobs.LearnJob, "rehearse", lambda job, folder: events.append("rehearse"))
  monkeypatch.setattr(jobs.BenchmarkJob, "rehearse", lambda job, folder: events.append("rehearse"))

  class Bar:
    def update(self, hours):
      pass

    def set_postfix_str(self, text):
      events.append(("note", text))

  class Engine:
    def submit(self, key, job):
      events.append("submit")
      raise RuntimeError("stop here")

  config = sweep.SweepConfig(grid=("alpha=0.125",), seeds=1, hours=0.03, out=str(tmp_path))
  with pytest.raises(RuntimeError, match="stop here"):
    sweep.run(config, progress=Bar(), engine=Engine())
  assert events[0][0] == "note" and "rehearsing" in events[0][1]
  assert events[1:3] == ["rehearse", "rehearse"] and events[3:] == [("note", ""), "submit"]


def test_rehearsing_plays_a_moment_of_a_run_and_of_a_benchmark():
  planned = jobs.plan(sweep.SweepConfig(grid=("alpha=0.125",), seeds=2, hours=15.0),
                      {"alpha_0.125": {"alpha": 0.125}})
  kinds = jobs.rehearse(list(planned.items()))
  assert len(kinds) == 2                    # the setting (both seeds) and hand-coded's benchmark
