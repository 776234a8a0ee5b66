"""A learning run's folder survives kills, signals, a second run, edits and bad paths.

Every kill or stop must leave a folder that resumes to the same curve, byte for byte,
as an uninterrupted run; anything that cannot be used is refused with a message,
never a traceback.
"""

import errno
import json
import math
import os
import pathlib
import random
import re
import shutil
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

from keepaway_mj import atomic, cli
from keepaway_mj.experiments import greedy, learning
from keepaway_mj.records import curve
from keepaway_mj.experiments import policy_evaluation as pe

ROOT = pathlib.Path(__file__).resolve().parents[1]
CONFIG = learning.LearnConfig(hours=0.1, seed=5)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
  """An uninterrupted run of CONFIG: its folder."""
  out = tmp_path_factory.mktemp("reference")
  learning.run(CONFIG, out)
  return out


def curve_text(folder) -> str:
  return (pathlib.Path(folder) / "curve.csv").read_text()


def train(*flags, timeout=120) -> subprocess.CompletedProcess:
  """`python train.py FLAGS`; past `timeout` its whole process group is killed (workers too)."""
  command = [sys.executable, "train.py", *map(str, flags)]
  p = subprocess.Popen(command, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       text=True, start_new_session=True)
  try:
    stdout, stderr = p.communicate(timeout=timeout)
  except subprocess.TimeoutExpired:
    os.killpg(p.pid, signal.SIGKILL)
    p.communicate()
    raise
  return subprocess.CompletedProcess(command, p.returncode, stdout, stderr)


def wait_for(path, process, limit_s=120.0) -> None:
  """Until `path` exists (the run has started); fails if the process ends first."""
  deadline = time.monotonic() + limit_s
  while not path.exists():
    assert process.poll() is None, process.communicate()
    assert time.monotonic() < deadline, f"{path} never appeared"
    time.sleep(0.05)


class Killed(BaseException):
  """What a SIGKILL does to the process, as far as the files can tell."""


# 6. The checkpoint and its curve are one unit.

@pytest.mark.parametrize("checkpoint_number", [1, 2, 5])
def test_a_kill_between_the_two_renames_leaves_a_resumable_run(reference, tmp_path, monkeypatch,
                                                               checkpoint_number):
  real, calls = os.replace, []

  def replace(src, dst):
    calls.append(dst)
    # config.json first, then two files per checkpoint: die before the second of the k-th.
    if len(calls) == 1 + 2 * checkpoint_number:
      raise Killed
    real(src, dst)

  monkeypatch.setattr(os, "replace", replace)
  with pytest.raises(Killed):
    learning.run(CONFIG, tmp_path, checkpoint_every_episodes=5)
  monkeypatch.setattr(os, "replace", real)
  if checkpoint_number == 1:          # no checkpoint yet: the folder takes a fresh start
    assert not (tmp_path / "checkpoint.npz").exists()
    learning.run(CONFIG, tmp_path)
  else:
    learning.run(None, tmp_path, resume=True)
  assert curve_text(tmp_path) == curve_text(reference)


KILLABLE = textwrap.dedent("""
    import pathlib, sys
    from keepaway_mj.experiments import learning
    out = pathlib.Path(sys.argv[1])
    resume = (out / "checkpoint.npz").exists()
    config = learning.LearnConfig(hours=0.1, seed=5)
    print("ready", flush=True)
    learning.run(None if resume else config, out, resume=resume, checkpoint_every_episodes=1)
""")


