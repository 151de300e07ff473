"""Golden files of messages: the text a test expects, kept beside the test.

`expected_text` compares a command's output with ``golden/NAME.expected``
in the test's folder, or rewrites that file under ``--update-golden``.
"""

from __future__ import annotations

from pathlib import Path


def expected_text(test_file: str, name: str, text: str, update: bool) -> str:
    """The golden text ``golden/NAME.expected`` beside `test_file`.

    With `update`, the file is first written with `text` (so the comparison
    the caller makes holds, and the change shows in the diff).
    """
    path = Path(test_file).parent / "golden" / f"{name}.expected"
    if update:
        path.parent.mkdir(exist_ok=True)
        path.write_text(text, encoding="utf-8")
    return path.read_text(encoding="utf-8")
