# SPDX-License-Identifier: GPL-3.0-or-later
"""A client for the WireSculpt engine, `wiresculpt serve`, for Python front ends.

The engine is a child process that speaks JSON-RPC 2.0, one JSON object per line on its stdin
and stdout (docs/protocol.md). This module starts it, sends requests, and hands back results,
errors and progress. It has no algorithm and no file format of its own: every method maps to one
engine method. It uses only the standard library and runs on Python 3.7 and later, so the Blender
add-on and the Maya plug-in both ship this same file.

Two ways to use it:

- blocking: ``engine.call("generate", {}, on_progress=print)`` waits for the result;
- polling (for a host's event loop, a Blender modal operator or a Maya idle callback):
  ``rid = engine.send("generate")`` then, at each tick, ``engine.progress()`` and
  ``engine.poll(rid)`` (None until the answer is there); ``engine.cancel()`` stops a long request.
"""

import json
import os
import queue
import shutil
import subprocess
import threading
import time

__all__ = ["Engine", "EngineError", "EngineNotFound", "find_engine", "BINARY_NAME"]

BINARY_NAME = "wiresculpt.exe" if os.name == "nt" else "wiresculpt"


class EngineNotFound(RuntimeError):
    """No `wiresculpt` binary where it was looked for; the message says where."""


class EngineError(RuntimeError):
    """An error answer of the engine: code (JSON-RPC or the engine's own), message and data."""

    # The engine's own codes (docs/protocol.md).
    INPUT = 2
    CANCELLED = 130
    INTERNAL = 1
    INVALID_PARAMS = -32602
    METHOD_NOT_FOUND = -32601

    def __init__(self, code, message, data=None):
        super().__init__(message)
        self.code = code
        self.message = message
        self.data = data

    @property
    def cancelled(self):
        return self.code == self.CANCELLED

    @property
    def key(self):
        """The option or parameter the error is about, when the engine names one."""
        return (self.data or {}).get("key") if isinstance(self.data, dict) else None


def find_engine(explicit=None, beside=None):
    """The path of the `wiresculpt` binary: `explicit` when given, else $WIRESCULPT_BIN, else a
    binary in one of the folders `beside` (a folder or a list of folders, e.g. the add-on's own
    `bin/`), else the one on PATH. Raises EngineNotFound naming every place looked at."""
    tried = []

    def usable(path):
        return path and os.path.isfile(path) and os.access(path, os.X_OK)

    if explicit:
        if usable(explicit):
            return explicit
        raise EngineNotFound("the wiresculpt binary %r does not exist or cannot be run" % explicit)
    env = os.environ.get("WIRESCULPT_BIN")
    if env:
        if usable(env):
            return env
        tried.append("$WIRESCULPT_BIN (%s)" % env)
    folders = [beside] if isinstance(beside, str) else list(beside or [])
    for folder in folders:
        candidate = os.path.join(folder, BINARY_NAME)
        if usable(candidate):
            return candidate
        tried.append(candidate)
    on_path = shutil.which(BINARY_NAME)
    if on_path:
        return on_path
    tried.append("PATH")
    raise EngineNotFound("cannot find the wiresculpt binary (looked at %s); build it with "
                         "`make build` and set its path" % ", ".join(tried))


