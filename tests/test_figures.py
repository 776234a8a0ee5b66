"""What figures and tables say: settings' labels, windows named for what they hold, the tail bin's
share, and the quick Figure 7's own folder."""

import dataclasses
import pathlib

import numpy as np
import pytest

from keepaway_mj import cli
from keepaway_mj.experiments import benchmarks, figure7, figures, learning
from keepaway_mj.experiments.sweep import grid, jobs, report


@pytest.mark.parametrize("settings,text", [
    ({"alpha": 1 / 32}, "α = 1/32"),
    ({"alpha": 0.125, "epsilon": 0.01}, "α = 1/8, ε = 0.01"),
    ({"alpha": 0.1, "gamma": 0.99, "lam": 0.5}, "α = 0.1, γ = 0.99, λ = 0.5"),
    ({"learner": "q", "tilings": "2001", "vision": "full"},
     "Q-learning, 2001 tilings, full vision"),
    ({"keepers": 4, "takers": 3, "region": 25.0}, "4v3 on 25 m"),
    ({"region": 25.0}, "25 m"),
    ({"memory": 1048576}, "2^20 tiles per action"),
    ({}, ""),
])
def test_a_setting_is_labelled_as_a_paper_writes_it(settings, text):
  assert figures.label(settings) == text


def test_figure7s_settings_are_told_apart_by_their_learning_rates():
  labels, shared = figures.labels(figure7.Figure7Config().settings())
  assert labels == {"alpha_1_32": "α = 1/32", "alpha_1_16": "α = 1/16", "alpha_1_8": "α = 1/8",
                    "alpha_1_4": "α = 1/4", "alpha_1_8_eps_0.01": "α = 1/8, ε = 0.01"}
  assert shared == "full vision"
  assert figures.common(figure7.Figure7Config().settings()) == {"vision": "full"}


def test_a_grids_settings_are_labelled_by_what_sets_them_apart():
  settings = grid.settings(["learner+tilings=q+2001,sarsa+2005", "vision=full,quantised"])
  labels, shared = figures.labels(settings)
  assert labels["learner_q-tilings_2001-vision_full"] == "Q-learning, 2001 tilings, full vision"
  assert labels["learner_sarsa-tilings_2005-vision_quantised"] == (
      "SMDP Sarsa(λ), 2005 tilings, quantised vision")
  assert shared == ""
  # A setting that differs from another only by lacking a value keeps its whole label.
  assert figures.labels({"a": {"alpha": 0.125}, "b": {"alpha": 0.125, "epsilon": 0.01}}) == (
      {"a": "α = 1/8", "b": "α = 1/8, ε = 0.01"}, "")


@pytest.mark.parametrize("which,size,episodes,text", [
    ("last", 1000, [4310, 4165], "last 1,000 episodes"),
    ("last", 1000, [380, 380], "last 380 episodes"),
    ("last", 1000, [402, 358, 380], "last 358–402 episodes"),
    ("last", 1000, [380, 4000], "last 380–1,000 episodes"),
    ("first", 500, [300], "first 300 episodes"),
    ("last", 500, [1], "last 1 episode"),
])
def test_a_window_is_named_for_the_episodes_it_holds(which, size, episodes, text):
  assert figures.window(which, size, episodes) == text


def test_a_window_is_first_or_last():
  with pytest.raises(ValueError, match="which"):
    figures.window("middle", 10, [20])


def test_the_tail_share_is_what_the_histograms_last_bin_holds():
  assert figures.tail_share([1.0, 28.9, 29.0, 35.0], 29.0) == 0.5
  # Durations are whole cycles; 29.0 s itself and everything longer fall in the last bin.
  durations = np.random.default_rng(0).integers(1, 600, 2000) / 10
  clipped = np.minimum(durations, benchmarks.BINS_S[-1] - 1e-9)
  counts, _ = np.histogram(clipped, benchmarks.BINS_S)
  share = figures.tail_share(durations, benchmarks.BINS_S[-2])
  assert share == counts[-1] / len(durations) and 0.4 < share < 0.6
  assert np.isnan(figures.tail_share([], 29.0))


def _result(episodes, window=1000):
  """The parts of a sweep's result that its text tables read, for runs of `episodes`."""
  row = {"setting": "alpha_1_8", "label": "α = 1/8", "seeds": len(episodes), "window": window,
         "final_mean": 9.0, "final_ci95": 0.5, "greedy_mean": 10.0, "greedy_ci95": 1.0,
         "hand_mean": 11.0, "hand_ci95": 0.4, "final_over_hand_mean": 0.8,
         "final_over_hand_ci95": 0.1, "p_value": 0.04}
  seeds = [{"setting": "alpha_1_8", "label": "α = 1/8", "seed_index": k, "episodes": e,
            "first_500_mean_s": 8.0, "final_mean_s": 9.0, "greedy_mean_s": 10.0,
            "greedy_ci95_s": 1.0, "hand_mean_s": 11.0, "final_over_hand": 0.8,
            "hold_fraction": 0.5, "cycles_per_s": 1000, "compile_s": 0.0}
           for k, e in enumerate(episodes)]
  return {"config": {"hours": 1.0, "greedy_episodes": 50}, "summary": [row], "seeds": seeds,
          "shared": "full vision", "benchmarks": {}, "games": {}}


def test_the_tables_name_the_window_for_short_runs():
  short = _result([380, 402])
  header = "| setting | seeds | last 380–402 episodes | greedy, 50 episodes |"
  assert header in report.markdown(short)
  assert "1,000" not in report.markdown(short)
  assert "| α = 1/8 | 2 |" in report.markdown(short)
  seeds = report.seeds_table(short).splitlines()[0]
  assert "first 380–402 episodes" in seeds and "last 380–402 episodes" in seeds
  assert "last 1,000 episodes" in report.markdown(_result([4310, 4165]))


def test_the_quick_figure7_is_a_preset_with_its_own_folder():
  quick, full = figure7.QuickConfig(), figure7.Figure7Config()
  assert pathlib.Path(quick.out) != pathlib.Path(full.out)
  assert quick.hours < full.hours and quick.seeds == full.seeds > 1
  assert quick.settings() == full.settings()
  name, config = cli.parse(["figure7-quick", "--seeds", "2"])
  assert name == "figure7-quick" and config == dataclasses.replace(quick, seeds=2)


def test_a_quick_figure7_refuses_a_full_runs_folder_before_any_work(tmp_path):
  full = figure7.Figure7Config(out=str(tmp_path))
  job = jobs.plan(full, full.settings(), figure7.BENCHMARKS)["alpha_1_32/seed_0"]
  with pytest.raises(KeyboardInterrupt):      # a full run begun: its checkpoint is there
    learning.run(job.config, tmp_path / job.folder, interrupt_after=1, checkpoint_every_episodes=1)
  files = lambda: sorted(p for p in tmp_path.rglob("*") if p.name != ".lock")
  before = files()
  with pytest.raises(ValueError, match="other settings"):
    figure7.run(figure7.QuickConfig(out=str(tmp_path)))
  assert files() == before
