"""Copies of shipped scenarios, changed for a test, in a temporary folder.

`rover_copy` writes a rover scenario beside a copy of the rover knowledge
(its goal or some percept text replaced); `misspelt_vacuum` the vacuum
recharge scenario whose knowledge misspells one changed attribute.
"""

from __future__ import annotations

from pathlib import Path

from pugu.domains import DOMAINS_DIR


def rover_copy(
    folder: Path,
    name: str,
    goal: str | None = None,
    percepts: tuple[str, str] = ("", ""),
) -> Path:
    """A shipped rover scenario beside a copy of the knowledge.

    Its goal replaced by `goal`, the text of its percepts `percepts[0]` by
    `percepts[1]`.
    """
    rover = DOMAINS_DIR / "rover"
    (folder / "rover.pug").write_bytes((rover / "rover.pug").read_bytes())
    text = (rover / "scenarios" / f"{name}.pug").read_text(encoding="utf-8")
    text = text.replace('"../rover.pug"', '"rover.pug"')
    if percepts[0]:
        assert percepts[0] in text
        text = text.replace(*percepts)
    if goal is not None:
        start = text.index(":goals (") + len(":goals (")
        end = text.index(")))", start) + 2
        text = text[:start] + goal + text[end:]
    path = folder / f"{name}.pug"
    path.write_text(text, encoding="utf-8")
    return path


def misspelt_vacuum(folder: Path) -> Path:
    """Vacuum recharge whose drive process changes ^batery (the percepts: ^battery)."""
    vacuum = DOMAINS_DIR / "vacuum"
    knowledge = (vacuum / "vacuum.pug").read_text(encoding="utf-8")
    wrong = knowledge.replace(
        ":changes ((robot ^id ?r ^x ?v ^battery",
        ":changes ((robot ^id ?r ^x ?v ^batery",
    )
    assert wrong != knowledge
    (folder / "vacuum.pug").write_text(wrong, encoding="utf-8")
    text = (vacuum / "scenarios" / "recharge.pug").read_text(encoding="utf-8")
    path = folder / "recharge.pug"
    path.write_text(text.replace('"../vacuum.pug"', '"vacuum.pug"'), encoding="utf-8")
    return path
