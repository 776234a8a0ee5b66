"""The API, the command line and the speed benchmark build the same learner for the same flags;
the task, the configs and the adapters play the same game by default."""

import dataclasses
import importlib.util
import inspect
import pathlib

import pytest

from keepaway_mj import cli, tasks
from keepaway_mj.adapters.gym_env import KeepawayEnv
from keepaway_mj.configs import TaskConfig
from keepaway_mj.experiments import learning
from keepaway_mj.learning.q_learning import QLearner
from keepaway_mj.learning.sarsa import SarsaLearner
from keepaway_mj.play.game import Game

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


def constructor_defaults(cls) -> dict:
  return {name: p.default for name, p in inspect.signature(cls).parameters.items()
          if p.default is not inspect.Parameter.empty}


def test_the_configs_and_the_adapters_default_to_the_game():
  game = {f.name: f.default for f in dataclasses.fields(Game)}
  assert Game().settings() == {k: v for k, v in tasks.DEFAULTS.items() if k != "seed"}
  config = {f.name: f.default for f in dataclasses.fields(TaskConfig) if f.name in game}
  adapters = [KeepawayEnv]
  try:
    from keepaway_mj.adapters.pettingzoo_env import KeepawayParallelEnv
    adapters.append(KeepawayParallelEnv)
  except ImportError:       # the optional extra
    pass
  for defaults in [config] + [constructor_defaults(cls) for cls in adapters]:
    shared = {k: v for k, v in defaults.items() if k in game}
    assert shared == {k: game[k] for k in shared}
  assert set(constructor_defaults(KeepawayEnv)) >= set(game)      # every setting of the game
  assert KeepawayEnv().game == Game()
