"""Learners that plug into the Figure-2 policy space: the paper's Q-learning and SMDP Sarsa."""
