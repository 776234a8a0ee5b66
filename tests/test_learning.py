"""The Q-learner's updates by hand, Sarsa's, a short run that improves, checkpoints and resume."""

import json
import subprocess
import sys

import numpy as np
import pytest

from keepaway_mj.decisions import policies
from keepaway_mj.experiments import greedy, learning
from keepaway_mj.learning import tilings
from keepaway_mj.learning.q_learning import QLearner
from keepaway_mj.learning.sarsa import SarsaLearner
from keepaway_mj.play.runner import Runner
from keepaway_mj.records import checkpoint, curve
from keepaway_mj.tilecoding import Group, TileCoder

GAMMA, ALPHA = 0.9, 0.5


def small_coder():
  return TileCoder([Group((0,), (1.0,), 2), Group((1,), (1.0,), 2)], 2, memory=4099)


def q_by_hand(learner, forward, state):
  """Σ of the forward's weights over the state's tiles, for every action."""
  tiles = learner.coder.tiles(state)
  return np.array([learner.weights[forward, a, tiles].sum() for a in range(learner.keepers)])


def test_q_learning_updates_match_the_formula_by_hand():
  learner = QLearner(3, small_coder(), alpha=ALPHA, gamma=GAMMA, seed=0)
  learner.weights[...] = np.random.default_rng(0).normal(0, 0.1, learner.weights.shape)
  learner.trace = True
  n = learner.coder.n_tiles
  s = {k: np.array(v) for k, v in {"s0": [0.2, 5.3], "s1": [1.4, 2.2], "s2": [3.3, 0.7],
                                   "s3": [6.1, 4.4]}.items()}
  expected = []

  def decide(forward, state, cycle):
    q = q_by_hand(learner, forward, state)
    action = learner.decide(state, forward, cycle)
    assert action == int(np.argmax(q))
    return action, q

  # 1. Forward 0 decides at cycle 10 (nothing owed yet).
  a0, q0 = decide(0, s["s0"], 10)
  # 2. Forward 0 decides again at cycle 11: UpdateRL(0), counter 1.
  before = learner.weights.copy()
  q_s1 = q_by_hand(learner, 0, s["s1"])
  delta = 0 * GAMMA ** 0 + GAMMA ** 1 * q_s1.max() - q0[a0]
  a1, _ = decide(0, s["s1"], 11)
  expected.append((0, delta))
  tiles = learner.coder.tiles(s["s0"])
  change = learner.weights - before
  assert np.allclose(change[0, a0, tiles], ALPHA * delta / n)
  assert np.count_nonzero(change) == len(set(tiles))
  # 3. Forward 0 decides at cycle 12 (say it passes): owed update with counter 1 again.
  q1 = q_by_hand(learner, 0, s["s1"])
  q_s2 = q_by_hand(learner, 0, s["s2"])
  expected.append((0, GAMMA * q_s2.max() - q1[a1]))
  a2, q2 = decide(0, s["s2"], 12)
  # 4. The ball reaches forward 1 at cycle 20: forward 0's update uses forward 1's state, counter 8.
  q_other = q_by_hand(learner, 0, s["s3"])
  expected.append((0, GAMMA ** 8 * q_other.max() - q2[a2]))
  a3, q3 = decide(1, s["s3"], 20)
  assert not learner.pending[0] and learner.pending[1]
  # 5. The episode ends at cycle 25: forward 1 gets −γ^(counter−1), no bootstrap.
  expected.append((1, -1.0 * GAMMA ** 4 - q3[a3]))
  learner.end_episode(25)
  assert not learner.pending.any()
  assert [f for f, _ in learner.td_errors] == [f for f, _ in expected]
  np.testing.assert_allclose([d for _, d in learner.td_errors], [d for _, d in expected],
                             rtol=1e-12)


