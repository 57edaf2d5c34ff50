"""Debian's headless Chromium driven over the DevTools protocol: opens a replay page, evaluates its JavaScript,
takes screenshots and collects the console's errors. Used by the replay's video (tools/replay.py --video through
tools/report.py) and its tests (tests/replay). Needs the packages chromium and python3-websocket.

Every wait is on something the browser says (its DevTools address on stderr, a command's answer, the page's load
event, a promise of the page), each with a generous upper bound; none is a sleep.
"""
import base64
import json
import os
import select
import shutil
import subprocess
import tempfile
import threading
import time
import urllib.parse


class BrowserError(Exception):
    """The browser is missing, did not start, or a page failed; the message says which."""


def find_chromium():
    for c in (os.environ.get("NEUROLOCO_CHROMIUM"), "/usr/bin/chromium", shutil.which("chromium")):
        if c and os.path.isfile(c) and os.access(c, os.X_OK):
            return c
    return None


def have_websocket():
    try:
        import websocket  # noqa: F401
    except ImportError:
        return False
    return True


class Chromium:
    """One headless browser with one page. Use as a context manager."""

    def __init__(self, width=1280, height=800, timeout=60.0):
        if not have_websocket():
            raise BrowserError("python3-websocket is not installed (scripts/setup.sh)")
        import websocket  # Debian's python3-websocket
        exe = find_chromium()
        if not exe:
            raise BrowserError("chromium is not installed (scripts/setup.sh installs Debian's chromium)")
        self.timeout = timeout
        self.errors = []  # the console's errors and the page's uncaught exceptions, as text
        self.profile = tempfile.mkdtemp(prefix="neuroloco-chromium-")
        args = [exe, "--headless", "--no-sandbox", "--no-first-run", "--no-default-browser-check", "--mute-audio",
                "--hide-scrollbars", "--disable-background-networking", "--disable-extensions",
                # WebGL on the CPU (no GPU here): SwiftShader through ANGLE.
                "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist",
                f"--window-size={width},{height}", "--remote-debugging-port=0", f"--user-data-dir={self.profile}",
                "about:blank"]
        self.proc = subprocess.Popen(args, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                     stderr=subprocess.PIPE)
        self.log = []
        url = self._devtools_url()
        threading.Thread(target=self._drain, daemon=True).start()  # keep reading stderr so that it never blocks
        self.ws = websocket.create_connection(url, timeout=timeout, suppress_origin=True)
        self.next_id = 0
        self.events = []
        target = self.call("Target.createTarget", {"url": "about:blank"}, session=False)["targetId"]
        self.session = self.call("Target.attachToTarget", {"targetId": target, "flatten": True},
                                 session=False)["sessionId"]
        for domain in ("Page", "Runtime", "Log"):
            self.call(domain + ".enable")
        # The page's viewport exactly (the window's size leaves room for a browser's frame).
        self.call("Emulation.setDeviceMetricsOverride",
                  {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": False})

    def _devtools_url(self):
        """The browser's DevTools websocket address, read from the line Chromium prints on stderr."""
        deadline = time.monotonic() + self.timeout
        buf = b""
        while time.monotonic() < deadline:
            ready, _, _ = select.select([self.proc.stderr], [], [], deadline - time.monotonic())
            if not ready:
                break
            chunk = os.read(self.proc.stderr.fileno(), 4096)
            if not chunk:
                break
            buf += chunk
            for line in buf.decode(errors="replace").splitlines():
                if line.startswith("DevTools listening on "):
                    return line.split(" ", 3)[3].strip()
        self.close()
        raise BrowserError("chromium did not start (no DevTools address within "
                           f"{self.timeout:.0f} s): {buf.decode(errors='replace')[-800:]}")

    def _drain(self):
        for line in self.proc.stderr:
            self.log.append(line.decode(errors="replace"))

    def _note(self, msg):
        """Keeps the console's errors out of the events read while waiting for an answer."""
        m, p = msg.get("method"), msg.get("params", {})
        if m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
            self.errors.append("console: " + " ".join(str(a.get("value", a.get("description", ""))) for a in p["args"]))
        elif m == "Runtime.exceptionThrown":
            d = p.get("exceptionDetails", {})
            self.errors.append("exception: " + str(d.get("exception", {}).get("description", d.get("text"))))
        elif m == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
            self.errors.append("log: " + p["entry"].get("text", ""))
        else:
            self.events.append(msg)

    def _recv(self):
        import websocket
        try:
            msg = json.loads(self.ws.recv())
        except websocket.WebSocketTimeoutException:
            raise BrowserError(f"no answer from chromium within {self.timeout:.0f} s") from None
        if "method" in msg:
            self._note(msg)
        return msg

    def call(self, method, params=None, session=True):
        self.next_id += 1
        msg = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = self.session
        self.ws.send(json.dumps(msg))
        while True:
            r = self._recv()
            if r.get("id") == self.next_id:
                if "error" in r:
                    raise BrowserError(f"{method}: {r['error'].get('message')}")
                return r.get("result", {})

    def wait_event(self, method):
        while True:
            for k, e in enumerate(self.events):
                if e.get("method") == method:
                    return self.events.pop(k)
            self._recv()

    def open(self, path, ready="window.replay.whenReady"):
        """Loads a local file and waits for its load event, then for the promise `ready` of the page."""
        self.events.clear()
        url = "file://" + urllib.parse.quote(os.path.abspath(path))
        r = self.call("Page.navigate", {"url": url})
        if r.get("errorText"):
            raise BrowserError(f"cannot open {url}: {r['errorText']}")
        self.wait_event("Page.loadEventFired")
        return self.evaluate(ready)

    def evaluate(self, expression):
        """The value of a JavaScript expression in the page (a promise is awaited)."""
        r = self.call("Runtime.evaluate", {"expression": expression, "returnByValue": True, "awaitPromise": True})
        if "exceptionDetails" in r:
            d = r["exceptionDetails"]
            raise BrowserError(f"{expression}: {d.get('exception', {}).get('description', d.get('text'))}")
        return r.get("result", {}).get("value")

    def screenshot(self, fmt="png", quality=None):
        """The page as it is shown now, as bytes (png, or jpeg with a quality)."""
        p = {"format": fmt}
        if quality is not None:
            p["quality"] = quality
        return base64.b64decode(self.call("Page.captureScreenshot", p)["data"])

    def close(self):
        try:
            if getattr(self, "ws", None):
                self.call("Browser.close", session=False)
        except Exception:  # noqa: BLE001 - it may be gone already; it is killed below if not
            pass
        if getattr(self, "ws", None):
            self.ws.close()
        if self.proc.poll() is None:
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self.proc.stderr.close()
        shutil.rmtree(self.profile, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
