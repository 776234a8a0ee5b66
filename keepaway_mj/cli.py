"""The keepaway-mj command line: one subcommand per registered experiment.

  keepaway-mj                             # the main job: Figure 7 (five settings x 3 seeds)
  keepaway-mj figure7 --hours 15 --seeds 3
  keepaway-mj figure7-quick                # the same figure in under a minute of CPU
  keepaway-mj sweep --grid alpha=0.0625,0.125 --grid learner=q,sarsa --seeds 5 --out results/sweep
  keepaway-mj learn --hours 15 --alpha 0.125 --out results/learn
  keepaway-mj learn --resume results/learn
  keepaway-mj learn --resume results/learn --hours 30      # extend it to 30 simulated hours
  keepaway-mj evaluate --checkpoint results/learn --episodes 500 --out results/eval
  keepaway-mj demo --episodes 5
  keepaway-mj benchmarks --episodes 500 --out results/benchmarks
  keepaway-mj policy-eval --decision-steps 1100000 --out results/policy_eval
  keepaway-mj replay --policy hand --episodes 3 --rerun replay.rrd
  keepaway-mj conformance --vision quantised --episodes 500    # beside the real server
  keepaway-mj replay --episodes 1 --video replay.gif   # headless too: EGL or OSMesa

`python train.py ...` is the same command line from a clone.  A subcommand's flags are
its config's fields (`keepaway_mj.configs.option`), so each default is the config's;
this module only turns flags into a config and results into lines of text.
"""

import argparse
import contextlib
import dataclasses
import inspect
import sys
import typing

from tqdm import tqdm

from keepaway_mj import atomic, kernels
from keepaway_mj.configs import option
from keepaway_mj.decisions.policies import POLICIES
from keepaway_mj.experiments import benchmarks, conformance, demo, figure7, greedy, learning, replay
from keepaway_mj.experiments import sweep
from keepaway_mj.experiments import baselines
from keepaway_mj.experiments.sweep import grid, report
from keepaway_mj.experiments import policy_evaluation as pe
from keepaway_mj.learning import LEARNERS
from keepaway_mj.learning import OPTIONS as LEARNER_OPTIONS
from keepaway_mj.learning import defaults as learner_defaults
from keepaway_mj.records import runs
from keepaway_mj.registry import Registry

# The subcommands: each is a function of one config, whose fields are its flags.
EXPERIMENTS = Registry("experiment")
DEFAULT_EXPERIMENT = "figure7"      # what the command line runs without a subcommand


class Bar(tqdm):
  """A tqdm progress bar whose time is play alone.

  On a cold cache the kernels compile at the first cycle and say so themselves (through the
  bar, so their lines do not break it): the bar shows from its first progress on, and the
  time spent compiling or loading kernels is left out of its elapsed time, rate and time left.
  """

  def __init__(self, **kwargs):
    self.hidden = True          # until the first progress
    super().__init__(**kwargs)
    self.compile_s = kernels.compile_seconds()
    kernels.report_to(lambda line: self.write(line, file=sys.stderr))

  def _leave_out_compiling(self):
    spent = kernels.compile_seconds() - self.compile_s
    if spent:
      self.compile_s += spent
      self.start_t += spent
      self.last_print_t += spent

  def update(self, n=1):
    self._leave_out_compiling()
    if n:
      self.hidden = False
    return super().update(n)

  def display(self, *args, **kwargs):
    if self.hidden:
      return None
    self._leave_out_compiling()
    return super().display(*args, **kwargs)

  def clear(self, *args, **kwargs):
    return None if self.hidden else super().clear(*args, **kwargs)

  def close(self):
    kernels.report_to(None)
    super().close()


class HoursBar(Bar):
  """A progress bar in simulated hours.

  A run's last episode ends past its total, so updates stop at the total (tqdm would
  otherwise warn and show a negative time left).
  """

  def __init__(self, total: float, digits: int, **kwargs):
    super().__init__(total=total, unit="sim h", bar_format="{l_bar}{bar}| {n:.%df}/{total:.%df} "
                     "sim h [{elapsed}<{remaining}{postfix}]" % (digits, digits), **kwargs)

  def update(self, n=1):
    return super().update(max(0.0, min(n, self.total - self.n)))


def rerun_recording(path, name: str):
  """The rerun recording into `path` as a context (a null one when `path` is None)."""
  if path is None:
    return contextlib.nullcontext(None)
  from keepaway_mj.views.rerun_view import recording
  return recording(path, name)