def test_the_papers_counter_skips_consecutive_holds_and_counts_only_free_cycles():
  learner = QLearner(3, small_coder(), alpha=ALPHA, gamma=GAMMA, seed=0, counter="paper")
  learner.weights[...] = np.random.default_rng(2).normal(0, 0.1, learner.weights.shape)
  learner.trace = True
  s0, s1, s2 = np.array([0.2, 5.3]), np.array([1.4, 2.2]), np.array([3.3, 0.7])
  learner.on_cycle(True)
  a0 = learner.decide(s0, 0, 10)
  learner.on_cycle(True)                     # still kickable: the counter stays 0
  a1 = learner.decide(s1, 0, 11)
  assert learner.td_errors == []             # consecutive holds: no update at all
  q1 = q_by_hand(learner, 0, s1)[a1]
  for _ in range(3):
    learner.on_cycle(False)                  # the ball travels: counter 3
  q_other = q_by_hand(learner, 0, s2)
  a2 = learner.decide(s2, 1, 15)
  assert learner.td_errors == [(0, pytest.approx(GAMMA ** 3 * q_other.max() - q1))]
  q2 = q_by_hand(learner, 1, s2)[a2]
  learner.on_cycle(False)
  learner.on_cycle(False)
  learner.end_episode(30)                    # cycle numbers do not matter to this counter
  assert learner.td_errors[1] == (1, pytest.approx(-1.0 * GAMMA ** 1 - q2))
  assert (learner.counter == -1).all()


def test_sarsa_rewards_the_cycles_elapsed():
  learner = SarsaLearner(3, small_coder(), alpha=ALPHA, gamma=1.0, epsilon=0.0, seed=0)
  learner.weights[...] = np.random.default_rng(1).normal(0, 0.1, learner.weights.shape)
  a = learner.decide(np.array([0.5, 0.5]), 0, 0)
  q_old = q_by_hand(learner, 0, [0.5, 0.5])[a]
  tiles = learner.coder.tiles([0.5, 0.5])
  before = learner.weights.copy()
  q_next = q_by_hand(learner, 0, [2.5, 1.5])
  b = learner.decide(np.array([2.5, 1.5]), 0, 7)
  delta = 7 + q_next[b] - q_old
  np.testing.assert_allclose((learner.weights - before)[0, a, tiles],
                             ALPHA * delta / learner.coder.n_tiles)
  before = learner.weights.copy()
  q_last = q_by_hand(learner, 0, [2.5, 1.5])[b]
  learner.end_episode(10)
  np.testing.assert_allclose((learner.weights - before)[0, b, learner.coder.tiles([2.5, 1.5])],
                             ALPHA * (3 - q_last) / learner.coder.n_tiles)


def test_bad_learner_parameters_are_rejected():
  for kwargs, word in (({"alpha": 0}, "alpha"), ({"gamma": 1.5}, "gamma"), ({"epsilon": -1}, "epsilon")):
    with pytest.raises(ValueError, match=word):
      QLearner(3, small_coder(), **kwargs)
  # A subnormal step size: every update would round to nothing, silently.
  for alpha in (1e-320, 5e-324):
    with pytest.raises(ValueError, match="alpha .* is too small"):
      QLearner(3, small_coder(), alpha=alpha)
    with pytest.raises(ValueError, match="alpha .* is too small"):
      learning.LearnConfig(alpha=alpha).check()


def test_a_seeded_short_run_improves_and_beats_hand_coded(tmp_path):
  # Measured (seed 0, 6 simulated hours, α = 0.25; the framework's skills, 2026-12-15):
  # 1,744 episodes; the first 400 average 9.35 s, the last 400 14.55 s; hand-coded (2001)
  # holds 11.41 ± 0.88 s over 400 episodes.  The learner starts below hand-coded in this game
  # (README, Figure 7: its moving average passes it after 1.6–3.2 hours) and is past it, by
  # more than its interval and a second, within 6 hours.
  from keepaway_mj.experiments import benchmarks
  config = learning.LearnConfig(hours=6.0, alpha=0.25, seed=0, window=400)
  result = learning.run(config, tmp_path)
  rows = curve.read(tmp_path / "curve.csv")
  durations = np.array([r[2] for r in rows])
  assert result["episodes"] == len(rows) > 1200
  assert durations[-400:].mean() > durations[:400].mean() + 2.0
  hand = benchmarks.summarize(benchmarks.evaluate("hand", 400, seed=0))
  assert durations[-400:].mean() > hand["mean_s"] + hand["ci95_s"] + 1.0


@pytest.fixture(scope="module")
def small_run(tmp_path_factory):
  out = tmp_path_factory.mktemp("run")
  config = learning.LearnConfig(hours=0.08, seed=3)
  return out, config, learning.run(config, out)


