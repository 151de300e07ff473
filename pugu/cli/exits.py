"""The command line's exit codes, shared by `pugu.cli` and its commands.

0 clean or solved; 1 problems found, no plan, a partial plan or a failed run
(an internal error counts as a failed run); 2 bad input or usage; 3 a
resource limit reached; 130 interrupted (SIGINT, Ctrl-C); 143 terminated
(SIGTERM). docs/reliability.md has the whole policy.
"""

from __future__ import annotations

EXIT_OK = 0
EXIT_PROBLEMS = 1
EXIT_BAD_INPUT = 2
EXIT_RESOURCE = 3
EXIT_INTERRUPTED = 130
EXIT_TERMINATED = 143
