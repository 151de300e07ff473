"""Explanations of a planning run, answered from its trace alone (``pugu explain``).

`reading` loads a trace into typed events, `motions` and `tasks` rebuild
the motion searches and the task-planner nodes from them, `answers` puts
the answers together (and narrows them to one structure for ``--why``),
and `render` prints them for a person.
"""
