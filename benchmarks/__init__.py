"""pugu's benchmark suite; run it with ``.venv/bin/python -m benchmarks``.

See benchmarks/README.md and docs/performance.md.
"""
