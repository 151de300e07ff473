"""World files: knowledge for the knowledge world that differs from the agent's.

A world file is either a knowledge file (sections only: its processes, with
the parameters, functions and concepts they use, are the true dynamics), or
a problem file whose ``:knowledge`` and ``:settings`` make the world's
knowledge, for a world that is the domain with other parameter values::

    (scenario fast-drain
      :knowledge ("../vacuum.pug")
      :settings ((drive-cost 0.052) (suction-cost 0.013)))

A problem file used as a world file names no ``:percepts``, ``:controls`` or
``:goals``: the world's entities, controls and goals are the agent's
scenario's. The world's knowledge is loaded and checked with the agent's
problem file, so the scenario's entities and goals must fit it too; the
command line's ``--set`` applies to both, after the world file's settings.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

from pugu.errors import PugScenarioError
from pugu.kb.load import Problem, problem_of, read_documents, reader_limits
from pugu.lang.syntax import Value


def load_world(
    problem: Problem, path: Path | str, overrides: Iterable[tuple[str, Value]] = ()
) -> Problem:
    """The problem whose processes are the true dynamics of `problem`'s world.

    Raises:
        PugScenarioError: For a problem file with entities, controls or goals.
        PugError: For a file that cannot be read, built, checked or compiled.
    """
    overrides = list(overrides)
    files = read_documents(path, reader_limits(overrides))
    main = files[-1]
    scenario = main.document.scenario
    knowledge = files
    settings: list[tuple[str, Value]] = []
    if scenario is not None:
        for field, value in (
            ("percepts", scenario.percepts),
            ("controls", scenario.controls),
            ("goals", scenario.goals),
        ):
            if value:
                raise PugScenarioError(
                    f"world file {main.path} gives :{field}: expected only "
                    ":knowledge and :settings (the world's entities, controls and "
                    f"goals are scenario {problem.name}'s)",
                    scenario.span,
                )
        knowledge = files[:-1]
        settings = [(s.name, s.value) for s in scenario.settings]
    agent = problem.files[-1]
    return problem_of((*knowledge, agent), [*settings, *overrides])
