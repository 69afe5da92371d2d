"""A stand-in for Chromium that is slow to shut down, for replay_driver_cleanup_test.py: it answers
the DevTools calls replay_driver.mjs makes (over fds 3 and 4, NUL-separated JSON) with a minimal
page, and on SIGTERM keeps writing into its profile folder for SLOW_EXIT_SECONDS before it exits,
as a loaded machine's Chromium flushing its profile does."""
import base64
import json
import os
import signal
import sys
import time

SLOW_EXIT_SECONDS = float(os.environ.get("SLOW_EXIT_SECONDS", "5"))
profile = next(a.split("=", 1)[1] for a in sys.argv if a.startswith("--user-data-dir="))


def flush_profile_slowly(*_):
    end = time.monotonic() + SLOW_EXIT_SECONDS
    k = 0
    while time.monotonic() < end:
        os.makedirs(os.path.join(profile, "Default"), exist_ok=True)
        with open(os.path.join(profile, "Default", f"journal-{k % 20}"), "w") as f:
            f.write("x" * 1000)
        k += 1
        time.sleep(0.01)
    os._exit(0)


signal.signal(signal.SIGTERM, flush_profile_slowly)
out = os.fdopen(4, "wb", buffering=0)


def send(message):
    out.write(json.dumps(message).encode() + b"\0")


def answer(method, params):
    if method == "Target.getTargets":
        return {"targetInfos": [{"type": "page", "targetId": "page"}]}
    if method == "Target.attachToTarget":
        return {"sessionId": "session"}
    if method == "Page.captureScreenshot":
        return {"data": base64.b64encode(b"not a png").decode()}
    if method == "Runtime.evaluate":
        expression = params.get("expression", "")
        if "cdpr-state" in expression:
            return {"result": {"value": {"t": "0", "pose": "[0, 0, 0, 0, 0, 0]"}}}
        if "documentTitle" in expression:
            return {"result": {"value": {"title": "", "documentTitle": "", "images": 0, "runs": [],
                                         "webgl": False}}}
        return {"result": {"value": True}}
    return {}


received = b""
source = os.fdopen(3, "rb", buffering=0)
while True:
    chunk = source.read(65536)
    if not chunk:
        time.sleep(3600)  # the driver closed the pipe: wait for its signal
    received += chunk
    while b"\0" in received:
        text, received = received.split(b"\0", 1)
        message = json.loads(text)
        send({"id": message["id"], "result": answer(message["method"], message.get("params", {}))})
        if message["method"] == "Page.navigate":
            send({"method": "Page.loadEventFired", "params": {}})
