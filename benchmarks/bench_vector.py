"""Would a batched (native vector) env pay?  Decisions per second of gymnasium's sync vector
env, where a decision's time goes, and the most a batched env could gain.

  python benchmarks/bench_vector.py --games 8 --decisions 20000 [--repeats 3] [--out vector.json]

On one core (the process pins itself to CPU 0 where it can; the JSON says if not), all
after a warm-up, with the first use (the kernels' compile or cache load) timed apart:
(a) decisions/s of `gymnasium.make_vec("keepaway_mj/Keepaway-v6", num_envs=G,
    vectorization_mode="sync")` with random valid actions, G = 1, 4 and --games, wall and CPU
    time.  A decision is a sub-env's step that carries one out: the step after an episode's
    end only resets (gymnasium's next-step autoreset) and is not counted.  Beside it, the same
    --games envs unwrapped and stepped in a plain loop, which leaves out the vector env and
    gymnasium's wrappers.
(b) the kernels' share.  Every numba kernel the package calls from Python, and
    `mujoco.mj_step`, is wrapped for a run of 5,000 decisions to count its calls and copy the
    arguments of its first 1,000.  Each kernel's body is then timed by replaying those copies
    inside one numba loop (no dispatch), its call from Python by replaying them in a Python
    loop, and `mj_step`'s body by `mj_step(..., nstep=N)`.  CPU time.
(c) the bound: a batched env that steps G games in one kernel call still runs every kernel
    body (and MuJoCo step) of every game, so it is at most total / bodies times faster.
Each of --repeats rounds times (a) and (b) back to back, so a ratio compares like loads.
"""

import argparse
import copy
import os
import platform
import statistics
import sys
import time

import gymnasium
import numba
import numpy as np
from numba.core.registry import CPUDispatcher

import keepaway_mj  # headless MUJOCO_GL: before mujoco, which reads it on import
import mujoco
from keepaway_mj import atomic, kernels
from keepaway_mj.configs import flag_type

ENV_ID = "keepaway_mj/Keepaway-v6"
SAMPLES = 1000           # argument copies kept per kernel for the replay
CAPTURE = 5000           # decisions played with the kernels tapped
REPLAYS = 3              # replays per kernel and round; the fastest counts
WARMUP_STEPS = 200
TARGET = 3.0             # the speedup the issue asks of a batched env


def timed(run, *args) -> dict:
  """run(*args) → decisions, cycles; with the wall and CPU time it took."""
  wall, cpu = time.perf_counter(), time.process_time()
  decisions, cycles = run(*args)
  wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
  return {"decisions": decisions, "cycles": cycles, "wall_s": wall, "cpu_s": cpu,
          "decisions_per_s_wall": decisions / wall, "decisions_per_s_cpu": decisions / cpu,
          "cpu_us_per_decision": 1e6 * cpu / decisions}


def cycles(envs) -> int:
  return sum(e.unwrapped.runner.total_cycles for e in envs)


def play_sync(envs, decisions: int):
  """Steps the vector env with random actions until `decisions` decisions are carried out."""
  resetting, done, start = np.zeros(envs.num_envs, bool), 0, cycles(envs.envs)
  while done < decisions:
    _, _, terminated, truncated, _ = envs.step(envs.action_space.sample())
    done += int((~resetting).sum())
    resetting = terminated | truncated
  return done, cycles(envs.envs) - start


def play_bare(envs, decisions: int):
  """The same with the unwrapped envs in a plain loop: no vector env, no wrappers."""
  games = [e.unwrapped for e in envs.envs]
  for game in games:      # a game the vector env would autoreset next step has ended
    game.reset()
  rng, done, start = np.random.default_rng(0), 0, cycles(games)
  while done < decisions:
    for game in games:
      _, _, terminated, truncated, _ = game.step(int(rng.integers(game.keepers)))
      done += 1
      if terminated or truncated:
        game.reset()
  return done, cycles(games) - start


def make(games: int):
  envs = gymnasium.make_vec(ENV_ID, num_envs=games, vectorization_mode="sync")
  envs.reset(seed=0)
  envs.action_space.seed(0)
  play_sync(envs, WARMUP_STEPS)
  return envs


def alike(value):
  """A deep copy that numba types as it types `value`: a strided array stays strided."""
  if not isinstance(value, np.ndarray) or value.flags.c_contiguous:
    return copy.deepcopy(value)
  strided = np.empty(value.shape + (2,), value.dtype)[..., 0]
  strided[...] = value
  strided.flags.writeable = value.flags.writeable
  return strided


