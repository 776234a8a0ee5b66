"""keepaway-mj command line.  Argument parsing only: the work is in keepaway_mj.experiments.

  python train.py                         # the main job: Figure 7 (five learning runs)
  python train.py figure7 --hours 15
  python train.py learn --hours 15 --alpha 0.125 --out results/learn
  python train.py learn --resume results/learn
  python train.py evaluate --checkpoint results/learn --episodes 500 --out results/eval
  python train.py demo --episodes 5
  python train.py benchmarks --episodes 500 --out results/benchmarks
  python train.py policy-eval --decision-steps 1100000 --out results/policy_eval
  python train.py replay --policy hand --episodes 3 --rerun replay.rrd
"""

import argparse
import sys

import keepaway_mj  # noqa: F401  (sets MUJOCO_GL for headless runs before dm_control loads)


def positive_int(text: str) -> int:
  value = int(text)
  if value < 1:
    raise argparse.ArgumentTypeError(f"must be a positive integer, got {text}")
  return value


def non_negative_int(text: str) -> int:
  value = int(text)
  if value < 0:
    raise argparse.ArgumentTypeError(f"must be a non-negative integer, got {text}")
  return value


def positive_float(text: str) -> float:
  value = float(text)
  if not 0 < value < float("inf"):
    raise argparse.ArgumentTypeError(f"must be a positive number, got {text}")
  return value


def hours_bar(total: float, digits: int, **kwargs):
  """A progress bar in simulated hours.  A run's last episode ends past its total, so updates
  stop at the total (tqdm would otherwise warn and show a negative time left)."""
  from tqdm import tqdm

  class HoursBar(tqdm):
    def update(self, n=1):
      return super().update(max(0.0, min(n, self.total - self.n)))

  return HoursBar(total=total, unit="sim h", bar_format="{l_bar}{bar}| {n:.%df}/{total:.%df} sim h "
                  "[{elapsed}<{remaining}]" % (digits, digits), **kwargs)


def add_task_flags(p: argparse.ArgumentParser) -> None:
  p.add_argument("--seed", type=non_negative_int, default=0)
  p.add_argument("--vision", choices=["full", "limited"], default="full")
  p.add_argument("--keepers", type=int, default=3)
  p.add_argument("--takers", type=int, default=2)
  p.add_argument("--region", type=float, default=20.0, help="side of the square region, m")


