"""Atomic outputs: every file is first written under a hidden temporary name in the output folder,
and renamed into place only once everything has been produced, the report last. A run that fails
leaves no file that looks complete."""

import os
import tempfile

#: The files this package produces, in the order they are renamed into place (the report last).
FIGURE_NAMES = ("fig3_errors", "fig4_metrics", "fig5_tensions")
FIGURE_FORMATS = ("png", "svg")
REPORT_NAME = "report.md"


def output_names():
    return [f"{name}.{fmt}" for name in FIGURE_NAMES for fmt in FIGURE_FORMATS] + [REPORT_NAME]


class Staging:
    def __init__(self, directory):
        self.directory = directory
        self.entries = []  # (temporary path, final path)

    def temporary_path(self, final_name):
        """A new, empty temporary file in the output folder that will become `final_name`."""
        handle, path = tempfile.mkstemp(prefix=f".{final_name}.", suffix=".tmp", dir=self.directory)
        os.close(handle)
        self.entries.append((path, os.path.join(self.directory, final_name)))
        return path

    def write_text(self, final_name, text):
        path = self.temporary_path(final_name)
        with open(path, "w", encoding="utf-8", newline="\n") as handle:
            handle.write(text)
            handle.flush()
            os.fsync(handle.fileno())

    def commit(self):
        for temporary, final in self.entries:
            os.chmod(temporary, 0o644)
            os.replace(temporary, final)
        self.entries = []

    def abort(self):
        for temporary, _ in self.entries:
            try:
                os.remove(temporary)
            except FileNotFoundError:
                pass
        self.entries = []


def remove_stale_outputs(directory):
    """After a failure: earlier outputs in the folder would describe other inputs; remove them."""
    for name in output_names():
        try:
            os.remove(os.path.join(directory, name))
        except (FileNotFoundError, IsADirectoryError, NotADirectoryError, PermissionError):
            pass
