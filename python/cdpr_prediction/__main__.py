#!/usr/bin/python3
"""`python3 -m cdpr_prediction DIR`: the figures of `cdpr prediction` (see __init__.py).

Exit status 0 on success, 1 with a one-line message on stderr for a bad input or any failure.
"""

import os
import sys


def main(argv):
    if len(argv) != 1 or argv[0].startswith("-"):
        print("cdpr_prediction: usage: python3 -m cdpr_prediction DIR", file=sys.stderr)
        return 1
    from . import PredictionInputError, run

    try:
        written = run(argv[0])
    except PredictionInputError as error:
        print(f"cdpr_prediction: {error}", file=sys.stderr)
        return 1
    except Exception as error:  # one line, whatever went wrong
        if os.environ.get("CDPR_PREDICTION_DEBUG"):
            raise
        message = " ".join(str(error).split()) or error.__class__.__name__
        print(f"cdpr_prediction: internal error ({error.__class__.__name__}): {message}", file=sys.stderr)
        return 1
    for name in written:
        print(f"figure: {os.path.join(argv[0], name)}.png")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
