"""Statistics over seeds: the mean with its Student-t interval, and Welch's t-test.

A sweep has few seeds (3 to 10), so intervals use Student's t with n − 1 degrees of
freedom rather than the normal 1.96; Welch's test allows the two samples different
variances (learned runs vary far more from seed to seed than a benchmark does).
"""

import math

import numpy as np
from scipy import stats

LEVEL = 0.95


def mean_interval(values, level: float = LEVEL) -> tuple[float, float]:
  """The mean of `values` and the half-width of its t-interval (nan with fewer than 2)."""
  x = np.asarray(values, dtype=float)
  if len(x) == 0:
    return math.nan, math.nan
  if len(x) < 2:
    return float(x[0]), math.nan
  t = stats.t.ppf(0.5 + level / 2, len(x) - 1)
  return float(x.mean()), float(t * x.std(ddof=1) / math.sqrt(len(x)))


def welch(a, b) -> dict:
  """Welch's two-sided t-test of equal means: t, its degrees of freedom and the p-value."""
  a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
  if len(a) < 2 or len(b) < 2:
    return {"t": math.nan, "df": math.nan, "p": math.nan}
  va, vb = a.var(ddof=1) / len(a), b.var(ddof=1) / len(b)
  diff = a.mean() - b.mean()
  if va + vb == 0:      # no spread at all: the means either differ or they do not
    return {"t": math.copysign(math.inf, diff) if diff else 0.0, "df": math.nan,
            "p": 0.0 if diff else 1.0}
  t = diff / math.sqrt(va + vb)
  df = (va + vb) ** 2 / (va ** 2 / (len(a) - 1) + vb ** 2 / (len(b) - 1))
  return {"t": float(t), "df": float(df), "p": float(2 * stats.t.sf(abs(t), df))}


def band(curves, grid, level: float = LEVEL) -> tuple[np.ndarray, np.ndarray]:
  """Mean and t-interval half-width, point by point, of curves sampled on one grid.

  `curves` is a (runs, points) array; a point where any run has no value (nan) is nan.
  """
  y = np.asarray(curves, dtype=float).reshape(-1, len(grid))
  mean = y.mean(axis=0)
  if len(y) < 2:
    return mean, np.full(len(grid), math.nan)
  t = stats.t.ppf(0.5 + level / 2, len(y) - 1)
  return mean, t * y.std(axis=0, ddof=1) / math.sqrt(len(y))


def format_interval(mean: float, half: float, unit: str = " s", digits: int = 2) -> str:
  """A mean with its interval as a table shows it: "13.58 ± 0.24 s" (no "±" if half is nan)."""
  if math.isnan(half):
    return f"{mean:.{digits}f}{unit}"
  return f"{mean:.{digits}f} ± {half:.{digits}f}{unit}"


def format_p(p: float) -> str:
  """A p-value as a table shows it: "< 0.001" below a thousandth."""
  if math.isnan(p):
    return "—"
  return "< 0.001" if p < 0.001 else f"{p:.3f}"
