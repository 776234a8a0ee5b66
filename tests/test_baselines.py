"""Deep-RL baselines: without the extra a clear refusal; with it a tiny run on the hours axis,
its table the statistics of its files, a rerun that redoes nothing, and runs that repeat."""

import json
import math
import pathlib
import sys

import pytest

from keepaway_mj import atomic, cli, seeding
from keepaway_mj.experiments import baselines, deep_rl, learning, statistics
from keepaway_mj.experiments.sweep import grid, jobs
from keepaway_mj.play.game import Game
from keepaway_mj.records import curve
from keepaway_mj.records.curve import CYCLES_PER_HOUR

needs_deep = pytest.mark.skipif(not deep_rl.available(), reason="the deep extra (stable-baselines3 "
                                f"and torch) is not installed: {deep_rl.INSTALL}")
TINY = dict(algo="ppo,dqn", learners="q", visions="full", seeds=2, hours=0.02, bench_episodes=5,
            greedy_episodes=4, workers=1)
T975_1 = 12.7062      # Student's t(0.975, 1), from the printed tables


def test_without_the_extra_the_command_names_it_and_writes_nothing(tmp_path, monkeypatch, capsys):
  monkeypatch.setitem(sys.modules, "stable_baselines3", None)     # import fails, as uninstalled
  out = tmp_path / "b"
  with pytest.raises(SystemExit) as stopped:
    cli.main(["baselines", "--hours", "0.01", "--out", str(out)])
  assert stopped.value.code == 2
  assert 'pip install "keepaway-mj[deep]"' in capsys.readouterr().err
  assert not out.exists()


@pytest.mark.parametrize("field, value, word", [
    ("algo", "ppo,a3c", "a3c"), ("algo", "ppo,ppo", "twice"), ("learners", "q,,sarsa", "comma"),
    ("visions", "full,blurry", "blurry"), ("learners", "", "comma")])
def test_a_bad_list_is_named_before_any_work(tmp_path, field, value, word):
  config = baselines.BaselinesConfig(**{field: value}, out=str(tmp_path / "b"))
  with pytest.raises(ValueError, match=word):
    config.check()
  assert not (tmp_path / "b").exists()


def test_every_method_of_a_seed_plays_that_seed_in_the_game_its_learn_run_plays():
  config = baselines.BaselinesConfig(**TINY, out="unused")
  planned = baselines.plan(config)
  assert len(planned) == 2 * (1 + 2 + 1)      # seeds × (q, ppo, dqn, hand-coded)
  for k in range(2):
    seed = grid.run_seed(0, k)
    q, ppo = planned[f"full/q/seed_{k}"], planned[f"full/ppo/seed_{k}"]
    bench = planned[f"benchmarks/3v2_20m_full/hand/seed_{k}"]
    assert q.config == learning.LearnConfig(learner="q", vision="full", hours=0.02, seed=seed)
    assert ppo.seed == bench.seed == seed and ppo.game == bench.game == q.config.game()
    assert ppo.hours == q.hours == 0.02


def test_the_schedules_progress_is_the_fraction_of_simulated_time_played():
  class Clock:
    cycles = 0

  class Algorithm:
    def _update_current_progress_remaining(self, num_timesteps, total_timesteps):
      self._current_progress_remaining = 1.0 - num_timesteps / total_timesteps

  clock = Clock()
  model = deep_rl.on_the_clock(Algorithm, clock, target=400)()
  for cycles, remaining in ((0, 1.0), (100, 0.75), (400, 0.0), (450, 0.0)):
    clock.cycles = cycles
    model._update_current_progress_remaining(10 ** 9, 10 ** 15)    # steps do not count
    assert model._current_progress_remaining == remaining


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
  if not deep_rl.available():
    pytest.skip(f"the deep extra is not installed: {deep_rl.INSTALL}")
  config = baselines.BaselinesConfig(**TINY, out=str(tmp_path_factory.mktemp("baselines")))
  return config, baselines.run(config)


def read(path) -> dict:
  return json.loads(pathlib.Path(path).read_text())


