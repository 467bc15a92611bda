# SPDX-License-Identifier: GPL-3.0-or-later
"""One engine session per wireSculptNode: what the node, the commands and the window ask of the
engine, in the engine's own terms (docs/protocol.md).

The engine keeps one model, its options and every stage's result; `set` says which stages a change
makes stale and `generate` re-runs only those. This class remembers what it sent, so that a node's
compute can tell what changed:

- quick_update() is what a compute may do: `set` the options that changed and, when only quick
  stages are stale (ranking, splines: milliseconds to a fraction of a second), `generate` at once;
  a changed model or a stale search is left to start();
- start() sends `open` (when the model changed) or `set`, then `generate`, without waiting, and
  poll() / progress() / cancel() follow it from a host's idle loop; wait() blocks (tests, batch);
- candidate(rank) and curve(rank) give a candidate (the edited one when it has edits) and its curve
  in Maya's periodic NURBS form in centimetres; candidates are cached until the next generate;
- edit() / undo() / redo() map to the engine's edits of the selected candidate; each edit carries
  the session's epoch, so an undo coming from Maya's queue after the engine's history was reset
  (another candidate selected, a new generate) is refused instead of undoing something else;
- fabricate() writes a fabrication pack of control points read from the scene.
"""

import os
import time

from . import curves
from .engine import Engine, EngineError, find_binary
from .mesh import MeshArrays

__all__ = ["Session", "Source", "QUICK_STAGES", "EngineError"]

# Stages quick enough to re-run inside a node's compute.
QUICK_STAGES = frozenset(["ranking", "splines"])
_MISSING = object()


class Source:
    """A node's model: a Maya mesh's arrays or a file, with the units its numbers are in."""

    def __init__(self, kind, key, open_params, units, label):
        self.kind = kind
        self.key = key
        self.open_params = open_params
        self.units = units
        self.label = label

    @classmethod
    def from_mesh(cls, arrays):
        """A mesh given as MeshArrays (points in centimetres, world space)."""
        return cls("mesh", "mesh:" + arrays.digest, arrays.open_params(), curves.Units.for_mesh(),
                   arrays.name)

    @classmethod
    def from_arrays(cls, points, triangle_vertices, name="mesh"):
        return cls.from_mesh(MeshArrays(points, triangle_vertices, name))

    @classmethod
    def from_file(cls, path, scene_unit="cm"):
        """A model file the engine reads itself, its numbers taken in the scene's working unit."""
        path = os.path.abspath(path)
        try:
            st = os.stat(path)
            stamp = "%d:%d" % (st.st_size, int(st.st_mtime))
        except OSError:
            stamp = "missing"
        return cls("file", "file:%s:%s:%s" % (path, stamp, scene_unit), {"model": path},
                   curves.Units.for_file(scene_unit), os.path.basename(path))


class Outcome:
    """How a started job ended: "done", "cancelled" or "failed" (with the engine's error)."""

    def __init__(self, state, error=None):
        self.state = state
        self.error = error

    @property
    def message(self):
        if self.state == "done":
            return "done"
        if self.state == "cancelled":
            return "cancelled"
        return str(self.error)

    def __repr__(self):
        return "Outcome(%s%s)" % (self.state, "" if self.error is None else ": %s" % self.error)


class _Job:
    def __init__(self, requests, source, options):
        self.requests = requests  # [(method, params, id)]
        self.answers = {}  # id -> result or EngineError
        self.source = source
        self.options = options
        self.started = time.monotonic()


