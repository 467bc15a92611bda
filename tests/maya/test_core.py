# SPDX-License-Identifier: GPL-3.0-or-later
"""The Maya plug-in's core (wsmaya.core, no Maya) against the real engine: a mesh's arrays reach
the engine as its model; the candidate's spline in Maya's periodic NURBS form (CVs with the first
three repeated, spans + 2*degree - 1 knots) evaluated by the tests' own de Boor lies on the
engine's spline samples, and has the counts and knots of a fabrication pack's wire.ma; scene units
scale what Maya sees; every parameter round-trips between its attribute and its params key; a
camera's matrix gives the view of the engine's convention; quick stages re-run inside a compute,
the others wait for a generate; cancel, edits and undo."""

import json
import math
import re
import time

import pytest

from conftest import QUICK, SHARED, SPOT, de_boor, dist, read_obj
from wsmaya.core import curves, node_spec, params, session
from wsmaya.core.engine import EngineError


def open_session(binary, source, options=QUICK):
    s = session.Session(binary)
    s.start(source, dict(options))
    outcome = s.wait(timeout=300)
    assert outcome.state == "done", outcome
    return s


@pytest.fixture(scope="module")
def spot(engine_binary):
    """Spot sent as a Maya mesh's arrays (centimetres), generated with quick options."""
    points, tris = read_obj(SPOT)
    source = session.Source.from_arrays(points, tris, "spot")
    s = open_session(engine_binary, source)
    yield s, source, points, tris
    s.close()


@pytest.fixture(scope="module")
def table(spot):
    return params.ParamTable(spot[0].engine.call("params"), node_spec.RESERVED_FLAGS)


# -- the mesh -----------------------------------------------------------------------------------

def test_mesh_arrays_reach_the_engine_as_its_model_counts(spot):
    s, source, points, tris = spot
    assert s.model["vertices"] == len(points)
    assert s.model["triangles"] == len(tris) // 3
    assert s.units.factor == 1.0  # a Maya mesh is sent in centimetres
    lo, hi = s.model["bounding_box"]["min"], s.model["bounding_box"]["max"]
    for axis in range(3):  # the working mesh spans the points sent
        coords = [p[axis] for p in points]
        assert lo[axis] == pytest.approx(min(coords), abs=1e-3 * s.model["mean_edge_length"] + 1e-2)
        assert hi[axis] == pytest.approx(max(coords), abs=1e-3 * s.model["mean_edge_length"] + 1e-2)