@needs_deep
def test_a_deep_run_ends_after_the_episode_that_reaches_its_hours(tiny):
  config, _ = tiny
  target = round(config.hours * CYCLES_PER_HOUR)
  for algo in ("ppo", "dqn"):
    for k in range(2):
      folder = pathlib.Path(config.out) / "full" / algo / f"seed_{k}"
      rows = curve.read(folder / "curve.csv")
      summary = read(folder / "summary.json")
      ends = [round(h * CYCLES_PER_HOUR) for _, h, _, _ in rows]
      assert ends[-2] < target <= ends[-1], (algo, k)        # learn's rule for its last episode
      # Back to back from the run's first cycle: no episode's time is missing from the curve.
      assert sum(d for _, _, d, _ in rows) == pytest.approx(rows[-1][1] * 3600, abs=0.05)
      assert [e for e, _, _, _ in rows] == list(range(len(rows)))
      assert {r for _, _, _, r in rows} <= {"taken", "out"}
      assert summary["episodes"] == len(rows) and summary["sim_hours"] == rows[-1][1]
      assert summary["final_mean_s"] == pytest.approx(sum(d for _, _, d, _ in rows) / len(rows))
      assert summary["hyperparameters"]["gamma"] == 0.99       # SB3's defaults, recorded
      greedy = read(folder / "greedy" / "summary.json")
      assert greedy["episodes"] == config.greedy_episodes
      assert greedy["seed"] == read(pathlib.Path(config.out) / "full" / "q" / f"seed_{k}" /
                                    "greedy" / "summary.json")["seed"]       # the same starts
      assert greedy["seed"] == seeding.derive(grid.run_seed(0, k), "greedy")


@needs_deep
def test_the_table_is_the_statistics_of_the_runs_files(tiny):
  config, result = tiny
  out = pathlib.Path(config.out)
  hand = [read(out / f"benchmarks/3v2_20m_full/hand/seed_{k}/summary.json")["mean_s"]
          for k in range(2)]
  greedy = {m: [read(out / "full" / m / f"seed_{k}" / "greedy" / "summary.json")["mean_s"]
                for k in range(2)] for m in ("q", "ppo", "dqn")}
  rows = {r["method"]: r for r in result["summary"]}
  assert list(rows) == ["q", "ppo", "dqn"]
  for method, row in rows.items():
    g = greedy[method]
    assert row["greedy_mean"] == pytest.approx(sum(g) / 2)
    assert row["greedy_ci95"] == pytest.approx(T975_1 * abs(g[0] - g[1]) / 2, rel=1e-4)
    ratios = [a / b for a, b in zip(g, hand)]
    assert row["over_hand_mean"] == pytest.approx(sum(ratios) / 2)
    p = row["p_vs_q"]
    assert p == pytest.approx(statistics.welch(g, greedy["q"])["p"])
    assert (p == 1.0) if method == "q" else (0 <= p <= 1 or math.isnan(p))
  assert read(out / "baselines.json") == json.loads(json.dumps(atomic.strict(result)))
  text = (out / "baselines.md").read_text()
  assert "| PPO (stable-baselines3), `ppo` |" in text and "hand-coded" in text
  assert (out / "curves.png").read_bytes()[:4] == b"\x89PNG"


@needs_deep
def test_a_rerun_redoes_no_finished_job(tiny):
  config, result = tiny

  class NoEngine:
    def submit(self, key, job):
      raise AssertionError(f"{job.folder} ran again")

  stamps = {p: p.stat().st_mtime_ns for p in pathlib.Path(config.out).rglob("model.zip")}
  assert len(stamps) == 4
  again = baselines.run(config, engine=NoEngine())
  assert again["summary"] == result["summary"]
  assert stamps == {p: p.stat().st_mtime_ns for p in stamps}


@needs_deep
def test_a_deep_run_is_a_function_of_its_seed(tmp_path):
  job = deep_rl.DeepJob("x", "dqn", Game(), 0.01, seed=7, greedy_episodes=2)
  job(tmp_path / "a")
  job(tmp_path / "b")
  other = deep_rl.DeepJob("x", "dqn", Game(), 0.01, seed=8, greedy_episodes=2)
  other(tmp_path / "c")
  curves = [(tmp_path / f / "curve.csv").read_text() for f in "abc"]
  assert curves[0] == curves[1] != curves[2]
  assert read(tmp_path / "a" / "greedy" / "summary.json") == read(tmp_path / "b" / "greedy" /
                                                                 "summary.json")
