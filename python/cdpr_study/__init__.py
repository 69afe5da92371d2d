"""Figures and report of `cdpr compare`: reads the folder the C++ side wrote (scenario.json,
metrics.csv, <controller>/timeseries.csv and metrics.json), writes fig3_errors, fig4_metrics and
fig5_tensions (PNG and SVG) and report.md into it, each atomically.

Run as `/usr/bin/python3 -m cdpr_study DIR` with this folder's parent on PYTHONPATH.
"""

import os

from .data import StudyInputError

__all__ = ["StudyInputError", "run"]


def run(directory):
    """Produces every output in `directory`; returns the report's path and the claims.

    Raises StudyInputError for a missing, corrupt or inconsistent input. On any failure nothing new
    is left in the folder, and earlier outputs are removed, since they described other inputs.
    """
    from . import checks, claims, data, figures, output, report

    staging = None
    try:
        study = data.load_study(directory)
        responses, claim_list = claims.analyse(study)
        warnings = checks.cross_check(study)
        staging = output.Staging(directory)
        figures.make_figures(study, staging, responses)
        staging.write_text(output.REPORT_NAME, report.render_report(study, responses, claim_list, warnings))
        staging.commit()
    except BaseException:
        if staging is not None:
            staging.abort()
        if os.path.isdir(directory):
            output.remove_stale_outputs(directory)
        raise
    return os.path.join(directory, output.REPORT_NAME), claim_list
