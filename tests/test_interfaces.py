"""The standard tools on our envs: the README's and docs' tested commands, and frames where OpenGL works.

The tests run with MUJOCO_GL=disable, so whatever renders runs in a subprocess with
MUJOCO_GL=egl (or osmesa), and is skipped where neither can start.
"""

import importlib.util
import os
import pathlib
import re
import subprocess
import sys

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]
TESTED = r"<!-- test: (\w+) -->\n```python\n(.*?)```"
FOUND = [(name, code, path) for path in DOCS for name, code in re.findall(TESTED, path.read_text(), re.S)]
BLOCKS = {name: code for name, code, _ in FOUND}


def needs(module: str) -> None:
  if importlib.util.find_spec(module) is None:
    pytest.skip(f"{module} is not installed")


def run_block(name: str, *replace: tuple[str, str]) -> dict:
  """Runs the docs' block `name` (with `replace` pairs applied) here; returns its globals."""
  code = BLOCKS[name]
  for old, new in replace:
    assert old in code
    code = code.replace(old, new)
  scope = {"__name__": f"readme_{name}"}
  exec(compile(code, f"docs[{name}]", "exec"), scope)
  return scope


def python(code: str, backend: str, cwd, timeout=300) -> subprocess.CompletedProcess:
  """Runs `code` in a fresh interpreter on this checkout with MUJOCO_GL=`backend`."""
  env = {**os.environ, "MUJOCO_GL": backend, "PYTHONPATH": str(ROOT)}
  return subprocess.run([sys.executable, "-c", code], env=env, cwd=cwd, capture_output=True,
                        text=True, timeout=timeout)


@pytest.fixture(scope="module")
def gl(tmp_path_factory):
  """The first of egl and osmesa with which a renderer starts here (else the test is skipped)."""
  for backend in ("egl", "osmesa"):
    check = "from keepaway_mj.views import frames; frames.check_renderer()"
    if python(check, backend, tmp_path_factory.mktemp("gl"), timeout=120).returncode == 0:
      return backend
  pytest.skip("no OpenGL renderer starts here with MUJOCO_GL=egl or osmesa")


def test_the_docs_show_every_standard_tool_once():
  assert len(FOUND) == len(BLOCKS), "two tested blocks share a name"
  assert set(BLOCKS) == {"vector", "sb3", "sb3_gymnasium", "record_video", "supersuit", "keepers",
                         "quick_gymnasium"}


def test_readme_quick_start_plays_an_episode(capsys):
  scope = run_block("quick_gymnasium")
  info = scope["info"]
  assert info["end_reason"] in ("taken", "out") and scope["done"]
  # The rewards add up to the episode's simulated time from the first decision on.
  assert 0 < scope["total"] <= info["cycles"] * 0.1 + 1e-9
  assert capsys.readouterr().out.strip().endswith(f"ended {info['end_reason']}")


@pytest.mark.parametrize("mode", ["async", "sync"])
def test_readme_vector_env(mode):
  scope = run_block("vector", ('"async"', f'"{mode}"'))
  assert scope["obs"].shape == (2, 13) and scope["info"]["forward"].dtype.kind == "i"


def test_readme_sb3_make_vec_env():
  needs("stable_baselines3")
  scope = run_block("sb3")
  assert scope["obs"].shape == (4, 13)
  envs = scope["envs"]
  for _ in range(100):
    envs.step(np.zeros(4, np.int64))
  envs.close()


def test_readme_make_vec_env_through_gymnasium_alone():
  scope = run_block("sb3_gymnasium")
  envs = scope["envs"]
  assert scope["obs"].shape == (4, 13) and envs.get_attr("render_mode") == ("rgb_array",) * 4
  envs.action_space.seed(0)
  returns, ends, reset_next = np.zeros(4), 0, np.zeros(4, bool)
  while ends < 8:
    obs, reward, terminated, truncated, info = envs.step(envs.action_space.sample())
    assert np.all(reward[reset_next] == 0)      # gymnasium's next-step autoreset
    returns += reward
    done = terminated | truncated
    for i in np.flatnonzero(done):
      # An episode's return is its duration after the first decision, in simulated s.
      assert info["episode"]["r"][i] == pytest.approx(returns[i])
      returns[i], ends = 0.0, ends + 1
    reset_next = done
  envs.close()