class Tap:
  """Stands in for a kernel: counts its calls and copies the arguments of the first `keep`."""

  def __init__(self, fn, keep: int = SAMPLES):
    self.fn, self.keep, self.calls, self.samples = fn, keep, 0, []

  def __call__(self, *args):
    self.calls += 1
    if len(self.samples) < self.keep:
      self.samples.append(tuple(alike(a) for a in args))
    return self.fn(*args)


def capture(games: int, decisions: int):
  """Plays `decisions` with every kernel bound to a name in a keepaway_mj module, and
  mujoco.mj_step (one copy of its model and data: its cost does not depend on the state),
  tapped; returns {name: tap}, the calls of kernels too rare to replay, and the decisions."""
  envs, taps, undo = make(games), {}, []
  for module in [m for name, m in sys.modules.items() if name.startswith("keepaway_mj")]:
    for name, value in list(vars(module).items()):
      if isinstance(value, CPUDispatcher):
        setattr(module, name, taps.setdefault(value, Tap(value)))
        undo.append((module, name, value))
  mj = Tap(mujoco.mj_step, keep=1)
  mujoco.mj_step = mj
  undo.append((mujoco, "mj_step", mj.fn))
  try:
    played, _ = play_sync(envs, decisions)
  finally:
    for module, name, value in undo:
      setattr(module, name, value)
  envs.close()
  named = {f"{t.fn.__module__}.{t.fn.__name__}": t for t in taps.values() if t.calls}
  named["mujoco.mj_step"] = mj
  rare = {name: t.calls for name, t in named.items() if len(t.samples) < 2 and t is not mj}
  return {n: t for n, t in named.items() if n not in rare}, rare, played


@numba.njit
def replay(kernel, samples):
  """Calls `kernel` on each argument tuple: the bodies alone, with no dispatch from Python."""
  for args in samples:
    kernel(*args)


def replay_py(kernel, samples):
  for args in samples:
    kernel(*args)


def cpu_per_call(run, kernel, samples) -> float:
  """CPU µs per call, the fastest of `REPLAYS` replays on fresh copies of `samples`, less the
  replay's own cost (numba takes microseconds to type a function argument): the time of all
  the samples less that of the first, over one fewer."""
  def seconds(part):
    fresh = [tuple(alike(a) for a in args) for args in part]
    if run is replay:
      fresh = numba.typed.List(fresh)
    start = time.process_time()
    run(kernel, fresh)
    return time.process_time() - start
  return 1e6 * min(seconds(samples) - seconds(samples[:1])
                   for _ in range(REPLAYS)) / (len(samples) - 1)


def mj_step_per_call(model, data, n: int = 20000) -> tuple[float, float]:
  """CPU µs per MuJoCo step: inside one `nstep` call, and one Python call per step."""
  data = copy.deepcopy(data)
  start = time.process_time()
  mujoco.mj_step(model, data, nstep=n)
  body = time.process_time() - start
  start = time.process_time()
  for _ in range(n):
    mujoco.mj_step(model, data)
  return 1e6 * body / n, 1e6 * (time.process_time() - start) / n


def kernel_times(taps: dict, decisions: int) -> dict:
  """Per kernel: calls per decision, body and Python-call CPU µs per call and per decision."""
  rows = {}
  for name, tap in taps.items():
    if name == "mujoco.mj_step":
      body, called = mj_step_per_call(*tap.samples[0])
    else:
      body, called = (cpu_per_call(replay, tap.fn, tap.samples),
                      cpu_per_call(replay_py, tap.fn, tap.samples))
    per = tap.calls / decisions
    rows[name] = {"calls_per_decision": per, "body_us": body, "python_call_us": called,
                  "body_us_per_decision": per * body, "call_us_per_decision": per * called}
  return rows


def pin() -> str:
  if hasattr(os, "sched_setaffinity"):
    os.sched_setaffinity(0, {0})
    return "CPU 0 (os.sched_setaffinity, as taskset -c 0)"
  return "not pinned: no sched_setaffinity on this platform"


