# SPDX-License-Identifier: GPL-3.0-or-later
"""The Python modules the add-on shares with the other front ends, from clients/python: the engine
client (wiresculpt_engine.py) and the table's limits and the views (wiresculpt_frontend.py). The
built add-on has them beside this file (blender/make_addon.py copies them unchanged); an add-on run
from a checkout loads them from the repository's clients/python."""

import importlib.util
import os

__all__ = ["client", "frontend"]

_CHECKOUT = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__)))), "clients", "python")


def _from_checkout(name):
    spec = importlib.util.spec_from_file_location(name, os.path.join(_CHECKOUT, name + ".py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


try:
    from . import wiresculpt_engine as client
    from . import wiresculpt_frontend as frontend
except ImportError:
    client = _from_checkout("wiresculpt_engine")
    frontend = _from_checkout("wiresculpt_frontend")