def test_sigkills_at_random_moments_never_spoil_the_run(reference, tmp_path):
  out = tmp_path / "run"

  def start():
    p = subprocess.Popen([sys.executable, "-c", KILLABLE, str(out)], cwd=ROOT,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert p.stdout.readline() == "ready\n", p.communicate()
    return p

  # How long a whole run takes here, after its imports: the kills fall within it.
  p = start()
  began = time.monotonic()
  assert p.wait(timeout=300) == 0, p.communicate()
  length_s = time.monotonic() - began
  assert curve_text(out) == curve_text(reference)
  shutil.rmtree(out)
  rng, killed, episodes = random.Random(10), 0, len(curve_text(reference).splitlines()) - 1
  for _ in range(10):
    # A resumed run has only the rest to play: the kill falls within that.
    done = len(curve_text(out).splitlines()) - 1 if (out / "curve.csv").exists() else 0
    p = start()
    time.sleep(rng.uniform(0, length_s * max(1 - done / episodes, 0.2)))
    p.kill()
    code = p.wait(timeout=60)
    p.stdout.close()
    p.stderr.close()
    killed += code == -signal.SIGKILL
    if code == 0:            # it finished before the kill: start another run
      shutil.rmtree(out)
  assert killed >= 7         # most kills fell inside a run (else the test tests nothing)
  p = start()
  assert p.wait(timeout=300) == 0, p.communicate()
  assert curve_text(out) == curve_text(reference)
  assert not list(out.glob(".*.tmp"))


# 7. SIGINT and SIGTERM checkpoint and say how to resume.

@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_checkpoints_and_says_how_to_resume(tmp_path, signum):
  out = tmp_path / "run"
  p = subprocess.Popen([sys.executable, "train.py", "learn", "--hours", "5", "--seed", "2",
                        "--out", str(out)], cwd=ROOT, stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, text=True)
  wait_for(out / "config.json", p)
  time.sleep(1.0)
  p.send_signal(signum)
  stdout, stderr = p.communicate(timeout=120)
  assert p.returncode == 128 + signum, stderr
  assert "Traceback" not in stderr
  last = stderr.strip().splitlines()[-1]
  assert f"--resume {out}" in last and signal.Signals(signum).name in last, stderr
  saved = learning.load_checkpoint(out / "checkpoint.npz")     # written on the signal, not at 2 min
  episodes = int(saved["episodes"])
  assert episodes >= 1 and len(curve.read(out / "curve.csv")) == episodes
  with pytest.raises(KeyboardInterrupt):       # it resumes
    learning.run(None, out, resume=True, interrupt_after=1)


# 8. Temporary files killed writes left behind are removed.

def no_space(*args, **kwargs):
  raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))


def last_line(capsys) -> str:
  err = capsys.readouterr().err
  assert "Traceback" not in err, err
  return err.strip().splitlines()[-1]


def test_a_full_disk_on_resume_is_one_clear_line_and_keeps_the_last_checkpoint(
    reference, tmp_path, monkeypatch, capsys):
  folder = tmp_path / "run"
  shutil.copytree(reference, folder)
  before = (folder / "checkpoint.npz").read_bytes()
  monkeypatch.setattr(np, "savez_compressed", no_space)      # the checkpoint's write
  assert cli.main(["learn", "--resume", str(folder), "--hours", "0.15"]) == 1
  line = last_line(capsys)
  assert line.endswith(f"error: no space left on the device to write in {folder}; the files "
                       "written before are kept (a learning run keeps its last checkpoint): free "
                       "some space and run the command again"), line
  assert (folder / "checkpoint.npz").read_bytes() == before
  assert not list(folder.glob(f".*{atomic.TMP_SUFFIX}"))
  monkeypatch.undo()
  assert learning.run(None, folder, resume=True)["episodes"] == \
      len(curve.read(reference / "curve.csv"))


def test_a_full_disk_at_a_runs_start_is_one_clear_line(tmp_path, monkeypatch, capsys):
  monkeypatch.setattr(json, "dump", no_space)      # config.json, the run's first file
  assert cli.main(["learn", "--hours", "0.01", "--out", str(tmp_path / "run")]) == 1
  assert f"no space left on the device to write in {tmp_path / 'run'};" in last_line(capsys)
  assert sorted(p.name for p in (tmp_path / "run").iterdir()) == [".lock"]


def test_leftover_temporary_files_are_removed_on_start_and_on_resume(tmp_path):
  config = learning.LearnConfig(hours=0.01, seed=1)
  leftovers = (".checkpoint.npz.k2j3h4.tmp", ".curve.csv.a8d7f6.tmp", ".summary.json.x1.tmp")

  def litter():
    tmp_path.mkdir(exist_ok=True)
    for name in leftovers:
      (tmp_path / name).write_bytes(b"half a file")
    (tmp_path / "notes.txt").write_text("mine")

  litter()
  learning.run(config, tmp_path)
  assert not list(tmp_path.glob(".*.tmp"))
  litter()
  learning.run(None, tmp_path, resume=True)
  assert not list(tmp_path.glob(".*.tmp"))
  assert (tmp_path / "notes.txt").read_text() == "mine"


# 9. One run per folder.