def main():
  p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
  p.add_argument("--games", type=flag_type(int), default=8, help="the most games: G = 1, 4, this")
  p.add_argument("--decisions", type=flag_type(int), default=20000, help="timed, per G and round")
  p.add_argument("--repeats", type=flag_type(int), default=3, help="rounds of (a) and (b)")
  p.add_argument("--out", default="vector.json", help="the results as JSON")
  args = p.parse_args()
  if os.path.isdir(args.out):
    p.error(f"--out {args.out!r} is a folder; give the JSON file's path")
  result = {"command": " ".join(sys.argv), "core": pin(), "load_before": os.getloadavg(),
            "versions": {"python": platform.python_version(), "numpy": np.__version__,
                         "numba": numba.__version__, "mujoco": mujoco.__version__,
                         "gymnasium": gymnasium.__version__,
                         "keepaway_mj": keepaway_mj.__version__},
            "cores": os.cpu_count(), "rounds": []}
  wall, cpu = time.perf_counter(), time.process_time()
  make(1).close()
  first = result["first_use"] = {
      "wall_s": time.perf_counter() - wall, "cpu_s": time.process_time() - cpu,
      "kernel_compile_or_load_s": kernels.compile_seconds(), "kernels_compiled": kernels.compiled()}
  print(f"first use ({WARMUP_STEPS} decisions): {first['wall_s']:.1f} s wall, {first['cpu_s']:.1f} "
        f"s CPU, of which compiling or loading kernels {first['kernel_compile_or_load_s']:.1f} s "
        f"({first['kernels_compiled']} compiled, the rest from the cache)")
  taps, result["too_rare_to_time"], played = capture(args.games, CAPTURE)
  start = time.process_time()
  for name, tap in taps.items():          # compile the replay loops outside the timing
    if name != "mujoco.mj_step":
      replay(tap.fn, numba.typed.List(tap.samples[:1]))
  result["replay_compile_cpu_s"] = time.process_time() - start
  gs = sorted({g for g in (1, 4, args.games) if g <= args.games})
  for round_ in range(args.repeats):
    sync = {}
    for games in gs:
      envs = make(games)
      sync[games] = timed(play_sync, envs, args.decisions)
      if games == args.games:
        bare = timed(play_bare, envs, args.decisions)
      envs.close()
    rows = kernel_times(taps, played)
    bodies = sum(k["body_us_per_decision"] for k in rows.values())
    calls = sum(k["call_us_per_decision"] for k in rows.values())
    result["rounds"].append({"sync": sync, "bare": bare, "kernels": rows, "bodies_us": bodies,
                             "calls_us": calls, "load": os.getloadavg()})
    print(f"round {round_}: " + ", ".join(
        f"G={g} {r['decisions_per_s_cpu']:.0f}/s CPU ({r['decisions_per_s_wall']:.0f} wall)"
        for g, r in sync.items()) + f"; bare G={args.games} {bare['decisions_per_s_cpu']:.0f}/s "
        f"CPU; kernel bodies {bodies:.0f} µs, calls {calls:.0f} µs a decision")
  rounds = result["rounds"]
  print(f"{'kernel (median of rounds)':54s} {'calls/dec':>9s} {'body µs':>8s} {'call µs':>8s}")
  for name in sorted(taps, key=lambda n: -rounds[0]["kernels"][n]["body_us_per_decision"]):
    k = [r["kernels"][name] for r in rounds]
    print(f"{name:54s} {k[0]['calls_per_decision']:9.2f} "
          f"{statistics.median(x['body_us'] for x in k):8.2f} "
          f"{statistics.median(x['python_call_us'] for x in k):8.2f}")
  result["bound"] = {}
  for games in gs:
    ratios = [r["sync"][games]["cpu_us_per_decision"] / r["bodies_us"] for r in rounds]
    fastest = min((r["sync"][games] for r in rounds), key=lambda s: s["cpu_us_per_decision"])
    bound = result["bound"][games] = {"fastest": fastest, "max_speedup_median": statistics.median(
        ratios), "max_speedup_min": min(ratios), "max_speedup_max": max(ratios)}
    verdict = "above" if bound["max_speedup_median"] >= TARGET else "below"
    print(f"G={games}: fastest {fastest['decisions_per_s_cpu']:.0f} decisions/s CPU "
          f"({fastest['decisions_per_s_wall']:.0f} wall); a batched env is at most "
          f"{bound['max_speedup_median']:.2f}x faster (rounds {min(ratios):.2f}–"
          f"{max(ratios):.2f}x; {verdict} {TARGET:g}x)")
  result["kernel_compile_or_load_s_at_end"] = kernels.compile_seconds()   # none in the timing
  result["load_after"] = os.getloadavg()
  atomic.write_json(args.out, result)
  print(f"wrote {args.out}")


if __name__ == "__main__":
  main()