class Engine:
    """One running `wiresculpt serve` process."""

    def __init__(self, binary, extra_args=(), env=None):
        self.binary = binary
        self._args = [binary, "serve"] + list(extra_args)
        self._env = env
        self._process = None
        self._next_id = 1
        self._lock = threading.Lock()
        self._answers = {}  # id -> response
        self._answered = threading.Condition(self._lock)
        self._progress = None  # the latest progress notification's params
        self._notifications = queue.Queue()
        self.messages = []  # what the engine wrote on stderr, line by line

    # -- the process ------------------------------------------------------------------------

    def start(self):
        if self.alive:
            return self
        self._process = subprocess.Popen(
            self._args, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
            env=self._env, universal_newlines=True, bufsize=1)
        threading.Thread(target=self._read_stdout, daemon=True).start()
        threading.Thread(target=self._read_stderr, daemon=True).start()
        return self

    @property
    def alive(self):
        return self._process is not None and self._process.poll() is None

    def close(self, timeout=5.0):
        """Asks the engine to shut down and waits for it; kills it after `timeout` seconds."""
        if self._process is None:
            return
        if self.alive:
            try:
                self.send("shutdown")
                self._process.stdin.close()
            except (OSError, ValueError):
                pass
            try:
                self._process.wait(timeout)
            except subprocess.TimeoutExpired:
                self._process.kill()
                self._process.wait()
        self._process = None

    def __enter__(self):
        return self.start()

    def __exit__(self, *exc):
        self.close()

    # -- requests ---------------------------------------------------------------------------

    def send(self, method, params=None):
        """Sends a request and returns its id at once."""
        if not self.alive:
            self.start()
        with self._lock:
            rid = self._next_id
            self._next_id += 1
        message = {"jsonrpc": "2.0", "id": rid, "method": method}
        if params is not None:
            message["params"] = params
        self._write(message)
        return rid

    def poll(self, rid):
        """The result of request `rid` when it has come (raising EngineError for an error
        answer), else None."""
        with self._lock:
            response = self._answers.pop(rid, None)
        return None if response is None else self._unwrap(response)

    def wait(self, rid, timeout=None, on_progress=None):
        """Waits for request `rid` and returns its result (EngineError for an error answer).
        `on_progress(stage, fraction, seconds_left)` is called for progress on the way."""
        deadline = None if timeout is None else time.monotonic() + timeout
        while True:
            self._drain_notifications(on_progress)
            with self._lock:
                if rid in self._answers:
                    return self._unwrap(self._answers.pop(rid))
                if not self.alive and rid not in self._answers:
                    raise EngineError(EngineError.INTERNAL, "the engine has stopped:\n" +
                                      "\n".join(self.messages[-20:]))
                left = None if deadline is None else deadline - time.monotonic()
                if left is not None and left <= 0:
                    raise TimeoutError("no answer to request %d within %s s" % (rid, timeout))
                self._answered.wait(0.05 if left is None else min(0.05, left))

    def call(self, method, params=None, timeout=None, on_progress=None):
        """Sends a request and waits for its result."""
        return self.wait(self.send(method, params), timeout, on_progress)

    def cancel(self):
        """Cancels the request that runs (answered at once; the cancelled request then answers
        with an error of code 130)."""
        return self.call("cancel", timeout=10)

    def progress(self):
        """The latest progress notification: {"stage", "fraction", "seconds_left"} or None."""
        self._drain_notifications(None)
        with self._lock:
            return self._progress

    # -- inside -----------------------------------------------------------------------------

    def _write(self, message):
        line = json.dumps(message) + "\n"
        try:
            self._process.stdin.write(line)
            self._process.stdin.flush()
        except (OSError, ValueError) as e:
            raise EngineError(EngineError.INTERNAL, "cannot write to the engine: %s" % e)

    @staticmethod
    def _unwrap(response):
        if "error" in response:
            e = response["error"]
            raise EngineError(e.get("code"), e.get("message", ""), e.get("data"))
        return response.get("result")

    def _drain_notifications(self, on_progress):
        while True:
            try:
                note = self._notifications.get_nowait()
            except queue.Empty:
                return
            if note.get("method") == "progress":
                p = note.get("params", {})
                with self._lock:
                    self._progress = p
                if on_progress:
                    on_progress(p.get("stage"), p.get("fraction"), p.get("seconds_left"))

    def _read_stdout(self):
        for line in self._process.stdout:
            try:
                message = json.loads(line)
            except ValueError:
                self.messages.append("unreadable line from the engine: %r" % line[:200])
                continue
            if "id" in message and ("result" in message or "error" in message):
                with self._lock:
                    self._answers[message["id"]] = message
                    self._answered.notify_all()
            else:
                self._notifications.put(message)
        with self._lock:
            self._answered.notify_all()

    def _read_stderr(self):
        for line in self._process.stderr:
            self.messages.append(line.rstrip("\n"))
