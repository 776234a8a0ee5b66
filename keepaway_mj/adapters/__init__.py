"""Standard interfaces over the runner and the task: gymnasium (decision level), PettingZoo (cycle level)."""
