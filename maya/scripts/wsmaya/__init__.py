# SPDX-License-Identifier: GPL-3.0-or-later
"""WireSculpt for Maya.

`wsmaya.core` imports nothing of Maya: the engine session, the parameter table and the curve forms,
tested outside Maya. `wsmaya.bridge`, `wsmaya.window` and `wsmaya.shelf` are the thin Maya layer (maya.cmds
and maya.api.OpenMaya), with the plug-in file plug-ins/wiresculpt_maya.py (node and commands).
"""