def test_a_second_run_into_the_same_folder_refuses(tmp_path):
  out = tmp_path / "run"
  first = subprocess.Popen([sys.executable, "train.py", "learn", "--hours", "5", "--out", str(out)],
                           cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
  try:
    wait_for(out / "config.json", first)
    second = train("learn", "--hours", "0.01", "--seed", "4", "--out", out, timeout=120)
    assert second.returncode == 2 and "in use by another run" in second.stderr, second.stderr
    assert json.loads((out / "config.json").read_text())["seed"] == 0    # the first run's
    with pytest.raises(ValueError, match="in use"):
      learning.run(learning.LearnConfig(hours=0.01, seed=4), out)
  finally:
    first.kill()
    first.communicate()
  # The kernel dropped the killed run's lock: the folder can be used again.
  learning.run(learning.LearnConfig(hours=0.01, seed=4), out)
  assert json.loads((out / "config.json").read_text())["seed"] == 4


def test_figure7_refuses_a_folder_in_use(tmp_path):
  from keepaway_mj.experiments import figure7
  from keepaway_mj.records import runs
  with runs.locked(tmp_path):          # another process's lock, as far as flock can tell
    with pytest.raises(ValueError, match="in use by another run"):
      figure7.run(figure7.Figure7Config(hours=0.01, bench_episodes=5, out=str(tmp_path)))
  assert not (tmp_path / "summary.json").exists()


# 10. A checkpoint knows its run and its curve.

def test_resume_refuses_another_runs_checkpoint(reference, tmp_path):
  other = tmp_path / "other"
  learning.run(learning.LearnConfig(hours=0.1, seed=6), other)
  shutil.copy(reference / "checkpoint.npz", other / "checkpoint.npz")
  with pytest.raises(ValueError, match=r"another run.*seed 6 → 5"):
    learning.run(None, other, resume=True)


def test_resume_refuses_another_runs_checkpoint_even_with_the_same_settings(reference, tmp_path):
  # Same settings, another run's curve: a curve from an earlier attempt, cut to length.
  mine = tmp_path / "mine"
  shutil.copytree(reference, mine)
  rows = curve_text(reference).splitlines(keepends=True)
  (mine / "curve.csv").write_text(rows[0] + "".join(rows[2:]) + rows[1])
  with pytest.raises(ValueError, match="curve.csv does not match the checkpoint"):
    learning.run(None, mine, resume=True)


def test_resume_refuses_an_edited_curve(reference, tmp_path):
  mine = tmp_path / "mine"
  shutil.copytree(reference, mine)
  text = curve_text(mine)
  lines = text.splitlines(keepends=True)
  episode, hours, duration, reason = lines[3].strip().split(",")
  lines[3] = f"{episode},{hours},{float(duration) + 5:.1f},{reason}\n"
  (mine / "curve.csv").write_text("".join(lines))
  with pytest.raises(ValueError, match="curve.csv does not match the checkpoint"):
    learning.run(None, mine, resume=True)


# 11. Clean errors.

def test_a_missing_curve_is_a_clear_error_and_a_missing_summary_is_rewritten(reference, tmp_path):
  mine = tmp_path / "mine"
  shutil.copytree(reference, mine)
  (mine / "summary.json").unlink()
  result = learning.run(None, mine, resume=True)       # killed after the last checkpoint
  assert json.loads((mine / "summary.json").read_text()) == result
  assert result["episodes"] == len(curve.read(reference / "curve.csv"))
  (mine / "curve.csv").unlink()
  with pytest.raises(ValueError, match="curve.csv is missing"):
    learning.run(None, mine, resume=True)
  run = train("learn", "--resume", mine, timeout=120)
  assert run.returncode == 2 and "curve.csv is missing" in run.stderr
  assert "Traceback" not in run.stderr


def damaged(reference, folder, change) -> pathlib.Path:
  shutil.copytree(reference, folder)
  with np.load(reference / "checkpoint.npz", allow_pickle=False) as f:
    arrays = {k: f[k] for k in f.files}
  change(arrays)
  with open(folder / "checkpoint.npz", "wb") as f:
    np.savez(f, **arrays)
  return folder


DAMAGE = {
    "no action counts": lambda a: a.pop("action_counts"),
    "no learner state": lambda a: a.pop("learner_random"),
    "no run identity": lambda a: a.pop("run_id"),
    "counts as text": lambda a: a.update(episodes=np.array("many")),
    "wall time as a list": lambda a: a.update(wall_s=np.zeros(3)),
    "weights flat": lambda a: a.update(weights=a["weights"].ravel()),
    "weights of another size": lambda a: a.update(weights=a["weights"][:, :, :100]),
    "weights not finite": lambda a: a["weights"].__setitem__((0, 1, 2), np.nan),
    "headings as text": lambda a: a.update(headings=np.array(["north"] * 5)),
    "config with an unknown key": lambda a: a.update(config=np.array('{"alphaa": 0.1}')),
    "config a list": lambda a: a.update(config=np.array("[1, 2]")),
    "config bad JSON": lambda a: a.update(config=np.array("{hours: 1")),
    "learner state bad JSON": lambda a: a.update(learner_random=np.array("{")),
}


@pytest.mark.parametrize("damage", DAMAGE)
def test_a_damaged_checkpoint_is_a_clear_error(reference, tmp_path, damage):
  folder = damaged(reference, tmp_path / "run", DAMAGE[damage])
  with pytest.raises(ValueError, match="checkpoint|run config"):
    learning.run(None, folder, resume=True)
  with pytest.raises(ValueError, match="checkpoint|run config"):
    greedy.evaluate(folder, 1, 0)


def test_non_finite_weights_are_named_as_such(reference, tmp_path):
  folder = damaged(reference, tmp_path / "run", DAMAGE["weights not finite"])
  message = f"checkpoint {folder / 'checkpoint.npz'} is damaged: its weights are not finite"
  with pytest.raises(ValueError, match=re.escape(message)):
    learning.run(None, folder, resume=True)
  with pytest.raises(ValueError, match=re.escape(message)):
    greedy.evaluate(folder, 1, 0)


def test_an_older_checkpoint_is_evaluated_but_not_resumed(reference, tmp_path):
  def version_2(arrays):
    for key in ("run_id", "curve_sha256"):
      arrays.pop(key)
    arrays["version"] = np.array(2)

  folder = damaged(reference, tmp_path / "run", version_2)
  assert greedy.evaluate(folder, 2, 0)["episodes"] == 2
  with pytest.raises(ValueError, match="older keepaway-mj.*not resumed"):
    learning.run(None, folder, resume=True)


def test_a_damaged_checkpoint_gives_no_traceback_on_the_command_line(reference, tmp_path):
  folder = damaged(reference, tmp_path / "run", DAMAGE["no action counts"])
  for flags in (["learn", "--resume", folder], ["evaluate", "--checkpoint", folder, "--out",
                                                 tmp_path / "eval"]):
    run = train(*flags, timeout=120)
    assert run.returncode == 2 and "Traceback" not in run.stderr, run.stderr
    assert "action_counts" in run.stderr


@pytest.mark.parametrize("flags", [["learn", "--hours", "1e-9"], ["figure7", "--hours", "0.00001"]])
def test_runs_too_short_for_one_cycle_are_refused_before_making_a_folder(tmp_path, flags):
  run = train(*flags, "--out", tmp_path / "o", timeout=120)
  assert run.returncode == 2 and "hours must be at least one cycle" in run.stderr, run.stderr
  assert not (tmp_path / "o").exists()


def a_file(tmp_path) -> pathlib.Path:
  path = tmp_path / "a_file"
  path.write_text("x")
  return path


# Each command with a bad path, and enough work that doing it first would time the test out.
@pytest.mark.parametrize("command", [
    ["learn", "--hours", "10000", "--out", "{file}"],
    ["learn", "--hours", "10000", "--out", "{file}/run"],
    ["learn", "--hours", "10000", "--out", "{tmp}/run", "--rerun", "{tmp}/missing/play.rrd"],
    ["learn", "--hours", "10000", "--out", "{tmp}/run", "--rerun", "{tmp}"],
    ["evaluate", "--checkpoint", "{run}", "--episodes", "1000000", "--out", "{file}"],
    ["evaluate", "--checkpoint", "{run}", "--episodes", "1000000", "--out", "{tmp}/e",
     "--rerun", "{tmp}/missing/play.rrd"],
    ["policy-eval", "--decision-steps", "100000000", "--out", "{file}"],
    ["policy-eval", "--decision-steps", "100000000", "--out", "{file}/deeper"],
    ["figure7", "--hours", "10000", "--out", "{file}"],
    ["benchmarks", "--episodes", "1000000", "--out", "{file}"],
    ["replay", "--episodes", "100000", "--rerun", "{tmp}/missing/replay.rrd"],
    # Places no one may write, whatever their permission bits tell root.
    ["learn", "--hours", "10000", "--out", "/sys/x"],
    ["learn", "--hours", "10000", "--out", "/proc/x"],
    ["figure7", "--hours", "10000", "--out", "/proc"],
    ["learn", "--hours", "10000", "--out", "{tmp}/run", "--rerun", "/proc/x.rrd"],
    ["replay", "--episodes", "100000", "--rerun", "/proc/x.rrd"],
])
def test_bad_paths_are_refused_before_any_work(reference, tmp_path, command):
  names = dict(file=a_file(tmp_path), tmp=tmp_path, run=reference)
  run = train(*[c.format(**names) for c in command], timeout=120)
  assert run.returncode == 2, run.stderr
  assert "Traceback" not in run.stderr
  assert "--out" in run.stderr or "--rerun" in run.stderr, run.stderr


def test_a_dot_dot_after_a_missing_folder_is_refused_and_makes_nothing(tmp_path):
  run = train("learn", "--hours", "10000", "--out", tmp_path / "a" / ".." / "b", timeout=120)
  assert run.returncode == 2 and "Traceback" not in run.stderr, run.stderr
  assert f"{tmp_path / 'a'} is not a folder, so '..' after it leads nowhere" in run.stderr
  assert list(tmp_path.iterdir()) == []
  (tmp_path / "a").mkdir()         # with a, the path is a plain one
  run = train("learn", "--hours", "0.001", "--out", tmp_path / "a" / ".." / "b", timeout=120)
  assert run.returncode == 0, run.stderr
  assert sorted(p.name for p in tmp_path.iterdir()) == ["a", "b"]


def test_ctrl_c_while_starting_up_is_one_line_and_status_130(tmp_path):
  p = subprocess.Popen([sys.executable, "train.py", "learn", "--hours", "1", "--out",
                        str(tmp_path / "run")], cwd=ROOT, stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, text=True)
  time.sleep(0.5)       # importing its modules takes a couple of seconds
  p.send_signal(signal.SIGINT)
  _, stderr = p.communicate(timeout=120)
  assert (p.returncode, stderr) == (130, "interrupted\n")
  assert not (tmp_path / "run").exists()


@pytest.mark.skipif(os.geteuid() == 0, reason="root may write anywhere")
def test_an_unwritable_folder_is_refused(tmp_path):
  locked = tmp_path / "locked"
  locked.mkdir(mode=0o500)
  run = train("learn", "--hours", "10000", "--out", locked / "run", timeout=120)
  assert run.returncode == 2 and "cannot write" in run.stderr, run.stderr


# 12. --resume continues the same run; only --hours may extend it.

def test_resume_with_more_hours_extends_a_finished_run(reference, tmp_path):
  learning.run(learning.LearnConfig(hours=0.05, seed=5), tmp_path)
  assert cli.main(["learn", "--resume", str(tmp_path), "--hours", "0.1"]) == 0
  assert curve_text(tmp_path) == curve_text(reference)
  assert json.loads((tmp_path / "config.json").read_text())["hours"] == 0.1
  assert learning.config_from_checkpoint(learning.load_checkpoint(
      tmp_path / "checkpoint.npz")) == CONFIG


@pytest.fixture(scope="module")
def fast_run(tmp_path_factory):
  """A finished run at α = 0.25 (not the default 0.125)."""
  out = tmp_path_factory.mktemp("fast")
  learning.run(learning.LearnConfig(hours=0.02, alpha=0.25, seed=1), out)
  return out


@pytest.mark.parametrize("flags,words", [
    (["--alpha", "0.5"], "alpha 0.25 → 0.5"),
    (["--alpha", "0.125"], "alpha 0.25 → 0.125"),      # the default, given: still a change
    (["--seed", "3"], "seed 1 → 3"),
    (["--lam", "0.5"], "lam does not apply"),
    (["--learner", "sarsa"], "learner 'q' → 'sarsa'"),
    (["--vision", "limited"], "vision"),
    (["--out", "elsewhere"], "--out does not apply"),
    (["--hours", "0.001"], "already trained"),
    (["--hours", "1e-9"], "at least one cycle"),
])
def test_resume_refuses_flags_that_would_change_the_run(fast_run, capsys, flags, words):
  def files():
    return {p.name: p.read_bytes() for p in fast_run.iterdir() if not p.name.startswith(".")}

  before = files()
  with pytest.raises(SystemExit) as exit_:
    cli.main(["learn", "--resume", str(fast_run), *flags])
  assert exit_.value.code == 2
  assert words in capsys.readouterr().err
  assert files() == before


def test_resume_accepts_the_runs_own_settings(fast_run):
  assert cli.main(["learn", "--resume", str(fast_run), "--alpha", "0.25", "--seed", "1",
                   "--checkpoint-minutes", "5"]) == 0


# 14. Result files: the umask's permissions, strict JSON.

@pytest.mark.parametrize("umask", [0o022, 0o077, 0o002])
def test_result_files_respect_the_umask(tmp_path, umask):
  old = os.umask(umask)
  try:
    atomic.write_json(tmp_path / "a.json", {"x": 1})
    with atomic.replacing(tmp_path / "b.npz", "wb") as f:
      np.savez(f, x=np.zeros(2))
  finally:
    os.umask(old)
  for name in ("a.json", "b.npz"):
    assert (tmp_path / name).stat().st_mode & 0o777 == 0o666 & ~umask


def test_a_runs_files_are_readable_by_others_under_umask_022(tmp_path):
  old = os.umask(0o022)
  try:
    learning.run(learning.LearnConfig(hours=0.01, seed=2), tmp_path)
  finally:
    os.umask(old)
  for name in ("config.json", "curve.csv", "checkpoint.npz", "summary.json", "learning_curve.png"):
    assert (tmp_path / name).stat().st_mode & 0o777 == 0o644, name


def strict_json(text):
  def refuse(constant):
    raise ValueError(f"{constant} is not JSON")
  return json.loads(text, parse_constant=refuse)


def test_json_results_are_strict_and_an_unlimited_time_limit_is_null(tmp_path):
  atomic.write_json(tmp_path / "c.json", {"time_limit": math.inf, "nested": [np.float64(-math.inf),
                                                                            {"x": math.nan}],
                                          "hours": 1.5})
  assert strict_json((tmp_path / "c.json").read_text()) == {
      "time_limit": None, "nested": [None, {"x": None}], "hours": 1.5}
  from keepaway_mj import tasks
  env = tasks.load(time_limit=strict_json((tmp_path / "c.json").read_text())["time_limit"])
  assert env.task.config["time_limit"] is None      # read back: unlimited again


# 15. policy-eval: data sets that mean something.

@pytest.mark.parametrize("kwargs,word", [
    ({"decision_steps": 500, "test_steps": 100}, "decision_steps must be at least 2000"),
    ({"decision_steps": 100_000, "test_steps": 10}, "test_steps must be at least 1000"),
    ({"decision_steps": 8000, "test_steps": 7500}, "leave at least 1000"),
])
def test_policy_eval_refuses_train_or_test_sets_too_small(kwargs, word):
  with pytest.raises(ValueError, match=word):
    pe.EvalConfig(**kwargs).check()


def test_policy_eval_refuses_too_few_test_episodes():
  # 2,000 steps in episodes of 100 decision steps: the test part holds 10 episodes.
  n = 2000
  data = {"states": np.zeros((n, 13)), "episode": np.repeat(np.arange(n // 100), 100),
          "cycle": np.tile(np.arange(100), n // 100), "returns": -np.ones(n)}
  with pytest.raises(ValueError, match="10 test episodes"):
    pe.analyse(data, pe.EvalConfig(decision_steps=n, test_steps=1000))


def test_policy_eval_checks_a_reused_datasets_width(tmp_path):
  config = pe.EvalConfig(decision_steps=2000, test_steps=1000, out=str(tmp_path))
  n = 2400
  with open(tmp_path / "dataset.npz", "wb") as f:
    np.savez(f, states=np.zeros((n, 12)), episode=np.repeat(np.arange(n // 12), 12),
             cycle=np.tile(np.arange(12), n // 12), returns=-np.ones(n))
  atomic.write_json(tmp_path / "collection.json", {k: getattr(config, k)
                                                   for k in pe.COLLECTION_KEYS})
  with pytest.raises(ValueError, match="12 state variables per step, 3v2 has 13"):
    pe.run(config)


@pytest.mark.parametrize("p,text", [(0.0, "p < 0.001"), (0.0005, "p < 0.001"),
                                    (0.002, "p = 0.002"), (0.04, "p = 0.04"), (0.65, "p = 0.65"),
                                    (1.0, "p = 1.00")])
def test_p_values_are_printed_at_the_resolution_of_the_bootstrap(p, text):
  assert pe.format_p(p) == text


def test_the_docs_document_collection_json():
  page = (ROOT / "docs" / "results" / "policy_evaluation.md").read_text()
  at = page.index("collection.json")
  for key in pe.COLLECTION_KEYS:
    assert f"`{key}`" in page[at:at + 800], key