class Session:
    """The engine session of one node."""

    def __init__(self, binary=None, engine=None):
        self._binary = binary
        self._engine = engine
        self.source_key = None
        self.source_label = None
        self.units = curves.Units.for_mesh()
        self.model = None  # `open`'s answer: counts, bounding box, mean edge length
        self.sent = {}  # the options the engine holds, as this session set them
        self.stale = set()
        self.candidates = []  # the candidate summaries of the last generate
        self.complete_wires = 0
        self.timings = []
        self.edited = None  # the engine's edited candidate, after select or an edit
        self.epoch = 0  # bumped whenever the engine's edit history is reset
        self.job = None
        self.last_error = None  # the message of the last job that failed, until one succeeds
        self.wanted = None  # (Source, options) the node last evaluated, for start_wanted()
        self.scheduled = False  # a generate is due to start at the host's next idle
        self._cache = {}

    # -- the engine -------------------------------------------------------------------------

    @property
    def engine(self):
        if self._engine is None:
            self._engine = Engine(find_binary(self._binary))
        if not self._engine.alive:
            self._engine.start()
        return self._engine

    def close(self):
        if self._engine is not None:
            self._engine.close()
            self._engine = None

    # -- state ------------------------------------------------------------------------------

    def changed_options(self, options):
        """The options whose value differs from what the engine holds."""
        return {k: v for k, v in options.items() if self.sent.get(k, _MISSING) != v}

    def up_to_date(self, source, options):
        """Whether the candidates are those of this model and these options."""
        return (self.job is None and source is not None and source.key == self.source_key and
                not self.stale and not self.changed_options(options) and self.model is not None)

    @property
    def busy(self):
        return self.job is not None

    # -- what a compute may do --------------------------------------------------------------

    def quick_update(self, source, options):
        """Sets the options that changed and re-runs the stale stages when they are all quick.
        Returns whether the candidates are now current. Raises EngineError for an option the
        engine refuses (it then changes nothing)."""
        if self.job is not None or source is None or source.key != self.source_key:
            return False
        changed = self.changed_options(options)
        if changed:
            answer = self.engine.call("set", {"options": changed}, timeout=60)
            self.sent.update(changed)
            self.stale |= set(answer["stale"])
        if self.stale and self.stale <= QUICK_STAGES:
            self._take(self.engine.call("generate", {}, timeout=600))
        return not self.stale and self.model is not None

    # -- long runs --------------------------------------------------------------------------

    def want(self, source, options):
        """Remembers the model and options a node evaluated with (a compute may not run long work
        itself; the host starts it at idle with start_wanted())."""
        self.wanted = (source, dict(options))

    def start_wanted(self):
        self.scheduled = False
        if self.wanted is None:
            raise ValueError("no model to generate from")
        return self.start(*self.wanted)

    def start(self, source, options):
        """Sends open (a new model) or set (changed options), then generate; returns at once."""
        if self.job is not None:
            self.cancel()
            self.wait()
        requests = []
        if source.key != self.source_key:
            params = dict(source.open_params)
            params["options"] = dict(options)
            requests.append(("open", params))
        else:
            changed = self.changed_options(options)
            if changed:
                requests.append(("set", {"options": changed}))
        requests.append(("generate", {}))
        engine = self.engine
        sent = [(m, p, engine.send(m, p)) for m, p in requests]
        self.job = _Job(sent, source, dict(options))
        return self.job

    def poll(self):
        """None while the job runs (or when there is none); its Outcome once it has ended, with
        the session's state updated."""
        job = self.job
        if job is None:
            return None
        for _, _, rid in job.requests:
            if rid in job.answers:
                continue
            try:
                answer = self.engine.poll(rid)
            except EngineError as e:
                answer = e
            if answer is None:
                if not self._engine.alive:
                    job.answers[rid] = EngineError(EngineError.INTERNAL, "the engine stopped")
                    continue
                return None
            job.answers[rid] = answer
        self.job = None
        return self._finish(job)

    def wait(self, timeout=None, on_progress=None):
        """Polls until the job ends; `on_progress(stage, fraction, seconds_left)` on the way."""
        deadline = None if timeout is None else time.monotonic() + timeout
        while True:
            outcome = self.poll()
            if outcome is not None or self.job is None:
                return outcome
            if on_progress is not None:
                p = self.progress()
                if p:
                    on_progress(p.get("stage"), p.get("fraction"), p.get("seconds_left"))
            if deadline is not None and time.monotonic() > deadline:
                raise TimeoutError("the engine did not finish within %s s" % timeout)
            time.sleep(0.02)

    def progress(self):
        """The latest progress of the job: {"stage", "fraction", "seconds_left"} or None."""
        return self._engine.progress() if self.job is not None and self._engine else None

    def cancel(self):
        """Asks the engine to stop what runs; the job then ends as "cancelled"."""
        if self.job is not None:
            self.engine.cancel()

    def _finish(self, job):
        error = None
        for method, params, rid in job.requests:
            answer = job.answers[rid]
            if isinstance(answer, EngineError):
                error = error or answer
                continue
            if method == "open":
                self._opened(job.source, job.options, answer)
            elif method == "set":
                self.sent.update(params["options"])
                self.stale |= set(answer["stale"])
            elif method == "generate":
                self._take(answer)
        if error is None:
            self.last_error = None
            return Outcome("done")
        outcome = Outcome("cancelled" if error.cancelled else "failed", error)
        if outcome.state == "failed":
            self.last_error = outcome.message
        return outcome

    def _opened(self, source, options, answer):
        self.source_key = source.key
        self.source_label = source.label
        self.units = source.units
        self.model = answer
        self.sent = dict(options)
        self.stale = {"curvature", "feature lines", "landmarks", "attraction", "search", "ranking",
                      "splines"}
        self.candidates = []
        self._reset()

    def _take(self, answer):
        self.candidates = answer["candidates"]
        self.complete_wires = answer.get("complete_wires", 0)
        self.timings = answer.get("timings", [])
        self.stale = set()
        self._reset()

    def _reset(self):
        self._cache = {}
        self.edited = None
        self.epoch += 1

    # -- candidates -------------------------------------------------------------------------

    @property
    def count(self):
        return len(self.candidates)

    def clamp_rank(self, rank):
        return max(1, min(int(rank), self.count)) if self.count else 0

    def edited_rank(self):
        """The rank whose edited wire replaces the candidate (one with edits), else 0."""
        e = self.edited
        return e["rank"] if e and e.get("edits") else 0

    def candidate(self, rank):
        """The candidate `rank` (1-based) as the engine describes it: the edited wire when that
        candidate has edits."""
        if rank == self.edited_rank():
            return self.edited["candidate"]
        if rank not in self._cache:
            self._idle()
            self._cache[rank] = self.engine.call("candidate", {"rank": rank}, timeout=60)
        return self._cache[rank]

    def _idle(self):
        """Raises EngineError while a job runs: a request now would wait behind it (and block a
        host's compute or command for the whole generate)."""
        if self.job is not None:
            raise EngineError(EngineError.INTERNAL, "the engine is busy generating; try again "
                                                    "when it has finished")

    def summary(self, rank):
        """E, length, coverage ... of candidate `rank` (the edited wire's when it has edits)."""
        if rank == self.edited_rank():
            return self.edited["summary"]
        return self.candidates[rank - 1]

    def curve(self, rank):
        """Candidate `rank`'s curve in Maya's periodic form, in centimetres."""
        return curves.periodic_nurbs(self.candidate(rank)["spline"]).scaled(self.units.factor)

    def length_cm(self, rank):
        return self.units.to_internal(self.summary(rank)["length"])

    # -- edits ------------------------------------------------------------------------------

    def select(self, rank):
        self._idle()
        self.edited = self.engine.call("select", {"rank": rank}, timeout=60)
        self.epoch += 1
        return self.edited

    def edit(self, method, params, rank):
        """Runs an edit ("edit.add_site", "edit.remove_site", "edit.drag", ...) on candidate
        `rank`, selecting it first when it is not the one being edited. Returns the epoch the
        edit belongs to (for undo)."""
        self._idle()
        if self.edited is None or self.edited["rank"] != rank:
            self.select(rank)
        self.edited = self.engine.call(method, params, timeout=600)
        return self.epoch

    def undo(self, epoch):
        """Undoes the engine's last edit when the history is still the one of `epoch`; returns
        whether it did."""
        if epoch != self.epoch or not (self.edited and self.edited.get("can_undo")):
            return False
        self._idle()
        self.edited = self.engine.call("undo", {}, timeout=600)
        return True

    def redo(self, epoch):
        if epoch != self.epoch or not (self.edited and self.edited.get("can_redo")):
            return False
        self._idle()
        self.edited = self.engine.call("redo", {}, timeout=600)
        return True

    def to_model_point(self, point_cm):
        return [self.units.to_model(float(c)) for c in point_cm[:3]]

    def nearest_site(self, point_cm, rank):
        """The index of the edited wire's site nearest a point (centimetres), selecting `rank`
        first when needed."""
        if self.edited is None or self.edited["rank"] != rank:
            self.select(rank)
        p = self.to_model_point(point_cm)
        sites = [s for s in self.edited["sites"] if not s.get("removed")]
        if not sites:
            raise ValueError("the wire has no sites left")
        best = min(sites, key=lambda s: sum((a - b) ** 2 for a, b in zip(s["position"], p)))
        return best["index"]

    # -- fabrication ------------------------------------------------------------------------

    def fabricate_request(self, directory, options, control_points_cm, real_size=False):
        """The `fabricate` params for control points read from the scene (the n distinct CVs of
        the periodic cubic, centimetres): in model units, scaled by the options' size; or, with
        real_size, in millimetres as they are in the scene."""
        if real_size:
            points, units = [[10.0 * c for c in p] for p in control_points_cm], "mm"
        else:
            points, units = self.units.points_to_model(control_points_cm), "model"
        return {"dir": os.path.abspath(directory), "options": dict(options),
                "curve": {"control_points": points, "units": units,
                          "label": "Maya curve"}}

    def start_fabricate(self, directory, options, control_points_cm, real_size=False):
        """Sends `fabricate` and returns its request id (poll with engine.poll)."""
        self._idle()
        return self.engine.send("fabricate", self.fabricate_request(
            directory, options, control_points_cm, real_size))


_sessions = {}


def session_for(node_id, binary=None):
    """The session of a node (by a key that lasts as long as the node: its UUID)."""
    s = _sessions.get(node_id)
    if s is None:
        s = _sessions[node_id] = Session(binary)
    return s


def find_session(node_id):
    return _sessions.get(node_id)


def drop_session(node_id):
    s = _sessions.pop(node_id, None)
    if s is not None:
        s.close()


def close_all():
    for key in list(_sessions):
        drop_session(key)
