#!/usr/bin/python3
"""`python3 -m cdpr_workspace DIR`: the figures of `cdpr workspace` (see __init__.py).

Exit status 0 on success, 1 with a one-line message on stderr for a bad input or any failure.
"""

import sys

from cdpr_figures_cli import figures_main

from . import WorkspaceInputError, run

if __name__ == "__main__":
    sys.exit(figures_main("cdpr_workspace", run, WorkspaceInputError, sys.argv[1:]))