def test_bad_arrays_are_refused_before_the_engine():
    with pytest.raises(ValueError):
        session.Source.from_arrays([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [0, 1, 3])
    with pytest.raises(ValueError):
        session.Source.from_arrays([[0, 0, 0], [1, 0, 0]], [0, 1])


# -- the curve in Maya's form --------------------------------------------------------------------

def check_maya_periodic_form(form, spline):
    """Maya's rules for a periodic curve of degree d with n spans (MFnNurbsCurve): n + d CVs, the
    last d the first d again; n + 2d - 1 knots whose first d - 1 intervals equal the last d - 1,
    with no multiple knots at the ends. Returns the number of spans."""
    d = form.degree
    n = len(spline["control_points"])
    assert d == 3 and form.form == "periodic" and form.spans == n
    assert len(form.cvs) == n + d
    assert form.cvs[n:] == form.cvs[:d]
    assert form.cvs[:n] == [list(map(float, p)) for p in spline["control_points"]]
    assert len(form.knots) == n + 2 * d - 1
    steps = [b - a for a, b in zip(form.knots, form.knots[1:])]
    assert all(s > 0 for s in steps)
    assert steps[:d - 1] == steps[-(d - 1):]
    # The domain [knot d - 1, knot n + d - 1] is the engine's period [t_0, t_n].
    assert form.knots[d - 1] == spline["knots"][0] and form.knots[n + d - 1] == spline["knots"][-1]
    return n


def check_against_samples(form, samples, length, lbar):
    """The de Boor evaluation of the Maya form passes through the engine's spline samples (taken
    at equal arc-length steps from t = 0), and has the engine's length."""
    n = form.spans
    t0, t1 = form.knots[2], form.knots[n + 2]
    per_span = 64
    ts = [t0 + (t1 - t0) * k / (n * per_span) for k in range(n * per_span + 1)]
    pts = [de_boor(form.cvs, form.knots, form.degree, t) for t in ts]
    arc = [0.0]
    for a, b in zip(pts, pts[1:]):
        arc.append(arc[-1] + dist(a, b))
    total = arc[-1]
    assert total == pytest.approx(length, rel=1e-4)
    m = len(samples)
    j = 0
    worst = 0.0
    for k, sample in enumerate(samples):
        target = total * k / m
        while arc[j + 1] < target:
            j += 1
        w = (target - arc[j]) / (arc[j + 1] - arc[j])
        t = ts[j] + w * (ts[j + 1] - ts[j])
        worst = max(worst, dist(de_boor(form.cvs, form.knots, form.degree, t), sample))
    assert worst <= 2e-3 * lbar, worst
    return worst


def test_every_candidate_in_maya_form_matches_the_engine_spline(spot):
    s = spot[0]
    assert s.count >= 2
    lbar = s.model["mean_edge_length"]
    for rank in range(1, s.count + 1):
        c = s.candidate(rank)
        form = s.curve(rank)
        check_maya_periodic_form(form, c["spline"])
        check_against_samples(form, c["spline"]["samples"], c["metrics"]["wire_length"], lbar)
        assert s.length_cm(rank) == pytest.approx(c["metrics"]["wire_length"])
    # The checks fail for wrong forms: CVs wrapped at the wrong end or in the wrong order, and
    # knots not extended by a period (the same shape, the engine's t shifted).
    n = form.spans
    wrong_wrap = curves.NurbsForm(form.cvs[n - 3:n] + form.cvs[:n], form.knots)
    reversed_cvs = form.cvs[:n][::-1]
    wrong_order = curves.NurbsForm(reversed_cvs + reversed_cvs[:3], form.knots)
    for wrong in (wrong_wrap, wrong_order):
        with pytest.raises(AssertionError):
            check_against_samples(wrong, c["spline"]["samples"], c["metrics"]["wire_length"], lbar)
    with pytest.raises(AssertionError):
        check_maya_periodic_form(curves.NurbsForm(form.cvs, [float(i) for i in range(n + 5)]),
                                 c["spline"])


def wire_ma_curve(path):
    """(degree, spans, form, knots, cvs) of the nurbsCurve in a pack's wire.ma."""
    text = open(path).read()
    block = text[text.index('setAttr ".cc" -type "nurbsCurve"'):]
    numbers = block.split("\n", 1)[1].split(";", 1)[0].split()
    degree, spans, form = int(numbers[0]), int(numbers[1]), int(numbers[2])
    nk = int(numbers[5])
    knots = [float(x) for x in numbers[6:6 + nk]]
    ncv = int(numbers[6 + nk])
    flat = [float(x) for x in numbers[7 + nk:7 + nk + 3 * ncv]]
    return degree, spans, form, knots, [flat[3 * i:3 * i + 3] for i in range(ncv)]


def test_maya_form_agrees_with_the_packs_wire_ma(spot, tmp_path):
    """Read back as Maya would (CVs of the shape), sent to fabricate at real size, the wire comes
    back in wire.ma with the same spans, knots and CV count, and the same CVs up to the pack's
    placement (a translation)."""
    s = spot[0]
    form = s.curve(1)
    control = curves.distinct_control_points(form.cvs, form.knots, form.degree, form.form)
    assert control == form.cvs[:form.spans]
    report = s.engine.call("fabricate", s.fabricate_request(str(tmp_path), {}, control, True))
    degree, spans, form_code, knots, cvs = wire_ma_curve(tmp_path / "wire.ma")
    assert (degree, spans, form_code) == (3, form.spans, 2)  # 2: periodic
    assert knots == form.knots
    assert len(cvs) == len(form.cvs) and cvs[-3:] == cvs[:3]
    shift = [a - b for a, b in zip(cvs[0], form.cvs[0])]
    for a, b in zip(cvs, form.cvs):
        assert dist([x - y for x, y in zip(a, b)], shift) < 1e-9 * (1 + max(map(abs, b)))
    assert report["size"]["mm_per_model_unit"] == 1.0  # real size: 1 cm in the scene is 10 mm


def test_a_curve_fabricate_cannot_take_is_refused_with_what_to_do(spot):
    form = spot[0].curve(1)
    with pytest.raises(curves.CurveFormError, match="degree"):
        curves.distinct_control_points(form.cvs, form.knots, 2, "periodic")
    with pytest.raises(curves.CurveFormError, match="periodic"):
        curves.distinct_control_points(form.cvs, form.knots, 3, "open")
    bent = list(form.knots)
    bent[5] += 0.5
    with pytest.raises(curves.CurveFormError, match="uniform"):
        curves.distinct_control_points(form.cvs, bent, 3, "periodic")
    # Only the distinct CVs (no wrap) are taken as they are.
    n = form.spans
    assert curves.distinct_control_points(form.cvs[:n], form.knots, 3, "periodic") == form.cvs[:n]


# -- units ----------------------------------------------------------------------------------------

def test_scene_units_scale_what_maya_sees(spot, engine_binary, tmp_path):
    """A model file is read in the scene's working unit: in an inch scene every number of the model
    is an inch, so Maya's centimetres are 2.54 times the engine's. The same mesh sent as arrays in
    centimetres gives the same wire as the file read in a centimetre scene."""
    assert [curves.cm_per_unit(u) for u in ("mm", "cm", "m", "in")] == [0.1, 1.0, 100.0, 2.54]
    with pytest.raises(ValueError):
        curves.cm_per_unit("parsec")
    s = open_session(engine_binary, session.Source.from_file(str(SPOT), "in"))
    try:
        assert s.units.factor == 2.54
        raw = s.candidate(1)["spline"]["control_points"]
        assert s.curve(1).cvs[:len(raw)] == [[2.54 * c for c in p] for p in raw]
        assert s.length_cm(1) == pytest.approx(2.54 * s.summary(1)["length"])
        mesh = spot[0]
        assert s.count == mesh.count
        for rank in range(1, s.count + 1):
            a = s.curve(rank).scaled(1 / 2.54).cvs
            b = mesh.curve(rank).cvs
            assert max(dist(p, q) for p, q in zip(a, b)) < 1e-9
        # Points picked in Maya (centimetres) become model units; real size is millimetres.
        assert s.to_model_point([2.54, 5.08, -2.54]) == pytest.approx([1.0, 2.0, -1.0])
        req = s.fabricate_request(str(tmp_path), {}, [[2.54, 0, 0]] * 7, real_size=False)
        assert req["curve"]["units"] == "model"
        assert req["curve"]["control_points"][0] == pytest.approx([1.0, 0, 0])
        req = s.fabricate_request(str(tmp_path), {}, [[2.54, 0, 0]] * 7, real_size=True)
        assert req["curve"]["units"] == "mm"
        assert req["curve"]["control_points"][0] == pytest.approx([25.4, 0, 0])
    finally:
        s.close()


# -- parameters ----------------------------------------------------------------------------------

def test_attribute_names_are_the_camel_case_of_the_params_keys(table):
    names = {p.key: p.attr for p in table.generate}
    for key, attr in [("a", "a"), ("b", "b"), ("a-star", "aStar"), ("b-star", "bStar"),
                      ("K", "K"), ("M", "M"), ("lambda", "lambda"), ("no-remesh", "noRemesh"),
                      ("max-sites", "maxSites"), ("smoothness", "smoothness")]:
        assert names[key] == attr
    specs = node_spec.node_attributes(table)
    long_names = [s.name for s in specs]
    short_names = [s.short for s in specs]
    assert len(set(long_names + short_names)) == len(long_names) + len(short_names)
    assert not set(long_names + short_names) & set(node_spec.NODE_BUILTINS)
    assert {p.attr for p in table.generate} <= set(long_names)
    design = {"modelFile", "a", "b", "aStar", "bStar", "lambda", "K", "M", "thickness",
              "outputCurve"}
    assert design <= set(long_names)


def test_command_flags_follow_mayas_rules(table):
    for section in (table.generate, table.fabrication):
        flags = [f for p in section for f in (p.short_flag, p.long_flag)]
        own = ["-" + f for f in node_spec.RESERVED_FLAGS]
        assert len(set(flags)) == len(flags) and not set(flags) & set(own)
        for p in section:
            assert p.short_flag.startswith("-") and 1 <= len(p.short_flag) - 1 <= 3
            assert len(p.long_flag) - 1 >= 4


def same(a, b, rel=1e-12):
    """Equal values, numbers to a relative 1e-12 (what a double attribute keeps), lists item by
    item."""
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(same(x, y, rel) for x, y in zip(a, b))
    if isinstance(a, float) or isinstance(b, float):
        return abs(a - b) <= rel * max(1.0, abs(a), abs(b))
    return a == b


def changed_value(p):
    """A value of p other than its default, inside the attribute's limits."""
    lo, hi = p.maya_limits()
    if p.type == "number":
        v = p.default * 1.1 if p.default else (lo or 0) + 0.25 * ((hi if hi is not None else 1) - (lo or 0))
        return min(v, hi) if hi is not None else v
    if p.type == "integer":
        return p.default + 1 if hi is None or p.default + 1 <= hi else p.default - 1
    if p.type == "bool":
        return not p.default
    if p.type == "choice":
        return p.choices[(p.choices.index(p.default) + 1) % len(p.choices)]
    if p.type == "text list":  # a preset and a camera's view as the node sends it
        return ["front", curves.view_text(*curves.view_from_matrix(camera_matrix(-135.5, 30.25,
                                                                                  "y")[0], "y"))]
    if p.type == "text":
        return "contours,ridges"
    if p.type == "point list":
        return [[0.1, 0.2, 0.3]]
    if p.type == "integer list":
        return [0]
    raise AssertionError(p.type)


def test_every_parameter_round_trips_between_attribute_and_engine(table, engine_binary):
    """Each option's default and a changed value go attribute -> params value -> attribute
    unchanged, and the engine, given every changed value at once, holds exactly those values by
    params key (read back from its `features` options)."""
    units = curves.Units(2.54, "in")
    for p in table.generate + table.fabrication:
        if p.default is not None:
            assert p.to_engine(p.from_engine(p.default, units), units) == p.default, p.key
    changed = {p.key: changed_value(p) for p in table.generate
               if p.key not in ("resolution", "max-faces", "no-remesh", "components")}
    as_attributes = table.attributes_from_options(changed, units)
    assert set(as_attributes) == {table.param(k).attr for k in changed}
    back = table.options_from_attributes(as_attributes, units)
    for k, v in changed.items():
        assert same(back[k], v), k
    s = open_session(engine_binary, session.Source.from_file(str(SPOT), "cm"))
    try:
        s.engine.call("set", {"options": back})
        held = s.engine.call("features", {}, timeout=300)["options"]
        for k, v in back.items():  # compared as attributes ("X,Y,Z" and [x, y, z] are one point)
            p = table.param(k)
            assert same(p.from_engine(held[k]), p.from_engine(v)), (k, held[k], v)
        # An open bound: Maya's limit is inside it and the engine takes it; the bound is refused.
        a_star = table.param("a-star")
        lo, hi = a_star.maya_limits()
        assert a_star.max_open and hi < a_star.max
        s.engine.call("set", {"options": {"a-star": hi}})
        with pytest.raises(EngineError) as e:
            s.engine.call("set", {"options": {"a-star": a_star.max}})
        assert e.value.key == "a-star"
    finally:
        s.close()


def test_integer_limits_fit_mayas_ints_and_sliders_are_finite(table):
    for p in table.generate:
        lo, hi = p.maya_limits()
        if p.type == "integer":
            assert lo is None or lo >= -2 ** 31
            assert hi is None or hi <= 2 ** 31 - 1
        if p.numeric:
            a, b = p.slider_range()
            assert math.isfinite(a) and math.isfinite(b) and a < b
            assert (lo is None or a >= lo) and (hi is None or b <= hi)
            assert a <= p.default <= b or p.default > b  # the field still takes it


# -- the view -------------------------------------------------------------------------------------

def camera_matrix(az, el, up):
    """A camera's world matrix (Maya's rows: x, y, z axes, translation) whose local +Z, the
    direction away from what it looks at, is the view direction of docs: view.h's formula."""
    f, r, u = {"y": ((0, 0, 1), (1, 0, 0), (0, 1, 0)), "z": ((0, -1, 0), (1, 0, 0), (0, 0, 1))}[up]
    a, e = math.radians(az), math.radians(el)
    z = [math.cos(e) * (math.cos(a) * f[i] + math.sin(a) * r[i]) + math.sin(e) * u[i]
         for i in range(3)]
    helper = u if abs(sum(x * y for x, y in zip(z, u))) < 0.9 else f
    x = [helper[1] * z[2] - helper[2] * z[1], helper[2] * z[0] - helper[0] * z[2],
         helper[0] * z[1] - helper[1] * z[0]]
    n = math.sqrt(sum(c * c for c in x))
    x = [c / n for c in x]
    y = [z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0]]
    return [x + [0], y + [0], [3 * c for c in z] + [0], [1.5, -2.0, 7.0, 1]], z


