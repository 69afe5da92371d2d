"""`import cdpr` from a package folder without the native module says what is missing and how to
build it (not Python's "partially initialized module ... circular import")."""
import pathlib
import shutil
import subprocess
import sys

import cdpr


def test_a_package_without_the_native_module_names_the_build_step(tmp_path):
    package = pathlib.Path(cdpr.__file__).parent
    copy = tmp_path / "cdpr"
    copy.mkdir()
    for f in package.iterdir():
        if f.suffix in (".py", ".pyi", ".typed"):
            shutil.copy(f, copy / f.name)
    done = subprocess.run([sys.executable, "-c", "import cdpr"], cwd=tmp_path, capture_output=True,
                          text=True, timeout=60, env={"PYTHONPATH": str(tmp_path)})
    assert done.returncode != 0
    last = done.stderr.strip().splitlines()[-1]
    assert last.startswith("ImportError: cdpr: the native module cdpr._cdpr is not built")
    assert "cmake --build build --target cdpr_python" in last and "circular" not in done.stderr
