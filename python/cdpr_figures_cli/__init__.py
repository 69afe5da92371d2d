"""The one `python3 -m PACKAGE DIR` entry point of the figure packages (cdpr_workspace,
cdpr_prediction): the C++ commands run it after writing their CSVs and read its exit status.

Exit status 0 on success, 1 with a one-line message on stderr for a bad input or any failure
(PACKAGE_DEBUG=1 in the environment re-raises instead, for a traceback).
"""

import os
import sys


def figures_main(package, run, input_error, argv):
    """Runs `run(DIR)` (which returns the figure names it wrote) for argv = [DIR]."""
    if len(argv) != 1 or argv[0].startswith("-"):
        print(f"{package}: usage: python3 -m {package} DIR", file=sys.stderr)
        return 1
    try:
        written = run(argv[0])
    except input_error as error:
        print(f"{package}: {error}", file=sys.stderr)
        return 1
    except Exception as error:  # one line, whatever went wrong
        if os.environ.get(f"{package.upper()}_DEBUG"):
            raise
        message = " ".join(str(error).split()) or error.__class__.__name__
        print(f"{package}: internal error ({error.__class__.__name__}): {message}", file=sys.stderr)
        return 1
    for name in written:
        print(f"figure: {os.path.join(argv[0], name)}.png")
    return 0
