# SPDX-License-Identifier: GPL-3.0-or-later
"""A Maya mesh's arrays as the engine's in-memory model.

Maya gives a mesh's points (MFnMesh.getPoints, world space for a worldMesh plug) and, from
MFnMesh.getTriangles, the triangulation of every polygon as one flat list of vertex indices, three
per triangle. The engine's `open` takes {"mesh": {"vertices": [[x, y, z], ...], "triangles":
[[i, j, k], ...]}, "name": ...}; it repairs and remeshes the model itself.
"""

import hashlib
import struct

__all__ = ["MeshArrays", "MeshError"]


class MeshError(ValueError):
    """Arrays that do not make a triangle mesh."""


class MeshArrays:
    """Points and triangles of a mesh, checked, with a digest that says when they changed."""

    def __init__(self, points, triangle_vertices, name="mesh"):
        flat = _points(points)
        if len(flat) % 3:
            raise MeshError("the points are not triples (%d numbers)" % len(flat))
        tri = _indices(triangle_vertices)
        if not tri or len(tri) % 3:
            raise MeshError("the triangle list has %d vertex indices, not a positive multiple of 3"
                            % len(tri))
        n = len(flat) // 3
        bad = next((i for i in tri if i < 0 or i >= n), None)
        if bad is not None:
            raise MeshError("triangle vertex index %d is not one of the %d points" % (bad, n))
        self.vertices = [flat[3 * i:3 * i + 3] for i in range(n)]
        self.triangles = [tri[3 * k:3 * k + 3] for k in range(len(tri) // 3)]
        self.name = name
        h = hashlib.sha1()
        h.update(struct.pack("<%dd" % len(flat), *flat))
        h.update(struct.pack("<%di" % len(tri), *tri))
        self.digest = h.hexdigest()

    @property
    def num_vertices(self):
        return len(self.vertices)

    @property
    def num_triangles(self):
        return len(self.triangles)

    def open_params(self):
        """The `open` request's params for this mesh (options are added by the session)."""
        return {"mesh": {"vertices": self.vertices, "triangles": self.triangles}, "name": self.name}


def _points(values):
    """Flat [x, y, z, ...] from flat numbers or from rows of at least three (an MPoint's x, y, z, w)."""
    out = []
    for v in values:
        if isinstance(v, (int, float)):
            out.append(float(v))
        else:
            row = list(v)
            if len(row) < 3:
                raise MeshError("a point has %d coordinates" % len(row))
            out.extend(float(c) for c in row[:3])
    return out


def _indices(values):
    """Flat [i, j, k, ...] from flat integers or from rows of three."""
    out = []
    for v in values:
        if isinstance(v, (list, tuple)):
            if len(v) != 3:
                raise MeshError("a triangle has %d vertices" % len(v))
            out.extend(int(i) for i in v)
        else:
            out.append(int(v))
    return out
