#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Builds the WireSculpt Blender add-on (`make blender-addon`): build/blender-addon/ and its zip.

Layout of the zip (Edit > Preferences > Add-ons > Install in Blender 3.4 to 4.1; Get Extensions >
Install from Disk in 4.2 and later):

    wiresculpt/__init__.py ...      the add-on's modules (blender/wiresculpt/*.py)
    wiresculpt/blender_manifest.toml   the extension manifest (Blender 4.2+)
    wiresculpt/wiresculpt_engine.py the engine client, clients/python/wiresculpt_engine.py unchanged
    wiresculpt/wiresculpt_frontend.py  clients/python/wiresculpt_frontend.py unchanged (limits, views)
    wiresculpt/params_table.json    the engine's parameter table, for the properties at enable time
    wiresculpt/LICENSE, wiresculpt/docs/blender.md
    wiresculpt/wiresculpt           with --with-binary: the engine given by --binary

The parameter table is asked of the binary (`serve`'s `params` method). Standard library only.
"""

import os
import shutil
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import frontend_package  # noqa: E402
from frontend_package import (CLIENT, FRONTEND, parameter_table, table_json,  # noqa: E402,F401
                              write_zip)

PACKAGE = "wiresculpt"
SOURCE = os.path.join(HERE, PACKAGE)


def stage(out_dir, binary, with_binary):
    """Writes the add-on's files under out_dir/wiresculpt; returns [(path, archive name)]."""
    if os.path.isdir(out_dir):
        shutil.rmtree(out_dir)
    root = os.path.join(out_dir, PACKAGE)
    files = []

    def put(rel, data, mode=0o644):
        path = os.path.join(root, rel)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "wb") as f:
            f.write(data if isinstance(data, bytes) else data.encode("utf-8"))
        os.chmod(path, mode)
        files.append((path, PACKAGE + "/" + rel))

    def copy(src, rel, mode=0o644):
        with open(src, "rb") as f:
            put(rel, f.read(), mode)

    for name in sorted(os.listdir(SOURCE)):
        if name.endswith((".py", ".toml")):
            copy(os.path.join(SOURCE, name), name)
    for shared in (CLIENT, FRONTEND):
        copy(shared, os.path.basename(shared))
    put("params_table.json", table_json(parameter_table(binary)))
    copy(os.path.join(ROOT, "LICENSE"), "LICENSE")
    copy(os.path.join(ROOT, "docs", "blender.md"), "docs/blender.md")
    if with_binary:
        copy(binary, os.path.basename(binary), 0o755)
    return sorted(files, key=lambda e: e[1])


def main(argv=None):
    frontend_package.main(argv, __doc__.splitlines()[0], stage, "blender-addon", "add-on")


if __name__ == "__main__":
    main()
