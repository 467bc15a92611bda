# SPDX-License-Identifier: GPL-3.0-or-later
"""What the front ends' packagers share (maya/make_module.py, blender/make_addon.py): the engine's
parameter table asked of the built binary, the one Python engine client, and a zip whose bytes
depend only on its files. Standard library only."""

import argparse
import json
import os
import stat
import sys
import zipfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CLIENT = os.path.join(ROOT, "clients", "python", "wiresculpt_engine.py")
# Beside the client in both front ends: the table's limits and the views (wiresculpt_frontend.py).
FRONTEND = os.path.join(ROOT, "clients", "python", "wiresculpt_frontend.py")
# Zip entries get this fixed time, so that the same sources make the same zip.
ZIP_TIME = (2024, 1, 1, 0, 0, 0)


def parameter_table(binary):
    """The engine's `params` answer (every option with its default, range, group and help)."""
    sys.path.insert(0, os.path.dirname(CLIENT))
    import wiresculpt_engine
    with wiresculpt_engine.Engine(binary) as engine:
        return engine.call("params", timeout=60)


def table_json(table):
    return json.dumps(table, indent=1, sort_keys=True) + "\n"


def write_zip(entries, zip_path):
    """Writes [(file path, archive name), ...] into zip_path, keeping each file's mode."""
    os.makedirs(os.path.dirname(os.path.abspath(zip_path)), exist_ok=True)
    with zipfile.ZipFile(zip_path, "w", zipfile.ZIP_DEFLATED) as z:
        for path, name in entries:
            info = zipfile.ZipInfo(name, ZIP_TIME)
            mode = stat.S_IMODE(os.stat(path).st_mode)
            info.external_attr = (stat.S_IFREG | mode) << 16
            info.compress_type = zipfile.ZIP_DEFLATED
            with open(path, "rb") as f:
                z.writestr(info, f.read())


def main(argv, description, stage, default_stage, what):
    """The packagers' command line: --binary, --out, --stage, --with-binary. `stage(dir, binary,
    with_binary)` writes the files and returns [(path, archive name)]; `default_stage` is the
    staging folder's name beside the zip; `what` names the package in the message."""
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("--binary", required=True, help="the built wiresculpt binary")
    ap.add_argument("--out", required=True, help="the zip to write")
    ap.add_argument("--stage", help="the folder to stage the %s in (default: beside the zip)" % what)
    ap.add_argument("--with-binary", action="store_true",
                    help="copy the binary into the %s (it is found there)" % what)
    args = ap.parse_args(argv)
    stage_dir = args.stage or os.path.join(os.path.dirname(os.path.abspath(args.out)),
                                           default_stage)
    entries = stage(stage_dir, args.binary, args.with_binary)
    write_zip(entries, args.out)
    print("wrote %s (%d files; %s staged in %s)" % (args.out, len(entries), what, stage_dir))