def test_a_cameras_matrix_gives_the_engines_view(spot):
    s = spot[0]
    for up in ("y", "z"):
        for az, el in [(0, 0), (90, 0), (-135, 30), (20, -60), (180, 10), (45, 89)]:
            m, d = camera_matrix(az, el, up)
            got_az, got_el = curves.view_from_matrix(m, up)
            assert got_el == pytest.approx(el, abs=1e-9)
            assert math.cos(math.radians(got_az - az)) == pytest.approx(1.0, abs=1e-12)
            assert curves.view_direction(got_az, got_el, up) == pytest.approx(d, abs=1e-12)
            text = curves.view_text(got_az, got_el)
            assert re.fullmatch(r"-?\d+(\.\d+)?,-?\d+(\.\d+)?", text)
    # The engine takes such texts: the round-trip test below sets one and reads it back.


# -- compute-time updates, generate, cancel, edits -------------------------------------------------

def test_quick_stages_rerun_at_once_and_the_rest_waits_for_generate(spot):
    s, source = spot[0], spot[1]
    options = dict(s.sent)
    if s.stale:  # an earlier test changed an option: generate back to a current state
        s.start(source, options)
        assert s.wait(timeout=300).state == "done"
    assert s.up_to_date(source, options)
    assert s.quick_update(source, dict(options, **{"lambda": 2.0}))
    assert [t["stage"] for t in s.timings] == ["ranking"]
    assert s.quick_update(source, dict(options, **{"lambda": 2.0, "smoothness": 20.0}))
    assert [t["stage"] for t in s.timings] == ["splines"]
    before = s.curve(1).cvs
    assert not s.quick_update(source, dict(options, **{"a-star": 1.9}))
    assert {"search", "ranking", "splines"} <= s.stale
    assert s.curve(1).cvs == before  # the shown wire stays until generate
    s.start(source, dict(options, **{"a-star": 1.9}))
    assert s.wait(timeout=300).state == "done"
    assert s.timings[0]["stage"] == "search"
    s.start(source, options)  # back to the fixture's options
    assert s.wait(timeout=300).state == "done"
    assert s.up_to_date(source, options)


