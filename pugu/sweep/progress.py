"""A progress display for a running sweep: cells done, failed, rate, time left.

`ProgressDisplay` is a `pugu.sweep.runner.SweepObserver` drawing a
rich.progress bar on a terminal. The command line uses it only when standard
error is a terminal; piped runs show nothing until the final summary.
"""

from __future__ import annotations

from types import TracebackType

from rich.console import Console
from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    ProgressColumn,
    Task,
    TaskID,
    TextColumn,
    TimeElapsedColumn,
    TimeRemainingColumn,
)
from rich.text import Text

from pugu.sweep.spec import Cell
from pugu.sweep.store import CellRow


class _RateColumn(ProgressColumn):
    """Cells finished per second."""

    def render(self, task: Task) -> Text:
        speed = task.finished_speed or task.speed
        return Text(f"{speed:.1f} cells/s" if speed else "- cells/s")


class ProgressDisplay:
    """A live progress bar for one sweep; use as a context manager."""

    def __init__(self, console: Console, label: str) -> None:
        self._label = label
        self._failed = 0
        self._progress = Progress(
            TextColumn("{task.description}"),
            BarColumn(),
            MofNCompleteColumn(),
            TextColumn("{task.fields[failed]} failed"),
            _RateColumn(),
            TimeElapsedColumn(),
            TextColumn("left"),
            TimeRemainingColumn(),
            console=console,
        )
        self._task: TaskID | None = None

    def __enter__(self) -> ProgressDisplay:
        self._progress.start()
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        trace: TracebackType | None,
    ) -> None:
        self._progress.stop()

    def started(self, pending: int, finished: int) -> None:
        """Show a bar over the cells to run."""
        already = f" ({finished} already finished)" if finished else ""
        self._task = self._progress.add_task(
            f"{self._label}{already}", total=pending, failed=0
        )

    def finished(self, row: CellRow) -> None:
        """Advance; count the cell as failed if its job failed."""
        self._advance(failed=row.status == "error")

    def lost(self, cell: Cell, error: BaseException) -> None:
        """Advance and count the cell as failed."""
        self._advance(failed=True)

    def _advance(self, failed: bool) -> None:
        if self._task is None:
            return
        self._failed += failed
        self._progress.update(self._task, advance=1, failed=self._failed)
