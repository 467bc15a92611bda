#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Builds the WireSculpt Maya module (`make maya-module`): build/maya-module/ and its zip.

Layout of the zip (unzip it into a folder on MAYA_MODULE_PATH, e.g. ~/maya/modules):

    WireSculpt.mod                 the module description, pointing at ./WireSculpt
    WireSculpt/plug-ins/           wiresculpt_maya.py (MAYA_PLUG_IN_PATH)
    WireSculpt/scripts/            wsmaya/, wiresculpt_engine.py and wiresculpt_frontend.py
                                   (PYTHONPATH, MAYA_SCRIPT_PATH)
    WireSculpt/scripts/wsmaya/params_table.json   the engine's parameter table, for the node's
                                   attributes at load time
    WireSculpt/icons/              wiresculpt.png, the shelf icon (XBMLANGPATH)
    WireSculpt/bin/                where the `wiresculpt` binary goes (PATH); with --with-binary
                                   the one given by --binary is copied there
    WireSculpt/docs/maya.md, LICENSE

The parameter table is asked of the binary (`serve`'s `params` method); the engine client is
clients/python/wiresculpt_engine.py, copied unchanged with its neighbour wiresculpt_frontend.py
(the table's limits, the views). Standard library only.
"""

import math
import os
import shutil
import struct
import sys
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import frontend_package  # noqa: E402
from frontend_package import (CLIENT, FRONTEND, parameter_table, table_json,  # noqa: E402,F401
                              write_zip)

MODULE = "WireSculpt"


def module_file(path):
    """The module description with its module path changed to `path`."""
    lines = []
    with open(os.path.join(HERE, "WireSculpt.mod")) as f:
        for line in f:
            fields = line.split()
            if fields and fields[0] == "+":
                fields[-1] = path
                line = " ".join(fields) + "\n"
            lines.append(line)
    return "".join(lines)


def stage(out_dir, binary, with_binary):
    """Writes the module's files under out_dir; returns the list of (path, archive name)."""
    if os.path.isdir(out_dir):
        shutil.rmtree(out_dir)
    root = os.path.join(out_dir, MODULE)
    files = {}

    def put(rel, data, mode=0o644):
        path = os.path.join(root, rel) if rel != "WireSculpt.mod" else os.path.join(out_dir, rel)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "wb") as f:
            f.write(data if isinstance(data, bytes) else data.encode("utf-8"))
        os.chmod(path, mode)
        files[path] = rel if rel == "WireSculpt.mod" else MODULE + "/" + rel

    put("WireSculpt.mod", module_file("./" + MODULE))
    for folder in ("plug-ins", "scripts"):
        for dirpath, dirnames, filenames in os.walk(os.path.join(HERE, folder)):
            dirnames[:] = sorted(d for d in dirnames if d != "__pycache__")
            for name in sorted(filenames):
                if name.endswith(".py"):
                    src = os.path.join(dirpath, name)
                    with open(src, "rb") as f:
                        put(os.path.relpath(src, HERE).replace(os.sep, "/"), f.read())
    for shared in (CLIENT, FRONTEND):
        with open(shared, "rb") as f:
            put("scripts/" + os.path.basename(shared), f.read())
    table = parameter_table(binary)
    put("scripts/wsmaya/params_table.json", table_json(table))
    put("icons/wiresculpt.png", icon_png(32))
    with open(os.path.join(HERE, "bin", "README.txt"), "rb") as f:
        put("bin/README.txt", f.read())
    if with_binary:
        with open(binary, "rb") as f:
            put("bin/" + os.path.basename(binary), f.read(), 0o755)
    for src, rel in [(os.path.join(ROOT, "docs", "maya.md"), "docs/maya.md"),
                     (os.path.join(ROOT, "LICENSE"), "LICENSE")]:
        if os.path.isfile(src):
            with open(src, "rb") as f:
                put(rel, f.read())
    return sorted(files.items(), key=lambda kv: kv[1])


def icon_png(size):
    """The shelf icon: one closed wire crossing itself (a trefoil knot's outline), as RGBA."""
    pts = []
    for k in range(720):
        t = 2 * math.pi * k / 720
        x, y = math.sin(t) + 2 * math.sin(2 * t), math.cos(t) - 2 * math.cos(2 * t)
        pts.append((0.5 + 0.148 * x, 0.53 - 0.148 * y))
    half_width = 0.04
    rows = []
    for y in range(size):
        row = bytearray([0])  # PNG filter: none
        for x in range(size):
            cover = 0
            for sy in range(3):
                for sx in range(3):
                    px, py = (x + (sx + 0.5) / 3) / size, (y + (sy + 0.5) / 3) / size
                    d = min((px - qx) ** 2 + (py - qy) ** 2 for qx, qy in pts[::4])
                    cover += d <= half_width ** 2
            a = int(round(255 * cover / 9))
            row += bytes([196, 122, 52, a])  # copper
        rows.append(bytes(row))

    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data +
                struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))

    header = struct.pack(">IIBBBBB", size, size, 8, 6, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) +
            chunk(b"IDAT", zlib.compress(b"".join(rows), 9)) + chunk(b"IEND", b""))


def main(argv=None):
    frontend_package.main(argv, __doc__.splitlines()[0], stage, "maya-module", "module")


if __name__ == "__main__":
    main()
