"""Sweeps: many planning cells from one TOML file, run in parallel and stored.

`spec` reads a sweep file into cells, `jobs` holds what a cell runs, `runner`
sends cells through a `concurrent.futures.Executor` (a process pool or a Dask
cluster), `store` keeps one SQLite row per finished cell, and `report` and
`plot` summarise a results database. See docs/sweeps.md.
"""
