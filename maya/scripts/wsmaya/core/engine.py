# SPDX-License-Identifier: GPL-3.0-or-later
"""The engine process: the shared Python client and the `wiresculpt` binary.

The client is clients/python/wiresculpt_engine.py of the repository (with wiresculpt_frontend.py,
what the Python front ends share), shipped unchanged in the
module's scripts/ folder by `make maya-module`; run from a checkout (the module path pointing at the
repository's maya/ folder) it is imported from clients/python instead. The binary is looked for in
$WIRESCULPT_BIN, the module's bin/ folder and PATH (the client's find_engine).
"""

import os
import sys

_HERE = os.path.dirname(os.path.abspath(__file__))
MODULE_ROOT = os.path.dirname(os.path.dirname(os.path.dirname(_HERE)))  # .../maya or .../WireSculpt
MODULE_BIN = os.path.join(MODULE_ROOT, "bin")

try:
    import wiresculpt_engine as client  # noqa: E402  (the module's scripts/ folder)
except ImportError:  # a checkout: clients/python beside maya/
    _checkout = os.path.join(os.path.dirname(MODULE_ROOT), "clients", "python")
    if not os.path.isfile(os.path.join(_checkout, "wiresculpt_engine.py")):
        raise
    sys.path.append(_checkout)
    import wiresculpt_engine as client  # noqa: E402
import wiresculpt_frontend as frontend  # noqa: E402  (beside the client)

Engine = client.Engine
EngineError = client.EngineError
EngineNotFound = client.EngineNotFound

__all__ = ["Engine", "EngineError", "EngineNotFound", "find_binary", "MODULE_BIN", "client",
           "frontend"]


def find_binary(explicit=None):
    """The `wiresculpt` binary to run, or EngineNotFound with a message a Maya user can act on."""
    try:
        return client.find_engine(explicit, [MODULE_BIN])
    except client.EngineNotFound as e:
        raise client.EngineNotFound(
            "WireSculpt cannot find its engine, the `%s` program: %s. Put it in %s, or set the "
            "WIRESCULPT_BIN environment variable to its path (Maya.env), or add its folder to PATH."
            % (client.BINARY_NAME, e, MODULE_BIN))