def test_readme_keepers_as_agents():
  needs("pettingzoo")
  scope = run_block("keepers")
  assert scope["env"].agents == [] and set(scope["rewards"]) == {"keeper_0", "keeper_1",
                                                                  "keeper_2"}
  assert all(scope["terminations"].values()) or all(scope["truncations"].values())


def test_readme_supersuit_on_the_pettingzoo_env():
  needs("supersuit")
  needs("pettingzoo")
  scope = run_block("supersuit")
  assert scope["obs"].shape == (10, 48) and scope["rewards"].shape == (10,)


def test_readme_record_video(gl, tmp_path):
  needs("moviepy")
  run = python(BLOCKS["record_video"], gl, tmp_path)
  assert run.returncode == 0, run.stderr[-3000:]
  for episode in range(3):
    assert (tmp_path / "videos" / f"rl-video-episode-{episode}.mp4").stat().st_size > 1000


RENDER_CHECKS = """
import math
import gymnasium
import numpy as np
import keepaway_mj
from gymnasium.utils.env_checker import check_env
from keepaway_mj.adapters.gym_env import KeepawayEnv
from keepaway_mj.adapters.pettingzoo_env import KeepawayParallelEnv

check_env(KeepawayEnv(render_mode="rgb_array"))          # with gymnasium's render check


def where(x, y, z, region):
  # The overhead camera looks straight down from 1.6 region with MuJoCo's 45° field of view.
  half = (1.6 * region - z) * math.tan(math.radians(22.5))
  return round(240 - y / half * 240), round(240 + x / half * 240)


def patch(frame, x, y, z, region):
  r, c = where(x, y, z, region)
  return frame[r - 3:r + 4, c - 3:c + 4].reshape(-1, 3).astype(int)


def check_frame(frame, physics, keepers, region):
  assert frame.shape == (480, 480, 3) and frame.dtype == np.uint8
  for i, (x, y) in enumerate(physics.positions()):
    p = patch(frame, x, y, 0.085 if i == 0 else 1.2, region)
    if i == 0:
      assert (p.min(axis=1) > 200).any(), ("ball", p)                  # white
    elif i <= keepers:
      assert (p[:, 2] > p[:, 0] + 40).any(), ("keeper", i, p)          # blue
    else:
      assert (p[:, 0] > p[:, 2] + 40).any(), ("taker", i, p)           # red


env = gymnasium.make("keepaway_mj/Keepaway-v6", render_mode="rgb_array", keepers=4, takers=3,
                     region=25.0)
env.reset(seed=0)
physics = env.unwrapped.runner.env.physics
first = env.render()
check_frame(first, physics, 4, 25.0)
for _ in range(5):
  env.step(0)
later = env.render()
check_frame(later, physics, 4, 25.0)
assert not np.array_equal(first, later)
env.reset(seed=1)                       # a new task and model: the camera follows
check_frame(env.render(), env.unwrapped.runner.env.physics, 4, 25.0)
env.close()

# Rendering changes nothing: an episode rendered every step is the one played unseen.
def episode(render):
  e = KeepawayEnv(render_mode="rgb_array")
  trace = [e.reset(seed=3)[0]]
  while True:
    obs, _, terminated, truncated, _ = e.step(1)
    trace.append(obs)
    if render:
      e.render()
    if terminated or truncated:
      return np.array(trace)
np.testing.assert_array_equal(episode(True), episode(False))

pz = KeepawayParallelEnv(render_mode="rgb_array")
pz.reset(seed=0)
check_frame(pz.render(), pz._env.physics, 3, 20.0)
pz.close()
print("frames ok")
"""


