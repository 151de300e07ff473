"""Fuzz tests: random and mutated inputs only ever raise a `PugError`."""