def parser() -> argparse.ArgumentParser:
  from keepaway_mj.experiments.benchmarks import POLICIES
  p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
  sub = p.add_subparsers(dest="command")
  d = sub.add_parser("demo", help="play a few hand-coded episodes and print their durations")
  d.add_argument("--episodes", type=positive_int, default=5)
  d.add_argument("--policy", choices=POLICIES, default="hand")
  add_task_flags(d)
  b = sub.add_parser("benchmarks", help="evaluate hold, random, hand and hand-2005")
  b.add_argument("--episodes", type=positive_int, default=500, help="per policy")
  b.add_argument("--out", default="results/benchmarks")
  add_task_flags(b)
  f = sub.add_parser("figure7", help="the main job: five learning runs and the benchmarks")
  f.add_argument("--hours", type=positive_float, default=15.0, help="simulated hours per run")
  f.add_argument("--seed", type=non_negative_int, default=0)
  f.add_argument("--out", default="results/figure7")
  f.add_argument("--processes", type=positive_int, default=5)
  l = sub.add_parser("learn", help="one learning run")
  l.add_argument("--hours", type=positive_float, default=15.0, help="simulated hours of play")
  l.add_argument("--alpha", type=float, default=0.125)
  l.add_argument("--gamma", type=float, default=None, help="default 0.99 (q) or 1 (sarsa)")
  l.add_argument("--epsilon", type=float, default=None, help="default 0 (q) or 0.01 (sarsa)")
  l.add_argument("--lam", type=float, default=0.0, help="Sarsa's lambda")
  l.add_argument("--learner", choices=["q", "sarsa"], default="q")
  l.add_argument("--counter", choices=["cycles", "paper"], default="cycles",
                 help="Q-learning's decision counter: every cycle (default) or the paper's")
  l.add_argument("--tilings", choices=["2001", "2005"], default="2001")
  l.add_argument("--out", default="results/learn")
  l.add_argument("--resume", metavar="DIR", help="continue the interrupted run in DIR")
  l.add_argument("--rerun", metavar="OUT.rrd", help="record play, action values and the curve")
  l.add_argument("--rerun-every", type=positive_int, default=100,
                 help="record every N-th episode's play (default 100)")
  add_task_flags(l)
  e = sub.add_parser("evaluate", help="greedy play of a saved policy")
  e.add_argument("--checkpoint", required=True, metavar="DIR", help="a learn run's folder")
  e.add_argument("--episodes", type=positive_int, default=500)
  e.add_argument("--seed", type=non_negative_int, default=0)
  e.add_argument("--out", default="results/evaluate")
  e.add_argument("--rerun", metavar="OUT.rrd", help="record the greedy episodes for rerun")
  e.add_argument("--rerun-every", type=positive_int, default=1)
  v = sub.add_parser("policy-eval", help="Section 5: learn V of the hand-coded policy, MC vs TD(0)")
  v.add_argument("--decision-steps", type=positive_int, default=1_100_000)
  v.add_argument("--test-steps", type=positive_int, default=100_000)
  v.add_argument("--gamma", type=float, default=0.9)
  v.add_argument("--seed", type=non_negative_int, default=0)
  v.add_argument("--vision", choices=["full", "limited"], default="limited")
  v.add_argument("--processes", type=positive_int, default=2)
  v.add_argument("--alpha-mc", type=float, default=0.1)
  v.add_argument("--passes-mc", type=positive_int, default=3)
  v.add_argument("--alpha-td", type=float, default=0.1)
  v.add_argument("--passes-td", type=positive_int, default=3)
  v.add_argument("--out", default="results/policy_eval")
  r = sub.add_parser("replay", help="record episodes of a policy for the rerun viewer")
  r.add_argument("--policy", choices=POLICIES, default="hand")
  r.add_argument("--episodes", type=positive_int, default=3)
  r.add_argument("--rerun", default="replay.rrd", help="the .rrd file to write")
  r.add_argument("--spawn", action="store_true", help="also open the rerun viewer")
  add_task_flags(r)
  return p


def task_overrides(args) -> dict:
  return dict(vision=args.vision, keepers=args.keepers, takers=args.takers, region=args.region)


def rerun_recording(args, kind):
  """The --rerun recording as a context (or a null one without --rerun)."""
  import contextlib
  if not getattr(args, "rerun", None):
    return contextlib.nullcontext(None)
  from keepaway_mj.views.rerun_view import recording
  return recording(args.rerun, f"{kind}-{args.seed}")


