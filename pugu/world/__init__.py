"""Worlds an agent executes its plans in: the interface and a built-in world."""
