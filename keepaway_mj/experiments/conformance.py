"""Our benchmark policies beside the real soccer server's, played the same way in one vision.

Each policy with a counterpart among the keepaway framework's (`FRAMEWORK`) is played for
`episodes` in ours (3v2 on 20 m, the framework's takers) and in the real server with the
framework's players, through the repository's harness (`server/run.py`, after
`server/build.sh`).  The results folder gets `conformance.json` (every duration, the
statistics, the conditions), `conformance.md` and `conformance.csv` (one row per policy:
mean ± 95% interval, median, share taken, ours/server, Welch's p and a verdict) and
`histograms.png`.  A server game whose log already holds the episodes asked for is not
played again, so an interrupted comparison resumes.
"""

import dataclasses
import json
import math
import os
import pathlib
import platform
import subprocess
import sys
import time

import numpy as np

from keepaway_mj import atomic, kernels, params
from keepaway_mj.configs import Config, option, seed_option
from keepaway_mj.decisions.policies import POLICIES
from keepaway_mj.experiments import benchmarks, figures, statistics
from keepaway_mj.play.game import Game
from keepaway_mj.records import kwy
from keepaway_mj.tasks import vision

# Our policy -> the framework player's -q policy that plays the same rule.
FRAMEWORK = {"hold": "hold", "random": "rand", "hand-2005": "hand"}
# Every vision of ours has its server counterpart in server/run.py --vision, named alike.
VISIONS = tuple(vision.VISIONS)
RUNNER = pathlib.Path(__file__).resolve().parents[2] / "server" / "run.py"
SAME = 0.05          # Welch's p at or above which a row's verdict is "same"
CYCLE_S = params.TIMING.cycle_s


@dataclasses.dataclass(frozen=True)
class ConformanceConfig(Config):
  """Our policies beside the framework's in the real server."""

  policy: tuple[str, ...] = option((), "a policy to compare, repeatable (default: "
                                   f"{', '.join(FRAMEWORK)})", metavar="NAME")
  vision: str = option("quantised", "quantised: the server's sees; full: its fullstate "
                       "(with our 'opp has it' patch); limited: its sees in a 90° cone "
                       "(visible_angle=90)", choices=VISIONS)
  episodes: int = option(500, "episodes of each policy on each side", positive=True)
  ours_episodes: int | None = option(None, "episodes of each policy on our side, if more "
                                     "(ours costs seconds, the server minutes: a tighter "
                                     "interval on ours; default: --episodes)", positive=True)
  seed: int = seed_option()
  out: str = option("results/conformance", "the results folder", path="folder")
  server_bin: str | None = option(None, "the folder with rcssserver and keepaway_player "
                                  "(default: server/build.sh's)", metavar="DIR")
  server_timeout: float | None = option(None, "wall-clock seconds one server game may take "
                                        "(default: server/run.py's)", positive=True)

  def policies(self) -> tuple[str, ...]:
    return self.policy or tuple(FRAMEWORK)

  def our_episodes(self) -> int:
    return self.ours_episodes or self.episodes

  def check(self) -> None:
    super().check()
    for name in self.policies():
      if name not in FRAMEWORK:
        raise ValueError(f"policy {name!r} has no framework counterpart; choose from "
                         f"{', '.join(FRAMEWORK)}")
    if not RUNNER.is_file():
      raise ValueError(f"the server harness {RUNNER} is missing: conformance runs from a clone "
                       "of the repository (build the server with: bash server/build.sh)")


def server_game(policy: str, config: ConformanceConfig, folder: pathlib.Path) -> dict:
  """The framework's `policy` played in the server into `folder` (unless already there); returns
  its run.json."""
  record = folder / "run.json"
  if record.is_file():
    done = json.loads(record.read_text())
    if done.get("status") == "ok" and done.get("episodes") == config.episodes:
      return done
  command = [sys.executable, str(RUNNER), "--policy", FRAMEWORK[policy], "--vision",
             config.vision, "--episodes", str(config.episodes), "--out", str(folder)]
  if config.server_timeout is not None:
    command += ["--timeout", str(config.server_timeout)]
  if config.server_bin:
    command += ["--bin", config.server_bin]
  run = subprocess.run(command, capture_output=True, text=True)
  if run.returncode != 0:
    raise RuntimeError(f"the server game of {policy!r} failed (exit {run.returncode}): "
                       f"{run.stderr.strip()[-2000:]}")
  return json.loads(record.read_text())


def compare(ours: dict, server: dict) -> dict:
  """One row: both sides' statistics, their ratio, Welch's p and the verdict."""
  test = statistics.welch(ours["durations_s"], server["durations_s"])
  ratio = ours["mean_s"] / server["mean_s"]
  return {"ours": {k: v for k, v in ours.items() if k != "durations_s"},
          "server": {k: v for k, v in server.items() if k != "durations_s"},
          "ours_over_server": ratio, "welch_p": test["p"],
          "verdict": "same" if test["p"] >= SAME else f"differs ({100 * (ratio - 1):+.1f}%)"}


def conditions(games: dict) -> dict:
  """Where and how both sides were measured."""
  from importlib.metadata import version
  first = next(iter(games.values()))
  build = pathlib.Path(first["bin"]).parent / "build.json"
  return {"date": time.strftime("%Y-%m-%d %H:%M:%S %Z"), "machine": platform.platform(),
          "cores": os.cpu_count(), "load_average": os.getloadavg(),
          "python": platform.python_version(),
          **{name: version(name) for name in ("mujoco", "dm-control", "numba", "numpy")},
          "kernels_key": kernels.key(),
          "server_build": json.loads(build.read_text()) if build.is_file() else None,
          "server_command": first["server_command"],
          "server_wall_s": {p: g["wall_seconds"] for p, g in games.items()},
          "rejected_commands": {p: g["rejected_commands"] for p, g in games.items()}}


