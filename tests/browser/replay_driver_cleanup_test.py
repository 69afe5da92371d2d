"""replay_driver.mjs removes its browser profile only after the browser has exited, however slow
that is (the ENOTEMPTY race of a loaded machine): run against slow_exit_browser.py, which keeps
writing into the profile for 5 s after SIGTERM, the driver exits 0 and leaves no profile behind.

    python3 replay_driver_cleanup_test.py SOURCE_DIR WORK_DIR      (NODE from $CDPR_NODE)"""
import glob
import os
import shutil
import stat
import subprocess
import sys
import unittest

SOURCE, WORK = sys.argv[1], sys.argv[2]
NODE = os.environ.get("CDPR_NODE") or shutil.which("node") or "node"


class SlowBrowserCleanup(unittest.TestCase):
    def test_the_profile_goes_only_after_the_browser_exits(self):
        shutil.rmtree(WORK, ignore_errors=True)
        tmp = os.path.join(WORK, "tmp")
        os.makedirs(tmp)
        browser = os.path.join(WORK, "slow-browser")
        with open(browser, "w") as f:  # an executable the driver can spawn as "chromium"
            f.write(f"#!/bin/sh\nexec /usr/bin/python3 {os.path.join(SOURCE, 'tests', 'browser', 'slow_exit_browser.py')} \"$@\"\n")
        os.chmod(browser, os.stat(browser).st_mode | stat.S_IXUSR)
        page = os.path.join(WORK, "page.html")
        open(page, "w").close()
        done = subprocess.run(
            [NODE, os.path.join(SOURCE, "tests", "browser", "replay_driver.mjs"), browser, page,
             os.path.join(WORK, "out.json"), os.path.join(WORK, "shot"), "0"],
            env={**os.environ, "TMPDIR": tmp, "SLOW_EXIT_SECONDS": "5"}, capture_output=True,
            text=True, timeout=120)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertNotIn("warning", done.stderr)
        # The browser has exited (the driver waited for it): nothing writes here any more.
        self.assertEqual(glob.glob(os.path.join(tmp, "cdpr-replay-*")), [])


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1])
