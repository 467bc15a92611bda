#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Runs a test script inside Blender on the add-on as a user installs it (ctest's Blender.* tests).

Builds the add-on zip (blender/make_addon.py) into a temporary folder, then runs
  blender -b --factory-startup --python-exit-code 1 -P SCRIPT -- --zip ZIP --engine BIN ...
with BLENDER_USER_SCRIPTS and BLENDER_USER_CONFIG in that folder, so that installing the add-on
touches nothing of the user's own Blender. Exits 77 (ctest's SKIP_RETURN_CODE) when there is no
Blender. Usage: run_blender.py --engine BIN SCRIPT [script arguments]
"""

import argparse
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SKIP = 77


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--engine", required=True, help="the built wiresculpt binary")
    ap.add_argument("--blender", default=os.environ.get("BLENDER", "blender"))
    ap.add_argument("script")
    ap.add_argument("rest", nargs=argparse.REMAINDER)
    args = ap.parse_args()
    blender = shutil.which(args.blender)
    if blender is None:
        print("SKIP: no Blender (%s) on this machine; scripts/install-deps.sh installs Debian's "
              "blender" % args.blender)
        return SKIP
    sys.path.insert(0, os.path.join(ROOT, "blender"))
    import make_addon
    with tempfile.TemporaryDirectory(prefix="ws_blender_") as tmp:
        zip_path = os.path.join(tmp, "wiresculpt-blender.zip")
        make_addon.write_zip(make_addon.stage(os.path.join(tmp, "stage"), args.engine, False),
                             zip_path)
        env = dict(os.environ)
        env["BLENDER_USER_SCRIPTS"] = os.path.join(tmp, "scripts")
        env["BLENDER_USER_CONFIG"] = os.path.join(tmp, "config")
        env.pop("WIRESCULPT_BIN", None)  # the test sets the engine in the add-on's preferences
        cmd = [blender, "-b", "--factory-startup", "--python-exit-code", "1",
               "-P", os.path.join(HERE, args.script), "--",
               "--zip", zip_path, "--engine", os.path.abspath(args.engine), "--root", ROOT,
               "--tmp", tmp] + args.rest
        return subprocess.call(cmd, env=env)


if __name__ == "__main__":
    sys.exit(main())
