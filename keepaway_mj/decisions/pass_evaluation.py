"""The pass-evaluation function: how likely a pass to teammate f is to succeed.

CMUnited-99 trained a C4.5 decision tree offline on simulated passes; we train a
logistic regression offline on passes simulated in this project (see
`scripts/train_pass_evaluator.py`), on features read from the passer's state
variables.  The trained function ships as a small JSON file beside this module, with the
server physics it was trained on (`physics()`); after a change to that physics a test asks
for the retraining.
"""

import dataclasses
import json
import math
import pathlib

import numpy as np

from keepaway_mj import atomic, params

DEFAULT_PATH = pathlib.Path(__file__).resolve().parent / "pass_evaluator.json"
FEATURES = ("dist(K1,Kf)", "dist(Kf,C)", "min_dist(Kf,T)", "min_ang(Kf,K1,T)", "dist(K1,T1)")


def physics() -> dict:
  """The server physics in `params` that the simulated passes played by, as JSON holds it."""
  parts = {"timing": params.TIMING, "ball": params.BALL, "player": params.PLAYER,
           "kick": params.KICK, "dash": params.DASH, "turn": params.TURN,
           "collision": params.COLLISION}
  return json.loads(json.dumps({name: dataclasses.asdict(part) for name, part in parts.items()}))


def physics_changes(recorded) -> list[str]:
  """What differs between the `recorded` physics and `params` now, one line each."""
  now = physics()
  if not isinstance(recorded, dict):
    return [f"no physics recorded (expected {sorted(now)})"]
  return [f"{part}.{name}: trained on {recorded.get(part, {}).get(name)!r}, now {value!r}"
          for part, values in now.items() for name, value in values.items()
          if recorded.get(part, {}).get(name) != value]


def feature_indices(f: int, layout) -> list[int]:
  """Where the FEATURES of a pass to teammate f (0 = nearest) sit in the state variables."""
  return [layout.k1_mates.start + f, layout.mate_centre.start + f, layout.mate_open.start + f,
          layout.mate_angle.start + f, layout.k1_t1]


def features(state: np.ndarray, f: int, layout) -> np.ndarray:
  """The FEATURES of a pass to teammate f (0 = nearest) from the passer's state variables."""
  return state[feature_indices(f, layout)]


class PassEvaluator:
  """A logistic model: P(success) = σ(w · (x − mean)/std + b)."""

  def __init__(self, mean, std, weights, bias, meta=None):
    self.mean, self.std = np.asarray(mean, float), np.asarray(std, float)
    self.weights, self.bias = np.asarray(weights, float), float(bias)
    self.meta = dict(meta or {})
    shapes = {self.mean.shape, self.std.shape, self.weights.shape}
    if shapes != {(len(FEATURES),)} or not np.all(np.isfinite(self.weights)) or not (
        np.all(self.std > 0) and math.isfinite(self.bias)):
      raise ValueError(f"a pass evaluator needs finite mean, std > 0 and weights of length "
                       f"{len(FEATURES)} and a finite bias")

  def probability(self, x: np.ndarray) -> np.ndarray:
    """P(success) for feature rows x (..., len(FEATURES))."""
    z = ((np.asarray(x) - self.mean) / self.std) @ self.weights + self.bias
    return 1.0 / (1.0 + np.exp(-z))

  @classmethod
  def fit(cls, x: np.ndarray, y: np.ndarray, l2: float = 1e-3, meta=None) -> "PassEvaluator":
    """Maximum-likelihood logistic regression (Newton's method, a little L2) on standardised x."""
    mean, std = x.mean(axis=0), x.std(axis=0) + 1e-9
    z = np.hstack([(x - mean) / std, np.ones((len(x), 1))])
    w = np.zeros(z.shape[1])
    for _ in range(50):
      p = 1.0 / (1.0 + np.exp(-z @ w))
      gradient = z.T @ (p - y) + l2 * w
      hessian = (z * (p * (1 - p))[:, None]).T @ z + l2 * np.eye(len(w))
      step = np.linalg.solve(hessian, gradient)
      w -= step
      if np.abs(step).max() < 1e-10:
        break
    return cls(mean, std, w[:-1], w[-1], meta)

  def to_json(self) -> dict:
    return {"model": "logistic regression on standardised features", "features": list(FEATURES),
            "mean": self.mean.tolist(), "std": self.std.tolist(),
            "weights": self.weights.tolist(), "bias": self.bias, **self.meta}

  def save(self, path=DEFAULT_PATH) -> None:
    """Writes the model as JSON, atomically."""
    atomic.write_json(path, self.to_json())

  @classmethod
  def load(cls, path=DEFAULT_PATH) -> "PassEvaluator":
    """Reads a model written by `save`, or raises ValueError saying what is wrong with it."""
    try:
      data = json.loads(pathlib.Path(path).read_text())
      if tuple(data["features"]) != FEATURES:
        raise ValueError(f"its features are {data['features']}, expected {list(FEATURES)}")
      meta = {k: v for k, v in data.items()
              if k not in ("model", "features", "mean", "std", "weights", "bias")}
      return cls(data["mean"], data["std"], data["weights"], data["bias"], meta)
    except FileNotFoundError:
      raise ValueError(f"no pass evaluator at {path}; run scripts/train_pass_evaluator.py") from None
    except (OSError, json.JSONDecodeError, KeyError, TypeError, ValueError) as e:
      raise ValueError(f"pass evaluator {path} is unreadable: {e}") from None