def test_a_run_writes_all_its_outputs(small_run):
  out, config, result = small_run
  for name in ("config.json", "curve.csv", "checkpoint.npz", "summary.json", "learning_curve.png"):
    assert (out / name).exists(), name
  summary = json.loads((out / "summary.json").read_text())
  for key in ("sim_hours", "wall_s", "episodes", "final_mean_s"):
    assert key in summary
  assert summary["sim_hours"] == pytest.approx(0.08, abs=0.01)
  rows = curve.read(out / "curve.csv")
  assert len(rows) == summary["episodes"]
  assert [r[0] for r in rows] == list(range(len(rows)))


def test_checkpoint_round_trip_reproduces_the_weights(small_run, tmp_path):
  out, config, _ = small_run
  saved = learning.load_checkpoint(out / "checkpoint.npz")
  learner = learning.make_learner(config)
  learner.load_state(saved)
  np.testing.assert_array_equal(learner.weights, saved["weights"])
  assert np.abs(learner.weights).sum() > 0
  with np.load(out / "checkpoint.npz", allow_pickle=False) as data:   # no pickle inside
    assert "weights" in data.files


def test_the_task_state_a_checkpoint_keeps_replays_the_next_episode(small_run):
  """A task given another's `state()` plays its next episode exactly as that one does."""
  out, config, _ = small_run
  game = config.game()
  played = game.task(config.seed)
  played.task.load_state(checkpoint.task_state(learning.load_checkpoint(out / "checkpoint.npz")))
  fresh = game.task(seed=99)
  fresh.task.load_state(played.task.state())
  runs = [Runner(env, game.team(policies.make("hand", 3, 2, seed=1))).run(2)
          for env in (played, fresh)]
  assert runs[0] == runs[1]
  with pytest.raises(ValueError, match="players"):
    game.task().task.load_state({**played.task.state(), "headings": np.zeros(7)})