@dataclasses.dataclass(frozen=True)
class LearnCommand(learning.LearnConfig):
  """A learning run as `learn` starts it: its config, and where it goes."""

  out: str = option("results/learn", "the run's folder", path="folder")
  resume: str | None = option(None, "continue the interrupted run in this folder (with --hours: "
                              "extend it to that many hours)", metavar="DIR")
  rerun: str | None = option(None, "record play, action values and the curve", metavar="OUT.rrd",
                             path="file")
  rerun_every: int = option(100, "record every N-th episode's play", positive=True)

  def learn_config(self) -> learning.LearnConfig:
    """The run's own config, without the command's flags."""
    return learning.LearnConfig(**{f.name: getattr(self, f.name)
                                   for f in dataclasses.fields(learning.LearnConfig)})


@EXPERIMENTS.add("demo", label="play a few episodes of a policy and print their durations")
def run_demo(config: demo.DemoConfig) -> None:
  demo.run(config)


@EXPERIMENTS.add("benchmarks", label="evaluate every benchmark policy")
def run_benchmarks(config: benchmarks.BenchmarksConfig) -> None:
  with Bar(total=config.episodes * len(POLICIES), unit="episode") as bar:
    results = benchmarks.run(config, progress=bar)
  print(benchmarks.table(results))
  print(f"wrote {config.out}/benchmarks.json and {config.out}/histograms.png")


@EXPERIMENTS.add("figure7", label="the main job: Figure 7's five settings over seeds, and the "
                 "benchmarks")
def run_figure7(config: figure7.Figure7Config) -> None:
  runs = len(figure7.RUNS) * config.seeds
  with HoursBar(config.hours * runs, 1, desc=f"learning ({runs} runs)") as bar, \
      _resumable(config):
    result = figure7.run(config, progress=bar)
  print(figure7.table(result))
  print(f"wrote {config.out}/curves.png, summary.md, summary.csv, seeds.csv and sweep.json")


@EXPERIMENTS.add("figure7-quick", label="Figure 7 in under a minute of CPU: 45-minute runs, its "
                 "own folder (results/figure7-quick)")
def run_figure7_quick(config: figure7.QuickConfig) -> None:
  run_figure7(config)


@EXPERIMENTS.add("baselines", label="deep-RL baselines (SB3's PPO and DQN; needs the deep "
                 "extra) beside Q-learning and Sarsa at the same simulated hours")
def run_baselines(config: baselines.BaselinesConfig) -> None:
  runs = round(baselines.total_hours(config) / config.hours)
  with HoursBar(baselines.total_hours(config), 1, desc=f"training ({runs} runs)") as bar, \
      _resumable(config):
    result = baselines.run(config, progress=bar)
  print(baselines.markdown(result), end="")
  print(f"wrote {config.out}/baselines.md, baselines.csv, baselines.json and curves.png")


@EXPERIMENTS.add("sweep", label="learning runs over a grid of learn settings x seeds")
def run_sweep(config: sweep.SweepConfig) -> None:
  runs = len(grid.settings(config.grid)) * config.seeds
  with HoursBar(config.hours * runs, 1, desc=f"learning ({runs} runs)") as bar, \
      _resumable(config):
    result = sweep.run(config, progress=bar)
  print(report.table(result))
  print(f"wrote {config.out}/summary.md, summary.csv, seeds.csv, curves.png and sweep.json")


@contextlib.contextmanager
def _resumable(config):
  """Ends an interrupted sweep with one line saying how to finish it (`main` prints it)."""
  try:
    yield
  except KeyboardInterrupt:
    raise KeyboardInterrupt(f"\ninterrupted: run the same command again to finish {config.out} "
                            "(finished runs are kept, the others resume from their "
                            "checkpoints)") from None


def given_flags(config) -> set:
  """The fields the command line named (`parse` records them); else those off their default."""
  given = getattr(config, "given", None)
  if given is not None:
    return set(given)
  return {f.name for f in dataclasses.fields(config) if getattr(config, f.name) != f.default}


