"""pugu: the PUG/U cognitive architecture for embodied agents.

Knowledge (concepts, skills, motives, processes) is written in a small
s-expression language; pugu infers beliefs, simulates intentions, and plans
motions and tasks with it.
"""

from __future__ import annotations

__version__ = "0.1.0"

__all__ = ["__version__"]
