"""A learning run's checkpoint, `checkpoint.npz`: weights, learner and task state, the run's identity.

Plain arrays, no pickle.  Version 3 adds the run's identity and its curve's checksum;
version 4 what the players carry from one episode to the next (their team's and world
model's records, and with quantised or limited vision the old field a late see shows).
Older checkpoints can be read, and so evaluated, but not resumed.
A run started from another's weights also holds `source_run_id`, that run's identity.
`load` checks the file's form; what its config means is the run's to check.
"""

import json
import pathlib

import numpy as np

from keepaway_mj import atomic

VERSION = 4
READABLE_VERSIONS = (2, 3, 4)
# Each array a checkpoint needs: its kind (numpy's dtype.kind letters) and dimensions.
ARRAYS = {"version": ("iu", 0), "config": ("U", 0), "learner_kind": ("U", 0),
          "weights": ("f", 3), "action_counts": ("iu", 1), "learner_random": ("U", 0),
          "task_random": ("U", 0), "headings": ("f", 1), "necks": ("f", 1),
          "episodes": ("iu", 0), "cycles": ("iu", 0), "wall_s": ("fiu", 0)}
IDENTITY_ARRAYS = {"run_id": ("U", 0), "curve_sha256": ("U", 0)}     # from version 3
CARRY_ARRAYS = {"team_memory": ("u", 1), "team_world": ("u", 1)}     # from version 4
OPTIONAL_ARRAYS = {"vision_old": ("f", 2)}
JSON_ARRAYS = ("config", "learner_random", "task_random")


def save(path, *, config: str, learner_kind: str, learner_state: dict, run_id: str,
         curve_sha256: str, task_state: dict, team_state: dict, episodes: int, cycles: int,
         wall_s: float, source_run_id: str | None = None) -> None:
  """Writes the checkpoint atomically; `config` is the run's config as JSON, `task_state` the
  task's `state()`, `team_state` the team's, `source_run_id` the identity of the run whose
  weights started it."""
  arrays = dict(learner_state)
  arrays.update(version=np.array(VERSION), config=np.array(config),
                learner_kind=np.array(learner_kind), run_id=np.array(run_id),
                curve_sha256=np.array(curve_sha256),
                task_random=np.array(json.dumps(task_state["random"])),
                # The coach carries the players' headings and necks over to the next episode.
                headings=task_state["headings"], necks=task_state["necks"],
                episodes=np.array(episodes), cycles=np.array(cycles), wall_s=np.array(wall_s),
                team_memory=team_state["team_memory"], team_world=team_state["team_world"])
  if "vision_old" in task_state:
    arrays["vision_old"] = task_state["vision_old"]
  if source_run_id is not None:
    arrays["source_run_id"] = np.array(source_run_id)
  with atomic.replacing(path, "wb") as f:
    np.savez_compressed(f, **arrays)


def task_state(saved: dict) -> dict:
  """The task's state as the checkpoint `saved` holds it, for the task's `load_state`."""
  state = {"random": json.loads(str(saved["task_random"])), "headings": saved["headings"],
           "necks": saved["necks"]}
  if "vision_old" in saved:
    state["vision_old"] = saved["vision_old"]
  return state


def team_state(saved: dict) -> dict:
  """The team's state as the checkpoint `saved` (version 4 or later) holds it."""
  return {"team_memory": saved["team_memory"], "team_world": saved["team_world"]}


def load(path) -> dict:
  """The checkpoint's arrays, or ValueError saying why it cannot be used."""
  path = pathlib.Path(path)
  try:
    with np.load(path, allow_pickle=False) as data:
      saved = {k: data[k] for k in data.files}
  except FileNotFoundError:
    raise ValueError(f"no checkpoint at {path}") from None
  except Exception as e:    # zipfile, zlib and numpy raise many kinds for a damaged file
    raise ValueError(f"checkpoint {path} is corrupt or truncated: {e}") from None
  missing = set(ARRAYS) - set(saved)
  if missing:
    raise ValueError(f"checkpoint {path} lacks {sorted(missing)}")
  version = saved["version"]
  if version.dtype.kind not in "iu" or version.ndim or int(version) not in READABLE_VERSIONS:
    raise ValueError(f"checkpoint {path} has version {version}, this keepaway-mj reads "
                     f"{', '.join(map(str, READABLE_VERSIONS))}")
  wanted = dict(ARRAYS, **(IDENTITY_ARRAYS if int(version) >= 3 else {}),
                **(CARRY_ARRAYS if int(version) >= 4 else {}),
                **{k: v for k, v in OPTIONAL_ARRAYS.items() if k in saved})
  for key, (kinds, ndim) in wanted.items():
    a = saved.get(key)
    if a is None:
      raise ValueError(f"checkpoint {path} lacks {key!r}")
    if a.dtype.kind not in kinds or a.ndim != ndim:
      raise ValueError(f"checkpoint {path} is damaged: {key!r} is a {a.ndim}-d {a.dtype} array")
  for key in JSON_ARRAYS:
    try:
      json.loads(str(saved[key]))
    except ValueError:
      raise ValueError(f"checkpoint {path} is damaged: {key!r} is not JSON") from None
  if min(int(saved["episodes"]), int(saved["cycles"])) < 0:
    raise ValueError(f"checkpoint {path} is damaged: negative counts")
  if not np.isfinite(saved["weights"]).all():
    raise ValueError(f"checkpoint {path} is damaged: its weights are not finite (NaN or inf)")
  return saved


def episodes(path) -> int:
  """The episodes a checkpoint at `path` has played (0 if there is none): where a resume starts."""
  try:
    with np.load(pathlib.Path(path), allow_pickle=False) as data:
      return int(data["episodes"])
  except FileNotFoundError:
    return 0