def run(config: ConformanceConfig, progress=None) -> dict:
  """Plays every policy on both sides; writes and returns conformance.json's content."""
  config.check()
  out = pathlib.Path(config.out)
  out.mkdir(parents=True, exist_ok=True)
  rows, durations, games = {}, {}, {}
  for name in config.policies():
    if progress is not None:
      progress.set_description(f"{name}: ours")
    ends = benchmarks.evaluate(name, config.our_episodes(), config.seed,
                               Game(vision=config.vision), progress)
    ours = benchmarks.summarize(ends)
    if progress is not None:
      progress.set_description(f"{name}: server")
    games[name] = server_game(name, config, out / "server" / name)
    server = benchmarks.describe(*kwy.read(games[name]["kwy"]))
    if progress is not None:
      progress.update(config.episodes)
    rows[name] = compare(ours, server)
    durations[name] = {"ours": ours["durations_s"], "server": server["durations_s"]}
  result = {"config": dataclasses.asdict(config), "rows": rows, "durations_s": durations,
            "conditions": conditions(games)}
  atomic.write_json(out / "conformance.json", result)
  atomic.write_text(out / "conformance.md", markdown(result))
  atomic.write_text(out / "conformance.csv", csv_table(result))
  plot_histograms(result, out / "histograms.png")
  return result


COLUMNS = ("policy", "ours", "server", "ours median", "server median", "ours taken",
           "server taken", "ours / server", "Welch p", "verdict")


def _cells(name: str, row: dict) -> list:
  pm = statistics.format_interval
  o, s = row["ours"], row["server"]
  return [POLICIES.label(name), pm(o["mean_s"], o["ci95_s"]), pm(s["mean_s"], s["ci95_s"]),
          f"{o['median_s']:.2f} s", f"{s['median_s']:.2f} s", f"{o['taken_fraction']:.0%}",
          f"{s['taken_fraction']:.0%}", f"{row['ours_over_server']:.3f}",
          statistics.format_p(row["welch_p"]), row["verdict"]]


def markdown(result: dict) -> str:
  c, cond = result["config"], result["conditions"]
  lines = [f"| {' | '.join(COLUMNS)} |", "|" + "---|" * len(COLUMNS)]
  lines += [f"| {' | '.join(_cells(n, r))} |" for n, r in result["rows"].items()]
  build = cond["server_build"] or {}
  ours_n = c.get("ours_episodes") or c["episodes"]
  sides = (f"{c['episodes']} episodes a side" if ours_n == c["episodes"] else
           f"{ours_n} episodes of ours, {c['episodes']} of the server's")
  lines += ["", f"3v2 on 20 m, the framework's takers, {c['vision']} vision, {sides} "
            f"(ours from seed {c['seed']}); means with 95% intervals; "
            f"verdict 'same' where Welch's p ≥ {SAME}. Measured {cond['date']} on "
            f"{cond['cores']} cores ({cond['machine']}), load average "
            f"{cond['load_average'][0]:.2f} at the end; server build {build.get('key', '?')}, "
            f"rejected commands {sum(cond['rejected_commands'].values())}."]
  return "\n".join(lines) + "\n"


def csv_table(result: dict) -> str:
  lines = [",".join(COLUMNS)]
  for name, row in result["rows"].items():
    o, s = row["ours"], row["server"]
    lines.append(",".join(str(x) for x in (
        name, o["mean_s"], s["mean_s"], o["median_s"], s["median_s"], o["taken_fraction"],
        s["taken_fraction"], row["ours_over_server"], row["welch_p"], row["verdict"])))
  return "\n".join(lines) + "\n"


def plot_histograms(result: dict, path) -> None:
  """Each policy's episode lengths, ours and the server's, on the same bins.

  The last bin holds every episode from its left edge on; each side's share of it is written
  beside the legend, outside the data, and each side's mean is a dashed line of its colour."""
  import matplotlib
  matplotlib.use("Agg")
  import matplotlib.pyplot as plt
  names = list(result["durations_s"])
  fig, axes = plt.subplots(len(names), 1, figsize=(6.4, 2.2 * len(names) + 0.4), squeeze=False,
                           layout="constrained")
  for ax, name in zip(axes[:, 0], names):
    both = result["durations_s"][name]
    top = np.percentile(np.concatenate([both["ours"], both["server"]]), 98)
    # Bins of whole cycles (durations are multiples of 0.1 s), about 30 of them.
    width = max(1, math.ceil(top / 30 / CYCLE_S)) * CYCLE_S
    bins = np.arange(0.0, top + width, width)
    tail, shares = bins[-2], []
    for side, color in (("ours", "tab:blue"), ("server", "tab:orange")):
      d = np.asarray(both[side])
      ax.hist(np.minimum(d, bins[-1] - width / 2), bins, histtype="step", color=color,
              linewidth=1.5, density=True, label=side)
      ax.axvline(d.mean(), color=color, linestyle="--", linewidth=1,
                 label=f"{side}, mean {d.mean():.2f} s")
      shares.append(f"{side} {figures.tail_share(d, tail):.0%}")
    ax.text(1.03, 0.0, f"in the last bin\n(≥ {tail:.1f} s):\n" + ", ".join(shares),
            transform=ax.transAxes, fontsize=8, va="bottom")
    ax.set_title(POLICIES.label(name), fontsize=10)
    ax.set_ylabel("share per s")
    ax.legend(fontsize=8, frameon=False, loc="upper left", bbox_to_anchor=(1.01, 1))
  axes[-1, 0].set_xlabel("episode length (s)")
  fig.suptitle(f"Ours and the real server, {result['config']['vision']} vision", fontsize=11)
  figures.save(fig, path)
  plt.close(fig)
