# SPDX-License-Identifier: GPL-3.0-or-later
"""The Maya plug-in's core: everything that does not need Maya (standard library only, Python 3.7+).

- params: the engine's parameter table as node attributes, command flags and window controls;
- curves: the candidate's spline in Maya's periodic NURBS form, scene units, views from cameras;
- mesh: a Maya mesh's arrays as the engine's in-memory model;
- engine: finding the `wiresculpt` binary and the shared engine client;
- session: one engine session per node (open, set, generate, candidates, edits, fabricate).
"""