def main(argv=None) -> int:
  p = parser()
  args = p.parse_args(argv)
  if args.command is None:
    args = p.parse_args(["figure7"])
  try:
    if args.command == "demo":
      from keepaway_mj.experiments import demo
      demo.main(args.episodes, args.seed, args.policy, **task_overrides(args))
    elif args.command == "benchmarks":
      from tqdm import tqdm
      from keepaway_mj.experiments import benchmarks
      with tqdm(total=args.episodes * len(benchmarks.POLICIES), unit="episode") as bar:
        results = benchmarks.run(args.out, args.episodes, args.seed, progress=bar,
                                 **task_overrides(args))
      print(benchmarks.table(results))
      print(f"wrote {args.out}/benchmarks.json and {args.out}/histograms.png")
    elif args.command == "figure7":
      from keepaway_mj.experiments import figure7
      with hours_bar(args.hours * len(figure7.RUNS), 1, desc="learning (5 runs)") as bar:
        result = figure7.run(args.out, args.hours, args.seed, args.processes, progress=bar)
      print(figure7.table(result))
      print(f"wrote {args.out}/learning_curve.png and {args.out}/summary.json")
    elif args.command == "learn":
      from keepaway_mj.experiments import learning
      if args.resume:
        config, out = None, args.resume
        hours = learning.config_from_checkpoint(
            learning.load_checkpoint(f"{out}/checkpoint.npz")).hours
      else:
        sarsa = args.learner == "sarsa"
        config = learning.LearnConfig(
            hours=args.hours, learner=args.learner, alpha=args.alpha,
            gamma=args.gamma if args.gamma is not None else (1.0 if sarsa else 0.99),
            epsilon=args.epsilon if args.epsilon is not None else (0.01 if sarsa else 0.0),
            lam=args.lam, counter=args.counter, tilings=args.tilings, seed=args.seed,
            **task_overrides(args))
        config.check()
        out, hours = args.out, args.hours
      with rerun_recording(args, "learn") as rec, hours_bar(hours, 2) as bar:
        views = learning.rerun_views(rec, config or learning.config_from_checkpoint(
            learning.load_checkpoint(f"{out}/checkpoint.npz")), args.rerun_every) if rec else []
        result = learning.run(config, out, resume=bool(args.resume), progress=bar,
                              recorders=views)
      print(f"{result['episodes']} episodes, {result['sim_hours']:.2f} simulated h in "
            f"{result['wall_s']:.0f} s ({result['real_time_factor']}x real time); mean of the last "
            f"{min(result['episodes'], result['config']['window'])}: {result['final_mean_s']:.2f} s")
    elif args.command == "evaluate":
      from tqdm import tqdm
      from keepaway_mj.experiments import learning
      with rerun_recording(args, "evaluate") as rec, tqdm(total=args.episodes,
                                                           unit="episode") as bar:
        views = learning.rerun_views(rec, learning.config_from_checkpoint(
            learning.load_checkpoint(f"{args.checkpoint}/checkpoint.npz")), args.rerun_every,
            curve=False) if rec else []
        result = learning.evaluate(args.checkpoint, args.episodes, args.seed, args.out, bar,
                                   recorders=views)
      print(f"greedy: {result['mean_s']:.2f} ± {result['ci95_s']:.2f} s over {result['episodes']} "
            f"episodes ({result['hold_fraction']:.0%} hold); wrote {args.out}/summary.json")
    elif args.command == "policy-eval":
      from tqdm import tqdm
      from keepaway_mj.experiments import policy_evaluation as pe
      config = pe.EvalConfig(
          decision_steps=args.decision_steps, test_steps=args.test_steps, gamma=args.gamma,
          seed=args.seed, vision=args.vision, processes=args.processes, alpha_mc=args.alpha_mc,
          passes_mc=args.passes_mc, alpha_td=args.alpha_td, passes_td=args.passes_td)
      config.check()
      with tqdm(total=args.decision_steps, unit="step", unit_scale=True,
                desc="recording decision steps") as bar:
        s = pe.run(config, args.out, progress=bar)
      print(f"std of (estimate − return) on {s['test_steps']} test steps: constant "
            f"{s['constant_std']:.3f}, Monte Carlo {s['mc_std']:.3f} ({s['mc_reduction_pct']:.1f}% "
            f"less), TD(0) {s['td_std']:.3f} ({s['td_reduction_pct']:.1f}% less); MC vs TD "
            f"p = {s['mc_vs_td_p']:.2f}")
      print(f"wrote {args.out}/summary.json, table.csv, figure5.png and dataset.npz")
    elif args.command == "replay":
      from keepaway_mj.experiments import replay
      path = replay.record(args.policy, args.episodes, args.seed, args.rerun, spawn=args.spawn,
                           **task_overrides(args))
      print(f"wrote {path}; open it with: rerun {path}")
  except ValueError as e:
    p.error(str(e))
  return 0


if __name__ == "__main__":
  sys.exit(main())
