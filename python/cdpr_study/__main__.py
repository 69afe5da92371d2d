#!/usr/bin/python3
"""`python3 -m cdpr_study DIR [--summary]`: the figures and report of `cdpr compare`.

Exit status 0 on success, 1 with a one-line message on stderr for a bad input or any failure.
"""

import os
import sys


def _usage():
    return "usage: python3 -m cdpr_study DIR [--summary]"


def main(argv):
    arguments = [a for a in argv if a != "--summary"]
    summary = len(arguments) != len(argv)
    if len(arguments) != 1 or arguments[0].startswith("-"):
        print(f"cdpr_study: {_usage()}", file=sys.stderr)
        return 1
    directory = arguments[0]
    from . import StudyInputError, run

    try:
        report_path, claims = run(directory)
    except StudyInputError as error:
        print(f"cdpr_study: {error}", file=sys.stderr)
        return 1
    except Exception as error:  # one line, as the contract asks, whatever went wrong
        if os.environ.get("CDPR_STUDY_DEBUG"):
            raise
        message = " ".join(str(error).split()) or error.__class__.__name__
        print(f"cdpr_study: internal error ({error.__class__.__name__}): {message}", file=sys.stderr)
        return 1
    if summary:
        for claim in claims:
            print(f"claim {claim.number}: {claim.verdict:<14} {claim.statement}")
    print(f"report: {report_path}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
