"""The API, the command line and the speed benchmark build the same learner for the same flags."""

import importlib.util
import pathlib

import pytest

from keepaway_mj import cli
from keepaway_mj.experiments import learning
from keepaway_mj.learning.q_learning import QLearner
from keepaway_mj.learning.sarsa import SarsaLearner

BENCH = pathlib.Path(__file__).parent.parent / "benchmarks" / "bench_learning.py"
# The papers' values: the 2005 framework's Sarsa, and the 2001 paper's Q-learning (README).
FRAMEWORK = {"sarsa": (SarsaLearner, dict(alpha=0.125, gamma=1.0, epsilon=0.01, lam=0.0)),
             "q": (QLearner, dict(alpha=0.125, gamma=0.99, epsilon=0.0))}


def bench_config(flags):
  spec = importlib.util.spec_from_file_location("bench_learning", BENCH)
  module = importlib.util.module_from_spec(spec)
  spec.loader.exec_module(module)
  return module.parse(flags)[0]


def settings(learner) -> tuple:
  return (type(learner), learner.alpha, learner.gamma, learner.epsilon, getattr(learner, "lam", None))


@pytest.mark.parametrize("flags", [[], ["--gamma", "0.9"], ["--epsilon", "0.05", "--alpha", "0.25"],
                                   ["--lam", "0.5"]])
@pytest.mark.parametrize("name", ["q", "sarsa"])
def test_api_cli_and_benchmark_build_the_same_learner(name, flags):
  if name == "q" and "--lam" in flags:
    pytest.skip("Q-learning takes no λ")
  values = dict(zip((f.lstrip("-") for f in flags[::2]), map(float, flags[1::2])))
  api = learning.make_learner(learning.LearnConfig(learner=name, **values))
  _, command = cli.parse(["learn", "--learner", name, *flags])
  from_cli = learning.make_learner(command.learn_config())
  from_bench = learning.make_learner(bench_config(["--learner", name, *flags]))
  assert settings(api) == settings(from_cli) == settings(from_bench)
  cls, defaults = FRAMEWORK[name]
  expected = {**defaults, **values}
  assert settings(api) == (cls, expected["alpha"], expected["gamma"], expected["epsilon"],
                           expected.get("lam"))


def test_a_setting_the_learner_does_not_take_is_an_error():
  with pytest.raises(ValueError, match="lam"):
    learning.LearnConfig(learner="q", lam=0.5).check()