def test_frames_show_the_players_where_they_are(gl, tmp_path):
  run = python(RENDER_CHECKS, gl, tmp_path)
  assert run.returncode == 0 and "frames ok" in run.stdout, run.stderr[-3000:]


def test_replay_writes_a_video(gl, tmp_path):
  run = subprocess.run(
      [sys.executable, str(ROOT / "train.py"), "replay", "--episodes", "1", "--rerun",
       str(tmp_path / "r.rrd"), "--video", str(tmp_path / "r.gif")],
      env={**os.environ, "MUJOCO_GL": gl, "PYTHONPATH": str(ROOT)}, capture_output=True,
      text=True, timeout=300)
  assert run.returncode == 0, run.stderr[-3000:]
  from PIL import Image
  with Image.open(tmp_path / "r.gif") as gif:
    assert gif.size == (480, 480) and gif.n_frames > 20      # a frame a cycle
    assert gif.info["duration"] == 100                         # ms: one cycle, real time
  assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]   # no temporary left


def test_replay_video_without_a_renderer_stops_before_playing(tmp_path):
  run = subprocess.run(
      [sys.executable, str(ROOT / "train.py"), "replay", "--rerun", str(tmp_path / "r.rrd"),
       "--video", str(tmp_path / "r.gif")],
      env={**os.environ, "MUJOCO_GL": "disable", "PYTHONPATH": str(ROOT)}, capture_output=True,
      text=True, timeout=300)
  assert run.returncode == 2 and "MUJOCO_GL=egl" in run.stderr and "Traceback" not in run.stderr
  assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("name,word", [("r.avi", r"\.gif or \.mp4"), ("dir.gif", "folder")])
def test_replay_refuses_a_bad_video_name(tmp_path, name, word):
  from keepaway_mj.experiments import replay
  (tmp_path / "dir.gif").mkdir()
  with pytest.raises(ValueError, match=word):
    replay.record(replay.ReplayConfig(rerun=str(tmp_path / "r.rrd"), video=str(tmp_path / name)))
  assert not (tmp_path / "r.rrd").exists()


def headless_env(**extra) -> dict:
  """This process's environment as a headless machine's, with no MUJOCO_GL chosen."""
  drop = ("MUJOCO_GL", "PYOPENGL_PLATFORM", "DISPLAY", "WAYLAND_DISPLAY")
  return {**{k: v for k, v in os.environ.items() if k not in drop}, "PYTHONPATH": str(ROOT),
          **extra}


def test_check_env_passes_headless_with_no_mujoco_gl_set(tmp_path):
  from keepaway_mj import headless
  backend = headless.backend()
  if backend == "disable":
    pytest.skip("neither EGL nor OSMesa loads on this machine")
  code = ("import os, gymnasium, keepaway_mj\n"
          "from gymnasium.utils.env_checker import check_env\n"
          "check_env(gymnasium.make('keepaway_mj/Keepaway-v6'))     # renders every declared mode\n"
          "print(os.environ['MUJOCO_GL'])\n")
  run = subprocess.run([sys.executable, "-c", code], env=headless_env(), cwd=tmp_path,
                       capture_output=True, text=True, timeout=600)
  assert run.returncode == 0, run.stderr[-3000:]
  assert run.stdout.split()[-1] == backend


@pytest.mark.parametrize("given,chosen", [({"MUJOCO_GL": "osmesa"}, "osmesa"),
                                          ({"DISPLAY": ":0"}, None)])
def test_a_display_or_a_chosen_backend_is_left_alone(tmp_path, given, chosen):
  code = "import os, keepaway_mj; print(os.environ.get('MUJOCO_GL'))"
  run = subprocess.run([sys.executable, "-c", code], env=headless_env(**given), cwd=tmp_path,
                       capture_output=True, text=True, timeout=120)
  assert run.returncode == 0, run.stderr[-3000:]
  assert run.stdout.split()[-1] == str(chosen)