def resumed_config(command: LearnCommand) -> learning.LearnConfig:
  """The checkpoint's run with the flags given beside --resume; `learning.run` refuses any
  that would change the run (only --hours, to extend it, and --checkpoint-minutes may)."""
  given = given_flags(command)
  if "out" in given:
    raise ValueError("--out does not apply with --resume: the run stays in its folder")
  saved = learning.config_from_checkpoint(learning.load_checkpoint(
      f"{command.resume}/checkpoint.npz"))
  changes = {name: getattr(command, name) for name in given
             if name in {f.name for f in dataclasses.fields(learning.LearnConfig)}}
  config = dataclasses.replace(saved, **changes)
  if "learner" not in changes:
    config.check()          # names a setting the learner does not take (--lam for Q, say)
  learning.check_resumable(saved, 0, config)
  return config


@EXPERIMENTS.add("learn", label="one learning run")
def run_learn(command: LearnCommand) -> None:
  if command.resume:
    out, config = command.resume, resumed_config(command)
  else:
    out, config = command.out, command.learn_config()
  with runs.stopping_on_signals() as stop, \
      rerun_recording(command.rerun, f"learn-{config.seed}") as rec, \
      HoursBar(config.hours, 2) as bar:
    views = learning.rerun_views(rec, config, command.rerun_every) if rec else []
    result = learning.run(config, out, resume=bool(command.resume), progress=bar,
                          recorders=views, stop=stop)
  print(f"{result['episodes']} episodes, {result['sim_hours']:.2f} simulated h in "
        f"{result['wall_s']:.0f} s ({result['real_time_factor']}x real time); mean of the last "
        f"{min(result['episodes'], config.window)}: {result['final_mean_s']:.2f} s")


@EXPERIMENTS.add("evaluate", label="greedy play of a saved policy")
def run_evaluate(config: greedy.EvaluateConfig) -> None:
  with rerun_recording(config.rerun, f"evaluate-{config.seed}") as rec, \
      Bar(total=config.episodes, unit="episode") as bar:
    views = learning.rerun_views(rec, learning.config_from_checkpoint(learning.load_checkpoint(
        f"{config.checkpoint}/checkpoint.npz")), config.rerun_every, curve=False) if rec else []
    result = greedy.evaluate(config.checkpoint, config.episodes, config.seed, config.out, bar,
                             recorders=views)
  print(f"greedy: {result['mean_s']:.2f} ± {result['ci95_s']:.2f} s over {result['episodes']} "
        f"episodes ({result['hold_fraction']:.0%} hold); wrote {config.out}/summary.json")


@EXPERIMENTS.add("policy-eval", label="Section 5: learn V of the hand-coded policy, MC vs TD(0)")
def run_policy_eval(config: pe.EvalConfig) -> None:
  with Bar(total=config.decision_steps, unit="step", unit_scale=True,
            desc="recording decision steps") as bar:
    s = pe.run(config, progress=bar)
  print(f"std of (estimate − return) on {s['test_steps']} test steps: constant "
        f"{s['constant_std']:.3f}, Monte Carlo {s['mc_std']:.3f} ({s['mc_reduction_pct']:.1f}% "
        f"less), TD(0) {s['td_std']:.3f} ({s['td_reduction_pct']:.1f}% less); MC vs TD "
        f"{pe.format_p(s['mc_vs_td_p'])}")
  print(f"wrote {config.out}/summary.json, table.csv, figure5.png and dataset.npz")


@EXPERIMENTS.add("conformance", label="our benchmark policies beside the real soccer server's "
                 "(needs server/build.sh)")
def run_conformance(config: conformance.ConformanceConfig) -> None:
  total = (config.our_episodes() + config.episodes) * len(config.policies())
  with Bar(total=total, unit="episode") as bar:
    result = conformance.run(config, progress=bar)
  print(conformance.markdown(result), end="")
  print(f"wrote {config.out}/conformance.json, conformance.md, conformance.csv and histograms.png")


@EXPERIMENTS.add("replay", label="record episodes of a policy for the rerun viewer")
def run_replay(config: replay.ReplayConfig) -> None:
  path = replay.record(config)
  print(f"wrote {path}; open it with: rerun {path}")
  if config.video is not None:
    print(f"wrote {config.video}")


def config_class(experiment) -> type:
  """The config dataclass an experiment's function takes."""
  (parameter,) = inspect.signature(experiment).parameters.values()
  return parameter.annotation


def field_help(config: type, field: dataclasses.Field) -> str:
  """The field's help, with its default (for a learner's setting, each learner's)."""
  if issubclass(config, learning.LearnConfig) and field.name in LEARNER_OPTIONS:
    taken = {name: learner_defaults(LEARNERS[name]) for name in LEARNERS}
    default = ", ".join(f"{name} {d[field.name]}" for name, d in taken.items() if field.name in d)
  elif any(field.default is unset for unset in (None, False, dataclasses.MISSING)) or \
      field.default == ():
    return field.metadata["help"]
  else:
    default = "%(default)s"      # argparse's, so a parser's set_defaults shows too
  return f"{field.metadata['help']} (default: {default})"


