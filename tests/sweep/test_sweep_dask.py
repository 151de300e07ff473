"""The shipped sweep on a local Dask cluster gives the process pool's rows.

Needs the ``dist`` extra (``pip install -e '.[dev,dist]'``). The test starts
a ``LocalCluster`` of two worker processes; ``pugu sweep --cluster ADDRESS``
connects a ``Client`` to its scheduler and runs the same cells through
``client.get_executor()`` that ``--workers 2`` runs on a process pool.
"""

from __future__ import annotations

import importlib
import logging
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from pugu.cli import main
from pugu.sweep.store import open_store

distributed: Any = importlib.import_module("distributed")


@pytest.fixture(scope="module")
def cluster() -> Iterator[Any]:
    """Two single-threaded worker processes, as separate as remote machines."""
    with distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        silence_logs=logging.ERROR,
    ) as local:
        yield local


def untimed_rows(db: Path) -> list[tuple[Any, ...]]:
    with open_store(db, create=False) as store:
        return [row.untimed() for row in store.rows()]


def test_dask_cluster_and_process_pool_give_identical_rows(
    tmp_path: Path, cluster: Any, capsys: pytest.CaptureFixture[str]
) -> None:
    pool, dask = tmp_path / "pool.sqlite", tmp_path / "dask.sqlite"
    assert main(["sweep", "rover/rover", "--workers", "2", "--db", str(pool)]) == 0
    assert "24 ran in" in capsys.readouterr().out
    address = cluster.scheduler_address
    assert main(["sweep", "rover/rover", "--cluster", address, "--db", str(dask)]) == 0
    out = capsys.readouterr().out
    assert "24 ran in" in out and f"on Dask cluster {address} (2 workers)" in out
    pool_rows = untimed_rows(pool)
    assert len(pool_rows) == 24
    assert untimed_rows(dask) == pool_rows
