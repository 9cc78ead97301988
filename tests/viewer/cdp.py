"""A headless Chromium driven over the DevTools protocol, for the viewer's
browser tests: no Selenium, no Puppeteer, only the standard library.

Chromium is started with --remote-debugging-pipe: it reads protocol
messages (JSON, each ended by a NUL byte) from file descriptor 3 and writes
its replies and events to descriptor 4. Browser(...) opens one page target
and attaches to it (flat sessions); evaluate() runs JavaScript in the page,
screenshot() returns PNG bytes; console errors and uncaught exceptions are
collected in .errors.
"""

import base64
import json
import os
import shutil
import subprocess
import tempfile
import time


def find_chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


class ProtocolError(RuntimeError):
    pass


class Browser:
    def __init__(self, width=1280, height=800, chromium=None):
        self.binary = chromium or find_chromium()
        if not self.binary:
            raise FileNotFoundError("no chromium on PATH (Debian: apt-get "
                                    "install chromium)")
        self.profile = tempfile.mkdtemp(prefix="coverwalk-chromium-")
        to_browser_r, self._to_browser = os.pipe()
        self._from_browser, from_browser_w = os.pipe()
        # The pipe ends Chromium uses must be its fds 3 and 4; dup2 in the
        # child, with close_fds off (subprocess would close 3 and 4 after
        # preexec_fn otherwise). dup2'd descriptors are inheritable.
        # The pipe's own fds may be 3 or 4 already (then dup2 is a no-op that
        # keeps close-on-exec), so copy both above 10 first.
        def child_fds():
            import fcntl
            read_end = fcntl.fcntl(to_browser_r, fcntl.F_DUPFD, 10)
            write_end = fcntl.fcntl(from_browser_w, fcntl.F_DUPFD, 10)
            os.dup2(read_end, 3)
            os.dup2(write_end, 4)
        args = [self.binary, "--headless=new", "--no-sandbox",
                "--remote-debugging-pipe", f"--user-data-dir={self.profile}",
                "--no-first-run", "--no-default-browser-check",
                "--disable-extensions", "--disable-background-networking",
                "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
                "--ignore-gpu-blocklist", f"--window-size={width},{height}",
                "about:blank"]
        self.process = subprocess.Popen(
            args, preexec_fn=child_fds, close_fds=False,
            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE)
        os.close(to_browser_r)
        os.close(from_browser_w)
        self._buffer = b""
        self._next_id = 0
        self._events = []
        self.errors = []
        self.session = None
        self.width, self.height = width, height

    # --- protocol -----------------------------------------------------------
    def _send(self, method, params=None, session=True):
        self._next_id += 1
        message = {"id": self._next_id, "method": method,
                   "params": params or {}}
        if session and self.session:
            message["sessionId"] = self.session
        os.write(self._to_browser, json.dumps(message).encode() + b"\0")
        return self._next_id

    def _read_message(self, timeout):
        deadline = time.monotonic() + timeout
        while b"\0" not in self._buffer:
            if time.monotonic() > deadline:
                raise TimeoutError("no message from chromium within "
                                   f"{timeout} s")
            import select
            ready, _, _ = select.select([self._from_browser], [], [], 0.5)
            if ready:
                chunk = os.read(self._from_browser, 1 << 20)
                if not chunk:
                    raise ProtocolError("chromium closed the pipe: " +
                                        self._stderr_tail())
                self._buffer += chunk
        raw, self._buffer = self._buffer.split(b"\0", 1)
        return json.loads(raw)

    def _stderr_tail(self):
        if self.process.poll() is None:
            return "(still running)"
        return self.process.stderr.read().decode(errors="replace")[-2000:]

    def _handle_event(self, message):
        method = message.get("method", "")
        params = message.get("params", {})
        if method == "Runtime.consoleAPICalled" and params.get("type") in (
                "error", "assert"):
            texts = [a.get("value", a.get("description", ""))
                     for a in params.get("args", [])]
            self.errors.append("console." + params["type"] + ": " +
                               " ".join(map(str, texts)))
        elif method == "Runtime.exceptionThrown":
            details = params.get("exceptionDetails", {})
            exception = details.get("exception", {})
            self.errors.append("exception: " + str(
                exception.get("description", details.get("text"))))
        elif method == "Log.entryAdded":
            entry = params.get("entry", {})
            if entry.get("level") == "error":
                self.errors.append("log: " + entry.get("text", ""))
        self._events.append(message)

    def call(self, method, params=None, session=True, timeout=60):
        wanted = self._send(method, params, session)
        while True:
            message = self._read_message(timeout)
            if message.get("id") == wanted:
                if "error" in message:
                    raise ProtocolError(f"{method}: {message['error']}")
                return message.get("result", {})
            self._handle_event(message)

    def wait_for_event(self, method, timeout=60):
        for i, event in enumerate(self._events):
            if event.get("method") == method:
                return self._events.pop(i)
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            message = self._read_message(deadline - time.monotonic())
            self._handle_event(message)
            if message.get("method") == method:
                self._events.remove(message)
                return message
        raise TimeoutError(f"no {method} within {timeout} s")

    # --- pages --------------------------------------------------------------
    def open(self, url, timeout=60):
        """Opens `url` in a new page and waits for its load event."""
        target = self.call("Target.createTarget", {"url": "about:blank"},
                           session=False)["targetId"]
        self.session = self.call("Target.attachToTarget",
                                 {"targetId": target, "flatten": True},
                                 session=False)["sessionId"]
        for domain in ("Page", "Runtime", "Log"):
            self.call(domain + ".enable")
        self.call("Emulation.setDeviceMetricsOverride",
                  {"width": self.width, "height": self.height,
                   "deviceScaleFactor": 1, "mobile": False})
        self.call("Page.navigate", {"url": url})
        self.wait_for_event("Page.loadEventFired", timeout)

    def evaluate(self, expression, timeout=60):
        """The value of a JavaScript expression (promises awaited)."""
        result = self.call("Runtime.evaluate",
                           {"expression": expression, "awaitPromise": True,
                            "returnByValue": True}, timeout=timeout)
        if "exceptionDetails" in result:
            details = result["exceptionDetails"]
            raise ProtocolError("page threw: " + str(
                details.get("exception", {}).get("description",
                                                 details.get("text"))))
        return result["result"].get("value")

    def wait_until(self, expression, timeout=60):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.evaluate(expression):
                return
            time.sleep(0.1)
        raise TimeoutError(f"{expression} not true within {timeout} s")

    def screenshot(self):
        data = self.call("Page.captureScreenshot", {"format": "png"})["data"]
        return base64.b64decode(data)

    def close(self):
        try:
            if self.process.poll() is None:
                try:
                    self.call("Browser.close", session=False, timeout=5)
                except Exception:
                    pass
                try:
                    self.process.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    self.process.kill()
                    self.process.wait()
        finally:
            for fd in (self._to_browser, self._from_browser):
                try:
                    os.close(fd)
                except OSError:
                    pass
            shutil.rmtree(self.profile, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