def test_cancel_ends_the_job_and_keeps_the_shown_wire(engine_binary):
    source = session.Source.from_file(str(SPOT), "cm")
    s = open_session(engine_binary, source)
    try:
        shown = s.curve(1).cvs
        s.start(source, dict(QUICK, M=12, K=6))
        deadline = time.monotonic() + 120
        while (s.progress() or {}).get("stage") != "search":
            assert s.poll() is None and time.monotonic() < deadline
            time.sleep(0.005)
        with pytest.raises(EngineError, match="busy"):  # a request now would wait for the search
            s.candidate(2)
        s.cancel()
        outcome = s.wait(timeout=60)
        assert outcome.state == "cancelled" and outcome.error.cancelled
        assert s.last_error is None  # cancelling is not a failure
        assert s.curve(1).cvs == shown
        assert not s.up_to_date(source, dict(QUICK, M=12, K=6))
    finally:
        s.close()


def test_edits_undo_and_redo_with_epochs(spot):
    s = spot[0]
    original = s.curve(1).cvs
    path = s.candidate(1)["path"]
    epoch = s.edit("edit.drag", {"point": path[len(path) // 3]}, 1)
    assert s.edited_rank() == 1 and s.edited["can_undo"]
    edited = s.curve(1).cvs
    assert edited != original
    assert s.undo(epoch)
    assert s.curve(1).cvs == original and s.edited_rank() == 0
    assert s.redo(epoch)
    assert s.curve(1).cvs == edited
    site = s.nearest_site(s.edited["sites"][0]["position"], 1)
    assert site == s.edited["sites"][0]["index"]
    s.select(2)  # a new history: Maya's older undo entries no longer reach the engine
    assert not s.undo(epoch)
    assert s.edited_rank() == 0 and s.curve(1).cvs == original


# -- the shared models ---------------------------------------------------------------------------

@pytest.mark.skipif(not SHARED.is_dir(), reason="shared models not beside the checkout")
def test_every_shared_model_as_a_maya_mesh(engine_binary):
    """Each model sent as a host's arrays: the engine's counts are the arrays', and every
    candidate in Maya's form matches the engine's spline samples."""
    models = sorted(SHARED.glob("*.obj"))
    assert models
    for model in models:
        points, tris = read_obj(model)
        s = open_session(engine_binary, session.Source.from_arrays(points, tris, model.stem))
        try:
            assert (s.model["vertices"], s.model["triangles"]) == (len(points), len(tris) // 3)
            assert s.count >= 1, model.name
            lbar = s.model["mean_edge_length"]
            for rank in range(1, s.count + 1):
                c = s.candidate(rank)
                form = s.curve(rank)
                check_maya_periodic_form(form, c["spline"])
                check_against_samples(form, c["spline"]["samples"], c["metrics"]["wire_length"],
                                      lbar)
        finally:
            s.close()


def test_the_module_table_is_the_engines(table, tmp_path, engine_binary):
    """make_module writes the engine's table as the module's params_table.json, and the core reads
    it back to the same parameters."""
    import make_module
    entries = make_module.stage(str(tmp_path / "stage"), engine_binary, False)
    path = next(p for p, name in entries if name.endswith("params_table.json"))
    shipped = params.load_table(path, reserved_flags=node_spec.RESERVED_FLAGS)
    assert json.load(open(path)) == table.raw
    assert [(p.key, p.attr, p.short_flag) for p in shipped.generate] == \
        [(p.key, p.attr, p.short_flag) for p in table.generate]


def test_docs_maya_md_lists_every_option_with_its_attribute_and_flags(table):
    """docs/maya.md's tables are the engine's table as the plug-in names it."""
    from conftest import ROOT
    doc = (ROOT / "docs" / "maya.md").read_text()
    for p in table.generate:
        assert "| `%s` | `%s` | `%s`, `%s` |" % (p.key, p.attr, p.short_flag, p.long_flag) in doc, p.key
    for p in table.fabrication:
        assert "| `%s` | `%s`, `%s` |" % (p.key, p.short_flag, p.long_flag) in doc, p.key


def test_a_model_the_engine_cannot_open_fails_the_job_and_says_why(engine_binary, tmp_path):
    bad = tmp_path / "broken.obj"
    bad.write_text("v 0 0 0\nv 1 0 0\nf 1 2 9\n")
    s = session.Session(engine_binary)
    try:
        s.start(session.Source.from_file(str(bad)), QUICK)
        outcome = s.wait(timeout=60)
        assert outcome.state == "failed" and "broken.obj" in outcome.message
        assert s.last_error == outcome.message and s.model is None and s.count == 0
    finally:
        s.close()