GIVEN = "_given"      # the namespace attribute that lists the flags a command line named


def _noting(action: type) -> type:
  """`action` that also notes its field among those given (a flag set to its default counts)."""
  class Noting(action):
    def __call__(self, parser, namespace, values, option_string=None):
      super().__call__(parser, namespace, values, option_string)
      setattr(namespace, GIVEN, getattr(namespace, GIVEN, set()) | {self.dest})
  return Noting


STORE, STORE_TRUE = _noting(argparse._StoreAction), _noting(argparse._StoreTrueAction)


def add_options(parser: argparse.ArgumentParser, config: type, note_given: bool = False) -> None:
  """One flag per field of the dataclass `config`, with its type, default, choices and help.

  With `note_given`, the parsed namespace's `GIVEN` lists the fields whose flags were given.
  """
  store, store_true = (STORE, STORE_TRUE) if note_given else ("store", "store_true")
  for f in dataclasses.fields(config):
    flag, help_text = "--" + f.name.replace("_", "-"), field_help(config, f)
    kind = next((t for t in typing.get_args(f.type) if t is not type(None)), f.type)
    if kind is bool:
      parser.add_argument(flag, dest=f.name, action=store_true, help=help_text)
      continue
    if typing.get_origin(f.type) is tuple:    # a repeatable flag; None until given once
      parser.add_argument(flag, dest=f.name, action="append", type=typing.get_args(f.type)[0],
                          metavar=f.metadata["metavar"], help=help_text)
      continue
    required = f.default is dataclasses.MISSING
    parser.add_argument(flag, dest=f.name, type=kind, choices=f.metadata["choices"],
                        metavar=f.metadata["metavar"], required=required, help=help_text,
                        action=store, **({} if required else {"default": f.default}))


def parser() -> argparse.ArgumentParser:
  """The command line: a subcommand per experiment in `EXPERIMENTS`."""
  p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
  sub = p.add_subparsers(dest="experiment", metavar="COMMAND")
  for name in EXPERIMENTS:
    s = sub.add_parser(name, help=EXPERIMENTS.label(name), description=EXPERIMENTS.label(name))
    add_options(s, config_class(EXPERIMENTS[name]), note_given=True)
  return p


def parse(argv=None, p=None) -> tuple[str, object]:
  """The experiment a command line names (`DEFAULT_EXPERIMENT` if none) and its config.

  The config's attribute `given` (not a field) holds the names of the flags given.
  """
  p = p or parser()
  args = vars(p.parse_args(argv))
  if args["experiment"] is None:
    args = vars(p.parse_args([DEFAULT_EXPERIMENT]))
  name = args.pop("experiment")
  given = frozenset(args.pop(GIVEN, ()))
  config_type = config_class(EXPERIMENTS[name])
  for f in dataclasses.fields(config_type):   # a repeatable flag gives a list, or None if unused
    if typing.get_origin(f.type) is tuple:
      args[f.name] = f.default if args[f.name] is None else tuple(args[f.name])
  config = config_type(**args)
  object.__setattr__(config, "given", given)
  return name, config


def main(argv=None) -> int:
  """Runs the experiment the command line asks for; returns the exit status.

  A bad value exits with its message (status 2), a full disk with one line (status 1).
  A learning run stopped by SIGINT or SIGTERM checkpoints and says how to resume it
  (status 128 + the signal's number); any other Ctrl-C, start-up's included, ends with
  one line and status 130, as a shell's does.
  """
  try:
    p = parser()
    name, config = parse(argv, p)
    config.check()
    EXPERIMENTS[name](config)
  except ValueError as e:
    p.error(str(e))
  except atomic.NoSpace as e:
    print(f"{p.prog}: error: {e}", file=sys.stderr)
    return 1
  except runs.Interrupted as e:
    command = "python train.py" if p.prog.endswith(".py") else p.prog
    print(f"{e}; resume with: {command} learn --resume {e.folder}", file=sys.stderr)
    return 128 + e.signum
  except KeyboardInterrupt as e:
    print(str(e) or "interrupted", file=sys.stderr)
    return 130
  return 0
