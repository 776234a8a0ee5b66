"""Learning curves smoothed and plotted: a run's `learning_curve.png`, and the moving averages a sweep plots."""

import math

import numpy as np

from keepaway_mj.experiments import figures


def plot_curve(curve_rows, path, window: int, title: str) -> None:
  """A run's curve: its moving average against simulated hours, saved to `path`."""
  import matplotlib
  matplotlib.use("Agg")
  import matplotlib.pyplot as plt
  fig, ax = plt.subplots(figsize=(6.5, 4))
  plot_average(ax, curve_rows, window, None)
  ax.set_title(title, fontsize=9)
  figures.save(fig, path)
  plt.close(fig)


def moving_average(curve_rows, window: int):
  """(hours, means): the mean duration of every `window` consecutive episodes (window ≥ 1,
  at most the curve's length), at the simulated hours of the last of them."""
  hours = np.array([r[1] for r in curve_rows])
  durations = np.array([r[2] for r in curve_rows])
  return hours[window - 1:], np.convolve(durations, np.ones(window) / window, mode="valid")


def plot_average(ax, curve_rows, window: int, label) -> None:
  """Mean episode length over the last `window` episodes, against simulated hours."""
  w = max(1, min(window, len(curve_rows) // 5 or 1))
  ax.plot(*moving_average(curve_rows, w), label=label, linewidth=1.2)
  ax.set_xlabel("training time (simulated hours)")
  ax.set_ylabel(f"episode length (s), mean of the last {w:,} episodes")


def smoothed(rows: list, window: int, grid: np.ndarray) -> np.ndarray:
  """A run's mean of the last `window` episodes, at each point of `grid` (hours; nan before)."""
  w = min(window, len(rows))
  if w == 0:
    return np.full(len(grid), math.nan)
  at, mean = moving_average(rows, w)
  return np.where((grid >= at[0]) & (grid <= at[-1]), np.interp(grid, at, mean), math.nan)
