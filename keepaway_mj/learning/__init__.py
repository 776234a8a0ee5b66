"""Learners that plug into the Figure-2 policy space: the paper's Q-learning and SMDP Sarsa.

Importing the package registers both in `LEARNERS`.
"""

from keepaway_mj.learning import q_learning, sarsa  # noqa: F401  (they register themselves)
from keepaway_mj.learning.base import LEARNERS, OPTIONS, defaults

__all__ = ["LEARNERS", "OPTIONS", "defaults"]
