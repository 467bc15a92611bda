# SPDX-License-Identifier: GPL-3.0-or-later
"""What the Maya plug-in's tests share: paths, the engine binary, an OBJ reader that gives a mesh's
arrays as Maya's MFnMesh.getPoints / getTriangles would, and an independent de Boor evaluation of
a NURBS curve in Maya's form."""

import math
import os
import pathlib
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
MAYA = ROOT / "maya"
sys.path.insert(0, str(MAYA / "scripts"))
sys.path.insert(0, str(MAYA))  # make_module
sys.path.insert(0, str(ROOT / "clients" / "python"))

SPOT = ROOT / "data" / "models" / "spot.obj"
SHARED = ROOT.parent / "shared" / "models"
QUICK = {"resolution": 80, "M": 4, "K": 3, "max-sites": 8}


def binary():
    import wiresculpt_engine
    return wiresculpt_engine.find_engine(os.environ.get("WIRESCULPT_BIN") or None,
                                         [str(ROOT / "build" / "bin")])


@pytest.fixture(scope="session")
def engine_binary():
    return binary()


def read_obj(path):
    """(points [[x, y, z]], flat triangle vertex indices) of an OBJ, its polygons split into fans
    (the engine's own reader is not used: this is what a host would send)."""
    points, tris = [], []
    with open(path) as f:
        for line in f:
            parts = line.split()
            if not parts:
                continue
            if parts[0] == "v":
                points.append([float(x) for x in parts[1:4]])
            elif parts[0] == "f":
                idx = [int(t.split("/")[0]) for t in parts[1:]]
                idx = [i - 1 if i > 0 else len(points) + i for i in idx]
                for k in range(1, len(idx) - 1):
                    tris += [idx[0], idx[k], idx[k + 1]]
    return points, tris


def full_knots(maya_knots):
    """Maya's n + 2d - 1 knots with the first and last one added back (each one interval further
    out), as the Maya API reference's MFnNurbsCurve describes."""
    k = list(maya_knots)
    return [k[0] - (k[1] - k[0])] + k + [k[-1] + (k[-1] - k[-2])]


def de_boor(cvs, maya_knots, degree, t):
    """The point of a B-spline at t by de Boor's algorithm (de Boor 1972; Piegl and Tiller, The NURBS
    Book, algorithm A3.1 in its triangular form), on Maya's CVs and knots."""
    u = full_knots(maya_knots)
    n = len(cvs)
    lo, hi = u[degree], u[n]
    if not lo <= t <= hi:
        raise ValueError("t = %g outside [%g, %g]" % (t, lo, hi))
    i = degree
    while i < n - 1 and u[i + 1] <= t:
        i += 1
    d = [list(cvs[j + i - degree]) for j in range(degree + 1)]
    for r in range(1, degree + 1):
        for j in range(degree, r - 1, -1):
            a = (t - u[j + i - degree]) / (u[j + 1 + i - r] - u[j + i - degree])
            d[j] = [(1 - a) * p + a * q for p, q in zip(d[j - 1], d[j])]
    return d[degree]


def dist(a, b):
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))
