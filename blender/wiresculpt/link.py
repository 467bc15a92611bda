# SPDX-License-Identifier: GPL-3.0-or-later
"""The add-on's one engine, `wiresculpt serve`, and the jobs it runs.

The engine is a child process (clients/python/wiresculpt_engine.py, shipped unchanged in the
add-on) started at the first request and kept while Blender runs: its session caches every stage,
so a second generate after a change of lambda only re-ranks. The link remembers which mesh it was
given (a fingerprint of the evaluated mesh and the model options), the candidates' summaries, and
the edited state of the candidate being edited.

A job is a Python generator that yields requests, (method, params), and receives each result (an
EngineError is thrown into it). `run_blocking` runs one to its end (scripts, bpy.app.background);
`Runner` runs one a request at a time from a modal operator's timer, so that Blender's interface
stays live, and cancels it on Esc.
"""

import os

from .shared import client

Engine, EngineError, EngineNotFound = client.Engine, client.EngineError, client.EngineNotFound

__all__ = ["Engine", "EngineError", "EngineNotFound", "Link", "link", "binary_path",
           "run_blocking", "Runner", "shutdown"]

ADDON_DIR = os.path.dirname(os.path.abspath(__file__))


def binary_path(preferred=""):
    """The engine binary: the preferences' path when set, else $WIRESCULPT_BIN, the add-on's own
    folder (or its bin/), PATH. Raises EngineNotFound saying where it looked."""
    return client.find_engine(preferred or None,
                              beside=[ADDON_DIR, os.path.join(ADDON_DIR, "bin")])


class Link:
    """The engine process and what it holds."""

    def __init__(self):
        self.engine = None
        self.opened = None  # fingerprint of the model the engine has open
        self.model_info = None  # what `open` said of it (bounding box, mean edge length)
        self.summaries = []  # generate's candidate summaries
        self.state = None  # the edited state of the selected candidate
        self.busy = False  # a job runs

    def ensure(self, binary):
        """The engine for `binary`, started when needed (a new binary restarts it)."""
        if self.engine is not None and (self.engine.binary != binary or not self.engine.alive):
            self.close()
        if self.engine is None:
            self.engine = Engine(binary).start()
        return self.engine

    def close(self):
        if self.engine is not None:
            try:
                self.engine.close()
            finally:
                self.engine = None
        self.opened, self.summaries, self.state = None, [], None

    def stderr_tail(self, lines=5):
        return "\n".join(self.engine.messages[-lines:]) if self.engine else ""


_LINK = Link()


def link():
    return _LINK


def shutdown():
    _LINK.close()


def run_blocking(engine, job, on_progress=None):
    """Runs a job to its end; returns its value."""
    try:
        request = next(job)
        while True:
            try:
                result = engine.call(request[0], request[1], on_progress=on_progress)
            except EngineError as e:
                request = job.throw(e)
                continue
            request = job.send(result)
    except StopIteration as stop:
        return stop.value


class Runner:
    """Runs a job one request at a time; `tick()` at each timer event."""

    def __init__(self, engine, job):
        self.engine = engine
        self.job = job
        self.rid = None
        self.done = False
        self.value = None
        self.cancelling = False
        self._advance(lambda: next(self.job))

    def _advance(self, step):
        try:
            method, params = step()
        except StopIteration as stop:
            self.done, self.value = True, stop.value
            return
        self.rid = self.engine.send(method, params)

    def tick(self):
        """Moves on when the answer has come; True when the job is done. Raises what the job
        raises (an EngineError it did not catch, cancelled included)."""
        if self.done:
            return True
        try:
            result = self.engine.poll(self.rid)
        except EngineError as e:
            error = e
            self._advance(lambda: self.job.throw(error))
            return self.done
        if result is None and not self.engine.alive:
            self._advance(lambda: self.job.throw(EngineError(
                EngineError.INTERNAL, "the engine has stopped:\n" +
                "\n".join(self.engine.messages[-10:]))))
            return self.done
        if result is not None:  # (every request a job sends answers with an object)
            self._advance(lambda: self.job.send(result))
        return self.done

    def progress(self):
        return self.engine.progress()

    def cancel(self):
        if not self.cancelling:
            self.cancelling = True
            self.engine.cancel()
