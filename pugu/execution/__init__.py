"""Embodied execution (issue 8): perceive, infer, act, monitor and replan."""