@pytest.mark.parametrize("damage", ["truncate", "garbage", "missing"])
def test_a_corrupt_checkpoint_is_a_clear_error(small_run, tmp_path, damage):
  out, _, _ = small_run
  bad = tmp_path / "checkpoint.npz"
  data = (out / "checkpoint.npz").read_bytes()
  if damage == "truncate":
    bad.write_bytes(data[: len(data) // 2])
  elif damage == "garbage":
    bad.write_bytes(b"not a checkpoint at all")
  with pytest.raises(ValueError, match="corrupt|truncated|no checkpoint"):
    learning.load_checkpoint(bad)
  with pytest.raises(ValueError):
    greedy.evaluate(tmp_path, 1, 0)


# Quantised vision carries the players' last words, own beliefs and the old field's late see
# into the next episode, so a resume needs the checkpoint's team and vision state too.
@pytest.mark.parametrize("vision", ["full", "quantised"])
def test_resuming_gives_the_identical_curve(tmp_path, vision):
  config = learning.LearnConfig(hours=0.1, seed=5, vision=vision)
  learning.run(config, tmp_path / "b")
  with pytest.raises(KeyboardInterrupt):
    learning.run(config, tmp_path / "a", interrupt_after=37, checkpoint_every_episodes=10)
  interrupted = curve.read(tmp_path / "a" / "curve.csv")
  assert len(interrupted) == 30                     # the last checkpoint before the interrupt
  learning.run(None, tmp_path / "a", resume=True)
  assert (tmp_path / "a" / "curve.csv").read_text() == (tmp_path / "b" / "curve.csv").read_text()
  a = learning.load_checkpoint(tmp_path / "a" / "checkpoint.npz")
  b = learning.load_checkpoint(tmp_path / "b" / "checkpoint.npz")
  np.testing.assert_array_equal(a["weights"], b["weights"])


def test_a_finished_run_is_not_overwritten(small_run):
  out, config, _ = small_run
  with pytest.raises(ValueError, match="already holds"):
    learning.run(config, out)


def test_greedy_evaluation(small_run, tmp_path):
  out, _, _ = small_run
  result = greedy.evaluate(out, 20, seed=1, out=tmp_path)
  summary = json.loads((tmp_path / "summary.json").read_text())
  assert summary["episodes"] == 20 and len(summary["durations_s"]) == 20
  assert {"mean_s", "ci95_s", "durations_s"} <= set(summary)
  assert result == summary
  again = greedy.evaluate(out, 20, seed=1)
  assert again["durations_s"] == summary["durations_s"]


@pytest.mark.parametrize("flags,word", [(["learn", "--hours", "0"], "positive"),
                                        (["learn", "--hours", "1", "--alpha", "3"], "alpha"),
                                        (["evaluate", "--checkpoint", "/nonexistent"], "checkpoint")])
def test_cli_errors(tmp_path, flags, word):
  run = subprocess.run([sys.executable, "train.py", *flags, "--out", str(tmp_path / "o")],
                       capture_output=True, text=True)
  assert run.returncode == 2 and word in run.stderr, run.stderr
  assert not (tmp_path / "o").exists()


def test_resuming_a_finished_run_keeps_its_results(small_run):
  out, _, result = small_run
  again = learning.run(None, out, resume=True)
  assert again["episodes"] == result["episodes"]
  assert again["cycles_per_s"] == result["cycles_per_s"]


def test_figure7_refuses_a_folder_with_other_settings(small_run, tmp_path):
  import shutil
  from keepaway_mj.experiments import figure7
  out, _, _ = small_run
  shutil.copytree(out, tmp_path / "alpha_1_32" / "seed_0")
  with pytest.raises(ValueError, match="other settings"):
    figure7.run(figure7.Figure7Config(hours=0.08, out=str(tmp_path)))


def test_figure7_writes_its_folder(tmp_path):
  from keepaway_mj.experiments import figure7
  result = figure7.run(figure7.Figure7Config(hours=0.03, seeds=2, bench_episodes=20,
                                             greedy_episodes=10, out=str(tmp_path)))
  names = [figure7.run_name(r) for r in figure7.RUNS]
  assert [r["setting"] for r in result["summary"]] == names
  for name in names:
    for k in (0, 1):
      assert (tmp_path / name / f"seed_{k}" / "curve.csv").exists()
      assert (tmp_path / name / f"seed_{k}" / "greedy" / "summary.json").exists()
  assert all(r["final_mean_s"] > 0 and 0 <= r["hold_fraction"] <= 1 for r in result["seeds"])
  assert len(result["seeds"]) == 10 and all(r["seeds"] == 2 for r in result["summary"])
  assert set(result["benchmarks"]["3v2_20m_full"]) == set(figure7.BENCHMARKS)
  assert (tmp_path / "curves.png").read_bytes()[:4] == b"\x89PNG"
  assert json.loads((tmp_path / "sweep.json").read_text())["config"]["hours"] == 0.03


def test_hours_bar_stops_at_its_total():
  # A run's last episode ends past the requested hours; the bar must not overshoot (tqdm warns).
  import io
  import warnings
  from keepaway_mj.cli import HoursBar
  with warnings.catch_warnings():
    warnings.simplefilter("error")
    with HoursBar(1.0, 2, file=io.StringIO()) as bar:
      bar.update(0.7)
      bar.update(0.7)
      assert bar.n == pytest.approx(1.0)


def test_compile_time_is_reported_apart_from_play(tmp_path, monkeypatch):
  """summary.json's speed counts play alone: time in the kernels' cache (here a stand-in of
  2 s held in its lock during the first episode, as a cold compile is) goes to compile_s."""
  import time
  from keepaway_mj import kernels
  from keepaway_mj.play.runner import Runner
  play_episode, seen = Runner.run_episode, []

  def compiling_first(self):
    if not seen:
      seen.append(True)
      with kernels._lock.held():
        time.sleep(2.0)
    return play_episode(self)

  monkeypatch.setattr(Runner, "run_episode", compiling_first)
  result = learning.run(learning.LearnConfig(hours=0.02, seed=1), tmp_path)
  assert result["compile_s"] >= 2.0
  cycles = round(result["sim_hours"] * curve.CYCLES_PER_HOUR)
  # wall_s and compile_s are kept to 0.01 s, and the play here lasts only some 0.03 s: the
  # speed must lie within what their rounding allows (with compile time in, it would be ~360).
  play = result["wall_s"] - result["compile_s"]
  assert cycles / (play + 0.011) <= result["cycles_per_s"] <= cycles / max(play - 0.011, 1e-3)
  # Both are rounded from the unrounded speed: 25,194.6 cycles/s is 25,195 and 2,519.
  assert result["real_time_factor"] == pytest.approx(result["cycles_per_s"] / 10, abs=0.51)
